//! Fluid-structure interaction (issue "WCSPH fluid and SPH-LPM coupling",
//! paper 2.3 and 3.4): momentum of the coupling in a closed floating box, the
//! Rahimi plate (case F) and the elastic gate of Antoci et al. at CI size
//! (the paper's resolutions are in docs/VALIDATION.md).

mod common;
use common::*;
use std::path::Path;

/// (t, ux, uz) rows of a probe.
fn probe_rows(dir: &Path, name: &str) -> Vec<(f64, f64, f64)> {
    csv(&dir.join(format!("Probe_{name}.csv")))
        .into_iter()
        .filter(|r| r.len() >= 3 && r[0].is_finite())
        .map(|r| (r[0], r[1], r[2]))
        .collect()
}

/// Coupling (paper Eq. 18-20): water sloshing in a free-floating elastic box
/// without gravity. Fluid plus solid momentum stays at its initial 10 kg/s
/// per metre to rounding, with one, many (E = 1e9 Pa: about 18 solid steps
/// per fluid step) and a fraction of (E = 1e4 Pa: several fluid steps per
/// solid step) solid steps per fluid step, and with full particle shifting
/// (a change of positions only), while the box takes up to half of it.
#[test]
fn coupled_box_conserves_momentum_to_rounding() {
    for (e, precision, tol, shifting) in [
        ("1e7", "f64", 1e-10, "0"),
        ("1e9", "f64", 1e-10, "0"),
        ("1e4", "f64", 1e-10, "0"),
        ("1e7", "f32", 1e-5, "0"),
        // Full particle shifting moves fluid positions, not momentum.
        ("1e7", "f64", 1e-10, "3"),
    ] {
        let d = pipeline(
            "xml_cases/fsi_momentum/Box_Def.xml",
            &format!("fsi_box_{e}_{precision}_shifting{shifting}"),
            &[("E", e), ("shifting", shifting)],
            &["--threads", "2", "--precision", precision],
        );
        let rows = csv(&d.join("Fsi.csv"));
        let p0 = rows[0][6];
        assert!((p0 - 10.0).abs() < 1e-12, "initial momentum {p0}");
        let (dev_x, dev_z, solid_max) = box_momentum_drift(&rows);
        let sub = summary_value(&d, "max_solid_steps_per_fluid_step");
        let (fs, syncs) = (summary_value(&d, "fluid_steps"), summary_value(&d, "synchronisations"));
        println!(
            "FSI box E = {e} Pa ({precision}, Shifting {shifting}): {} rows, |dP_x|/P = {dev_x:.2e}, |P_z|/P = {dev_z:.2e}, box momentum up to {solid_max:.3} kg/s, {fs} fluid steps, {syncs} synchronisations, up to {sub} solid steps per fluid step",
            rows.len()
        );
        assert!(rows.len() > 30, "rows");
        assert!(dev_x < tol && dev_z < tol, "momentum not conserved: {dev_x:e} {dev_z:e}");
        assert!(solid_max > 3.0, "the water must push the box: {solid_max}");
        let (fs, syncs, sub): (u64, u64, u64) = (fs.parse().unwrap(), syncs.parse().unwrap(), sub.parse().unwrap());
        match e {
            "1e9" => assert!(sub >= 10, "sub-cycling: {sub}"),
            "1e4" => assert!(fs > 5 * syncs, "several fluid steps per solid step: {fs} vs {syncs}"),
            _ => {}
        }
    }
}

