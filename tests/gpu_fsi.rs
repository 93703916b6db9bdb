//! The fluid-structure coupling on the GPU backend (paper Eq. 18-20): one
//! coupled interaction of `GpuFluid` with moving solid dummies against
//! `CpuFluid` (accelerations, density rates, the fluid's force on each
//! dummy), `GpuSolid`'s external forces against `CpuSolid`, and the closed
//! floating box of `xml_cases/fsi_momentum` run with `--backend gpu`.
//!
//! These tests need a GPU adapter; CI installs Mesa's lavapipe. A missing
//! adapter is a failure, not a skip (set LPMSPH_SKIP_GPU=1 to skip them on a
//! machine that cannot have one).

mod common;
use common::*;
use lpmsph::backend::cpu::CpuSolid;
use lpmsph::backend::cpu_fluid::{CpuFluid, FluidKind};
use lpmsph::backend::gpu::fluid::GpuFluid;
use lpmsph::backend::gpu::GpuSolid;
use lpmsph::backend::{Damping, ForceInput, IntegrateInput, SolidBackend};
use lpmsph::case::parse_case;
use lpmsph::gen::{build_case_particles, build_particles};
use lpmsph::model::walls::WallParticles;
use lpmsph::solver::boundary::BoundarySetup;
use std::path::Path;

fn box_text() -> String {
    std::fs::read_to_string(root().join("xml_cases/fsi_momentum/Box_Def.xml")).expect("box case")
}

