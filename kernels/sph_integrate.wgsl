// sph_integrate.wgsl: DualSPHysics' symplectic step with the dt of sph_dt.
// Predictor (CORRECTOR = false): keeps the start of the step, then
// rho += dt/2 Drho, v += dt/2 a, r += dt/2 v for fluid particles and the
// DBC clamp rho >= rho0 for boundaries. Corrector (CORRECTOR = true):
// v = v0 + dt a, r = r0 + dt (v0 + v)/2, rho = rho0 (2 - eps)/(2 + eps) with
// eps = -(Drho/rho) dt (in the offset form rho - rho0), boundaries at rest
// and clamped, then the exclusion of fluid particles with non-finite values,
// outside the domain or outside the density limits (flag, step, count).
// Solid dummies (is_solid, coupled cases) keep their velocity (the solid's,
// set by the host), move r = r0 + dt/2 v0 (predictor) and r = r0 + dt v0
// (corrector), follow continuity with the clamp rho >= rho0, and the
// corrector adds dt times the fluid's force on them (ace.xy of the
// interaction) to their impulse. With particle shifting (override SHIFT)
// the corrector moves each fluid particle by shift_displacement of the
// corrector interaction's sums at its speed at n + 1/2. With damping zones
// (override DAMP) the corrector reduces the new velocity of a fluid
// particle at its new position (damped).
// CPU twin: CpuFluid::step (predictor and corrector loops) and
// CpuFluid::exclude.

override CORRECTOR: bool = false;
override SHIFT: bool = false;
override DAMP: bool = false;
// mDBC on moving walls: a solid dummy moves with its own velocity, which
// sph_mdbc saved in motion[] before giving it the no-slip one.
override SOLID_MDBC: bool = false;

@group(0) @binding(0) var<storage, read_write> pos: array<vec2<f32>>;
@group(0) @binding(1) var<storage, read_write> vel: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> rho: array<f32>;
@group(0) @binding(4) var<storage, read_write> info: array<u32>;
@group(0) @binding(5) var<storage, read_write> pos0: array<vec2<f32>>;
@group(0) @binding(6) var<storage, read_write> vel0: array<vec2<f32>>;
@group(0) @binding(7) var<storage, read_write> rho0: array<f32>;
@group(0) @binding(9) var<storage, read> ace: array<vec4<f32>>;
@group(0) @binding(16) var<storage, read_write> fs: array<atomic<u32>>;
@group(0) @binding(17) var<storage, read_write> impulse: array<vec2<f32>>;
@group(0) @binding(18) var<storage, read> shift: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read> motion: array<vec2<f32>>;

// The velocity that moves solid dummy i: its own (SOLID_MDBC) or v.
fn own_velocity(i: u32, v: vec2<f32>) -> vec2<f32> {
    if (SOLID_MDBC) {
        return motion[i - SOLID_A];
    }
    return v;
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= fp.n || halted()) {
        return;
    }
    let dt = bitcast<f32>(atomicLoad(&fs[FS_DT]));
    let inf = info[i];
    if (!CORRECTOR) {
        let r0 = pos[i];
        let v0 = vel[i];
        let d0 = rho[i];
        pos0[i] = r0;
        vel0[i] = v0;
        rho0[i] = d0;
        if (!is_active(inf)) {
            return;
        }
        let a = ace[i];
        var r = d0 + 0.5 * dt * a.z;
        if (is_fluid(inf)) {
            vel[i] = v0 + 0.5 * dt * a.xy;
            pos[i] = r0 + 0.5 * dt * v0;
        } else {
            if (is_solid(i)) {
                pos[i] = r0 + 0.5 * dt * own_velocity(i, v0);
            }
            if (r < 0.0) {
                r = 0.0;
            }
        }
        rho[i] = r;
        return;
    }
    if (!is_active(inf)) {
        return;
    }
    let a = ace[i];
    let eps = -(a.z / (fp.rho0 + rho[i])) * dt;
    var r = rho0[i] * (2.0 - eps) / (2.0 + eps) - fp.rho0 * (2.0 * eps) / (2.0 + eps);
    if (!is_fluid(inf)) {
        rho[i] = max(r, 0.0);
        if (is_solid(i)) {
            pos[i] = pos0[i] + dt * own_velocity(i, vel0[i]);
            impulse[i - SOLID_A] += dt * a.xy;
        } else {
            vel[i] = vec2<f32>(0.0);
        }
        return;
    }
    let v0 = vel0[i];
    var v = v0 + dt * a.xy;
    var p = pos0[i] + 0.5 * dt * (v0 + v);
    if (SHIFT) {
        p += shift_displacement(shift[i], length(vel[i]), dt);
    }
    if (DAMP) {
        v = damped(p, v, dt);
    }
    p = wrapped(p);
    pos[i] = p;
    vel[i] = v;
    rho[i] = r;
    let why = exclusion_reason(p, v, r);
    if (why != 0u) {
        info[i] = (inf & 1u) | (why << 1u) | (atomicLoad(&fs[FS_STEPS]) << 3u);
        vel[i] = vec2<f32>(0.0);
        atomicAdd(&fs[FS_EXCL + why - 1u], 1u);
    }
}
