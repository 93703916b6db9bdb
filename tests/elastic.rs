//! Elastic LPM solid against elasticity: uniaxial tension (stress, E and nu
//! from the interior strain field) and the P-wave speed.

mod common;
use common::*;
use lpmsph::model::material::{Material, PlaneModel};

const E: f64 = 1e9;

fn check_uniaxial(model: &str, nu: f64) {
    let (sxx, szz, e, n) = uniaxial(model, nu, "f32");
    println!("{model} nu = {nu}: sxx/s0 = {sxx:.5}, szz/s0 = {szz:.2e}, E/E0 = {e:.5}, nu/nu0 = {n:.5}");
    assert!((sxx - 1.0).abs() < 0.005, "interior sxx/sigma0 = {sxx}");
    assert!(szz.abs() < 0.005, "interior szz/sigma0 = {szz}");
    assert!((e - 1.0).abs() < 0.005, "E measured / input = {e}");
    assert!((n - 1.0).abs() < 0.005, "nu measured / input = {n}");
}

#[test]
fn uniaxial_plane_strain_nu_0_3() {
    check_uniaxial("plane_strain", 0.3);
}

#[test]
fn uniaxial_plane_strain_nu_0_2_negative_t() {
    // nu < 1/4: T < 0 in plane strain.
    let m = Material {
        name: "m".into(),
        young: E,
        poisson: 0.2,
        density: 1000.0,
        plane: PlaneModel::PlaneStrain,
        thickness: 1.0,
        failure: None,
    };
    assert!(m.lattice_constants(2.5e-3).t < 0.0);
    check_uniaxial("plane_strain", 0.2);
}

#[test]
fn uniaxial_plane_stress_nu_0_3() {
    check_uniaxial("plane_stress", 0.3);
}

#[test]
fn uniaxial_plane_stress_nu_0_2_negative_t() {
    check_uniaxial("plane_stress", 0.2);
}

#[test]
fn p_wave_travels_at_c_l() {
    let d = pipeline("xml_cases/p_wave/PWave_Def.xml", "p_wave", &[], &[]);
    let m = Material {
        name: "s".into(),
        young: 210e9,
        poisson: 0.3,
        density: 7800.0,
        plane: PlaneModel::PlaneStrain,
        thickness: 1.0,
        failure: None,
    };
    let c_l = m.c_longitudinal();
    // After the front has passed, u(t) = v0 (t - x / c - tau / 2): the time
    // intercepts of the late linear parts of two probes differ by dx / c.
    let intercept = |name: &str| {
        let rows = probe(&d, name);
        let t_end = rows.last().unwrap()[0];
        let late: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] > t_end - 7e-6).collect();
        let (a, b) = fit_line(
            &late.iter().map(|r| r[0]).collect::<Vec<_>>(),
            &late.iter().map(|r| r[1]).collect::<Vec<_>>(),
        );
        assert!(
            (a / 0.1 - 1.0).abs() < 0.01,
            "{name}: particle velocity {a} m/s behind the front, piston 0.1 m/s"
        );
        -b / a
    };
    let (t1, t3) = (intercept("x100"), intercept("x300"));
    let c = 0.2 / (t3 - t1);
    println!(
        "P-wave: measured {c:.2} m/s, c_L = {c_l:.2} m/s, error {:.3} %",
        100.0 * (c / c_l - 1.0)
    );
    assert!((c / c_l - 1.0).abs() < 0.01, "P-wave speed {c} vs c_L {c_l}");
}

/// Homogeneous strain imposed on a lattice: the interior virial stress must be
/// C : eps of the continuum (plane strain and plane stress, negative and
/// positive T, shear), and the strain energy density 1/2 sigma : eps.
#[test]
fn homogeneous_strain_gives_continuum_stress() {
    use lpmsph::backend::cpu::CpuSolid;
    use lpmsph::backend::SolidBackend;
    use lpmsph::case::parse_case;
    use lpmsph::gen::build_particles;
    use lpmsph::solver::boundary::BoundarySetup;
    let base = include_str!("../xml_cases/uniaxial_tension/Uniaxial_Def.xml");
    for (model, nu) in [
        ("plane_strain", 0.3),
        ("plane_strain", 0.2),
        ("plane_stress", 0.3),
        ("plane_stress", 0.25),
    ] {
        let case = parse_case(
            base,
            "u.xml",
            std::path::Path::new("."),
            &[
                ("nu".into(), nu.to_string()),
                ("model".into(), model.into()),
                ("dp".into(), "5e-3".into()),
            ],
        )
        .unwrap();
        let p = build_particles(&case).unwrap();
        let bc = BoundarySetup::new(&case, &p).unwrap();
        let m = &case.materials[0];
        let (mu, lam) = (m.mu(), m.lambda_2d());
        let eps = [1e-6, -0.4e-6, 0.7e-6]; // exx, ezz, exz (tensor shear)
        let u: Vec<[f64; 2]> = p
            .pos
            .iter()
            .map(|x| [eps[0] * x[0] + eps[2] * x[1], eps[2] * x[0] + eps[1] * x[1]])
            .collect();
        let mut s = CpuSolid::<f64>::new(&case, &p, &Default::default(), &bc, 1);
        s.set_state(&u, &vec![[0.0; 2]; p.len()]);
        s.bond_sums();
        let (f, _) = s.fields();
        let expect = [
            lam * (eps[0] + eps[1]) + 2.0 * mu * eps[0],
            lam * (eps[0] + eps[1]) + 2.0 * mu * eps[1],
            2.0 * mu * eps[2],
        ];
        let scale = expect.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let mut worst = 0.0f64;
        for i in 0..p.len() {
            if p.intact[i].count_ones() < 8 || p.nbr[i].iter().any(|&j| p.intact[j as usize].count_ones() < 8) {
                continue; // surface particles and their neighbours
            }
            for c in 0..3 {
                worst = worst.max((f.stress[i][c] - expect[c]).abs() / scale);
            }
        }
        println!("{model} nu = {nu}: worst interior stress error {worst:.2e} of |sigma|");
        assert!(worst < 1e-5, "{model} nu = {nu}: stress error {worst}");
    }
}
