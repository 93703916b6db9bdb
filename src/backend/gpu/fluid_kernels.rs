//! The WCSPH fluid kernels (`kernels/sph_*.wgsl`, each prefixed with
//! `kernels/sph_common.wgsl`), the storage buffers each one binds (their own
//! binding table: the fluid shares no buffer with the solid) and the Rust
//! twin of the fluid's uniform struct.

use super::kernels::Access;
use crate::stages::sph::MAX_DAMPING_ZONES;
use bytemuck::{Pod, Zeroable};

/// Binding numbers of the fluid's storage buffers (group 0), the same in
/// every fluid kernel.
pub mod binding {
    /// Positions relative to the domain origin (vec2).
    pub const POS: u32 = 0;
    /// Velocities (vec2).
    pub const VEL: u32 = 1;
    /// Density minus rho0.
    pub const RHO: u32 = 2;
    /// Masses.
    pub const MASS: u32 = 3;
    /// Kind (bit 0 fluid), exclusion (bits 1-2), step of the exclusion (bits 3-31).
    pub const INFO: u32 = 4;
    /// Positions at the start of the step (symplectic).
    pub const POS0: u32 = 5;
    /// Velocities at the start of the step (symplectic) or one step back (Verlet).
    pub const VEL0: u32 = 6;
    /// Density offsets at the start of the step (symplectic) or one step back (Verlet).
    pub const RHO0: u32 = 7;
    /// Tait pressures of the last cell-list build.
    pub const PRESS: u32 = 8;
    /// Acceleration (x, z), density rate, viscous dt term (vec4).
    pub const ACE: u32 = 9;
    /// SPS tau / rho (xx, zz, xz, 0) (vec4).
    pub const TAU: u32 = 10;
    /// Cell of each particle (u32::MAX when not in the list).
    pub const CELL: u32 = 11;
    /// Slot of each particle in its cell (from the atomic count).
    pub const RANK: u32 = 12;
    /// Particles per cell (atomic; zero between builds).
    pub const COUNT: u32 = 13;
    /// First entry of each cell in `ORDER` (cells + 1 entries).
    pub const START: u32 = 14;
    /// Particle indices sorted by cell (increasing within a cell).
    pub const ORDER: u32 = 15;
    /// Device state (dt, halt, steps, exclusion counts, stop) and the dt log.
    pub const FSTATE: u32 = 16;
    /// Impulse of the fluid on each solid dummy (vec2, solid dummies only;
    /// 16 bytes in a case without them).
    pub const IMPULSE: u32 = 17;
    /// Shifting sums of each fluid particle at the last interaction: grad C
    /// (x, z), div r, 1 where a wall neighbour switched the shift off (vec4;
    /// 16 bytes in a case without shifting).
    pub const SHIFT: u32 = 18;
    /// mDBC: x_g - x_b of each particle, zero for a DBC particle (vec2; 16
    /// bytes in a case without mDBC).
    pub const NORMAL: u32 = 19;
    /// mDBC on moving walls: each solid dummy's own velocity, saved by
    /// `sph_mdbc` before it gives the dummy its no-slip velocity (vec2,
    /// solid dummies only; 16 bytes in a case without mDBC or dummies).
    pub const MOTION: u32 = 20;
    /// Number of storage bindings.
    pub const COUNT_ALL: usize = 21;
}

use binding::*;
use Access::{Read as R, ReadWrite as W};

/// A fluid compute kernel: its stage name, WGSL source and storage bindings.
#[derive(Clone, Copy, Debug)]
pub struct SphKernel {
    /// Stage name (also the file name in `kernels/`).
    pub name: &'static str,
    /// The stage's own WGSL (without sph_common.wgsl).
    pub body: &'static str,
    /// Storage buffers it binds in group 0.
    pub bindings: &'static [(u32, Access)],
}

impl SphKernel {
    /// Full WGSL source: the fluid's common declarations then the stage.
    pub fn source(&self) -> String {
        format!("{SPH_COMMON}\n{}", self.body)
    }
}

/// Declarations shared by every fluid kernel.
pub const SPH_COMMON: &str = include_str!("../../../kernels/sph_common.wgsl");

