//! An animation frame as the renderers take it: a small figure (everything but the trees)
//! and the trees as a typed state, with the edges that changed since the frame before.
//!
//! Node `i` of a tree (event order; pruning renumbers) has the edge `parent(i) → i` in edge
//! slot `i − 1`. Between two frames a tree changes only in the slots of the nodes added
//! (appended at the end) and rewired (RRT*); pruning renumbers the tree and changes it
//! whole. A renderer that keeps the trees between frames (wgpu's persistent edge buffers)
//! writes only those slots and draws the first `edges()` of them; one that does not
//! (plotters) materializes the trees as items exactly as the still draws them
//! ([`Frame::to_figure`]).

use std::sync::atomic::{AtomicU64, Ordering};

use super::{Animation, FrameInfo, Stage};
use crate::figure::model::{Figure, Item, MarkerShape, P3, Rgba};
use crate::planner::Event;
use crate::planner::events::Replayer;

/// One tree of a frame as the still draws it: an edge from each node's parent to it, and
/// for small trees a marker on every node.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameTree {
    /// Each node's figure point (an arm's: its end effector's).
    pub points: Vec<P3>,
    /// Each node's parent (the root's is 0).
    pub parents: Vec<u32>,
    /// Colour of edges and node markers.
    pub color: Rgba,
    /// Edge width in pixels.
    pub width_px: f32,
    /// Size of the node markers in pixels, for trees drawn with them.
    pub node_px: Option<f32>,
    /// The most nodes the tree holds during the animation (its edge slots: one fewer).
    pub capacity: usize,
}

impl FrameTree {
    /// Edges: one per node but the root.
    pub fn edges(&self) -> usize {
        self.points.len().saturating_sub(1)
    }

    /// The edge in slot `j`: from node `j + 1`'s parent to it.
    pub fn edge(&self, j: usize) -> (P3, P3) {
        let i = j + 1;
        (self.points[self.parents[i] as usize], self.points[i])
    }

    /// The node markers, for trees drawn with them.
    pub fn node_markers(&self) -> Option<Item> {
        self.node_px.map(|size_px| Item::Markers {
            points: self.points.clone(),
            color: self.color,
            size_px,
            shape: MarkerShape::Circle,
            outline: None,
        })
    }

    /// Appends the tree's items (its edges, then its node markers if any).
    pub fn push_items(&self, items: &mut Vec<Item>) {
        items.push(Item::Segments {
            segments: (0..self.edges()).map(|j| self.edge(j)).collect(),
            color: self.color,
            width_px: self.width_px,
        });
        items.extend(self.node_markers());
    }
}

/// What changed in one tree since the frame before.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TreeChange {
    /// The edges in these slots (increasing, each once); none when the tree stayed the same.
    Slots(Vec<u32>),
    /// Everything (the first frame, pruning).
    All,
}

impl TreeChange {
    /// Whether nothing changed.
    pub fn is_empty(&self) -> bool {
        matches!(self, TreeChange::Slots(s) if s.is_empty())
    }
}

/// The trees of a frame and where they are drawn.
#[derive(Debug, Clone, Copy)]
pub struct TreeFrame<'a> {
    /// The index in the frame's items before which the trees' items are drawn.
    pub at: usize,
    /// The trees (none in the held still, whose items hold its trees).
    pub trees: &'a [FrameTree],
    /// What changed in each tree since the frame `since` (and every frame between).
    pub changes: &'a [TreeChange],
    /// The animation pass the frame belongs to (unique per [`Animation::tree_frames`] call).
    pub stream: u64,
    /// The frame's index in its pass.
    pub seq: u64,
    /// The trees are the same in every frame of this pass from `since` to `seq − 1`:
    /// `changes` turn any of those frames' trees into these.
    pub since: u64,
}

/// One frame: the small figure, its trees and what is known about it.
#[derive(Debug, Clone)]
pub struct Frame<'a> {
    /// The frame without its trees' items.
    pub figure: Figure,
    /// The trees.
    pub trees: TreeFrame<'a>,
    /// Stage, node count, pruning.
    pub info: FrameInfo,
}

