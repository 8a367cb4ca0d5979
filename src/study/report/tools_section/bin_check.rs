//! The bin-size check: the 40° wedge in a larger bin against the same seed in the preset's bin.

use std::fmt::Write as _;

use super::cells::pm;
use crate::study::experiments::study::ToolStudy;

/// The check's paragraph: the two resistances, their difference in combined standard errors
/// and whether it shows a wall effect; or why the larger-bin run stopped.
pub(super) fn larger_bin(md: &mut String, study: &ToolStudy) {
    let p = &study.preset;
    if let Some(Err(e)) = &study.larger_bin {
        let _ = writeln!(
            md,
            "### Bin size check\n\nThe 40° run in the {} × larger bin stopped: {e}. No wall-effect \
             check at this scale.\n",
            p.larger_bin_factor
        );
    }
    if let Some(Ok((run, bed))) = &study.larger_bin {
        let base = study
            .sweep
            .iter()
            .find(|s| s.label == "40")
            .and_then(|s| s.runs.first());
        if let Some(b) = base {
            let d = run.resistance.mean - b.resistance.mean;
            let se = (run.resistance.standard_error.powi(2) + b.resistance.standard_error.powi(2))
                .sqrt();
            let _ = writeln!(
                md,
                "### Bin size check\n\n40° wedge, seed {}: bin {:.0} × {:.0} mm: R = {} N (block SE); bin × {} \
                 ({:.0} × {:.0} mm, {} grains): R = {} N. Difference {:+.3} N = {:.1} combined SE; \
                 {}.\n",
                b.seed,
                p.bin.length_m * 1e3,
                p.bin.width_m * 1e3,
                pm(b.resistance.mean, b.resistance.standard_error, 3),
                p.larger_bin_factor,
                bed.length_m * 1e3,
                bed.width_m * 1e3,
                bed.positions.len(),
                pm(run.resistance.mean, run.resistance.standard_error, 3),
                d,
                d.abs() / se.max(1e-300),
                if d.abs() <= 2.0 * se {
                    "within 2 SE: no detectable wall effect"
                } else {
                    "beyond 2 SE: the bin is too small at this scale"
                }
            );
        }
    }
}
