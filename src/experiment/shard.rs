//! Sharded runs: shard `I` of `N` runs the jobs whose index in the experiment's (scene,
//! planner, run) order is `I` modulo `N` (balanced: the counts differ by at most one), and
//! [`merge`] puts shards back together into exactly the result set an unsharded run makes,
//! apart from timings and metadata.

mod env;
pub mod streamed;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{KeepPaths, Reference, Results, RunOptions};
use crate::planner::PlannerId;
use crate::scene::Scene;

/// Which shard of how many.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based index.
    pub index: u32,
    /// Number of shards.
    pub count: u32,
}

/// Why a shard cannot be chosen, or shards cannot be merged.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ShardError {
    /// `--shard` is not `I/N` with `0 <= I < N`.
    #[error("--shard must be I/N with 0 <= I < N (or auto), not {0:?}")]
    Syntax(String),
    /// `--shard auto` without a scheduler's variables.
    #[error(
        "--shard auto needs SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT (or \
         SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX), or JOB_COMPLETION_INDEX with \
         --shard-count N; none is set"
    )]
    NoEnvironment,
    /// A scheduler variable that does not give a valid shard.
    #[error("{0}")]
    BadEnvironment(String),
    /// A results file that is not a shard.
    #[error("{0} is not a shard (its results were not written with --shard)")]
    NotAShard(String),
    /// Shards of different experiments, planfig versions or shard counts.
    #[error("{0} and {1} come from different {2}; merge only shards of one sharded run")]
    Mismatch(String, String, &'static str),
    /// Shards written with different `--keep-paths`.
    #[error(
        "{0} and {1} were written with different --keep-paths ({2} and {3}); their point lists \
         would mix: merge only shards of one sharded run"
    )]
    KeepPaths(String, String, String, String),
    /// The same shard twice.
    #[error("shard {index}/{count} is given twice: {0} and {1}", index = .2.index, count = .2.count)]
    Duplicate(String, String, Shard),
    /// Shards missing.
    #[error("missing shard(s) {0} of {1}")]
    Missing(String, u32),
    /// Shards whose runs do not add up to the experiment.
    #[error("the shards hold {0} runs, but the experiment has {1}")]
    Runs(usize, u64),
    /// A run that more than one shard holds (or one shard twice).
    #[error("run {run} of {planner} on {scene} is held more than once by the shards")]
    Repeated {
        /// Scene name.
        scene: String,
        /// Planner.
        planner: PlannerId,
        /// Run index.
        run: u32,
    },
    /// A run that is not one of the experiment's jobs.
    #[error("run {run} of {planner} on {scene} is not one of the experiment's jobs")]
    Stray {
        /// Scene name.
        scene: String,
        /// Planner.
        planner: PlannerId,
        /// Run index.
        run: u32,
    },
}

impl Shard {
    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError::Syntax(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            env::whole(i.trim()).ok_or_else(bad)?,
            env::whole(n.trim()).ok_or_else(bad)?,
        );
        let (index, count) = match (u32::try_from(index), u32::try_from(count)) {
            (Ok(i), Ok(n)) => (i, n),
            _ => {
                return Err(ShardError::Syntax(format!(
                    "{s}: at most {} shards",
                    u32::MAX
                )));
            }
        };
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether job `i` (in experiment order) belongs to this shard.
    pub fn contains(&self, i: u64) -> bool {
        i % u64::from(self.count) == u64::from(self.index)
    }
}

/// What a shard records about itself in `results.json` (`metadata.shard`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardInfo {
    /// Which shard.
    #[serde(flatten)]
    pub shard: Shard,
    /// SHA-256 of the scenes as run and the options that choose the jobs; equal for every
    /// shard of one run.
    pub fingerprint: String,
    /// The experiment's (scene, planner) groups in job order, with their run counts.
    pub groups: Vec<(String, PlannerId, u32)>,
    /// Which runs kept their point lists (`--keep-paths`, resolved): `all`, `figure` or
    /// `none` (absent in shards written before planfig recorded it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keep_paths: Option<String>,
}

/// The fingerprint of an experiment: the scenes as run (overrides applied), the options
/// that choose its jobs, and which runs keep their point lists.
pub fn fingerprint(scenes: &[Scene], opts: &RunOptions, keep: KeepPaths) -> String {
    let planners: Option<Vec<&str>> = opts
        .planners
        .as_ref()
        .map(|ps| ps.iter().map(|p| p.name()).collect());
    let key = serde_json::json!({
        "scenes": scenes,
        "runs": opts.runs,
        "seed": opts.seed,
        "planners": planners,
        "keep_paths": keep.name(),
    });
    crate::fsutil::sha256_hex(key.to_string().as_bytes())
}

/// What every shard of one run shares, once [`check`] has found them complete and
/// consistent.
#[derive(Debug)]
pub struct Checked {
    /// The merged metadata (no shard, time-limited if any shard was).
    pub metadata: super::Metadata,
    /// The scenes as run.
    pub scenes: Vec<Scene>,
    /// The experiment's (scene, planner) groups in job order, with their run counts.
    pub groups: Vec<(String, PlannerId, u32)>,
    /// The number of shards.
    pub count: u32,
    /// Each scene's reference: the exact optimum is the same in every shard, the best
    /// found is the best of theirs (each computed before `--keep-paths` dropped points).
    pub reference: BTreeMap<String, Reference>,
}

