//! Hand-written SVG plots: [`LinePlot`] (lines and/or markers with axes, ticks, labels and a
//! legend — profiles, parity plots, time series) and [`HeatMap`] (a value on a rectilinear grid
//! with a colour bar — pressure maps, response surfaces).
//!
//! Output is deterministic text: the same data give the same bytes (coordinates are printed with
//! two decimals of a pixel). Labels are XML-escaped. Non-finite data points are skipped.

use super::frame::{Frame, escape, format_tick, nice_ticks, padded_range, tick_step, viridis};
use crate::{Result, SandfishError};
use std::fmt::Write;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A polyline through the points in order.
    Line,
    /// A dashed polyline (for fitted or reference lines).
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
    /// Axis limits; `None` fits the data (with 5 % margin, snapped to ticks).
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Canvas size in pixels.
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

    /// Render the plot as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).map(|p| p.0));
        let ys = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().filter(finite).map(|p| p.1));
        let (x0, x1) = self.x_range.unwrap_or_else(|| padded_range(xs));
        let (y0, y1) = self.y_range.unwrap_or_else(|| padded_range(ys));
        let frame = Frame::new(self.width_px, self.height_px, (x0, x1), (y0, y1));
        let mut svg = frame.open(&self.title, &self.x_label, &self.y_label);

        let _ = writeln!(
            svg,
            r#"<clipPath id="plot-area"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
            frame.left,
            frame.top,
            frame.right - frame.left,
            frame.bottom - frame.top
        );
        let mut legend = Vec::new();
        for (k, s) in self.series.iter().enumerate() {
            let color = s
                .color
                .clone()
                .unwrap_or_else(|| PALETTE[k % 10].to_string());
            series_svg(&mut svg, &frame, s, &color);
            if !s.label.is_empty() {
                legend.push((s.label.clone(), color, s.style));
            }
        }
        legend_svg(&mut svg, &frame, &legend);
        svg.push_str("</svg>\n");
        svg
    }
}

/// One series inside the plot area's clip path: its polyline and/or markers in `color`.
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
    let markers = matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineAndMarkers);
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
        for (x, y) in &pts {
            let _ = writeln!(
                svg,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="2.5" fill="{color}" fill-opacity="0.7"/>"#
            );
        }
    }
    let _ = writeln!(svg, "</g>");
}

/// The legend, top-right inside the plotting area: a sample of each labelled series' style.
fn legend_svg(svg: &mut String, frame: &Frame, legend: &[(String, String, SeriesStyle)]) {
    for (k, (label, color, style)) in legend.iter().enumerate() {
        let y = frame.top + 14.0 + 16.0 * k as f64;
        let x = frame.right - 170.0;
        let sample = match style {
            SeriesStyle::Markers => {
                format!(
                    r#"<circle cx="{:.2}" cy="{y:.2}" r="3" fill="{color}"/>"#,
                    x + 10.0
                )
            }
            SeriesStyle::DashedLine => format!(
                r#"<line x1="{x:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{color}" stroke-width="1.5" stroke-dasharray="6,4"/>"#,
                x + 20.0
            ),
            _ => format!(
                r#"<line x1="{x:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{color}" stroke-width="1.5"/>"#,
                x + 20.0
            ),
        };
        let _ = writeln!(
            svg,
            r#"{sample}<text x="{:.2}" y="{:.2}" font-size="11">{}</text>"#,
            x + 26.0,
            y + 4.0,
            escape(label)
        );
    }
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
        // Reserve room on the right for the colour bar.
        let bar_room = 80.0;
        let frame = Frame::new(
            self.width_px - bar_room,
            self.height_px,
            (self.x_edges[0], self.x_edges[nx]),
            (self.y_edges[0], self.y_edges[ny]),
        );
        let mut svg =
            frame.open_with_width(self.width_px, &self.title, &self.x_label, &self.y_label);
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
    for t in ticks.iter().filter(|t| **t >= vmin && **t <= vmax) {
        let y = frame.bottom - (t - vmin) / (vmax - vmin) * (frame.bottom - frame.top);
        let _ = writeln!(
            svg,
            r#"<text x="{:.2}" y="{:.2}" font-size="10">{}</text>"#,
            bx + 18.0,
            y + 3.0,
            format_tick(*t, step)
        );
    }
    let _ = writeln!(
        svg,
        r#"<text transform="translate({:.2},{:.2}) rotate(-90)" text-anchor="middle" font-size="12">{}</text>"#,
        bx + 70.0,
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
