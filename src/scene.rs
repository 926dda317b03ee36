//! Scene files: TOML parsing, validation and conversion to a [`World`].
//!
//! A scene is parsed into a raw serde structure first (unknown fields rejected) and then
//! validated item by item, so that every error names the file, the item and the problem.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::geometry::{Obstacle, Point, World};
use crate::planner::{PlannerKind, PlannerParams};

/// Planners known to planfig, by their scene/CLI name.
pub const PLANNERS: [&str; 2] = ["rrt", "improved"];

/// A scene file could not be read or is invalid.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The scene file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// TOML syntax error or a field of the wrong type or name (includes line and column).
    #[error("{path}: {message}")]
    Parse {
        /// The scene file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// The TOML is well formed but a value is not acceptable.
    #[error("{path}: {item}: {problem}")]
    Invalid {
        /// The scene file.
        path: PathBuf,
        /// The offending item, e.g. `obstacle[2].radius`.
        item: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// `[experiment]` parameters.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ExperimentParams {
    /// Runs per planner (paper: 20 in 2D, 100 in 3D). Default 20.
    pub runs: u32,
    /// Base seed; each run's stream is derived from (seed, planner, run). Default 1.
    pub seed: u64,
    /// Planners to run. Default both.
    pub planners: Vec<String>,
}

impl Default for ExperimentParams {
    fn default() -> Self {
        ExperimentParams {
            runs: 20,
            seed: 1,
            planners: PLANNERS.iter().map(|s| s.to_string()).collect(),
        }
    }
}

/// A value the paper reports for one planner on this map.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PaperValue {
    /// Mean running time in seconds (MATLAB).
    pub time_s: Option<f64>,
    /// Mean path length in millimetres.
    pub length: Option<f64>,
    /// Mean number of path nodes.
    pub nodes: Option<f64>,
}

/// `[paper]`: the paper's reported values for this map, by planner (`rrt = { ... }`),
/// shown beside ours in the report.
pub type PaperValues = std::collections::BTreeMap<PlannerKind, PaperValue>;

/// `[figure]`: optional camera settings for 3D figures.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FigureParams {
    /// Camera azimuth in degrees around the vertical (z) axis. Default -60.
    pub azimuth: f64,
    /// Camera elevation in degrees above the xy plane. Default 25.
    pub elevation: f64,
    /// Camera distance as a multiple of the bounds' diagonal. Default 1.6.
    pub distance: f64,
}

impl Default for FigureParams {
    fn default() -> Self {
        FigureParams {
            azimuth: -60.0,
            elevation: 25.0,
            distance: 1.6,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBounds {
    min: Vec<f64>,
    max: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    shape: String,
    center: Option<Vec<f64>>,
    radius: Option<f64>,
    min: Option<Vec<f64>>,
    max: Option<Vec<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: String,
    title: Option<String>,
    units: Option<String>,
    dim: usize,
    bounds: RawBounds,
    start: Vec<f64>,
    goal: Vec<f64>,
    #[serde(default)]
    obstacle: Vec<RawObstacle>,
    #[serde(default)]
    planner: PlannerParams,
    #[serde(default)]
    experiment: ExperimentParams,
    paper: Option<PaperValues>,
    #[serde(default)]
    figure: FigureParams,
}

/// The shape of an obstacle in a scene, with dimension-free coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum ObstacleSpec {
    /// `shape = "circle"` (dim 2) or `"sphere"` (dim 3).
    Ball {
        /// Centre.
        center: Vec<f64>,
        /// Radius.
        radius: f64,
    },
    /// `shape = "box"`: axis-aligned box.
    Box {
        /// Lower corner.
        min: Vec<f64>,
        /// Upper corner.
        max: Vec<f64>,
    },
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Identifier used in output file names: `[a-z0-9][a-z0-9-]*`.
    pub name: String,
    /// Human-readable title (defaults to the name).
    pub title: String,
    /// Length unit of every coordinate, shown in axis labels, tables and findings
    /// (default `"mm"`).
    #[serde(default = "default_units")]
    pub units: String,
    /// Dimension of the space.
    pub dim: usize,
    /// Lower corner of the map.
    pub bounds_min: Vec<f64>,
    /// Upper corner of the map.
    pub bounds_max: Vec<f64>,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
    /// Obstacles.
    pub obstacles: Vec<ObstacleSpec>,
    /// Planner parameters.
    pub planner: PlannerParams,
    /// Experiment parameters.
    pub experiment: ExperimentParams,
    /// The paper's reported values, if any.
    pub paper: Option<PaperValues>,
    /// 3D camera.
    pub figure: FigureParams,
    /// The file it was read from.
    #[serde(skip)]
    pub source: PathBuf,
}

struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    fn err(&self, item: impl fmt::Display, problem: impl fmt::Display) -> SceneError {
        SceneError::Invalid {
            path: self.path.to_path_buf(),
            item: item.to_string(),
            problem: problem.to_string(),
        }
    }

    fn finite(&self, item: &str, v: f64) -> Result<(), SceneError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(item, format!("must be a finite number, got {v}")))
        }
    }

    fn positive(&self, item: &str, v: f64) -> Result<(), SceneError> {
        self.finite(item, v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.err(item, format!("must be positive, got {v}")))
        }
    }

    fn vector(&self, item: &str, v: &[f64], dim: usize) -> Result<(), SceneError> {
        if v.len() != dim {
            return Err(self.err(item, format!("has {} components but dim = {dim}", v.len())));
        }
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{item}[{i}]"), *x)?;
        }
        Ok(())
    }
}

