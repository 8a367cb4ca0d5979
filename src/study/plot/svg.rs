//! Hand-written SVG plots: [`LinePlot`] (lines and/or markers with axes, ticks, labels, shaded
//! interval bands and a legend — profiles, parity plots, time series) and [`HeatMap`] (a value on
//! a rectilinear grid with a colour bar — pressure maps, response surfaces).
//!
//! Layout from measured text: the title shrinks or breaks into lines to fit the canvas, the left
//! margin fits the tick labels, and the legend stands in its own box right of the plotting area
//! (the canvas widens by its measured width), never over the data. A line series of one point
//! is drawn as a marker; an interval is a [`Band`], a filled polygon.
//!
//! Output is deterministic text: the same data give the same bytes (coordinates are printed with
//! two decimals of a pixel). Labels are XML-escaped. Non-finite data points are skipped.

use super::frame::{Frame, escape, format_tick, nice_ticks, padded_range, tick_step, viridis};
use super::legend::{Entry, Sample, legend_room, legend_svg};
use super::text::text_width_px;
use crate::{Result, SandfishError};
use std::fmt::Write;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A polyline through the points in order (a single point: a marker).
    Line,
    /// A dashed polyline (for fitted or reference lines; a single point: a marker).
    DashedLine,
    /// A circle at each point.
    Markers,
    /// Both.
    LineAndMarkers,
}

/// One data series of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; an empty label keeps the series out of the legend.
    pub label: String,
    /// (x, y) data in plot units.
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
    /// CSS colour; `None` takes the next colour of the default palette.
    pub color: Option<String>,
}

impl Series {
    /// A series with the palette colour.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            color: None,
        }
    }

    /// The same series in a given CSS colour.
    pub fn with_color(mut self, color: impl Into<String>) -> Self {
        self.color = Some(color.into());
        self
    }
}

/// An interval (a confidence band, a min–max range) drawn as a shaded area between `lo` and
/// `hi` over x; at a single x, a vertical bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Legend entry; an empty label keeps the band out of the legend.
    pub label: String,
    /// (x, lo, hi) in plot units, in x order.
    pub points: Vec<(f64, f64, f64)>,
    /// CSS colour of the fill (drawn at 25 % opacity).
    pub color: String,
}

impl Band {
    /// A band in `color`.
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64, f64)>,
        color: impl Into<String>,
    ) -> Self {
        Band {
            label: label.into(),
            points,
            color: color.into(),
        }
    }

    fn finite_points(&self) -> impl Iterator<Item = &(f64, f64, f64)> {
        self.points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
    }
}

/// Default palette (colour-blind-safe "Tableau 10" hues).
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// A 2-D line/scatter plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Shaded intervals, drawn beneath the series.
    pub bands: Vec<Band>,
    /// Axis limits; `None` fits the data (with 5 % margin, snapped to ticks).
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Size in pixels of the canvas without the legend (the legend widens it).
    pub width_px: f64,
    pub height_px: f64,
}

