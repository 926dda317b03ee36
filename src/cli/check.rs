//! `planfig check`: validate scenes with exactly the rules the running commands apply.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;

use super::output;
use crate::scene::check_all;

/// Arguments of `planfig check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Scene files or directories of *.toml scenes.
    #[arg(value_name = "PATH", required = true)]
    paths: Vec<PathBuf>,
}

/// Two decimals, or three significant digits for lengths too small for two decimals.
fn length(v: f64) -> String {
    if v == 0.0 || v >= 0.01 {
        format!("{v:.2}")
    } else {
        format!("{v:.2e}")
    }
}

/// Validates every scene (including unique names across all of them), printing an `ok` line
/// per valid scene on stdout and every error on stderr; exit 2 if any scene is invalid.
pub fn check(args: &CheckArgs) -> Result<ExitCode> {
    let mut bad = 0;
    for result in check_all(&args.paths) {
        match result {
            Ok(s) => {
                let (kind, units) = match &s.robot {
                    Some(r) => (format!("{}D arm, {} joints", s.dim, r.dof()), "rad"),
                    None => (format!("{}D", s.dim), s.units.as_str()),
                };
                output::line(format_args!(
                    "ok {}: {} ({kind}, {} obstacles, start–goal {} {units})",
                    s.source.display(),
                    s.name,
                    s.obstacles.len(),
                    length(s.straight_line()),
                ))?
            }
            Err(e) => {
                output::error_line(format_args!("planfig: error: {e}"));
                bad += 1;
            }
        }
    }
    Ok(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}
