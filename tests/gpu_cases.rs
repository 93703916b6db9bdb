//! Whole cases on the GPU backend against the CPU backend (both f32) at CI
//! size: case A (static K_I by dynamic relaxation), case C (dynamic K_I
//! history) and case D (dynamic fracture). Needs a GPU adapter (CI: Mesa
//! lavapipe); a missing one fails unless LPMSPH_SKIP_GPU is set.

mod common;
use common::*;
use lpmsph::fracture::{crack_fronts, stress_intensity};
use std::path::{Path, PathBuf};

fn skip() -> bool {
    if std::env::var_os("LPMSPH_SKIP_GPU").is_some() {
        eprintln!("LPMSPH_SKIP_GPU set: GPU case skipped");
        return true;
    }
    false
}

/// gencase + solver on `backend` in its own directory.
fn run(case: &str, name: &str, vars: &[(&str, &str)], backend: &str) -> PathBuf {
    let d = pipeline(case, &format!("{name}_{backend}"), vars, &["--backend", backend]);
    let summary = std::fs::read_to_string(d.join("Run.summary")).unwrap();
    assert!(summary.contains(&format!("backend {backend} f32")), "{summary}");
    d
}

/// (time, K_I) of the first crack in every snapshot.
fn k_history(dir: &Path) -> Vec<(f64, f64)> {
    let case = lpmsph::case::read_case(&dir.join("case.xml"), &[]).unwrap();
    let p = lpmsph::io::particle_file::read(&dir.join("particles.lpm")).unwrap().solid;
    let fronts = crack_fronts(&case, &p);
    lpmsph::io::snapshot::list(dir)
        .iter()
        .map(|f| {
            let s = lpmsph::io::snapshot::read(f).unwrap();
            (s.time, stress_intensity(&fronts[0], &s.fields, p.dp).k_i)
        })
        .collect()
}

#[test]
fn case_a_static_sif_matches_the_cpu() {
    if skip() {
        return;
    }
    let case = "xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml";
    let c = run(case, "gpu_case_a", &[("dp", "1e-4")], "cpu");
    let g = run(case, "gpu_case_a", &[("dp", "1e-4")], "gpu");
    let (kc, kg) = (k_history(&c).last().unwrap().1, k_history(&g).last().unwrap().1);
    println!(
        "case A dp = 0.1 mm: K_I cpu {kc:.6e}, gpu {kg:.6e} ({:+.2e} relative)",
        kg / kc - 1.0
    );
    assert!((kg / kc - 1.0).abs() < 5e-3, "K_I gpu {kg} vs cpu {kc}");
    assert!(summary_value(&g, "relaxation").starts_with("converged"), "GPU relaxation converged");
    assert!(
        (kg / 0.7660e6 - 1.0).abs() < 0.025,
        "GPU K_I {kg} against the reference 0.766 MPa m^0.5"
    );
}

#[test]
fn case_c_dynamic_sif_history_matches_the_cpu() {
    if skip() {
        return;
    }
    let case = "xml_cases/C_dynamic_sif/CaseC_step_Def.xml";
    let c = k_history(&run(case, "gpu_case_c", &[], "cpu"));
    let g = k_history(&run(case, "gpu_case_c", &[], "gpu"));
    assert_eq!(c.len(), g.len(), "same snapshots");
    let kmax = c.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
    let worst = c.iter().zip(&g).map(|(a, b)| (b.1 - a.1).abs() / kmax).fold(0.0, f64::max);
    println!("case C: {} snapshots, largest K_I difference {worst:.2e} of the peak", c.len());
    assert!(kmax > 0.0 && worst < 5e-3, "K_I histories differ by {worst:e} of the peak");
}

