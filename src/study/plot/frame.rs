//! The plotting area of an SVG plot: the pixel mapping, the axes with round ticks, the title
//! and labels, laid out from measured text (`text`) so that nothing is cut; the viridis colour
//! scale and XML escaping.

use super::text::{FONT_FAMILY, fit_text, text_width_px};
use std::fmt::Write;

/// Font sizes (px): title (largest), axis labels, tick labels.
const TITLE_PX: f64 = 15.0;
const LABEL_PX: f64 = 13.0;
const TICK_PX: f64 = 11.0;
/// Smallest size a title or label is shrunk to before it is broken into lines.
const MIN_TEXT_PX: f64 = 11.0;
/// Space right of the plotting area and below it (x ticks and x label) (px).
const RIGHT_PAD: f64 = 20.0;
const BOTTOM_PAD: f64 = 55.0;

/// Pixel mapping and axes of one plotting area.
pub(super) struct Frame {
    canvas_width: f64,
    height: f64,
    pub(super) left: f64,
    pub(super) right: f64,
    pub(super) top: f64,
    pub(super) bottom: f64,
    x: (f64, f64),
    y: (f64, f64),
    title_px: f64,
    title_lines: Vec<String>,
}

impl Frame {
    /// The layout of a `width` × `height` plot of the ranges `x`, `y` with `title`, on a canvas
    /// `side` px wider (room for a legend or colour bar right of the plotting area). The left
    /// margin fits the widest y tick label; the top fits the title, shrunk or broken into lines
    /// to fit the canvas width.
    pub(super) fn new(
        width: f64,
        height: f64,
        x: (f64, f64),
        y: (f64, f64),
        title: &str,
        side: f64,
    ) -> Self {
        let widen = |(a, b): (f64, f64)| if b > a { (a, b) } else { (a - 0.5, a + 0.5) };
        let (x, y) = (widen(x), widen(y));
        let canvas_width = width + side;
        let yt = nice_ticks(y.0, y.1, 6);
        let ystep = tick_step(&yt);
        let widest_tick = yt
            .iter()
            .map(|t| text_width_px(&format_tick(*t, ystep), TICK_PX))
            .fold(0.0, f64::max);
        let (title_px, title_lines) = fit_text(title, TITLE_PX, MIN_TEXT_PX, canvas_width - 20.0);
        let title_height = title_lines.len() as f64 * 1.25 * title_px;
        Frame {
            canvas_width,
            height,
            // y label band (≈ 26 px) + gap + tick labels + gap to the axis.
            left: (36.0 + widest_tick).max(50.0),
            right: width - RIGHT_PAD,
            top: 12.0 + title_height + 10.0,
            bottom: height - BOTTOM_PAD,
            x,
            y,
            title_px,
            title_lines,
        }
    }

    pub(super) fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * (self.right - self.left)
    }

    pub(super) fn py(&self, y: f64) -> f64 {
        self.bottom - (y - self.y.0) / (self.y.1 - self.y.0) * (self.bottom - self.top)
    }

    /// SVG header, title, ticks with grid lines, the axis box and axis labels.
    pub(super) fn open(&self, x_label: &str, y_label: &str) -> String {
        let mut s = String::new();
        let (w, h) = (self.canvas_width, self.height);
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="{FONT_FAMILY}">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        for (k, line) in self.title_lines.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text class="title" x="{:.2}" y="{:.2}" text-anchor="middle" font-size="{}">{}</text>"#,
                0.5 * w,
                12.0 + self.title_px * (1.0 + 1.25 * k as f64),
                self.title_px,
                escape(line)
            );
        }
        self.ticks(&mut s);
        let _ = writeln!(
            s,
            r#"<rect class="plot-area" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="black"/>"#,
            self.left,
            self.top,
            self.right - self.left,
            self.bottom - self.top
        );
        let (x_px, _) = fit_text(x_label, LABEL_PX, 1.0, w - 20.0);
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="{x_px}">{}</text>"#,
            0.5 * (self.left + self.right),
            self.height - 14.0,
            escape(x_label)
        );
        let (y_px, _) = fit_text(y_label, LABEL_PX, 1.0, self.bottom - self.top + 40.0);
        let _ = writeln!(
            s,
            r#"<text transform="translate(18,{:.2}) rotate(-90)" text-anchor="middle" font-size="{y_px}">{}</text>"#,
            0.5 * (self.top + self.bottom),
            escape(y_label)
        );
        s
    }

    /// Grid lines and tick labels of both axes.
    fn ticks(&self, s: &mut String) {
        let xt = nice_ticks(self.x.0, self.x.1, 6);
        let xstep = tick_step(&xt);
        for t in xt.iter().filter(|t| **t >= self.x.0 && **t <= self.x.1) {
            let x = self.px(*t);
            let _ = writeln!(
                s,
                r##"<line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="#e5e5e5"/><text x="{x:.2}" y="{:.2}" text-anchor="middle" font-size="{TICK_PX}">{}</text>"##,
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
                r##"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#e5e5e5"/><text x="{:.2}" y="{:.2}" text-anchor="end" font-size="{TICK_PX}">{}</text>"##,
                self.left,
                self.right,
                self.left - 6.0,
                y + 4.0,
                format_tick(*t, ystep)
            );
        }
    }
}

/// Data range widened by 5 % on each side; (0, 1) for no data.
pub(super) fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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
pub(super) fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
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

pub(super) fn tick_step(ticks: &[f64]) -> f64 {
    if ticks.len() >= 2 {
        ticks[1] - ticks[0]
    } else {
        1.0
    }
}

/// Tick label with just enough decimals for the step; scientific for very large/small values.
pub(super) fn format_tick(v: f64, step: f64) -> String {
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
pub(super) fn viridis(t: f64) -> String {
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
pub(super) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
