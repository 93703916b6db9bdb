//! Integration tests of the post-processing binaries (`lpmsph-probe`,
//! `lpmsph-vtk`, `lpmsph-sif`) on real runs of the main package's `gencase`
//! and `lpmsph-solver`: the plate in uniaxial tension (sigma0 = 1e5 Pa,
//! E = 1 GPa, nu = 0.3, plane strain), a two-group copy of it, and case A
//! (edge crack, K_I = 0.766 MPa sqrt(m)).
//!
//! The main binaries are taken from `target/release/` of the workspace and are
//! brought up to date (built if missing) with `cargo build --release -p lpmsph
//! --bins` once per test process. Scratch runs go to
//! `target/test-runs/postprocess/`.

use lpmsph::io::snapshot::{self, Snapshot};
use lpmsph::model::particles::SolidParticles;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// Applied traction of the uniaxial case \[Pa\].
const SIGMA0: f64 = 1e5;
/// Young's modulus of the uniaxial case \[Pa\].
const E: f64 = 1e9;
/// Poisson's ratio of the uniaxial case.
const NU: f64 = 0.3;
/// The probe CSV columns.
const PROBE_COLUMNS: &str =
    "time [s],point,particle,x [m],z [m],ux [m],uz [m],vx [m/s],vz [m/s],sxx [Pa],szz [Pa],sxz [Pa],sigma1 [Pa],damage [-]";
/// The variables of the VTK files, in the solver's order.
const VARS: [&str; 6] = ["Displacement", "Velocity", "Stress", "Sigma1", "Damage", "Mk"];

/// The workspace root.
fn workspace() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::canonicalize(&root).unwrap_or(root)
}

/// A main-package binary in `target/release/`, built (or brought up to date)
/// once per test process.
fn main_bin(name: &str) -> PathBuf {
    static BUILT: OnceLock<Result<(), String>> = OnceLock::new();
    let target = workspace().join("target");
    let bins = ["gencase", "lpmsph-solver"].map(|b| target.join("release").join(b));
    let built = BUILT.get_or_init(|| {
        // Always asked, not only when missing: binaries older than the library
        // would write snapshots the freshly built post-processors may not read.
        // A no-op when they are up to date; waits if another cargo holds the lock.
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let out = Command::new(&cargo)
            .current_dir(workspace())
            .args(["build", "--release", "-p", "lpmsph", "--bins", "--target-dir"])
            .arg(&target)
            .output();
        let why = match out {
            Ok(o) if o.status.success() => return Ok(()),
            Ok(o) => format!("{}", String::from_utf8_lossy(&o.stderr)),
            Err(e) => format!("cannot run {}: {e}", Path::new(&cargo).display()),
        };
        if bins.iter().all(|b| b.exists()) {
            eprintln!("warning: cargo build --release -p lpmsph --bins failed, using the existing binaries: {why}");
            Ok(())
        } else {
            Err(format!(
                "cargo build --release -p lpmsph --bins failed and {} is missing:\n{why}",
                target.join("release").display()
            ))
        }
    });
    if let Err(e) = built {
        panic!("{e}");
    }
    let b = target.join("release").join(name);
    assert!(b.exists(), "{} missing after the build", b.display());
    b
}

/// A fresh scratch directory `target/test-runs/postprocess/<name>`.
fn scratch(name: &str) -> PathBuf {
    let d = workspace().join("target/test-runs/postprocess").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `exe` with `args`.
fn run(exe: &Path, args: &[&str]) -> Output {
    Command::new(exe)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", exe.display()))
}

/// Runs `exe` with `args` and asserts it succeeds; returns stdout.
fn run_ok(exe: &Path, args: &[&str]) -> String {
    let o = run(exe, args);
    assert!(
        o.status.success(),
        "{} {args:?} failed: {}",
        exe.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// gencase then lpmsph-solver on `case` into `dir`.
fn pipeline(case: &Path, dir: &Path, vars: &[&str]) {
    let mut args = vec![case.to_str().unwrap(), dir.to_str().unwrap(), "--quiet"];
    for v in vars {
        args.extend(["--var", v]);
    }
    run_ok(&main_bin("gencase"), &args);
    run_ok(&main_bin("lpmsph-solver"), &[dir.to_str().unwrap(), "--quiet"]);
}

/// The uniaxial tension run, made once per test process.
fn uniaxial() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let d = scratch("uniaxial");
        pipeline(&workspace().join("xml_cases/uniaxial_tension/Uniaxial_Def.xml"), &d, &[]);
        d
    })
}

/// The path of a postprocess binary.
fn tool(name: &str) -> PathBuf {
    PathBuf::from(match name {
        "lpmsph-probe" => env!("CARGO_BIN_EXE_lpmsph-probe"),
        "lpmsph-vtk" => env!("CARGO_BIN_EXE_lpmsph-vtk"),
        "lpmsph-sif" => env!("CARGO_BIN_EXE_lpmsph-sif"),
        "lpmsph-plot" => env!("CARGO_BIN_EXE_lpmsph-plot"),
        "lpmsph-validate" => env!("CARGO_BIN_EXE_lpmsph-validate"),
        "lpmsph-study" => env!("CARGO_BIN_EXE_lpmsph-study"),
        "lpmsph-damage-png" => env!("CARGO_BIN_EXE_lpmsph-damage-png"),
        _ => unreachable!("no tool {name}"),
    })
}

