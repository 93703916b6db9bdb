// sph_sps.wgsl: SPS (LES) stress of each active fluid particle, from its
// velocity gradient du_a/dx_b = -sum_j V_j (v_ij)_a F (r_ij)_b over the 3 x 3
// cells: |S| = sqrt(2 S_ab S_ab), nu_t = (Cs dp)^2 |S|,
// tau/rho = 2 nu_t S - 2/3 delta (nu_t S_kk + CI dp^2 |S|^2); zero for
// boundary and excluded particles. Built only with laminar+SPS viscosity.
// A solid dummy neighbour has the mass m_i. CPU twin: CpuFluid::sps_tau.

@group(0) @binding(0) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(1) var<storage, read> vel: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> rho: array<f32>;
@group(0) @binding(3) var<storage, read> mass: array<f32>;
@group(0) @binding(4) var<storage, read> info: array<u32>;
@group(0) @binding(10) var<storage, read_write> tau: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> cell: array<u32>;
@group(0) @binding(14) var<storage, read> start: array<u32>;
@group(0) @binding(15) var<storage, read> order: array<u32>;
@group(0) @binding(16) var<storage, read_write> fs: array<atomic<u32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= fp.n || halted()) {
        return;
    }
    let inf = info[i];
    let ci = cell[i];
    var g = mat2x2<f32>(0.0, 0.0, 0.0, 0.0); // g[b][a] = du_a/dx_b
    if (is_fluid(inf) && is_active(inf) && ci != NONE) {
        let pi = pos[i];
        let vi = vel[i];
        let sup = 2.0 * fp.h;
        let st = stencil(ci);
        // Each row of the stencil in two segments (see Stencil).
        for (var q = 0u; q < 2u * st.nrows; q++) {
            let c = stencil_cells(st, q);
            let kb = start[c.y];
            for (var k = start[c.x]; k < kb; k++) {
                let j = order[k];
                if (j == i) {
                    continue;
                }
                let d = nearest(pi - pos[j]);
                let r = sqrt(d.x * d.x + d.y * d.y);
                if (r >= sup || r == 0.0) {
                    continue;
                }
                let f = kernel_f(r);
                // A solid dummy takes the mass of fluid particle i.
                let vj = select(mass[j], mass[i], is_solid(j)) / (fp.rho0 + rho[j]);
                let dv = vi - vel[j];
                g[0] -= vj * f * d.x * dv;
                g[1] -= vj * f * d.y * dv;
            }
        }
    }
    let sxx = g[0].x;
    let szz = g[1].y;
    let sxz = 0.5 * (g[1].x + g[0].y);
    let s_mod = sqrt(2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz));
    let nu_t = fp.sps_k * s_mod;
    let iso = 2.0 / 3.0 * (nu_t * (sxx + szz) + fp.sps_ci * s_mod * s_mod);
    tau[i] = vec4<f32>(2.0 * nu_t * sxx - iso, 2.0 * nu_t * szz - iso, 2.0 * nu_t * sxz, 0.0);
}
