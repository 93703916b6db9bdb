//! Backends run the stages of [`crate::stages`] over all particles. The CPU
//! backend (rayon) is the fallback and the oracle; the GPU backend (wgpu,
//! WGSL kernels in `kernels/`) implements the same [`SolidBackend`] interface.
//!
//! The interface lets a GPU keep its data resident and queue many steps per
//! submission: only the calls that return values to the host (reductions
//! asked for, failures, fields, samples, health) wait for the device.

pub mod cpu;
pub mod cpu_fluid;
pub mod fluid;
pub mod gpu;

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
    /// Mass-proportional damping (a -= c v).
    pub damping: Damping,
    /// Return [`ForceReductions`] to the host (a GPU waits for them).
    pub reductions: bool,
    /// Time-step index (recorded with the failures of this stage).
    pub step: u64,
}

/// Damping of the force stage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Damping {
    /// A fixed coefficient c \[1/s\] (0: undamped).
    Fixed(f64),
    /// Underwood's adaptive dynamic relaxation: after every force stage the
    /// backend sets c = 2 omega_min with omega_min^2 = -u.F_int / (m |u|^2)
    /// (a Rayleigh quotient of the current displacement), at most `max`; the
    /// next force stage uses it. Starts at `initial`.
    Adaptive {
        /// Coefficient before the first update \[1/s\].
        initial: f64,
        /// Upper bound \[1/s\].
        max: f64,
    },
}

impl Default for Damping {
    fn default() -> Self {
        Damping::Fixed(0.0)
    }
}

/// What the health checks read.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Health {
    /// Largest speed |v| \[m/s\] among finite particles.
    pub max_speed: f64,
    /// The particle that has it.
    pub fastest: usize,
    /// First particle with a non-finite displacement or velocity.
    pub non_finite: Option<usize>,
}

/// Raw state of every particle, in f64 (parity checks, restarts).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RawState {
    /// Displacement.
    pub u: Vec<[f64; 2]>,
    /// Velocity.
    pub v: Vec<[f64; 2]>,
    /// Acceleration of the last force stage.
    pub acc: Vec<[f64; 2]>,
    /// T_I S_I^l of the last bond-sum stage.
    pub ts: Vec<[f64; 2]>,
    /// Intact-bond masks.
    pub intact: Vec<u32>,
}

/// What a restart needs of the solid, in f64 whatever the run precision
/// (float32 values convert to f64 and back exactly): the state right after
/// an output, when the velocity is at the integer time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolidCheckpoint {
    /// Displacement.
    pub u: Vec<[f64; 2]>,
    /// Compensation of the displacement sums (the low-order part of u that
    /// the last additions rounded away; see the integrate stage).
    pub u_comp: Vec<[f64; 2]>,
    /// Velocity.
    pub v: Vec<[f64; 2]>,
    /// Acceleration of the last force stage (its failures already broke
    /// their bonds, so it cannot be recomputed from u).
    pub acc: Vec<[f64; 2]>,
    /// Intact-bond masks.
    pub intact: Vec<u32>,
    /// Coefficient of adaptive dynamic relaxation, once it started \[1/s\].
    pub adaptive_damping: Option<f64>,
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
    /// Stage 2: forces -> accelerations; returns the sums when
    /// `input.reductions` (zeros otherwise).
    fn bond_force(&mut self, input: &ForceInput) -> ForceReductions;
    /// Damping coefficient the next force stage will use \[1/s\].
    fn damping(&mut self) -> f64;
    /// Collision stage: adds the pin-ball contact forces (Eq. 26-29) to the
    /// accelerations of the last force stage; `dt` is the time step of Eq. 27.
    fn collide(&mut self, dt: f64);
    /// Fracture stage: breaks every bond of the particles the last force stage
    /// found above their failure threshold.
    fn fracture(&mut self);
    /// The particles that failed since the last call, with the step of the
    /// force stage that found them, sorted by (step, particle).
    fn take_failures(&mut self) -> Vec<(u64, usize)>;
    /// Internal (bond) forces on some particles from the current state \[N\].
    fn internal_forces(&mut self, idx: &[usize]) -> Vec<[f64; 2]>;
    /// Stage 3: kick, constraints, drift.
    fn integrate(&mut self, input: &IntegrateInput);
    /// Stress of every particle and energies (needs fresh bond sums).
    fn fields(&mut self) -> (SolidFields, Energies);
    /// Stress of some particles (probes), (u, stress) each.
    fn sample(&mut self, idx: &[usize]) -> Vec<([f64; 2], [f64; 3])>;
    /// Largest speed and first non-finite particle.
    fn health(&mut self) -> Health;
    /// Sets displacement and velocity (initial conditions, restarts).
    fn set_state(&mut self, u: &[[f64; 2]], v: &[[f64; 2]]);
    /// The raw state, for checks.
    fn raw_state(&mut self) -> RawState;
    /// The state a restart needs (see [`SolidCheckpoint`]); u, v and the
    /// bond masks are those of `fields`, just read by [`Self::fields`] at
    /// this state, the backend adds what the fields lack.
    fn checkpoint(&mut self, fields: &SolidFields) -> SolidCheckpoint;
    /// Puts back the state of [`Self::checkpoint`]; `Err` when its particle
    /// count is not this backend's.
    fn restore(&mut self, c: &SolidCheckpoint) -> Result<(), String>;
    /// Displacement, velocity and the acceleration of the last force stage
    /// (bonds, loads, gravity, contacts; without the external forces of
    /// [`Self::set_external_forces`]) \[m/s²\] of every particle, in f64:
    /// the coupling places the fluid's dummy particles from them and
    /// predicts the solid's motion over a fluid step.
    fn motion_acc(&mut self) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let r = self.raw_state();
        (r.u, r.v, r.acc)
    }
    /// External force on every particle \[N\] that the integrate stage adds
    /// to the accelerations of the last force stage (v += kick (a + f / m)):
    /// the hydrodynamic forces of the coupling, held until the next call.
    /// `Err` where the backend cannot take them.
    fn set_external_forces(&mut self, f: &[[f64; 2]]) -> Result<(), String> {
        let _ = f;
        Err(format!(
            "{}: external (fluid) forces are not supported by this backend",
            self.describe()
        ))
    }
    /// An error the device reported since the last call (GPU validation,
    /// device loss, failed readback); the CPU has none.
    fn fault(&mut self) -> Option<String> {
        None
    }
}
