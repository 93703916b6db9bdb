//! Stress intensity factors against the paper's reference values: static,
//! case A (edge-cracked plate, RB and RP) and case E (single-edge notch
//! bending); dynamic, case C (Freund's solution for a stress wave).

mod common;
use common::*;
use lpmsph::fracture::{crack_fronts, stress_intensity};
use std::path::Path;

/// K_I of the first crack in the last snapshot of a run.
fn k_i(dir: &Path) -> f64 {
    let case = lpmsph::case::read_case(&dir.join("case.xml"), &[]).unwrap();
    let (p, s) = last_state(dir);
    let fronts = crack_fronts(&case, &p);
    stress_intensity(&fronts[0], &s.fields, p.dp).k_i
}

fn converged(dir: &Path) {
    let summary = std::fs::read_to_string(dir.join("Run.summary")).unwrap();
    assert!(summary.contains("relaxation converged"), "{summary}");
}

const K_A: f64 = 0.7660e6;

#[test]
fn case_a_rb_within_2_percent_at_dp_0_05_mm() {
    let d = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml",
        "case_a_rb_5e-5",
        &[("dp", "5e-5")],
        &[],
    );
    converged(&d);
    let k = k_i(&d);
    println!(
        "case A RB dp = 0.05 mm: K_I = {:.5} MPa sqrt(m), error {:+.3} %",
        k / 1e6,
        100.0 * (k / K_A - 1.0)
    );
    assert!((k / K_A - 1.0).abs() < 0.02, "K_I = {k}");
}

#[test]
fn case_a_rb_error_shrinks_with_resolution() {
    // Coarse 0.1 mm against 0.05 mm (both cheap): the error must not grow.
    let coarse = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml",
        "case_a_rb_1e-4",
        &[("dp", "1e-4")],
        &[],
    );
    let fine = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml",
        "case_a_rb_5e-5_b",
        &[("dp", "5e-5")],
        &[],
    );
    let (ec, ef) = ((k_i(&coarse) / K_A - 1.0).abs(), (k_i(&fine) / K_A - 1.0).abs());
    println!("case A RB error: {:.3} % at 0.1 mm, {:.3} % at 0.05 mm", 100.0 * ec, 100.0 * ef);
    assert!(ef < ec, "error grew from {ec} to {ef}");
}

#[test]
fn case_a_rp_is_less_accurate_than_rb() {
    // Paper Fig. 5: RP (Eq. 5) stays visibly off where RB is close; RP
    // overpredicts the near-tip stress (paper 3.1.1). Measured: +31 % at 0.1 mm.
    let rp = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RP_Def.xml",
        "case_a_rp_1e-4",
        &[("dp", "1e-4")],
        &[],
    );
    converged(&rp);
    let rb = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml",
        "case_a_rb_1e-4_b",
        &[("dp", "1e-4")],
        &[],
    );
    let (krp, krb) = (k_i(&rp), k_i(&rb));
    println!("case A dp = 0.1 mm: RP K_I = {:.4} MPa sqrt(m), RB {:.4}", krp / 1e6, krb / 1e6);
    assert!((krp / K_A - 1.0).abs() > (krb / K_A - 1.0).abs());
    assert!(krp > K_A, "RP should overpredict: K_I = {krp}");
    assert!((krp / K_A - 1.0).abs() < 0.5, "RP K_I = {krp} is not even near the reference");
}

#[test]
fn case_a_float32_matches_float64() {
    let d32 = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml",
        "case_a_f32",
        &[("dp", "1e-4")],
        &["--precision", "f32"],
    );
    let d64 = pipeline(
        "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml",
        "case_a_f64",
        &[("dp", "1e-4")],
        &["--precision", "f64"],
    );
    converged(&d64);
    let (k32, k64) = (k_i(&d32), k_i(&d64));
    println!(
        "case A dp = 0.1 mm: K_I f32 = {k32:.6e}, f64 = {k64:.6e}, difference {:.4} %",
        100.0 * (k32 / k64 - 1.0)
    );
    assert!((k32 / k64 - 1.0).abs() < 1e-4, "f32 and f64 differ by more than 1e-4");
}

#[test]
fn case_e_senb_within_2_percent_at_dp_0_5_mm() {
    let d = pipeline("xml_cases/SENB_bending/CaseE_SENB_Def.xml", "case_e_5e-4", &[], &[]);
    converged(&d);
    let k_ref = lpmsph::fracture::senb_sif(0.02, 1.0, 0.04, 0.01);
    let k = k_i(&d);
    println!(
        "case E dp = 0.5 mm: K_I = {k:.5} Pa sqrt(m), reference {k_ref:.5}, error {:+.3} %",
        100.0 * (k / k_ref - 1.0)
    );
    assert!((k / k_ref - 1.0).abs() < 0.02, "K_I = {k}");
}

