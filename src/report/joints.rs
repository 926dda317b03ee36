//! The joints chart of arm scenes with three or more joints: each joint angle against path
//! progress along every planner's smoothed figure-run path, the limits shaded (drawn by
//! [`super::plot::JointsSpec`]).

use super::charts::{PlannerRuns, color};
use super::plot::{JointPath, JointsSpec};
use crate::scene::Scene;

/// The joints chart of an arm scene with three or more joints: every planner's figure run
/// (run 0), its smoothed path's joint angles against the share of its joint-space length.
pub(super) fn joints_chart(scene: &Scene, groups: &[PlannerRuns]) -> Option<JointsSpec> {
    let robot = scene.robot.as_ref().filter(|r| r.dof() >= 3)?;
    let paths: Vec<JointPath> = groups
        .iter()
        .filter_map(|g| {
            let r = g
                .runs
                .iter()
                .find(|r| r.run == crate::experiment::FIGURE_RUN)?;
            let path = &r.path.as_ref()?.path_smoothed;
            if path.len() < 2 {
                return None;
            }
            let mut along = vec![0.0];
            for w in path.windows(2) {
                along.push(
                    along.last().copied().unwrap_or(0.0) + crate::path::vec_distance(&w[0], &w[1]),
                );
            }
            let total = along.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE);
            Some(JointPath {
                label: g.planner.label().to_string(),
                color: color(g.planner),
                points: along
                    .iter()
                    .zip(path)
                    .map(|(s, q)| (s / total, q.clone()))
                    .collect(),
            })
        })
        .collect();
    if paths.is_empty() {
        return None;
    }
    Some(JointsSpec {
        caption: format!(
            "{}: joint angles along the smoothed paths (run 0)",
            scene.name
        ),
        limits: robot.joint.iter().map(|j| (j.min, j.max)).collect(),
        paths,
    })
}
