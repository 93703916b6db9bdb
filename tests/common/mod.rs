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
