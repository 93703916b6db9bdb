// sph_common.wgsl: declarations shared by every WCSPH fluid kernel (sph_*).
// The host prepends this file to each fluid stage (WGSL has no #include);
// the solid's common.wgsl is not used by the fluid kernels. The uniform
// struct below has its Rust twin in src/backend/gpu/fluid_params.rs (sizes
// and offsets checked by tests/shaders.rs).
//
// Data layout (one entry per particle unless said otherwise):
//   pos, vel, pos0, vel0 : vec2<f32> (x, z); positions relative to the domain
//                          origin (pointmin)
//   rho, rho0            : f32, density minus the reference density rho0
//                          (no cancellation in the EOS and the diffusion)
//   mass, press          : f32
//   info                 : u32: bit 0 fluid (else DBC boundary), bits 1-2 the
//                          exclusion (0 active, 1 domain, 2 density,
//                          3 non-finite), bits 3-31 the step it happened at
//   ace                  : vec4<f32>: acceleration x, z, density rate,
//                          viscous dt term max_j |h v_ij.r_ij/(r^2+eta^2)|
//   tau                  : vec4<f32>: SPS tau/rho (xx, zz, xz, 0)
//   cell, rank           : u32: cell of the particle (NONE when excluded or
//                          outside the grid) and its slot from the atomic count
//   count, start, order  : per cell: count (atomic), first index in order
//                          (ncells + 1 entries), particle indices by cell
//   fs                   : u32 device state (FS_* below), then the dt log

const WG: u32 = 256u;
const NONE: u32 = 0xffffffffu;

// Words of the device state buffer.
const FS_DT: u32 = 0u;         // dt of the current step (f32 bits)
const FS_HALT: u32 = 1u;       // 1 once dt collapsed below DtMin (never cleared)
const FS_STEPS: u32 = 2u;      // steps taken on the device
const FS_EXCL: u32 = 3u;       // 3 words: excluded by domain, density, non-finite
const FS_BAD_DT: u32 = 6u;     // the dt that collapsed (f32 bits)
const FS_ELAPSED: u32 = 7u;    // time since the host's last advance (f32 bits)
const FS_ELAPSED_C: u32 = 8u;  // its Kahan compensation (f32 bits)
const FS_REMAIN: u32 = 9u;     // the host's stop: no step starts once elapsed >= remain
const FS_STOP: u32 = 10u;      // 1 once the stop was reached (cleared by the host)
const FS_EULER: u32 = 11u;     // 1: this Verlet step is an Euler step (set by the host per step)
const FS_LOG: u32 = 16u;       // dt log: dt of step s at FS_LOG + s % log_cap

struct Fluid {
    n: u32,             // particles (fluid and boundary)
    ncells: u32,        // cells of the grid
    nx: u32,            // cells in x
    nz: u32,            // cells in z
    cell: f32,          // cell size 2h [m]
    h: f32,             // smoothing length [m]
    ad: f32,            // kernel normalisation aD [1/m^2]
    inv_w_dp: f32,      // 1 / W(dp) (cubic tensile correction)
    kernel: u32,        // 0 Wendland, 1 cubic spline
    visc: u32,          // 0 artificial, 1 laminar + SPS
    diff: u32,          // density diffusion: 0 none, 1 Molteni, 2 Fourtakas
    log_cap: u32,       // entries of the dt log
    rho0: f32,          // reference density [kg/m^3]
    gamma: f32,         // Tait exponent
    c0: f32,            // speed of sound [m/s]
    b: f32,             // Tait B [Pa]
    visco: f32,         // alpha (artificial) or nu [m^2/s] (laminar)
    visco_bound: f32,   // ViscoBoundFactor
    delta: f32,         // diffusion coefficient
    g: f32,             // |g| of the hydrostatic correction
    gravity: vec2<f32>, // body acceleration [m/s^2]
    cfl: f32,           // CFL number
    dt_min: f32,        // DtMin [s]
    domain: vec2<f32>,  // pointmax - pointmin [m]
    rho_min: f32,       // RhopOutMin - rho0
    rho_max: f32,       // RhopOutMax - rho0
    sps_k: f32,         // (Cs dp)^2
    sps_ci: f32,        // CI dp^2
    eta2: f32,          // 0.01 h^2
    inv_gamma: f32,     // 1 / gamma
    shift_coef_h: f32,  // shifting: ShiftCoef h [m]
    shift_tfs: f32,     // shifting: free-surface threshold of div r (0: none)
    shift_max: f32,     // shifting: largest shift of a component, 0.1 dp [m]
    shift_mode: u32,    // shifting: 0 none, 1 off beside any wall, 2 beside a fixed wall, 3 full
    damp_n: u32,        // damping zones (DualSPHysics <damping>), at most 8
    dt_fixed: f32,      // DtFixed [s]: the step of every step (0: the CFL step)
    peri: vec2<f32>,    // period along x and z [m] (0: not periodic); the
                        // period starts at the origin and spans the domain
    // zone k: damp[2k] = (normal x, normal z, depth of the position origin
    // past the zone's start [m], dist [m]), damp[2k + 1] = (overlimit [m],
    // redumax [1/s], factor x, factor z)
    damp: array<vec4<f32>, 16>,
}

