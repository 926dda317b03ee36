//! The properties of an OMPL log and where planfig's values go: per run (`Q properties for
//! each run`), per planner (`K common properties`), per experiment (`N experiment
//! properties`) and over time (`G progress properties for each run`).

use crate::experiment::RunRecord;
use crate::planner::{PlanStatus, PlannerId, Stopping};
use crate::scene::Scene;

/// A real number as OMPL's `toString` writes it, with `nan` and `inf` (which the script
/// stores as NULL).
pub(super) fn real(x: f64) -> String {
    if x.is_nan() {
        "nan".to_string()
    } else {
        // Rust writes infinities as `inf` and `-inf`, and finite values in plain notation.
        x.to_string()
    }
}

/// A boolean as OMPL writes it (`std::to_string(bool)`).
pub(super) fn boolean(b: bool) -> String {
    if b { "1" } else { "0" }.to_string()
}

/// The index of a run's status in OMPL's `status` enum (`ompl::base::PlannerStatus`):
/// `Exact solution` for a solved run, `Timeout` ("the planner failed to find a solution")
/// for a run that reached its iteration or time limit without one.
pub fn status_index(status: PlanStatus) -> u8 {
    match status {
        PlanStatus::Solved => super::EXACT_SOLUTION,
        PlanStatus::MaxIterations | PlanStatus::MaxTime | PlanStatus::Timeout => super::TIMEOUT,
        PlanStatus::Approximate => super::APPROXIMATE_SOLUTION,
        PlanStatus::Crashed => super::CRASH,
        PlanStatus::Failed
        | PlanStatus::Unsolved
        | PlanStatus::InvalidPath
        | PlanStatus::NoAnswer
        | PlanStatus::NotJson
        | PlanStatus::BadAnswer
        | PlanStatus::Oversize
        | PlanStatus::StartFailed => super::UNKNOWN_STATUS,
    }
}

/// A per-run property: its name and type as the log writes it, and its value in a run
/// (`None`: the run has none, and its field is left empty, as OMPL leaves it).
pub(super) struct RunProperty {
    pub name: &'static str,
    pub value: fn(&RunRecord) -> Option<String>,
}

/// The best solution length at the end of a solved run.
fn best_cost(r: &RunRecord) -> Option<String> {
    let p = r.path.as_ref()?;
    let last = r.cost_trace.iter().rev().find_map(|t| t.best_length());
    Some(real(last.unwrap_or(p.length_raw)))
}

/// Every per-run property, sorted by name as OMPL sorts them.
pub(super) const RUN_PROPERTIES: &[RunProperty] = &[
    RunProperty {
        name: "approximate solution BOOLEAN",
        value: |r| r.path.as_ref().map(|_| boolean(false)),
    },
    RunProperty {
        name: "best cost REAL",
        value: best_cost,
    },
    RunProperty {
        name: "collision checks INTEGER",
        value: |r| r.collision_checks.map(|n| n.to_string()),
    },
    // The tree path is made of collision-checked edges: correct by construction.
    RunProperty {
        name: "correct solution BOOLEAN",
        value: |r| r.path.as_ref().map(|_| boolean(true)),
    },
    RunProperty {
        name: "first solution length REAL",
        value: |r| r.first_solution_length.map(real),
    },
    RunProperty {
        name: "first solution time REAL",
        value: |r| r.first_solution_time_s.map(real),
    },
    RunProperty {
        name: "graph states INTEGER",
        value: |r| r.tree_nodes.map(|n| n.to_string()),
    },
    RunProperty {
        name: "iterations INTEGER",
        value: |r| r.iterations.map(|n| n.to_string()),
    },
    RunProperty {
        name: "pruned solution length REAL",
        value: |r| r.path.as_ref()?.length_pruned.map(real),
    },
    RunProperty {
        name: "pruned solution segments INTEGER",
        value: |r| {
            let p = r.path.as_ref()?;
            Some(p.path_nodes_pruned?.saturating_sub(1).to_string())
        },
    },
    RunProperty {
        name: "run INTEGER",
        value: |r| Some(r.run.to_string()),
    },
    RunProperty {
        name: "shortcut solution length REAL",
        value: |r| r.path.as_ref()?.length_shortcut.map(real),
    },
    RunProperty {
        name: "simplification time REAL",
        value: |r| r.path.as_ref().map(|_| real(r.post_time_s)),
    },
    RunProperty {
        name: "simplified correct solution BOOLEAN",
        value: |r| r.path.as_ref()?.smoothed_collision_free.map(boolean),
    },
    // No obstacles: infinite clearance (`inf`, stored as NULL).
    RunProperty {
        name: "simplified solution clearance REAL",
        value: |r| {
            let p = r.path.as_ref()?;
            Some(real(p.min_clearance.unwrap_or(f64::INFINITY)))
        },
    },
    RunProperty {
        name: "simplified solution length REAL",
        value: |r| r.path.as_ref().map(|p| real(p.length_smoothed)),
    },
    RunProperty {
        name: "simplified solution segments INTEGER",
        value: |r| {
            let p = r.path.as_ref()?;
            // Unknown when the point list was not kept.
            (!p.path_smoothed.is_empty()).then(|| (p.path_smoothed.len() - 1).to_string())
        },
    },
    RunProperty {
        name: "smoothing fallback BOOLEAN",
        value: |r| r.path.as_ref()?.smoothing_fallback.map(boolean),
    },
    RunProperty {
        name: "smoothing repairs INTEGER",
        value: |r| r.path.as_ref()?.smoothing_repairs.map(|n| n.to_string()),
    },
    RunProperty {
        name: "solution length REAL",
        value: |r| r.path.as_ref().map(|p| real(p.length_raw)),
    },
    RunProperty {
        name: "solution segments INTEGER",
        value: |r| {
            let p = r.path.as_ref()?;
            Some(p.path_nodes_raw?.saturating_sub(1).to_string())
        },
    },
    RunProperty {
        name: "solved BOOLEAN",
        value: |r| Some(boolean(r.success)),
    },
    RunProperty {
        name: "status ENUM",
        value: |r| Some(status_index(r.status).to_string()),
    },
    RunProperty {
        name: "time REAL",
        value: |r| Some(real(r.plan_time_s)),
    },
    RunProperty {
        name: "time limit reached BOOLEAN",
        value: |r| Some(boolean(r.status == PlanStatus::MaxTime)),
    },
];