/// The default length unit.
pub fn default_units() -> String {
    "mm".to_string()
}

/// Whether `name` matches `[a-z0-9][a-z0-9-]*`.
pub fn valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase() || c.is_ascii_digit())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Scene::parse(&text, path)
    }

    /// Parses and validates scene text; `path` is used in error messages.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let raw: RawScene = toml::from_str(text).map_err(|e| SceneError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().replace('\n', "\n  "),
        })?;
        validate(raw, path)
    }

    /// The scene as a `D`-dimensional world. `D` must equal [`Scene::dim`].
    pub fn world<const D: usize>(&self) -> World<D> {
        assert_eq!(D, self.dim, "world::<{D}>() on a {}-D scene", self.dim);
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| match o {
                ObstacleSpec::Ball { center, radius } => Obstacle::Ball {
                    center: to_point(center),
                    radius: *radius,
                },
                ObstacleSpec::Box { min, max } => Obstacle::Box {
                    min: to_point(min),
                    max: to_point(max),
                },
            })
            .collect();
        World::new(
            to_point(&self.bounds_min),
            to_point(&self.bounds_max),
            obstacles,
            self.planner.clearance,
        )
    }

    /// The paper's values for a planner on this map, if the scene gives them.
    pub fn paper_value(&self, planner: PlannerKind) -> Option<PaperValue> {
        self.paper.as_ref()?.get(&planner).copied()
    }

    /// Straight-line distance from start to goal: a lower bound on any path's length.
    pub fn straight_line(&self) -> f64 {
        self.start
            .iter()
            .zip(&self.goal)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }
}

/// Converts a validated coordinate list to a point.
pub fn to_point<const D: usize>(v: &[f64]) -> Point<D> {
    Point::<D>::from_column_slice(v)
}

