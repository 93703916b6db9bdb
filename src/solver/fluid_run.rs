//! The time loop of a fluid-only case (WCSPH, CPU, float64): fluid particles
//! and the wall particles as dynamic boundaries, the symplectic or Verlet step
//! with the variable dt, outputs (`vtk/PartFluid_NNNN.vtu`, `PartFluid.pvd`,
//! `RunFluid.csv`, `Gauges.csv`) and the health checks of the fluid (dt
//! collapse, particles excluded beyond PartsOutMax).

use super::run::BackendChoice;
use super::run::{process_cpu_seconds, RunOptions, RunSummary};
use crate::backend::cpu_fluid::{CpuFluid, FluidKind, FluidSettings};
use crate::backend::fluid::{FluidBackend, FluidState};
use crate::backend::gpu::fluid::GpuFluid;
use crate::case::fluid::Gauge;
use crate::case::{Case, FluidSetup};
use crate::io::restart::{FluidLoop, Restart};
use crate::io::vtk::{write_pvd, write_vtu, Field};
use crate::model::walls::CaseParticles;
use crate::stages::sph::{Kernel, Periodic, SphConstants, Tait};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// The resolved constants of a fluid: h, c0, B, the still-water height and
/// the top of the fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidResolved {
    /// Smoothing length \[m\].
    pub h: f64,
    /// Speed of sound \[m/s\].
    pub c0: f64,
    /// Still-water height hswl \[m\].
    pub hswl: f64,
    /// Free surface of the initial fluid (top of its highest particles) \[m\].
    pub z_top: f64,
    /// Smallest time step allowed \[s\].
    pub dt_min: f64,
    /// The box outside which fluid particles are excluded (x, z): pointmin
    /// .. pointmax, or the case's `<simulationdomain>`; along a periodic
    /// axis the period.
    pub domain: ([f64; 2], [f64; 2]),
    /// Periodic boundaries: along a periodic axis the period is the
    /// particles' extent (fluid, walls) plus dp, their bounds moved out by
    /// dp/2, as DualSPHysics takes it (a `<simulationdomain>` bound of
    /// that axis does not apply, as there).
    pub periodic: Periodic,
}

/// h, c0 and hswl of a case's fluid (DualSPHysics rules); `Err` when the speed
/// of sound cannot be set.
pub fn resolve(case: &Case, f: &FluidSetup, all: &CaseParticles) -> Result<FluidResolved, String> {
    let dp = case.dp;
    let zs = all.fluid.pos.iter().map(|p| p[1]);
    let (zmin, zmax) = zs.fold((f64::MAX, f64::MIN), |a, z| (a.0.min(z), a.1.max(z)));
    let z_top = zmax + 0.5 * dp;
    let hswl = match f.constants.hswl {
        crate::case::fluid::Auto::Value(v) => v,
        crate::case::fluid::Auto::Auto => z_top - (zmin - 0.5 * dp),
    };
    let g = (case.gravity[0].powi(2) + case.gravity[1].powi(2)).sqrt();
    let c0 = f.constants.c0(g, hswl);
    if !(c0 > 0.0) {
        return Err(format!(
            "{}: the speed of sound is coefsound x sqrt(|g| hswl) = 0 (no gravity): give <speedsound value=\"...\"> in <constantsdef>",
            case.file
        ));
    }
    let h = f.constants.h(dp);
    let every = || all.fluid.pos.iter().chain(&all.walls.pos).chain(&all.solid.pos);
    let domain = match &f.simulation_domain {
        None => (case.pointmin, case.pointmax),
        Some(sd) => {
            let mut lo = [f64::INFINITY; 2];
            let mut hi = [f64::NEG_INFINITY; 2];
            for p in every() {
                for d in 0..2 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
            let (a, b) = sd.resolve(lo, hi);
            if !(a[0] < b[0] && a[1] < b[1]) {
                return Err(crate::case::CaseError::at(
                    &case.file,
                    sd.line,
                    "simulationdomain",
                    format!(
                        "the bounds give the empty box ({}, {}) .. ({}, {}) (the particles span ({}, {}) .. ({}, {}))",
                        a[0], a[1], b[0], b[1], lo[0], lo[1], hi[0], hi[1]
                    ),
                )
                .to_string());
            }
            (a, b)
        }
    };
    let mut domain = domain;
    let mut periodic = Periodic::NONE;
    for d in (0..2).filter(|&d| f.periodic[d]) {
        let (lo, hi) = every().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[d]), b.max(p[d])));
        let (lo, hi) = (lo - 0.5 * dp, hi + 0.5 * dp);
        (domain.0[d], domain.1[d]) = (lo, hi);
        periodic.origin[d] = lo;
        periodic.length[d] = hi - lo;
        if let Err(e) = periodic.cells(d, 2.0 * h) {
            let key = ["XPeriodicInc", "ZPeriodicInc"][d];
            return Err(format!(
                "{}: <parameter key=\"{key}...\">: {e} (the period is the particles' extent plus dp: lengthen it or refine dp)",
                case.file
            ));
        }
    }
    let outside = every()
        .filter(|p| !(p[0] >= domain.0[0] && p[0] <= domain.1[0] && p[1] >= domain.0[1] && p[1] <= domain.1[1]))
        .count();
    if let (true, Some(sd)) = (outside > 0, &f.simulation_domain) {
        return Err(crate::case::CaseError::at(
            &case.file,
            sd.line,
            "simulationdomain",
            format!(
                "the domain ({}, {}) .. ({}, {}) leaves {outside} particles outside it at the start",
                domain.0[0], domain.0[1], domain.1[0], domain.1[1]
            ),
        )
        .to_string());
    }
    Ok(FluidResolved {
        h,
        c0,
        hswl,
        z_top,
        dt_min: f.options.dt_min.unwrap_or(f.options.coef_dt_min * h / c0),
        domain,
        periodic,
    })
}

