//! What the fluid time loop needs from a fluid backend, shared by
//! [`CpuFluid`] (rayon, f64) and [`GpuFluid`] (wgpu, f32): stepping to a
//! time, the counters, and the state read back (with the CPU's gauges over
//! it), and for coupled runs [`CoupledFluid`] (solid dummies).

use crate::backend::cpu_fluid::{CpuFluid, Exclusion, FluidKind, FluidSettings, VerletPrevious};
use crate::backend::gpu::fluid::GpuFluid;

/// The particles of a fluid backend at one time (positions in the case's
/// coordinates).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FluidState {
    /// Positions \[m\].
    pub pos: Vec<[f64; 2]>,
    /// Velocities \[m/s\].
    pub vel: Vec<[f64; 2]>,
    /// Densities \[kg/m^3\].
    pub rho: Vec<f64>,
    /// Why and when each particle was excluded (None while active).
    pub excluded: Vec<Option<(Exclusion, f64)>>,
    /// Verlet runs: velocities and densities one step back (None with the
    /// symplectic step, or before the first Verlet step).
    pub previous: Option<VerletPrevious>,
}

impl FluidState {
    /// The state of a CPU fluid.
    pub fn of_cpu(f: &CpuFluid) -> Self {
        Self {
            pos: f.pos.clone(),
            vel: f.vel.clone(),
            rho: f.rho.clone(),
            excluded: (0..f.len()).map(|i| f.exclusion(i)).collect(),
            previous: f.previous().cloned(),
        }
    }

    fn active_fluid<'a>(&'a self, kind: &'a [FluidKind]) -> impl Iterator<Item = usize> + 'a {
        (0..self.pos.len()).filter(move |&i| kind[i] == FluidKind::Fluid && self.excluded[i].is_none())
    }

    /// Kinetic energy of the active fluid particles \[J\] (per unit thickness).
    pub fn kinetic_energy(&self, kind: &[FluidKind], mass: &[f64]) -> f64 {
        self.active_fluid(kind)
            .map(|i| 0.5 * mass[i] * (self.vel[i][0].powi(2) + self.vel[i][1].powi(2)))
            .sum()
    }

    /// Total momentum of the active fluid particles \[kg m/s\].
    pub fn momentum(&self, kind: &[FluidKind], mass: &[f64]) -> [f64; 2] {
        self.active_fluid(kind)
            .fold([0.0; 2], |m, i| [m[0] + mass[i] * self.vel[i][0], m[1] + mass[i] * self.vel[i][1]])
    }

    /// A CPU fluid holding the active particles of this state, for the
    /// gauges (`pressure_at`, `velocity_at`, `free_surface`, `front` only see
    /// active fluid particles, so they give the values of this state).
    pub fn gauge_fluid(&self, set: FluidSettings, kind: &[FluidKind], mass: &[f64]) -> CpuFluid {
        let idx: Vec<usize> = (0..self.pos.len()).filter(|&i| self.excluded[i].is_none()).collect();
        let mut f = CpuFluid::new(
            set,
            idx.iter().map(|&i| kind[i]).collect(),
            idx.iter().map(|&i| self.pos[i]).collect(),
            idx.iter().map(|&i| self.rho[i]).collect(),
            idx.iter().map(|&i| mass[i]).collect(),
        );
        f.vel = idx.iter().map(|&i| self.vel[i]).collect();
        f
    }
}

