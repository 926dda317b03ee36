//! planfig side by side with native OMPL on arm scenes: for each scene and step, the same
//! runs of planfig's `rrt-connect` and `rrt` (certified motions) and of OMPL's RRTConnect
//! and RRT (`benches/native/ompl_arm.cpp`: the same joint space and limits, the same capsule
//! chain and obstacles, the same range and goal tolerance, OMPL's DiscreteMotionValidator
//! at `--resolution` rad), in one run of this bench, with median plan times and raw path
//! lengths printed side by side and planfig's time as a multiple of OMPL's. Within a row the
//! two sides take turns, one query each (planfig first on even runs, OMPL first on odd ones),
//! so that a drift in the machine's speed during the row falls on both.
//!
//! `cargo bench --bench native_arms -- [--runs N] [--resolution RAD] [--steps LIST]
//! [--planners connect,rrt] [SCENE...]`: `--steps` takes numbers (radians), `scene` (the
//! scene's own step) and `default` (an arm's default, 0.2 × the diagonal of the joint limits,
//! OMPL's default range); default `0.3,scene,default`, 101 runs per row for RRT-Connect and
//! 11 for RRT (`--runs` sets both), 0.03 rad, both planners, and the UR5, Panda (URDF),
//! pillar and untuned arm scenes. Needs g++ and libompl-dev (the binary is built by `benches/native/build.sh`).

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};

use planfig::experiment::solve;
use planfig::export::native_arm::arm_text;
use planfig::geometry::{Point, Space};
use planfig::planner::PlannerId;
use planfig::robot::ArmSpace;
use planfig::scene::Scene;
use planfig::scene::robot::ARM_STEP_FRACTION;

const DEFAULT_SCENES: [&str; 8] = [
    "scenes/arm-ur5-table.toml",
    "scenes/arm-panda-shelf.toml",
    "benches/scenes/arm-6dof-pillar.toml",
    "benches/scenes/arm-6dof-small-step.toml",
    "benches/scenes/arm-6dof-ball.toml",
    "benches/scenes/arm-7dof-cell.toml",
    "benches/scenes/arm-planar-3link-slot.toml",
    "benches/scenes/arm-6dof-irb-shelf.toml",
];

/// Solved runs, median plan time (s) and median raw length of one planner's runs, and
/// (planfig only) the motion checks per run and clearance evaluations per motion check.
#[derive(Debug, Clone, Copy)]
struct Side {
    solved: usize,
    runs: usize,
    time_s: f64,
    length: f64,
    motions: f64,
    evals: f64,
}

/// An arm space that counts its motion checks and their clearance evaluations (the same
/// answers: it asks [`ArmSpace::certify_motion`]). Run after the timed runs, not during.
struct Counting<'a, const N: usize> {
    inner: &'a ArmSpace<N>,
    motions: AtomicU64,
    evals: AtomicU64,
}

