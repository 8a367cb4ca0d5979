//! Angle of repose of a pile given as spheres (x, y, z, radius in metres) on a floor z = z₀.
//! Algorithm and its choices: `docs/repose.md`, section "Measuring the angle".
//!
//! 1. **Axis**: given, or the centroid of the pile's footprint — the particles within one
//!    largest radius of the floor (bottom of the sphere at z − r − z₀ ≤ r_max), weighted by r²
//!    (their footprint area).
//! 2. **Surface map**: the floor is tiled with square columns of edge w (default: the largest
//!    diameter); in each column the particle with the highest top z + r is a surface point,
//!    at its own radial distance ρ from the axis and height h = z + r − z₀. Equal-area columns
//!    give every part of the slope the same sampling statistics, so the roughness of the
//!    surface shifts the profile up or down but does not tilt it.
//! 3. **Slope region**: 0.2·H ≤ h ≤ 0.8·H, where H is the pile height (highest top), leaving
//!    out the rounded top cap and the toe with its run-away particles. The band is first applied
//!    to the points' heights, then (step 4) turned into a radial range by the first fit, so the
//!    final fit selects on ρ and is free of truncation bias.
//! 4. **Fit per sector** (twice, see step 3): the points are split into S azimuth sectors (default 8; sector *s*
//!    centred on the azimuth 360°·s/S from +x); in each, h = a + b·ρ by least squares and the
//!    angle is atan(−b), with standard error se(b)/(1 + b²).
//! 5. **Report**: the mean over sectors; the sector-to-sector standard deviation and standard
//!    error of the mean (sd/√S); the mean fit standard error; and the left/right pairs of
//!    opposite sectors (s, s + S/2), the two flanks a side photograph shows.
//!
//! - [`pile`]: the particles of a pile and the measurement's options.
//! - [`profile`]: steps 1–3, the axis, the pile height and the surface profile.
//! - [`fit`]: step 4, the line fit of each sector's slope.
//! - [`measurement`]: step 5, the angle over the sectors; [`report`]: its CSV, plot and text.
//! - [`pile_file`]: the `x,y,z,radius` pile file; [`synthetic`]: a synthetic cone to test on.

mod fit;
mod measurement;
mod pile;
mod pile_file;
mod profile;
mod report;
mod synthetic;
#[cfg(test)]
mod tests;

pub use fit::{MIN_POINTS_PER_SECTOR, SectorFit, sector_angles_deg};
pub use measurement::{ReposeMeasurement, measure_repose_angle};
pub use pile::{MIN_PILE_PARTICLES, PileParticle, ReposeOptions};
pub use pile_file::{parse_pile_csv, pile_csv};
pub use profile::ProfilePoint;
pub use synthetic::synthetic_cone_pile;
