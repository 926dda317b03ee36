//! Drawing a frame over the one before (an animation): when a figure differs from the last
//! one drawn on the same targets only in some lines and markers, only the pixel rectangle
//! those cover is cleared and drawn again (every draw of the frame, scissored to it); the
//! colour and depth targets keep the rest. Each pixel inside the rectangle gets what a full
//! redraw gives it (the same draws in the same order); a pixel outside it is touched by the
//! same instances, at the same places in the same draws, in both frames, so it keeps its
//! value. An animation frame's trees are drawn from persistent buffers (`trees.rs`): their
//! instances are the same in both frames but in the slots the frame rewrote, whose old and
//! new edges the rectangle covers (slots past the old frame's edge count are new; a tree
//! written whole, or buffers that held another frame than the one drawn, redraw the
//! whole frame). Anything else that changed (the camera, the size, a solid, a raster)
//! redraws the whole frame.

use glam::{Mat4, Vec3, Vec4};

use super::batch::{Batch, DrawKind};
use super::frame::Globals;
use super::instances::{LineInstance, MarkerInstance};
use super::pipelines::{COLOR_FORMAT, DEPTH_FORMAT};
use super::trees::TreeDraw;

/// Pixels added around every changed instance's quad (rounding, multisample positions).
pub(super) const MARGIN: f32 = 2.0;

/// What the targets hold: the last frame drawn on them.
#[derive(Debug, Clone)]
pub(super) struct Drawn {
    /// Its uniform block (camera, size, light).
    pub globals: Globals,
    /// Whether it was multisampled.
    pub multisample: bool,
    /// Whether it had a depth buffer (3D).
    pub depth: bool,
    /// Its plot-area scissor.
    pub scissor: Option<[u32; 4]>,
    /// Whether it was drawn in two layers (`layered.rs`): single-sampled lines and
    /// markers over the solids, drawn apart.
    pub layered: bool,
    /// Its instances and draws.
    pub batch: Batch,
    /// An animation frame's trees (drawn from the persistent tree buffers, `trees.rs`):
    /// which frame they are and the edges that changed since the frame held before.
    pub trees: Option<TreeDraw>,
}

/// A pixel rectangle `[x0, x1) × [y0, y1)` being grown.
struct Bounds {
    lo: [f32; 2],
    hi: [f32; 2],
    /// Pixels added around each quad.
    margin: f32,
}

impl Bounds {
    /// Adds screen point `p` grown by `ext` pixels; false when `p` is not in front of the
    /// camera (its quad cannot be bounded).
    fn add(&mut self, clip: &Mat4, viewport: [f32; 2], p: Vec3, ext: f32) -> bool {
        let c: Vec4 = *clip * p.extend(1.0);
        if c.w <= 1e-6 || !c.is_finite() {
            return false;
        }
        let n = c.truncate() / c.w;
        let x = (n.x + 1.0) * 0.5 * viewport[0];
        let y = (1.0 - n.y) * 0.5 * viewport[1];
        let e = ext + self.margin;
        self.lo = [self.lo[0].min(x - e), self.lo[1].min(y - e)];
        self.hi = [self.hi[0].max(x + e), self.hi[1].max(y + e)];
        true
    }

    /// Adds what a line draws (`lines.wgsl`). Its quad's corners lie up to √2 ×
    /// (`half_width` + 1) from an end point, but the fragment shader keeps only the pixels
    /// whose centre is within `half_width` + 0.5 of the segment (round caps): the ends'
    /// boxes grown by `half_width` + 1 hold them all.
    fn line(&mut self, g: &Globals, l: &LineInstance) -> bool {
        let v = g.viewport.to_array();
        let ext = l.half_width + 1.0;
        self.add(&g.clip, v, l.p0, ext) && self.add(&g.clip, v, l.p1, ext)
    }

    fn marker(&mut self, g: &Globals, m: &MarkerInstance) -> bool {
        self.add(
            &g.clip,
            g.viewport.to_array(),
            m.pos,
            m.radius + m.outline_half + 1.0,
        )
    }
}

/// Adds the quads of the instances that differ between `old` and `new` (one draw's
/// instances, compared place by place) to `bounds`; false when one cannot be bounded.
fn diff<T: PartialEq>(
    old: &[T],
    new: &[T],
    bounds: &mut Bounds,
    add: &mut dyn FnMut(&mut Bounds, &T) -> bool,
) -> bool {
    for k in 0..old.len().max(new.len()) {
        let (a, b) = (old.get(k), new.get(k));
        if a == b {
            continue;
        }
        if !a.is_none_or(|a| add(bounds, a)) || !b.is_none_or(|b| add(bounds, b)) {
            return false;
        }
    }
    true
}

