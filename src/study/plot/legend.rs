//! The legend of a line plot: a framed box right of the plotting area (outside the data), one
//! row per labelled series or band with a sample of its style, as wide as its widest measured
//! label.

use super::frame::{Frame, escape};
use super::text::text_width_px;
use std::fmt::Write;

/// Font size of the legend labels (px), row height, padding and the sample's width.
const LEGEND_PX: f64 = 11.0;
const ROW: f64 = 16.0;
const PAD: f64 = 8.0;
const SAMPLE: f64 = 22.0;
/// Gap between the plotting area and the legend box (px).
const GAP: f64 = 12.0;

/// How a legend row shows its entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Sample {
    Line,
    DashedLine,
    Marker,
    LineAndMarker,
    Band,
}

/// One legend row.
pub(super) struct Entry {
    pub(super) label: String,
    pub(super) color: String,
    pub(super) sample: Sample,
}

/// Canvas width the legend needs right of the plotting area (px); 0 without entries.
pub(super) fn legend_room(entries: &[Entry]) -> f64 {
    if entries.is_empty() {
        return 0.0;
    }
    GAP + box_width(entries)
}

fn box_width(entries: &[Entry]) -> f64 {
    let widest = entries
        .iter()
        .map(|e| text_width_px(&e.label, LEGEND_PX))
        .fold(0.0, f64::max);
    // 5 % over the measured width: renderers' hinting at 11 px widens some glyphs.
    2.0 * PAD + SAMPLE + 6.0 + 1.05 * widest
}

/// The legend box at the top right of `frame`, outside its plotting area.
pub(super) fn legend_svg(svg: &mut String, frame: &Frame, entries: &[Entry]) {
    if entries.is_empty() {
        return;
    }
    let x0 = frame.right + GAP;
    let y0 = frame.top;
    let _ = writeln!(
        svg,
        r##"<rect class="legend" x="{x0:.2}" y="{y0:.2}" width="{:.2}" height="{:.2}" fill="white" stroke="#999999"/>"##,
        box_width(entries),
        2.0 * PAD + ROW * entries.len() as f64 - 4.0
    );
    for (k, e) in entries.iter().enumerate() {
        let y = y0 + PAD + 6.0 + ROW * k as f64;
        let (x, color) = (x0 + PAD, &e.color);
        let line = |dash: &str| {
            format!(
                r#"<line x1="{x:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{color}" stroke-width="1.5"{dash}/>"#,
                x + SAMPLE
            )
        };
        let marker = format!(
            r#"<circle cx="{:.2}" cy="{y:.2}" r="3" fill="{color}"/>"#,
            x + 0.5 * SAMPLE
        );
        let sample = match e.sample {
            Sample::Line => line(""),
            Sample::DashedLine => line(r#" stroke-dasharray="6,4""#),
            Sample::Marker => marker,
            Sample::LineAndMarker => format!("{}{marker}", line("")),
            Sample::Band => format!(
                r#"<rect x="{x:.2}" y="{:.2}" width="{SAMPLE}" height="10" fill="{color}" fill-opacity="0.25"/>"#,
                y - 5.0
            ),
        };
        let _ = writeln!(
            svg,
            r#"{sample}<text x="{:.2}" y="{:.2}" font-size="{LEGEND_PX}">{}</text>"#,
            x + SAMPLE + 6.0,
            y + 4.0,
            escape(&e.label)
        );
    }
}
