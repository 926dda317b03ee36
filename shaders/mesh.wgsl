// 3D obstacles: instanced meshes (a finely tessellated unit sphere, a unit cube) with
// per-pixel Lambert + ambient shading identical to `model::shade`; depth tested and written.

struct MeshVertex {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct MeshIn {
    // World = offset + pos * scale (sphere: centre, radius; cuboid: min, max - min).
    @location(2) offset: vec3<f32>,
    @location(3) scale: vec3<f32>,
    // Straight-alpha base colour.
    @location(4) color: vec4<f32>,
};

struct MeshOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_mesh(v: MeshVertex, inst: MeshIn) -> MeshOut {
    let world = inst.offset + v.pos * inst.scale;
    var out: MeshOut;
    out.pos = g.clip * vec4<f32>(world, 1.0);
    // Uniform scale (sphere) or axis-aligned faces (cuboid): normals are unchanged.
    out.normal = v.normal;
    out.color = inst.color;
    return out;
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let s = g.light.w + (1.0 - g.light.w) * max(dot(n, g.light.xyz), 0.0);
    return vec4<f32>(in.color.rgb * s * in.color.a, in.color.a);
}
