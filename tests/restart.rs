//! Restarts (`lpmsph-solver --restart`): a run stopped at an output and
//! continued from its `Restart.bin` must give the outputs of the run that
//! was never stopped, bit for bit (every CSV but its wall-time column,
//! every snapshot, every .vtu and .pvd), on the solid, fluid and coupled
//! paths, on the CPU and on the GPU. Rows and snapshots a killed run wrote
//! after its checkpoint are cut off. What a restart cannot continue is a
//! one-line error.

mod common;
use common::*;
use std::path::Path;
use std::process::Output;

/// The output files directly in `dir`, sorted (the run's own; not the
/// wall-time-bearing `Run.summary`, `Restart.bin` and `Run.log`).
fn outputs_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !["Run.summary", "Restart.bin", "Run.log"].contains(&n.as_str()) && !n.ends_with(".tmp"))
        .collect();
    names.sort();
    names
}

/// Every output file of `a` (top level, data/, vtk/) is in `b` with the same
/// bytes; in `Run.csv` and `RunFluid.csv` the wall-time column is left out.
/// `Run.summary` and `Restart.bin` hold wall times and are not compared.
fn assert_same_outputs(a: &Path, b: &Path) {
    let mut compared = 0;
    for sub in ["", "data", "vtk"] {
        let (da, db) = (a.join(sub), b.join(sub));
        if !da.exists() {
            continue;
        }
        let (names, other) = (outputs_in(&da), outputs_in(&db));
        assert_eq!(names, other, "{}: the two runs wrote different files", db.display());
        for n in &names {
            let (fa, fb) = (std::fs::read(da.join(n)).unwrap(), std::fs::read(db.join(n)).unwrap());
            if n == "Run.csv" || n == "RunFluid.csv" {
                let drop_wall = |t: &[u8]| -> Vec<String> {
                    String::from_utf8_lossy(t)
                        .lines()
                        .map(|l| l.rsplit_once(',').map(|x| x.0).unwrap_or(l).to_string())
                        .collect()
                };
                assert_eq!(
                    drop_wall(&fa),
                    drop_wall(&fb),
                    "{}: differs (wall time left out)",
                    db.join(n).display()
                );
            } else {
                assert!(fa == fb, "{}: differs from {}", db.join(n).display(), da.join(n).display());
            }
            compared += 1;
        }
    }
    assert!(compared > 5, "only {compared} files compared");
}

fn ok(o: &Output, what: &str) {
    assert!(o.status.success(), "{what} failed: {}", String::from_utf8_lossy(&o.stderr));
}