impl<const N: usize> Space<N> for Counting<'_, N> {
    fn lower(&self) -> Point<N> {
        self.inner.lower()
    }
    fn upper(&self) -> Point<N> {
        self.inner.upper()
    }
    fn point_free(&self, p: &Point<N>) -> bool {
        self.inner.point_free(p)
    }
    fn segment_free(&self, a: &Point<N>, b: &Point<N>) -> bool {
        let (free, evals) = self.inner.certify_motion(a, b);
        self.motions.fetch_add(1, Ordering::Relaxed);
        self.evals.fetch_add(evals as u64, Ordering::Relaxed);
        free
    }
    fn workspace_trace(&self, points: &[Point<N>]) -> Option<Vec<Vec<f64>>> {
        self.inner.workspace_trace(points)
    }
    fn min_clearance(&self, points: &[Point<N>]) -> f64 {
        self.inner.min_clearance(points)
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// OMPL's side of one row: `ompl_arm` in its `paced` mode, one query per [`Ompl::run`], so
/// that OMPL's queries take turns with planfig's and a drift in the machine's speed falls on
/// both sides alike.
struct Ompl {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
}

impl Ompl {
    fn start(bin: &Path, text: &str, which: &str, runs: u32, resolution: f64) -> Self {
        let mut child = Command::new(bin)
            .args([
                which,
                &runs.to_string(),
                &resolution.to_string(),
                "1",
                "20",
                "paced",
            ])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("run ompl_arm");
        let mut stdin = child.stdin.take().expect("stdin");
        stdin.write_all(text.as_bytes()).expect("write the scene");
        stdin.write_all(b"end\n").expect("write the scene");
        let stdout = BufReader::new(child.stdout.take().expect("stdout"));
        Ompl {
            child,
            stdin: Some(stdin),
            stdout,
        }
    }

    /// One query: its plan time (s) and raw length (infinite when unsolved).
    fn run(&mut self) -> (f64, f64) {
        let stdin = self.stdin.as_mut().expect("running");
        stdin.write_all(b"go\n").expect("ask ompl_arm for a run");
        stdin.flush().expect("ask ompl_arm for a run");
        let mut line = String::new();
        self.stdout
            .read_line(&mut line)
            .expect("ompl_arm's run line");
        let w: Vec<&str> = line.split_whitespace().collect();
        assert!(w.first() == Some(&"run"), "ompl_arm: {line:?}");
        let num = |key: &str| -> f64 {
            let i = w.iter().position(|x| *x == key).expect(key);
            w[i + 1].parse().expect(key)
        };
        (num("time_s"), num("length"))
    }

    fn finish(mut self) {
        drop(self.stdin.take());
        let mut rest = String::new();
        self.stdout
            .read_to_string(&mut rest)
            .expect("ompl_arm's summary");
        let status = self.child.wait().expect("ompl_arm");
        assert!(status.success(), "ompl_arm failed: {status:?}");
    }
}

fn side(times: Vec<f64>, lengths: Vec<f64>) -> Side {
    Side {
        solved: lengths.iter().filter(|l| l.is_finite()).count(),
        runs: times.len(),
        time_s: median(times),
        length: median(lengths),
        motions: f64::NAN,
        evals: f64::NAN,
    }
}

/// planfig's and OMPL's runs of one row, taking turns (planfig first on even runs, OMPL first
/// on odd ones); then planfig's motion checks and evaluations, counted in a second, untimed
/// pass of the same seeded runs.
fn row<const N: usize>(sc: &Scene, kind: PlannerId, runs: u32, ompl: &mut Ompl) -> (Side, Side) {
    let space = sc.arm_space::<N>();
    let mut ours = (Vec::new(), Vec::new());
    let mut theirs = (Vec::new(), Vec::new());
    for run in 0..runs {
        let mut planfig = || {
            let s = solve(sc, &space, kind, run, sc.experiment.seed);
            ours.0.push(s.plan_time_s);
            ours.1.push(match &s.outcome.path {
                Some(p) => planfig::path::polyline_length(p),
                None => f64::INFINITY,
            });
        };
        let mut native = || {
            let (t, l) = ompl.run();
            theirs.0.push(t);
            theirs.1.push(l);
        };
        if run % 2 == 0 {
            planfig();
            native();
        } else {
            native();
            planfig();
        }
    }
    let counting = Counting {
        inner: &space,
        motions: AtomicU64::new(0),
        evals: AtomicU64::new(0),
    };
    // The plan only, as timed: no post-processing.
    let mut plan_only = sc.clone();
    plan_only.planner.post.clear();
    for run in 0..runs {
        solve(&plan_only, &counting, kind, run, sc.experiment.seed);
    }
    let motions = counting.motions.load(Ordering::Relaxed) as f64;
    let mut planfig = side(ours.0, ours.1);
    planfig.motions = motions / f64::from(runs.max(1));
    planfig.evals = counting.evals.load(Ordering::Relaxed) as f64 / motions.max(1.0);
    (planfig, side(theirs.0, theirs.1))
}

fn row_any(sc: &Scene, kind: PlannerId, runs: u32, ompl: &mut Ompl) -> (Side, Side) {
    match sc.state_dim() {
        2 => row::<2>(sc, kind, runs, ompl),
        3 => row::<3>(sc, kind, runs, ompl),
        4 => row::<4>(sc, kind, runs, ompl),
        5 => row::<5>(sc, kind, runs, ompl),
        6 => row::<6>(sc, kind, runs, ompl),
        7 => row::<7>(sc, kind, runs, ompl),
        n => panic!("{n} joints"),
    }
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut args = std::env::args().skip(1);
    // Runs per row: 101 for RRT-Connect (plans of 0.03-2 ms: a stable median), 11 for RRT
    // (OMPL's RRT needs up to its 20 s limit per run at 0.3 rad); `--runs` sets both.
    let (mut runs, mut resolution) = (None::<u32>, 0.03f64);
    let mut steps = vec!["0.3".to_string(), "scene".into(), "default".into()];
    let mut scenes: Vec<PathBuf> = Vec::new();
    let mut planners = vec![(PlannerId::RRT_CONNECT, "connect"), (PlannerId::RRT, "rrt")];
    while let Some(a) = args.next() {
        match a.as_str() {
            "--bench" => {}
            "--runs" => runs = Some(args.next().and_then(|v| v.parse().ok()).expect("--runs N")),
            "--resolution" => {
                resolution = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--resolution")
            }
            "--steps" => {
                steps = args
                    .next()
                    .expect("--steps LIST")
                    .split(',')
                    .map(String::from)
                    .collect()
            }
            "--planners" => {
                let list = args.next().expect("--planners connect,rrt");
                planners.retain(|(_, w)| list.split(',').any(|x| x == *w));
            }
            s => scenes.push(root.join(s)),
        }
    }
    if scenes.is_empty() {
        scenes = DEFAULT_SCENES.iter().map(|s| root.join(s)).collect();
    }
    let built = Command::new(root.join("benches/native/build.sh"))
        .arg("ompl_arm")
        .output()
        .expect("benches/native/build.sh");
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let bin = PathBuf::from(String::from_utf8_lossy(&built.stdout).trim());
    println!(
        "planfig's and OMPL's runs of a row take turns; OMPL: DiscreteMotionValidator at \
         {resolution} rad; plan time \
         (median ms) and raw joint-space length (median rad); ratio = planfig / OMPL time"
    );
    println!(
        "| scene | step | planner | planfig solved | planfig ms | planfig length | OMPL solved \
         | OMPL ms | OMPL length | ratio | planfig motions/run | evaluations/motion |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for path in &scenes {
        let base = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
        let diag = base
            .robot
            .as_ref()
            .expect("an arm scene")
            .limits()
            .iter()
            .map(|(min, max)| (max - min).powi(2))
            .sum::<f64>()
            .sqrt();
        let mut done: Vec<f64> = Vec::new();
        for s in &steps {
            let step = match s.as_str() {
                "scene" => base.planner.step,
                "default" => ARM_STEP_FRACTION * diag,
                v => v.parse().expect("--steps: numbers, scene or default"),
            };
            if done.iter().any(|d| (d - step).abs() < 1e-9) {
                continue;
            }
            done.push(step);
            let mut sc = base.clone();
            sc.planner.step = step;
            let text = match sc.state_dim() {
                2 => arm_text(&sc, sc.arm_space::<2>().arm()),
                3 => arm_text(&sc, sc.arm_space::<3>().arm()),
                4 => arm_text(&sc, sc.arm_space::<4>().arm()),
                5 => arm_text(&sc, sc.arm_space::<5>().arm()),
                6 => arm_text(&sc, sc.arm_space::<6>().arm()),
                7 => arm_text(&sc, sc.arm_space::<7>().arm()),
                n => panic!("{n} joints"),
            };
            for &(kind, which) in &planners {
                let runs = runs.unwrap_or(if which == "connect" { 101 } else { 11 });
                let mut ompl = Ompl::start(&bin, &text, which, runs, resolution);
                let (ours, theirs) = row_any(&sc, kind, runs, &mut ompl);
                ompl.finish();
                println!(
                    "| {} | {step:.3} | {kind} | {}/{} | {:.3} | {:.2} | {}/{} | {:.3} | {:.2} | {:.2} | {:.0} | {:.2} |",
                    sc.name,
                    ours.solved,
                    ours.runs,
                    ours.time_s * 1e3,
                    ours.length,
                    theirs.solved,
                    theirs.runs,
                    theirs.time_s * 1e3,
                    theirs.length,
                    ours.time_s / theirs.time_s,
                    ours.motions,
                    ours.evals
                );
            }
        }
    }
}
