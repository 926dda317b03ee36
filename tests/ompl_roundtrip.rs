//! `planfig export-ompl` through the binary: bad input exits 2, and a real run round-trips
//! through OMPL's own `ompl_benchmark_statistics` into SQLite.
//!
//! The round trip finds the script as `$PLANFIG_OMPL_STATS` (the `ompl_benchmark_statistics`
//! entry point, or a `.py` script run with `python3`), else in the virtual environment
//! `.venv-ompl/` of the repository (`python3 -m venv .venv-ompl && .venv-ompl/bin/pip
//! install ompl`), else on PATH. Without it the test prints `SKIP` and passes, unless
//! `PLANFIG_REQUIRE_OMPL=1`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{planfig, s};
use planfig::experiment::output::read_results;
use planfig::planner::PlannerId;

#[test]
fn bad_input_exits_2_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("ompl");
    let missing = tmp.path().join("missing.json");
    let not_results = tmp.path().join("scene.json");
    std::fs::write(&not_results, "{\"name\": 1}").unwrap();
    for f in [&missing, &not_results] {
        let o = planfig(&["export-ompl", s(f), "--out", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(s(f)), "{err}");
        assert!(!out.exists(), "nothing is written on bad input");
    }
    let o = planfig(&["export-ompl", s(&missing)]);
    assert_eq!(o.status.code(), Some(2), "--out is required");
}

/// The command that runs `ompl_benchmark_statistics`, if one is installed.
fn ompl_stats() -> Option<Command> {
    let command = |p: PathBuf| {
        if p.extension().is_some_and(|x| x == "py") {
            let mut c = Command::new("python3");
            c.arg(p);
            c
        } else {
            Command::new(p)
        }
    };
    if let Some(p) = std::env::var_os("PLANFIG_OMPL_STATS") {
        return Some(command(PathBuf::from(p)));
    }
    let venv =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv-ompl/bin/ompl_benchmark_statistics");
    if venv.is_file() {
        return Some(command(venv));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("ompl_benchmark_statistics"))
        .find(|p| p.is_file())
        .map(command)
}

/// Row counts of tables in a SQLite database, with python3's sqlite3 module.
fn row_counts(db: &Path, queries: &[&str]) -> Vec<usize> {
    let script = "import sqlite3, sys\nc = sqlite3.connect(sys.argv[1])\n\
                  for q in sys.argv[2:]: print(c.execute(q).fetchone()[0])";
    let o = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(db)
        .args(queries)
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect()
}

#[test]
fn a_real_run_round_trips_through_ompl_benchmark_statistics() {
    let Some(mut stats) = ompl_stats() else {
        if std::env::var("PLANFIG_REQUIRE_OMPL").as_deref() == Ok("1") {
            panic!("ompl_benchmark_statistics not found and PLANFIG_REQUIRE_OMPL=1");
        }
        println!("SKIP OMPL round trip: ompl_benchmark_statistics not found (pip install ompl)");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let (out, logs) = (tmp.path().join("out"), tmp.path().join("ompl"));
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-2d.toml");
    let o = planfig(&[
        "run",
        s(&scene),
        "--runs",
        "5",
        "--planners",
        "rrt,rrt-star",
        "--budget-iterations",
        "200",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results_json = out.join("results.json");
    let o = planfig(&["export-ompl", s(&results_json), "--out", s(&logs)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let log = logs.join("paper-2d.log");
    assert!(log.is_file());

    let db = tmp.path().join("bench.db");
    let o = stats
        .arg(&log)
        .arg("-d")
        .arg(&db)
        .output()
        .expect("the script runs");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!stdout.contains("Ignoring duplicate"), "{stdout}");

    let results = read_results(&results_json).unwrap();
    let solved = results.runs.iter().filter(|r| r.success).count();
    // One progress row per distinct time of each rrt-star run's cost trace.
    let progress: usize = results
        .runs
        .iter()
        .filter(|r| r.planner == PlannerId::RRT_STAR)
        .map(|r| {
            let mut t: Vec<u64> = r.cost_trace.iter().map(|p| p.time_s().to_bits()).collect();
            t.dedup();
            t.len()
        })
        .sum();
    assert!(progress >= 5, "every rrt-star run has a trace");
    let counts = row_counts(
        &db,
        &[
            "SELECT COUNT(*) FROM experiments WHERE name = 'paper-2d' AND runcount = 5",
            "SELECT COUNT(*) FROM plannerConfigs",
            "SELECT COUNT(*) FROM runs",
            "SELECT COUNT(*) FROM runs WHERE solved = 1 AND status = 6",
            "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id \
             WHERE p.name = 'geometric_RRTstar'",
            "SELECT COUNT(*) FROM progress",
            "SELECT COUNT(*) FROM progress WHERE time IS NULL OR iterations IS NULL",
            "SELECT COUNT(*) FROM enums WHERE name = 'status'",
            "SELECT COUNT(*) FROM bestPlannerConfigs",
        ],
    );
    assert_eq!(counts, [1, 2, 10, solved, 5, progress, 0, 10, 2]);

    // The control: the script does check the counts (a run line short of one value fails).
    let text = std::fs::read_to_string(&log).unwrap();
    let broken = text.replacen("\n0; ", "\n", 1);
    assert_ne!(broken, text);
    let bad = tmp.path().join("broken.log");
    std::fs::write(&bad, broken).unwrap();
    let o = ompl_stats()
        .unwrap()
        .arg(&bad)
        .arg("-d")
        .arg(tmp.path().join("broken.db"))
        .output()
        .expect("the script runs");
    assert!(!o.status.success(), "a broken log must not be accepted");
}
