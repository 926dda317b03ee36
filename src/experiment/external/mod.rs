//! External planners over the process protocol (version 1, see the README): one process
//! per scene × planner × worker thread, each solving the problems sent to it one at a
//! time, in order. Everything a planner answers is checked ([`verify`]) and post-processed
//! like a built-in planner's path ([`record`]); every failure is a failed run with its own
//! status and a one-line reason, never a hang or an abort.

pub mod process;
pub mod protocol;
mod record;
pub mod verify;

use std::collections::HashMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::geometry::{Point, Space};
use crate::number::shortest;
use crate::planner::{PlanStatus, PlannerId, TracePoint};
use crate::scene::{ExternalSpec, Launch, Scene};
use process::{Process, Read1, describe_exit};
use protocol::{DEFAULT_LIMIT_S, LineError, ProblemTemplate};
pub use record::{Query, run};

use super::RecordedTree;

/// Time allowed past a problem's limit before the process group is killed (the answer
/// of a planner that stops at its limit is still on its way).
pub const KILL_GRACE_S: f64 = 0.25;

/// Time the planners get to exit after their standard input is closed at the end.
pub const EXIT_GRACE: Duration = Duration::from_millis(500);

/// Time a new process gets to read its first problem (its start-up, not timed).
pub const START_LIMIT: Duration = Duration::from_secs(30);

/// Failures of one scene × planner reported on standard error; later ones are only in
/// the results.
const WARN_PER_GROUP: u32 = 5;

/// A planner that could not be started at all (before any run: exit 2).
#[derive(Debug, thiserror::Error)]
#[error("external planner {planner:?} (declared in {declared}): cannot start `{command}`: {error}")]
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

/// The declaration of `planner` for `scene`: its own `[[external]]` table or the
/// command's `--external` one.
pub fn spec_for(scene: &Scene, planner: PlannerId) -> Option<&ExternalSpec> {
    scene.external.iter().find(|s| s.planner == planner)
}

/// Starts the command of every external planner the scenes run (each command once, then
/// closed again), so that one that cannot start fails the command before any run.
pub fn check_start<'a>(
    pairs: impl IntoIterator<Item = (&'a Scene, PlannerId)>,
) -> Result<(), StartError> {
    let mut checked: Vec<Launch> = Vec::new();
    for (scene, planner) in pairs {
        if planner.builtin().is_some() {
            continue;
        }
        let Some(spec) = spec_for(scene, planner) else {
            return Err(StartError {
                planner: planner.name().into(),
                command: String::new(),
                declared: scene.source.display().to_string(),
                error: format!(
                    "no [[external]] table of scene {} or of --external declares it",
                    scene.name
                ),
            });
        };
        if checked.contains(&spec.launch) {
            continue;
        }
        match Process::start(&spec.launch) {
            Ok(p) => p.close(Duration::ZERO),
            Err(e) => {
                return Err(StartError {
                    planner: planner.name().into(),
                    command: spec.launch.shown(),
                    declared: spec.declared_in.display().to_string(),
                    error: e.to_string(),
                });
            }
        }
        checked.push(spec.launch.clone());
    }
    Ok(())
}

/// What one external query gave, before post-processing.
pub struct Answer<const D: usize> {
    /// The verified path (start and goal exact), on success.
    pub path: Option<Vec<Point<D>>>,
    /// The run's status.
    pub status: PlanStatus,
    /// Why it failed, in one line.
    pub reason: Option<String>,
    /// planfig's wall clock from sending the problem to reading the answer, seconds.
    pub plan_time_s: f64,
    /// The planner's own `plan_time_s`, when it sent one.
    pub reported_plan_time_s: Option<f64>,
    /// The planner's iterations, when it sent them.
    pub iterations: Option<u64>,
    /// The planner's collision checks, when it sent them.
    pub collision_checks: Option<u64>,
    /// Its trees, checked.
    pub trees: Vec<RecordedTree>,
    /// Its cost trace, checked.
    pub cost_trace: Vec<TracePoint>,
}

impl<const D: usize> Answer<D> {
    fn failed(status: PlanStatus, reason: String, plan_time_s: f64) -> Answer<D> {
        Answer {
            path: None,
            status,
            reason: Some(reason),
            plan_time_s,
            reported_plan_time_s: None,
            iterations: None,
            collision_checks: None,
            trees: Vec::new(),
            cost_trace: Vec::new(),
        }
    }
}

