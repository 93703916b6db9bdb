//! Shared helpers of the integration tests: run the real binaries on a case
//! and read their outputs back.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch directory under target/test-runs.
pub fn scratch(name: &str) -> PathBuf {
    let d = root().join("target").join("test-runs").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs gencase on `case` (relative to the repo root) with `--var` overrides.
pub fn gencase(case: &str, out: &Path, vars: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gencase"));
    c.arg(root().join(case)).arg(out).arg("--quiet");
    for (k, v) in vars {
        c.arg("--var").arg(format!("{k}={v}"));
    }
    c.output().expect("gencase runs")
}

/// Runs the solver on a gencase directory.
pub fn solver(dir: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lpmsph-solver"))
        .arg(dir)
        .arg("--quiet")
        .args(extra)
        .output()
        .expect("solver runs")
}

/// gencase then solver, asserting both succeed.
pub fn pipeline(case: &str, name: &str, vars: &[(&str, &str)], extra: &[&str]) -> PathBuf {
    let d = scratch(name);
    let g = gencase(case, &d, vars);
    assert!(g.status.success(), "gencase failed: {}", String::from_utf8_lossy(&g.stderr));
    let s = solver(&d, extra);
    assert!(s.status.success(), "solver failed: {}", String::from_utf8_lossy(&s.stderr));
    d
}

/// Loads the particles and the last snapshot of a run.
pub fn last_state(dir: &Path) -> (lpmsph::model::particles::SolidParticles, lpmsph::io::snapshot::Snapshot) {
    let p = lpmsph::io::particle_file::read(&dir.join("particles.lpm")).unwrap().solid;
    let snaps = lpmsph::io::snapshot::list(dir);
    let s = lpmsph::io::snapshot::read(snaps.last().expect("snapshots written")).unwrap();
    (p, s)
}

/// Reads a probe CSV: rows of numbers after the two header lines.
pub fn probe(dir: &Path, name: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(dir.join(format!("Probe_{name}.csv"))).unwrap();
    text.lines()
        .skip(2)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// Least-squares line y = a x + b.
pub fn fit_line(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let a = sxy / sxx;
    (a, my - a * mx)
}

/// Least-squares plane f = c0 + c1 x + c2 z; returns (c0, c1, c2).
pub fn fit_plane(pts: &[[f64; 2]], f: &[f64]) -> (f64, f64, f64) {
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p[0]).sum::<f64>() / n;
    let mz = pts.iter().map(|p| p[1]).sum::<f64>() / n;
    let mf = f.iter().sum::<f64>() / n;
    let (mut sxx, mut szz, mut sxz, mut sxf, mut szf) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (p, v) in pts.iter().zip(f) {
        let (dx, dz, df) = (p[0] - mx, p[1] - mz, v - mf);
        sxx += dx * dx;
        szz += dz * dz;
        sxz += dx * dz;
        sxf += dx * df;
        szf += dz * df;
    }
    let det = sxx * szz - sxz * sxz;
    let c1 = (sxf * szz - szf * sxz) / det;
    let c2 = (szf * sxx - sxf * sxz) / det;
    (mf - c1 * mx - c2 * mz, c1, c2)
}

/// Runs the uniaxial plate (`xml_cases/uniaxial_tension`, sigma0 = 1e5 Pa,
/// E = 1 GPa) and returns (sxx/s0, szz/s0, E_meas/E, nu_meas/nu).
pub fn uniaxial(model: &str, nu: f64, precision: &str) -> (f64, f64, f64, f64) {
    let name = format!("uniaxial_{model}_{nu}_{precision}");
    let d = pipeline(
        "xml_cases/uniaxial_tension/Uniaxial_Def.xml",
        &name,
        &[("nu", &nu.to_string()), ("model", model), ("dp", "1.25e-3")],
        &["--precision", precision],
    );
    let summary = std::fs::read_to_string(d.join("Run.summary")).unwrap();
    assert!(summary.contains("relaxation converged"), "{summary}");
    let (p, s) = last_state(&d);
    // Interior: the central half in x and z.
    let idx: Vec<usize> = (0..p.len())
        .filter(|&i| (0.05..=0.15).contains(&p.pos[i][0]) && (0.025..=0.075).contains(&p.pos[i][1]))
        .collect();
    let pts: Vec<[f64; 2]> = idx.iter().map(|&i| p.pos[i]).collect();
    let ux: Vec<f64> = idx.iter().map(|&i| s.fields.u[i][0]).collect();
    let uz: Vec<f64> = idx.iter().map(|&i| s.fields.u[i][1]).collect();
    let (_, exx, _) = fit_plane(&pts, &ux);
    let (_, _, ezz) = fit_plane(&pts, &uz);
    let n = idx.len() as f64;
    let sxx = idx.iter().map(|&i| s.fields.stress[i][0]).sum::<f64>() / n;
    let szz = idx.iter().map(|&i| s.fields.stress[i][1]).sum::<f64>() / n;
    // Hooke's law in the plane with the measured interior stresses and strains:
    // E' exx + nu' szz = sxx and E' ezz + nu' sxx = szz, solved for (E', nu').
    // Plane stress: E = E', nu = nu'. Plane strain: nu = nu'/(1 + nu'), E = E'(1 - nu^2).
    let det = exx * sxx - szz * ezz;
    let ep = (sxx * sxx - szz * szz) / det;
    let nup = (exx * szz - ezz * sxx) / det;
    let (e_meas, nu_meas) = match model {
        "plane_stress" => (ep, nup),
        _ => {
            let nu3 = nup / (1.0 + nup);
            (ep * (1.0 - nu3 * nu3), nu3)
        }
    };
    (sxx / 1e5, szz / 1e5, e_meas / 1e9, nu_meas / nu)
}

/// Rows of a CSV with one header line; `#` comment lines are skipped and a
/// cell that does not parse reads as NaN.
pub fn csv(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect())
        .collect()
}