impl LinePlot {
    /// An empty 640 × 480 plot.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            bands: Vec::new(),
            x_range: None,
            y_range: None,
            width_px: 640.0,
            height_px: 480.0,
        }
    }

    /// Add a series (builder style).
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Add a shaded band (builder style).
    pub fn with_band(mut self, band: Band) -> Self {
        self.bands.push(band);
        self
    }

    /// The data ranges: every finite series point and band bound.
    fn data_ranges(&self) -> ((f64, f64), (f64, f64)) {
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let points = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().filter(finite))
        };
        let band_x = self
            .bands
            .iter()
            .flat_map(|b| b.finite_points().map(|p| p.0));
        let band_y = self
            .bands
            .iter()
            .flat_map(|b| b.finite_points().flat_map(|p| [p.1, p.2]));
        let x = self
            .x_range
            .unwrap_or_else(|| padded_range(points().map(|p| p.0).chain(band_x)));
        let y = self
            .y_range
            .unwrap_or_else(|| padded_range(points().map(|p| p.1).chain(band_y)));
        (x, y)
    }

    /// The series' colours (given or from the palette) and the legend rows, bands first.
    fn colours_and_legend(&self) -> (Vec<String>, Vec<Entry>) {
        let colours: Vec<String> = self
            .series
            .iter()
            .enumerate()
            .map(|(k, s)| s.color.clone().unwrap_or_else(|| PALETTE[k % 10].into()))
            .collect();
        let bands = self.bands.iter().map(|b| Entry {
            label: b.label.clone(),
            color: b.color.clone(),
            sample: Sample::Band,
        });
        let series = self.series.iter().zip(&colours).map(|(s, c)| Entry {
            label: s.label.clone(),
            color: c.clone(),
            sample: match s.style {
                SeriesStyle::Line => Sample::Line,
                SeriesStyle::DashedLine => Sample::DashedLine,
                SeriesStyle::Markers => Sample::Marker,
                SeriesStyle::LineAndMarkers => Sample::LineAndMarker,
            },
        });
        let legend = bands
            .chain(series)
            .filter(|e| !e.label.is_empty())
            .collect();
        (colours, legend)
    }

    /// Render the plot as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let ((x0, x1), (y0, y1)) = self.data_ranges();
        let (colours, legend) = self.colours_and_legend();
        let frame = Frame::new(
            self.width_px,
            self.height_px,
            (x0, x1),
            (y0, y1),
            &self.title,
            legend_room(&legend),
        );
        let mut svg = frame.open(&self.x_label, &self.y_label);
        let _ = writeln!(
            svg,
            r#"<clipPath id="plot-area"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
            frame.left,
            frame.top,
            frame.right - frame.left,
            frame.bottom - frame.top
        );
        for b in &self.bands {
            band_svg(&mut svg, &frame, b);
        }
        for (s, color) in self.series.iter().zip(&colours) {
            series_svg(&mut svg, &frame, s, color);
        }
        legend_svg(&mut svg, &frame, &legend);
        svg.push_str("</svg>\n");
        svg
    }
}

/// A band inside the plot area's clip path: the polygon along `hi` and back along `lo`, or a
/// vertical bar with caps where it has a single point.
fn band_svg(svg: &mut String, frame: &Frame, b: &Band) {
    let pts: Vec<(f64, f64, f64)> = b
        .finite_points()
        .map(|&(x, lo, hi)| (frame.px(x), frame.py(lo), frame.py(hi)))
        .collect();
    let color = &b.color;
    let _ = writeln!(svg, r#"<g clip-path="url(#plot-area)">"#);
    match pts.as_slice() {
        [] => {}
        [(x, lo, hi)] => {
            let _ = writeln!(
                svg,
                r#"<path class="band" d="M{:.2},{hi:.2}H{:.2}M{x:.2},{hi:.2}V{lo:.2}M{:.2},{lo:.2}H{:.2}" stroke="{color}" stroke-width="2" fill="none"/>"#,
                x - 4.0,
                x + 4.0,
                x - 4.0,
                x + 4.0
            );
        }
        _ => {
            let upper = pts.iter().map(|(x, _, hi)| format!("{x:.2},{hi:.2}"));
            let lower = pts.iter().rev().map(|(x, lo, _)| format!("{x:.2},{lo:.2}"));
            let ring: Vec<String> = upper.chain(lower).collect();
            let _ = writeln!(
                svg,
                r#"<polygon class="band" points="{}" fill="{color}" fill-opacity="0.25" stroke="none"/>"#,
                ring.join(" ")
            );
        }
    }
    let _ = writeln!(svg, "</g>");
}

/// One series inside the plot area's clip path: its polyline and/or markers in `color`; a line
/// series of a single point is a marker (a polyline of one point draws nothing).
fn series_svg(svg: &mut String, frame: &Frame, s: &Series, color: &str) {
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|&(x, y)| (frame.px(x), frame.py(y)))
        .collect();
    let line = matches!(
        s.style,
        SeriesStyle::Line | SeriesStyle::DashedLine | SeriesStyle::LineAndMarkers
    );
    let markers =
        matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineAndMarkers) || pts.len() == 1;
    let _ = writeln!(svg, r#"<g clip-path="url(#plot-area)">"#);
    if line && pts.len() >= 2 {
        let dash = if s.style == SeriesStyle::DashedLine {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let path: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
        let _ = writeln!(
            svg,
            r#"<polyline fill="none" stroke="{color}" stroke-width="1.5"{dash} points="{}"/>"#,
            path.join(" ")
        );
    }
    if markers {
        let r = if pts.len() == 1 { 3.5 } else { 2.5 };
        for (x, y) in &pts {
            let _ = writeln!(
                svg,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r}" fill="{color}" fill-opacity="0.7"/>"#
            );
        }
    }
    let _ = writeln!(svg, "</g>");
}

