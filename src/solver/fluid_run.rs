//! The time loop of a fluid-only case (WCSPH, CPU, float64): fluid particles
//! and the wall particles as dynamic boundaries, the symplectic step with the
//! variable dt, outputs (`vtk/PartFluid_NNNN.vtu`, `PartFluid.pvd`,
//! `RunFluid.csv`, `Gauges.csv`) and the health checks of the fluid (dt
//! collapse, particles excluded beyond PartsOutMax).

use super::run::{process_cpu_seconds, RunOptions, RunSummary};
use crate::backend::cpu_fluid::{CpuFluid, FluidKind, FluidSettings};
use crate::case::fluid::Gauge;
use crate::case::{Case, FluidSetup};
use crate::io::vtk::{write_pvd, write_vtu, Field};
use crate::model::walls::CaseParticles;
use crate::stages::sph::{Kernel, SphConstants, Tait};
use std::io::Write;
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
    Ok(FluidResolved {
        h,
        c0,
        hswl,
        z_top,
        dt_min: f.options.dt_min.unwrap_or(f.options.coef_dt_min * h / c0),
    })
}

/// Builds the CPU fluid: fluid particles then wall particles (DBC), both at
/// the hydrostatic density of their depth below the initial free surface.
pub fn build(case: &Case, f: &FluidSetup, all: &CaseParticles, r: &FluidResolved) -> CpuFluid {
    let dp = case.dp;
    let g = (case.gravity[0].powi(2) + case.gravity[1].powi(2)).sqrt();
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
        domain: (case.pointmin, case.pointmax),
        rho_limits: f.options.rho_limits,
        dt_min: r.dt_min,
    };
    let n = all.fluid.len() + all.walls.len();
    let mut kind = Vec::with_capacity(n);
    let mut pos = Vec::with_capacity(n);
    for p in &all.fluid.pos {
        kind.push(FluidKind::Fluid);
        pos.push(*p);
    }
    for p in &all.walls.pos {
        kind.push(FluidKind::Bound);
        pos.push(*p);
    }
    let rho = pos.iter().map(|p| eos.hydrostatic_density((r.z_top - p[1]).max(0.0), g)).collect();
    let mass = vec![f.constants.rhop0 * dp * dp; n];
    CpuFluid::new(set, kind, pos, rho, mass)
}

