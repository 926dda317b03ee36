//! Opening the adapter and the device, building everything device-wide (pipelines, the
//! uniform buffer, the static meshes), and watching the device for errors and loss.

use std::sync::{Arc, Mutex};

use wgpu::util::DeviceExt;

use super::frame::Globals;
use super::pipelines::{COLOR_FORMAT, DEPTH_FORMAT, Pipelines};
use super::targets::GrowBuffer;
use super::{WgpuRenderer, capsule, mesh};
use crate::render::{NO_GPU_ENV, RenderError, gpu_disabled_by_env};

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

impl WgpuRenderer {
    /// Opens an adapter and a device (headless) and builds the pipelines.
    ///
    /// Fails with [`RenderError::NoAdapter`] when no adapter or device is available, or when
    /// [`NO_GPU_ENV`] disables the GPU (then it is not touched at all, see
    /// [`gpu_disabled_by_env`]).
    pub fn new() -> Result<WgpuRenderer, RenderError> {
        if gpu_disabled_by_env().is_some() {
            return Err(RenderError::NoAdapter(format!("disabled by {NO_GPU_ENV}")));
        }
        let adapter = open_adapter()?;
        // A software rasteriser (lavapipe, SwiftShader) spends most of a 2D frame on
        // multisampling that the 2D primitives' own anti-aliasing makes invisible.
        let software = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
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
        let image_layout = Pipelines::image_layout(&device);
        let pipelines = Pipelines::new(&device, &globals_layout, &image_layout, samples);
        let pipelines_single = Pipelines::new(&device, &globals_layout, &image_layout, 1);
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
        let sphere_indices = mesh::MESH_LODS
            .iter()
            .map(|&segments| meshes.append(&mesh::unit_sphere(segments)))
            .collect();
        let capsule_indices = mesh::MESH_LODS
            .iter()
            .map(|&segments| meshes.append(&capsule::unit_capsule(segments)))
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
        let depth_resolve = (samples > 1).then(|| super::depth_resolve::DepthResolve::new(&device));
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::NoAdapter(format!("device setup failed: {e}")));
        }
        Ok(WgpuRenderer {
            device,
            queue,
            info: adapter.get_info(),
            samples,
            incremental: true,
            dirty_margin: super::incremental::MARGIN,
            incremental_frames: 0,
            msaa_3d: true,
            layered: true,
            stats: Default::default(),
            msaa_2d: !software,
            pipelines,
            pipelines_single,
            depth_resolve,
            globals,
            bind_group,
            mesh_vertices,
            mesh_indices,
            sphere_indices,
            capsule_indices,
            cube_indices,
            lines: GrowBuffer::default(),
            markers: GrowBuffer::default(),
            shapes: GrowBuffer::default(),
            meshes: GrowBuffer::default(),
            capsules: GrowBuffer::default(),
            images: GrowBuffer::default(),
            solid_vertices: GrowBuffer::default(),
            image_layout,
            raster_cache: Vec::new(),
            trees: Vec::new(),
            tree_bounds: true,
            depth_rect_check: true,
            raster_edge_check: true,
            targets: None,
            uncaptured,
            lost,
        })
    }

    /// An error when the device was lost or reported an error outside any error scope.
    pub(super) fn check_device(&self) -> Result<(), RenderError> {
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
}