/// A fluid backend as the time loop drives it.
pub trait FluidBackend {
    /// One line for logs: backend, precision, threads or adapter.
    fn describe(&self) -> String;
    /// Particles (fluid and boundary, excluded ones included).
    fn len(&self) -> usize;
    /// True without particles.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Steps while the time is below `t_target` and fewer than `max_steps`
    /// were taken; returns the steps taken. `Err` when dt collapses below
    /// DtMin (or the device fails).
    fn advance(&mut self, t_target: f64, max_steps: u64) -> Result<u64, String>;
    /// Simulated time \[s\].
    fn time(&self) -> f64;
    /// Steps taken.
    fn steps(&self) -> u64;
    /// Time step of the last step \[s\].
    fn last_dt(&self) -> f64;
    /// Excluded fluid particles by reason (domain, density, non-finite).
    fn excluded_counts(&self) -> [usize; 3];
    /// The particles now (a GPU reads them back).
    fn state(&mut self) -> FluidState;
    /// Kind of each particle.
    fn kinds(&self) -> &[FluidKind];
    /// Mass of each particle.
    fn masses(&self) -> &[f64];
    /// The fluid as a CPU fluid, for gauges and snapshots (a GPU reads its
    /// state back).
    fn view(&mut self) -> FluidView<'_>;
    /// Puts back a state read by [`Self::state`] with its counters (time,
    /// steps, last dt): the symplectic step starts from positions,
    /// velocities and densities alone, a Verlet step also from the
    /// velocities and densities one step back, which the state holds, so
    /// this is all a restart needs.
    fn restore(&mut self, state: &FluidState, counters: (f64, u64, f64)) -> Result<(), String>;
}

impl FluidBackend for CpuFluid {
    fn describe(&self) -> String {
        format!("cpu f64 fluid, {} thread(s)", rayon::current_num_threads())
    }
    fn len(&self) -> usize {
        CpuFluid::len(self)
    }
    fn advance(&mut self, t_target: f64, max_steps: u64) -> Result<u64, String> {
        let mut k = 0;
        while k < max_steps && self.time < t_target {
            self.step()?;
            k += 1;
        }
        Ok(k)
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn steps(&self) -> u64 {
        self.steps
    }
    fn last_dt(&self) -> f64 {
        self.last_dt
    }
    fn excluded_counts(&self) -> [usize; 3] {
        CpuFluid::excluded_counts(self)
    }
    fn state(&mut self) -> FluidState {
        FluidState::of_cpu(self)
    }
    fn kinds(&self) -> &[FluidKind] {
        &self.kind
    }
    fn masses(&self) -> &[f64] {
        &self.mass
    }
    fn view(&mut self) -> FluidView<'_> {
        FluidView::Borrowed(self)
    }
    fn restore(&mut self, state: &FluidState, counters: (f64, u64, f64)) -> Result<(), String> {
        CpuFluid::restore(self, state, counters)
    }
}

impl FluidBackend for GpuFluid {
    fn describe(&self) -> String {
        GpuFluid::describe(self)
    }
    fn len(&self) -> usize {
        GpuFluid::len(self)
    }
    fn advance(&mut self, t_target: f64, max_steps: u64) -> Result<u64, String> {
        GpuFluid::advance(self, t_target, max_steps)
    }
    fn time(&self) -> f64 {
        GpuFluid::time(self)
    }
    fn steps(&self) -> u64 {
        GpuFluid::steps(self)
    }
    fn last_dt(&self) -> f64 {
        GpuFluid::last_dt(self)
    }
    fn excluded_counts(&self) -> [usize; 3] {
        GpuFluid::excluded_counts(self)
    }
    fn state(&mut self) -> FluidState {
        self.read_state()
    }
    fn kinds(&self) -> &[FluidKind] {
        self.kind()
    }
    fn masses(&self) -> &[f64] {
        self.mass()
    }
    fn view(&mut self) -> FluidView<'_> {
        let st = self.read_state();
        let counters = (self.time(), self.steps(), self.last_dt());
        FluidView::Owned(Box::new(CpuFluid::from_state(
            *self.settings(),
            self.kind(),
            self.mass(),
            &st,
            counters,
        )))
    }
    fn restore(&mut self, state: &FluidState, counters: (f64, u64, f64)) -> Result<(), String> {
        GpuFluid::restore(self, state, counters)
    }
}

/// The fluid as outputs and gauges read it: the CPU fluid itself, or a CPU
/// copy of the state read back from a GPU.
pub enum FluidView<'a> {
    /// The CPU fluid.
    Borrowed(&'a CpuFluid),
    /// A copy (GPU state read back).
    Owned(Box<CpuFluid>),
}

