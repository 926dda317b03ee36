use std::io::IsTerminal;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};

use super::ExperimentArgs;
use crate::experiment::shard::{Shard, ShardInfo, fingerprint};
use crate::experiment::{self, KeepPaths, MAX_RUNS, Metadata, Metric, Results, RunOptions};
use crate::fsutil::OutputDir;
use crate::report::{self, ArtifactKind};
use crate::scene::limits::{MAX_ITERATIONS, MAX_TIME_S};
use crate::scene::{self, Scene};

/// Arguments of `planfig run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub experiment: ExperimentArgs,
    /// Run only shard I of N (0-based) of the (scene, planner, run) jobs, for a cluster:
    /// `I/N`, or `auto` to take them from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT
    /// (or _MIN/_MAX) or JOB_COMPLETION_INDEX with --shard-count. Put the shards together
    /// with `planfig merge`.
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// The number of shards for `--shard auto` (a Kubernetes Indexed Job's completions).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub shard_count: Option<u32>,
}

impl RunArgs {
    /// The shard to run, if any.
    pub fn shard(&self) -> Result<Option<Shard>> {
        let shard = match self.shard.as_deref() {
            None => {
                if self.shard_count.is_some() {
                    bail!("--shard-count needs --shard auto");
                }
                return Ok(None);
            }
            Some("auto") => Shard::from_env(|k| std::env::var(k).ok(), self.shard_count)?,
            Some(s) => {
                if self.shard_count.is_some() {
                    bail!("--shard-count goes with --shard auto, not --shard {s}");
                }
                Shard::parse(s)?
            }
        };
        Ok(Some(shard))
    }
}

/// Most worker threads per core (more only adds contention).
pub const THREADS_PER_CORE: usize = 4;

impl ExperimentArgs {
    /// The overrides these arguments make, validated.
    pub fn options(&self) -> Result<RunOptions> {
        for (flag, v) in [
            ("--max-time", self.max_time),
            ("--budget-time", self.budget_time),
        ] {
            if let Some(t) = v
                && !(t.is_finite() && t > 0.0 && t <= MAX_TIME_S)
            {
                let shown = if t.is_finite() && (t.abs() >= 1e6 || (t != 0.0 && t.abs() < 1e-3)) {
                    format!("{t:e}")
                } else {
                    t.to_string()
                };
                bail!(
                    "{flag} must be a positive number of seconds, at most {MAX_TIME_S:e}, got {shown}"
                );
            }
        }
        if let Some(n) = self.budget_iterations
            && n > MAX_ITERATIONS
        {
            bail!(
                "--budget-iterations must be at most {MAX_ITERATIONS} (the tree is held in memory), got {n}"
            );
        }
        Ok(RunOptions {
            runs: self.runs,
            seed: self.seed,
            planners: self.planners.clone(),
            max_time_s: self.max_time,
            budget_iterations: self.budget_iterations,
            budget_time_s: self.budget_time,
        })
    }

    /// The worker-thread count in effect: `--threads` (or all cores), capped at
    /// [`THREADS_PER_CORE`] × the cores and at the number of runs; says so when it caps.
    pub fn threads(&self, runs: u64) -> usize {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let cap = (THREADS_PER_CORE * cores).min(usize::try_from(runs.max(1)).unwrap_or(1));
        match self.threads.map(usize::from) {
            Some(t) if t > cap => {
                eprintln!(
                    "planfig: note: --threads {t} capped at {cap} ({THREADS_PER_CORE} × {cores} cores, {runs} runs)"
                );
                cap
            }
            Some(t) => t,
            None => cores.min(cap),
        }
    }
}

/// Runs every (already validated) scene with the (validated) overrides on a pool of worker
/// threads.
pub fn execute(
    scenes: Vec<Scene>,
    args: &ExperimentArgs,
    opts: &RunOptions,
    shard: Option<Shard>,
) -> Result<Results> {
    let scenes: Vec<Scene> = scenes.iter().map(|s| opts.apply(s)).collect();
    let all = experiment::total_runs(&scenes, opts);
    let total = shard.map_or(all, |s| experiment::shard_runs(all, s));
    if total > MAX_RUNS {
        bail!(
            "{total} runs requested (scenes × planners × runs); one command makes at most {MAX_RUNS}: \
             lower --runs, split the scenes or shard the run (--shard I/N)"
        );
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads(total))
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
    let (runs, figure_runs) =
        pool.install(|| experiment::run_all(&scenes, opts, shard, &|| bar.inc(1)));
    bar.finish_and_clear();
    let time_limited = scenes.iter().any(|s| {
        let (planners, _) = experiment::plan_for(s, opts);
        planners.iter().any(|(p, _)| {
            s.planner.max_time_s.is_some()
                || p.info().stopping == crate::planner::Stopping::Anytime
                    && s.planner.budget_time_s.is_some()
        })
    });
    let mut metadata = Metadata::collect(pool.current_num_threads(), time_limited);
    metadata.shard = shard.map(|shard| ShardInfo {
        shard,
        fingerprint: fingerprint(&scenes, opts),
        groups: experiment::job_groups(&scenes, opts),
    });
    let mut results = Results::new(metadata, scenes, runs, figure_runs);
    let keep = args.keep_paths.unwrap_or(KeepPaths::default_for(total));
    results.drop_paths(keep);
    Ok(results)
}

/// Prints one line per scene × planner.
pub fn announce(results: &Results) {
    for s in results.summaries() {
        let units = results.scene(&s.scene).map_or("", |sc| sc.units.as_str());
        let len = s
            .stat(Metric::LengthSmoothed)
            .map_or("-".into(), |st| format!("{:.2}", st.mean));
        let t = s
            .stat(Metric::TimeS)
            .map_or("-".into(), |st| format!("{:.1}", st.median * 1e6));
        eprintln!(
            "{:<20} {:<9} {}/{} solved, median time {} µs, mean smoothed length {} {units}",
            s.scene,
            s.planner.name(),
            s.successes,
            s.runs,
            t,
            len
        );
    }
}

/// `planfig run`.
pub fn run(args: &RunArgs) -> Result<ExitCode> {
    // Validate everything and take the output folder before anything runs.
    let shard = args.shard()?;
    let args_x = &args.experiment;
    let scenes = scene::load_all(&args_x.scenes)?;
    let opts = args_x.options()?;
    let out = OutputDir::begin(&args_x.out)?;
    let results = execute(scenes, args_x, &opts, shard)?;
    let artifacts = report::result_artifacts(&results)?;
    report::write_generation(out.path(), &artifacts, &ArtifactKind::ALL)?;
    out.commit()?;
    announce(&results);
    if let Some(s) = shard {
        eprintln!(
            "wrote {} (shard {}/{}: {} runs; put the shards together with planfig merge)",
            args_x.out.join("results.json").display(),
            s.index,
            s.count,
            results.runs.len()
        );
    } else {
        eprintln!("wrote {}", args_x.out.join("results.json").display());
    }
    Ok(ExitCode::SUCCESS)
}
