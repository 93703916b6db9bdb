//! `lpmsph-probe RUNDIR --point X,Z [--point X,Z ...]`: time histories at the
//! particles nearest to given points (optionally only among the particles of
//! one group, `--mk`), read from the snapshots of a run. Writes one CSV in long
//! format, one row per point per snapshot, in output order (default
//! `RUNDIR/Probes.csv`); the header comments name the particle of each point.

use clap::Parser;
use lpmsph::case::Selection;
use lpmsph::gen::select;
use lpmsph::model::particles::damage_of;
use lpmsph::stages::bond::principal_stresses;
use lpmsph_postprocess::{load_run, parse_point, read_snapshot};
use std::path::PathBuf;
use std::process::ExitCode;

/// Time histories at the particles nearest to points, from the snapshots of a run.
#[derive(Parser, Debug)]
#[command(
    version,
    about = "time histories at the particles nearest to points, from the snapshots of a run (lpmsph)"
)]
struct Args {
    /// Run directory (holds data/Part_*.bin).
    rundir: PathBuf,
    /// Point X,Z in metres; the nearest particle is sampled (repeatable, at least one).
    #[arg(long = "point", value_name = "X,Z", allow_hyphen_values = true)]
    points: Vec<String>,
    /// Only consider the particles of this group (mk).
    #[arg(long)]
    mk: Option<u32>,
    /// Directory written by gencase (default: RUNDIR).
    #[arg(long)]
    case: Option<PathBuf>,
    /// Output CSV (default: RUNDIR/Probes.csv).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The CSV column names.
const COLUMNS: &str =
    "time [s],point,particle,x [m],z [m],ux [m],uz [m],vx [m/s],vz [m/s],sxx [Pa],szz [Pa],sxz [Pa],sigma1 [Pa],damage [-]";

fn run(a: &Args) -> Result<(), String> {
    if a.points.is_empty() {
        return Err("no --point given: name at least one point, e.g. --point 0.1,0.05 (X,Z in metres)".into());
    }
    let points = a.points.iter().map(|s| parse_point(s)).collect::<Result<Vec<_>, _>>()?;
    let case_dir = a.case.as_ref().unwrap_or(&a.rundir);
    let run = load_run(&a.rundir, case_dir)?;
    let p = &run.particles;
    if let Some(m) = a.mk {
        if !p.mk.contains(&m) {
            let mut mks = p.mk.clone();
            mks.sort_unstable();
            mks.dedup();
            let list: Vec<String> = mks.iter().map(u32::to_string).collect();
            return Err(format!(
                "--mk {m} selects no particle: the case has groups mk = {}",
                list.join(", ")
            ));
        }
    }
    let out = a.out.clone().unwrap_or_else(|| a.rundir.join("Probes.csv"));
    let mut csv = String::new();
    csv.push_str(&format!(
        "# lpmsph-probe: run {}, case {}, {} snapshots, {}\n",
        a.rundir.display(),
        case_dir.display(),
        run.snapshots.len(),
        match a.mk {
            Some(m) => format!("nearest particle of group mk = {m}"),
            None => "nearest particle of any group".into(),
        }
    ));
    csv.push_str("# x, z: reference (initial) position of the particle; current position = (x + ux, z + uz)\n");
    // The sampled particle of each point.
    let mut picked = Vec::with_capacity(points.len());
    for (k, pt) in points.iter().enumerate() {
        let near = select(
            p,
            &Selection {
                mk: a.mk,
                near: Some(*pt),
                ..Default::default()
            },
        );
        let Some(&i) = near.first() else {
            return Err(format!(
                "--point {},{}: no particle to sample (the case has {} particles)",
                pt[0],
                pt[1],
                p.len()
            ));
        };
        let q = p.pos[i];
        let dist = ((q[0] - pt[0]).powi(2) + (q[1] - pt[1]).powi(2)).sqrt();
        let mut line = format!(
            "# point {k} at x = {:e} m, z = {:e} m: particle {i} (mk {}) at x = {:e} m, z = {:e} m, distance {dist:.3e} m",
            pt[0], pt[1], p.mk[i], q[0], q[1]
        );
        if near.len() > 1 {
            let others: Vec<String> = near[1..].iter().map(usize::to_string).collect();
            line.push_str(&format!(
                "; {} particles tie within 1e-6 Dp, took the first ({i}), not {}",
                near.len(),
                others.join(" ")
            ));
        }
        if dist > p.dp {
            line.push_str(&format!("; warning: more than one Dp ({:e} m) from the point", p.dp));
        }
        lpmsph::say!("{}", &line[2..]);
        csv.push_str(&line);
        csv.push('\n');
        picked.push(i);
    }
    csv.push_str(COLUMNS);
    csv.push('\n');
    for path in &run.snapshots {
        let s = read_snapshot(&run, path)?;
        let f = &s.fields;
        for (k, &i) in picked.iter().enumerate() {
            // `+ 0.0` turns -0 into 0: the CSV shows no "-0.000000000e0".
            let (q, u, v, st) = (
                p.pos[i],
                f.u[i].map(|x| x + 0.0),
                f.v[i].map(|x| x + 0.0),
                f.stress[i].map(|x| x + 0.0),
            );
            let s1 = principal_stresses(st).0 + 0.0;
            let d = damage_of(p.initial[i], f.intact[i]);
            csv.push_str(&format!(
                "{:.9e},{k},{i},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{s1:.9e},{d:.9e}\n",
                s.time, q[0], q[1], u[0], u[1], v[0], v[1], st[0], st[1], st[2]
            ));
        }
    }
    lpmsph_postprocess::write_text(&out, &csv)?;
    lpmsph::say!(
        "wrote {} ({} points x {} snapshots)",
        out.display(),
        picked.len(),
        run.snapshots.len()
    );
    Ok(())
}

fn main() -> ExitCode {
    lpmsph_postprocess::finish("lpmsph-probe", run(&Args::parse()))
}
