//! Headless GPU renderer of a figure's plot-area geometry, built on wgpu.
//!
//! One instance, adapter and device are opened in [`WgpuRenderer::new`] and reused for
//! every figure; pipelines are built once, render targets only when the figure size
//! changes. Each figure is drawn in `fig.items` order into an `Rgba8Unorm` target (colours
//! stay in sRGB byte space, premultiplied, blend `One, OneMinusSrcAlpha`), clipped to the
//! plot area by a scissor rectangle, and read back into an [`image::RgbaImage`]. 3D figures
//! use 4× MSAA with a resolve target and a `Depth32Float` buffer (tested by everything,
//! written by the solids); 2D figures draw in painter's order without a depth buffer, also
//! at 4× MSAA by default (every 2D primitive also anti-aliases analytically, so
//! [`WgpuRenderer::set_msaa_2d`]`(false)` trades no visible quality for speed on software
//! adapters).
//!
//! Primitives: lines are screen-space capsules (one instance per segment, round caps so
//! polyline joints have no gaps), markers and 2D obstacles are signed-distance quads with
//! anti-aliased edges and strokes, spheres are tessellated meshes and cuboids 12 triangles,
//! both shaded per pixel exactly like [`crate::figure::model::shade`].

mod batch;
mod mesh;
mod pipelines;

use std::sync::{Arc, Mutex};
use std::time::Duration;

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use self::batch::{Batch, DrawKind};
use self::pipelines::{COLOR_FORMAT, DEPTH_FORMAT, Pipelines};
use super::{GeometryRenderer, RenderError};
use crate::figure::model::{AMBIENT, Figure, LIGHT_DIR, View};

pub use self::batch::outline_width_px;

/// Environment variable that disables the GPU renderer when set to a value other than `0`.
pub const NO_GPU_ENV: &str = "PLANFIG_NO_GPU";

/// How long to wait for the GPU to finish one figure before reporting an error.
const GPU_TIMEOUT: Duration = Duration::from_secs(120);

/// The uniform block shared by all shaders (`Globals` in `shaders/common.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    clip: [[f32; 4]; 4],
    viewport: [f32; 2],
    px_per_unit: f32,
    _pad: f32,
    light: [f32; 4],
}

impl Globals {
    fn new(fig: &Figure) -> Globals {
        let px_per_unit = match &fig.view {
            View::Ortho2 { .. } => fig.view.pixels_per_unit([0.0; 3]) as f32,
            View::Perspective { .. } => 1.0,
        };
        let l = LIGHT_DIR;
        let n = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        Globals {
            clip: fig.view.clip_matrix(fig.width, fig.height),
            viewport: [fig.width as f32, fig.height as f32],
            px_per_unit,
            _pad: 0.0,
            light: [
                (l[0] / n) as f32,
                (l[1] / n) as f32,
                (l[2] / n) as f32,
                AMBIENT as f32,
            ],
        }
    }
}

/// A vertex buffer that grows (to the next power of two) when a frame needs more room.
#[derive(Default)]
struct GrowBuffer {
    buffer: Option<wgpu::Buffer>,
}

impl GrowBuffer {
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8], label: &str) {
        if bytes.is_empty() {
            return;
        }
        let need = bytes.len() as u64;
        if self.buffer.as_ref().is_none_or(|b| b.size() < need) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: need.next_power_of_two().max(256),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(b) = &self.buffer {
            queue.write_buffer(b, 0, bytes);
        }
    }
}

/// Size-dependent render targets and the readback buffer.
struct Targets {
    width: u32,
    height: u32,
    msaa: Option<wgpu::TextureView>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_bytes_per_row: u32,
}

impl Targets {
    fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Targets {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, samples, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let resolve = texture(
            "planfig resolve",
            1,
            COLOR_FORMAT,
            attach | wgpu::TextureUsages::COPY_SRC,
        );
        let msaa = (samples > 1).then(|| {
            texture("planfig msaa", samples, COLOR_FORMAT, attach).create_view(&Default::default())
        });
        let depth = texture("planfig depth", samples, DEPTH_FORMAT, attach)
            .create_view(&Default::default());
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_bytes_per_row = (width * 4).div_ceil(align) * align;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("planfig readback"),
            size: padded_bytes_per_row as u64 * height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Targets {
            width,
            height,
            msaa,
            resolve_view: resolve.create_view(&Default::default()),
            resolve,
            depth,
            readback,
            padded_bytes_per_row,
        }
    }
}

