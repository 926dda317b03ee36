//! `planfig export-ompl`: one OMPL benchmark log per scene from saved results, for OMPL's
//! `ompl_benchmark_statistics.py` and Planner Arena.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};

use super::output;
use crate::experiment::output::read_results;
use crate::export::ompl;

/// Arguments of `planfig export-ompl`.
#[derive(Debug, clap::Args)]
pub struct ExportOmplArgs {
    /// The results file written by `planfig run` or `planfig figures`.
    #[arg(value_name = "RESULTS.json")]
    pub results: PathBuf,
    /// Output directory: DIR/<scene>.log for every scene and DIR/ompl-manifest.json; the
    /// logs an earlier export listed there are replaced, every other file is kept.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// `planfig export-ompl`.
pub fn run(args: &ExportOmplArgs) -> Result<ExitCode> {
    let results = read_results(&args.results)?;
    let written = ompl::write_logs(&results, &args.out)
        .with_context(|| format!("cannot export {}", args.results.display()))?;
    for p in &written {
        output::error_line(format_args!("wrote {}", p.display()));
    }
    Ok(ExitCode::SUCCESS)
}