/// Builds the CPU fluid: fluid particles, wall particles (DBC) and, in a
/// coupled case, the solid's particles as moving dummies, all at the
/// hydrostatic density of their depth below the initial free surface.
/// The hydrostatic density (and the hydrostatic part of Fourtakas'
/// diffusion) takes gravity's downward z component, as DualSPHysics'
/// does: a body force along x (a channel driven by `gravity x`) leaves
/// the fluid at rho0.
pub fn build(case: &Case, f: &FluidSetup, all: &CaseParticles, r: &FluidResolved) -> CpuFluid {
    let dp = case.dp;
    let g = -case.gravity[1];
    let eos = Tait::new(f.constants.rhop0, f.constants.gamma, r.c0);
    let set = FluidSettings {
        sph: SphConstants {
            kernel: Kernel::new(f.options.kernel, r.h, dp),
            eos,
            viscosity: f.options.viscosity,
            visco_bound_factor: f.options.visco_bound_factor,
            diffusion: f.options.diffusion,
            g,
        },
        gravity: case.gravity,
        cfl: f.constants.cfl,
        dp,
        domain: r.domain,
        rho_limits: f.options.rho_limits,
        dt_min: r.dt_min,
        dt_fixed: f.options.dt_fixed,
        integrator: f.options.integrator,
        euler_when_dt_changes: !all.solid.is_empty(),
        shifting: f.options.shifting,
        damping: f.damping,
        periodic: r.periodic,
        mdbc: f.options.mdbc,
    };
    let n = all.fluid.len() + all.walls.len() + all.solid.len();
    let mut kind = Vec::with_capacity(n);
    let mut pos = Vec::with_capacity(n);
    for p in &all.fluid.pos {
        kind.push(FluidKind::Fluid);
        pos.push(*p);
    }
    // Walls of a moving group (<motion>; after the fixed ones, see
    // gen::fill) are moving DBC particles: the run sets their place and
    // velocity at every step (MovingWalls).
    for (p, mk) in all.walls.pos.iter().zip(&all.walls.mk) {
        kind.push(if f.moves(*mk) { FluidKind::Solid } else { FluidKind::Bound });
        pos.push(*p);
    }
    // The LPM solid of a coupled case: moving DBC dummies (paper Eq. 18-20).
    for p in &all.solid.pos {
        kind.push(FluidKind::Solid);
        pos.push(*p);
    }
    let rho = pos.iter().map(|p| eos.hydrostatic_density((r.z_top - p[1]).max(0.0), g)).collect();
    let mut mass = vec![f.constants.rhop0 * dp * dp; n];
    // A floating body's particles: each its share M / n of the body's mass
    // (DualSPHysics' FtoMasspg), the mass of its contact pairs, and its
    // body (1 + its index) for the contact (CpuFluid::set_bodies).
    let nf = all.fluid.len();
    let mut body = vec![0u32; n];
    for (k, fb) in f.floatings.iter().enumerate() {
        let members: Vec<usize> = (0..all.walls.len()).filter(|&i| all.walls.mk[i] == fb.mk).collect();
        let m = fb.mass_of(members.len(), dp) / members.len().max(1) as f64;
        for i in members {
            mass[nf + i] = m;
            body[nf + i] = k as u32 + 1;
        }
    }
    let mut fl = CpuFluid::new(set, kind, pos, rho, mass);
    fl.set_bodies(body);
    for (i, mk) in all.fluid.mk.iter().enumerate() {
        if let Some(v) = f.initial_velocities.iter().find(|v| v.mk == *mk) {
            fl.vel[i] = v.velocity;
        }
    }
    if f.options.mdbc.is_some() {
        fl.set_normals(ghost_vectors(f, all, r.h, dp));
    }
    fl
}

/// mDBC: the vector from each fluid-side particle (fluid, walls, solid) to
/// its ghost node, twice the vector to the boundary that the case's normal
/// operations give the fixed walls (zero for every other particle).
pub fn ghost_vectors(f: &FluidSetup, all: &CaseParticles, h: f64, dp: f64) -> Vec<[f64; 2]> {
    let mut to_boundary = vec![[0.0; 2]; all.walls.len()];
    for op in &f.normals {
        op.apply(&all.walls.pos, &all.walls.mk, h, dp, &mut to_boundary);
    }
    let nf = all.fluid.len();
    let mut g = vec![[0.0; 2]; nf + all.walls.len() + all.solid.len()];
    for (j, n) in to_boundary.iter().enumerate() {
        g[nf + j] = [2.0 * n[0], 2.0 * n[1]];
    }
    g
}

/// The fluid's outputs: `vtk/PartFluid_NNNN.vtu` (fluid and wall
/// particles; a coupled solid is in the solid's `Part_NNNN.vtu`),
/// `PartFluid.pvd`, `RunFluid.csv`, `Gauges.csv` and, with floating
/// bodies, `Floating.csv`.
pub struct FluidOutputs {
    out: PathBuf,
    run_csv: BufWriter<File>,
    gauges: Option<crate::case::fluid::Gauges>,
    gauge_csv: Option<BufWriter<File>>,
    /// One row per output and gauge time: each floating body's centre,
    /// velocity, angle, angular velocity and the fluid's force and torque.
    floating_csv: Option<BufWriter<File>>,
    pvd: Vec<(f64, String)>,
    /// Next row of the gauges with the common interval (kept in the
    /// restart file).
    next_gauge: f64,
    /// Next measurement of each gauge with an interval of its own
    /// (DualSPHysics' per-gauge `<computedt>`); `None` for the others.
    next_own: Vec<Option<f64>>,
    /// The wall particles each `<force>` gauge sums over (empty for the
    /// other gauges): fixed at set-up, as walls never change group.
    force_walls: Vec<Vec<usize>>,
    /// Mk of every fluid-side particle (fluid, walls, solid).
    mk: Vec<u32>,
    /// mDBC: each particle's vector to its ghost node now (moving walls'
    /// turned with them), written as `Ghost` in the snapshots; empty
    /// without mDBC.
    ghosts: Vec<[f64; 2]>,
    /// The solid dummies are moving walls (a fluid-only run), written with
    /// the walls in the fluid's snapshots.
    dummies_are_walls: bool,
    nf: usize,
    eps: f64,
}

