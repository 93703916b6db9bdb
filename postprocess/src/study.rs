//! Error against resolution and run time: measuring a run against the
//! references its case declares (`<validation>`), and the observed order of
//! convergence over a set of runs. Used by `lpmsph-study`.

use crate::{load_run, read_snapshot};
use lpmsph::case::{Norm, Quantity, Reference, Statistic, Target};
use lpmsph::fracture::{crack_fronts, stress_intensity};
use std::path::Path;

/// A run measured against one reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The measured value (for a curve: the measured value at the worst sample).
    pub value: f64,
    /// The reference value (for a curve: the reference at the worst sample).
    pub target: f64,
    /// Relative error: measured / target - 1 for a value; the curve norm
    /// (max or L2, not signed) for a curve.
    pub error: f64,
    /// For a curve: x of the worst sample \[SI\] and the number of samples compared.
    pub worst_at: Option<(f64, usize)>,
}

impl Measured {
    /// Whether the error is inside a reference's acceptance band (None
    /// when the reference states no tolerance).
    pub fn within(&self, tolerance: Option<f64>) -> Option<bool> {
        tolerance.map(|t| self.error.abs() <= t)
    }
}

/// Key-value lines of a `Run.summary`.
pub fn summary(dir: &Path) -> Result<Vec<(String, String)>, String> {
    let path = dir.join("Run.summary");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e} (did the run complete?)", path.display()))?;
    Ok(text
        .lines()
        .filter_map(|l| l.split_once(' ').map(|(k, v)| (k.to_string(), v.trim().to_string())))
        .collect())
}

/// One value of a `Run.summary` (see [`summary`]).
pub fn summary_value(s: &[(String, String)], key: &str) -> Option<String> {
    s.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone())
}

/// Time of the first failure from `Run.summary` (`first_fracture t T step S particle P`).
fn first_fracture_time(dir: &Path) -> Result<f64, String> {
    let s = summary(dir)?;
    let v = summary_value(&s, "first_fracture").unwrap_or_default();
    let mut w = v.split_whitespace();
    match (w.next(), w.next().and_then(|t| t.parse::<f64>().ok())) {
        (Some("t"), Some(t)) => Ok(t),
        _ => Err(format!("{}: no particle failed in this run", dir.join("Run.summary").display())),
    }
}

/// Linear interpolation of a curve with increasing x (clamped at the ends).
pub fn interpolate(points: &[(f64, f64)], x: f64) -> f64 {
    let k = points.partition_point(|p| p.0 < x);
    if k == 0 {
        return points[0].1;
    }
    if k == points.len() {
        return points[k - 1].1;
    }
    let (a, b) = (points[k - 1], points[k]);
    a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
}

/// Compares samples (x, y) with a reference curve over [from, to].
pub fn curve_error(samples: &[(f64, f64)], points: &[(f64, f64)], from: f64, to: f64, norm: Norm) -> Result<Measured, String> {
    let inside: Vec<(f64, f64, f64)> = samples
        .iter()
        .filter(|s| s.0 >= from && s.0 <= to)
        .map(|&(x, y)| (x, y, interpolate(points, x)))
        .collect();
    if inside.is_empty() {
        return Err(format!(
            "no sample between x = {from:e} and {to:e}: is TimeMax or TimeOut too coarse?"
        ));
    }
    let mut worst = (0.0f64, inside[0]);
    for &s in &inside {
        let e = s.1 / s.2 - 1.0;
        if e.abs() > worst.0.abs() || !e.is_finite() {
            worst = (e, s);
        }
    }
    let error = match norm {
        Norm::Max => worst.0.abs(),
        Norm::L2 => {
            let num: f64 = inside.iter().map(|s| (s.1 - s.2).powi(2)).sum();
            let den: f64 = inside.iter().map(|s| s.2 * s.2).sum();
            (num / den).sqrt()
        }
    };
    Ok(Measured {
        value: worst.1 .1,
        target: worst.1 .2,
        error,
        worst_at: Some((worst.1 .0, inside.len())),
    })
}

