//! Parameter sweeps: a scene's `[sweep]` lists planner parameters, and the scene expands
//! into one variant per combination, named `<scene>@k=0.5,step=10` (parameters in name
//! order), each validated like any scene and run with the full experiment.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::limits::MAX_ITERATIONS;
use super::{RawScene, Scene, SceneError, validate};
use crate::number::shortest;

/// The `[planner]` parameters a sweep may vary.
pub const SWEEP_KEYS: [&str; 7] = [
    "budget_iterations",
    "clearance",
    "goal_bias",
    "goal_tolerance",
    "k",
    "k_radius",
    "step",
];
/// Most values in one list.
pub const MAX_VALUES: usize = 64;
/// Most variants of one scene.
pub const MAX_VARIANTS: usize = 1024;

/// What makes a variant: its base scene and its parameter values, in name order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// The swept scene's own name.
    pub base: String,
    /// `(parameter, value)` in name order.
    pub params: Vec<(String, f64)>,
}

impl Variant {
    /// `k=0.5,step=10`: each value in the shortest form that reads back exactly
    /// ([`shortest`]: `1e-250`, `2e4`).
    pub fn label(&self) -> String {
        self.params
            .iter()
            .map(|(k, v)| format!("{k}={}", shortest(*v)))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// The value of one parameter.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.params.iter().find(|(k, _)| k == key).map(|p| p.1)
    }
}

/// A scene name as a file-name stem: base names (`[a-z0-9-]`) stay as they are; a variant's
/// `@` and `,` become `_` and `=` becomes `-` (`paper-2d@k=0.5,step=10` →
/// `paper-2d_k-0.5_step-10`). Base names have no `_`, and the variants of one scene share
/// their keys, so no two scenes of a run get the same stem.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| match c {
            '@' | ',' => '_',
            '=' => '-',
            c if c.is_ascii_alphanumeric() || c == '-' || c == '.' || c == '_' => c,
            _ => '-',
        })
        .collect()
}

/// Whether `name` is a scene name: a base name, or a base name with a variant's
/// `@key=value,…` label.
pub fn valid_scene_name(name: &str) -> bool {
    match name.split_once('@') {
        None => super::valid_name(name),
        Some((base, label)) => {
            super::valid_name(base)
                && !label.is_empty()
                && label.split(',').all(|kv| {
                    kv.split_once('=').is_some_and(|(k, v)| {
                        SWEEP_KEYS.contains(&k) && v.parse::<f64>().is_ok_and(f64::is_finite)
                    })
                })
        }
    }
}

fn err(path: &Path, item: String, problem: String) -> SceneError {
    SceneError::Invalid {
        path: path.to_path_buf(),
        item,
        problem,
    }
}

