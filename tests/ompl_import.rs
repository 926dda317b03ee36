//! Reading OMPL benchmark logs and Planner Arena databases (`planfig::import::ompl`).
//!
//! The fixtures in tests/fixtures/ompl_import/ were written by OMPL itself (pip `ompl`
//! 2.0.1): `make_fixtures.py` benchmarks RRTConnect, RRT and RRTstar on two small 2D
//! problems with `ompl.tools.Benchmark` and turns the two logs into `fixtures.db` with OMPL's
//! `ompl_benchmark_statistics`. The tests compare what planfig reads with what OMPL's script
//! stored in that database, queried here with SQL. With the OMPL virtual environment
//! (`.venv-ompl`, required when `PLANFIG_REQUIRE_OMPL=1`) the fixtures are also made afresh
//! and checked the same way.

#[path = "ompl_import/cli.rs"]
mod cli;
mod common;
#[path = "ompl_import/malformed.rs"]
mod malformed;

use std::path::{Path, PathBuf};
use std::process::Command;

use planfig::experiment::summary::median_of_sorted;
use planfig::import::ompl::{self, Experiment, Planner, Run, Sink, Value};

pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ompl_import")
}

/// What the tests count per experiment × planner.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Counted {
    pub experiment: String,
    pub planner: String,
    pub runs: u64,
    /// Solved and not approximate.
    pub successes: u64,
    pub times: Vec<f64>,
    pub progress_samples: u64,
}

#[derive(Default)]
struct Counter {
    experiment: String,
    blocks: Vec<Counted>,
    columns: Vec<String>,
}

fn get<'a>(names: &[String], values: &'a [Option<Value>], name: &str) -> Option<&'a Value> {
    let i = names.iter().position(|n| n == name)?;
    values[i].as_ref()
}

impl Sink for Counter {
    fn experiment(&mut self, e: &Experiment) -> Result<(), String> {
        self.experiment = e.name.clone();
        Ok(())
    }
    fn planner(&mut self, p: &Planner) -> Result<(), String> {
        self.columns = p.properties.iter().map(|p| p.name.clone()).collect();
        self.blocks.push(Counted {
            experiment: self.experiment.clone(),
            planner: p.name.clone(),
            ..Counted::default()
        });
        Ok(())
    }
    fn run(&mut self, run: Run<'_>) -> Result<(), String> {
        let c = self.blocks.last_mut().unwrap();
        assert_eq!(run.index, c.runs, "runs come in order");
        c.runs += 1;
        let flag = |n| get(&self.columns, run.values, n).and_then(Value::as_bool);
        if flag("solved") == Some(true) && flag("approximate_solution") != Some(true) {
            c.successes += 1;
        }
        if let Some(t) = get(&self.columns, run.values, "time").and_then(Value::as_f64) {
            c.times.push(t);
        }
        c.progress_samples += run.progress.len() as u64;
        Ok(())
    }
}

fn count(path: &Path) -> Vec<Counted> {
    let mut c = Counter::default();
    ompl::read(path, &mut c).unwrap_or_else(|e| panic!("{e}"));
    c.blocks
}

pub fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    median_of_sorted(&v)
}

/// Per experiment × planner in the database, straight from SQL: run count, successes
/// (`solved` and not `approximate_solution`), every `time`, and progress rows.
pub fn from_sql(db: &Path) -> Vec<Counted> {
    let c = rusqlite::Connection::open(db).unwrap();
    let mut st = c
        .prepare(
            "SELECT e.name, p.name, r.id, r.solved, r.approximate_solution, r.time, \
             (SELECT COUNT(*) FROM progress g WHERE g.runid = r.id) \
             FROM runs r JOIN experiments e ON r.experimentid = e.id \
             JOIN plannerConfigs p ON r.plannerid = p.id ORDER BY e.id, r.id",
        )
        .unwrap();
    let mut out: Vec<Counted> = Vec::new();
    let rows = st
        .query_map([], |r| {
            Ok((
                r.get::<_, String>(0)?,
                r.get::<_, String>(1)?,
                r.get::<_, Option<bool>>(3)?,
                r.get::<_, Option<bool>>(4)?,
                r.get::<_, Option<f64>>(5)?,
                r.get::<_, i64>(6)? as u64,
            ))
        })
        .unwrap();
    for row in rows {
        let (e, p, solved, approx, time, prog) = row.unwrap();
        if out
            .last()
            .is_none_or(|c| c.experiment != e || c.planner != p)
        {
            out.push(Counted {
                experiment: e,
                planner: p,
                ..Counted::default()
            });
        }
        let c = out.last_mut().unwrap();
        c.runs += 1;
        if solved == Some(true) && approx != Some(true) {
            c.successes += 1;
        }
        c.times.extend(time);
        c.progress_samples += prog;
    }
    out
}

