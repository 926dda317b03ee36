use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};

use super::ExperimentArgs;
use crate::experiment::shard::{Shard, ShardInfo, fingerprint};
use crate::experiment::stream::{self, RunStream, STREAM_ABOVE, Streamed};
use crate::experiment::{
    self, KeepPaths, MAX_RUNS, Metadata, Metric, Results, RunOptions, Summary,
};
use crate::fsutil::OutputDir;
use crate::planner::PlannerId;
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
    /// Reads the `--external` files and the scenes, resolves the overrides, and starts
    /// every external planner's command once: everything that can fail before a run (a
    /// command that cannot start is an error naming it).
    pub fn load(&self) -> Result<(Vec<Scene>, RunOptions)> {
        let mut set = scene::ExternalSet::load_files(&self.external)?;
        let scenes = scene::load_all_with(&self.scenes, &mut set)?;
        let opts = set.scope(|| self.options())?;
        let pairs = scenes.iter().flat_map(|s| {
            let (planners, _) = experiment::plan_for(s, &opts);
            planners.into_iter().map(move |(p, _)| (s, p))
        });
        experiment::external::check_start(pairs)?;
        Ok((scenes, opts))
    }

    /// The overrides these arguments make, validated (planner names resolve among the
    /// planners in scope).
    pub fn options(&self) -> Result<RunOptions> {
        for (flag, v) in [
            ("--max-time", self.max_time),
            ("--budget-time", self.budget_time),
        ] {
            if let Some(t) = v
                && !(t.is_finite() && t > 0.0 && t <= MAX_TIME_S)
            {
                bail!(
                    "{flag} must be a positive number of seconds, at most {MAX_TIME_S:e}, got {}",
                    crate::number::shortest(t)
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
        let planners = match &self.planners {
            None => None,
            Some(names) => Some(
                names
                    .iter()
                    .map(|n| {
                        n.parse()
                            .map_err(|e: String| anyhow::anyhow!("--planners: {e}"))
                    })
                    .collect::<Result<Vec<PlannerId>>>()?,
            ),
        };
        Ok(RunOptions {
            runs: self.runs,
            seed: self.seed,
            planners,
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

/// What an experiment produced: results held in memory, or records streamed into the output
/// folder ([`crate::experiment::stream`]).
#[derive(Debug)]
pub enum Executed {
    /// Every record in memory.
    Memory(Results),
    /// Records in `runs.jsonl`; the results hold the figure runs.
    Streamed(Streamed),
}

impl Executed {
    /// The results (only the figure runs' records when streamed).
    pub fn results(&self) -> &Results {
        match self {
            Executed::Memory(r) => r,
            Executed::Streamed(s) => &s.results,
        }
    }

    /// The summaries per scene × planner.
    pub fn summaries(&self) -> Vec<Summary> {
        match self {
            Executed::Memory(r) => r.summaries(),
            Executed::Streamed(s) => s.summaries.clone(),
        }
    }

    /// The number of runs made.
    pub fn runs(&self) -> u64 {
        match self {
            Executed::Memory(r) => r.runs.len() as u64,
            Executed::Streamed(s) => s.results.runs_file.as_ref().map_or(0, |f| f.runs),
        }
    }

    /// The result files as artifacts (those a stream wrote are already in place).
    pub fn artifacts(&self) -> Result<Vec<report::Artifact>> {
        match self {
            Executed::Memory(r) => report::result_artifacts(r),
            Executed::Streamed(s) => report::streamed_artifacts(s),
        }
    }

    /// The complete results: a streamed run's records are read back from `dir`, where the
    /// stream wrote them (for the report, which charts every run).
    pub fn into_complete(self, dir: &Path) -> Result<Results> {
        match self {
            Executed::Memory(r) => Ok(r),
            Executed::Streamed(s) => {
                let mut results = s.results;
                if let Some(f) = &results.runs_file {
                    results.runs = stream::read_runs(&dir.join(&f.path), f, &results.planners)?;
                }
                Ok(results)
            }
        }
    }
}

/// Runs every (already validated) scene with the (validated) overrides on a pool of worker
/// threads. Above [`STREAM_ABOVE`] runs, or with `--stream`, the records are streamed into
/// `dir` (the output's staging folder) as they finish.
pub fn execute(
    scenes: Vec<Scene>,
    args: &ExperimentArgs,
    opts: &RunOptions,
    shard: Option<Shard>,
    dir: &Path,
) -> Result<Executed> {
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
    let time_limited = scenes.iter().any(|s| {
        let (planners, _) = experiment::plan_for(s, opts);
        planners.iter().any(|(p, _)| {
            s.planner.max_time_s.is_some()
                || p.info().stopping == crate::planner::Stopping::Anytime
                    && s.planner.budget_time_s.is_some()
        })
    });
    // The default follows the whole experiment, so that shards keep what an unsharded run keeps.
    let keep = args.keep_paths.unwrap_or(KeepPaths::default_for(all));
    let mut metadata = Metadata::collect(pool.current_num_threads(), time_limited);
    metadata.shard = shard.map(|shard| ShardInfo {
        shard,
        fingerprint: fingerprint(&scenes, opts, keep),
        groups: experiment::job_groups(&scenes, opts),
        keep_paths: Some(keep.name().to_string()),
    });
    let progress = || bar.inc(1);
    if args.stream || total > STREAM_ABOVE {
        let mut stream = RunStream::create(dir, keep)?;
        pool.install(|| {
            experiment::run_each(&scenes, opts, shard, &progress, &mut |r, t| {
                stream.push(r, t)
            })
        })?;
        bar.finish_and_clear();
        return Ok(Executed::Streamed(stream.finish(metadata, scenes, None)?));
    }
    let (runs, figure_runs) = pool.install(|| experiment::run_all(&scenes, opts, shard, &progress));
    bar.finish_and_clear();
    let mut results = Results::new(metadata, scenes, runs, figure_runs);
    results.drop_paths(keep);
    Ok(Executed::Memory(results))
}

/// Prints one line per scene × planner.
pub fn announce(summaries: &[Summary], scenes: &[Scene]) {
    for s in summaries {
        let units = scenes
            .iter()
            .find(|sc| sc.name == s.scene)
            .map_or("", |sc| sc.path_units());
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
    let (scenes, opts) = args_x.load()?;
    let out = OutputDir::begin(&args_x.out)?;
    let executed = execute(scenes, args_x, &opts, shard, out.path())?;
    let artifacts = executed.artifacts()?;
    report::write_generation(out.path(), &artifacts, &ArtifactKind::ALL)?;
    out.commit()?;
    announce(&executed.summaries(), &executed.results().scenes);
    if let Some(s) = shard {
        eprintln!(
            "wrote {} (shard {}/{}: {} runs; put the shards together with planfig merge)",
            args_x.out.join("results.json").display(),
            s.index,
            s.count,
            executed.runs()
        );
    } else {
        eprintln!("wrote {}", args_x.out.join("results.json").display());
    }
    Ok(ExitCode::SUCCESS)
}
