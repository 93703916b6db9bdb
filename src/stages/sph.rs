//! Weakly-compressible SPH (DualSPHysics conventions, paper 2.2 and
//! `wcsph-formulation.md`): smoothing kernels, the Tait equation of state and
//! the pair terms of the continuity and momentum equations, for one pair of
//! particles. The loops over particles and neighbours live in the backends.
//!
//! Notation: `r_ij = r_i - r_j`, `v_ij = v_i - v_j`, `F(r) = (1/r) dW/dr`
//! (negative), so that `grad_i W_ij = F r_ij`; `eta^2 = 0.01 h^2`.

/// Smoothing kernel, 2D, support radius 2h.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelKind {
    /// Wendland C2 (the paper's and DualSPHysics' default).
    Wendland,
    /// Cubic spline (with Monaghan's tensile correction, as DualSPHysics).
    Cubic,
}

impl KernelKind {
    /// Keyword in the case file.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::Wendland => "wendland",
            KernelKind::Cubic => "cubic",
        }
    }
}

/// A kernel with its smoothing length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    /// Which kernel.
    pub kind: KernelKind,
    /// Smoothing length h \[m\].
    pub h: f64,
    /// 1 / h \[1/m\] (q = r / h as a product in the pair loops).
    pub inv_h: f64,
    /// Normalisation aD \[1/m^2\].
    pub ad: f64,
    /// Tensile-correction reference 1 / W(dp) (cubic only, else 0).
    pub inv_w_dp: f64,
    /// The constant factor of F: -5 aD / h^2 (Wendland) or aD / h^2
    /// (cubic, q <= 1), computed once with the arithmetic F had per call.
    pub f_coef: f64,
}

impl Kernel {
    /// The 2D kernel of smoothing length `h` for particle spacing `dp`.
    pub fn new(kind: KernelKind, h: f64, dp: f64) -> Self {
        let pi = std::f64::consts::PI;
        let ad = match kind {
            KernelKind::Wendland => 7.0 / (4.0 * pi * h * h),
            KernelKind::Cubic => 10.0 / (7.0 * pi * h * h),
        };
        let f_coef = match kind {
            KernelKind::Wendland => -5.0 * ad / (h * h),
            KernelKind::Cubic => ad / (h * h),
        };
        let mut k = Self {
            kind,
            h,
            inv_h: 1.0 / h,
            ad,
            inv_w_dp: 0.0,
            f_coef,
        };
        if kind == KernelKind::Cubic {
            k.inv_w_dp = 1.0 / k.w(dp);
        }
        k
    }

    /// Support radius 2h.
    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// W(r).
    pub fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_h;
        match self.kind {
            KernelKind::Wendland => {
                if q >= 2.0 {
                    0.0
                } else {
                    let a = 1.0 - 0.5 * q;
                    self.ad * a * a * a * a * (2.0 * q + 1.0)
                }
            }
            KernelKind::Cubic => {
                if q >= 2.0 {
                    0.0
                } else if q <= 1.0 {
                    self.ad * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
                } else {
                    let a = 2.0 - q;
                    0.25 * self.ad * a * a * a
                }
            }
        }
    }

    /// F(r) = (1/r) dW/dr (negative inside the support, 0 outside).
    pub fn f(&self, r: f64) -> f64 {
        let h = self.h;
        let q = r * self.inv_h;
        match self.kind {
            KernelKind::Wendland => {
                if q >= 2.0 {
                    0.0
                } else {
                    let a = 1.0 - 0.5 * q;
                    self.f_coef * a * a * a
                }
            }
            KernelKind::Cubic => {
                if q >= 2.0 {
                    0.0
                } else if q <= 1.0 {
                    self.f_coef * (-3.0 + 2.25 * q)
                } else {
                    let a = 2.0 - q;
                    -0.75 * self.ad * a * a / (h * h * q)
                }
            }
        }
    }
}

/// Tait equation of state `P = B ((rho/rho0)^gamma - 1)`, `B = c0^2 rho0 / gamma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Reference density rho0 \[kg/m^3\].
    pub rho0: f64,
    /// Polytropic index gamma.
    pub gamma: f64,
    /// Speed of sound at rho0, c0 \[m/s\].
    pub c0: f64,
    /// B = c0^2 rho0 / gamma \[Pa\].
    pub b: f64,
    /// 1 / gamma.
    pub inv_gamma: f64,
    /// rho0 / B \[s^2/m^2\] (the hydrostatic density ratio rho0 g dz / B
    /// as a product in the pair loops).
    pub rho0_over_b: f64,
}

impl Tait {
    /// The equation of state for rho0, gamma and c0.
    pub fn new(rho0: f64, gamma: f64, c0: f64) -> Self {
        let b = c0 * c0 * rho0 / gamma;
        Self {
            rho0,
            gamma,
            c0,
            b,
            inv_gamma: 1.0 / gamma,
            rho0_over_b: rho0 / b,
        }
    }

    /// Pressure \[Pa\].
    pub fn pressure(&self, rho: f64) -> f64 {
        let x = rho / self.rho0;
        // gamma = 7 (water) as a product: the same value, several times faster.
        let xg = if self.gamma == 7.0 {
            x * x * x * x * x * x * x
        } else {
            x.powf(self.gamma)
        };
        self.b * (xg - 1.0)
    }

    /// Speed of sound at `rho`: c0 (rho/rho0)^((gamma - 1)/2).
    pub fn sound_speed(&self, rho: f64) -> f64 {
        self.c0 * (rho / self.rho0).powf(0.5 * (self.gamma - 1.0))
    }

    /// Hydrostatic density at `depth` below the free surface for gravity |g|
    /// (the density whose Tait pressure is rho0 |g| depth).
    pub fn hydrostatic_density(&self, depth: f64, g: f64) -> f64 {
        self.rho0 * (1.0 + self.rho0 * g * depth / self.b).powf(1.0 / self.gamma)
    }
}

