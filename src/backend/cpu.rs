//! CPU backend: the stages of [`crate::stages`] over all particles with rayon,
//! in f32 or f64. Gather formulation (each particle sums over its own slots),
//! so no atomics are needed and the result does not depend on the thread count.

use super::{Damping, Energies, ForceInput, ForceReductions, Health, IntegrateInput, RawState, SolidBackend, SolidCheckpoint, SolidFields};
use crate::case::Case;
use crate::model::lattice::{opposite, NO_NEIGHBOUR, SLOTS, SLOT_LAYER};
use crate::model::particles::SolidParticles;
use crate::model::real::Real;
use crate::model::walls::{WallCells, WallParticles};
use crate::solver::boundary::BoundarySetup;
use crate::stages::bond::{bond_force, bond_stiffness, kinematics, BondKinematics, SlotGeometry};
use rayon::prelude::*;

const MIN_LEN: usize = 512;

/// Solid state and constants on the CPU in precision `R`.
pub struct CpuSolid<R: Real> {
    geo: SlotGeometry<R>,
    /// Neighbour per slot; empty slots point to the particle itself.
    nbr: Vec<[u32; SLOTS]>,
    /// Intact-bond masks.
    pub intact: Vec<u32>,
    mass: Vec<R>,
    inv_mass: Vec<R>,
    /// External force / mass per particle (the coupling's fluid forces);
    /// empty when none was set.
    ext_acc: Vec<[R; 2]>,
    /// Bond stiffness per layer of each particle's material.
    k: Vec<[R; 2]>,
    /// Non-local parameter T of each particle's material.
    t: Vec<R>,
    /// 1 / (2 V) for the virial stress.
    inv_2v: Vec<R>,
    /// Displacement.
    pub u: Vec<[R; 2]>,
    /// Kahan compensation of the displacement update (the low-order part of
    /// u that the last additions rounded away): without it, f32 stalls once the
    /// per-step increment falls below eps |u| (slow modes in dynamic relaxation,
    /// long runs).
    u_comp: Vec<[R; 2]>,
    /// Velocity (at integer or half steps, see the time loop).
    pub v: Vec<[R; 2]>,
    /// Acceleration of the last force stage.
    pub acc: Vec<[R; 2]>,
    /// T_I S_I^l per layer.
    ts: Vec<[R; 2]>,
    /// Elongation of each slot from the last bond-sum stage, reused by the
    /// force stage (the current length is |X| + dL, so no second square root).
    dl: Vec<[R; SLOTS]>,
    /// One material everywhere: the bond stiffness is the particle's own (no
    /// read of the neighbour's).
    uniform_k: bool,
    load_group: Vec<u16>,
    constraint_group: Vec<u16>,
    /// sigma_1 at which each particle fails (empty without fracture).
    threshold: Vec<R>,
    /// Particles the last force stage found above their threshold.
    pending_failures: Vec<usize>,
    /// Step of the last force stage.
    pending_step: u64,
    /// Failures since the last `take_failures`, (step, particle).
    failures: Vec<(u64, usize)>,
    /// Damping coefficient of adaptive relaxation (None before the first force stage).
    adaptive_damping: Option<f64>,
    /// Coefficient of the last force stage with fixed damping.
    fixed_damping: f64,
    /// Pin-ball collision data (None unless the case enables collisions).
    collision: Option<CollisionData>,
    /// Wall particles for solid-wall contact (None without walls or collisions).
    walls: Option<WallContact>,
    threads: usize,
}

#[inline(always)]
fn r2<R: Real>(a: [f64; 2]) -> [R; 2] {
    [R::from_f64(a[0]), R::from_f64(a[1])]
}

