//! Headless GPU renderer of a figure's plot-area geometry, built on wgpu.
//!
//! One instance, adapter and device are opened in [`WgpuRenderer::new`] and reused for
//! every figure; pipelines are built once, render targets only when the figure size
//! changes. Each figure is drawn in `fig.items` order into an `Rgba8Unorm` target (colours
//! stay in sRGB byte space, premultiplied, blend `One, OneMinusSrcAlpha`), clipped to the
//! plot area by a scissor rectangle, and read back into an [`image::RgbaImage`]. 3D figures
//! use 4× MSAA with a resolve target and a `Depth32Float` buffer (tested by everything,
//! written by the solids); 2D figures draw in painter's order without a depth buffer, also
//! at 4× MSAA on a hardware adapter. Every 2D primitive also anti-aliases analytically, so
//! on a software adapter (lavapipe: `DeviceType::Cpu`) they are drawn single-sampled by
//! default, which trades no visible quality (within 2 levels per channel, tested on every
//! shipped 2D scene) for about half of a 2D figure's time; [`WgpuRenderer::set_msaa_2d`]
//! chooses either. A 2D figure with a raster layer (an occupancy grid) is multisampled when
//! an edge of the raster's quad, which only MSAA smooths, lies in the plot area: the image
//! shader picks a pixel's texel at its centre, so inside the quad MSAA changes nothing (a
//! C-space figure's grid covers its whole plot area and is drawn single-sampled).
//!
//! A 3D figure whose lines and markers all come after its solids is drawn in two layers
//! (`layered.rs`): the solids multisampled once per camera position and kept, their depth
//! resolved to one sample (`depth_resolve.rs`), the lines and markers single-sampled over
//! them every frame.
//!
//! Primitives: lines are screen-space capsules (one instance per segment, round caps so
//! polyline joints have no gaps), markers and 2D obstacles are signed-distance quads with
//! anti-aliased edges and strokes, spheres are tessellated meshes and cuboids 12 triangles,
//! rotated boxes and cylinders their faces' world-space triangles (per frame, flat-shaded,
//! as plotters draws them), capsules instanced capsule meshes (`capsule.rs`), all shaded
//! per pixel exactly like
//! [`crate::figure::model::shade`]. In 3D the solids that write depth are drawn first, then
//! translucent capsules far to near, then lines and markers (as plotters orders them). Raster layers
//! (occupancy grids) are textures, one texel per cell, read nearest-texel on a world quad.

mod batch;
mod capsule;
mod depth_resolve;
mod device;
mod frame;
mod incremental;
mod instances;
mod layered;
mod mesh;
mod pipelines;
mod record;
mod targets;
mod trees;

use std::sync::{Arc, Mutex};

use self::pipelines::Pipelines;
use self::targets::{GrowBuffer, Targets};
use super::{GeometryRenderer, RenderError};
use crate::figure::animation::{Frame, TreeFrame};
use crate::figure::model::Figure;

pub use self::batch::outline_width_px;