/// (1 + x)^a - 1: by its binomial series, four terms for |x| < 1e-3 (a
/// pair's hydrostatic density ratio rho0 g dz / B is about 1e-4 or less at
/// fine resolutions) and eight for |x| < 0.02 (up to 1e-2 at c0 = 20
/// sqrt(g h) and dz <= 2h on coarse ones), whose truncation error is below
/// 2e-13 and 1e-14 of the value; else as expm1(a ln(1 + x)), which keeps the
/// digits that (1 + x)^a - 1 would cancel. (The series are far cheaper than
/// powf, which took a third of a coarse low-c0 case's run.)
#[inline(always)]
pub fn hydrostatic_ratio_minus_one(x: f64, a: f64) -> f64 {
    let ax = x.abs();
    if ax < 1e-3 {
        a * x * (1.0 + (a - 1.0) * x * 0.5 * (1.0 + (a - 2.0) * x * (1.0 / 3.0) * (1.0 + (a - 3.0) * x * 0.25)))
    } else if ax < 0.02 {
        let t = |k: f64, inv: f64| (a - k) * x * inv;
        a * x
            * (1.0
                + t(1.0, 0.5)
                    * (1.0
                        + t(2.0, 1.0 / 3.0)
                            * (1.0
                                + t(3.0, 0.25)
                                    * (1.0 + t(4.0, 0.2) * (1.0 + t(5.0, 1.0 / 6.0) * (1.0 + t(6.0, 1.0 / 7.0) * (1.0 + t(7.0, 0.125))))))))
    } else {
        (a * x.ln_1p()).exp_m1()
    }
}

/// Density diffusion term of the continuity equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DensityDiffusion {
    /// None.
    None,
    /// Molteni & Colagrossi 2009, coefficient delta.
    Molteni(f64),
    /// Fourtakas et al. 2019 (hydrostatic-corrected), coefficient delta.
    Fourtakas(f64),
}

/// Viscosity model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viscosity {
    /// Artificial viscosity (paper Eq. 16), coefficient alpha.
    Artificial(f64),
    /// Laminar viscosity plus the SPS (LES) turbulence model (paper Eq. 17),
    /// kinematic viscosity nu \[m^2/s\].
    LaminarSps(f64),
    /// The laminar part of Eq. 17 alone, without the SPS stresses
    /// (DualSPHysics 5.4's `ViscoTreatment` 3): for laminar flows, where
    /// the SPS eddy viscosity (Cs dp)^2 |S| is negligible, at the cost of
    /// one pass less per interaction. Kinematic viscosity nu \[m^2/s\].
    Laminar(f64),
}

/// What one neighbour contributes to particle i (per unit mass for the
/// acceleration).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairTerms {
    /// Acceleration of i \[m/s^2\].
    pub acc: [f64; 2],
    /// Density rate of i \[kg/m^3/s\].
    pub drho: f64,
    /// |h v_ij . r_ij / (r^2 + eta^2)| (for the viscous time step) \[m/s\].
    pub visc_dt: f64,
    /// The kernel's gradient factor F(r_ij) (grad_i W = F r_ij) of the pair,
    /// for terms the backend adds (the SPS stresses).
    pub f: f64,
}

/// One particle's state as the pair terms need it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Side {
    /// Position.
    pub pos: [f64; 2],
    /// Velocity.
    pub vel: [f64; 2],
    /// Density.
    pub rho: f64,
    /// Pressure.
    pub p: f64,
    /// Mass.
    pub mass: f64,
    /// Volume mass / rho (computed once per particle and interaction by
    /// the backend: the same value as dividing in every pair).
    pub vol: f64,
}

impl Side {
    /// A particle's state, its volume computed from its mass and density.
    pub fn new(pos: [f64; 2], vel: [f64; 2], rho: f64, p: f64, mass: f64) -> Self {
        Self {
            pos,
            vel,
            rho,
            p,
            mass,
            vol: mass / rho,
        }
    }
}

/// Constants of the pair terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphConstants {
    /// The kernel.
    pub kernel: Kernel,
    /// The equation of state.
    pub eos: Tait,
    /// Viscosity model.
    pub viscosity: Viscosity,
    /// Factor on the artificial viscosity between fluid and boundary (DualSPHysics ViscoBoundFactor).
    pub visco_bound_factor: f64,
    /// Density diffusion.
    pub diffusion: DensityDiffusion,
    /// Gravity's downward z component (-g_z) for the hydrostatic correction of Fourtakas' diffusion.
    pub g: f64,
}

/// Pair terms of particle i from neighbour j (`fluid_j`: j is a fluid
/// particle; `fluid_i`: i is). The continuity term is for any i; the
/// acceleration is only used for fluid i. Returns None outside the support.
#[inline(always)]
pub fn pair(c: &SphConstants, i: &Side, j: &Side, fluid_i: bool, fluid_j: bool) -> Option<PairTerms> {
    let d = [i.pos[0] - j.pos[0], i.pos[1] - j.pos[1]];
    let r2 = d[0] * d[0] + d[1] * d[1];
    if !in_support(&c.kernel, r2) {
        return None;
    }
    Some(pair_terms(c, i, j, fluid_i, fluid_j, c.kernel.f(r2.sqrt())))
}

/// True when a pair at squared distance `r2` interacts: inside the support
/// 2h and not at the same point (the test of [`pair`]).
#[inline(always)]
pub fn in_support(k: &Kernel, r2: f64) -> bool {
    let h = k.h;
    let sup = 2.0 * h;
    !(r2 >= sup * sup || r2 < 1e-18 * h * h)
}