@group(1) @binding(0) var<uniform> fp: Fluid;

// Linear invocation index of a 2D dispatch (x: 65535 workgroups at most).
fn linear_index(gid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return gid.x + gid.y * nwg.x * WG;
}

// True for NaN and +-inf, from the bits.
fn non_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

// True once the steps stop (collapse or stop time): every kernel returns.
// (Every fluid kernel declares the state buffer fs.)
fn halted() -> bool {
    return atomicLoad(&fs[FS_HALT]) != 0u || atomicLoad(&fs[FS_STOP]) != 0u;
}

// Solid dummies of a coupled case (moving DBC particles of the LPM solid):
// the particles SOLID_A..SOLID_B, set as pipeline overrides only when the
// case has them (none by default). Their info has bit 0 clear, as a boundary.
override SOLID_A: u32 = 0u;
override SOLID_B: u32 = 0u;

fn is_solid(i: u32) -> bool {
    return i >= SOLID_A && i < SOLID_B;
}

fn is_fluid(info: u32) -> bool {
    return (info & 1u) != 0u;
}

fn is_active(info: u32) -> bool {
    return (info & 6u) == 0u;
}

// The floating body of a non-fluid particle: k + 1 for body k, 0 for none
// (the upper bits of its info; a fluid particle's hold its exclusion step).
fn body_of(info: u32) -> u32 {
    return select(info >> 3u, 0u, is_fluid(info));
}

// (1 + x)^e - 1 without the cancellation of pow(1 + x, e) - 1 for small x
// (the EOS and Fourtakas' hydrostatic term at the densities of water): the
// binomial series up to x^10 for |x| < 0.05, pow otherwise.
fn pow1pm1(x: f32, e: f32) -> f32 {
    if (abs(x) < 0.05) {
        var t = e * x;
        var s = t;
        for (var k = 2.0; k <= 10.0; k = k + 1.0) {
            t = t * (e - k + 1.0) / k * x;
            s = s + t;
        }
        return s;
    }
    return pow(1.0 + x, e) - 1.0;
}

// Tait pressure of a density offset r = rho - rho0.
fn pressure_of(r: f32) -> f32 {
    return fp.b * pow1pm1(r / fp.rho0, fp.gamma);
}

// Kernel W(r) (CPU twin: stages::sph::Kernel::w).
fn kernel_w(r: f32) -> f32 {
    let q = r / fp.h;
    if (q >= 2.0) {
        return 0.0;
    }
    if (fp.kernel == 0u) {
        let a = 1.0 - 0.5 * q;
        return fp.ad * a * a * a * a * (2.0 * q + 1.0);
    }
    if (q <= 1.0) {
        return fp.ad * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    }
    let a = 2.0 - q;
    return 0.25 * fp.ad * a * a * a;
}

