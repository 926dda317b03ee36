//! Animations of a figure run: the planner's event log replayed frame by frame over the
//! still figure's chrome, ending on the still figure itself.
//!
//! Frames, in order ([`timeline::stages`]): the map with start and goal; the trees growing,
//! the iterations spread over the growth frames, each frame drawing its latest sample, the
//! extension it made (the edges added in that iteration) and, for the improved RRT, the
//! goal pull; anytime planners' best path as it improves and Informed RRT*'s ellipse; the
//! raw path drawing itself; the nodes that pruning removes dropping away; the B-spline
//! drawing itself (arms: the arm moving along it); the still figure, held. 3D views orbit
//! toward the still's camera. Title, subtitle and legend are the still figure's throughout.

mod curves;
mod frame;
mod items;
pub mod timeline;

pub use self::frame::{Frame, FrameTree, Frames, TreeChange, TreeFrame};
use self::items::Parts;
pub use self::timeline::{MAX_FRAMES, MIN_FRAMES, Stage};
use super::build::FigureOptions;
use super::id::{FigureId, FigureKind};
use super::model::{Figure, View, perspective_view};
use crate::experiment::{Reference, Replay};
use crate::planner::EventLog;
use crate::planner::events::ReplayTree;
use crate::scene::Scene;

/// How an animation is timed and sized.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationOptions {
    /// Frame size and scale.
    pub figure: FigureOptions,
    /// Frames per second.
    pub fps: f64,
    /// Length in seconds.
    pub duration_s: f64,
}

impl Default for AnimationOptions {
    /// 800 × 600, 25 frames per second, 12 s.
    fn default() -> Self {
        AnimationOptions {
            figure: FigureOptions {
                width: 800,
                height: 600,
                scale: 1.0,
                font_px: None,
            },
            fps: 25.0,
            duration_s: 12.0,
        }
    }
}

impl AnimationOptions {
    /// What `planfig figures` and `planfig report` draw for every figure run: 400 × 300,
    /// 8 frames per second, 3 s (24 frames), so that `make figures` keeps its time budget.
    pub fn report() -> AnimationOptions {
        AnimationOptions {
            figure: FigureOptions {
                width: 400,
                height: 300,
                scale: 1.0,
                font_px: None,
            },
            fps: 8.0,
            duration_s: 3.0,
        }
    }

    /// Frames of the animation: `round(fps × duration)`.
    pub fn frames(&self) -> usize {
        (self.fps * self.duration_s).round() as usize
    }

    /// A message when the options give fewer than [`MIN_FRAMES`] or more than
    /// [`MAX_FRAMES`] frames, or are not finite and positive.
    pub fn check(&self) -> Result<(), String> {
        if !(self.fps > 0.0 && self.fps <= 100.0) {
            return Err(format!("--fps must be in (0, 100], got {}", self.fps));
        }
        if !(self.duration_s > 0.0 && self.duration_s.is_finite()) {
            return Err(format!(
                "--duration must be a positive number of seconds, got {}",
                self.duration_s
            ));
        }
        let n = self.frames();
        if !(MIN_FRAMES..=MAX_FRAMES).contains(&n) {
            return Err(format!(
                "--fps × --duration gives {n} frames; an animation has {MIN_FRAMES} to {MAX_FRAMES}"
            ));
        }
        Ok(())
    }
}

/// Degrees the 3D camera turns before the still figure is held, ending at its azimuth
/// (15: each step below costs about 200 KB in a dense 800 × 600 animation, and ten of them
/// took the densest shipped scenes past the 4 MB limit).
pub const ORBIT_DEG: f64 = 15.0;
/// The camera turns in steps of this many degrees: every step redraws the whole frame, so
/// the steps bound an animation's size (5 of them).
pub const ORBIT_STEP_DEG: f64 = 3.0;

/// What is known about one frame besides its picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameInfo {
    /// Its stage.
    pub stage: Stage,
    /// Tree nodes drawn (all trees).
    pub nodes: usize,
    /// Whether the planner pruned its tree since the previous frame.
    pub pruned: bool,
}

