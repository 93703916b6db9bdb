//! `lpmsph-vtk RUNDIR --out DIR`: VTK export of the snapshots of a run in the
//! spirit of DualSPHysics PartVTK: only the particles of some groups
//! (`--onlymk 1,2`), only some variables (`--vars Displacement,Sigma1`), only
//! a range of snapshots (`--first K --last K`, by the number NNNN of
//! `data/Part_NNNN.bin`). Writes `DIR/Part_NNNN.vtu` (same numbers as the
//! snapshots) and the collection `DIR/Part.pvd` for ParaView.
//!
//! The variables are those the solver writes to `vtk/` (see
//! `lpmsph::solver::outputs::vtk_fields`): Displacement, Velocity, Stress,
//! Sigma1, Damage and Mk; names are matched ignoring case. Points are the
//! current positions (reference position + displacement).

use clap::Parser;
use lpmsph::backend::SolidFields;
use lpmsph::io::vtk::{write_pvd, write_vtu, Field};
use lpmsph::model::particles::SolidParticles;
use lpmsph::solver::outputs::{current_points, vtk_fields};
use lpmsph_postprocess::{load_run, read_snapshot};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// VTK files (.vtu + .pvd) of a run, restricted to groups, variables and snapshots.
#[derive(Parser, Debug)]
#[command(version, about = "VTK export (.vtu + .pvd) of a run, by group, variable and snapshot (lpmsph)")]
struct Args {
    /// Run directory (holds data/Part_*.bin).
    rundir: PathBuf,
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Only the particles of these groups, comma-separated mk numbers (default: all).
    #[arg(long, value_name = "MK,MK,...")]
    onlymk: Option<String>,
    /// Only these variables, comma-separated: Displacement, Velocity, Stress, Sigma1, Damage, Mk (default: all).
    #[arg(long, value_name = "NAME,NAME,...")]
    vars: Option<String>,
    /// First snapshot number to export (NNNN of data/Part_NNNN.bin).
    #[arg(long, value_name = "K")]
    first: Option<u32>,
    /// Last snapshot number to export (inclusive).
    #[arg(long, value_name = "K")]
    last: Option<u32>,
    /// Directory written by gencase (default: RUNDIR).
    #[arg(long)]
    case: Option<PathBuf>,
}

/// The variable names the solver writes, in its order.
fn valid_vars() -> Vec<String> {
    vtk_fields(&SolidParticles::default(), &SolidFields::default())
        .iter()
        .map(|f| f.name().to_string())
        .collect()
}

/// The requested variables in canonical spelling and solver order (all when `None`).
fn parse_vars(spec: Option<&str>) -> Result<Vec<String>, String> {
    let valid = valid_vars();
    let Some(spec) = spec else { return Ok(valid) };
    let mut want = Vec::new();
    for t in spec.split(',').map(str::trim) {
        match valid.iter().find(|v| v.eq_ignore_ascii_case(t)) {
            Some(v) => want.push(v.clone()),
            None if t.is_empty() => {
                return Err(format!(
                    "--vars {spec}: empty variable name; valid variables are {}",
                    valid.join(", ")
                ))
            }
            None => {
                return Err(format!(
                    "--vars {spec}: unknown variable '{t}'; valid variables are {}",
                    valid.join(", ")
                ))
            }
        }
    }
    Ok(valid.into_iter().filter(|v| want.contains(v)).collect())
}

/// The mk list of `--onlymk`.
fn parse_mks(spec: &str) -> Result<Vec<u32>, String> {
    spec.split(',')
        .map(str::trim)
        .map(|t| {
            t.parse::<u32>()
                .map_err(|_| format!("--onlymk {spec}: '{t}' is not a group number (expected e.g. --onlymk 1,2)"))
        })
        .collect()
}

/// The snapshot number NNNN of `.../Part_NNNN.bin`.
fn snapshot_number(path: &Path) -> Option<u32> {
    path.file_stem()?.to_str()?.strip_prefix("Part_")?.parse().ok()
}