impl FluidOutputs {
    /// Prepares the files under `out` (removing a fluid output of an earlier
    /// run; `vtk/` must exist).
    /// `resume`: the fluid part of a restart file, whose outputs the run
    /// continues (later snapshots removed, CSV rows after the checkpoint cut).
    pub fn new(
        case: &Case,
        f: &FluidSetup,
        all: &CaseParticles,
        out: &Path,
        resume: Option<(&crate::io::restart::FluidLoop, &[(String, u64)])>,
    ) -> Result<Self, String> {
        let err = |e: std::io::Error| format!("{}: {e}", out.display());
        let files = resume.map(|r| r.1);
        match resume {
            None => {
                for stale in ["RunFluid.csv", "Gauges.csv", "Floating.csv", "PartFluid.pvd"] {
                    let _ = std::fs::remove_file(out.join(stale));
                }
            }
            Some((r, _)) => {
                super::outputs::remove_outputs_from(&out.join("vtk"), "PartFluid_", ".vtu", r.pvd.len())?;
                write_pvd(&out.join("PartFluid.pvd"), &r.pvd).map_err(err)?;
            }
        }
        let (mut run_csv, fresh) = super::outputs::open_csv(out, "RunFluid.csv", files)?;
        if fresh {
            writeln!(
                run_csv,
                "time [s],step,dt [s],kinetic_energy [J/m],momentum_x [kg/s],momentum_z [kg/s],fluid_active,excluded_domain,excluded_density,excluded_nonfinite,wall_time [s]"
            )
            .map_err(err)?;
        }
        let floating_csv = if f.floatings.is_empty() {
            None
        } else {
            let (mut w, fresh) = super::outputs::open_csv(out, "Floating.csv", files)?;
            if fresh {
                let mut head = String::from("time [s]");
                for b in &f.floatings {
                    let m = b.mk;
                    head.push_str(&format!(
                        ",mk{m} cx [m],mk{m} cz [m],mk{m} vx [m/s],mk{m} vz [m/s],mk{m} angle [deg],mk{m} omega [rad/s],mk{m} fx [N/m],mk{m} fz [N/m],mk{m} torque [N m/m]"
                    ));
                }
                writeln!(w, "{head}").map_err(err)?;
            }
            Some(w)
        };
        let gauge_csv = match &f.gauges {
            Some(g) => {
                let (mut w, fresh) = super::outputs::open_csv(out, "Gauges.csv", files)?;
                let mut head = String::from("time [s]");
                for x in &g.list {
                    match x {
                        Gauge::Pressure { name, .. } => head.push_str(&format!(",{name} [Pa]")),
                        Gauge::Velocity { name, .. } => head.push_str(&format!(",{name} vx [m/s],{name} vz [m/s]")),
                        Gauge::Swl { name, .. } | Gauge::Front { name, .. } | Gauge::MaxZ { name, .. } => {
                            head.push_str(&format!(",{name} [m]"))
                        }
                        Gauge::SwlLine { name, .. } => head.push_str(&format!(",{name} x [m],{name} z [m]")),
                        Gauge::Force { name, .. } => head.push_str(&format!(",{name} fx [N/m],{name} fz [N/m]")),
                    }
                }
                if fresh {
                    writeln!(w, "{head}").map_err(err)?;
                }
                Some(w)
            }
            None => None,
        };
        let mk = all.fluid.mk.iter().chain(&all.walls.mk).chain(&all.solid.mk).copied().collect();
        Ok(Self {
            ghosts: Vec::new(),
            out: out.to_path_buf(),
            run_csv,
            gauges: f.gauges.clone(),
            gauge_csv,
            floating_csv,
            pvd: resume.map(|r| r.0.pvd.clone()).unwrap_or_default(),
            next_gauge: resume.map(|r| r.0.next_gauge).unwrap_or(0.0),
            next_own: f.gauges.as_ref().map_or(Vec::new(), |g| {
                // A gauge of its own interval was last measured at the first
                // multiple of it at or after the restart's time, so its next
                // measurement is the first one after (the same additions as
                // an unbroken run).
                let eps = 1e-12 * case.exec.time_max;
                let t = resume.map_or(f64::NEG_INFINITY, |r| r.0.counters.0);
                g.intervals
                    .iter()
                    .map(|&dt| {
                        (dt > 0.0 && dt != g.interval).then(|| {
                            let mut next = 0.0;
                            while next <= t + eps {
                                next += dt;
                            }
                            next
                        })
                    })
                    .collect()
            }),
            force_walls: f.gauges.as_ref().map_or(Vec::new(), |g| {
                // Walls follow the fluid in the fluid-side arrays.
                let nf = all.fluid.len();
                g.list
                    .iter()
                    .map(|x| match x {
                        Gauge::Force { mk, .. } => (0..all.walls.len()).filter(|&j| all.walls.mk[j] == *mk).map(|j| nf + j).collect(),
                        _ => Vec::new(),
                    })
                    .collect()
            }),
            mk,
            dummies_are_walls: all.solid.is_empty(),
            nf: all.fluid.len(),
            eps: 1e-12 * case.exec.time_max,
        })
    }

    /// True when a gauge row is due at `time` (gauges with an interval).
    pub fn gauge_due(&self, time: f64) -> bool {
        self.gauges
            .as_ref()
            .is_some_and(|g| g.interval > 0.0 && time >= self.next_gauge - self.eps)
            || self.next_own.iter().flatten().any(|&t| time >= t - self.eps)
    }

    /// Next row of the gauges of the common interval (what the restart file
    /// keeps).
    pub fn next_gauge(&self) -> f64 {
        self.next_gauge
    }

    /// Time of the next gauge row of any gauge with an interval (infinite
    /// when every gauge is measured at the outputs).
    pub fn next_gauge_time(&self) -> f64 {
        let common = match &self.gauges {
            Some(g) if g.interval > 0.0 => self.next_gauge,
            _ => f64::INFINITY,
        };
        self.next_own.iter().flatten().fold(common, |a, &t| a.min(t))
    }

    /// Writes a row of `Gauges.csv` when one is due at `fl.time` (every
    /// interval, or at outputs when the interval is 0); a gauge of its own
    /// interval that is not due leaves its cells empty.
    pub fn gauges(&mut self, fl: &CpuFluid, output_due: bool) -> Result<(), String> {
        let (Some(g), Some(w)) = (self.gauges.as_ref(), self.gauge_csv.as_mut()) else {
            return Ok(());
        };
        let common = if g.interval > 0.0 {
            fl.time >= self.next_gauge - self.eps
        } else {
            output_due
        };
        let due: Vec<bool> = self
            .next_own
            .iter()
            .map(|own| match own {
                Some(t) => fl.time >= t - self.eps,
                None => common,
            })
            .collect();
        if !due.iter().any(|&d| d) {
            return Ok(());
        }
        let mut row = format!("{:.9e}", fl.time);
        for (((x, w), due), walls) in g.list.iter().zip(&g.windows).zip(&due).zip(&self.force_walls) {
            // Outside its <computetime> window (or not due) a gauge leaves
            // its cells empty.
            if !*due || !(w.0..=w.1).contains(&fl.time) {
                let cells = match x {
                    Gauge::Velocity { .. } | Gauge::SwlLine { .. } | Gauge::Force { .. } => ",,",
                    _ => ",",
                };
                row.push_str(cells);
                continue;
            }
            match x {
                Gauge::Pressure { point, .. } => row.push_str(&format!(",{:.6e}", fl.pressure_at(*point))),
                Gauge::Velocity { point, .. } => {
                    let v = fl.velocity_at(*point);
                    row.push_str(&format!(",{:.6e},{:.6e}", v[0], v[1]));
                }
                Gauge::Swl { x, z, .. } => row.push_str(&format!(",{:.6e}", fl.free_surface(*x, *z))),
                Gauge::Front { z, .. } => row.push_str(&format!(",{:.6e}", fl.front(*z))),
                Gauge::SwlLine { p0, p2, step, limit, .. } => {
                    let p = fl.surface_along(*p0, *p2, *step, *limit);
                    row.push_str(&format!(",{:.6e},{:.6e}", p[0], p[1]));
                }
                Gauge::Force { .. } => {
                    let f = fl.pressure_force_on(walls);
                    row.push_str(&format!(",{:.6e},{:.6e}", f[0], f[1]));
                }
                Gauge::MaxZ { x, z0, height, dist, .. } => row.push_str(&format!(",{:.6e}", fl.max_z(*x, *z0, *height, *dist))),
            }
        }
        writeln!(w, "{row}").map_err(|e| format!("{}: {e}", self.out.display()))?;
        while common && g.interval > 0.0 && self.next_gauge <= fl.time + self.eps {
            self.next_gauge += g.interval;
        }
        for (own, dt) in self.next_own.iter_mut().zip(&g.intervals) {
            if let Some(t) = own {
                while *t <= fl.time + self.eps {
                    *t += dt;
                }
            }
        }
        Ok(())
    }