/// The terms of [`pair`] for a pair known to be in the support, its
/// kernel factor `f` = F(|r_ij|) already evaluated (a backend that keeps
/// each particle's neighbours with their F, computed as [`pair`] computes
/// it, gets the same values bit for bit).
#[inline(always)]
pub fn pair_terms(c: &SphConstants, i: &Side, j: &Side, fluid_i: bool, fluid_j: bool, f: f64) -> PairTerms {
    let d = [i.pos[0] - j.pos[0], i.pos[1] - j.pos[1]];
    let r2 = d[0] * d[0] + d[1] * d[1];
    let h = c.kernel.h;
    let dv = [i.vel[0] - j.vel[0], i.vel[1] - j.vel[1]];
    let dvdr = dv[0] * d[0] + dv[1] * d[1];
    let eta2 = 0.01 * h * h;
    // One reciprocal for the diffusion and viscous terms.
    let inv_r2eta2 = 1.0 / (r2 + eta2);
    let vj = j.vol;
    let mut t = PairTerms { f, ..PairTerms::default() };
    // Continuity: rho_i V_j v_ij . grad W (boundaries take fluid neighbours only).
    if fluid_i || fluid_j {
        t.drho = i.rho * vj * dvdr * f;
    }
    if fluid_i && fluid_j {
        let grad_r2 = f * r2; // r_ij . grad_i W
        let delta_term = match c.diffusion {
            DensityDiffusion::None => 0.0,
            DensityDiffusion::Molteni(delta) => 2.0 * delta * h * c.eos.c0 * (i.rho - j.rho) * vj * grad_r2 * inv_r2eta2,
            DensityDiffusion::Fourtakas(delta) => {
                let e = &c.eos;
                let rho_h = e.rho0 * hydrostatic_ratio_minus_one(c.g * e.rho0_over_b * (i.pos[1] - j.pos[1]), e.inv_gamma);
                2.0 * delta * h * e.c0 * ((i.rho - j.rho) + rho_h) * vj * grad_r2 * inv_r2eta2
            }
        };
        t.drho += delta_term;
    }
    if !fluid_i {
        return t;
    }
    // Momentum: -m_j (P_i + P_j) / (rho_i rho_j) grad W (+ tensile correction for the cubic kernel).
    let mut pterm = (i.p + j.p) / (i.rho * j.rho);
    if c.kernel.kind == KernelKind::Cubic {
        let tens = |s: &Side| s.p / (s.rho * s.rho) * if s.p > 0.0 { 0.01 } else { -0.2 };
        let fab = (c.kernel.w(r2.sqrt()) * c.kernel.inv_w_dp).powi(4);
        pterm += (tens(i) + tens(j)) * fab;
    }
    let mut a = -j.mass * pterm * f;
    let mu = h * dvdr * inv_r2eta2;
    t.visc_dt = mu.abs();
    match c.viscosity {
        Viscosity::Artificial(alpha) => {
            if dvdr < 0.0 {
                let alpha = if fluid_j { alpha } else { alpha * c.visco_bound_factor };
                let pi = -alpha * c.eos.c0 * mu / (0.5 * (i.rho + j.rho));
                a += -j.mass * pi * f;
            }
            t.acc = [a * d[0], a * d[1]];
        }
        Viscosity::LaminarSps(nu) | Viscosity::Laminar(nu) => {
            // Laminar part of Eq. 17 (the SPS part needs the strain rates of
            // both particles and is added by the backend, with LaminarSps).
            let lam = j.mass * 4.0 * nu * (f * r2) * inv_r2eta2 / (i.rho + j.rho);
            t.acc = [a * d[0] + lam * dv[0], a * d[1] + lam * dv[1]];
        }
    }
    t
}

/// The time integration of the fluid (DualSPHysics' `StepAlgorithm`).
///
/// Both take dt from the interaction at the start of the step (CFL, the
/// same formula). The symplectic step interacts twice per step (at n and
/// at n + 1/2); Verlet once, so a Verlet step costs about half.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// `StepAlgorithm` 2: predictor to n + 1/2, interaction there, corrector
    /// (second order).
    Symplectic,
    /// `StepAlgorithm` 1, DualSPHysics' Verlet: with the forces a^n and the
    /// density rate at n, v^{n+1} = v^{n-1} + 2 dt a^n,
    /// r^{n+1} = r^n + dt v^n + dt^2/2 a^n, rho^{n+1} = rho^{n-1} + 2 dt
    /// Drho^n; every `steps`-th step (`VerletSteps`, DualSPHysics' default
    /// 40) is an Euler step from n instead (v^n + dt a^n, rho^n + dt Drho^n),
    /// which keeps the two interleaved leapfrog sequences together. Before
    /// the first step the state at n - 1 is the initial state
    /// (DualSPHysics' VelrhopM1 = Velrhop).
    Verlet {
        /// Steps per Euler step (at least 1; 1 makes every step an Euler step).
        steps: u32,
    },
}

/// Which boundary neighbours switch a fluid particle's shifting off
/// (DualSPHysics' `Shifting` 1-3; 0, none, is no [`Shifting`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShiftMode {
    /// `Shifting` 1 (`nobound`): no shift for a particle with any boundary
    /// neighbour (fixed walls, moving walls, solid dummies).
    NoBound,
    /// `Shifting` 2 (`nofixed`): no shift for a particle with a fixed-wall
    /// neighbour; moving walls and solid dummies take part as in `Full`.
    NoFixed,
    /// `Shifting` 3 (`full`): every particle shifts, boundary neighbours
    /// counted in its concentration gradient.
    Full,
}

/// Particle shifting (Lind et al. 2012 in DualSPHysics' form; keys
/// `Shifting`, `ShiftCoef`, `ShiftTFS`): after each step a fluid particle
/// moves, besides its velocity, by
///
/// delta r = A h |v| dt grad C,  grad C = sum_j V_j grad_i W_ij,
///
/// A = `ShiftCoef` (negative: down the gradient, towards emptier space),
/// |v| the particle's speed at the interaction that gave grad C. With a
/// free-surface threshold TFS > 0 the shift is scaled by
/// (div r - TFS) / (2 - TFS), div r = -sum_j V_j r_ij . grad_i W_ij (about
/// 2 inside the fluid in 2D, falling towards 1 at a free surface), and is
/// zero where div r < TFS, so that surface particles do not drift out.
/// Each component of delta r is limited to 0.1 dp, as in DualSPHysics
/// (which limits the positive side only; here both).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shifting {
    /// Which boundary neighbours switch the shift off.
    pub mode: ShiftMode,
    /// `ShiftCoef` A (DualSPHysics' default -2).
    pub coef: f64,
    /// `ShiftTFS`, the free-surface threshold of div r (0: none; 1.5 is
    /// DualSPHysics' suggestion in 2D).
    pub tfs: f64,
}

