//! Occupancy-grid maps for 2D scenes (`[map] file = "..."`, relative to the scene file):
//! the ROS `map_server` YAML + PGM/PNG pair, and the Moving AI `.map` format.
//!
//! Coordinates follow the formats exactly. ROS: `origin` is the world position of the
//! lower-left corner of the image's bottom-left pixel; image row 0 is the top, so pixel
//! (column i, row j) covers x ∈ [ox + i·res, ox + (i+1)·res], y ∈ [oy + (H−1−j)·res,
//! oy + (H−j)·res]. Moving AI: cell (column x, row y) covers [x, x+1] × [y, y+1] times
//! `resolution`, with y = row, as in `.scen` files.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::SceneError;
use crate::geometry::occupancy::OccupancyGrid;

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
        ros(&text(&file)?, &file, unknown_free)?
    } else if lower.ends_with(".map") {
        let res = raw.resolution.unwrap_or(1.0);
        if !(res.is_finite() && res > 0.0) {
            return Err(invalid(
                scene,
                "map.resolution",
                format!("must be positive, got {res}"),
            ));
        }
        moving_ai(&text(&file)?, &file, res)?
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

/// The `key: value` pairs of a map_server YAML file (flat mapping, `#` comments).
fn yaml_pairs(text: &str, file: &Path) -> Result<Vec<(String, String)>, SceneError> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() || line == "---" {
            continue;
        }
        let Some((k, v)) = line.split_once(':') else {
            return Err(invalid(
                file,
                "yaml",
                format!("line {}: expected `key: value`", n + 1),
            ));
        };
        out.push((
            k.trim().to_string(),
            v.trim().trim_matches(['"', '\'']).to_string(),
        ));
    }
    Ok(out)
}

fn ros(text: &str, file: &Path, unknown_free: bool) -> Result<MapSpec, SceneError> {
    let pairs = yaml_pairs(text, file)?;
    let get = |k: &str| pairs.iter().find(|p| p.0 == k).map(|p| p.1.as_str());
    let need = |k: &str| get(k).ok_or_else(|| invalid(file, k, "missing".into()));
    let num = |k: &str, v: &str| {
        v.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| invalid(file, k, format!("must be a number, got {v:?}")))
    };
    let resolution = num("resolution", need("resolution")?)?;
    if resolution <= 0.0 {
        return Err(invalid(
            file,
            "resolution",
            format!("must be positive, got {resolution}"),
        ));
    }
    let origin_text = need("origin")?;
    let origin: Vec<f64> = origin_text
        .trim_start_matches('[')
        .trim_end_matches(']')
        .split(',')
        .map(|s| num("origin", s.trim()))
        .collect::<Result<_, _>>()?;
    if origin.len() != 3 {
        return Err(invalid(
            file,
            "origin",
            format!("must be [x, y, yaw], got {origin_text}"),
        ));
    }
    if origin[2] != 0.0 {
        return Err(invalid(
            file,
            "origin",
            format!(
                "yaw {} is unsupported: planfig maps are axis-aligned (yaw 0)",
                origin[2]
            ),
        ));
    }
    let negate = match get("negate").unwrap_or("0") {
        "0" => false,
        "1" => true,
        v => {
            return Err(invalid(
                file,
                "negate",
                format!("must be 0 or 1, got {v:?}"),
            ));
        }
    };
    let occ = num("occupied_thresh", get("occupied_thresh").unwrap_or("0.65"))?;
    let free = num("free_thresh", get("free_thresh").unwrap_or("0.196"))?;
    if !(0.0..=1.0).contains(&occ) || !(0.0..=1.0).contains(&free) || free > occ {
        return Err(invalid(
            file,
            "occupied_thresh",
            format!(
                "thresholds must satisfy 0 <= free_thresh ({free}) <= occupied_thresh ({occ}) <= 1"
            ),
        ));
    }
    if let Some(mode) = get("mode")
        && mode != "trinary"
    {
        return Err(invalid(
            file,
            "mode",
            format!("{mode:?} is unsupported (trinary only)"),
        ));
    }
    let image_name = need("image")?;
    let image_path: PathBuf = file.parent().unwrap_or(Path::new(".")).join(image_name);
    let bytes = super::files::read_regular_bytes(&image_path).map_err(|e| {
        invalid(
            file,
            "image",
            format!("cannot read {}: {e}", image_path.display()),
        )
    })?;
    let unreadable = |e: image::ImageError| {
        invalid(
            file,
            "image",
            format!("cannot read {}: {e}", image_path.display()),
        )
    };
    // The size from the header first: a small file may claim a huge image.
    let (w, h) = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| unreadable(image::ImageError::IoError(e)))?
        .into_dimensions()
        .map_err(unreadable)?;
    let (w, h) = (w as usize, h as usize);
    if w == 0 || h == 0 || w.saturating_mul(h) > MAX_CELLS {
        return Err(invalid(
            file,
            "image",
            format!("{w} × {h} pixels: a map has 1 to {MAX_CELLS} cells"),
        ));
    }
    let img = image::load_from_memory(&bytes)
        .map_err(unreadable)?
        .to_luma8();
    // map_server, trinary: p = (255 − v) / 255 (v / 255 with negate); occupied above
    // occupied_thresh, free below free_thresh, unknown between.
    let mut rows = Vec::with_capacity(h);
    for j in (0..h).rev() {
        let row: String = (0..w)
            .map(|i| {
                let v = f64::from(img.get_pixel(i as u32, j as u32).0[0]);
                let p = if negate {
                    v / 255.0
                } else {
                    (255.0 - v) / 255.0
                };
                let occupied = if p > occ {
                    true
                } else if p < free {
                    false
                } else {
                    !unknown_free
                };
                if occupied { '#' } else { '.' }
            })
            .collect();
        rows.push(row);
    }
    Ok(MapSpec {
        file: String::new(),
        format: MapFormat::RosYaml,
        unknown_free,
        origin: [origin[0], origin[1]],
        resolution,
        rows,
    })
}

