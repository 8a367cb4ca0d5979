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

use crate::study::plot::svg::{LinePlot, Series, SeriesStyle};
use crate::{Result, SandfishError};
use nalgebra::Vector3;
use std::fmt::Write;

/// One sphere of a pile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PileParticle {
    /// Centre (m).
    pub position_m: Vector3<f64>,
    /// Radius (m).
    pub radius_m: f64,
}

/// Choices of the measurement; [`ReposeOptions::default`] is the documented standard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReposeOptions {
    /// Height of the floor the pile rests on (m).
    pub floor_z_m: f64,
    /// Pile axis (x, y) in metres; `None`: the footprint centroid.
    pub axis_xy_m: Option<(f64, f64)>,
    /// Number of azimuth sectors S (even, ≥ 2).
    pub sectors: usize,
    /// Edge of the surface-map columns (m); `None`: the largest particle diameter.
    pub column_m: Option<f64>,
    /// Slope region as fractions of the pile height (lower, upper).
    pub slope_band: (f64, f64),
}

impl Default for ReposeOptions {
    fn default() -> Self {
        ReposeOptions {
            floor_z_m: 0.0,
            axis_xy_m: None,
            sectors: 8,
            column_m: None,
            slope_band: (0.2, 0.8),
        }
    }
}

/// Fewest particles accepted as a pile: below this there is no slope to speak of.
pub const MIN_PILE_PARTICLES: usize = 50;
/// Fewest surface points in a sector's slope region for a line fit with an error estimate.
pub const MIN_POINTS_PER_SECTOR: usize = 5;

/// A point of the surface profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Sector index (0..S).
    pub sector: usize,
    /// Azimuth of the point from +x (degrees, 0..360).
    pub azimuth_deg: f64,
    /// Horizontal distance from the pile axis (m).
    pub radial_m: f64,
    /// Height of the particle top above the floor (m).
    pub height_m: f64,
    /// Whether the point is in the slope region used by the fit.
    pub in_fit: bool,
}

/// Line fit of one sector's slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectorFit {
    pub sector: usize,
    /// Azimuth of the sector centre (degrees).
    pub azimuth_deg: f64,
    /// Fitted height at the axis, a (m).
    pub intercept_m: f64,
    /// Fitted slope dh/dρ, b (negative on a pile).
    pub slope: f64,
    /// atan(−b) in degrees.
    pub angle_deg: f64,
    /// Standard error of the angle from the fit residuals (degrees).
    pub angle_se_deg: f64,
    /// Number of points fitted.
    pub points: usize,
}

/// Result of [`measure_repose_angle`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReposeMeasurement {
    /// Pile axis used (m).
    pub axis_xy_m: (f64, f64),
    /// Pile height H: highest particle top above the floor (m).
    pub pile_height_m: f64,
    /// Mean of the sector angles (degrees).
    pub mean_angle_deg: f64,
    /// Sample standard deviation of the sector angles (degrees).
    pub sector_sd_deg: f64,
    /// Standard error of the mean from the sector spread, sd/√S (degrees).
    pub mean_se_deg: f64,
    /// Mean fit standard error combined over sectors, √(Σ seₛ²)/S (degrees).
    pub fit_se_deg: f64,
    /// Per-sector fits.
    pub sectors: Vec<SectorFit>,
    /// (left, right) angles of opposite sectors (s + S/2, s) for s in 0..S/2 (degrees); entry 0
    /// is the −x / +x pair, what a camera looking along +y sees.
    pub left_right_deg: Vec<(f64, f64)>,
    /// The surface profile, all sectors.
    pub profile: Vec<ProfilePoint>,
}

/// Steps 1–3 of the module docs: the axis, the pile height and the surface profile, with the
/// slope band (lo, hi) in metres above the floor.
struct SurfaceProfile {
    axis: (f64, f64),
    pile_height: f64,
    band: (f64, f64),
    sector_width: f64,
    profile: Vec<ProfilePoint>,
}