/// Runs a postprocess binary that must fail and returns its one stderr line,
/// checking the contract: non-zero exit, no panic, exactly one line
/// `<prog>: error: ...`.
fn one_line_error(prog: &str, args: &[&str]) -> String {
    let o = run(&tool(prog), args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(
        matches!(o.status.code(), Some(c) if c != 0),
        "{prog} {args:?}: expected a failure, got {:?} ({err:?})",
        o.status
    );
    assert!(!err.contains("panicked"), "{prog} panicked: {err:?}");
    assert!(
        err.ends_with('\n') && err.matches('\n').count() == 1,
        "{prog}: expected one stderr line, got {err:?}"
    );
    let line = err.trim_end().to_string();
    assert!(line.starts_with(&format!("{prog}: error: ")), "{line:?}");
    println!("{line}");
    line
}

/// Particles and snapshots (output order) of a run.
fn state(dir: &Path) -> (SolidParticles, Vec<Snapshot>) {
    let p = lpmsph::io::particle_file::read(&dir.join("particles.lpm")).unwrap().solid;
    let s: Vec<Snapshot> = snapshot::list(dir).iter().map(|f| snapshot::read(f).unwrap()).collect();
    assert!(!s.is_empty(), "{}: no snapshots", dir.display());
    (p, s)
}

/// A probe CSV: the comment lines, then the rows of numbers under the column header.
fn read_probes(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let comments: Vec<String> = text.lines().take_while(|l| l.starts_with('#')).map(String::from).collect();
    let mut rest = text.lines().skip(comments.len());
    assert_eq!(rest.next(), Some(PROBE_COLUMNS), "{}: column header", path.display());
    let rows: Vec<Vec<f64>> = rest
        .map(|l| l.split(',').map(|x| x.parse().unwrap_or_else(|_| panic!("{l:?}"))).collect())
        .collect();
    assert!(
        rows.iter().all(|r| r.len() == 14),
        "{}: rows of 14 columns expected",
        path.display()
    );
    (comments, rows)
}

/// Asserts |a - b| <= tol |b| (or <= tol when b = 0).
fn close(a: f64, b: f64, tol: f64, what: &str) {
    let scale = if b == 0.0 { 1.0 } else { b.abs() };
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: {a:e}, expected {b:e} (relative tolerance {tol:e})"
    );
}

/// Every row of a probe CSV matches the snapshot fields of its particle.
fn check_rows_against_snapshots(p: &SolidParticles, snaps: &[Snapshot], rows: &[Vec<f64>], points: usize) {
    assert_eq!(rows.len(), points * snaps.len(), "one row per point per snapshot");
    for (r, row) in rows.iter().enumerate() {
        let s = &snaps[r / points];
        let i = row[2] as usize;
        assert_eq!(row[1] as usize, r % points, "row {r}: point index");
        close(row[0], s.time, 1e-8, "time");
        let f = &s.fields;
        let want = [
            p.pos[i][0],
            p.pos[i][1],
            f.u[i][0],
            f.u[i][1],
            f.v[i][0],
            f.v[i][1],
            f.stress[i][0],
            f.stress[i][1],
            f.stress[i][2],
            f.sigma1(i),
            lpmsph::model::particles::damage_of(p.initial[i], f.intact[i]),
        ];
        for (k, w) in want.iter().enumerate() {
            close(
                row[3 + k],
                *w,
                1e-8,
                &format!("row {r}, column {}", PROBE_COLUMNS.split(',').nth(3 + k).unwrap()),
            );
        }
    }
}

#[test]
fn probe_centre_carries_the_applied_traction() {
    let d = uniaxial();
    let out = d.join("probe_centre.csv");
    let stdout = run_ok(
        &tool("lpmsph-probe"),
        &[d.to_str().unwrap(), "--point", "0.1,0.05", "--out", out.to_str().unwrap()],
    );
    assert!(stdout.contains("wrote"), "{stdout}");
    let (comments, rows) = read_probes(&out);
    let (p, snaps) = state(d);
    // The centre is a lattice node between 4 particles: the tie is reported.
    let point = comments
        .iter()
        .find(|l| l.starts_with("# point 0"))
        .expect("a comment naming the particle of point 0");
    assert!(point.contains("4 particles tie") && point.contains("took the first"), "{point}");
    check_rows_against_snapshots(&p, &snaps, &rows, 1);
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "times must increase");
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert_eq!(first[0], 0.0, "the first snapshot is the initial state");
    assert!(
        first[5..13].iter().all(|&x| x == 0.0),
        "initial state at rest and unstressed: {first:?}"
    );
    // Static equilibrium: sxx = sigma0, szz = sxz = 0, sigma1 = sxx, no damage.
    println!(
        "centre: sxx = {:.6e} Pa ({:+.3} %), szz = {:.3e} Pa, sxz = {:.3e} Pa",
        last[9],
        100.0 * (last[9] / SIGMA0 - 1.0),
        last[10],
        last[11]
    );
    close(last[9], SIGMA0, 0.01, "centre sxx");
    assert!(
        last[10].abs() < 0.01 * SIGMA0 && last[11].abs() < 0.01 * SIGMA0,
        "centre szz, sxz: {last:?}"
    );
    close(last[12], last[9], 1e-6, "centre sigma1 = sxx");
    assert_eq!(last[13], 0.0, "no damage under 1e5 Pa");
    // Symmetric plate: the centre barely moves compared with the ends (~1e-5 m).
    assert!(last[5].abs() < 1e-6 && last[6].abs() < 1e-6, "centre displacement: {last:?}");
}

#[test]
fn probe_default_out_gives_the_plane_strain_strains() {
    let d = uniaxial();
    let default_out = d.join("Probes.csv");
    let _ = std::fs::remove_file(&default_out);
    // Interior points: two along x at mid-height, two along z at mid-length.
    let pts = ["0.05,0.05", "0.15,0.05", "0.1,0.025", "0.1,0.075"];
    let mut args = vec![d.to_str().unwrap(), "--mk", "1"];
    for p in &pts {
        args.extend(["--point", p]);
    }
    run_ok(&tool("lpmsph-probe"), &args);
    let (comments, rows) = read_probes(&default_out);
    assert!(comments[0].contains("mk = 1"), "{comments:?}");
    let (p, snaps) = state(d);
    check_rows_against_snapshots(&p, &snaps, &rows, pts.len());
    let last = &rows[rows.len() - pts.len()..];
    // Plane strain: exx = (1 - nu^2) sigma0 / E, ezz = -nu (1 + nu) sigma0 / E.
    let exx = (last[1][5] - last[0][5]) / (last[1][3] - last[0][3]);
    let ezz = (last[3][6] - last[2][6]) / (last[3][4] - last[2][4]);
    let (exx_ref, ezz_ref) = ((1.0 - NU * NU) * SIGMA0 / E, -NU * (1.0 + NU) * SIGMA0 / E);
    println!("exx = {exx:.5e} (reference {exx_ref:.5e}), ezz = {ezz:.5e} (reference {ezz_ref:.5e})");
    close(exx, exx_ref, 0.02, "exx");
    close(ezz, ezz_ref, 0.02, "ezz");
}

