//! Figures of arm scenes. In the workspace: the obstacles, the arm at start and at goal
//! (solid, two colours), ten intermediate poses along the smoothed path (ghosted, fading in
//! along the way) and the end-effector trace. Links are capsules: in 3D shaded capsule meshes
//! of each capsule's radius ([`Item::Capsule`], one per capsule piece), in 2D lines as wide as
//! the capsules with round joints. For 2-joint arms, the configuration space as well: the
//! C-obstacles rasterised over (q1, q2) with the planners' own validity check, under the
//! tree and the raw, pruned and smoothed paths in joint space.

use super::build::{
    FigureOptions, OBSTACLE, layout, obstacle_items, obstacle_legend, planner_color,
    planner_figure, points,
};
use super::id::{BuiltFigure, FigureId, FigureKind};
use super::model::*;
use super::raster::Raster;
use crate::experiment::{Reference, Replay};
use crate::geometry::{Point, Space};
use crate::robot::Arm;
use crate::scene::Scene;

/// Intermediate poses drawn along a smoothed path.
pub const GHOST_POSES: usize = 10;
/// Texels per joint axis of the C-space raster.
pub const CSPACE_TEXELS: u32 = 320;

/// The start pose's colour.
const START_POSE: Rgba = Rgba::hex(0x333333);
/// The goal pose's colour.
const GOAL_POSE: Rgba = Rgba::hex(0x2ca02c);

/// The arm of an arm scene.
pub(crate) fn arm_of(scene: &Scene) -> Arm {
    scene.robot.as_ref().expect("an arm scene").arm()
}

/// The polyline through the capsule pieces of `arm` at `q` (3D points; z = 0 when planar).
fn arm_polyline(arm: &Arm, q: &[f64]) -> Vec<P3> {
    let pieces = arm.pieces(q);
    let mut pts: Vec<P3> = Vec::with_capacity(pieces.len() + 1);
    if let Some(first) = pieces.first() {
        pts.push([first.a[0], first.a[1], first.a[2]]);
    }
    pts.extend(pieces.iter().map(|p| [p.b[0], p.b[1], p.b[2]]));
    pts
}

/// How the poses of an arm are drawn: the pixel width of 2D links (and of the legend's
/// swatches), and whether the scene is 3D (links as capsules of their radii).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PoseStyle {
    width_px: f32,
    capsules: bool,
}

/// The items of one pose: in 3D one capsule per capsule piece, in 2D the links as wide lines
/// and the joints as discs of the same width.
pub(crate) fn pose_items(arm: &Arm, q: &[f64], color: Rgba, style: PoseStyle) -> Vec<Item> {
    if style.capsules {
        return arm
            .pieces(q)
            .iter()
            .map(|p| Item::Capsule {
                a: [p.a[0], p.a[1], p.a[2]],
                b: [p.b[0], p.b[1], p.b[2]],
                radius: p.radius,
                color,
            })
            .collect();
    }
    let width_px = style.width_px;
    let pts = arm_polyline(arm, q);
    vec![
        Item::Polyline {
            points: pts.clone(),
            color,
            width_px,
        },
        Item::Markers {
            points: pts,
            color,
            size_px: width_px,
            shape: MarkerShape::Circle,
            outline: None,
        },
    ]
}

/// A 3D arm whose capsules would be narrower than this on screen (pixels, at the map's
/// scale) is drawn as 2 px lines instead, so that a thin arm stays visible.
pub const MIN_CAPSULE_PX: f64 = 3.0;

/// The pose style of a figure: link width in pixels, the capsule's diameter at the base's
/// scale (at least 2 px; the largest capsule's); capsules in 3D unless narrower than
/// [`MIN_CAPSULE_PX`].
pub(crate) fn pose_style(fig_area: PixelRect, scene: &Scene, arm: &Arm) -> PoseStyle {
    let px_per_unit = fig_area.width() / (scene.bounds_max[0] - scene.bounds_min[0]);
    let diameter_px = 2.0 * arm.max_radius() * px_per_unit;
    PoseStyle {
        width_px: (diameter_px as f32).max(2.0),
        capsules: scene.dim == 3 && diameter_px >= MIN_CAPSULE_PX,
    }
}

