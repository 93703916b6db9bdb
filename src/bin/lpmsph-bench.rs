//! `lpmsph-bench`: throughput of the LPM step on the CPU backend (not a test).
//!
//! Builds a square plate with a traction on two faces, runs the stages of one
//! step (bond sums, bond force with loads, integrate) for a fixed number of
//! steps and prints particle-bond updates per second (each bond counted from
//! both of its particles, once per step) and particle-steps per second, for
//! each size, thread count and precision, with the CPU use (process CPU time /
//! wall time / threads) so a starved second core shows.

use clap::Parser;
use lpmsph::backend::cpu::CpuSolid;
use lpmsph::backend::{ForceInput, IntegrateInput, SolidBackend};
use lpmsph::case::parse_case;
use lpmsph::gen::build_particles;
use lpmsph::model::real::Real;
use lpmsph::solver::boundary::BoundarySetup;
use std::path::Path;
use std::time::Instant;

/// Benchmark of the LPM step.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Particle counts (approximate: the plate is n_x x n_z with n_x = 2 n_z).
    #[arg(long, value_delimiter = ',', default_values_t = vec![10_000usize, 100_000])]
    sizes: Vec<usize>,
    /// Thread counts.
    #[arg(long, value_delimiter = ',', default_values_t = vec![1usize, 2])]
    threads: Vec<usize>,
    /// Precisions.
    #[arg(long, value_delimiter = ',', default_values_t = vec!["f32".to_string(), "f64".to_string()])]
    precisions: Vec<String>,
    /// Minimum wall time per measurement \[s\].
    #[arg(long, default_value_t = 2.0)]
    seconds: f64,
    /// Also measure with the fracture stage on (a breakable material whose
    /// strength is never reached, so the same bonds are updated).
    #[arg(long)]
    fracture: bool,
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

fn measure<R: Real>(text: &str, threads: usize, seconds: f64, fracture: bool) -> (usize, usize, u64, f64, f64) {
    let case = parse_case(text, "bench.xml", Path::new("."), &[]).expect("bench case parses");
    let p = build_particles(&case).expect("bench particles");
    let bc = BoundarySetup::new(&case, &p).expect("bench BCs");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
    pool.install(|| {
        let mut s = CpuSolid::<R>::new(&case, &p, &bc, threads);
        let dt = 0.8 * case.materials[0].lattice_constants(case.dp).dt_crit;
        let tb = bc.tables(&case, 0.0);
        let fi = ForceInput {
            loads: tb.loads.clone(),
            masks: tb.masks.clone(),
            gravity: [0.0; 2],
            damping: lpmsph::backend::Damping::Fixed(0.0),
            reductions: false,
            step: 0,
        };
        let ii = IntegrateInput {
            kick: dt,
            drift: dt,
            masks: tb.masks,
            velocity: tb.velocity,
        };
        let step = |s: &mut CpuSolid<R>| {
            s.integrate(&ii);
            s.bond_sums();
            s.bond_force(&fi);
            if fracture {
                s.fracture();
            }
        };
        for _ in 0..5 {
            step(&mut s);
        }
        let (t0, c0) = (Instant::now(), cpu_time());
        let mut steps = 0u64;
        while t0.elapsed().as_secs_f64() < seconds || steps < 10 {
            for _ in 0..10 {
                step(&mut s);
            }
            steps += 10;
        }
        let wall = t0.elapsed().as_secs_f64();
        let cpu = cpu_time() - c0;
        let pb: usize = p.intact.iter().map(|m| m.count_ones() as usize).sum();
        (p.len(), pb, steps, wall, cpu / wall / threads as f64)
    })
}

fn main() {
    let a = Args::parse();
    lpmsph::say!("lpmsph-bench: LPM step (bond_sums + bond_force [+ fracture] + integrate), CPU backend");
    lpmsph::say!("| particles | threads | precision | steps | wall [s] | particle-bond updates/s | particle-steps/s | CPU use |");
    lpmsph::say!("|---:|---:|---|---:|---:|---:|---:|---:|");
    let variants: &[bool] = if a.fracture { &[false, true] } else { &[false] };
    for &n in &a.sizes {
        for &frac in variants {
            let text = plate_case(n, frac);
            for prec in &a.precisions {
                for &t in &a.threads {
                    let (np, pb, steps, wall, use_) = match prec.as_str() {
                        "f64" => measure::<f64>(&text, t, a.seconds, frac),
                        _ => measure::<f32>(&text, t, a.seconds, frac),
                    };
                    lpmsph::say!(
                        "| {np} | {t} | {prec}{} | {steps} | {wall:.2} | {:.3e} | {:.3e} | {:.0} % |",
                        if frac { " + fracture" } else { "" },
                        pb as f64 * steps as f64 / wall,
                        np as f64 * steps as f64 / wall,
                        100.0 * use_
                    );
                }
            }
        }
    }
}