#[test]
fn probe_bad_input_fails_in_one_line() {
    let d = uniaxial();
    let ds = d.to_str().unwrap();
    let l = one_line_error("lpmsph-probe", &[ds]);
    assert!(l.contains("no --point"), "{l}");
    let l = one_line_error("lpmsph-probe", &[ds, "--point", "0.1,abc"]);
    assert!(l.contains("'abc'") && l.contains("X,Z"), "{l}");
    let l = one_line_error("lpmsph-probe", &[ds, "--point", "0.1,0.05,0"]);
    assert!(l.contains("X,Z"), "{l}");
    let l = one_line_error("lpmsph-probe", &[ds, "--point", "nan,0.05"]);
    assert!(l.contains("finite"), "{l}");
    let l = one_line_error("lpmsph-probe", &[ds, "--point", "0.1,0.05", "--mk", "7"]);
    assert!(l.contains("--mk 7") && l.contains("mk = 1"), "{l}");
    // A run directory without snapshots (the case read from the real run).
    let empty = scratch("probe_no_snapshots");
    let l = one_line_error("lpmsph-probe", &[empty.to_str().unwrap(), "--case", ds, "--point", "0.1,0.05"]);
    assert!(l.contains("no snapshots"), "{l}");
    assert!(!empty.join("Probes.csv").exists());
}

/// The `<DataArray>` tags of a .vtu: (name, RangeMin, RangeMax) (vtkio writes
/// the tags as plain XML; only the arrays are base64).
fn data_arrays(vtu: &str) -> Vec<(String, f64, f64)> {
    let attr = |tag: &str, key: &str| -> Option<String> {
        let i = tag.find(&format!(" {key}=\""))? + key.len() + 3;
        Some(tag[i..i + tag[i..].find('"')?].to_string())
    };
    vtu.split("<DataArray")
        .skip(1)
        .map(|t| &t[..t.find('>').unwrap()])
        .map(|t| {
            let num = |k: &str| attr(t, k).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
            (attr(t, "Name").unwrap(), num("RangeMin"), num("RangeMax"))
        })
        .collect()
}

/// `NumberOfPoints` of a .vtu.
fn number_of_points(vtu: &str) -> usize {
    let i = vtu.find("NumberOfPoints=\"").expect("NumberOfPoints") + 16;
    vtu[i..i + vtu[i..].find('"').unwrap()].parse().unwrap()
}

/// The (timestep, file) entries of a .pvd.
fn pvd_entries(pvd: &str) -> Vec<(f64, String)> {
    let attr = |tag: &str, key: &str| {
        let i = tag.find(&format!("{key}=\"")).unwrap() + key.len() + 2;
        tag[i..i + tag[i..].find('"').unwrap()].to_string()
    };
    pvd.split("<DataSet")
        .skip(1)
        .map(|t| (attr(t, "timestep").parse().unwrap(), attr(t, "file")))
        .collect()
}

/// Checks an export: one .vtu per snapshot listed in the pvd with its time,
/// each with `points` points and exactly the arrays `vars`; Sigma1 and Mk
/// ranges equal those of the particles `keep` in the snapshot.
fn check_export(out: &Path, snaps: &[&Snapshot], p: &SolidParticles, keep: &[usize], vars: &[&str]) {
    let pvd = std::fs::read_to_string(out.join("Part.pvd")).unwrap();
    let entries = pvd_entries(&pvd);
    assert_eq!(entries.len(), snaps.len(), "the pvd lists one file per snapshot: {pvd}");
    let vtus = std::fs::read_dir(out)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "vtu"))
        .count();
    assert_eq!(vtus, snaps.len(), "one .vtu per snapshot in {}", out.display());
    for ((t, file), s) in entries.iter().zip(snaps) {
        assert_eq!(file, &format!("Part_{:04}.vtu", s.index));
        close(*t, s.time, 1e-8, "pvd timestep");
        let vtu = std::fs::read_to_string(out.join(file)).unwrap();
        assert_eq!(number_of_points(&vtu), keep.len(), "{file}: points");
        let arrays = data_arrays(&vtu);
        let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).filter(|n| VARS.contains(n)).collect();
        assert_eq!(names, vars, "{file}: point data arrays");
        for (name, lo, hi) in &arrays {
            let v: Vec<f64> = match name.as_str() {
                "Sigma1" => keep.iter().map(|&i| s.fields.sigma1(i)).collect(),
                "Mk" => keep.iter().map(|&i| p.mk[i] as f64).collect(),
                _ => continue,
            };
            // Written as f32: compare in f32.
            let (vlo, vhi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x as f32 as f64), b.max(x as f32 as f64))
            });
            close(*lo, vlo, 1e-6, &format!("{file}: {name} RangeMin"));
            close(*hi, vhi, 1e-6, &format!("{file}: {name} RangeMax"));
        }
    }
}