/// The sums of one fluid particle's shifting over its neighbours.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShiftSums {
    /// grad C = sum_j V_j F_ij r_ij (x, z) \[1/m\].
    pub grad: [f64; 2],
    /// div r = -sum_j V_j F_ij |r_ij|^2.
    pub div: f64,
    /// A neighbour that switches the shift off (see [`ShiftMode`]) was met.
    pub blocked: bool,
}

impl ShiftSums {
    /// Adds neighbour j of volume `vol` (V_j, as in the pair terms), at
    /// `d` = r_i - r_j with kernel factor `f`; `boundary`: j is not fluid,
    /// `fixed`: j is a fixed wall.
    #[inline(always)]
    pub fn add(&mut self, s: &Shifting, vol: f64, f: f64, d: [f64; 2], boundary: bool, fixed: bool) {
        if boundary && (s.mode == ShiftMode::NoBound || (s.mode == ShiftMode::NoFixed && fixed)) {
            self.blocked = true;
        }
        let vf = vol * f;
        self.grad[0] += vf * d[0];
        self.grad[1] += vf * d[1];
        self.div -= vf * (d[0] * d[0] + d[1] * d[1]);
    }
}

impl Shifting {
    /// The displacement of a fluid particle with sums `s` and speed
    /// `speed` over a step `dt` (smoothing length `h`, spacing `dp`).
    pub fn displacement(&self, s: &ShiftSums, speed: f64, dt: f64, h: f64, dp: f64) -> [f64; 2] {
        if s.blocked {
            return [0.0; 2];
        }
        let mut u = self.coef * h * speed * dt;
        if self.tfs > 0.0 {
            if s.div < self.tfs {
                return [0.0; 2];
            }
            u *= (s.div - self.tfs) / (2.0 - self.tfs);
        }
        let max = 0.1 * dp;
        [(s.grad[0] * u).clamp(-max, max), (s.grad[1] * u).clamp(-max, max)]
    }
}

/// Most damping zones a case may hold (the GPU keeps them in its uniform).
pub const MAX_DAMPING_ZONES: usize = 8;

/// A DualSPHysics damping zone (`<special><damping><dampingzone>`): it
/// takes energy out of the waves that reach the end of a flume. The zone
/// starts at the line through `limitmin` normal to `limitmax - limitmin`.
/// A fluid particle at distance s past that line, 0 < s <= dist + over
/// (dist = |limitmax - limitmin|, over = `overlimit`), has its velocity
/// multiplied after every step of dt by max(0, 1 - dt f^2 redumax factor),
/// f = min(s / dist, 1), each component with its own factor: the
/// reduction grows from nothing at limitmin to its largest at limitmax and
/// stays there for `overlimit` more metres. As in DualSPHysics the
/// velocity is reduced after the step, at the particle's new position,
/// and the position is not touched.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingZone {
    /// `limitmin` (x, z) \[m\]: where the reduction starts from nothing.
    pub origin: [f64; 2],
    /// Unit vector from `limitmin` towards `limitmax`.
    pub normal: [f64; 2],
    /// |limitmax - limitmin| \[m\], over which the reduction grows.
    pub dist: f64,
    /// `overlimit` \[m\]: how far past limitmax the largest reduction acts.
    pub over: f64,
    /// `redumax` \[1/s\] (DualSPHysics' default 10): the largest reduction rate.
    pub redumax: f64,
    /// `factorxyz` x and z: the share of the reduction in each component.
    pub factor: [f64; 2],
}

impl DampingZone {
    /// The zone from `limitmin` to `limitmax` (x, z); None when the two
    /// points coincide (no direction).
    pub fn new(limitmin: [f64; 2], limitmax: [f64; 2], over: f64, redumax: f64, factor: [f64; 2]) -> Option<Self> {
        let v = [limitmax[0] - limitmin[0], limitmax[1] - limitmin[1]];
        let dist = (v[0] * v[0] + v[1] * v[1]).sqrt();
        (dist > 0.0).then(|| DampingZone {
            origin: limitmin,
            normal: [v[0] / dist, v[1] / dist],
            dist,
            over,
            redumax,
            factor,
        })
    }

    /// Signed distance of `pos` past the zone's start (along the normal).
    #[inline]
    pub fn depth(&self, pos: [f64; 2]) -> f64 {
        (pos[0] - self.origin[0]) * self.normal[0] + (pos[1] - self.origin[1]) * self.normal[1]
    }

    /// The factors (x, z) that multiply the velocity of a fluid particle
    /// at `pos` after a step `dt`; None outside the zone.
    #[inline]
    pub fn reduction(&self, pos: [f64; 2], dt: f64) -> Option<[f64; 2]> {
        let s = self.depth(pos);
        if !(s > 0.0 && s <= self.dist + self.over) {
            return None;
        }
        let f = if s >= self.dist { 1.0 } else { s / self.dist };
        let r = dt * f * f * self.redumax;
        Some([(1.0 - r * self.factor[0]).max(0.0), (1.0 - r * self.factor[1]).max(0.0)])
    }
}

/// The damping zones of a case, applied one after the other (as
/// DualSPHysics does: where two overlap, both reduce).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingZones {
    zones: [DampingZone; MAX_DAMPING_ZONES],
    count: usize,
}

impl DampingZones {
    /// The zones `zones`; None for more than [`MAX_DAMPING_ZONES`].
    pub fn new(zones: &[DampingZone]) -> Option<Self> {
        if zones.len() > MAX_DAMPING_ZONES {
            return None;
        }
        let mut d = DampingZones {
            count: zones.len(),
            ..Default::default()
        };
        d.zones[..zones.len()].copy_from_slice(zones);
        Some(d)
    }

    /// The zones, in the order of the case file.
    pub fn zones(&self) -> &[DampingZone] {
        &self.zones[..self.count]
    }

    /// True without zones (a case without `<damping>`).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The velocity `vel` of a fluid particle at `pos` after a step `dt`
    /// through every zone.
    #[inline]
    pub fn apply(&self, pos: [f64; 2], vel: [f64; 2], dt: f64) -> [f64; 2] {
        let mut v = vel;
        for z in self.zones() {
            if let Some(r) = z.reduction(pos, dt) {
                v = [v[0] * r[0], v[1] * r[1]];
            }
        }
        v
    }
}

