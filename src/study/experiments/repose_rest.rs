//! When the pile is at rest after the lift: the measures the rest criterion can compare
//! (docs/repose.md, "Phases and criteria", and finding 14 for what each misses).
//!
//! The speeds are mass-weighted averages or a maximum over the World's spheres; the steady shape
//! is the measured angle itself, compared over a window of checks. Tests: the unit tests below
//! (closed forms of the speeds, the window's rules) and `tests/experiment_scenarios.rs` (the
//! file keys).

use std::collections::VecDeque;

use crate::engine::world::World;

/// Which quantity the rest criterion after the lift watches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestMeasure {
    /// √(2E_k/M) with translational and rotational energy, [`rms_speed`], below the rest
    /// threshold (default; the measure of every run recorded without a `rest_measure` key).
    #[default]
    KineticEnergy,
    /// √(Σ m|v|²/M), translation only, [`rms_translational_speed`], below the threshold: the
    /// pile's shape changes only where grains move, so a grain spinning in place (a single grain
    /// twisting on the plate) does not hold the criterion up. An average over every grain: a
    /// local slide of a few grains can be below it (finding 14).
    Translational,
    /// max |v_i|, the fastest grain's translational speed, [`fastest_grain_speed`], below the
    /// threshold: no grain slides or rolls faster, and spins in place do not count. One rattler
    /// rolling over the surface holds it up.
    FastestGrain,
    /// The measured pile itself, [`SteadyShape`]: over a window of checks every sector's angle
    /// (or the absence of its flank) and the pile top do not change by more than the
    /// tolerances, and the rms translational speed is below the threshold (so a column just
    /// freed by the tube, whose shape has not yet begun to change, is not taken for a pile).
    SteadyAngle,
}

impl RestMeasure {
    /// The speed (m/s) the measure compares with the rest threshold: for
    /// [`RestMeasure::SteadyAngle`] the rms translational speed, its condition beside the shape.
    pub fn speed(self, world: &World) -> f64 {
        match self {
            Self::KineticEnergy => rms_speed(world),
            Self::Translational | Self::SteadyAngle => rms_translational_speed(world),
            Self::FastestGrain => fastest_grain_speed(world),
        }
    }

    /// Whether the measure also needs the pile's shape to hold ([`SteadyShape`]).
    pub fn watches_shape(self) -> bool {
        self == Self::SteadyAngle
    }

    /// The measure's name as a scenario file spells it (`[criteria] rest_measure`).
    pub fn file_name(self) -> &'static str {
        match self {
            Self::KineticEnergy => "kinetic_energy",
            Self::Translational => "translational",
            Self::FastestGrain => "fastest_grain",
            Self::SteadyAngle => "steady_angle",
        }
    }
}

/// The number of checks a steady-shape window of `window_s` holds at one check every
/// `interval_s`: one more than the intervals it spans, rounded up so that the window is never
/// shorter than asked (a relative 1e-9 absorbs the rounding of the quotient, so 0.05 s at
/// 0.005 s is 11 checks, not 12).
pub fn steady_window_checks(window_s: f64, interval_s: f64) -> usize {
    (window_s / interval_s * (1.0 - 1e-9)).ceil() as usize + 1
}

/// rms particle speed √(2E_k/M) (m/s), translational and rotational energy together.
pub fn rms_speed(world: &World) -> f64 {
    speed_of_energy(world, world.particles().kinetic_energy())
}

/// rms translational speed √(Σ m|v|²/M) (m/s): [`rms_speed`] without the spins.
pub fn rms_translational_speed(world: &World) -> f64 {
    speed_of_energy(world, world.particles().translational_kinetic_energy())
}

/// The largest translational speed max |v_i| of any grain (m/s; 0 for an empty World).
pub fn fastest_grain_speed(world: &World) -> f64 {
    world
        .particles()
        .velocity
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max)
}

/// √(2E/M) over the World's total mass M (0 for an empty World).
fn speed_of_energy(world: &World, energy_j: f64) -> f64 {
    let mass: f64 = world.particles().mass.iter().sum();
    if mass <= 0.0 {
        return 0.0;
    }
    (2.0 * energy_j / mass).sqrt()
}

/// The pile at one check: each sector's angle (`None`: that sector has no measurable flank;
/// [`sector_angles_deg`](crate::study::analysis::repose_angle::sector_angles_deg)) and its top (m).
#[derive(Debug, Clone, PartialEq)]
pub struct PileShape {
    pub sector_angles_deg: Vec<Option<f64>>,
    pub top_m: f64,
}

