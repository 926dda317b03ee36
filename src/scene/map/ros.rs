//! ROS `map_server` maps: a YAML file ([`super::yaml`]) naming a PGM or PNG image.

use std::path::{Path, PathBuf};

use super::yaml::{Entry, Value, entries};
use super::{MAX_CELLS, MapFormat, MapSpec, invalid};
use crate::number::shortest;
use crate::scene::SceneError;

/// A key's value as one scalar, if given.
fn scalar<'a>(e: &'a [Entry], file: &Path, key: &str) -> Result<Option<&'a str>, SceneError> {
    match e.iter().find(|e| e.key == key).map(|e| &e.value) {
        None => Ok(None),
        Some(Value::Scalar(s)) => Ok(Some(s)),
        Some(Value::List(_)) => Err(invalid(
            file,
            key,
            "must be a single value, not a list".into(),
        )),
    }
}

/// A finite number (quoted or not, as map_server reads it).
fn number(file: &Path, key: &str, v: &str) -> Result<f64, SceneError> {
    v.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| invalid(file, key, format!("must be a finite number, got {v:?}")))
}

pub(super) fn ros(text: &str, file: &Path, unknown_free: bool) -> Result<MapSpec, SceneError> {
    let e = entries(text, file)?;
    let need = |k: &str| scalar(&e, file, k)?.ok_or_else(|| invalid(file, k, "missing".into()));
    let resolution = number(file, "resolution", need("resolution")?)?;
    if resolution <= 0.0 {
        return Err(invalid(
            file,
            "resolution",
            format!("must be positive, got {}", shortest(resolution)),
        ));
    }
    let origin: Vec<f64> = match e.iter().find(|e| e.key == "origin").map(|e| &e.value) {
        None => return Err(invalid(file, "origin", "missing".into())),
        Some(Value::List(items)) => items
            .iter()
            .map(|s| number(file, "origin", s))
            .collect::<Result<_, _>>()?,
        Some(Value::Scalar(s)) => {
            return Err(invalid(
                file,
                "origin",
                format!("must be [x, y, yaw], got {s:?}"),
            ));
        }
    };
    if origin.len() != 3 {
        return Err(invalid(
            file,
            "origin",
            format!("must be [x, y, yaw], got {} values", origin.len()),
        ));
    }
    if origin[2] != 0.0 {
        return Err(invalid(
            file,
            "origin",
            format!(
                "yaw {} is unsupported: planfig maps are axis-aligned (yaw 0)",
                shortest(origin[2])
            ),
        ));
    }
    let negate = match scalar(&e, file, "negate")?.unwrap_or("0") {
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
    let thresh = |k: &str, default: f64| match scalar(&e, file, k)? {
        Some(v) => number(file, k, v),
        None => Ok(default),
    };
    let occ = thresh("occupied_thresh", 0.65)?;
    let free = thresh("free_thresh", 0.196)?;
    if !(0.0..=1.0).contains(&occ) || !(0.0..=1.0).contains(&free) || free > occ {
        return Err(invalid(
            file,
            "occupied_thresh",
            format!(
                "thresholds must satisfy 0 <= free_thresh ({}) <= occupied_thresh ({}) <= 1",
                shortest(free),
                shortest(occ)
            ),
        ));
    }
    if let Some(mode) = scalar(&e, file, "mode")?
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
    let rows = image_rows(file, &image_path, negate, occ, free, unknown_free)?;
    Ok(MapSpec {
        file: String::new(),
        format: MapFormat::RosYaml,
        unknown_free,
        origin: [origin[0], origin[1]],
        resolution,
        rows,
    })
}

/// The image's cells, bottom row first, as map_server's trinary mode classifies them.
fn image_rows(
    file: &Path,
    image_path: &Path,
    negate: bool,
    occ: f64,
    free: f64,
    unknown_free: bool,
) -> Result<Vec<String>, SceneError> {
    let bad = |problem: String| {
        invalid(
            file,
            "image",
            format!("cannot read {}: {problem}", image_path.display()),
        )
    };
    let bytes = crate::scene::files::read_regular_bytes(image_path).map_err(|e| match e {
        SceneError::File(f) => bad(f.problem()),
        SceneError::Io { error, .. } => bad(error.to_string()),
        other => bad(other.to_string()),
    })?;
    let unreadable = |e: image::ImageError| bad(e.to_string());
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
    super::pgm::check_samples(&bytes).map_err(bad)?;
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
    Ok(rows)
}
