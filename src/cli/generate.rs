//! `planfig gen`: write generated scene files.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};

use super::output;
use crate::scene::generate::{ForestSpec, forest};

/// Arguments of `planfig gen`.
#[derive(Debug, clap::Args)]
pub struct GenArgs {
    #[command(subcommand)]
    kind: GenKind,
}

#[derive(Debug, clap::Subcommand)]
enum GenKind {
    /// Random circles (spheres) and boxes covering a fraction of a square (cubic) map, with
    /// start and goal kept free: a normal scene file.
    Forest(ForestArgs),
}

#[derive(Debug, clap::Args)]
struct ForestArgs {
    /// Dimension: 2 or 3.
    #[arg(long, default_value_t = 2)]
    dim: usize,
    /// Number of obstacles (half balls, half boxes).
    #[arg(long)]
    obstacles: usize,
    /// Seed of the placement.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Nominal covered fraction of the map, in (0, 0.6].
    #[arg(long, default_value_t = 0.2)]
    density: f64,
    /// Side of the map.
    #[arg(long, default_value_t = 1000.0)]
    size: f64,
    /// The scene file to write (replaced atomically).
    #[arg(long)]
    out: PathBuf,
}

/// Generates the scene and writes it.
pub fn gen_scene(args: &GenArgs) -> Result<ExitCode> {
    let GenKind::Forest(a) = &args.kind;
    crate::fsutil::check_output_file(&a.out)?;
    let spec = ForestSpec {
        dim: a.dim,
        obstacles: a.obstacles,
        seed: a.seed,
        density: a.density,
        size: a.size,
    };
    let (text, scene) = forest(&spec)?;
    crate::fsutil::write_atomic(&a.out, text.as_bytes())
        .with_context(|| format!("cannot write {}", a.out.display()))?;
    output::line(format_args!(
        "wrote {}: {} ({}D, {} obstacles)",
        a.out.display(),
        scene.name,
        scene.dim,
        scene.obstacles.len()
    ))?;
    Ok(ExitCode::SUCCESS)
}
