//! Fluid-structure coupling (paper 2.3, Eq. 18-20): the LPM solid's
//! particles are moving DBC dummies of the WCSPH fluid, the fluid's pair
//! forces go back onto them with the opposite sign, and the solid is
//! sub-cycled inside each fluid step.
//!
//! Time stepping. The solid keeps its fixed leapfrog step dt_s. At a
//! synchronisation step s (time s dt_s) the solid's velocity is brought to
//! the integer time (the first half kick), the fluid sees the solid where it
//! is and moves on by N dt_s, with N = floor(dt_fluid / dt_s) (at least 1,
//! at most the steps to the next output, and 1 with the Verlet step, whose
//! leapfrog needs the solid's modes resolved): one fluid step of N dt_s, or,
//! where the fluid needs a step shorter than dt_s, several equal steps that
//! end exactly at (s + 1) dt_s. The fluid's impulse J on each solid particle
//! over that interval becomes the constant force J / (N dt_s) of the solid's
//! next N steps, applied in the integrate stage (the half kick that opens
//! step s and the one that closes step s + N - 1 included).
//!
//! Momentum. With the symplectic step the solid receives exactly the
//! impulse the fluid gave up: fluid plus solid conserve momentum to
//! rounding, whatever N. With DualSPHysics' Verlet step the solid receives
//! dt F^n of every step, pair by pair, while the fluid's velocities leapfrog
//! v^{n+1} = v^{n-1} + 2 dt a^n: what is conserved to rounding is the
//! leapfrog momentum (P_f^n + P_f^{n-1}) / 2 + P_s^n, between Euler steps;
//! an Euler step moves it by (P_f^n - P_f^{n-1} - dt F^n) / 2, the split
//! between the two interleaved velocity sequences (docs/VALIDATION.md,
//! "Verlet in coupled cases"). Where the fluid's step changes (equal
//! sub-steps of a different number), the Verlet step is an Euler step
//! (`FluidSettings::euler_when_dt_changes`).
//!
//! The fluid works per metre of depth; a solid particle of thickness t
//! receives t times the force per metre.
//!
//! Backends. The fluid is any [`CoupledFluid`] (`CpuFluid` in f64 or
//! `GpuFluid` in f32) and the solid any [`SolidBackend`] with external
//! forces. Per synchronisation the host reads the solid's u and v, writes
//! the dummies' positions and velocities, reads the fluid's variable dt once
//! per fluid step and the impulse on the dummies once, and writes the
//! solid's external forces; a row of `Fsi.csv` reads a GPU fluid's
//! velocities and flags, a gauge row or a snapshot its full state.

use super::fluid_run::{build, log_fluid, resolve, FluidOutputs, FluidResolved};
use crate::backend::cpu_fluid::CpuFluid;
use crate::backend::fluid::{CoupledFluid, FluidState};
use crate::backend::SolidBackend;
use crate::case::{Case, FluidSetup};
use crate::io::restart::{FluidLoop, Restart};
use crate::model::walls::CaseParticles;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The fluid side of a coupled run and its outputs.
pub struct Coupling<F: CoupledFluid = CpuFluid> {
    /// The fluid, with the solid's particles as dummies.
    pub fluid: F,
    /// Resolved fluid constants (h, c0).
    pub resolved: FluidResolved,
    outputs: FluidOutputs,
    /// Reference positions of the solid particles.
    x0: Vec<[f64; 2]>,
    /// Thickness and mass of each solid particle.
    thickness: Vec<f64>,
    mass: Vec<f64>,
    /// Solid step \[s\].
    dt: f64,
    /// CFL number of the fluid.
    cfl: f64,
    /// Solid step of the next synchronisation.
    next_sync: u64,
    /// Hydrodynamic force on each solid particle of the current interval \[N\].
    forces: Vec<[f64; 2]>,
    /// Solid bodies (mk, particles) for the force gauge.
    bodies: Vec<(u32, Vec<usize>)>,
    fsi_csv: BufWriter<File>,
    /// Interval of the `Fsi.csv` rows (the gauges' interval; 0: every synchronisation).
    row_interval: f64,
    next_row: f64,
    out: PathBuf,
    parts_out_max: f64,
    /// Synchronisations so far.
    pub syncs: u64,
    /// Largest number of solid steps per synchronisation.
    pub max_substeps: u64,
    /// Fluid steps before this invocation (a restart's).
    steps0: u64,
    /// The fluid takes the Verlet step (at most one solid step per fluid step).
    verlet: bool,
}