fn surface_profile(particles: &[PileParticle], options: &ReposeOptions) -> Result<SurfaceProfile> {
    validate(particles, options)?;
    let z0 = options.floor_z_m;
    let r_max = particles.iter().map(|p| p.radius_m).fold(0.0, f64::max);
    let axis = options
        .axis_xy_m
        .unwrap_or_else(|| footprint_centroid(particles, z0, r_max));
    let column = options.column_m.unwrap_or(2.0 * r_max);
    let s_count = options.sectors;

    // Step 2: highest top per square column, columns keyed by integer (i, j) in a BTreeMap so
    // iteration order (and so the profile order) is deterministic.
    let mut columns: std::collections::BTreeMap<(i64, i64), usize> = Default::default();
    for (k, p) in particles.iter().enumerate() {
        let key = (
            ((p.position_m.x - axis.0) / column).floor() as i64,
            ((p.position_m.y - axis.1) / column).floor() as i64,
        );
        let top = p.position_m.z + p.radius_m;
        columns
            .entry(key)
            .and_modify(|best| {
                let b = &particles[*best];
                if top > b.position_m.z + b.radius_m {
                    *best = k;
                }
            })
            .or_insert(k);
    }
    let pile_height = particles
        .iter()
        .map(|p| p.position_m.z + p.radius_m - z0)
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = (
        options.slope_band.0 * pile_height,
        options.slope_band.1 * pile_height,
    );
    let sector_width = 360.0 / s_count as f64;
    let profile: Vec<ProfilePoint> = columns
        .values()
        .map(|&k| {
            let p = &particles[k];
            let (dx, dy) = (p.position_m.x - axis.0, p.position_m.y - axis.1);
            let azimuth = dy.atan2(dx).to_degrees().rem_euclid(360.0);
            let sector =
                (((azimuth + 0.5 * sector_width) / sector_width).floor() as usize) % s_count;
            let height = p.position_m.z + p.radius_m - z0;
            ProfilePoint {
                sector,
                azimuth_deg: azimuth,
                radial_m: dx.hypot(dy),
                height_m: height,
                in_fit: false,
            }
        })
        .collect();
    Ok(SurfaceProfile {
        axis,
        pile_height,
        band: (lo, hi),
        sector_width,
        profile,
    })
}

/// Step 4 for sector `s`: a first fit on the height band, then the band converted to a radial
/// range with that line and the fit repeated on points selected by radius. Selecting on the
/// fitted variable h would cut off the low points at the toe end and the high points at the top
/// end and flatten the line (truncation bias); selecting on ρ does not. Returns the fit and the
/// profile points it used.
fn fit_sector(
    surface: &SurfaceProfile,
    s: usize,
    options: &ReposeOptions,
) -> Result<(SectorFit, Vec<usize>)> {
    let SurfaceProfile {
        axis,
        pile_height,
        band: (lo, hi),
        sector_width,
        ref profile,
    } = *surface;
    let select = |keep: &dyn Fn(&ProfilePoint) -> bool| -> Vec<usize> {
        (0..profile.len())
            .filter(|&k| profile[k].sector == s && keep(&profile[k]))
            .collect()
    };
    let by_height = select(&|q| q.height_m >= lo && q.height_m <= hi);
    let first = fit_points(profile, &by_height);
    let chosen = match first {
        Some(f) if f.slope < 0.0 => {
            let rho_lo = (f.intercept - hi) / -f.slope;
            let rho_hi = (f.intercept - lo) / -f.slope;
            select(&|q| q.radial_m >= rho_lo && q.radial_m <= rho_hi)
        }
        _ => by_height,
    };
    let fit = fit_points(profile, &chosen).ok_or_else(|| too_small(format!(
        "sector {s} (azimuth {:.0}°) has {} surface points in the slope region {:.0}–{:.0} % of the \
         pile height {:.4} m, need at least {MIN_POINTS_PER_SECTOR} with a spread in radius",
        s as f64 * sector_width,
        chosen.len(),
        100.0 * options.slope_band.0,
        100.0 * options.slope_band.1,
        pile_height
    )))?;
    if fit.slope >= 0.0 {
        return Err(too_small(format!(
            "sector {s}: the surface rises outward (slope {:.3}); not a pile around axis ({:.4}, {:.4}) m",
            fit.slope, axis.0, axis.1
        )));
    }
    let angle = (-fit.slope).atan();
    let points = chosen.len();
    Ok((
        SectorFit {
            sector: s,
            azimuth_deg: s as f64 * sector_width,
            intercept_m: fit.intercept,
            slope: fit.slope,
            angle_deg: angle.to_degrees(),
            angle_se_deg: (fit.slope_se / (1.0 + fit.slope * fit.slope)).to_degrees(),
            points,
        },
        chosen,
    ))
}

