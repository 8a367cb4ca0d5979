//! `sandfish bench`: time `World::step` on settled soil beds (docs/performance.md).

use clap::Args;

/// Arguments of `sandfish bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Bed sizes (multiples of 2000); repeat or comma-separate.
    #[arg(long, value_delimiter = ',', default_values_t = [2_000usize, 20_000, 200_000])]
    pub particles: Vec<usize>,
    /// Cohesion: off, on or both.
    #[arg(long, default_value = "both")]
    pub jkr: String,
    /// Least steps per timed chunk (5 chunks, fastest reported).
    #[arg(long, default_value_t = 100)]
    pub steps: u64,
    /// Verlet skin as a fraction of the smallest radius (0: rebuild whenever anything moved).
    #[arg(long)]
    pub skin: Option<f64>,
    /// Do not sort particle slots by cell at rebuilds.
    #[arg(long)]
    pub no_sort: bool,
    /// Time exactly --steps per chunk (no 2e6 particle-step minimum), for callgrind.
    #[arg(long)]
    pub exact_steps: bool,
    /// Timed chunks per case (fastest reported).
    #[arg(long, default_value_t = 5)]
    pub chunks: u64,
    /// Base-bed cache stem: reads/writes <STEM>_jkr_<on|off>.csv instead of settling each run.
    #[arg(long)]
    pub base_bed: Option<std::path::PathBuf>,
    /// Directory for LAMMPS data files of each bed as timed (bed_<N>_jkr_<on|off>.data).
    #[arg(long)]
    pub export_lammps: Option<std::path::PathBuf>,
    /// Rolling-resistance form of the timed beds: constraint, explicit-torque, relative-spin,
    /// rvd, relative-spin-spring, rvd-spring or liggghts-epsd2 (the forms of experiment files,
    /// hyphenated).
    #[arg(long, default_value = "constraint")]
    pub rolling: String,
    /// Twisting resistance of the timed beds: none or marshall.
    #[arg(long, default_value = "none")]
    pub twisting: String,
}

/// The value of a `snake_case` enum named `value` on the command line, spelt with hyphens as
/// every command-line value is (`relative-spin`; the file spelling `relative_spin` is read too),
/// or an error naming `flag` and the `allowed` names.
fn parse_name<T: serde::de::DeserializeOwned>(
    flag: &str,
    value: &str,
    allowed: &str,
) -> sandfish::Result<T> {
    use serde::de::IntoDeserializer;
    let snake = value.replace('-', "_");
    let name: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
        snake.as_str().into_deserializer();
    T::deserialize(name).map_err(|_| sandfish::SandfishError::invalid(flag, value, allowed))
}

/// Run the benchmark and print one row of plain columns per case.
pub fn run(args: BenchArgs) -> sandfish::Result<()> {
    use sandfish::engine::bench::{BenchConfig, run_bench, target_us};
    let jkr = match args.jkr.as_str() {
        "off" => vec![false],
        "on" => vec![true],
        "both" => vec![false, true],
        other => {
            return Err(sandfish::SandfishError::invalid(
                "--jkr",
                other,
                "off, on or both",
            ));
        }
    };
    let rolling = parse_name(
        "--rolling",
        &args.rolling,
        "constraint, explicit-torque, relative-spin, rvd, relative-spin-spring, rvd-spring or \
         liggghts-epsd2",
    )?;
    let twisting = parse_name("--twisting", &args.twisting, "none or marshall")?;
    let config = BenchConfig {
        particle_counts: args.particles,
        jkr,
        timed_steps: args.steps,
        chunks: args.chunks,
        skin_fraction: args.skin,
        sort_by_cell: !args.no_sort,
        exact_steps: args.exact_steps,
        base_bed_file: args.base_bed,
        export_lammps: args.export_lammps,
        rolling_resistance: rolling,
        twisting_resistance: twisting,
        ..BenchConfig::default()
    };
    println!(
        "rolling resistance: {}, twisting resistance: {}",
        args.rolling, args.twisting
    );
    let header = [
        "N",
        "JKR",
        "us/particle-step (CPU)",
        "target",
        "wall-clock us",
        "contacts/particle",
        "wall contacts/particle",
        "candidates/particle",
        "steps/rebuild",
        "dt (s)",
        "settle steps",
    ];
    // Plain columns, each as wide as its header (at least 10), printed as each case finishes.
    let widths: Vec<usize> = header
        .iter()
        .map(|h| h.len().max(if *h == "target" { 14 } else { 10 }))
        .collect();
    let line = |cells: &[String]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(&widths)
            .map(|(c, &w)| format!("{c:<w$}"))
            .collect();
        padded.join("  ").trim_end().to_string()
    };
    println!("{}", line(&header.map(String::from)));
    println!(
        "{}",
        line(&widths.iter().map(|&w| "-".repeat(w)).collect::<Vec<_>>())
    );
    run_bench(&config, |r| {
        let target = target_us(r.jkr);
        let verdict = if r.us_per_particle_step <= target {
            "met"
        } else {
            "MISSED"
        };
        println!(
            "{}",
            line(&[
                r.particles.to_string(),
                (if r.jkr { "on" } else { "off" }).to_string(),
                format!("{:.3}", r.us_per_particle_step),
                format!("<= {target} ({verdict})"),
                format!("{:.3}", r.wall_us_per_particle_step),
                format!("{:.2}", r.contacts_per_particle),
                format!("{:.3}", r.wall_contacts_per_particle),
                format!("{:.2}", r.candidates_per_particle),
                format!("{:.1}", r.steps_per_rebuild),
                format!("{:.3e}", r.time_step),
                r.settle_steps.to_string(),
            ])
        );
    })?;
    Ok(())
}
