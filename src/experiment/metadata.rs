//! Provenance recorded with every result set.

use serde::{Deserialize, Serialize};

/// Where, when and how results were produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metadata {
    /// planfig version.
    pub planfig_version: String,
    /// The command line, as given.
    pub command_line: Vec<String>,
    /// UTC date and time, RFC 3339.
    pub date: String,
    /// planfig's own build commit (recorded when it was built from its git checkout;
    /// `-dirty` when that checkout had uncommitted changes), else `null`.
    pub git_commit: Option<String>,
    /// Machine the runs were made on.
    pub machine: Machine,
    /// Worker threads used for the runs.
    pub threads: usize,
    /// A wall-clock limit (`max_time_s`, or `budget_time_s` for an anytime planner) applied
    /// to the runs: they are then not bit-reproducible (how far a run gets depends on the
    /// machine and its load).
    #[serde(default)]
    pub time_limited: bool,
    /// Set when the runs are one shard of a sharded run (`--shard`); `planfig merge` puts
    /// the shards together and clears it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<super::shard::ShardInfo>,
    /// Set for imported results (`planfig import-ompl`): where the runs were made.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<Source>,
}

/// Where imported results come from: the first experiment's machine, library version and
/// date, and every experiment read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Source {
    /// The machine the first experiment ran on (its `Running on` host).
    pub machine: String,
    /// The library and version that wrote it, as Planner Arena shows them (`OMPL 2.0.1`).
    pub ompl_version: String,
    /// When it started, as written.
    pub date: String,
    /// Every experiment read, in input order.
    pub experiments: Vec<SourceExperiment>,
}

/// One imported experiment, as its input describes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceExperiment {
    /// The input file, as given.
    pub file: String,
    /// `ompl-log` or `planner-arena-db`.
    pub format: String,
    /// The experiment's name there.
    pub experiment: String,
    /// The planfig scene it became.
    pub scene: String,
    /// The library that wrote it (`OMPL`, `MoveIt!`, `planfig`).
    pub library: String,
    /// Its version.
    pub version: String,
    /// The machine (`Running on`).
    pub machine: String,
    /// The CPU information text, when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpuinfo: Option<String>,
    /// When it started.
    pub date: String,
    /// The random seed, as written.
    pub seed: String,
    /// Seconds per run.
    pub time_limit_s: Option<f64>,
    /// Megabytes per run.
    pub memory_limit_mb: Option<f64>,
    /// Runs per planner, when given.
    pub run_count: Option<i64>,
    /// Seconds spent to collect the data.
    pub total_time_s: Option<f64>,
    /// The setup text.
    pub setup: String,
    /// The experiment properties.
    pub properties: std::collections::BTreeMap<String, serde_json::Value>,
    /// Its planners: OMPL's name as written, planfig's name, and the common properties.
    pub planners: Vec<SourcePlanner>,
}

/// One planner of an imported experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourcePlanner {
    /// The name as written (`geometric_RRTConnect`).
    pub ompl_name: String,
    /// planfig's name (`rrtconnect`).
    pub name: String,
    /// Its common properties, `name = value` as written.
    pub settings: Vec<String>,
    /// Its runs in this experiment.
    pub runs: u64,
}

/// The machine class, for honest timing comparisons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Machine {
    /// CPU model name (from `/proc/cpuinfo` where available).
    pub cpu_model: String,
    /// Logical cores available to the process.
    pub cores: usize,
    /// Operating system and architecture.
    pub os: String,
}

impl Metadata {
    /// Metadata for the current process.
    pub fn collect(threads: usize, time_limited: bool) -> Metadata {
        Metadata {
            planfig_version: env!("CARGO_PKG_VERSION").to_string(),
            command_line: std::env::args().collect(),
            date: time::OffsetDateTime::now_utc()
                .format(&time::format_description::well_known::Rfc3339)
                .unwrap_or_default(),
            git_commit: option_env!("PLANFIG_GIT_COMMIT").map(str::to_string),
            machine: Machine::current(),
            threads,
            time_limited,
            shard: None,
            source: None,
        }
    }
}

impl Machine {
    /// The current machine.
    pub fn current() -> Machine {
        let cpu_model = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|m| m.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".to_string());
        let os_name = std::fs::read_to_string("/etc/os-release")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find_map(|l| l.strip_prefix("PRETTY_NAME="))
                    .map(|v| v.trim_matches('"').to_string())
            })
            .unwrap_or_else(|| std::env::consts::OS.to_string());
        Machine {
            cpu_model,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            os: format!("{os_name} ({})", std::env::consts::ARCH),
        }
    }
}
