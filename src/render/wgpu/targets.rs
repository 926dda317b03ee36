//! Frame memory: vertex buffers that grow with the figure, the size-dependent render
//! targets, and reading the resolved image back with the 256-byte row alignment.

use std::time::Duration;

use super::WgpuRenderer;
use super::depth_resolve::DepthResolve;
use super::pipelines::{COLOR_FORMAT, DEPTH_FORMAT};
use crate::render::RenderError;

/// How long to wait for the GPU to finish one figure before reporting an error.
const GPU_TIMEOUT: Duration = Duration::from_secs(120);

/// A vertex buffer that grows (to the next power of two) when a frame needs more room, and
/// keeps a copy of what it holds: a frame writes only the blocks that changed since the last
/// one (an animation's obstacles are uploaded once, its tree only where it grew or was
/// rewired).
#[derive(Default)]
pub(super) struct GrowBuffer {
    pub(super) buffer: Option<wgpu::Buffer>,
    /// What the buffer holds from its start.
    shadow: Vec<u8>,
    /// Bytes written to the GPU since the renderer was made (for tests and benches).
    pub(super) written: u64,
}

/// Granularity of partial uploads, bytes (a multiple of `wgpu::COPY_BUFFER_ALIGNMENT`).
const BLOCK: usize = 4096;

impl GrowBuffer {
    pub(super) fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        bytes: &[u8],
        label: &str,
    ) {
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
            self.shadow.clear();
        }
        let Some(b) = &self.buffer else { return };
        // Runs of changed blocks, each written once.
        let mut start = None;
        let blocks = bytes.len().div_ceil(BLOCK);
        for k in 0..=blocks {
            let changed = k < blocks && {
                let (lo, hi) = (k * BLOCK, ((k + 1) * BLOCK).min(bytes.len()));
                self.shadow.get(lo..hi) != Some(&bytes[lo..hi])
            };
            match (changed, start) {
                (true, None) => start = Some(k),
                (false, Some(s)) => {
                    let (lo, hi) = (s * BLOCK, (k * BLOCK).min(bytes.len()));
                    queue.write_buffer(b, lo as u64, &bytes[lo..hi]);
                    self.written += (hi - lo) as u64;
                    start = None;
                }
                _ => {}
            }
        }
        self.shadow.clear();
        self.shadow.extend_from_slice(bytes);
    }
}

/// Size-dependent render targets and the readback buffer.
pub(super) struct Targets {
    /// Image width in pixels.
    pub(super) width: u32,
    /// Image height in pixels.
    pub(super) height: u32,
    /// The multisampled colour target (none when the adapter cannot multisample).
    pub(super) msaa: Option<wgpu::TextureView>,
    /// The single-sampled colour target that is read back.
    pub(super) resolve: wgpu::Texture,
    /// A view of `resolve`.
    pub(super) resolve_view: wgpu::TextureView,
    /// The depth buffer (3D figures drawn in one pass).
    pub(super) depth: wgpu::TextureView,
    /// A single-sampled depth buffer: 3D figures drawn without MSAA, and a layered frame's
    /// lines and markers (resolved from the [`LayerTargets`]' `depth`, `depth_resolve.rs`).
    pub(super) depth_single: wgpu::TextureView,
    /// The buffer `resolve` is copied into for mapping.
    pub(super) readback: wgpu::Buffer,
    /// Bytes per row in `readback` (a multiple of 256).
    pub(super) padded_bytes_per_row: u32,
    /// The solids of a 3D frame drawn in layers (`layered.rs`) without multisampling.
    pub(super) base: wgpu::Texture,
    /// A view of `base`.
    pub(super) base_view: wgpu::TextureView,
    /// What `base` or the [`LayerTargets`]' `base` (and `depth_single`) hold.
    pub(super) base_key: Option<super::layered::BaseKey>,
    /// The rectangle `[x, y, w, h]` of `depth_single` that holds the depth of the solids
    /// in `base` (`None`: none of it).
    pub(super) base_depth: Option<[u32; 4]>,
    /// The frame the targets hold (the next one may be drawn over it).
    pub(super) drawn: Option<super::incremental::Drawn>,
    /// The multisampled targets of a layered frame's solids (made for the first one).
    pub(super) layer: Option<LayerTargets>,
}