impl<R: Real> CpuSolid<R> {
    /// Uploads a particle set and its walls with their materials and BC groups.
    pub fn new(case: &Case, p: &SolidParticles, walls: &WallParticles, bc: &BoundarySetup, threads: usize) -> Self {
        let n = p.len();
        let consts: Vec<_> = case.materials.iter().map(|m| m.lattice_constants(p.dp)).collect();
        let nbr = p
            .nbr
            .iter()
            .enumerate()
            .map(|(i, nb)| nb.map(|j| if j == NO_NEIGHBOUR { i as u32 } else { j }))
            .collect();
        let c = |i: usize| &consts[p.material[i] as usize];
        Self {
            geo: SlotGeometry::new(p.dp),
            nbr,
            intact: p.intact.clone(),
            mass: (0..n).map(|i| R::from_f64(c(i).mass)).collect(),
            inv_mass: (0..n).map(|i| R::from_f64(1.0 / c(i).mass)).collect(),
            ext_acc: Vec::new(),
            k: (0..n).map(|i| [R::from_f64(c(i).k1), R::from_f64(c(i).k2)]).collect(),
            t: (0..n).map(|i| R::from_f64(c(i).t)).collect(),
            inv_2v: (0..n).map(|i| R::from_f64(0.5 / c(i).volume)).collect(),
            u: vec![[R::ZERO; 2]; n],
            u_comp: vec![[R::ZERO; 2]; n],
            v: vec![[R::ZERO; 2]; n],
            acc: vec![[R::ZERO; 2]; n],
            ts: vec![[R::ZERO; 2]; n],
            dl: vec![[R::ZERO; SLOTS]; n],
            uniform_k: p.material.iter().all(|&m| m == p.material[0]),
            threshold: if case.materials.iter().any(|m| m.failure.is_some()) {
                (0..n)
                    .map(|i| {
                        let f = case.materials[p.material[i] as usize].failure;
                        R::from_f64(f.map(|f| f.threshold(p.dp)).unwrap_or(f64::INFINITY))
                    })
                    .collect()
            } else {
                Vec::new()
            },
            pending_failures: Vec::new(),
            pending_step: 0,
            failures: Vec::new(),
            adaptive_damping: None,
            fixed_damping: 0.0,
            collision: case.collision.map(|c| CollisionData {
                k: c.k,
                pos: p.pos.clone(),
                rho: (0..n).map(|i| case.materials[p.material[i] as usize].density).collect(),
                shear: (0..n).map(|i| case.materials[p.material[i] as usize].mu()).collect(),
                dp: p.dp,
            }),
            walls: (case.collision.is_some() && !walls.is_empty()).then(|| WallContact {
                pos: walls.pos.clone(),
                cells: WallCells::for_domain(walls, case.pointmin, case.pointmax, p.dp),
            }),
            load_group: bc.load_group.clone(),
            constraint_group: bc.constraint_group.clone(),
            threads,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.u.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.u.is_empty()
    }

    /// Same-layer sums S_I^l of particle `i` (unscaled) and the elongation of each slot.
    #[inline(always)]
    fn sums_of(&self, i: usize) -> ([R; 2], [R; SLOTS]) {
        let ui = self.u[i];
        let m = self.intact[i];
        let mut s = [R::ZERO; 2];
        let mut dl = [R::ZERO; SLOTS];
        for slot in 0..SLOTS {
            let j = self.nbr[i][slot] as usize;
            let b = kinematics(self.geo.x[slot], self.geo.len[slot], ui, self.u[j]);
            let on = if (m >> slot) & 1 == 1 { R::ONE } else { R::ZERO };
            s[SLOT_LAYER[slot]] += on * b.dl;
            dl[slot] = b.dl;
        }
        (s, dl)
    }

    /// Internal force on particle `i` from the current sums and elongations,
    /// and with `STRESS` the bond sums of its virial stress (unscaled:
    /// sigma = -sums / (2 V)).
    #[inline(always)]
    fn force_of<const STRESS: bool>(&self, i: usize) -> ([R; 2], [R; 3]) {
        let ui = self.u[i];
        let m = self.intact[i];
        let (ki, tsi) = (self.k[i], self.ts[i]);
        let dli = &self.dl[i];
        let mut f = [R::ZERO; 2];
        let mut st = [R::ZERO; 3];
        for slot in 0..SLOTS {
            let j = self.nbr[i][slot] as usize;
            let l = SLOT_LAYER[slot];
            let uj = self.u[j];
            let x = self.geo.x[slot];
            let b = BondKinematics {
                dl: dli[slot],
                r: [x[0] + ui[0] - uj[0], x[1] + ui[1] - uj[1]],
                len: self.geo.len[slot] + dli[slot],
            };
            let on = if (m >> slot) & 1 == 1 { R::ONE } else { R::ZERO };
            let k = if self.uniform_k {
                ki[l]
            } else {
                bond_stiffness(ki[l], self.k[j][l])
            };
            let fs = bond_force(on, k, b.dl, tsi[l], self.ts[j][l]) / b.len;
            f[0] += fs * b.r[0];
            f[1] += fs * b.r[1];
            if STRESS {
                st[0] += fs * b.r[0] * b.r[0];
                st[1] += fs * b.r[1] * b.r[1];
                st[2] += fs * b.r[0] * b.r[1];
            }
        }
        (f, st)
    }

    /// Stress (sxx, szz, sxz) and strain energy share of particle `i`.
    fn stress_of(&self, i: usize) -> ([f64; 3], f64) {
        let ui = self.u[i];
        let m = self.intact[i];
        let (ki, tsi) = (self.k[i], self.ts[i]);
        let mut s = [0.0f64; 3];
        let mut e_bond = 0.0;
        for slot in 0..SLOTS {
            if (m >> slot) & 1 == 0 {
                continue;
            }
            let j = self.nbr[i][slot] as usize;
            let l = SLOT_LAYER[slot];
            let b = kinematics(self.geo.x[slot], self.geo.len[slot], ui, self.u[j]);
            let k = bond_stiffness(ki[l], self.k[j][l]);
            let f = bond_force(R::ONE, k, b.dl, tsi[l], self.ts[j][l]).to_f64();
            let (rx, rz, len) = (b.r[0].to_f64(), b.r[1].to_f64(), b.len.to_f64());
            let c = f / len;
            s[0] += c * rx * rx;
            s[1] += c * rz * rz;
            s[2] += c * rx * rz;
            // Each bond's energy is shared by its two ends.
            e_bond += 0.25 * k.to_f64() * b.dl.to_f64() * b.dl.to_f64();
        }
        let w = -self.inv_2v[i].to_f64();
        let (sums, _) = self.sums_of(i);
        let t = self.t[i].to_f64();
        let e_nl = 0.5 * t * (sums[0].to_f64().powi(2) + sums[1].to_f64().powi(2));
        ([s[0] * w, s[1] * w, s[2] * w], e_bond + e_nl)
    }
}

/// What the collision stage needs besides the state.
struct CollisionData {
    /// K of Eq. 26.
    k: f64,
    /// Reference positions.
    pos: Vec<[f64; 2]>,
    /// Density of each particle.
    rho: Vec<f64>,
    /// Shear modulus G of each particle.
    shear: Vec<f64>,
    /// Lattice spacing (contact distance; radius R = Dp/2).
    dp: f64,
}

/// The fixed wall particles and their cells.
struct WallContact {
    /// Positions.
    pos: Vec<[f64; 2]>,
    /// Cells of size Dp with the walls at their centres.
    cells: WallCells,
}

impl<R: Real> CpuSolid<R> {
    /// Adds forces (one per particle, \[N\]) to the accelerations.
    fn add_forces(&mut self, forces: &[[f64; 2]]) {
        for (i, fc) in forces.iter().enumerate() {
            if fc[0] != 0.0 || fc[1] != 0.0 {
                let im = self.inv_mass[i];
                self.acc[i][0] += R::from_f64(fc[0]) * im;
                self.acc[i][1] += R::from_f64(fc[1]) * im;
            }
        }
    }