/// A scalar measurement against a value reference.
fn scalar(r: &Reference, m: f64) -> Result<Measured, String> {
    let Target::Value(t) = r.target else {
        return Err(format!(
            "reference '{}': a {} is compared with value=, not a curve",
            r.name,
            r.quantity.keyword()
        ));
    };
    Ok(Measured {
        value: m,
        target: t,
        error: if t == 0.0 { m } else { m / t - 1.0 },
        worst_at: None,
    })
}

/// (time, K_I) of every snapshot (only the last one unless `history`) for
/// each SIF reference of `refs`, read in one pass over the snapshots; None
/// for the other references.
fn sif_samples(refs: &[Reference], run_dir: &Path, case_dir: &Path) -> Result<Vec<Option<Vec<(f64, f64)>>>, String> {
    let wanted: Vec<Option<(usize, bool)>> = refs
        .iter()
        .map(|r| match r.quantity {
            Quantity::Sif { crack, sigma_n } | Quantity::SifHistory { crack, sigma_n } => Some((crack, sigma_n)),
            _ => None,
        })
        .collect();
    if wanted.iter().all(Option::is_none) {
        return Ok(vec![None; refs.len()]);
    }
    let run = load_run(run_dir, case_dir)?;
    let fronts = crack_fronts(&run.case, &run.particles);
    let history = refs.iter().any(|r| matches!(r.quantity, Quantity::SifHistory { .. }));
    let snaps = if history {
        &run.snapshots[..]
    } else {
        &run.snapshots[run.snapshots.len() - 1..]
    };
    let mut out: Vec<Option<Vec<(f64, f64)>>> = wanted.iter().map(|w| w.map(|_| Vec::new())).collect();
    for p in snaps {
        let s = read_snapshot(&run, p)?;
        for (w, o) in wanted.iter().zip(out.iter_mut()) {
            let (Some((crack, sigma_n)), Some(o)) = (w, o) else { continue };
            let name = &run.case.cracks[*crack].name;
            let front = fronts
                .iter()
                .find(|f| &f.crack.name == name)
                .ok_or_else(|| format!("{}: crack '{name}' has no crack-front particle", case_dir.display()))?;
            let k = stress_intensity(front, &s.fields, run.particles.dp);
            o.push((s.time, if *sigma_n { k.k_i_sigma_n } else { k.k_i }));
        }
    }
    Ok(out)
}

/// Normal traction of boundary `boundary` in `Reactions.csv` at time `t`.
fn reaction_stress_at(run_dir: &Path, case_dir: &Path, boundary: usize, t: f64) -> Result<f64, String> {
    let case = lpmsph::case::read_case(&case_dir.join("case.xml"), &[]).map_err(|e| e.to_string())?;
    let name = &case.boundaries[boundary].name;
    let path = run_dir.join("Reactions.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = format!("{name} sigma_n [Pa]");
    let c = head
        .iter()
        .position(|h| *h == col)
        .ok_or_else(|| format!("{}: no column '{col}'", path.display()))?;
    let rows: Vec<(f64, f64)> = lines
        .filter_map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            Some((v.first()?.parse().ok()?, v.get(c)?.parse().ok()?))
        })
        .collect();
    if rows.len() < 2 || rows[rows.len() - 1].0 < t {
        return Err(format!(
            "{}: no reaction sample after the first fracture at t = {t:e} s",
            path.display()
        ));
    }
    Ok(interpolate(&rows, t))
}

/// Time of the first snapshot in which the particle nearest to `point` has
/// no path of intact bonds to the particles of boundary `boundary`.
fn separation_time(run_dir: &Path, case_dir: &Path, boundary: usize, point: [f64; 2]) -> Result<f64, String> {
    let run = load_run(run_dir, case_dir)?;
    let p = &run.particles;
    let sep = lpmsph::fracture::Separation::new(&run.case, p, boundary, point).map_err(|e| format!("{}: {e}", case_dir.display()))?;
    let mut last = f64::NAN;
    for f in &run.snapshots {
        let s = read_snapshot(&run, f)?;
        if sep.separated(p, &s.fields.intact) {
            return Ok(s.time);
        }
        last = s.time;
    }
    Err(format!(
        "the particle at ({:e}, {:e}) m is still bonded to '{}' in the last snapshot (t = {last:e} s)",
        p.pos[sep.particle][0], p.pos[sep.particle][1], run.case.boundaries[boundary].name
    ))
}