/// Case C: the K_I history against Freund's one-wave solution over
/// t/t_c in [from, 3]. Returns the worst relative errors of K_I from sigma_1
/// (paper Eq. 6) and from sigma_n (the stress normal to the crack plane) over
/// [1.3, 3] and over [from, 3].
fn case_c_errors(file: &str, name: &str, sigma: &str, ramp: bool, from: f64) -> [f64; 4] {
    let d = pipeline(file, name, &[("sigma", sigma)], &[]);
    let case = lpmsph::case::read_case(&d.join("case.xml"), &[]).unwrap();
    let p = lpmsph::io::particle_file::read(&d.join("particles.lpm")).unwrap().solid;
    let fronts = crack_fronts(&case, &p);
    let nu: f64 = 0.3;
    let a = 2.0 * ((1.0 - 2.0 * nu) / std::f64::consts::PI).sqrt() / (1.0 - nu);
    let tc = 2.0 / case.materials[0].c_longitudinal();
    // sigma* = the step traction, or a fifth of the ramp's traction at t_c.
    let sigma_star: f64 = sigma.parse::<f64>().unwrap() / if ramp { 5.0 } else { 1.0 };
    let norm = sigma_star * 2f64.sqrt();
    let mut worst = [0.0f64; 4];
    let mut samples = 0;
    for f in lpmsph::io::snapshot::list(&d) {
        let s = lpmsph::io::snapshot::read(&f).unwrap();
        let x = s.time / tc;
        if !(1.3..=3.0).contains(&x) {
            continue;
        }
        samples += 1;
        let reference = if ramp {
            10.0 / 3.0 * a * (x - 1.0).powf(1.5)
        } else {
            a * (x - 1.0).sqrt()
        };
        let k = stress_intensity(&fronts[0], &s.fields, p.dp);
        let e = [k.k_i / norm / reference - 1.0, k.k_i_sigma_n / norm / reference - 1.0];
        for j in 0..2 {
            worst[j] = if e[j].abs() > worst[j].abs() { e[j] } else { worst[j] };
            if x >= from && e[j].abs() > worst[2 + j].abs() {
                worst[2 + j] = e[j];
            }
        }
    }
    assert!(samples >= 30, "{samples} snapshots in [1.3, 3] t_c");
    println!(
        "case C {name}: worst error over t/t_c in [1.3, 3] ({samples} snapshots): K_I(sigma_1, Eq. 6) {:+.2} %, K_I(sigma_n) {:+.2} %; over [{from}, 3]: {:+.2} %, {:+.2} %",
        100.0 * worst[0],
        100.0 * worst[1],
        100.0 * worst[2],
        100.0 * worst[3]
    );
    worst
}

#[test]
fn case_c_dynamic_sif_follows_freund_step_and_ramp_at_dp_0_025_m() {
    // Step at the paper's sigma* = 500 MPa; ramp at sigma* = 5 MPa (the
    // paper's 500 MPa ramp reaches strains of 2-3 % by 3 t_c, where the
    // nonlinear lattice leaves linear elasticity; K / sigma* does not depend
    // on the load in the linear regime).
    let step = case_c_errors("xml_cases/C_dynamic_sif/CaseC_step_Def.xml", "case_c_step", "500e6", false, 1.3);
    let ramp = case_c_errors("xml_cases/C_dynamic_sif/CaseC_ramp_Def.xml", "case_c_ramp", "2.5e7", true, 1.6);
    // Step: the crack-opening stress sigma_n gives K_I within the 5 %
    // over [1.3, 3]; Eq. 6 (sigma_1, which adds the stress parallel to the
    // crack that the P-wave carries in plane strain) runs 3-5.4 % high.
    assert!(step[1].abs() < 0.05, "step, sigma_n: {}", step[1]);
    assert!(step[0].abs() < 0.055, "step, sigma_1: {}", step[0]);
    // Ramp: within 5 % from t/t_c = 1.6 on. Just after the wave reaches the
    // tip the lattice leads Freund by about Dp / c1 (the load acts at the
    // centres of the top particles, Dp/2 inside the surface, and the upper
    // crack-front particle sits Dp/2 above the crack plane), which a K rising
    // as (t/t_c - 1)^1.5 turns into +8 % at t/t_c = 1.31; it halves with Dp
    // (docs/VALIDATION.md). 9 % bounds it at this resolution.
    assert!(ramp[2].abs() < 0.05 && ramp[3].abs() < 0.05, "ramp from 1.6 t_c: {ramp:?}");
    assert!(ramp[0].abs() < 0.09 && ramp[1].abs() < 0.09, "ramp from 1.3 t_c: {ramp:?}");
    // Both overestimate: the lattice K_I approaches Freund from above.
    assert!(step.iter().chain(&ramp).all(|e| *e > 0.0), "{step:?} {ramp:?}");
}
