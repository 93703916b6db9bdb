//! Parity of the GPU fluid (`GpuFluid`, `kernels/sph_*.wgsl`, float32) with
//! the CPU fluid (`CpuFluid`, float64): the cell list (the same ranges and
//! the same order), one interaction (acceleration, density rate, viscous dt
//! term, SPS stresses) for each kernel / viscosity / diffusion choice, and
//! multi-step runs of a small dam break (positions, densities, the dt
//! sequence, exclusions, DtMin collapse, advance to a time).
//!
//! The one-interaction reference is the CPU algorithm of
//! `CpuFluid::forces_of` / `sps_tau` (whose private state the test cannot
//! read) over all pairs in f64, built on the same pair function
//! (`stages::sph::pair`); the multi-step runs compare with `CpuFluid` itself.
//! Inputs are rounded to float32 first, so the differences measured are the
//! kernels' f32 arithmetic.
//!
//! These tests need a GPU adapter; CI installs Mesa's lavapipe. In CI (`CI`
//! set) a missing adapter is a failure; elsewhere too unless
//! LPMSPH_SKIP_GPU=1, which skips them.

mod common;
use common::{gpu, rel_err, Lcg};
use lpmsph::backend::cpu_fluid::{CpuFluid, Exclusion, FluidKind, FluidSettings, Integrator};
use lpmsph::backend::fluid::{FluidBackend, FluidState};
use lpmsph::backend::gpu::fluid::{SPS_CI, SPS_CS};
use lpmsph::backend::gpu::{GpuContext, GpuFluid};
use lpmsph::model::walls::counting_sort;
use lpmsph::stages::sph::{pair, DensityDiffusion, Kernel, KernelKind, Side, SphConstants, Tait, Viscosity};
use std::sync::Arc;

fn f32r(x: f64) -> f64 {
    x as f32 as f64
}

#[derive(Clone)]
struct Scene {
    set: FluidSettings,
    kind: Vec<FluidKind>,
    pos: Vec<[f64; 2]>,
    rho: Vec<f64>,
    mass: Vec<f64>,
}

/// A dam break in a box: a water column `col` (x, z) [m] at the left of a
/// tank of width 0.3 m, 3 layers of DBC walls (bottom, left, right), spacing
/// dp, domain from the origin, h = 1.5 dp, c0 = 20 sqrt(g H); hydrostatic
/// densities; inputs rounded to f32.
fn dam_break(dp: f64, col: (f64, f64), kernel: KernelKind, viscosity: Viscosity, diffusion: DensityDiffusion) -> Scene {
    let g = 9.81;
    let h = 1.5 * dp;
    let c0 = 20.0 * (g * col.1).sqrt();
    let eos = Tait::new(1000.0, 7.0, c0);
    let width = 0.3;
    let set = FluidSettings {
        sph: SphConstants {
            kernel: Kernel::new(kernel, h, dp),
            eos,
            viscosity,
            visco_bound_factor: 1.0,
            diffusion,
            g,
        },
        gravity: [0.0, -g],
        cfl: 0.2,
        dp,
        domain: ([0.0, 0.0], [width + 6.0 * dp, 1.5 * col.1 + 3.0 * dp]),
        rho_limits: (700.0, 1300.0),
        dt_min: 1e-3 * h / c0,
        dt_fixed: None,
        integrator: Integrator::Symplectic,
        euler_when_dt_changes: false,
        shifting: None,
        damping: Default::default(),
        periodic: Default::default(),
        mdbc: None,
    };
    let (mut kind, mut pos) = (Vec::new(), Vec::new());
    let wall0 = 3.0 * dp; // inner face of the left and bottom walls
    let (nf_x, nf_z) = ((col.0 / dp).round() as usize, (col.1 / dp).round() as usize);
    for iz in 0..nf_z {
        for ix in 0..nf_x {
            kind.push(FluidKind::Fluid);
            pos.push([wall0 + (ix as f64 + 0.5) * dp, wall0 + (iz as f64 + 0.5) * dp]);
        }
    }
    let nw_x = ((width + 6.0 * dp) / dp).round() as usize;
    let nw_z = ((1.2 * col.1 + 3.0 * dp) / dp).round() as usize;
    for l in 0..3 {
        for ix in 0..nw_x {
            kind.push(FluidKind::Bound);
            pos.push([(ix as f64 + 0.5) * dp, (l as f64 + 0.5) * dp]);
        }
        for iz in 3..nw_z {
            for x in [(l as f64 + 0.5) * dp, (nw_x - 1 - l) as f64 * dp + 0.5 * dp] {
                kind.push(FluidKind::Bound);
                pos.push([x, (iz as f64 + 0.5) * dp]);
            }
        }
    }
    let top = wall0 + col.1;
    let rho = pos
        .iter()
        .map(|p| f32r(eos.hydrostatic_density((top - p[1]).max(0.0), g) - 1000.0) + 1000.0)
        .collect();
    let pos = pos.iter().map(|p| [f32r(p[0]), f32r(p[1])]).collect();
    let mass = vec![f32r(1000.0 * dp * dp); kind.len()];
    Scene { set, kind, pos, rho, mass }
}

/// The same scene with jittered positions, random velocities and density
/// perturbations (all terms of the pair physics active), as f32 values.
fn shaken(mut s: Scene, seed: u64) -> (Scene, Vec<[f64; 2]>) {
    let mut r = Lcg(seed);
    let dp = s.set.dp;
    let mut vel = vec![[0.0; 2]; s.pos.len()];
    for i in 0..s.pos.len() {
        if s.kind[i] == FluidKind::Fluid {
            s.pos[i] = [f32r(s.pos[i][0] + 0.2 * dp * r.next()), f32r(s.pos[i][1] + 0.2 * dp * r.next())];
            vel[i] = [f32r(0.5 * r.next()), f32r(0.5 * r.next())];
        }
        s.rho[i] = f32r(s.rho[i] - 1000.0 + 0.5 * r.next()) + 1000.0;
    }
    (s, vel)
}

