//! A scene read back from a results file, checked with exactly the rules of a scene file:
//! it is turned back into the raw form a scene file parses into (its map already loaded)
//! and validated again, so that a hand-edited `results.json` cannot bring a scene that no
//! scene file could (dim 7, inverted bounds, a negative radius) to the figures.

use std::path::Path;

use super::names::check_file_names;
use super::sweep::valid_scene_name;
use super::validate::validate_with;
use super::{ObstacleSpec, RawBounds, RawObstacle, RawScene, Scene, SceneError};

/// The raw form of an obstacle, as a scene file writes it.
fn raw_obstacle(o: &ObstacleSpec, dim: usize) -> RawObstacle {
    match o {
        ObstacleSpec::Ball { center, radius } => RawObstacle {
            shape: if dim == 3 { "sphere" } else { "circle" }.into(),
            center: Some(center.clone()),
            radius: Some(*radius),
            ..RawObstacle::default()
        },
        ObstacleSpec::Box { min, max, rpy } => RawObstacle {
            shape: "box".into(),
            min: Some(min.clone()),
            max: Some(max.clone()),
            rpy: rpy.clone(),
            ..RawObstacle::default()
        },
        ObstacleSpec::Cylinder {
            center,
            radius,
            length,
            rpy,
        } => RawObstacle {
            shape: "cylinder".into(),
            center: Some(center.clone()),
            radius: Some(*radius),
            length: Some(*length),
            rpy: rpy.clone(),
            ..RawObstacle::default()
        },
    }
}

impl Scene {
    /// Validates this scene again with every rule a scene file meets, and its name as a
    /// scene's or a sweep variant's (with the file-name limits that `check` applies); `file`
    /// (the results file) is named in errors.
    pub fn revalidate(&self, file: &Path) -> Result<(), SceneError> {
        let invalid = |item: &str, problem: String| SceneError::Invalid {
            path: file.to_path_buf(),
            item: item.into(),
            problem,
        };
        if self.imported.is_some() {
            return self.revalidate_imported(file);
        }
        let base = match &self.sweep {
            Some(v) => {
                if !valid_scene_name(&self.name) || !self.name.starts_with(&format!("{}@", v.base))
                {
                    return Err(invalid(
                        "name",
                        format!(
                            "{:?} is not a variant name of sweep base {:?} \
                             (<base>@<key>=<value>,...)",
                            self.name, v.base
                        ),
                    ));
                }
                v.base.clone()
            }
            None => self.name.clone(),
        };
        let raw = RawScene {
            name: base,
            title: Some(self.title.clone()),
            units: Some(self.units.clone()),
            dim: self.dim,
            bounds: Some(RawBounds {
                min: self.bounds_min.clone(),
                max: self.bounds_max.clone(),
            }),
            start: self.start.clone(),
            goal: self.goal.clone(),
            obstacle: self
                .obstacles
                .iter()
                .map(|o| raw_obstacle(o, self.dim))
                .collect(),
            planner: self.planner.clone(),
            experiment: self.experiment.clone(),
            paper: self.paper.clone(),
            figure: self.figure.clone(),
            sweep: Default::default(),
            map: None,
            robot: self.robot.clone(),
            _external: Vec::new(),
            step_given: true,
            max_iterations_given: true,
            // The stored list is what ran: kept as it is.
            declared: super::external::SceneDeclarations {
                planners_given: true,
                ..Default::default()
            },
        };
        let scene = validate_with(raw, self.map.clone(), file)?;
        check_file_names(file, &self.name, &scene.experiment.planners)
    }

    /// An imported scene: a valid name and no geometry at all.
    fn revalidate_imported(&self, file: &Path) -> Result<(), SceneError> {
        let invalid = |item: &str, problem: &str| SceneError::Invalid {
            path: file.to_path_buf(),
            item: item.into(),
            problem: problem.into(),
        };
        if !super::valid_name(&self.name) {
            return Err(invalid("name", "must match [a-z0-9][a-z0-9-]*"));
        }
        let empty = self.dim == 0
            && self.bounds_min.is_empty()
            && self.bounds_max.is_empty()
            && self.start.is_empty()
            && self.goal.is_empty()
            && self.obstacles.is_empty()
            && self.map.is_none()
            && self.robot.is_none()
            && self.sweep.is_none();
        if !empty {
            return Err(invalid(
                "imported",
                "an imported scene has no geometry (dim 0, no bounds, start, goal, obstacles, \
                 map or robot)",
            ));
        }
        if self
            .imported
            .as_ref()
            .and_then(|i| i.straight_line)
            .is_some_and(|l| !(l.is_finite() && l >= 0.0))
        {
            return Err(invalid(
                "imported.straight_line",
                "must be a finite number ≥ 0",
            ));
        }
        check_file_names(file, &self.name, &self.experiment.planners)
    }
}