/// The log's numbers and the database's agree: run and success counts, every time and its
/// median, and the progress samples.
fn assert_matches(logs: &[PathBuf], db: &Path) {
    let sql = from_sql(db);
    let from_logs: Vec<Counted> = logs.iter().flat_map(|l| count(l)).collect();
    let from_db = count(db);
    assert_eq!(from_db, sql, "the database read through planfig");
    assert_eq!(from_logs.len(), sql.len());
    for (l, s) in from_logs.iter().zip(&sql) {
        assert_eq!(l.experiment, s.experiment);
        assert_eq!(l.planner, s.planner);
        assert_eq!(l.runs, s.runs, "{} {}", l.experiment, l.planner);
        assert_eq!(l.successes, s.successes, "{} {}", l.experiment, l.planner);
        assert!(
            within_an_ulp(&l.times, &s.times),
            "{} {}: {:?} vs {:?}",
            l.experiment,
            l.planner,
            l.times,
            s.times
        );
        assert!(within_an_ulp(&[median(&l.times)], &[median(&s.times)]));
        assert_eq!(l.progress_samples, s.progress_samples);
    }
}

/// The same numbers, each up to one unit in the last place. OMPL's script hands SQLite the
/// log's text ("0.111061") for a REAL column, and SQLite's own text-to-real conversion is not
/// always correctly rounded (3.40 stores 0.11106099999999999, one ulp off), while planfig parses
/// the log's text correctly rounded. Any real difference (a changed time) is far above one ulp.
fn within_an_ulp(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x == y || (x.signum() == y.signum() && x.to_bits().abs_diff(y.to_bits()) <= 1)
        })
}

#[test]
fn one_ulp_is_forgiven_and_two_are_not() {
    let x = 0.111061_f64;
    let up = f64::from_bits(x.to_bits() + 1);
    let two = f64::from_bits(x.to_bits() + 2);
    assert!(within_an_ulp(&[x], &[up]));
    assert!(!within_an_ulp(&[x], &[two]));
    assert!(!within_an_ulp(&[x], &[x, x]));
    assert_eq!(0.11106099999999999_f64.to_bits().abs_diff(x.to_bits()), 1);
}

pub fn fixture_logs(dir: &Path) -> Vec<PathBuf> {
    vec![
        dir.join("circles2d.open.log"),
        dir.join("circles2d.walled-in.log"),
    ]
}

#[test]
fn the_logs_ompl_wrote_match_the_database_its_script_made() {
    let logs = fixture_logs(&fixtures());
    assert_matches(&logs, &fixtures().join("fixtures.db"));
    let blocks = count(&logs[0]);
    let names: Vec<&str> = blocks.iter().map(|b| b.planner.as_str()).collect();
    assert_eq!(
        names,
        ["geometric_RRTConnect", "geometric_RRT", "geometric_RRTstar"]
    );
    // The fixtures cover solved runs, approximate ones and progress data.
    assert!(blocks.iter().all(|b| b.runs == 10 && b.successes == 10));
    let walled = count(&logs[1]);
    assert!(walled.iter().all(|b| b.successes < b.runs), "{walled:?}");
    assert!(blocks[2].progress_samples > 0);
}

