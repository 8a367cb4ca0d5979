//! Hand-written SVG plots: [`LinePlot`] (lines and/or markers with axes, ticks, labels and a
//! legend — profiles, parity plots, time series) and [`HeatMap`] (a value on a rectilinear grid
//! with a colour bar — pressure maps, response surfaces).
//!
//! Output is deterministic text: the same data give the same bytes (coordinates are printed with
//! two decimals of a pixel). Labels are XML-escaped. Non-finite data points are skipped.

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

/// Margins of the plotting area (px): left, right, top, bottom.
const MARGIN: (f64, f64, f64, f64) = (70.0, 20.0, 40.0, 55.0);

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
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(finite)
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
            if !s.label.is_empty() {
                legend.push((s.label.clone(), color, s.style));
            }
        }
        // Legend: top-right inside the plotting area.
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
        svg.push_str("</svg>\n");
        svg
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
        let (vmin, vmax) = self
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let (vmin, vmax) = if vmin.is_finite() {
            if vmax > vmin {
                (vmin, vmax)
            } else {
                (vmin - 0.5, vmin + 0.5)
            }
        } else {
            (0.0, 1.0)
        };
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
        // Colour bar with ticks.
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
            escape(&self.value_label)
        );
        svg.push_str("</svg>\n");
        Ok(svg)
    }
}

/// Pixel mapping and axes of one plotting area.
struct Frame {
    width: f64,
    height: f64,
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame {
    fn new(width: f64, height: f64, x: (f64, f64), y: (f64, f64)) -> Self {
        let widen = |(a, b): (f64, f64)| if b > a { (a, b) } else { (a - 0.5, a + 0.5) };
        Frame {
            width,
            height,
            left: MARGIN.0,
            right: width - MARGIN.1,
            top: MARGIN.2,
            bottom: height - MARGIN.3,
            x: widen(x),
            y: widen(y),
        }
    }

    fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left)
    }

    fn py(&self, y: f64) -> f64 {
        self.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * (self.bottom - self.top)
    }

    fn open(&self, title: &str, x_label: &str, y_label: &str) -> String {
        self.open_with_width(self.width, title, x_label, y_label)
    }

    /// SVG header, title, axis box, ticks with grid lines, and axis labels.
    fn open_with_width(
        &self,
        canvas_width: f64,
        title: &str,
        x_label: &str,
        y_label: &str,
    ) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{canvas_width:.0}" height="{:.0}" viewBox="0 0 {canvas_width:.0} {:.0}" font-family="sans-serif">"#,
            self.height, self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
            0.5 * (self.left + self.right),
            escape(title)
        );
        let xt = nice_ticks(self.x.0, self.x.1, 6);
        let xstep = tick_step(&xt);
        for t in xt.iter().filter(|t| **t >= self.x.0 && **t <= self.x.1) {
            let x = self.px(*t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="#e5e5e5"/><text x="{x:.2}" y="{:.2}" text-anchor="middle" font-size="11">{}</text>"##,
                self.top,
                self.bottom,
                self.bottom + 16.0,
                format_tick(*t, xstep)
            );
        }
        let yt = nice_ticks(self.y.0, self.y.1, 6);
        let ystep = tick_step(&yt);
        for t in yt.iter().filter(|t| **t >= self.y.0 && **t <= self.y.1) {
            let y = self.py(*t);
            let _ = writeln!(
                s,
                r##"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#e5e5e5"/><text x="{:.2}" y="{:.2}" text-anchor="end" font-size="11">{}</text>"##,
                self.left,
                self.right,
                self.left - 6.0,
                y + 4.0,
                format_tick(*t, ystep)
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="black"/>"#,
            self.left,
            self.top,
            self.right - self.left,
            self.bottom - self.top
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="13">{}</text>"#,
            0.5 * (self.left + self.right),
            self.height - 14.0,
            escape(x_label)
        );
        let _ = writeln!(
            s,
            r#"<text transform="translate(18,{:.2}) rotate(-90)" text-anchor="middle" font-size="13">{}</text>"#,
            0.5 * (self.top + self.bottom),
            escape(y_label)
        );
        s
    }
}

/// Data range widened by 5 % on each side; (0, 1) for no data.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5_f64.max(0.05 * lo.abs())
    };
    (lo - pad, hi + pad)
}

/// "Nice" tick positions covering [lo, hi]: a step of 1, 2 or 5 × 10ⁿ chosen so that about
/// `target` ticks fall in the range (Heckbert, "Nice numbers for graph labels", Graphics Gems 1990).
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || target == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / target as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn tick_step(ticks: &[f64]) -> f64 {
    if ticks.len() >= 2 {
        ticks[1] - ticks[0]
    } else {
        1.0
    }
}

/// Tick label with just enough decimals for the step; scientific for very large/small values.
fn format_tick(v: f64, step: f64) -> String {
    let v = if v.abs() < 1e-12 * step.abs().max(1e-300) {
        0.0
    } else {
        v
    };
    if step.abs() < 1e-3 || v.abs() >= 1e6 {
        return format!("{v:.2e}");
    }
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// Viridis colour map, linear interpolation between 5 anchor colours, t clamped to [0, 1].
fn viridis(t: f64) -> String {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let i = (x.floor() as usize).min(3);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// Escape the five XML special characters.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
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
    fn nice_ticks_are_round_and_cover_range() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        let t = nice_ticks(-0.013, 0.047, 6);
        assert_eq!(t.len(), 6); // step 0.01: -0.01 .. 0.04
        assert!((t[1] - t[0] - 0.01).abs() < 1e-15);
        assert!(nice_ticks(1.0, 1.0, 5).is_empty());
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