/// The same box with DualSPHysics' Verlet step (StepAlgorithm 1, an Euler
/// step every 40). The solid receives dt F^n of every step pair by pair,
/// while the fluid's velocities leapfrog v^{n+1} = v^{n-1} + 2 dt a^n, so:
/// - across a leapfrog step the leapfrog momentum (P_f^n + P_f^{n-1}) / 2 +
///   P_s^n is conserved to rounding;
/// - across an Euler step fluid plus solid, P_f^n + P_s^n, is;
/// - neither is conserved over the whole run: every Euler step moves the
///   leapfrog momentum by the split between the two interleaved velocity
///   sequences. Measured 0.87 % (E = 1e7 Pa) and 0.035 % (1e9: its fluid
///   steps are its short solid steps) of the initial 10 kg/s in this
///   impulsive start, 0.53 % and 0.012 % at the first Euler step (the
///   first step kicks by 2 dt from rest, as DualSPHysics' does).
#[test]
fn coupled_box_with_the_verlet_step_exchanges_momentum_pair_by_pair() {
    for e in ["1e7", "1e9"] {
        let d = pipeline(
            "xml_cases/fsi_momentum/Box_Def.xml",
            &format!("fsi_box_verlet_{e}"),
            &[("E", e), ("step", "1")],
            &["--threads", "2", "--precision", "f64"],
        );
        let rows = csv(&d.join("Fsi.csv"));
        let p0 = rows[0][6];
        assert!((p0 - 10.0).abs() < 1e-12, "initial momentum {p0}");
        // A row at every fluid step (E >= 1e7: no fluid step is shorter
        // than the solid's).
        let (lf_worst, euler_worst, euler_steps) = verlet_momentum_exchange(&rows);
        let (dev_x, dev_z, solid_max) = box_momentum_drift(&rows);
        println!(
            "FSI box, Verlet, E = {e} Pa: {} steps ({euler_steps} Euler steps); leapfrog momentum across leapfrog steps {lf_worst:.2e}, fluid plus solid across Euler steps {euler_worst:.2e}; over the run |dP_x|/P = {dev_x:.2e}, |P_z|/P = {dev_z:.2e}; box up to {solid_max:.3} kg/s",
            rows.len() - 1
        );
        assert!(euler_steps >= 15, "Euler steps {euler_steps}");
        assert!(
            lf_worst < 1e-10,
            "leapfrog momentum not conserved across a leapfrog step: {lf_worst:e}"
        );
        assert!(euler_worst < 1e-10, "momentum not conserved across an Euler step: {euler_worst:e}");
        assert!(dev_x < 0.02 && dev_z < 1e-10, "momentum over the run: {dev_x:e} {dev_z:e}");
        assert!(solid_max > 3.0, "the water must push the box: {solid_max}");
    }
}

/// With the Verlet step a coupled fluid step is at most one solid step, so
/// the solver warns, with the factor, where the solid's step is much shorter
/// than the fluid's and the symplectic step would take fewer interactions:
/// the box at E = 1e9 Pa (17 solid steps in the fluid's own step: about 8.5
/// times fewer), not at E = 1e7 Pa (2: 1.0), nor with the symplectic step.
#[test]
fn coupled_verlet_warns_where_the_symplectic_step_is_cheaper() {
    for (e, step, warns) in [("1e9", "1", true), ("1e7", "1", false), ("1e9", "2", false)] {
        let d = scratch(&format!("fsi_box_verlet_warning_{e}_{step}"));
        let g = gencase("xml_cases/fsi_momentum/Box_Def.xml", &d, &[("E", e), ("step", step)]);
        assert!(g.status.success(), "gencase: {}", String::from_utf8_lossy(&g.stderr));
        let s = solver(&d, &["--threads", "1", "--time-max", "1e-4"]);
        assert!(s.status.success(), "solver: {}", String::from_utf8_lossy(&s.stderr));
        let err = String::from_utf8_lossy(&s.stderr);
        let line = err.lines().find(|l| l.contains("StepAlgorithm 1 (Verlet) in a coupled case"));
        println!("E = {e} Pa, StepAlgorithm {step}: {line:?}");
        assert_eq!(line.is_some(), warns, "E = {e}, step {step}: {err}");
        if let Some(l) = line {
            assert!(
                l.contains("17.0 times shorter") && l.contains("about 8.5 times fewer interactions"),
                "{l}"
            );
        }
    }
}

