//! 3D frames in two layers. A 3D frame draws its solids (spheres, boxes, cylinders,
//! capsules) first and its lines and markers after them (`capsule::order_3d`); the lines
//! and markers only test the depth buffer. So the solids are drawn once per camera
//! position (and whenever they change), multisampled and resolved into the `base` texture,
//! their depth resolved to one sample (`depth_resolve.rs`) only inside the rectangle the
//! lines and markers can touch (the whole plot area once a later frame needs more); every
//! frame then copies `base` into the target and draws its lines and markers over it,
//! single-sampled (they anti-alias their edges analytically), hidden behind the solids by
//! that depth buffer.
//! An animation's next frame copies and draws only the tight rectangle its changed lines
//! and markers cover (`incremental.rs`): a single-sampled pass leaks nothing past its
//! scissor. Multisampling, its clears and its resolve are what cost most on a software
//! adapter (lavapipe); here they are paid once per camera position.

use super::WgpuRenderer;
use super::batch::{Batch, Draw, DrawKind};
use super::frame::Globals;
use super::incremental::{Drawn, dirty_rect, quads_rect};
use super::instances::{CapsuleInstance, MeshInstance};
use super::mesh::MeshVertex;
use super::targets::Targets;

/// Whether a draw is a line or marker draw (the layer drawn every frame).
fn overlay(kind: DrawKind) -> bool {
    matches!(
        kind,
        DrawKind::Lines | DrawKind::Markers | DrawKind::Tree(_)
    )
}

/// The index of the first line or marker draw of a 3D batch when every draw before it is a
/// solid and every draw from it on a line or marker draw (`None`: drawn in one pass).
pub(super) fn split(batch: &Batch) -> Option<usize> {
    let k = batch
        .draws
        .iter()
        .position(|d| overlay(d.kind))
        .unwrap_or(batch.draws.len());
    let solid = |d: &Draw| {
        matches!(
            d.kind,
            DrawKind::Spheres(_)
                | DrawKind::Cuboids
                | DrawKind::Solid { .. }
                | DrawKind::Capsules { .. }
        )
    };
    (batch.draws[..k].iter().all(solid) && batch.draws[k..].iter().all(|d| overlay(d.kind)))
        .then_some(k)
}

/// What the `base` layer was drawn from: camera, plot area and the solids' draws and
/// instances.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BaseKey {
    globals: Globals,
    scissor: Option<[u32; 4]>,
    multisample: bool,
    draws: Vec<Draw>,
    meshes: Vec<MeshInstance>,
    solid_vertices: Vec<MeshVertex>,
    capsules: Vec<CapsuleInstance>,
}

impl BaseKey {
    fn of(drawn: &Drawn, split: usize) -> BaseKey {
        let b = &drawn.batch;
        BaseKey {
            globals: drawn.globals,
            scissor: drawn.scissor,
            multisample: drawn.multisample,
            draws: b.draws[..split].to_vec(),
            meshes: b.meshes.clone(),
            solid_vertices: b.solid_vertices.clone(),
            capsules: b.capsules.clone(),
        }
    }
}

/// A colour attachment of `view`, cleared to transparent or loaded.
fn color<'a>(
    view: &'a wgpu::TextureView,
    resolve_target: Option<&'a wgpu::TextureView>,
    clear: bool,
) -> Option<wgpu::RenderPassColorAttachment<'a>> {
    Some(wgpu::RenderPassColorAttachment {
        view,
        depth_slice: None,
        resolve_target,
        ops: wgpu::Operations {
            load: if clear {
                wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)
            } else {
                wgpu::LoadOp::Load
            },
            store: wgpu::StoreOp::Store,
        },
    })
}

/// A depth attachment of `view`, cleared to 1 or loaded.
fn depth(view: &wgpu::TextureView, clear: bool) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: if clear {
                wgpu::LoadOp::Clear(1.0)
            } else {
                wgpu::LoadOp::Load
            },
            store: wgpu::StoreOp::Store,
        }),
        stencil_ops: None,
    }
}

fn pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    color: Option<wgpu::RenderPassColorAttachment<'_>>,
    depth: wgpu::RenderPassDepthStencilAttachment<'_>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("planfig layer"),
        color_attachments: &[color],
        depth_stencil_attachment: Some(depth),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Copies the rectangle `[x, y, w, h]` of `from` into the same place of `to`.
fn copy_rect(
    encoder: &mut wgpu::CommandEncoder,
    from: &wgpu::Texture,
    to: &wgpu::Texture,
    [x, y, w, h]: [u32; 4],
) {
    let at = |texture| wgpu::TexelCopyTextureInfo {
        texture,
        mip_level: 0,
        origin: wgpu::Origin3d { x, y, z: 0 },
        aspect: wgpu::TextureAspect::All,
    };
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    encoder.copy_texture_to_texture(at(from), at(to), size);
}

/// Whether rectangle `inner` lies inside `outer` (both `[x, y, w, h]`).
fn contains(outer: [u32; 4], inner: [u32; 4]) -> bool {
    let [ox, oy, ow, oh] = outer;
    let [x, y, w, h] = inner;
    x >= ox && y >= oy && x + w <= ox + ow && y + h <= oy + oh
}

