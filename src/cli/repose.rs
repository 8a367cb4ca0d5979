//! `sandfish repose-angle PILE`: the angle-of-repose measurement of `docs/repose.md` on a
//! pile from any DEM engine (a pile CSV) or on a sandfish snapshot (`.vtk`, `.vtu`).

use clap::Args;
use sandfish::Result;
use sandfish::engine::io::write_atomically;
use sandfish::engine::record::vtk::{particles_vtk, write_vtk};
use sandfish::engine::record::vtk_read::read_particle_points;
use sandfish::study::analysis::repose_angle::{
    PileParticle, ReposeOptions, measure_repose_angle, parse_pile_csv,
};
use std::path::{Path, PathBuf};

/// Arguments of `repose-angle`.
#[derive(Args)]
pub struct ReposeAngleArgs {
    /// The pile file: `x,y,z,radius` rows in metres, one particle per line; an optional header
    /// `x,y,z,radius`; `#` comments and blank lines skipped. A `.vtk` or `.vtu` particle
    /// snapshot of `sandfish run` (point data `radius_m`) is read as a pile too.
    pile: PathBuf,
    /// Height of the floor the pile rests on (m).
    #[arg(long, default_value_t = 0.0)]
    floor_z: f64,
    /// Number of azimuth sectors (even).
    #[arg(long, default_value_t = 8)]
    sectors: usize,
    /// Pile axis `X,Y` in metres (default: centroid of the footprint).
    #[arg(long, value_parser = parse_xy, allow_hyphen_values = true)]
    axis: Option<(f64, f64)>,
    /// Write an SVG plot of the profile and the fitted lines (a file path; its folder must exist).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write the surface profile as CSV.
    #[arg(long)]
    profile: Option<PathBuf>,
    /// Write the pile as a legacy VTK file for ParaView (radius_m as point data).
    #[arg(long)]
    vtk: Option<PathBuf>,
}

/// `X,Y` (two finite numbers, comma-separated) for `--axis`.
fn parse_xy(text: &str) -> std::result::Result<(f64, f64), String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [x, y] => match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(x), Ok(y)) if x.is_finite() && y.is_finite() => Ok((x, y)),
            _ => Err(format!(
                "`{text}`: expected two finite numbers X,Y in metres"
            )),
        },
        _ => Err(format!(
            "`{text}`: expected X,Y (two numbers, comma-separated)"
        )),
    }
}

/// The pile's spheres: from a VTK snapshot (`.vtk`, `.vtu`) or else from a pile CSV.
fn read_pile(pile: &Path) -> Result<Vec<PileParticle>> {
    if matches!(
        pile.extension().and_then(|e| e.to_str()),
        Some("vtk" | "vtu")
    ) {
        let points = read_particle_points(pile)?;
        return Ok(points
            .positions
            .into_iter()
            .zip(points.radii_m)
            .map(|(position_m, radius_m)| PileParticle {
                position_m,
                radius_m,
            })
            .collect());
    }
    let text = std::fs::read_to_string(pile).map_err(|e| sandfish::SandfishError::io(pile, e))?;
    parse_pile_csv(&pile.display().to_string(), &text)
}

/// Read the pile, measure, print the summary and write the requested files.
pub fn run(args: ReposeAngleArgs) -> Result<()> {
    let pile = &args.pile;
    let particles = read_pile(pile)?;
    let options = ReposeOptions {
        floor_z_m: args.floor_z,
        sectors: args.sectors,
        axis_xy_m: args.axis,
        ..ReposeOptions::default()
    };
    let m = measure_repose_angle(&particles, &options)?;
    println!("{} particles from {}", particles.len(), pile.display());
    print!("{}", super::plain::to_plain(&m.summary_markdown()));
    if let Some(path) = &args.svg {
        write_atomically(path, m.profile_plot().to_svg().as_bytes())?;
        println!("profile plot: {}", path.display());
    }
    if let Some(path) = &args.profile {
        write_atomically(path, m.profile_csv().as_bytes())?;
        println!("surface profile: {}", path.display());
    }
    if let Some(path) = &args.vtk {
        let positions: Vec<_> = particles.iter().map(|p| p.position_m).collect();
        let radii: Vec<f64> = particles.iter().map(|p| p.radius_m).collect();
        let title = format!("pile {}", pile.display());
        write_vtk(path, &particles_vtk(&title, &positions, &radii, &[])?)?;
        println!("pile snapshot: {}", path.display());
    }
    Ok(())
}