impl Coupling<CpuFluid> {
    /// Builds the fluid of a coupled case on the CPU and prepares
    /// `RunFluid.csv`, `Gauges.csv`, `PartFluid.pvd` and `Fsi.csv` under `out`
    /// (`vtk/` must exist). The solid's step is set by [`Self::set_solid_dt`].
    pub fn new(case: &Case, f: &FluidSetup, all: &CaseParticles, out: &Path, resume: Option<&Restart>) -> Result<Self, String> {
        Self::with_fluid(case, f, all, out, resume, Ok)
    }
}

impl<F: CoupledFluid> Coupling<F> {
    /// As [`Coupling::new`], the fluid being `make` of the CPU fluid built
    /// from the case (e.g. a `GpuFluid` uploaded from it). With `resume`,
    /// the fluid, the schedules and the outputs continue a restart file.
    pub fn with_fluid(
        case: &Case,
        f: &FluidSetup,
        all: &CaseParticles,
        out: &Path,
        resume: Option<&Restart>,
        make: impl FnOnce(CpuFluid) -> Result<F, String>,
    ) -> Result<Self, String> {
        let r = resolve(case, f, all)?;
        let mut fluid = make(build(case, f, all, &r))?;
        let state = match resume {
            Some(rs) => {
                let fl = rs.fluid_loop(out)?;
                fluid.restore(&fl.state, fl.counters)?;
                Some((fl, rs.files.as_slice()))
            }
            None => None,
        };
        log_fluid(case, f, all, &r);
        let p = &all.solid;
        let thickness: Vec<f64> = p.material.iter().map(|&m| case.materials[m as usize].thickness).collect();
        let consts: Vec<_> = case.materials.iter().map(|m| m.lattice_constants(p.dp)).collect();
        let mass = p.material.iter().map(|&m| consts[m as usize].mass).collect();
        let mut mks: Vec<u32> = p.mk.clone();
        mks.sort_unstable();
        mks.dedup();
        let bodies: Vec<(u32, Vec<usize>)> = mks.iter().map(|&m| (m, (0..p.len()).filter(|&i| p.mk[i] == m).collect())).collect();
        let err = |e: std::io::Error| format!("{}: {e}", out.display());
        let (mut fsi_csv, fresh) = super::outputs::open_csv(out, "Fsi.csv", state.map(|s| s.1))?;
        let mut head = String::from(
            "time [s],fluid_steps,fluid_px [kg/s],fluid_pz [kg/s],solid_px [kg/s],solid_pz [kg/s],total_px [kg/s],total_pz [kg/s],fluid_kinetic [J/m]",
        );
        for (m, _) in &bodies {
            head.push_str(&format!(",mk{m} Fx [N/m],mk{m} Fz [N/m]"));
        }
        if fresh {
            writeln!(fsi_csv, "{head}").map_err(err)?;
        }
        let [next_sync, syncs, max_substeps] = state.map(|s| s.0.coupling).unwrap_or([0; 3]);
        let mut outputs = FluidOutputs::new(case, f, all, out, state)?;
        if f.options.mdbc.is_some() {
            // The fixed walls' ghost nodes (`Ghost` in the snapshots).
            outputs.set_ghosts(super::fluid_run::ghost_vectors(f, all, r.h, case.dp));
        }
        Ok(Self {
            outputs,
            steps0: fluid.steps(),
            fluid,
            resolved: r,
            x0: p.pos.clone(),
            thickness,
            mass,
            dt: 0.0,
            cfl: f.constants.cfl,
            next_sync,
            forces: state.map(|s| s.0.forces.clone()).unwrap_or_else(|| vec![[0.0; 2]; p.len()]),
            bodies,
            fsi_csv,
            row_interval: f.gauges.as_ref().map(|g| g.interval).unwrap_or(0.0),
            next_row: state.map(|s| s.0.next_row).unwrap_or(0.0),
            out: out.to_path_buf(),
            parts_out_max: f.options.parts_out_max,
            syncs,
            max_substeps,
            verlet: matches!(f.options.integrator, crate::stages::sph::Integrator::Verlet { .. }),
        })
    }

    /// The fluid's own step as the coupling fits the solid's to it:
    /// dt_f = 0.9 CFL h / c0, below the fluid's acoustic step by more than
    /// its viscous term shortens it at flow speeds up to 0.1 c0.
    pub fn fluid_step(&self) -> f64 {
        0.9 * self.cfl * self.resolved.h / self.resolved.c0
    }