/// The multisampled targets of a layered 3D frame's solids (`layered.rs`), only as large as
/// the image up to the plot area's right and bottom edges: the solids are scissored to
/// the plot area, and multisampling (its clears, its resolve) costs by the target's area.
/// The viewport stays the image's, so every sample lies where a full-size target has it.
pub(super) struct LayerTargets {
    /// Width and height in pixels.
    pub(super) size: (u32, u32),
    /// The multisampled colour target.
    pub(super) msaa: wgpu::TextureView,
    /// The multisampled depth buffer.
    pub(super) depth: wgpu::TextureView,
    /// The bind group of `depth` for resolving it into the targets' `depth_single`.
    pub(super) depth_group: Option<wgpu::BindGroup>,
    /// The solids resolved (copied into the targets' `resolve` for every frame).
    pub(super) base: wgpu::Texture,
    /// A view of `base`.
    pub(super) base_view: wgpu::TextureView,
}

impl LayerTargets {
    fn new(
        device: &wgpu::Device,
        (width, height): (u32, u32),
        samples: u32,
        resolve_depth: Option<&DepthResolve>,
    ) -> LayerTargets {
        let texture = |label, samples, format, usage| {
            texture_2d(device, label, (width, height), samples, format, usage)
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let base = texture(
            "planfig layer base",
            1,
            COLOR_FORMAT,
            attach | wgpu::TextureUsages::COPY_SRC,
        );
        let msaa = texture("planfig layer msaa", samples, COLOR_FORMAT, attach);
        let depth = texture(
            "planfig layer depth",
            samples,
            DEPTH_FORMAT,
            attach | wgpu::TextureUsages::TEXTURE_BINDING,
        )
        .create_view(&Default::default());
        LayerTargets {
            size: (width, height),
            msaa: msaa.create_view(&Default::default()),
            depth_group: resolve_depth.map(|r| r.bind(device, &depth)),
            depth,
            base_view: base.create_view(&Default::default()),
            base,
        }
    }
}

impl Targets {
    fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Targets {
        let texture = |label, samples, format, usage| {
            texture_2d(device, label, (width, height), samples, format, usage)
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let copy = wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST;
        let resolve = texture("planfig resolve", 1, COLOR_FORMAT, attach | copy);
        let base = texture("planfig base", 1, COLOR_FORMAT, attach | copy);
        let msaa = (samples > 1).then(|| {
            texture("planfig msaa", samples, COLOR_FORMAT, attach).create_view(&Default::default())
        });
        let depth = texture("planfig depth", samples, DEPTH_FORMAT, attach)
            .create_view(&Default::default());
        let depth_single =
            texture("planfig depth", 1, DEPTH_FORMAT, attach).create_view(&Default::default());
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
            base_view: base.create_view(&Default::default()),
            base,
            base_key: None,
            base_depth: None,
            resolve,
            depth,
            depth_single,
            readback,
            padded_bytes_per_row,
            drawn: None,
            layer: None,
        }
    }
}

impl Targets {
    /// Records the copy of the single-sampled target into the readback buffer.
    pub(super) fn copy_out(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_bytes_per_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }
}

impl WgpuRenderer {
    /// The render targets for `width × height`, rebuilt when the size changed.
    pub(super) fn targets(&mut self, width: u32, height: u32) -> &Targets {
        if self
            .targets
            .as_ref()
            .is_none_or(|t| (t.width, t.height) != (width, height))
        {
            self.targets = Some(Targets::new(&self.device, width, height, self.samples));
        }
        self.targets.as_ref().expect("targets were just created")
    }

    /// Makes the targets' [`LayerTargets`] `size` (multisampled; the targets exist).
    pub(super) fn layer_targets(&mut self, size: (u32, u32)) {
        let (device, samples) = (&self.device, self.samples);
        if let Some(t) = self.targets.as_mut()
            && t.layer.as_ref().is_none_or(|l| l.size != size)
        {
            t.layer = Some(LayerTargets::new(
                device,
                size,
                samples,
                self.depth_resolve.as_ref(),
            ));
            t.base_key = None;
        }
    }

    /// Maps the readback buffer and copies it (without row padding) into an image.
    pub(super) fn read_back(&mut self) -> Result<image::RgbaImage, RenderError> {
        let clock = std::time::Instant::now();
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
        self.stats.wait_s += clock.elapsed().as_secs_f64();
        let clock = std::time::Instant::now();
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
        self.stats.copy_s += clock.elapsed().as_secs_f64();
        image::RgbaImage::from_raw(t.width, t.height, pixels)
            .ok_or_else(|| RenderError::Gpu("readback size mismatch".into()))
    }
}

/// A 2D texture of `size` pixels, one mip level.
fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    samples: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}