/// Where the wgpu renderer's time went, summed over the frames drawn since it was made
/// (for benches: what a frame costs on a software adapter).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WgpuStats {
    /// Frames drawn.
    pub frames: u64,
    /// Seconds building the batch, uploading and recording the commands (CPU).
    pub encode_s: f64,
    /// Seconds waiting for the device to finish the frames (the GPU, or lavapipe's threads).
    pub wait_s: f64,
    /// Seconds copying the mapped readback buffer into images.
    pub copy_s: f64,
    /// Pixels inside the scissor rectangles drawn (the dirty rectangle or the plot area).
    pub drawn_pixels: u64,
    /// Triangles submitted (before the scissor culls them).
    pub triangles: u64,
    /// Line instances built into the frames' batches (an animation frame's trees are not
    /// among them: they stay in their own buffers).
    pub batch_lines: u64,
    /// Tree edges written into the animation's persistent tree buffers (`trees.rs`): per
    /// frame, the edges that changed since the frame before.
    pub tree_edges_written: u64,
    /// Frames drawn multisampled (3D, 2D with MSAA on, or 2D with a raster layer whose
    /// edge lies in the plot area).
    pub multisampled_frames: u64,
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
    /// The multisampled depth buffer resolved to one sample (`depth_resolve.rs`; none
    /// when the adapter cannot multisample).
    depth_resolve: Option<depth_resolve::DepthResolve>,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    mesh_vertices: wgpu::Buffer,
    mesh_indices: wgpu::Buffer,
    /// Index ranges of the sphere levels of detail in `mesh_indices`.
    sphere_indices: Vec<std::ops::Range<u32>>,
    /// Index ranges of the capsule levels of detail in `mesh_indices`.
    capsule_indices: Vec<std::ops::Range<u32>>,
    cube_indices: std::ops::Range<u32>,
    lines: GrowBuffer,
    markers: GrowBuffer,
    shapes: GrowBuffer,
    meshes: GrowBuffer,
    capsules: GrowBuffer,
    images: GrowBuffer,
    /// World-space triangles of the frame's rotated boxes and cylinders.
    solid_vertices: GrowBuffer,
    /// Layout of the image pipeline's texture bind group.
    image_layout: wgpu::BindGroupLayout,
    /// The last frame's raster layers with their textures, reused while they stay the same
    /// (an animation uploads its map once).
    raster_cache: Vec<(crate::figure::raster::Raster, wgpu::BindGroup)>,
    targets: Option<Targets>,
    /// Whether a frame is drawn over the last one where only lines and markers changed
    /// (`incremental.rs`).
    incremental: bool,
    /// Pixels around each changed quad that are drawn again ([`incremental::MARGIN`]).
    dirty_margin: f32,
    /// Frames drawn over the one before.
    incremental_frames: u64,
    /// Whether 3D figures are multisampled (on by default).
    msaa_3d: bool,
    /// Whether 3D figures are drawn in two layers (`layered.rs`; on by default).
    layered: bool,
    /// An animation's trees, one edge buffer each (`trees.rs`).
    trees: Vec<trees::TreeBuffer>,
    /// Whether the changed tree edges count toward the redrawn rectangle (off only in the
    /// tests' control).
    tree_bounds: bool,
    /// Whether a layered frame over kept solids resolves their depth again where its lines
    /// and markers reach past the part resolved before (off only in the tests' control).
    depth_rect_check: bool,
    /// Whether a 2D figure's raster layers make it multisampled where one of their edges
    /// lies in the plot area (off only in the tests' control: then never).
    raster_edge_check: bool,
    /// Where the time of the frames drawn so far went.
    stats: WgpuStats,
    /// Errors reported outside any error scope (e.g. by the device itself).
    uncaptured: Arc<Mutex<Vec<String>>>,
    /// Set when the device is lost.
    lost: Arc<Mutex<Option<String>>>,
}

impl WgpuRenderer {
    /// MSAA sample count of 3D figures (and of 2D ones after [`Self::set_msaa_2d`]): 4, or 1
    /// where the adapter cannot multisample.
    pub fn sample_count(&self) -> u32 {
        self.samples
    }

    /// Whether 2D figures are drawn with MSAA as well (by default on a hardware adapter, off
    /// on a software one). Every 2D primitive
    /// (lines, markers, discs, rectangles) also computes its own anti-aliased coverage, so
    /// turning it off changes pixels only by rounding, and multisampling is the most
    /// expensive part of a frame on software adapters (lavapipe).
    pub fn set_msaa_2d(&mut self, on: bool) {
        self.msaa_2d = on;
    }

    /// Whether a figure that differs from the last one drawn only in some lines and markers
    /// (an animation's next frame) is drawn by redrawing just the rectangle they cover (on
    /// by default; the pixels are the same either way).
    pub fn set_incremental(&mut self, on: bool) {
        self.incremental = on;
    }

    /// Where the time went so far ([`WgpuStats`]).
    pub fn stats(&self) -> WgpuStats {
        self.stats
    }

    /// For benches only: whether 3D figures are multisampled (on by default; off, solids'
    /// edges are aliased).
    #[doc(hidden)]
    pub fn set_msaa_3d(&mut self, on: bool) {
        self.msaa_3d = on;
    }

