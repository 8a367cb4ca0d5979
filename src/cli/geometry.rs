//! `sandfish geometry …`: generated tools as STL files.

use clap::Subcommand;
use sandfish::Result;
use sandfish::engine::geometry::{shapes::NamedShape, stl};
use std::path::PathBuf;

/// Generated tools and STL files.
#[derive(Subcommand)]
pub enum GeometryCommand {
    /// Write a generated shape as STL, to look at in any viewer.
    Export {
        /// wedge, serrated, sandfish-body, cylinder or bin.
        #[arg(long)]
        shape: String,
        /// Included angle of a smooth wedge (degrees, 20–90).
        #[arg(long)]
        alpha_deg: Option<f64>,
        /// Figure 11 variant of a serrated wedge (a–h).
        #[arg(long)]
        variant: Option<char>,
        /// Output STL file (its folder must exist).
        #[arg(short, long)]
        out: PathBuf,
        /// Length unit of the file: m, cm, mm or um.
        #[arg(long, default_value = "mm")]
        unit: String,
        /// Write ASCII STL instead of binary.
        #[arg(long)]
        ascii: bool,
    },
}

/// Generate the shape, write it, print a one-line summary.
pub fn run(cmd: GeometryCommand) -> Result<()> {
    let GeometryCommand::Export {
        shape,
        alpha_deg,
        variant,
        out,
        unit,
        ascii,
    } = cmd;
    let mesh = NamedShape::parse(&shape, alpha_deg, variant)?.generate()?;
    let format = if ascii {
        stl::StlFormat::Ascii
    } else {
        stl::StlFormat::Binary
    };
    stl::write_stl(&out, &mesh, format, stl::metres_per_unit(&unit)?)?;
    let (lo, hi) = mesh.bounding_box();
    println!(
        "{}: {} triangles, {} vertices, area {:.6e} m², extent {:.4} × {:.4} × {:.4} m → {}",
        mesh.name(),
        mesh.triangles().len(),
        mesh.vertices().len(),
        mesh.area(),
        hi.x - lo.x,
        hi.y - lo.y,
        hi.z - lo.z,
        out.display()
    );
    Ok(())
}