// F(r) = (1/r) dW/dr (CPU twin: stages::sph::Kernel::f).
fn kernel_f(r: f32) -> f32 {
    let h = fp.h;
    let q = r / h;
    if (q >= 2.0) {
        return 0.0;
    }
    if (fp.kernel == 0u) {
        let a = 1.0 - 0.5 * q;
        return -5.0 * fp.ad / (h * h) * a * a * a;
    }
    if (q <= 1.0) {
        return fp.ad / (h * h) * (-3.0 + 2.25 * q);
    }
    let a = 2.0 - q;
    return -0.75 * fp.ad * a * a / (h * h * q);
}

// The 3 x 3 cells around cell c (clamped to the grid, wrapped along a
// periodic axis, whose period holds at least 3 cells): rows
// (z0 + k) % nz for k < nrows, and in each row the contiguous range of
// cells x0..=x1 and, along a periodic x at an end of the grid, the column
// xa across the period's end (NONE otherwise): a kernel walks segment 0
// (x0..=x1) and then segment 1 (xa) of each row (stencil_cells).
// CPU twin: Cells::for_near in CpuFluid.
struct Stencil {
    x0: u32,
    x1: u32,
    xa: u32,
    z0: u32,
    nrows: u32,
}

fn stencil(c: u32) -> Stencil {
    let cx = c % fp.nx;
    let cz = c / fp.nx;
    var s = Stencil(max(cx, 1u) - 1u, min(cx + 1u, fp.nx - 1u), NONE, 0u, 0u);
    if (fp.peri.x > 0.0) {
        if (cx == 0u) {
            s.xa = fp.nx - 1u;
        } else if (cx == fp.nx - 1u) {
            s.xa = 0u;
        }
    }
    if (fp.peri.y > 0.0) {
        s.z0 = cz + fp.nz - 1u;
        s.nrows = 3u;
    } else {
        s.z0 = max(cz, 1u) - 1u;
        s.nrows = min(cz + 1u, fp.nz - 1u) + 1u - s.z0;
    }
    return s;
}

// Cells c.x .. c.y (end exclusive) of segment q of stencil s: row q / 2
// (wrapped along a periodic z), and q % 2: 0 the columns x0..=x1, 1 the
// column across a periodic end (an empty range where there is none). A
// kernel walks order[start[c.x] .. start[c.y]] for q < 2 nrows.
fn stencil_cells(s: Stencil, q: u32) -> vec2<u32> {
    let row = ((s.z0 + q / 2u) % fp.nz) * fp.nx;
    if (q % 2u == 0u) {
        return vec2<u32>(row + s.x0, row + s.x1 + 1u);
    }
    if (s.xa == NONE) {
        return vec2<u32>(0u, 0u);
    }
    return vec2<u32>(row + s.xa, row + s.xa + 1u);
}

// r_i - r_j = d to the nearest image of j across periodic boundaries.
// CPU twin: Periodic::image.
fn nearest(d: vec2<f32>) -> vec2<f32> {
    var r = d;
    if (fp.peri.x > 0.0) {
        r.x -= fp.peri.x * round(r.x / fp.peri.x);
    }
    if (fp.peri.y > 0.0) {
        r.y -= fp.peri.y * round(r.y / fp.peri.y);
    }
    return r;
}

// Position p brought into the period [0, peri) along the periodic axes
// (the step's last update, as CpuFluid::exclude does).
// CPU twin: Periodic::wrap.
fn wrapped(p: vec2<f32>) -> vec2<f32> {
    var q = p;
    if (fp.peri.x > 0.0 && !(q.x >= 0.0 && q.x < fp.peri.x)) {
        q.x -= fp.peri.x * floor(q.x / fp.peri.x);
        if (q.x >= fp.peri.x) {
            q.x = 0.0;
        }
    }
    if (fp.peri.y > 0.0 && !(q.y >= 0.0 && q.y < fp.peri.y)) {
        q.y -= fp.peri.y * floor(q.y / fp.peri.y);
        if (q.y >= fp.peri.y) {
            q.y = 0.0;
        }
    }
    return q;
}

