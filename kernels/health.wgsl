// health.wgsl: per workgroup, the largest |v|^2 and its particle, and the
// first particle with a NaN or infinite displacement or velocity
// (0xffffffff when none); the host finishes the reduction over workgroups.
// CPU twin: CpuSolid::max_speed / first_non_finite.

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> v: array<vec2<f32>>;
@group(0) @binding(11) var<storage, read_write> partials: array<vec4<u32>>;

var<workgroup> vmax: array<vec2<u32>, WG>;
var<workgroup> bad: array<u32, WG>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    let i = linear_index(gid, nwg);
    var speed2 = 0.0;
    var first = 0xffffffffu;
    if (i < scene.n) {
        let ui = u[i];
        let vi = v[i];
        if (non_finite(ui.x) || non_finite(ui.y) || non_finite(vi.x) || non_finite(vi.y)) {
            first = i;
        } else {
            speed2 = vi.x * vi.x + vi.y * vi.y;
        }
    }
    // Non-negative floats order like their bit patterns.
    vmax[lid] = vec2<u32>(bitcast<u32>(speed2), min(i, scene.n));
    bad[lid] = first;
    workgroupBarrier();
    for (var s = WG / 2u; s > 0u; s = s / 2u) {
        if (lid < s) {
            let o = vmax[lid + s];
            let c = vmax[lid];
            if (o.x > c.x || (o.x == c.x && o.y < c.y)) {
                vmax[lid] = o;
            }
            bad[lid] = min(bad[lid], bad[lid + s]);
        }
        workgroupBarrier();
    }
    if (lid == 0u) {
        partials[wid.x + wid.y * nwg.x] = vec4<u32>(vmax[0].x, vmax[0].y, bad[0], 0u);
    }
}