    /// The solid step to use instead of the stable `dt`: the largest
    /// dt_f / k or k dt_f (k an integer) not above `dt`, with dt_f the
    /// fluid's own step ([`Self::fluid_step`]), so that a fluid step holds
    /// a whole number of solid steps (or a solid step a whole number of
    /// fluid steps) and the fluid is not held to a shorter step than its
    /// own.
    pub fn fit_solid_dt(&self, dt: f64) -> f64 {
        let dt_f = self.fluid_step();
        if dt >= dt_f {
            dt_f * (dt / dt_f).floor()
        } else {
            dt_f / (dt_f / dt).ceil()
        }
    }

    /// Sets the solid's step \[s\]. With the Verlet step, whose fluid steps
    /// are at most one solid step (one interaction each), warns when the
    /// symplectic step (two interactions per step, the solid sub-cycled)
    /// would need fewer interactions.
    pub fn set_solid_dt(&mut self, dt: f64) {
        self.dt = dt;
        let dt_f = self.fluid_step();
        let gain = 0.5 * dt_f / dt;
        if self.verlet && gain > 1.05 {
            log::warn!(
                "StepAlgorithm 1 (Verlet) in a coupled case: every fluid step is one solid step of {dt:.4e} s (the leapfrog must resolve the solid's modes), {:.1} times shorter than the fluid's own {dt_f:.4e} s; StepAlgorithm 2 (symplectic) sub-cycles the solid and would take about {gain:.1} times fewer interactions",
                dt_f / dt
            );
        }
    }

    /// True when step `step` synchronises solid and fluid.
    pub fn due(&self, step: u64) -> bool {
        step == self.next_sync
    }

    /// Synchronisation at solid step `step` (the solid's velocity at the
    /// integer time): writes a row of `Fsi.csv` when one is due (every
    /// `<gauges interval>`, or every synchronisation without gauges), moves the dummies to the
    /// solid, advances the fluid by N dt_s (N at most `max_n`) and sets the
    /// hydrodynamic forces of the solid's next N steps.
    pub fn sync<B: SolidBackend>(&mut self, solid: &mut B, step: u64, max_n: u64) -> Result<(), String> {
        let (u, v) = solid.motion();
        if self.fluid.time() >= self.next_row - 1e-9 * self.dt {
            self.fsi_row(&v)?;
            while self.row_interval > 0.0 && self.next_row <= self.fluid.time() + 1e-9 * self.dt {
                self.next_row += self.row_interval;
            }
        }
        let pos: Vec<[f64; 2]> = self.x0.iter().zip(&u).map(|(x, d)| [x[0] + d[0], x[1] + d[1]]).collect();
        self.fluid.set_solid_motion(&pos, &v)?;
        let dt_s = self.dt;
        let max_n = max_n.max(1);
        let mut n = 1u64;
        let last_good = self.outputs.last_good();
        let fail = |e: String, fl: &F| {
            format!(
                "health check failed at fluid step {} (solid step {step}): {e}. Last good fluid snapshot: {last_good}",
                fl.steps()
            )
        };
        let t_end_of = |n: u64| (step + n) as f64 * dt_s;
        // With Verlet a fluid step is at most one solid step: the leapfrog
        // v^{n+1} = v^{n-1} + 2 dt a^n follows a mode of frequency w only
        // while w dt < 1 (the symplectic step while w dt < 2), and the
        // solid's own modes drive the water at the wall; with two solid
        // steps per fluid step case G's gate and the water beside it
        // oscillate at 12 kHz, growing (docs/VALIDATION.md).
        let most = if self.verlet { 1 } else { max_n };
        self.fluid
            .step_with(&mut |dv| {
                if dv >= dt_s {
                    n = ((dv / dt_s).floor() as u64).clamp(1, most);
                    n as f64 * dt_s
                } else {
                    dt_s / (dt_s / dv).ceil()
                }
            })
            .map_err(|e| fail(e, &self.fluid))?;
        let t_end = t_end_of(n);
        let left = t_end - self.fluid.time();
        if left > 1e-9 * dt_s {
            self.fluid.advance_by(left).map_err(|e| fail(e, &self.fluid))?;
        }
        self.fluid.set_time(t_end);
        let imp = self.fluid.take_impulse()?;
        let span = n as f64 * dt_s;
        for ((f, j), t) in self.forces.iter_mut().zip(&imp).zip(&self.thickness) {
            *f = [j[0] * t / span, j[1] * t / span];
        }
        solid.set_external_forces(&self.forces)?;
        self.next_sync = step + n;
        self.syncs += 1;
        self.max_substeps = self.max_substeps.max(n);
        let fl = &self.fluid;
        self.outputs
            .check_exclusion_counts(fl.excluded_counts(), fl.time(), fl.steps(), self.parts_out_max)?;
        if self.outputs.gauge_due(self.fluid.time()) {
            let view = self.fluid.view();
            self.outputs.gauges(&view, false)?;
        }
        Ok(())
    }

