//! Bond kinematics and forces of the LPM solid (lpm-formulation.md), written
//! once for every precision.
//!
//! Displacement formulation: with the reference bond vector `X = X_I - X_J`
//! and the relative displacement `du = u_I - u_J`, the elongation is
//! `dL = (2 X.du + du.du) / (|X + du| + |X|)`, which keeps its digits in f32.

use crate::model::lattice::{reference_length, reference_vector, SLOTS};
use crate::model::real::Real;

/// Reference geometry of the eight slots in precision `R`.
#[derive(Clone, Copy, Debug)]
pub struct SlotGeometry<R> {
    /// Reference vector X_IJ per slot.
    pub x: [[R; 2]; SLOTS],
    /// Reference length |X_IJ| per slot.
    pub len: [R; SLOTS],
}

impl<R: Real> SlotGeometry<R> {
    /// Geometry for lattice spacing `dp`.
    pub fn new(dp: f64) -> Self {
        let mut x = [[R::ZERO; 2]; SLOTS];
        let mut len = [R::ZERO; SLOTS];
        for s in 0..SLOTS {
            let v = reference_vector(s, dp);
            x[s] = [R::from_f64(v[0]), R::from_f64(v[1])];
            len[s] = R::from_f64(reference_length(s, dp));
        }
        Self { x, len }
    }
}

/// Current state of one bond.
#[derive(Clone, Copy, Debug)]
pub struct BondKinematics<R> {
    /// Elongation dL \[m\].
    pub dl: R,
    /// Current bond vector r_I - r_J.
    pub r: [R; 2],
    /// Current length |r_I - r_J|.
    pub len: R,
}

/// Elongation and current vector of the bond with reference vector `x`
/// (length `l0`) for displacements `ui`, `uj`.
#[inline(always)]
pub fn kinematics<R: Real>(x: [R; 2], l0: R, ui: [R; 2], uj: [R; 2]) -> BondKinematics<R> {
    let du = [ui[0] - uj[0], ui[1] - uj[1]];
    let r = [x[0] + du[0], x[1] + du[1]];
    let len = (r[0] * r[0] + r[1] * r[1]).sqrt();
    let two = R::ONE + R::ONE;
    let dl = (two * (x[0] * du[0] + x[1] * du[1]) + du[0] * du[0] + du[1] * du[1]) / (len + l0);
    BondKinematics { dl, r, len }
}

/// Series stiffness of a bond between particles of stiffness `ki` and `kj`
/// (two half-bonds in series; equal to `ki` within one material).
#[inline(always)]
pub fn bond_stiffness<R: Real>(ki: R, kj: R) -> R {
    if ki == kj {
        ki
    } else {
        (R::ONE + R::ONE) * ki * kj / (ki + kj)
    }
}

/// Scalar bond force f_IJ = -(1 - D_IJ) [k dL + T_I S_I^l + T_J S_J^l] (negative in tension).
#[inline(always)]
pub fn bond_force<R: Real>(intact: R, k: R, dl: R, ts_i: R, ts_j: R) -> R {
    -(intact * (k * dl + ts_i + ts_j))
}

/// Principal stresses (sigma_1 >= sigma_2) of a 2D stress (sxx, szz, sxz).
#[inline]
pub fn principal_stresses(s: [f64; 3]) -> (f64, f64) {
    let c = 0.5 * (s[0] + s[1]);
    let r = (0.25 * (s[0] - s[1]).powi(2) + s[2] * s[2]).sqrt();
    (c + r, c - r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_elongation_keeps_digits() {
        // Steel at 10 MPa with dp = 0.02 mm: dL ~ 1e-9 m at positions ~1e-2 m.
        let dp = 2e-5;
        let strain = 5e-5;
        let g = SlotGeometry::<f32>::new(dp);
        let ui = [0.01f32 * strain as f32, 0.0];
        let uj = [(0.01 + dp as f32 as f64) as f32 * strain as f32, 0.0];
        let k = kinematics(g.x[0], g.len[0], ui, uj);
        let exact = dp * strain;
        assert!(((k.dl as f64) / exact - 1.0).abs() < 1e-3, "{} vs {}", k.dl, exact);
    }

    #[test]
    fn principal_of_pure_shear() {
        let (s1, s2) = principal_stresses([0.0, 0.0, 3.0]);
        assert!((s1 - 3.0).abs() < 1e-12 && (s2 + 3.0).abs() < 1e-12);
    }
}
