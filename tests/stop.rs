//! Stopping a run early with a checkpoint (src/solver/stop.rs): SIGTERM
//! (what a batch system sends at a job's time limit) and `--wall-max` stop
//! the solver with an output, a checkpoint, no Run.summary and exit
//! status 75; `--restart` continues it. A coupled or fluid run continued
//! after such a stop gives the uninterrupted run's numbers bit for bit (its
//! outputs have the stop's own snapshot and CSV rows besides); a solid run
//! takes the kick of its last step in two halves and agrees to rounding.
//! Checkpoints between outputs (`--checkpoint-every`) leave a coupled or
//! fluid run unchanged bit for bit, and a run killed without warning goes
//! on from the last of them.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Exit status of a stopped run.
const STOPPED: i32 = 75;

fn ok(o: &Output, what: &str) {
    assert!(o.status.success(), "{what} failed: {}", String::from_utf8_lossy(&o.stderr));
}

/// The run's `Run.summary` as text.
fn summary(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("Run.summary")).unwrap_or_default()
}

/// Asserts that `o` is a stopped run: exit status 75, one warning line
/// naming `why` and the way on, a checkpoint and no Run.summary.
fn assert_stopped(o: &Output, dir: &Path, why: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(STOPPED), "exit status of a stopped run: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "one line on stderr: {err}");
    assert!(
        lines[0].contains(why) && lines[0].contains("--restart") && lines[0].contains("Restart.bin"),
        "{err}"
    );
    assert!(!dir.join("Run.summary").exists(), "a stopped run must not look complete");
    assert!(dir.join("Restart.bin").exists());
}

/// The checkpoint of a stopped run.
fn checkpoint(dir: &Path) -> lpmsph::io::restart::Restart {
    lpmsph::io::restart::read(dir).unwrap()
}

/// The lines of a CSV, the wall-time column of Run.csv / RunFluid.csv left out.
fn rows(path: &Path) -> Vec<String> {
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .map(|l| {
            if name == "Run.csv" || name == "RunFluid.csv" {
                l.rsplit_once(',').map(|x| x.0).unwrap_or(l).to_string()
            } else {
                l.to_string()
            }
        })
        .collect()
}

/// Every CSV of the straight run `a` is in `b`, row for row and in order,
/// with at most `extra` rows more (the rows of the stops' outputs);
/// returns the number of files compared.
fn assert_rows_kept(a: &Path, b: &Path, extra: usize) -> usize {
    let mut compared = 0;
    for e in std::fs::read_dir(a).unwrap().flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if !n.ends_with(".csv") {
            continue;
        }
        let (ra, rb) = (rows(&a.join(&n)), rows(&b.join(&n)));
        let mut i = 0;
        let mut more = Vec::new();
        for l in &rb {
            if i < ra.len() && *l == ra[i] {
                i += 1;
            } else {
                more.push(l.clone());
            }
        }
        assert_eq!(
            i,
            ra.len(),
            "{n}: row {i} of the straight run ({:?}) is missing after the stop",
            ra.get(i)
        );
        assert!(
            more.len() <= extra,
            "{n}: {} rows more than the straight run, at most {extra} expected: {more:?}",
            more.len()
        );
        compared += 1;
    }
    compared
}

/// The last file of `dir` whose name starts with `prefix` and ends with `ext`.
fn last_file(dir: &Path, prefix: &str, ext: &str) -> PathBuf {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.starts_with(prefix) && n.ends_with(ext)
        })
        .collect();
    v.sort();
    v.pop().unwrap_or_else(|| panic!("no {prefix}*{ext} in {}", dir.display()))
}

/// The final solid snapshot of two runs: the same time, step and fields
/// (their output numbers differ by the stops' outputs).
fn same_final_solid(a: &Path, b: &Path) {
    let (sa, sb) = (final_snapshot(a), final_snapshot(b));
    assert_eq!((sa.time, sa.step), (sb.time, sb.step));
    assert!(sa.fields == sb.fields, "final solid fields differ");
}

/// The last solid snapshot of the run in `dir`.
fn final_snapshot(dir: &Path) -> lpmsph::io::snapshot::Snapshot {
    let snaps = lpmsph::io::snapshot::list(dir);
    lpmsph::io::snapshot::read(snaps.last().expect("snapshots written")).unwrap()
}

/// Runs the solver on the gencase directory `d` with its outputs in `out`.
fn solve_into(d: &Path, out: &Path, common: &[&str], more: &[&str]) -> Output {
    let mut v = vec!["--out", out.to_str().unwrap()];
    v.extend_from_slice(common);
    v.extend_from_slice(more);
    solver(d, &v)
}

/// Starts the solver on `dir` in the background.
fn spawn_solver(dir: &Path, extra: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_lpmsph-solver"))
        .arg(dir)
        .arg("--quiet")
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("solver starts")
}

