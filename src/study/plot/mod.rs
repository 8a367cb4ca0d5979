//! Plots written as plain SVG text, with no plotting dependency: see [`svg`].

mod frame;
pub mod svg;
