//! Initial cracks (paper Fig. 2).
//!
//! - RB (remove bonds): every bond whose segment crosses the crack segment is
//!   cut; the two diagonals that cross exactly at the tip are kept (the
//!   segment is half-open at the tip), so the crack-front particles keep all
//!   their bonds. Cutting them too moves the effective tip half a cell ahead:
//!   case A gives K_I 8.7 % high at Dp = 0.05 mm that way, against +1.8 % with
//!   the tip bonds kept. With
//!   snapping, the crack line runs midway between two lattice columns (or rows)
//!   and the tip sits at the centre of a lattice cell, so the crack-front
//!   particles lie at r = Dp/sqrt(2), theta = 45 deg from the tip.
//! - RP (remove particles): every particle closer than Dp/2 to the crack
//!   segment is removed. With snapping, the line runs through a particle column
//!   and the tip lies midway between two particles, so the crack-front particle
//!   is at r = Dp/2, theta = 0.
//!
//! Snapping applies to axis-aligned cracks (x or z constant); other cracks are
//! used as written.

use crate::case::{Case, CaseError, Crack, CrackMethod};
use crate::model::lattice::{NO_NEIGHBOUR, SLOTS};
use crate::model::particles::SolidParticles;

/// A crack as placed on the lattice.
#[derive(Clone, Debug, PartialEq)]
pub struct SnappedCrack {
    /// Name.
    pub name: String,
    /// RB or RP.
    pub method: CrackMethod,
    /// Start point (x, z).
    pub start: [f64; 2],
    /// Tip (x, z).
    pub tip: [f64; 2],
    /// Unit vector from start to tip (direction of growth).
    pub dir: [f64; 2],
}

/// Places a crack on a lattice of spacing `dp` (see the module notes).
pub fn snapped_crack(c: &Crack, dp: f64) -> SnappedCrack {
    let (mut start, mut tip) = (c.start, c.tip);
    if c.snap {
        // Axis along which the crack runs (0 = x, 1 = z), if axis-aligned.
        let axis = if (start[0] - tip[0]).abs() < 1e-9 * dp {
            Some(1)
        } else if (start[1] - tip[1]).abs() < 1e-9 * dp {
            Some(0)
        } else {
            None
        };
        if let Some(a) = axis {
            let across = 1 - a;
            let line = match c.method {
                // Midway between particle columns: a multiple of dp.
                CrackMethod::RemoveBonds => (tip[across] / dp).round() * dp,
                // Through a particle column: (n + 1/2) dp (ties to the larger).
                CrackMethod::RemoveParticles => ((tip[across] / dp).floor() + 0.5) * dp,
            };
            start[across] = line;
            tip[across] = line;
            // The tip along the crack sits midway between particle rows.
            tip[a] = (tip[a] / dp).round() * dp;
        }
    }
    let d = [tip[0] - start[0], tip[1] - start[1]];
    let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
    SnappedCrack {
        name: c.name.clone(),
        method: c.method,
        start,
        tip,
        dir: [d[0] / len, d[1] / len],
    }
}

/// Distance from `p` to the segment `a`-`b`.
fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let t = ((ap[0] * ab[0] + ap[1] * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])).clamp(0.0, 1.0);
    let q = [a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1]];
    (q[0] * q[0] + q[1] * q[1]).sqrt()
}

/// True when segment p1-p2 (a bond) crosses segment q1-q2 (a crack): the start
/// of the crack included, its tip excluded (both within `tol` of the crack length).
fn segments_cross(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2], tol: f64) -> bool {
    let r = [p2[0] - p1[0], p2[1] - p1[1]];
    let s = [q2[0] - q1[0], q2[1] - q1[1]];
    let denom = r[0] * s[1] - r[1] * s[0];
    if denom.abs() < 1e-30 {
        return false; // parallel
    }
    let qp = [q1[0] - p1[0], q1[1] - p1[1]];
    let t = (qp[0] * s[1] - qp[1] * s[0]) / denom; // along the bond
    let u = (qp[0] * r[1] - qp[1] * r[0]) / denom; // along the crack
    t > 0.0 && t < 1.0 && u >= -tol && u <= 1.0 - tol
}

