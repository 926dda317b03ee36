//! Huge experiments in bounded memory.
//!
//! Above [`STREAM_ABOVE`] runs (or with `--stream`), a command does not hold its run
//! records: [`RunStream`] writes each one to `runs.jsonl` (one JSON record per line, in
//! scene, planner, run order) as soon as its batch of runs has finished, and keeps only what
//! does not grow with the run count: where each scene × planner's lines start, the best path
//! found per scene, and the figure runs. When the last run is in, [`RunStream::finish`]
//! reads the file back: once to write `runs.csv` (whose reference columns need every run of
//! a 3D scene) and the passes of [`passes`] for exact summaries. `results.json` then holds
//! the metadata, the scenes, the figure runs' records and trees and the references, and
//! names `runs.jsonl` in `runs_file`; [`super::output::read_results`] reads both.

pub mod passes;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::comparison::{self, Compared, ComparisonRow};
use super::output::ResultFile;
use super::record::{RunRecord, RunRow};
use super::reference::{self, Reference};
use super::summary::Summary;
use super::{FIGURE_RUN, FigureData, FigureRun, KeepPaths, Metadata, Results};
use crate::fsutil::AtomicFile;
use crate::planner::{PlannerId, Planners};
use crate::scene::Scene;

/// Above this many runs per command (or shard), records are streamed to `runs.jsonl`
/// instead of being embedded in `results.json` (the limit of `--keep-paths`' default, too).
pub const STREAM_ABOVE: u64 = super::KEEP_ALL_PATHS_UP_TO;

/// What `results.json` says about the records it does not embed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunsFile {
    /// The file, relative to the folder of `results.json`: `runs.jsonl`.
    pub path: String,
    /// How many records (lines) it holds.
    pub runs: u64,
    /// SHA-256 of its contents, hex.
    pub sha256: String,
}

/// A result file written to disk while streaming, with its size and hash for the manifest.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WrittenFile {
    /// Which file.
    pub file: ResultFile,
    /// Its size in bytes.
    pub bytes: u64,
    /// SHA-256 of its contents, hex.
    pub sha256: String,
}

/// A writer that hashes and counts what passes through it.
struct Hashing<W: Write> {
    inner: W,
    hasher: Sha256,
    bytes: u64,
}

impl<W: Write> Hashing<W> {
    fn new(inner: W) -> Self {
        Hashing {
            inner,
            hasher: Sha256::new(),
            bytes: 0,
        }
    }

    fn finish(self) -> (W, u64, String) {
        let hex = self
            .hasher
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        (self.inner, self.bytes, hex)
    }
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hasher.update(&buf[..n]);
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// The lines of one scene × planner in `runs.jsonl`: byte offset of each stretch and its
/// line count (one stretch, as jobs run in scene, planner order).
#[derive(Debug)]
struct Group {
    scene: String,
    planner: PlannerId,
    spans: Vec<(u64, u64)>,
}

impl Group {
    fn records(&self) -> u64 {
        self.spans.iter().map(|s| s.1).sum()
    }
}

/// Run records being streamed to `runs.jsonl` in an output (staging) folder.
pub struct RunStream {
    dir: PathBuf,
    out: Hashing<AtomicFile>,
    keep: KeepPaths,
    groups: Vec<Group>,
    best: BTreeMap<String, Reference>,
    figure_records: Vec<RunRecord>,
    figure_runs: Vec<FigureRun>,
    lines: u64,
    line: Vec<u8>,
}

/// What a finished stream leaves: the results to write as `results.json` (records of the
/// figure runs only, `runs_file` set), the exact summaries, and the files already written.
#[derive(Debug)]
pub struct Streamed {
    /// `results.json`'s contents.
    pub results: Results,
    /// One summary per scene × planner, in the order of [`Results::summaries`].
    pub summaries: Vec<Summary>,
    /// The comparisons with each scene's baseline, as [`Results::comparisons`] gives them.
    pub comparisons: Vec<ComparisonRow>,
    /// `runs.jsonl` and `runs.csv`, already in place.
    pub written: Vec<WrittenFile>,
}

impl RunStream {
    /// Starts `runs.jsonl` in `dir`; `keep` decides which records keep their point lists.
    pub fn create(dir: &Path, keep: KeepPaths) -> Result<RunStream> {
        let path = dir.join(ResultFile::RunsJsonl.file_name());
        Ok(RunStream {
            dir: dir.to_path_buf(),
            out: Hashing::new(AtomicFile::create(&path)?),
            keep,
            groups: Vec::new(),
            best: BTreeMap::new(),
            figure_records: Vec::new(),
            figure_runs: Vec::new(),
            lines: 0,
            line: Vec::new(),
        })
    }

