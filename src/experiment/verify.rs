//! Saved results checked before anything uses them: every scene with exactly the rules of a
//! scene file ([`Scene::revalidate`]), and every recorded run, path and tree against its
//! scene's dimension, so that a tampered or damaged `results.json` ends in a message that
//! names the scene, the planner, the run and the field, never in a panic while drawing.

use std::path::Path;

use anyhow::{Result, anyhow, bail};

use super::{FigureRun, RecordedTree, Results, RunRecord};
use crate::number::shortest;
use crate::scene::{Scene, SceneError};

/// Checks the scenes, the embedded run records and the figure runs of `results`, read from
/// `file` (named in messages).
pub fn verify(results: &Results, file: &Path) -> Result<()> {
    for (i, s) in results.scenes.iter().enumerate() {
        if results.scenes[..i].iter().any(|t| t.name == s.name) {
            bail!(
                "{}: scenes[{i}]: scene {:?} appears twice",
                file.display(),
                s.name
            );
        }
        s.revalidate(file).map_err(|e| match e {
            SceneError::Invalid { item, problem, .. } => anyhow!(
                "{}: scenes[{i}].{item} (scene {:?}): {problem}",
                file.display(),
                s.name
            ),
            other => anyhow!("scene {:?} (scenes[{i}]): {other}", s.name),
        })?;
    }
    verify_runs(results, &results.runs, file)?;
    for f in &results.figure_runs {
        verify_figure_run(results, f, file)?;
    }
    Ok(())
}

/// The scene a run names, or an error naming the run.
fn scene_of<'a>(results: &'a Results, scene: &str, what: &str, file: &Path) -> Result<&'a Scene> {
    results.scene(scene).ok_or_else(|| {
        anyhow!(
            "{}: {what} names scene {scene:?}, which the results do not describe",
            file.display()
        )
    })
}

/// Checks run records (embedded, or read from `runs.jsonl`) against the scenes of `results`.
pub fn verify_runs(results: &Results, runs: &[RunRecord], file: &Path) -> Result<()> {
    let mut seen = std::collections::HashSet::with_capacity(runs.len());
    for r in runs {
        let what = format!("run {} of {}", r.run, r.planner);
        let scene = scene_of(results, &r.scene, &what, file)?;
        if !seen.insert((r.scene.as_str(), r.planner.name(), r.run)) {
            bail!(
                "{}: scene {:?}, planner {}, run {}: appears twice (a record is counted once)",
                file.display(),
                r.scene,
                r.planner,
                r.run
            );
        }
        check_record(scene, r).map_err(|(field, problem)| {
            anyhow!(
                "{}: scene {:?}, planner {}, run {}: {field}: {problem}",
                file.display(),
                r.scene,
                r.planner,
                r.run
            )
        })?;
    }
    Ok(())
}

fn verify_figure_run(results: &Results, f: &FigureRun, file: &Path) -> Result<()> {
    let what = format!("figure_runs: run {} of {}", f.run, f.planner);
    let scene = scene_of(results, &f.scene, &what, file)?;
    for (k, t) in f.trees.iter().enumerate() {
        check_tree(scene.state_dim(), t).map_err(|(field, problem)| {
            anyhow!(
                "{}: scene {:?}, planner {}, run {}: figure_runs trees[{k}].{field}: {problem}",
                file.display(),
                f.scene,
                f.planner,
                f.run
            )
        })?;
    }
    if let Some(log) = &f.events {
        check_events(f, log).map_err(|problem| {
            anyhow!(
                "{}: scene {:?}, planner {}, run {}: figure_runs events: {problem}",
                file.display(),
                f.scene,
                f.planner,
                f.run
            )
        })?;
    }
    Ok(())
}