/// CPU reference of one interaction over all pairs, f64: (acc, drho,
/// visc_dt) and the SPS tau / rho of every particle (the algorithm of
/// CpuFluid::forces_of and sps_tau).
#[allow(clippy::type_complexity)]
fn cpu_interaction(s: &Scene, vel: &[[f64; 2]], sps_term: bool) -> (Vec<[f64; 4]>, Vec<[f64; 3]>) {
    let c = &s.set.sph;
    let n = s.pos.len();
    let side = |i: usize| Side::new(s.pos[i], vel[i], s.rho[i], c.eos.pressure(s.rho[i]), s.mass[i]);
    let fluid = |i: usize| s.kind[i] == FluidKind::Fluid;
    let sps = matches!(c.viscosity, Viscosity::LaminarSps(_));
    let tau: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            if !sps || !fluid(i) {
                return [0.0; 3];
            }
            let mut g = [[0.0f64; 2]; 2];
            for j in 0..n {
                let d = [s.pos[i][0] - s.pos[j][0], s.pos[i][1] - s.pos[j][1]];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if j == i || r >= c.kernel.support() || r == 0.0 {
                    continue;
                }
                let f = c.kernel.f(r);
                let vj = s.mass[j] / s.rho[j];
                let dv = [vel[i][0] - vel[j][0], vel[i][1] - vel[j][1]];
                for a in 0..2 {
                    for b in 0..2 {
                        g[a][b] -= vj * dv[a] * f * d[b];
                    }
                }
            }
            let delta = s.set.dp;
            let (sxx, szz, sxz) = (g[0][0], g[1][1], 0.5 * (g[0][1] + g[1][0]));
            let s_mod = (2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)).sqrt();
            let nu_t = (SPS_CS * delta).powi(2) * s_mod;
            let iso = 2.0 / 3.0 * (nu_t * (sxx + szz) + SPS_CI * delta * delta * s_mod * s_mod);
            [2.0 * nu_t * sxx - iso, 2.0 * nu_t * szz - iso, 2.0 * nu_t * sxz]
        })
        .collect();
    let out = (0..n)
        .map(|i| {
            let si = side(i);
            let (mut a, mut drho, mut vdt) = ([0.0f64; 2], 0.0f64, 0.0f64);
            for j in 0..n {
                if j == i || (!fluid(i) && !fluid(j)) {
                    continue;
                }
                let sj = side(j);
                let Some(t) = pair(c, &si, &sj, fluid(i), fluid(j)) else { continue };
                drho += t.drho;
                if !fluid(i) {
                    continue;
                }
                a[0] += t.acc[0];
                a[1] += t.acc[1];
                vdt = vdt.max(t.visc_dt);
                if sps && sps_term {
                    let d = [si.pos[0] - sj.pos[0], si.pos[1] - sj.pos[1]];
                    let f = c.kernel.f((d[0] * d[0] + d[1] * d[1]).sqrt());
                    let (ti, tj) = (tau[i], tau[j]);
                    let q = |k: usize| ti[k] / si.rho + tj[k] / sj.rho;
                    a[0] += sj.mass * (q(0) * d[0] + q(2) * d[1]) * f;
                    a[1] += sj.mass * (q(2) * d[0] + q(1) * d[1]) * f;
                }
            }
            if fluid(i) {
                [a[0] + s.set.gravity[0], a[1] + s.set.gravity[1], drho, vdt]
            } else {
                [0.0, 0.0, drho, 0.0]
            }
        })
        .collect();
    (out, tau)
}

/// A GPU fluid at a scene's state (at rest).
fn cpu_fluid(s: &Scene) -> CpuFluid {
    CpuFluid::new(s.set, s.kind.clone(), s.pos.clone(), s.rho.clone(), s.mass.clone())
}

/// The dam break at Dp = 0.01 m (Wendland, artificial viscosity 0.05,
/// Fourtakas 0.1) with DualSPHysics' Verlet step (VerletSteps 40).
fn verlet_dam_break() -> Scene {
    let mut s = dam_break(
        0.01,
        (0.12, 0.24),
        KernelKind::Wendland,
        Viscosity::Artificial(0.05),
        DensityDiffusion::Fourtakas(0.1),
    );
    s.set.integrator = Integrator::Verlet { steps: 40 };
    s
}

fn gpu_fluid(ctx: Arc<GpuContext>, s: &Scene) -> GpuFluid {
    GpuFluid::new(ctx, s.set, s.kind.clone(), s.pos.clone(), s.rho.clone(), s.mass.clone()).expect("GPU fluid builds")
}

/// The CPU's cell list (CpuFluid's Cells::build): cells of size 2h from the
/// domain origin, counting sort of the particles in the grid.
fn cpu_cells(s: &Scene) -> (Vec<u32>, Vec<u32>) {
    let size = s.set.sph.kernel.support();
    let (lo, hi) = s.set.domain;
    let n = [0, 1].map(|d| (((hi[d] - lo[d]) / size).floor() as usize + 1).max(1));
    let cell: Vec<u32> = s
        .pos
        .iter()
        .map(|p| {
            let x = ((p[0] - lo[0]) / size).floor();
            let z = ((p[1] - lo[1]) / size).floor();
            if x >= 0.0 && z >= 0.0 && (x as usize) < n[0] && (z as usize) < n[1] {
                (x as usize + z as usize * n[0]) as u32
            } else {
                u32::MAX
            }
        })
        .collect();
    let (mut start, mut order) = (Vec::new(), Vec::new());
    counting_sort(&cell, n[0] * n[1], &mut start, &mut order);
    (start, order)
}

/// One interaction on both backends for a configuration; prints and checks
/// the errors against `tol` (acceleration, density rate, visc dt, SPS tau).
///
/// `mutant` changes the CPU reference in the term that sets this
/// configuration apart (diffusion model, viscosity, SPS term); the test
/// asserts that the mutant is at least 30 tolerances away in `mutant_k`
/// (components), so the tolerance can see that term.
#[allow(clippy::too_many_arguments)]
fn one_interaction(
    name: &str,
    kernel: KernelKind,
    viscosity: Viscosity,
    diffusion: DensityDiffusion,
    at_rest: bool,
    mutant: impl Fn(&mut Scene) -> bool,
    mutant_k: &[usize],
    tol: [f64; 4],
) {
    let Some(ctx) = gpu() else { return };
    let base = dam_break(0.01, (0.12, 0.24), kernel, viscosity, diffusion);
    let (s, vel) = if at_rest {
        let n = base.pos.len();
        (base, vec![[0.0; 2]; n])
    } else {
        shaken(base, 7)
    };
    let mut g = gpu_fluid(ctx, &s);
    g.set_velocities(&vel).unwrap();
    let got = g.interaction_terms().unwrap();
    let (want, tau) = cpu_interaction(&s, &vel, true);
    let mut m = s.clone();
    let sps_term = mutant(&mut m);
    let (other, _) = cpu_interaction(&m, &vel, sps_term);
    let (em, _) = rel_err(&other, &want, mutant_k, |_| true);
    let tk = if mutant_k.contains(&2) { tol[1] } else { tol[0] };
    assert!(
        em > 30.0 * tk,
        "{name}: the mutant differs by {em:.2e} only: the test cannot see the term"
    );
    let fluid = |i: usize| s.kind[i] == FluidKind::Fluid;
    let (ea, sa) = rel_err(&got, &want, &[0, 1], fluid);
    let (ed, sd) = rel_err(&got, &want, &[2], |_| true);
    let (ev, sv) = rel_err(&got, &want, &[3], fluid);
    let gt: Vec<[f64; 4]> = g.sps_tau().iter().map(|t| [t[0], t[1], t[2], 0.0]).collect();
    let wt: Vec<[f64; 4]> = tau.iter().map(|t| [t[0], t[1], t[2], 0.0]).collect();
    let (et, st) = if matches!(viscosity, Viscosity::LaminarSps(_)) {
        rel_err(&gt, &wt, &[0, 1, 2], fluid)
    } else {
        (0.0, 0.0)
    };
    println!(
        "{name}: {} particles; GPU vs CPU relative to the largest value: acc {ea:.2e} (of {sa:.3e} m/s^2), drho {ed:.2e} (of {sd:.3e}), visc_dt {ev:.2e} (of {sv:.3e} m/s), SPS tau {et:.2e} (of {st:.3e}); mutant {em:.2e}",
        s.pos.len()
    );
    // Meaningful scales: forces and density rates are far from zero.
    assert!(sa > 5.0 && sd > 0.0, "{name}: the scene exercises every term");
    assert!(ea < tol[0], "{name}: acceleration differs by {ea:.2e} > {:.0e}", tol[0]);
    assert!(ed < tol[1], "{name}: density rate differs by {ed:.2e} > {:.0e}", tol[1]);
    assert!(
        ev < tol[2] || (at_rest && sv == 0.0),
        "{name}: visc_dt differs by {ev:.2e} > {:.0e}",
        tol[2]
    );
    if matches!(viscosity, Viscosity::LaminarSps(_)) {
        assert!(st > 0.0, "{name}: SPS stresses are not zero");
        assert!(et < tol[3], "{name}: SPS tau differs by {et:.2e} > {:.0e}", tol[3]);
    }
    // The same cell list: identical ranges and, within a cell, the CPU's order.
    let (gs, go) = g.cell_list();
    let (cs, co) = cpu_cells(&s);
    assert_eq!(gs, cs, "{name}: cell ranges");
    assert_eq!(go, co, "{name}: particles by cell");
}