/// Cell list, pass 1: pressures, cells and slots (atomic counts).
pub const SPH_CELLS: SphKernel = SphKernel {
    name: "sph_cells",
    body: include_str!("../../../kernels/sph_cells.wgsl"),
    bindings: &[
        (POS, R),
        (RHO, R),
        (INFO, R),
        (PRESS, W),
        (CELL, W),
        (RANK, W),
        (COUNT, W),
        (FSTATE, W),
    ],
};

/// Cell list, pass 2: prefix sum of the counts (one workgroup), counts cleared.
pub const SPH_SCAN: SphKernel = SphKernel {
    name: "sph_scan",
    body: include_str!("../../../kernels/sph_scan.wgsl"),
    bindings: &[(COUNT, W), (START, W), (FSTATE, W)],
};

/// Cell list, pass 3: particles to their slots.
pub const SPH_SCATTER: SphKernel = SphKernel {
    name: "sph_scatter",
    body: include_str!("../../../kernels/sph_scatter.wgsl"),
    bindings: &[(CELL, R), (RANK, R), (START, R), (ORDER, W), (FSTATE, W)],
};

/// Cell list, pass 4: each cell in increasing particle order.
pub const SPH_CELL_SORT: SphKernel = SphKernel {
    name: "sph_cell_sort",
    body: include_str!("../../../kernels/sph_cell_sort.wgsl"),
    bindings: &[(START, R), (ORDER, W), (FSTATE, W)],
};

/// SPS stresses (laminar+SPS viscosity only).
pub const SPH_SPS: SphKernel = SphKernel {
    name: "sph_sps",
    body: include_str!("../../../kernels/sph_sps.wgsl"),
    bindings: &[
        (POS, R),
        (VEL, R),
        (RHO, R),
        (MASS, R),
        (INFO, R),
        (TAU, W),
        (CELL, R),
        (START, R),
        (ORDER, R),
        (FSTATE, W),
    ],
};

/// Acceleration, density rate and viscous dt term of every particle.
pub const SPH_INTERACTION: SphKernel = SphKernel {
    name: "sph_interaction",
    body: include_str!("../../../kernels/sph_interaction.wgsl"),
    bindings: &[
        (POS, R),
        (VEL, R),
        (RHO, R),
        (MASS, R),
        (INFO, R),
        (PRESS, R),
        (ACE, W),
        (TAU, R),
        (CELL, R),
        (START, R),
        (ORDER, R),
        (FSTATE, W),
        (SHIFT, W),
    ],
};

/// mDBC: the walls' density (and, no-slip, velocity) from their ghost nodes.
pub const SPH_MDBC: SphKernel = SphKernel {
    name: "sph_mdbc",
    body: include_str!("../../../kernels/sph_mdbc.wgsl"),
    bindings: &[
        (POS, R),
        (VEL, W),
        (RHO, W),
        (MASS, R),
        (INFO, R),
        (PRESS, W),
        (START, R),
        (ORDER, R),
        (FSTATE, W),
        (NORMAL, R),
        (MOTION, W),
    ],
};

/// The variable time step (one workgroup), DtMin check, stop time, dt log.
pub const SPH_DT: SphKernel = SphKernel {
    name: "sph_dt",
    body: include_str!("../../../kernels/sph_dt.wgsl"),
    bindings: &[(INFO, R), (ACE, R), (FSTATE, W)],
};

/// Symplectic predictor (`CORRECTOR = false`) or corrector with the exclusions.
pub const SPH_INTEGRATE: SphKernel = SphKernel {
    name: "sph_integrate",
    body: include_str!("../../../kernels/sph_integrate.wgsl"),
    bindings: &[
        (POS, W),
        (VEL, W),
        (RHO, W),
        (INFO, W),
        (POS0, W),
        (VEL0, W),
        (RHO0, W),
        (ACE, R),
        (FSTATE, W),
        (IMPULSE, W),
        (SHIFT, R),
        (MOTION, R),
    ],
};

/// Verlet step (leapfrog, or Euler every `VERLET_STEPS`) with the exclusions.
pub const SPH_VERLET: SphKernel = SphKernel {
    name: "sph_verlet",
    body: include_str!("../../../kernels/sph_verlet.wgsl"),
    bindings: &[
        (POS, W),
        (VEL, W),
        (RHO, W),
        (INFO, W),
        (VEL0, W),
        (RHO0, W),
        (ACE, R),
        (FSTATE, W),
        (IMPULSE, W),
        (SHIFT, R),
        (MOTION, R),
    ],
};