#[test]
fn vtk_onlymk_and_vars_select_what_is_written() {
    let d = uniaxial();
    let out = d.join("vtk_sigma1");
    let _ = std::fs::remove_dir_all(&out);
    let stdout = run_ok(
        &tool("lpmsph-vtk"),
        &[
            d.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--onlymk",
            "1",
            "--vars",
            "Sigma1",
        ],
    );
    println!("{stdout}");
    let (p, snaps) = state(d);
    let all: Vec<usize> = (0..p.len()).collect();
    check_export(&out, &snaps.iter().collect::<Vec<_>>(), &p, &all, &["Sigma1"]);
    let last = std::fs::read_to_string(out.join(format!("Part_{:04}.vtu", snaps.last().unwrap().index))).unwrap();
    assert!(last.contains("Name=\"Sigma1\"") && !last.contains("Name=\"Displacement\""));
    // The loaded plate: sigma1 between half the traction (free corners and ends) and a little above it.
    let (_, lo, hi) = data_arrays(&last).into_iter().find(|a| a.0 == "Sigma1").unwrap();
    assert!(lo > 0.4 * SIGMA0 && hi < 1.1 * SIGMA0, "sigma1 range {lo:e} .. {hi:e}");
}

#[test]
fn vtk_defaults_write_all_variables_of_the_chosen_snapshots() {
    let d = uniaxial();
    let (p, snaps) = state(d);
    let k = snaps.last().unwrap().index.to_string();
    let out = d.join("vtk_all_last");
    let _ = std::fs::remove_dir_all(&out);
    run_ok(
        &tool("lpmsph-vtk"),
        &[d.to_str().unwrap(), "--out", out.to_str().unwrap(), "--first", &k, "--last", &k],
    );
    let all: Vec<usize> = (0..p.len()).collect();
    check_export(&out, &[snaps.last().unwrap()], &p, &all, &VARS);
    // Names are matched ignoring case, written in the solver's order, once.
    let out2 = d.join("vtk_case");
    let _ = std::fs::remove_dir_all(&out2);
    run_ok(
        &tool("lpmsph-vtk"),
        &[
            d.to_str().unwrap(),
            "--out",
            out2.to_str().unwrap(),
            "--vars",
            "mk,SIGMA1,Mk",
            "--last",
            "0",
        ],
    );
    check_export(&out2, &[&snaps[0]], &p, &all, &["Sigma1", "Mk"]);
}

#[test]
fn vtk_bad_input_fails_in_one_line() {
    let d = uniaxial();
    let ds = d.to_str().unwrap();
    let out = d.join("vtk_bad");
    let os = out.to_str().unwrap();
    let l = one_line_error("lpmsph-vtk", &[ds, "--out", os, "--vars", "Sigma1,Pressure"]);
    assert!(l.contains("'Pressure'"), "{l}");
    for v in VARS {
        assert!(l.contains(v), "the error must list the valid variables: {l}");
    }
    let l = one_line_error("lpmsph-vtk", &[ds, "--out", os, "--onlymk", "2,3"]);
    assert!(l.contains("selects no particle") && l.contains("mk = 1"), "{l}");
    let l = one_line_error("lpmsph-vtk", &[ds, "--out", os, "--onlymk", "one"]);
    assert!(l.contains("'one'"), "{l}");
    let l = one_line_error("lpmsph-vtk", &[ds, "--out", os, "--first", "99"]);
    assert!(l.contains("no snapshot"), "{l}");
    let l = one_line_error("lpmsph-vtk", &[ds, "--out", os, "--first", "1", "--last", "0"]);
    assert!(l.contains("--first 1"), "{l}");
    assert!(!out.join("Part.pvd").exists(), "a failed export writes nothing");
}

#[test]
fn two_groups_probe_mk_and_vtk_onlymk_subset() {
    // The uniaxial plate drawn as two groups: mk 1 for x < 0.1, mk 2 for x > 0.1
    // (bonded across: one body), the right traction on mk 2.
    let good = std::fs::read_to_string(workspace().join("xml_cases/uniaxial_tension/Uniaxial_Def.xml")).unwrap();
    let edits = [
        (
            "                    </drawbox>\n",
            "                    </drawbox>\n                    <setmksolid mk=\"2\" />\n                    <drawbox>\n                        <point x=\"0.1\" y=\"0\" z=\"0\" />\n                        <size x=\"0.1\" y=\"0\" z=\"0.1\" />\n                    </drawbox>\n",
        ),
        ("<solid mk=\"1\" material=\"m\" />", "<solid mk=\"1\" material=\"m\" />\n            <solid mk=\"2\" material=\"m\" />"),
        ("<traction name=\"right\" mk=\"1\"", "<traction name=\"right\" mk=\"2\""),
    ];
    let mut xml = good;
    for (from, to) in edits {
        assert!(xml.contains(from), "the uniaxial case has no {from:?}");
        xml = xml.replacen(from, to, 1);
    }
    let d = scratch("two_groups");
    let case = d.join("TwoGroups_Def.xml");
    std::fs::write(&case, xml).unwrap();
    let run_dir = d.join("run");
    pipeline(&case, &run_dir, &[]);
    let rs = run_dir.to_str().unwrap();
    let (p, snaps) = state(&run_dir);
    let mk2: Vec<usize> = (0..p.len()).filter(|&i| p.mk[i] == 2).collect();
    assert!(!mk2.is_empty() && mk2.len() < p.len());

    // --mk 2 at the centre: the nearest particle right of x = 0.1 (2 tie, not 4).
    let probes = d.join("probe.csv");
    run_ok(
        &tool("lpmsph-probe"),
        &[rs, "--mk", "2", "--point", "0.1,0.05", "--out", probes.to_str().unwrap()],
    );
    let (comments, rows) = read_probes(&probes);
    check_rows_against_snapshots(&p, &snaps, &rows, 1);
    let last = rows.last().unwrap();
    assert_eq!(p.mk[last[2] as usize], 2);
    assert!(last[3] > 0.1, "particle at x = {}", last[3]);
    assert!(comments.iter().any(|l| l.contains("2 particles tie")), "{comments:?}");
    close(last[9], SIGMA0, 0.01, "sxx at the group interface");

    // --onlymk 2: half the particles, Mk all 2.
    let out = d.join("vtk_mk2");
    run_ok(
        &tool("lpmsph-vtk"),
        &[
            rs,
            "--out",
            out.to_str().unwrap(),
            "--onlymk",
            "2",
            "--vars",
            "Mk,Sigma1,Displacement",
        ],
    );
    check_export(&out, &snaps.iter().collect::<Vec<_>>(), &p, &mk2, &["Displacement", "Sigma1", "Mk"]);
    let vtu = std::fs::read_to_string(out.join(format!("Part_{:04}.vtu", snaps.last().unwrap().index))).unwrap();
    let (_, lo, hi) = data_arrays(&vtu).into_iter().find(|a| a.0 == "Mk").unwrap();
    assert_eq!((lo, hi), (2.0, 2.0));
    // Both groups together are the whole plate; an mk with no particle is only warned about.
    let both = d.join("vtk_both");
    let o = run(
        &tool("lpmsph-vtk"),
        &[rs, "--out", both.to_str().unwrap(), "--onlymk", "1,2,5", "--vars", "Mk"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("mk = 5 has no particles"));
    let all: Vec<usize> = (0..p.len()).collect();
    check_export(&both, &snaps.iter().collect::<Vec<_>>(), &p, &all, &["Mk"]);
}

/// Case A (RB) at Dp = 0.1 mm, made once per test process.
fn case_a_rb() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let d = scratch("case_a_rb_1e-4");
        pipeline(&workspace().join("xml_cases/A_edge_crack_sif/CaseA_RB_Def.xml"), &d, &["dp=1e-4"]);
        d
    })
}

