//! The display list of one animation frame, in the still figure's draw order: obstacles,
//! trees (their items come from `frame.rs`), the latest iteration's sample, extension and pull, the best path and the informed
//! ellipse, the raw path, the B-spline, the pruned nodes, the reference, start and goal.

use super::curves::{ellipses, prefix};
use super::timeline::Stage;
use crate::experiment::{Reference, Replay};
use crate::figure::arm::{PoseStyle, arm_of, pose_items, pose_style, start_goal_items};
use crate::figure::build::{
    MARKED_TREE_NODES, layout, obstacle_items, p3, planner_color, tree_color,
};
use crate::figure::model::{Figure, Item, MarkerShape, P3, Rgba, View};
use crate::figure::reference::reference_line;
use crate::planner::events::Replayer;
use crate::planner::{Builtin, Event, EventLog, PlannerId, Stopping};
use crate::robot::Arm;
use crate::scene::Scene;

/// The latest sample.
const SAMPLE: Rgba = Rgba::hex(0x9467bd);
/// The improved RRT's goal pull.
const PULL: Rgba = Rgba::hex(0x2ca02c);
/// Raw and best paths.
const RAW: Rgba = Rgba::hex(0x222222);
/// The informed ellipse.
const ELLIPSE: Rgba = Rgba(0x55, 0x55, 0x55, 190);

/// What every frame of one animation draws from: fixed items, styles and paths.
#[derive(Debug, Clone)]
pub(super) struct Parts {
    obstacles: Vec<Item>,
    endpoints: Vec<Item>,
    reference: Option<Item>,
    u: f64,
    planner: PlannerId,
    mark_nodes: bool,
    start: Vec<f64>,
    goal: Vec<f64>,
    raw: Vec<Vec<f64>>,
    pruned: Vec<Vec<f64>>,
    smoothed: Vec<Vec<f64>>,
    /// Raw path nodes that pruning removes.
    removed: Vec<Vec<f64>>,
    /// How far removed nodes fall (world units, down the y or z axis).
    drop: P3,
    arm: Option<(Arm, PoseStyle)>,
    /// Informed RRT* on a point robot: draw the ellipse of the best cost.
    informed: bool,
}

impl Parts {
    pub(super) fn new(
        scene: &Scene,
        replay: &Replay,
        reference: Option<&Reference>,
        still: &Figure,
        opts: &crate::figure::FigureOptions,
    ) -> Parts {
        let lay = layout(scene, opts);
        let u = still.scale;
        let r = &replay.record;
        let arm = scene.robot.as_ref().map(|_| {
            let a = arm_of(scene);
            let style = pose_style(still.view.area(), scene, &a);
            (a, style)
        });
        let endpoints = match &arm {
            Some((a, style)) => start_goal_items(scene, a, *style),
            None => crate::figure::build::endpoint_items(scene, u),
        };
        let px_per_unit = lay.area.width() / (scene.bounds_max[0] - scene.bounds_min[0]);
        let reference = (scene.dim == 2 && arm.is_none())
            .then(|| reference_line(reference, px_per_unit, u, &scene.units))
            .flatten()
            .map(|(item, _)| item);
        let (raw, pruned, smoothed) = match &r.path {
            Some(p) => (
                p.path_raw.clone(),
                p.path_pruned.clone(),
                p.path_smoothed.clone(),
            ),
            None => Default::default(),
        };
        let removed = raw
            .iter()
            .filter(|q| !pruned.contains(q))
            .cloned()
            .collect();
        let axis = if scene.dim == 3 { 2 } else { 1 };
        let mut drop = [0.0; 3];
        drop[axis] = -0.12 * (scene.bounds_max[axis] - scene.bounds_min[axis]);
        let nodes: usize = replay.trees.iter().map(|t| t.nodes.len()).sum();
        Parts {
            obstacles: obstacle_items(scene),
            endpoints,
            reference,
            u,
            planner: r.planner,
            mark_nodes: nodes <= MARKED_TREE_NODES && arm.is_none(),
            start: scene.start.clone(),
            goal: scene.goal.clone(),
            raw,
            pruned,
            smoothed,
            removed,
            drop,
            informed: r.planner.builtin() == Some(Builtin::InformedRrtStar)
                && arm.is_none()
                && scene.dim <= 3,
            arm,
        }
    }

    /// A state as a figure point: itself for a point robot, the end effector for an arm.
    pub(super) fn at(&self, q: &[f64]) -> P3 {
        match &self.arm {
            Some((a, _)) => {
                let e = a.end_effector(q);
                [e[0], e[1], e[2]]
            }
            None => p3(q),
        }
    }

    fn polyline(&self, states: &[Vec<f64>], color: Rgba, width: f64) -> Item {
        Item::Polyline {
            points: states.iter().map(|q| self.at(q)).collect(),
            color,
            width_px: (width * self.u) as f32,
        }
    }

    fn markers(&self, points: Vec<P3>, color: Rgba, size: f64, outline: bool) -> Item {
        Item::Markers {
            points,
            color,
            size_px: (size * self.u) as f32,
            shape: MarkerShape::Circle,
            outline: outline.then_some(Rgba::hex(0xffffff)),
        }
    }