impl Frame<'_> {
    /// The whole frame as one figure: the trees' items put in at [`TreeFrame::at`].
    pub fn to_figure(&self) -> Figure {
        let mut fig = self.figure.clone();
        if self.trees.trees.is_empty() {
            return fig;
        }
        let tail = fig.items.split_off(self.trees.at.min(fig.items.len()));
        for t in self.trees.trees {
            t.push_items(&mut fig.items);
        }
        fig.items.extend(tail);
        fig
    }

    /// Whether the frame is the same picture as `prev` (drawn by the same pass just before,
    /// or with only unchanged frames between).
    pub fn same_as(&self, prev: &Figure, prev_trees: usize) -> bool {
        self.figure == *prev
            && self.trees.trees.len() == prev_trees
            && self.trees.changes.iter().all(TreeChange::is_empty)
    }
}

/// Passes over an animation's frames so far, for [`TreeFrame::stream`].
static STREAMS: AtomicU64 = AtomicU64::new(0);

/// The frames of an animation, one after the other ([`Animation::tree_frames`]); each
/// borrows the trees it is given until the next is asked for.
#[derive(Debug)]
pub struct Frames<'a> {
    anim: &'a Animation,
    replayer: Replayer,
    trees: Vec<FrameTree>,
    changes: Vec<TreeChange>,
    next: usize,
    hold_at: usize,
    stream: u64,
    /// The last frame whose trees changed.
    changed_at: u64,
    /// Whether the last frame was given the trees (the held still is not).
    gave_trees: bool,
}

impl Animation {
    /// The frames in order as small figures and tree states ([`Frame`]);
    /// [`Animation::frames`] materializes them.
    pub fn tree_frames(&self) -> Frames<'_> {
        let replayer = Replayer::new(&self.roots);
        let mut capacity = vec![1usize; self.roots.len()];
        for e in &self.log.events {
            if let Event::Add(t, _, _) = e
                && let Some(c) = capacity.get_mut(*t as usize)
            {
                *c += 1;
            }
        }
        let trees = replayer
            .trees
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let (color, width_px, node_px) = self.parts.tree_style(k);
                FrameTree {
                    points: t.nodes.iter().map(|q| self.parts.at(q)).collect(),
                    parents: t.parents.clone(),
                    color,
                    width_px,
                    node_px,
                    capacity: capacity[k],
                }
            })
            .collect();
        Frames {
            anim: self,
            replayer,
            changes: vec![TreeChange::All; self.roots.len()],
            trees,
            next: 0,
            hold_at: self
                .stages
                .iter()
                .position(|s| *s == Stage::Hold)
                .unwrap_or(self.stages.len()),
            stream: STREAMS.fetch_add(1, Ordering::Relaxed),
            changed_at: 0,
            gave_trees: false,
        }
    }
}

