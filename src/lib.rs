//! # sandfish
//!
//! A validated, deliberately serial, double-precision discrete element method (DEM) reference
//! implementation that reproduces the EDEM study of a sandfish-inspired bionic desorption
//! mechanism: soil tests, calibration by angle of repose, a swinging sandfish body and wedges
//! pushed through sandy loam.
//!
//! Two layers, imports one way:
//! - [`engine`]: a general DEM code that knows nothing of the paper: particles, neighbour search,
//!   contact laws, materials, walls and meshes, the world and its step, scenario files, records.
//! - [`study`]: the paper built on the engine: its experiments, calibration, analysis, closed-form
//!   theory, typed paper tables, the report and plots.
//!
//! `tests/architecture.rs` fails if a file under `src/engine/` names the study layer. Every model
//! is derived in `docs/`, which names the function and the test for it.

pub mod engine;
pub mod study;

pub use engine::error::{Result, SandfishError};
