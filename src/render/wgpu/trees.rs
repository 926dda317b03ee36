//! An animation's trees in persistent GPU buffers: one line-instance buffer per tree, slot
//! `j` the edge of node `j + 1` ([`crate::figure::animation::FrameTree::edge`]), made once
//! with room for the most nodes the tree holds in the animation. A frame writes only the
//! slots that changed since the frame the buffer holds (the nodes added, RRT*'s rewired
//! nodes; after pruning, or for a frame of another pass, all of them) and draws the
//! instances `[0, edges)` at the trees' place in the draw order; the rest of the frame is a
//! small per-frame batch. The changed slots' old and new edges are what the incremental
//! redraw's rectangle must cover (`incremental.rs`).

use glam::Vec4;

use super::WgpuRenderer;
use super::batch::{line_instance, line_style};
use super::instances::LineInstance;
use crate::figure::animation::{FrameTree, TreeChange, TreeFrame};

/// One tree's edge buffer.
pub(super) struct TreeBuffer {
    pub(super) buffer: wgpu::Buffer,
    /// Slots the buffer has room for.
    slots: usize,
    /// What the buffer holds, slot by slot.
    shadow: Vec<LineInstance>,
    /// The pass and frame whose tree the buffer holds (`TreeFrame::stream`, `seq`).
    key: (u64, u64),
    /// Half width and premultiplied colour of its edges.
    style: (f32, Vec4),
}

/// The edges of one frame's trees that changed since the frame the buffers held.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct TreeDraw {
    /// The pass and frame drawn (`TreeFrame::stream`, `seq`).
    pub key: (u64, u64),
    /// The pass and frame the buffers held before, when every tree was brought from it by
    /// its changed slots (`None`: some tree was written whole).
    pub base: Option<(u64, u64)>,
    /// Per tree: each changed slot's old edge (none when the slot is new) and new edge.
    pub changed: Vec<Vec<(Option<LineInstance>, LineInstance)>>,
}

/// The instances of a tree's edges in slots `range`.
fn edges(t: &FrameTree, style: (f32, Vec4), range: std::ops::Range<usize>) -> Vec<LineInstance> {
    range
        .map(|j| {
            let (p0, p1) = t.edge(j);
            line_instance(p0, p1, style.0, style.1)
        })
        .collect()
}

impl WgpuRenderer {
    /// Brings the tree buffers to the frame's trees, writing only the changed slots.
    pub(super) fn update_trees(&mut self, frame: &TreeFrame<'_>) -> TreeDraw {
        let key = (frame.stream, frame.seq);
        self.trees.truncate(frame.trees.len());
        let mut base = Some(None::<(u64, u64)>);
        let mut changed = Vec::with_capacity(frame.trees.len());
        for (k, t) in frame.trees.iter().enumerate() {
            let style = line_style(t.color, t.width_px);
            let n = t.edges();
            let slots = match (self.trees.get(k), frame.changes.get(k)) {
                (Some(b), Some(TreeChange::Slots(s)))
                    if b.key.0 == frame.stream
                        && (frame.since..frame.seq).contains(&b.key.1)
                        && b.style == style
                        && b.slots >= n =>
                {
                    Some((s, b.key))
                }
                _ => None,
            };
            let Some((slots, held)) = slots else {
                base = None;
                changed.push(Vec::new());
                self.write_tree(k, t, style, key);
                continue;
            };
            // Every tree must come from the same frame for the rectangle to be exact.
            base = base.and_then(|b| match b {
                None => Some(Some(held)),
                Some(h) if h == held => Some(Some(h)),
                Some(_) => None,
            });
            let b = &mut self.trees[k];
            let mut pairs = Vec::with_capacity(slots.len());
            let mut written = 0;
            let mut run: Option<(usize, usize)> = None;
            let queue = &self.queue;
            let flush = |b: &mut TreeBuffer, (lo, hi): (usize, usize)| {
                queue.write_buffer(
                    &b.buffer,
                    (lo * size_of::<LineInstance>()) as u64,
                    bytemuck::cast_slice(&b.shadow[lo..hi]),
                );
            };
            for &j in slots {
                let j = j as usize;
                if j >= n {
                    continue;
                }
                let (p0, p1) = t.edge(j);
                let new = line_instance(p0, p1, style.0, style.1);
                let old = b.shadow.get(j).copied();
                if j < b.shadow.len() {
                    b.shadow[j] = new;
                } else {
                    b.shadow.resize(j + 1, new);
                }
                written += 1;
                if self.tree_bounds {
                    pairs.push((old, new));
                }
                run = match run {
                    Some((lo, hi)) if hi == j => Some((lo, j + 1)),
                    Some(r) => {
                        flush(b, r);
                        Some((j, j + 1))
                    }
                    None => Some((j, j + 1)),
                };
            }
            if let Some(r) = run {
                flush(b, r);
            }
            b.shadow.truncate(n);
            b.key = key;
            self.stats.tree_edges_written += written;
            changed.push(pairs);
        }
        TreeDraw {
            key,
            base: base.flatten(),
            changed,
        }
    }

    /// Writes tree `k` whole into its buffer (made anew when it has too little room).
    fn write_tree(&mut self, k: usize, t: &FrameTree, style: (f32, Vec4), key: (u64, u64)) {
        let n = t.edges();
        let want = t.capacity.saturating_sub(1).max(n).max(1);
        let shadow = edges(t, style, 0..n);
        let fits = self.trees.get(k).is_some_and(|b| b.slots >= n);
        if !fits {
            let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("planfig tree edges"),
                size: (want * size_of::<LineInstance>()) as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let b = TreeBuffer {
                buffer,
                slots: want,
                shadow: Vec::new(),
                key,
                style,
            };
            if k < self.trees.len() {
                self.trees[k] = b;
            } else {
                self.trees.push(b);
            }
        }
        let b = &mut self.trees[k];
        if n > 0 {
            self.queue
                .write_buffer(&b.buffer, 0, bytemuck::cast_slice(&shadow));
        }
        b.shadow = shadow;
        b.key = key;
        b.style = style;
        self.stats.tree_edges_written += n as u64;
    }
}