    /// Appends the next record in experiment order, with its trees when it is a figure run.
    pub fn push(&mut self, mut record: RunRecord, data: Option<FigureData>) -> Result<()> {
        // The best path found is taken before `keep` drops point lists.
        if let Some(b) = reference::best_found(std::iter::once(&record))
            && self
                .best
                .get(&record.scene)
                .is_none_or(|have| b.length < have.length)
        {
            self.best.insert(record.scene.clone(), b);
        }
        self.keep.apply(&mut record);
        if let Some(data) = data {
            self.figure_runs.push(FigureRun::of(&record, data));
        }
        let offset = self.out.bytes;
        match self.groups.last_mut() {
            Some(g) if g.scene == record.scene && g.planner == record.planner => {
                if let Some(s) = g.spans.last_mut() {
                    s.1 += 1;
                }
            }
            _ => match self
                .groups
                .iter_mut()
                .find(|g| g.scene == record.scene && g.planner == record.planner)
            {
                Some(g) => g.spans.push((offset, 1)),
                None => self.groups.push(Group {
                    scene: record.scene.clone(),
                    planner: record.planner,
                    spans: vec![(offset, 1)],
                }),
            },
        }
        self.line.clear();
        serde_json::to_writer(&mut self.line, &record).context("cannot serialise a run")?;
        self.line.push(b'\n');
        self.out
            .write_all(&self.line)
            .context("cannot write runs.jsonl")?;
        self.lines += 1;
        if record.run == FIGURE_RUN {
            self.figure_records.push(record);
        }
        Ok(())
    }

    /// Puts `runs.jsonl` in place and writes `runs.csv` and the summaries from it.
    /// `references` are the scenes' references when the caller knows them (a merge of
    /// shards); otherwise each is the exact optimum or the best path streamed.
    pub fn finish(
        self,
        metadata: Metadata,
        scenes: Vec<Scene>,
        references: Option<BTreeMap<String, Reference>>,
    ) -> Result<Streamed> {
        let RunStream {
            dir,
            out,
            groups,
            best,
            figure_records,
            figure_runs,
            lines,
            ..
        } = self;
        let (file, bytes, sha256) = out.finish();
        file.commit()?;
        let jsonl = dir.join(ResultFile::RunsJsonl.file_name());
        let planners = Planners::of(groups.iter().map(|g| g.planner));
        let reference = references.unwrap_or_else(|| {
            scenes
                .iter()
                .filter_map(|s| {
                    let r = reference::exact(s).or_else(|| best.get(&s.name).cloned())?;
                    Some((s.name.clone(), r))
                })
                .collect()
        });
        let mut written = vec![WrittenFile {
            file: ResultFile::RunsJsonl,
            bytes,
            sha256: sha256.clone(),
        }];
        let csv_path = dir.join(ResultFile::RunsCsv.file_name());
        let mut csv = csv::Writer::from_writer(Hashing::new(AtomicFile::create(&csv_path)?));
        let mut reader = BufReader::with_capacity(1 << 16, File::open(&jsonl)?);
        let mut summaries = Vec::with_capacity(groups.len());
        // The compared metrics' values (16 bytes a run), collected on the first pass: the
        // rank test needs every value of both samples.
        let mut compared = Vec::with_capacity(groups.len());
        for g in &groups {
            let mut values = Compared::default();
            let scene = scenes.iter().find(|s| s.name == g.scene);
            let straight_line = scene.map_or(f64::NAN, Scene::straight_line);
            let reference = reference.get(&g.scene);
            let reference_length = reference.map(|r| r.length);
            let mut read = |pass: usize, visit: &mut dyn FnMut(&RunRecord) -> Result<()>| {
                for_each_in(&mut reader, &jsonl, &planners, &g.spans, &mut |r| {
                    if pass == 0 {
                        csv.serialize(RunRow::new(r, straight_line, reference_length))?;
                        values.add(r);
                    }
                    visit(r)
                })
            };
            summaries.push(passes::summarize_passes(
                &g.scene,
                g.planner,
                straight_line,
                reference,
                g.records(),
                passes::COLLECT_UP_TO,
                &mut read,
            )?);
            compared.push((g.scene.clone(), g.planner, values));
        }
        let (file, bytes, sha) = csv
            .into_inner()
            .map_err(|e| e.into_error())
            .context("cannot write runs.csv")?
            .finish();
        file.commit()?;
        written.push(WrittenFile {
            file: ResultFile::RunsCsv,
            bytes,
            sha256: sha,
        });
        // The order of Results::summaries: scenes, then planners in registry order.
        let position = |s: &Summary| (scenes.iter().position(|x| x.name == s.scene), s.planner);
        summaries.sort_by_key(position);
        compared.sort_by_key(|c| (scenes.iter().position(|x| x.name == c.0), c.1));
        let comparisons = comparison::comparisons(&scenes, &compared);
        let mut results = Results {
            metadata,
            scenes,
            runs: figure_records,
            figure_runs,
            reference,
            runs_file: Some(RunsFile {
                path: ResultFile::RunsJsonl.file_name().to_string(),
                runs: lines,
                sha256,
            }),
            planners: Planners::default(),
        };
        let mut in_use = results.planners_in_use();
        for p in planners.iter() {
            in_use.insert(p);
        }
        results.planners = in_use;
        Ok(Streamed {
            results,
            summaries,
            comparisons,
            written,
        })
    }
}

/// Visits the records of `spans` (byte offset, line count) of a `runs.jsonl`.
fn for_each_in(
    reader: &mut BufReader<File>,
    path: &Path,
    planners: &Planners,
    spans: &[(u64, u64)],
    visit: &mut dyn FnMut(&RunRecord) -> Result<()>,
) -> Result<()> {
    let mut line = String::new();
    for &(offset, count) in spans {
        reader.seek(SeekFrom::Start(offset))?;
        for _ in 0..count {
            line.clear();
            if reader.read_line(&mut line)? == 0 {
                bail!("{}: ends early", path.display());
            }
            let r: RunRecord = planners
                .scope(|| serde_json::from_str(&line))
                .with_context(|| format!("{}: not a run record", path.display()))?;
            visit(&r)?;
        }
    }
    Ok(())
}

/// Longest line (one record) read from a `runs.jsonl`: a record with every point list is
/// well under a megabyte.
pub const MAX_RECORD_BYTES: u64 = 64 << 20;

/// A `runs.jsonl` being read record by record: a regular file only (a FIFO or a device
/// could block or never end), lines of at most [`MAX_RECORD_BYTES`], and, at the end, the
/// record count and SHA-256 that `results.json` names.
pub struct RunsReader {
    path: PathBuf,
    planners: Planners,
    reader: BufReader<File>,
    hasher: Sha256,
    expected: RunsFile,
    records: u64,
    line_no: u64,
    line: Vec<u8>,
}

impl RunsReader {
    /// Opens `path`, which `results.json` describes as `expected`; planner names resolve
    /// to `planners` first (those of that `results.json`).
    pub fn open(path: &Path, expected: &RunsFile, planners: &Planners) -> Result<RunsReader> {
        let meta =
            std::fs::metadata(path).with_context(|| format!("cannot read {}", path.display()))?;
        if !meta.is_file() {
            bail!("{}: cannot read: not a regular file", path.display());
        }
        let file = File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
        Ok(RunsReader {
            path: path.to_path_buf(),
            planners: planners.clone(),
            reader: BufReader::with_capacity(1 << 16, file),
            hasher: Sha256::new(),
            expected: expected.clone(),
            records: 0,
            line_no: 0,
            line: Vec::new(),
        })
    }

