// bond_force.wgsl: stage 2 of the LPM step. Bond forces
// f_IJ = -(1 - D_IJ) [k dL + T_I S_I^l + T_J S_J^l] along the current bond,
// external loads per load group, gravity and mass-proportional damping
// -> accelerations. With FRACTURE the same pass evaluates the virial stress
// and flags particles whose sigma_1 exceeds their material's threshold
// (appended to the failure log with the step index). With FLAG_REDUCE each
// workgroup writes its partial sums (u.F_int, m|u|^2, residual^2,
// reference^2) for the relaxation stage. CPU twin: CpuSolid::bond_force.

override FRACTURE: bool = false;

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> v: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> acc: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> ts: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> nbr_a: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> nbr_b: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read> intact: array<u32>;
@group(0) @binding(8) var<storage, read> pinfo: array<u32>;
@group(0) @binding(9) var<storage, read_write> failed: array<u32>;
// [0]: number of entries; then (particle, step) pairs.
@group(0) @binding(10) var<storage, read_write> fail_log: array<atomic<u32>>;
@group(0) @binding(11) var<storage, read_write> partials: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read> state: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>,
        @builtin(local_invocation_index) lid: u32, @builtin(workgroup_id) wid: vec3<u32>) {
    let i = linear_index(gid, nwg);
    var r = vec4<f32>(0.0, 0.0, 0.0, 0.0);
    if (i < scene.n) {
        let ui = u[i];
        let m = intact[i];
        let a = nbr_a[i];
        let b = nbr_b[i];
        let mi = pinfo[i];
        let mat = scene.materials[material_of(mi)];
        let tsi = ts[i];
        var f = vec2<f32>(0.0, 0.0);
        var st = vec3<f32>(0.0, 0.0, 0.0);
        for (var slot = 0u; slot < SLOTS; slot++) {
            let j = neighbour(a, b, slot);
            let l = layer_of(slot);
            let x = scene.slot[slot];
            let du = ui - u[j];
            let dl = elongation(x.xy, x.z, du);
            let rv = x.xy + du;
            let len = x.z + dl;
            let on = select(0.0, 1.0, ((m >> slot) & 1u) == 1u);
            var k = mat.k[l];
            if (scene.uniform_k == 0u) {
                k = series(k, scene.materials[material_of(pinfo[j])].k[l]);
            }
            let fs = -(on * (k * dl + tsi[l] + ts[j][l])) / len;
            f += fs * rv;
            if (FRACTURE) {
                st += vec3<f32>(fs * rv.x * rv.x, fs * rv.y * rv.y, fs * rv.x * rv.y);
            }
        }
        if (FRACTURE) {
            let w = -mat.inv_2v;
            let sxx = w * st.x;
            let szz = w * st.y;
            let sxz = w * st.z;
            let c = 0.5 * (sxx + szz);
            let d = 0.5 * (sxx - szz);
            let s1 = c + sqrt(d * d + sxz * sxz);
            var flag = 0u;
            if (s1 > mat.threshold && m != 0u) {
                flag = 1u;
                let k = atomicAdd(&fail_log[0], 1u);
                atomicStore(&fail_log[1u + 2u * k], i);
                atomicStore(&fail_log[2u + 2u * k], prm.step);
            }
            failed[i] = flag;
        }
        let g = prm.groups[load_group_of(mi)];
        let fext = g.load;
        var c = prm.damping;
        if ((prm.flags & FLAG_ADAPTIVE) != 0u) {
            c = state[0].x;
        }
        let vi = v[i];
        acc[i] = (f + fext) * mat.inv_mass + prm.gravity - c * vi;
        if ((prm.flags & FLAG_REDUCE) != 0u) {
            let mask = prm.groups[constraint_group_of(mi)].mask;
            let fe = fext + mat.mass * prm.gravity;
            for (var d = 0u; d < 2u; d++) {
                r.x += ui[d] * f[d];
                r.y += mat.mass * ui[d] * ui[d];
                if (((mask >> d) & 1u) == 1u) {
                    r.w += f[d] * f[d];
                } else {
                    r.z += (f[d] + fe[d]) * (f[d] + fe[d]);
                    r.w += fe[d] * fe[d];
                }
            }
        }
    }
    // Workgroup tree reduction (uniform control flow: every invocation gets here).
    if ((prm.flags & FLAG_REDUCE) != 0u) {
        let sum = workgroup_sum(lid, r);
        if (lid == 0u) {
            partials[wid.x + wid.y * nwg.x] = sum;
        }
    }
}