impl Frames<'_> {
    /// The next frame, or `None` after the last.
    pub fn next_frame(&mut self) -> Option<Frame<'_>> {
        let anim = self.anim;
        let k = self.next;
        let &stage = anim.stages.get(k)?;
        self.next += 1;
        if self.gave_trees {
            for c in &mut self.changes {
                *c = TreeChange::Slots(Vec::new());
            }
        }
        let target = match stage {
            Stage::Grow { events, .. } => events,
            _ => anim.log.events.len(),
        };
        let mut pruned = false;
        while self.replayer.applied() < target {
            let e = &anim.log.events[self.replayer.applied()];
            pruned |= matches!(e, Event::Prune(_));
            // A log that does not replay stops growing where it breaks (saved results are
            // verified before they get here).
            if self.replayer.apply(e).is_err() {
                break;
            }
            self.follow(e);
        }
        for c in &mut self.changes {
            if let TreeChange::Slots(s) = c {
                s.sort_unstable();
                s.dedup();
            }
        }
        let info = FrameInfo {
            stage,
            nodes: self.trees.iter().map(|t| t.points.len()).sum(),
            pruned,
        };
        let since = self.changed_at;
        if stage == Stage::Hold {
            // The still's own items hold its trees; the changes wait for a frame with trees.
            self.gave_trees = false;
            return Some(Frame {
                figure: anim.still.clone(),
                trees: TreeFrame {
                    at: 0,
                    trees: &[],
                    changes: &[],
                    stream: self.stream,
                    seq: k as u64,
                    since,
                },
                info,
            });
        }
        self.gave_trees = true;
        if self.changes.iter().any(|c| !c.is_empty()) {
            self.changed_at = k as u64;
        }
        let mut figure = anim.template();
        if let Some(v) = anim.orbit_view(k, self.hold_at) {
            figure.view = v;
        }
        let (items, at) = anim
            .parts
            .items(stage, &self.replayer, &anim.log, &figure.view);
        figure.items = items;
        Some(Frame {
            figure,
            trees: TreeFrame {
                at,
                trees: &self.trees,
                changes: &self.changes,
                stream: self.stream,
                seq: k as u64,
                since,
            },
            info,
        })
    }

    /// Brings the frame trees up to the replayer after it applied `e`.
    fn follow(&mut self, e: &Event) {
        let parts = &self.anim.parts;
        let mark = |c: &mut TreeChange, slot: usize| {
            if let TreeChange::Slots(s) = c {
                s.push(slot as u32);
            }
        };
        match e {
            Event::Add(t, parent, q) => {
                let t = *t as usize;
                let tree = &mut self.trees[t];
                tree.points.push(parts.at(q));
                tree.parents.push(*parent);
                mark(&mut self.changes[t], tree.points.len() - 2);
            }
            Event::Rewire(node, parent) => {
                self.trees[0].parents[*node as usize] = *parent;
                mark(&mut self.changes[0], *node as usize - 1);
            }
            Event::Prune(_) => {
                let r = &self.replayer.trees[0];
                let tree = &mut self.trees[0];
                tree.points = r.nodes.iter().map(|q| parts.at(q)).collect();
                tree.parents = r.parents.clone();
                self.changes[0] = TreeChange::All;
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::animation::{AnimationOptions, animation};
    use crate::planner::Builtin;

    /// A renderer that keeps the trees: applying each frame's changed slots to the edges kept
    /// from the frame before gives the frame's edges. Control: keeping only the appended
    /// slots (RRT*'s rewires ignored) does not.
    #[test]
    fn changed_slots_carry_the_edges_from_frame_to_frame() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/paper-2d.toml");
        let scene = crate::scene::Scene::load(&path).expect("scene");
        let mut appended_only_differs = 0;
        for planner in [
            Builtin::RrtStar,
            Builtin::InformedRrtStar,
            Builtin::RrtConnect,
        ] {
            let r = crate::experiment::replay(&scene, planner.id(), 0, scene.experiment.seed);
            let anim = animation(&scene, &r, None, &AnimationOptions::report());
            let mut kept: Vec<Vec<(P3, P3)>> = Vec::new();
            let mut appended: Vec<Vec<(P3, P3)>> = Vec::new();
            let mut frames = anim.tree_frames();
            let mut with_trees = 0;
            while let Some(f) = frames.next_frame() {
                let t = &f.trees;
                if t.trees.is_empty() {
                    continue;
                }
                with_trees += 1;
                kept.resize(t.trees.len(), Vec::new());
                appended.resize(t.trees.len(), Vec::new());
                for (k, tree) in t.trees.iter().enumerate() {
                    let all: Vec<(P3, P3)> = (0..tree.edges()).map(|j| tree.edge(j)).collect();
                    match &t.changes[k] {
                        TreeChange::All => {
                            kept[k] = all.clone();
                            appended[k] = all.clone();
                        }
                        TreeChange::Slots(slots) => {
                            for &j in slots {
                                let j = j as usize;
                                let e = tree.edge(j);
                                if j < kept[k].len() {
                                    kept[k][j] = e;
                                } else {
                                    assert_eq!(j, kept[k].len(), "slots are appended in order");
                                    kept[k].push(e);
                                    appended[k].push(e);
                                }
                            }
                        }
                    }
                    assert_eq!(kept[k], all, "{planner:?}: frame {}", t.seq);
                    appended_only_differs += usize::from(appended[k] != all);
                }
            }
            assert!(
                with_trees > 10,
                "{planner:?}: {with_trees} frames with trees"
            );
        }
        assert!(
            appended_only_differs > 0,
            "control: ignoring the rewired slots went unnoticed"
        );
    }
}
