//! Rust twins of the uniform structs of `kernels/common.wgsl`. Their sizes
//! are checked at compile time here and against naga's layout of the WGSL
//! declarations in `tests/shaders.rs`.

use bytemuck::{Pod, Zeroable};

/// Groups one call can carry (load groups and constraint groups share the
/// index space of `Step::groups`; index 0 is "none").
pub const MAX_GROUPS: usize = 30;
/// Materials the scene table holds.
pub const MAX_MATERIALS: usize = 64;
/// Invocations per workgroup of every kernel (`WG` in common.wgsl).
pub const WORKGROUP: u32 = 256;

/// Per-group values of one call (WGSL `Group`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GroupRow {
    /// Force per particle of the load group \[N\].
    pub load: [f32; 2],
    /// Prescribed velocity of the constraint group \[m/s\].
    pub vel: [f32; 2],
    /// Constrained components (bit 0 x, bit 1 z).
    pub mask: u32,
    /// Padding to 32 bytes.
    pub pad: [u32; 3],
}

/// The force stage writes its partial sums.
pub const FLAG_REDUCE: u32 = 1;
/// The damping coefficient comes from the relaxation stage.
pub const FLAG_ADAPTIVE: u32 = 2;

/// One record per dispatched call, bound with a dynamic offset (WGSL `Step`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct StepParams {
    /// v += kick a.
    pub kick: f32,
    /// u += drift v.
    pub drift: f32,
    /// Fixed damping coefficient \[1/s\].
    pub damping: f32,
    /// Upper bound of the adaptive damping coefficient \[1/s\].
    pub damping_max: f32,
    /// Body acceleration \[m/s^2\].
    pub gravity: [f32; 2],
    /// Time-step index.
    pub step: u32,
    /// `FLAG_*`.
    pub flags: u32,
    /// Entries the dispatch covers (stress list, partials).
    pub count: u32,
    /// First entry of the stress kernel's list.
    pub base: u32,
    /// Time step of the collision force (Eq. 27) \[s\].
    pub dt: f32,
    /// Padding.
    pub pad: u32,
    /// Group values.
    pub groups: [GroupRow; MAX_GROUPS],
    /// Padding to 1024 bytes.
    pub pad3: [u32; 4],
}

impl Default for StepParams {
    fn default() -> Self {
        Zeroable::zeroed()
    }
}

/// Material constants at the lattice spacing (WGSL `Material`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialRow {
    /// Bond stiffness per layer \[N/m\].
    pub k: [f32; 2],
    /// Non-local parameter T \[N/m\].
    pub t: f32,
    /// Particle mass \[kg\].
    pub mass: f32,
    /// 1 / mass.
    pub inv_mass: f32,
    /// 1 / (2 V) \[1/m^3\].
    pub inv_2v: f32,
    /// sigma_1 at failure \[Pa\] (infinite without fracture).
    pub threshold: f32,
    /// Density \[kg/m^3\].
    pub rho: f32,
    /// Shear modulus \[Pa\].
    pub shear: f32,
    /// Padding to 48 bytes.
    pub pad: [f32; 3],
}

/// Scene constants (WGSL `Scene`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SceneParams {
    /// Reference vector (x, z) and length per slot, 4th component unused.
    pub slot: [[f32; 4]; 8],
    /// Material table.
    pub materials: [MaterialRow; MAX_MATERIALS],
    /// Particles.
    pub n: u32,
    /// 1 when one material is used everywhere.
    pub uniform_k: u32,
    /// Padding.
    pub pad: [u32; 2],
    /// Collision grid origin (x, z), cell size, K of Eq. 26.
    pub grid: [f32; 4],
    /// Collision cells in x, in z, in all, and the capacity of a cell.
    pub grid_n: [u32; 4],
}

/// Particles one collision cell holds (`CELL_CAP` in common.wgsl).
pub const CELL_CAP: u32 = 8;

/// Bytes of one `StepParams` record (a multiple of every device's uniform
/// offset alignment, 256 at most).
pub const STEP_BYTES: u64 = 1024;

const _: () = assert!(std::mem::size_of::<GroupRow>() == 32);
const _: () = assert!(std::mem::size_of::<StepParams>() == STEP_BYTES as usize);
const _: () = assert!(std::mem::size_of::<MaterialRow>() == 48);
const _: () = assert!(std::mem::size_of::<SceneParams>() == 128 + 48 * MAX_MATERIALS + 48);