/// `f` restricted to the particles `idx`.
fn subset(f: Field, idx: &[usize]) -> Field {
    fn pick<T: Copy>(v: &[T], idx: &[usize]) -> Vec<T> {
        idx.iter().map(|&i| v[i]).collect()
    }
    match f {
        Field::Scalar(n, v) => Field::Scalar(n, pick(&v, idx)),
        Field::Vector(n, v) => Field::Vector(n, pick(&v, idx)),
        Field::Tensor(n, v) => Field::Tensor(n, pick(&v, idx)),
        Field::Int(n, v) => Field::Int(n, pick(&v, idx)),
    }
}

fn run(a: &Args) -> Result<(), String> {
    let vars = parse_vars(a.vars.as_deref())?;
    let mks = a.onlymk.as_deref().map(parse_mks).transpose()?;
    if let (Some(f), Some(l)) = (a.first, a.last) {
        if f > l {
            return Err(format!("--first {f} is after --last {l}"));
        }
    }
    let run = load_run(&a.rundir, a.case.as_ref().unwrap_or(&a.rundir))?;
    let p = &run.particles;
    let keep: Vec<usize> = (0..p.len())
        .filter(|&i| mks.as_ref().is_none_or(|m| m.contains(&p.mk[i])))
        .collect();
    let mut present = p.mk.clone();
    present.sort_unstable();
    present.dedup();
    let present_list = present.iter().map(u32::to_string).collect::<Vec<_>>().join(", ");
    if keep.is_empty() {
        return Err(format!(
            "--onlymk {}: selects no particle; the case has groups mk = {present_list}",
            a.onlymk.as_deref().unwrap_or("")
        ));
    }
    for m in mks.iter().flatten().filter(|m| !present.contains(m)) {
        eprintln!("lpmsph-vtk: warning: --onlymk: group mk = {m} has no particles (the case has mk = {present_list})");
    }
    let snaps: Vec<(u32, &PathBuf)> = run
        .snapshots
        .iter()
        .enumerate()
        .map(|(k, path)| (snapshot_number(path).unwrap_or(k as u32), path))
        .filter(|(n, _)| a.first.is_none_or(|f| *n >= f) && a.last.is_none_or(|l| *n <= l))
        .collect();
    if snaps.is_empty() {
        let (lo, hi) = (
            snapshot_number(&run.snapshots[0]).unwrap_or(0),
            snapshot_number(run.snapshots.last().unwrap()).unwrap_or(0),
        );
        return Err(format!(
            "--first/--last select no snapshot: {} has snapshots {lo} to {hi}",
            a.rundir.join("data").display()
        ));
    }
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: cannot create: {e}", a.out.display()))?;
    let all = keep.len() == p.len();
    let mut pvd = Vec::with_capacity(snaps.len());
    for (n, path) in &snaps {
        let s = read_snapshot(&run, path)?;
        let mut points = current_points(p, &s.fields.u);
        let mut fields: Vec<Field> = vtk_fields(p, &s.fields)
            .into_iter()
            .filter(|f| vars.iter().any(|v| v == f.name()))
            .collect();
        if !all {
            points = keep.iter().map(|&i| points[i]).collect();
            fields = fields.into_iter().map(|f| subset(f, &keep)).collect();
        }
        let name = format!("Part_{n:04}.vtu");
        write_vtu(&a.out.join(&name), &points, fields)?;
        pvd.push((s.time, name));
    }
    let pvd_path = a.out.join("Part.pvd");
    write_pvd(&pvd_path, &pvd).map_err(|e| format!("{}: {e}", pvd_path.display()))?;
    lpmsph::say!(
        "lpmsph-vtk: {} snapshots, {} of {} particles, variables {} -> {}",
        snaps.len(),
        keep.len(),
        p.len(),
        vars.join(", "),
        pvd_path.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    lpmsph_postprocess::finish("lpmsph-vtk", run(&Args::parse()))
}