/// The wgpu geometry renderer (see the module docs).
pub struct WgpuRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    samples: u32,
    /// Whether 2D figures are multisampled too (their primitives are anti-aliased
    /// analytically, so this only costs time).
    msaa_2d: bool,
    /// Pipelines for `samples`-fold MSAA (3D, and 2D when `msaa_2d`).
    pipelines: Pipelines,
    /// Single-sampled pipelines (2D by default).
    pipelines_single: Pipelines,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    mesh_vertices: wgpu::Buffer,
    mesh_indices: wgpu::Buffer,
    /// Index ranges of the sphere levels of detail in `mesh_indices`.
    sphere_indices: Vec<std::ops::Range<u32>>,
    cube_indices: std::ops::Range<u32>,
    lines: GrowBuffer,
    markers: GrowBuffer,
    shapes: GrowBuffer,
    meshes: GrowBuffer,
    targets: Option<Targets>,
    /// Errors reported outside any error scope (e.g. by the device itself).
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// Set when the device is lost.
    lost: Arc<Mutex<Option<String>>>,
}

/// Requests an adapter, Vulkan first (lavapipe included) and GL only when Vulkan has
/// none, so that a machine without a display server never initialises EGL needlessly.
/// `WGPU_BACKEND` (e.g. `gl`) overrides the choice.
fn open_adapter() -> Result<wgpu::Adapter, RenderError> {
    let request = |backends: wgpu::Backends| {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc.with_env());
        pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default()))
    };
    request(wgpu::Backends::VULKAN)
        .or_else(|_| request(wgpu::Backends::GL))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))
}

fn gpu_disabled() -> bool {
    std::env::var(NO_GPU_ENV).is_ok_and(|v| !v.is_empty() && v != "0")
}

impl WgpuRenderer {
    /// Opens an adapter and a device (headless) and builds the pipelines.
    ///
    /// Fails with [`RenderError::NoAdapter`] when no adapter or device is available, or when
    /// `PLANFIG_NO_GPU=1` is set (then the GPU is not touched at all).
    pub fn new() -> Result<WgpuRenderer, RenderError> {
        if gpu_disabled() {
            return Err(RenderError::NoAdapter(format!("disabled by {NO_GPU_ENV}")));
        }
        let adapter = open_adapter()?;
        let multisampled = |format| {
            adapter
                .get_texture_format_features(format)
                .flags
                .sample_count_supported(4)
        };
        let samples = if multisampled(COLOR_FORMAT) && multisampled(DEPTH_FORMAT) {
            4
        } else {
            1
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("planfig"),
            required_limits: wgpu::Limits {
                max_buffer_size: adapter.limits().max_buffer_size,
                ..wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits())
            },
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoAdapter(format!("request_device: {e}")))?;