    /// mDBC: every particle's vector to its ghost node at the start
    /// (`Ghost` in the snapshots).
    pub fn set_ghosts(&mut self, ghosts: Vec<[f64; 2]>) {
        self.ghosts = ghosts;
    }

    /// mDBC on moving walls: the ghost-node vectors of the particles
    /// `first..` now (turned with their walls or bodies).
    pub fn set_moving_ghosts(&mut self, first: usize, ghosts: &[[f64; 2]]) {
        self.ghosts[first..first + ghosts.len()].copy_from_slice(ghosts);
    }

    /// Writes a snapshot of the fluid and the wall particles and a row of
    /// `RunFluid.csv` (with mDBC, each particle's vector to its ghost node,
    /// `Ghost`).
    /// `progress` ends its log line (see [`super::outputs::Progress`]).
    pub fn snapshot(&mut self, fl: &CpuFluid, wall_time: f64, progress: &str) -> Result<(), String> {
        let err = |e: std::io::Error| format!("{}: {e}", self.out.display());
        let k = self.pvd.len();
        let name = format!("vtk/PartFluid_{k:04}.vtu");
        // Solid dummies are the LPM solid (written in its own snapshot) in
        // a coupled run, and moving walls in a fluid-only one.
        let idx: Vec<usize> = (0..fl.len())
            .filter(|&i| fl.is_active(i) && (fl.kind[i] != FluidKind::Solid || self.dummies_are_walls))
            .collect();
        let pts: Vec<[f64; 3]> = idx.iter().map(|&i| [fl.pos[i][0], 0.0, fl.pos[i][1]]).collect();
        write_vtu(
            &self.out.join(&name),
            &pts,
            vec![
                Field::Vector("Vel".into(), idx.iter().map(|&i| [fl.vel[i][0], 0.0, fl.vel[i][1]]).collect()),
                Field::Scalar("Rhop".into(), idx.iter().map(|&i| fl.rho[i]).collect()),
                Field::Scalar("Press".into(), idx.iter().map(|&i| fl.pressure(i)).collect()),
                Field::Int("Mk".into(), idx.iter().map(|&i| self.mk[i] as i32).collect()),
                Field::Int(
                    "Type".into(),
                    idx.iter().map(|&i| if fl.kind[i] == FluidKind::Fluid { 0 } else { 1 }).collect(),
                ),
            ]
            .into_iter()
            .chain((!self.ghosts.is_empty()).then(|| {
                Field::Vector(
                    "Ghost".into(),
                    idx.iter().map(|&i| [self.ghosts[i][0], 0.0, self.ghosts[i][1]]).collect(),
                )
            }))
            .collect(),
        )?;
        self.pvd.push((fl.time, name));
        write_pvd(&self.out.join("PartFluid.pvd"), &self.pvd).map_err(err)?;
        let ex = fl.excluded_counts();
        let m = fl.momentum();
        writeln!(
            self.run_csv,
            "{:.9e},{},{:.6e},{:.9e},{:.9e},{:.9e},{},{},{},{},{:.3}",
            fl.time,
            fl.steps,
            fl.last_dt,
            fl.kinetic_energy(),
            m[0],
            m[1],
            self.nf - ex.iter().sum::<usize>(),
            ex[0],
            ex[1],
            ex[2],
            wall_time
        )
        .map_err(err)?;
        log::info!(
            "fluid output {k:4}: t = {:.6e} s, step {}, dt {:.3e} s, kinetic {:.4e} J/m, excluded {:?}{progress}",
            fl.time,
            fl.steps,
            fl.last_dt,
            fl.kinetic_energy(),
            ex
        );
        Ok(())
    }

    /// The last fluid snapshot written, for diagnoses.
    pub fn last_good(&self) -> String {
        self.pvd
            .last()
            .map(|p| self.out.join(&p.1).display().to_string())
            .unwrap_or_else(|| "none".into())
    }

    /// Stops the run when more fluid particles were excluded than
    /// PartsOutMax allows.
    pub fn check_exclusions(&self, fl: &CpuFluid, parts_out_max: f64) -> Result<(), String> {
        self.check_exclusion_counts(fl.excluded_counts(), fl.time, fl.steps, parts_out_max)
    }

    /// [`Self::check_exclusions`] from the counts by reason, time and step.
    pub fn check_exclusion_counts(&self, excluded: [usize; 3], time: f64, steps: u64, parts_out_max: f64) -> Result<(), String> {
        let out_n: usize = excluded.iter().sum();
        if out_n as f64 > parts_out_max * self.nf as f64 {
            return Err(format!(
                "health check failed at fluid step {}, t = {:.6e} s: {out_n} of {} fluid particles excluded (domain, density, NaN: {:?}), more than PartsOutMax = {}; usually the fluid leaves an open domain, or a too low speed of sound or too few boundary layers lets particles through the walls. Last good snapshot: {}",
                steps,
                time,
                self.nf,
                excluded,
                parts_out_max,
                self.last_good()
            ));
        }
        Ok(())
    }

    /// Entries of `PartFluid.pvd` so far.
    pub fn pvd(&self) -> &[(f64, String)] {
        &self.pvd
    }

    /// Flushes the CSV files.
    pub fn finish(&mut self) -> Result<(), String> {
        let err = |e: std::io::Error| format!("{}: {e}", self.out.display());
        self.run_csv.flush().map_err(err)?;
        if let Some(w) = self.gauge_csv.as_mut() {
            w.flush().map_err(err)?;
        }
        if let Some(w) = self.floating_csv.as_mut() {
            w.flush().map_err(err)?;
        }
        Ok(())
    }

    /// A row of `Floating.csv` at `time` (nothing without floating bodies).
    pub fn floating_row(&mut self, time: f64, bodies: &[super::floating::Body]) -> Result<(), String> {
        let Some(w) = self.floating_csv.as_mut() else { return Ok(()) };
        let mut row = format!("{time:.9e}");
        for b in bodies {
            row.push_str(&format!(
                ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                b.center[0],
                b.center[1],
                b.vel[0],
                b.vel[1],
                b.angle.to_degrees(),
                b.omega,
                b.force[0],
                b.force[1],
                b.torque
            ));
        }
        writeln!(w, "{row}").map_err(|e| format!("{}: {e}", self.out.join("Floating.csv").display()))
    }
}

