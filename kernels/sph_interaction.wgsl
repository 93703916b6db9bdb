// sph_interaction.wgsl: the pair terms of every active particle over the
// 3 x 3 cells (Tait pressures from sph_cells): continuity with Molteni or
// Fourtakas density diffusion (boundaries take fluid neighbours only), the
// pressure gradient (+ tensile correction with the cubic kernel), artificial
// or laminar viscosity, the SPS term (override SPS), gravity, and the viscous
// dt term max_j |h v_ij.r_ij/(r^2 + eta^2)|. Excluded particles get zeros,
// boundaries only a density rate. A solid dummy (coupled cases, is_solid)
// has the mass m_I = m_i of the fluid particle i it pairs with, and gets in
// ace.xy the fluid's force on it: minus the sum over its fluid neighbours i
// of m_i times the pair acceleration of i (the same pair term, SPS part
// included), so each pair conserves momentum. With particle shifting
// (override SHIFT) a fluid particle also sums, over the same neighbours,
// grad C = sum_j V_j F r_ij and div r = -sum_j V_j F r^2 into shift (with
// w = 1 when a wall neighbour switches its shift off: any wall in mode 1,
// a fixed one in mode 2).
// With floating bodies (override CONTACT; DualSPHysics' RigidAlgorithm 1)
// a non-fluid particle also pairs with the non-fluid ones of another body
// (a body's with the walls and the other bodies, a wall's with the bodies),
// each side with its own mass: continuity for both, and a body's particle
// gets in ace.xy its own mass times the pair's acceleration (artificial
// viscosity alpha with another body, alpha ViscoBoundFactor with a wall).
// CPU twin: CpuFluid::forces_of and CpuFluid::reaction_of with
// stages::sph::pair.

override SPS: bool = false;
override SHIFT: bool = false;
override CONTACT: bool = false;

@group(0) @binding(0) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(1) var<storage, read> vel: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> rho: array<f32>;
@group(0) @binding(3) var<storage, read> mass: array<f32>;
@group(0) @binding(4) var<storage, read> info: array<u32>;
@group(0) @binding(8) var<storage, read> press: array<f32>;
@group(0) @binding(9) var<storage, read_write> ace: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> tau: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> cell: array<u32>;
@group(0) @binding(14) var<storage, read> start: array<u32>;
@group(0) @binding(15) var<storage, read> order: array<u32>;
@group(0) @binding(16) var<storage, read_write> fs: array<atomic<u32>>;
@group(0) @binding(18) var<storage, read_write> shift: array<vec4<f32>>;

// Tensile-correction term p / rho^2 (0.01 under pressure, -0.2 in tension).
fn tensile(p: f32, rho_abs: f32) -> f32 {
    return p / (rho_abs * rho_abs) * select(-0.2, 0.01, p > 0.0);
}