#[test]
fn case_d_fracture_matches_the_cpu() {
    if skip() {
        return;
    }
    let case = "xml_cases/D_crack_branching/CaseD_Def.xml";
    let vars = [("dp", "5e-4")];
    let c = run(case, "gpu_case_d", &vars, "cpu");
    let g = run(case, "gpu_case_d", &vars, "gpu");
    let first = |d: &Path| -> u64 {
        let f = summary_value(d, "first_fracture");
        f.split_whitespace().nth(3).unwrap().parse().unwrap()
    };
    let failed = |d: &Path| -> f64 { summary_value(d, "failed_particles").parse().unwrap() };
    let (sc, sg) = (first(&c), first(&g));
    let (nc, ng) = (failed(&c), failed(&g));
    println!("case D dp = 0.5 mm: first fracture at step {sc} (cpu) / {sg} (gpu); failed particles {nc} / {ng}");
    assert_eq!(sc, sg, "first fracture step");
    assert!(nc > 20.0 && (ng / nc - 1.0).abs() < 0.1, "failed particles cpu {nc} gpu {ng}");
    // The same particles until the crack has run: compare the failures of the
    // first half of the failure log.
    let log = |d: &Path| -> Vec<(u64, u64)> {
        std::fs::read_to_string(d.join("Fracture.csv"))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[1].parse().unwrap(), f[4].parse().unwrap())
            })
            .collect()
    };
    let (lc, lg) = (log(&c), log(&g));
    let early = lc.len() / 2;
    let same = lc[..early].iter().filter(|e| lg.contains(e)).count();
    println!("case D: {same} of the first {early} failure rows identical");
    assert!(same as f64 >= 0.9 * early as f64, "{same} of {early} early failures agree");
}

/// Periodic cases through the whole pipeline on the GPU (f32) against
/// the CPU (f64), at dp = L/20: the Poiseuille channel of
/// `xml_cases/poiseuille` (periodic along x) for 0.2 s, the same between
/// mDBC no-slip plates (`PoiseuilleMdbc_Def.xml`), and its Couette
/// flow (the upper plate sliding across the period's end, a moving wall
/// set by the host every step) for 0.1 s, with DBC plates and with mDBC
/// no-slip ones (`CouetteMdbc_Def.xml`: the sliding plate's particles take
/// 2 U - v_g and move on with U, `binding::MOTION`). The same steps; the velocity
/// gauges across the channel, and the one on the period's end, agree
/// within 1e-5 of the Poiseuille centre's velocity (measured 2.6e-7) and
/// within 1e-4 of the Couette plate's speed (measured 1.2e-5: the plate's
/// impulsive start sends pressure waves across the gap, in which the f32
/// rounding grows, as in the piston wavemaker's test).
#[test]
fn periodic_channels_on_the_gpu_match_the_cpu() {
    if skip() {
        return;
    }
    // (case, time, velocity scale of the comparison: the centre's or U, tolerance)
    for (name, tmax, by_plate, tol) in [
        ("Poiseuille", "0.2", false, 1e-5),
        ("PoiseuilleMdbc", "0.2", false, 1e-5),
        ("Couette", "0.1", true, 1e-4),
        ("CouetteMdbc", "0.1", true, 1e-4),
    ] {
        let vars = [("dp0", "5e-5"), ("tmax", tmax), ("tout", "0.05")];
        let case = format!("xml_cases/poiseuille/{name}_Def.xml");
        let cpu = pipeline(&case, &format!("{name}_gpu_case_cpu"), &vars, &["--backend", "cpu"]);
        let gpu = pipeline(&case, &format!("{name}_gpu_case_gpu"), &vars, &["--backend", "gpu"]);
        assert!(summary_value(&gpu, "backend").starts_with("gpu f32 fluid"));
        let (sc, sg): (i64, i64) = (
            summary_value(&cpu, "steps").parse().unwrap(),
            summary_value(&gpu, "steps").parse().unwrap(),
        );
        let (gc, gg) = (csv(&cpu.join("Gauges.csv")), csv(&gpu.join("Gauges.csv")));
        assert_eq!(gc.len(), gg.len(), "{name}: gauge rows");
        // vx of the 8 gauges (columns 1, 3, ..., 15), against the centre's.
        let (a, b) = (gc.last().unwrap(), gg.last().unwrap());
        let scale = if by_plate { 1e-3 } else { a[7] };
        let worst = (0..8).map(|k| ((a[1 + 2 * k] - b[1 + 2 * k]) / scale).abs()).fold(0.0, f64::max);
        println!(
            "{name} L/20 to {tmax} s: {sc} CPU steps, {sg} GPU steps; velocity gauges within {worst:.2e} of {scale:.5e} m/s; on the period's end {:.5e} (GPU) against {:.5e} (CPU)",
            b[15], a[15]
        );
        assert!((sc - sg).abs() <= 1, "{name}: steps {sc} vs {sg}");
        assert!(a[7] > 0.0, "{name}: the flow has started: {}", a[7]);
        assert!(worst < tol, "{name}: velocity gauges differ by {worst:e}");
    }
}

