//! Result files: `results.json`, `runs.csv`, `summary.csv`, `summary.json`,
//! `comparisons.csv`, `comparisons.json`.

use std::path::Path;

use anyhow::{Context, Result};

use serde::Serialize;

use super::Results;
use super::comparison::{ComparisonRow, comparisons_csv};
use super::record::RunRow;
use super::summary::{Metric, Stats, Summary};
use crate::planner::Planners;

/// `runs.csv` contents: one [`RunRow`] per run.
pub fn runs_csv(results: &Results) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in &results.runs {
        let sl = results
            .scene(&r.scene)
            .map_or(f64::NAN, |s| s.straight_line());
        let reference = results.reference_of(&r.scene).map(|x| x.length);
        w.serialize(RunRow::new(r, sl, reference))?;
    }
    Ok(w.into_inner()?)
}

/// The scalar columns of a `summary.csv` row before the per-metric statistics.
#[derive(Debug, Serialize)]
struct SummaryPrefix<'a> {
    scene: &'a str,
    planner: &'static str,
    runs: usize,
    successes: usize,
    success_rate: f64,
    success_ci_low: f64,
    success_ci_high: f64,
    invalid_smoothed: usize,
    smoothing_fallbacks: usize,
    straight_line: f64,
    reference_length: Option<f64>,
    reference_exact: Option<bool>,
    min_clearance: Option<f64>,
}

impl<'a> SummaryPrefix<'a> {
    fn new(s: &'a Summary) -> Self {
        SummaryPrefix {
            scene: &s.scene,
            planner: s.planner.name(),
            runs: s.runs,
            successes: s.successes,
            success_rate: s.success_rate,
            success_ci_low: s.success_ci[0],
            success_ci_high: s.success_ci[1],
            invalid_smoothed: s.invalid_smoothed,
            smoothing_fallbacks: s.smoothing_fallbacks,
            straight_line: s.straight_line,
            reference_length: s.reference_length,
            reference_exact: s.reference_exact,
            min_clearance: s.min_clearance,
        }
    }
}

/// The header and the row csv derives from a serialisable struct.
fn csv_record<T: Serialize>(v: &T) -> Result<(csv::StringRecord, csv::StringRecord)> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(v)?;
    let bytes = w.into_inner()?;
    let mut r = csv::Reader::from_reader(bytes.as_slice());
    let header = r.headers()?.clone();
    let row = r.records().next().context("csv wrote no row")??;
    Ok((header, row))
}

/// `summary.csv` contents: one row per scene × planner; the columns of [`SummaryPrefix`]
/// then `<metric>_<stat>` for every [`Metric`] and every statistic of [`Stats`].
pub fn summary_csv(summaries: &[Summary]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for (i, s) in summaries.iter().enumerate() {
        let (header, mut row) = csv_record(&SummaryPrefix::new(s))?;
        if i == 0 {
            let mut h = header;
            for m in Metric::ALL {
                for stat in Stats::FIELDS {
                    h.push_field(&format!("{m}_{stat}"));
                }
            }
            w.write_record(&h)?;
        }
        for m in Metric::ALL {
            match s.stat(m) {
                Some(st) => {
                    for v in st.values() {
                        row.push_field(&v.map_or(String::new(), |v| v.to_string()));
                    }
                }
                None => {
                    for _ in Stats::FIELDS {
                        row.push_field("");
                    }
                }
            }
        }
        w.write_record(&row)?;
    }
    Ok(w.into_inner()?)
}

/// One of the result files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultFile {
    /// `results.json`: metadata, scenes, every run, figure runs, references.
    Results,
    /// `runs.csv`: one row per run.
    RunsCsv,
    /// `summary.csv`: one row per scene × planner.
    SummaryCsv,
    /// `summary.json`: the same summaries as JSON.
    SummaryJson,
    /// `runs.jsonl`: every run record, one JSON object per line.
    RunsJsonl,
    /// `comparisons.csv`: each planner against its scene's baseline.
    ComparisonsCsv,
    /// `comparisons.json`: the same rows as JSON.
    ComparisonsJson,
}

impl ResultFile {
    /// Its file name in the output folder.
    pub fn file_name(self) -> &'static str {
        match self {
            ResultFile::Results => "results.json",
            ResultFile::RunsCsv => "runs.csv",
            ResultFile::SummaryCsv => "summary.csv",
            ResultFile::SummaryJson => "summary.json",
            ResultFile::RunsJsonl => "runs.jsonl",
            ResultFile::ComparisonsCsv => "comparisons.csv",
            ResultFile::ComparisonsJson => "comparisons.json",
        }
    }
}

/// `runs.jsonl` contents: one record per line, in the order of `results.runs`.
pub fn runs_jsonl(results: &Results) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    for r in &results.runs {
        serde_json::to_writer(&mut out, r).context("cannot serialise a run")?;
        out.push(b'\n');
    }
    Ok(out)
}

/// The result files of results held in memory, and their contents.
pub fn result_files(results: &Results) -> Result<Vec<(ResultFile, Vec<u8>)>> {
    let summaries = results.summaries();
    let mut files = summary_files(results, &summaries, &results.comparisons())?;
    files.push((ResultFile::RunsCsv, runs_csv(results)?));
    files.push((ResultFile::RunsJsonl, runs_jsonl(results)?));
    Ok(files)
}