/// Runs `case` once to `t_end` and once stopped at `t_stop` then continued
/// with --restart (after `damage` has played a killed run's leftovers);
/// returns the two run directories.
fn straight_and_restarted(
    case: &str,
    name: &str,
    vars: &[(&str, &str)],
    extra: &[&str],
    t_stop: &str,
    t_end: &str,
    damage: impl Fn(&Path),
) -> (std::path::PathBuf, std::path::PathBuf) {
    let d = scratch(name);
    ok(&gencase(case, &d, vars), "gencase");
    let (a, b) = (d.join("straight"), d.join("restarted"));
    let with = |out: &Path, more: &[&str]| {
        let mut args: Vec<&str> = vec!["--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        args.extend_from_slice(more);
        solver(&d, &args)
    };
    ok(&with(&a, &["--time-max", t_end]), "the straight run");
    ok(&with(&b, &["--time-max", t_stop]), "the first segment");
    damage(&b);
    let o = with(&b, &["--restart", "--time-max", t_end]);
    ok(&o, "the restart");
    let summary = std::fs::read_to_string(b.join("Run.summary")).unwrap();
    assert!(summary.contains("restarted_from t "), "{summary}");
    (a, b)
}

/// A CPU run on 1 thread straight to `t_end`, and stopped at `t_stop`,
/// killed (leftovers) and continued: the same outputs bit for bit.
fn cpu_continues_bit_for_bit(case: &str, name: &str, vars: &[(&str, &str)], t_stop: &str, t_end: &str) {
    let (a, b) = straight_and_restarted(case, name, vars, &["--backend", "cpu", "--threads", "1"], t_stop, t_end, leftovers);
    assert_same_outputs(&a, &b);
}

/// What a run killed after its checkpoint leaves: CSV rows and a snapshot
/// written after it.
fn leftovers(dir: &Path) {
    use std::io::Write;
    for f in [
        "Run.csv",
        "Fracture.csv",
        "Probe_mid_low.csv",
        "Fsi.csv",
        "Gauges.csv",
        "RunFluid.csv",
    ] {
        if let Ok(mut w) = std::fs::OpenOptions::new().append(true).open(dir.join(f)) {
            writeln!(w, "9.9e9,written after the checkpoint by the killed run").unwrap();
        }
    }
    if dir.join("data").exists() {
        std::fs::write(dir.join("data/Part_0999.bin"), b"half a snapshot").unwrap();
    }
}

#[test]
fn restart_continues_a_fracturing_solid_run_bit_for_bit() {
    // Case D at Dp = 1 mm: the crack starts before the stop (26.5 us) and
    // runs on after it; both precisions.
    for prec in ["f32", "f64"] {
        let (a, b) = straight_and_restarted(
            "xml_cases/D_crack_branching/CaseD_Def.xml",
            &format!("restart_solid_{prec}"),
            &[("dp", "1e-3")],
            &["--backend", "cpu", "--threads", "1", "--precision", prec],
            "3.5e-5",
            "5e-5",
            leftovers,
        );
        assert_same_outputs(&a, &b);
        let rows = csv(&b.join("Fracture.csv"));
        assert!(
            rows.iter().any(|r| r[0] < 3.5e-5) && rows.iter().any(|r| r[0] > 3.5e-5),
            "{prec}: failures on both sides of the restart expected: {rows:?}"
        );
    }
}

#[test]
fn restart_continues_a_coupled_fsi_run_bit_for_bit() {
    // Case F (cracked plate) at Dp = 2 mm: fluid, solid, coupling schedule,
    // gauges, probes and reactions across the restart.
    let (a, b) = straight_and_restarted(
        "xml_cases/F_rahimi_plate/RahimiCrack_Def.xml",
        "restart_fsi",
        &[("dp", "0.002"), ("tout", "0.001")],
        &["--backend", "cpu", "--threads", "1"],
        "0.002",
        "0.004",
        leftovers,
    );
    assert_same_outputs(&a, &b);
    assert!(csv(&b.join("Fsi.csv")).len() > 10, "Fsi.csv rows expected every 0.2 ms");
}

/// The coupled case with the Verlet step (StepAlgorithm 1): the checkpoint
/// holds the fluid one step back, the solid dummies included, and the
/// Euler steps fall where the straight run has them (2 ms: 888 fluid
/// steps, 22 of them Euler steps).
#[test]
fn restart_continues_a_coupled_verlet_run_bit_for_bit() {
    let (a, b) = straight_and_restarted(
        "xml_cases/F_rahimi_plate/RahimiCrack_Def.xml",
        "restart_fsi_verlet",
        &[("dp", "0.002"), ("tout", "0.001"), ("step", "1")],
        &["--backend", "cpu", "--threads", "1"],
        "0.002",
        "0.004",
        leftovers,
    );
    assert_same_outputs(&a, &b);
    let case = std::fs::read_to_string(a.parent().unwrap().join("case.xml")).unwrap();
    assert!(case.contains(r#"key="StepAlgorithm" value="1""#), "the Verlet case");
}

#[test]
fn restart_continues_a_fluid_run_bit_for_bit() {
    cpu_continues_bit_for_bit(
        "xml_cases/dam_break/DamBreak_Def.xml",
        "restart_fluid",
        &[("dp", "0.005")],
        "0.04",
        "0.08",
    );
}

/// A Verlet run (StepAlgorithm 1) continues bit for bit: the checkpoint
/// holds the velocities and densities one step back, and the step count
/// places the Euler steps (every 40) where the straight run has them.
#[test]
fn restart_continues_a_verlet_fluid_run_bit_for_bit() {
    cpu_continues_bit_for_bit(
        "xml_cases/dam_break/DamBreak_Def.xml",
        "restart_verlet",
        &[("dp", "0.005"), ("step", "verlet")],
        "0.04",
        "0.08",
    );
}

/// A run with a moving boundary (DualSPHysics <motion>: the piston of
/// xml_cases/wavemaker) continues bit for bit: the piston's place comes
/// from its motion law at every step, the fluid from the checkpoint.
#[test]
fn restart_continues_a_moving_boundary_run_bit_for_bit() {
    cpu_continues_bit_for_bit("xml_cases/wavemaker/Wavemaker_Def.xml", "restart_motion", &[], "0.25", "0.5");
}

/// A coupled run with a `<motion>` wall (xml_cases/piston_plate at
/// dp = 0.01 m, the piston's stroke of 1 cm over 0.2 s from the start)
/// continues bit for bit across a stop in the middle of the stroke: the
/// piston from its motion law, the solid's dummies' predicted velocity from
/// the restored fluid step and forces.
#[test]
fn restart_continues_a_coupled_moving_wall_run_bit_for_bit() {
    let (a, b) = straight_and_restarted(
        "xml_cases/piston_plate/PistonPlate_Def.xml",
        "restart_fsi_motion",
        &[("dp", "0.01"), ("wait", "0"), ("T", "0.2"), ("D", "0.01")],
        &["--backend", "cpu", "--threads", "1"],
        "0.1",
        "0.2",
        leftovers,
    );
    assert_same_outputs(&a, &b);
    assert!(csv(&b.join("Fsi.csv")).len() > 15, "Fsi.csv rows expected every 10 ms");
}

#[test]
fn restart_keeps_the_rows_of_gauges_with_intervals_of_their_own() {
    // DamBreakDS_Def.xml: one gauge at every output (10 ms), one every 5 ms
    // (its own DualSPHysics <computedt>); stopped at 0.03 s, continued to
    // 0.06 s, the same Gauges.csv and every other output as a straight run.
    let (a, b) = straight_and_restarted(
        "xml_cases/dam_break/DamBreakDS_Def.xml",
        "restart_ds_gauges",
        &[],
        &["--backend", "cpu", "--threads", "1"],
        "0.03",
        "0.06",
        leftovers,
    );
    assert_same_outputs(&a, &b);
    let rows = std::fs::read_to_string(b.join("Gauges.csv")).unwrap().lines().count() - 1;
    assert_eq!(rows, 13, "rows every 5 ms from 0 to 0.06 s");
}

#[test]
fn gpu_restart_continues_solid_fluid_and_coupled_runs_bit_for_bit() {
    if gpu().is_none() {
        return;
    }
    let (a, b) = straight_and_restarted(
        "xml_cases/D_crack_branching/CaseD_Def.xml",
        "restart_gpu_solid",
        &[("dp", "1e-3")],
        &["--backend", "gpu"],
        "2.5e-5",
        "5e-5",
        leftovers,
    );
    assert_same_outputs(&a, &b);
    let (a, b) = straight_and_restarted(
        "xml_cases/dam_break/DamBreak_Def.xml",
        "restart_gpu_fluid",
        &[("dp", "0.005")],
        &["--backend", "gpu"],
        "0.02",
        "0.06",
        leftovers,
    );
    assert_same_outputs(&a, &b);
    // The coupled case, as a long GPU run split into calls would be, with
    // either step.
    for (name, step) in [("restart_gpu_fsi", "2"), ("restart_gpu_fsi_verlet", "1")] {
        let (a, b) = straight_and_restarted(
            "xml_cases/F_rahimi_plate/RahimiCrack_Def.xml",
            name,
            &[("dp", "0.002"), ("tout", "0.0005"), ("step", step)],
            &["--backend", "gpu"],
            "0.001",
            "0.002",
            leftovers,
        );
        assert_same_outputs(&a, &b);
    }
}

/// The solver's error: exactly one line, non-zero exit.
fn one_line_error(o: &Output) -> String {
    assert!(!o.status.success(), "expected a failure: {}", String::from_utf8_lossy(&o.stdout));
    let e = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert_eq!(e.lines().count(), 1, "one line expected: {e}");
    e
}

#[test]
fn restart_refuses_what_it_cannot_continue() {
    let d = pipeline(
        "xml_cases/D_crack_branching/CaseD_Def.xml",
        "restart_errors",
        &[("dp", "2e-3")],
        &["--backend", "cpu", "--time-max", "1e-5"],
    );
    // A finished run: nothing to continue without a later --time-max.
    let e = one_line_error(&solver(&d, &["--backend", "cpu", "--restart", "--time-max", "1e-5"]));
    assert!(e.contains("Restart.bin") && e.contains("nothing to continue"), "{e}");
    // Another precision.
    let e = one_line_error(&solver(&d, &["--backend", "cpu", "--restart", "--precision", "f64"]));
    assert!(e.contains("--precision f32"), "{e}");
    // A CSV cut short since the checkpoint.
    let run_csv = std::fs::read_to_string(d.join("Run.csv")).unwrap();
    std::fs::write(d.join("Run.csv"), &run_csv[..run_csv.len() / 2]).unwrap();
    let e = one_line_error(&solver(&d, &["--backend", "cpu", "--restart"]));
    assert!(e.contains("Run.csv") && e.contains("changed since"), "{e}");
    // Another case's restart file.
    let other = pipeline(
        "xml_cases/dam_break/DamBreak_Def.xml",
        "restart_errors_other",
        &[("dp", "0.01")],
        &["--time-max", "0.01"],
    );
    std::fs::copy(d.join("Restart.bin"), other.join("Restart.bin")).unwrap();
    let e = one_line_error(&solver(&other, &["--restart"]));
    assert!(e.contains("written by a run of case 'CaseD'"), "{e}");
    // No restart file at all.
    let fresh = scratch("restart_errors_fresh");
    ok(
        &gencase("xml_cases/D_crack_branching/CaseD_Def.xml", &fresh, &[("dp", "2e-3")]),
        "gencase",
    );
    let e = one_line_error(&solver(&fresh, &["--restart"]));
    assert!(e.contains("Restart.bin") && e.contains("cannot read"), "{e}");
    // A time that is not one.
    let e = one_line_error(&solver(&fresh, &["--time-max", "0"]));
    assert!(e.contains("--time-max"), "{e}");
    // A corrupt restart file: cut after its header, ...
    std::fs::write(fresh.join("Restart.bin"), b"LPMSPHRS\x04\x00\x00\x00").unwrap();
    let e = one_line_error(&solver(&fresh, &["--restart"]));
    assert!(e.contains("Restart.bin") && e.contains("truncated"), "{e}");
    // ... or a real one with a byte changed in the middle of the state
    // (refused by its checksum, not continued from wrong numbers), ...
    let mut bytes = std::fs::read(d.join("Restart.bin")).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 0x01;
    std::fs::write(fresh.join("Restart.bin"), &bytes).unwrap();
    let e = one_line_error(&solver(&fresh, &["--restart"]));
    assert!(
        e.contains("Restart.bin") && e.contains("checksum mismatch") && e.contains("damaged"),
        "{e}"
    );
    // ... or one of the previous format (no checksum).
    bytes[k] ^= 0x01;
    bytes[8..12].copy_from_slice(&1u32.to_le_bytes());
    std::fs::write(fresh.join("Restart.bin"), &bytes).unwrap();
    let e = one_line_error(&solver(&fresh, &["--restart"]));
    assert!(e.contains("restart file version 1, this build reads version 4"), "{e}");
}

/// Periodic runs continue bit for bit (xml_cases/poiseuille, periodic along
/// x, at dp = L/20): the Poiseuille channel (the period from the case, the
/// wrapped positions from the checkpoint) and the Couette flow (its plate
/// sliding across the period's end, placed by its motion law and wrapped).
#[test]
fn restart_continues_a_periodic_run_bit_for_bit() {
    for name in ["Poiseuille", "Couette"] {
        cpu_continues_bit_for_bit(
            &format!("xml_cases/poiseuille/{name}_Def.xml"),
            &format!("restart_periodic_{name}"),
            &[("dp0", "5e-5")],
            "0.05",
            "0.1",
        );
    }
}

/// mDBC runs continue bit for bit: the walls' normals come from the case,
/// their densities from the checkpoint, and each step's correction from
/// the fluid (the dam break with no-slip walls, both integrators, and the
/// Poiseuille channel between mDBC plates, periodic along x).
#[test]
fn restart_continues_an_mdbc_run_bit_for_bit() {
    for step in ["symplectic", "verlet"] {
        cpu_continues_bit_for_bit(
            "xml_cases/dam_break/DamBreakMdbc_Def.xml",
            &format!("restart_mdbc_{step}"),
            &[("dp", "0.005"), ("slip", "2"), ("step", step)],
            "0.04",
            "0.08",
        );
    }
    cpu_continues_bit_for_bit(
        "xml_cases/poiseuille/PoiseuilleMdbc_Def.xml",
        "restart_mdbc_poiseuille",
        &[("dp0", "5e-5")],
        "0.05",
        "0.1",
    );
}

/// mDBC walls that move and turn continue bit for bit: their ghost-node
/// vectors are turned again from the case's at every step, and their
/// own velocities come from the motion or the body, not from the
/// checkpoint's no-slip ones (the Couette plate sliding between mDBC
/// no-slip plates; the box turning between mDBC walls, its snapshots'
/// `Ghost` included; the floating box with mDBC walls, rocking).
#[test]
fn restart_continues_a_moving_mdbc_run_bit_for_bit() {
    cpu_continues_bit_for_bit(
        "xml_cases/poiseuille/CouetteMdbc_Def.xml",
        "restart_mdbc_couette",
        &[("dp0", "5e-5")],
        "0.05",
        "0.1",
    );
    cpu_continues_bit_for_bit(
        "xml_cases/hydrostatic_tank/TurningBoxMdbc_Def.xml",
        "restart_mdbc_turning_box",
        &[("dp", "0.02"), ("t0", "0.02"), ("tout", "0.02")],
        "0.04",
        "0.08",
    );
    cpu_continues_bit_for_bit(
        "xml_cases/floating/FloatingBoxMdbc_Def.xml",
        "restart_mdbc_floating",
        &[("dp", "0.02"), ("wy", "0.5"), ("tout", "0.02")],
        "0.04",
        "0.08",
    );
}

/// A run with a floating body continues bit for bit: the checkpoint holds
/// each body's centre, velocity, angle, angular velocity and last force
/// (restart file version 4), and Floating.csv is cut back to it
/// (`xml_cases/floating/FloatingBox_Def.xml`, the box heaving and rocking).
#[test]
fn restart_continues_a_floating_body_run_bit_for_bit() {
    cpu_continues_bit_for_bit(
        "xml_cases/floating/FloatingBox_Def.xml",
        "restart_floating",
        &[("dp", "0.02"), ("wy", "0.5"), ("tout", "0.02")],
        "0.04",
        "0.08",
    );
}

/// Two floating bodies restarted in the middle of their collision
/// (`xml_cases/floating/FloatingCollision_Def.xml`, stopped at 0.05 s
/// while their particles push each other) continue bit for bit: the
/// contact keeps no state beyond the densities, and the velocities the
/// fluid step sees come from the bodies' last force and the last dt, both
/// in the checkpoint.
#[test]
fn restart_continues_a_floating_collision_bit_for_bit() {
    cpu_continues_bit_for_bit(
        "xml_cases/floating/FloatingCollision_Def.xml",
        "restart_floating_collision",
        &[("tmax", "0.07")],
        "0.05",
        "0.07",
    );
}
