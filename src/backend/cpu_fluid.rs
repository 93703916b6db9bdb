//! CPU backend of the WCSPH fluid (rayon, float64): fluid particles and
//! dynamic boundary (DBC) particles, a cell-linked list rebuilt by a counting
//! sort before every interaction, the pair terms of [`crate::stages::sph`],
//! DualSPHysics' symplectic integrator with the variable time step, and the
//! exclusion of particles that leave the domain or the density limits.
//!
//! Boundary particles obey continuity (fluid neighbours only) and the
//! equation of state, never move, and keep rho >= rho0.

use crate::stages::sph::{pair, Side, SphConstants, Viscosity};
use rayon::prelude::*;

/// What kind of particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FluidKind {
    /// A fluid particle.
    Fluid,
    /// A fixed boundary (DBC) particle.
    Bound,
}

/// Why a fluid particle was excluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exclusion {
    /// It left the domain.
    OutOfDomain,
    /// Its density left [RhopOutMin, RhopOutMax].
    Density,
    /// A NaN or infinite value.
    NonFinite,
}

/// Fluid run settings besides the pair constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidSettings {
    /// Pair constants.
    pub sph: SphConstants,
    /// Gravity (x, z) \[m/s^2\].
    pub gravity: [f64; 2],
    /// CFL number of the variable step.
    pub cfl: f64,
    /// Particle spacing \[m\] (the SPS filter width Delta).
    pub dp: f64,
    /// Domain: particles outside it are excluded.
    pub domain: ([f64; 2], [f64; 2]),
    /// Density limits (DualSPHysics RhopOutMin, RhopOutMax).
    pub rho_limits: (f64, f64),
    /// Smallest time step allowed (DtMin): below it the run stops.
    pub dt_min: f64,
}

/// Fluid and boundary particles on the CPU.
pub struct CpuFluid {
    /// Settings.
    pub set: FluidSettings,
    /// Kind of each particle.
    pub kind: Vec<FluidKind>,
    /// Positions.
    pub pos: Vec<[f64; 2]>,
    /// Velocities.
    pub vel: Vec<[f64; 2]>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Masses.
    pub mass: Vec<f64>,
    /// Excluded particles (no longer interact), with the reason and time.
    pub excluded: Vec<Option<(Exclusion, f64)>>,
    acc: Vec<[f64; 2]>,
    drho: Vec<f64>,
    visc_dt: Vec<f64>,
    /// SPS stress tau / rho per particle (xx, zz, xz) of the last interaction.
    tau: Vec<[f64; 3]>,
    /// Simulated time.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Time step of the last step.
    pub last_dt: f64,
    cells: Cells,
}

/// Cell-linked list over the domain, cells of size 2h.
#[derive(Default)]
struct Cells {
    origin: [f64; 2],
    size: f64,
    n: [usize; 2],
    /// Particles of cell c: order[start[c]..start[c + 1]].
    start: Vec<u32>,
    order: Vec<u32>,
}

impl Cells {
    fn new(domain: ([f64; 2], [f64; 2]), size: f64) -> Self {
        let n = [0, 1].map(|d| (((domain.1[d] - domain.0[d]) / size).floor() as usize + 1).max(1));
        Self {
            origin: domain.0,
            size,
            n,
            start: vec![0; n[0] * n[1] + 1],
            order: Vec::new(),
        }
    }

    fn cell_xy(&self, p: [f64; 2]) -> Option<(usize, usize)> {
        let x = ((p[0] - self.origin[0]) / self.size).floor();
        let z = ((p[1] - self.origin[1]) / self.size).floor();
        if x >= 0.0 && z >= 0.0 && (x as usize) < self.n[0] && (z as usize) < self.n[1] {
            Some((x as usize, z as usize))
        } else {
            None
        }
    }

    /// Counting sort of the active particles by cell.
    fn build(&mut self, pos: &[[f64; 2]], active: impl Fn(usize) -> bool) {
        let cells = self.n[0] * self.n[1];
        let cell: Vec<u32> = pos
            .iter()
            .enumerate()
            .map(|(i, p)| match (active(i), self.cell_xy(*p)) {
                (true, Some((x, z))) => (x + z * self.n[0]) as u32,
                _ => u32::MAX,
            })
            .collect();
        self.start.iter_mut().for_each(|s| *s = 0);
        for &c in &cell {
            if c != u32::MAX {
                self.start[c as usize + 1] += 1;
            }
        }
        for c in 0..cells {
            self.start[c + 1] += self.start[c];
        }
        let mut fill = self.start.clone();
        self.order.resize(self.start[cells] as usize, 0);
        for (i, &c) in cell.iter().enumerate() {
            if c != u32::MAX {
                self.order[fill[c as usize] as usize] = i as u32;
                fill[c as usize] += 1;
            }
        }
    }

