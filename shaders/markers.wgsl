// Markers: one screen-space quad per point, a circle or square SDF with an optional
// outline centred on the edge.

struct MarkerIn {
    @location(0) pos: vec3<f32>,
    @location(1) radius: f32,
    @location(2) fill: vec4<f32>,
    @location(3) outline: vec4<f32>,
    @location(4) shape: u32,
    @location(5) outline_half: f32,
};

struct MarkerOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) @interpolate(flat) center: vec2<f32>,
    @location(1) @interpolate(flat) radius: f32,
    @location(2) @interpolate(flat) fill: vec4<f32>,
    @location(3) @interpolate(flat) outline: vec4<f32>,
    @location(4) @interpolate(flat) shape: u32,
    @location(5) @interpolate(flat) outline_half: f32,
};

@vertex
fn vs_marker(@builtin(vertex_index) vi: u32, inst: MarkerIn) -> MarkerOut {
    let s = to_px(g.clip * vec4<f32>(inst.pos, 1.0));
    // A square's corner lies sqrt(2) * radius out, but the quad is axis-aligned too.
    let ext = inst.radius + inst.outline_half + 1.0;
    var out: MarkerOut;
    out.pos = px_to_clip(s.xy + corner(vi) * ext, s.z);
    out.center = s.xy;
    out.radius = inst.radius;
    out.fill = inst.fill;
    out.outline = inst.outline;
    out.shape = inst.shape;
    out.outline_half = inst.outline_half;
    return out;
}

@fragment
fn fs_marker(in: MarkerOut) -> @location(0) vec4<f32> {
    let q = in.pos.xy - in.center;
    var d: f32;
    if (in.shape == 0u) {
        d = length(q) - in.radius;
    } else {
        d = box_sdf(q, vec2<f32>(in.radius));
    }
    let c = fill_and_stroke(d, in.fill, in.outline, in.outline_half);
    if (c.a <= 0.0) {
        discard;
    }
    return c;
}
