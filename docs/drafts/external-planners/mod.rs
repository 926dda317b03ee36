//! External planners over the process protocol (version 1, see the README): one process
//! per scene × planner × worker thread, each solving the problems sent to it one at a
//! time. Everything a planner answers is checked ([`verify`]) and post-processed like a
//! built-in planner's path; every failure is a failed run with its own status, never a
//! hang or an abort.

pub mod process;
pub mod protocol;
pub mod verify;

use std::collections::HashMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use rand::Rng;

use super::record::RunRecord;
use super::{RecordedTree, seed};
use crate::geometry::Space;
use crate::planner::{PlanStatus, PlannerId};
use crate::scene::{ExternalSpec, Scene};
use process::{Launch, Process, Read1, describe_exit};
use protocol::{DEFAULT_LIMIT_S, LineError, ProblemTemplate};

/// Time allowed past a problem's limit before the process group is killed (the answer
/// of a planner that stops at its limit is still on its way).
pub const KILL_GRACE_S: f64 = 0.25;

/// Time a planner gets to exit after its standard input is closed.
pub const EXIT_GRACE: Duration = Duration::from_millis(500);

/// Failures of one scene × planner reported on standard error; later ones are only in
/// the results.
const WARN_PER_GROUP: u32 = 5;

/// A planner that could not be started at all (before any run: exit 2).
#[derive(Debug, thiserror::Error)]
#[error("external planner {planner:?} ({declared}): cannot start `{command}`: {error}")]
pub struct StartError {
    /// The planner.
    pub planner: String,
    /// The command as given.
    pub command: String,
    /// Where it was declared.
    pub declared: String,
    /// Why.
    pub error: String,
}

/// How the external planners of an experiment are started: per scene, the launches of the
/// planners it runs that are not built in.
#[derive(Debug, Default)]
pub struct Externals {
    launches: HashMap<(usize, PlannerId), Launch>,
    templates: HashMap<usize, ProblemTemplate>,
}

/// The live processes of an experiment, by worker thread, scene and planner.
#[derive(Default)]
pub struct Pool {
    externals: Externals,
    live: Mutex<HashMap<(usize, usize, PlannerId), Process>>,
    warned: Mutex<HashMap<(usize, PlannerId), u32>>,
}

/// The declaration of `planner` for `scene`: the scene's own, else the command's
/// (`--external`).
pub fn spec_for<'a>(
    scene: &'a Scene,
    extra: &'a [ExternalSpec],
    planner: PlannerId,
) -> Option<&'a ExternalSpec> {
    scene
        .external
        .iter()
        .chain(extra)
        .find(|s| s.planner == planner)
}

impl Externals {
    /// The launches of the (scene, planner) pairs given that are not built in, each
    /// started once here and closed again, so that a command that cannot start fails
    /// before any run.
    pub fn prepare(
        scenes: &[Scene],
        extra: &[ExternalSpec],
        pairs: impl IntoIterator<Item = (usize, PlannerId)>,
    ) -> Result<Externals, StartError> {
        let mut out = Externals::default();
        let mut checked: Vec<Launch> = Vec::new();
        for (i, planner) in pairs {
            if planner.builtin().is_some() || out.launches.contains_key(&(i, planner)) {
                continue;
            }
            let scene = &scenes[i];
            let spec = spec_for(scene, extra, planner).ok_or_else(|| StartError {
                planner: planner.name().into(),
                command: String::new(),
                declared: scene.source.display().to_string(),
                error: "no [[external]] table declares it".into(),
            })?;
            let launch = spec.launch.clone();
            if !checked.contains(&launch) {
                match Process::start(&launch) {
                    Ok(p) => p.close(Duration::ZERO),
                    Err(e) => {
                        return Err(StartError {
                            planner: planner.name().into(),
                            command: launch.shown(),
                            declared: spec.declared_in.display().to_string(),
                            error: e.to_string(),
                        });
                    }
                }
                checked.push(launch.clone());
            }
            if let std::collections::hash_map::Entry::Vacant(v) = out.templates.entry(i) {
                let t = ProblemTemplate::new(scene).map_err(|e| StartError {
                    planner: planner.name().into(),
                    command: launch.shown(),
                    declared: spec.declared_in.display().to_string(),
                    error: format!("cannot serialise the scene: {e}"),
                })?;
                v.insert(t);
            }
            out.launches.insert((i, planner), launch);
        }
        Ok(out)
    }
}

