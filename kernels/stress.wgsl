// stress.wgsl: at outputs and probe times, for a list of particles: the
// virial stress sigma = -1/(2V) sum f_IJ r r^T / |r| over intact bonds, the
// internal (bond) force, the strain energy share (half of each bond's
// k dL^2 / 2 plus T/2 sum_l (S_I^l)^2) and the kinetic energy.
// out[12 k + ...] = (sxx, szz, sxz, fx, fz, strain, kinetic, ux, uz, vx, vz, 0).
// CPU twin: CpuSolid::fields / sample / internal_forces.

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> v: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> ts: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> nbr_a: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> nbr_b: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read> intact: array<u32>;
@group(0) @binding(8) var<storage, read> pinfo: array<u32>;
@group(0) @binding(13) var<storage, read> idx: array<u32>;
@group(0) @binding(14) var<storage, read_write> out: array<f32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let k = linear_index(gid, nwg);
    if (k >= prm.count) {
        return;
    }
    let i = idx[prm.base + k];
    let ui = u[i];
    let m = intact[i];
    let a = nbr_a[i];
    let b = nbr_b[i];
    let mat = scene.materials[material_of(pinfo[i])];
    let tsi = ts[i];
    var st = vec3<f32>(0.0, 0.0, 0.0);
    var f = vec2<f32>(0.0, 0.0);
    var sums = vec2<f32>(0.0, 0.0);
    var e_bond = 0.0;
    for (var slot = 0u; slot < SLOTS; slot++) {
        if (((m >> slot) & 1u) == 0u) {
            continue;
        }
        let j = neighbour(a, b, slot);
        let l = layer_of(slot);
        let x = scene.slot[slot];
        let du = ui - u[j];
        let rv = x.xy + du;
        let len = sqrt(rv.x * rv.x + rv.y * rv.y);
        let dl = elongation(x.xy, x.z, du);
        let kk = series(mat.k[l], scene.materials[material_of(pinfo[j])].k[l]);
        let fb = -(kk * dl + tsi[l] + ts[j][l]);
        let c = fb / len;
        st += vec3<f32>(c * rv.x * rv.x, c * rv.y * rv.y, c * rv.x * rv.y);
        // The force stage's form (current length |X| + dL).
        f += fb / (x.z + dl) * rv;
        e_bond += 0.25 * kk * dl * dl;
        sums[l] += dl;
    }
    let w = -mat.inv_2v;
    let e_nl = 0.5 * mat.t * (sums.x * sums.x + sums.y * sums.y);
    let vi = v[i];
    let o = 12u * k;
    out[o] = w * st.x;
    out[o + 1u] = w * st.y;
    out[o + 2u] = w * st.z;
    out[o + 3u] = f.x;
    out[o + 4u] = f.y;
    out[o + 5u] = e_bond + e_nl;
    out[o + 6u] = 0.5 * mat.mass * (vi.x * vi.x + vi.y * vi.y);
    out[o + 7u] = ui.x;
    out[o + 8u] = ui.y;
    out[o + 9u] = vi.x;
    out[o + 10u] = vi.y;
    out[o + 11u] = 0.0;
}