/// A heat map: `values[j * nx + i]` is the value of the cell between x_edges[i..=i+1] and
/// y_edges[j..=j+1]. Non-finite values are drawn grey.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Label of the colour bar (with units).
    pub value_label: String,
    pub x_edges: Vec<f64>,
    pub y_edges: Vec<f64>,
    pub values: Vec<f64>,
    pub width_px: f64,
    pub height_px: f64,
}

impl HeatMap {
    /// Render as SVG; `Err` if the edges are not increasing or the value count is not nx·ny.
    pub fn to_svg(&self) -> Result<String> {
        let nx = self.x_edges.len().saturating_sub(1);
        let ny = self.y_edges.len().saturating_sub(1);
        let increasing =
            |e: &[f64]| e.windows(2).all(|w| w[1] > w[0]) && e.iter().all(|v| v.is_finite());
        if nx == 0 || ny == 0 || !increasing(&self.x_edges) || !increasing(&self.y_edges) {
            return Err(SandfishError::invalid(
                "heat_map.edges",
                format!(
                    "{} x edges, {} y edges",
                    self.x_edges.len(),
                    self.y_edges.len()
                ),
                "at least two finite, strictly increasing edges per axis",
            ));
        }
        if self.values.len() != nx * ny {
            return Err(SandfishError::invalid(
                "heat_map.values",
                self.values.len(),
                format!("nx * ny = {}", nx * ny),
            ));
        }
        let (vmin, vmax) = self.value_range();
        let bar_room = colour_bar_room((vmin, vmax));
        let frame = Frame::new(
            self.width_px - bar_room,
            self.height_px,
            (self.x_edges[0], self.x_edges[nx]),
            (self.y_edges[0], self.y_edges[ny]),
            &self.title,
            bar_room,
        );
        let mut svg = frame.open(&self.x_label, &self.y_label);
        for j in 0..ny {
            for i in 0..nx {
                let v = self.values[j * nx + i];
                let fill = if v.is_finite() {
                    viridis((v - vmin) / (vmax - vmin))
                } else {
                    "#bbbbbb".to_string()
                };
                let (xa, xb) = (frame.px(self.x_edges[i]), frame.px(self.x_edges[i + 1]));
                let (ya, yb) = (frame.py(self.y_edges[j + 1]), frame.py(self.y_edges[j]));
                let _ = writeln!(
                    svg,
                    r#"<rect x="{xa:.2}" y="{ya:.2}" width="{:.2}" height="{:.2}" fill="{fill}"/>"#,
                    xb - xa,
                    yb - ya
                );
            }
        }
        colour_bar(&mut svg, &frame, (vmin, vmax), &self.value_label);
        svg.push_str("</svg>\n");
        Ok(svg)
    }

    /// The range of the finite values (a unit range around a single value; 0–1 if none).
    fn value_range(&self) -> (f64, f64) {
        let (vmin, vmax) = self
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if vmin.is_finite() {
            if vmax > vmin {
                (vmin, vmax)
            } else {
                (vmin - 0.5, vmin + 0.5)
            }
        } else {
            (0.0, 1.0)
        }
    }
}

/// Font size of the colour bar's tick labels (px).
const BAR_TICK_PX: f64 = 10.0;

/// Width right of the plotting area that the colour bar needs: gap, bar, its widest measured
/// tick label and the rotated value label.
fn colour_bar_room((vmin, vmax): (f64, f64)) -> f64 {
    let ticks = nice_ticks(vmin, vmax, 5);
    let step = tick_step(&ticks);
    let widest = ticks
        .iter()
        .map(|t| text_width_px(&format_tick(*t, step), BAR_TICK_PX))
        .fold(0.0, f64::max);
    20.0 + 18.0 + widest + 8.0 + 16.0 + 4.0
}