/// The box case cut to 6 ms (outputs every 3 ms) in scratch folder `name`:
/// (the folder, the case file).
fn short_box(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let d = scratch(name);
    let xml = d.join("Box_Short.xml");
    std::fs::write(
        &xml,
        box_text()
            .replace(r#"key="TimeMax" value="0.05""#, r#"key="TimeMax" value="0.006""#)
            .replace(r#"key="TimeOut" value="0.005""#, r#"key="TimeOut" value="0.003""#),
    )
    .unwrap();
    (d, xml)
}

/// The box case's fluid with its solid dummies displaced and moving, masses
/// varied (fluid +-10 %, dummies 3 x: the pair terms must use m_I = m_i),
/// and perturbed fluid velocities. `visc`: the ViscoTreatment parameter.
/// Returns (fluid with its dummies at rest where the case has them, the
/// dummies' positions and velocities).
fn box_fluid(visc: &str, seed: u64) -> (CpuFluid, Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let mut text = box_text().replace(
        r#"key="ViscoTreatment" value="1""#,
        &format!(r#"key="ViscoTreatment" value="{visc}""#),
    );
    if visc == "2" {
        text = text.replace(r#"key="Visco" value="0.05""#, r#"key="Visco" value="1e-3""#);
    }
    let case = parse_case(&text, "Box_Def.xml", Path::new("."), &[]).expect("box parses");
    let all = build_case_particles(&case).expect("box particles");
    let f = case.fluid.as_ref().expect("box fluid");
    let r = lpmsph::solver::fluid_run::resolve(&case, f, &all).expect("resolve");
    let cpu = lpmsph::solver::fluid_run::build(&case, f, &all, &r);
    let mut rng = Lcg(seed);
    let mass: Vec<f64> = (0..cpu.len())
        .map(|i| match cpu.kind[i] {
            FluidKind::Solid => 3.0 * cpu.mass[i],
            _ => cpu.mass[i] * (1.0 + 0.1 * rng.next()),
        })
        .collect();
    let mut out = CpuFluid::new(cpu.set, cpu.kind.clone(), cpu.pos.clone(), cpu.rho.clone(), mass);
    out.vel = cpu.vel.iter().map(|v| [v[0] + 0.3 * rng.next(), v[1] + 0.3 * rng.next()]).collect();
    // Compressed a little, so that pressures are not all zero.
    for i in 0..out.len() {
        out.rho[i] *= 1.0 + 0.002 * (rng.next() + 1.0);
    }
    let dp = case.dp;
    let solid: Vec<usize> = (0..out.len()).filter(|&i| out.kind[i] == FluidKind::Solid).collect();
    let pos = solid
        .iter()
        .map(|&i| [out.pos[i][0] + 0.05 * dp * rng.next(), out.pos[i][1] + 0.05 * dp * rng.next()])
        .collect();
    let vel = solid.iter().map(|_| [0.5 * rng.next(), 0.5 * rng.next()]).collect();
    (out, pos, vel)
}

/// One coupled interaction on both backends; checks the fluid's
/// accelerations, every density rate and the dummies' reaction forces.
fn coupled_interaction(name: &str, visc: &str, tol: [f64; 3]) {
    let Some(ctx) = gpu() else { return };
    let (mut cpu, spos, svel) = box_fluid(visc, 11);
    let mut g = GpuFluid::new(ctx, cpu.set, cpu.kind.clone(), cpu.pos.clone(), cpu.rho.clone(), cpu.mass.clone()).expect("GPU fluid");
    g.set_velocities(&cpu.vel).unwrap();
    assert!(g.has_solid() && cpu.has_solid());
    cpu.set_solid_motion(&spos, &svel);
    g.set_solid_motion(&spos, &svel).unwrap();
    // A mutant: the dummies as fixed boundaries with their own mass and no reaction.
    let kinds: Vec<FluidKind> = cpu
        .kind
        .iter()
        .map(|&k| if k == FluidKind::Solid { FluidKind::Bound } else { k })
        .collect();
    let mut mutant = CpuFluid::new(cpu.set, kinds, cpu.pos.clone(), cpu.rho.clone(), cpu.mass.clone());
    mutant.vel.clone_from(&cpu.vel);
    let want = cpu.interaction_terms();
    let got = g.interaction_terms().unwrap();
    let other = mutant.interaction_terms();
    let fluid = |i: usize| cpu.kind[i] == FluidKind::Fluid;
    let solid = |i: usize| cpu.kind[i] == FluidKind::Solid;
    let (ea, sa) = rel_err(&got, &want, &[0, 1], fluid);
    let (ed, sd) = rel_err(&got, &want, &[2], |_| true);
    let (ef, sf) = rel_err(&got, &want, &[0, 1], solid);
    let (em, _) = rel_err(&other, &want, &[0, 1], fluid);
    println!(
        "{name}: {} particles ({} dummies); GPU vs CPU relative to the largest value: fluid acc {ea:.2e} (of {sa:.3e} m/s^2), drho {ed:.2e} (of {sd:.3e} kg/m^3/s), dummy force {ef:.2e} (of {sf:.3e} N/m); dummies as boundaries differ by {em:.2e}",
        cpu.len(),
        (0..cpu.len()).filter(|&i| solid(i)).count()
    );
    assert!(sa > 1.0 && sd > 0.0 && sf > 0.0, "{name}: the scene exercises every term");
    assert!(em > 30.0 * tol[0], "{name}: the mutant differs by {em:.2e} only");
    assert!(ea < tol[0], "{name}: fluid acceleration differs by {ea:.2e} > {:.0e}", tol[0]);
    assert!(ed < tol[1], "{name}: density rate differs by {ed:.2e} > {:.0e}", tol[1]);
    assert!(ef < tol[2], "{name}: dummy reaction differs by {ef:.2e} > {:.0e}", tol[2]);
}

/// Relative tolerances (fluid acc, drho, dummy force) of one coupled
/// interaction, of the largest value: f32 rounding. Measured on lavapipe:
/// 5.1e-6, 1.7e-6, 2.2e-6 (the random compression makes the pressure pair
/// terms cancel to a net acceleration well below each term, hence more
/// than the 2e-6 of the dam break); a wrong dummy mass or a missing
/// reaction is O(1) (the mutant: 4).
const TOL: [f64; 3] = [1e-5, 5e-6, 5e-6];

#[test]
fn coupled_interaction_artificial_molteni() {
    coupled_interaction("box, artificial+molteni", "1", TOL);
}

#[test]
fn coupled_interaction_laminar_sps() {
    coupled_interaction("box, laminar+SPS", "2", TOL);
}

/// A few coupled steps on both backends, the solid at rest (its dummies
/// moving with a constant velocity): the impulse on the dummies agrees, and
/// the dummies moved by dt v.
#[test]
fn coupled_steps_impulse_matches() {
    let Some(ctx) = gpu() else { return };
    let (mut cpu, spos, svel) = box_fluid("1", 5);
    let mut g = GpuFluid::new(ctx, cpu.set, cpu.kind.clone(), cpu.pos.clone(), cpu.rho.clone(), cpu.mass.clone()).expect("GPU fluid");
    g.set_velocities(&cpu.vel).unwrap();
    cpu.set_solid_motion(&spos, &svel);
    g.set_solid_motion(&spos, &svel).unwrap();
    let mut dts = Vec::new();
    for _ in 0..4 {
        let dc = cpu.step_with(|d| 0.9 * d).unwrap();
        let dg = g.step_with(|d| 0.9 * d).unwrap();
        dts.push((dc, dg));
    }
    let jc = cpu.take_impulse();
    let jg = g.take_impulse().unwrap();
    let pack = |j: &[[f64; 2]]| j.iter().map(|x| [x[0], x[1], 0.0, 0.0]).collect::<Vec<_>>();
    let (ej, sj) = rel_err(&pack(&jg), &pack(&jc), &[0, 1], |_| true);
    let again = g.take_impulse().unwrap();
    let st = g.read_state();
    let a = cpu.kind.iter().position(|&k| k == FluidKind::Solid).unwrap();
    let t = cpu.time;
    let moved = spos
        .iter()
        .zip(&svel)
        .enumerate()
        .map(|(k, (p, v))| ((st.pos[a + k][0] - (p[0] + t * v[0])).abs()).max((st.pos[a + k][1] - (p[1] + t * v[1])).abs()))
        .fold(0.0, f64::max);
    let edt = dts.iter().map(|(c, g)| (c - g).abs() / c).fold(0.0, f64::max);
    println!("4 coupled steps: impulse GPU vs CPU {ej:.2e} (of {sj:.3e} N s/m), dt {edt:.2e}, dummy position vs r0 + t v {moved:.2e} m, time {t:.4e} vs {:.4e} s", g.time());
    assert!(sj > 0.0);
    // Measured on lavapipe: impulse 2.8e-6, dt 1.1e-7.
    assert!(ej < 2e-5, "impulse differs by {ej:.2e}");
    assert!(edt < 1e-6, "dt differs by {edt:.2e}");
    assert!(moved < 1e-7, "dummies moved by {moved:.2e} off r0 + t v");
    let tg: f64 = dts.iter().map(|d| d.1).sum();
    assert!(
        (g.time() - tg).abs() < 1e-12 * tg,
        "GPU time {} is the sum of its chosen steps {tg}",
        g.time()
    );
    assert!(again.iter().all(|j| j == &[0.0, 0.0]), "take_impulse resets");
}

/// GpuSolid's external forces: one force, integrate step with given forces
/// on a plate fixed in z at its bottom matches CpuSolid<f32>; without the
/// forces the result is far off.
#[test]
fn solid_external_forces_match() {
    let Some(ctx) = gpu() else { return };
    let text = r#"<case name="ext"><casedef>
        <constantsdef><gravity x="0" y="0" z="0" /></constantsdef>
        <geometry><definition dp="1e-3"><pointmin x="0" y="0" z="0" /><pointmax x="0.02" y="0" z="0.01" /></definition>
        <commands><mainlist><setmksolid mk="1" /><drawbox><point x="0" y="0" z="0" /><size x="0.02" y="0" z="0.01" /></drawbox></mainlist></commands></geometry>
        <materials><material name="steel" E="210e9" nu="0.3" rho="7800" model="plane_strain" /></materials>
        <solids><solid mk="1" material="steel" /></solids>
        <boundaries><fixed name="bottom" mk="1" face="zmin" components="z" /></boundaries>
        </casedef><execution><parameters><parameter key="TimeMax" value="1e-6" /><parameter key="TimeOut" value="1e-6" /></parameters></execution></case>"#;
    let case = parse_case(text, "ext.xml", Path::new("."), &[]).expect("parses");
    let p = build_particles(&case).expect("particles");
    let bc = BoundarySetup::new(&case, &p).expect("BCs");
    let walls = WallParticles::default();
    let n = p.len();
    let mass = case.materials[0].lattice_constants(p.dp).mass;
    let mut r = Lcg(3);
    let u: Vec<[f64; 2]> = (0..n).map(|_| [1e-7 * r.next(), 1e-7 * r.next()]).collect();
    let v: Vec<[f64; 2]> = (0..n).map(|_| [r.next(), r.next()]).collect();
    let f: Vec<[f64; 2]> = (0..n).map(|_| [mass * 1e6 * r.next(), mass * 1e6 * r.next()]).collect();
    let tb = bc.tables(&case, 0.0);
    let fi = ForceInput {
        loads: tb.loads.clone(),
        masks: tb.masks.clone(),
        gravity: case.gravity,
        damping: Damping::Fixed(0.0),
        reductions: false,
        step: 1,
    };
    let ii = IntegrateInput {
        kick: 1e-7,
        drift: 1e-7,
        masks: tb.masks.clone(),
        velocity: tb.velocity.clone(),
    };
    let run = |s: &mut dyn SolidBackend, ext: bool| {
        s.set_state(&u, &v);
        if ext {
            s.set_external_forces(&f).unwrap();
        }
        s.bond_sums();
        s.bond_force(&fi);
        s.integrate(&ii);
        let (u, v, _) = s.motion_acc();
        (u, v)
    };
    let mut cpu = CpuSolid::<f32>::new(&case, &p, &walls, &bc, 1);
    let mut gs = GpuSolid::new(ctx.clone(), &case, &p, &walls, &bc).expect("GPU solid");
    let kernels_before = gs.built_kernels().len();
    let (uc, vc) = run(&mut cpu, true);
    let (ug, vg) = run(&mut gs, true);
    assert_eq!(
        gs.built_kernels().len(),
        kernels_before,
        "the integrate kernel is replaced, not added"
    );
    let raw = gs.raw_state();
    assert_eq!(
        (raw.u.clone(), raw.v.clone()),
        (ug.clone(), vg.clone()),
        "motion_acc() reads u and v"
    );
    assert_eq!(gs.motion_acc().2, raw.acc, "motion_acc() reads the acceleration");
    let mut plain = GpuSolid::new(ctx, &case, &p, &walls, &bc).expect("GPU solid");
    let (_, vn) = run(&mut plain, false);
    // Velocity changes dv = v - v0 (u changes are drift dv, the same check).
    let dv = |w: &[[f64; 2]]| -> Vec<[f64; 4]> { w.iter().zip(&v).map(|(a, b)| [a[0] - b[0], a[1] - b[1], 0.0, 0.0]).collect() };
    let (e, s) = rel_err(&dv(&vg), &dv(&vc), &[0, 1], |_| true);
    let (em, _) = rel_err(&dv(&vn), &dv(&vc), &[0, 1], |_| true);
    let du = |w: &[[f64; 2]]| -> Vec<[f64; 4]> { w.iter().zip(&u).map(|(a, b)| [a[0] - b[0], a[1] - b[1], 0.0, 0.0]).collect() };
    let (eu, _) = rel_err(&du(&ug), &du(&uc), &[0, 1], |_| true);
    let fixed_ok = (0..n)
        .filter(|&i| p.pos[i][1] < 0.5 * p.dp)
        .all(|i| vg[i][1] == 0.0 && vc[i][1] == 0.0);
    println!("external forces: {n} particles, dv GPU vs CPU {e:.2e} (of {s:.3e} m/s), du {eu:.2e}; without the forces {em:.2e}");
    assert!(fixed_ok, "fixed components stay fixed under external forces");
    // Measured on lavapipe: dv 1.3e-7, du 7.3e-8 (f32 rounding).
    assert!(e < 1e-6 && eu < 1e-6, "GPU external forces: dv {e:.2e}, du {eu:.2e}");
    assert!(em > 0.1, "without the forces the step differs by {em:.2e} only");
}

/// The closed floating box (no gravity) with `--backend gpu`, fluid and
/// solid on the device in f32, for 6 ms, with one (E = 1e7 Pa), many
/// (1e9: 18) and a fraction of (1e4: about 20 fluid steps per solid step)
/// solid steps per fluid step: total momentum conserved to float32 rounding
/// (below 1e-6 relative) while the box takes momentum from the water.
#[test]
fn gpu_coupled_box_conserves_momentum() {
    if gpu().is_none() {
        return;
    }
    let (d, xml) = short_box("gpu_fsi_box");
    for e in ["1e7", "1e9", "1e4"] {
        let out = d.join(format!("out_{e}"));
        let g = gencase(xml.to_str().unwrap(), &out, &[("E", e)]);
        assert!(g.status.success(), "gencase: {}", String::from_utf8_lossy(&g.stderr));
        let s = solver(&out, &["--backend", "gpu", "--threads", "2"]);
        assert!(s.status.success(), "solver: {}", String::from_utf8_lossy(&s.stderr));
        let rows = csv(&out.join("Fsi.csv"));
        let p0 = rows[0][6];
        let (dev_x, dev_z, solid_max) = box_momentum_drift(&rows);
        let sub = summary_value(&out, "max_solid_steps_per_fluid_step");
        let (fs, syncs) = (summary_value(&out, "fluid_steps"), summary_value(&out, "synchronisations"));
        println!(
            "GPU FSI box E = {e} Pa (6 ms): {} rows, |dP_x|/P = {dev_x:.2e}, |P_z|/P = {dev_z:.2e}, box momentum up to {solid_max:.3} kg/s, {fs} fluid steps, {syncs} synchronisations, up to {sub} solid steps per fluid step",
            rows.len()
        );
        assert!((p0 - 10.0).abs() < 1e-5, "initial momentum {p0}");
        assert!(rows.len() >= 5, "rows");
        // Measured on lavapipe: 4.3e-8 (1e7), 4.2e-8 (1e9), 7.2e-9 (1e4) in
        // x, below 1e-8 in z; the box takes 2.7 to 5.9 kg/s.
        assert!(dev_x < 1e-6 && dev_z < 1e-6, "momentum not conserved: {dev_x:e} {dev_z:e}");
        assert!(solid_max > 2.0, "the water must push the box: {solid_max}");
        let (fs, syncs, sub): (u64, u64, u64) = (fs.parse().unwrap(), syncs.parse().unwrap(), sub.parse().unwrap());
        match e {
            "1e9" => assert!(sub >= 10, "sub-cycling: {sub}"),
            "1e4" => assert!(fs > 5 * syncs, "several fluid steps per solid step: {fs} vs {syncs}"),
            _ => {}
        }
    }
}

/// The closed box with the Verlet step on the GPU (6 ms, E = 1e7 Pa, an
/// Euler step every 40): across a leapfrog step the leapfrog momentum
/// (P_f^n + P_f^{n-1}) / 2 + P_s^n is conserved, across an Euler step fluid
/// plus solid, both to float32 rounding (the CPU test in tests/fsi.rs holds
/// them to 1e-10 in f64).
#[test]
fn gpu_coupled_box_with_the_verlet_step_exchanges_momentum_pair_by_pair() {
    if gpu().is_none() {
        return;
    }
    let (d, xml) = short_box("gpu_fsi_box_verlet");
    let out = d.join("out");
    let g = gencase(xml.to_str().unwrap(), &out, &[("step", "1")]);
    assert!(g.status.success(), "gencase: {}", String::from_utf8_lossy(&g.stderr));
    let s = solver(&out, &["--backend", "gpu", "--threads", "2"]);
    assert!(s.status.success(), "solver: {}", String::from_utf8_lossy(&s.stderr));
    let rows = csv(&out.join("Fsi.csv"));
    let p0 = rows[0][6];
    let (lf, eu, euler_steps) = verlet_momentum_exchange(&rows);
    let solid_max = rows.iter().map(|r| r[4]).fold(0.0, f64::max);
    println!(
        "GPU FSI box, Verlet (6 ms): {} steps ({euler_steps} Euler steps), leapfrog momentum across leapfrog steps {lf:.2e}, fluid plus solid across Euler steps {eu:.2e}, box up to {solid_max:.3} kg/s",
        rows.len() - 1
    );
    assert!((p0 - 10.0).abs() < 1e-5, "initial momentum {p0}");
    assert!(euler_steps >= 2, "Euler steps {euler_steps}");
    assert!(lf < 1e-6 && eu < 1e-6, "momentum exchange: {lf:e} {eu:e}");
    assert!(solid_max > 2.0, "the water must push the box: {solid_max}");
}
