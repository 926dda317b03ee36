//! `planfig report`: rebuild the charts, `report.html` and `manifest.json` from saved results.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;

use crate::experiment::output;
use crate::report::{self, ReportOptions};

/// Arguments of `planfig report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The results file written by `planfig run` or `planfig figures`.
    #[arg(long, default_value = "out/results.json")]
    pub results: PathBuf,
    /// Output directory (default: the directory of --results).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl ReportArgs {
    /// The output directory in effect.
    pub fn out_dir(&self) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| match self.results.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            })
    }
}

/// Writes the report for `results` into `dir` and prints where it went.
pub fn write_and_announce(
    results: &crate::experiment::Results,
    dir: &Path,
    opts: &ReportOptions,
) -> Result<()> {
    let manifest = report::write_report(results, dir, opts)?;
    let charts = manifest
        .artifacts
        .iter()
        .filter(|a| a.kind == report::ArtifactKind::Chart)
        .count();
    let figures = manifest
        .artifacts
        .iter()
        .filter(|a| a.kind == report::ArtifactKind::Figure)
        .count();
    eprintln!(
        "wrote {} ({charts} chart files, {figures} figure files embedded or listed) and {}",
        dir.join("report.html").display(),
        dir.join("manifest.json").display()
    );
    Ok(())
}

/// `planfig report`.
pub fn report(args: &ReportArgs) -> Result<ExitCode> {
    let results = output::read_results(&args.results)?;
    write_and_announce(&results, &args.out_dir(), &ReportOptions::default())?;
    Ok(ExitCode::SUCCESS)
}
