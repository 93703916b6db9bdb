//! The WCSPH fluid on the CPU (first part of the issue "WCSPH fluid and
//! SPH-LPM coupling"): a hydrostatic tank with DBC walls, built directly on
//! the library (the XML pipeline for fluids comes next).

use lpmsph::backend::cpu_fluid::{CpuFluid, FluidKind, FluidSettings};
use lpmsph::stages::sph::{DensityDiffusion, Kernel, KernelKind, SphConstants, Tait, Viscosity};

const G: f64 = 9.81;

/// A tank of width `w` with water of depth `depth`, spacing `dp`, three
/// layers of wall particles on the bottom and the sides.
fn tank(w: f64, depth: f64, dp: f64, viscosity: Viscosity, diffusion: DensityDiffusion) -> CpuFluid {
    let c0 = 20.0 * (G * depth).sqrt();
    let eos = Tait::new(1000.0, 7.0, c0);
    let h = 1.5 * dp;
    let set = FluidSettings {
        sph: SphConstants {
            kernel: Kernel::new(KernelKind::Wendland, h, dp),
            eos,
            viscosity,
            visco_bound_factor: 1.0,
            diffusion,
            g: G,
        },
        gravity: [0.0, -G],
        cfl: 0.2,
        dp,
        domain: ([-0.1 * w - 4.0 * dp, -4.0 * dp], [1.1 * w + 4.0 * dp, 2.0 * depth]),
        rho_limits: (700.0, 1300.0),
        dt_min: 1e-9,
    };
    let (nx, nz) = ((w / dp).round() as i64, (depth / dp).round() as i64);
    let (mut kind, mut pos, mut rho, mut mass) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let m = 1000.0 * dp * dp;
    for k in -3..(nz + 6) {
        for i in -3..(nx + 3) {
            let p = [(i as f64 + 0.5) * dp, (k as f64 + 0.5) * dp];
            let wall = k < 0 || i < 0 || i >= nx;
            let fluid = !wall && k < nz;
            if !(wall || fluid) {
                continue;
            }
            // Hydrostatic density at the particle's depth (walls above the water at rho0).
            let depth_here = (depth - p[1]).max(0.0);
            kind.push(if wall { FluidKind::Bound } else { FluidKind::Fluid });
            pos.push(p);
            rho.push(eos.hydrostatic_density(depth_here, G));
            mass.push(m);
        }
    }
    CpuFluid::new(set, kind, pos, rho, mass)
}

fn surface(f: &CpuFluid) -> f64 {
    (0..f.len()).filter(|&i| f.kind[i] == FluidKind::Fluid).map(|i| f.pos[i][1]).fold(f64::MIN, f64::max)
}

#[test]
fn hydrostatic_tank_settles_to_rho_g_h() {
    let (w, depth, dp) = (0.5, 0.3, 0.01);
    let mut f = tank(w, depth, dp, Viscosity::Artificial(0.05), DensityDiffusion::Fourtakas(0.1));
    let fluid = f.kind.iter().filter(|k| **k == FluidKind::Fluid).count();
    let s0 = surface(&f);
    let gauge = [0.5 * w, 3.0 * dp];
    let expected = 1000.0 * G * (depth - gauge[1]);
    let mut worst_surface = 0.0f64;
    let mut samples = Vec::new();
    let start = std::time::Instant::now();
    while f.time < 1.0 {
        f.step().expect("stable");
        worst_surface = worst_surface.max((surface(&f) - s0).abs());
        if f.time > 0.5 && f.steps % 50 == 0 {
            samples.push(f.pressure_at(gauge));
        }
    }
    let p = samples.iter().sum::<f64>() / samples.len() as f64;
    let (pmin, pmax) = samples.iter().fold((f64::MAX, f64::MIN), |a, x| (a.0.min(*x), a.1.max(*x)));
    let ke = f.kinetic_energy();
    println!(
        "tank: {fluid} fluid + {} wall particles, {} steps in {:.1} s; pressure at {:.0} mm over 0.5-1 s: mean {p:.1} Pa ({:+.2} % of rho g (h - z) = {expected:.1}), range {pmin:.1}..{pmax:.1}; free surface moved at most {:.2} dp; kinetic energy at 1 s {ke:.2e} J; excluded {:?}",
        f.len() - fluid,
        f.steps,
        start.elapsed().as_secs_f64(),
        gauge[1] * 1e3,
        100.0 * (p / expected - 1.0),
        worst_surface / dp,
        f.excluded_counts()
    );
    assert_eq!(f.excluded_counts(), [0, 0, 0], "no particle leaves the tank");
    assert!((p / expected - 1.0).abs() < 0.01, "pressure {p} vs {expected}");
    assert!(worst_surface < dp, "the free surface moved {worst_surface} m");
}