    /// A row of `Fsi.csv`: momenta of fluid and solid (per metre of depth)
    /// and the hydrodynamic force on each solid body over the last interval.
    fn fsi_row(&mut self, v: &[[f64; 2]]) -> Result<(), String> {
        let (pf, kinetic) = self.fluid.momentum_energy();
        let (time, steps) = (self.fluid.time(), self.fluid.steps());
        let ps = v
            .iter()
            .zip(self.mass.iter().zip(&self.thickness))
            .fold([0.0; 2], |a, (v, (m, t))| [a[0] + m * v[0] / t, a[1] + m * v[1] / t]);
        let mut row = format!(
            "{:.9e},{},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.9e}",
            time,
            steps,
            pf[0],
            pf[1],
            ps[0],
            ps[1],
            pf[0] + ps[0],
            pf[1] + ps[1],
            kinetic
        );
        for (_, idx) in &self.bodies {
            let f = idx.iter().fold([0.0; 2], |a, &i| {
                [
                    a[0] + self.forces[i][0] / self.thickness[i],
                    a[1] + self.forces[i][1] / self.thickness[i],
                ]
            });
            row.push_str(&format!(",{:.9e},{:.9e}", f[0], f[1]));
        }
        writeln!(self.fsi_csv, "{row}").map_err(|e| format!("{}: {e}", self.out.display()))
    }

    /// The fluid's snapshot and gauges at an output (a synchronisation
    /// time); returns the fluid's part of this output's restart file, from
    /// the same read of the state (the fluid is then at the solid's time and
    /// owes it no impulse).
    pub fn output(&mut self, wall_time: f64) -> Result<FluidLoop, String> {
        let view = self.fluid.view();
        self.outputs.gauges(&view, true)?;
        // The solid's output line gives the progress.
        self.outputs.snapshot(&view, wall_time, "")?;
        let (state, counters) = (FluidState::of_cpu(&view), (view.time, view.steps, view.last_dt));
        drop(view);
        Ok(self.loop_state(state, counters))
    }

    /// The fluid's part of a restart file, with nothing written (a
    /// checkpoint between outputs, at a synchronisation).
    pub fn checkpoint(&mut self) -> FluidLoop {
        let view = self.fluid.view();
        let (state, counters) = (FluidState::of_cpu(&view), (view.time, view.steps, view.last_dt));
        drop(view);
        self.loop_state(state, counters)
    }

    /// The fluid's loop around the particle state `state` and its counters.
    fn loop_state(&self, state: FluidState, counters: (f64, u64, f64)) -> FluidLoop {
        FluidLoop {
            state,
            counters,
            next_out: 0.0,
            next_gauge: self.outputs.next_gauge(),
            pvd: self.outputs.pvd().to_vec(),
            coupling: [self.next_sync, self.syncs, self.max_substeps],
            next_row: self.next_row,
            forces: self.forces.clone(),
            bodies: Vec::new(),
        }
    }

    /// Flushes the fluid's CSV files.
    pub fn finish(&mut self) -> Result<(), String> {
        self.outputs.finish()?;
        self.fsi_csv.flush().map_err(|e| format!("{}: {e}", self.out.display()))
    }

    /// Lines for `Run.summary`; `wall` is the run's wall time \[s\].
    pub fn summary_lines(&self, wall: f64) -> String {
        let ex = self.fluid.excluded_counts();
        let kinds = self.fluid.kinds();
        format!(
            "coupling sph-lpm\nfluid_particles {}\nfluid_side_particles {}\nfluid_steps {}\nfluid_particle_steps_per_s {:.4e}\nsynchronisations {}\nmax_solid_steps_per_fluid_step {}\nfluid_excluded {} domain {} density {} nonfinite {}\n",
            kinds.iter().filter(|&&k| k == crate::backend::cpu_fluid::FluidKind::Fluid).count(),
            kinds.len(),
            self.fluid.steps(),
            kinds.len() as f64 * (self.fluid.steps() - self.steps0) as f64 / wall.max(1e-12),
            self.syncs,
            self.max_substeps,
            ex.iter().sum::<usize>(),
            ex[0],
            ex[1],
            ex[2]
        )
    }
}