/// One value of a run's `Run.summary`.
pub fn summary_value(dir: &Path, key: &str) -> String {
    let s = std::fs::read_to_string(dir.join("Run.summary")).unwrap();
    s.lines()
        .find_map(|l| l.strip_prefix(&format!("{key} ")).map(str::to_string))
        .unwrap_or_else(|| panic!("{key} missing in {s}"))
}

/// Largest |gpu - cpu| of components `ks` (a vector norm over them) over the
/// particles of `mask`, relative to the largest |cpu|; and that scale.
pub fn rel_err(gpu: &[[f64; 4]], cpu: &[[f64; 4]], ks: &[usize], mask: impl Fn(usize) -> bool) -> (f64, f64) {
    let (mut e, mut scale) = (0.0f64, 0.0f64);
    for i in (0..cpu.len()).filter(|&i| mask(i)) {
        let d: f64 = ks.iter().map(|&k| (gpu[i][k] - cpu[i][k]).powi(2)).sum::<f64>().sqrt();
        let m: f64 = ks.iter().map(|&k| cpu[i][k].powi(2)).sum::<f64>().sqrt();
        e = e.max(d);
        scale = scale.max(m);
    }
    (e / scale, scale)
}

/// Momentum drift of the closed floating box from its `Fsi.csv` rows:
/// largest |P_x - P_x(0)| / P_x(0) and |P_z| / P_x(0) of fluid plus solid,
/// and the largest x momentum the box itself takes (columns total_px,
/// total_pz, solid_px; momenta per metre of depth, kg/s).
pub fn box_momentum_drift(rows: &[Vec<f64>]) -> (f64, f64, f64) {
    let p0 = rows[0][6];
    let dev_x = rows.iter().map(|r| (r[6] - p0).abs()).fold(0.0, f64::max) / p0;
    let dev_z = rows.iter().map(|r| r[7].abs()).fold(0.0, f64::max) / p0;
    let solid_max = rows.iter().map(|r| r[4]).fold(0.0, f64::max);
    (dev_x, dev_z, solid_max)
}

/// The momentum exchange of a coupled Verlet run (VerletSteps 40) from
/// `Fsi.csv` rows at every fluid step (asserted): the largest change,
/// relative to the initial total, of the leapfrog momentum
/// (P_f^n + P_f^{n-1}) / 2 + P_s^n across a leapfrog step and of fluid plus
/// solid across an Euler step, and the number of Euler steps.
pub fn verlet_momentum_exchange(rows: &[Vec<f64>]) -> (f64, f64, usize) {
    assert!(rows.windows(2).all(|w| w[1][1] == w[0][1] + 1.0), "a row at every fluid step");
    let p0 = rows[0][6];
    let leapfrog = |k: usize| 0.5 * (rows[k][2] + rows[k - 1][2]) + rows[k][4];
    let (mut lf, mut eu, mut euler_steps) = (0.0f64, 0.0f64, 0);
    for k in 2..rows.len() {
        if rows[k][1] as u64 % 40 == 0 {
            eu = eu.max((rows[k][6] - rows[k - 1][6]).abs() / p0);
            euler_steps += 1;
        } else {
            lf = lf.max((leapfrog(k) - leapfrog(k - 1)).abs() / p0);
        }
    }
    (lf, eu, euler_steps)
}