/// Each sector's angle (degrees), `None` where that sector has no measurable flank (too few
/// surface points in its slope band, or a surface rising outward): what
/// [`measure_repose_angle`] fits, sector by sector, also for a pile that stands in part.
/// Errors only where the pile as a whole is refused (too few particles, bad options).
pub fn sector_angles_deg(
    particles: &[PileParticle],
    options: &ReposeOptions,
) -> Result<Vec<Option<f64>>> {
    let surface = surface_profile(particles, options)?;
    Ok((0..options.sectors)
        .map(|s| {
            fit_sector(&surface, s, options)
                .ok()
                .map(|(f, _)| f.angle_deg)
        })
        .collect())
}

/// Measure the angle of repose of `particles` (steps 1–5 of the module docs).
pub fn measure_repose_angle(
    particles: &[PileParticle],
    options: &ReposeOptions,
) -> Result<ReposeMeasurement> {
    let surface = surface_profile(particles, options)?;
    let s_count = options.sectors;
    let mut in_fit = vec![false; surface.profile.len()];
    let mut fits = Vec::with_capacity(s_count);
    for s in 0..s_count {
        let (fit, chosen) = fit_sector(&surface, s, options)?;
        for &k in &chosen {
            in_fit[k] = true;
        }
        fits.push(fit);
    }
    let SurfaceProfile {
        axis,
        pile_height,
        profile,
        ..
    } = surface;
    let profile: Vec<ProfilePoint> = profile
        .into_iter()
        .zip(in_fit)
        .map(|(p, used)| ProfilePoint { in_fit: used, ..p })
        .collect();

    // Step 5.
    let n = s_count as f64;
    let mean = fits.iter().map(|f| f.angle_deg).sum::<f64>() / n;
    let sd = (fits
        .iter()
        .map(|f| (f.angle_deg - mean).powi(2))
        .sum::<f64>()
        / (n - 1.0))
        .sqrt();
    let fit_se = fits
        .iter()
        .map(|f| f.angle_se_deg.powi(2))
        .sum::<f64>()
        .sqrt()
        / n;
    let half = s_count / 2;
    let left_right = (0..half)
        .map(|s| (fits[s + half].angle_deg, fits[s].angle_deg))
        .collect();
    Ok(ReposeMeasurement {
        axis_xy_m: axis,
        pile_height_m: pile_height,
        mean_angle_deg: mean,
        sector_sd_deg: sd,
        mean_se_deg: sd / n.sqrt(),
        fit_se_deg: fit_se,
        sectors: fits,
        left_right_deg: left_right,
        profile,
    })
}

fn too_small(message: String) -> SandfishError {
    SandfishError::Numerical {
        message: format!("cannot measure an angle of repose: {message}"),
    }
}

fn validate(particles: &[PileParticle], options: &ReposeOptions) -> Result<()> {
    if particles.len() < MIN_PILE_PARTICLES {
        return Err(too_small(format!(
            "{} particles given, need at least {MIN_PILE_PARTICLES}",
            particles.len()
        )));
    }
    if options.sectors < 2 || !options.sectors.is_multiple_of(2) {
        return Err(SandfishError::invalid(
            "repose.sectors",
            options.sectors,
            "an even number >= 2 (opposite sectors are paired)",
        ));
    }
    let (a, b) = options.slope_band;
    if !(a.is_finite() && b.is_finite() && 0.0 <= a && a < b && b <= 1.0) {
        return Err(SandfishError::invalid(
            "repose.slope_band",
            format!("({a}, {b})"),
            "0 <= lower < upper <= 1",
        ));
    }
    if let Some(w) = options.column_m
        && !(w.is_finite() && w > 0.0)
    {
        return Err(SandfishError::invalid(
            "repose.column_m",
            w,
            "a finite width > 0 m",
        ));
    }
    if !options.floor_z_m.is_finite() {
        return Err(SandfishError::invalid(
            "repose.floor_z_m",
            options.floor_z_m,
            "finite",
        ));
    }
    for (i, p) in particles.iter().enumerate() {
        if !(p.position_m.iter().all(|v| v.is_finite())
            && p.radius_m.is_finite()
            && p.radius_m > 0.0)
        {
            return Err(SandfishError::invalid(
                format!("pile.particles[{i}]"),
                format!("{:?} r={}", p.position_m.as_slice(), p.radius_m),
                "finite coordinates and radius > 0",
            ));
        }
    }
    Ok(())
}

