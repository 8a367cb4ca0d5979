//! Measured text: the advance widths of DejaVu Sans, the first font the plots name (and the
//! widest of the usual sans-serif fallbacks, so a label measured here fits in the others too),
//! and the fitting of a title into a width by shrinking it and breaking it into lines.

/// Advance widths of DejaVu Sans for U+0020..=U+007E, in font units (2048 per em), read from
/// the font's `hmtx` table.
const ASCII_WIDTHS: [u16; 95] = [
    651, 821, 942, 1716, 1303, 1946, 1597, 563, 799, 799, 1024, 1716, 651, 739, 651, 690, 1303,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690, 690, 1716, 1716, 1716, 1087, 2048,
    1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604, 604, 1343, 1141, 1767, 1532, 1612, 1235,
    1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799, 690, 799, 1716, 1024, 1024,
    1255, 1300, 1126, 1300, 1260, 721, 1300, 1298, 569, 569, 1186, 569, 1995, 1298, 1253, 1300,
    1300, 842, 1067, 803, 1298, 1212, 1675, 1212, 1212, 1075, 1303, 690, 1303, 1716,
];

/// Widths of the other characters the plots' labels use (same units and source).
const OTHER_WIDTHS: [(char, u16); 38] = [
    ('°', 1024),
    ('±', 1716),
    ('–', 1024),
    ('—', 2048),
    ('×', 1716),
    ('α', 1350),
    ('β', 1307),
    ('γ', 1212),
    ('δ', 1253),
    ('ε', 1107),
    ('η', 1298),
    ('θ', 1253),
    ('λ', 1212),
    ('μ', 1303),
    ('µ', 1303),
    ('π', 1233),
    ('ρ', 1300),
    ('σ', 1298),
    ('τ', 1233),
    ('φ', 1351),
    ('χ', 1183),
    ('ψ', 1351),
    ('ω', 1715),
    ('Δ', 1401),
    ('Σ', 1294),
    ('Ω', 1565),
    ('≈', 1716),
    ('≤', 1716),
    ('≥', 1716),
    ('²', 821),
    ('³', 821),
    ('·', 651),
    ('′', 465),
    ('…', 2048),
    ('→', 1716),
    ('∞', 1706),
    ('√', 1305),
    ('∂', 1059),
];

/// Width assumed for a character outside both tables: an em, wider than any listed glyph but
/// the widest, so unknown text is over- rather than under-measured.
const UNKNOWN_WIDTH: u16 = 2048;

/// The font list written into every SVG: the measured font first.
pub const FONT_FAMILY: &str = "DejaVu Sans, Bitstream Vera Sans, Verdana, sans-serif";

/// Width of `text` in pixels at a font size of `font_px`.
pub fn text_width_px(text: &str, font_px: f64) -> f64 {
    let units: u32 = text
        .chars()
        .map(|c| {
            let code = c as u32;
            if (0x20..=0x7e).contains(&code) {
                u32::from(ASCII_WIDTHS[(code - 0x20) as usize])
            } else {
                OTHER_WIDTHS
                    .iter()
                    .find(|(ch, _)| *ch == c)
                    .map_or(u32::from(UNKNOWN_WIDTH), |(_, w)| u32::from(*w))
            }
        })
        .sum();
    f64::from(units) / 2048.0 * font_px
}

/// A title fitted into `max_width_px`: at `font_px` if it fits, else at the largest size down to
/// `min_px` that fits, else broken at spaces into lines at `min_px` (a word longer than the
/// width stays whole on its own line). Returns the font size and the lines.
pub fn fit_text(text: &str, font_px: f64, min_px: f64, max_width_px: f64) -> (f64, Vec<String>) {
    let full = text_width_px(text, font_px);
    if full <= max_width_px {
        return (font_px, vec![text.to_string()]);
    }
    let shrunk = font_px * max_width_px / full;
    if shrunk >= min_px {
        // Round down to a tenth of a pixel so the printed size still fits.
        return ((shrunk * 10.0).floor() / 10.0, vec![text.to_string()]);
    }
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if text_width_px(&format!("{line} {word}"), min_px) <= max_width_px => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    (min_px, lines)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_add_up_per_character() {
        // "Aa" = (1401 + 1255) / 2048 em.
        assert!((text_width_px("Aa", 2048.0) - 2656.0).abs() < 1e-9);
        assert_eq!(text_width_px("°", 2048.0), 1024.0);
        assert_eq!(text_width_px("漢", 2048.0), 2048.0);
    }

    #[test]
    fn long_text_shrinks_then_wraps() {
        let (size, lines) = fit_text("short", 15.0, 11.0, 600.0);
        assert_eq!((size, lines.len()), (15.0, 1));
        let long = "a title that is a little too wide for the canvas";
        let w = text_width_px(long, 15.0);
        let (size, lines) = fit_text(long, 15.0, 11.0, 0.9 * w);
        assert_eq!(lines.len(), 1);
        assert!(size < 15.0 && text_width_px(long, size) <= 0.9 * w);
        let (size, lines) = fit_text(long, 15.0, 11.0, 0.4 * w);
        assert_eq!(size, 11.0);
        assert!(lines.len() >= 2);
        assert!(lines.iter().all(|l| text_width_px(l, 11.0) <= 0.4 * w));
        assert_eq!(lines.join(" "), long);
    }
}