/// The scissor rectangle `[x, y, w, h]` of `new` to draw over `old`: `Some` of a part of
/// the plot area (possibly one pixel when nothing changed), `None` when the whole frame
/// must be drawn. `margin` is [`MARGIN`] but in the tests' control.
pub(super) fn dirty_rect(old: &Drawn, new: &Drawn, margin: f32) -> Option<[u32; 4]> {
    let [sx, sy, sw, sh] = new.scissor?;
    if old.globals != new.globals
        || old.multisample != new.multisample
        || old.depth != new.depth
        || old.scissor != new.scissor
        || old.layered != new.layered
        || old.batch.draws.len() != new.batch.draws.len()
    {
        return None;
    }
    let (a, b) = (&old.batch, &new.batch);
    // Only lines and markers may differ; everything else must be exactly the same.
    if a.shapes != b.shapes
        || a.meshes != b.meshes
        || a.solid_vertices != b.solid_vertices
        || a.capsules != b.capsules
        || a.images != b.images
        || a.rasters != b.rasters
    {
        return None;
    }
    // Trees drawn from their buffers: the buffers changed from the trees `old` shows to
    // those of `new` in the slots listed, and nowhere else.
    if let Some(t) = &new.trees
        && (t.base.is_none() || old.trees.as_ref().map(|o| o.key) != t.base)
    {
        return None;
    }
    let g = &new.globals;
    let mut bounds = Bounds {
        lo: [f32::INFINITY; 2],
        hi: [f32::NEG_INFINITY; 2],
        margin,
    };
    for (da, db) in a.draws.iter().zip(&b.draws) {
        if da.kind != db.kind {
            return None;
        }
        let range = |r: &std::ops::Range<u32>| r.start as usize..r.end as usize;
        let ok = match db.kind {
            DrawKind::Lines => diff(
                &a.lines[range(&da.instances)],
                &b.lines[range(&db.instances)],
                &mut bounds,
                &mut |bo, l| bo.line(g, l),
            ),
            DrawKind::Markers => diff(
                &a.markers[range(&da.instances)],
                &b.markers[range(&db.instances)],
                &mut bounds,
                &mut |bo, m| bo.marker(g, m),
            ),
            DrawKind::Tree(k) => new.trees.as_ref().is_some_and(|t| {
                t.changed.get(k).is_some_and(|pairs| {
                    pairs.iter().all(|(o, n)| {
                        o.as_ref().is_none_or(|o| bounds.line(g, o)) && bounds.line(g, n)
                    })
                })
            }),
            _ => da.instances == db.instances,
        };
        if !ok {
            return None;
        }
    }
    // Clamp to the plot area; an unchanged frame still draws one pixel. The rectangle
    // starts at the plot area's top left corner: lavapipe's multisampled rasteriser leaks
    // partial coverage one column past a scissor's left edge and one row past its top edge
    // (see `frame::clear_outside_plot_area`), which would draw those pixels a second time;
    // outside the plot area they are cleared. (`bounds.lo` would be the tight corner.)
    let clamp = |v: f32, lo: u32, hi: u32| (v.max(lo as f32).min(hi as f32)) as u32;
    // Drawn in layers, the lines are single-sampled and the rectangle can be tight.
    let (x0, y0) = if new.layered {
        (
            clamp(bounds.lo[0].floor(), sx, sx + sw),
            clamp(bounds.lo[1].floor(), sy, sy + sh),
        )
    } else {
        (sx, sy)
    };
    let x1 = clamp(bounds.hi[0].ceil(), sx, sx + sw);
    let y1 = clamp(bounds.hi[1].ceil(), sy, sy + sh);
    if bounds.lo[0] < bounds.hi[0] && x1 > x0 && y1 > y0 {
        Some([x0, y0, x1 - x0, y1 - y0])
    } else {
        Some([sx, sy, 1, 1])
    }
}

/// The part of the plot-area `scissor` (`[x, y, w, h]`) that the quads of `lines` and
/// `markers` can touch (at least one pixel), each quad grown by [`MARGIN`]; `None` when
/// one cannot be bounded (a point behind the camera or not finite).
pub(super) fn quads_rect<'a>(
    g: &Globals,
    lines: impl IntoIterator<Item = &'a LineInstance>,
    markers: impl IntoIterator<Item = &'a MarkerInstance>,
    [sx, sy, sw, sh]: [u32; 4],
) -> Option<[u32; 4]> {
    let mut bounds = Bounds {
        lo: [f32::INFINITY; 2],
        hi: [f32::NEG_INFINITY; 2],
        margin: MARGIN,
    };
    if !lines.into_iter().all(|l| bounds.line(g, l)) {
        return None;
    }
    if !markers.into_iter().all(|m| bounds.marker(g, m)) {
        return None;
    }
    let clamp = |v: f32, lo: u32, hi: u32| (v.max(lo as f32).min(hi as f32)) as u32;
    let (x0, y0) = (
        clamp(bounds.lo[0].floor(), sx, sx + sw),
        clamp(bounds.lo[1].floor(), sy, sy + sh),
    );
    let x1 = clamp(bounds.hi[0].ceil(), sx, sx + sw);
    let y1 = clamp(bounds.hi[1].ceil(), sy, sy + sh);
    Some(if x1 > x0 && y1 > y0 {
        [x0, y0, x1 - x0, y1 - y0]
    } else {
        [sx, sy, 1, 1]
    })
}

/// The pipelines that clear the scissor rectangle (colour transparent, depth 1, as the
/// render pass's clear does): `[without a depth buffer, with one]`, for `samples`-fold
/// MSAA.
pub(super) fn clear_pipelines(device: &wgpu::Device, samples: u32) -> [wgpu::RenderPipeline; 2] {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("planfig clear"),
        source: wgpu::ShaderSource::Wgsl(
            "@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
                 let p = array<vec2<f32>, 3>(vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
                 return vec4<f32>(p[i], 1.0, 1.0);
             }
             @fragment fn fs() -> @location(0) vec4<f32> { return vec4<f32>(0.0); }"
                .into(),
        ),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("planfig clear"),
        bind_group_layouts: &[],
        immediate_size: 0,
    });
    let make = |depth: bool| {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("planfig clear"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: depth.then(|| wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: samples,
                mask: !0,
                alpha_to_coverage_enabled: false,
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    };
    [make(false), make(true)]
}
