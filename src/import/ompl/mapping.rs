//! From an OMPL run's properties to planfig's run record (the mapping the README gives).
//!
//! - `plan_time_s` = `time`; `post_time_s` = `simplification time` (0 when the run has
//!   none: OMPL simplifies only solutions); `time_s` is their sum;
//! - `success` = `solved` and not `approximate solution`; an approximate solution has
//!   `status: "approximate"`; an unsolved run has `max_time` when OMPL's status is
//!   `Timeout` (or the log has no status), else `failed`;
//! - `length_raw` = `solution length`; `length_smoothed` = `simplified solution length`
//!   (the solution length when the run was not simplified);
//! - `tree_nodes` = `graph states`; `iterations` = `iterations`;
//! - `cost_trace` from the progress properties `time`, `best cost` (and `iterations`);
//! - every other property under `extra`, by its database name;
//! - a time read is from 0 to a scene's largest time ([`MAX_TIME_S`]), a length from 0 to its
//!   largest coordinate ([`MAX_COORD`]): a negative or larger one is refused, naming the
//!   property.
//!
//! [`MAX_TIME_S`]: crate::scene::limits::MAX_TIME_S
//! [`MAX_COORD`]: crate::scene::limits::MAX_COORD
//!
//! A log that planfig's `export-ompl` wrote (library `planfig`) maps its own properties back
//! as well ([`PLANFIG_PROPERTIES`]), so that an export read back gives the same summaries.

use std::collections::BTreeMap;

use super::{Experiment, Property, PropertyType, Run, Value};
use crate::experiment::{PathMetrics, RunRecord};
use crate::number::shortest;
use crate::planner::{PlanStatus, PlannerId, TracePoint};
use crate::scene::limits::{MAX_COORD as MAX_LENGTH, MAX_TIME_S};

/// OMPL's `PlannerStatus::TIMEOUT`.
const TIMEOUT: i64 = 4;

/// The properties the mapping takes from every log.
pub const MAPPED: [&str; 8] = [
    "time",
    "simplification_time",
    "solved",
    "approximate_solution",
    "solution_length",
    "simplified_solution_length",
    "graph_states",
    "iterations",
];

/// The properties planfig's `export-ompl` writes beyond OMPL's, mapped back from a log of
/// library `planfig`.
pub const PLANFIG_PROPERTIES: [&str; 13] = [
    "collision_checks",
    "first_solution_length",
    "first_solution_time",
    "pruned_solution_length",
    "pruned_solution_segments",
    "run",
    "shortcut_solution_length",
    "simplified_correct_solution",
    "simplified_solution_clearance",
    "smoothing_fallback",
    "smoothing_repairs",
    "solution_segments",
    "time_limit_reached",
];

/// Which properties a log's writer gives meaning to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dialect {
    /// OMPL (or MoveIt): the mapping of the README.
    Ompl,
    /// planfig's `export-ompl`: also [`PLANFIG_PROPERTIES`].
    Planfig,
}

impl Dialect {
    /// The dialect of an experiment, from the library that wrote it.
    pub fn of(e: &Experiment) -> Dialect {
        if e.library == "planfig" {
            Dialect::Planfig
        } else {
            Dialect::Ompl
        }
    }

    fn maps(self, name: &str) -> bool {
        MAPPED.contains(&name) || (self == Dialect::Planfig && PLANFIG_PROPERTIES.contains(&name))
    }
}

/// One run's values by property name.
struct Values<'a> {
    names: &'a [Property],
    values: &'a [Option<Value>],
}

impl Values<'_> {
    fn get(&self, name: &str) -> Option<&Value> {
        let i = self.names.iter().position(|p| p.name == name)?;
        self.values[i].as_ref()
    }

    fn real(&self, name: &str) -> Result<Option<f64>, String> {
        match self.get(name) {
            None => Ok(None),
            Some(v) => v
                .as_f64()
                .map(Some)
                .ok_or_else(|| format!("property {name}: {v} is not a number")),
        }
    }

    /// A time (`max` [`MAX_TIME_S`]) or a length ([`MAX_LENGTH`]): a number from 0 to `max`,
    /// so that no sum of them overflows.
    fn measure(&self, name: &str, max: f64) -> Result<Option<f64>, String> {
        match self.real(name)? {
            Some(x) if !(0.0..=max).contains(&x) => Err(format!(
                "property {name}: {} is outside [0, {}]",
                shortest(x),
                shortest(max)
            )),
            x => Ok(x),
        }
    }

    fn flag(&self, name: &str) -> Result<Option<bool>, String> {
        match self.get(name) {
            None => Ok(None),
            Some(v) => v
                .as_bool()
                .map(Some)
                .ok_or_else(|| format!("property {name}: {v} is not a boolean")),
        }
    }

    fn count(&self, name: &str) -> Result<Option<u64>, String> {
        match self.get(name) {
            None => Ok(None),
            Some(v) => v
                .as_i64()
                .and_then(|i| u64::try_from(i).ok())
                .map(Some)
                .ok_or_else(|| format!("property {name}: {v} is not a count")),
        }
    }
}

/// A value as JSON for `extra` (an enumeration's index as its description, when the
/// experiment declares it).
fn json(e: &Experiment, p: &Property, v: &Value) -> serde_json::Value {
    match (p.ty, v) {
        (PropertyType::Enum, Value::Int(i)) => match e.enum_value(&p.name, *i) {
            Some(d) => serde_json::Value::String(d.to_string()),
            None => serde_json::Value::from(*i),
        },
        (_, Value::Bool(b)) => serde_json::Value::Bool(*b),
        (_, Value::Int(i)) => serde_json::Value::from(*i),
        (_, Value::Real(x)) => serde_json::Value::from(*x),
        (_, Value::Text(t)) => serde_json::Value::String(t.clone()),
    }
}

