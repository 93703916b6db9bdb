//! `lpmsph-bench`: throughput of the LPM step on the CPU and GPU backends,
//! measured in the same run (not a test).
//!
//! Builds a plate with a traction on two faces, runs the stages of one step
//! (bond sums, bond force with loads, integrate [, fracture]) for at least
//! `--seconds` and prints particle-bond updates per second (each bond counted
//! from both of its particles, once per step) and particle-steps per second,
//! for each size, backend, thread count and precision, with the CPU use
//! (process CPU time / wall time / threads) so a starved second core shows,
//! the GPU/CPU ratio against the first CPU row of the same size, and for the
//! GPU the device memory per particle and the fraction of a memory-bandwidth
//! bound (the bytes each step must move, `BYTES_*` below, against
//! `--bandwidth`).
//!
//! Then the WCSPH fluid (`--fluid-sizes`): a dam break (water column a x 2a,
//! 3 layers of DBC walls, Wendland, artificial viscosity, Fourtakas
//! diffusion, h = 1.5 dp) stepped by each integrator of `--fluid-steps`
//! (symplectic: two interactions per step; Verlet: one, with its Euler
//! step every 40) with the variable dt on the CPU (`CpuFluid`, f64, each thread count) and the GPU (`GpuFluid`,
//! f32, steps queued in blocks with one readback per block): particle-steps
//! per second (fluid and boundary particles), CPU use, GPU/CPU against the
//! first CPU row.

use clap::Parser;
use lpmsph::backend::cpu::CpuSolid;
use lpmsph::backend::cpu_fluid::{CpuFluid, FluidKind, FluidSettings, Integrator};
use lpmsph::backend::gpu::{GpuContext, GpuFluid, GpuSolid};
use lpmsph::backend::{Damping, ForceInput, IntegrateInput, SolidBackend};
use lpmsph::case::{parse_case, Case};
use lpmsph::gen::build_particles;
use lpmsph::model::particles::SolidParticles;
use lpmsph::solver::boundary::BoundarySetup;
use lpmsph::stages::sph::{DensityDiffusion, Kernel, KernelKind, ShiftMode, Shifting, SphConstants, Tait, Viscosity};
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// DRAM bytes per particle and elastic step when each particle's own data is
/// read once and the neighbours' come from cache: bond sums 56 (u, intact,
/// 8 neighbour indices, info; T S written), bond force 72 (u, v, T S, intact,
/// neighbours, info; acc written), integrate 60 (u, Kahan term, v, acc, info
/// read; u, Kahan term, v written).
const BYTES_ELASTIC: f64 = 188.0;
/// With fracture: the force stage writes the failed flag (4) and the fracture
/// stage reads masks, flags and neighbours and writes masks (44).
const BYTES_FRACTURE: f64 = 236.0;

/// Benchmark of the LPM step.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Particle counts (approximate: the plate is n_x x n_z with n_x = 2 n_z).
    #[arg(long, value_delimiter = ',', default_values_t = vec![10_000usize, 100_000])]
    sizes: Vec<usize>,
    /// Backends: cpu, gpu.
    #[arg(long, value_delimiter = ',', default_values_t = vec!["cpu".to_string(), "gpu".to_string()])]
    backends: Vec<String>,
    /// Thread counts (CPU backend).
    #[arg(long, value_delimiter = ',', default_values_t = vec![1usize, 2])]
    threads: Vec<usize>,
    /// Precisions of the CPU backend (the GPU runs f32).
    #[arg(long, value_delimiter = ',', default_values_t = vec!["f32".to_string()])]
    precisions: Vec<String>,
    /// Minimum wall time per measurement \[s\].
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Also measure with the fracture stage on (a breakable material whose
    /// strength is never reached, so the same bonds are updated).
    #[arg(long)]
    fracture: bool,
    /// Memory bandwidth of the GPU for the bound column \[bytes/s\] (H100 SXM: 3.35e12).
    #[arg(long, default_value_t = 3.0e12)]
    bandwidth: f64,
    /// Fluid particle counts of the dam break (approximate: the water column).
    #[arg(long, value_delimiter = ',', default_values_t = vec![10_000usize])]
    fluid_sizes: Vec<usize>,
    /// Fluid integrators to time: symplectic, verlet (DualSPHysics'
    /// StepAlgorithm 2 and 1, VerletSteps 40).
    #[arg(long, value_delimiter = ',', value_parser = ["symplectic", "verlet"], default_values_t = vec!["symplectic".to_string(), "verlet".to_string()])]
    fluid_steps: Vec<String>,
    /// Also time each fluid integrator with particle shifting (full,
    /// ShiftCoef -2, ShiftTFS 1.5; the "step" column reads e.g.
    /// verlet+shifting).
    #[arg(long)]
    shifting: bool,
    /// What to measure: solid, fluid.
    #[arg(long, value_delimiter = ',', default_values_t = vec!["solid".to_string(), "fluid".to_string()])]
    parts: Vec<String>,
}

