// 2D raster layers (occupancy grids): a world-space quad over the raster's extent, each
// pixel showing the texel its centre falls in (nearest, by textureLoad: no filtering, no
// sampler). Texels are straight-alpha sRGB bytes; the output is premultiplied.

struct ImageIn {
    // Lower-left world corner.
    @location(0) lo: vec2<f32>,
    // Upper-right world corner.
    @location(1) hi: vec2<f32>,
};

struct ImageOut {
    @builtin(position) pos: vec4<f32>,
    // Texel-space fraction: (0, 0) at the top-left (lo.x, hi.y), (1, 1) at (hi.x, lo.y).
    @location(0) uv: vec2<f32>,
};

@group(1) @binding(0) var texels: texture_2d<f32>;

@vertex
fn vs_image(@builtin(vertex_index) vi: u32, inst: ImageIn) -> ImageOut {
    let t = 0.5 * (corner(vi) + vec2<f32>(1.0));
    let world = mix(inst.lo, inst.hi, t);
    var out: ImageOut;
    out.pos = g.clip * vec4<f32>(world, 0.0, 1.0);
    out.uv = vec2<f32>(t.x, 1.0 - t.y);
    return out;
}

@fragment
fn fs_image(in: ImageOut) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(texels));
    let texel = vec2<i32>(clamp(floor(in.uv * size), vec2<f32>(0.0), size - vec2<f32>(1.0)));
    let c = textureLoad(texels, texel, 0);
    if (c.a <= 0.0) {
        discard;
    }
    return vec4<f32>(c.rgb * c.a, c.a);
}
