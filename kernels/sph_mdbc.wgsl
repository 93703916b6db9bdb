// sph_mdbc.wgsl: modified dynamic boundary conditions (mDBC, English et
// al. 2022; DualSPHysics Boundary 2), run after the cell list and before
// the interaction at the start of each step (Verlet's one, the symplectic
// predictor's). Each fixed wall particle with a ghost-node vector
// normal[i] = x_g - x_b sums over the fluid particles within 2h of its
// ghost node the first-order correction matrix A and the right-hand side
// (rows W, F dx, F dz; d = x_g - x_j, V = m_j / rho_j):
//   A = sum V (W, F dx, F dz)^T (1, dx, dz),  b = sum V (rho_j - rho0) (W, F dx, F dz),
// solves A (rho_g - rho0, -grad rho) = b by Cramer's rule where
// |det A| >= 1e-3 (else the Shepard mean b.x / A11; rho0 without fluid),
// and takes rho_b = rho_g + grad rho . (x_b - x_g) and its pressure; with
// NOSLIP also the velocity 2 v_wall - v_g (v_wall = 0: fixed walls) from
// the Shepard mean v_g = sum V W v_j / A11. A particle whose A11 is below
// MDBC_THRESHOLD keeps its state. Only walls are written, only fluid read.
// Moving walls and floating bodies (the solid dummies SOLID_A..SOLID_B,
// override SOLID_MDBC): each first saves its own velocity (set by the host
// for the step) in motion[], which moves it over the step, and takes it as
// v_wall; their ghost-node vectors turn with them (the host rewrites them).
// CPU twin: CpuFluid::mdbc_correct with stages::sph::GhostSums.

override NOSLIP: bool = false;
override MDBC_THRESHOLD: f32 = 0.0;
override SOLID_MDBC: bool = false;

@group(0) @binding(0) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(1) var<storage, read_write> vel: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> rho: array<f32>;
@group(0) @binding(3) var<storage, read> mass: array<f32>;
@group(0) @binding(4) var<storage, read> info: array<u32>;
@group(0) @binding(8) var<storage, read_write> press: array<f32>;
@group(0) @binding(14) var<storage, read> start: array<u32>;
@group(0) @binding(15) var<storage, read> order: array<u32>;
@group(0) @binding(16) var<storage, read_write> fs: array<atomic<u32>>;
@group(0) @binding(19) var<storage, read> normal: array<vec2<f32>>;
@group(0) @binding(20) var<storage, read_write> motion: array<vec2<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= fp.n || halted()) {
        return;
    }
    var vw = vec2<f32>(0.0);
    if (SOLID_MDBC && is_solid(i)) {
        vw = vel[i];
        motion[i - SOLID_A] = vw;
    }
    let nb = normal[i];
    let inf = info[i];
    if ((nb.x == 0.0 && nb.y == 0.0) || !is_active(inf) || is_fluid(inf)) {
        return;
    }
    let g = wrapped(pos[i] + nb);
    let cg = cell_of(g);
    let h = fp.h;
    let sup2 = 4.0 * h * h;
    // Columns of A (WGSL matrices are column-major): col k holds row entries
    // (W, F dx, F dz) times (1, dx, dz)[k].
    var c0 = vec3<f32>(0.0);
    var c1 = vec3<f32>(0.0);
    var c2 = vec3<f32>(0.0);
    var b = vec3<f32>(0.0);
    var vs = vec2<f32>(0.0);
    if (cg != NONE) {
        let st = stencil(cg);
        for (var q = 0u; q < 2u * st.nrows; q++) {
            let c = stencil_cells(st, q);
            let kb = start[c.y];
            for (var k = start[c.x]; k < kb; k++) {
                let j = order[k];
                if (!is_fluid(info[j])) {
                    continue;
                }
                let d = nearest(g - pos[j]);
                let r2 = d.x * d.x + d.y * d.y;
                // A fluid particle on the node itself counts (W(0); no gradient).
                if (r2 >= sup2) {
                    continue;
                }
                let r = sqrt(r2);
                let rj = rho[j];
                let vol = mass[j] / (fp.rho0 + rj);
                let vw = vol * kernel_w(r);
                let f = kernel_f(r);
                let row = vec3<f32>(vw, vol * f * d.x, vol * f * d.y);
                c0 += row;
                c1 += d.x * row;
                c2 += d.y * row;
                b += rj * row;
                vs += vw * vel[j];
            }
        }
    }
    let a11 = c0.x;
    if (!(a11 >= MDBC_THRESHOLD)) {
        return;
    }
    let a = mat3x3<f32>(c0, c1, c2);
    let det = determinant(a);
    var r = 0.0;
    if (abs(det) >= 1e-3) {
        let rg = determinant(mat3x3<f32>(b, c1, c2)) / det;
        let gx = -determinant(mat3x3<f32>(c0, b, c2)) / det;
        let gz = -determinant(mat3x3<f32>(c0, c1, b)) / det;
        r = rg - gx * nb.x - gz * nb.y;
    } else if (a11 > 0.0) {
        r = b.x / a11;
    }
    rho[i] = r;
    press[i] = pressure_of(r);
    if (NOSLIP) {
        vel[i] = select(vw, 2.0 * vw - vs / a11, a11 > 0.0);
    }
}
