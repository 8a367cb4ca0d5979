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
    /// Rolling-resistance form of the timed beds, as in experiment files: constraint,
    /// explicit_torque, relative_spin, rvd, relative_spin_spring, rvd_spring or liggghts_epsd2.
    #[arg(long, default_value = "constraint")]
    pub rolling: String,
    /// Twisting resistance of the timed beds: none or marshall.
    #[arg(long, default_value = "none")]
    pub twisting: String,
}

/// The value of a `snake_case` enum named `value` on the command line, or an error naming `flag`
/// and the `allowed` names.
fn parse_name<T: serde::de::DeserializeOwned>(
    flag: &str,
    value: &str,
    allowed: &str,
) -> sandfish::Result<T> {
    use serde::de::IntoDeserializer;
    let name: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
        value.into_deserializer();
    T::deserialize(name).map_err(|_| sandfish::SandfishError::invalid(flag, value, allowed))
}

/// Run the benchmark and print one markdown row per case.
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
        "constraint, explicit_torque, relative_spin, rvd, relative_spin_spring, rvd_spring or \
         liggghts_epsd2",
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
    println!(
        "| N | JKR | µs/particle-step (CPU) | target | wall-clock µs | contacts/particle | \
         wall contacts/particle | candidates/particle | steps/rebuild | dt (s) | settle steps |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    run_bench(&config, |r| {
        let target = target_us(r.jkr);
        let verdict = if r.us_per_particle_step <= target {
            "met"
        } else {
            "MISSED"
        };
        println!(
            "| {} | {} | {:.3} | ≤ {target} ({verdict}) | {:.3} | {:.2} | {:.3} | {:.2} | {:.1} | {:.3e} | {} |",
            r.particles,
            if r.jkr { "on" } else { "off" },
            r.us_per_particle_step,
            r.wall_us_per_particle_step,
            r.contacts_per_particle,
            r.wall_contacts_per_particle,
            r.candidates_per_particle,
            r.steps_per_rebuild,
            r.time_step,
            r.settle_steps
        );
    })?;
    Ok(())
}