#[test]
fn sif_of_case_a_rb_at_dp_0_1_mm() {
    let d = case_a_rb();
    let stdout = run_ok(&tool("lpmsph-sif"), &[d.to_str().unwrap()]);
    println!("{stdout}");
    let csv = std::fs::read_to_string(d.join("SIF.csv")).expect("SIF.csv written");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("time [s],crack,method,particle,x [m],z [m],sigma1 [Pa],K_I [Pa m^0.5],sigma_n [Pa],K_I_sigma_n [Pa m^0.5]")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let (_, snaps) = state(&d);
    assert_eq!(rows.len(), snaps.len(), "one row per snapshot (one crack)");
    let last = rows.last().unwrap();
    assert_eq!((last[1], last[2]), ("edge", "RB"));
    let k: f64 = last[7].parse().unwrap();
    let k_ref = 0.766e6;
    println!(
        "case A RB dp = 0.1 mm: K_I = {k:.5e} Pa m^0.5, error {:+.3} %",
        100.0 * (k / k_ref - 1.0)
    );
    close(k, k_ref, 0.03, "K_I");
    assert!(stdout.contains("crack edge: K_I ="), "{stdout}");
}

/// `lpmsph-validate` on case A at Dp = 0.1 mm: a line per reference of the
/// case's `<validation>`, `Validation.csv` with the K_I that `lpmsph-sif`
/// computes (within 3 % of 0.766 MPa sqrt(m)), and an exit status that
/// follows the tolerance: the same run measured against a copy of its case
/// with the K_I tolerance tightened to 1e-6 exits 2 (FAIL), widened to 0.5
/// exits 0. A directory without `Run.summary` is an error (exit 1, one line).
#[test]
fn validate_measures_a_run_against_its_references() {
    let d = case_a_rb();
    let sif_csv = scratch("validate_sif").join("SIF.csv");
    run_ok(
        &tool("lpmsph-sif"),
        &[d.to_str().unwrap(), "--last", "--out", sif_csv.to_str().unwrap()],
    );
    let sif = std::fs::read_to_string(&sif_csv).unwrap();
    let k_sif: f64 = sif.lines().nth(1).unwrap().split(',').nth(7).unwrap().parse().unwrap();
    close(k_sif, 0.766e6, 0.03, "K_I");
    let xml = std::fs::read_to_string(d.join("case.xml")).unwrap();
    assert!(xml.contains("tolerance=\"0.02\""), "case A's K_I reference has a 2 % tolerance");
    for (name, tolerance, code, word) in [("tight", "1e-6", 2, "FAIL"), ("wide", "0.5", 0, "pass")] {
        let c = scratch(&format!("validate_{name}"));
        std::fs::write(
            c.join("case.xml"),
            xml.replace("tolerance=\"0.02\"", &format!("tolerance=\"{tolerance}\"")),
        )
        .unwrap();
        std::fs::copy(d.join("particles.lpm"), c.join("particles.lpm")).unwrap();
        let out = c.join("Validation.csv");
        let o = run(
            &tool("lpmsph-validate"),
            &[d.to_str().unwrap(), "--case", c.to_str().unwrap(), "--out", out.to_str().unwrap()],
        );
        let stdout = String::from_utf8_lossy(&o.stdout);
        println!("{stdout}");
        assert_eq!(
            o.status.code(),
            Some(code),
            "{name}: {stdout} {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let line = stdout.lines().find(|l| l.starts_with("K_I  ")).expect("a line for K_I");
        assert!(line.contains(word), "{line}");
        let csv = std::fs::read_to_string(&out).unwrap();
        let mut rows = csv.lines();
        assert_eq!(
            rows.next(),
            Some("reference,quantity,measured,target,error [-],worst_at,samples,tolerance [-],result,source")
        );
        let row: Vec<&str> = rows.next().unwrap().split(',').collect();
        assert_eq!((row[0], row[1], row[8]), ("K_I", "sif", word));
        assert_eq!(row[7].parse::<f64>().unwrap(), tolerance.parse::<f64>().unwrap());
        let k: f64 = row[2].parse().unwrap();
        close(k, k_sif, 2e-6, "K_I of lpmsph-validate against lpmsph-sif");
        assert_eq!(rows.count(), 1, "one more reference: K_I from sigma_n");
        // A case directory that no run has completed in.
        let err = one_line_error("lpmsph-validate", &[c.to_str().unwrap()]);
        assert!(err.contains("Run.summary"), "{err}");
    }
}

/// Case D at Dp = 0.25 mm through lpmsph-cracktip: initiation, tip speed and
/// two tips against the bands (validation-cases.md D). Note: the two
/// tips found here are two parallel cracks 5 Dp apart, not the oblique branches
/// of the experiment (docs/VALIDATION.md).
#[test]
fn case_d_crack_tips_speed_and_branches() {
    let dir = scratch("case_d_2.5e-4");
    let case = workspace().join("xml_cases/D_crack_branching/CaseD_Def.xml");
    pipeline(&case, &dir, &[]);
    let summary = std::fs::read_to_string(dir.join("Run.summary")).unwrap();
    let first: f64 = summary
        .lines()
        .find_map(|l| l.strip_prefix("first_fracture t "))
        .and_then(|v| v.split_whitespace().next())
        .expect("a fracture")
        .parse()
        .unwrap();
    println!("case D: first fracture at {:.2} us", first * 1e6);
    assert!((first / 11e-6 - 1.0).abs() < 0.2, "initiation at {first} s");
    run_ok(Path::new(env!("CARGO_BIN_EXE_lpmsph-cracktip")), &[dir.to_str().unwrap()]);
    let text = std::fs::read_to_string(dir.join("CrackTips.csv")).unwrap();
    let rows: Vec<Vec<String>> = text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
    let num = |r: &Vec<String>, c: usize| r[c].parse::<f64>().unwrap_or(0.0);
    // Plateau: the largest smoothed speed before branching, and below c_R.
    let c_r = 2125.2;
    let vmax = rows.iter().map(|r| num(r, 6)).fold(0.0, f64::max);
    let t_branch = rows.iter().find(|r| num(r, 2) >= 2.0).map(|r| num(r, 0)).expect("two tips");
    println!("case D: peak tip speed {vmax:.0} m/s, two tips from {:.1} us", t_branch * 1e6);
    assert!((1200.0..=1800.0).contains(&vmax) && vmax < c_r, "tip speed {vmax}");
    assert!((25e-6..=40e-6).contains(&t_branch), "two tips at {t_branch}");
    // Damage picture at 48 us: a PNG of the plate (2 px per Dp) with cracked (red) pixels.
    run_ok(
        Path::new(env!("CARGO_BIN_EXE_lpmsph-damage-png")),
        &[dir.to_str().unwrap(), "--times", "48e-6"],
    );
    let png_path = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with("Damage_"))
        .expect("a Damage_NNNN.png");
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png_path).unwrap()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(
        (info.width as i64 - 321).abs() <= 2 && (info.height as i64 - 801).abs() <= 2,
        "{} x {}",
        info.width,
        info.height
    );
    let red = buf.chunks(3).filter(|c| c[0] == 255 && c[1] < 40 && c[2] < 40).count();
    // Two columns of 2 px for ~0.04 m of crack at 8 px per mm: well over 500 red pixels.
    assert!(red > 500, "only {red} red pixels");
    // Plots: TipSpeed.png and TipDistance.png from CrackTips.csv, SIF.png from SIF.csv.
    run_ok(Path::new(env!("CARGO_BIN_EXE_lpmsph-sif")), &[dir.to_str().unwrap()]);
    run_ok(
        Path::new(env!("CARGO_BIN_EXE_lpmsph-plot")),
        &[dir.to_str().unwrap(), "--width", "640", "--height", "400"],
    );
    for name in ["SIF.png", "TipSpeed.png", "TipDistance.png"] {
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(dir.join(name)).unwrap()));
        let reader = dec.read_info().unwrap();
        let info = reader.info();
        assert_eq!((info.width, info.height), (640, 400), "{name}");
    }
    // A case without cracks is an error of the tool, in one line.
    let uni = uniaxial();
    let o = run(Path::new(env!("CARGO_BIN_EXE_lpmsph-cracktip")), &[uni.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no <crack>"), "{err}");
}

/// `lpmsph-plot` draws every solid probe (`Probe_<name>.png`) with the points
/// of `--reference`; a reference that is not numbers fails in one line.
#[test]
fn plot_draws_every_probe_with_reference_points() {
    let src = uniaxial();
    let dir = scratch("plot_probes");
    for e in std::fs::read_dir(src).unwrap().flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if n.starts_with("Probe_") && n.ends_with(".csv") {
            std::fs::copy(e.path(), dir.join(&n)).unwrap();
        }
    }
    let probes: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    assert!(!probes.is_empty(), "the uniaxial case has probes");
    let reference = dir.join("ref.csv");
    std::fs::write(
        &reference,
        "# a test reference\nt [s],dx [m],dz [m]\n0,0,0\n1e-4,,1e-6\n2e-4,2e-6,\n",
    )
    .unwrap();
    let plot = Path::new(env!("CARGO_BIN_EXE_lpmsph-plot"));
    let out = run_ok(
        plot,
        &[
            dir.to_str().unwrap(),
            "--reference",
            reference.to_str().unwrap(),
            "--width",
            "500",
            "--height",
            "300",
        ],
    );
    for p in &probes {
        let png = dir.join(p.replace(".csv", ".png"));
        assert!(out.contains(&png.display().to_string()), "{out}");
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
        let reader = dec.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (500, 300), "{}", png.display());
    }
    std::fs::write(&reference, "t [s],dx [m],dz [m]\n0.1,abc,0\n").unwrap();
    let err = one_line_error("lpmsph-plot", &[dir.to_str().unwrap(), "--reference", reference.to_str().unwrap()]);
    assert!(err.contains("line 2") && err.contains("'abc' is not a number"), "{err}");
}

