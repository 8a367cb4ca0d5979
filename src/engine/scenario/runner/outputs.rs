//! The VTK snapshots and `summary.md` of a run, each written atomically.

use std::path::Path;

use super::RunOutcome;
use crate::Result;
use crate::engine::io::write_atomically;
use crate::engine::record::vtk::{DataArray, particles_vtk, write_vtk};
use crate::engine::scenario::Scenario;
use crate::engine::world::World;

/// Writes `particles_NNNNNN.vtk` (NNNNNN = `index`): positions, radii, ids, velocities, forces.
pub(super) fn write_snapshot(out: &Path, world: &World, index: u64) -> Result<()> {
    let p = world.particles();
    let ids: Vec<f64> = p.id.iter().map(|&i| f64::from(i)).collect();
    let text = particles_vtk(
        &format!(
            "sandfish step {} t = {} s",
            world.step_count(),
            world.time()
        ),
        &p.position,
        &p.radius,
        &[
            DataArray::Scalars("id", &ids),
            DataArray::Vectors("velocity_m_s", &p.velocity),
            DataArray::Vectors("force_n", &p.force),
        ],
    )?;
    write_vtk(&out.join(format!("particles_{index:06}.vtk")), &text)
}

/// Writes `summary.md`: the scenario summary, how far the run got and why it stopped.
pub(super) fn write_summary(
    out: &Path,
    scenario: &Scenario,
    outcome: &RunOutcome,
    stop: &str,
) -> Result<()> {
    let text = format!(
        "# Run of scenario `{}`\n\n{}\n- final step: {} (t = {} s)\n- steps in this invocation: {}\n\
         - particles removed by the outflow boundary: {}\n- stopped: {stop}\n",
        scenario.file().name,
        scenario
            .summary()
            .lines()
            .map(|l| format!("- {l}\n"))
            .collect::<String>(),
        outcome.final_step,
        outcome.time_s,
        outcome.steps_taken,
        outcome.removed_by_outflow.len(),
    );
    write_atomically(&out.join("summary.md"), text.as_bytes())
}