#[test]
fn sigterm_stops_a_coupled_run_at_a_synchronisation_and_the_restart_continues_it_bit_for_bit() {
    // The momentum box at E = 1e9 Pa, Dp = 2.5 mm: 18 solid steps per
    // fluid step, so that a stop anywhere but at a synchronisation would
    // show. 0.05 s, outputs every 5 ms: SIGTERM once the first output
    // after the start is written.
    let d = scratch("stop_sigterm_fsi");
    ok(
        &gencase("xml_cases/fsi_momentum/Box_Def.xml", &d, &[("E", "1e9"), ("dp", "0.0025")]),
        "gencase",
    );
    let (a, b) = (d.join("straight"), d.join("stopped"));
    let args = |out: &Path| -> Vec<String> {
        [
            "--out",
            out.to_str().unwrap(),
            "--backend",
            "cpu",
            "--threads",
            "1",
            "--time-max",
            "0.05",
        ]
        .map(String::from)
        .to_vec()
    };
    let a_args = args(&a);
    ok(
        &solver(&d, &a_args.iter().map(String::as_str).collect::<Vec<_>>()),
        "the straight run",
    );

    let b_args = args(&b);
    let b_refs: Vec<&str> = b_args.iter().map(String::as_str).collect();
    let child = spawn_solver(&d, &b_refs);
    let t0 = Instant::now();
    while !b.join("data/Part_0001.bin").exists() {
        assert!(t0.elapsed() < Duration::from_secs(300), "no output after 300 s");
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-TERM", &pid]).status().unwrap().success(), "kill -TERM");
    let o = child.wait_with_output().unwrap();
    assert_stopped(&o, &b, "signal SIGTERM");
    let t_stop = checkpoint(&b).time;
    assert!(t_stop > 0.005 - 1e-9 && t_stop < 0.05, "stopped at t = {t_stop}");
    let sub: u32 = summary_value(&a, "max_solid_steps_per_fluid_step").parse().unwrap();
    assert!(sub >= 10, "{sub} solid steps per fluid step");
    // The stop's output is at a synchronisation: the solid's and the
    // fluid's clocks agree there.
    let fluid_rows = csv(&b.join("RunFluid.csv"));
    let last_fluid = fluid_rows.last().unwrap()[0];
    assert!(
        (last_fluid - t_stop).abs() < 1e-9 * 0.05,
        "fluid at {last_fluid}, solid at {t_stop}"
    );

    let mut r_refs = b_refs.clone();
    r_refs.push("--restart");
    ok(&solver(&d, &r_refs), "the restart");
    assert!(summary(&b).starts_with("status completed\n"), "{}", summary(&b));
    same_final_solid(&a, &b);
    let fluid_vtu = |dir: &Path| std::fs::read(last_file(&dir.join("vtk"), "PartFluid_", ".vtu")).unwrap();
    assert!(fluid_vtu(&a) == fluid_vtu(&b), "final fluid snapshots differ");
    assert!(assert_rows_kept(&a, &b, 1) >= 3, "the coupled run's CSVs");
}

#[test]
fn wall_max_chains_a_fluid_run_through_segments_that_continue_it_bit_for_bit() {
    // The dam break at a/20 to 0.08 s in segments of at most 0.4 s of wall
    // time each (a batch job chained by --restart), against the straight run.
    let d = scratch("stop_wall_max_fluid");
    ok(&gencase("xml_cases/dam_break/DamBreak_Def.xml", &d, &[("dp", "0.005")]), "gencase");
    let (a, b) = (d.join("straight"), d.join("chained"));
    let common = ["--backend", "cpu", "--threads", "1", "--time-max", "0.08"];
    let with = |out: &Path, more: &[&str]| solve_into(&d, out, &common, more);
    ok(&with(&a, &[]), "the straight run");
    let mut segments = 0;
    let mut o = with(&b, &["--wall-max", "0"]);
    while o.status.code() == Some(STOPPED) {
        assert_stopped(&o, &b, "wall-time limit of");
        segments += 1;
        assert!(segments < 100, "the chain does not end");
        o = with(&b, &["--restart", "--wall-max", "0.4"]);
    }
    ok(&o, "the last segment");
    assert!(segments >= 2, "{segments} stops: the run must have been cut at least twice");
    assert!(summary(&b).starts_with("status completed\n"));
    // Each stop writes one row more in the files with rows at outputs.
    assert!(assert_rows_kept(&a, &b, segments) >= 2);
    let fluid_vtu = |dir: &Path| std::fs::read(last_file(&dir.join("vtk"), "PartFluid_", ".vtu")).unwrap();
    assert!(fluid_vtu(&a) == fluid_vtu(&b), "final fluid snapshots differ");
    assert_eq!(summary_value(&a, "steps"), summary_value(&b, "steps"));
    // Run.log holds every segment's log at info level (the runs are
    // --quiet): each stop's warning, each restart's separator, the end once.
    let log = std::fs::read_to_string(b.join("Run.log")).unwrap();
    let count = |s: &str| log.lines().filter(|l| l.contains(s)).count();
    assert_eq!(count("stopped by wall-time limit"), segments, "{log}");
    assert_eq!(count("---- lpmsph-solver --restart: the run goes on ----"), segments);
    assert_eq!(count("] done: "), 1);
    assert!(
        count("fluid output") > segments,
        "info lines in the file whatever --quiet lets through"
    );
}

#[test]
fn wall_max_stops_a_solid_run_after_one_step_and_the_restart_agrees_to_rounding() {
    // Case D at Dp = 1 mm (fracture) to 20 us, stopped after its first step
    // (--wall-max 0) and continued; f64, so that the rounding of the split
    // kick stays far below what is compared.
    let d = scratch("stop_wall_max_solid");
    ok(
        &gencase("xml_cases/D_crack_branching/CaseD_Def.xml", &d, &[("dp", "1e-3")]),
        "gencase",
    );
    let (a, b) = (d.join("straight"), d.join("stopped"));
    let common = ["--backend", "cpu", "--threads", "1", "--precision", "f64", "--time-max", "2e-5"];
    let with = |out: &Path, more: &[&str]| solve_into(&d, out, &common, more);
    ok(&with(&a, &[]), "the straight run");
    let o = with(&b, &["--wall-max", "0"]);
    assert_stopped(&o, &b, "wall-time limit of 0 s (--wall-max)");
    assert_eq!(checkpoint(&b).solid.unwrap().step, 1, "a stop comes after one step of progress");
    ok(&with(&b, &["--restart"]), "the restart");
    let (sa, sb) = (final_snapshot(&a), final_snapshot(&b));
    assert_eq!((sa.time, sa.step), (sb.time, sb.step));
    let scale = sa.fields.u.iter().map(|u| u[0].hypot(u[1])).fold(0.0f64, f64::max);
    let diff = sa
        .fields
        .u
        .iter()
        .zip(&sb.fields.u)
        .map(|(x, y)| (x[0] - y[0]).hypot(x[1] - y[1]))
        .fold(0.0f64, f64::max);
    assert!(scale > 0.0 && diff <= 1e-9 * scale, "displacements differ by {diff:e} of {scale:e}");
    assert_eq!(summary_value(&a, "failed_particles"), summary_value(&b, "failed_particles"));
}

#[test]
fn wall_max_and_checkpoint_every_refuse_what_is_not_a_time() {
    let d = scratch("stop_bad_wall_max");
    ok(&gencase("xml_cases/dam_break/DamBreak_Def.xml", &d, &[("dp", "0.01")]), "gencase");
    for opt in ["--wall-max", "--checkpoint-every"] {
        for bad in ["-1", "abc", "inf", "nan"] {
            let o = solver(&d, &[&format!("{opt}={bad}")]);
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success() && o.status.code() != Some(STOPPED), "{opt} {bad}: {err}");
            assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
            assert!(err.contains(&format!("{opt} {bad}: expected a wall time in seconds")), "{err}");
            assert!(!d.join("Run.summary").exists());
        }
    }
}