    /// Calls `f(j)` for every particle in the 3 x 3 cells around `p`.
    #[inline]
    fn for_near(&self, p: [f64; 2], mut f: impl FnMut(usize)) {
        let Some((cx, cz)) = self.cell_xy(p) else { return };
        for z in cz.saturating_sub(1)..=(cz + 1).min(self.n[1] - 1) {
            let row = z * self.n[0];
            let (x0, x1) = (cx.saturating_sub(1), (cx + 1).min(self.n[0] - 1));
            let (a, b) = (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize);
            for &j in &self.order[a..b] {
                f(j as usize);
            }
        }
    }
}

/// Smagorinsky constant and Blin's CI of the SPS model (DualSPHysics).
const SPS_CS: f64 = 0.12;
const SPS_CI: f64 = 0.0066;

impl CpuFluid {
    /// Fluid and boundary particles: positions, kinds, initial densities and masses.
    pub fn new(set: FluidSettings, kind: Vec<FluidKind>, pos: Vec<[f64; 2]>, rho: Vec<f64>, mass: Vec<f64>) -> Self {
        let n = pos.len();
        let cells = Cells::new(set.domain, set.sph.kernel.support());
        Self {
            set,
            kind,
            vel: vec![[0.0; 2]; n],
            pos,
            rho,
            mass,
            excluded: vec![None; n],
            acc: vec![[0.0; 2]; n],
            drho: vec![0.0; n],
            visc_dt: vec![0.0; n],
            tau: vec![[0.0; 3]; n],
            time: 0.0,
            steps: 0,
            last_dt: 0.0,
            cells,
        }
    }

    /// Number of particles (fluid and boundary, excluded ones included).
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True without particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Pressure of particle `i`.
    pub fn pressure(&self, i: usize) -> f64 {
        self.set.sph.eos.pressure(self.rho[i])
    }

    fn active(&self, i: usize) -> bool {
        self.excluded[i].is_none()
    }