/// The dam-break scene of the fluid benchmark: about `n` fluid particles
/// (with `shifting`, full particle shifting).
fn dam_break(n: usize, integrator: Integrator, shifting: bool) -> (FluidSettings, Vec<FluidKind>, Vec<[f64; 2]>, Vec<f64>, Vec<f64>) {
    let nx = ((n as f64 / 2.0).sqrt()).round().max(2.0) as usize;
    let nz = 2 * nx;
    let dp = 1e-3;
    let (a, g) = (nx as f64 * dp, 9.81);
    let h = 1.5 * dp;
    let c0 = 20.0 * (g * 2.0 * a).sqrt();
    let eos = Tait::new(1000.0, 7.0, c0);
    let w = 3.0 * dp;
    let (lx, lz) = (4.0 * a + 2.0 * w, 3.0 * a + w);
    let set = FluidSettings {
        sph: SphConstants {
            kernel: Kernel::new(KernelKind::Wendland, h, dp),
            eos,
            viscosity: Viscosity::Artificial(0.05),
            visco_bound_factor: 1.0,
            diffusion: DensityDiffusion::Fourtakas(0.1),
            g,
        },
        gravity: [0.0, -g],
        cfl: 0.2,
        dp,
        domain: ([0.0, 0.0], [lx, lz]),
        rho_limits: (700.0, 1300.0),
        dt_min: 1e-4 * h / c0,
        dt_fixed: None,
        integrator,
        euler_when_dt_changes: false,
        shifting: shifting.then_some(Shifting {
            mode: ShiftMode::Full,
            coef: -2.0,
            tfs: 1.5,
        }),
        damping: Default::default(),
        periodic: Default::default(),
        mdbc: None,
    };
    let (mut kind, mut pos) = (Vec::new(), Vec::new());
    for iz in 0..nz {
        for ix in 0..nx {
            kind.push(FluidKind::Fluid);
            pos.push([w + (ix as f64 + 0.5) * dp, w + (iz as f64 + 0.5) * dp]);
        }
    }
    let (mx, mz) = ((lx / dp).round() as usize, (lz / dp).round() as usize);
    for iz in 0..mz {
        for ix in 0..mx {
            if iz < 3 || ix < 3 || ix >= mx - 3 {
                kind.push(FluidKind::Bound);
                pos.push([(ix as f64 + 0.5) * dp, (iz as f64 + 0.5) * dp]);
            }
        }
    }
    let top = w + 2.0 * a;
    let rho = pos.iter().map(|p| eos.hydrostatic_density((top - p[1]).max(0.0), g)).collect();
    let mass = vec![1000.0 * dp * dp; kind.len()];
    (set, kind, pos, rho, mass)
}

