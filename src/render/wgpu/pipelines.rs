//! Shader modules and render pipelines (created once per device and cached).

use std::borrow::Cow;
use std::mem::{offset_of, size_of};

use wgpu::{
    BindGroupLayout, BlendState, ColorTargetState, ColorWrites, CompareFunction, DepthStencilState,
    Device, Face, FragmentState, MultisampleState, PipelineCompilationOptions, PrimitiveState,
    RenderPipeline, RenderPipelineDescriptor, ShaderModule, TextureFormat, VertexAttribute,
    VertexBufferLayout, VertexFormat, VertexState, VertexStepMode,
};

use super::instances::{
    CapsuleInstance, ImageInstance, LineInstance, MarkerInstance, MeshInstance, ShapeInstance,
};
use super::mesh::MeshVertex;

/// Colour target format: plain (non-sRGB) RGBA8, so shader outputs of `byte / 255` come
/// back as the same bytes ("sRGB byte space", like plotters).
pub const COLOR_FORMAT: TextureFormat = TextureFormat::Rgba8Unorm;
/// Depth buffer format.
pub const DEPTH_FORMAT: TextureFormat = TextureFormat::Depth32Float;

/// How a pipeline uses the depth buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Depth {
    /// 2D: painter's order only, no depth attachment (saves clearing it).
    None,
    /// 3D overlays (lines, markers): hidden behind obstacles, but do not hide each other.
    Test,
    /// 3D solids: depth tested and written.
    TestWrite,
    /// 3D translucent solids: hidden behind what is nearer or at the same depth (an opaque
    /// pose drawn over a ghost in the same place), not written.
    TestLess,
}

/// All pipelines of the renderer.
pub struct Pipelines {
    /// Lines: `[2D (no depth attachment), 3D]`.
    pub lines: [RenderPipeline; 2],
    /// Clearing the scissor rectangle: `[2D (no depth attachment), 3D]`.
    pub clear: [RenderPipeline; 2],
    /// Markers: `[2D (no depth attachment), 3D]`.
    pub markers: [RenderPipeline; 2],
    /// 2D discs and rectangles (no depth attachment).
    pub shapes: RenderPipeline,
    /// 3D spheres and cuboids (depth tested and written).
    pub mesh: RenderPipeline,
    /// Capsules, back faces culled: `[2D (no depth attachment), 3D opaque (depth tested and
    /// written), 3D translucent (depth tested strictly, not written)]`.
    pub capsules: [RenderPipeline; 3],
    /// 2D raster layers (no depth attachment; bind group 1 holds the texture).
    pub image: RenderPipeline,
}

fn module(device: &Device, label: &str, body: &'static str) -> ShaderModule {
    let source = format!("{}\n{}", include_str!("../../../shaders/common.wgsl"), body);
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(source)),
    })
}

fn attr(shader_location: u32, format: VertexFormat, offset: usize) -> VertexAttribute {
    VertexAttribute {
        format,
        offset: offset as u64,
        shader_location,
    }
}

fn instance_layout<T>(attributes: &[VertexAttribute]) -> VertexBufferLayout<'_> {
    VertexBufferLayout {
        array_stride: size_of::<T>() as u64,
        step_mode: VertexStepMode::Instance,
        attributes,
    }
}

struct Stage<'a> {
    module: &'a ShaderModule,
    vs: &'a str,
    fs: &'a str,
    buffers: &'a [Option<VertexBufferLayout<'a>>],
    /// Faces to cull (closed meshes whose every pixel must be drawn once).
    cull: Option<Face>,
}

impl Pipelines {
    /// The layout of bind group 0: the `Globals` uniform block.
    pub fn globals_layout(device: &Device) -> BindGroupLayout {
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("planfig globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        })
    }

    /// The layout of bind group 1 of the image pipeline: one raster's texture, read with
    /// `textureLoad` (no sampler).
    pub fn image_layout(device: &Device) -> BindGroupLayout {
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("planfig raster"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        })
    }