// Cell index along an axis of n cells of the scaled coordinate x
// (position / cell size), wrapped when `periodic`; NONE outside the grid.
fn cell_index(x: f32, n: u32, periodic: bool) -> u32 {
    let f = floor(x);
    if (f >= 0.0 && f < f32(n)) {
        return u32(f);
    }
    if (periodic && !non_finite(x)) {
        let w = f - f32(n) * floor(f / f32(n));
        return min(u32(max(w, 0.0)), n - 1u);
    }
    return NONE;
}

// Cell of position p (relative to the domain origin) in the grid of the
// cell list: cells of 2h, or along a periodic axis the period in whole
// cells, the index wrapped; NONE outside the grid.
// CPU twin: Cells::cell_xy.
fn cell_of(p: vec2<f32>) -> u32 {
    let size = vec2<f32>(select(fp.cell, fp.peri.x / f32(fp.nx), fp.peri.x > 0.0), select(fp.cell, fp.peri.y / f32(fp.nz), fp.peri.y > 0.0));
    let x = cell_index(p.x / size.x, fp.nx, fp.peri.x > 0.0);
    let z = cell_index(p.y / size.y, fp.nz, fp.peri.y > 0.0);
    if (x == NONE || z == NONE) {
        return NONE;
    }
    return x + z * fp.nx;
}

// Why a fluid particle at position p with velocity v and density offset r
// leaves the run: 0 it stays, 1 outside the domain, 2 outside the density
// limits, 3 a non-finite value (CPU twin: CpuFluid::exclude).
fn exclusion_reason(p: vec2<f32>, v: vec2<f32>, r: f32) -> u32 {
    if (non_finite(p.x) || non_finite(p.y) || non_finite(v.x) || non_finite(v.y) || non_finite(r)) {
        return 3u;
    }
    if (p.x < 0.0 || p.y < 0.0 || p.x > fp.domain.x || p.y > fp.domain.y) {
        return 1u;
    }
    if (r < fp.rho_min || r > fp.rho_max) {
        return 2u;
    }
    return 0u;
}

// Shifting (SHIFT kernels): the displacement of a fluid particle with sums
// s = (grad C, div r, blocked) at speed `speed` over `dt`: ShiftCoef h |v|
// dt grad C, scaled by (div r - TFS) / (2 - TFS) and zero below TFS when
// TFS > 0, zero when blocked, each component within +-0.1 dp.
// CPU twin: stages::sph::Shifting::displacement.
fn shift_displacement(s: vec4<f32>, speed: f32, dt: f32) -> vec2<f32> {
    if (s.w != 0.0) {
        return vec2<f32>(0.0);
    }
    var u = fp.shift_coef_h * speed * dt;
    if (fp.shift_tfs > 0.0) {
        if (s.z < fp.shift_tfs) {
            return vec2<f32>(0.0);
        }
        u *= (s.z - fp.shift_tfs) / (2.0 - fp.shift_tfs);
    }
    return clamp(s.xy * u, vec2<f32>(-fp.shift_max), vec2<f32>(fp.shift_max));
}

// The velocity v of a fluid particle at p (relative to the domain origin)
// after a step dt through every damping zone: in a zone, at depth s past
// its start with 0 < s <= dist + overlimit, each component is multiplied
// by max(0, 1 - dt f^2 redumax factor), f = min(s / dist, 1).
// CPU twin: stages::sph::DampingZones::apply.
fn damped(p: vec2<f32>, v: vec2<f32>, dt: f32) -> vec2<f32> {
    var out = v;
    for (var k = 0u; k < fp.damp_n; k = k + 1u) {
        let a = fp.damp[2u * k];
        let b = fp.damp[2u * k + 1u];
        let s = dot(p, a.xy) + a.z;
        if (s > 0.0 && s <= a.w + b.x) {
            let f = min(s / a.w, 1.0);
            let r = dt * f * f * b.y;
            out = out * max(vec2<f32>(1.0) - r * b.zw, vec2<f32>(0.0));
        }
    }
    return out;
}