/// The live processes of an experiment, by worker thread, scene and planner, with each
/// scene's problem template.
pub struct Pool {
    templates: Vec<Option<Result<ProblemTemplate, String>>>,
    live: Mutex<HashMap<(usize, usize, PlannerId), Process>>,
    warned: Mutex<HashMap<(usize, PlannerId), u32>>,
}

/// `text` with control characters (newlines included) turned into spaces: one line.
fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

impl Pool {
    /// A pool for the scenes of an experiment (as run: overrides applied); no process is
    /// started before its first problem.
    pub fn new(scenes: &[Scene]) -> Pool {
        Pool {
            templates: scenes
                .iter()
                .map(|s| {
                    (!s.external.is_empty())
                        .then(|| ProblemTemplate::new(s).map_err(|e| e.to_string()))
                })
                .collect(),
            live: Mutex::new(HashMap::new()),
            warned: Mutex::new(HashMap::new()),
        }
    }

    /// Closes every process: standard input first, then each gets [`EXIT_GRACE`] (in all)
    /// before its group is killed.
    pub fn close(self) {
        let live = self.live.into_inner().unwrap_or_else(|e| e.into_inner());
        let mut procs: Vec<Process> = live.into_values().collect();
        for p in &mut procs {
            p.close_input();
        }
        let end = Instant::now() + EXIT_GRACE;
        for p in procs {
            p.close(end.saturating_duration_since(Instant::now()));
        }
    }

    /// Solves run `run` of `planner` on scene `index` (`scene`) with its external process;
    /// `seed` is the problem's seed.
    pub fn solve<const D: usize>(
        &self,
        index: usize,
        scene: &Scene,
        world: &impl Space<D>,
        planner: PlannerId,
        run: u32,
        seed: u64,
    ) -> Answer<D> {
        let answer = self.solve_quiet(index, scene, world, planner, run, seed);
        if let Some(r) = &answer.reason {
            self.warn(index, scene, planner, run, answer.status, r);
        }
        answer
    }