#[test]
fn gpu_stops_coupled_and_fluid_runs_with_wall_max_and_the_restart_continues_them_bit_for_bit() {
    if gpu().is_none() {
        return;
    }
    for (case, name, vars, t_end) in [
        (
            "xml_cases/F_rahimi_plate/RahimiCrack_Def.xml",
            "stop_gpu_fsi",
            &[("dp", "0.002"), ("tout", "0.0005")][..],
            "0.002",
        ),
        (
            "xml_cases/dam_break/DamBreak_Def.xml",
            "stop_gpu_fluid",
            &[("dp", "0.005")][..],
            "0.06",
        ),
    ] {
        let d = scratch(name);
        ok(&gencase(case, &d, vars), "gencase");
        let (a, b) = (d.join("straight"), d.join("stopped"));
        let with = |out: &Path, more: &[&str]| solve_into(&d, out, &["--backend", "gpu", "--time-max", t_end], more);
        ok(&with(&a, &[]), "the straight run");
        let o = with(&b, &["--wall-max", "0"]);
        assert_stopped(&o, &b, "wall-time limit of 0 s (--wall-max)");
        let t_stop = checkpoint(&b).time;
        let t_end: f64 = t_end.parse().unwrap();
        assert!(t_stop > 0.0 && t_stop < t_end, "{name}: stopped at t = {t_stop}");
        ok(&with(&b, &["--restart"]), "the restart");
        assert!(summary(&b).starts_with("status completed\n"), "{}", summary(&b));
        let fluid_vtu = |dir: &Path| std::fs::read(last_file(&dir.join("vtk"), "PartFluid_", ".vtu")).unwrap();
        assert!(fluid_vtu(&a) == fluid_vtu(&b), "{name}: final fluid snapshots differ");
        if d.join("straight/data").exists() {
            same_final_solid(&a, &b);
        }
        assert!(assert_rows_kept(&a, &b, 1) >= 2);
    }
}

