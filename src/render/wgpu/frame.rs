//! Encoding one frame: the uniform block, the instance uploads, the render pass in
//! display-list order (scissored to the plot area), and the copy into the readback buffer.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec2, Vec4};

use super::WgpuRenderer;
use super::batch::Batch;
use super::incremental::{Drawn, dirty_rect};
use crate::figure::animation::TreeFrame;
use crate::figure::model::{AMBIENT, Figure, View, light_dir};
use crate::figure::raster::Raster;

/// The uniform block shared by all shaders (`Globals` in `shaders/common.wgsl`): 96 bytes,
/// laid out as WGSL lays out the struct (the matrix and `light` on 16-byte boundaries).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(super) struct Globals {
    /// World → clip space ([`View::clip_matrix`]).
    pub clip: Mat4,
    /// Image size in pixels.
    pub viewport: Vec2,
    /// Pixels per world unit (2D views; 1 in 3D).
    pub px_per_unit: f32,
    /// Padding.
    pub _pad: f32,
    /// xyz: unit vector toward the light; w: ambient share.
    pub light: Vec4,
}

const _: () = assert!(size_of::<Globals>() == 96);

impl Globals {
    pub(super) fn new(fig: &Figure) -> Globals {
        let px_per_unit = match &fig.view {
            View::Ortho2 { .. } => fig.view.pixels_per_unit([0.0; 3]) as f32,
            View::Perspective { .. } => 1.0,
        };
        Globals {
            clip: fig.view.clip_matrix(fig.width, fig.height),
            viewport: Vec2::new(fig.width as f32, fig.height as f32),
            px_per_unit,
            _pad: 0.0,
            light: light_dir().as_vec3().extend(AMBIENT as f32),
        }
    }
}

impl WgpuRenderer {
    /// Records and submits the draw of `fig`, including the copy into the readback buffer;
    /// with `trees`, an animation frame's: `fig` without its trees, which are drawn from the
    /// persistent tree buffers (`trees.rs`) after writing the edges that changed.
    pub(super) fn encode(&mut self, fig: &Figure, trees: Option<&TreeFrame<'_>>) {
        let max_texture = self.device.limits().max_texture_dimension_2d;
        let (batch, trees) = match trees {
            Some(t) => (
                Batch::build_frame(fig, t, max_texture),
                Some(self.update_trees(t)),
            ),
            None => (Batch::build(fig, max_texture), None),
        };
        self.stats.batch_lines += batch.lines.len() as u64;
        let globals = Globals::new(fig);
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        let (device, queue) = (&self.device, &self.queue);
        self.lines.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.lines),
            "planfig lines",
        );
        self.markers.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.markers),
            "planfig markers",
        );
        self.shapes.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.shapes),
            "planfig shapes",
        );
        self.meshes.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.meshes),
            "planfig meshes",
        );
        self.images.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.images),
            "planfig images",
        );
        self.solid_vertices.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.solid_vertices),
            "planfig solid vertices",
        );
        self.capsules.upload(
            device,
            queue,
            bytemuck::cast_slice(&batch.capsules),
            "planfig capsules",
        );
        // Raster layers keep their textures while they stay the same.
        let same = self.raster_cache.len() == batch.rasters.len()
            && self
                .raster_cache
                .iter()
                .zip(&batch.rasters)
                .all(|(c, r)| c.0 == *r);
        if !same {
            self.raster_cache = batch
                .rasters
                .iter()
                .map(|r| {
                    (
                        r.clone(),
                        raster_bind_group(device, queue, &self.image_layout, r),
                    )
                })
                .collect();
        }

        let (width, height) = (fig.width, fig.height);
        // A raster layer's quad has hard edges that only MSAA smooths, so a 2D figure with
        // one whose edge lies in the plot area is multisampled even where 2D figures
        // otherwise are not.
        let multisample = if fig.is_3d() {
            self.msaa_3d
        } else {
            self.msaa_2d || (self.raster_edge_check && raster_edge_in_plot_area(fig, &batch))
        };
        self.stats.multisampled_frames += u64::from(multisample && self.samples > 1);
        let split = if fig.is_3d() && self.layered {
            super::layered::split(&batch)
        } else {
            None
        };
        let drawn = Drawn {
            globals,
            multisample: multisample && self.samples > 1,
            depth: fig.is_3d(),
            scissor: scissor(fig),
            layered: split.is_some(),
            batch,
            trees,
        };
        let (incremental, margin) = (self.incremental, self.dirty_margin);
        let t = self.targets(width, height);
        if let Some(split) = split {
            self.encode_layered(drawn, split);
            return;
        }
        // Only the rectangle that changed since the frame the targets hold, or everything.
        let dirty = t
            .drawn
            .as_ref()
            .filter(|_| incremental)
            .and_then(|old| dirty_rect(old, &drawn, margin));
        self.incremental_frames += u64::from(dirty.is_some());
        let t = self.targets.as_ref().expect("targets exist");
        let batch = &drawn.batch;
        if let Some([_, _, w, h]) = dirty.or(drawn.scissor) {
            self.stats.drawn_pixels += u64::from(w) * u64::from(h);
        }
        self.stats.triangles += self.triangles(batch);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("planfig"),
            });
        {
            let (view, resolve_target) = match (&t.msaa, multisample) {
                (Some(msaa), true) => (msaa, Some(&t.resolve_view)),
                _ => (&t.resolve_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("planfig geometry"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    // Kept (the multisampled target too): the next frame may draw over it.
                    ops: wgpu::Operations {
                        load: match dirty {
                            Some(_) => wgpu::LoadOp::Load,
                            None => wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        },
                        store: wgpu::StoreOp::Store,
                    },
                })],
                // 2D draws in painter's order: no depth buffer to clear.
                depth_stencil_attachment: fig.is_3d().then_some(
                    wgpu::RenderPassDepthStencilAttachment {
                        view: if resolve_target.is_some() {
                            &t.depth
                        } else {
                            &t.depth_single
                        },
                        depth_ops: Some(wgpu::Operations {
                            load: match dirty {
                                Some(_) => wgpu::LoadOp::Load,
                                None => wgpu::LoadOp::Clear(1.0),
                            },
                            store: wgpu::StoreOp::Store,
                        }),
                        stencil_ops: None,
                    },
                ),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some([x, y, w, h]) = dirty.or(drawn.scissor) {
                pass.set_scissor_rect(x, y, w, h);
                let d3 = usize::from(fig.is_3d());
                let p = if resolve_target.is_some() {
                    &self.pipelines
                } else {
                    &self.pipelines_single
                };
                if dirty.is_some() {
                    // The render pass loaded the last frame: clear the rectangle as its
                    // clear would, then draw the whole frame into it.
                    pass.set_pipeline(&p.clear[d3]);
                    pass.draw(0..3, 0..1);
                }
                self.record(&mut pass, p, d3, &batch.draws);
            }
        }
        t.copy_out(&mut encoder);
        self.queue.submit([encoder.finish()]);
        if let Some(t) = self.targets.as_mut() {
            // A 3D frame drawn in one pass wrote the depth buffers a layered frame keeps.
            if drawn.depth {
                t.base_key = None;
            }
            t.drawn = Some(drawn);
        }
    }
}

