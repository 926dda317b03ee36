use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;

use crate::scene::{Scene, collect_scene_paths};

/// Arguments of `planfig check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Scene files or directories of *.toml scenes.
    #[arg(value_name = "PATH", required = true)]
    paths: Vec<PathBuf>,
}

/// Validates every scene, printing `ok` lines on stdout and errors on stderr; exit 2 if any
/// scene is invalid.
pub fn check(args: &CheckArgs) -> Result<ExitCode> {
    let mut bad = 0;
    for path in collect_scene_paths(&args.paths)? {
        match Scene::load(&path) {
            Ok(s) => println!(
                "ok {}: {} ({}D, {} obstacles, start–goal {:.2} mm)",
                path.display(),
                s.name,
                s.dim,
                s.obstacles.len(),
                s.straight_line()
            ),
            Err(e) => {
                eprintln!("planfig: error: {e}");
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
