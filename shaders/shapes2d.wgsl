// 2D obstacles: discs, rectangles and turned rectangles on world-space quads, exact SDF
// edges (anti-aliased) with a stroke centred on the edge.

struct ShapeIn {
    // Disc and turned rectangle: centre; rectangle: lower corner.
    @location(0) a: vec2<f32>,
    // Disc: (radius, unused); rectangle: upper corner; turned rectangle: half sides.
    @location(1) b: vec2<f32>,
    @location(2) fill: vec4<f32>,
    @location(3) stroke: vec4<f32>,
    // 0 = disc, 1 = rectangle, 2 = turned rectangle.
    @location(4) kind: u32,
    @location(5) stroke_half: f32,
    // (cos, sin) of the turned rectangle's angle; (1, 0) otherwise.
    @location(6) turn: vec2<f32>,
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
    @location(7) @interpolate(flat) turn: vec2<f32>,
};

@vertex
fn vs_shape(@builtin(vertex_index) vi: u32, inst: ShapeIn) -> ShapeOut {
    var center = inst.a;
    var half_size = vec2<f32>(inst.b.x);
    if (inst.kind == 1u) {
        center = 0.5 * (inst.a + inst.b);
        half_size = 0.5 * abs(inst.b - inst.a);
    } else if (inst.kind == 2u) {
        half_size = inst.b;
    }
    let margin = (inst.stroke_half + 1.5) / g.px_per_unit;
    let local = corner(vi) * (half_size + vec2<f32>(margin));
    let c = inst.turn.x;
    let s = inst.turn.y;
    let world = center + vec2<f32>(c * local.x - s * local.y, s * local.x + c * local.y);
    var out: ShapeOut;
    out.pos = g.clip * vec4<f32>(world, 0.0, 1.0);
    out.world = world;
    out.center = center;
    out.half_size = half_size;
    out.fill = inst.fill;
    out.stroke = inst.stroke;
    out.kind = inst.kind;
    out.stroke_half = inst.stroke_half;
    out.turn = inst.turn;
    return out;
}

@fragment
fn fs_shape(in: ShapeOut) -> @location(0) vec4<f32> {
    let w = in.world - in.center;
    // Into the rectangle's own axes (the identity for the unturned shapes).
    let q = vec2<f32>(in.turn.x * w.x + in.turn.y * w.y, -in.turn.y * w.x + in.turn.x * w.y);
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
