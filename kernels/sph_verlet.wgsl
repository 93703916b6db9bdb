// sph_verlet.wgsl: DualSPHysics' Verlet step (StepAlgorithm 1) with the dt
// of sph_dt, after the one interaction of the step (forces a^n, density
// rate Drho^n at n). vel0 and rho0 hold the velocities and density offsets
// one step back (n - 1); the host fills them with the current state before
// the first step. Step s of the run (the step counter after sph_dt) is an
// Euler step when s is a multiple of VERLET_STEPS or the host set
// fs[FS_EULER] for it (a coupled run whose dt changed), else a leapfrog step:
//   leapfrog: v = v^{n-1} + 2 dt a, rho = rho^{n-1} + 2 dt Drho,
//   Euler:    v = v^n + dt a,       rho = rho^n + dt Drho,
//   both:     r = r^n + dt v^n + dt^2/2 a,
// then v^n and rho^n become the state one step back. Boundaries stay at
// rest with the DBC clamp rho >= rho0; solid dummies (is_solid, coupled
// cases) keep the velocity the host set, move r = r^n + dt v^n, keep the
// clamp and add dt times the fluid's force on them (ace.xy) to their
// impulse. Fluid particles with non-finite values, outside the domain or
// outside the density limits are excluded (flag, step, count), as in the
// symplectic corrector. With particle shifting (override SHIFT) each
// fluid particle also moves by shift_displacement of the step's sums at
// its speed at n. With damping zones (override DAMP) the new velocity of
// a fluid particle is reduced at its new position (damped).
// CPU twin: CpuFluid::verlet_step and CpuFluid::exclude.

override VERLET_STEPS: u32 = 40u;
override SHIFT: bool = false;
override DAMP: bool = false;
// mDBC on moving walls: a solid dummy moves with its own velocity, which
// sph_mdbc saved in motion[] before giving it the no-slip one.
override SOLID_MDBC: bool = false;

@group(0) @binding(0) var<storage, read_write> pos: array<vec2<f32>>;
@group(0) @binding(1) var<storage, read_write> vel: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> rho: array<f32>;
@group(0) @binding(4) var<storage, read_write> info: array<u32>;
@group(0) @binding(6) var<storage, read_write> vel0: array<vec2<f32>>;
@group(0) @binding(7) var<storage, read_write> rho0: array<f32>;
@group(0) @binding(9) var<storage, read> ace: array<vec4<f32>>;
@group(0) @binding(16) var<storage, read_write> fs: array<atomic<u32>>;
@group(0) @binding(17) var<storage, read_write> impulse: array<vec2<f32>>;
@group(0) @binding(18) var<storage, read> shift: array<vec4<f32>>;
@group(0) @binding(20) var<storage, read> motion: array<vec2<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= fp.n || halted()) {
        return;
    }
    let dt = bitcast<f32>(atomicLoad(&fs[FS_DT]));
    let steps = atomicLoad(&fs[FS_STEPS]);
    let euler = (steps % VERLET_STEPS) == 0u || atomicLoad(&fs[FS_EULER]) != 0u;
    let inf = info[i];
    let v = vel[i];
    let d = rho[i];
    var vb = vel0[i];
    var db = rho0[i];
    var dt2 = dt + dt;
    if (euler) {
        vb = v;
        db = d;
        dt2 = dt;
    }
    vel0[i] = v;
    rho0[i] = d;
    if (!is_active(inf)) {
        return;
    }
    let a = ace[i];
    let r = db + dt2 * a.z;
    if (!is_fluid(inf)) {
        rho[i] = max(r, 0.0);
        if (is_solid(i)) {
            var w = v;
            if (SOLID_MDBC) {
                w = motion[i - SOLID_A];
            }
            pos[i] = pos[i] + dt * w;
            impulse[i - SOLID_A] += dt * a.xy;
        } else {
            vel[i] = vec2<f32>(0.0);
        }
        return;
    }
    var p = pos[i] + dt * v + (0.5 * dt * dt) * a.xy;
    if (SHIFT) {
        p += shift_displacement(shift[i], length(v), dt);
    }
    var vn = vb + dt2 * a.xy;
    if (DAMP) {
        vn = damped(p, vn, dt);
    }
    p = wrapped(p);
    pos[i] = p;
    vel[i] = vn;
    rho[i] = r;
    let why = exclusion_reason(p, vn, r);
    if (why != 0u) {
        info[i] = (inf & 1u) | (why << 1u) | (steps << 3u);
        vel[i] = vec2<f32>(0.0);
        atomicAdd(&fs[FS_EXCL + why - 1u], 1u);
    }
}
