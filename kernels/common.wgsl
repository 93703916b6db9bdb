// common.wgsl: declarations shared by every LPM solid kernel. The host
// prepends this file to each stage's source (WGSL has no #include), so the
// structs below are the single definition of the uniform layouts; their Rust
// twins live in src/backend/gpu/params.rs with compile-time size checks and a
// naga test that compares the sizes.
//
// Data layout (one entry per particle unless said otherwise):
//   u, u_comp, v, acc, ts : vec2<f32> (x, z)
//   nbr_a, nbr_b          : vec4<u32>, neighbours of slots 0-3 and 4-7
//                           (empty slots point to the particle itself)
//   intact                : u32, bit s set while the bond of slot s is intact
//   pinfo                  : u32, material (bits 0-7), load group (8-19),
//                           constraint group (20-31)

const WG: u32 = 256u;
const SLOTS: u32 = 8u;

// Per-group values of one call (loads at the force stage's time, imposed
// velocity and masks at the integrate stage's time).
struct Group {
    load: vec2<f32>,   // force per particle [N]
    vel: vec2<f32>,    // prescribed velocity [m/s]
    mask: u32,         // bit 0: x constrained, bit 1: z constrained
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

const MAX_GROUPS: u32 = 30u;

// One record per dispatched call, bound with a dynamic offset.
struct Step {
    kick: f32,          // v += kick a
    drift: f32,         // u += drift v
    damping: f32,       // fixed damping coefficient c [1/s]
    damping_max: f32,   // upper bound of the adaptive coefficient
    gravity: vec2<f32>, // body acceleration [m/s^2]
    step: u32,          // time step index (written to the failure log)
    flags: u32,         // FLAG_* below
    count: u32,         // number of entries the dispatch covers
    base: u32,          // first entry (stress kernel over a chunk)
    dt: f32,            // time step of the collision force (Eq. 27)
    pad2: u32,
    groups: array<Group, MAX_GROUPS>,
    pad3: vec4<u32>,
}

const FLAG_REDUCE: u32 = 1u;    // the force stage writes its partial sums
const FLAG_ADAPTIVE: u32 = 2u;  // damping comes from the relaxation stage

// Constants of one material at the run's lattice spacing.
struct Material {
    k: vec2<f32>,       // bond stiffness per layer [N/m]
    t: f32,             // non-local parameter T [N/m]
    mass: f32,          // particle mass [kg]
    inv_mass: f32,
    inv_2v: f32,        // 1 / (2 V) of the virial stress [1/m^3]
    threshold: f32,     // sigma_1 at failure [Pa] (inf: no fracture)
    rho: f32,           // density [kg/m^3] (pin-ball mass rho R^3)
    shear: f32,         // shear modulus G [Pa] (pin-ball Hertz force)
    pad0: f32,
    pad1: f32,
    pad2: f32,
}

const MAX_MATERIALS: u32 = 64u;

// Constants of the scene, bound once.
struct Scene {
    slot: array<vec4<f32>, 8>,  // reference vector X_IJ (xy) and length (z) per slot
    materials: array<Material, MAX_MATERIALS>,
    n: u32,                     // particles
    uniform_k: u32,             // 1: one material everywhere
    pad0: u32,
    pad1: u32,
    grid: vec4<f32>,            // collision cells: origin x, z, cell size (= Dp), K of Eq. 26
    grid_n: vec4<u32>,          // cells in x, in z, total, particles per cell (CELL_CAP)
}

const CELL_CAP: u32 = 8u;

// Collision cell of a current position, or 0xffffffff outside the grid.
fn cell_of(x: vec2<f32>) -> u32 {
    let c = floor((x - scene.grid.xy) / scene.grid.z);
    if (!(c.x >= 0.0 && c.y >= 0.0 && c.x < f32(scene.grid_n.x) && c.y < f32(scene.grid_n.y))) {
        return 0xffffffffu;
    }
    return u32(c.x) + u32(c.y) * scene.grid_n.x;
}

@group(1) @binding(0) var<uniform> scene: Scene;
@group(1) @binding(1) var<uniform> prm: Step;

fn neighbour(a: vec4<u32>, b: vec4<u32>, s: u32) -> u32 {
    if (s < 4u) {
        return a[s];
    }
    return b[s - 4u];
}

fn layer_of(s: u32) -> u32 {
    return select(1u, 0u, s < 4u);
}

// Elongation of a bond in the displacement formulation (lpm-formulation.md):
// dL = (2 X.du + du.du) / (|X + du| + |X|), which keeps its digits in f32.
fn elongation(x: vec2<f32>, l0: f32, du: vec2<f32>) -> f32 {
    let r = x + du;
    let len = sqrt(r.x * r.x + r.y * r.y);
    return (2.0 * (x.x * du.x + x.y * du.y) + du.x * du.x + du.y * du.y) / (len + l0);
}

// Series stiffness of two half-bonds (equal to ki within one material).
fn series(ki: f32, kj: f32) -> f32 {
    if (ki == kj) {
        return ki;
    }
    return 2.0 * ki * kj / (ki + kj);
}

fn material_of(m: u32) -> u32 {
    return m & 0xffu;
}

fn load_group_of(m: u32) -> u32 {
    return (m >> 8u) & 0xfffu;
}

fn constraint_group_of(m: u32) -> u32 {
    return m >> 20u;
}

// True for NaN and +-inf, from the bits (no reliance on IEEE comparisons,
// which fast-math compilers may fold away).
fn non_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

var<workgroup> wg_sum: array<vec4<f32>, WG>;

// Sum of r over the workgroup by a tree in workgroup memory. It has
// barriers: every invocation of the workgroup must call it (uniform control
// flow).
fn workgroup_sum(lid: u32, r: vec4<f32>) -> vec4<f32> {
    wg_sum[lid] = r;
    workgroupBarrier();
    for (var s = WG / 2u; s > 0u; s = s / 2u) {
        if (lid < s) {
            wg_sum[lid] += wg_sum[lid + s];
        }
        workgroupBarrier();
    }
    return wg_sum[0];
}

// Linear invocation index of a 2D dispatch (x: 65535 workgroups at most).
fn linear_index(gid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return gid.x + gid.y * nwg.x * WG;
}