/// Relative tolerances of one interaction (acc, drho, visc_dt, tau), of the
/// largest value over the particles: the kernels' f32 rounding measured on
/// lavapipe is 1.5e-7 to 4e-7 (docs/gpu.md).
const TOL: [f64; 4] = [2e-6, 2e-6, 1e-6, 2e-6];

#[test]
fn interaction_wendland_artificial_molteni() {
    one_interaction(
        "wendland+artificial+molteni",
        KernelKind::Wendland,
        Viscosity::Artificial(0.05),
        DensityDiffusion::Molteni(0.1),
        false,
        |m| {
            m.set.sph.diffusion = DensityDiffusion::None;
            true
        },
        &[2],
        TOL,
    );
}

#[test]
fn interaction_cubic_artificial() {
    one_interaction(
        "cubic+artificial",
        KernelKind::Cubic,
        Viscosity::Artificial(0.05),
        DensityDiffusion::None,
        false,
        |m| {
            m.set.sph.viscosity = Viscosity::Artificial(0.0);
            true
        },
        &[0, 1],
        TOL,
    );
}

#[test]
fn interaction_wendland_artificial_fourtakas() {
    one_interaction(
        "wendland+artificial+fourtakas",
        KernelKind::Wendland,
        Viscosity::Artificial(0.02),
        DensityDiffusion::Fourtakas(0.1),
        false,
        |m| {
            m.set.sph.diffusion = DensityDiffusion::Molteni(0.1);
            true
        },
        &[2],
        TOL,
    );
}

/// Still water: the density rate is Fourtakas' diffusion alone, whose
/// hydrostatic correction cancels Molteni's hydrostatic gradient (the rate
/// left, 0.6 kg/m^3/s, is 1/70 of Molteni's; the f32 cancellation error,
/// 1e-5 of it, is 1.4e-7 of the uncorrected term).
#[test]
fn interaction_fourtakas_at_rest() {
    one_interaction(
        "fourtakas at rest",
        KernelKind::Wendland,
        Viscosity::Artificial(0.02),
        DensityDiffusion::Fourtakas(0.1),
        true,
        |m| {
            m.set.sph.diffusion = DensityDiffusion::Molteni(0.1);
            true
        },
        &[2],
        [TOL[0], 3e-5, TOL[2], TOL[3]],
    );
}

#[test]
fn interaction_laminar_sps() {
    one_interaction(
        "wendland+laminar+sps+fourtakas",
        KernelKind::Wendland,
        Viscosity::LaminarSps(1e-4),
        DensityDiffusion::Fourtakas(0.1),
        false,
        |_| false,
        &[0, 1],
        TOL,
    );
}

/// Laminar viscosity without SPS (DualSPHysics 5.4's ViscoTreatment 3):
/// the laminar pair term, no SPS stage; the mutant (artificial viscosity
/// instead) is far outside the tolerance, so the test sees the term.
#[test]
fn interaction_laminar_without_sps() {
    one_interaction(
        "wendland+laminar+fourtakas",
        KernelKind::Wendland,
        Viscosity::Laminar(1e-2),
        DensityDiffusion::Fourtakas(0.1),
        false,
        |m| {
            m.set.sph.viscosity = Viscosity::Artificial(0.0);
            false
        },
        &[0, 1],
        TOL,
    );
}

/// Largest position difference (in dp) and relative density difference
/// over the particles active on both, and whether the exclusions agree.
fn compare_states(s: &Scene, c: &FluidState, g: &FluidState) -> (f64, f64) {
    let (mut ep, mut er) = (0.0f64, 0.0f64);
    for i in 0..s.pos.len() {
        assert_eq!(
            c.excluded[i].map(|e| e.0),
            g.excluded[i].map(|e| e.0),
            "particle {i}: exclusion cpu {:?} gpu {:?}",
            c.excluded[i],
            g.excluded[i]
        );
        if let (Some(a), Some(b)) = (c.excluded[i], g.excluded[i]) {
            assert!(
                (a.1 - b.1).abs() <= 1e-6 * a.1.abs(),
                "particle {i}: excluded at {} vs {}",
                a.1,
                b.1
            );
        }
        if c.excluded[i].is_some() {
            continue;
        }
        let d = ((c.pos[i][0] - g.pos[i][0]).powi(2) + (c.pos[i][1] - g.pos[i][1]).powi(2)).sqrt();
        ep = ep.max(d / s.set.dp);
        er = er.max((c.rho[i] - g.rho[i]).abs() / c.rho[i]);
    }
    (ep, er)
}

