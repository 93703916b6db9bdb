//! Particle selections of boundary conditions and probes.

use crate::case::{Face, Selection};
use crate::model::particles::SolidParticles;

/// Indices of the particles a selection picks, in increasing order.
pub fn select(p: &SolidParticles, sel: &Selection) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..p.len())
        .filter(|&i| sel.mk.is_none_or(|m| p.mk[i] == m))
        .filter(|&i| {
            sel.region.is_none_or(|(lo, hi)| {
                let q = p.pos[i];
                q[0] >= lo[0] && q[0] <= hi[0] && q[1] >= lo[1] && q[1] <= hi[1]
            })
        })
        .collect();
    if let Some(face) = sel.face {
        let key = |i: usize| match face {
            Face::XMin => -p.cell[i][0],
            Face::XMax => p.cell[i][0],
            Face::ZMin => -p.cell[i][1],
            Face::ZMax => p.cell[i][1],
        };
        if let Some(m) = idx.iter().map(|&i| key(i)).max() {
            idx.retain(|&i| key(i) == m);
        }
    }
    if let Some(pt) = sel.near {
        let d = |i: usize| (p.pos[i][0] - pt[0]).powi(2) + (p.pos[i][1] - pt[1]).powi(2);
        if let Some(best) = idx.iter().map(|&i| d(i)).min_by(|a, b| a.total_cmp(b)) {
            let tol = (best.sqrt() + 1e-6 * p.dp).powi(2);
            idx.retain(|&i| d(i) <= tol);
        }
    }
    idx
}
