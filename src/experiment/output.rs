//! Result files: `results.json`, `runs.csv`, `summary.csv`, `summary.json`.

use std::path::Path;

use anyhow::{Context, Result};

use super::summary::{METRICS, Summary};
use super::{Results, RunRecord};
use crate::fsutil::write_atomic;

/// Scalar columns of `runs.csv`, in order.
pub const RUN_COLUMNS: [&str; 21] = [
    "scene",
    "planner",
    "run",
    "seed",
    "success",
    "iterations",
    "tree_nodes",
    "collision_checks",
    "plan_time_s",
    "post_time_s",
    "time_s",
    "path_nodes_raw",
    "path_nodes_pruned",
    "length_raw",
    "length_pruned",
    "length_smoothed",
    "smoothed_collision_free",
    "smoothing_repairs",
    "smoothing_fallback",
    "min_clearance",
    "straight_line",
];

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn run_row(r: &RunRecord, straight_line: f64) -> Vec<String> {
    vec![
        r.scene.clone(),
        r.planner.to_string(),
        r.run.to_string(),
        r.seed.to_string(),
        r.success.to_string(),
        r.iterations.to_string(),
        r.tree_nodes.to_string(),
        r.collision_checks.to_string(),
        r.plan_time_s.to_string(),
        r.post_time_s.to_string(),
        r.time_s.to_string(),
        opt(r.path_nodes_raw),
        opt(r.path_nodes_pruned),
        opt(r.length_raw),
        opt(r.length_pruned),
        opt(r.length_smoothed),
        opt(r.smoothed_collision_free),
        opt(r.smoothing_repairs),
        opt(r.smoothing_fallback),
        opt(r.min_clearance),
        straight_line.to_string(),
    ]
}

/// `runs.csv` contents.
pub fn runs_csv(results: &Results) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(RUN_COLUMNS)?;
    for r in &results.runs {
        let sl = results
            .scene(&r.scene)
            .map_or(f64::NAN, |s| s.straight_line());
        w.write_record(run_row(r, sl))?;
    }
    Ok(w.into_inner()?)
}

/// `summary.csv` contents: one row per scene × planner, `<metric>_<stat>` columns.
pub fn summary_csv(summaries: &[Summary]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "scene",
        "planner",
        "runs",
        "successes",
        "success_rate",
        "invalid_smoothed",
        "smoothing_fallbacks",
        "straight_line",
        "min_clearance",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for m in METRICS {
        for s in ["mean", "median", "min", "max", "std"] {
            header.push(format!("{m}_{s}"));
        }
    }
    w.write_record(&header)?;
    for s in summaries {
        let mut row = vec![
            s.scene.clone(),
            s.planner.to_string(),
            s.runs.to_string(),
            s.successes.to_string(),
            s.success_rate.to_string(),
            s.invalid_smoothed.to_string(),
            s.smoothing_fallbacks.to_string(),
            s.straight_line.to_string(),
            opt(s.min_clearance),
        ];
        for m in METRICS {
            match s.stat(m) {
                Some(st) => {
                    for v in [st.mean, st.median, st.min, st.max, st.std] {
                        row.push(v.to_string());
                    }
                }
                None => row.extend(std::iter::repeat_n(String::new(), 5)),
            }
        }
        w.write_record(&row)?;
    }
    Ok(w.into_inner()?)
}

/// Writes all four result files into `dir`, each atomically.
pub fn write_results(dir: &Path, results: &Results) -> Result<()> {
    let summaries = results.summaries();
    let json = serde_json::to_vec(results).context("cannot serialise results")?;
    write_atomic(&dir.join("results.json"), &json)?;
    write_atomic(&dir.join("runs.csv"), &runs_csv(results)?)?;
    write_atomic(&dir.join("summary.csv"), &summary_csv(&summaries)?)?;
    let sj = serde_json::to_vec_pretty(&summaries).context("cannot serialise summary")?;
    write_atomic(&dir.join("summary.json"), &sj)?;
    Ok(())
}

/// Reads a `results.json` written by [`write_results`].
pub fn read_results(path: &Path) -> Result<Results> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_slice(&bytes)
        .with_context(|| format!("{}: not a planfig results file", path.display()))
}
