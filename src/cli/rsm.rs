//! `sandfish rsm ...`: response-surface fitting of a design table.

use clap::Subcommand;
use sandfish::Result;

#[derive(Subcommand)]
pub enum RsmCommand {
    /// Fit the full quadratic model to a design CSV and print coefficients and ANOVA.
    ///
    /// FILE.csv: a header row, one row per run; column `response_deg` is the response, an
    /// optional `run` column is ignored, every other column is a factor named by its header
    /// (e.g. `run,D,E,F,G,response_deg` as in paper_data/table8_box_behnken.csv). Lines starting
    /// with `#` are comments. Factors are coded on their observed min/max (-1/+1); per-term
    /// tests use coded factors, coefficients are printed in both codings.
    Fit {
        /// Design CSV file.
        file: std::path::PathBuf,
        /// Target response (degrees): also print parameter sets inside the design region whose
        /// predicted response meets it, ranked by Derringer desirability, then by distance from
        /// the design centre.
        #[arg(long)]
        target: Option<f64>,
    },
}

pub fn run(cmd: RsmCommand) -> Result<()> {
    match cmd {
        RsmCommand::Fit { file, target } => {
            let data = sandfish::study::calibration::rsm_file::read_design_csv(&file)?;
            print!(
                "{}",
                sandfish::study::calibration::rsm_file::rsm_fit_report(&data, target)?
            );
        }
    }
    Ok(())
}