/// Measures the run in `run_dir` (prepared by gencase in `case_dir`) against
/// every reference, reading each snapshot at most once.
pub fn measure_all(refs: &[Reference], run_dir: &Path, case_dir: &Path) -> Vec<Result<Measured, String>> {
    let sif = match sif_samples(refs, run_dir, case_dir) {
        Ok(s) => s,
        Err(e) => return refs.iter().map(|_| Err(e.clone())).collect(),
    };
    refs.iter()
        .zip(sif)
        .map(|(r, samples)| match (&r.quantity, samples) {
            (Quantity::SifHistory { .. }, Some(samples)) => match &r.target {
                Target::Curve { points, from, to, norm } => curve_error(&samples, points, *from, *to, *norm),
                Target::Value(_) => Err(format!("reference '{}': a sif_history is compared with a curve", r.name)),
            },
            (Quantity::Sif { .. }, Some(samples)) => scalar(r, samples.last().expect("at least one snapshot").1),
            (Quantity::FirstFractureTime, _) => scalar(r, first_fracture_time(run_dir)?),
            (Quantity::SeparationTime { boundary, point }, _) => scalar(r, separation_time(run_dir, case_dir, *boundary, *point)?),
            (
                Quantity::Output {
                    file,
                    column,
                    statistic,
                    window,
                },
                _,
            ) => {
                let series = output_column(&run_dir.join(file), column)?;
                let inside: Vec<(f64, f64)> = series.into_iter().filter(|p| p.0 >= window.0 && p.0 <= window.1).collect();
                if inside.is_empty() {
                    return Err(format!("reference '{}': {file} has no row in the time window", r.name));
                }
                match (statistic, &r.target) {
                    (Statistic::History, Target::Curve { points, from, to, norm }) => curve_error(&inside, points, *from, *to, *norm),
                    (Statistic::History, Target::Value(_)) => Err(format!("reference '{}': a history is compared with a curve", r.name)),
                    (s, _) => scalar(r, statistic_of(*s, &inside)),
                }
            }
            (Quantity::ReactionStressAtFirstFracture { boundary }, _) => {
                let t_f = first_fracture_time(run_dir)?;
                scalar(r, reaction_stress_at(run_dir, case_dir, *boundary, t_f)?)
            }
            _ => unreachable!("sif_samples measures every SIF reference"),
        })
        .collect()
}

/// (time, value) of a column of a run's CSV output (first column: time;
/// `#` lines skipped; rows whose cells do not parse are skipped).
pub fn output_column(path: &Path, column: &str) -> Result<Vec<(f64, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').map(str::trim).collect();
    let k = head
        .iter()
        .position(|h| *h == column)
        .ok_or_else(|| format!("{}: no column '{column}' (the header has: {})", path.display(), head.join(", ")))?;
    Ok(lines
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let t = c.first()?.trim().parse::<f64>().ok()?;
            let y = c.get(k)?.trim().parse::<f64>().ok()?;
            (t.is_finite() && y.is_finite()).then_some((t, y))
        })
        .collect())
}