/// An event log replays, from the recorded trees' roots, to exactly the recorded trees.
pub fn check_events(f: &FigureRun, log: &crate::planner::EventLog) -> Result<(), String> {
    let roots: Vec<Vec<f64>> = f
        .trees
        .iter()
        .map(|t| t.nodes.first().cloned().unwrap_or_default())
        .collect();
    let trees = log.replay(&roots).map_err(|e| e.to_string())?;
    for (k, (got, want)) in trees.iter().zip(&f.trees).enumerate() {
        if got.nodes.len() != want.nodes.len() {
            return Err(format!(
                "replay gives tree {k} {} nodes, the recorded tree has {}",
                got.nodes.len(),
                want.nodes.len()
            ));
        }
        let differs = (0..want.nodes.len())
            .find(|&i| got.nodes[i] != want.nodes[i] || got.parents[i] != want.parents[i]);
        if let Some(i) = differs {
            return Err(format!(
                "replay and recorded tree {k} differ at node {i} (position or parent)"
            ));
        }
    }
    Ok(())
}

type Problem = (String, String);

/// Every point of `points` has `dim` coordinates.
fn check_points(field: &str, points: &[Vec<f64>], dim: usize) -> Result<(), Problem> {
    match points.iter().position(|p| p.len() != dim) {
        None => Ok(()),
        Some(i) => Err((
            format!("{field}[{i}]"),
            format!(
                "has {} coordinates, but the scene's states have {dim}",
                points[i].len()
            ),
        )),
    }
}

/// A record's paths have the scene's state dimension (the end-effector path its workspace
/// dimension), its times and lengths are finite and not negative, and
/// its success, status and path agree.
pub fn check_record(scene: &Scene, r: &RunRecord) -> Result<(), Problem> {
    if !r.is_consistent() {
        return Err((
            "success".into(),
            format!(
                "{} disagrees with status {:?} and a path that is {}",
                r.success,
                r.status,
                if r.path.is_some() { "present" } else { "null" }
            ),
        ));
    }
    let measure = |field: &str, v: Option<f64>| match v {
        Some(x) if !(x.is_finite() && x >= 0.0) => Err((
            field.to_string(),
            format!("{} is not a finite number of at least 0", shortest(x)),
        )),
        _ => Ok(()),
    };
    measure("plan_time_s", Some(r.plan_time_s))?;
    measure("post_time_s", Some(r.post_time_s))?;
    measure("time_s", Some(r.time_s))?;
    measure("first_solution_time_s", r.first_solution_time_s)?;
    measure("first_solution_length", r.first_solution_length)?;
    let Some(p) = &r.path else { return Ok(()) };
    measure("path.length_raw", Some(p.length_raw))?;
    measure("path.length_pruned", p.length_pruned)?;
    measure("path.length_shortcut", p.length_shortcut)?;
    measure("path.length_smoothed", Some(p.length_smoothed))?;
    let dim = scene.state_dim();
    check_points("path.path_raw", &p.path_raw, dim)?;
    check_points("path.path_pruned", &p.path_pruned, dim)?;
    check_points("path.path_smoothed", &p.path_smoothed, dim)?;
    if let Some(ee) = &p.ee_path_smoothed {
        check_points("path.ee_path_smoothed", ee, scene.dim)?;
    }
    Ok(())
}

/// A tree has one parent per node, each an existing node, and nodes of the state dimension.
pub fn check_tree(dim: usize, t: &RecordedTree) -> Result<(), Problem> {
    if t.parents.len() != t.nodes.len() {
        return Err((
            "parents".into(),
            format!(
                "has {} entries for {} nodes (one parent per node)",
                t.parents.len(),
                t.nodes.len()
            ),
        ));
    }
    if let Some(i) = t.parents.iter().position(|&p| p as usize >= t.nodes.len()) {
        return Err((
            format!("parents[{i}]"),
            format!(
                "is {}, but the tree has nodes 0 to {}",
                t.parents[i],
                t.nodes.len().saturating_sub(1)
            ),
        ));
    }
    check_points("nodes", &t.nodes, dim)
}