/// Steps a scene on both backends, step by step, and compares the dt
/// sequence, then the states.
fn multi_step(name: &str, s: Scene, steps: usize, tol_pos_dp: f64, tol_rho: f64, tol_dt: f64) {
    let Some(ctx) = gpu() else { return };
    let mut c = cpu_fluid(&s);
    let mut g = gpu_fluid(ctx, &s);
    let mut edt = 0.0f64;
    for k in 0..steps {
        let dc = c.step().unwrap();
        let dg = g.step().unwrap();
        edt = edt.max((dg / dc - 1.0).abs());
        assert!((dg / dc - 1.0).abs() < tol_dt, "{name}: dt of step {k}: gpu {dg:e} cpu {dc:e}");
    }
    assert_eq!(g.steps(), c.steps);
    assert!((g.time() / c.time - 1.0).abs() < tol_dt, "{name}: time {} vs {}", g.time(), c.time);
    let (cs, gs) = (FluidState::of_cpu(&c), g.read_state());
    let (ep, er) = compare_states(&s, &cs, &gs);
    assert_eq!(g.excluded_counts(), c.excluded_counts(), "{name}: exclusion counts");
    let (ke_c, ke_g) = (c.kinetic_energy(), g.kinetic_energy());
    let (mc, mg) = (c.momentum(), g.momentum());
    println!(
        "{name}: {} particles, {steps} steps to t = {:.4e} s: dt {edt:.2e} relative, positions {ep:.2e} dp, densities {er:.2e} relative, kinetic energy {ke_c:.5e} / {ke_g:.5e} J, momentum z {:.5e} / {:.5e}, excluded {:?}",
        s.pos.len(),
        c.time,
        mc[1],
        mg[1],
        c.excluded_counts()
    );
    assert!(ep < tol_pos_dp, "{name}: positions differ by {ep:.2e} dp > {tol_pos_dp:e}");
    assert!(er < tol_rho, "{name}: densities differ by {er:.2e} > {tol_rho:e}");
    assert!((ke_g / ke_c - 1.0).abs() < 1e-3, "{name}: kinetic energy {ke_g} vs {ke_c}");
    assert!(ke_c > 0.0 && c.steps == steps as u64);
}

/// The dam break with two extra fluid particles: one outside the domain
/// (excluded by domain after the first step) and one at a density beyond
/// RhopOutMax (excluded by density).
fn dam_break_with_strays(kernel: KernelKind, viscosity: Viscosity, diffusion: DensityDiffusion) -> Scene {
    let mut s = dam_break(0.01, (0.12, 0.24), kernel, viscosity, diffusion);
    let hi = s.set.domain.1;
    s.kind.push(FluidKind::Fluid);
    s.pos.push([f32r(hi[0] + 0.05), f32r(0.5 * hi[1])]);
    s.rho.push(1000.0);
    s.mass.push(s.mass[0]);
    s.kind.push(FluidKind::Fluid);
    s.pos.push([f32r(0.6 * hi[0]), f32r(0.9 * hi[1])]);
    s.rho.push(1400.0);
    s.mass.push(s.mass[0]);
    s
}

#[test]
fn fifty_steps_of_a_dam_break_wendland_fourtakas() {
    let s = dam_break_with_strays(KernelKind::Wendland, Viscosity::Artificial(0.05), DensityDiffusion::Fourtakas(0.1));
    multi_step("dam break wendland+artificial+fourtakas", s, 50, 1e-4, 1e-7, 1e-6);
}

#[test]
fn fifty_steps_of_a_dam_break_cubic_laminar_sps_molteni() {
    let s = dam_break_with_strays(KernelKind::Cubic, Viscosity::LaminarSps(1e-4), DensityDiffusion::Molteni(0.1));
    multi_step("dam break cubic+laminar+sps+molteni", s, 50, 1e-4, 1e-7, 1e-6);
}

/// DualSPHysics' Verlet step (`sph_verlet.wgsl` against
/// `CpuFluid::verlet_step`) with an Euler step every 7, so 50 steps hold
/// 7 of them; the tolerance sees the integrator: Euler at every step moves
/// the particles more than 30 tolerances away from it on the CPU.
#[test]
fn fifty_verlet_steps_of_a_dam_break_with_euler_steps() {
    let mut s = dam_break_with_strays(KernelKind::Wendland, Viscosity::Artificial(0.05), DensityDiffusion::Fourtakas(0.1));
    s.set.integrator = Integrator::Verlet { steps: 7 };
    let steps_of = |s: &Scene, n: usize| {
        let mut c = cpu_fluid(s);
        for _ in 0..n {
            c.step().unwrap();
        }
        FluidState::of_cpu(&c)
    };
    let mut euler = s.clone();
    euler.set.integrator = Integrator::Verlet { steps: 1 };
    let (ep, _) = compare_states(&s, &steps_of(&s, 50), &steps_of(&euler, 50));
    println!("Verlet against Euler at every step, 50 steps: positions {ep:.2e} dp apart");
    assert!(ep > 30.0 * 1e-4, "Euler steps only {ep:.2e} dp from Verlet");
    multi_step("dam break verlet (Euler every 7)", s, 50, 1e-4, 1e-7, 1e-6);
}

/// A Verlet run continued on the GPU from a CPU state with its velocities
/// and densities one step back (a restart) follows the CPU run; the GPU's
/// state read back holds them too.
#[test]
fn verlet_state_one_step_back_carries_through_a_restore() {
    let Some(ctx) = gpu() else { return };
    let s = verlet_dam_break();
    let mut c = cpu_fluid(&s);
    for _ in 0..30 {
        c.step().unwrap();
    }
    let st = FluidState::of_cpu(&c);
    assert!(st.previous.is_some(), "a Verlet state keeps the step before");
    let mut g = gpu_fluid(ctx, &s);
    g.restore(&st, (c.time, c.steps, c.last_dt)).unwrap();
    for k in 0..20 {
        let (dc, dg) = (c.step().unwrap(), g.step().unwrap());
        assert!((dg / dc - 1.0).abs() < 1e-6, "dt of step {}: gpu {dg:e} cpu {dc:e}", 31 + k);
    }
    let (cs, gs) = (FluidState::of_cpu(&c), g.read_state());
    let (ep, er) = compare_states(&s, &cs, &gs);
    let (pc, pg) = (cs.previous.as_ref().unwrap(), gs.previous.as_ref().expect("read back"));
    let dv = (0..pc.vel.len())
        .map(|i| (pc.vel[i][0] - pg.vel[i][0]).abs().max((pc.vel[i][1] - pg.vel[i][1]).abs()))
        .fold(0.0, f64::max);
    let vmax = pc.vel.iter().map(|v| v[0].abs().max(v[1].abs())).fold(0.0, f64::max);
    println!(
        "Verlet restored on the GPU, 20 steps: positions {ep:.2e} dp, densities {er:.2e}, velocities one step back {:.2e} of the largest",
        dv / vmax
    );
    assert!(ep < 1e-4 && er < 1e-7, "positions {ep:e} dp, densities {er:e}");
    assert!(dv < 1e-4 * vmax, "velocities one step back differ by {dv} (largest {vmax})");
}