fn outside_error(case: &Case, c: &Crack, sc: &SnappedCrack) -> CaseError {
    CaseError::at(
        &case.file,
        c.line,
        "crack",
        format!(
            "crack '{}' (tip at x = {}, z = {} after snapping) lies outside the body: the tip must be inside the solid",
            c.name, sc.tip[0], sc.tip[1]
        ),
    )
}

/// The tip must have a particle within 1.5 Dp.
fn tip_inside(p: &SolidParticles, sc: &SnappedCrack) -> bool {
    let r = 1.5 * p.dp;
    p.pos
        .iter()
        .any(|q| (q[0] - sc.tip[0]).powi(2) + (q[1] - sc.tip[1]).powi(2) <= r * r)
}

/// Indices of the particles that RP cracks remove (before bonds are built).
pub fn particles_removed_by_cracks(case: &Case, p: &SolidParticles) -> Result<Vec<usize>, CaseError> {
    let mut removed = Vec::new();
    for c in case.cracks.iter().filter(|c| c.method == CrackMethod::RemoveParticles) {
        let sc = snapped_crack(c, case.dp);
        if !tip_inside(p, &sc) {
            return Err(outside_error(case, c, &sc));
        }
        let before = removed.len();
        for (i, q) in p.pos.iter().enumerate() {
            if point_segment_distance(*q, sc.start, sc.tip) < 0.5 * case.dp * (1.0 - 1e-9) {
                removed.push(i);
            }
        }
        if removed.len() == before {
            return Err(outside_error(case, c, &sc));
        }
    }
    removed.sort_unstable();
    removed.dedup();
    Ok(removed)
}

/// Cuts the bonds crossing RB cracks. Returns the number of bonds cut.
pub fn apply_cracks(case: &Case, p: &mut SolidParticles) -> Result<usize, CaseError> {
    let mut total = 0;
    for c in case.cracks.iter().filter(|c| c.method == CrackMethod::RemoveBonds) {
        let sc = snapped_crack(c, case.dp);
        if !tip_inside(p, &sc) {
            return Err(outside_error(case, c, &sc));
        }
        let len = ((sc.tip[0] - sc.start[0]).powi(2) + (sc.tip[1] - sc.start[1]).powi(2)).sqrt();
        let tol = 1e-9 * case.dp / len;
        let (lo, hi) = (
            [
                sc.start[0].min(sc.tip[0]) - 2.0 * case.dp,
                sc.start[1].min(sc.tip[1]) - 2.0 * case.dp,
            ],
            [
                sc.start[0].max(sc.tip[0]) + 2.0 * case.dp,
                sc.start[1].max(sc.tip[1]) + 2.0 * case.dp,
            ],
        );
        let mut cut = 0;
        for i in 0..p.len() {
            let a = p.pos[i];
            if a[0] < lo[0] || a[0] > hi[0] || a[1] < lo[1] || a[1] > hi[1] {
                continue;
            }
            for s in 0..SLOTS {
                let j = p.nbr[i][s];
                if j == NO_NEIGHBOUR || (j as usize) < i {
                    continue; // each bond once, from its lower-index end
                }
                if segments_cross(a, p.pos[j as usize], sc.start, sc.tip, tol) && p.break_bond(i, s) {
                    cut += 1;
                }
            }
        }
        if cut == 0 {
            return Err(outside_error(case, c, &sc));
        }
        total += cut;
    }
    Ok(total)
}

/// The crack-front particles of a crack: the particles ahead of the tip
/// (positive projection on the growth direction) nearest to it; ties within
/// 1e-6 Dp are all returned (RB gives the two at +-45 degrees).
pub fn crack_front_particles(p: &SolidParticles, sc: &SnappedCrack) -> Vec<usize> {
    let mut best = f64::INFINITY;
    let mut out = Vec::new();
    for (i, q) in p.pos.iter().enumerate() {
        let d = [q[0] - sc.tip[0], q[1] - sc.tip[1]];
        if d[0] * sc.dir[0] + d[1] * sc.dir[1] <= 0.0 {
            continue;
        }
        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if r < best - 1e-6 * p.dp {
            best = r;
            out.clear();
            out.push(i);
        } else if (r - best).abs() <= 1e-6 * p.dp {
            out.push(i);
        }
    }
    out
}