/// Periodic boundaries (DualSPHysics `XPeriodicIncZ`, `ZPeriodicIncX`
/// with zero increments): along a periodic axis a particle that leaves
/// the period at one end comes back at the other, and the pairs see each
/// other through the nearest image (the minimum-image convention, sound
/// while the period is longer than twice the support: the backends ask
/// for three cells of 2h). Both axes may be periodic.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Periodic {
    /// Lower end of the period along x and z \[m\].
    pub origin: [f64; 2],
    /// Length of the period along x and z \[m\] (0: not periodic).
    pub length: [f64; 2],
}

/// Fewest cells of 2h a period may hold: the 3 x 3 stencil must not see
/// a cell twice, and the nearest image of a neighbour must be the only
/// one within the support.
pub const MIN_PERIODIC_CELLS: usize = 3;

impl Periodic {
    /// The whole cells of at least `support` that the period along axis
    /// `d` holds (the cell grid of both backends); `Err` saying so when
    /// they are fewer than [`MIN_PERIODIC_CELLS`].
    pub fn cells(&self, d: usize, support: f64) -> Result<usize, String> {
        let n = (self.length[d] / support).floor() as usize;
        if n < MIN_PERIODIC_CELLS {
            return Err(format!(
                "the period along {} ({:.4e} m) holds {n} cells of 2h = {support:.4e} m; a period needs at least {MIN_PERIODIC_CELLS}",
                ["x", "z"][d],
                self.length[d]
            ));
        }
        Ok(n)
    }

    /// Not periodic along any axis (the default).
    pub const NONE: Periodic = Periodic {
        origin: [0.0; 2],
        length: [0.0; 2],
    };

    /// True when some axis is periodic.
    #[inline]
    pub fn any(&self) -> bool {
        self.length[0] > 0.0 || self.length[1] > 0.0
    }

    /// True when axis `d` (0 x, 1 z) is periodic.
    #[inline]
    pub fn along(&self, d: usize) -> bool {
        self.length[d] > 0.0
    }

    /// The image of `b` nearest to `a`: `b` moved by one period where
    /// they lie more than half a period apart (`b` itself, bit for bit,
    /// otherwise). Exact while the two lie less than 1.5 periods apart,
    /// as particles kept in the period (and points of the domain) do; two
    /// comparisons, no division (f64::round is a library call on the
    /// baseline x86-64 target).
    #[inline]
    pub fn image(&self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        let mut p = b;
        for d in 0..2 {
            let l = self.length[d];
            if l > 0.0 {
                let gap = a[d] - b[d];
                if gap > 0.5 * l {
                    p[d] = b[d] + l;
                } else if gap < -0.5 * l {
                    p[d] = b[d] - l;
                }
            }
        }
        p
    }

    /// `pos` brought into the period, [origin, origin + length), along
    /// the periodic axes (unchanged along the others).
    #[inline]
    pub fn wrap(&self, pos: [f64; 2]) -> [f64; 2] {
        let mut p = pos;
        for d in 0..2 {
            let l = self.length[d];
            if l > 0.0 && !(p[d] >= self.origin[d] && p[d] < self.origin[d] + l) {
                let w = p[d] - l * ((p[d] - self.origin[d]) / l).floor();
                // Rounding may land a point just below the start on the end.
                p[d] = if w >= self.origin[d] + l { self.origin[d] } else { w };
            }
        }
        p
    }
}

/// Slip condition of mDBC walls (DualSPHysics `SlipMode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlipMode {
    /// 1, "DBC vel=0": the wall takes the density extrapolated from the
    /// fluid; its velocity stays the wall's own (0 for a fixed wall), as
    /// with DBC.
    Vel0,
    /// 2, no-slip: besides the density, the wall particle takes the
    /// velocity 2 v_wall - v_ghost, the fluid's velocity at its ghost node
    /// mirrored through the wall's velocity, so that the viscous terms see
    /// the fluid's velocity go to the wall's at the boundary.
    NoSlip,
}

/// Modified dynamic boundary conditions (mDBC; English et al. 2022,
/// DualSPHysics `Boundary 2`). Each wall particle with a normal has a ghost
/// node, its mirror image across the boundary, x_g = x_b + n_b (n_b: twice
/// the vector from the particle to the boundary). Before every interaction
/// the fluid's density at the ghost node and its gradient are found by a
/// first-order (linearly corrected) interpolation over the fluid particles
/// within 2h of the node,
///
/// ```text
/// | sum V W      sum dx V W      sum dz V W     |   | rho_g    |   | sum m W    |
/// | sum V F dx   sum dx V F dx   sum dz V F dx  | . | -drho/dx | = | sum m F dx |
/// | sum V F dz   sum dx V F dz   sum dz V F dz  |   | -drho/dz |   | sum m F dz |
/// ```
///
/// (d = x_g - x_j, V = m_j / rho_j, F dx the kernel's gradient), and
/// extrapolated to the wall particle, rho_b = rho_g + grad rho . (x_b - x_g).
/// Where the matrix's determinant is below 1e-3 (a node with few fluid
/// neighbours) the Shepard mean sum m W / sum V W is taken instead; a node
/// without fluid gives rho0. The wall particle's own continuity is not
/// integrated: its density is this extrapolation at every interaction.
/// Wall particles without a normal stay DBC particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mdbc {
    /// The slip condition.
    pub slip: SlipMode,
    /// DualSPHysics `MdbcThreshold`: a wall particle whose ghost node has a
    /// kernel sum sum V W below it keeps its density and velocity (0, the
    /// default, corrects every one).
    pub threshold: f64,
}

/// Determinant below which the ghost node's interpolation falls back to
/// the Shepard mean (DualSPHysics' `determlimit`, first order).
pub const MDBC_DETERM_LIMIT: f64 = 1e-3;

