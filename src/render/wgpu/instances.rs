//! The per-instance records of the wgpu pipelines, laid out as the vertex layouts in
//! `pipelines.rs` and the shaders expect them.

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3, Vec4};

/// One line segment (a tree edge or a polyline piece).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineInstance {
    /// First end point (world).
    pub p0: Vec3,
    /// Half the drawn width in pixels (at least 0.5).
    pub half_width: f32,
    /// Second end point (world).
    pub p1: Vec3,
    /// Padding.
    pub _pad: f32,
    /// Premultiplied colour.
    pub color: Vec4,
}

/// One marker.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MarkerInstance {
    /// Position (world).
    pub pos: Vec3,
    /// Radius (circle) or half side (square) in pixels.
    pub radius: f32,
    /// Premultiplied fill.
    pub fill: Vec4,
    /// Premultiplied outline (zero when none).
    pub outline: Vec4,
    /// 0 = circle, 1 = square.
    pub shape: u32,
    /// Half the outline width in pixels (0 when none).
    pub outline_half: f32,
    /// Padding.
    pub _pad: [f32; 2],
}

/// One 2D obstacle (disc, rectangle or turned rectangle).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ShapeInstance {
    /// Disc and turned rectangle: centre; rectangle: lower corner (world).
    pub a: Vec2,
    /// Disc: `[radius, 0]`; rectangle: upper corner; turned rectangle: half sides (world).
    pub b: Vec2,
    /// Premultiplied fill.
    pub fill: Vec4,
    /// Premultiplied stroke.
    pub stroke: Vec4,
    /// 0 = disc, 1 = rectangle, 2 = turned rectangle.
    pub kind: u32,
    /// Half the stroke width in pixels.
    pub stroke_half: f32,
    /// The turned rectangle's `[cos, sin]` of its angle (`[1, 0]` for the others).
    pub turn: [f32; 2],
}

/// One 3D obstacle: world = `offset + mesh_position * scale`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct MeshInstance {
    /// Straight-alpha base colour (shaded, then premultiplied, in the shader); first, so
    /// that it sits on a 16-byte boundary.
    pub color: Vec4,
    /// Translation (sphere centre; cuboid lower corner).
    pub offset: Vec3,
    /// Per-axis scale (sphere radius; cuboid size).
    pub scale: Vec3,
    /// Padding.
    pub _pad: [f32; 2],
}

/// One raster layer: the world rectangle its texture covers.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ImageInstance {
    /// Lower-left corner (world).
    pub lo: Vec2,
    /// Upper-right corner (world).
    pub hi: Vec2,
}

/// One capsule: world = `mix(a, b, end) + radius · [x y z] · local` for a vertex of the unit
/// capsule mesh (`capsule.rs`), whose `end` (0 at `a`, 1 at `b`) and cap offset `local.z`
/// come from its position along the axis. The axes are a right-handed orthonormal basis
/// with `z` along `b − a`, so the mesh keeps its winding (front faces outward).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct CapsuleInstance {
    /// Straight-alpha base colour (shaded, then premultiplied, in the shader).
    pub color: Vec4,
    /// First end point (world).
    pub a: Vec3,
    /// Radius in world units.
    pub radius: f32,
    /// Second end point (world).
    pub b: Vec3,
    /// Padding.
    pub _pad0: f32,
    /// Basis x axis (unit, perpendicular to the segment).
    pub x_axis: Vec3,
    /// Padding.
    pub _pad1: f32,
    /// Basis y axis (unit, `z × x`).
    pub y_axis: Vec3,
    /// Padding.
    pub _pad2: f32,
    /// Basis z axis (unit, along `b − a`).
    pub z_axis: Vec3,
    /// Padding.
    pub _pad3: f32,
}

// Instance strides as the vertex layouts in `pipelines.rs` expect them (no hidden padding:
// `Pod` would not derive otherwise).
const _: () = assert!(size_of::<LineInstance>() == 48);
const _: () = assert!(size_of::<MarkerInstance>() == 64);
const _: () = assert!(size_of::<ShapeInstance>() == 64);
const _: () = assert!(size_of::<MeshInstance>() == 48);
const _: () = assert!(size_of::<ImageInstance>() == 16);
const _: () = assert!(size_of::<CapsuleInstance>() == 96);