/// The part of the plot-area `scissor` that the lines and markers of `drawn` (its draws
/// from `split` on) can touch: their quads' bounds, or the whole scissor when they cannot
/// be bounded (an animation's trees, a point behind the camera).
fn overlay_rect(drawn: &Drawn, split: usize, scissor: [u32; 4]) -> [u32; 4] {
    let b = &drawn.batch;
    let draws = &b.draws[split..];
    if draws
        .iter()
        .any(|d| !matches!(d.kind, DrawKind::Lines | DrawKind::Markers))
    {
        return scissor;
    }
    let of = |kind: DrawKind| {
        draws
            .iter()
            .filter(move |d| d.kind == kind)
            .map(|d| d.instances.start as usize..d.instances.end as usize)
    };
    let lines = of(DrawKind::Lines).flat_map(|r| &b.lines[r]);
    let markers = of(DrawKind::Markers).flat_map(|r| &b.markers[r]);
    quads_rect(&drawn.globals, lines, markers, scissor).unwrap_or(scissor)
}

impl WgpuRenderer {
    /// Records and submits a 3D frame in two layers (the module docs): `drawn.batch.draws`
    /// before `split` are the solids, from it on the lines and markers.
    pub(super) fn encode_layered(&mut self, drawn: Drawn, split: usize) {
        let key = BaseKey::of(&drawn, split);
        let (incremental, margin) = (self.incremental, self.dirty_margin);
        // Multisampled solids go into targets that end at the plot area's far edges.
        let multisample = drawn.multisample && self.samples > 1;
        let crop = drawn
            .scissor
            .filter(|_| multisample)
            .map(|[x, y, w, h]| (x + w, y + h));
        if let Some(size) = crop {
            self.layer_targets(size);
        }
        let t: &Targets = self.targets.as_ref().expect("targets exist");
        let layer = t.layer.as_ref().filter(|_| crop.is_some());
        let rebuild = t.base_key.as_ref() != Some(&key);
        let dirty = t
            .drawn
            .as_ref()
            .filter(|_| incremental && !rebuild)
            .and_then(|old| dirty_rect(old, &drawn, margin));
        self.incremental_frames += u64::from(dirty.is_some());
        let draws = &drawn.batch.draws;
        let rect = dirty.or(drawn.scissor);
        if let Some([_, _, w, h]) = rect {
            self.stats.drawn_pixels += u64::from(w) * u64::from(h);
        }
        let triangles = self.triangles(&drawn.batch);
        self.stats.triangles += triangles;
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("planfig layered"),
            });
        // Where the lines and markers test `depth_single` (`None`: nowhere), and where it
        // holds the solids' depth already.
        let need = drawn
            .scissor
            .filter(|_| split < draws.len())
            .map(|s| overlay_rect(&drawn, split, s));
        let mut resolved = if rebuild { None } else { t.base_depth };
        if rebuild {
            // The solids multisampled and resolved into the layer's `base` (their depth
            // resolved below); without multisampling, or with nothing to draw, drawn into
            // `base` and `depth_single` at once.
            let (view, resolve, depth_view, pipelines) = match layer {
                Some(l) => (&l.msaa, Some(&l.base_view), &l.depth, &self.pipelines),
                None => (&t.base_view, None, &t.depth_single, &self.pipelines_single),
            };
            {
                let mut pass = pass(
                    &mut encoder,
                    color(view, resolve, true),
                    depth(depth_view, true),
                );
                if let Some([x, y, w, h]) = drawn.scissor {
                    // The image's viewport on a target that may be smaller.
                    pass.set_viewport(0.0, 0.0, t.width as f32, t.height as f32, 0.0, 1.0);
                    pass.set_scissor_rect(x, y, w, h);
                    self.record(&mut pass, pipelines, 1, &draws[..split]);
                }
            }
            if layer.is_none() {
                resolved = drawn.scissor;
            }
        }
        // The one-sample depth buffer resolved from the multisampled one (`depth_resolve.rs`)
        // where the lines and markers need it: for the frame that drew the solids, their
        // quads' rectangle; when a later frame over the same solids needs more, the whole
        // plot area (`depth` still holds the solids: every other 3D frame rebuilds them).
        if let Some(r) = need
            && let Some(l) = layer
            && !resolved.is_some_and(|h| contains(h, r) || !self.depth_rect_check)
            && let (Some(group), Some(dr)) = (&l.depth_group, &self.depth_resolve)
        {
            let r = if rebuild {
                r
            } else {
                drawn.scissor.unwrap_or(r)
            };
            dr.record(&mut encoder, group, &t.depth_single, r);
            resolved = Some(r);
        }
        // Outside the plot area the image is cleared after reading it back.
        let full = [0, 0, t.width, t.height];
        let base = layer.map_or(&t.base, |l| &l.base);
        copy_rect(&mut encoder, base, &t.resolve, rect.unwrap_or(full));
        if let Some([x, y, w, h]) = rect
            && split < draws.len()
        {
            let mut pass = pass(
                &mut encoder,
                color(&t.resolve_view, None, false),
                depth(&t.depth_single, false),
            );
            pass.set_scissor_rect(x, y, w, h);
            self.record(&mut pass, &self.pipelines_single, 1, &draws[split..]);
        }
        t.copy_out(&mut encoder);
        self.queue.submit([encoder.finish()]);
        if let Some(t) = self.targets.as_mut() {
            t.drawn = Some(drawn);
            t.base_key = Some(key);
            t.base_depth = resolved;
        }
    }
}
