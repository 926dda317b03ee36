//! Huge runs in bounded memory: records streamed to `runs.jsonl` give the same records,
//! `runs.csv` and summaries as records held in memory; `results.json` then names the file,
//! and `report` and `merge` read it. The limit is 20,000 runs.

mod common;

use std::path::Path;

use common::{ok, planfig, s};
use planfig::experiment::output::{read_results, read_results_header};
use planfig::experiment::{RunRecord, Summary};

fn scene() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/paper-2d.toml")
        .display()
        .to_string()
}

const RUN: [&str; 6] = ["--runs", "12", "--budget-iterations", "300", "--seed", "4"];

fn run(out: &Path, extra: &[&str]) {
    let sc = scene();
    let mut args = vec!["run", sc.as_str(), "--out", s(out)];
    args.extend(RUN);
    args.extend(extra);
    ok(&planfig(&args));
}

fn lines(p: &Path) -> Vec<RunRecord> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<RunRecord>(l).unwrap())
        .collect()
}

fn untimed(rs: &[RunRecord]) -> Vec<RunRecord> {
    rs.iter().map(RunRecord::without_timings).collect()
}

/// The summaries with every wall-clock statistic removed.
fn untimed_summaries(dir: &Path) -> Vec<Summary> {
    let mut v: Vec<Summary> =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    for s in &mut v {
        s.metrics
            .retain(|m, _| m.unit() != planfig::experiment::MetricUnit::Seconds);
    }
    v
}

/// `runs.csv` without its timing columns.
fn untimed_csv(dir: &Path) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(dir.join("runs.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    let keep: Vec<bool> = header.iter().map(|h| !h.ends_with("time_s")).collect();
    let mut rows = vec![header.iter().map(String::from).collect::<Vec<_>>()];
    for rec in r.records() {
        let rec = rec.unwrap();
        rows.push(
            rec.iter()
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(f, _)| f.to_string())
                .collect(),
        );
    }
    rows
}

#[test]
fn streamed_records_and_summaries_equal_the_in_memory_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let (mem, streamed) = (tmp.path().join("mem"), tmp.path().join("stream"));
    run(&mem, &[]);
    run(&streamed, &["--stream"]);

    // results.json: the in-memory one embeds every run; the streamed one only the figure
    // runs, and names runs.jsonl.
    let m = read_results_header(&mem.join("results.json")).unwrap();
    let h = read_results_header(&streamed.join("results.json")).unwrap();
    assert!(m.runs_file.is_none());
    let f = h.runs_file.as_ref().expect("runs_file");
    assert_eq!(
        (f.path.as_str(), f.runs),
        ("runs.jsonl", m.runs.len() as u64)
    );
    assert_eq!(h.runs.len(), 5, "one figure run per planner");
    assert!(h.runs.iter().all(|r| r.run == 0));
    assert_eq!(h.figure_runs, m.figure_runs);
    assert_eq!(h.reference, m.reference);

    // Read back, the streamed results are the in-memory ones.
    let full = read_results(&streamed.join("results.json")).unwrap();
    assert_eq!(untimed(&full.runs), untimed(&m.runs));
    assert_eq!(
        untimed(&lines(&streamed.join("runs.jsonl"))),
        untimed(&m.runs)
    );
    assert_eq!(untimed(&lines(&mem.join("runs.jsonl"))), untimed(&m.runs));
    assert_eq!(untimed_csv(&streamed), untimed_csv(&mem));
    assert_eq!(untimed_summaries(&streamed), untimed_summaries(&mem));
    // The summaries are exact, not sketched: they are those of the records read back.
    let recomputed: Vec<Summary> = full.summaries();
    let written: Vec<Summary> =
        serde_json::from_slice(&std::fs::read(streamed.join("summary.json")).unwrap()).unwrap();
    assert_eq!(written, recomputed);
    // So are the comparisons (the rank tests need every value, collected on the first pass).
    let compared: Vec<planfig::experiment::comparison::ComparisonRow> =
        serde_json::from_slice(&std::fs::read(streamed.join("comparisons.json")).unwrap()).unwrap();
    assert_eq!(compared, full.comparisons());
    assert_eq!(
        compared.len(),
        4 * 2,
        "four planners against rrt, two metrics"
    );
    assert!(
        written.iter().all(|s| s
            .stat(planfig::experiment::Metric::TimeS)
            .is_some_and(|t| t.median_ci.is_some())),
        "12 runs have a median interval"
    );

    // The manifest lists runs.jsonl with its true size and hash.
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(streamed.join("manifest.json")).unwrap()).unwrap();
    let entry = manifest["artifacts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["path"] == "runs.jsonl")
        .expect("runs.jsonl in the manifest")
        .clone();
    let bytes = std::fs::read(streamed.join("runs.jsonl")).unwrap();
    assert_eq!(entry["bytes"], bytes.len() as u64);
    assert_eq!(
        entry["sha256"],
        planfig::report::manifest::sha256_hex(&bytes)
    );
    assert_eq!(f.sha256, planfig::report::manifest::sha256_hex(&bytes));

    // The report reads the streamed folder and charts every run.
    ok(&planfig(&[
        "report",
        "--results",
        s(&streamed.join("results.json")),
        "--renderer",
        "plotters",
    ]));
    assert!(streamed.join("report.html").is_file());
}