/// `results.json`, `summary.csv`, `summary.json`, `comparisons.csv` and `comparisons.json`
/// of these results, summaries and comparisons (all a streamed run writes at its end).
pub fn summary_files(
    results: &Results,
    summaries: &[Summary],
    comparisons: &[ComparisonRow],
) -> Result<Vec<(ResultFile, Vec<u8>)>> {
    let json = serde_json::to_vec(results).context("cannot serialise results")?;
    let sj = serde_json::to_vec_pretty(summaries).context("cannot serialise summary")?;
    let mut files = vec![
        (ResultFile::Results, json),
        (ResultFile::SummaryCsv, summary_csv(summaries)?),
        (ResultFile::SummaryJson, sj),
    ];
    files.extend(comparison_files(comparisons)?);
    Ok(files)
}

/// `comparisons.csv` and `comparisons.json` of these rows.
pub fn comparison_files(comparisons: &[ComparisonRow]) -> Result<Vec<(ResultFile, Vec<u8>)>> {
    let cj = serde_json::to_vec_pretty(comparisons).context("cannot serialise comparisons")?;
    Ok(vec![
        (ResultFile::ComparisonsCsv, comparisons_csv(comparisons)?),
        (ResultFile::ComparisonsJson, cj),
    ])
}

/// Reads a `results.json` written from [`result_files`] or by a streamed run, with every
/// record: those of `runs.jsonl` beside it when `runs_file` names it.
pub fn read_results(path: &Path) -> Result<Results> {
    let mut results = read_results_header(path)?;
    if let Some(f) = &results.runs_file {
        let dir = path.parent().unwrap_or(Path::new("."));
        let file = dir.join(&f.path);
        results.runs = super::stream::read_runs(&file, f, &results.planners)?;
        super::verify::verify_runs(&results, &results.runs, &file)?;
    }
    Ok(results)
}

/// One JSON value of type `T` from the file `path` (a regular file of at most
/// [`MAX_RESULTS_BYTES`]), parsed as it is read.
fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let mut file = crate::fsutil::open_regular(path, MAX_RESULTS_BYTES)?;
    let parsed: serde_json::Result<T> =
        serde_json::from_reader(std::io::BufReader::with_capacity(1 << 16, &mut file));
    if file.exceeded() {
        return Err(file.too_large().into());
    }
    parsed.with_context(|| format!("{}: not a planfig results file", path.display()))
}

/// Largest `results.json` accepted, in bytes (4 GiB): far above what a run embeds (at most
/// [`super::stream::STREAM_ABOVE`] records; larger runs stream theirs to `runs.jsonl`).
pub const MAX_RESULTS_BYTES: u64 = 4 << 30;

/// Reads a `results.json` as it is on disk: when `runs_file` is set, `runs` holds only the
/// figure runs' records and the others stay in `runs.jsonl`.
///
/// Like scene files and `runs.jsonl`, it must be a regular file (or a symbolic link to one:
/// never a FIFO or a device) of at most [`MAX_RESULTS_BYTES`], and it is parsed as it is
/// read, never held whole in memory.
pub fn read_results_header(path: &Path) -> Result<Results> {
    // The planners first: the records' planner names are theirs (an imported "rrt" is not
    // planfig's), whatever the order of the keys.
    #[derive(serde::Deserialize)]
    struct PlannersOnly {
        #[serde(default = "Planners::builtins")]
        planners: Planners,
    }
    let planners = read_json::<PlannersOnly>(path)?.planners;
    let results = planners.scope(|| read_json::<Results>(path))?;
    if let Some(f) = &results.runs_file
        && f.path != ResultFile::RunsJsonl.file_name()
    {
        anyhow::bail!(
            "{}: runs_file.path: {:?} must be \"runs.jsonl\" (beside results.json)",
            path.display(),
            f.path
        );
    }
    super::verify::verify(&results, path)?;
    Ok(results)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{Declared, PlannerId, Stopping};

    /// A saved result set whose planner is named like a built-in but is not one (an
    /// imported OMPL `rrt`) reads back as its own planner, with its label and colour.
    #[test]
    fn a_declared_planner_named_like_a_builtin_reads_back_as_itself() {
        let scene = crate::scene::Scene::parse(
            "name = \"t\"\ndim = 2\nbounds = { min = [0.0, 0.0], max = [10.0, 10.0] }\n\
             start = [1.0, 1.0]\ngoal = [9.0, 9.0]\n[experiment]\nruns = 1\nplanners = [\"rrt\"]\n",
            Path::new("t.toml"),
        )
        .unwrap();
        let theirs = PlannerId::intern(&Declared {
            name: "rrt",
            label: "geometric_RRT",
            ompl_name: "RRT",
            stream_id: 77,
            color: 0x112233,
            tree_color: (0x445566, 90),
            stopping: Stopping::FirstSolution,
        });
        let mut record = crate::experiment::run_one(&scene, PlannerId::RRT, 0, 1);
        record.planner = theirs;
        let mut results = Results::new(
            crate::experiment::Metadata::collect(1, false),
            vec![scene],
            vec![record],
            vec![],
        );
        results.planners = crate::planner::Planners::of([theirs]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.json");
        let json = result_files(&results).unwrap().remove(0).1;
        std::fs::write(&path, &json).unwrap();
        let back = read_results(&path).unwrap();
        assert_eq!(back.runs[0].planner, theirs);
        assert_eq!(back.runs[0].planner.label(), "geometric_RRT");
        assert_eq!(back.summaries()[0].planner, theirs);
        // Negative control: without the `planners` key the name is the built-in's.
        let mut v: serde_json::Value = serde_json::from_slice(&json).unwrap();
        v.as_object_mut().unwrap().remove("planners");
        std::fs::write(&path, serde_json::to_vec(&v).unwrap()).unwrap();
        let old = read_results(&path).unwrap();
        assert_eq!(old.runs[0].planner, PlannerId::RRT);
    }
}