    /// The items of a frame of `stage` with the trees of `rep`, but the trees' own, and
    /// the index before which those go (after the obstacles).
    pub(super) fn items(
        &self,
        stage: Stage,
        rep: &Replayer,
        log: &EventLog,
        _view: &View,
    ) -> (Vec<Item>, usize) {
        let mut items = self.obstacles.clone();
        let at = items.len();
        let arm = self.arm.is_some();
        // The still's path styles: raw 2.4, B-spline 6 (arms: the end-effector trace, 3),
        // pruned nodes 13 px at scale 1.
        let spline = |items: &mut Vec<Item>, t: f64| {
            let part = prefix(&self.smoothed, t);
            if arm {
                items.push(self.polyline(&part, RAW.alpha(255), 3.0));
                if let (Some((a, style)), Some(q)) = (&self.arm, part.last()) {
                    items.extend(pose_items(a, q, planner_color(self.planner), *style));
                }
            } else {
                items.push(self.polyline(&part, planner_color(self.planner), 6.0));
            }
        };
        let pruned_markers = |items: &mut Vec<Item>, alpha: u8| {
            let pts = self.pruned.iter().map(|q| self.at(q)).collect();
            let c = planner_color(self.planner).alpha(alpha);
            items.push(self.markers(pts, c, 13.0, true));
        };
        match stage {
            Stage::Grow { events, latest } => {
                self.best_path(rep, &mut items);
                self.latest(rep, &log.events[latest.min(events)..events], &mut items);
            }
            Stage::Path(t) => items.push(self.polyline(&prefix(&self.raw, t), RAW, 2.4)),
            Stage::Prune(t) => {
                items.push(self.polyline(&self.raw, RAW, 2.4));
                let fall: Vec<P3> = self
                    .removed
                    .iter()
                    .map(|q| {
                        let p = self.at(q);
                        [0, 1, 2].map(|i| p[i] + self.drop[i] * t * t)
                    })
                    .collect();
                let fade = (255.0 * (1.0 - t)).round() as u8;
                items.push(self.markers(fall, RAW.alpha(fade), 11.0, false));
                pruned_markers(&mut items, (255.0 * t).round() as u8);
            }
            Stage::Spline(t) => {
                if !arm {
                    items.push(self.polyline(&self.raw, RAW, 2.4));
                }
                spline(&mut items, t);
                if !arm {
                    pruned_markers(&mut items, 255);
                }
            }
            Stage::Hold => {}
        }
        if !matches!(stage, Stage::Grow { .. })
            && let Some(r) = &self.reference
        {
            items.push(r.clone());
        }
        items.extend(self.endpoints.iter().cloned());
        (items, at)
    }

    /// Tree `k`'s style as the still draws it (arms: their end-effector images): colour,
    /// edge width and node marker size (small trees only), in pixels.
    pub(super) fn tree_style(&self, k: usize) -> (Rgba, f32, Option<f32>) {
        let base = tree_color(self.planner);
        let color = if k == 0 { base } else { base.darker(0.55) };
        let nodes = (5.0 * self.u) as f32;
        (
            color,
            (1.6 * self.u) as f32,
            self.mark_nodes.then_some(nodes),
        )
    }

    /// Anytime planners: the best path so far, and Informed RRT*'s ellipse of its length.
    fn best_path(&self, rep: &Replayer, items: &mut Vec<Item>) {
        if self.planner.stopping() != Stopping::Anytime {
            return;
        }
        let Some((node, cost)) = rep.best else { return };
        let Some(t) = rep.trees.first() else { return };
        if node as usize >= t.nodes.len() {
            return;
        }
        let mut path = t.path_to(node as usize);
        if path.last() != Some(&self.goal) {
            path.push(self.goal.clone());
        }
        if self.informed {
            for e in ellipses(&self.start, &self.goal, cost) {
                items.push(Item::Polyline {
                    points: e,
                    color: ELLIPSE,
                    width_px: (1.5 * self.u) as f32,
                });
            }
        }
        items.push(self.polyline(&path, RAW, 2.4));
    }

    /// The latest iteration: its sample, the edges it added and the improved RRT's pull.
    fn latest(&self, rep: &Replayer, events: &[Event], items: &mut Vec<Item>) {
        let mut edges = Vec::new();
        let mut samples = Vec::new();
        for e in events {
            match e {
                Event::Sample(q) => samples.push(self.at(q)),
                Event::Add(tree, _, q) => {
                    let Some(t) = rep.trees.get(*tree as usize) else {
                        continue;
                    };
                    if let Some(i) = t.nodes.iter().rposition(|n| n == q) {
                        edges.push((self.at(&t.nodes[t.parents[i] as usize]), self.at(q)));
                    }
                }
                Event::Pull(near, v) => {
                    let Some(n) = rep.trees.first().and_then(|t| t.nodes.get(*near as usize))
                    else {
                        continue;
                    };
                    let tip: Vec<f64> = n.iter().zip(v).map(|(a, b)| a + b).collect();
                    items.push(Item::Segments {
                        segments: vec![(self.at(n), self.at(&tip))],
                        color: PULL,
                        width_px: (2.5 * self.u) as f32,
                    });
                    items.push(self.markers(vec![self.at(&tip)], PULL, 7.0, false));
                }
                _ => {}
            }
        }
        if !edges.is_empty() {
            items.push(Item::Segments {
                segments: edges,
                color: planner_color(self.planner),
                width_px: (3.0 * self.u) as f32,
            });
        }
        if !samples.is_empty() {
            items.push(Item::Markers {
                points: samples,
                color: SAMPLE,
                size_px: (9.0 * self.u) as f32,
                shape: MarkerShape::Square,
                outline: Some(Rgba::hex(0xffffff)),
            });
        }
    }
}