/// Every fluid kernel (for validation).
pub const ALL: &[SphKernel] = &[
    SPH_CELLS,
    SPH_SCAN,
    SPH_SCATTER,
    SPH_CELL_SORT,
    SPH_SPS,
    SPH_MDBC,
    SPH_INTERACTION,
    SPH_DT,
    SPH_INTEGRATE,
    SPH_VERLET,
];

/// Words of the device state before the dt log (`FS_LOG` in sph_common.wgsl).
pub const FS_LOG: usize = 16;
/// Entries of the dt log: steps queued between two reads of it at most.
pub const LOG_CAP: usize = 4096;

/// The fluid's constants (WGSL `Fluid` in sph_common.wgsl), bound once.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FluidParams {
    /// Particles (fluid and boundary).
    pub n: u32,
    /// Cells of the grid.
    pub ncells: u32,
    /// Cells in x.
    pub nx: u32,
    /// Cells in z.
    pub nz: u32,
    /// Cell size 2h \[m\].
    pub cell: f32,
    /// Smoothing length \[m\].
    pub h: f32,
    /// Kernel normalisation aD \[1/m^2\].
    pub ad: f32,
    /// 1 / W(dp) (cubic kernel's tensile correction).
    pub inv_w_dp: f32,
    /// 0 Wendland, 1 cubic spline.
    pub kernel: u32,
    /// 0 artificial, 1 laminar + SPS.
    pub visc: u32,
    /// Density diffusion: 0 none, 1 Molteni, 2 Fourtakas.
    pub diff: u32,
    /// Entries of the dt log.
    pub log_cap: u32,
    /// Reference density \[kg/m^3\].
    pub rho0: f32,
    /// Tait exponent.
    pub gamma: f32,
    /// Speed of sound \[m/s\].
    pub c0: f32,
    /// Tait B \[Pa\].
    pub b: f32,
    /// alpha (artificial) or nu \[m^2/s\] (laminar).
    pub visco: f32,
    /// ViscoBoundFactor.
    pub visco_bound: f32,
    /// Diffusion coefficient delta.
    pub delta: f32,
    /// |g| of the hydrostatic correction \[m/s^2\].
    pub g: f32,
    /// Body acceleration \[m/s^2\].
    pub gravity: [f32; 2],
    /// CFL number.
    pub cfl: f32,
    /// DtMin \[s\].
    pub dt_min: f32,
    /// pointmax - pointmin \[m\].
    pub domain: [f32; 2],
    /// RhopOutMin - rho0.
    pub rho_min: f32,
    /// RhopOutMax - rho0.
    pub rho_max: f32,
    /// (Cs dp)^2 of the SPS model \[m^2\].
    pub sps_k: f32,
    /// CI dp^2 of the SPS model \[m^2\].
    pub sps_ci: f32,
    /// 0.01 h^2 \[m^2\].
    pub eta2: f32,
    /// 1 / gamma.
    pub inv_gamma: f32,
    /// Shifting: ShiftCoef times h \[m\] (0 without shifting).
    pub shift_coef_h: f32,
    /// Shifting: the free-surface threshold ShiftTFS (0: none).
    pub shift_tfs: f32,
    /// Shifting: the largest shift of a component, 0.1 dp \[m\].
    pub shift_max: f32,
    /// Shifting: 0 none, 1 no shift beside any wall, 2 beside a fixed
    /// wall, 3 full.
    pub shift_mode: u32,
    /// Damping zones (at most [`crate::stages::sph::MAX_DAMPING_ZONES`]).
    pub damp_n: u32,
    /// DualSPHysics' `DtFixed` \[s\]: the dt of every step (0: the CFL step).
    pub dt_fixed: f32,
    /// Period along x and z \[m\] (0: not periodic): the period starts at
    /// the domain origin and spans the domain along that axis.
    pub peri: [f32; 2],
    /// Zone k: `damp[2k]` = (normal x, normal z, depth of the position
    /// origin past the zone's start \[m\], dist \[m\]), `damp[2k + 1]` =
    /// (overlimit \[m\], redumax \[1/s\], factor x, factor z).
    pub damp: [[f32; 4]; 2 * MAX_DAMPING_ZONES],
}

const _: () = assert!(std::mem::size_of::<FluidParams>() == 416);
