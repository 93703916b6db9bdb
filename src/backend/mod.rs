//! Backends run the stages of [`crate::stages`] over all particles. The CPU
//! backend (rayon) is the fallback and the oracle; the GPU backend (wgpu)
//! implements the same [`SolidBackend`] interface.

pub mod cpu;

use crate::stages::bond::principal_stresses;

/// Sums the force stage returns when asked (dynamic relaxation, checks).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceReductions {
    /// Sum of u . F_int (= -u^T K u for a linear solid) \[J\].
    pub u_dot_f: f64,
    /// Sum of m |u|^2 \[kg m^2\].
    pub m_u2: f64,
    /// Sum of |F_int + F_ext|^2 over free components \[N^2\].
    pub residual2: f64,
    /// Sum of |F_ext|^2 over free components plus |F_int|^2 over constrained
    /// ones (reactions) \[N^2\].
    pub reference2: f64,
}

/// Per-step inputs of the force stage.
#[derive(Clone, Debug, Default)]
pub struct ForceInput {
    /// Force per particle of each load group (index 0 = no load).
    pub loads: Vec<[f64; 2]>,
    /// Constrained-component masks of each constraint group (index 0 = none).
    pub masks: Vec<u32>,
    /// Body acceleration (x, z).
    pub gravity: [f64; 2],
    /// Mass-proportional damping coefficient c \[1/s\] (a -= c v).
    pub damping: f64,
    /// Compute [`ForceReductions`].
    pub reductions: bool,
}

/// Per-step inputs of the integrate stage.
#[derive(Clone, Debug, Default)]
pub struct IntegrateInput {
    /// Kick v += kick a.
    pub kick: f64,
    /// Drift u += drift v after the kick (0: no drift).
    pub drift: f64,
    /// Constrained-component masks per constraint group.
    pub masks: Vec<u32>,
    /// Prescribed velocity per constraint group.
    pub velocity: Vec<[f64; 2]>,
}

/// Output fields, in f64 whatever the run precision.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolidFields {
    /// Displacement (x, z) \[m\].
    pub u: Vec<[f64; 2]>,
    /// Velocity (x, z) \[m/s\].
    pub v: Vec<[f64; 2]>,
    /// Stress (sxx, szz, sxz) \[Pa\].
    pub stress: Vec<[f64; 3]>,
    /// Intact-bond masks.
    pub intact: Vec<u32>,
}

impl SolidFields {
    /// Maximum principal stress of particle `i`.
    pub fn sigma1(&self, i: usize) -> f64 {
        principal_stresses(self.stress[i]).0
    }
}

/// Energies of the solid.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energies {
    /// Kinetic energy \[J\].
    pub kinetic: f64,
    /// Strain energy of the bonds and the non-local terms \[J\].
    pub strain: f64,
}

/// What a backend offers the time loop.
pub trait SolidBackend {
    /// Human-readable name (`cpu f32, 2 threads`).
    fn describe(&self) -> String;
    /// Stage 1: same-layer elongation sums.
    fn bond_sums(&mut self);
    /// Stage 2: forces -> accelerations; returns sums when asked.
    fn bond_force(&mut self, input: &ForceInput) -> ForceReductions;
    /// Collision stage: adds the pin-ball contact forces (Eq. 26-29) to the
    /// accelerations of the last force stage; `dt` is the time step of Eq. 27.
    fn collide(&mut self, dt: f64);
    /// Fracture stage: breaks every bond of the particles the last force stage
    /// found above their failure threshold; returns those particles.
    fn fracture(&mut self) -> Vec<usize>;
    /// Internal (bond) forces on some particles from the current state \[N\].
    fn internal_forces(&mut self, idx: &[usize]) -> Vec<[f64; 2]>;
    /// Stage 3: kick, constraints, drift.
    fn integrate(&mut self, input: &IntegrateInput);
    /// Stress of every particle and energies (needs fresh bond sums).
    fn fields(&mut self) -> (SolidFields, Energies);
    /// Stress of some particles (probes), (u, stress) each.
    fn sample(&mut self, idx: &[usize]) -> Vec<([f64; 2], [f64; 3])>;
    /// Maximum speed |v| and the particle that has it.
    fn max_speed(&self) -> (f64, usize);
    /// First particle with a non-finite displacement or velocity.
    fn first_non_finite(&self) -> Option<usize>;
}
