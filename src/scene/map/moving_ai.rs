//! Moving AI `.map` grids (`type octile`, `height H`, `width W`, `map`, then the rows).

use std::path::Path;

use super::{MAX_CELLS, MapFormat, MapSpec, invalid};
use crate::scene::SceneError;

/// A header's `height` or `width`: a whole number of cells.
fn cells(file: &Path, key: &str, v: &str) -> Result<usize, SceneError> {
    v.parse::<usize>().map_err(|_| {
        invalid(
            file,
            key,
            format!("must be a whole number of cells (1 to {MAX_CELLS}), got {v:?}"),
        )
    })
}

pub(super) fn moving_ai(text: &str, file: &Path, resolution: f64) -> Result<MapSpec, SceneError> {
    let mut lines = text.lines();
    let (mut width, mut height) = (None, None);
    for line in lines.by_ref() {
        let line = line.trim();
        let mut parts = line.split_whitespace();
        match (parts.next(), parts.next(), parts.next()) {
            (Some("type"), Some("octile"), None) => {}
            (Some("type"), t, _) => {
                return Err(invalid(
                    file,
                    "type",
                    format!(
                        "{:?} is not a Moving AI map type; the format has `type octile` only",
                        t.unwrap_or("")
                    ),
                ));
            }
            (Some(k @ ("height" | "width")), Some(v), None) => {
                let n = cells(file, k, v)?;
                let slot = if k == "height" {
                    &mut height
                } else {
                    &mut width
                };
                if slot.replace(n).is_some() {
                    return Err(invalid(file, k, "is given twice in the header".into()));
                }
            }
            (Some("map"), None, _) => break,
            (None, ..) => {}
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