/// Checks that `shards` (`(name, results)`, named in messages) are every shard of one run
/// exactly once: same planfig version, scenes, options and shard count.
pub fn check(shards: &[(String, &Results)]) -> Result<Checked, ShardError> {
    let mut infos = Vec::with_capacity(shards.len());
    for (name, r) in shards {
        let info = r
            .metadata
            .shard
            .clone()
            .ok_or_else(|| ShardError::NotAShard(name.clone()))?;
        infos.push(info);
    }
    let Some(((first_name, first), first_info)) = shards.first().zip(infos.first()) else {
        return Err(ShardError::Missing("all".into(), 0));
    };
    let mut seen: BTreeMap<u32, &str> = BTreeMap::new();
    for ((name, r), info) in shards.iter().zip(&infos) {
        if r.metadata.planfig_version != first.metadata.planfig_version {
            return Err(ShardError::Mismatch(
                first_name.clone(),
                name.clone(),
                "planfig versions",
            ));
        }
        if info.keep_paths != first_info.keep_paths {
            let shown = |k: &Option<String>| k.clone().unwrap_or_else(|| "unrecorded".into());
            return Err(ShardError::KeepPaths(
                first_name.clone(),
                name.clone(),
                shown(&first_info.keep_paths),
                shown(&info.keep_paths),
            ));
        }
        if info.fingerprint != first_info.fingerprint || info.groups != first_info.groups {
            return Err(ShardError::Mismatch(
                first_name.clone(),
                name.clone(),
                "scenes or options",
            ));
        }
        if info.shard.count != first_info.shard.count {
            return Err(ShardError::Mismatch(
                first_name.clone(),
                name.clone(),
                "shard counts",
            ));
        }
        if let Some(other) = seen.insert(info.shard.index, name) {
            return Err(ShardError::Duplicate(
                other.to_string(),
                name.clone(),
                info.shard,
            ));
        }
    }
    let count = first_info.shard.count;
    let missing: Vec<String> = (0..count)
        .filter(|i| !seen.contains_key(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(ShardError::Missing(missing.join(", "), count));
    }
    let mut metadata = first.metadata.clone();
    metadata.shard = None;
    metadata.time_limited = shards.iter().any(|(_, r)| r.metadata.time_limited);
    let mut reference: BTreeMap<String, Reference> = BTreeMap::new();
    for (_, r) in shards {
        for (scene, x) in &r.reference {
            match reference.get(scene) {
                Some(have) if have.exact || have.length <= x.length => {}
                _ => {
                    reference.insert(scene.clone(), x.clone());
                }
            }
        }
    }
    Ok(Checked {
        metadata,
        scenes: first.scenes.clone(),
        groups: first_info.groups.clone(),
        count,
        reference,
    })
}

/// Merges the shards (`(name, results)` pairs, named in messages, every record in memory)
/// into the unsharded result set: every shard of one run exactly once, runs and figure runs
/// in experiment order.
pub fn merge(shards: Vec<(String, Results)>) -> Result<Results, ShardError> {
    let refs: Vec<(String, &Results)> = shards.iter().map(|(n, r)| (n.clone(), r)).collect();
    let Checked {
        metadata,
        scenes,
        groups,
        reference,
        ..
    } = check(&refs)?;
    // Experiment order: (group position, run).
    let group_of: BTreeMap<(&str, PlannerId), usize> = groups
        .iter()
        .enumerate()
        .map(|(g, (s, p, _))| ((s.as_str(), *p), g))
        .collect();
    let expected: u64 = groups.iter().map(|g| u64::from(g.2)).sum();
    let (mut runs, mut figure_runs) = (Vec::new(), Vec::new());
    let mut planners = crate::planner::Planners::default();
    for (_, r) in shards {
        for p in r.planners.iter() {
            planners.insert(p);
        }
        runs.extend(r.runs);
        figure_runs.extend(r.figure_runs);
    }
    let key = |scene: &str, planner: PlannerId, run: u32| {
        (
            group_of
                .get(&(scene, planner))
                .copied()
                .unwrap_or(usize::MAX),
            run,
        )
    };
    runs.sort_by_key(|r| key(&r.scene, r.planner, r.run));
    figure_runs.sort_by_key(|f| key(&f.scene, f.planner, f.run));
    let which = |r: &super::RunRecord| (r.scene.clone(), r.planner, r.run);
    let runs_of = |scene: &str, planner: PlannerId| {
        groups
            .iter()
            .find(|g| g.0 == scene && g.1 == planner)
            .map(|g| g.2)
    };
    if let Some(r) = runs
        .iter()
        .find(|r| runs_of(&r.scene, r.planner).is_none_or(|n| r.run >= n))
    {
        let (scene, planner, run) = which(r);
        return Err(ShardError::Stray {
            scene,
            planner,
            run,
        });
    }
    if let Some(w) = runs.windows(2).find(|w| {
        key(&w[0].scene, w[0].planner, w[0].run) == key(&w[1].scene, w[1].planner, w[1].run)
    }) {
        let (scene, planner, run) = which(&w[0]);
        return Err(ShardError::Repeated {
            scene,
            planner,
            run,
        });
    }
    if runs.len() as u64 != expected {
        return Err(ShardError::Runs(runs.len(), expected));
    }
    Ok(Results {
        metadata,
        scenes,
        runs,
        figure_runs,
        reference,
        runs_file: None,
        planners,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_balance() {
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for bad in ["4/4", "1/0", "x/2", "1", "-1/3", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        // Every job in exactly one shard, counts within one of each other.
        let n = 4;
        let shards: Vec<Shard> = (0..n).map(|index| Shard { index, count: n }).collect();
        let mut counts = vec![0; n as usize];
        for i in 0..103u64 {
            let owners: Vec<_> = shards.iter().filter(|s| s.contains(i)).collect();
            assert_eq!(owners.len(), 1);
            counts[owners[0].index as usize] += 1;
        }
        assert!(counts.iter().max().unwrap() - counts.iter().min().unwrap() <= 1);
    }
}
