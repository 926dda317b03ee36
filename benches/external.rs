//! The cost of the external planner protocol (issue 18 §1: at most 100 µs per problem on
//! the paper's 2D scene beyond the planner's own time), with a client that answers a fixed
//! free path at once without parsing the problem (`benches/external/fixed.py`).
//!
//! * `round trip`: [`Pool::solve`] per problem: writing the problem line, the pipe round
//!   trip through the client's read-and-write loop, reading, parsing and verifying the
//!   answer (what `plan_time_s` measures, plus parsing and checks).
//! * `planfig side`: the same without the process: the problem line, parsing the answer and
//!   checking its path against the scene, in-process.
//!
//! Medians and means over 20,000 problems after 1,000 of warm-up, one thread, release
//! build. `cargo bench --bench external` (a few seconds; `-- quick` for 2,000).

use std::path::{Path, PathBuf};
use std::time::Instant;

use planfig::experiment::external::{Pool, protocol::ProblemTemplate, verify};
use planfig::planner::{PlanStatus, PlannerId, Stopping};
use planfig::scene::{ExternalSpec, Launch, Scene};

/// A free path from the start (10, 15) to the goal (80, 80) of `paper-2d`, below and right
/// of its obstacles.
const ANSWER: &str = r#"{"type":"result","success":true,"path":[[10,15],[50,10],[75,12],[78,60],[80,80]],"iterations":1,"plan_time_s":0.0}"#;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn report(what: &str, times: Vec<f64>) {
    let count = times.len();
    let mean = times.iter().sum::<f64>() / count as f64;
    println!(
        "{what:<14} {:>8.1} µs median {:>8.1} µs mean per problem ({count} problems)",
        median(times) * 1e6,
        mean * 1e6,
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let (warm, n) = if quick { (100, 2_000) } else { (1_000, 20_000) };
    let mut scene = Scene::load(Path::new("scenes/paper-2d.toml")).expect("shipped scene");
    let planner = PlannerId::declared("fixed", None, None, Stopping::FirstSolution, &[]);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    scene.external.push(ExternalSpec {
        planner,
        launch: Launch {
            command: vec![
                "python3".into(),
                "benches/external/fixed.py".into(),
                ANSWER.into(),
            ],
            dir: root.clone(),
        },
        declared_in: root.join("benches/external.rs"),
    });
    let world = scene.world::<2>();
    let scenes = [scene];
    let scene = &scenes[0];

    let pool = Pool::new(&scenes);
    let mut times = Vec::with_capacity(n);
    for i in 0..warm + n {
        let t0 = Instant::now();
        let a = pool.solve::<2>(0, scene, &world, planner, i as u32, i as u64);
        let t = t0.elapsed().as_secs_f64();
        assert_eq!(a.status, PlanStatus::Solved, "{:?}", a.reason);
        if i >= warm {
            times.push(t);
        }
    }
    pool.close();
    let total: f64 = times.iter().sum();
    report("round trip", times);
    println!("               {:.0} problems per second", n as f64 / total);

    let template = ProblemTemplate::new(scene).expect("scene serialises");
    let mut times = Vec::with_capacity(n);
    let mut bytes = 0usize;
    for i in 0..warm + n {
        let t0 = Instant::now();
        let line = template.line("fixed", i as u32, i as u64);
        bytes = line.len();
        let a = verify::answer::<2>(scene, &world, ANSWER.as_bytes(), 0.0, 60.0);
        let t = t0.elapsed().as_secs_f64();
        assert_eq!(a.status, PlanStatus::Solved);
        if i >= warm {
            times.push(t);
        }
    }
    report("planfig side", times);
    println!("               problem line {bytes} bytes");
}