/// Case G (the elastic gate with fracture, paper 3.4.1) at Dp = 1.25 mm
/// (the gate four particles thick), for 0.25 s: the water bends the gate
/// until its root breaks (Rankine, 0.52 MPa), the gate comes off its clamp
/// and falls onto the floor. Three times of the case's own `<validation>`,
/// measured by the code `lpmsph-study` uses, must be within 25 % of the
/// paper's: the root breaks (the paper's tip speeds up at 0.1 s), the gate
/// is detached (0.12 s) and its tip reaches the floor (0.16 s). Measured
/// (docs/VALIDATION.md): 0.0911 s, 0.095 s and 0.183 s. The stop (0.26 s)
/// is met at Dp = 1 mm only (at 1.25 mm the flow carries the lying gate
/// on), which is 27 minutes of CPU: the case's `<validation>` reports it.
/// Coarser gates do not break: at 5/3 mm the root's wet face peaks at
/// 0.508 MPa. No particle of the gate may sink into the floor (solid-wall
/// pin-ball contact under the water's load).
#[test]
fn case_g_gate_breaks_off_and_falls_onto_the_floor_on_the_paper_timeline() {
    let dir = scratch("case_g");
    let case_file = workspace().join("xml_cases/G_elastic_gate/GateBreak_Def.xml");
    pipeline(&case_file, &dir, &["dp=1.25e-3", "tmax=0.25"]);
    let case = lpmsph::case::read_case(&dir.join("case.xml"), &[]).unwrap();
    let measured = lpmsph_postprocess::study::measure_all(&case.references, &dir, &dir);
    let summary = std::fs::read_to_string(dir.join("Run.summary")).unwrap();
    let wall = summary.lines().find(|l| l.starts_with("wall_s")).unwrap_or("wall_s ?");
    for (r, m) in case.references.iter().zip(&measured) {
        match m {
            Ok(m) => println!(
                "case G (Dp = 1.25 mm, 0.25 s): {} at {:.3} s, paper {:.3} s ({:+.1} %); {wall}",
                r.name,
                m.value,
                m.target,
                100.0 * m.error
            ),
            Err(e) => println!("case G: {}: {e}", r.name),
        }
    }
    for name in ["root breaks", "detached", "floor contact"] {
        let k = case.references.iter().position(|r| r.name == name).expect(name);
        let m = measured[k].as_ref().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(m.error.abs() <= 0.25, "{name}: {} s against {} s", m.value, m.target);
    }
    // The gate does not pass into the floor (its top at z = 0, the top wall
    // particles' centres at -Dp/2): every particle of the gate above the
    // clamp that still holds a bond keeps its centre above the centres of
    // the floor's top layer. (Under the water's steady load the lying gate
    // creeps into the floor at about F dt / (K rho R^3), 1 cm/s here, and
    // a loose failed root particle into the clamp's stub: Eq. 27 gives no
    // force to a contact that does not close, docs/VALIDATION.md.)
    let (p, snaps) = state(&dir);
    let free: Vec<usize> = (0..p.len()).filter(|&i| p.pos[i][1] > 0.0).collect();
    let lowest = snaps
        .iter()
        .flat_map(|s| {
            free.iter()
                .filter(|&&i| lpmsph::model::particles::damage_of(p.initial[i], s.fields.intact[i]) < 1.0)
                .map(|&i| p.pos[i][1] + s.fields.u[i][1])
        })
        .fold(f64::INFINITY, f64::min);
    println!(
        "case G: lowest bonded gate particle centre {:.3} mm (Dp = {:.3} mm)",
        lowest * 1e3,
        p.dp * 1e3
    );
    assert!(
        lowest > -0.5 * p.dp,
        "a gate particle at z = {lowest} m, through the floor's top layer"
    );
}