        let uncaptured = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&uncaptured);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let lost = Arc::new(Mutex::new(None));
        let flag = Arc::clone(&lost);
        device.set_device_lost_callback(move |reason, msg| {
            if let Ok(mut l) = flag.lock() {
                *l = Some(format!("device lost ({reason:?}): {msg}"));
            }
        });

        // Build everything device-wide inside an error scope so a broken driver reports
        // an error instead of failing later.
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let globals_layout = Pipelines::globals_layout(&device);
        let pipelines = Pipelines::new(&device, &globals_layout, samples);
        let pipelines_single = Pipelines::new(&device, &globals_layout, 1);
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("planfig globals"),
            size: size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("planfig globals"),
            layout: &globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let mut meshes = mesh::Mesh::default();
        let cube_indices = meshes.append(&mesh::unit_cube());
        let sphere_indices = mesh::SPHERE_LODS
            .iter()
            .map(|&segments| meshes.append(&mesh::unit_sphere(segments)))
            .collect();
        let mesh_vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("planfig mesh vertices"),
            contents: bytemuck::cast_slice(&meshes.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let mesh_indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("planfig mesh indices"),
            contents: bytemuck::cast_slice(&meshes.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::NoAdapter(format!("device setup failed: {e}")));
        }
        Ok(WgpuRenderer {
            device,
            queue,
            info: adapter.get_info(),
            samples,
            msaa_2d: true,
            pipelines,
            pipelines_single,
            globals,
            bind_group,
            mesh_vertices,
            mesh_indices,
            sphere_indices,
            cube_indices,
            lines: GrowBuffer::default(),
            markers: GrowBuffer::default(),
            shapes: GrowBuffer::default(),
            meshes: GrowBuffer::default(),
            targets: None,
            uncaptured,
            lost,
        })
    }

    /// MSAA sample count of 3D figures (and of 2D ones after [`Self::set_msaa_2d`]): 4, or 1
    /// where the adapter cannot multisample.
    pub fn sample_count(&self) -> u32 {
        self.samples
    }

    /// Whether 2D figures are drawn with MSAA as well (on by default). Every 2D primitive
    /// (lines, markers, discs, rectangles) also computes its own anti-aliased coverage, so
    /// turning it off changes pixels only by rounding, and multisampling is the most
    /// expensive part of a frame on software adapters (lavapipe).
    pub fn set_msaa_2d(&mut self, on: bool) {
        self.msaa_2d = on;
    }

    fn check_device(&self) -> Result<(), RenderError> {
        if let Some(msg) = self.lost.lock().ok().and_then(|l| l.clone()) {
            return Err(RenderError::Gpu(msg));
        }
        let errors: Vec<String> = self
            .uncaptured
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default();
        if !errors.is_empty() {
            return Err(RenderError::Gpu(errors.join("; ")));
        }
        Ok(())
    }

    fn targets(&mut self, width: u32, height: u32) -> &Targets {
        if self
            .targets
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (width, height))
        {
            self.targets = Some(Targets::new(&self.device, width, height, self.samples));
        }
        self.targets.as_ref().expect("targets were just created")
    }

    /// Records and submits the draw of `fig`, including the copy into the readback buffer.
    fn encode(&mut self, fig: &Figure) {
        let batch = Batch::build(fig);
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&Globals::new(fig)));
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
        let (width, height) = (fig.width, fig.height);
        self.targets(width, height);
        let t = self.targets.as_ref().expect("targets exist");
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("planfig"),
            });
        {
            let multisample = fig.is_3d() || self.msaa_2d;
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
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: if resolve_target.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                // 2D draws in painter's order: no depth buffer to clear.
                depth_stencil_attachment: fig.is_3d().then_some(
                    wgpu::RenderPassDepthStencilAttachment {
                        view: &t.depth,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(1.0),
                            store: wgpu::StoreOp::Discard,
                        }),
                        stencil_ops: None,
                    },
                ),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some([x, y, w, h]) = scissor(fig) {
                pass.set_scissor_rect(x, y, w, h);
                pass.set_bind_group(0, &self.bind_group, &[]);
                let d3 = usize::from(fig.is_3d());
                let p = if resolve_target.is_some() {
                    &self.pipelines
                } else {
                    &self.pipelines_single
                };
                for draw in &batch.draws {
                    let range = draw.instances.clone();
                    let (pipeline, buffer) = match draw.kind {
                        DrawKind::Lines => (&p.lines[d3], &self.lines),
                        DrawKind::Markers => (&p.markers[d3], &self.markers),
                        DrawKind::Shapes => (&p.shapes, &self.shapes),
                        DrawKind::Spheres(_) | DrawKind::Cuboids => (&p.mesh, &self.meshes),
                    };
                    let Some(buffer) = &buffer.buffer else {
                        continue;
                    };
                    pass.set_pipeline(pipeline);
                    match draw.kind {
                        DrawKind::Spheres(_) | DrawKind::Cuboids => {
                            pass.set_vertex_buffer(0, self.mesh_vertices.slice(..));
                            pass.set_vertex_buffer(1, buffer.slice(..));
                            pass.set_index_buffer(
                                self.mesh_indices.slice(..),
                                wgpu::IndexFormat::Uint32,
                            );
                            let indices = match draw.kind {
                                DrawKind::Spheres(lod) => self.sphere_indices[lod].clone(),
                                _ => self.cube_indices.clone(),
                            };
                            pass.draw_indexed(indices, 0, range);
                        }
                        _ => {
                            pass.set_vertex_buffer(0, buffer.slice(..));
                            pass.draw(0..6, range);
                        }
                    }
                }
            }
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(t.padded_bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
    }

    /// Maps the readback buffer and copies it (without row padding) into an image.
    fn read_back(&self) -> Result<image::RgbaImage, RenderError> {
        let t = self
            .targets
            .as_ref()
            .ok_or_else(|| RenderError::Gpu("no render target".into()))?;
        let slice = t.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: Some(GPU_TIMEOUT),
            })
            .map_err(|e| RenderError::Gpu(format!("waiting for the GPU: {e}")))?;
        match rx.recv_timeout(Duration::from_secs(1)) {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                return Err(RenderError::Gpu(format!(
                    "mapping the readback buffer: {e}"
                )));
            }
            Err(_) => return Err(RenderError::Gpu("readback buffer was never mapped".into())),
        }
        let row = t.width as usize * 4;
        let mut pixels = Vec::with_capacity(row * t.height as usize);
        {
            let data = match slice.get_mapped_range() {
                Ok(d) => d,
                Err(e) => {
                    t.readback.unmap();
                    return Err(RenderError::Gpu(format!(
                        "reading the readback buffer: {e}"
                    )));
                }
            };
            for chunk in data
                .chunks(t.padded_bytes_per_row as usize)
                .take(t.height as usize)
            {
                pixels.extend_from_slice(&chunk[..row]);
            }
        }
        t.readback.unmap();
        image::RgbaImage::from_raw(t.width, t.height, pixels)
            .ok_or_else(|| RenderError::Gpu("readback size mismatch".into()))
    }
}