/// What one external query gave, before post-processing.
pub struct Answer<const D: usize> {
    /// The verified path (start and goal exact), on success.
    pub path: Option<Vec<crate::geometry::Point<D>>>,
    /// The run's status.
    pub status: PlanStatus,
    /// Why it failed, in one line.
    pub reason: Option<String>,
    /// planfig's wall clock from sending the problem to reading the answer, seconds.
    pub plan_time_s: f64,
    /// The planner's own `plan_time_s`, when it sent one.
    pub reported_plan_time_s: Option<f64>,
    /// The planner's counters.
    pub iterations: u64,
    /// The planner's collision checks.
    pub collision_checks: u64,
    /// Its trees, checked.
    pub trees: Vec<RecordedTree>,
    /// Its cost trace, checked.
    pub cost_trace: Vec<crate::planner::TracePoint>,
}

impl<const D: usize> Answer<D> {
    fn failed(status: PlanStatus, reason: String, plan_time_s: f64) -> Answer<D> {
        Answer {
            path: None,
            status,
            reason: Some(reason),
            plan_time_s,
            reported_plan_time_s: None,
            iterations: 0,
            collision_checks: 0,
            trees: Vec::new(),
            cost_trace: Vec::new(),
        }
    }
}

impl Pool {
    /// A pool for these launches.
    pub fn new(externals: Externals) -> Pool {
        Pool {
            externals,
            ..Pool::default()
        }
    }

    /// Closes every process (standard input first, then the group after a grace).
    pub fn close(self) {
        let live = self.live.into_inner().unwrap_or_else(|e| e.into_inner());
        for (_, p) in live {
            p.close(EXIT_GRACE);
        }
    }

    /// Solves run `run` of `planner` on scene `index` with its external process, with the
    /// run's stream `rng` (the problem's seed is its first number).
    pub fn solve<const D: usize>(
        &self,
        index: usize,
        scene: &Scene,
        world: &impl Space<D>,
        planner: PlannerId,
        run: u32,
        rng: &mut impl Rng,
    ) -> Answer<D> {
        let problem_seed: u64 = rng.next_u64();
        let (Some(launch), Some(template)) = (
            self.externals.launches.get(&(index, planner)),
            self.externals.templates.get(&index),
        ) else {
            return Answer::failed(
                PlanStatus::StartFailed,
                format!("{planner} was not prepared for scene {}", scene.name),
                0.0,
            );
        };
        let key = (rayon::current_thread_index().unwrap_or(usize::MAX), index, planner);
        let taken = self
            .live
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(&key);
        let mut proc = match taken {
            Some(p) => p,
            None => match Process::start(launch) {
                Ok(p) => p,
                Err(e) => {
                    return self.warn(
                        index,
                        scene,
                        planner,
                        run,
                        Answer::failed(
                            PlanStatus::StartFailed,
                            format!("cannot start `{}`: {e}", launch.shown()),
                            0.0,
                        ),
                    );
                }
            },
        };
        let line = template.line(planner.name(), run, problem_seed);
        let limit = scene.planner.max_time_s.unwrap_or(DEFAULT_LIMIT_S);
        let (answer, keep) = exchange(&mut proc, &line, limit, |bytes, took| {
            verify::answer::<D>(scene, world, bytes, took, limit)
        });
        if keep {
            self.live
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .insert(key, proc);
        } else {
            proc.kill();
        }
        if answer.reason.is_some() {
            return self.warn(index, scene, planner, run, answer);
        }
        answer
    }