/// Step 1: r²-weighted centroid of the particles whose bottom is within `r_max` of the floor.
/// Falls back to all particles if none is that low (a pile hovering above the given floor).
fn footprint_centroid(particles: &[PileParticle], z0: f64, r_max: f64) -> (f64, f64) {
    let low = |p: &&PileParticle| p.position_m.z - p.radius_m - z0 <= r_max;
    let pick: Vec<&PileParticle> = if particles.iter().any(|p| low(&p)) {
        particles.iter().filter(low).collect()
    } else {
        particles.iter().collect()
    };
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    for p in pick {
        let w = p.radius_m * p.radius_m;
        sx += w * p.position_m.x;
        sy += w * p.position_m.y;
        sw += w;
    }
    (sx / sw, sy / sw)
}

fn fit_points(profile: &[ProfilePoint], chosen: &[usize]) -> Option<LineFit> {
    let pts: Vec<(f64, f64)> = chosen
        .iter()
        .map(|&k| (profile[k].radial_m, profile[k].height_m))
        .collect();
    fit_line(&pts)
}

struct LineFit {
    intercept: f64,
    slope: f64,
    slope_se: f64,
}

/// Ordinary least squares h = a + bρ with se(b) = √(SSR/(n−2) / Sρρ); `None` for fewer than
/// [`MIN_POINTS_PER_SECTOR`] points or no spread in ρ.
fn fit_line(pts: &[(f64, f64)]) -> Option<LineFit> {
    if pts.len() < MIN_POINTS_PER_SECTOR {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ssr: f64 = pts
        .iter()
        .map(|p| (p.1 - intercept - slope * p.0).powi(2))
        .sum();
    Some(LineFit {
        intercept,
        slope,
        slope_se: (ssr / (n - 2.0) / sxx).sqrt(),
    })
}

impl ReposeMeasurement {
    /// The surface profile as CSV: `sector,azimuth_deg,radial_m,height_m,in_fit`.
    pub fn profile_csv(&self) -> String {
        let mut s = String::from("sector,azimuth_deg,radial_m,height_m,in_fit\n");
        for p in &self.profile {
            let _ = writeln!(
                s,
                "{},{},{},{},{}",
                p.sector, p.azimuth_deg, p.radial_m, p.height_m, p.in_fit
            );
        }
        s
    }

    /// Profile (mm) with the fitted lines of the left/right pair 0 and the mean-angle line.
    pub fn profile_plot(&self) -> LinePlot {
        let mm = |v: f64| 1e3 * v;
        let outside: Vec<(f64, f64)> = self
            .profile
            .iter()
            .filter(|p| !p.in_fit)
            .map(|p| (mm(p.radial_m), mm(p.height_m)))
            .collect();
        let inside: Vec<(f64, f64)> = self
            .profile
            .iter()
            .filter(|p| p.in_fit)
            .map(|p| (mm(p.radial_m), mm(p.height_m)))
            .collect();
        let r_end = self.profile.iter().map(|p| p.radial_m).fold(0.0, f64::max);
        let mean_intercept =
            self.sectors.iter().map(|f| f.intercept_m).sum::<f64>() / self.sectors.len() as f64;
        let slope = -self.mean_angle_deg.to_radians().tan();
        let x_end = (mean_intercept / -slope).min(r_end);
        let mean_line = vec![
            (0.0, mm(mean_intercept)),
            (mm(x_end), mm(mean_intercept + slope * x_end)),
        ];
        let mut plot = LinePlot::new(
            format!(
                "Angle of repose {:.2}° ± {:.2}° ({} sectors)",
                self.mean_angle_deg,
                self.mean_se_deg,
                self.sectors.len()
            ),
            "radial distance from pile axis (mm)",
            "height above floor (mm)",
        )
        .with_series(
            Series::new(
                "surface, outside slope region",
                outside,
                SeriesStyle::Markers,
            )
            .with_color("#bbbbbb"),
        )
        .with_series(
            Series::new("surface, fitted", inside, SeriesStyle::Markers).with_color("#1f77b4"),
        );
        for f in &self.sectors {
            let line = vec![
                (0.0, mm(f.intercept_m)),
                (mm(x_end), mm(f.intercept_m + f.slope * x_end)),
            ];
            let label = if f.sector == 0 { "sector fits" } else { "" };
            plot =
                plot.with_series(Series::new(label, line, SeriesStyle::Line).with_color("#ff7f0e"));
        }
        plot.with_series(
            Series::new(
                format!("mean {:.2}°", self.mean_angle_deg),
                mean_line,
                SeriesStyle::DashedLine,
            )
            .with_color("black"),
        )
    }

    /// A short human-readable summary (markdown table of the sectors).
    pub fn summary_markdown(&self) -> String {
        let mut s = format!(
            "Angle of repose: **{:.2}°** (sector spread sd {:.2}°, standard error of the mean {:.2}°, \
             mean fit standard error {:.2}°); pile height {:.2} mm, axis ({:.2}, {:.2}) mm.\n\n",
            self.mean_angle_deg,
            self.sector_sd_deg,
            self.mean_se_deg,
            self.fit_se_deg,
            1e3 * self.pile_height_m,
            1e3 * self.axis_xy_m.0,
            1e3 * self.axis_xy_m.1
        );
        let rows: Vec<Vec<String>> = self
            .sectors
            .iter()
            .map(|f| {
                vec![
                    f.sector.to_string(),
                    format!("{:.1}", f.azimuth_deg),
                    format!("{:.2}", f.angle_deg),
                    format!("{:.2}", f.angle_se_deg),
                    f.points.to_string(),
                ]
            })
            .collect();
        s.push_str(&crate::engine::io::markdown_table(
            &["sector", "azimuth_deg", "angle_deg", "fit_se_deg", "points"],
            &rows,
        ));
        s.push('\n');
        for (k, (l, r)) in self.left_right_deg.iter().enumerate() {
            let _ = writeln!(
                s,
                "Left/right pair {k} (sectors {} / {k}): {l:.2}° / {r:.2}°, mean {:.2}°",
                k + self.left_right_deg.len(),
                0.5 * (l + r)
            );
        }
        s
    }
}

/// Parse a pile file: one particle per line, `x,y,z,radius` in metres, comma-separated.
///
/// Blank lines and lines starting with `#` are skipped. One header line is allowed as the first
/// data line: it must name the columns `x,y,z,radius` (case-insensitive, each optionally with a
/// `_m` suffix), in that order. Extra columns are refused (so a file in another layout is not
/// silently misread). `source` names the file in error messages, with the line number.
pub fn parse_pile_csv(source: &str, text: &str) -> Result<Vec<PileParticle>> {
    let err = |line: usize, message: String| SandfishError::Format {
        path: source.to_string(),
        message: format!("line {line}: {message}"),
    };
    let mut particles = Vec::new();
    let mut seen_data_line = false;
    for (idx, raw) in text.lines().enumerate() {
        let line_no = idx + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let first_line = !seen_data_line;
        seen_data_line = true;
        if first_line && fields.first().is_some_and(|f| f.parse::<f64>().is_err()) {
            let names: Vec<String> = fields
                .iter()
                .map(|f| f.to_ascii_lowercase().trim_end_matches("_m").to_string())
                .collect();
            if names != ["x", "y", "z", "radius"] {
                return Err(err(
                    line_no,
                    format!("header `{line}` must be `x,y,z,radius` (optionally with _m suffixes)"),
                ));
            }
            continue;
        }
        if fields.len() != 4 {
            return Err(err(
                line_no,
                format!(
                    "expected 4 comma-separated numbers x,y,z,radius (m), found {} fields in `{line}`",
                    fields.len()
                ),
            ));
        }
        let mut v = [0.0; 4];
        for (k, f) in fields.iter().enumerate() {
            v[k] = f
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    err(
                        line_no,
                        format!("column {} `{f}` is not a finite number", k + 1),
                    )
                })?;
        }
        if v[3] <= 0.0 {
            return Err(err(line_no, format!("radius {} m must be > 0", v[3])));
        }
        particles.push(PileParticle {
            position_m: Vector3::new(v[0], v[1], v[2]),
            radius_m: v[3],
        });
    }
    if particles.is_empty() {
        return Err(SandfishError::Format {
            path: source.to_string(),
            message: "no particles: expected rows `x,y,z,radius` in metres".into(),
        });
    }
    Ok(particles)
}