/// Makes every pixel outside the scissor rectangle transparent. The scissor already clips on
/// conforming drivers; lavapipe's multisampled rasteriser leaks partial coverage one column
/// past the left scissor edge, so the clip is enforced on the read-back image as well.
fn clear_outside_plot_area(fig: &Figure, image: &mut image::RgbaImage) {
    let Some([x, y, w, h]) = scissor(fig) else {
        image.pixels_mut().for_each(|p| *p = image::Rgba([0; 4]));
        return;
    };
    for (px, py, p) in image.enumerate_pixels_mut() {
        if px < x || px >= x + w || py < y || py >= y + h {
            *p = image::Rgba([0; 4]);
        }
    }
}

/// The plot area as a scissor rectangle `[x, y, w, h]` clamped to the image, or `None`
/// when it is empty.
fn scissor(fig: &Figure) -> Option<[u32; 4]> {
    let a = fig.view.area();
    let clamp = |v: f64, max: u32| v.round().clamp(0.0, max as f64) as u32;
    let (x0, x1) = (clamp(a.x0, fig.width), clamp(a.x1, fig.width));
    let (y0, y1) = (clamp(a.y0, fig.height), clamp(a.y1, fig.height));
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}

impl GeometryRenderer for WgpuRenderer {
    fn adapter_name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    fn render_geometry(&mut self, fig: &Figure) -> Result<image::RgbaImage, RenderError> {
        self.check_device()?;
        let max = self.device.limits().max_texture_dimension_2d;
        if fig.width == 0 || fig.height == 0 || fig.width > max || fig.height > max {
            return Err(RenderError::Gpu(format!(
                "figure size {}×{} is outside 1–{max} pixels",
                fig.width, fig.height
            )));
        }
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        self.encode(fig);
        let image = self.read_back();
        let errors: Vec<String> = [
            pollster::block_on(memory.pop()),
            pollster::block_on(validation.pop()),
        ]
        .into_iter()
        .flatten()
        .map(|e| e.to_string())
        .collect();
        if !errors.is_empty() {
            // A failed frame may have left a half-built target behind: rebuild next time.
            self.targets = None;
            return Err(RenderError::Gpu(errors.join("; ")));
        }
        self.check_device()?;
        let mut image = image?;
        clear_outside_plot_area(fig, &mut image);
        Ok(image)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::model::PixelRect;

    fn fig_with_area(area: PixelRect) -> Figure {
        Figure {
            name: "t".into(),
            title: String::new(),
            subtitle: String::new(),
            width: 100,
            height: 80,
            scale: 1.0,
            view: View::Ortho2 {
                x: (0.0, 1.0),
                y: (0.0, 1.0),
                area,
            },
            items: vec![],
            legend: vec![],
            axis_labels: Default::default(),
            legend_area: area,
        }
    }

    #[test]
    fn scissor_is_clamped_and_rounded() {
        let f = fig_with_area(PixelRect {
            x0: 10.4,
            y0: -5.0,
            x1: 150.0,
            y1: 60.6,
        });
        assert_eq!(scissor(&f), Some([10, 0, 90, 61]));
        let empty = fig_with_area(PixelRect {
            x0: 200.0,
            y0: 0.0,
            x1: 300.0,
            y1: 10.0,
        });
        assert_eq!(scissor(&empty), None);
    }

    #[test]
    fn a_destroyed_device_gives_errors_not_panics() {
        let Ok(mut r) = WgpuRenderer::new() else {
            println!("SKIP: no wgpu adapter");
            return;
        };
        let mut fig = fig_with_area(PixelRect {
            x0: 0.0,
            y0: 0.0,
            x1: 100.0,
            y1: 80.0,
        });
        fig.items.push(crate::figure::model::Item::Polyline {
            points: vec![[0.1, 0.1, 0.0], [0.9, 0.9, 0.0]],
            color: crate::figure::model::Rgba::hex(0x000000),
            width_px: 3.0,
        });
        let img = r.render_geometry(&fig).expect("renders before");
        assert!(img.pixels().any(|p| p[3] > 0));
        r.device.destroy();
        for _ in 0..2 {
            match r.render_geometry(&fig) {
                Err(RenderError::Gpu(msg)) => assert!(!msg.is_empty()),
                other => panic!("expected a GPU error, got {other:?}"),
            }
        }
    }
}
