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
//! step s and the one that closes step s + N - 1 included). Over the fluid
//! step the dummies move at the solid's predicted mean velocity
//! v + a span / 2 (see [`Coupling::sync`]).
//!
//! Moving walls. A case's `<motion>` walls are dummies too, before the
//! solid's; every synchronisation places them from their motion. A solid
//! particle closing in on one within Dp stops the run: the solid's pin-ball
//! contact covers the fixed walls only.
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
//! forces. Per synchronisation the host reads the solid's u, v and
//! acceleration, writes
//! the dummies' positions and velocities, reads the fluid's variable dt once
//! per fluid step and the impulse on the dummies once, and writes the
//! solid's external forces; a row of `Fsi.csv` reads a GPU fluid's
//! velocities and flags, a gauge row or a snapshot its full state.

use super::fluid_run::{build, log_fluid, resolve, FluidOutputs, FluidResolved, MovingWalls};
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
    /// The walls that follow a `<motion>` (None without): the fluid's
    /// dummies before the solid's, placed from their motion at every
    /// synchronisation.
    moving: Option<MovingWalls>,
    /// mDBC: the moving walls' ghost-node vectors at the start (None where
    /// they have none), turned with their walls.
    moving_normals: Option<Vec<[f64; 2]>>,
    /// Index of the first moving wall among the fluid's particles.
    first_moving: usize,
    /// Group (mk) of each solid particle.
    solid_mk: Vec<u32>,
    /// Lattice spacing \[m\].
    dp: f64,
    /// The components of each solid particle that its constraints
    /// prescribe (fixed or driven): their motion is not predicted.
    held: Vec<[bool; 2]>,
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
        let moving = MovingWalls::start(case, f, all, &r)?;
        let n_moving = moving.as_ref().map_or(0, |m| m.len());
        // The moving walls follow the fixed ones (gen::fill), the solid's
        // dummies follow the walls (fluid_run::build).
        let first_moving = all.fluid.len() + all.walls.len() - n_moving;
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
        let mut moving_normals = None;
        if f.options.mdbc.is_some() {
            // The walls' ghost nodes (`Ghost` in the snapshots); those of
            // the moving walls turn with them.
            let g = super::fluid_run::ghost_vectors(f, all, r.h, case.dp);
            let n0 = &g[first_moving..first_moving + n_moving];
            moving_normals = n0.iter().any(|n| *n != [0.0; 2]).then(|| n0.to_vec());
            outputs.set_ghosts(g);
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
            moving,
            moving_normals,
            first_moving,
            solid_mk: p.mk.clone(),
            dp: case.dp,
            held: vec![[false; 2]; p.len()],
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

    /// The solid's constraints: the components they prescribe keep their
    /// velocity over a fluid step (see [`Self::sync`]).
    pub fn set_constraints(&mut self, bc: &super::boundary::BoundarySetup) {
        if bc.constraint_group.is_empty() {
            return;
        }
        for (h, &g) in self.held.iter_mut().zip(&bc.constraint_group) {
            let c = bc.constraint_groups[g as usize];
            *h = [c[0].is_some(), c[1].is_some()];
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
        let (u, v, acc) = solid.motion_acc();
        if self.fluid.time() >= self.next_row - 1e-9 * self.dt {
            self.fsi_row(&v)?;
            while self.row_interval > 0.0 && self.next_row <= self.fluid.time() + 1e-9 * self.dt {
                self.next_row += self.row_interval;
            }
        }
        let pos: Vec<[f64; 2]> = self.x0.iter().zip(&u).map(|(x, d)| [x[0] + d[0], x[1] + d[1]]).collect();
        // The dummies move over the fluid step as the solid will: at its
        // mean velocity v + a span / 2, a its acceleration now (the last
        // force stage's plus the fluid's force of the last interval), span
        // the last interval's length (the next one's is not known yet).
        // At the solid's velocity now, their densities (continuity) would
        // lag its motion, and the lag feeds energy into the solid's
        // fast modes: a plate under water would vibrate ever more
        // (docs/VALIDATION.md, "The dummies' velocity over a fluid step").
        let half = 0.5 * self.fluid.last_dt().max(self.dt);
        let vel: Vec<[f64; 2]> = (0..v.len())
            .map(|i| {
                let mut w = v[i];
                for d in 0..2 {
                    if !self.held[i][d] {
                        w[d] += half * (acc[i][d] + self.forces[i][d] / self.mass[i]);
                    }
                }
                w
            })
            .collect();
        let n_moving = self.place_dummies(pos, &vel, step)?;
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
        // The moving walls' impulse is the motion's work, not the solid's.
        for ((f, j), t) in self.forces.iter_mut().zip(&imp[n_moving..]).zip(&self.thickness) {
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

    /// Places the fluid's dummies: the moving walls where their motion has
    /// them at the fluid's time (checked against the domain and the solid)
    /// and the solid's particles at `pos` with velocities `v`; returns the
    /// number of moving wall particles (the first dummies).
    fn place_dummies(&mut self, pos: Vec<[f64; 2]>, v: &[[f64; 2]], step: u64) -> Result<usize, String> {
        let Some(m) = &mut self.moving else {
            self.fluid.set_solid_motion(&pos, v)?;
            return Ok(0);
        };
        let t = self.fluid.time();
        let (mut p, mut w) = m.at(t);
        let (outputs, steps) = (&self.outputs, self.fluid.steps());
        let fail = |e: String| {
            format!(
                "health check failed at fluid step {steps} (solid step {step}): {e}. Last good fluid snapshot: {}",
                outputs.last_good()
            )
        };
        m.check_inside(&p, self.resolved.domain, t).map_err(fail)?;
        solid_clear_of_moving_walls(&|k| m.mk_of(k), &p, &w, &pos, v, &self.solid_mk, self.dp, t).map_err(fail)?;
        let n_moving = p.len();
        if let Some(n0) = &self.moving_normals {
            let mut g = m.turned(n0);
            g.resize(n_moving + pos.len(), [0.0; 2]);
            self.fluid.set_solid_normals(&g)?;
        }
        p.extend(pos);
        w.extend_from_slice(v);
        self.fluid.set_solid_motion(&p, &w)?;
        Ok(n_moving)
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
        if let (Some(m), Some(n0)) = (&mut self.moving, &self.moving_normals) {
            m.turn_to(self.fluid.time());
            self.outputs.set_moving_ghosts(self.first_moving, &m.turned(n0));
        }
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

/// `Err` when a particle of the solid (at `solid_pos`, velocities
/// `solid_vel`, groups `solid_mk`) is closer than `dp` to a particle of the
/// moving walls (at `wall_pos`, velocities `wall_vel`, groups `wall_mk`, at
/// time `t`) and
/// approaching it: there the pin-ball contact of paper Eq. 26-29 would act,
/// and it covers the fixed walls only (the solid's dummies do not interact
/// with the walls in the fluid's pairs either), so the solid would pass
/// into the moving wall unseen. The walls are binned in cells of `dp`;
/// only the solid's particles in their bounding box are looked at.
#[allow(clippy::too_many_arguments)]
fn solid_clear_of_moving_walls(
    wall_mk: &dyn Fn(usize) -> u32,
    wall_pos: &[[f64; 2]],
    wall_vel: &[[f64; 2]],
    solid_pos: &[[f64; 2]],
    solid_vel: &[[f64; 2]],
    solid_mk: &[u32],
    dp: f64,
    t: f64,
) -> Result<(), String> {
    if wall_pos.is_empty() {
        return Ok(());
    }
    let cell = |x: [f64; 2]| ((x[0] / dp).floor() as i64, (x[1] / dp).floor() as i64);
    let mut bins: std::collections::HashMap<(i64, i64), Vec<usize>> = std::collections::HashMap::new();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (k, x) in wall_pos.iter().enumerate() {
        bins.entry(cell(*x)).or_default().push(k);
        for d in 0..2 {
            lo[d] = lo[d].min(x[d] - dp);
            hi[d] = hi[d].max(x[d] + dp);
        }
    }
    for (i, x) in solid_pos.iter().enumerate() {
        if !(x[0] > lo[0] && x[0] < hi[0] && x[1] > lo[1] && x[1] < hi[1]) {
            continue;
        }
        let (cx, cz) = cell(*x);
        for dz in -1..=1 {
            for dx in -1..=1 {
                for &k in bins.get(&(cx + dx, cz + dz)).map_or(&[][..], |b| b.as_slice()) {
                    let d = [x[0] - wall_pos[k][0], x[1] - wall_pos[k][1]];
                    let dist = d[0].hypot(d[1]);
                    // Lattice neighbours sit at dp: only a closer approach counts.
                    if dist >= dp * (1.0 - 1e-6) {
                        continue;
                    }
                    let rel = [solid_vel[i][0] - wall_vel[k][0], solid_vel[i][1] - wall_vel[k][1]];
                    let closing = if dist > 0.0 {
                        -(rel[0] * d[0] + rel[1] * d[1]) / dist
                    } else {
                        f64::INFINITY
                    };
                    if closing > 0.0 {
                        return Err(format!(
                            "the solid (mk {}) comes within {:.3} dp of the moving wall mk {} at t = {t:.6e} s, at ({:.6e}, {:.6e}) m, closing at {:.4e} m/s: the solid's pin-ball contact covers the fixed walls only, so it would pass into a <motion> wall; keep the solid clear of the moving walls",
                            solid_mk[i],
                            dist / dp,
                            wall_mk(k),
                            x[0],
                            x[1],
                            closing
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::solid_clear_of_moving_walls;

    /// A solid particle and a moving wall particle (mk 20) `gap` apart
    /// along x, the wall moving at `vw` and the solid at `vs`.
    fn check(gap: f64, vw: f64, vs: f64) -> Result<(), String> {
        let dp = 0.01;
        solid_clear_of_moving_walls(
            &|_| 20,
            &[[0.105, 0.055]],
            &[[vw, 0.0]],
            &[[0.105 + gap, 0.055]],
            &[[vs, 0.0]],
            &[3],
            dp,
            0.5,
        )
    }

    #[test]
    fn a_solid_closing_in_on_a_moving_wall_stops_the_run_and_a_neighbour_at_dp_does_not() {
        // Lattice neighbours at dp, at rest or sliding past: clear.
        assert!(check(0.01, 0.0, 0.0).is_ok());
        assert!(check(0.01, 1.0, 0.0).is_ok());
        // Closer than dp but separating (the wall moves away): clear, as the
        // pin-ball contact would give no force.
        assert!(check(0.009, -1.0, 0.0).is_ok());
        assert!(check(0.009, 0.0, 0.5).is_ok());
        // Closer than dp and closing in, by the wall's motion or the solid's.
        let e = check(0.009, 1.0, 0.0).unwrap_err();
        assert!(
            e.contains("solid (mk 3)") && e.contains("moving wall mk 20") && e.contains("0.900 dp"),
            "{e}"
        );
        assert!(e.contains("t = 5.000000e-1 s") && e.contains("closing at 1.0000e0 m/s"), "{e}");
        assert!(check(0.009, 0.0, -0.2).is_err());
        // Far away: nothing to check.
        assert!(check(0.5, 1.0, -1.0).is_ok());
    }
}