    /// The next record, or `None` at the end of the file (after checking the count and the
    /// hash).
    pub fn next_record(&mut self) -> Result<Option<RunRecord>> {
        loop {
            self.line.clear();
            let n = (&mut self.reader)
                .take(MAX_RECORD_BYTES + 1)
                .read_until(b'\n', &mut self.line)
                .with_context(|| format!("cannot read {}", self.path.display()))?;
            if n == 0 {
                return self.finish().map(|()| None);
            }
            self.line_no += 1;
            if n as u64 > MAX_RECORD_BYTES {
                bail!(
                    "{}: line {}: longer than {MAX_RECORD_BYTES} bytes, not a run record",
                    self.path.display(),
                    self.line_no
                );
            }
            self.hasher.update(&self.line);
            let text = std::str::from_utf8(&self.line).map_err(|_| {
                anyhow::anyhow!("{}: line {}: not UTF-8", self.path.display(), self.line_no)
            })?;
            if text.trim().is_empty() {
                continue;
            }
            if self.records >= self.expected.runs {
                bail!(
                    "{}: line {}: more records than the {} results.json names",
                    self.path.display(),
                    self.line_no,
                    self.expected.runs
                );
            }
            let r: RunRecord = self
                .planners
                .scope(|| serde_json::from_str(text))
                .with_context(|| {
                    format!(
                        "{}: line {}: not a run record",
                        self.path.display(),
                        self.line_no
                    )
                })?;
            self.records += 1;
            return Ok(Some(r));
        }
    }

    fn finish(&mut self) -> Result<()> {
        if self.records < self.expected.runs {
            bail!(
                "{}: {} records, but results.json names {}",
                self.path.display(),
                self.records,
                self.expected.runs
            );
        }
        let hex: String = std::mem::take(&mut self.hasher)
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        if hex != self.expected.sha256 {
            bail!(
                "{}: its SHA-256 is {hex}, but results.json names {}: the file was changed \
                 after the run",
                self.path.display(),
                self.expected.sha256
            );
        }
        Ok(())
    }
}

/// Reads every record of a `runs.jsonl` that `results.json` describes as `expected`.
pub fn read_runs(path: &Path, expected: &RunsFile, planners: &Planners) -> Result<Vec<RunRecord>> {
    let mut reader = RunsReader::open(path, expected, planners)?;
    let mut runs = Vec::new();
    while let Some(r) = reader.next_record()? {
        runs.push(r);
    }
    Ok(runs)
}
