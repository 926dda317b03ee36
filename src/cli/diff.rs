//! `planfig diff`: perceptual comparison of two PNGs or two folders of PNGs.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use crate::diff::{self, Comparison, DEFAULT_TOLERANCE};
use crate::fsutil::write_atomic;
use crate::render::encode_png;

/// Arguments of `planfig diff`.
#[derive(Debug, clap::Args, Clone)]
pub struct DiffArgs {
    /// Expected PNG, or folder of PNGs.
    pub expected: PathBuf,
    /// Actual PNG, or folder of PNGs (paired with the expected ones by file name).
    pub actual: PathBuf,
    /// Largest accepted score (1 − similarity; 0 identical … 1 completely different).
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Write the difference image here (folder mode: a folder of <name>-difference.png).
    #[arg(long, value_name = "PATH")]
    pub diff_out: Option<PathBuf>,
}

fn write_difference(path: &Path, c: &Comparison) -> Result<()> {
    let png = encode_png(
        c.difference.width(),
        c.difference.height(),
        c.difference.as_raw(),
    )?;
    write_atomic(path, &png).with_context(|| format!("cannot write {}", path.display()))
}

fn verdict(c: &Comparison, tolerance: f64) -> &'static str {
    if c.score == 0.0 {
        "identical"
    } else if c.within(tolerance) {
        "within tolerance"
    } else {
        "DIFFERENT"
    }
}

/// `planfig diff`: exit 0 within tolerance, 1 beyond (or files missing/extra), 2 bad input.
pub fn run(args: &DiffArgs) -> Result<ExitCode> {
    if !args.tolerance.is_finite() || !(0.0..=1.0).contains(&args.tolerance) {
        bail!(
            "--tolerance must be between 0 and 1, got {}",
            args.tolerance
        );
    }
    let tol = args.tolerance;
    match (args.expected.is_dir(), args.actual.is_dir()) {
        (false, false) => {
            let c = diff::compare_files(&args.expected, &args.actual)?;
            if let Some(p) = &args.diff_out {
                write_difference(p, &c)?;
            }
            println!(
                "score {:.6} (tolerance {tol}): {}",
                c.score,
                verdict(&c, tol)
            );
            Ok(if c.within(tol) {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            })
        }
        (true, true) => folders(args, tol),
        (true, false) => bail!(
            "{} is a folder but {} is not",
            args.expected.display(),
            args.actual.display()
        ),
        (false, true) => bail!(
            "{} is a folder but {} is not",
            args.actual.display(),
            args.expected.display()
        ),
    }
}

fn folders(args: &DiffArgs, tol: f64) -> Result<ExitCode> {
    let r = diff::compare_dirs(&args.expected, &args.actual)?;
    let (mut bad_input, mut different) = (false, false);
    for p in &r.pairs {
        match &p.result {
            Ok(c) => {
                println!("{:<40} score {:.6}: {}", p.name, c.score, verdict(c, tol));
                different |= !c.within(tol);
                if let Some(dir) = &args.diff_out {
                    let stem = p.name.trim_end_matches(".png").trim_end_matches(".PNG");
                    write_difference(&dir.join(format!("{stem}-difference.png")), c)?;
                }
            }
            Err(e) => {
                eprintln!("planfig: error: {}: {e}", p.name);
                bad_input = true;
            }
        }
    }
    for m in &r.missing {
        println!("{m:<40} missing from {}", args.actual.display());
    }
    for x in &r.extra {
        println!(
            "{x:<40} extra in {} (not in {})",
            args.actual.display(),
            args.expected.display()
        );
    }
    different |= !r.missing.is_empty() || !r.extra.is_empty();
    println!(
        "{} compared, {} missing, {} extra (tolerance {tol})",
        r.pairs.len(),
        r.missing.len(),
        r.extra.len()
    );
    Ok(if bad_input {
        ExitCode::from(2)
    } else if different {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