/// Where a run's values come from.
pub struct RunContext<'a> {
    /// The experiment.
    pub experiment: &'a Experiment,
    /// Its dialect.
    pub dialect: Dialect,
    /// The scene's name.
    pub scene: &'a str,
    /// The planner.
    pub planner: PlannerId,
    /// The run properties of the planner block.
    pub properties: &'a [Property],
    /// Its progress properties.
    pub progress: &'a [Property],
    /// The experiment's seed as a number (0 when it is none).
    pub seed: u64,
}

/// The cost trace of a run's progress samples: `[time, iterations, best cost]`, in time
/// order (samples without a time are skipped).
fn cost_trace(cx: &RunContext<'_>, run: &Run<'_>) -> Result<Vec<TracePoint>, String> {
    let col = |n: &str| cx.progress.iter().position(|p| p.name == n);
    let (Some(t), best) = (col("time"), col("best_cost")) else {
        return Ok(Vec::new());
    };
    let it = col("iterations");
    let mut out = Vec::with_capacity(run.progress.len());
    for (k, s) in run.progress.iter().enumerate() {
        let num = |i: Option<usize>| -> Result<Option<f64>, String> {
            match i.and_then(|i| s[i].as_ref()) {
                None => Ok(None),
                Some(v) => v
                    .as_f64()
                    .map(Some)
                    .ok_or_else(|| format!("progress sample {k}: {v} is not a number")),
            }
        };
        let Some(time) = num(Some(t))? else { continue };
        let iterations = num(it)?.map_or(0, |x| x.max(0.0) as u64);
        out.push(TracePoint(time, iterations, num(best)?));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

/// The run record of one OMPL run.
pub fn record(cx: &RunContext<'_>, run: &Run<'_>) -> Result<RunRecord, String> {
    let v = Values {
        names: cx.properties,
        values: run.values,
    };
    let planfig = cx.dialect == Dialect::Planfig;
    let plan_time_s = v
        .measure("time", MAX_TIME_S)?
        .ok_or("the run has no time (property time)")?;
    let post_time_s = v.measure("simplification_time", MAX_TIME_S)?.unwrap_or(0.0);
    let solved = v.flag("solved")?.ok_or("the run has no property solved")?;
    let approximate = v.flag("approximate_solution")?.unwrap_or(false);
    let success = solved && !approximate;
    let status = if success {
        PlanStatus::Solved
    } else if solved {
        PlanStatus::Approximate
    } else if planfig && v.flag("time_limit_reached")? == Some(false) {
        PlanStatus::MaxIterations
    } else {
        match v.get("status").and_then(Value::as_i64) {
            None | Some(TIMEOUT) => PlanStatus::MaxTime,
            Some(_) => PlanStatus::Failed,
        }
    };
    let path = if success {
        let length_raw = v
            .measure("solution_length", MAX_LENGTH)?
            .ok_or("a solved run without a solution length")?;
        let segments = |n: &str| -> Result<Option<usize>, String> {
            Ok(if planfig {
                v.count(n)?.map(|s| s as usize + 1)
            } else {
                None
            })
        };
        Some(PathMetrics {
            path_nodes_raw: segments("solution_segments")?,
            path_nodes_pruned: segments("pruned_solution_segments")?,
            length_raw,
            length_pruned: if planfig {
                v.measure("pruned_solution_length", MAX_LENGTH)?
            } else {
                None
            },
            length_shortcut: if planfig {
                v.measure("shortcut_solution_length", MAX_LENGTH)?
            } else {
                None
            },
            length_smoothed: v
                .measure("simplified_solution_length", MAX_LENGTH)?
                .unwrap_or(length_raw),
            smoothed_collision_free: if planfig {
                v.flag("simplified_correct_solution")?
            } else {
                None
            },
            smoothing_repairs: if planfig {
                v.count("smoothing_repairs")?.map(|n| n as u32)
            } else {
                None
            },
            smoothing_fallback: if planfig {
                v.flag("smoothing_fallback")?
            } else {
                None
            },
            min_clearance: if planfig {
                v.real("simplified_solution_clearance")?
            } else {
                None
            },
            path_raw: Vec::new(),
            path_pruned: Vec::new(),
            path_smoothed: Vec::new(),
            ee_path_smoothed: None,
            ee_length_smoothed: None,
        })
    } else {
        None
    };
    let mut extra = BTreeMap::new();
    for (p, val) in cx.properties.iter().zip(run.values) {
        if let Some(val) = val
            && !cx.dialect.maps(&p.name)
        {
            extra.insert(p.name.clone(), json(cx.experiment, p, val));
        }
    }
    let run_index = match planfig.then(|| v.count("run")).transpose()?.flatten() {
        Some(r) => r,
        None => run.index,
    };
    Ok(RunRecord {
        scene: cx.scene.to_string(),
        planner: cx.planner,
        run: u32::try_from(run_index).map_err(|_| format!("run index {run_index} is too large"))?,
        seed: cx.seed,
        success,
        status,
        iterations: v.count("iterations")?,
        tree_nodes: v.count("graph_states")?.map(|n| n as usize),
        collision_checks: if planfig {
            v.count("collision_checks")?
        } else {
            None
        },
        plan_time_s,
        post_time_s,
        time_s: plan_time_s + post_time_s,
        first_solution_time_s: if planfig {
            v.measure("first_solution_time", MAX_TIME_S)?
        } else {
            None
        },
        first_solution_length: if planfig {
            v.measure("first_solution_length", MAX_LENGTH)?
        } else {
            None
        },
        cost_trace: cost_trace(cx, run)?,
        path,
        status_reason: None,
        reported_plan_time_s: None,
        robot_dof: None,
        extra,
    })
}