/// The colour bar right of the plotting area with ticks over `(vmin, vmax)` and its label.
fn colour_bar(svg: &mut String, frame: &Frame, (vmin, vmax): (f64, f64), value_label: &str) {
    let bx = frame.right + 20.0;
    let steps = 50;
    let h = (frame.bottom - frame.top) / steps as f64;
    for k in 0..steps {
        let t = (k as f64 + 0.5) / steps as f64;
        let y = frame.bottom - (k as f64 + 1.0) * h;
        let _ = writeln!(
            svg,
            r#"<rect x="{bx:.2}" y="{y:.2}" width="14" height="{:.2}" fill="{}"/>"#,
            h + 0.5,
            viridis(t)
        );
    }
    let ticks = nice_ticks(vmin, vmax, 5);
    let step = tick_step(&ticks);
    let mut widest: f64 = 0.0;
    for t in ticks.iter().filter(|t| **t >= vmin && **t <= vmax) {
        let y = frame.bottom - (t - vmin) / (vmax - vmin) * (frame.bottom - frame.top);
        let label = format_tick(*t, step);
        widest = widest.max(text_width_px(&label, BAR_TICK_PX));
        let _ = writeln!(
            svg,
            r#"<text x="{:.2}" y="{:.2}" font-size="{BAR_TICK_PX}">{label}</text>"#,
            bx + 18.0,
            y + 3.0,
        );
    }
    let _ = writeln!(
        svg,
        r#"<text transform="translate({:.2},{:.2}) rotate(-90)" text-anchor="middle" font-size="12">{}</text>"#,
        bx + 18.0 + widest + 8.0 + 12.0,
        0.5 * (frame.top + frame.bottom),
        escape(value_label)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every opened element is closed: counts of `<tag` and `</tag>` / self-closing agree.
    fn assert_balanced(svg: &str) {
        assert!(svg.starts_with("<svg "));
        assert!(svg.trim_end().ends_with("</svg>"));
        // Each paired element contributes two '<' (open and close), a self-closing one one.
        let opens = svg.matches('<').count();
        assert_eq!(
            opens,
            2 * svg.matches("</").count() + svg.matches("/>").count()
        );
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    #[test]
    fn line_plot_is_well_formed_escaped_and_deterministic() {
        let plot = LinePlot::new("Profile <A & B>", "radial distance r (mm)", "height h (mm)")
            .with_series(Series::new(
                "points",
                vec![(0.0, 1.0), (1.0, 2.0), (f64::NAN, 3.0)],
                SeriesStyle::Markers,
            ))
            .with_series(
                Series::new("fit", vec![(0.0, 1.1), (1.0, 1.9)], SeriesStyle::DashedLine)
                    .with_color("black"),
            );
        let svg = plot.to_svg();
        assert_balanced(&svg);
        assert!(svg.contains("Profile &lt;A &amp; B&gt;"));
        assert_eq!(
            svg.matches("<circle").count(),
            2 + 1,
            "two data markers + one legend marker"
        );
        assert_eq!(svg, plot.to_svg());
    }

    #[test]
    fn heat_map_checks_shape_and_renders_every_cell() {
        let map = HeatMap {
            title: "p".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            value_label: "pressure (Pa)".into(),
            x_edges: vec![0.0, 1.0, 2.0, 3.0],
            y_edges: vec![0.0, 0.5, 1.0],
            values: vec![1.0, 2.0, 3.0, 4.0, f64::NAN, 6.0],
            width_px: 640.0,
            height_px: 480.0,
        };
        let svg = map.to_svg().unwrap();
        assert_balanced(&svg);
        assert_eq!(svg.matches("#bbbbbb").count(), 1, "the NaN cell is grey");
        let bad = HeatMap {
            values: vec![1.0; 5],
            ..map
        };
        assert!(bad.to_svg().is_err());
        assert_eq!(viridis(0.0), "#440154");
        assert_eq!(viridis(1.0), "#fde725");
    }
}
