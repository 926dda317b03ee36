// 2D obstacles: discs and rectangles on world-space quads, exact SDF edges (anti-aliased)
// with a stroke centred on the edge.

struct ShapeIn {
    // Disc: centre; rectangle: lower corner.
    @location(0) a: vec2<f32>,
    // Disc: (radius, unused); rectangle: upper corner.
    @location(1) b: vec2<f32>,
    @location(2) fill: vec4<f32>,
    @location(3) stroke: vec4<f32>,
    // 0 = disc, 1 = rectangle.
    @location(4) kind: u32,
    @location(5) stroke_half: f32,
};

struct ShapeOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) world: vec2<f32>,
    @location(1) @interpolate(flat) center: vec2<f32>,
    // Disc: (radius, radius); rectangle: half extent.
    @location(2) @interpolate(flat) half_size: vec2<f32>,
    @location(3) @interpolate(flat) fill: vec4<f32>,
    @location(4) @interpolate(flat) stroke: vec4<f32>,
    @location(5) @interpolate(flat) kind: u32,
    @location(6) @interpolate(flat) stroke_half: f32,
};

@vertex
fn vs_shape(@builtin(vertex_index) vi: u32, inst: ShapeIn) -> ShapeOut {
    var center = inst.a;
    var half_size = vec2<f32>(inst.b.x);
    if (inst.kind == 1u) {
        center = 0.5 * (inst.a + inst.b);
        half_size = 0.5 * abs(inst.b - inst.a);
    }
    let margin = (inst.stroke_half + 1.5) / g.px_per_unit;
    let world = center + corner(vi) * (half_size + vec2<f32>(margin));
    var out: ShapeOut;
    out.pos = g.clip * vec4<f32>(world, 0.0, 1.0);
    out.world = world;
    out.center = center;
    out.half_size = half_size;
    out.fill = inst.fill;
    out.stroke = inst.stroke;
    out.kind = inst.kind;
    out.stroke_half = inst.stroke_half;
    return out;
}

@fragment
fn fs_shape(in: ShapeOut) -> @location(0) vec4<f32> {
    let q = in.world - in.center;
    var d: f32;
    if (in.kind == 0u) {
        d = length(q) - in.half_size.x;
    } else {
        d = box_sdf(q, in.half_size);
    }
    let c = fill_and_stroke(d * g.px_per_unit, in.fill, in.stroke, in.stroke_half);
    if (c.a <= 0.0) {
        discard;
    }
    return c;
}