/// The GPU adapter of the GPU tests, opened once per test binary. In CI a
/// missing adapter fails the test; elsewhere `LPMSPH_SKIP_GPU=1` skips it
/// (`None`).
pub fn gpu() -> Option<std::sync::Arc<lpmsph::backend::gpu::GpuContext>> {
    use lpmsph::backend::gpu::GpuContext;
    use std::sync::{Arc, OnceLock};
    static CTX: OnceLock<Result<Arc<GpuContext>, String>> = OnceLock::new();
    let c = CTX.get_or_init(|| lpmsph::backend::gpu::context::open().map(Arc::new));
    match c {
        Ok(c) => Some(c.clone()),
        Err(e) if std::env::var_os("CI").is_some() => panic!("CI: no GPU adapter for the GPU tests: {e}"),
        Err(e) if std::env::var_os("LPMSPH_SKIP_GPU").is_some() => {
            eprintln!("LPMSPH_SKIP_GPU set and no GPU: {e}");
            None
        }
        Err(e) => panic!("no GPU adapter for the GPU tests: {e} (install mesa-vulkan-drivers, or set LPMSPH_SKIP_GPU=1)"),
    }
}

/// Deterministic pseudo-random numbers in [-1, 1).
pub struct Lcg(pub u64);

impl Lcg {
    /// The next number.
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// A Taylor-Green vortex in a doubly periodic square of side `l` [m],
/// `n` x `n` fluid particles on the lattice ((i + 1/2) dp), no walls:
/// u = U sin(kx) cos(kz), w = -U cos(kx) sin(kz) with k = 2 pi / l, plus a
/// uniform `drift` (so the particles cross the period's ends), the density
/// of the vortex's pressure rho0 U^2 / 4 (cos 2kx + cos 2kz) by the Tait
/// equation, mass rho0 dp^2, laminar viscosity `nu`, c0 = 10 U (10 |drift|
/// when U = 0),
/// Molteni diffusion 0.1, Wendland h = 1.5 dp, CFL 0.2, symplectic.
/// Returns the settings, kinds, positions, densities, masses, velocities.
#[allow(clippy::type_complexity)]
pub fn taylor_green(
    n: usize,
    l: f64,
    u: f64,
    nu: f64,
    drift: [f64; 2],
) -> (
    lpmsph::backend::cpu_fluid::FluidSettings,
    Vec<lpmsph::backend::cpu_fluid::FluidKind>,
    Vec<[f64; 2]>,
    Vec<f64>,
    Vec<f64>,
    Vec<[f64; 2]>,
) {
    use lpmsph::backend::cpu_fluid::{FluidKind, FluidSettings, Integrator};
    use lpmsph::stages::sph::{DensityDiffusion, Kernel, KernelKind, Periodic, SphConstants, Tait, Viscosity};
    let dp = l / n as f64;
    let h = 1.5 * dp;
    // The flow relative to the drift sets the Mach number (Galilean invariance).
    let c0 = 10.0 * if u > 0.0 { u } else { drift[0].hypot(drift[1]) };
    let eos = Tait::new(1000.0, 7.0, c0);
    let set = FluidSettings {
        sph: SphConstants {
            kernel: Kernel::new(KernelKind::Wendland, h, dp),
            eos,
            viscosity: Viscosity::LaminarSps(nu),
            visco_bound_factor: 1.0,
            diffusion: DensityDiffusion::Molteni(0.1),
            g: 0.0,
        },
        gravity: [0.0, 0.0],
        cfl: 0.2,
        dp,
        domain: ([0.0, 0.0], [l, l]),
        rho_limits: (700.0, 1300.0),
        dt_min: 1e-3 * h / c0,
        dt_fixed: None,
        integrator: Integrator::Symplectic,
        euler_when_dt_changes: false,
        shifting: None,
        damping: Default::default(),
        periodic: Periodic {
            origin: [0.0, 0.0],
            length: [l, l],
        },
        mdbc: None,
    };
    let k = 2.0 * std::f64::consts::PI / l;
    let density = |p: f64| 1000.0 * (1.0 + p / eos.b).powf(1.0 / 7.0);
    let (mut pos, mut rho, mut vel) = (Vec::new(), Vec::new(), Vec::new());
    for iz in 0..n {
        for ix in 0..n {
            let (x, z) = ((ix as f64 + 0.5) * dp, (iz as f64 + 0.5) * dp);
            pos.push([x, z]);
            vel.push([
                drift[0] + u * (k * x).sin() * (k * z).cos(),
                drift[1] - u * (k * x).cos() * (k * z).sin(),
            ]);
            let p = 1000.0 * u * u / 4.0 * ((2.0 * k * x).cos() + (2.0 * k * z).cos());
            rho.push(density(p));
        }
    }
    let m = vec![1000.0 * dp * dp; n * n];
    (set, vec![FluidKind::Fluid; n * n], pos, rho, m, vel)
}
