//! `lpmsph-sif RUNDIR`: mode-I stress intensity factor of every initial crack
//! over time, K_I = c sigma_1 sqrt(pi Dp) at the crack-front particle with the
//! largest sigma_1 (c = 0.951, paper Eq. 6, for RB cracks; 1, Eq. 5, for RP).
//! Writes `SIF.csv` and prints the last value of each crack.

use clap::Parser;
use lpmsph::fracture::stress_intensity;
use lpmsph_postprocess::{load_run, read_snapshot};
use std::path::PathBuf;
use std::process::ExitCode;

/// K_I of the initial cracks from the snapshots of a run.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Run directory (holds data/Part_*.bin).
    rundir: PathBuf,
    /// Directory written by gencase (default: RUNDIR).
    #[arg(long)]
    case: Option<PathBuf>,
    /// Output CSV (default: RUNDIR/SIF.csv).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Only the last snapshot.
    #[arg(long)]
    last: bool,
}

fn run(a: &Args) -> Result<(), String> {
    let run = load_run(&a.rundir, a.case.as_ref().unwrap_or(&a.rundir))?;
    let fronts = lpmsph_postprocess::crack_fronts_of(
        &run,
        a.case.as_ref().unwrap_or(&a.rundir),
        "there is no stress intensity factor to compute",
    )?;
    let out = a.out.clone().unwrap_or_else(|| a.rundir.join("SIF.csv"));
    let mut csv =
        String::from("time [s],crack,method,particle,x [m],z [m],sigma1 [Pa],K_I [Pa m^0.5],sigma_n [Pa],K_I_sigma_n [Pa m^0.5]\n");
    let snaps: Vec<_> = if a.last {
        run.snapshots.last().cloned().into_iter().collect()
    } else {
        run.snapshots.clone()
    };
    let mut last = Vec::new();
    for path in &snaps {
        let s = read_snapshot(&run, path)?;
        last.clear();
        for f in &fronts {
            let r = stress_intensity(f, &s.fields, run.particles.dp);
            let (k, i, s1) = (r.k_i, r.particle, r.sigma1);
            let q = run.particles.pos[i];
            csv.push_str(&format!(
                "{:.9e},{},{},{i},{:.9e},{:.9e},{s1:.9e},{k:.9e},{:.9e},{:.9e}\n",
                s.time,
                f.crack.name,
                f.crack.method.name(),
                q[0],
                q[1],
                r.sigma_n,
                r.k_i_sigma_n
            ));
            last.push((f.crack.name.clone(), s.time, k, r.k_i_sigma_n));
        }
    }
    lpmsph_postprocess::write_text(&out, &csv)?;
    for (name, t, k, kn) in last {
        lpmsph::say!("crack {name}: K_I = {k:.6e} Pa m^0.5 at t = {t:.6e} s (from sigma_n instead of sigma_1: {kn:.6e})");
    }
    lpmsph::say!("wrote {}", out.display());
    Ok(())
}

fn main() -> ExitCode {
    lpmsph_postprocess::finish("lpmsph-sif", run(&Args::parse()))
}