/// The fluid-only pipeline on the GPU (f32) against the CPU (f64): the
/// hydrostatic tank for 0.1 s takes the same variable steps and its gauges
/// agree (measured: 1144 steps each, bottom pressure within 3e-6).
#[test]
fn tank_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let vars = [("tmax", "0.1"), ("tout", "0.02")];
    let case = "xml_cases/hydrostatic_tank/Tank_Def.xml";
    let cpu = pipeline(case, "tank_gpu_case_cpu", &vars, &["--backend", "cpu"]);
    let gpu = pipeline(case, "tank_gpu_case_gpu", &vars, &["--backend", "gpu"]);
    assert!(
        summary_value(&gpu, "backend").starts_with("gpu f32 fluid"),
        "{}",
        summary_value(&gpu, "backend")
    );
    let (sc, sg): (i64, i64) = (
        summary_value(&cpu, "steps").parse().unwrap(),
        summary_value(&gpu, "steps").parse().unwrap(),
    );
    let (gc, gg) = (csv(&cpu.join("Gauges.csv")), csv(&gpu.join("Gauges.csv")));
    let worst = gc.iter().zip(&gg).map(|(a, b)| ((a[1] - b[1]) / a[1]).abs()).fold(0.0, f64::max);
    let surface = gc.iter().zip(&gg).map(|(a, b)| (a[2] - b[2]).abs()).fold(0.0, f64::max);
    println!(
        "tank 0.1 s: {sc} CPU steps, {sg} GPU steps; bottom pressure worst relative difference {worst:.2e}, free surface {surface:.2e} m"
    );
    assert!((sc - sg).abs() <= 1, "steps {sc} vs {sg}");
    assert_eq!(gc.len(), gg.len(), "gauge rows");
    assert!(worst < 1e-4, "pressure gauges differ by {worst:e}");
    assert!(
        surface <= 0.0025 + 1e-12,
        "free surface differs by {surface} (one dp/4 step at most)"
    );
    assert!(gpu.join("vtk/PartFluid_0005.vtu").exists(), "6 fluid snapshots");
}

