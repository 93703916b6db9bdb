//! The physics stages of one LPM time step and the plan that says which of
//! them a case needs. Each stage is a pure per-particle function here (the CPU
//! twin); backends run them over all particles.
//!
//! Step n (velocity Verlet written as kick-drift with the kicks fused):
//! 1. `bond_sums`: S_I^l = sum of the elongations of the intact bonds of I in layer l;
//! 2. `bond_force`: F_I = sum_J f_IJ u_IJ (+ external loads, gravity, damping) -> a_I;
//! 3. `integrate`: v += dt a (half a kick on output steps, with the state
//!    written between the halves), kinematic constraints, u += dt v;
//! 4. `stress` (outputs and probes only): virial stress, sigma_1, strain energy.
//!
//! The fluid's pair physics (kernels, equation of state, continuity and
//! momentum terms of WCSPH) is in [`sph`].

pub mod bond;
pub mod plan;
pub mod sph;

pub use plan::{Stage, StagePlan};
