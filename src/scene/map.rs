//! Occupancy-grid maps for 2D scenes (`[map] file = "..."`, relative to the scene file):
//! the ROS `map_server` YAML + PGM/PNG pair, and the Moving AI `.map` format.
//!
//! Coordinates follow the formats exactly. ROS: `origin` is the world position of the
//! lower-left corner of the image's bottom-left pixel; image row 0 is the top, so pixel
//! (column i, row j) covers x ∈ [ox + i·res, ox + (i+1)·res], y ∈ [oy + (H−1−j)·res,
//! oy + (H−j)·res]. Moving AI: cell (column x, row y) covers [x, x+1] × [y, y+1] times
//! `resolution`, with y = row, as in `.scen` files.

use std::path::Path;

use serde::{Deserialize, Serialize};

mod moving_ai;
mod pgm;
mod ros;
mod yaml;

use super::SceneError;
use super::validate::Ctx;
use crate::geometry::occupancy::OccupancyGrid;
use crate::number::shortest;

/// `[map]` as written in a scene.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMap {
    file: String,
    #[serde(default)]
    unknown: Option<String>,
    #[serde(default)]
    resolution: Option<f64>,
}

/// The map format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapFormat {
    /// ROS `map_server` YAML with a PGM or PNG image.
    RosYaml,
    /// Moving AI `.map`.
    MovingAi,
}

/// A scene's map: where it came from and the grid (rows as text in results files).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapSpec {
    /// The file as given in the scene.
    pub file: String,
    /// Its format.
    pub format: MapFormat,
    /// Unknown cells are free (`unknown = "free"`) instead of occupied.
    pub unknown_free: bool,
    /// World position of cell (0, 0)'s lower-left corner.
    pub origin: [f64; 2],
    /// Cell side.
    pub resolution: f64,
    /// Rows from the bottom (world y up), `#` occupied, `.` free.
    pub rows: Vec<String>,
}

/// Most cells a map may have.
pub const MAX_CELLS: usize = 16_000_000;

impl MapSpec {
    /// The grid.
    pub fn grid(&self) -> OccupancyGrid {
        let width = self.rows.first().map_or(0, String::len);
        OccupancyGrid {
            origin: self.origin,
            resolution: self.resolution,
            width,
            height: self.rows.len(),
            occupied: self
                .rows
                .iter()
                .flat_map(|r| r.bytes().map(|b| b == b'#'))
                .collect(),
        }
    }

    /// The map's extent `(min, max)`.
    pub fn extent(&self) -> ([f64; 2], [f64; 2]) {
        let w = self.rows.first().map_or(0, String::len) as f64;
        let h = self.rows.len() as f64;
        (
            self.origin,
            [
                self.origin[0] + w * self.resolution,
                self.origin[1] + h * self.resolution,
            ],
        )
    }
}

fn invalid(path: &Path, item: &str, problem: String) -> SceneError {
    SceneError::Invalid {
        path: path.to_path_buf(),
        item: item.to_string(),
        problem,
    }
}

/// Loads and checks `[map]` of the scene file `scene`.
pub(super) fn load(raw: &RawMap, scene: &Path) -> Result<MapSpec, SceneError> {
    let unknown_free = match raw.unknown.as_deref() {
        None | Some("occupied") => false,
        Some("free") => true,
        Some(other) => {
            return Err(invalid(
                scene,
                "map.unknown",
                format!("must be \"occupied\" or \"free\", got {other:?}"),
            ));
        }
    };
    let base = scene.parent().unwrap_or(Path::new("."));
    let file = base.join(&raw.file);
    // Map files are read like scene files: regular files only, size-limited.
    let text = |p: &Path| super::files::read_scene_text(p);
    let lower = raw.file.to_ascii_lowercase();
    let spec = if lower.ends_with(".yaml") || lower.ends_with(".yml") {
        if raw.resolution.is_some() {
            return Err(invalid(
                scene,
                "map.resolution",
                "a ROS map gives its resolution in its YAML file".into(),
            ));
        }
        ros::ros(&text(&file)?, &file, unknown_free)?
    } else if lower.ends_with(".map") {
        let res = raw.resolution.unwrap_or(1.0);
        if !(res.is_finite() && res > 0.0) {
            return Err(invalid(
                scene,
                "map.resolution",
                format!("must be positive, got {}", shortest(res)),
            ));
        }
        moving_ai::moving_ai(&text(&file)?, &file, res)?
    } else {
        return Err(invalid(
            scene,
            "map.file",
            format!(
                "{}: unknown map format (use a ROS .yaml or a Moving AI .map)",
                raw.file
            ),
        ));
    };
    Ok(MapSpec {
        file: raw.file.clone(),
        ..spec
    })
}

/// Checks a map read back from a results file (rows as text) with the rules a loaded map
/// meets: 1 to [`MAX_CELLS`] cells in rows of one width, only `#` and `.`, a positive
/// resolution and a finite origin.
pub(super) fn check_loaded(cx: &Ctx, spec: MapSpec) -> Result<MapSpec, SceneError> {
    let width = spec.rows.first().map_or(0, String::len);
    let cells = width.saturating_mul(spec.rows.len());
    if width == 0 || cells > MAX_CELLS {
        return Err(cx.err(
            "map.rows",
            format!(
                "{width} × {} cells: a map has 1 to {MAX_CELLS} cells",
                spec.rows.len()
            ),
        ));
    }
    for (y, row) in spec.rows.iter().enumerate() {
        if row.len() != width {
            return Err(cx.err(
                format!("map.rows[{y}]"),
                format!("has {} cells, row 0 has {width}", row.len()),
            ));
        }
        if let Some((x, c)) = row
            .chars()
            .enumerate()
            .find(|(_, c)| *c != '#' && *c != '.')
        {
            return Err(cx.err(
                format!("map.rows[{y}]"),
                format!("cell {x} is {c:?}; cells are '#' (occupied) or '.' (free)"),
            ));
        }
    }
    cx.positive("map.resolution", spec.resolution)?;
    cx.coordinate("map.resolution", spec.resolution)?;
    for (i, v) in spec.origin.iter().enumerate() {
        cx.coordinate(&format!("map.origin[{i}]"), *v)?;
    }
    Ok(spec)
}
