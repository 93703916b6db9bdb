//! Static stress intensity factors against the paper's reference values:
//! case A (edge-cracked plate, RB and RP) and case E (single-edge notch bending).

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