/// Render particles as a pile file (`x,y,z,radius` with header), the format
/// [`parse_pile_csv`] reads; numbers in shortest round-trip form, so the file reads back to the
/// same bits.
pub fn pile_csv(particles: &[PileParticle]) -> String {
    let mut s = String::from("x,y,z,radius\n");
    for p in particles {
        let _ = writeln!(
            s,
            "{:e},{:e},{:e},{:e}",
            p.position_m.x, p.position_m.y, p.position_m.z, p.radius_m
        );
    }
    s
}

/// A synthetic cone of slope angle `angle_deg`, base radius `base_radius_m`, on the floor z = 0
/// around `axis_xy_m`, to verify angle measurements: particles of the paper's 1/2/3 mm
/// distribution packed by random sequential addition in the bounding cylinder (solid fraction
/// 0.3, [`crate::engine::factory::fill_region`] with `seed`), keeping those whose sphere lies wholly
/// inside the cone. The surface is as rough as the packing.
pub fn synthetic_cone_pile(
    angle_deg: f64,
    base_radius_m: f64,
    axis_xy_m: (f64, f64),
    seed: u64,
) -> Result<Vec<PileParticle>> {
    use crate::engine::factory::{FillSpec, FillTarget, Region, fill_region};
    if !(angle_deg.is_finite() && angle_deg > 0.0 && angle_deg < 90.0) {
        return Err(SandfishError::invalid(
            "synthetic_cone.angle_deg",
            angle_deg,
            "0 < angle < 90",
        ));
    }
    let (tan, cos) = (angle_deg.to_radians().tan(), angle_deg.to_radians().cos());
    let height = base_radius_m * tan;
    let region = Region::Cylinder {
        base_center_m: Vector3::new(axis_xy_m.0, axis_xy_m.1, 0.0),
        radius_m: base_radius_m,
        height_m: height,
    };
    let packing = fill_region(&FillSpec {
        distribution: crate::study::theory::soil::paper_sandy_loam()?,
        region,
        target: FillTarget::PackingFraction(0.3),
        seed,
        max_attempts_per_particle: 20_000,
    })?;
    Ok(packing
        .spheres()
        .into_iter()
        .filter(|(c, r)| {
            let rho = (c.x - axis_xy_m.0).hypot(c.y - axis_xy_m.1);
            // Distance from the centre to the cone surface h = H − ρ tan α, inward positive.
            (height - rho * tan - c.z) * cos >= *r
        })
        .map(|(c, r)| PileParticle {
            position_m: c,
            radius_m: r,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn synthetic_cone(
        angle_deg: f64,
        base_m: f64,
        axis: (f64, f64),
        seed: u64,
    ) -> Vec<PileParticle> {
        synthetic_cone_pile(angle_deg, base_m, axis, seed).unwrap()
    }

    /// The measured angle recovers the cone's angle within 1° at 20°, 35°, 53° and 70°.
    /// Sources of error: the surface roughness (sphere tops sit up to r(1/cos α − 1) below the
    /// ideal cone, uniformly along the slope, so the fit's intercept moves but not its slope) and
    /// sampling noise of the fit, whose size the measurement reports itself (mean_se_deg, here
    /// well below 1°). The tolerance is the requirement.
    #[test]
    fn recovers_synthetic_cone_angles() {
        for (angle, base, seed) in [
            (20.0, 0.06, 1),
            (35.0, 0.06, 2),
            (53.0, 0.045, 3),
            (70.0, 0.025, 4),
        ] {
            let axis = (0.013, -0.007);
            let pile = synthetic_cone(angle, base, axis, seed);
            let m = measure_repose_angle(&pile, &ReposeOptions::default()).unwrap();
            eprintln!(
                "cone {angle}°: {} particles, measured {:.3}° (sd {:.3}°, se {:.3}°, fit se {:.3}°), axis ({:.4},{:.4})",
                pile.len(),
                m.mean_angle_deg,
                m.sector_sd_deg,
                m.mean_se_deg,
                m.fit_se_deg,
                m.axis_xy_m.0,
                m.axis_xy_m.1
            );
            assert!(
                (m.mean_angle_deg - angle).abs() < 1.0,
                "cone {angle}: {}",
                m.mean_angle_deg
            );
            // Sector by sector, the same fits (the same code path: bit-identical).
            let per_sector = sector_angles_deg(&pile, &ReposeOptions::default()).unwrap();
            let fitted: Vec<Option<f64>> = m.sectors.iter().map(|f| Some(f.angle_deg)).collect();
            assert_eq!(per_sector, fitted);
            // The estimated uncertainty must be small enough that the 1° test means something.
            assert!(m.mean_se_deg < 0.5, "cone {angle}: se {}", m.mean_se_deg);
            // Footprint centroid: within 2 mm of the true axis (sampling noise of ~10² bottom
            // particles spread over a few-cm disc).
            assert!((m.axis_xy_m.0 - axis.0).hypot(m.axis_xy_m.1 - axis.1) < 2e-3);
            // Given the axis, the result is equally good.
            let given = ReposeOptions {
                axis_xy_m: Some(axis),
                ..ReposeOptions::default()
            };
            let m2 = measure_repose_angle(&pile, &given).unwrap();
            assert!((m2.mean_angle_deg - angle).abs() < 1.0);
        }
    }

    /// A pile whose +x half is a 40° cone and whose −x half is a 50° cone (same apex): the
    /// left/right pair 0 (sectors 4 / 0, the −x / +x flanks) must see each flank. Tolerance: three
    /// fit standard errors of the sector (a 3σ band of the fit noise the measurement reports).
    #[test]
    fn left_right_pair_sees_each_flank() {
        use crate::engine::factory::{FillSpec, FillTarget, Region, fill_region};
        let apex = 0.045;
        let (tan40, tan50) = (40f64.to_radians().tan(), 50f64.to_radians().tan());
        let packing = fill_region(&FillSpec {
            distribution: crate::study::theory::soil::paper_sandy_loam().unwrap(),
            region: Region::Cylinder {
                base_center_m: Vector3::zeros(),
                radius_m: apex / tan40,
                height_m: apex,
            },
            target: FillTarget::PackingFraction(0.3),
            seed: 17,
            max_attempts_per_particle: 20_000,
        })
        .unwrap();
        let pile: Vec<PileParticle> = packing
            .spheres()
            .into_iter()
            .filter(|(c, r)| {
                let tan = if c.x >= 0.0 { tan40 } else { tan50 };
                let cos = 1.0 / (1.0 + tan * tan).sqrt();
                (apex - c.x.hypot(c.y) * tan - c.z) * cos >= *r
            })
            .map(|(c, r)| PileParticle {
                position_m: c,
                radius_m: r,
            })
            .collect();
        let opts = ReposeOptions {
            axis_xy_m: Some((0.0, 0.0)),
            ..ReposeOptions::default()
        };
        let m = measure_repose_angle(&pile, &opts).unwrap();
        let (left, right) = m.left_right_deg[0];
        let (se_left, se_right) = (m.sectors[4].angle_se_deg, m.sectors[0].angle_se_deg);
        eprintln!(
            "{} particles: left {left:.2}° ± {se_left:.2}°, right {right:.2}° ± {se_right:.2}°",
            pile.len()
        );
        assert!(
            (left - 50.0).abs() < 3.0 * se_left,
            "left {left} ± {se_left}"
        );
        assert!(
            (right - 40.0).abs() < 3.0 * se_right,
            "right {right} ± {se_right}"
        );
        // The errors must be small enough that a swapped pair would fail.
        assert!(3.0 * se_left.max(se_right) < 5.0);
    }

    #[test]
    fn raised_floor_is_honoured() {
        let mut pile = synthetic_cone(35.0, 0.04, (0.0, 0.0), 9);
        for p in &mut pile {
            p.position_m.z += 0.25;
        }
        let opts = ReposeOptions {
            floor_z_m: 0.25,
            ..ReposeOptions::default()
        };
        let m = measure_repose_angle(&pile, &opts).unwrap();
        assert!((m.mean_angle_deg - 35.0).abs() < 1.0);
        assert!(m.pile_height_m < 0.04 * 35f64.to_radians().tan());
    }

    #[test]
    fn empty_small_or_flat_piles_are_errors() {
        assert!(measure_repose_angle(&[], &ReposeOptions::default()).is_err());
        let few: Vec<PileParticle> = (0..10)
            .map(|i| PileParticle {
                position_m: Vector3::new(i as f64 * 0.003, 0.0, 0.0015),
                radius_m: 0.0015,
            })
            .collect();
        assert!(measure_repose_angle(&few, &ReposeOptions::default()).is_err());
        // A flat monolayer: 400 particles all at the same height; the slope region is empty
        // or degenerate, never a number.
        let flat: Vec<PileParticle> = (0..400)
            .map(|i| PileParticle {
                position_m: Vector3::new((i % 20) as f64 * 0.003, (i / 20) as f64 * 0.003, 0.0015),
                radius_m: 0.0015,
            })
            .collect();
        assert!(measure_repose_angle(&flat, &ReposeOptions::default()).is_err());
        // Sector by sector the flat layer is a pile without flanks; too few grains is no pile.
        assert_eq!(
            sector_angles_deg(&flat, &ReposeOptions::default()).unwrap(),
            vec![None; 8]
        );
        assert!(sector_angles_deg(&few, &ReposeOptions::default()).is_err());
        let odd = ReposeOptions {
            sectors: 7,
            ..ReposeOptions::default()
        };
        assert!(measure_repose_angle(&synthetic_cone(35.0, 0.04, (0.0, 0.0), 1), &odd).is_err());
    }

    #[test]
    fn pile_csv_parses_with_or_without_header_and_names_bad_lines() {
        let with_header =
            "# a pile\nx_m,y_m,z_m,radius_m\n0,0,0.001,0.001\n\n1e-3, 2e-3, 3e-3, 5e-4\n";
        let p = parse_pile_csv("pile.csv", with_header).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[1].position_m, Vector3::new(1e-3, 2e-3, 3e-3));
        let without = "0,0,0.001,0.001\n";
        assert_eq!(parse_pile_csv("p", without).unwrap().len(), 1);
        let bad = parse_pile_csv("pile.csv", "x,y,z,radius\n0,0,0.001,0.001\n0,0,abc,0.001\n")
            .unwrap_err();
        assert_eq!(
            bad.to_string(),
            "pile.csv: line 3: column 3 `abc` is not a finite number"
        );
        let short = parse_pile_csv("pile.csv", "0,0,0.001\n").unwrap_err();
        assert!(short.to_string().contains("line 1: expected 4"));
        assert!(
            parse_pile_csv("pile.csv", "0,0,0,-1\n")
                .unwrap_err()
                .to_string()
                .contains("line 1")
        );
        assert!(parse_pile_csv("pile.csv", "a,b,c,d\n").is_err());
        assert!(
            parse_pile_csv("empty.csv", "# nothing\n\n")
                .unwrap_err()
                .to_string()
                .contains("empty.csv")
        );
    }

    #[test]
    fn outputs_are_well_formed() {
        let pile = synthetic_cone(35.0, 0.04, (0.0, 0.0), 5);
        let m = measure_repose_angle(&pile, &ReposeOptions::default()).unwrap();
        let csv = m.profile_csv();
        assert_eq!(csv.lines().count(), m.profile.len() + 1);
        assert!(m.profile.iter().filter(|p| p.in_fit).count() >= 8 * MIN_POINTS_PER_SECTOR);
        let svg = m.profile_plot().to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(m.summary_markdown().contains("Left/right pair 0"));
        assert_eq!(m.left_right_deg.len(), 4);
        // Determinism: the same pile gives the same bits.
        assert_eq!(
            m,
            measure_repose_angle(&pile, &ReposeOptions::default()).unwrap()
        );
    }
}
