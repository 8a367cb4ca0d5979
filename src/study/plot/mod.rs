//! Plots written as plain SVG text, with no plotting dependency: see [`svg`].

pub mod svg;