/// `n` configurations evenly spread by joint-space arc length strictly inside the path
/// (interpolated on its segments, so a path of two points has them too); none for a path
/// without length.
fn ghosts(path: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    let lens: Vec<f64> = path
        .windows(2)
        .map(|w| crate::path::vec_distance(&w[0], &w[1]))
        .collect();
    let total: f64 = lens.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(n);
    let (mut k, mut before) = (0, 0.0);
    for i in 1..=n {
        let s = total * i as f64 / (n + 1) as f64;
        while k + 1 < lens.len() && before + lens[k] < s {
            before += lens[k];
            k += 1;
        }
        let u = if lens[k] > 0.0 {
            ((s - before) / lens[k]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (&path[k], &path[k + 1]);
        out.push(a.iter().zip(b).map(|(x, y)| x + (y - x) * u).collect());
    }
    out
}

/// The workspace figure of one planner's run on an arm scene.
pub fn arm_planner_figure(scene: &Scene, replay: &Replay, opts: &FigureOptions) -> Figure {
    let lay = layout(scene, opts);
    let u = lay.u;
    let arm = arm_of(scene);
    let r = &replay.record;
    let planner = r.planner;
    let style = pose_style(lay.area, scene, &arm);
    let w = style.width_px;
    let mut items = obstacle_items(scene);
    let mut legend = obstacle_legend(scene);
    let color = planner_color(planner);
    let mut subtitle = format!("run {}, seed {} · {}: ", r.run, r.seed, planner.label());
    if let Some(p) = &r.path {
        let g = ghosts(&p.path_smoothed, GHOST_POSES);
        for (i, q) in g.iter().enumerate() {
            // Fading in along the path: from faint to about half opacity.
            let a = 40 + (100 * (i + 1) / g.len().max(1)) as u8;
            items.extend(pose_items(&arm, q, color.alpha(a), style));
        }
        if !g.is_empty() {
            legend.push(LegendEntry {
                label: format!("{} poses along the path", g.len()),
                swatch: Swatch::Line(color.alpha(110), w.min(12.0)),
            });
        }
        let trace: Vec<P3> = match &p.ee_path_smoothed {
            Some(e) if !e.is_empty() => points(e),
            _ => p
                .path_smoothed
                .iter()
                .map(|q| {
                    let e = arm.end_effector(q);
                    [e[0], e[1], e[2]]
                })
                .collect(),
        };
        let tw = (3.0 * u) as f32;
        items.push(Item::Polyline {
            points: trace,
            color: Rgba::hex(0x111111),
            width_px: tw,
        });
        let ee = p.ee_length_smoothed.unwrap_or(f64::NAN);
        legend.push(LegendEntry {
            label: format!("End effector ({ee:.1} {})", scene.units),
            swatch: Swatch::Line(Rgba::hex(0x111111), tw),
        });
        subtitle.push_str(&format!(
            "smoothed {:.2} rad in joint space, end effector {ee:.1} {}",
            p.length_smoothed, scene.units
        ));
    } else {
        subtitle.push_str(&format!(
            "no path in {} iterations",
            super::build::known(r.iterations)
        ));
    }
    add_poses(scene, &arm, style, &mut items, &mut legend);
    lay.figure(
        scene,
        format!("{}-{}", scene.name, planner.name()),
        format!("{} — {}", scene.title, planner.label()),
        subtitle,
        items,
        legend,
    )
}

/// The start and goal poses, solid, drawn last.
fn add_poses(
    scene: &Scene,
    arm: &Arm,
    style: PoseStyle,
    items: &mut Vec<Item>,
    legend: &mut Vec<LegendEntry>,
) {
    let w = style.width_px;
    items.extend(start_goal_items(scene, arm, style));
    legend.push(LegendEntry {
        label: "Start pose".into(),
        swatch: Swatch::Line(START_POSE, w.min(12.0)),
    });
    legend.push(LegendEntry {
        label: "Goal pose".into(),
        swatch: Swatch::Line(GOAL_POSE, w.min(12.0)),
    });
}

/// The start and goal poses' items.
pub(crate) fn start_goal_items(scene: &Scene, arm: &Arm, style: PoseStyle) -> Vec<Item> {
    let mut items = pose_items(arm, &scene.start, START_POSE, style);
    items.extend(pose_items(arm, &scene.goal, GOAL_POSE, style));
    items
}

/// Every planner's end-effector trace, with the start and goal poses.
pub fn arm_compare_figure(scene: &Scene, replays: &[Replay], opts: &FigureOptions) -> Figure {
    let lay = layout(scene, opts);
    let u = lay.u;
    let arm = arm_of(scene);
    let style = pose_style(lay.area, scene, &arm);
    let mut items = obstacle_items(scene);
    let mut legend = obstacle_legend(scene);
    let tw = (4.0 * u) as f32;
    for rep in replays {
        let r = &rep.record;
        let label = match &r.path {
            Some(p) => {
                let trace: Vec<P3> = p
                    .path_smoothed
                    .iter()
                    .map(|q| {
                        let e = arm.end_effector(q);
                        [e[0], e[1], e[2]]
                    })
                    .collect();
                items.push(Item::Polyline {
                    points: trace,
                    color: planner_color(r.planner),
                    width_px: tw,
                });
                format!("{} ({:.2} rad)", r.planner.label(), p.length_smoothed)
            }
            None => format!("{}: no path", r.planner.label()),
        };
        legend.push(LegendEntry {
            label,
            swatch: Swatch::Line(planner_color(r.planner), tw),
        });
    }
    add_poses(scene, &arm, style, &mut items, &mut legend);
    let run = replays.first().map_or(0, |r| r.record.run);
    let seed = replays.first().map_or(0, |r| r.record.seed);
    lay.figure(
        scene,
        format!("{}-compare", scene.name),
        format!("{} — end-effector paths", scene.title),
        format!(
            "run {run}, seed {seed} · joint-space straight line {:.2} rad",
            scene.straight_line()
        ),
        items,
        legend,
    )
}

/// The configuration space of a 2-joint arm as a raster: texel (i, j) is an obstacle when
/// the configuration at its centre is invalid ([`Space::point_free`]).
pub fn cspace_raster(scene: &Scene) -> Raster {
    let space = scene.arm_space::<2>();
    let (lo, hi) = (space.lower(), space.upper());
    let n = CSPACE_TEXELS;
    Raster::from_fn([lo[0], lo[1]], [hi[0], hi[1]], n, n, |i, j| {
        let q1 = lo[0] + (hi[0] - lo[0]) * (f64::from(i) + 0.5) / f64::from(n);
        // Row 0 is the top: the largest q2.
        let q2 = hi[1] - (hi[1] - lo[1]) * (f64::from(j) + 0.5) / f64::from(n);
        if space.point_free(&Point::<2>::new(q1, q2)) {
            Rgba(0, 0, 0, 0)
        } else {
            OBSTACLE.alpha(200)
        }
    })
}

/// The configuration-space figure of one planner's run on a 2-joint arm scene: the
/// planner figure of the joint-space problem (tree, raw path, pruned nodes, smoothed path)
/// over the C-obstacles.
pub fn cspace_figure(scene: &Scene, replay: &Replay, opts: &FigureOptions) -> Figure {
    let robot = scene.robot.as_ref().expect("an arm scene");
    let mut joint = scene.clone();
    joint.bounds_min = robot.limits().iter().map(|l| l.0).collect();
    joint.bounds_max = robot.limits().iter().map(|l| l.1).collect();
    joint.obstacles.clear();
    joint.map = None;
    joint.robot = None;
    joint.units = "rad".into();
    let mut fig = planner_figure(&joint, replay, None, opts);
    fig.items.insert(0, Item::Image(cspace_raster(scene)));
    fig.legend.insert(
        0,
        LegendEntry {
            label: "C-obstacle".into(),
            swatch: Swatch::Fill(OBSTACLE.alpha(200)),
        },
    );
    fig.axis_labels = ["q1 (rad)".into(), "q2 (rad)".into(), String::new()];
    fig.name = format!("{}-{}-cspace", scene.name, replay.record.planner.name());
    fig.title = format!(
        "{} — {} in configuration space",
        scene.title,
        replay.record.planner.label()
    );
    fig
}

/// The figures of an arm scene with their identities: per planner the workspace figure
/// (and the C-space one for 2 joints), then the comparison.
pub fn arm_figure_set(
    scene: &Scene,
    replays: &[Replay],
    _reference: Option<&Reference>,
    opts: &FigureOptions,
) -> Vec<BuiltFigure> {
    let two = scene.robot.as_ref().is_some_and(|r| r.dof() == 2);
    let id = |kind| FigureId {
        scene: scene.name.clone(),
        kind,
    };
    let mut out = Vec::new();
    for r in replays {
        let p = r.record.planner;
        out.push(BuiltFigure {
            id: id(FigureKind::Planner(p)),
            figure: arm_planner_figure(scene, r, opts),
        });
        if two {
            out.push(BuiltFigure {
                id: id(FigureKind::CSpace(p)),
                figure: cspace_figure(scene, r, opts),
            });
        }
    }
    out.push(BuiltFigure {
        id: id(FigureKind::Compare),
        figure: arm_compare_figure(scene, replays, opts),
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ghost_poses_lie_strictly_inside_the_path() {
        let path: Vec<Vec<f64>> = (0..50).map(|i| vec![i as f64, 0.0]).collect();
        let g = ghosts(&path, GHOST_POSES);
        assert_eq!(g.len(), GHOST_POSES);
        assert!(g.iter().all(|q| q[0] > 0.0 && q[0] < 49.0));
        assert!(g.windows(2).all(|w| w[0][0] < w[1][0]));
        // Evenly spaced by arc length, also on a path of two points.
        let two = ghosts(&path[..2], 3);
        assert_eq!(two, vec![vec![0.25, 0.0], vec![0.5, 0.0], vec![0.75, 0.0]]);
        let bent = vec![vec![0.0, 0.0], vec![3.0, 0.0], vec![3.0, 1.0]];
        assert_eq!(
            ghosts(&bent, 3),
            vec![vec![1.0, 0.0], vec![2.0, 0.0], vec![3.0, 0.0]]
        );
        assert!(ghosts(&[vec![1.0, 1.0], vec![1.0, 1.0]], 3).is_empty());
    }
}