/// The piston wavemaker (a moving boundary, DualSPHysics <motion>) on the
/// GPU against the CPU over its first 0.05 s (300 Verlet steps): the same
/// steps (within one), the momentum and kinetic energy of the water within
/// 5e-3 (measured 2.1e-3 and 6.6e-4: the piston's impulsive start fills
/// the water with pressure waves, in which the f32 positions of a 4 m
/// flume, 4.8e-7 m apart at its far end, leave velocity differences of
/// 4e-4 m/s after 180 steps; the symplectic step gives 7e-4 and 1e-4), and
/// the piston where its motion law puts it, x0 + A sin(2 pi t), on both.
#[test]
fn moving_piston_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let case = "xml_cases/wavemaker/Wavemaker_Def.xml";
    let extra = |b: &'static str| ["--backend", b, "--time-max", "0.05"];
    let cpu = pipeline(case, "piston_gpu_case_cpu", &[], &extra("cpu"));
    let gpu = pipeline(case, "piston_gpu_case_gpu", &[], &extra("gpu"));
    let (sc, sg): (i64, i64) = (
        summary_value(&cpu, "steps").parse().unwrap(),
        summary_value(&gpu, "steps").parse().unwrap(),
    );
    let last = |d: &Path| csv(&d.join("RunFluid.csv")).last().unwrap().clone();
    let (rc, rg) = (last(&cpu), last(&gpu));
    let piston = |d: &Path| {
        let r = lpmsph::io::restart::read(d).unwrap();
        let fl = r.fluid.unwrap();
        let parts = lpmsph::io::particle_file::read(&d.join("particles.lpm")).unwrap();
        let nf = parts.fluid.len();
        let moved: Vec<[f64; 2]> = (0..parts.walls.len())
            .filter(|&j| parts.walls.mk[j] == 10)
            .map(|j| {
                [
                    fl.state.pos[nf + j][0] - parts.walls.pos[j][0],
                    fl.state.pos[nf + j][1] - parts.walls.pos[j][1],
                ]
            })
            .collect();
        (fl.counters.0, moved)
    };
    let ((tc, pc), (tg, pg)) = (piston(&cpu), piston(&gpu));
    println!(
        "piston to 0.05 s: {sc} CPU steps, {sg} GPU steps; momentum x {:.6e} / {:.6e} kg/s, kinetic energy {:.6e} / {:.6e} J/m; piston displacement {:?} at {tc} s / {:?} at {tg} s",
        rc[4], rg[4], rc[3], rg[3], pc[0], pg[0]
    );
    assert!((sc - sg).abs() <= 1, "steps {sc} vs {sg}");
    for (k, what) in [(3, "kinetic energy"), (4, "momentum x")] {
        assert!(
            rc[k] > 0.0 && ((rg[k] - rc[k]) / rc[k]).abs() < 5e-3,
            "{what} {} vs {}",
            rg[k],
            rc[k]
        );
    }
    assert!(
        pc.len() == 75 && pc.len() == pg.len(),
        "{} and {} piston particles",
        pc.len(),
        pg.len()
    );
    let law = |t: f64| 0.02 * (2.0 * std::f64::consts::PI * t).sin();
    for (c, g) in pc.iter().zip(&pg) {
        assert!(
            (c[0] - law(tc)).abs() < 1e-7 && c[1] == 0.0,
            "CPU piston moved by {c:?}, the law {}",
            law(tc)
        );
        assert!(
            (g[0] - law(tg)).abs() < 1e-6 && g[1].abs() < 1e-6,
            "GPU piston moved by {g:?}, the law {}",
            law(tg)
        );
    }
}

/// The coupled step with DualSPHysics' Verlet on the GPU: case F (cracked
/// Rahimi plate) at Dp = 2 mm for 5 ms, GPU against CPU. The same fluid
/// steps (within one) and the plate's mid-span deflection within 1e-4 at
/// every probe sample after 1 ms (measured on lavapipe: 556 steps on both,
/// 6.1e-6).
#[test]
fn coupled_verlet_plate_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let case = "xml_cases/F_rahimi_plate/RahimiCrack_Def.xml";
    let vars = [("dp", "2e-3"), ("tmax", "0.005"), ("step", "1")];
    let cpu = pipeline(case, "rahimi_verlet_gpu_case_cpu", &vars, &["--backend", "cpu"]);
    let gpu = pipeline(case, "rahimi_verlet_gpu_case_gpu", &vars, &["--backend", "gpu"]);
    let steps = |d: &Path| -> i64 { summary_value(d, "fluid_steps").parse().unwrap() };
    let (sc, sg) = (steps(&cpu), steps(&gpu));
    let probe = |d: &Path| {
        csv(&d.join("Probe_mid_low.csv"))
            .into_iter()
            .filter(|r| r.len() >= 3 && r[0].is_finite())
            .map(|r| (r[0], r[2]))
            .collect::<Vec<_>>()
    };
    let (pc, pg) = (probe(&cpu), probe(&gpu));
    assert!(pc.len() > 10 && pc.len() == pg.len(), "{} and {} probe rows", pc.len(), pg.len());
    let worst = pc
        .iter()
        .zip(&pg)
        .filter(|(c, _)| c.0 > 1e-3)
        .map(|(c, g)| {
            assert!((c.0 - g.0).abs() < 1e-9, "probe times {} and {}", c.0, g.0);
            ((g.1 - c.1) / c.1).abs()
        })
        .fold(0.0, f64::max);
    let last = (pc.last().unwrap(), pg.last().unwrap());
    println!(
        "case F, Verlet, Dp = 2 mm, 5 ms: {sc} CPU and {sg} GPU fluid steps; mid-span deflection {:.4e} / {:.4e} m at {} s; worst difference after 1 ms {worst:.2e}",
        last.0 .1, last.1 .1, last.0 .0
    );
    assert!((sc - sg).abs() <= 1, "fluid steps {sc} vs {sg}");
    assert!(last.0 .1 < -1e-4, "the plate deflects: {}", last.0 .1);
    assert!(worst < 1e-4, "GPU deflection {worst:.2e} off the CPU's");
}