    fn warn<const D: usize>(
        &self,
        index: usize,
        scene: &Scene,
        planner: PlannerId,
        run: u32,
        answer: Answer<D>,
    ) -> Answer<D> {
        let mut w = self.warned.lock().unwrap_or_else(|e| e.into_inner());
        let n = w.entry((index, planner)).or_default();
        *n += 1;
        if *n <= WARN_PER_GROUP {
            eprintln!(
                "planfig: warning: scene {}, planner {planner}, run {run}: {}: {}{}",
                scene.name,
                answer.status.name(),
                answer.reason.as_deref().unwrap_or(""),
                if *n == WARN_PER_GROUP {
                    " (further failures of this planner on this scene are in the results only)"
                } else {
                    ""
                }
            );
        }
        answer
    }
}

/// Sends one problem and reads its answer within `limit` (+ [`KILL_GRACE_S`]); `check`
/// turns an answer line and planfig's time into the answer. Also says whether the process
/// can take the next problem.
fn exchange<const D: usize>(
    proc: &mut Process,
    line: &str,
    limit: f64,
    check: impl FnOnce(&[u8], f64) -> Answer<D>,
) -> (Answer<D>, bool) {
    let t0 = Instant::now();
    let deadline = t0 + Duration::from_secs_f64(limit + KILL_GRACE_S);
    let sent = proc.send(line);
    let got = proc.read(deadline);
    let took = t0.elapsed().as_secs_f64();
    let stderr = |p: &Process| {
        let t = p.stderr_tail();
        if t.is_empty() {
            String::new()
        } else {
            format!("; its stderr ends: {t}")
        }
    };
    let gone = |p: &mut Process, what: &str| {
        let status = p.wait_exit(Duration::from_millis(200));
        let crashed = status.is_none_or(|s| !s.success());
        let why = format!("{what}: the planner {}{}", describe_exit(status), stderr(p));
        if crashed {
            (Answer::failed(PlanStatus::Crashed, why, took), false)
        } else {
            (Answer::failed(PlanStatus::NoAnswer, why, took), false)
        }
    };
    match got {
        None => {
            proc.kill();
            let why = format!(
                "no answer within {} s (max_time_s {}); its process group was killed{}",
                crate::number::shortest(limit + KILL_GRACE_S),
                crate::number::shortest(limit),
                stderr(proc)
            );
            (Answer::failed(PlanStatus::Timeout, why, took), false)
        }
        Some(Read1::Eof) => gone(
            proc,
            if sent {
                "no answer (its standard output closed)"
            } else {
                "it stopped reading its standard input"
            },
        ),
        Some(Read1::Error(e)) => gone(proc, &format!("cannot read its answer ({e})")),
        Some(Read1::Oversize) => {
            let why = format!(
                "answered a line over {} MiB{}",
                protocol::MAX_LINE_BYTES >> 20,
                stderr(proc)
            );
            (Answer::failed(PlanStatus::Oversize, why, took), false)
        }
        Some(Read1::Line(bytes)) => {
            let answer = check(&bytes, took);
            // After an answer that is not a result, the stream is out of step: restart.
            let keep = !matches!(answer.status, PlanStatus::NotJson | PlanStatus::BadAnswer);
            let answer = match answer.status {
                PlanStatus::NotJson | PlanStatus::BadAnswer => Answer {
                    reason: answer.reason.map(|r| format!("{r}{}", stderr(proc))),
                    ..answer
                },
                _ => answer,
            };
            (answer, keep)
        }
    }
}

/// The record of an external run: the answer, post-processed like a built-in's path.
pub fn record<const D: usize>(
    scene: &Scene,
    world: &impl Space<D>,
    planner: PlannerId,
    run: u32,
    seed: u64,
    answer: Answer<D>,
    rng: &mut impl Rng,
) -> (RunRecord, Vec<RecordedTree>) {
    let _ = seed::run_rng;
    super::runner::external_record(scene, world, planner, run, seed, answer, rng)
}

/// Parses a line into a result, classifying what is not one.
pub fn classify(line: &[u8]) -> Result<protocol::ResultMessage, (PlanStatus, String)> {
    protocol::parse_result(line).map_err(|e| match e {
        LineError::NotJson(m) => (PlanStatus::NotJson, m),
        LineError::BadAnswer(m) => (PlanStatus::BadAnswer, m),
    })
}
