//! Fracture mechanics read off the lattice: crack-front particles, the
//! mode-I stress intensity factor K_I = c sigma_1 sqrt(pi Dp) (paper Eq. 5, 6),
//! and whether a part has broken off its support.

use crate::backend::SolidFields;
use crate::case::Case;
use crate::gen::{crack::crack_front_particles, snapped_crack, SnappedCrack};
use crate::model::particles::{reachable, SolidParticles};

/// A crack with its front particles.
#[derive(Clone, Debug)]
pub struct CrackFront {
    /// The crack as placed on the lattice.
    pub crack: SnappedCrack,
    /// Crack-front particles (RB: two at +-45 deg; RP: one ahead of the tip).
    pub particles: Vec<usize>,
}

/// Crack fronts of every crack of the case.
pub fn crack_fronts(case: &Case, p: &SolidParticles) -> Vec<CrackFront> {
    case.cracks
        .iter()
        .map(|c| {
            let crack = snapped_crack(c, case.dp);
            let particles = crack_front_particles(p, &crack);
            CrackFront { crack, particles }
        })
        .collect()
}

/// Stress intensity factor of a crack read off its front particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sif {
    /// K_I = c sigma_1 sqrt(pi Dp) (paper Eq. 6 for RB, Eq. 5 for RP) \[Pa m^0.5\].
    pub k_i: f64,
    /// The front particle with the largest sigma_1.
    pub particle: usize,
    /// Its maximum principal stress \[Pa\].
    pub sigma1: f64,
    /// Its normal stress across the crack line, n.sigma.n with n normal to the
    /// crack \[Pa\] (the opening stress that Eq. 4 describes).
    pub sigma_n: f64,
    /// c sigma_n sqrt(pi Dp): the same estimate from the opening stress. At
    /// theta = 45 deg LEFM gives sigma_1 / sigma_n = 1.0215, so for RB cracks this
    /// is the variant without that bias (reported beside K_I, not used by it).
    pub k_i_sigma_n: f64,
}

/// K_I of a crack from the front particle with the largest sigma_1.
pub fn stress_intensity(front: &CrackFront, fields: &SolidFields, dp: f64) -> Sif {
    let (i, s1) = front
        .particles
        .iter()
        .map(|&i| (i, fields.sigma1(i)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a crack front has at least one particle");
    let n = [-front.crack.dir[1], front.crack.dir[0]];
    let st = fields.stress[i];
    let sigma_n = n[0] * n[0] * st[0] + n[1] * n[1] * st[1] + 2.0 * n[0] * n[1] * st[2];
    let c = front.crack.method.sif_factor() * (std::f64::consts::PI * dp).sqrt();
    Sif {
        k_i: c * s1,
        particle: i,
        sigma1: s1,
        sigma_n,
        k_i_sigma_n: c * sigma_n,
    }
}

/// Tada's edge-crack geometry factor F(a/W) (paper Eq. 22).
pub fn tada_edge_crack_factor(a_over_w: f64) -> f64 {
    let b = std::f64::consts::PI * a_over_w / 2.0;
    (b.tan() / b).sqrt() * (0.752 + 2.02 * a_over_w + 0.37 * (1.0 - b.sin()).powi(3)) / b.cos()
}

/// K_I of a single-edge-notch bend specimen with span 4W (paper Eq. 30).
pub fn senb_sif(p: f64, b: f64, w: f64, a: f64) -> f64 {
    let r = a / w;
    4.0 * p / b
        * (std::f64::consts::PI / w).sqrt()
        * (1.6 * r.powf(0.5) - 2.6 * r.powf(1.5) + 12.3 * r.powf(2.5) - 21.2 * r.powf(3.5) + 21.8 * r.powf(4.5))
}

/// A part and the support it may break off from: the particle nearest to a
/// point (the one a probe there samples) and the particles of one of the
/// case's boundary conditions. The rule of the `separation_time` reference.
pub struct Separation {
    support: Vec<usize>,
    /// The followed particle.
    pub particle: usize,
}

impl Separation {
    /// The particle nearest to `point` and the members of
    /// `case.boundaries[boundary]`; an error when the boundary conditions do
    /// not resolve or the case has no solid particle.
    pub fn new(case: &Case, p: &SolidParticles, boundary: usize, point: [f64; 2]) -> Result<Self, String> {
        let support = crate::solver::boundary::BoundarySetup::new(case, p)
            .map_err(|e| e.to_string())?
            .members
            .swap_remove(boundary);
        let near = crate::case::Selection {
            near: Some(point),
            ..Default::default()
        };
        let particle = *crate::gen::select(p, &near)
            .first()
            .ok_or_else(|| "the case has no solid particle".to_string())?;
        Ok(Self { support, particle })
    }

    /// True when, with the intact-bond masks `intact` (of a snapshot), the
    /// followed particle has no path of intact bonds left to the support.
    pub fn separated(&self, p: &SolidParticles, intact: &[u32]) -> bool {
        !reachable(&p.nbr, intact, &self.support)[self.particle]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn reference_values_of_the_paper() {
        // validation-cases.md: F(0.2) = 1.36666, K = 0.7660 MPa sqrt(m); SENB 0.52204 Pa sqrt(m).
        assert!((tada_edge_crack_factor(0.2) - 1.36666).abs() < 1e-4);
        let k = 10e6 * (std::f64::consts::PI * 1e-3).sqrt() * tada_edge_crack_factor(0.2);
        assert!((k / 1e6 - 0.7660).abs() < 5e-4, "{k}");
        assert!((senb_sif(0.02, 1.0, 0.04, 0.01) - 0.52204).abs() < 5e-5);
        assert!((crate::case::CrackMethod::RemoveBonds.sif_factor() - 0.951).abs() < 1e-3);
    }
}