#[test]
fn a_damaged_runs_file_is_refused_and_the_folder_kept() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    run(&out, &["--stream", "--planners", "rrt"]);
    let jsonl = out.join("runs.jsonl");
    let text = std::fs::read_to_string(&jsonl).unwrap();
    let report = || {
        planfig(&[
            "report",
            "--results",
            s(&out.join("results.json")),
            "--renderer",
            "plotters",
        ])
    };
    // Control: intact, it works.
    ok(&report());
    let before = std::fs::read(out.join("manifest.json")).unwrap();
    let short: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
    for (damaged, says) in [
        (short, "11 records, but results.json names 12"),
        (
            text.replacen("\"run\":3", "\"run\":\"x\"", 1),
            "line 4: not a run record",
        ),
        (
            format!("{text}{}", text.lines().next().unwrap()),
            "more records than the 12",
        ),
        // Same count, every line a record: the hash tells.
        (
            {
                let mut ls: Vec<&str> = text.lines().collect();
                ls.swap(1, 2);
                ls.join("\n") + "\n"
            },
            "SHA-256",
        ),
        (
            text.replacen("\"scene\":\"paper-2d\"", "\"scene\":\"zzz\"", 1),
            "SHA-256",
        ),
    ] {
        std::fs::write(&jsonl, damaged).unwrap();
        let r = report();
        assert_eq!(r.status.code(), Some(2));
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            err.contains("runs.jsonl") && err.contains(says),
            "{says}: {err}"
        );
        assert_eq!(std::fs::read(out.join("manifest.json")).unwrap(), before);
    }
    // Not a regular file: refused, not read (a FIFO would block).
    std::fs::remove_file(&jsonl).unwrap();
    std::fs::create_dir(&jsonl).unwrap();
    let r = report();
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("not a regular file"));
}

#[test]
fn streamed_shards_merge_into_the_streamed_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    run(&whole, &["--stream"]);
    let shards: Vec<_> = (0..3).map(|i| tmp.path().join(format!("s{i}"))).collect();
    for (i, d) in shards.iter().enumerate() {
        // Shard 1 embeds its records: a merge takes both kinds.
        let spec = format!("{i}/3");
        let mut extra = vec!["--shard", spec.as_str()];
        if i != 1 {
            extra.push("--stream");
        }
        run(d, &extra);
    }
    let merged = tmp.path().join("merged");
    ok(&planfig(&[
        "merge",
        s(&shards[1]),
        s(&shards[2]),
        s(&shards[0]),
        "--out",
        s(&merged),
    ]));
    let (m, w) = (
        read_results(&merged.join("results.json")).unwrap(),
        read_results(&whole.join("results.json")).unwrap(),
    );
    assert!(m.runs_file.is_some(), "a merge of streamed shards streams");
    assert_eq!(untimed(&m.runs), untimed(&w.runs));
    assert_eq!(m.figure_runs, w.figure_runs);
    assert_eq!(m.reference, w.reference);
    assert_eq!(untimed_csv(&merged), untimed_csv(&whole));
    assert_eq!(untimed_summaries(&merged), untimed_summaries(&whole));

    // A shard whose records were reordered is refused, naming it; the output stays.
    let before = std::fs::read(merged.join("results.json")).unwrap();
    let jsonl = shards[0].join("runs.jsonl");
    let text = std::fs::read_to_string(&jsonl).unwrap();
    let mut ls: Vec<&str> = text.lines().collect();
    ls.swap(0, 1);
    std::fs::write(&jsonl, ls.join("\n") + "\n").unwrap();
    let r = planfig(&[
        "merge",
        s(&shards[0]),
        s(&shards[1]),
        s(&shards[2]),
        "--out",
        s(&merged),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains(s(&shards[0])) && err.contains("belongs"),
        "{err}"
    );
    assert_eq!(std::fs::read(merged.join("results.json")).unwrap(), before);
}

#[test]
fn above_twenty_thousand_runs_records_stream_and_only_figure_runs_keep_points() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scene();
    for (runs, streamed) in [("20000", false), ("20001", true)] {
        let out = tmp.path().join(runs);
        ok(&planfig(&[
            "run",
            &sc,
            "--planners",
            "rrt",
            "--runs",
            runs,
            "--out",
            s(&out),
        ]));
        let h = read_results_header(&out.join("results.json")).unwrap();
        assert_eq!(h.runs_file.is_some(), streamed, "{runs} runs");
        let recs = lines(&out.join("runs.jsonl"));
        assert_eq!(recs.len(), runs.parse::<usize>().unwrap());
        let points = |r: &RunRecord| r.path.as_ref().map_or(0, |p| p.path_smoothed.len());
        assert!(points(&recs[0]) > 0, "the figure run keeps its points");
        // At the limit every run keeps its points; above it only the figure run.
        assert_eq!(recs.iter().skip(1).all(|r| points(r) == 0), streamed);
    }
}