/// The progress properties of an anytime planner, sorted as OMPL sorts them.
pub(super) const PROGRESS_PROPERTIES: [&str; 3] =
    ["best cost REAL", "iterations INTEGER", "time REAL"];

/// One run's progress line: `best,iterations,time,;` per sample of its cost trace, in
/// the order of [`PROGRESS_PROPERTIES`] (`inf` before the first solution, as OMPL's
/// RRT* writes it). Of samples at the same time only the last is kept (the script's
/// `progress` table allows one row per run and time).
pub(super) fn progress_line(r: &RunRecord) -> String {
    let mut samples: Vec<(f64, String)> = Vec::new();
    for t in &r.cost_trace {
        let text = format!(
            "{},{},{},;",
            real(t.best_length().unwrap_or(f64::INFINITY)),
            t.iteration(),
            real(t.time_s())
        );
        match samples.last_mut() {
            Some(last) if last.0 == t.time_s() => last.1 = text,
            _ => samples.push((t.time_s(), text)),
        }
    }
    samples.into_iter().map(|s| s.1).collect()
}

/// The wall-clock limit of a planner's runs in seconds, as planfig's budget applies it:
/// `max_time_s` for the first-solution planners, the earlier of `budget_time_s` and
/// `max_time_s` for the anytime ones.
pub(super) fn time_limit(scene: &Scene, planner: PlannerId) -> Option<f64> {
    let p = &scene.planner;
    match planner.info().stopping {
        Stopping::FirstSolution => p.max_time_s,
        Stopping::Anytime => match (p.budget_time_s, p.max_time_s) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        },
    }
}

/// A serialisable value's name in scene files (`"prune"`, `"linear"`).
fn serde_name<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        _ => "?".to_string(),
    }
}

/// A planner's common properties, `name = value`, sorted: the scene's `[planner]`
/// parameters that the planner uses.
pub(super) fn common_properties(scene: &Scene, planner: PlannerId) -> Vec<String> {
    let p = &scene.planner;
    let post: Vec<String> = p.post.iter().map(serde_name).collect();
    let mut props = vec![
        format!("clearance = {}", real(p.clearance)),
        format!("goal_tolerance = {}", real(p.goal_tolerance())),
        format!("max_iterations = {}", p.max_iterations),
        format!("post = {}", post.join(",")),
        format!("step = {}", real(p.step)),
    ];
    if let Some(t) = p.max_time_s {
        props.push(format!("max_time_s = {}", real(t)));
    }
    // The bias a planner samples with: always for the RRT* family (a default of its own),
    // for rrt and improved when the scene sets one; rrt-connect has none.
    if planner != PlannerId::RRT_CONNECT
        && (planner.info().stopping == Stopping::Anytime || p.goal_bias.is_some())
    {
        props.push(format!("goal_bias = {}", real(p.goal_bias_for(planner))));
    }
    if planner == PlannerId::IMPROVED {
        props.push(format!("k = {}", real(p.k)));
        props.push(format!("k_radius = {}", real(p.k_radius())));
        props.push(format!("k_schedule = {}", serde_name(&p.k_schedule)));
    }
    if planner.info().stopping == Stopping::Anytime {
        props.push(format!("budget_iterations = {}", p.budget_iterations));
        if let Some(t) = p.budget_time_s {
            props.push(format!("budget_time_s = {}", real(t)));
        }
    }
    props.sort();
    props
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_properties_are_sorted_and_typed() {
        let names: Vec<&str> = RUN_PROPERTIES.iter().map(|p| p.name).collect();
        let mut sorted = names.clone();
        sorted.sort();
        assert_eq!(names, sorted, "OMPL writes the properties sorted");
        sorted.dedup();
        assert_eq!(names.len(), sorted.len(), "no property twice");
        for n in names.iter().chain(&PROGRESS_PROPERTIES) {
            let ty = n.rsplit(' ').next().unwrap();
            assert!(
                ["BOOLEAN", "INTEGER", "REAL", "ENUM"].contains(&ty),
                "{n}: the script takes the type from the last word"
            );
        }
        let mut p = PROGRESS_PROPERTIES.to_vec();
        p.sort();
        assert_eq!(p, PROGRESS_PROPERTIES);
    }

    #[test]
    fn numbers_as_ompl_writes_them() {
        assert_eq!(real(f64::NAN), "nan");
        assert_eq!(real(f64::INFINITY), "inf");
        assert_eq!(real(0.25), "0.25");
        assert_eq!(real(3.0), "3");
        assert_eq!(boolean(true), "1");
    }
}
