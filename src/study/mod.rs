//! The paper's study, built on [`crate::engine`] only.
//!
//! - [`experiments`]: the lifting-cylinder repose test, the soil bin and the tools moving through
//!   it (wedge sweep, serrated wedges, swing).
//! - [`repose_design`]: the paper's 46 calibration runs through the repose test, and the paper's
//!   analysis re-done on their angles.
//! - [`calibration`]: Plackett–Burman, steepest ascent, Box–Behnken, response surface, ANOVA.
//! - [`analysis`]: the angle-of-repose fit (for piles from any engine), window statistics.
//! - [`theory`]: closed-form soil calculators (eqs 3–4, texture) and the wedge force balance.
//! - [`paper`]: typed loader for the tables in `paper_data/`.
//! - [`report`], [`plot`]: the reproduction report and its SVG plots.

pub mod analysis;
pub mod calibration;
pub mod experiments;
pub mod paper;
pub mod plot;
pub mod report;
pub mod repose_design;
pub mod theory;