/// mDBC walls that move and turn, on the GPU against the CPU: the box of
/// `xml_cases/hydrostatic_tank/TurningBoxMdbc_Def.xml` between no-slip
/// walls at dp = 0.02 m waits 0.05 s and turns 45 degrees by 0.3 s, its
/// ghost-node vectors turned by the host at every step
/// (`GpuFluid::set_solid_normals`), its particles taking 2 v_wall - v_g
/// and moving on with v_wall (`binding::MOTION`). The same steps; at every
/// gauge row the fluid's force on the box within 1e-3 of its buoyancy
/// (98.1 N/m), the pressure below it within 1e-4 of its value, and the
/// velocity 0.02 m off its right face (where the no-slip ghost nodes read
/// the stirred fluid) within 1e-3 of the box's corner speed.
#[test]
fn turning_mdbc_box_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let vars = [("dp", "0.02"), ("t0", "0.05"), ("tmax", "0.3"), ("tout", "0.1"), ("slip", "2")];
    let case = "xml_cases/hydrostatic_tank/TurningBoxMdbc_Def.xml";
    let cpu = pipeline(case, "turning_box_gpu_case_cpu", &vars, &["--backend", "cpu"]);
    let gpu = pipeline(case, "turning_box_gpu_case_gpu", &vars, &["--backend", "gpu"]);
    assert!(summary_value(&gpu, "backend").starts_with("gpu f32 fluid"));
    let (sc, sg): (i64, i64) = (
        summary_value(&cpu, "steps").parse().unwrap(),
        summary_value(&gpu, "steps").parse().unwrap(),
    );
    let (gc, gg) = (csv(&cpu.join("Gauges.csv")), csv(&gpu.join("Gauges.csv")));
    assert_eq!(gc.len(), gg.len(), "gauge rows");
    // Columns: time, Box fx, Box fz, p_below, v_right vx, vz.
    let corner = std::f64::consts::PI * 0.05 * 2f64.sqrt();
    let (mut force, mut press, mut vel, mut vmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (a, b) in gc.iter().zip(&gg) {
        force = force.max((a[1] - b[1]).hypot(a[2] - b[2]) / 98.1);
        press = press.max((a[3] - b[3]).abs() / a[3].abs());
        vel = vel.max((a[4] - b[4]).hypot(a[5] - b[5]) / corner);
        vmax = vmax.max(a[4].hypot(a[5]));
    }
    let last = gc.last().unwrap();
    println!(
        "turning mDBC box, no-slip, dp 0.02 m, 0.3 s: {sc} CPU steps, {sg} GPU steps; force on the box within {force:.2e} of 98.1 N/m, pressure below it within {press:.2e}, velocity off its face (up to {vmax:.4} m/s) within {vel:.2e} of the corner speed {corner:.4} m/s; CPU force at the end ({:.3}, {:.3}) N/m",
        last[1], last[2]
    );
    assert!((sc - sg).abs() <= 1, "steps {sc} vs {sg}");
    assert!(last[2] > 80.0, "the water buoys the box up: {}", last[2]);
    assert!(vmax > 0.01, "the box stirs the water: {vmax} m/s");
    assert!(force < 1e-3, "force on the box differs by {force:e}");
    assert!(press < 1e-4, "pressure below the box differs by {press:e}");
    assert!(vel < 1e-3, "velocity off the box differs by {vel:e}");
}