/// The backend of a fluid-only run.
enum Backend {
    Cpu(CpuFluid),
    Gpu(Box<GpuFluid>),
}

impl Backend {
    fn dyn_mut(&mut self) -> &mut dyn FluidBackend {
        match self {
            Backend::Cpu(f) => f,
            Backend::Gpu(g) => g.as_mut(),
        }
    }

    fn dyn_ref(&self) -> &dyn FluidBackend {
        match self {
            Backend::Cpu(f) => f,
            Backend::Gpu(g) => g.as_ref(),
        }
    }

    /// With moving walls: the backend whose moving range the run drives.
    fn coupled_mut(&mut self) -> &mut dyn crate::backend::fluid::CoupledFluid {
        match self {
            Backend::Cpu(f) => f,
            Backend::Gpu(g) => g.as_mut(),
        }
    }
}

/// Opens the GPU for a fluid-only run: `Ok(None)` when `auto` falls back to
/// the CPU (with a log line saying why).
fn open_gpu_fluid(cpu: &CpuFluid, choice: BackendChoice) -> Result<Option<GpuFluid>, String> {
    let fallback = |why: String| -> Result<Option<GpuFluid>, String> {
        if choice == BackendChoice::Gpu {
            Err(format!("--backend gpu: {why}"))
        } else {
            log::info!("backend auto: {why}; running the fluid on the CPU");
            Ok(None)
        }
    };
    let ctx = match crate::backend::gpu::context::open_with(choice == BackendChoice::Gpu) {
        Ok(c) => Arc::new(c),
        Err(e) => return fallback(e),
    };
    log::info!("GPU adapter: {}", ctx.describe());
    let mut g = match GpuFluid::with_bodies(
        ctx,
        cpu.set,
        cpu.kind.clone(),
        cpu.pos.clone(),
        cpu.rho.clone(),
        cpu.mass.clone(),
        cpu.bodies().to_vec(),
    ) {
        Ok(g) => g,
        Err(e) => return fallback(e),
    };
    g.set_velocities(&cpu.vel)?;
    if cpu.set.mdbc.is_some() {
        g.set_normals(cpu.normals())?;
    }
    Ok(Some(g))
}