/// The variants of a swept scene.
pub(super) fn expand(mut raw: RawScene, path: &Path) -> Result<Vec<Scene>, SceneError> {
    let sweep: BTreeMap<String, Vec<f64>> = std::mem::take(&mut raw.sweep);
    let mut total = 1usize;
    for (key, values) in &sweep {
        let item = format!("sweep.{key}");
        if !SWEEP_KEYS.contains(&key.as_str()) {
            return Err(err(
                path,
                item,
                format!(
                    "is not a sweepable parameter; sweep one of {}",
                    SWEEP_KEYS.join(", ")
                ),
            ));
        }
        if values.is_empty() || values.len() > MAX_VALUES {
            return Err(err(
                path,
                item,
                format!("must list 1 to {MAX_VALUES} values, got {}", values.len()),
            ));
        }
        for (i, v) in values.iter().enumerate() {
            let (item, shown) = (format!("{item}[{i}]"), shortest(*v));
            if !v.is_finite() {
                return Err(err(path, item, format!("must be finite, got {shown}")));
            }
            if key == "budget_iterations" && v.fract() != 0.0 {
                return Err(err(
                    path,
                    item,
                    format!("must be a whole number of iterations, got {shown}"),
                ));
            }
            if key == "budget_iterations" && !(1.0..=MAX_ITERATIONS as f64).contains(v) {
                return Err(err(
                    path,
                    item,
                    format!(
                        "must be between 1 and {MAX_ITERATIONS} iterations (the tree is held \
                         in memory), got {shown}"
                    ),
                ));
            }
            if values[..i].contains(v) {
                return Err(err(path, item, format!("{shown} is listed twice")));
            }
        }
        total = total.saturating_mul(values.len());
    }
    if total > MAX_VARIANTS {
        return Err(err(
            path,
            "sweep".into(),
            format!("makes {total} variants; at most {MAX_VARIANTS}"),
        ));
    }
    // The base itself must be valid (its errors name its own fields).
    let base_name = raw.name.clone();
    let base_title = raw.title.clone().unwrap_or_else(|| base_name.clone());
    validate::validate(raw.clone(), path)?;
    let keys: Vec<(&String, &Vec<f64>)> = sweep.iter().collect();
    let mut out = Vec::with_capacity(total);
    for n in 0..total {
        // Mixed-radix digits, the last key varying fastest.
        let mut rest = n;
        let mut params = vec![(String::new(), 0.0); keys.len()];
        for (slot, (key, values)) in keys.iter().enumerate().rev() {
            params[slot] = ((*key).clone(), values[rest % values.len()]);
            rest /= values.len();
        }
        let mut v = raw.clone();
        for (key, value) in &params {
            let p = &mut v.planner;
            match key.as_str() {
                "budget_iterations" => p.budget_iterations = *value as u64,
                "clearance" => p.clearance = *value,
                "goal_bias" => p.goal_bias = Some(*value),
                "goal_tolerance" => p.goal_tolerance = Some(*value),
                "k" => p.k = *value,
                "k_radius" => p.k_radius = Some(*value),
                _ => {
                    p.step = *value;
                    v.step_given = true;
                }
            }
        }
        let variant = Variant {
            base: base_name.clone(),
            params,
        };
        let label = variant.label();
        let mut scene = validate::validate(v, path).map_err(|e| match e {
            SceneError::Invalid { item, problem, .. } => {
                err(path, format!("sweep ({label}): {item}"), problem)
            }
            other => other,
        })?;
        scene.name = format!("{base_name}@{label}");
        super::names::check_file_names(path, &scene.name, &scene.experiment.planners)?;
        scene.title = format!("{base_title} ({})", label.replace(',', ", "));
        scene.sweep = Some(variant);
        out.push(scene);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
name = "s"
dim = 2
bounds = { min = [0.0, 0.0], max = [100.0, 100.0] }
start = [10.0, 10.0]
goal = [90.0, 90.0]
[[obstacle]]
shape = "circle"
center = [50.0, 50.0]
radius = 10.0
"#;

    fn parse(sweep: &str) -> Result<Vec<Scene>, SceneError> {
        Scene::parse_variants(&format!("{BASE}\n[sweep]\n{sweep}"), Path::new("s.toml"))
    }

    #[test]
    fn every_combination_once_named_in_key_order() {
        let v = parse("step = [10.0, 20]\nk = [0.5, 1.0, 1.5]").unwrap();
        let names: Vec<&str> = v.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "s@k=0.5,step=10",
                "s@k=0.5,step=20",
                "s@k=1,step=10",
                "s@k=1,step=20",
                "s@k=1.5,step=10",
                "s@k=1.5,step=20"
            ]
        );
        assert_eq!(v[3].planner.k, 1.0);
        assert_eq!(v[3].planner.step, 20.0);
        assert_eq!(v[3].sweep.as_ref().unwrap().value("step"), Some(20.0));
        assert_eq!(file_stem(&v[4].name), "s_k-1.5_step-10");
        // Without a sweep: the scene itself; and `parse` refuses a swept scene.
        assert_eq!(
            Scene::parse_variants(BASE, Path::new("s.toml"))
                .unwrap()
                .len(),
            1
        );
        let swept = format!("{BASE}\n[sweep]\nk = [1.0]");
        assert!(Scene::parse(&swept, Path::new("s.toml")).is_err());
    }

    #[test]
    fn bad_sweeps_name_the_item() {
        for (sweep, item) in [
            ("colour = [1.0]", "sweep.colour"),
            ("k = []", "sweep.k"),
            ("k = [1.0, 1.0]", "sweep.k[1]"),
            ("budget_iterations = [10.5]", "sweep.budget_iterations[0]"),
            ("step = [10.0, -1.0]", "sweep (step=-1): planner.step"),
            ("k = [5000.0]", "sweep (k=5e3): planner.k"),
        ] {
            match parse(sweep) {
                Err(SceneError::Invalid { item: got, .. }) => assert_eq!(got, item, "{sweep}"),
                other => panic!("{sweep}: {other:?}"),
            }
        }
        let many: Vec<String> = (0..40).map(|i| format!("{}.0", i + 1)).collect();
        let too_many = format!("k = [{0}]\nstep = [{0}]", many.join(", "));
        assert!(parse(&too_many).is_err(), "1600 variants");
    }

    #[test]
    fn stems_are_distinct_for_distinct_variants() {
        let v = parse("step = [10.0, 1.0, 0.1]\nk = [0.5, 5.0, 0.05]").unwrap();
        let mut stems: Vec<String> = v.iter().map(|s| file_stem(&s.name)).collect();
        stems.sort();
        stems.dedup();
        assert_eq!(stems.len(), 9);
        assert_eq!(file_stem("paper-2d"), "paper-2d");
    }
}