/// The `Restart.bin` time of `dir`, read while the run may be rewriting it
/// (the rename is atomic), or `None` before the first.
fn checkpoint_time(dir: &Path) -> Option<f64> {
    lpmsph::io::restart::read(dir).ok().map(|r| r.time)
}

#[test]
fn checkpoints_between_outputs_change_nothing_and_a_sigkill_loses_only_what_follows_the_last() {
    // The momentum box of the SIGTERM test: a checkpoint at every
    // synchronisation (--checkpoint-every 0) gives the outputs of the run
    // without them, row for row and snapshot for snapshot; killed without
    // warning between two outputs, the run goes on from its last checkpoint
    // (not its last output) to the same outputs again.
    let d = scratch("stop_checkpoint_every");
    ok(
        &gencase("xml_cases/fsi_momentum/Box_Def.xml", &d, &[("E", "1e9"), ("dp", "0.0025")]),
        "gencase",
    );
    let common = ["--backend", "cpu", "--threads", "1", "--time-max", "0.05"];
    let (a, b, c) = (d.join("straight"), d.join("checkpointed"), d.join("killed"));
    ok(&solve_into(&d, &a, &common, &[]), "the straight run");
    ok(&solve_into(&d, &b, &common, &["--checkpoint-every", "0"]), "the checkpointed run");
    assert_eq!(assert_rows_kept(&a, &b, 0), assert_rows_kept(&b, &a, 0), "the same CSV files");
    same_final_solid(&a, &b);
    assert_eq!(
        lpmsph::io::snapshot::list(&a).len(),
        lpmsph::io::snapshot::list(&b).len(),
        "no extra snapshot"
    );

    let mut args: Vec<&str> = vec!["--out", c.to_str().unwrap()];
    args.extend_from_slice(&common);
    args.extend_from_slice(&["--checkpoint-every", "0"]);
    let mut child = spawn_solver(&d, &args);
    let t0 = Instant::now();
    // Between the outputs at 5 and 10 ms.
    while !checkpoint_time(&c).is_some_and(|t| t > 0.007) {
        assert!(t0.elapsed() < Duration::from_secs(300), "no checkpoint past 7 ms after 300 s");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    let _ = child.wait();
    let t_kill = checkpoint_time(&c).unwrap();
    assert!(t_kill < 0.05, "killed at the end");
    let mut more = vec!["--restart"];
    more.extend_from_slice(&["--checkpoint-every", "0"]);
    let o = solve_into(&d, &c, &common, &more);
    ok(&o, "the restart");
    let log = std::fs::read_to_string(c.join("Run.log")).unwrap();
    let from = log.lines().find(|l| l.contains("restart: continuing")).expect("the restart's line");
    assert!(
        !from.contains("from t = 5.") && !from.contains("from t = 1.0"),
        "went on from an output, not a checkpoint: {from}"
    );
    assert_eq!(assert_rows_kept(&a, &c, 0), assert_rows_kept(&c, &a, 0), "the same CSV files");
    same_final_solid(&a, &c);
    let fluid_vtu = |dir: &Path| std::fs::read(last_file(&dir.join("vtk"), "PartFluid_", ".vtu")).unwrap();
    assert!(fluid_vtu(&a) == fluid_vtu(&c), "final fluid snapshots differ");
}

#[test]
fn checkpoints_between_outputs_leave_a_fluid_run_unchanged() {
    let d = scratch("stop_checkpoint_every_fluid");
    ok(&gencase("xml_cases/dam_break/DamBreak_Def.xml", &d, &[("dp", "0.005")]), "gencase");
    let common = ["--backend", "cpu", "--threads", "1", "--time-max", "0.08"];
    let (a, b) = (d.join("straight"), d.join("checkpointed"));
    ok(&solve_into(&d, &a, &common, &[]), "the straight run");
    ok(&solve_into(&d, &b, &common, &["--checkpoint-every", "0"]), "the checkpointed run");
    assert_eq!(assert_rows_kept(&a, &b, 0), assert_rows_kept(&b, &a, 0));
    let fluid_vtu = |dir: &Path| std::fs::read(last_file(&dir.join("vtk"), "PartFluid_", ".vtu")).unwrap();
    assert!(fluid_vtu(&a) == fluid_vtu(&b), "final fluid snapshots differ");
    // The last checkpoint is the last output's (the end).
    assert_eq!(checkpoint_time(&b), checkpoint_time(&a));
}