    /// Pin-ball contact of every solid particle with the wall particles closer
    /// than Dp (paper Eq. 26-29 with a rigid, immovable wall: F1 = m_I pdot / dt,
    /// F2 = G_I sqrt(R / 2) p^1.5, m_I = rho_I R^3, R = Dp / 2), added to the
    /// accelerations. The walls were binned once; each particle looks at the
    /// 3 x 3 cells around its current position.
    fn wall_forces(&mut self, dt: f64) {
        let (Some(c), Some(w)) = (self.collision.as_ref(), self.walls.as_ref()) else {
            return;
        };
        let h = c.dp;
        let r = 0.5 * h;
        let this = &*self;
        let forces: Vec<[f64; 2]> = (0..this.u.len())
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|i| {
                let xi = [c.pos[i][0] + this.u[i][0].to_f64(), c.pos[i][1] + this.u[i][1].to_f64()];
                if !(xi[0].is_finite() && xi[1].is_finite()) {
                    return [0.0; 2];
                }
                let cx = (xi[0] / h).floor() as i64 - w.cells.origin[0];
                let cz = (xi[1] / h).floor() as i64 - w.cells.origin[1];
                let vi = [this.v[i][0].to_f64(), this.v[i][1].to_f64()];
                let mi = c.rho[i] * r * r * r;
                let g = c.shear[i] * (r * r / (r + r)).sqrt();
                let mut f = [0.0; 2];
                for dz in -1..=1 {
                    for dx in -1..=1 {
                        for &j in w.cells.cell(cx + dx, cz + dz) {
                            let xj = w.pos[j as usize];
                            let d = [xi[0] - xj[0], xi[1] - xj[1]];
                            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
                            if dist >= h || dist == 0.0 {
                                continue;
                            }
                            let e = [d[0] / dist, d[1] / dist];
                            // Approach rate (Eq. 29) with the wall at rest.
                            let pdot = -(vi[0] * e[0] + vi[1] * e[1]);
                            if pdot <= 0.0 {
                                continue;
                            }
                            let p = h - dist;
                            let fc = c.k * (mi * pdot / dt).min(g * p.powf(1.5));
                            f[0] += fc * e[0];
                            f[1] += fc * e[1];
                        }
                    }
                }
                f
            })
            .collect();
        self.add_forces(&forces);
    }