/// Runs a fluid-only case; writes every output under `opts.out_dir`.
/// With `resume`, continues the run of a restart file.
pub fn run_fluid(
    case: &Case,
    f: &FluidSetup,
    all: &CaseParticles,
    opts: &RunOptions,
    threads: usize,
    resume: Option<&Restart>,
) -> Result<RunSummary, String> {
    let resume_fluid = match resume {
        Some(r) => Some((r.fluid_loop(&opts.out_dir)?, r.files.as_slice())),
        None => None,
    };
    let r = resolve(case, f, all)?;
    let cpu = build(case, f, all, &r);
    let mut fl = match opts.backend {
        BackendChoice::Cpu => Backend::Cpu(cpu),
        choice => match open_gpu_fluid(&cpu, choice)? {
            Some(g) => Backend::Gpu(Box::new(g)),
            None => Backend::Cpu(cpu),
        },
    };
    let describe = match &fl {
        Backend::Cpu(_) => format!("cpu f64 fluid, {threads} thread{}", if threads == 1 { "" } else { "s" }),
        Backend::Gpu(g) => g.describe(),
    };
    let nf = all.fluid.len();
    let out = &opts.out_dir;
    let err = |e: std::io::Error| format!("{}: {e}", out.display());
    let vtk_dir = out.join("vtk");
    if resume.is_none() {
        if vtk_dir.exists() {
            std::fs::remove_dir_all(&vtk_dir).map_err(err)?;
        }
        let _ = std::fs::remove_file(out.join(crate::io::restart::FILE_NAME));
    }
    std::fs::create_dir_all(&vtk_dir).map_err(err)?;
    for stale in super::outputs::COMPLETION_FILES {
        let _ = std::fs::remove_file(out.join(stale));
    }
    if let Some((r, _)) = resume_fluid {
        fl.dyn_mut().restore(&r.state, r.counters)?;
    }
    log_fluid(case, f, all, &r);
    let mut moving = MovingWalls::start(case, f, all, &r)?;
    let mut floating = super::floating::FloatingBodies::new(&f.floatings, all, case.dp, f.ft_pause, |mk| !f.moves(mk))?;
    // Which particle of the moving range floats (the rest follow <motion>).
    let floats: Vec<bool> = all
        .walls
        .mk
        .iter()
        .filter(|&&mk| f.moves(mk))
        .map(|&mk| f.floatings.iter().any(|b| b.mk == mk))
        .collect();
    if let (Some(fb), Some((r, _))) = (&mut floating, resume_fluid) {
        fb.restore(&r.bodies)?;
    }
    if let Some(fb) = &floating {
        for (b, fc) in fb.bodies.iter().zip(&f.floatings) {
            log::info!(
                "floating body mk {}: {} particles, mass {:.6e} kg/m, centre ({:.6e}, {:.6e}) m, inertia {:.6e} kg m^2/m{}{}",
                b.mk,
                (0..fb.len()).filter(|&k| fb.bodies[fb.body_of(k)].mk == b.mk).count(),
                b.mass,
                b.center[0],
                b.center[1],
                b.inertia,
                fc.fixed_words(),
                if f.ft_pause > 0.0 {
                    format!(", held until FtPause = {} s", f.ft_pause)
                } else {
                    String::new()
                }
            );
        }
    }
    log::info!("stages: {}; backend: {describe}", crate::stages::StagePlan::for_case(case));
    let mut outputs = FluidOutputs::new(case, f, all, out, resume_fluid)?;
    // The moving range (moving walls, floating bodies) follows the fixed walls.
    let first_moving = nf + all.walls.mk.iter().filter(|&&mk| !f.moves(mk)).count();
    // mDBC: every particle's ghost-node vector at the start (the
    // snapshots' Ghost); those of the moving range, when one has any, are
    // turned with their walls and bodies at every step.
    let mut moving_normals: Option<Vec<[f64; 2]>> = None;
    if f.options.mdbc.is_some() {
        let g = ghost_vectors(f, all, r.h, case.dp);
        let n0 = &g[first_moving..first_moving + floats.len()];
        moving_normals = n0.iter().any(|n| *n != [0.0; 2]).then(|| n0.to_vec());
        outputs.set_ghosts(g);
    }
    let start = Instant::now();
    let cpu0 = process_cpu_seconds();
    let mut next_out = resume_fluid.map(|r| r.0.next_out).unwrap_or(0.0);
    let wall0 = resume.map(|r| r.wall).unwrap_or(0.0);
    let steps0 = fl.dyn_ref().steps();
    let progress = super::outputs::Progress::new(fl.dyn_ref().time(), case.exec.time_max);
    let eps = 1e-12 * case.exec.time_max;
    let gpu = matches!(fl, Backend::Gpu(_));
    // Why the run stops early (a signal, --wall-max), once it does: at the
    // first step's end after the request (super::stop).
    let mut stopped: Option<String> = None;
    // When Restart.bin was last written (--checkpoint-every).
    let mut last_checkpoint = Instant::now();
    loop {
        let time = fl.dyn_ref().time();
        let finished = time >= case.exec.time_max - eps;
        // A stop or a checkpoint comes after one step of this invocation
        // at least, so that every invocation makes progress.
        let progressed = fl.dyn_ref().steps() > steps0;
        if stopped.is_none() && !finished && progressed {
            stopped = opts.stop.due();
        }
        let output_due = time >= next_out - eps || finished || stopped.is_some();
        // A checkpoint between outputs (--checkpoint-every): Restart.bin
        // alone, no snapshot and no rows.
        let checkpoint_due =
            !output_due && progressed && opts.checkpoint_every.is_some_and(|s| last_checkpoint.elapsed().as_secs_f64() >= s);
        let gauge_due = outputs.gauge_due(time);
        if output_due || checkpoint_due || gauge_due {
            let view = fl.dyn_mut().view();
            if output_due || gauge_due {
                outputs.gauges(&view, output_due)?;
                if let Some(fb) = &floating {
                    outputs.floating_row(time, &fb.bodies)?;
                }
            }
            if output_due {
                if let Some(n0) = &moving_normals {
                    // The ghost nodes of the moving walls at the snapshot's time.
                    if let Some(m) = &mut moving {
                        m.turn_to(time);
                    }
                    outputs.set_moving_ghosts(first_moving, &turned_ghosts(n0, &floats, moving.as_ref(), floating.as_ref()));
                }
                outputs.snapshot(&view, wall0 + start.elapsed().as_secs_f64(), &progress.line(time))?;
                while next_out <= time + eps {
                    next_out += case.exec.time_out;
                }
            }
            if output_due || checkpoint_due {
                // The restart file of this output, from the same read of the state.
                let (state, counters) = (FluidState::of_cpu(&view), (view.time, view.steps, view.last_dt));
                drop(view);
                outputs.finish()?;
                let restart = Restart {
                    case: case.name.clone(),
                    time,
                    wall: wall0 + start.elapsed().as_secs_f64(),
                    cpu: resume.map(|r| r.cpu).unwrap_or(0.0) + cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a).unwrap_or(f64::NAN),
                    files: super::outputs::csv_lengths(out)?,
                    fluid: Some(FluidLoop {
                        state,
                        counters,
                        next_out,
                        next_gauge: outputs.next_gauge(),
                        pvd: outputs.pvd().to_vec(),
                        bodies: floating.as_ref().map_or(Vec::new(), |fb| fb.states()),
                        ..Default::default()
                    }),
                    ..Default::default()
                };
                crate::io::restart::write(out, &restart)?;
                last_checkpoint = Instant::now();
            }
        }
        if finished || stopped.is_some() {
            break;
        }
        // The CPU checks the exclusions every step; the GPU runs on to the
        // next output or gauge time and is checked there (or after
        // STOP_CHECK_STEPS steps, where a stop request is looked at).
        let target = if gpu {
            let g = outputs.next_gauge_time();
            next_out.min(case.exec.time_max).min(g) - eps
        } else {
            f64::INFINITY
        };
        let stepped = if moving.is_some() || floating.is_some() {
            // Moving walls and floating bodies: one step at a time, each
            // from the walls' and bodies' place and velocity at its start;
            // the bodies then move by the fluid's impulse of the step.
            let b = fl.coupled_mut();
            let t = b.time();
            (|| -> Result<(), String> {
                let (walls_at, walls_vel) = match &mut moving {
                    Some(m) => {
                        let (p, v) = m.at(t);
                        m.check_inside(&p, r.domain, t)?;
                        (p, v)
                    }
                    None => (Vec::new(), Vec::new()),
                };
                let (fp, fv) = floating
                    .as_ref()
                    .map_or((Vec::new(), Vec::new()), |fb| fb.step_poses(b.last_dt(), case.gravity, t));
                if let Some(fb) = &floating {
                    fb.check_contact(&fp, &walls_at, t)?;
                    check_body_inside(&fp, r.domain, t, fb)?;
                }
                let (mut mp, mut mv) = (walls_at.into_iter(), walls_vel.into_iter());
                let (mut fpi, mut fvi) = (fp.iter(), fv.iter());
                let (mut p, mut v) = (Vec::with_capacity(floats.len()), Vec::with_capacity(floats.len()));
                for &fk in &floats {
                    let (x, u) = if fk {
                        (
                            *fpi.next().expect("a pose per floating particle"),
                            *fvi.next().expect("a velocity each"),
                        )
                    } else {
                        (mp.next().expect("a place per moving particle"), mv.next().expect("a velocity each"))
                    };
                    p.push(x);
                    v.push(u);
                }
                b.set_solid_motion(&p, &v)?;
                if let Some(n0) = &moving_normals {
                    b.set_solid_normals(&turned_ghosts(n0, &floats, moving.as_ref(), floating.as_ref()))?;
                }
                let dt = b.step_with(&mut |dt| dt)?;
                if let Some(fb) = &mut floating {
                    let imp = b.take_impulse()?;
                    let imp: Vec<[f64; 2]> = imp.iter().zip(&floats).filter(|(_, &fk)| fk).map(|(j, _)| *j).collect();
                    // The torque's arms from where the force of the impulse
                    // acted: the symplectic step's corrector interacts at
                    // n + 1/2, Verlet's one interaction at n (angular
                    // momentum then balances pair by pair).
                    let at: Vec<[f64; 2]> = match f.options.integrator {
                        crate::stages::sph::Integrator::Symplectic => fp
                            .iter()
                            .zip(&fv)
                            .map(|(x, v)| [x[0] + 0.5 * dt * v[0], x[1] + 0.5 * dt * v[1]])
                            .collect(),
                        crate::stages::sph::Integrator::Verlet { .. } => fp.clone(),
                    };
                    fb.advance(&imp, &at, dt, case.gravity, b.time());
                }
                Ok(())
            })()
        } else {
            fl.dyn_mut().advance(target, if gpu { STOP_CHECK_STEPS } else { 1 }).map(|_| ())
        };
        let b = fl.dyn_mut();
        stepped.map_err(|e| {
            format!(
                "health check failed at step {}: {e}. Last good snapshot: {}",
                b.steps(),
                outputs.last_good()
            )
        })?;
        outputs.check_exclusion_counts(b.excluded_counts(), b.time(), b.steps(), f.options.parts_out_max)?;
    }
    let fl = fl.dyn_mut().view();
    outputs.finish()?;
    let wall = start.elapsed().as_secs_f64();
    let cpu_used = match (cpu0, process_cpu_seconds()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let cpu = cpu_used.map(|c| format!("{c:.3}")).unwrap_or_else(|| "NaN".into());
    let ex = fl.excluded_counts();
    let text = format!(
        "status completed\ncase {}\nbackend {describe}\nparticles {}\nfluid_particles {nf}\nboundary_particles {}\nsteps {}\ntime {:e}\ndt_last {:e}\nwall_s {wall:.3}\ncpu_s {cpu}\nparticle_steps_per_s {:.4e}\nexcluded {} domain {} density {} nonfinite {}\n{}",
        case.name,
        fl.len(),
        all.walls.len(),
        fl.steps,
        fl.time,
        fl.last_dt,
        fl.len() as f64 * (fl.steps - steps0) as f64 / wall.max(1e-12),
        ex.iter().sum::<usize>(),
        ex[0],
        ex[1],
        ex[2],
        resume
            .map(|r| crate::io::restart::summary_lines(r, steps0, wall, cpu_used))
            .unwrap_or_default()
    );
    // Run.summary marks a complete run: a stopped one has none, and says so.
    match &stopped {
        None => {
            crate::io::write_atomic(&out.join("Run.summary"), text.as_bytes()).map_err(|e| format!("Run.summary: {e}"))?;
            log::info!("done: {} steps in {wall:.2} s", fl.steps);
        }
        Some(why) => super::stop::log_stop(why, fl.time, fl.steps, out, &outputs.last_good()),
    }
    Ok(RunSummary {
        steps: fl.steps - steps0,
        time: fl.time,
        dt: fl.last_dt,
        wall,
        particles: fl.len(),
        particle_bonds: 0,
        outputs: outputs.pvd.len() as u32,
        converged: None,
        residual: f64::NAN,
        stopped,
    })
}

