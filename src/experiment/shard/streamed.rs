//! Merging shards in bounded memory: each shard's records are read one at a time (from its
//! `runs.jsonl`, or from its `results.json` when it embeds them) and interleaved back into
//! experiment order, straight into a [`RunStream`].

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Result, bail};

use super::{Checked, check};
use crate::experiment::stream::{RunStream, RunsReader};
use crate::experiment::verify::check_record;
use crate::experiment::{FigureData, Results, RunRecord};
use crate::planner::PlannerId;

/// One shard's records, in its job order.
pub enum ShardRuns {
    /// Embedded in its `results.json`.
    Memory(std::vec::IntoIter<RunRecord>),
    /// In its `runs.jsonl` (count and hash checked at its end).
    File(Box<RunsReader>),
}

impl ShardRuns {
    /// The records of a shard read with [`crate::experiment::output::read_results_header`]
    /// from `dir`: those of `runs.jsonl` when `runs_file` names it, else its own `runs`.
    pub fn of(results: &mut Results, dir: &Path) -> Result<ShardRuns> {
        match &results.runs_file {
            Some(f) => Ok(ShardRuns::File(Box::new(RunsReader::open(
                &dir.join(&f.path),
                f,
                &results.planners,
            )?))),
            None => Ok(ShardRuns::Memory(
                std::mem::take(&mut results.runs).into_iter(),
            )),
        }
    }

    fn next(&mut self) -> Result<Option<RunRecord>> {
        match self {
            ShardRuns::Memory(it) => Ok(it.next()),
            ShardRuns::File(r) => r.next_record(),
        }
    }
}

/// Checks the shards (`(name, results without their records, records)`) and streams their
/// records, in experiment order, into `stream`; returns what they share, for
/// [`RunStream::finish`].
pub fn merge_into(
    shards: Vec<(String, Results, ShardRuns)>,
    stream: &mut RunStream,
) -> Result<Checked> {
    let refs: Vec<(String, &Results)> = shards.iter().map(|(n, r, _)| (n.clone(), r)).collect();
    let checked = check(&refs)?;
    // Each shard's place in the job order is its index.
    let mut by_index: Vec<Option<(String, ShardRuns)>> = (0..checked.count).map(|_| None).collect();
    let mut trees: BTreeMap<(String, PlannerId, u32), FigureData> = BTreeMap::new();
    for (name, r, runs) in shards {
        for f in r.figure_runs {
            let data = FigureData {
                trees: f.trees,
                events: f.events,
            };
            trees.insert((f.scene, f.planner, f.run), data);
        }
        let index = r.metadata.shard.as_ref().map_or(0, |s| s.shard.index);
        by_index[index as usize] = Some((name, runs));
    }
    let mut shards: Vec<(String, ShardRuns)> = by_index.into_iter().flatten().collect();
    let count = u64::from(checked.count);
    let mut job = 0u64;
    for (scene, planner, runs) in &checked.groups {
        for run in 0..*runs {
            let (name, source) = &mut shards[(job % count) as usize];
            let Some(r) = source.next()? else {
                bail!(
                    "{name}: ends before run {run} of {planner} on {scene} (job {job} of the experiment)"
                );
            };
            if r.scene != *scene || r.planner != *planner || r.run != run {
                bail!(
                    "{name}: holds run {} of {} on {} where run {run} of {planner} on {scene} belongs \
                     (job {job}); a shard's records must stay in the order it wrote them",
                    r.run,
                    r.planner,
                    r.scene
                );
            }
            // A record read from a shard's runs.jsonl is checked like one in results.json.
            if let Some(sc) = checked.scenes.iter().find(|s| s.name == r.scene)
                && let Err((field, problem)) = check_record(sc, &r)
            {
                bail!("{name}: scene {scene:?}, planner {planner}, run {run}: {field}: {problem}");
            }
            let t = trees.remove(&(r.scene.clone(), r.planner, r.run));
            stream.push(r, t)?;
            job += 1;
        }
    }
    for (name, source) in &mut shards {
        if let Some(r) = source.next()? {
            bail!(
                "{name}: holds more runs than its share (run {} of {} on {} is extra)",
                r.run,
                r.planner,
                r.scene
            );
        }
    }
    Ok(checked)
}