/// `lpmsph-study --resume` on case D (Dp = 2 and 1 mm): the finished run is
/// measured again without running (its Run.summary untouched), the run
/// stopped part-way (the solver rerun with --time-max, as a killed job
/// leaves it) continues from its Restart.bin, and study.csv measures what
/// the uninterrupted study measured, digit for digit; after the case file
/// changed, every run starts afresh.
/// A study with a wall-time budget (a batch job): the run that reaches it
/// stops with its checkpoint, the study ends with exit status 75 and says
/// how to go on, and `--resume` continues that run to the end.
#[test]
fn study_wall_max_stops_with_its_run_and_resume_finishes_it() {
    main_bin("gencase");
    let out = scratch("study_wall_max");
    let case = workspace().join("xml_cases/D_crack_branching/CaseD_Def.xml");
    let args = [case.to_str().unwrap(), "--dp", "2e-3", "--out", out.to_str().unwrap()];
    let mut budget = args.to_vec();
    budget.extend(["--wall-max", "0"]);
    let o = run(&tool("lpmsph-study"), &budget);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(75), "exit status of a stopped study: {err}");
    assert!(
        err.contains("dp2e-3_cpu_f32 stopped before its end") && err.contains("--resume"),
        "{err}"
    );
    assert!(!out.join("study.summary").exists(), "a stopped study must not look complete");
    let run_dir = out.join("runs/dp2e-3_cpu_f32");
    assert!(!run_dir.join("Run.summary").exists() && run_dir.join("Restart.bin").exists());
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let said = run_ok(&tool("lpmsph-study"), &resumed);
    assert!(said.contains("dp2e-3_cpu_f32: continuing from its Restart.bin"), "{said}");
    let s = std::fs::read_to_string(run_dir.join("Run.summary")).unwrap();
    assert!(s.starts_with("status completed\n") && s.contains("restarted_from t "), "{s}");
    assert!(out.join("study.summary").exists());
}