// Momentum pair term: acceleration of fluid particle i due to partner j
// (pressure, viscosity, SPS) and |mu| of the viscous dt term, with
// d = r_i - r_j, dv = v_i - v_j, mj the partner's mass, ti / tj the SPS
// tau/rho (used with SPS only).
fn momentum(
    d: vec2<f32>, r2: f32, r: f32, f: f32, dv: vec2<f32>,
    rhoi: f32, rhoj: f32, p_i: f32, p_j: f32, mj: f32, fluid_j: bool,
    ti: vec4<f32>, tj: vec4<f32>,
) -> vec3<f32> {
    let h = fp.h;
    let dvdr = dv.x * d.x + dv.y * d.y;
    var pterm = (p_i + p_j) / (rhoi * rhoj);
    if (fp.kernel == 1u) {
        let w = kernel_w(r) * fp.inv_w_dp;
        let w2 = w * w;
        pterm += (tensile(p_i, rhoi) + tensile(p_j, rhoj)) * (w2 * w2);
    }
    var s = -mj * pterm * f;
    let mu = h * dvdr / (r2 + fp.eta2);
    var a = vec2<f32>(0.0);
    if (fp.visc == 0u) {
        if (dvdr < 0.0) {
            let alpha = select(fp.visco * fp.visco_bound, fp.visco, fluid_j);
            let pi_ij = -alpha * fp.c0 * mu / (0.5 * (rhoi + rhoj));
            s += -mj * pi_ij * f;
        }
        a = s * d;
    } else {
        let lam = mj * 4.0 * fp.visco * (f * r2) / ((rhoi + rhoj) * (r2 + fp.eta2));
        a = s * d + lam * dv;
        if (SPS) {
            // m_j (tau_i/rho_i^2 + tau_j/rho_j^2) . grad W, tau stored as tau/rho.
            let sx = ti.x / rhoi + tj.x / rhoj;
            let sz = ti.y / rhoi + tj.y / rhoj;
            let sxz = ti.z / rhoi + tj.z / rhoj;
            a += mj * f * vec2<f32>(sx * d.x + sxz * d.y, sxz * d.x + sz * d.y);
        }
    }
    return vec3<f32>(a, abs(mu));
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= fp.n || halted()) {
        return;
    }
    let inf = info[i];
    if (!is_active(inf)) {
        ace[i] = vec4<f32>(0.0);
        return;
    }
    let fluid_i = is_fluid(inf);
    let solid_i = is_solid(i);
    let body_i = body_of(inf);
    let pi = pos[i];
    let vi = vel[i];
    let ri = rho[i];
    let rhoi = fp.rho0 + ri;
    let p_i = press[i];
    let mi = mass[i];
    var ti = vec4<f32>(0.0);
    if (SPS) {
        ti = tau[i];
    }
    let h = fp.h;
    let sup2 = 4.0 * h * h;
    let tiny = 1e-18 * h * h;
    var a = vec2<f32>(0.0);
    var react = vec2<f32>(0.0);
    var drho = 0.0;
    var vdt = 0.0;
    var sh = vec4<f32>(0.0);
    let ci = cell[i];
    if (ci != NONE) {
        let st = stencil(ci);
        // Each row of the stencil in two segments (see Stencil).
        for (var q = 0u; q < 2u * st.nrows; q++) {
            let c = stencil_cells(st, q);
            let kb = start[c.y];
            for (var k = start[c.x]; k < kb; k++) {
                let j = order[k];
                let inf_j = info[j];
                let fluid_j = is_fluid(inf_j);
                // A contact pair: two non-fluid particles, one of a
                // floating body and the other of none or another.
                var touch = false;
                var body_j = 0u;
                if (!fluid_i && !fluid_j) {
                    if (!CONTACT) {
                        continue;
                    }
                    body_j = body_of(inf_j);
                    touch = body_i != body_j && (body_i | body_j) != 0u;
                    if (!touch) {
                        continue;
                    }
                }
                if (j == i) {
                    continue;
                }
                let d = nearest(pi - pos[j]);
                let r2 = d.x * d.x + d.y * d.y;
                if (r2 >= sup2 || r2 < tiny) {
                    continue;
                }
                let r = sqrt(r2);
                let f = kernel_f(r);
                let dv = vi - vel[j];
                let dvdr = dv.x * d.x + dv.y * d.y;
                let rj = rho[j];
                let rhoj = fp.rho0 + rj;
                // A solid dummy partner takes the mass of fluid particle i.
                let mj = select(mass[j], mi, fluid_i && is_solid(j));
                let vj = mj / rhoj;
                // Continuity (any i with a fluid pair).
                drho += rhoi * vj * dvdr * f;
                if (fluid_i && fluid_j && fp.diff != 0u) {
                    var dr = ri - rj;
                    if (fp.diff == 2u) {
                        dr += fp.rho0 * pow1pm1(fp.rho0 * fp.g * d.y / fp.b, fp.inv_gamma);
                    }
                    drho += 2.0 * fp.delta * h * fp.c0 * dr * vj * (f * r2) / (r2 + fp.eta2);
                }
                var tj = vec4<f32>(0.0);
                if (SPS) {
                    tj = tau[j];
                }
                if (!fluid_i) {
                    if (touch) {
                        if (body_i != 0u) {
                            // The contact's force on the body's particle i.
                            let m = momentum(d, r2, r, f, dv, rhoi, rhoj, p_i, press[j], mj, body_j != 0u, ti, tj);
                            react += mi * m.xy;
                        }
                    } else if (solid_i) {
                        // The pair's acceleration of fluid j (partner i of mass m_j).
                        let m = momentum(-d, r2, r, f, -dv, rhoj, rhoi, press[j], p_i, mj, false, tj, ti);
                        react -= mj * m.xy;
                    }
                    continue;
                }
                // Momentum.
                let m = momentum(d, r2, r, f, dv, rhoi, rhoj, p_i, press[j], mj, fluid_j, ti, tj);
                a += m.xy;
                vdt = max(vdt, m.z);
                if (SHIFT) {
                    if (!fluid_j && (fp.shift_mode == 1u || (fp.shift_mode == 2u && !is_solid(j)))) {
                        sh.w = 1.0;
                    }
                    let vf = vj * f;
                    sh.x += vf * d.x;
                    sh.y += vf * d.y;
                    sh.z -= vf * r2;
                }
            }
        }
    }
    if (fluid_i) {
        ace[i] = vec4<f32>(a + fp.gravity, drho, vdt);
        if (SHIFT) {
            shift[i] = sh;
        }
    } else {
        ace[i] = vec4<f32>(react, drho, 0.0);
    }
}
