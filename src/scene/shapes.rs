//! Validation of obstacles, and of the start and goal against the bounds and the (inflated)
//! obstacles.

use super::validate::Ctx;
use super::{ObstacleSpec, RawObstacle, Scene, SceneError, to_point};
use crate::number::shortest;

/// Validates one `[[obstacle]]` of a `dim`-dimensional scene.
pub(super) fn validate_obstacle(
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
            cx.coordinate(&format!("{item}.radius"), radius)?;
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
                        format!(
                            "min must be below max on every axis, but axis {i} has min {} >= \
                             max {}",
                            shortest(min[i]),
                            shortest(max[i])
                        ),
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

/// Start and goal must lie inside the bounds and outside every (inflated) obstacle.
pub(super) fn check_endpoints(cx: &Ctx, scene: &Scene) -> Result<(), SceneError> {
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
            if !world.point_free(&p) {
                let how = if inflated {
                    " (or within planner.clearance of one)"
                } else {
                    ""
                };
                return Err(cx.err(
                    item,
                    format!("{v:?} is in an occupied cell of the map{how}"),
                ));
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
