//! Obstacles: a scene's shapes as geometry ([`ObstacleSpec::obstacle`]), their validation,
//! and the start and goal checked against the bounds and the (inflated) obstacles.

use super::limits::MAX_ANGLE;
use super::validate::Ctx;
use super::{ObstacleSpec, RawObstacle, Scene, SceneError, to_point};
use crate::geometry::{self, Obstacle};
use crate::number::shortest;

impl ObstacleSpec {
    /// The rotation of a box or cylinder, when it has one that is not the identity (a box
    /// with `rpy` all zero is the axis-aligned box).
    pub fn turn(&self) -> Option<&[f64]> {
        match self {
            ObstacleSpec::Box { rpy: Some(r), .. }
            | ObstacleSpec::Cylinder { rpy: Some(r), .. }
                if r.iter().any(|a| *a != 0.0) =>
            {
                Some(r)
            }
            _ => None,
        }
    }

    /// The obstacle in `D` dimensions (a validated obstacle of a `D`-dimensional scene).
    pub fn obstacle<const D: usize>(&self) -> Obstacle<D> {
        let rot = |angles: Option<&[f64]>| {
            angles
                .and_then(geometry::oriented::rotation::<D>)
                // Validation gives every rotation the length its dimension takes.
                .unwrap_or_else(geometry::oriented::Rotation::<D>::identity)
        };
        match self {
            ObstacleSpec::Ball { center, radius } => Obstacle::Ball {
                center: to_point(center),
                radius: *radius,
            },
            ObstacleSpec::Box { min, max, .. } => match self.turn() {
                None => Obstacle::Box {
                    min: to_point(min),
                    max: to_point(max),
                },
                Some(r) => Obstacle::OrientedBox(geometry::OrientedBox::turned(
                    &to_point(min),
                    &to_point(max),
                    rot(Some(r)),
                )),
            },
            ObstacleSpec::Cylinder {
                center,
                radius,
                length,
                ..
            } => Obstacle::Cylinder(geometry::Cylinder {
                frame: geometry::Frame::new(to_point(center), rot(self.turn())),
                radius: *radius,
                half_length: 0.5 * length,
            }),
        }
    }
}

/// Validates one `[[obstacle]]` of a `dim`-dimensional scene.
pub(super) fn validate_obstacle(
    cx: &Ctx,
    n: usize,
    o: RawObstacle,
    dim: usize,
) -> Result<ObstacleSpec, SceneError> {
    let item = format!("obstacle[{n}]");
    let shape = o.shape.as_str();
    // Every field a shape does not take is refused by name.
    let given = [
        ("center", o.center.is_some()),
        ("radius", o.radius.is_some()),
        ("min", o.min.is_some()),
        ("max", o.max.is_some()),
        ("rpy", o.rpy.is_some()),
        ("length", o.length.is_some()),
    ];
    let takes: &[&str] = match shape {
        "circle" | "sphere" => &["center", "radius"],
        "box" => &["min", "max", "rpy"],
        "cylinder" => &["center", "radius", "length", "rpy"],
        other => {
            return Err(cx.err(
                format!("{item}.shape"),
                format!(
                    "unknown shape {other:?}; known: circle (dim 2), sphere (dim 3), box, \
                     cylinder (dim 3)"
                ),
            ));
        }
    };
    if let Some((field, _)) = given.iter().find(|(f, g)| *g && !takes.contains(f)) {
        return Err(cx.err(
            format!("{item}.{field}"),
            format!("does not apply to a {shape}"),
        ));
    }
    let want = match shape {
        "circle" => Some(2),
        "sphere" | "cylinder" => Some(3),
        _ => None,
    };
    if let Some(want) = want.filter(|&w| w != dim) {
        return Err(cx.err(
            format!("{item}.shape"),
            format!("a {shape} needs dim = {want}, but the scene has dim = {dim}"),
        ));
    }
    let missing = |field: &str| {
        cx.err(
            format!("{item}.{field}"),
            format!("is required for a {shape}"),
        )
    };
    let rpy = match &o.rpy {
        Some(r) => {
            validate_rpy(cx, &format!("{item}.rpy"), r, dim)?;
            Some(r.clone())
        }
        None => None,
    };
    match shape {
        "box" => {
            let min = o.min.ok_or_else(|| missing("min"))?;
            let max = o.max.ok_or_else(|| missing("max"))?;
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
            Ok(ObstacleSpec::Box { min, max, rpy })
        }
        _ => {
            let center = o.center.ok_or_else(|| missing("center"))?;
            let radius = o.radius.ok_or_else(|| missing("radius"))?;
            cx.vector(&format!("{item}.center"), &center, dim)?;
            cx.positive(&format!("{item}.radius"), radius)?;
            cx.coordinate(&format!("{item}.radius"), radius)?;
            if shape != "cylinder" {
                return Ok(ObstacleSpec::Ball { center, radius });
            }
            let length = o.length.ok_or_else(|| missing("length"))?;
            cx.positive(&format!("{item}.length"), length)?;
            cx.coordinate(&format!("{item}.length"), length)?;
            Ok(ObstacleSpec::Cylinder {
                center,
                radius,
                length,
                rpy,
            })
        }
    }
}

/// An obstacle's rotation: one angle (the yaw) in 2D, three (roll, pitch, yaw) in 3D, each
/// finite and within ±[`MAX_ANGLE`] radians.
fn validate_rpy(cx: &Ctx, item: &str, r: &[f64], dim: usize) -> Result<(), SceneError> {
    let want = if dim == 2 { 1 } else { 3 };
    if r.len() != want {
        let how = if dim == 2 {
            "in 2D an obstacle turns only in the plane: rpy = [yaw], one angle in radians"
        } else {
            "in 3D rpy = [roll, pitch, yaw], three angles in radians"
        };
        return Err(cx.err(item, format!("has {} values; {how}", r.len())));
    }
    for (i, a) in r.iter().enumerate() {
        let at = format!("{item}[{i}]");
        cx.finite(&at, *a)?;
        if a.abs() > MAX_ANGLE {
            return Err(cx.err(
                at,
                format!(
                    "{a} is not an angle in radians: rpy angles must be within \
                     ±{MAX_ANGLE} (a full turn is 2π ≈ 6.283; degrees are not accepted)"
                ),
            ));
        }
    }
    Ok(())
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