/// The sums of one ghost node over its fluid neighbours (see [`Mdbc`]),
/// with densities taken relative to rho0 (the same system, solved for
/// rho_g - rho0: in float32 on the GPU it keeps its digits).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GhostSums {
    /// The correction matrix, row-major.
    pub a: [[f64; 3]; 3],
    /// Right-hand side: sum V (rho_j - rho0) (W, F dx, F dz).
    pub b: [f64; 3],
    /// sum V W v_j (no-slip only).
    pub v: [f64; 2],
}

impl GhostSums {
    /// Adds fluid neighbour j: its volume `vol`, density offset
    /// `drho` = rho_j - rho0 and velocity, with `d` = x_g - x_j, the
    /// kernel `w` = W(|d|) and `f` = F(|d|).
    #[inline]
    pub fn add(&mut self, vol: f64, drho: f64, vel: [f64; 2], d: [f64; 2], w: f64, f: f64) {
        let vw = vol * w;
        let (vfx, vfz) = (vol * f * d[0], vol * f * d[1]);
        let rows = [vw, vfx, vfz];
        for (k, &r) in rows.iter().enumerate() {
            self.a[k][0] += r;
            self.a[k][1] += d[0] * r;
            self.a[k][2] += d[1] * r;
            self.b[k] += drho * r;
        }
        self.v[0] += vw * vel[0];
        self.v[1] += vw * vel[1];
    }

    /// The wall particle's density and velocity from these sums (`normal`:
    /// x_g - x_b; `wall_vel`: the wall's own velocity), or None where the
    /// kernel sum is below the threshold (the particle keeps its state).
    pub fn finish(&self, m: &Mdbc, normal: [f64; 2], rho0: f64, wall_vel: [f64; 2]) -> Option<(f64, [f64; 2])> {
        let a = &self.a;
        let a11 = a[0][0];
        if !(a11 >= m.threshold) {
            return None;
        }
        let det = det3(a);
        let rho = if det.abs() >= MDBC_DETERM_LIMIT {
            // Cramer's rule: rho_g - rho0 and minus the gradient.
            let b = &self.b;
            let col = |k: usize| -> f64 {
                let mut m3 = *a;
                for (r, row) in m3.iter_mut().enumerate() {
                    row[k] = b[r];
                }
                det3(&m3)
            };
            let (rg, gx, gz) = (col(0) / det, -col(1) / det, -col(2) / det);
            // x_b - x_g = -normal.
            rho0 + rg - gx * normal[0] - gz * normal[1]
        } else if a11 > 0.0 {
            rho0 + self.b[0] / a11
        } else {
            rho0
        };
        let vel = match m.slip {
            SlipMode::Vel0 => wall_vel,
            SlipMode::NoSlip if a11 > 0.0 => [2.0 * wall_vel[0] - self.v[0] / a11, 2.0 * wall_vel[1] - self.v[1] / a11],
            SlipMode::NoSlip => wall_vel,
        };
        Some((rho, vel))
    }
}