/// A floating-body case run on the CPU (`<name>_cpu`) and on the GPU
/// (`<name>_gpu`, asserted to be the f32 GPU fluid): the GPU run's
/// directory, both step counts and both last rows of Floating.csv.
fn floating_on_both(case: &str, name: &str) -> (std::path::PathBuf, i64, i64, Vec<f64>, Vec<f64>) {
    let cpu = pipeline(case, &format!("{name}_cpu"), &[], &["--backend", "cpu"]);
    let gpu = pipeline(case, &format!("{name}_gpu"), &[], &["--backend", "gpu"]);
    assert!(summary_value(&gpu, "backend").starts_with("gpu f32 fluid"));
    let steps = |d: &std::path::Path| -> i64 { summary_value(d, "steps").parse().unwrap() };
    let last = |d: &std::path::Path| csv(&d.join("Floating.csv")).pop().expect("a row of Floating.csv");
    (gpu.clone(), steps(&cpu), steps(&gpu), last(&cpu), last(&gpu))
}

/// Floating bodies on the GPU (f32; the host moves the bodies from the
/// impulse the device returns each step) against the CPU (f64): the
/// momentum case of `xml_cases/floating` (a water block dragging a box
/// along, no gravity, 0.05 s): the same steps, the box's velocity within
/// 1e-4 of the water's start speed, and on the GPU too the momentum of
/// fluid plus box within 1e-5 of its start.
#[test]
fn floating_body_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let (gpu, sc, sg, a, b) = floating_on_both("xml_cases/floating/FloatingMomentum_Def.xml", "floating_gpu_case");
    let dv = ((a[3] - b[3]).powi(2) + (a[4] - b[4]).powi(2)).sqrt() / 1.118;
    let run = csv(&gpu.join("RunFluid.csv"));
    let mass = 800.0 * 60.0 * 1e-4;
    let r = run.last().unwrap();
    let drift = ((r[4] + mass * b[3] - 54.0).powi(2) + (r[5] + mass * b[4] - 27.0).powi(2)).sqrt() / 60.4;
    println!(
        "floating box, CPU {sc} steps, GPU {sg}: box velocity ({:.6}, {:.6}) CPU, ({:.6}, {:.6}) GPU, within {dv:.2e} of the water's speed; GPU momentum within {drift:.2e}",
        a[3], a[4], b[3], b[4]
    );
    assert!((sc - sg).abs() <= 1, "steps {sc} vs {sg}");
    assert!(dv < 1e-4, "box velocity differs by {dv:e}");
    assert!(drift < 1e-5, "GPU momentum drift {drift:e}");
}