/// Uploads a raster as an `Rgba8Unorm` texture (straight alpha, sRGB bytes as they are) and
/// binds it for the image pipeline.
fn raster_bind_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    r: &Raster,
) -> wgpu::BindGroup {
    let size = wgpu::Extent3d {
        width: r.width.max(1),
        height: r.height.max(1),
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("planfig raster"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    if r.width > 0 && r.height > 0 {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &r.rgba,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * r.width),
                rows_per_image: Some(r.height),
            },
            size,
        );
    }
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("planfig raster"),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&view),
        }],
    })
}

/// How far (in pixels) a raster's quad may fall short of the plot area's edge and still
/// cover every sample of the pixels along it: the 4× MSAA pattern's samples lie at least
/// 1/8 pixel inside a pixel, and the quad's corners come from `f32` arithmetic.
const COVER_SLACK_PX: f64 = 0.1;

/// Whether an edge of one of `batch`'s raster quads lies inside `fig`'s plot area (its
/// scissor rectangle). Only there does multisampling change a raster's pixels: the image
/// shader gives a pixel the texel its centre falls in, so every covered sample of a pixel
/// gets the same colour, and a quad that covers the whole plot area covers every sample
/// in it. (The lines, markers and shapes drawn over it anti-alias analytically.)
pub(super) fn raster_edge_in_plot_area(fig: &Figure, batch: &Batch) -> bool {
    let Some([x, y, w, h]) = scissor(fig) else {
        return false;
    };
    let (x0, y0) = (f64::from(x), f64::from(y));
    let (x1, y1) = (x0 + f64::from(w), y0 + f64::from(h));
    batch.images.iter().any(|q| {
        let a = fig
            .view
            .project([f64::from(q.lo.x), f64::from(q.lo.y), 0.0]);
        let b = fig
            .view
            .project([f64::from(q.hi.x), f64::from(q.hi.y), 0.0]);
        let (qx0, qx1) = (a[0].min(b[0]), a[0].max(b[0]));
        let (qy0, qy1) = (a[1].min(b[1]), a[1].max(b[1]));
        let covers = qx0 <= x0 + COVER_SLACK_PX
            && qx1 >= x1 - COVER_SLACK_PX
            && qy0 <= y0 + COVER_SLACK_PX
            && qy1 >= y1 - COVER_SLACK_PX;
        let outside = qx1 <= x0 || qx0 >= x1 || qy1 <= y0 || qy0 >= y1;
        !covers && !outside
    })
}

/// Makes every pixel outside the scissor rectangle transparent. The scissor already clips on
/// conforming drivers; lavapipe's multisampled rasteriser leaks partial coverage one column
/// past the left scissor edge, so the clip is enforced on the read-back image as well.
pub(super) fn clear_outside_plot_area(fig: &Figure, image: &mut image::RgbaImage) {
    let Some([x, y, w, h]) = scissor(fig) else {
        image.pixels_mut().for_each(|p| *p = image::Rgba([0; 4]));
        return;
    };
    let width = image.width() as usize;
    let (x0, x1) = (x as usize * 4, (x + w) as usize * 4);
    for (py, row) in image.chunks_exact_mut(width * 4).enumerate() {
        if py < y as usize || py >= (y + h) as usize {
            row.fill(0);
        } else {
            row[..x0].fill(0);
            row[x1..].fill(0);
        }
    }
}

/// The plot area as a scissor rectangle `[x, y, w, h]` clamped to the image, or `None`
/// when it is empty.
pub(super) fn scissor(fig: &Figure) -> Option<[u32; 4]> {
    let a = fig.view.area();
    let clamp = |v: f64, max: u32| v.round().clamp(0.0, max as f64) as u32;
    let (x0, x1) = (clamp(a.x0, fig.width), clamp(a.x1, fig.width));
    let (y0, y1) = (clamp(a.y0, fig.height), clamp(a.y1, fig.height));
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}
