//! Design of experiments and response surfaces for the angle-of-repose calibration (paper §3.2.2),
//! done in the open instead of in Design-Expert 12.
//!
//! The calibration chain of the paper, one file per step:
//! - [`plackett_burman`]: 12-run screening design, main effects, sums of squares, contributions.
//! - [`steepest_ascent`]: the climbing path along the signs of the significant effects.
//! - [`box_behnken`]: the three-level design for the four retained factors, coded/actual units.
//! - [`response_surface`]: full quadratic least-squares fit (QR via `faer`) and prediction.
//! - [`anova`]: R², adjusted and predicted R², C.V., adequate precision, model F, lack of fit,
//!   per-term tests.
//! - [`inverse`]: parameter sets whose predicted response meets a target, ranked by desirability.
//! - [`paper_chain`]: the chain applied to the paper's Tables 5–9 and eq. (5).
//! - [`text`]: plain-text tables for the CLI and the snapshot tests.
//! - [`rsm_file`]: the `sandfish rsm fit FILE.csv` analysis of any CSV design.
//!
//! The derivations are in `docs/calibration-statistics.md`.

pub mod anova;
pub mod box_behnken;
pub mod inverse;
pub mod paper_chain;
pub mod plackett_burman;
pub mod response_surface;
pub mod rsm_file;
pub mod steepest_ascent;
pub mod text;