/// The floating bodies' contact (RigidAlgorithm 1: the non-fluid pairs of
/// override CONTACT in sph_interaction.wgsl) on the GPU against the CPU:
/// the two boxes of `xml_cases/floating/FloatingCollision_Def.xml` collide
/// off-centre and bounce apart. The same steps (800); after the blow every
/// velocity within 1e-5 m/s and every angular velocity within 1e-4 rad/s
/// of the CPU's (measured 7.4e-8 and 6.2e-6; without the contact pairs the
/// boxes pass into each other and the run stops), and
/// on the GPU too the bodies' momentum within 1e-5 of its start (5, 0)
/// kg m/s per metre.
#[test]
fn floating_collision_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let (_, sc, sg, a, b) = floating_on_both("xml_cases/floating/FloatingCollision_Def.xml", "floating_collision");
    // Per body k: vx, vz at columns 3 + 9 k, 4 + 9 k; omega at 6 + 9 k.
    let dv = [3, 4, 12, 13].iter().map(|&c| (a[c] - b[c]).abs()).fold(0.0f64, f64::max);
    let dw = [6, 15].iter().map(|&c| (a[c] - b[c]).abs()).fold(0.0f64, f64::max);
    let drift = ((10.0 * b[3] + 5.0 * b[12] - 5.0).powi(2) + (10.0 * b[4] + 5.0 * b[13]).powi(2)).sqrt() / 5.0;
    println!(
        "colliding boxes, CPU {sc} steps, GPU {sg}: velocities after the blow within {dv:.2e} m/s, angular velocities within {dw:.2e} rad/s (CPU box 2 at {:.5} m/s, {:.4} rad/s); GPU momentum within {drift:.2e}",
        a[12], a[15]
    );
    assert!(a[3] < 0.0 && a[12] > 1.0, "the boxes bounce apart on the CPU");
    assert!((sc - sg).abs() <= 1, "steps {sc} vs {sg}");
    assert!(dv < 1e-5, "velocities differ by {dv:e}");
    assert!(dw < 1e-4, "angular velocities differ by {dw:e}");
    assert!(drift < 1e-5, "GPU momentum drift {drift:e}");
}

/// A `<motion>` wall in a coupled case on the GPU against the CPU: the
/// piston of `xml_cases/piston_plate` at dp = 0.01 m pushes 1 cm in 0.1 s (0.2 s run)
/// from the start, squeezing the water over the elastic floor plate (the
/// host places the piston's particles before the solid's dummies at every
/// synchronisation). The same fluid steps; the fluid's force on the plate
/// (Fsi.csv) and on the piston (Gauges.csv) at every row after 10 ms
/// within 1e-3 of the CPU's.
#[test]
fn coupled_piston_on_the_gpu_matches_the_cpu() {
    if skip() {
        return;
    }
    let case = "xml_cases/piston_plate/PistonPlate_Def.xml";
    let vars = [("dp", "0.01"), ("wait", "0"), ("T", "0.1"), ("D", "0.01"), ("tmax", "0.2")];
    let cpu = pipeline(case, "piston_plate_gpu_case_cpu", &vars, &["--backend", "cpu"]);
    let gpu = pipeline(case, "piston_plate_gpu_case_gpu", &vars, &["--backend", "gpu"]);
    let steps = |d: &Path| -> i64 { summary_value(d, "fluid_steps").parse().unwrap() };
    let (sc, sg) = (steps(&cpu), steps(&gpu));
    let worst = |file: &str, col: usize| {
        let (c, g) = (csv(&cpu.join(file)), csv(&gpu.join(file)));
        assert!(c.len() > 10 && c.len() == g.len(), "{file}: {} and {} rows", c.len(), g.len());
        let scale = c.iter().map(|r| r[col].abs()).fold(0.0, f64::max);
        c.iter()
            .zip(&g)
            .filter(|(a, _)| a[0] > 0.01)
            .map(|(a, b)| {
                assert!((a[0] - b[0]).abs() < 1e-9, "{file}: times {} and {}", a[0], b[0]);
                (a[col] - b[col]).abs() / scale
            })
            .fold(0.0, f64::max)
    };
    let (plate, piston) = (worst("Fsi.csv", 10), worst("Gauges.csv", 2));
    println!("coupled piston, dp = 0.01 m, 0.2 s: {sc} CPU and {sg} GPU fluid steps; worst difference after 10 ms: plate load {plate:.2e}, piston force {piston:.2e}");
    assert!((sc - sg).abs() <= 1, "fluid steps {sc} vs {sg}");
    assert!(
        plate < 1e-3 && piston < 1e-3,
        "GPU forces off the CPU's: plate {plate:.2e}, piston {piston:.2e}"
    );
}