#[test]
fn advance_takes_the_cpu_loop_steps_and_queues_them() {
    let Some(ctx) = gpu() else { return };
    let s = dam_break(
        0.01,
        (0.12, 0.24),
        KernelKind::Wendland,
        Viscosity::Artificial(0.05),
        DensityDiffusion::Fourtakas(0.1),
    );
    let mut c = cpu_fluid(&s);
    let mut g = gpu_fluid(ctx, &s);
    let mut targets = Vec::new();
    for t in [2e-3, 2.5e-3, 5e-3, 1e-2] {
        let kc = FluidBackend::advance(&mut c, t, u64::MAX).unwrap();
        let kg = g.advance(t, u64::MAX).unwrap();
        targets.push((t, kc, kg, c.time, g.time()));
        assert_eq!(kg, kc, "steps to t = {t}");
        assert!(g.time() >= t && (g.time() / c.time - 1.0).abs() < 1e-4);
    }
    // max_steps stops early; the next call goes on.
    assert_eq!(g.advance(1.0, 3).unwrap(), 3);
    assert_eq!(FluidBackend::advance(&mut c, 1.0, 3).unwrap(), 3);
    let (ep, er) = compare_states(&s, &FluidState::of_cpu(&c), &g.read_state());
    println!(
        "advance: (target, cpu steps, gpu steps, cpu t, gpu t) {targets:?}; after {} steps positions {ep:.2e} dp, densities {er:.2e}",
        c.steps
    );
    assert!(ep < 1e-3 && er < 1e-5);
    assert_eq!(g.steps(), c.steps);
}

#[test]
fn dt_collapse_is_reported_and_leaves_the_state() {
    let Some(ctx) = gpu() else { return };
    let mut s = dam_break(
        0.01,
        (0.06, 0.12),
        KernelKind::Wendland,
        Viscosity::Artificial(0.05),
        DensityDiffusion::None,
    );
    s.set.dt_min = 1.0;
    let mut c = cpu_fluid(&s);
    let mut g = gpu_fluid(ctx, &s);
    let ec = c.step().unwrap_err();
    let eg = g.step().unwrap_err();
    println!("cpu: {ec}\ngpu: {eg}");
    assert!(eg.contains("below DtMin") && ec.contains("below DtMin"));
    assert_eq!(g.steps(), 0);
    assert!(g.advance(1.0, 10).is_err(), "a collapsed fluid stays collapsed");
    let st = g.read_state();
    assert_eq!(st.pos, s.pos, "the state is left as it was");
    assert!(st.excluded.iter().all(|e| e.is_none()));
    let _ = Exclusion::Density;
}

/// Verlet with `euler_when_dt_changes` (coupled runs): 60 steps whose dt is
/// chosen as the coupling's fitted steps are, 0.9 of the variable dt in runs
/// of 5 then 0.6 of it, so the dt changes every 5 steps. GPU and CPU take
/// the same Euler steps where it changes: positions within 1e-4 dp and
/// densities 1e-7, and the tolerance sees the rule: the same steps on the
/// CPU without it end more than 10 tolerances away. Measured on lavapipe:
/// 2.1e-5 dp and 2.9e-8; without the rule 1.6e-3 dp.
#[test]
fn verlet_steps_whose_dt_changes_are_euler_steps_on_both_backends() {
    let Some(ctx) = gpu() else { return };
    let mut s = verlet_dam_break();
    s.set.euler_when_dt_changes = true;
    let factor = |k: usize| if (k / 5) % 2 == 0 { 0.9 } else { 0.6 };
    // The dt of each step fixed once (from the CPU run), so that both
    // backends and the run without the rule take the same steps.
    let mut c = cpu_fluid(&s);
    let mut dts = Vec::new();
    for k in 0..60 {
        dts.push(c.step_with(|d| factor(k) * d).unwrap());
    }
    let mut g = gpu_fluid(ctx, &s);
    for (k, &dt) in dts.iter().enumerate() {
        let dg = g.step_with(|d| dt.min(d)).unwrap();
        assert!((dg / dt - 1.0).abs() < 1e-6, "step {k}: GPU dt {dg:e}, CPU {dt:e}");
    }
    let (ep, er) = compare_states(&s, &FluidState::of_cpu(&c), &g.read_state());
    let mut plain = s.clone();
    plain.set.euler_when_dt_changes = false;
    let mut p = cpu_fluid(&plain);
    for &dt in &dts {
        p.step_with(|d| dt.min(d)).unwrap();
    }
    let (pp, _) = compare_states(&s, &FluidState::of_cpu(&c), &FluidState::of_cpu(&p));
    println!("Verlet with an Euler step where dt changes, 60 steps (11 changes): GPU against CPU positions {ep:.2e} dp, densities {er:.2e}; without the rule {pp:.2e} dp away");
    assert!(ep < 1e-4 && er < 1e-7, "GPU against CPU: positions {ep:.2e} dp, densities {er:.2e}");
    assert!(pp > 10.0 * 1e-4, "without the rule only {pp:.2e} dp away");
}

/// Particle shifting (`Shifting` 1-3, `kernels/sph_interaction.wgsl` and the
/// updates against `CpuFluid`):
/// - the shifting sums of one interaction of the shaken dam break, in each
///   mode: grad C within 1e-5 of its largest value, div r within 1e-5,
///   the same particles blocked (none in mode 3; those beside any wall in
///   mode 1, beside a fixed wall in mode 2: every wall of this scene is
///   fixed, so modes 1 and 2 agree here);
/// - 60 symplectic and 60 Verlet steps of the shaken dam break (random
///   velocities of 0.5 m/s) with full shifting (`ShiftTFS` 1.5): positions
///   within 1e-4 dp, the tolerance of the runs from rest, which the shift
///   itself exceeds 30 times on the CPU; densities within 3e-7 (1e-7 from
///   rest: the shaken start stirs the density field).
/// The dam break at Dp = 0.01 m (Wendland, artificial viscosity 0.05,
/// Fourtakas 0.1) shaken with `seed` ([`shaken`]): the scene of the
/// shifting and damping parity tests.
fn shaken_dam_break(seed: u64) -> (Scene, Vec<[f64; 2]>) {
    let base = dam_break(
        0.01,
        (0.12, 0.24),
        KernelKind::Wendland,
        Viscosity::Artificial(0.05),
        DensityDiffusion::Fourtakas(0.1),
    );
    shaken(base, seed)
}

/// `steps` CPU steps of scene `s` from the velocities `vel`.
fn cpu_steps(s: &Scene, vel: &[[f64; 2]], steps: usize) -> CpuFluid {
    let mut c = cpu_fluid(s);
    c.vel = vel.to_vec();
    for _ in 0..steps {
        c.step().unwrap();
    }
    c
}