/// `Err` naming the body, the time and the place when a floating particle
/// at `pos` is outside `domain` (the fluid's cell list would not see it).
fn check_body_inside(pos: &[[f64; 2]], domain: ([f64; 2], [f64; 2]), t: f64, fb: &super::floating::FloatingBodies) -> Result<(), String> {
    leaves_domain(
        pos,
        domain,
        t,
        |k| format!("the floating body mk {} leaves", fb.bodies[fb.body_of(k)].mk),
        "",
    )
}

/// `Err` when a particle at `pos` lies outside `domain` at `t`: `who(k)`
/// names particle k's group with its verb ("the moving walls of mk 1
/// leave"), `hint` ends the
/// advice.
fn leaves_domain(pos: &[[f64; 2]], domain: ([f64; 2], [f64; 2]), t: f64, who: impl Fn(usize) -> String, hint: &str) -> Result<(), String> {
    let (lo, hi) = domain;
    match pos.iter().position(|p| !(p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1])) {
        None => Ok(()),
        Some(k) => Err(format!(
            "{} the domain ({}, {}) .. ({}, {}) at t = {t:.6e} s (a particle at ({:.6e}, {:.6e})): enlarge pointmin/pointmax or the <simulationdomain>{hint}",
            who(k),
            lo[0],
            lo[1],
            hi[0],
            hi[1],
            pos[k][0],
            pos[k][1]
        )),
    }
}

/// Most GPU fluid steps between two looks at a stop request (a few
/// milliseconds of device time at the sizes here; the GPU syncs every
/// LOG_CAP steps in any case).
const STOP_CHECK_STEPS: u64 = 1024;

/// The moving boundary groups of a fluid-only case (DualSPHysics
/// `<motion>`): the wall particles of each moving group with their initial
/// positions, in the order of the backend's moving range (the last walls).
pub struct MovingWalls {
    objects: Vec<crate::case::motion::MotionObject>,
    /// Where each object's walk along its movements stands.
    cursors: Vec<crate::case::motion::Cursor>,
    /// Object and initial position of each moving particle.
    parts: Vec<(usize, [f64; 2])>,
    /// Periodic boundaries: along a periodic axis a moving wall that
    /// leaves the period comes back at its other end (the plate of a
    /// Couette flow sliding along a periodic channel).
    periodic: Periodic,
    /// Each object's map (initial -> now) at the last [`Self::at`] or
    /// [`Self::turn_to`].
    maps: Vec<crate::case::model::Transform2>,
}

impl MovingWalls {
    /// The moving walls of `f` among `all.walls` (None without `<motion>`),
    /// brought back into the period along the axes `periodic` makes
    /// periodic.
    pub fn new(f: &FluidSetup, all: &CaseParticles, periodic: Periodic) -> Option<Self> {
        if f.motion.is_empty() {
            return None;
        }
        let parts = all
            .walls
            .mk
            .iter()
            .zip(&all.walls.pos)
            .filter_map(|(mk, p)| f.motion.iter().position(|o| o.mk == *mk).map(|k| (k, *p)))
            .collect();
        Some(Self {
            objects: f.motion.clone(),
            cursors: f.motion.iter().map(|o| o.cursor()).collect(),
            parts,
            periodic,
            maps: vec![crate::case::model::Transform2::IDENTITY; f.motion.len()],
        })
    }

    /// [`Self::new`] for a run: the motion sampled over the run must keep
    /// the walls in the domain (each step checks it again); logs the
    /// moving particles and their top speed, and warns when it exceeds
    /// c0 / 10.
    pub fn start(case: &Case, f: &FluidSetup, all: &CaseParticles, r: &FluidResolved) -> Result<Option<Self>, String> {
        let Some(mut m) = Self::new(f, all, r.periodic) else {
            return Ok(None);
        };
        let (v, mk) = m.survey(case.exec.time_max, r.domain)?;
        log::info!(
            "moving walls: {} particles of {} group(s), fastest {v:.4} m/s (mk {mk})",
            m.len(),
            f.motion.len()
        );
        if v > 0.1 * r.c0 {
            log::warn!(
                "moving walls: mk {mk} reaches {v:.3} m/s, above c0 / 10 = {:.3} m/s: the weakly compressible fluid needs c0 >= 10 |v_max| (raise coefsound or speedsound)",
                0.1 * r.c0
            );
        }
        Ok(Some(m))
    }

    /// Number of moving particles.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// The group (mk) of moving particle `k`.
    pub fn mk_of(&self, k: usize) -> u32 {
        self.objects[self.parts[k].0].mk
    }

