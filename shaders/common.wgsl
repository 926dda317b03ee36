// Shared declarations, prepended to every planfig wgpu shader.
//
// Colours are sRGB bytes / 255 ("sRGB byte space", no linearisation) and premultiplied
// by alpha on the CPU; every fragment shader returns premultiplied colour.

struct Globals {
    // World -> clip, from `View::clip_matrix(width, height)`.
    clip: mat4x4<f32>,
    // Image size in pixels.
    viewport: vec2<f32>,
    // Pixels per world unit (2D views; 1 in 3D).
    px_per_unit: f32,
    _pad: f32,
    // xyz: unit vector toward the light; w: ambient share (model::LIGHT_DIR, model::AMBIENT).
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

// Clip space -> (pixel x, pixel y with y down, NDC depth).
fn to_px(c: vec4<f32>) -> vec3<f32> {
    let n = c.xyz / c.w;
    return vec3<f32>((n.x + 1.0) * 0.5 * g.viewport.x, (1.0 - n.y) * 0.5 * g.viewport.y, n.z);
}

// Pixel position + NDC depth -> clip position.
fn px_to_clip(p: vec2<f32>, z: f32) -> vec4<f32> {
    return vec4<f32>(2.0 * p.x / g.viewport.x - 1.0, 1.0 - 2.0 * p.y / g.viewport.y, z, 1.0);
}

// Corner `i` (0..6) of a two-triangle quad spanning [-1, 1]^2.
fn corner(i: u32) -> vec2<f32> {
    var c = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    return c[i];
}

// Anti-aliased coverage of a pixel whose centre is `d` pixels outside an edge.
fn coverage(d: f32) -> f32 {
    return clamp(0.5 - d, 0.0, 1.0);
}

// Fill inside the signed distance `d` (pixels), with an optional outline of half width
// `half_w` centred on the edge drawn over it (premultiplied "over").
fn fill_and_stroke(d: f32, fill: vec4<f32>, stroke: vec4<f32>, half_w: f32) -> vec4<f32> {
    var out = fill * coverage(d);
    if (half_w > 0.0) {
        let cs = coverage(abs(d) - half_w);
        out = stroke * cs + out * (1.0 - stroke.a * cs);
    }
    return out;
}

// Signed distance to an axis-aligned box of half extent `h` centred at the origin.
fn box_sdf(q: vec2<f32>, h: vec2<f32>) -> f32 {
    let a = abs(q) - h;
    return length(max(a, vec2<f32>(0.0))) + min(max(a.x, a.y), 0.0);
}
