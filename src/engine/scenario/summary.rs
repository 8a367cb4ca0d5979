//! The human-readable summary `sandfish check` and `sandfish run` print.

use super::Scenario;

impl Scenario {
    /// Human-readable summary for `sandfish check`.
    pub fn summary(&self) -> String {
        let dt = self.time_step_s;
        let o = self.output_steps();
        let every = |n: Option<u64>| match n {
            Some(n) => format!("every {n} steps ({:.6e} s)", n as f64 * dt),
            None => "off".to_string(),
        };
        let fixed = self.spheres.iter().filter(|s| s.fixed).count();
        let (r_min, r_max) = self
            .spheres
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), s| {
                (a.min(s.radius_m), b.max(s.radius_m))
            });
        let mut s = String::new();
        s.push_str(&format!("scenario: {}\n", self.file.name));
        s.push_str(&format!(
            "particles: {} ({} explicit, {} from factories, {} fixed), radius {:.4e}..{:.4e} m\n",
            self.spheres.len(),
            self.file.particles.len(),
            self.spheres.len() - self.file.particles.len(),
            fixed,
            r_min,
            r_max
        ));
        s.push_str(&format!(
            "materials: {}, interaction pairs: {}, walls: {}\n",
            self.materials.len(),
            self.pairs.len(),
            self.walls.len()
        ));
        s.push_str(&format!(
            "rolling resistance: {:?}, twisting resistance: {:?}\n",
            self.file.world.rolling_resistance, self.file.world.twisting_resistance
        ));
        s.push_str(&format!(
            "time step: {:.6e} s = {:.4} x Rayleigh ({:.6e} s)\n",
            dt,
            dt / self.rayleigh_time_step_s,
            self.rayleigh_time_step_s
        ));
        s.push_str(&format!(
            "run length: {} steps = {:.6e} s\n",
            self.steps,
            self.steps as f64 * dt
        ));
        s.push_str(&format!(
            "outputs: series.csv {}, VTK {}, checkpoint {}\n",
            every(o.series),
            every(o.vtk),
            every(o.checkpoint)
        ));
        s.push_str(&match self.outflow_z_min_m() {
            Some(z) => format!("outflow: particles below z = {z} m are removed and counted\n"),
            None => "outflow: none\n".to_string(),
        });
        s.push_str(&format!(
            "guards: overlap > {} x radius, non-finite state, particle outside the domain\n",
            self.file.guards.max_overlap_fraction
        ));
        s.push_str(&format!("scenario hash: {:016x}\n", self.hash));
        s
    }
}