    fn solve_quiet<const D: usize>(
        &self,
        index: usize,
        scene: &Scene,
        world: &impl Space<D>,
        planner: PlannerId,
        run: u32,
        seed: u64,
    ) -> Answer<D> {
        let spec = spec_for(scene, planner);
        let template = self.templates.get(index).and_then(Option::as_ref);
        let (spec, template) = match (spec, template) {
            (Some(s), Some(Ok(t))) => (s, t),
            (_, Some(Err(e))) => {
                let why = format!("cannot write the problem: {e}");
                return Answer::failed(PlanStatus::StartFailed, why, 0.0);
            }
            _ => {
                let why = format!("no [[external]] table declares it for scene {}", scene.name);
                return Answer::failed(PlanStatus::StartFailed, why, 0.0);
            }
        };
        let key = (
            rayon::current_thread_index().unwrap_or(usize::MAX),
            index,
            planner,
        );
        let taken = self
            .live
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(&key);
        // A process that wrote more than its answer is out of step: start a fresh one.
        let taken = taken.filter(|p| {
            let unasked = p.wrote_unasked();
            if unasked {
                let what = format!("before run {run}: it wrote more than its answer; restarted");
                self.warn_line(index, scene, planner, &what);
            }
            !unasked
        });
        let mut proc = match taken {
            Some(p) => p,
            None => match Process::start(&spec.launch) {
                Ok(p) => p,
                Err(e) => {
                    let why = format!("cannot start `{}`: {e}", spec.launch.shown());
                    return Answer::failed(PlanStatus::StartFailed, why, 0.0);
                }
            },
        };
        let line = template.line(planner.name(), run, seed);
        let limit = scene.planner.max_time_s.unwrap_or(DEFAULT_LIMIT_S);
        let (answer, keep) = exchange(&mut proc, line, limit, |bytes, took| {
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
        answer
    }

    fn warn(
        &self,
        index: usize,
        scene: &Scene,
        planner: PlannerId,
        run: u32,
        status: PlanStatus,
        reason: &str,
    ) {
        let what = format!("run {run}: {}: {reason}", status.name());
        self.warn_line(index, scene, planner, &what);
    }

    /// One warning line about a planner on a scene (best effort: a closed standard error
    /// must not stop the experiment), at most [`WARN_PER_GROUP`] per scene and planner.
    fn warn_line(&self, index: usize, scene: &Scene, planner: PlannerId, what: &str) {
        let mut w = self.warned.lock().unwrap_or_else(|e| e.into_inner());
        let n = w.entry((index, planner)).or_default();
        *n += 1;
        if *n <= WARN_PER_GROUP {
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr().lock(),
                "planfig: warning: scene {}, planner {planner}, {what}{}",
                scene.name,
                if *n == WARN_PER_GROUP {
                    " (further failures of this planner on this scene are in the results only)"
                } else {
                    ""
                }
            );
        }
    }
}

/// Sends one problem and reads its answer within `limit` (+ [`KILL_GRACE_S`]); `check`
/// turns an answer line and planfig's time into the answer. Also says whether the process
/// can take the next problem.
fn exchange<const D: usize>(
    proc: &mut Process,
    line: String,
    limit: f64,
    check: impl FnOnce(&[u8], f64) -> Answer<D>,
) -> (Answer<D>, bool) {
    let first = proc.is_fresh();
    let sent_at = Instant::now();
    let sent = proc.send(line);
    let stderr = |p: &Process| {
        let t = p.stderr_tail();
        if t.is_empty() {
            String::new()
        } else {
            format!("; its stderr ends: {t}")
        }
    };
    let Some(t0) = proc.started(sent_at, first, sent_at + START_LIMIT) else {
        proc.kill();
        let why = one_line(&format!(
            "did not read its first problem within {} s of starting; its process group was \
             killed{}",
            START_LIMIT.as_secs(),
            stderr(proc)
        ));
        let took = sent_at.elapsed().as_secs_f64();
        return (Answer::failed(PlanStatus::Timeout, why, took), false);
    };
    let deadline = t0 + Duration::from_secs_f64(limit + KILL_GRACE_S);
    let got = proc.read(deadline);
    let took = t0.elapsed().as_secs_f64();
    let gone = |p: &mut Process, what: &str| {
        let status = p.wait_exit(Duration::from_millis(200));
        let clean = status.is_some_and(|s| s.success());
        let why = one_line(&format!(
            "{what}: the planner {}{}",
            describe_exit(status),
            stderr(p)
        ));
        let status = if clean {
            PlanStatus::NoAnswer
        } else {
            PlanStatus::Crashed
        };
        (Answer::failed(status, why, took), false)
    };
    match got {
        None => {
            proc.kill();
            let why = one_line(&format!(
                "no answer within {} s (max_time_s {}); its process group was killed{}",
                shortest(limit + KILL_GRACE_S),
                shortest(limit),
                stderr(proc)
            ));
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
            let why = one_line(&format!(
                "answered a line over {} MiB{}",
                protocol::MAX_LINE_BYTES >> 20,
                stderr(proc)
            ));
            (Answer::failed(PlanStatus::Oversize, why, took), false)
        }
        Some(Read1::Line(bytes)) => {
            let mut answer = check(&bytes, took);
            // After an answer that is not a result, the stream is out of step: restart.
            let broken = matches!(answer.status, PlanStatus::NotJson | PlanStatus::BadAnswer);
            if broken {
                answer.reason = answer.reason.map(|r| format!("{r}{}", stderr(proc)));
            }
            answer.reason = answer.reason.map(|r| one_line(&r));
            let keep = !broken && answer_keeps(&answer);
            (answer, keep)
        }
    }
}

/// Whether the process that gave `answer` may take the next problem (a late answer's
/// process is restarted: it may be stuck in its next problem's time).
fn answer_keeps<const D: usize>(answer: &Answer<D>) -> bool {
    answer.status != PlanStatus::Timeout
}

/// Parses a line into a result, classifying what is not one.
pub fn classify(line: &[u8]) -> Result<protocol::ResultMessage, (PlanStatus, String)> {
    protocol::parse_result(line).map_err(|e| match e {
        LineError::NotJson(m) => (PlanStatus::NotJson, m),
        LineError::BadAnswer(m) => (PlanStatus::BadAnswer, m),
    })
}
