//! `planfig diff`: perceptual comparison of two PNGs or two folders of PNGs.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};

use super::output;
use crate::diff::{self, Comparison, DEFAULT_TOLERANCE};
use crate::fsutil::{check_output_file, write_atomic};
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

/// `path` made absolute with every symbolic link resolved; for a path that does not exist
/// yet, its (resolved) parent joined with its file name. `None` when not even that resolves.
fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let parent = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(parent.canonicalize().ok()?.join(path.file_name()?))
}

/// Refuses a `--diff-out` that resolves to one of the inputs: writing the difference there
/// would overwrite the expected or actual image (or, in folder mode, add files to a compared
/// folder).
fn refuse_input_as_output(args: &DiffArgs, what: &str) -> Result<()> {
    let Some(out) = &args.diff_out else {
        return Ok(());
    };
    let Some(resolved_out) = resolved(out) else {
        return Ok(());
    };
    for (role, input) in [("expected", &args.expected), ("actual", &args.actual)] {
        if resolved(input).is_some_and(|r| r == resolved_out) {
            bail!(
                "--diff-out {} is the {role} {what} {}; write the difference elsewhere",
                out.display(),
                input.display()
            );
        }
    }
    Ok(())
}

/// For animations: which frame gave the score.
fn worst_frame(c: &Comparison) -> String {
    match c.frame {
        Some((k, n)) => format!(" (worst frame {} of {n})", k + 1),
        None => String::new(),
    }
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
            crate::number::shortest(args.tolerance)
        );
    }
    let tol = args.tolerance;
    match (args.expected.is_dir(), args.actual.is_dir()) {
        (false, false) => {
            refuse_input_as_output(args, "image")?;
            if let Some(p) = &args.diff_out {
                check_output_file(p)?;
            }
            let c = diff::compare_files(&args.expected, &args.actual)?;
            if let Some(p) = &args.diff_out {
                write_difference(p, &c)?;
            }
            output::line(format_args!(
                "score {:.6} (tolerance {tol}): {}{}",
                c.score,
                verdict(&c, tol),
                worst_frame(&c)
            ))?;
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
    refuse_input_as_output(args, "folder")?;
    let r = diff::compare_dirs(&args.expected, &args.actual)?;
    let difference_path = |dir: &Path, name: &str| {
        let stem = name.trim_end_matches(".png").trim_end_matches(".PNG");
        dir.join(format!("{stem}-difference.png"))
    };
    // Every difference image's path is checked before any is written.
    if let Some(dir) = &args.diff_out {
        if std::fs::metadata(dir).is_ok_and(|m| !m.is_dir()) {
            bail!(
                "--diff-out {} exists and is not a folder (in folder mode it names the folder \
                 of the difference images)",
                dir.display()
            );
        }
        for p in r.pairs.iter().filter(|p| p.result.is_ok()) {
            check_output_file(&difference_path(dir, &p.name))?;
        }
    }
    let (mut bad_input, mut different) = (false, false);
    for p in &r.pairs {
        match &p.result {
            Ok(c) => {
                output::line(format_args!(
                    "{:<40} score {:.6}: {}{}",
                    p.name,
                    c.score,
                    verdict(c, tol),
                    worst_frame(c)
                ))?;
                different |= !c.within(tol);
                if let Some(dir) = &args.diff_out {
                    write_difference(&difference_path(dir, &p.name), c)?;
                }
            }
            Err(e) => {
                output::error_line(format_args!("planfig: error: {}: {e}", p.name));
                bad_input = true;
            }
        }
    }
    for m in &r.missing {
        output::line(format_args!(
            "{m:<40} missing from {}",
            args.actual.display()
        ))?;
    }
    for x in &r.extra {
        output::line(format_args!(
            "{x:<40} extra in {} (not in {})",
            args.actual.display(),
            args.expected.display()
        ))?;
    }
    different |= !r.missing.is_empty() || !r.extra.is_empty();
    output::line(format_args!(
        "{} compared, {} missing, {} extra (tolerance {tol})",
        r.pairs.len(),
        r.missing.len(),
        r.extra.len()
    ))?;
    Ok(if bad_input {
        ExitCode::from(2)
    } else if different {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
