//! Linear elastic solid materials and the LPM constants that reproduce them
//! (`../shared/reference/lpm-formulation.md`): bond stiffnesses `k1`, `k2`, the
//! non-local parameter `T`, the stable explicit time step and the wave speeds.

/// 2D idealisation of the out-of-plane direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlaneModel {
    /// Plane strain (`eps_yy = 0`), admissible `nu` in (-1, 1/2).
    PlaneStrain,
    /// Plane stress (`s_yy = 0`), admissible `nu` in (-1, 1).
    PlaneStress,
}

impl PlaneModel {
    /// Parses the XML names `plane_strain` / `plane_stress`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "plane_strain" => Some(Self::PlaneStrain),
            "plane_stress" => Some(Self::PlaneStress),
            _ => None,
        }
    }
    /// The XML name.
    pub fn name(self) -> &'static str {
        match self {
            Self::PlaneStrain => "plane_strain",
            Self::PlaneStress => "plane_stress",
        }
    }
    /// Open interval of admissible Poisson ratios.
    pub fn nu_range(self) -> (f64, f64) {
        match self {
            Self::PlaneStrain => (-1.0, 0.5),
            Self::PlaneStress => (-1.0, 1.0),
        }
    }
}

/// A linear elastic material as written in the case.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name used by `<solid material="...">`.
    pub name: String,
    /// Young's modulus E \[Pa\].
    pub young: f64,
    /// Poisson ratio nu \[-\].
    pub poisson: f64,
    /// Density rho \[kg/m^3\].
    pub density: f64,
    /// Plane strain or plane stress.
    pub plane: PlaneModel,
    /// Out-of-plane thickness t \[m\].
    pub thickness: f64,
    /// Brittle failure parameters; None = the material never breaks.
    pub failure: Option<Failure>,
}

/// Brittle failure of a material (paper 2.1.1): a particle fails when its
/// sigma_1 exceeds sigma_UTS (onset, Rankine) and, with the SIF criterion, its
/// K_I = c sigma_1 sqrt(pi Dp) exceeds K_IC as well; a failed particle breaks
/// all its bonds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure {
    /// Ultimate tensile strength sigma_UTS \[Pa\].
    pub sigma_uts: f64,
    /// Fracture toughness K_IC \[Pa m^0.5\]; None = Rankine criterion only.
    pub k_ic: Option<f64>,
    /// Geometry factor c of K_I = c sigma_1 sqrt(pi Dp) (paper Eq. 6: 0.951).
    pub sif_factor: f64,
}

impl Failure {
    /// The sigma_1 above which a particle fails at lattice spacing `dp`:
    /// max(sigma_UTS, K_IC / (c sqrt(pi Dp))) with the SIF criterion.
    pub fn threshold(&self, dp: f64) -> f64 {
        match self.k_ic {
            Some(k) => self.sigma_uts.max(k / (self.sif_factor * (std::f64::consts::PI * dp).sqrt())),
            None => self.sigma_uts,
        }
    }
}

/// LPM constants of one material on a square lattice of spacing `dp`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatticeConstants {
    /// First-neighbour bond stiffness k1 \[N/m\].
    pub k1: f64,
    /// Second-neighbour bond stiffness k2 \[N/m\].
    pub k2: f64,
    /// Non-local parameter T \[N/m\] (negative for small nu).
    pub t: f64,
    /// Particle volume V = dp^2 t \[m^3\].
    pub volume: f64,
    /// Particle mass m = rho V \[kg\].
    pub mass: f64,
    /// Critical (stable) explicit time step \[s\].
    pub dt_crit: f64,
}

