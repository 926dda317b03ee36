//! Scene files: TOML parsing, validation and conversion to a [`World`].
//!
//! A scene is parsed into a raw serde structure first (unknown fields rejected) and then
//! validated item by item (`scene::validate`, against [`limits`]), so that every error names
//! the file, the item and the problem. `scene::files` reads scene files (regular files only,
//! at most [`MAX_SCENE_BYTES`]) and expands directories; [`check_all`] applies every rule to a
//! list of inputs, and is what both `planfig check` and the commands that run ([`load_all`])
//! use.

pub mod external;
mod files;
pub mod generate;
pub mod limits;
pub mod map;
mod names;
mod revalidate;
pub mod robot;
mod shapes;
pub mod sweep;
mod validate;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::geometry::{Point, World};
use crate::planner::{PlannerId, PlannerParams};

pub use external::{ExternalSet, ExternalSpec, Launch};
pub use files::{
    MAX_SCENE_BYTES, check_all, check_all_with, collect_scene_paths, load_all, load_all_with,
};

/// A scene file could not be read or is invalid.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The scene file.
        path: PathBuf,
        /// The underlying error (part of the message, so not also a `source`).
        error: std::io::Error,
    },
    /// TOML syntax error or a field of the wrong type or name (includes line and column).
    #[error("{path}: {message}")]
    Parse {
        /// The scene file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// The path is not a regular file (a FIFO, a device, a directory, ...: reading it could
    /// block or never end), a dangling or looping symbolic link, or larger than
    /// [`MAX_SCENE_BYTES`].
    #[error(transparent)]
    File(#[from] crate::fsutil::InputError),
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
    /// Planners to run, by name. Default: every built-in planner and the scene's own
    /// `[[external]]` ones; the planners of `--external` files are added to the list.
    pub planners: Vec<String>,
    /// Runs for particular planners instead of `runs` (e.g. `{ rrt-star = 20 }`), so that
    /// the paper's pair keeps the paper's protocol while costlier planners run fewer.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub runs_by_planner: std::collections::BTreeMap<PlannerId, u32>,
    /// The planner every other is compared with in tables and findings. Default: the first
    /// of `planners`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<PlannerId>,
}

impl Default for ExperimentParams {
    fn default() -> Self {
        ExperimentParams {
            runs: 20,
            seed: 1,
            planners: PlannerId::builtins()
                .iter()
                .map(|p| p.name().to_string())
                .collect(),
            runs_by_planner: std::collections::BTreeMap::new(),
            baseline: None,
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
pub type PaperValues = std::collections::BTreeMap<PlannerId, PaperValue>;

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
    /// Size of this scene's figures and charts (`ieee-column`, `90x60mm`, `800x600px`, ...;
    /// see [`crate::size`]); `--size` overrides it. Default: the screen size.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub size: Option<String>,
}

impl FigureParams {
    /// The size this scene asks for, if it names a valid one (validation refuses others).
    pub fn size_spec(&self) -> Option<crate::size::SizeSpec> {
        self.size.as_deref().and_then(|s| s.parse().ok())
    }
}

impl Default for FigureParams {
    fn default() -> Self {
        FigureParams {
            azimuth: -60.0,
            elevation: 25.0,
            distance: 1.6,
            size: None,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBounds {
    min: Vec<f64>,
    max: Vec<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    shape: String,
    center: Option<Vec<f64>>,
    radius: Option<f64>,
    min: Option<Vec<f64>>,
    max: Option<Vec<f64>>,
    rpy: Option<Vec<f64>>,
    length: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: String,
    title: Option<String>,
    units: Option<String>,
    dim: usize,
    #[serde(default)]
    bounds: Option<RawBounds>,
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
    #[serde(default)]
    sweep: std::collections::BTreeMap<String, Vec<f64>>,
    #[serde(default)]
    map: Option<map::RawMap>,
    #[serde(default)]
    robot: Option<robot::RobotSpec>,
    /// `[[external]]` tables (read before the rest, into `declared`).
    #[serde(default, rename = "external")]
    _external: Vec<external::RawExternal>,
    /// Whether `[planner] step` was given (an arm scene's default depends on its limits).
    #[serde(skip)]
    step_given: bool,
    /// Whether `[planner] max_iterations` was given (an arm scene's default is larger).
    #[serde(skip)]
    max_iterations_given: bool,
    /// The external planners the scene can run: its own and the command's.
    #[serde(skip)]
    declared: external::SceneDeclarations,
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
    /// `shape = "box"`: the box `[min, max]`, turned by `rpy` about its centre when given.
    Box {
        /// Lower corner (before the turn).
        min: Vec<f64>,
        /// Upper corner (before the turn).
        max: Vec<f64>,
        /// Rotation about the centre in radians: `[yaw]` in 2D, `[roll, pitch, yaw]` in 3D
        /// (`R = Rz(yaw) · Ry(pitch) · Rx(roll)`, URDF's convention). `None`: axis-aligned.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rpy: Option<Vec<f64>>,
    },
    /// `shape = "cylinder"` (dim 3): a capped cylinder whose axis is the local z axis.
    Cylinder {
        /// Centre of the axis.
        center: Vec<f64>,
        /// Radius.
        radius: f64,
        /// Length of the axis (cap to cap).
        length: f64,
        /// Rotation about the centre, `[roll, pitch, yaw]` in radians; `None`: the axis is
        /// the world z axis.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rpy: Option<Vec<f64>>,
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
    /// The occupancy-grid map (`[map]`), loaded, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub map: Option<map::MapSpec>,
    /// The arm (`[robot]`): the state is then its joint vector, in radians.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<robot::RobotSpec>,
    /// For a variant of a swept scene (`[sweep]`): its base scene and parameter values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<sweep::Variant>,
    /// For a scene imported from another tool's benchmark results (`planfig import-ompl`):
    /// where it comes from. Such a scene has no geometry (`dim` 0, no bounds, start, goal or
    /// obstacles), so it has no figures.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imported: Option<ImportedScene>,
    /// The external planners it can run: its own `[[external]]` tables and those of the
    /// command's `--external` files (not stored in results files).
    #[serde(skip)]
    pub external: Vec<ExternalSpec>,
    /// The file it was read from.
    #[serde(skip)]
    pub source: PathBuf,
}

/// Where an imported scene comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportedScene {
    /// The input's format: `ompl-log` or `planner-arena-db`.
    pub format: String,
    /// The input file, as given.
    pub file: String,
    /// The experiment's name there.
    pub experiment: String,
    /// The straight-line start–goal distance, when the input says (a log planfig wrote).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub straight_line: Option<f64>,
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
    /// Reads and validates a scene file: a regular file (symbolic links followed) of at most
    /// [`MAX_SCENE_BYTES`] of UTF-8 text.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = files::read_scene_text(path)?;
        Scene::parse(&text, path)
    }

    /// Reads a scene file into its scenes ([`Scene::parse_variants`]).
    pub fn load_variants(path: &Path) -> Result<Vec<Scene>, SceneError> {
        Scene::load_variants_in(path, &mut ExternalSet::default())
    }

    /// Parses and validates scene text; `path` is used in error messages. A scene with a
    /// `[sweep]` is several scenes: read it with [`Scene::parse_variants`] (or
    /// [`load_all`]).
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let mut set = ExternalSet::default();
        let raw = Self::raw(text, path, &mut set)?;
        if !raw.sweep.is_empty() {
            return Err(SceneError::Invalid {
                path: path.to_path_buf(),
                item: "sweep".into(),
                problem: "a swept scene is one scene per combination; load it with the \
                          commands (or scene::load_all)"
                    .into(),
            });
        }
        set.scope(|| validate::validate(raw, path))
    }

    /// Parses and validates scene text into its scenes: the scene itself, or one variant per
    /// combination of its `[sweep]` lists.
    pub fn parse_variants(text: &str, path: &Path) -> Result<Vec<Scene>, SceneError> {
        Scene::parse_variants_in(text, path, &mut ExternalSet::default())
    }

    fn raw_in_scope(text: &str, path: &Path) -> Result<RawScene, SceneError> {
        let parse_error = |e: toml::de::Error| SceneError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().replace('\n', "\n  "),
        };
        let mut raw: RawScene = toml::from_str(text).map_err(parse_error)?;
        if raw.robot.as_ref().is_some_and(|r| r.model.is_some()) {
            return Err(SceneError::Invalid {
                path: path.to_path_buf(),
                item: "robot.model".into(),
                problem: "is not a scene field (results files store the loaded URDF there)".into(),
            });
        }
        // An arm's step is in radians, and its default follows the joint limits.
        if raw.robot.is_some() {
            let table: toml::Table = toml::from_str(text).map_err(parse_error)?;
            let planner = table.get("planner").and_then(|p| p.as_table());
            raw.step_given = planner.is_some_and(|p| p.contains_key("step"));
            raw.max_iterations_given = planner.is_some_and(|p| p.contains_key("max_iterations"));
        }
        Ok(raw)
    }

    /// The scene as a `D`-dimensional world. `D` must equal [`Scene::dim`].
    pub fn world<const D: usize>(&self) -> World<D> {
        assert_eq!(D, self.dim, "world::<{D}>() on a {}-D scene", self.dim);
        let obstacles = self.obstacles.iter().map(ObstacleSpec::obstacle).collect();
        let world = World::new(
            to_point(&self.bounds_min),
            to_point(&self.bounds_max),
            obstacles,
            self.planner.clearance,
        );
        match &self.map {
            Some(m) if D == 2 => world.with_grid(m.grid(), self.planner.clearance),
            _ => world,
        }
    }

    /// The paper's values for a planner on this map, if the scene gives them.
    pub fn paper_value(&self, planner: PlannerId) -> Option<PaperValue> {
        self.paper.as_ref()?.get(&planner).copied()
    }

    /// The unit of path lengths: `rad` for an arm scene (joint-space lengths), else the
    /// scene's length unit.
    pub fn path_units(&self) -> &str {
        if self.robot.is_some() {
            "rad"
        } else {
            &self.units
        }
    }

    /// The dimension of a state: the number of joints of an arm scene, else [`Scene::dim`].
    pub fn state_dim(&self) -> usize {
        self.robot.as_ref().map_or(self.dim, robot::RobotSpec::dof)
    }

    /// Straight-line distance from start to goal: a lower bound on any path's length. An
    /// imported scene's is the one its input gives, else NaN (unknown).
    pub fn straight_line(&self) -> f64 {
        if let Some(i) = &self.imported {
            return i.straight_line.unwrap_or(f64::NAN);
        }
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