fn validate(raw: RawScene, path: &Path) -> Result<Scene, SceneError> {
    let cx = Ctx { path };
    if !valid_name(&raw.name) {
        return Err(cx.err(
            "name",
            format!(
                "{:?} must match [a-z0-9][a-z0-9-]* (lowercase letters, digits, '-')",
                raw.name
            ),
        ));
    }
    let dim = raw.dim;
    if dim != 2 && dim != 3 {
        return Err(cx.err("dim", format!("must be 2 or 3, got {dim}")));
    }
    cx.vector("bounds.min", &raw.bounds.min, dim)?;
    cx.vector("bounds.max", &raw.bounds.max, dim)?;
    for i in 0..dim {
        if raw.bounds.min[i] >= raw.bounds.max[i] {
            return Err(cx.err(
                "bounds",
                format!(
                    "min must be below max on every axis, but axis {i} has min {} >= max {}",
                    raw.bounds.min[i], raw.bounds.max[i]
                ),
            ));
        }
    }
    cx.vector("start", &raw.start, dim)?;
    cx.vector("goal", &raw.goal, dim)?;

    let mut obstacles = Vec::with_capacity(raw.obstacle.len());
    for (n, o) in raw.obstacle.into_iter().enumerate() {
        obstacles.push(validate_obstacle(&cx, n, o, dim)?);
    }

    let p = &raw.planner;
    cx.positive("planner.step", p.step)?;
    cx.finite("planner.k", p.k)?;
    if p.k < 0.0 {
        return Err(cx.err("planner.k", format!("must not be negative, got {}", p.k)));
    }
    if let Some(t) = p.goal_tolerance {
        cx.positive("planner.goal_tolerance", t)?;
    }
    if let Some(r) = p.k_radius {
        cx.positive("planner.k_radius", r)?;
    }
    if p.max_iterations == 0 {
        return Err(cx.err("planner.max_iterations", "must be at least 1"));
    }
    cx.finite("planner.clearance", p.clearance)?;
    if p.clearance < 0.0 {
        return Err(cx.err(
            "planner.clearance",
            format!("must not be negative, got {}", p.clearance),
        ));
    }

    let e = &raw.experiment;
    if e.runs == 0 {
        return Err(cx.err("experiment.runs", "must be at least 1"));
    }
    if e.planners.is_empty() {
        return Err(cx.err("experiment.planners", "must name at least one planner"));
    }
    for (i, name) in e.planners.iter().enumerate() {
        if !PLANNERS.contains(&name.as_str()) {
            return Err(cx.err(
                format!("experiment.planners[{i}]"),
                format!("unknown planner {name:?}; known: {}", PLANNERS.join(", ")),
            ));
        }
    }
    if let Some(paper) = &raw.paper {
        for (who, v) in paper {
            for (field, x) in [
                ("time_s", v.time_s),
                ("length", v.length),
                ("nodes", v.nodes),
            ] {
                if let Some(x) = x {
                    cx.positive(&format!("paper.{who}.{field}"), x)?;
                }
            }
        }
    }
    let f = &raw.figure;
    cx.finite("figure.azimuth", f.azimuth)?;
    cx.finite("figure.elevation", f.elevation)?;
    cx.positive("figure.distance", f.distance)?;
    if f.elevation.abs() >= 90.0 {
        return Err(cx.err(
            "figure.elevation",
            format!("must be between -90 and 90, got {}", f.elevation),
        ));
    }

    let scene = Scene {
        title: raw.title.unwrap_or_else(|| raw.name.clone()),
        units: raw.units.unwrap_or_else(default_units),
        name: raw.name,
        dim,
        bounds_min: raw.bounds.min,
        bounds_max: raw.bounds.max,
        start: raw.start,
        goal: raw.goal,
        obstacles,
        planner: raw.planner,
        experiment: raw.experiment,
        paper: raw.paper,
        figure: raw.figure,
        source: path.to_path_buf(),
    };
    check_endpoints(&cx, &scene)?;
    Ok(scene)
}