fn moving_ai(text: &str, file: &Path, resolution: f64) -> Result<MapSpec, SceneError> {
    let mut lines = text.lines();
    let (mut width, mut height) = (None, None);
    for line in lines.by_ref() {
        let line = line.trim();
        let mut parts = line.split_whitespace();
        match (parts.next(), parts.next()) {
            (Some("type"), _) => {}
            (Some("height"), Some(v)) => height = v.parse::<usize>().ok(),
            (Some("width"), Some(v)) => width = v.parse::<usize>().ok(),
            (Some("map"), None) => break,
            (None, _) => {}
            _ => return Err(invalid(file, "header", format!("unexpected line {line:?}"))),
        }
    }
    let (Some(w), Some(h)) = (width, height) else {
        return Err(invalid(
            file,
            "header",
            "needs `height H`, `width W` and `map`".into(),
        ));
    };
    if w == 0 || h == 0 || w.saturating_mul(h) > MAX_CELLS {
        return Err(invalid(
            file,
            "header",
            format!("{w} × {h}: a map has 1 to {MAX_CELLS} cells"),
        ));
    }
    let grid: Vec<&str> = lines.map(str::trim_end).filter(|l| !l.is_empty()).collect();
    if grid.len() != h {
        return Err(invalid(
            file,
            "map",
            format!("height {h} but {} rows", grid.len()),
        ));
    }
    // Row y of the file covers [y, y + 1]: stored bottom-up in world y, which is row order.
    let mut rows = Vec::with_capacity(h);
    for (y, line) in grid.iter().enumerate() {
        if line.chars().count() != w {
            return Err(invalid(
                file,
                "map",
                format!("row {y} has {} cells, width is {w}", line.chars().count()),
            ));
        }
        let row: Result<String, SceneError> = line
            .chars()
            .enumerate()
            .map(|(x, c)| match c {
                '@' | 'O' | 'T' | 'W' => Ok('#'),
                '.' | 'G' | 'S' => Ok('.'),
                other => Err(invalid(
                    file,
                    "map",
                    format!("unknown symbol {other:?} at row {y}, column {x}"),
                )),
            })
            .collect();
        rows.push(row?);
    }
    Ok(MapSpec {
        file: String::new(),
        format: MapFormat::MovingAi,
        unknown_free: false,
        origin: [0.0, 0.0],
        resolution,
        rows,
    })
}