/// SIGTERM to the study alone (not its process group, as `kill PID` sends
/// it): the study passes the stop on to the solver it is running, which
/// stops with a checkpoint; the study ends with status 75 and `--resume`
/// finishes the run.
#[test]
fn study_passes_a_sigterm_on_to_its_run_and_resume_finishes_it() {
    main_bin("gencase");
    let out = scratch("study_sigterm");
    let case = workspace().join("xml_cases/fsi_momentum/Box_Def.xml");
    let args = [
        case.to_str().unwrap(),
        "--dp",
        "0.0025",
        "--var",
        "E=1e9",
        "--out",
        out.to_str().unwrap(),
    ];
    let child = Command::new(tool("lpmsph-study"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let run_dir = out.join("runs/dp2.5e-3_cpu_f32");
    let t0 = std::time::Instant::now();
    while !run_dir.join("data/Part_0001.bin").exists() {
        assert!(t0.elapsed().as_secs() < 300, "no output after 300 s");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-TERM", &pid]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(75), "exit status of a stopped study: {err}");
    assert!(
        err.contains("stopped before its end") && err.contains("SIGUSR1") && err.contains("--resume"),
        "{err}"
    );
    assert!(!run_dir.join("Run.summary").exists() && run_dir.join("Restart.bin").exists());
    assert!(!out.join("study.summary").exists());
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let said = run_ok(&tool("lpmsph-study"), &resumed);
    assert!(said.contains("continuing from its Restart.bin"), "{said}");
    assert!(out.join("study.summary").exists());
}

#[test]
fn study_resume_reuses_finished_runs_and_continues_stopped_ones() {
    main_bin("gencase");
    let out = scratch("study_resume");
    // A copy of the case, edited at the end.
    let case = out.join("CaseD_Def.xml");
    std::fs::copy(workspace().join("xml_cases/D_crack_branching/CaseD_Def.xml"), &case).unwrap();
    let args = [case.to_str().unwrap(), "--dp", "2e-3,1e-3", "--out", out.to_str().unwrap()];
    run_ok(&tool("lpmsph-study"), &args);
    let first = std::fs::read_to_string(out.join("study.csv")).unwrap();
    let (coarse, fine) = (out.join("runs/dp2e-3_cpu_f32"), out.join("runs/dp1e-3_cpu_f32"));
    let coarse_summary = std::fs::read(coarse.join("Run.summary")).unwrap();
    // The fine run stopped at 25 us: no Run.summary, a Restart.bin there.
    run_ok(
        &main_bin("lpmsph-solver"),
        &[
            fine.to_str().unwrap(),
            "--quiet",
            "--backend",
            "cpu",
            "--threads",
            "1",
            "--time-max",
            "2.5e-5",
        ],
    );
    std::fs::remove_file(fine.join("Run.summary")).unwrap();
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let said = run_ok(&tool("lpmsph-study"), &resumed);
    assert!(said.contains("dp2e-3_cpu_f32: finished by an earlier study"), "{said}");
    assert!(said.contains("dp1e-3_cpu_f32: continuing from its Restart.bin"), "{said}");
    assert_eq!(
        std::fs::read(coarse.join("Run.summary")).unwrap(),
        coarse_summary,
        "the finished run ran again"
    );
    let fine_summary = std::fs::read_to_string(fine.join("Run.summary")).unwrap();
    assert!(
        fine_summary.contains("restarted_from t ") && fine_summary.contains("wall_total_s"),
        "{fine_summary}"
    );
    // Same measurements: every column but the run's cost (wall, CPU use, rates).
    let keep = |t: &str| -> Vec<String> {
        t.lines()
            .map(|l| {
                let c: Vec<&str> = l.split(',').collect();
                [&c[..6], &c[10..]].concat().join(",")
            })
            .collect()
    };
    let second = std::fs::read_to_string(out.join("study.csv")).unwrap();
    assert_eq!(keep(&first), keep(&second));
    assert!(out.join("study.summary").exists());
    // An edited case file: nothing is reused.
    let mut text = std::fs::read_to_string(&case).unwrap();
    text.push_str("<!-- edited -->\n");
    std::fs::write(&case, text).unwrap();
    let said = run_ok(&tool("lpmsph-study"), &resumed);
    assert!(
        !said.contains("finished by an earlier study") && !said.contains("continuing from"),
        "{said}"
    );
}

/// `lpmsph-damage-png` draws only times the run has: one far after its last
/// snapshot, before its first, or not a number fails in one line, before
/// any picture is written.
#[test]
fn damage_png_refuses_times_outside_the_run() {
    let dir = uniaxial().to_str().unwrap();
    for t in ["1e9", "-1", "NaN", "0,1e9"] {
        let line = one_line_error("lpmsph-damage-png", &[dir, "--times", t]);
        assert!(line.contains("outside the run's snapshots, which span t = 0e0 to"), "{line}");
    }
    let pngs = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("Damage_"))
        .count();
    assert_eq!(pngs, 0, "a refused --times wrote pictures");
}

/// `lpmsph-study` on a DualSPHysics file that writes dp as a number:
/// `--dp-var @dp` sets `<definition dp>` itself; a variable that does not
/// set the resolution is refused in one line.
#[test]
fn study_takes_the_definition_dp_of_a_dualsphysics_file() {
    main_bin("gencase");
    main_bin("lpmsph-solver");
    let out = scratch("study_at_dp");
    let case = workspace().join("xml_cases/dam_break/DamBreakDS_Def.xml");
    let c = case.to_str().unwrap();
    let said = run_ok(
        &tool("lpmsph-study"),
        &[
            c,
            "--dp-var",
            "@dp",
            "--dp",
            "0.01",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(said.contains("dp1e-2_cpu_f32: 573 particles"), "{said}");
    assert_eq!(std::fs::read_to_string(out.join("study.csv")).unwrap().lines().count(), 2);
    // A <var> that exists but does not set dp (Tank_Def.xml's tmax).
    let tank = workspace().join("xml_cases/hydrostatic_tank/Tank_Def.xml");
    let err = one_line_error(
        "lpmsph-study",
        &[
            tank.to_str().unwrap(),
            "--dp-var",
            "tmax",
            "--dp",
            "0.02",
            "--out",
            out.join("bad").to_str().unwrap(),
        ],
    );
    assert!(err.contains("--dp-var tmax = 0.02 leaves the case's dp at 0.01 m"), "{err}");
}
