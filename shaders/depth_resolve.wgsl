// The one-sample depth buffer of a layered 3D frame (src/render/wgpu/layered.rs) from its
// multisampled one: a full-screen triangle whose every pixel writes the second nearest of
// its four samples' depths (a pixel counts as covered when at least half of it is, as a
// one-sample rasterisation at its centre would about count it).

@group(0) @binding(0) var depth_ms: texture_depth_multisampled_2d;

@vertex
fn vs_resolve(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4<f32> {
    let x = f32((vi << 1u) & 2u);
    let y = f32(vi & 2u);
    return vec4<f32>(2.0 * x - 1.0, 1.0 - 2.0 * y, 0.0, 1.0);
}

@fragment
fn fs_resolve(@builtin(position) p: vec4<f32>) -> @builtin(frag_depth) f32 {
    let c = vec2<i32>(p.xy);
    let n = i32(textureNumSamples(depth_ms));
    var lo = 1.0;
    var second = 1.0;
    for (var s = 0; s < n; s++) {
        let d = textureLoad(depth_ms, c, s);
        second = min(second, max(lo, d));
        lo = min(lo, d);
    }
    return second;
}