/// The animation of one planner's figure run on one scene.
#[derive(Debug, Clone)]
pub struct Animation {
    /// Which figure it animates (`<scene>-<planner>`).
    pub id: FigureId,
    /// The still figure: the last frames are exactly this.
    pub still: Figure,
    /// Frames per second.
    pub fps: f64,
    stages: Vec<Stage>,
    parts: Parts,
    log: EventLog,
    roots: Vec<Vec<f64>>,
    scene: Scene,
}

/// The animation of a replayed figure run; its event log, or one rebuilt from the recorded
/// trees when the run has none (results written before event logs).
pub fn animation(
    scene: &Scene,
    replay: &Replay,
    reference: Option<&Reference>,
    opts: &AnimationOptions,
) -> Animation {
    let still = if scene.robot.is_some() {
        super::arm::arm_planner_figure(scene, replay, &opts.figure)
    } else {
        super::build::planner_figure(scene, replay, reference, &opts.figure)
    };
    let trees: Vec<ReplayTree> = replay
        .trees
        .iter()
        .map(|t| ReplayTree {
            nodes: t.nodes.clone(),
            parents: t.parents.clone(),
        })
        .collect();
    let log = replay
        .events
        .clone()
        .unwrap_or_else(|| EventLog::synthesized(&trees));
    let roots = trees.iter().map(|t| t.nodes[0].clone()).collect();
    let stages = timeline::stages(opts.frames(), &log, replay.record.path.is_some());
    Animation {
        id: FigureId {
            scene: scene.name.clone(),
            kind: FigureKind::Planner(replay.record.planner),
        },
        parts: Parts::new(scene, replay, reference, &still, &opts.figure),
        still,
        fps: opts.fps,
        stages,
        log,
        roots,
        scene: scene.clone(),
    }
}

impl Animation {
    /// Number of frames.
    pub fn len(&self) -> usize {
        self.stages.len()
    }

    /// Whether there are no frames (never: at least [`MIN_FRAMES`]).
    pub fn is_empty(&self) -> bool {
        self.stages.is_empty()
    }

    /// The stages of the frames.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// Every frame in order as one figure, with what it shows ([`Animation::tree_frames`]
    /// with the trees' items put in).
    pub fn frames(&self) -> impl Iterator<Item = (Figure, FrameInfo)> + '_ {
        let mut frames = self.tree_frames();
        std::iter::from_fn(move || frames.next_frame().map(|f| (f.to_figure(), f.info)))
    }

    /// The still figure's chrome: the still without its items.
    pub fn chrome(&self) -> Figure {
        self.template()
    }

    /// The still figure without its items.
    fn template(&self) -> Figure {
        let s = &self.still;
        Figure {
            name: s.name.clone(),
            title: s.title.clone(),
            subtitle: s.subtitle.clone(),
            width: s.width,
            height: s.height,
            scale: s.scale,
            view: s.view.clone(),
            items: Vec::new(),
            legend: s.legend.clone(),
            axis_labels: s.axis_labels.clone(),
            legend_area: s.legend_area,
            font_px: s.font_px,
        }
    }

    /// The 3D view of frame `k`: the still's camera turned back by a share of
    /// [`ORBIT_DEG`] that falls to 0 at the first held frame, in whole
    /// [`ORBIT_STEP_DEG`] steps.
    fn orbit_view(&self, k: usize, hold_at: usize) -> Option<View> {
        let View::Perspective { bounds, area, .. } = &self.still.view else {
            return None;
        };
        let f = &self.scene.figure;
        let rest = 1.0 - k as f64 / hold_at.max(1) as f64;
        let turn = (ORBIT_DEG * rest / ORBIT_STEP_DEG).ceil() * ORBIT_STEP_DEG;
        Some(perspective_view(
            *bounds,
            f.azimuth - turn,
            f.elevation,
            f.distance,
            *area,
        ))
    }
}