fn validate_obstacle(
    cx: &Ctx,
    n: usize,
    o: RawObstacle,
    dim: usize,
) -> Result<ObstacleSpec, SceneError> {
    let item = format!("obstacle[{n}]");
    let not_for = |field: &str, shape: &str| {
        cx.err(
            format!("{item}.{field}"),
            format!("does not apply to a {shape}"),
        )
    };
    let missing = |field: &str, shape: &str| {
        cx.err(
            format!("{item}.{field}"),
            format!("is required for a {shape}"),
        )
    };
    match o.shape.as_str() {
        "circle" | "sphere" => {
            let shape = o.shape.as_str();
            let want = if shape == "circle" { 2 } else { 3 };
            if dim != want {
                return Err(cx.err(
                    format!("{item}.shape"),
                    format!("a {shape} needs dim = {want}, but the scene has dim = {dim}"),
                ));
            }
            if o.min.is_some() {
                return Err(not_for("min", shape));
            }
            if o.max.is_some() {
                return Err(not_for("max", shape));
            }
            let center = o.center.ok_or_else(|| missing("center", shape))?;
            let radius = o.radius.ok_or_else(|| missing("radius", shape))?;
            cx.vector(&format!("{item}.center"), &center, dim)?;
            cx.positive(&format!("{item}.radius"), radius)?;
            Ok(ObstacleSpec::Ball { center, radius })
        }
        "box" => {
            if o.center.is_some() {
                return Err(not_for("center", "box"));
            }
            if o.radius.is_some() {
                return Err(not_for("radius", "box"));
            }
            let min = o.min.ok_or_else(|| missing("min", "box"))?;
            let max = o.max.ok_or_else(|| missing("max", "box"))?;
            cx.vector(&format!("{item}.min"), &min, dim)?;
            cx.vector(&format!("{item}.max"), &max, dim)?;
            for i in 0..dim {
                if min[i] >= max[i] {
                    return Err(cx.err(
                        &item,
                        format!("min must be below max on every axis, but axis {i} has min {} >= max {}", min[i], max[i]),
                    ));
                }
            }
            Ok(ObstacleSpec::Box { min, max })
        }
        other => Err(cx.err(
            format!("{item}.shape"),
            format!("unknown shape {other:?}; known: circle (dim 2), sphere (dim 3), box"),
        )),
    }
}

fn check_endpoints(cx: &Ctx, scene: &Scene) -> Result<(), SceneError> {
    fn check<const D: usize>(cx: &Ctx, scene: &Scene) -> Result<(), SceneError> {
        let world = scene.world::<D>();
        let inflated = scene.planner.clearance > 0.0;
        for (item, v) in [("start", &scene.start), ("goal", &scene.goal)] {
            let p = to_point::<D>(v);
            if !world.in_bounds(&p) {
                return Err(cx.err(item, format!("{v:?} is outside the bounds")));
            }
            if let Some(k) = world
                .obstacles
                .iter()
                .position(|o| o.inflated(scene.planner.clearance).contains(&p))
            {
                let how = if inflated {
                    " (inflated by planner.clearance)"
                } else {
                    ""
                };
                return Err(cx.err(item, format!("{v:?} is inside obstacle[{k}]{how}")));
            }
        }
        Ok(())
    }
    match scene.dim {
        2 => check::<2>(cx, scene),
        3 => check::<3>(cx, scene),
        _ => unreachable!("dim validated above"),
    }
}

/// Collects scene files from paths: files are taken as they are, directories contribute
/// their `*.toml` files in name order.
pub fn collect_scene_paths(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, SceneError> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input).map_err(|source| SceneError::Io {
                path: input.clone(),
                source,
            })?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(SceneError::Invalid {
                    path: input.clone(),
                    item: "directory".into(),
                    problem: "contains no *.toml scene files".into(),
                });
            }
            out.extend(found);
        } else {
            out.push(input.clone());
        }
    }
    Ok(out)
}

/// Loads every scene, failing on the first invalid one, and rejects duplicate names (they
/// would overwrite each other's output files).
pub fn load_all(inputs: &[PathBuf]) -> Result<Vec<Scene>, SceneError> {
    let mut scenes: Vec<Scene> = Vec::new();
    for path in collect_scene_paths(inputs)? {
        let scene = Scene::load(&path)?;
        if let Some(prev) = scenes.iter().find(|s| s.name == scene.name) {
            return Err(SceneError::Invalid {
                path,
                item: "name".into(),
                problem: format!(
                    "{:?} is already used by {}; scene names must be unique",
                    scene.name,
                    prev.source.display()
                ),
            });
        }
        scenes.push(scene);
    }
    Ok(scenes)
}