/// Case G's gate with the Verlet step (Dp = 5/3 mm, 0.06 s, before the root
/// breaks): the water's force on the gate stays as smooth as with the
/// symplectic step. Its step-to-step jitter (the rows every 0.1 ms less
/// their 5-row running mean) stays below 5 N/m, against a mean force of
/// 27-51 N/m. Measured per 10 ms window: 0.25-1.76 N/m, and 0.26-2.56 N/m
/// symplectic. With two solid steps per fluid step (before the Verlet fluid
/// step was held to one) it grew 0.95, 2.75, 10.2, 24.9, 35.5 N/m: a mode
/// of the gate and the water beside it at about 12 kHz, which the leapfrog
/// amplifies at w dt = 1.5.
#[test]
fn coupled_verlet_gate_force_stays_smooth() {
    let text = std::fs::read_to_string(root().join("xml_cases/G_elastic_gate/GateBreak_Def.xml"))
        .unwrap()
        .replace(r#"<gauges interval="2e-3">"#, r#"<gauges interval="1e-4">"#);
    assert!(text.contains(r#"<gauges interval="1e-4">"#));
    let d = scratch("gate_verlet_smooth");
    let xml = d.join("GateBreak_Def.xml");
    std::fs::write(&xml, text).unwrap();
    let mut jitter = Vec::new();
    for step in ["1", "2"] {
        let out = d.join(format!("step{step}"));
        let g = gencase(xml.to_str().unwrap(), &out, &[("dp", "1.6666667e-3"), ("step", step)]);
        assert!(g.status.success(), "gencase: {}", String::from_utf8_lossy(&g.stderr));
        let s = solver(&out, &["--backend", "cpu", "--threads", "2", "--time-max", "0.06"]);
        assert!(s.status.success(), "solver: {}", String::from_utf8_lossy(&s.stderr));
        let rows = csv(&out.join("Fsi.csv"));
        let f: Vec<f64> = rows.iter().map(|r| r[9]).collect();
        // Windows of 10 ms from 10 ms on: (mean, RMS of row less running mean).
        let w: Vec<(f64, f64)> = (1..6)
            .map(|k| {
                let seg = &f[k * 100..(k + 1) * 100];
                let mean = seg.iter().sum::<f64>() / seg.len() as f64;
                let hp: Vec<f64> = (2..seg.len() - 2)
                    .map(|i| seg[i] - seg[i - 2..=i + 2].iter().sum::<f64>() / 5.0)
                    .collect();
                (mean, (hp.iter().map(|x| x * x).sum::<f64>() / hp.len() as f64).sqrt())
            })
            .collect();
        println!(
            "gate, StepAlgorithm {step}, {} fluid steps to 0.06 s ({} s): force on the gate (mean, jitter) per 10 ms from 10 ms: {:?}",
            summary_value(&out, "fluid_steps"),
            summary_value(&out, "wall_s"),
            w.iter().map(|(m, j)| format!("{m:.1} +- {j:.2}")).collect::<Vec<_>>()
        );
        assert!(rows.len() >= 600, "rows every 0.1 ms: {}", rows.len());
        assert!(
            w.iter().all(|&(m, _)| (15.0..80.0).contains(&m)),
            "the water pushes the gate: {w:?}"
        );
        jitter.push(w.iter().map(|w| w.1).fold(0.0, f64::max));
    }
    assert!(
        jitter[0] < 5.0,
        "Verlet: the force on the gate jitters by {:.2} N/m (symplectic {:.2})",
        jitter[0],
        jitter[1]
    );
    assert!(jitter[1] < 5.0, "symplectic: jitter {:.2} N/m", jitter[1]);
}

/// Case F without the crack at Dp = 2 mm (the plate two particles thick;
/// c0 = 60 m/s as in the paper): the plate deflects under the suddenly
/// applied 1373 Pa, reaches its first peak between 30 and 50 ms (paper about
/// 40 ms) and rebounds. Measured: peak 8.5 mm at 41.8 ms.
#[test]
fn rahimi_flawless_plate_deflects_and_rebounds() {
    let d = pipeline(
        "xml_cases/F_rahimi_plate/Rahimi_Def.xml",
        "rahimi_flawless_2mm",
        &[("dp", "2e-3"), ("c0", "60"), ("tmax", "0.05")],
        &["--threads", "2"],
    );
    let rows = probe_rows(&d, "mid_low");
    let (t_peak, u_peak) = rows.iter().fold((0.0, 0.0), |a, r| if r.2 < a.1 { (r.0, r.2) } else { a });
    let end = rows.last().unwrap().2;
    println!(
        "Rahimi plate (flawless, Dp = 2 mm): first peak {:.2} mm at {:.1} ms, {:.2} mm at {:.1} ms; {}",
        -u_peak * 1e3,
        t_peak * 1e3,
        -end * 1e3,
        rows.last().unwrap().0 * 1e3,
        summary_value(&d, "wall_s")
    );
    assert!((0.030..=0.050).contains(&t_peak), "first peak at {t_peak} s");
    assert!(end > u_peak + 0.05 * u_peak.abs(), "no rebound: {end} after {u_peak}");
    // A one-degree-of-freedom estimate with added mass and membrane
    // stiffening (validation-cases.md) gives 6.6 mm; the two-layer plate is softer.
    assert!((-u_peak - 6.6e-3).abs() < 0.4 * 6.6e-3, "peak deflection {u_peak}");
    assert_eq!(summary_value(&d, "fluid_excluded"), "0 domain 0 density 0 nonfinite 0");
}

/// The elastic gate (Antoci et al. 2007) at Dp = 2.5 mm (the gate two
/// particles thick), 0.2 s: the free end's opening against the measured
/// points (antoci_experiment.csv) up to the peak. Measured: RMS error of dx
/// 4.3 mm (9 % of the measured 46.4 mm peak), peak 49.4 mm at 0.13 s.
#[test]
fn elastic_gate_opens_like_antocis_experiment() {
    let d = pipeline(
        "xml_cases/G_elastic_gate/Gate_Def.xml",
        "elastic_gate_2_5mm",
        &[("dp", "2.5e-3"), ("tmax", "0.2")],
        &["--threads", "2"],
    );
    let rows = probe_rows(&d, "tip");
    let exp: Vec<Vec<f64>> = csv(&root().join("xml_cases/G_elastic_gate/antoci_experiment.csv"));
    let at = |t: f64| rows.iter().min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs())).unwrap();
    let dx: Vec<(f64, f64, f64)> = exp
        .iter()
        .filter(|e| e[1].is_finite() && e[0] <= 0.2 + 1e-3)
        .map(|e| (e[0], e[1], at(e[0]).1))
        .collect();
    let rms = (dx.iter().map(|(_, m, s)| (s - m).powi(2)).sum::<f64>() / dx.len() as f64).sqrt();
    let (t_peak, peak) = rows.iter().fold((0.0, 0.0), |a, r| if r.1 > a.1 { (r.0, r.1) } else { a });
    let measured_peak = 0.046386;
    for (t, m, s) in &dx {
        println!("gate t = {t:.3} s: dx measured {:.2} mm, simulated {:.2} mm", m * 1e3, s * 1e3);
    }
    println!(
        "elastic gate (Dp = 2.5 mm): RMS dx error {:.2} mm ({:.1} % of the measured peak) over {} points; peak {:.2} mm at {:.3} s (measured 46.39 mm at 0.16 s); {}",
        rms * 1e3,
        100.0 * rms / measured_peak,
        dx.len(),
        peak * 1e3,
        t_peak,
        summary_value(&d, "wall_s")
    );
    assert!(dx.len() >= 5, "experimental points up to 0.2 s");
    assert!(rms < 0.15 * measured_peak, "RMS error {rms}");
    assert!((peak / measured_peak - 1.0).abs() < 0.10, "peak {peak}");
    assert!((0.10..=0.20).contains(&t_peak), "peak time {t_peak}");
}

/// First snapshot time at which the plate has failed completely, by the
/// case's own `separation_time` reference (its left half cut off from the
/// right clamp); None if that never happens.
fn complete_failure_time(dir: &Path) -> Option<f64> {
    let case = lpmsph::case::read_case(&dir.join("case.xml"), &[]).unwrap();
    let p = lpmsph::io::particle_file::read(&dir.join("particles.lpm")).unwrap().solid;
    let (boundary, point) = case
        .references
        .iter()
        .find_map(|r| match r.quantity {
            lpmsph::case::Quantity::SeparationTime { boundary, point } => Some((boundary, point)),
            _ => None,
        })
        .expect("a separation_time reference");
    let sep = lpmsph::fracture::Separation::new(&case, &p, boundary, point).unwrap();
    lpmsph::io::snapshot::list(dir).iter().find_map(|f| {
        let s = lpmsph::io::snapshot::read(f).unwrap();
        sep.separated(&p, &s.fields.intact).then_some(s.time)
    })
}

/// Case F with the crack at Dp = 1 mm (the plate four particles thick, the
/// 1.8 mm crack on the lattice as 2 mm; c0 = 60 m/s): the crack-front K_I
/// reaches K_IC and the plate fails completely (its left half cut off from
/// the right clamp) between 20 and 35 ms (paper 27 ms at Dp = 0.125 mm,
/// SPH-PD 30 ms).
#[test]
fn rahimi_cracked_plate_fails_completely_between_20_and_35_ms() {
    let d = pipeline(
        "xml_cases/F_rahimi_plate/RahimiCrack_Def.xml",
        "rahimi_cracked_1mm",
        &[("dp", "1e-3"), ("c0", "60"), ("tmax", "0.035")],
        &["--threads", "2"],
    );
    let first: f64 = summary_value(&d, "first_fracture")
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let t = complete_failure_time(&d);
    println!(
        "Rahimi plate (cracked, Dp = 1 mm): first failure {:.2} ms, failed completely (left half cut off from the right clamp) at {:?} ms; {}",
        first * 1e3,
        t.map(|t| t * 1e3),
        summary_value(&d, "wall_s")
    );
    let t = t.expect("the plate fails completely by 35 ms");
    assert!((0.020..=0.035).contains(&t), "complete failure at {t} s");
    assert!(first <= t, "first failure {first} after the cut {t}");
}

/// Mean, minimum and maximum of column `col` of `rows` over `t0 <= t <= t1`.
fn window(rows: &[Vec<f64>], col: usize, t0: f64, t1: f64) -> (f64, f64, f64) {
    let v: Vec<f64> = rows.iter().filter(|r| (t0..=t1).contains(&r[0])).map(|r| r[col]).collect();
    assert!(v.len() > 5, "{} rows in [{t0}, {t1}]", v.len());
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (
        mean,
        v.iter().copied().fold(f64::INFINITY, f64::min),
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    )
}

/// A `<motion>` wall in a coupled case (`xml_cases/piston_plate`): a piston
/// squeezes 0.5 m of water 0.1 m deep into 0.4 m over an elastic plate in
/// the floor. Mass conservation and hydrostatics give the plate's load,
/// rho0 g h b with b = 0.12 m: 117.72 N/m before, 147.15 N/m after
/// (h1 = 0.125 m), and the piston's 0.5 rho0 g h1² = 76.64 N/m. Measured
/// (Dp = 5 mm): 118.2 N/m over 0.05-0.2 s (+0.4 %), 147.8 N/m over
/// 1.8-2.1 s (+0.45 %) within ±0.3 %, the surface at 0.125 m, the piston
/// 77.1 N/m (+0.6 %). The plate is at rest under the load (kinetic energy
/// below 1e-8 J): with the dummies at the solid's velocity at the start of
/// each fluid step instead of its mean velocity over the step, its
/// thickness mode (2.7 kHz) grew to joules and the load swung by ±60 %.
#[test]
fn piston_squeezes_water_onto_an_elastic_floor_plate() {
    let d = pipeline(
        "xml_cases/piston_plate/PistonPlate_Def.xml",
        "piston_plate",
        &[("tmax", "2.1")],
        &["--threads", "2"],
    );
    let (rho_g, b) = (1000.0 * 9.81, 0.12);
    let h1 = 0.1 * 0.5 / 0.4;
    let fsi = csv(&d.join("Fsi.csv"));
    let fz = 10; // mk1 Fz [N/m]
    let (before, ..) = window(&fsi, fz, 0.05, 0.2);
    let (after, lo, hi) = window(&fsi, fz, 1.8, 2.1);
    let gauges = csv(&d.join("Gauges.csv"));
    let (surface, ..) = window(&gauges, 1, 1.8, 2.1);
    let (piston, ..) = window(&gauges, 2, 1.8, 2.1);
    let run = csv(&d.join("Run.csv"));
    let kinetic = run.iter().filter(|r| r[0] >= 1.7).map(|r| r[3]).fold(0.0, f64::max);
    println!(
        "piston and plate: plate load {:.3} N/m before (analytic {:.3}), {:.3} N/m after ({:.3}..{:.3}; analytic {:.3}), surface {surface:.5} m ({h1}), piston {:.3} N/m ({:.3}), plate kinetic energy after the stroke up to {kinetic:.2e} J; {} s",
        -before,
        rho_g * 0.1 * b,
        -after,
        -hi,
        -lo,
        rho_g * h1 * b,
        -piston,
        0.5 * rho_g * h1 * h1,
        summary_value(&d, "wall_s")
    );
    assert!((-before / (rho_g * 0.1 * b) - 1.0).abs() < 0.02, "load before the stroke {before}");
    assert!((-after / (rho_g * h1 * b) - 1.0).abs() < 0.015, "load after the stroke {after}");
    assert!(hi - lo < 0.01 * -after, "the plate's load swings: {lo}..{hi}");
    assert!((surface - h1).abs() < 0.0025, "free surface {surface}");
    assert!((-piston / (0.5 * rho_g * h1 * h1) - 1.0).abs() < 0.02, "piston force {piston}");
    assert!(kinetic < 1e-6, "the plate vibrates: kinetic energy {kinetic} J");
    assert_eq!(summary_value(&d, "fluid_excluded"), "0 domain 0 density 0 nonfinite 0");
}

/// The solid's pin-ball contact covers the fixed walls: a piston driven
/// into a plate that sticks out of the floor by one particle stops the run
/// when it comes within Dp of it, with a one-line diagnosis naming both
/// groups, the time and the place, and the snapshots before it kept.
#[test]
fn a_piston_driven_into_the_solid_stops_the_run_with_a_diagnosis() {
    let d = scratch("piston_into_plate");
    let g = gencase(
        "xml_cases/piston_plate/PistonPlate_Def.xml",
        &d,
        &[("rise", "0.005"), ("D", "0.3"), ("T", "0.5"), ("tmax", "0.8")],
    );
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    let s = solver(&d, &["--threads", "2"]);
    let err = String::from_utf8_lossy(&s.stderr);
    println!("{err}");
    assert!(!s.status.success(), "the run must stop");
    let line = err.lines().find(|l| l.contains("error")).expect("an error line");
    assert!(
        line.contains("the solid (mk 1) comes within") && line.contains("of the moving wall mk 20"),
        "{line}"
    );
    assert!(line.contains("Last good fluid snapshot"), "{line}");
    // The piston's front reaches the plate's raised edge (x = 0.24 m) at
    // about 0.2 + 0.5 acos(1 - 2 0.24 / 0.3) / pi = 0.55 s.
    let t: f64 = line
        .split("at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .expect("a time");
    assert!((0.5..0.6).contains(&t), "stopped at {t} s");
    assert!(!d.join("Run.summary").exists(), "no summary for a stopped run");
    assert!(d.join("vtk").join("PartFluid_0005.vtu").exists(), "snapshots before the stop");
}
