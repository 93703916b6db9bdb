//! `lpmsph-cracktip RUNDIR`: crack tips, branches and tip speed over time, from
//! the damage of the snapshots of a run.
//!
//! Method (per snapshot, per initial crack):
//! - cracked particles: those with damage D_I >= `--damage` (default 0.99: the
//!   particles that failed and lost all their bonds);
//! - r = distance of each cracked particle from the initial (snapped) tip;
//!   only particles ahead of the tip (positive projection on the crack
//!   direction) or within `--linkage` of the tip count;
//! - branches: the cracked particles in the front shell r > r_max - `--shell`
//!   (default 10 Dp) are grouped by single linkage (two particles closer than
//!   `--linkage`, default 3 Dp, are in the same group); each group is a branch
//!   and its particle with the largest r is that branch's tip;
//! - the leading tip is the tip with the largest r; its speed is the slope of a
//!   least-squares line through r_max(t) over the snapshots within
//!   +-`--window` (default 2) of the current one (a centred moving fit, which
//!   smooths the one-particle steps of the lattice).
//!
//! Writes `RUNDIR/CrackTips.csv` (one row per snapshot: time, branches, leading
//! tip position, distance and speed) and `RUNDIR/CrackBranches.csv` (one row
//! per branch tip per snapshot).

use clap::Parser;
use lpmsph::model::particles::damage_of;
use lpmsph_postprocess::{load_run, read_snapshot};
use std::path::PathBuf;
use std::process::ExitCode;

/// Crack tips, branches and tip speed over time.
#[derive(Parser, Debug)]
#[command(
    version,
    about = "crack tips, branches and tip speed over time, from the damage in the snapshots (lpmsph)"
)]
struct Args {
    /// Run directory (holds data/Part_*.bin).
    rundir: PathBuf,
    /// Directory written by gencase (default: RUNDIR).
    #[arg(long)]
    case: Option<PathBuf>,
    /// Damage from which a particle counts as cracked.
    #[arg(long, default_value_t = 0.99)]
    damage: f64,
    /// Depth of the front shell, in Dp.
    #[arg(long, default_value_t = 10.0)]
    shell: f64,
    /// Single-linkage distance of a branch, in Dp.
    #[arg(long, default_value_t = 3.0)]
    linkage: f64,
    /// Half-width of the speed fit, in snapshots.
    #[arg(long, default_value_t = 2)]
    window: usize,
}

/// Groups points by single linkage at distance `d`; returns group ids.
fn link(points: &[[f64; 2]], d: f64) -> Vec<usize> {
    let n = points.len();
    let mut id: Vec<usize> = (0..n).collect();
    fn root(id: &mut [usize], mut i: usize) -> usize {
        while id[i] != i {
            id[i] = id[id[i]];
            i = id[i];
        }
        i
    }
    for a in 0..n {
        for b in a + 1..n {
            let (dx, dz) = (points[a][0] - points[b][0], points[a][1] - points[b][1]);
            if dx * dx + dz * dz <= d * d {
                let (ra, rb) = (root(&mut id, a), root(&mut id, b));
                if ra != rb {
                    id[ra] = rb;
                }
            }
        }
    }
    (0..n).map(|i| root(&mut id, i)).collect()
}