    /// True without moving particles (a group that draws none).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// Positions and velocities of the moving particles at time `t` (each
    /// object's walk resumes where the last call left it), the positions
    /// in the period along periodic axes.
    pub fn at(&mut self, t: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let poses = self.poses(t);
        let periodic = self.periodic;
        self.parts
            .iter()
            .map(|&(k, x0)| {
                let (p, v) = poses[k].point(x0);
                (if periodic.any() { periodic.wrap(p) } else { p }, v)
            })
            .unzip()
    }

    /// Each object's pose at `t` (its walk resumes where the last call
    /// left it), kept for [`Self::turn`].
    fn poses(&mut self, t: f64) -> Vec<crate::case::motion::Pose> {
        let poses: Vec<_> = self
            .objects
            .iter()
            .zip(self.cursors.iter_mut())
            .map(|(o, c)| o.pose_from(c, t))
            .collect();
        self.maps = poses.iter().map(|p| p.map).collect();
        poses
    }

    /// The objects' poses at `t` for [`Self::turn`], without placing the
    /// particles (a snapshot's ghost nodes between steps).
    pub fn turn_to(&mut self, t: f64) {
        self.poses(t);
    }

    /// The vector `v` of moving particle `k` at its start (an mDBC
    /// ghost-node vector), turned as its object has turned at the last
    /// [`Self::at`] or [`Self::turn_to`].
    pub fn turn(&self, k: usize, v: [f64; 2]) -> [f64; 2] {
        self.maps[self.parts[k].0].apply_vector(v)
    }

    /// The vectors `n0` of the moving particles at their start (mDBC
    /// ghost-node vectors, one per particle), each turned by [`Self::turn`].
    pub fn turned(&self, n0: &[[f64; 2]]) -> Vec<[f64; 2]> {
        n0.iter().enumerate().map(|(k, &n)| self.turn(k, n)).collect()
    }

    /// `Err` naming the group, the time and the place when a moving
    /// particle at `pos` (as [`Self::at`] gives them at `t`) is outside
    /// `domain`, where the fluid's cell list does not see it (DualSPHysics
    /// stops a run whose moving boundaries leave the domain, too).
    pub fn check_inside(&self, pos: &[[f64; 2]], domain: ([f64; 2], [f64; 2]), t: f64) -> Result<(), String> {
        leaves_domain(
            pos,
            domain,
            t,
            |k| format!("the moving walls of mk {} leave", self.objects[self.parts[k].0].mk),
            ", or check the <motion>",
        )
    }

    /// The motion sampled 2000 times over [0, `t_max`]: `Err` from
    /// [`Self::check_inside`] when it takes a wall out of `domain`, else the
    /// largest speed of a moving particle with its group.
    pub fn survey(&mut self, t_max: f64, domain: ([f64; 2], [f64; 2])) -> Result<(f64, u32), String> {
        let mut fastest = (0.0, 0);
        for k in 0..=2000 {
            let t = t_max * k as f64 / 2000.0;
            let (p, v) = self.at(t);
            self.check_inside(&p, domain, t)?;
            for (w, &(o, _)) in v.iter().zip(&self.parts) {
                let speed = w[0].hypot(w[1]);
                if speed > fastest.0 {
                    fastest = (speed, self.objects[o].mk);
                }
            }
        }
        Ok(fastest)
    }
}

/// mDBC on moving walls and floating bodies: the ghost-node vectors `n0`
/// of the moving range at the start, turned as each particle's object
/// (`floats[k]` false: [`MovingWalls`], at its last [`MovingWalls::at`]) or
/// body (true: [`super::floating::FloatingBodies`], now) has turned.
fn turned_ghosts(
    n0: &[[f64; 2]],
    floats: &[bool],
    moving: Option<&MovingWalls>,
    floating: Option<&super::floating::FloatingBodies>,
) -> Vec<[f64; 2]> {
    let (mut km, mut kf) = (0, 0);
    floats
        .iter()
        .zip(n0)
        .map(|(&fk, &n)| match (fk, moving, floating) {
            (true, _, Some(fb)) => {
                kf += 1;
                fb.turn(kf - 1, n)
            }
            (false, Some(m), _) => {
                km += 1;
                m.turn(km - 1, n)
            }
            _ => unreachable!("a moving particle follows its motion or its body"),
        })
        .collect()
}

/// Logs the fluid's resolved constants.
pub fn log_fluid(case: &Case, f: &FluidSetup, all: &CaseParticles, r: &FluidResolved) {
    log::info!(
        "case '{}': fluid {} particles + {} boundary particles{}, dp = {:e} m, h = {:.4e} m, c0 = {:.3} m/s, hswl = {:.4} m, {} kernel, {:?}, {:?}, {:?} step, CFL {}",
        case.name,
        all.fluid.len(),
        all.walls.len(),
        if all.solid.is_empty() {
            String::new()
        } else {
            format!(" + {} solid dummies", all.solid.len())
        },
        case.dp,
        r.h,
        r.c0,
        r.hswl,
        f.options.kernel.name(),
        f.options.viscosity,
        f.options.diffusion,
        f.options.integrator,
        f.constants.cfl
    );
    if let Some(dt) = f.options.dt_fixed {
        log::info!("fixed time step: DtFixed = {dt:e} s at every step (no CFL condition, no DtMin check)");
    }
    for d in (0..2).filter(|&d| r.periodic.along(d)) {
        let l = r.periodic.length[d];
        log::info!(
            "periodic along {}: period {} .. {} m ({l} m, {} cells of at least 2h)",
            ["x", "z"][d],
            r.periodic.origin[d],
            r.periodic.origin[d] + l,
            r.periodic.cells(d, 2.0 * r.h).unwrap_or(0)
        );
    }
    if let Some(s) = f.options.shifting {
        log::info!("particle shifting: {:?}, ShiftCoef {}, ShiftTFS {}", s.mode, s.coef, s.tfs);
    }
    if let Some(m) = f.options.mdbc {
        let g = ghost_vectors(f, all, r.h, case.dp);
        let with = g.iter().filter(|n| **n != [0.0; 2]).count();
        log::info!(
            "mDBC ({:?}, MdbcThreshold {}): {with} of {} wall particles have a ghost node (the others, further than maxdisth from their boundary or selected by no operation, stay DBC)",
            m.slip,
            m.threshold,
            all.walls.len()
        );
    }
    for (k, z) in f.damping.zones().iter().enumerate() {
        log::info!(
            "damping zone {k}: from ({}, {}) along ({:.4}, {:.4}) over {} m, {} m past it, redumax {} 1/s, factors x {} z {}",
            z.origin[0],
            z.origin[1],
            z.normal[0],
            z.normal[1],
            z.dist,
            z.over,
            z.redumax,
            z.factor[0],
            z.factor[1]
        );
    }
}