    /// Pin-ball collision force on every particle from the non-bonded
    /// particles it overlaps (distance < Dp), paper Eq. 26-29, added to the
    /// accelerations. Neighbours are found by sorting the particles into cells
    /// of size Dp at their current positions.
    fn collision_forces(&mut self, dt: f64) {
        let Some(c) = self.collision.as_ref() else { return };
        let h = c.dp;
        let x: Vec<[f64; 2]> = c
            .pos
            .iter()
            .zip(&self.u)
            .map(|(p, u)| [p[0] + u[0].to_f64(), p[1] + u[1].to_f64()])
            .collect();
        let cell = |q: &[f64; 2]| -> (i64, i64) { ((q[0] / h).floor() as i64, (q[1] / h).floor() as i64) };
        let key = |cx: i64, cz: i64| -> u64 { (((cx + (1 << 30)) as u64) << 32) | ((cz + (1 << 30)) as u64 & 0xffff_ffff) };
        let mut keys: Vec<(u64, u32)> = x
            .iter()
            .enumerate()
            .filter(|(_, q)| q[0].is_finite() && q[1].is_finite())
            .map(|(i, q)| {
                let (cx, cz) = cell(q);
                (key(cx, cz), i as u32)
            })
            .collect();
        keys.par_sort_unstable();
        let r = 0.5 * h;
        let this = &*self;
        let forces: Vec<[f64; 2]> = (0..x.len())
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|i| {
                let xi = x[i];
                if !(xi[0].is_finite() && xi[1].is_finite()) {
                    return [0.0; 2];
                }
                let (cx, cz) = cell(&xi);
                let vi = this.v[i];
                let mut f = [0.0; 2];
                for dx in -1..=1 {
                    for dz in -1..=1 {
                        let k = key(cx + dx, cz + dz);
                        let start = keys.partition_point(|e| e.0 < k);
                        for &(kk, j) in &keys[start..] {
                            if kk != k {
                                break;
                            }
                            let j = j as usize;
                            if j == i {
                                continue;
                            }
                            let d = [xi[0] - x[j][0], xi[1] - x[j][1]];
                            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
                            if dist >= h || dist == 0.0 {
                                continue;
                            }
                            // Only particles without an intact bond between them.
                            let bonded = (0..SLOTS).any(|s| this.nbr[i][s] as usize == j && (this.intact[i] >> s) & 1 == 1);
                            if bonded {
                                continue;
                            }
                            let e = [d[0] / dist, d[1] / dist];
                            let p = h - dist;
                            let vj = this.v[j];
                            // Approach rate: (v_I - v_J) . (r_J - r_I) / |r_J - r_I| (Eq. 29).
                            let pdot = -((vi[0].to_f64() - vj[0].to_f64()) * e[0] + (vi[1].to_f64() - vj[1].to_f64()) * e[1]);
                            if pdot <= 0.0 {
                                continue; // F1 = 0 (Eq. 27), so min(F1, F2) = 0
                            }
                            let (mi, mj) = (c.rho[i] * r * r * r, c.rho[j] * r * r * r);
                            let f1 = mi * mj / (mi + mj) * pdot / dt;
                            let g = c.shear[i] * c.shear[j] / (c.shear[i] + c.shear[j]);
                            let f2 = g * (r * r / (r + r)).sqrt() * p.powf(1.5);
                            let fc = c.k * f1.min(f2);
                            f[0] += fc * e[0];
                            f[1] += fc * e[1];
                        }
                    }
                }
                f
            })
            .collect();
        self.add_forces(&forces);
    }
}