/// The last `checks` pile shapes. Steady when the window is full, the top's range is at most
/// `height_tolerance_m`, the same sectors have a flank at every check, and each of those
/// sectors' angles ranges over at most `angle_tolerance_deg`. A sector whose flank comes or
/// goes within the window is a pile still changing; a column without any flank can be steady.
/// A non-finite top or angle (a state that blew up) is never steady. The tolerance is a range
/// over the window, so it bounds a steady drift at tolerance / window (0.1° over 0.05 s:
/// 2°/s); a slower creep passes.
#[derive(Debug, Clone)]
pub struct SteadyShape {
    window: VecDeque<PileShape>,
    checks: usize,
    angle_tolerance_deg: f64,
    height_tolerance_m: f64,
}

impl SteadyShape {
    /// A window of `checks` (≥ 2) shapes.
    pub fn new(checks: usize, angle_tolerance_deg: f64, height_tolerance_m: f64) -> Self {
        let checks = checks.max(2);
        SteadyShape {
            window: VecDeque::with_capacity(checks),
            checks,
            angle_tolerance_deg,
            height_tolerance_m,
        }
    }

    /// Adds the newest shape (dropping the oldest beyond the window); whether the pile has held
    /// its shape over the whole window.
    pub fn push(&mut self, shape: PileShape) -> bool {
        if self.window.len() == self.checks {
            self.window.pop_front();
        }
        self.window.push_back(shape);
        if self.window.len() < self.checks {
            return false;
        }
        let finite = |s: &PileShape| {
            s.top_m.is_finite() && s.sector_angles_deg.iter().flatten().all(|a| a.is_finite())
        };
        if !self.window.iter().all(finite) {
            return false;
        }
        let range = |values: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            hi - lo
        };
        if range(&mut self.window.iter().map(|s| s.top_m)) > self.height_tolerance_m {
            return false;
        }
        let newest = &self.window[self.checks - 1].sector_angles_deg;
        let same_flanks = self.window.iter().all(|s| {
            s.sector_angles_deg.len() == newest.len()
                && s.sector_angles_deg
                    .iter()
                    .zip(newest)
                    .all(|(a, b)| a.is_some() == b.is_some())
        });
        same_flanks
            && (0..newest.len()).all(|k| {
                range(&mut self.window.iter().filter_map(|s| s.sector_angles_deg[k])).max(0.0)
                    <= self.angle_tolerance_deg
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::scenario::Scenario;

    /// Two free spheres of equal mass m, far apart: one at rest, one moving at v and spinning at
    /// ω about z. √(2E_k/M) = √((m v² + I ω²)/(2m)), √(Σ m|v|²/M) = v/√2 (I = ⅖ m R²) and the
    /// fastest grain moves at v.
    #[test]
    fn the_translational_measure_leaves_out_the_spin() {
        let (r, v, omega): (f64, f64, f64) = (0.001, 0.004, 30.0);
        let world = Scenario::from_toml_str(&format!(
            r#"
name = "two spheres"
[world]
gravity_m_s2 = [0.0, 0.0, 0.0]
domain_min_m = [-0.01, -0.01, -0.01]
domain_max_m = [0.02, 0.01, 0.01]
[time_step]
seconds = 1.0e-6
[run]
steps = 1
[[materials]]
name = "soil"
shear_modulus_pa = 20.0e6
poisson_ratio = 0.4
density_kg_m3 = 2100.0
[[interactions]]
materials = ["soil", "soil"]
restitution = 0.5
static_friction = 0.5
rolling_friction = 0.0
[[particles]]
material = "soil"
radius_m = {r:?}
position_m = [0.0, 0.0, 0.0]
[[particles]]
material = "soil"
radius_m = {r:?}
position_m = [0.01, 0.0, 0.0]
velocity_m_s = [{v:?}, 0.0, 0.0]
angular_velocity_rad_s = [0.0, 0.0, {omega:?}]
"#
        ))
        .unwrap()
        .build_world()
        .unwrap();
        let spin_speed_sq = 0.4 * r * r * omega * omega;
        let both = ((v * v + spin_speed_sq) / 2.0).sqrt();
        // Sums of four products: a few ulps.
        approx::assert_relative_eq!(rms_speed(&world), both, max_relative = 1e-14);
        approx::assert_relative_eq!(
            RestMeasure::Translational.speed(&world),
            v / 2f64.sqrt(),
            max_relative = 1e-14
        );
        assert_eq!(RestMeasure::KineticEnergy.speed(&world), rms_speed(&world));
        // The fastest grain moves at v (a norm of one component: exact).
        assert_eq!(RestMeasure::FastestGrain.speed(&world), v);
        // The steady angle's speed condition is the translational one.
        assert_eq!(
            RestMeasure::SteadyAngle.speed(&world),
            RestMeasure::Translational.speed(&world)
        );
        assert!(RestMeasure::SteadyAngle.watches_shape());
        assert!(!RestMeasure::Translational.watches_shape());
    }

    #[test]
    fn the_window_holds_one_check_more_than_the_intervals_it_spans() {
        // The presets' default: 0.05 s at 0.005 s checks.
        assert_eq!(steady_window_checks(0.05, 0.005), 11);
        assert_eq!(steady_window_checks(0.005, 0.005), 2);
        assert_eq!(steady_window_checks(0.1, 0.01), 11);
        // Not a multiple: rounded up, so the window spans at least what was asked.
        assert_eq!(steady_window_checks(0.007, 0.005), 3);
        assert_eq!(steady_window_checks(0.0051, 0.005), 3);
    }

    /// A two-sector pile: both flanks at `angle_deg`, or none.
    fn shape(angle_deg: Option<f64>, top_m: f64) -> PileShape {
        PileShape {
            sector_angles_deg: vec![angle_deg, angle_deg],
            top_m,
        }
    }

    #[test]
    fn a_shape_is_steady_only_over_a_full_window_within_both_tolerances() {
        let mut s = SteadyShape::new(3, 0.1, 1e-4);
        // Not before the window is full.
        assert!(!s.push(shape(Some(40.0), 0.04)));
        assert!(!s.push(shape(Some(40.05), 0.04)));
        assert!(s.push(shape(Some(40.08), 0.04)));
        // The oldest (40.0) leaves; 40.05..40.25 spans 0.2° > 0.1°.
        assert!(!s.push(shape(Some(40.25), 0.04)));
        assert!(!s.push(shape(Some(40.25), 0.04)));
        assert!(s.push(shape(Some(40.25), 0.04)));
        // The top drops by 2e-4 m (a grain rolls off the top): not steady until it leaves.
        assert!(!s.push(shape(Some(40.25), 0.0398)));
        assert!(!s.push(shape(Some(40.25), 0.0398)));
        assert!(s.push(shape(Some(40.25), 0.0398)));
    }

    #[test]
    fn every_check_of_the_window_counts_not_only_its_ends() {
        let mut s = SteadyShape::new(3, 0.1, 1e-4);
        // Out and back: the ends agree, the middle check is 0.3° away.
        assert!(!s.push(shape(Some(40.0), 0.04)));
        assert!(!s.push(shape(Some(40.3), 0.04)));
        assert!(!s.push(shape(Some(40.0), 0.04)));
        // A range of exactly the tolerance is steady (binary fractions, so no rounding).
        let mut s = SteadyShape::new(2, 0.125, 1e-4);
        assert!(!s.push(shape(Some(40.0), 0.04)));
        assert!(s.push(shape(Some(40.125), 0.04)));
        assert!(!s.push(shape(Some(40.25 + 0.001), 0.04)));
        // Only sector 1 moves: not steady.
        let two = |a0: f64, a1: f64| PileShape {
            sector_angles_deg: vec![Some(a0), Some(a1)],
            top_m: 0.04,
        };
        let mut s = SteadyShape::new(2, 0.1, 1e-4);
        assert!(!s.push(two(40.0, 35.0)));
        assert!(!s.push(two(40.0, 35.5)));
        assert!(s.push(two(40.0, 35.5)));
        // A non-finite angle or top is never steady.
        let mut s = SteadyShape::new(2, 0.1, 1e-4);
        assert!(!s.push(two(40.0, f64::NAN)));
        assert!(!s.push(two(40.0, f64::NAN)));
        assert!(!s.push(shape(None, f64::NAN)));
        assert!(!s.push(shape(None, f64::NAN)));
    }

    #[test]
    fn a_flank_that_comes_goes_or_moves_in_one_sector_is_not_steady() {
        let mut s = SteadyShape::new(2, 0.1, 1e-4);
        // A column without a flank holds.
        assert!(!s.push(shape(None, 0.045)));
        assert!(s.push(shape(None, 0.045)));
        // A flank appears in sector 0 only: the window mixes a column and a pile.
        let only_first = |a0: f64| PileShape {
            sector_angles_deg: vec![Some(a0), None],
            top_m: 0.045,
        };
        assert!(!s.push(only_first(60.0)));
        assert!(s.push(only_first(60.0)));
        // And in sector 1 too.
        assert!(!s.push(shape(Some(60.0), 0.045)));
        assert!(s.push(shape(Some(60.0), 0.045)));
        // Standing in part: sector 1 without a flank while sector 0 slides from 60° to 55°.
        let part = |a0: f64| PileShape {
            sector_angles_deg: vec![Some(a0), None],
            top_m: 0.045,
        };
        assert!(!s.push(part(60.0)));
        assert!(!s.push(part(55.0)));
        assert!(s.push(part(55.0)));
    }
}