    /// Whether a 3D figure whose lines and markers come after all its solids is drawn in two
    /// layers (on by default): the solids multisampled and kept while they and the camera
    /// stay the same, the lines and markers (anti-aliased analytically) single-sampled over
    /// them. Off, every draw of a frame is multisampled.
    pub fn set_layered(&mut self, on: bool) {
        self.layered = on;
    }

    /// Frames drawn over the one before (only their changed rectangle) since the renderer
    /// was made.
    pub fn incremental_frames(&self) -> u64 {
        self.incremental_frames
    }

    /// For the tests' negative control only: the pixels drawn again around each changed
    /// line or marker quad (2 by default). A negative margin leaves their edges stale.
    #[doc(hidden)]
    pub fn set_dirty_margin(&mut self, px: f32) {
        self.dirty_margin = px;
    }

    /// For the tests' negative control only: off, the tree edges a frame rewrote are left
    /// out of the rectangle drawn again (on by default).
    #[doc(hidden)]
    pub fn set_tree_bounds(&mut self, on: bool) {
        self.tree_bounds = on;
    }

    /// For the tests' negative control only: off, a frame drawn over kept solids trusts
    /// the part of their depth resolved for an earlier frame, even where its own lines and
    /// markers reach past it (on by default).
    #[doc(hidden)]
    pub fn set_depth_rect_check(&mut self, on: bool) {
        self.depth_rect_check = on;
    }

    /// For the tests' negative control only: off, a 2D raster layer never makes its figure
    /// multisampled, even where its quad's edges lie in the plot area (on by default).
    #[doc(hidden)]
    pub fn set_raster_edge_check(&mut self, on: bool) {
        self.raster_edge_check = on;
    }

    /// Bytes written into the instance buffers since the renderer was made: only what
    /// changed from one frame to the next is written.
    pub fn uploaded_bytes(&self) -> u64 {
        [
            &self.lines,
            &self.markers,
            &self.shapes,
            &self.meshes,
            &self.capsules,
            &self.images,
            &self.solid_vertices,
        ]
        .iter()
        .map(|b| b.written)
        .sum::<u64>()
            + self.stats.tree_edges_written * size_of::<instances::LineInstance>() as u64
    }
}

impl GeometryRenderer for WgpuRenderer {
    fn adapter_name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    fn render_geometry(&mut self, fig: &Figure) -> Result<image::RgbaImage, RenderError> {
        self.render(fig, None)
    }

    fn render_frame(&mut self, frame: &Frame<'_>) -> Result<image::RgbaImage, RenderError> {
        if frame.trees.trees.is_empty() {
            return self.render(&frame.figure, None);
        }
        self.render(&frame.figure, Some(&frame.trees))
    }
}

impl WgpuRenderer {
    /// Draws `fig` (with an animation frame's `trees`, see [`GeometryRenderer::render_frame`])
    /// and reads it back.
    fn render(
        &mut self,
        fig: &Figure,
        trees: Option<&TreeFrame<'_>>,
    ) -> Result<image::RgbaImage, RenderError> {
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
        let clock = std::time::Instant::now();
        self.encode(fig, trees);
        self.stats.encode_s += clock.elapsed().as_secs_f64();
        self.stats.frames += 1;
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
            self.trees.clear();
            return Err(RenderError::Gpu(errors.join("; ")));
        }
        self.check_device()?;
        let mut image = image?;
        frame::clear_outside_plot_area(fig, &mut image);
        Ok(image)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::model::{PixelRect, View};

    fn fig_with_area(area: PixelRect) -> Figure {
        Figure::bare(
            "t",
            100,
            80,
            View::Ortho2 {
                x: (0.0, 1.0),
                y: (0.0, 1.0),
                area,
            },
            vec![],
        )
    }

    #[test]
    fn scissor_is_clamped_and_rounded() {
        let f = fig_with_area(PixelRect {
            x0: 10.4,
            y0: -5.0,
            x1: 150.0,
            y1: 60.6,
        });
        assert_eq!(frame::scissor(&f), Some([10, 0, 90, 61]));
        let empty = fig_with_area(PixelRect {
            x0: 200.0,
            y0: 0.0,
            x1: 300.0,
            y1: 10.0,
        });
        assert_eq!(frame::scissor(&empty), None);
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