/// A statistic of (time, value) samples (not `History`).
pub fn statistic_of(s: Statistic, pts: &[(f64, f64)]) -> f64 {
    let min = pts
        .iter()
        .copied()
        .fold((f64::NAN, f64::INFINITY), |a, p| if p.1 < a.1 { p } else { a });
    let max = pts
        .iter()
        .copied()
        .fold((f64::NAN, f64::NEG_INFINITY), |a, p| if p.1 > a.1 { p } else { a });
    match s {
        Statistic::Mean => pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64,
        Statistic::Min => min.1,
        Statistic::Max => max.1,
        Statistic::TimeOfMin => min.0,
        Statistic::TimeOfMax => max.0,
        Statistic::Drift => {
            let y0 = pts[0].1;
            pts.iter().map(|p| (p.1 - y0).abs()).fold(0.0, f64::max) / y0.abs()
        }
        Statistic::SettleTime(fraction) => {
            let y_end = pts[pts.len() - 1].1;
            let reach = pts.iter().map(|p| (p.1 - y_end).abs()).fold(0.0, f64::max);
            let band = fraction * reach;
            match pts.iter().rposition(|p| (p.1 - y_end).abs() > band) {
                // Where the distance crosses the band between the last sample
                // outside it and the next one (linear in between).
                Some(i) if i + 1 < pts.len() => {
                    let (a, b) = (pts[i], pts[i + 1]);
                    let (da, db) = ((a.1 - y_end).abs(), (b.1 - y_end).abs());
                    a.0 + (b.0 - a.0) * (da - band) / (da - db)
                }
                _ => pts[0].0,
            }
        }
        Statistic::History => f64::NAN,
    }
}

/// Observed order of convergence: the least-squares slope of ln|error|
/// against ln Dp, over the runs with a finite, non-zero error (at least 2).
pub fn observed_order(dp: &[f64], error: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = dp
        .iter()
        .zip(error)
        .filter(|(d, e)| **d > 0.0 && e.is_finite() && **e != 0.0)
        .map(|(d, e)| (d.ln(), e.abs().ln()))
        .collect();
    let distinct = pts.iter().map(|p| p.0.to_bits()).collect::<std::collections::BTreeSet<_>>().len();
    if distinct < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settle_time_is_where_a_motion_enters_its_final_band() {
        // x(t) = 1 - exp(-t): within 5 % of its final value (taken as the
        // value at t = 20) from t = -ln 0.05 = 2.9957 on; a decaying
        // oscillation settles where its envelope does, not at a zero crossing.
        let pts: Vec<(f64, f64)> = (0..=2000).map(|i| i as f64 * 0.01).map(|t| (t, 1.0 - (-t).exp())).collect();
        let t = statistic_of(Statistic::SettleTime(0.05), &pts);
        assert!((t - 0.05f64.ln().abs()).abs() < 1e-3, "{t}");
        let osc: Vec<(f64, f64)> = (0..=20000)
            .map(|i| i as f64 * 1e-3)
            .map(|t| (t, (-t).exp() * (10.0 * t).cos()))
            .collect();
        let t = statistic_of(Statistic::SettleTime(0.05), &osc);
        assert!(t > 2.7 && t < 3.0, "{t}");
    }

    #[test]
    fn order_of_a_power_law_is_its_exponent() {
        let dp = [0.4, 0.2, 0.1, 0.05];
        let e: Vec<f64> = dp.iter().map(|d: &f64| 3.0 * d.powf(1.5)).collect();
        assert!((observed_order(&dp, &e).unwrap() - 1.5).abs() < 1e-12);
        // Signs do not matter, zero errors are left out, one resolution gives none.
        let e2 = [-e[0], e[1], 0.0, -e[3]];
        assert!((observed_order(&dp, &e2).unwrap() - 1.5).abs() < 1e-12);
        assert_eq!(observed_order(&[0.1, 0.1], &[0.2, 0.3]), None);
    }

    #[test]
    fn curve_errors_interpolate_the_reference() {
        let points = [(0.0, 0.0), (1.0, 2.0), (2.0, 2.0)];
        assert_eq!(interpolate(&points, 0.25), 0.5);
        assert_eq!(interpolate(&points, 5.0), 2.0);
        let samples = [(0.5, 1.1), (1.5, 1.9), (3.0, 100.0)];
        let m = curve_error(&samples, &points, 0.5, 2.0, Norm::Max).unwrap();
        assert!((m.error - 0.1).abs() < 1e-12 && m.worst_at == Some((0.5, 2)));
        let l2 = curve_error(&samples, &points, 0.5, 2.0, Norm::L2).unwrap();
        assert!((l2.error - (0.02f64 / 5.0).sqrt()).abs() < 1e-12);
        assert!(curve_error(&samples, &points, 2.5, 2.9, Norm::Max).is_err());
    }
}