impl std::ops::Deref for FluidView<'_> {
    type Target = CpuFluid;
    fn deref(&self) -> &CpuFluid {
        match self {
            FluidView::Borrowed(f) => f,
            FluidView::Owned(f) => f,
        }
    }
}

/// A fluid backend whose solid dummies ([`FluidKind::Solid`]) move with an
/// LPM solid, as [`crate::solver::coupling::Coupling`] drives it.
pub trait CoupledFluid: FluidBackend {
    /// Moves the solid dummies to the solid's positions and velocities (one
    /// entry per solid particle, in order).
    fn set_solid_motion(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Result<(), String>;
    /// mDBC on moving walls: the solid dummies' ghost-node vectors now (one
    /// per dummy, in order; `CpuFluid::set_solid_normals`).
    fn set_solid_normals(&mut self, normals: &[[f64; 2]]) -> Result<(), String>;
    /// One step of the integrator whose dt is `choose(variable dt)` (at
    /// most the variable dt); returns the step used. `Err` when dt collapses.
    fn step_with(&mut self, choose: &mut dyn FnMut(f64) -> f64) -> Result<f64, String>;
    /// Advances by exactly `duration` in equal steps no longer than the
    /// variable dt; returns the number of steps.
    fn advance_by(&mut self, duration: f64) -> Result<u32, String> {
        let t_end = self.time() + duration;
        let mut n = 0;
        loop {
            let left = t_end - self.time();
            if !(left > 1e-12 * duration) {
                break;
            }
            self.step_with(&mut |dt| if dt >= left { left } else { left / (left / dt).ceil() })?;
            n += 1;
        }
        self.set_time(t_end);
        Ok(n)
    }
    /// The impulse of the fluid on each solid dummy since the last call
    /// \[N s per metre of thickness\]; resets it.
    fn take_impulse(&mut self) -> Result<Vec<[f64; 2]>, String>;
    /// Sets the simulated time \[s\].
    fn set_time(&mut self, t: f64);
    /// Total momentum \[kg m/s\] and kinetic energy \[J\] of the active
    /// fluid particles (a GPU reads only velocities and flags).
    fn momentum_energy(&mut self) -> ([f64; 2], f64) {
        let v = self.view();
        (v.momentum(), v.kinetic_energy())
    }
}

impl CoupledFluid for CpuFluid {
    fn set_solid_motion(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Result<(), String> {
        CpuFluid::set_solid_motion(self, pos, vel);
        Ok(())
    }
    fn set_solid_normals(&mut self, normals: &[[f64; 2]]) -> Result<(), String> {
        CpuFluid::set_solid_normals(self, normals);
        Ok(())
    }
    fn step_with(&mut self, choose: &mut dyn FnMut(f64) -> f64) -> Result<f64, String> {
        CpuFluid::step_with(self, choose)
    }
    fn advance_by(&mut self, duration: f64) -> Result<u32, String> {
        CpuFluid::advance_by(self, duration)
    }
    fn take_impulse(&mut self) -> Result<Vec<[f64; 2]>, String> {
        Ok(CpuFluid::take_impulse(self))
    }
    fn set_time(&mut self, t: f64) {
        self.time = t;
    }
}

impl CoupledFluid for GpuFluid {
    fn set_solid_motion(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Result<(), String> {
        GpuFluid::set_solid_motion(self, pos, vel)
    }
    fn set_solid_normals(&mut self, normals: &[[f64; 2]]) -> Result<(), String> {
        GpuFluid::set_solid_normals(self, normals)
    }
    fn step_with(&mut self, choose: &mut dyn FnMut(f64) -> f64) -> Result<f64, String> {
        GpuFluid::step_with(self, choose)
    }
    fn take_impulse(&mut self) -> Result<Vec<[f64; 2]>, String> {
        GpuFluid::take_impulse(self)
    }
    fn set_time(&mut self, t: f64) {
        GpuFluid::set_time(self, t)
    }
    fn momentum_energy(&mut self) -> ([f64; 2], f64) {
        GpuFluid::momentum_energy(self)
    }
}