/// Runs a fluid-only case; writes every output under `opts.out_dir`.
pub fn run_fluid(case: &Case, f: &FluidSetup, all: &CaseParticles, opts: &RunOptions, threads: usize) -> Result<RunSummary, String> {
    let r = resolve(case, f, all)?;
    let mut fl = build(case, f, all, &r);
    let nf = all.fluid.len();
    let out = &opts.out_dir;
    let err = |e: std::io::Error| format!("{}: {e}", out.display());
    let vtk_dir = out.join("vtk");
    if vtk_dir.exists() {
        std::fs::remove_dir_all(&vtk_dir).map_err(err)?;
    }
    std::fs::create_dir_all(&vtk_dir).map_err(err)?;
    for stale in ["Run.summary", "RunFluid.csv", "Gauges.csv", "PartFluid.pvd"] {
        let _ = std::fs::remove_file(out.join(stale));
    }
    log::info!(
        "case '{}': fluid only, {nf} fluid + {} boundary particles, dp = {:e} m, h = {:.4e} m, c0 = {:.3} m/s, hswl = {:.4} m, {} kernel, {:?}, {:?}, CFL {}",
        case.name,
        all.walls.len(),
        case.dp,
        r.h,
        r.c0,
        r.hswl,
        f.options.kernel.name(),
        f.options.viscosity,
        f.options.diffusion,
        f.constants.cfl
    );
    log::info!("stages: sph (cell list, interaction, symplectic step); backend: cpu f64, {threads} thread(s)");
    let mut run_csv = std::io::BufWriter::new(std::fs::File::create(out.join("RunFluid.csv")).map_err(err)?);
    writeln!(
        run_csv,
        "time [s],step,dt [s],kinetic_energy [J],fluid_active,excluded_domain,excluded_density,excluded_nonfinite,wall_time [s]"
    )
    .map_err(err)?;
    let gauges = f.gauges.as_ref();
    let mut gauge_csv = match gauges {
        Some(g) => {
            let mut w = std::io::BufWriter::new(std::fs::File::create(out.join("Gauges.csv")).map_err(err)?);
            let mut head = String::from("time [s]");
            for x in &g.list {
                match x {
                    Gauge::Pressure { name, .. } => head.push_str(&format!(",{name} [Pa]")),
                    Gauge::Velocity { name, .. } => head.push_str(&format!(",{name} vx [m/s],{name} vz [m/s]")),
                    Gauge::Swl { name, .. } | Gauge::Front { name, .. } => head.push_str(&format!(",{name} [m]")),
                }
            }
            writeln!(w, "{head}").map_err(err)?;
            Some(w)
        }
        None => None,
    };
    let start = Instant::now();
    let cpu0 = process_cpu_seconds();
    let mut pvd: Vec<(f64, String)> = Vec::new();
    let mut next_out = 0.0;
    let mut next_gauge = 0.0;
    let eps = 1e-12 * case.exec.time_max;
    loop {
        let finished = fl.time >= case.exec.time_max - eps;
        if let (Some(g), Some(w)) = (gauges, gauge_csv.as_mut()) {
            let due = if g.interval > 0.0 {
                fl.time >= next_gauge - eps
            } else {
                fl.time >= next_out - eps || finished
            };
            if due {
                let mut row = format!("{:.9e}", fl.time);
                for x in &g.list {
                    match x {
                        Gauge::Pressure { point, .. } => row.push_str(&format!(",{:.6e}", fl.pressure_at(*point))),
                        Gauge::Velocity { point, .. } => {
                            let v = fl.velocity_at(*point);
                            row.push_str(&format!(",{:.6e},{:.6e}", v[0], v[1]));
                        }
                        Gauge::Swl { x, z, .. } => row.push_str(&format!(",{:.6e}", fl.free_surface(*x, *z))),
                        Gauge::Front { z, .. } => row.push_str(&format!(",{:.6e}", fl.front(*z))),
                    }
                }
                writeln!(w, "{row}").map_err(err)?;
                while g.interval > 0.0 && next_gauge <= fl.time + eps {
                    next_gauge += g.interval;
                }
            }
        }
        if fl.time >= next_out - eps || finished {
            let k = pvd.len();
            let name = format!("vtk/PartFluid_{k:04}.vtu");
            let idx: Vec<usize> = (0..fl.len()).filter(|&i| fl.is_active(i)).collect();
            let pts: Vec<[f64; 3]> = idx.iter().map(|&i| [fl.pos[i][0], 0.0, fl.pos[i][1]]).collect();
            let mk: Vec<i32> = idx
                .iter()
                .map(|&i| {
                    if i < nf {
                        all.fluid.mk[i] as i32
                    } else {
                        all.walls.mk[i - nf] as i32
                    }
                })
                .collect();
            write_vtu(
                &out.join(&name),
                &pts,
                vec![
                    Field::Vector("Vel".into(), idx.iter().map(|&i| [fl.vel[i][0], 0.0, fl.vel[i][1]]).collect()),
                    Field::Scalar("Rhop".into(), idx.iter().map(|&i| fl.rho[i]).collect()),
                    Field::Scalar("Press".into(), idx.iter().map(|&i| fl.pressure(i)).collect()),
                    Field::Int("Mk".into(), mk),
                    Field::Int(
                        "Type".into(),
                        idx.iter().map(|&i| if fl.kind[i] == FluidKind::Fluid { 0 } else { 1 }).collect(),
                    ),
                ],
            )?;
            pvd.push((fl.time, name));
            write_pvd(&out.join("PartFluid.pvd"), &pvd).map_err(err)?;
            let ex = fl.excluded_counts();
            writeln!(
                run_csv,
                "{:.9e},{},{:.6e},{:.9e},{},{},{},{},{:.3}",
                fl.time,
                fl.steps,
                fl.last_dt,
                fl.kinetic_energy(),
                nf - ex.iter().sum::<usize>(),
                ex[0],
                ex[1],
                ex[2],
                start.elapsed().as_secs_f64()
            )
            .map_err(err)?;
            log::info!(
                "output {k:4}: t = {:.6e} s, step {}, dt {:.3e} s, kinetic {:.4e} J, excluded {:?}",
                fl.time,
                fl.steps,
                fl.last_dt,
                fl.kinetic_energy(),
                ex
            );
            while next_out <= fl.time + eps {
                next_out += case.exec.time_out;
            }
        }
        if finished {
            break;
        }
        let last_good = |pvd: &[(f64, String)]| {
            pvd.last()
                .map(|p| out.join(&p.1).display().to_string())
                .unwrap_or_else(|| "none".into())
        };
        fl.step().map_err(|e| {
            format!(
                "health check failed at step {}: {e}. Last good snapshot: {}",
                fl.steps,
                last_good(&pvd)
            )
        })?;
        let excluded = fl.excluded_counts();
        let out_n: usize = excluded.iter().sum();
        if out_n as f64 > f.options.parts_out_max * nf as f64 {
            return Err(format!(
                "health check failed at step {}, t = {:.6e} s: {out_n} of {nf} fluid particles excluded (domain, density, NaN: {:?}), more than PartsOutMax = {}; usually the fluid leaves an open domain, or a too low speed of sound or too few boundary layers lets particles through the walls. Last good snapshot: {}",
                fl.steps,
                fl.time,
                excluded,
                f.options.parts_out_max,
                last_good(&pvd)
            ));
        }
    }
    run_csv.flush().map_err(err)?;
    if let Some(w) = gauge_csv.as_mut() {
        w.flush().map_err(err)?;
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = match (cpu0, process_cpu_seconds()) {
        (Some(a), Some(b)) => format!("{:.3}", b - a),
        _ => "NaN".into(),
    };
    let ex = fl.excluded_counts();
    let text = format!(
        "status completed\ncase {}\nbackend cpu f64 fluid, {threads} thread{}\nparticles {}\nfluid_particles {nf}\nboundary_particles {}\nsteps {}\ntime {:e}\ndt_last {:e}\nwall_s {wall:.3}\ncpu_s {cpu}\nparticle_steps_per_s {:.4e}\nexcluded {} domain {} density {} nonfinite {}\n",
        case.name,
        if threads == 1 { "" } else { "s" },
        fl.len(),
        all.walls.len(),
        fl.steps,
        fl.time,
        fl.last_dt,
        fl.len() as f64 * fl.steps as f64 / wall.max(1e-12),
        ex.iter().sum::<usize>(),
        ex[0],
        ex[1],
        ex[2]
    );
    crate::io::write_atomic(&out.join("Run.summary"), text.as_bytes()).map_err(|e| format!("Run.summary: {e}"))?;
    log::info!("done: {} steps in {wall:.2} s", fl.steps);
    Ok(RunSummary {
        steps: fl.steps,
        time: fl.time,
        dt: fl.last_dt,
        wall,
        particles: fl.len(),
        particle_bonds: 0,
        outputs: pvd.len() as u32,
        converged: None,
        residual: f64::NAN,
    })
}