#[test]
fn shifting_sums_and_steps_match_on_both_backends() {
    use lpmsph::stages::sph::{ShiftMode, Shifting};
    let Some(ctx) = gpu() else { return };
    let (s0, vel) = shaken_dam_break(11);
    let mut blocked_by_mode = Vec::new();
    for mode in [ShiftMode::Full, ShiftMode::NoBound, ShiftMode::NoFixed] {
        let mut s = s0.clone();
        s.set.shifting = Some(Shifting {
            mode,
            coef: -2.0,
            tfs: 1.5,
        });
        let mut c = cpu_fluid(&s);
        c.vel.clone_from(&vel);
        c.interaction_terms();
        let want = c.shift_sums().expect("CPU shifting sums");
        let mut g = gpu_fluid(ctx.clone(), &s);
        g.set_velocities(&vel).unwrap();
        g.interaction_terms().unwrap();
        let got = g.shift_sums().expect("GPU shifting sums");
        let fluid = |i: usize| s.kind[i] == FluidKind::Fluid;
        let scale = (0..s.pos.len())
            .filter(|&i| fluid(i))
            .map(|i| want[i].grad[0].hypot(want[i].grad[1]))
            .fold(0.0, f64::max);
        let (mut eg, mut ed, mut blocked) = (0.0f64, 0.0f64, 0usize);
        for i in (0..s.pos.len()).filter(|&i| fluid(i)) {
            eg = eg.max((got[i].grad[0] - want[i].grad[0]).hypot(got[i].grad[1] - want[i].grad[1]) / scale);
            ed = ed.max((got[i].div - want[i].div).abs());
            assert_eq!(got[i].blocked, want[i].blocked, "{mode:?}: particle {i} blocked");
            blocked += want[i].blocked as usize;
        }
        let fluid_n = (0..s.pos.len()).filter(|&i| fluid(i)).count();
        println!(
            "shifting {mode:?}: {fluid_n} fluid particles, grad C within {eg:.2e} of its largest {scale:.3e} 1/m, div r within {ed:.2e}, {blocked} blocked"
        );
        assert!(scale > 10.0 && eg < 1e-5 && ed < 1e-5, "{mode:?}: grad C {eg:.2e}, div r {ed:.2e}");
        blocked_by_mode.push(blocked);
    }
    assert_eq!(blocked_by_mode[0], 0, "full shifting blocks no particle");
    assert!(
        blocked_by_mode[1] > 50 && blocked_by_mode[1] == blocked_by_mode[2],
        "{blocked_by_mode:?}"
    );

    for integrator in [Integrator::Symplectic, Integrator::Verlet { steps: 40 }] {
        let mut s = s0.clone();
        s.set.integrator = integrator;
        let mut plain = s.clone();
        s.set.shifting = Some(Shifting {
            mode: ShiftMode::Full,
            coef: -2.0,
            tfs: 1.5,
        });
        let steps = 60;
        let run_cpu = |s: &Scene| cpu_steps(s, &vel, steps);
        let c = run_cpu(&s);
        plain.set.shifting = None;
        let (shifted_by, _) = compare_states(&s, &FluidState::of_cpu(&c), &FluidState::of_cpu(&run_cpu(&plain)));
        let mut g = gpu_fluid(ctx.clone(), &s);
        g.set_velocities(&vel).unwrap();
        for k in 0..steps {
            let dg = g.step().unwrap();
            assert!(dg > 0.0, "step {k}");
        }
        let (ep, er) = compare_states(&s, &FluidState::of_cpu(&c), &g.read_state());
        println!("shifting, {integrator:?}: {steps} steps: GPU vs CPU positions {ep:.2e} dp, densities {er:.2e}; the shift moved the CPU particles up to {shifted_by:.2e} dp");
        assert!(
            shifted_by > 30.0 * 1e-4,
            "{integrator:?}: the shift moved the particles {shifted_by:.2e} dp only"
        );
        assert!(ep < 1e-4 && er < 3e-7, "{integrator:?}: positions {ep:.2e} dp, densities {er:.2e}");
    }
}

/// Damping zones (DualSPHysics `<damping>`) on both backends: 60 steps of
/// the shaken dam break with two overlapping zones, one along x over the
/// column's right half and one oblique across its top with a smaller x
/// factor, in both integrators. The GPU follows the CPU (positions,
/// densities, velocities), and the zones take most of the kinetic energy
/// out of the particles they cover against the same run without them
/// (measured: 0.435 of it left with the symplectic step, 0.601 with Verlet).
#[test]
fn damping_zones_match_on_both_backends() {
    use lpmsph::stages::sph::{DampingZone, DampingZones};
    let Some(ctx) = gpu() else { return };
    let (s0, vel) = shaken_dam_break(12);
    let zones = [
        DampingZone::new([0.09, 0.0], [0.13, 0.0], 0.3, 200.0, [1.0, 1.0]).unwrap(),
        DampingZone::new([0.0, 0.15], [0.03, 0.23], 0.05, 100.0, [0.5, 1.0]).unwrap(),
    ];
    let inside = |p: [f64; 2]| zones.iter().any(|z| z.reduction(p, 1e-4).is_some());
    for integrator in [Integrator::Symplectic, Integrator::Verlet { steps: 40 }] {
        let mut s = s0.clone();
        s.set.integrator = integrator;
        let plain = s.clone();
        s.set.damping = DampingZones::new(&zones).unwrap();
        let steps = 60;
        let run_cpu = |s: &Scene| cpu_steps(s, &vel, steps);
        let (c, u) = (run_cpu(&s), run_cpu(&plain));
        // Kinetic energy of the fluid particles that end inside a zone.
        let ke = |f: &CpuFluid| -> f64 {
            (0..f.len())
                .filter(|&i| s.kind[i] == FluidKind::Fluid && f.is_active(i) && inside(f.pos[i]))
                .map(|i| 0.5 * f.mass[i] * (f.vel[i][0].powi(2) + f.vel[i][1].powi(2)))
                .sum()
        };
        let (ke_damped, ke_plain) = (ke(&c), ke(&u));
        let mut g = gpu_fluid(ctx.clone(), &s);
        g.set_velocities(&vel).unwrap();
        for k in 0..steps {
            assert!(g.step().unwrap() > 0.0, "step {k}");
        }
        let (cs, gs) = (FluidState::of_cpu(&c), g.read_state());
        let (ep, er) = compare_states(&s, &cs, &gs);
        let vmax = cs.vel.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
        let ev = (0..s.pos.len())
            .filter(|&i| cs.excluded[i].is_none())
            .map(|i| (cs.vel[i][0] - gs.vel[i][0]).hypot(cs.vel[i][1] - gs.vel[i][1]))
            .fold(0.0, f64::max)
            / vmax;
        let n_in = (0..c.len()).filter(|&i| s.kind[i] == FluidKind::Fluid && inside(c.pos[i])).count();
        println!(
            "damping, {integrator:?}: {steps} steps to t = {:.3e} s, {n_in} fluid particles in the zones: kinetic energy there {ke_damped:.4e} J against {ke_plain:.4e} J undamped ({:.3}); GPU vs CPU positions {ep:.2e} dp, densities {er:.2e}, velocities {ev:.2e} of the largest {vmax:.3} m/s",
            c.time,
            ke_damped / ke_plain
        );
        assert!(n_in > 100, "{integrator:?}: {n_in} particles in the zones");
        // (Verlet's leapfrog damps each of its two interleaved velocity
        // sequences every other step, as DualSPHysics does: about half the
        // rate of the symplectic step's.)
        let keep = if integrator == Integrator::Symplectic { 0.5 } else { 0.7 };
        assert!(
            ke_damped < keep * ke_plain,
            "{integrator:?}: the zones kept {:.3} of the energy",
            ke_damped / ke_plain
        );
        assert!(
            ep < 1e-4 && er < 3e-7 && ev < 1e-4,
            "{integrator:?}: positions {ep:.2e} dp, densities {er:.2e}, velocities {ev:.2e}"
        );
    }
}

