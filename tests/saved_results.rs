//! A saved `results.json` is input like any other: `report`, `merge` and `export-ompl` read
//! only a regular file of bounded size, parse it as they read it (no hang on a FIFO, no
//! unbounded read of a device, no 1 GB of memory for a 1 GB sparse file), and check every
//! scene, path and tree before anything is drawn (exit 2 naming scene, planner, run and
//! field; never a panic).
//!
//! `PLANFIG_TEST_BIN=/path/to/planfig` runs them against another build: against the build
//! before these fixes, each fails (hangs are cut off by the time limit).

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use common::{bin, s, tiny_scene};

/// An edit of a results file.
type Edit = Box<dyn Fn(&mut Value)>;

fn run(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .env("PLANFIG_NO_GPU", "1")
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code, peak memory (kB) and stderr of a run cut off after `limit` (then `None`).
fn bounded(args: &[&str], limit: Duration) -> (Option<i32>, i64, String) {
    let err_path = tempfile::NamedTempFile::new().unwrap().into_temp_path();
    // Reaped below with wait4, which also gives its peak memory.
    #[allow(clippy::zombie_processes)]
    let child = Command::new(bin())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let pid = child.id() as libc::pid_t;
    let t0 = Instant::now();
    loop {
        let mut status = 0;
        // SAFETY: an all-zero rusage is valid; wait4 fills it for our own child.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        let got = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if got == pid {
            let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
            let err = fs::read_to_string(&err_path).unwrap_or_default();
            return (code, usage.ru_maxrss, err);
        }
        if t0.elapsed() > limit {
            // SAFETY: kill and reap our own child.
            unsafe {
                libc::kill(pid, libc::SIGKILL);
                libc::waitpid(pid, &mut status, 0);
            }
            return (None, 0, format!("still running after {limit:?}"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A run of the tiny scene into `dir/out`; its results.json.
fn results(dir: &Path) -> PathBuf {
    let sc = dir.join("tiny.toml");
    fs::write(&sc, tiny_scene(2)).unwrap();
    let out = dir.join("out");
    let o = run(&["run", s(&sc), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    out.join("results.json")
}

/// The commands that read a results file, pointed at `file`.
fn readers(file: &Path, out: &Path) -> Vec<Vec<String>> {
    let (f, o) = (s(file).to_string(), s(out).to_string());
    vec![
        vec![
            "report".into(),
            "--results".into(),
            f.clone(),
            "--out".into(),
            o.clone(),
        ],
        vec!["export-ompl".into(), f.clone(), "--out".into(), o.clone()],
        vec!["merge".into(), f, "--out".into(), o],
    ]
}

#[test]
fn a_results_file_must_be_a_regular_file_of_bounded_size() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let fifo = tmp.path().join("fifo.json");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let random = tmp.path().join("random.json");
    std::os::unix::fs::symlink("/dev/urandom", &random).unwrap();
    // Sparse: no disk used; one larger than the limit, one within it.
    let huge = tmp.path().join("huge.json");
    fs::File::create(&huge).unwrap().set_len(5 << 30).unwrap();
    let sparse = tmp.path().join("sparse.json");
    fs::File::create(&sparse).unwrap().set_len(1 << 30).unwrap();
    for (file, says) in [
        (&fifo, "a FIFO (named pipe), not a regular file"),
        (&random, "a character device, not a regular file"),
        (
            &huge,
            "5368709120 bytes is larger than the limit of 4294967296 bytes",
        ),
        (&sparse, "not a planfig results file"),
    ] {
        for args in readers(file, &out) {
            let a: Vec<&str> = args.iter().map(String::as_str).collect();
            let t0 = Instant::now();
            let (code, rss_kb, err) = bounded(&a, Duration::from_secs(20));
            assert_eq!(code, Some(2), "{a:?}: {err}");
            assert!(err.contains(says) && err.contains(s(file)), "{a:?}: {err}");
            assert!(
                t0.elapsed() < Duration::from_secs(10),
                "{a:?}: {:?}",
                t0.elapsed()
            );
            assert!(rss_kb < 300_000, "{a:?}: {rss_kb} kB of memory");
        }
    }
    assert!(!out.exists(), "nothing was written");
    // Control: the same commands accept a real results file.
    let good = results(tmp.path());
    for args in readers(&good, &out).into_iter().take(2) {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(&a);
        assert!(o.status.success(), "{a:?}: {}", stderr(&o));
    }
}

/// Writes `results` with `edit` applied next to the original, as `<name>/results.json`.
fn tampered(original: &Path, name: &str, edit: impl Fn(&mut Value)) -> PathBuf {
    let mut v: Value = serde_json::from_slice(&fs::read(original).unwrap()).unwrap();
    edit(&mut v);
    let dir = original.parent().unwrap().parent().unwrap().join(name);
    fs::create_dir_all(&dir).unwrap();
    let p = dir.join("results.json");
    fs::write(&p, serde_json::to_vec(&v).unwrap()).unwrap();
    p
}

#[test]
fn tampered_results_are_refused_naming_scene_planner_run_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let good = results(tmp.path());
    const TREE: &str = "/figure_runs/0/trees/0";
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "parent",
            Box::new(|v| {
                v.pointer_mut(&format!("{TREE}/parents/1"))
                    .unwrap()
                    .clone_from(&json!(999_999))
            }),
            "planner rrt, run 0: figure_runs trees[0].parents[1]: is 999999",
        ),
        (
            "parents",
            Box::new(|v| {
                let p = v.pointer_mut(&format!("{TREE}/parents")).unwrap();
                p.as_array_mut().unwrap().pop();
            }),
            "figure_runs trees[0].parents: has",
        ),
        (
            "node",
            Box::new(|v| {
                v.pointer_mut(&format!("{TREE}/nodes/1"))
                    .unwrap()
                    .clone_from(&json!([5.0]))
            }),
            "figure_runs trees[0].nodes[1]: has 1 coordinates, but the scene's states have 2",
        ),
        (
            "point",
            Box::new(|v| {
                v.pointer_mut("/runs/0/path/path_raw/0")
                    .unwrap()
                    .clone_from(&json!([1.0]))
            }),
            "scene \"tiny\", planner rrt, run 0: path.path_raw[0]: has 1 coordinates",
        ),
        // 38e5b7f read these as data (a negative time into the medians).
        (
            "time",
            Box::new(|v| v["runs"][0]["time_s"] = json!(-1.0)),
            "planner rrt, run 0: time_s: -1 is not a finite number of at least 0",
        ),
        (
            "length",
            Box::new(|v| v["runs"][0]["path"]["length_smoothed"] = json!(-5.0)),
            "planner rrt, run 0: path.length_smoothed: -5 is not a finite number of at least 0",
        ),
        (
            "twice",
            Box::new(|v| {
                let first = v["runs"][0].clone();
                v["runs"].as_array_mut().unwrap().push(first);
            }),
            "scene \"tiny\", planner rrt, run 0: appears twice",
        ),
        (
            "bounds1",
            Box::new(|v| v["scenes"][0]["bounds_min"] = json!([0.0])),
            "scenes[0].bounds.min (scene \"tiny\"): has 1 components but dim = 2",
        ),
        (
            "dim7",
            Box::new(|v| v["scenes"][0]["dim"] = json!(7)),
            "scenes[0].dim (scene \"tiny\"): must be 2 or 3, got 7",
        ),
        (
            "inverted",
            Box::new(|v| v["scenes"][0]["bounds_max"] = json!([-100.0, 100.0])),
            "scenes[0].bounds (scene \"tiny\"): min must be below max on every axis",
        ),
        (
            "radius",
            Box::new(|v| v["scenes"][0]["obstacles"][0]["radius"] = json!(-1e-300)),
            "scenes[0].obstacle[0].radius (scene \"tiny\"): must be positive, got -1e-300",
        ),
    ];
    for (name, edit, says) in &cases {
        let file = tampered(&good, name, edit);
        for args in readers(&file, &tmp.path().join(format!("o-{name}"))) {
            let a: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = run(&a);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{name} {a:?}: {err}");
            assert!(
                err.contains(says) && err.contains(s(&file)),
                "{name} {a:?}: {err}"
            );
            assert!(!err.contains("panicked"), "{name}: {err}");
        }
    }
    // Control: an untouched copy is drawn.
    let same = tampered(&good, "untouched", |_| {});
    let o = run(&["report", "--results", s(&same), "--renderer", "plotters"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