#[test]
fn a_control_with_one_changed_time_does_not_match() {
    let tmp = tempfile::tempdir().unwrap();
    let logs = fixture_logs(&fixtures());
    let text = std::fs::read_to_string(&logs[0]).unwrap();
    // The first run line of the first planner: its `time` is the second-to-last value.
    let at = text.find("10 runs\n").unwrap() + "10 runs\n".len();
    let end = at + text[at..].find('\n').unwrap();
    let mut fields: Vec<&str> = text[at..end].split("; ").collect();
    let n = fields.len();
    fields[n - 3] = "123.5";
    let changed = format!("{}{}{}", &text[..at], fields.join("; "), &text[end..]);
    let copy = tmp.path().join("changed.log");
    std::fs::write(&copy, changed).unwrap();
    let db = fixtures().join("fixtures.db");
    let changed_logs = [copy, logs[1].clone()];
    let r = std::panic::catch_unwind(|| assert_matches(&changed_logs, &db));
    assert!(
        r.is_err(),
        "a log with one time changed must not match the database"
    );
}

/// The command for OMPL's Python, if the virtual environment is there.
fn ompl_python() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv-ompl/bin/python");
    p.is_file().then_some(p)
}

#[test]
fn fixtures_made_afresh_by_ompl_match_too() {
    let Some(python) = ompl_python() else {
        assert!(
            std::env::var_os("PLANFIG_REQUIRE_OMPL").is_none_or(|v| v != "1"),
            "PLANFIG_REQUIRE_OMPL=1 but .venv-ompl/bin/python is missing"
        );
        eprintln!("SKIP: no .venv-ompl (OMPL's Python package)");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let o = Command::new(python)
        .arg(fixtures().join("make_fixtures.py"))
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_matches(&fixture_logs(tmp.path()), &tmp.path().join("fixtures.db"));
}

/// A log of `runs` runs of one planner, each with three progress samples.
pub fn big_log(path: &Path, runs: u64) {
    use std::io::Write;
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    write!(
        w,
        "OMPL version 2.0.1\nExperiment big\nRunning on host\nStarting at 2026-01-01 00:00:00\n\
         <<<|\nsetup\n|>>>\n1 is the random seed\n10 seconds per run\n100 MB per run\n\
         {runs} runs per planner\n1 seconds spent to collect the data\n1 enum type\n\
         status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|\
         Approximate solution|Exact solution|Crash|Unknown status|Unknown status\n1 planners\n\
         geometric_RRTstar\n1 common properties\nrange = 0.5\n5 properties for each run\n\
         approximate solution BOOLEAN\nsolution length REAL\nsolved BOOLEAN\nstatus ENUM\n\
         time REAL\n{runs} runs\n"
    )
    .unwrap();
    for i in 0..runs {
        let solved = i % 4 != 0;
        let length = if solved {
            format!("{}", 10.0 + (i % 7) as f64)
        } else {
            String::new()
        };
        let status = if solved { 6 } else { 4 };
        writeln!(
            w,
            "0; {length}; {}; {status}; {}; ",
            u8::from(solved),
            (i % 1000) as f64 * 1e-3
        )
        .unwrap();
    }
    writeln!(
        w,
        "2 progress properties for each run\nbest cost REAL\ntime REAL\n{runs} runs"
    )
    .unwrap();
    for _ in 0..runs {
        writeln!(w, "inf,0.1,;12.5,0.2,;11.25,0.3,;").unwrap();
    }
    writeln!(w, ".").unwrap();
}

#[test]
fn a_log_of_100000_runs_streams() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("big.log");
    let n = 100_000;
    big_log(&path, n);
    let blocks = count(&path);
    assert_eq!(blocks.len(), 1);
    assert_eq!(blocks[0].runs, n);
    assert_eq!(blocks[0].successes, n - n / 4);
    assert_eq!(blocks[0].progress_samples, 3 * n);
    assert!((median(&blocks[0].times) - 0.4995).abs() < 1e-12);
}