/// DualSPHysics' `DtFixed` on both backends: 60 steps of the Verlet dam
/// break at a fixed dt half the CFL step: every step takes it (the GPU its
/// f32 rounding), and the states agree as with the variable step. A fixed
/// dt below DtMin runs (no DtMin check with a fixed step).
#[test]
fn fixed_time_step_is_taken_on_both_backends() {
    let Some(ctx) = gpu() else { return };
    let mut s = verlet_dam_break();
    let mut probe = cpu_fluid(&s);
    let dt_cfl = probe.step().unwrap();
    let fixed = 0.5 * dt_cfl;
    s.set.dt_fixed = Some(fixed);
    s.set.dt_min = 2.0 * fixed;
    let mut c = cpu_fluid(&s);
    let mut g = gpu_fluid(ctx, &s);
    for k in 0..60 {
        let (dc, dg) = (c.step().unwrap(), g.step().unwrap());
        assert_eq!(dc, fixed, "CPU step {k}");
        assert_eq!(dg, fixed as f32 as f64, "GPU step {k}");
    }
    assert!((c.time - 60.0 * fixed).abs() < 1e-15, "CPU time {}", c.time);
    let (ep, er) = compare_states(&s, &FluidState::of_cpu(&c), &g.read_state());
    println!(
        "DtFixed {fixed:.4e} s (half the CFL step {dt_cfl:.4e} s), 60 Verlet steps: GPU vs CPU positions {ep:.2e} dp, densities {er:.2e}"
    );
    assert!(ep < 1e-4 && er < 3e-7, "positions {ep:.2e} dp, densities {er:.2e}");
}

/// Periodic boundaries on both backends (the wrapped cells of sph_cells,
/// the stencil's column across the period's end and the nearest images of
/// sph_interaction and sph_sps, the positions brought back into the period
/// by the step's last update): the Taylor-Green vortex of
/// `tests/periodic.rs` (40 x 40 particles, a box periodic along x and z)
/// carried by a drift (2, 1) m/s, so that particles cross both ends of
/// both periods, 120 steps of each integrator and of the symplectic step
/// with shifting (Full: the sums across the ends). The GPU takes the CPU's dt
/// sequence and follows its positions (nearest image: a particle on a
/// period's end may sit on either side), densities and vortex energy; no
/// particle is excluded and every one is inside the period on both.
#[test]
fn periodic_vortex_crossing_both_ends_matches_on_both_backends() {
    let Some(ctx) = gpu() else { return };
    let (mut set, kind, pos, rho, mass, vel) = common::taylor_green(40, 1.0, 1.0, 0.01, [2.0, 1.0]);
    let pos: Vec<[f64; 2]> = pos.iter().map(|p| [f32r(p[0]), f32r(p[1])]).collect();
    let rho: Vec<f64> = rho.iter().map(|r| f32r(r - 1000.0) + 1000.0).collect();
    let mass: Vec<f64> = mass.iter().map(|&m| f32r(m)).collect();
    let vel: Vec<[f64; 2]> = vel.iter().map(|v| [f32r(v[0]), f32r(v[1])]).collect();
    let period = set.periodic;
    let mut plain: Vec<[f64; 2]> = Vec::new();
    let full = lpmsph::stages::sph::Shifting {
        mode: lpmsph::stages::sph::ShiftMode::Full,
        coef: -2.0,
        tfs: 0.0,
    };
    for (integrator, shifting) in [
        (Integrator::Symplectic, None),
        (Integrator::Verlet { steps: 40 }, None),
        (Integrator::Symplectic, Some(full)),
    ] {
        // The CPU positions of the symplectic run without shifting, against
        // which the shift shows.
        set.integrator = integrator;
        set.shifting = shifting;
        let s = Scene {
            set,
            kind: kind.clone(),
            pos: pos.clone(),
            rho: rho.clone(),
            mass: mass.clone(),
        };
        let mut c = cpu_fluid(&s);
        c.vel.clone_from(&vel);
        let mut g = gpu_fluid(ctx.clone(), &s);
        g.set_velocities(&vel).unwrap();
        let steps = 120;
        let mut edt = 0.0f64;
        for k in 0..steps {
            let (dc, dg) = (c.step().unwrap(), g.step().unwrap());
            edt = edt.max((dg / dc - 1.0).abs());
            assert!(
                (dg / dc - 1.0).abs() < 1e-5,
                "{integrator:?}: dt of step {k}: gpu {dg:e} cpu {dc:e}"
            );
        }
        let (cs, gs) = (FluidState::of_cpu(&c), g.read_state());
        let (mut ep, mut er, mut crossed, mut ep_end) = (0.0f64, 0.0f64, 0usize, 0.0f64);
        for i in 0..s.pos.len() {
            let im = period.image(cs.pos[i], gs.pos[i]);
            let e = (cs.pos[i][0] - im[0]).hypot(cs.pos[i][1] - im[1]) / s.set.dp;
            ep = ep.max(e);
            let near_end = [0, 1].iter().any(|&d| cs.pos[i][d].min(1.0 - cs.pos[i][d]) < 3.0 * s.set.dp);
            if near_end {
                ep_end = ep_end.max(e);
            }
            er = er.max((cs.rho[i] - gs.rho[i]).abs() / cs.rho[i]);
            // Wrapped back: now below where the drift alone would have taken it.
            crossed += (cs.pos[i][0] < s.pos[i][0] || cs.pos[i][1] < s.pos[i][1]) as usize;
            for p in [cs.pos[i], gs.pos[i]] {
                assert!(
                    (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]),
                    "{integrator:?}: particle {i} at {p:?}"
                );
            }
        }
        let (ke_c, ke_g) = (c.kinetic_energy(), g.kinetic_energy());
        let shifted_by = if shifting.is_some() {
            (0..s.pos.len())
                .map(|i| {
                    let im = period.image(cs.pos[i], plain[i]);
                    (cs.pos[i][0] - im[0]).hypot(cs.pos[i][1] - im[1]) / s.set.dp
                })
                .fold(0.0, f64::max)
        } else {
            if plain.is_empty() {
                plain.clone_from(&cs.pos);
            }
            0.0
        };
        println!(
            "periodic vortex, {integrator:?}, shifting {} (moved the CPU particles by up to {shifted_by:.2e} dp): {} particles, {steps} steps to t = {:.4} s, {crossed} wrapped across an end: dt {edt:.2e} relative, positions {ep:.2e} dp ({ep_end:.2e} within 3 dp of an end), densities {er:.2e}, kinetic energy {ke_c:.6e} / {ke_g:.6e} J/m",
            shifting.is_some(),
            s.pos.len(),
            c.time
        );
        assert_eq!(c.excluded_counts(), [0; 3]);
        assert_eq!(g.excluded_counts(), [0; 3]);
        assert!(crossed > 100, "{integrator:?}: only {crossed} particles crossed an end");
        // The vortex's densities lie 0.5 % about rho0: f32 rounding of
        // rho - rho0 over 120 steps. Shifting moves each particle along
        // grad C, which on the near-lattice is mostly rounding: the f32
        // differences grow (as much in the bulk as at the ends).
        let tol = if shifting.is_some() { 3e-4 } else { 1e-4 };
        assert!(
            shifting.is_none() || shifted_by > 30.0 * tol,
            "the shift moved the particles {shifted_by:.2e} dp only"
        );
        assert!(ep < tol && er < 1e-6, "{integrator:?}: positions {ep:.2e} dp, densities {er:.2e}");
        assert!((ke_g / ke_c - 1.0).abs() < 1e-5, "{integrator:?}: kinetic energy {ke_g} vs {ke_c}");
    }
}