impl Material {
    /// Shear modulus mu = E / (2 (1 + nu)).
    pub fn mu(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
    /// Lame's lambda of the 3D material, E nu / ((1 + nu)(1 - 2 nu)).
    pub fn lambda(&self) -> f64 {
        self.young * self.poisson / ((1.0 + self.poisson) * (1.0 - 2.0 * self.poisson))
    }
    /// In-plane lambda that the 2D lattice represents: lambda (plane strain) or
    /// 2 lambda mu / (lambda + 2 mu) = E nu / (1 - nu^2) (plane stress).
    pub fn lambda_2d(&self) -> f64 {
        match self.plane {
            PlaneModel::PlaneStrain => self.lambda(),
            PlaneModel::PlaneStress => self.young * self.poisson / (1.0 - self.poisson * self.poisson),
        }
    }
    /// Longitudinal (P) wave speed of the 2D continuum \[m/s\].
    pub fn c_longitudinal(&self) -> f64 {
        ((self.lambda_2d() + 2.0 * self.mu()) / self.density).sqrt()
    }
    /// Shear wave speed \[m/s\].
    pub fn c_shear(&self) -> f64 {
        (self.mu() / self.density).sqrt()
    }
    /// Rayleigh wave speed (root of the Rayleigh equation) \[m/s\].
    pub fn c_rayleigh(&self) -> f64 {
        let (cl, ct) = (self.c_longitudinal(), self.c_shear());
        let f = |c: f64| {
            let a = (1.0 - (c / cl).powi(2)).sqrt();
            let b = (1.0 - (c / ct).powi(2)).sqrt();
            (2.0 - (c / ct).powi(2)).powi(2) - 4.0 * a * b
        };
        let (mut lo, mut hi) = (0.5 * ct, ct * (1.0 - 1e-12));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(lo) * f(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Bond constants for a square 2D lattice of spacing `dp`.
    pub fn lattice_constants(&self, dp: f64) -> LatticeConstants {
        let (e, nu, t) = (self.young, self.poisson, self.thickness);
        let k1 = e * t / (1.0 + nu);
        let k2 = e * t / (2.0 * (1.0 + nu));
        let tt = match self.plane {
            PlaneModel::PlaneStrain => e * t * (4.0 * nu - 1.0) / (24.0 * (1.0 + nu) * (1.0 - 2.0 * nu)),
            PlaneModel::PlaneStress => e * t * (3.0 * nu - 1.0) / (24.0 * (1.0 - nu * nu)),
        };
        let volume = dp * dp * t;
        let mass = self.density * volume;
        let a = k1 + k2;
        let b = 12.0 * tt;
        let lambda_max = if b <= a { 4.0 * a } else { (a + b) * (a + b) / b };
        LatticeConstants {
            k1,
            k2,
            t: tt,
            volume,
            mass,
            dt_crit: 2.0 * (mass / lambda_max).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel(plane: PlaneModel, nu: f64) -> Material {
        Material {
            name: "s".into(),
            young: 210e9,
            poisson: nu,
            density: 7800.0,
            plane,
            thickness: 1.0,
            failure: None,
        }
    }

    #[test]
    fn dt_crit_matches_closed_form() {
        // lpm-formulation.md: nu <= 0.4 plane strain -> dt = dp sqrt(rho / (3 mu)).
        let m = steel(PlaneModel::PlaneStrain, 0.3);
        let dp = 1e-4;
        let c = m.lattice_constants(dp);
        let expect = dp * (m.density / (3.0 * m.mu())).sqrt();
        assert!((c.dt_crit / expect - 1.0).abs() < 1e-12, "{} vs {}", c.dt_crit, expect);
        // nu > 0.4: dt = 2 dp sqrt(rho (lambda - mu)) / (lambda + 2 mu)
        let m = steel(PlaneModel::PlaneStrain, 0.45);
        let c = m.lattice_constants(dp);
        let (l, mu) = (m.lambda(), m.mu());
        let expect = 2.0 * dp * (m.density * (l - mu)).sqrt() / (l + 2.0 * mu);
        assert!((c.dt_crit / expect - 1.0).abs() < 1e-12);
    }

    #[test]
    fn wave_speeds_of_case_c() {
        // validation-cases.md case C: c1 = 5944.5, c2 = 3177, cR = 2947 m/s.
        let m = Material {
            name: "c".into(),
            young: 210e9,
            poisson: 0.3,
            density: 8000.0,
            plane: PlaneModel::PlaneStrain,
            thickness: 1.0,
            failure: None,
        };
        assert!((m.c_longitudinal() - 5944.5).abs() < 0.5);
        assert!((m.c_shear() - 3177.0).abs() < 1.0);
        assert!((m.c_rayleigh() - 2947.0).abs() < 1.5, "{}", m.c_rayleigh());
    }

    #[test]
    fn t_is_negative_below_quarter() {
        assert!(steel(PlaneModel::PlaneStrain, 0.2).lattice_constants(1.0).t < 0.0);
        assert!(steel(PlaneModel::PlaneStress, 0.3).lattice_constants(1.0).t < 0.0);
        assert!(steel(PlaneModel::PlaneStrain, 0.3).lattice_constants(1.0).t > 0.0);
    }
}