/// Steps a fluid for at least `seconds` after 3 warm-up steps: (particles, steps, wall, CPU use).
fn time_fluid(
    mut step_block: impl FnMut(u64) -> Result<(), String>,
    particles: usize,
    seconds: f64,
    threads: usize,
) -> Result<Row, String> {
    step_block(3)?;
    let (t0, c0) = (Instant::now(), cpu_time());
    let (mut steps, mut block) = (0u64, 1u64);
    while t0.elapsed().as_secs_f64() < seconds || steps < 5 {
        step_block(block)?;
        steps += block;
        if t0.elapsed().as_secs_f64() < 0.1 * seconds {
            block *= 2;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    Ok(Row {
        particles,
        particle_bonds: 0,
        steps,
        wall,
        cpu_use: (cpu_time() - c0) / wall / threads as f64,
        device_bytes: None,
    })
}

fn measure_fluid_cpu(n: usize, integrator: Integrator, shifting: bool, threads: usize, seconds: f64) -> Result<Row, String> {
    let (set, kind, pos, rho, mass) = dam_break(n, integrator, shifting);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| {
        let mut f = CpuFluid::new(set, kind, pos, rho, mass);
        let np = f.len();
        time_fluid(
            |k| {
                for _ in 0..k {
                    f.step()?;
                }
                Ok(())
            },
            np,
            seconds,
            threads,
        )
    })
}

fn measure_fluid_gpu(ctx: &Arc<GpuContext>, n: usize, integrator: Integrator, shifting: bool, seconds: f64) -> Result<Row, String> {
    let (set, kind, pos, rho, mass) = dam_break(n, integrator, shifting);
    let mut f = GpuFluid::new(ctx.clone(), set, kind, pos, rho, mass)?;
    let np = f.len();
    let mut r = time_fluid(
        |k| {
            f.queue_steps(k)?;
            f.sync().map(|_| ())
        },
        np,
        seconds,
        1,
    )?;
    r.device_bytes = Some(f.device_bytes());
    Ok(r)
}

fn fluid_rows(a: &Args, gpu: Option<&Arc<GpuContext>>) {
    lpmsph::say!("lpmsph-bench: WCSPH fluid step (dam break; symplectic: cell list, interaction, dt, predictor, cell list, interaction, corrector; verlet: cell list, interaction, dt, update)");
    lpmsph::say!(
        "| particles | step | backend | threads | precision | steps | wall [s] | particle-steps/s | CPU use | GPU/CPU | device bytes/particle |"
    );
    lpmsph::say!("|---:|---|---|---:|---|---:|---:|---:|---:|---:|---:|");
    for &n in &a.fluid_sizes {
        let variants = a
            .fluid_steps
            .iter()
            .flat_map(|s| [(s.clone(), false), (format!("{s}+shifting"), true)])
            .filter(|(_, shift)| !shift || a.shifting);
        for (name, shifting) in variants {
            // clap admits only these two names.
            let integrator = if name.starts_with("verlet") {
                Integrator::Verlet { steps: 40 }
            } else {
                Integrator::Symplectic
            };
            let mut cpu_ref: Option<f64> = None;
            for backend in &a.backends {
                let runs: Vec<(usize, Result<Row, String>)> = match backend.as_str() {
                    "gpu" => vec![(1, measure_fluid_gpu(gpu.expect("opened"), n, integrator, shifting, a.seconds))],
                    _ => a
                        .threads
                        .iter()
                        .map(|&t| (t, measure_fluid_cpu(n, integrator, shifting, t, a.seconds)))
                        .collect(),
                };
                for (t, r) in runs {
                    let prec = if backend == "gpu" { "f32" } else { "f64" };
                    let r = match r {
                        Ok(r) => r,
                        Err(e) => {
                            lpmsph::say!("| ~{n} | {name} | {backend} | {t} | {prec} | - | - | {e} | | | |");
                            continue;
                        }
                    };
                    let psteps = r.particles as f64 * r.steps as f64 / r.wall;
                    let ratio = match (backend.as_str(), cpu_ref) {
                        ("gpu", Some(c)) => format!("{:.2}", psteps / c),
                        _ => String::new(),
                    };
                    if backend == "cpu" && cpu_ref.is_none() {
                        cpu_ref = Some(psteps);
                    }
                    let mem = r
                        .device_bytes
                        .map(|b| format!("{:.0}", b as f64 / r.particles as f64))
                        .unwrap_or_default();
                    lpmsph::say!(
                        "| {} | {name} | {backend} | {t} | {prec} | {} | {:.2} | {psteps:.3e} | {:.0} % | {ratio} | {mem} |",
                        r.particles,
                        r.steps,
                        r.wall,
                        100.0 * r.cpu_use
                    );
                }
            }
        }
    }
}

fn plate_case(n: usize, fracture: bool) -> String {
    let failure = if fracture { r#" sigma_uts="1e12" K_IC="1e12""# } else { "" };
    let nz = ((n as f64 / 2.0).sqrt()).round().max(2.0) as usize;
    let dp = 1e-3;
    let (lx, lz) = (2.0 * nz as f64 * dp, nz as f64 * dp);
    format!(
        r#"<case name="bench"><casedef>
<geometry><definition dp="{dp}"><pointmin x="-0.01" y="0" z="-0.01"/><pointmax x="{}" y="0" z="{}"/></definition>
<commands><mainlist><setmksolid mk="1"/><drawbox><point x="0" y="0" z="0"/><size x="{lx}" y="0" z="{lz}"/></drawbox></mainlist></commands></geometry>
<materials><material name="steel" E="210e9" nu="0.3" rho="7800" model="plane_strain"{failure}/></materials>
<solids><solid mk="1" material="steel"/></solids>
<boundaries><traction mk="1" face="xmin" x="-1e7"/><traction mk="1" face="xmax" x="1e7"/></boundaries>
</casedef><execution><parameters><parameter key="TimeMax" value="1"/><parameter key="TimeOut" value="1"/></parameters></execution></case>"#,
        lx + 0.01,
        lz + 0.01
    )
}

/// Process CPU time (user + system) in seconds, from /proc/self/stat.
fn cpu_time() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    let tick = 100.0; // USER_HZ on Linux
    match (
        f.get(11).and_then(|x| x.parse::<f64>().ok()),
        f.get(12).and_then(|x| x.parse::<f64>().ok()),
    ) {
        (Some(u), Some(s)) => (u + s) / tick,
        _ => f64::NAN,
    }
}

/// One measurement.
struct Row {
    particles: usize,
    particle_bonds: usize,
    steps: u64,
    wall: f64,
    cpu_use: f64,
    device_bytes: Option<u64>,
}

fn setup(text: &str) -> (Case, SolidParticles, BoundarySetup) {
    let case = parse_case(text, "bench.xml", Path::new("."), &[]).expect("bench case parses");
    let p = build_particles(&case).expect("bench particles");
    let bc = BoundarySetup::new(&case, &p).expect("bench BCs");
    (case, p, bc)
}

/// Runs steps until `seconds` have passed (waiting for the device at the end
/// of each block of steps) and returns (steps, wall, CPU use).
fn time_steps<B: SolidBackend>(
    s: &mut B,
    case: &Case,
    bc: &BoundarySetup,
    seconds: f64,
    fracture: bool,
    threads: usize,
) -> (u64, f64, f64) {
    let dt = 0.8 * case.materials[0].lattice_constants(case.dp).dt_crit;
    let tb = bc.tables(case, 0.0);
    let fi = ForceInput {
        loads: tb.loads.clone(),
        masks: tb.masks.clone(),
        gravity: [0.0; 2],
        damping: Damping::Fixed(0.0),
        reductions: false,
        step: 0,
    };
    let ii = IntegrateInput {
        kick: dt,
        drift: dt,
        masks: tb.masks,
        velocity: tb.velocity,
    };
    let step = |s: &mut B| {
        s.integrate(&ii);
        s.bond_sums();
        s.bond_force(&fi);
        if fracture {
            s.fracture();
        }
    };
    for _ in 0..5 {
        step(s);
    }
    s.health();
    let (t0, c0) = (Instant::now(), cpu_time());
    let mut steps = 0u64;
    let mut block = 10u64;
    while t0.elapsed().as_secs_f64() < seconds || steps < 10 {
        for _ in 0..block {
            step(s);
        }
        s.health(); // waits for the device
        steps += block;
        if t0.elapsed().as_secs_f64() < 0.1 * seconds {
            block *= 2;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    (steps, wall, (cpu_time() - c0) / wall / threads as f64)
}

fn measure_cpu<R: lpmsph::model::real::Real>(text: &str, threads: usize, seconds: f64, fracture: bool) -> Row {
    let (case, p, bc) = setup(text);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| {
        let mut s = CpuSolid::<R>::new(&case, &p, &Default::default(), &bc, threads);
        let (steps, wall, cpu_use) = time_steps(&mut s, &case, &bc, seconds, fracture, threads);
        Row {
            particles: p.len(),
            particle_bonds: p.particle_bond_count(),
            steps,
            wall,
            cpu_use,
            device_bytes: None,
        }
    })
}

fn measure_gpu(ctx: &Arc<GpuContext>, text: &str, seconds: f64, fracture: bool) -> Result<Row, String> {
    let (case, p, bc) = setup(text);
    let mut s = GpuSolid::new(ctx.clone(), &case, &p, &Default::default(), &bc)?;
    let (steps, wall, cpu_use) = time_steps(&mut s, &case, &bc, seconds, fracture, 1);
    if let Some(e) = s.fault() {
        return Err(e);
    }
    Ok(Row {
        particles: p.len(),
        particle_bonds: p.particle_bond_count(),
        steps,
        wall,
        cpu_use,
        device_bytes: Some(s.device_bytes()),
    })
}

fn main() {
    let a = Args::parse();
    let gpu = if a.backends.iter().any(|b| b == "gpu") {
        match lpmsph::backend::gpu::context::open() {
            Ok(c) => {
                lpmsph::say!("GPU: {}", c.describe());
                lpmsph::say!("GPU limits: {}", c.describe_limits());
                Some(Arc::new(c))
            }
            Err(e) => {
                eprintln!("lpmsph-bench: error: --backends gpu: {e}");
                std::process::exit(1);
            }
        }
    } else {
        None
    };
    if a.parts.iter().any(|p| p == "solid") {
        solid_rows(&a, gpu.as_ref());
    }
    if a.parts.iter().any(|p| p == "fluid") {
        fluid_rows(&a, gpu.as_ref());
    }
}

fn solid_rows(a: &Args, gpu: Option<&Arc<GpuContext>>) {
    lpmsph::say!("lpmsph-bench: LPM step (bond_sums + bond_force [+ fracture] + integrate)");
    lpmsph::say!("| particles | backend | threads | precision | steps | wall [s] | particle-bond updates/s | particle-steps/s | CPU use | GPU/CPU | device bytes/particle | of bandwidth bound |");
    lpmsph::say!("|---:|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let variants: &[bool] = if a.fracture { &[false, true] } else { &[false] };
    for &n in &a.sizes {
        for &frac in variants {
            let text = plate_case(n, frac);
            let mut cpu_ref: Option<f64> = None;
            for backend in &a.backends {
                let runs: Vec<(String, usize, Row)> = match backend.as_str() {
                    "gpu" => match measure_gpu(gpu.expect("opened"), &text, a.seconds, frac) {
                        Ok(r) => vec![("f32".into(), 1, r)],
                        Err(e) => {
                            lpmsph::say!("| ~{n} | gpu | - | f32 | - | - | {e} | | | | | |");
                            continue;
                        }
                    },
                    _ => {
                        let mut v = Vec::new();
                        for prec in &a.precisions {
                            for &t in &a.threads {
                                let r = match prec.as_str() {
                                    "f64" => measure_cpu::<f64>(&text, t, a.seconds, frac),
                                    _ => measure_cpu::<f32>(&text, t, a.seconds, frac),
                                };
                                v.push((prec.clone(), t, r));
                            }
                        }
                        v
                    }
                };
                for (prec, t, r) in runs {
                    let rate = r.particle_bonds as f64 * r.steps as f64 / r.wall;
                    let psteps = r.particles as f64 * r.steps as f64 / r.wall;
                    let ratio = match (backend.as_str(), cpu_ref) {
                        ("gpu", Some(c)) => format!("{:.2}", rate / c),
                        _ => String::new(),
                    };
                    if backend == "cpu" && cpu_ref.is_none() {
                        cpu_ref = Some(rate);
                    }
                    let (mem, bound) = match r.device_bytes {
                        Some(b) => {
                            let bytes = if frac { BYTES_FRACTURE } else { BYTES_ELASTIC };
                            (
                                format!("{:.0}", b as f64 / r.particles as f64),
                                format!("{:.1} %", 100.0 * psteps * bytes / a.bandwidth),
                            )
                        }
                        None => (String::new(), String::new()),
                    };
                    lpmsph::say!(
                        "| {} | {backend} | {t} | {prec}{} | {} | {:.2} | {rate:.3e} | {psteps:.3e} | {:.0} % | {ratio} | {mem} | {bound} |",
                        r.particles,
                        if frac { " + fracture" } else { "" },
                        r.steps,
                        r.wall,
                        100.0 * r.cpu_use
                    );
                }
            }
        }
    }
}
