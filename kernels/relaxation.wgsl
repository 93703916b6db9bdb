// relaxation.wgsl: sums the force stage's per-workgroup partials (one
// workgroup, strided loop then a tree) into state[1] = (u.F_int, m|u|^2,
// residual^2, reference^2) and, for adaptive dynamic relaxation, sets the
// damping coefficient of the next force stage (Underwood: c = 2 omega_min,
// omega_min^2 = -u.F_int / m|u|^2, bounded by damping_max) in state[0].x.
// CPU twin: the adaptive update in CpuSolid::bond_force.

@group(0) @binding(11) var<storage, read> partials: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> state: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(local_invocation_index) lid: u32) {
    var r = vec4<f32>(0.0, 0.0, 0.0, 0.0);
    for (var k = lid; k < prm.count; k += WG) {
        r += partials[k];
    }
    let sums = workgroup_sum(lid, r);
    if (lid == 0u) {
        state[1] = sums;
        if ((prm.flags & FLAG_ADAPTIVE) != 0u && sums.y > 0.0) {
            let w2 = max(-sums.x / sums.y, 0.0);
            state[0].x = min(2.0 * sqrt(w2), prm.damping_max);
        }
    }
}