/// The ghost-node vectors (x_g - x_b) of the walls of [`dam_break`]: the
/// bottom layers (z < 3 dp) to the floor's boundary z = 3 dp, the side
/// walls to x = 3 dp and to the right wall's inner face, doubled.
fn dam_break_normals(s: &Scene) -> Vec<[f64; 2]> {
    let dp = s.set.dp;
    let right = s.set.domain.1[0] - 3.0 * dp;
    (0..s.pos.len())
        .map(|i| {
            if s.kind[i] != FluidKind::Bound {
                return [0.0; 2];
            }
            let p = s.pos[i];
            if p[1] < 3.0 * dp {
                [0.0, 2.0 * (3.0 * dp - p[1])]
            } else if p[0] < 3.0 * dp {
                [2.0 * (3.0 * dp - p[0]), 0.0]
            } else {
                [2.0 * (right - p[0]), 0.0]
            }
        })
        .collect()
}

/// mDBC (`kernels/sph_mdbc.wgsl` against `CpuFluid::mdbc_correct`) on the
/// shaken dam break, vel=0 and no-slip: after one interaction the walls'
/// densities (and no-slip velocities) and the fluid's forces agree, and
/// the correction changes the walls' densities by far more than the
/// tolerance (against DBC); then 60 steps of both integrators agree as the
/// DBC runs do.
#[test]
fn mdbc_walls_match_on_both_backends() {
    use lpmsph::stages::sph::{Mdbc, SlipMode};
    let Some(ctx) = gpu() else { return };
    let (s0, vel) = shaken_dam_break(21);
    let normals = dam_break_normals(&s0);
    let walls: Vec<usize> = (0..s0.pos.len()).filter(|&i| normals[i] != [0.0; 2]).collect();
    // Both backends at the scene's state with its velocities and normals.
    let both = |s: &Scene| {
        let mut c = cpu_fluid(s);
        c.vel = vel.clone();
        c.set_normals(normals.clone());
        let mut g = gpu_fluid(ctx.clone(), s);
        g.set_velocities(&vel).unwrap();
        g.set_normals(&normals).unwrap();
        (c, g)
    };
    for slip in [SlipMode::Vel0, SlipMode::NoSlip] {
        let mut s = s0.clone();
        s.set.mdbc = Some(Mdbc { slip, threshold: 0.0 });
        let (mut c, mut g) = both(&s);
        let (tc, tg) = (c.interaction_terms(), g.interaction_terms().unwrap());
        let (cs, gs) = (FluidState::of_cpu(&c), g.read_state());
        // The walls' densities against DBC's (the scene's own).
        let moved = walls.iter().map(|&i| (cs.rho[i] - s.rho[i]).abs()).fold(0.0, f64::max);
        let er = walls.iter().map(|&i| (cs.rho[i] - gs.rho[i]).abs() / cs.rho[i]).fold(0.0, f64::max);
        let vmax = walls.iter().map(|&i| cs.vel[i][0].hypot(cs.vel[i][1])).fold(0.0, f64::max);
        let ev = walls
            .iter()
            .map(|&i| (cs.vel[i][0] - gs.vel[i][0]).hypot(cs.vel[i][1] - gs.vel[i][1]))
            .fold(0.0, f64::max);
        let fluid = |i: usize| s.kind[i] == FluidKind::Fluid;
        let (ea, sa) = rel_err(&tg, &tc, &[0, 1], fluid);
        println!(
            "mDBC {slip:?}: {} walls corrected: densities moved up to {moved:.3} kg/m^3 from DBC's, GPU within {er:.2e} relative; wall velocities up to {vmax:.3} m/s, GPU within {ev:.2e} m/s; fluid acc within {ea:.2e} of {sa:.3e} m/s^2",
            walls.len()
        );
        assert!(
            moved > 1e4 * er * 1000.0,
            "{slip:?}: the correction moved the densities by {moved} only"
        );
        assert!(er < 3e-7, "{slip:?}: wall densities differ by {er:.2e}");
        assert!(ea < 2e-6, "{slip:?}: fluid accelerations differ by {ea:.2e}");
        match slip {
            SlipMode::Vel0 => assert_eq!(vmax, 0.0, "vel=0 keeps the walls at rest"),
            SlipMode::NoSlip => assert!(vmax > 0.1 && ev < 1e-5 * vmax, "no-slip velocities {vmax} differ by {ev:.2e}"),
        }
        for integrator in [Integrator::Symplectic, Integrator::Verlet { steps: 40 }] {
            let mut s = s.clone();
            s.set.integrator = integrator;
            let (mut c, mut g) = both(&s);
            let steps = 60;
            for k in 0..steps {
                let (dc, dg) = (c.step().unwrap(), g.step().unwrap());
                assert!(
                    (dg / dc - 1.0).abs() < 1e-5,
                    "{slip:?} {integrator:?}: dt of step {k}: gpu {dg:e} cpu {dc:e}"
                );
            }
            let (cs, gs) = (FluidState::of_cpu(&c), g.read_state());
            let (ep, er) = compare_states(&s, &cs, &gs);
            println!(
                "mDBC {slip:?}, {integrator:?}: {steps} steps to t = {:.3e} s: positions {ep:.2e} dp, densities {er:.2e}",
                c.time
            );
            assert!(
                ep < 1e-4 && er < 3e-7,
                "{slip:?} {integrator:?}: positions {ep:.2e} dp, densities {er:.2e}"
            );
        }
    }
}
