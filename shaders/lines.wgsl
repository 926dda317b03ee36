// Lines (segments and polyline pieces): one instance per segment, expanded in screen space
// to a quad around the capsule of the segment; the fragment shader's capsule distance gives
// round caps (so polylines have no gaps at joints) and an anti-aliased edge.

struct LineIn {
    @location(0) p0: vec3<f32>,
    @location(1) half_width: f32,
    @location(2) p1: vec3<f32>,
    @location(3) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) @interpolate(flat) a: vec2<f32>,
    @location(1) @interpolate(flat) b: vec2<f32>,
    @location(2) @interpolate(flat) half_width: f32,
    @location(3) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_line(@builtin(vertex_index) vi: u32, inst: LineIn) -> LineOut {
    let s0 = to_px(g.clip * vec4<f32>(inst.p0, 1.0));
    let s1 = to_px(g.clip * vec4<f32>(inst.p1, 1.0));
    let v = s1.xy - s0.xy;
    let len = length(v);
    var d = vec2<f32>(1.0, 0.0);
    if (len > 1e-6) {
        d = v / len;
    }
    let n = vec2<f32>(-d.y, d.x);
    let c = corner(vi);
    let ext = inst.half_width + 1.0;
    let end = select(s0, s1, c.x > 0.0);
    let p = end.xy + d * (c.x * ext) + n * (c.y * ext);
    var out: LineOut;
    out.pos = px_to_clip(p, end.z);
    out.a = s0.xy;
    out.b = s1.xy;
    out.half_width = inst.half_width;
    out.color = inst.color;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    let p = in.pos.xy;
    let ab = in.b - in.a;
    let l2 = dot(ab, ab);
    var h = 0.0;
    if (l2 > 0.0) {
        h = clamp(dot(p - in.a, ab) / l2, 0.0, 1.0);
    }
    let cov = coverage(length(p - in.a - ab * h) - in.half_width);
    if (cov <= 0.0) {
        discard;
    }
    return in.color * cov;
}