    /// Compiles the shaders and builds every pipeline for `samples`-fold MSAA.
    pub fn new(
        device: &Device,
        globals_layout: &BindGroupLayout,
        image_layout: &BindGroupLayout,
        samples: u32,
    ) -> Pipelines {
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("planfig layout"),
            bind_group_layouts: &[Some(globals_layout)],
            immediate_size: 0,
        });
        let image_pipeline_layout =
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("planfig image layout"),
                bind_group_layouts: &[Some(globals_layout), Some(image_layout)],
                immediate_size: 0,
            });
        let make_in =
            |layout: &wgpu::PipelineLayout, stage: &Stage<'_>, depth: Depth, label: &str| {
                device.create_render_pipeline(&RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(layout),
                    vertex: VertexState {
                        module: stage.module,
                        entry_point: Some(stage.vs),
                        compilation_options: PipelineCompilationOptions::default(),
                        buffers: stage.buffers,
                    },
                    primitive: PrimitiveState {
                        cull_mode: stage.cull,
                        ..PrimitiveState::default()
                    },
                    depth_stencil: (depth != Depth::None).then(|| DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(depth == Depth::TestWrite),
                        depth_compare: Some(if depth == Depth::TestLess {
                            CompareFunction::Less
                        } else {
                            CompareFunction::LessEqual
                        }),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: MultisampleState {
                        count: samples,
                        mask: !0,
                        alpha_to_coverage_enabled: false,
                    },
                    fragment: Some(FragmentState {
                        module: stage.module,
                        entry_point: Some(stage.fs),
                        compilation_options: PipelineCompilationOptions::default(),
                        targets: &[Some(ColorTargetState {
                            format: COLOR_FORMAT,
                            blend: Some(BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                            write_mask: ColorWrites::ALL,
                        })],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        let make =
            |stage: &Stage<'_>, depth: Depth, label: &str| make_in(&layout, stage, depth, label);

        use VertexFormat::{Float32, Float32x2, Float32x3, Float32x4, Uint32};
        let line_attrs = [
            attr(0, Float32x3, offset_of!(LineInstance, p0)),
            attr(1, Float32, offset_of!(LineInstance, half_width)),
            attr(2, Float32x3, offset_of!(LineInstance, p1)),
            attr(3, Float32x4, offset_of!(LineInstance, color)),
        ];
        let lines_module = module(
            device,
            "planfig lines",
            include_str!("../../../shaders/lines.wgsl"),
        );
        let lines = Stage {
            module: &lines_module,
            vs: "vs_line",
            fs: "fs_line",
            buffers: &[Some(instance_layout::<LineInstance>(&line_attrs))],
            cull: None,
        };

        let marker_attrs = [
            attr(0, Float32x3, offset_of!(MarkerInstance, pos)),
            attr(1, Float32, offset_of!(MarkerInstance, radius)),
            attr(2, Float32x4, offset_of!(MarkerInstance, fill)),
            attr(3, Float32x4, offset_of!(MarkerInstance, outline)),
            attr(4, Uint32, offset_of!(MarkerInstance, shape)),
            attr(5, Float32, offset_of!(MarkerInstance, outline_half)),
        ];
        let markers_module = module(
            device,
            "planfig markers",
            include_str!("../../../shaders/markers.wgsl"),
        );
        let markers = Stage {
            module: &markers_module,
            vs: "vs_marker",
            fs: "fs_marker",
            buffers: &[Some(instance_layout::<MarkerInstance>(&marker_attrs))],
            cull: None,
        };

        let shape_attrs = [
            attr(0, Float32x2, offset_of!(ShapeInstance, a)),
            attr(1, Float32x2, offset_of!(ShapeInstance, b)),
            attr(2, Float32x4, offset_of!(ShapeInstance, fill)),
            attr(3, Float32x4, offset_of!(ShapeInstance, stroke)),
            attr(4, Uint32, offset_of!(ShapeInstance, kind)),
            attr(5, Float32, offset_of!(ShapeInstance, stroke_half)),
            attr(6, Float32x2, offset_of!(ShapeInstance, turn)),
        ];
        let shapes_module = module(
            device,
            "planfig shapes",
            include_str!("../../../shaders/shapes2d.wgsl"),
        );
        let shapes = Stage {
            module: &shapes_module,
            vs: "vs_shape",
            fs: "fs_shape",
            buffers: &[Some(instance_layout::<ShapeInstance>(&shape_attrs))],
            cull: None,
        };

        let vertex_attrs = [
            attr(0, Float32x3, offset_of!(MeshVertex, pos)),
            attr(1, Float32x3, offset_of!(MeshVertex, normal)),
        ];
        let mesh_attrs = [
            attr(2, Float32x3, offset_of!(MeshInstance, offset)),
            attr(3, Float32x3, offset_of!(MeshInstance, scale)),
            attr(4, Float32x4, offset_of!(MeshInstance, color)),
        ];
        // Shared by the meshes and the capsules.
        let mesh_vertex_layout = VertexBufferLayout {
            array_stride: size_of::<MeshVertex>() as u64,
            step_mode: VertexStepMode::Vertex,
            attributes: &vertex_attrs,
        };
        let mesh_module = module(
            device,
            "planfig mesh",
            include_str!("../../../shaders/mesh.wgsl"),
        );
        let mesh = Stage {
            module: &mesh_module,
            vs: "vs_mesh",
            fs: "fs_mesh",
            buffers: &[
                Some(mesh_vertex_layout.clone()),
                Some(instance_layout::<MeshInstance>(&mesh_attrs)),
            ],
            cull: None,
        };

        let capsule_attrs = [
            attr(2, Float32x4, offset_of!(CapsuleInstance, color)),
            attr(3, Float32x3, offset_of!(CapsuleInstance, a)),
            attr(4, Float32, offset_of!(CapsuleInstance, radius)),
            attr(5, Float32x3, offset_of!(CapsuleInstance, b)),
            attr(6, Float32x3, offset_of!(CapsuleInstance, x_axis)),
            attr(7, Float32x3, offset_of!(CapsuleInstance, y_axis)),
            attr(8, Float32x3, offset_of!(CapsuleInstance, z_axis)),
        ];
        // The capsule shader reuses the mesh shader's vertex input, output and fragment.
        let capsule_module = module(
            device,
            "planfig capsule",
            concat!(
                include_str!("../../../shaders/mesh.wgsl"),
                include_str!("../../../shaders/capsule.wgsl")
            ),
        );
        let capsule = Stage {
            module: &capsule_module,
            vs: "vs_capsule",
            fs: "fs_mesh",
            buffers: &[
                Some(mesh_vertex_layout),
                Some(instance_layout::<CapsuleInstance>(&capsule_attrs)),
            ],
            cull: Some(Face::Back),
        };

        let image_attrs = [
            attr(0, Float32x2, offset_of!(ImageInstance, lo)),
            attr(1, Float32x2, offset_of!(ImageInstance, hi)),
        ];
        let image_module = module(
            device,
            "planfig image",
            include_str!("../../../shaders/image.wgsl"),
        );
        let image = Stage {
            module: &image_module,
            vs: "vs_image",
            fs: "fs_image",
            buffers: &[Some(instance_layout::<ImageInstance>(&image_attrs))],
            cull: None,
        };

        Pipelines {
            clear: super::incremental::clear_pipelines(device, samples),
            image: make_in(&image_pipeline_layout, &image, Depth::None, "planfig image"),
            lines: [
                make(&lines, Depth::None, "planfig lines 2d"),
                make(&lines, Depth::Test, "planfig lines 3d"),
            ],
            markers: [
                make(&markers, Depth::None, "planfig markers 2d"),
                make(&markers, Depth::Test, "planfig markers 3d"),
            ],
            shapes: make(&shapes, Depth::None, "planfig shapes"),
            mesh: make(&mesh, Depth::TestWrite, "planfig mesh"),
            capsules: [
                make(&capsule, Depth::None, "planfig capsules 2d"),
                make(&capsule, Depth::TestWrite, "planfig capsules opaque"),
                make(&capsule, Depth::TestLess, "planfig capsules translucent"),
            ],
        }
    }
}