    /// Forces and density rates at the current state (two passes with SPS:
    /// strain rates, then forces).
    fn interact(&mut self) {
        let excluded = &self.excluded;
        self.cells.build(&self.pos, |i| excluded[i].is_none());
        let c = self.set.sph;
        let pressure: Vec<f64> = self.rho.par_iter().with_min_len(1024).map(|&r| c.eos.pressure(r)).collect();
        let this = &*self;
        let side = |i: usize| Side {
            pos: this.pos[i],
            vel: this.vel[i],
            rho: this.rho[i],
            p: pressure[i],
            mass: this.mass[i],
        };
        // SPS: tau / rho of each fluid particle from its velocity gradient.
        let tau: Vec<[f64; 3]> = if let Viscosity::LaminarSps(_) = c.viscosity {
            let delta = self.set.dp;
            (0..self.len())
                .into_par_iter()
                .with_min_len(256)
                .map(|i| {
                    if this.kind[i] != FluidKind::Fluid || !this.active(i) {
                        return [0.0; 3];
                    }
                    let (pi, vi) = (this.pos[i], this.vel[i]);
                    // du_a/dx_b = -sum_j V_j (v_ij)_a F (r_ij)_b.
                    let mut g = [[0.0f64; 2]; 2];
                    this.cells.for_near(pi, |j| {
                        if j == i {
                            return;
                        }
                        let d = [pi[0] - this.pos[j][0], pi[1] - this.pos[j][1]];
                        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                        if r >= c.kernel.support() || r == 0.0 {
                            return;
                        }
                        let f = c.kernel.f(r);
                        let vj = this.mass[j] / this.rho[j];
                        let dv = [vi[0] - this.vel[j][0], vi[1] - this.vel[j][1]];
                        for a in 0..2 {
                            for b in 0..2 {
                                g[a][b] -= vj * dv[a] * f * d[b];
                            }
                        }
                    });
                    let (sxx, szz, sxz) = (g[0][0], g[1][1], 0.5 * (g[0][1] + g[1][0]));
                    let s_mod = (2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)).sqrt();
                    let nu_t = (SPS_CS * delta).powi(2) * s_mod;
                    let iso = 2.0 / 3.0 * (nu_t * (sxx + szz) + SPS_CI * delta * delta * s_mod * s_mod);
                    [2.0 * nu_t * sxx - iso, 2.0 * nu_t * szz - iso, 2.0 * nu_t * sxz]
                })
                .collect()
        } else {
            Vec::new()
        };
        let out: Vec<([f64; 2], f64, f64)> = (0..self.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                if !this.active(i) {
                    return ([0.0; 2], 0.0, 0.0);
                }
                let si = side(i);
                let fluid_i = this.kind[i] == FluidKind::Fluid;
                let (mut a, mut drho, mut vdt) = ([0.0f64; 2], 0.0f64, 0.0f64);
                this.cells.for_near(si.pos, |j| {
                    if j == i {
                        return;
                    }
                    let fluid_j = this.kind[j] == FluidKind::Fluid;
                    if !fluid_i && !fluid_j {
                        return;
                    }
                    let sj = side(j);
                    if let Some(t) = pair(&c, &si, &sj, fluid_i, fluid_j) {
                        drho += t.drho;
                        if fluid_i {
                            a[0] += t.acc[0];
                            a[1] += t.acc[1];
                            vdt = vdt.max(t.visc_dt);
                            if !tau.is_empty() {
                                // SPS part of Eq. 17: m_j (tau_i/rho_i + tau_j/rho_j)/rho . grad W,
                                // with tau stored as tau / rho.
                                let d = [si.pos[0] - sj.pos[0], si.pos[1] - sj.pos[1]];
                                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                                let f = c.kernel.f(r);
                                let (ti, tj) = (tau[i], tau[j]);
                                let s = |k: usize| ti[k] / si.rho + tj[k] / sj.rho;
                                a[0] += sj.mass * (s(0) * d[0] + s(2) * d[1]) * f;
                                a[1] += sj.mass * (s(2) * d[0] + s(1) * d[1]) * f;
                            }
                        }
                    }
                });
                if fluid_i {
                    a[0] += this.set.gravity[0];
                    a[1] += this.set.gravity[1];
                } else {
                    a = [0.0; 2];
                }
                (a, drho, vdt)
            })
            .collect();
        for (i, (a, d, v)) in out.into_iter().enumerate() {
            self.acc[i] = a;
            self.drho[i] = d;
            self.visc_dt[i] = v;
        }
        self.tau = tau;
    }

    /// The variable time step from the last interaction (DualSPHysics):
    /// dt = CFL min(min_i sqrt(h / |a_i|), min_i h / (c0 + max_j |h v_ij . r_ij / (r^2 + eta^2)|)).
    fn variable_dt(&self) -> f64 {
        let h = self.set.sph.kernel.h;
        let c0 = self.set.sph.eos.c0;
        let (amax, vmax) = (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.active(i))
            .fold((0.0f64, 0.0f64), |(a, v), i| {
                let ai = (self.acc[i][0].powi(2) + self.acc[i][1].powi(2)).sqrt();
                (a.max(ai), v.max(self.visc_dt[i]))
            });
        let dt_f = if amax > 0.0 { (h / amax).sqrt() } else { f64::INFINITY };
        let dt_cv = h / (c0 + vmax);
        self.set.cfl * dt_f.min(dt_cv)
    }

    /// One symplectic step (predictor at n, interaction at n + 1/2,
    /// corrector); returns the step used. `Err` when dt falls below DtMin.
    pub fn step(&mut self) -> Result<f64, String> {
        self.interact();
        let dt = self.variable_dt();
        if !(dt >= self.set.dt_min) {
            return Err(format!(
                "the time step collapsed to {dt:.3e} s (below DtMin = {:.3e} s) at t = {:.6e} s: particles are accelerating without bound; usually a too low speed of sound (c0 < 10 |v_max|), too few boundary layers or a CFL number above 0.3",
                self.set.dt_min, self.time
            ));
        }
        let (r0, v0, rho0) = (self.pos.clone(), self.vel.clone(), self.rho.clone());
        let rho_floor = self.set.sph.eos.rho0;
        // Predictor to n + 1/2.
        for i in 0..self.len() {
            if !self.active(i) {
                continue;
            }
            self.rho[i] = rho0[i] + 0.5 * dt * self.drho[i];
            if self.kind[i] == FluidKind::Fluid {
                self.vel[i] = [v0[i][0] + 0.5 * dt * self.acc[i][0], v0[i][1] + 0.5 * dt * self.acc[i][1]];
                self.pos[i] = [r0[i][0] + 0.5 * dt * v0[i][0], r0[i][1] + 0.5 * dt * v0[i][1]];
            } else if self.rho[i] < rho_floor {
                self.rho[i] = rho_floor;
            }
        }
        self.interact();
        // Corrector.
        for i in 0..self.len() {
            if !self.active(i) {
                continue;
            }
            let eps = -(self.drho[i] / self.rho[i]) * dt;
            self.rho[i] = rho0[i] * (2.0 - eps) / (2.0 + eps);
            if self.kind[i] == FluidKind::Fluid {
                let v = [v0[i][0] + dt * self.acc[i][0], v0[i][1] + dt * self.acc[i][1]];
                self.pos[i] = [r0[i][0] + 0.5 * dt * (v0[i][0] + v[0]), r0[i][1] + 0.5 * dt * (v0[i][1] + v[1])];
                self.vel[i] = v;
            } else {
                self.vel[i] = [0.0; 2];
                if self.rho[i] < rho_floor {
                    self.rho[i] = rho_floor;
                }
            }
        }
        self.time += dt;
        self.steps += 1;
        self.last_dt = dt;
        self.exclude();
        Ok(dt)
    }

    /// Excludes the fluid particles that left the domain or the density
    /// limits, or hold non-finite values.
    fn exclude(&mut self) {
        let (lo, hi) = self.set.domain;
        let (rmin, rmax) = self.set.rho_limits;
        for i in 0..self.len() {
            if self.kind[i] != FluidKind::Fluid || !self.active(i) {
                continue;
            }
            let (p, v, r) = (self.pos[i], self.vel[i], self.rho[i]);
            let why = if !(p[0].is_finite() && p[1].is_finite() && v[0].is_finite() && v[1].is_finite() && r.is_finite()) {
                Some(Exclusion::NonFinite)
            } else if p[0] < lo[0] || p[1] < lo[1] || p[0] > hi[0] || p[1] > hi[1] {
                Some(Exclusion::OutOfDomain)
            } else if r < rmin || r > rmax {
                Some(Exclusion::Density)
            } else {
                None
            };
            if let Some(w) = why {
                self.excluded[i] = Some((w, self.time));
                self.vel[i] = [0.0; 2];
            }
        }
    }

    /// Number of excluded fluid particles by reason (domain, density, non-finite).
    pub fn excluded_counts(&self) -> [usize; 3] {
        let mut n = [0; 3];
        for (w, _) in self.excluded.iter().flatten() {
            n[*w as usize] += 1;
        }
        n
    }

    /// Kinetic energy of the active fluid particles \[J\] (per unit thickness).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.active(i))
            .map(|i| 0.5 * self.mass[i] * (self.vel[i][0].powi(2) + self.vel[i][1].powi(2)))
            .sum()
    }

    /// Total momentum of the active fluid particles \[kg m/s\].
    pub fn momentum(&self) -> [f64; 2] {
        (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.active(i))
            .fold([0.0; 2], |m, i| {
                [m[0] + self.mass[i] * self.vel[i][0], m[1] + self.mass[i] * self.vel[i][1]]
            })
    }

    /// Pressure at a point: the Shepard-normalised SPH interpolation of the
    /// fluid particles' pressures (DualSPHysics' MeasureTool), NaN when no
    /// fluid particle is within 2h.
    pub fn pressure_at(&self, x: [f64; 2]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        let k = &self.set.sph.kernel;
        for i in 0..self.len() {
            if self.kind[i] != FluidKind::Fluid || !self.active(i) {
                continue;
            }
            let r = ((x[0] - self.pos[i][0]).powi(2) + (x[1] - self.pos[i][1]).powi(2)).sqrt();
            let w = k.w(r) * self.mass[i] / self.rho[i];
            num += w * self.pressure(i);
            den += w;
        }
        if den > 0.0 {
            num / den
        } else {
            f64::NAN
        }
    }
}