fn run(a: &Args) -> Result<(), String> {
    let run = load_run(&a.rundir, a.case.as_ref().unwrap_or(&a.rundir))?;
    let fronts = lpmsph_postprocess::crack_fronts_of(&run, a.case.as_ref().unwrap_or(&a.rundir), "no initial tip to track from")?;
    let p = &run.particles;
    let dp = p.dp;
    // Per crack: (time, tips [(x, z, r)]).
    let mut series: Vec<Vec<(f64, Vec<[f64; 3]>)>> = vec![Vec::new(); fronts.len()];
    for path in &run.snapshots {
        let s = read_snapshot(&run, path)?;
        for (c, f) in fronts.iter().enumerate() {
            let tip0 = f.crack.tip;
            let mut pts = Vec::new();
            for i in 0..p.len() {
                if p.initial[i] == 0 || damage_of(p.initial[i], s.fields.intact[i]) < a.damage {
                    continue;
                }
                let d = [p.pos[i][0] - tip0[0], p.pos[i][1] - tip0[1]];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if d[0] * f.crack.dir[0] + d[1] * f.crack.dir[1] > 0.0 || r <= a.linkage * dp {
                    pts.push([p.pos[i][0], p.pos[i][1], r]);
                }
            }
            let tips = if pts.is_empty() {
                Vec::new()
            } else {
                let rmax = pts.iter().map(|q| q[2]).fold(0.0, f64::max);
                let shell: Vec<[f64; 3]> = pts.into_iter().filter(|q| q[2] > rmax - a.shell * dp).collect();
                let xy: Vec<[f64; 2]> = shell.iter().map(|q| [q[0], q[1]]).collect();
                let ids = link(&xy, a.linkage * dp * (1.0 + 1e-9));
                let mut best: std::collections::BTreeMap<usize, [f64; 3]> = Default::default();
                for (q, g) in shell.iter().zip(ids) {
                    let e = best.entry(g).or_insert(*q);
                    if q[2] > e[2] {
                        *e = *q;
                    }
                }
                let mut t: Vec<[f64; 3]> = best.into_values().collect();
                t.sort_by(|x, y| y[2].total_cmp(&x[2]));
                t
            };
            series[c].push((s.time, tips));
        }
    }
    let mut main = String::from("time [s],crack,branches,tip_x [m],tip_z [m],tip_distance [m],tip_speed [m/s]\n");
    let mut branches = String::from("time [s],crack,branch,tip_x [m],tip_z [m],tip_distance [m]\n");
    for (c, ser) in series.iter().enumerate() {
        let name = &fronts[c].crack.name;
        let r: Vec<f64> = ser.iter().map(|(_, t)| t.first().map(|q| q[2]).unwrap_or(0.0)).collect();
        for (k, (time, tips)) in ser.iter().enumerate() {
            let (lo, hi) = (k.saturating_sub(a.window), (k + a.window).min(ser.len() - 1));
            let speed = if hi > lo {
                let ts: Vec<f64> = (lo..=hi).map(|j| ser[j].0).collect();
                let rs = &r[lo..=hi];
                let n = ts.len() as f64;
                let (mt, mr) = (ts.iter().sum::<f64>() / n, rs.iter().sum::<f64>() / n);
                let sxy: f64 = ts.iter().zip(rs).map(|(t, x)| (t - mt) * (x - mr)).sum();
                let sxx: f64 = ts.iter().map(|t| (t - mt).powi(2)).sum();
                sxy / sxx
            } else {
                0.0
            };
            match tips.first() {
                Some(q) => main.push_str(&format!(
                    "{time:.9e},{name},{},{:.9e},{:.9e},{:.9e},{speed:.6e}\n",
                    tips.len(),
                    q[0],
                    q[1],
                    q[2]
                )),
                None => main.push_str(&format!("{time:.9e},{name},0,,,0,{speed:.6e}\n")),
            }
            for (b, q) in tips.iter().enumerate() {
                branches.push_str(&format!("{time:.9e},{name},{},{:.9e},{:.9e},{:.9e}\n", b + 1, q[0], q[1], q[2]));
            }
        }
        let first = ser.iter().find(|(_, t)| !t.is_empty()).map(|(t, _)| *t);
        let most = ser.iter().map(|(_, t)| t.len()).max().unwrap_or(0);
        lpmsph::say!(
            "crack {name}: first cracked particle in the snapshot at t = {}, at most {most} branch tip(s), final tip distance {:.4e} m",
            first.map(|t| format!("{t:.4e} s")).unwrap_or_else(|| "never".into()),
            r.last().copied().unwrap_or(0.0)
        );
    }
    for (file, text) in [("CrackTips.csv", main), ("CrackBranches.csv", branches)] {
        let out = a.rundir.join(file);
        lpmsph_postprocess::write_text(&out, &text)?;
        lpmsph::say!("wrote {}", out.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    lpmsph_postprocess::finish("lpmsph-cracktip", run(&Args::parse()))
}
