//! Plots written as plain SVG text, with no plotting dependency: see [`svg`]. Text is measured
//! with the font's own widths (`text`), so titles, labels and legends are laid out to fit.

mod frame;
mod legend;
pub mod svg;
pub mod text;
