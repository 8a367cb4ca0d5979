//! Measurements on simulation output, independent of the engine that produced it.

pub mod repose_angle;
pub mod window_stats;