impl<R: Real> SolidBackend for CpuSolid<R> {
    fn collide(&mut self, dt: f64) {
        self.collision_forces(dt);
        self.wall_forces(dt);
    }

    fn describe(&self) -> String {
        format!(
            "cpu {}, {} thread{}",
            R::NAME,
            self.threads,
            if self.threads == 1 { "" } else { "s" }
        )
    }

    fn bond_sums(&mut self) {
        let mut ts = std::mem::take(&mut self.ts);
        let mut dl = std::mem::take(&mut self.dl);
        let this = &*self;
        ts.par_iter_mut()
            .zip(dl.par_iter_mut())
            .with_min_len(MIN_LEN)
            .enumerate()
            .for_each(|(i, (out, d))| {
                let (s, e) = this.sums_of(i);
                let t = this.t[i];
                *out = [t * s[0], t * s[1]];
                *d = e;
            });
        self.ts = ts;
        self.dl = dl;
    }

    fn bond_force(&mut self, input: &ForceInput) -> ForceReductions {
        let (c, adaptive) = match input.damping {
            Damping::Adaptive { initial, .. } => (*self.adaptive_damping.get_or_insert(initial), true),
            Damping::Fixed(c) => {
                self.fixed_damping = c;
                (c, false)
            }
        };
        let mut acc = std::mem::take(&mut self.acc);
        let fracture = !self.threshold.is_empty();
        let this = &*self;
        let loads: Vec<[R; 2]> = input.loads.iter().map(|f| r2(*f)).collect();
        let g: [R; 2] = r2(input.gravity);
        let c = R::from_f64(c);
        let want = input.reductions || adaptive;
        let (red, failed) = acc
            .par_iter_mut()
            .with_min_len(MIN_LEN)
            .enumerate()
            .map(|(i, a)| {
                let mut failed = Vec::new();
                let f = if fracture {
                    let (f, st) = this.force_of::<true>(i);
                    // sigma_1 of sigma = -st / (2 V), compared with the threshold.
                    let w = -this.inv_2v[i];
                    let (sxx, szz, sxz) = (w * st[0], w * st[1], w * st[2]);
                    let half = R::from_f64(0.5);
                    let c = half * (sxx + szz);
                    let d = half * (sxx - szz);
                    let s1 = c + (d * d + sxz * sxz).sqrt();
                    if s1 > this.threshold[i] && this.intact[i] != 0 {
                        failed.push(i);
                    }
                    f
                } else {
                    this.force_of::<false>(i).0
                };
                let fext = if this.load_group.is_empty() {
                    [R::ZERO; 2]
                } else {
                    loads[this.load_group[i] as usize]
                };
                let im = this.inv_mass[i];
                let vi = this.v[i];
                *a = [(f[0] + fext[0]) * im + g[0] - c * vi[0], (f[1] + fext[1]) * im + g[1] - c * vi[1]];
                if !want {
                    return (ForceReductions::default(), failed);
                }
                let mask = if this.constraint_group.is_empty() {
                    0
                } else {
                    input.masks[this.constraint_group[i] as usize]
                };
                let ui = this.u[i];
                let m = this.mass[i].to_f64();
                let mut r = ForceReductions::default();
                for d in 0..2 {
                    let (fi, fe, u) = (f[d].to_f64(), fext[d].to_f64() + m * g[d].to_f64(), ui[d].to_f64());
                    r.u_dot_f += u * fi;
                    r.m_u2 += m * u * u;
                    if (mask >> d) & 1 == 1 {
                        r.reference2 += fi * fi;
                    } else {
                        r.residual2 += (fi + fe) * (fi + fe);
                        r.reference2 += fe * fe;
                    }
                }
                (r, failed)
            })
            .reduce(
                || (ForceReductions::default(), Vec::new()),
                |(a, mut fa), (b, fb)| {
                    fa.extend(fb);
                    let r = ForceReductions {
                        u_dot_f: a.u_dot_f + b.u_dot_f,
                        m_u2: a.m_u2 + b.m_u2,
                        residual2: a.residual2 + b.residual2,
                        reference2: a.reference2 + b.reference2,
                    };
                    (r, fa)
                },
            );
        self.acc = acc;
        self.pending_failures = failed;
        self.pending_step = input.step;
        if let Damping::Adaptive { max, .. } = input.damping {
            if red.m_u2 > 0.0 {
                let w2 = (-red.u_dot_f / red.m_u2).max(0.0);
                self.adaptive_damping = Some((2.0 * w2.sqrt()).min(max));
            }
        }
        if input.reductions {
            red
        } else {
            ForceReductions::default()
        }
    }

