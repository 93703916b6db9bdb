//! Periodic boundaries (DualSPHysics `XPeriodicIncZ` / `ZPeriodicIncX`) on
//! the CPU fluid: a Taylor-Green vortex in a doubly periodic box decays as
//! the Navier-Stokes solution does and, carried across both ends of both
//! periods by a uniform drift, exactly as at rest, keeping its momentum to
//! rounding and its particles inside the period; a uniform lattice feels
//! no force at the ends. (The Poiseuille channel, periodic
//! along x, runs through gencase and the solver in `tests/fluid.rs`; the
//! GPU's periodic cells in `tests/gpu_fluid_parity.rs`.)

mod common;
use common::taylor_green;
use lpmsph::backend::cpu_fluid::CpuFluid;

/// Kinetic energy of the velocities relative to their mean (the vortex's,
/// without the drift) and the mean velocity.
fn vortex_energy(f: &CpuFluid) -> (f64, [f64; 2]) {
    let n = f.len() as f64;
    let mean = f.vel.iter().fold([0.0; 2], |a, v| [a[0] + v[0] / n, a[1] + v[1] / n]);
    let e = f
        .vel
        .iter()
        .zip(&f.mass)
        .map(|(v, m)| 0.5 * m * ((v[0] - mean[0]).powi(2) + (v[1] - mean[1]).powi(2)))
        .sum();
    (e, mean)
}

/// The vortex's energy (relative to its start) every 0.025 s to `t_end`,
/// with the final state's mean velocity and the steps taken, for a drift
/// `drift`; asserts after every interval that every particle lies inside
/// the period [0, 1)^2 and the mean velocity is the drift to 1e-12.
fn vortex_history(drift: [f64; 2], t_end: f64) -> (Vec<(f64, f64)>, u64) {
    let (set, kind, pos, rho, mass, vel) = taylor_green(50, 1.0, 1.0, 0.01, drift);
    let mut f = CpuFluid::new(set, kind, pos, rho, mass);
    f.vel = vel;
    let (e0, _) = vortex_energy(&f);
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < t_end - 1e-9 {
        f.advance_by(0.025).unwrap();
        t += 0.025;
        let (e, mean) = vortex_energy(&f);
        let inside = f.pos.iter().all(|p| (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]));
        assert!(inside, "drift {drift:?}, t = {t}: every particle inside the period");
        let off = (mean[0] - drift[0]).abs().max((mean[1] - drift[1]).abs());
        assert!(off < 1e-12, "drift {drift:?}, t = {t}: mean velocity {mean:?}");
        out.push((t, e / e0));
    }
    assert_eq!(f.excluded_counts(), [0; 3], "no particle excluded");
    (out, f.steps)
}

/// Taylor-Green vortex, Re = U L / nu = 100 (L = 1 m, U = 1 m/s,
/// nu = 0.01 m^2/s, c0 = 10 U), 50 x 50 particles in a box periodic along
/// x and z, at rest and carried by a drift (2, 1) m/s, which takes every
/// particle across the x ends and half of them across the z ends by
/// t = 0.15 s. The equations are Galilean invariant (every term takes
/// differences of velocities and positions), so a correct periodicity
/// gives the drifted vortex the energy history of the one at rest: they
/// agree within 1e-10 to 0.15 s (measured: 9e-16, rounding). Before the lattice's disorder sets in
/// (WCSPH's tensile instability under the vortex's negative pressures:
/// from about 0.1 s the energy falls away from the solution, as for
/// standard SPH without a background pressure in the literature) the
/// energy follows the Navier-Stokes decay exp(-4 nu k^2 t), k = 2 pi / L:
/// within 1 % to 0.1 s.
#[test]
fn taylor_green_vortex_decays_the_same_at_rest_and_carried_across_both_periods() {
    let k = 2.0 * std::f64::consts::PI;
    let rate = 4.0 * 0.01 * k * k;
    let t0 = std::time::Instant::now();
    let (rest, n_rest) = vortex_history([0.0, 0.0], 0.15);
    let (moving, n_moving) = vortex_history([2.0, 1.0], 0.15);
    let (mut worst_same, mut worst_ns) = (0.0f64, 0.0f64);
    for (&(t, a), &(_, b)) in rest.iter().zip(&moving) {
        let exact = (-rate * t).exp();
        println!(
            "Taylor-Green Re 100, 50^2: t = {t:.3} s, vortex energy {a:.6} at rest, {b:.6} drifting (difference {:.1e}), solution {exact:.6}",
            (b / a - 1.0).abs()
        );
        worst_same = worst_same.max((b / a - 1.0).abs());
        if t <= 0.1 + 1e-9 {
            worst_ns = worst_ns.max((a / exact - 1.0).abs()).max((b / exact - 1.0).abs());
        }
    }
    println!(
        "Taylor-Green Re 100, 50^2: drifting against at rest within {worst_same:.1e} to 0.15 s; to 0.1 s both within {:.2} % of exp(-4 nu k^2 t); steps {n_rest} at rest, {n_moving} drifting; {:.1} s",
        100.0 * worst_ns,
        t0.elapsed().as_secs_f64()
    );
    assert!(
        worst_same < 1e-10,
        "the drifting vortex differs from the one at rest by {worst_same}"
    );
    assert!(worst_ns < 0.01, "the energy leaves the solution by {worst_ns} before 0.1 s");
}

/// A uniform lattice moving as one, at one density (a pressure) in a doubly periodic box
/// (the vortex's set-up with U = 0): every particle, at the ends of the
/// periods as in the middle, sees the same neighbours through the images,
/// so every acceleration and density rate is zero to rounding, and each
/// particle has the bulk's neighbour count (its kernel sum is the same).
#[test]
fn a_periodic_lattice_feels_no_force_at_the_ends_of_its_periods() {
    let (set, kind, pos, _, mass, vel) = taylor_green(20, 1.0, 0.0, 0.01, [0.3, -0.2]);
    let n = pos.len();
    // Above rho0: a pressure, which a missing neighbour would unbalance.
    let mut f = CpuFluid::new(set, kind, pos, vec![1010.0; n], mass);
    f.vel = vel;
    let t = f.interaction_terms();
    let worst = t.iter().map(|r| r[0].abs().max(r[1].abs())).fold(0.0, f64::max);
    let worst_drho = t.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
    println!("periodic lattice 20^2: largest |acceleration| {worst:.1e} m/s^2, |drho/dt| {worst_drho:.1e} kg/m^3/s");
    assert!(worst < 1e-9 && worst_drho < 1e-9, "forces at the ends: {worst}, {worst_drho}");
}
