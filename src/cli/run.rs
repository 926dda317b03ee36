use std::io::IsTerminal;
use std::process::ExitCode;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};

use super::ExperimentArgs;
use crate::experiment::{self, Metadata, Results, RunOptions, output};
use crate::scene::{self, Scene};

/// Arguments of `planfig run`.
pub type RunArgs = ExperimentArgs;

impl ExperimentArgs {
    /// The overrides these arguments make.
    pub fn options(&self) -> RunOptions {
        RunOptions {
            runs: self.runs,
            seed: self.seed,
            planners: self.planners.clone(),
        }
    }
}

/// Runs every (already validated) scene on a pool of `--threads` workers.
pub fn execute(scenes: Vec<Scene>, args: &ExperimentArgs) -> Result<Results> {
    let opts = args.options();
    let total: u64 = scenes
        .iter()
        .map(|s| {
            let (p, runs, _) = experiment::plan_for(s, &opts);
            p.len() as u64 * u64::from(runs)
        })
        .sum();
    let threads = args.threads.map_or(0, usize::from);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start worker threads")?;
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template("{spinner} running {pos}/{len} plans {wide_bar} {eta}")
                .expect("static template"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let runs = pool.install(|| experiment::run_all(&scenes, &opts, &|| bar.inc(1)));
    bar.finish_and_clear();
    Ok(Results {
        metadata: Metadata::collect(pool.current_num_threads()),
        scenes,
        runs,
    })
}

/// `planfig run`.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    // Validate everything before anything runs or is written.
    let results = execute(scene::load_all(&args.scenes)?, args)?;
    output::write_results(&args.out, &results)?;
    for s in results.summaries() {
        let len = s
            .stat("length_smoothed")
            .map_or("-".into(), |st| format!("{:.2}", st.mean));
        let t = s
            .stat("time_s")
            .map_or("-".into(), |st| format!("{:.1}", st.median * 1e6));
        eprintln!(
            "{:<20} {:<9} {}/{} solved, median time {} µs, mean smoothed length {} mm",
            s.scene,
            s.planner.name(),
            s.successes,
            s.runs,
            t,
            len
        );
    }
    eprintln!("wrote {}", args.out.join("results.json").display());
    Ok(ExitCode::SUCCESS)
}