/// Determinant of a 3 x 3 matrix (rows), by the first row's cofactors
/// (WGSL's `determinant` on the GPU).
fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// mDBC's first-order interpolation reproduces a linear density field
    /// exactly: a ghost node under a half-space of fluid (a lattice of
    /// spacing dp, only the particles above the boundary) extrapolates
    /// rho0 + a . x to the wall particle below the boundary, to rounding,
    /// where the Shepard mean (the fallback) is off by a large fraction of
    /// the gradient; a node without fluid gives rho0; no-slip mirrors the
    /// fluid's velocity through the wall's.
    #[test]
    fn mdbc_ghost_extrapolates_a_linear_density_exactly() {
        let dp = 0.01;
        let k = Kernel::new(KernelKind::Wendland, 1.5 * dp, dp);
        let rho0 = 1000.0;
        let grad = [3.0, -40.0];
        let rho_at = |x: [f64; 2]| rho0 + grad[0] * x[0] + grad[1] * x[1];
        // Wall particle at z = -dp/2 below the boundary z = 0; its ghost
        // node at z = +dp/2 (normal = x_g - x_b = (0, dp)), on the first
        // fluid layer.
        let xb = [0.0031, -0.5 * dp];
        let normal = [0.0, dp];
        let g = [xb[0] + normal[0], xb[1] + normal[1]];
        let mut s = GhostSums::default();
        let vel = [0.2, -0.1];
        for ix in -6..=6 {
            for iz in 0..6 {
                let x = [f64::from(ix) * dp, (f64::from(iz) + 0.5) * dp];
                let d = [g[0] - x[0], g[1] - x[1]];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if r >= k.support() {
                    continue;
                }
                let rj = rho_at(x);
                s.add(rho0 * dp * dp / rj, rj - rho0, vel, d, k.w(r), k.f(r));
            }
        }
        let m = Mdbc {
            slip: SlipMode::Vel0,
            threshold: 0.0,
        };
        let (rho, v) = s.finish(&m, normal, rho0, [0.0; 2]).expect("below no threshold");
        assert!((rho - rho_at(xb)).abs() < 1e-9, "rho_b = {rho}, exact {}", rho_at(xb));
        assert_eq!(v, [0.0; 2], "vel=0 keeps the wall's velocity");
        // The Shepard mean alone misses the gradient across the boundary.
        let shepard = rho0 + s.b[0] / s.a[0][0];
        assert!((shepard - rho_at(xb)).abs() > 0.5 * dp * grad[1].abs(), "Shepard {shepard}");
        // No-slip: 2 v_wall - v_g with a uniform fluid velocity.
        let ns = Mdbc {
            slip: SlipMode::NoSlip,
            threshold: 0.0,
        };
        let (_, v) = s.finish(&ns, normal, rho0, [0.0; 2]).expect("corrected");
        assert!((v[0] + vel[0]).abs() < 1e-12 && (v[1] + vel[1]).abs() < 1e-12, "{v:?}");
        // A threshold above the kernel sum leaves the particle alone.
        let high = Mdbc {
            slip: SlipMode::Vel0,
            threshold: 2.0,
        };
        assert_eq!(s.finish(&high, normal, rho0, [0.0; 2]), None);
        // A ghost node without fluid: rho0.
        assert_eq!(GhostSums::default().finish(&m, normal, rho0, [0.0; 2]), Some((rho0, [0.0; 2])));
    }

    #[test]
    fn periodic_images_and_wrapping() {
        let p = Periodic {
            origin: [-1.0, 0.0],
            length: [2.0, 0.0],
        };
        assert!(p.any() && p.along(0) && !p.along(1));
        // Near each other: the same point, bit for bit.
        assert_eq!(p.image([0.3, 0.1], [0.2, 5.0]), [0.2, 5.0]);
        // Across the period's ends: one period away, z untouched.
        let im = p.image([0.95, 0.0], [-0.95, 7.0]);
        assert!((im[0] - 1.05).abs() < 1e-15 && im[1] == 7.0);
        let im = p.image([-0.95, 0.0], [0.95, 7.0]);
        assert!((im[0] + 1.05).abs() < 1e-15);
        // Wrapping: inside unchanged, outside by whole periods, never the end.
        assert_eq!(p.wrap([0.5, 9.0]), [0.5, 9.0]);
        assert!((p.wrap([1.25, 9.0])[0] + 0.75).abs() < 1e-15);
        assert!((p.wrap([-5.5, 9.0])[0] - 0.5).abs() < 1e-15);
        assert_eq!(p.wrap([1.0, 0.0])[0], -1.0);
        let q = Periodic {
            origin: [0.0; 2],
            length: [2.0, 0.0],
        };
        assert_eq!(q.wrap([-1e-20, 0.0])[0], 0.0);
        assert_eq!(Periodic::NONE.wrap([3.0, -4.0]), [3.0, -4.0]);
        assert_eq!(Periodic::NONE.image([3.0, -4.0], [100.0, 7.0]), [100.0, 7.0]);
    }

    /// Integral of W over the plane, by rings.
    fn integral(k: &Kernel) -> f64 {
        let n = 20000;
        let dr = k.support() / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * std::f64::consts::PI * r * k.w(r) * dr
            })
            .sum()
    }

    #[test]
    fn kernels_are_normalised_and_f_is_the_derivative() {
        for kind in [KernelKind::Wendland, KernelKind::Cubic] {
            let k = Kernel::new(kind, 1.5e-3, 1e-3);
            assert!((integral(&k) - 1.0).abs() < 1e-6, "{kind:?}: {}", integral(&k));
            for q in [0.1, 0.5, 0.9, 1.1, 1.5, 1.9] {
                let r = q * k.h;
                let e = 1e-7 * k.h;
                let dw = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
                assert!((k.f(r) * r / dw - 1.0).abs() < 1e-5, "{kind:?} q = {q}");
            }
            assert_eq!((k.w(2.0 * k.h), k.f(2.0 * k.h)), (0.0, 0.0));
        }
    }

    #[test]
    fn hydrostatic_ratio_series_is_accurate() {
        for x in [1e-8, -3e-5, 2e-4, -9.9e-4, 5e-3, -1.2e-2, 0.0199, -0.0199, 0.03] {
            // expm1(a ln(1 + x)) keeps the digits that (1 + x)^a - 1 cancels.
            for a in [1.0 / 7.0, 1.0 / 1.4] {
                let exact = (a * f64::ln_1p(x)).exp_m1();
                let got = hydrostatic_ratio_minus_one(x, a);
                // Four terms below 1e-3 (2e-13 at most), eight up to 0.02.
                let tol = if x.abs() < 1e-3 { 2e-13 } else { 1e-14 };
                assert!((got - exact).abs() <= tol * exact.abs(), "x = {x}, a = {a}: {got} vs {exact}");
            }
        }
    }

    #[test]
    fn tait_pressure_and_hydrostatic_density() {
        let e = Tait::new(1000.0, 7.0, 20.0);
        assert_eq!(e.pressure(1000.0), 0.0);
        let rho = e.hydrostatic_density(0.5, 9.81);
        assert!((e.pressure(rho) / (1000.0 * 9.81 * 0.5) - 1.0).abs() < 1e-12);
        assert!((e.sound_speed(1000.0) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn pair_terms_are_antisymmetric_in_momentum() {
        let c = SphConstants {
            kernel: Kernel::new(KernelKind::Wendland, 1.5e-3, 1e-3),
            eos: Tait::new(1000.0, 7.0, 20.0),
            viscosity: Viscosity::Artificial(0.05),
            visco_bound_factor: 1.0,
            diffusion: DensityDiffusion::Fourtakas(0.1),
            g: 9.81,
        };
        let s = |x: f64, z: f64, vx: f64, rho: f64| Side::new([x, z], [vx, 0.1], rho, c.eos.pressure(rho), 1e-3);
        let (a, b) = (s(0.0, 0.0, 0.3, 1001.0), s(1.2e-3, 0.4e-3, -0.2, 1003.0));
        let (ab, ba) = (pair(&c, &a, &b, true, true).unwrap(), pair(&c, &b, &a, true, true).unwrap());
        // Equal masses: m a_ab = -m a_ba (pairwise momentum conservation).
        for d in 0..2 {
            assert!((ab.acc[d] + ba.acc[d]).abs() < 1e-12 * ab.acc[d].abs().max(1.0), "{ab:?} {ba:?}");
        }
        assert!(pair(&c, &a, &s(3.1e-3, 0.0, 0.0, 1000.0), true, true).is_none());
    }

    /// Shifting sums of the particle at the origin of a square lattice
    /// (spacing dp, volumes dp^2) that fills z <= `top`.
    fn lattice_sums(k: &Kernel, dp: f64, top: f64, s: &Shifting) -> ShiftSums {
        let mut sums = ShiftSums::default();
        for a in -5i32..=5 {
            for b in -5i32..=5 {
                let r_j = [a as f64 * dp, b as f64 * dp];
                let d = [-r_j[0], -r_j[1]];
                let r2 = d[0] * d[0] + d[1] * d[1];
                if r_j[1] > top + 1e-12 || !in_support(k, r2) {
                    continue;
                }
                sums.add(s, dp * dp, k.f(r2.sqrt()), d, false, false);
            }
        }
        sums
    }

    #[test]
    fn shifting_finds_the_free_surface_and_pushes_down_the_gradient() {
        let dp = 1e-3;
        let k = Kernel::new(KernelKind::Wendland, 1.5 * dp, dp);
        let s = Shifting {
            mode: ShiftMode::Full,
            coef: -2.0,
            tfs: 0.0,
        };
        // Inside: div r = 2 (the plane's dimension) to the lattice's
        // quadrature error, no gradient, no shift.
        let inside = lattice_sums(&k, dp, 10.0, &s);
        assert!((inside.div - 2.0).abs() < 0.02, "{inside:?}");
        assert!(inside.grad[0].abs() < 1e-9 / dp && inside.grad[1].abs() < 1e-9 / dp, "{inside:?}");
        // On the free surface (nothing above z = 0): div r about 1, grad C
        // down into the fluid, so A < 0 moves the particle up and out...
        let top = lattice_sums(&k, dp, 0.0, &s);
        assert!(top.div > 0.8 && top.div < 1.3, "{top:?}");
        assert!(top.grad[1] < -100.0 && top.grad[0].abs() < 1e-9 / dp, "{top:?}");
        let (speed, dt) = (1.0, 1e-5);
        let d = s.displacement(&top, speed, dt, k.h, dp);
        let expect = -2.0 * k.h * speed * dt * top.grad[1];
        assert!(d[1] > 0.0 && (d[1] - expect).abs() < 1e-12 * expect, "{d:?} vs {expect}");
        // ... unless the threshold holds it: TFS = 1.5 stops the surface
        // particle and scales an inner one by (div - TFS) / (2 - TFS).
        let tfs = Shifting { tfs: 1.5, ..s };
        assert_eq!(tfs.displacement(&top, speed, dt, k.h, dp), [0.0; 2]);
        let below = lattice_sums(&k, dp, 2.0 * dp, &tfs);
        assert!(below.div > 1.5 && below.div < 2.0, "{below:?}");
        let (a, b) = (
            tfs.displacement(&below, speed, dt, k.h, dp),
            s.displacement(&below, speed, dt, k.h, dp),
        );
        assert!((a[1] / b[1] - (below.div - 1.5) / 0.5).abs() < 1e-12, "{a:?} {b:?}");
        // Each component is limited to 0.1 dp.
        assert_eq!(s.displacement(&top, 1e3, 1.0, k.h, dp)[1], 0.1 * dp);
        // A wall neighbour blocks the shift in modes 1 (any boundary) and 2
        // (fixed walls), not in mode 3, nor a moving one in mode 2.
        for (mode, fixed, blocked) in [
            (ShiftMode::NoBound, false, true),
            (ShiftMode::NoFixed, true, true),
            (ShiftMode::NoFixed, false, false),
            (ShiftMode::Full, true, false),
        ] {
            let m = Shifting { mode, ..s };
            let mut sums = top;
            sums.add(&m, dp * dp, k.f(dp), [0.0, dp], true, fixed);
            assert_eq!(sums.blocked, blocked, "{mode:?} fixed {fixed}");
            assert_eq!(m.displacement(&sums, speed, dt, k.h, dp) == [0.0; 2], blocked);
        }
    }

    #[test]
    fn damping_zone_grows_from_limitmin_and_decays_the_velocity_exponentially() {
        // DualSPHysics' example: limitmin x = 4, limitmax x = 4.5, overlimit 1.
        let z = DampingZone::new([4.0, 0.0], [4.5, 0.0], 1.0, 10.0, [1.0, 0.5]).unwrap();
        assert_eq!(z.normal, [1.0, 0.0]);
        let dt = 1e-4;
        // Outside: before limitmin, at it, past limitmax + overlimit.
        for x in [3.0, 4.0, 5.5001, 7.0] {
            assert_eq!(z.reduction([x, 0.3], dt), None, "x = {x}");
        }
        // Inside: f = (x - 4) / 0.5 up to 1, the same for any z.
        for (x, f) in [(4.1, 0.2), (4.25, 0.5), (4.5, 1.0), (5.0, 1.0), (5.5, 1.0)] {
            let r = z.reduction([x, -2.0], dt).unwrap();
            let want = 1.0 - dt * f * f * 10.0;
            assert!((r[0] - want).abs() < 1e-12, "x = {x}: {} against {want}", r[0]);
            assert!((r[1] - (1.0 - dt * f * f * 5.0)).abs() < 1e-12, "x = {x}: z factor");
        }
        // A step longer than 1 / (f^2 redumax) stops the particle, never reverses it.
        assert_eq!(z.reduction([5.0, 0.0], 0.5).unwrap(), [0.0, 0.0]);
        // Over a time T of small steps at f = 1 the speed decays as exp(-redumax T).
        let d = DampingZones::new(&[z]).unwrap();
        let mut v = [1.0, 1.0];
        for _ in 0..1000 {
            v = d.apply([4.8, 0.0], v, dt);
        }
        assert!((v[0] - (-1.0f64).exp()).abs() < 2e-4, "{v:?}");
        assert!((v[1] - (-0.5f64).exp()).abs() < 2e-4, "{v:?}");
        // Two overlapping zones both reduce; an oblique zone measures along its normal.
        let oblique = DampingZone::new([0.0, 0.0], [3.0, 4.0], 0.0, 10.0, [1.0, 1.0]).unwrap();
        assert!((oblique.depth([4.0, 3.0]) - 4.8).abs() < 1e-12);
        assert!((oblique.reduction([4.0, 3.0], dt).unwrap()[0] - (1.0 - dt * 0.96 * 0.96 * 10.0)).abs() < 1e-12);
        assert_eq!(oblique.reduction([6.0, 4.5], dt), None, "past limitmax with no overlimit");
        let both = DampingZones::new(&[z, z]).unwrap();
        let one = d.apply([4.25, 0.0], [1.0, 0.0], dt)[0];
        assert!((both.apply([4.25, 0.0], [1.0, 0.0], dt)[0] - one * one).abs() < 1e-15);
        assert!(DampingZone::new([1.0, 1.0], [1.0, 1.0], 0.0, 10.0, [1.0; 2]).is_none());
        assert!(DampingZones::new(&[z; MAX_DAMPING_ZONES + 1]).is_none());
    }
}