    fn damping(&mut self) -> f64 {
        self.adaptive_damping.unwrap_or(self.fixed_damping)
    }

    fn take_failures(&mut self) -> Vec<(u64, usize)> {
        std::mem::take(&mut self.failures)
    }

    fn set_state(&mut self, u: &[[f64; 2]], v: &[[f64; 2]]) {
        self.u = u.iter().map(|x| r2(*x)).collect();
        self.u_comp = vec![[R::ZERO; 2]; u.len()];
        self.v = v.iter().map(|x| r2(*x)).collect();
    }

    fn set_external_forces(&mut self, f: &[[f64; 2]]) -> Result<(), String> {
        if f.len() != self.len() {
            return Err(format!("{} external forces for {} particles", f.len(), self.len()));
        }
        self.ext_acc = f
            .iter()
            .zip(&self.inv_mass)
            .map(|(x, &im)| [R::from_f64(x[0]) * im, R::from_f64(x[1]) * im])
            .collect();
        Ok(())
    }

    fn motion_acc(&mut self) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let f = |a: &Vec<[R; 2]>| a.iter().map(|x| [x[0].to_f64(), x[1].to_f64()]).collect();
        (f(&self.u), f(&self.v), f(&self.acc))
    }

    fn raw_state(&mut self) -> RawState {
        let f = |a: &Vec<[R; 2]>| a.iter().map(|x| [x[0].to_f64(), x[1].to_f64()]).collect();
        RawState {
            u: f(&self.u),
            v: f(&self.v),
            acc: f(&self.acc),
            ts: f(&self.ts),
            intact: self.intact.clone(),
        }
    }

    fn checkpoint(&mut self, fields: &SolidFields) -> SolidCheckpoint {
        let f = |a: &Vec<[R; 2]>| a.iter().map(|x| [x[0].to_f64(), x[1].to_f64()]).collect();
        SolidCheckpoint {
            u: fields.u.clone(),
            u_comp: f(&self.u_comp),
            v: fields.v.clone(),
            acc: f(&self.acc),
            intact: fields.intact.clone(),
            adaptive_damping: self.adaptive_damping,
        }
    }

    fn restore(&mut self, c: &SolidCheckpoint) -> Result<(), String> {
        let n = self.len();
        if [c.u.len(), c.u_comp.len(), c.v.len(), c.acc.len(), c.intact.len()] != [n; 5] {
            return Err(format!("the checkpoint holds {} particles, the case {n}", c.u.len()));
        }
        let f = |a: &[[f64; 2]]| a.iter().map(|x| r2(*x)).collect();
        self.u = f(&c.u);
        self.u_comp = f(&c.u_comp);
        self.v = f(&c.v);
        self.acc = f(&c.acc);
        self.intact.clone_from(&c.intact);
        self.adaptive_damping = c.adaptive_damping;
        Ok(())
    }

    fn fracture(&mut self) {
        let mut failed = std::mem::take(&mut self.pending_failures);
        failed.sort_unstable();
        for &i in &failed {
            // Break every bond of i, irreversibly, in both particles' masks.
            let m = self.intact[i];
            for s in 0..SLOTS {
                if (m >> s) & 1 == 1 {
                    let j = self.nbr[i][s] as usize;
                    self.intact[j] &= !(1u32 << opposite(s));
                }
            }
            self.intact[i] = 0;
        }
        let step = self.pending_step;
        self.failures.extend(failed.into_iter().map(|i| (step, i)));
    }

    fn internal_forces(&mut self, idx: &[usize]) -> Vec<[f64; 2]> {
        idx.iter()
            .map(|&i| {
                let f = self.force_of::<false>(i).0;
                [f[0].to_f64(), f[1].to_f64()]
            })
            .collect()
    }

    fn integrate(&mut self, input: &IntegrateInput) {
        let kick = R::from_f64(input.kick);
        let drift = R::from_f64(input.drift);
        let vel: Vec<[R; 2]> = input.velocity.iter().map(|v| r2(*v)).collect();
        let acc = &self.acc;
        let ext = &self.ext_acc;
        let cg = &self.constraint_group;
        let masks = &input.masks;
        self.v
            .par_iter_mut()
            .with_min_len(MIN_LEN)
            .zip(self.u.par_iter_mut().zip(self.u_comp.par_iter_mut()))
            .enumerate()
            .for_each(|(i, (v, (u, comp)))| {
                let mut a = acc[i];
                if !ext.is_empty() {
                    a = [a[0] + ext[i][0], a[1] + ext[i][1]];
                }
                let mut nv = [v[0] + kick * a[0], v[1] + kick * a[1]];
                if !cg.is_empty() {
                    let g = cg[i] as usize;
                    if g != 0 {
                        for d in 0..2 {
                            if (masks[g] >> d) & 1 == 1 {
                                nv[d] = vel[g][d];
                            }
                        }
                    }
                }
                *v = nv;
                for d in 0..2 {
                    // Kahan summation of u += drift v.
                    let y = drift * nv[d] - comp[d];
                    let t = u[d] + y;
                    comp[d] = (t - u[d]) - y;
                    u[d] = t;
                }
            });
    }

    fn fields(&mut self) -> (SolidFields, Energies) {
        let this = &*self;
        let res: Vec<([f64; 3], f64, f64)> = (0..this.len())
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|i| {
                let (s, e) = this.stress_of(i);
                let v = this.v[i];
                let ke = 0.5 * this.mass[i].to_f64() * (v[0].to_f64().powi(2) + v[1].to_f64().powi(2));
                (s, e, ke)
            })
            .collect();
        let energies = Energies {
            kinetic: res.iter().map(|r| r.2).sum(),
            strain: res.iter().map(|r| r.1).sum(),
        };
        let f = SolidFields {
            u: self.u.iter().map(|x| [x[0].to_f64(), x[1].to_f64()]).collect(),
            v: self.v.iter().map(|x| [x[0].to_f64(), x[1].to_f64()]).collect(),
            stress: res.into_iter().map(|r| r.0).collect(),
            intact: self.intact.clone(),
        };
        (f, energies)
    }

    fn sample(&mut self, idx: &[usize]) -> Vec<([f64; 2], [f64; 3])> {
        idx.iter()
            .map(|&i| ([self.u[i][0].to_f64(), self.u[i][1].to_f64()], self.stress_of(i).0))
            .collect()
    }

    fn health(&mut self) -> Health {
        let non_finite = self
            .u
            .par_iter()
            .zip(self.v.par_iter())
            .position_first(|(u, v)| !(u[0].is_finite() && u[1].is_finite() && v[0].is_finite() && v[1].is_finite()));
        let (max_speed, fastest) = self
            .v
            .par_iter()
            .enumerate()
            .map(|(i, v)| {
                let s = (v[0].to_f64().powi(2) + v[1].to_f64().powi(2)).sqrt();
                (if s.is_finite() { s } else { 0.0 }, i)
            })
            .reduce(|| (0.0, 0), |a, b| if b.0 > a.0 || (b.0 == a.0 && b.1 < a.1) { b } else { a });
        Health {
            max_speed,
            fastest,
            non_finite,
        }
    }
}
