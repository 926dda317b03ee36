// Capsules: instances of the unit capsule mesh (`src/render/wgpu/capsule.rs`), shaded like
// the other meshes (this follows mesh.wgsl, whose `MeshVertex`, `MeshOut` and `fs_mesh` it
// uses). A vertex's z runs from -1 (the pole at a) through the cylinder [0, 1] to 2 (the
// pole at b): it sits at mix(a, b, clamp(z, 0, 1)) plus the radius times its offset in the
// capsule's frame, so the caps stay round at any length.

struct CapsuleIn {
    // Straight-alpha base colour.
    @location(2) color: vec4<f32>,
    @location(3) a: vec3<f32>,
    @location(4) radius: f32,
    @location(5) b: vec3<f32>,
    // A right-handed orthonormal frame, z along b - a.
    @location(6) x_axis: vec3<f32>,
    @location(7) y_axis: vec3<f32>,
    @location(8) z_axis: vec3<f32>,
};

@vertex
fn vs_capsule(v: MeshVertex, inst: CapsuleIn) -> MeshOut {
    let end = clamp(v.pos.z, 0.0, 1.0);
    let frame = mat3x3<f32>(inst.x_axis, inst.y_axis, inst.z_axis);
    let offset = vec3<f32>(v.pos.x, v.pos.y, v.pos.z - end);
    let world = mix(inst.a, inst.b, end) + frame * offset * inst.radius;
    var out: MeshOut;
    out.pos = g.clip * vec4<f32>(world, 1.0);
    // A rotation: normals turn with the frame.
    out.normal = frame * v.normal;
    out.color = inst.color;
    return out;
}
