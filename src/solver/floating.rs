//! Floating bodies (DualSPHysics `<floatings>`, its RigidAlgorithm 1): the
//! wall particles of a floating group are moving DBC dummies of the fluid
//! (as the moving walls of `<motion>` are) whose motion follows the rigid
//! body's Newton-Euler equations in the x-z plane under gravity and the
//! fluid's force on them.
//!
//! Each fluid step the run sets the dummies to the bodies' poses and
//! velocities, the fluid steps and returns its impulse J_k on every dummy
//! (the pair terms of the coupling, so that fluid plus bodies conserve
//! momentum pair by pair), and each body then advances by dt with the
//! force F = sum J_k / dt and the torque T = sum (x_k - c) x J_k / dt of
//! that step, in the order of the symplectic Euler step:
//!
//! ```text
//! v += dt (F / M + g),  omega += dt T / I,  c += dt v,  theta += dt omega
//! x_k = c + R(theta) r_k,  v_k = v + omega x (x_k - c)
//! ```
//!
//! (r_k: particle k relative to the centre at the start; theta and omega
//! about y, positive turning z towards x, the sense of DualSPHysics' y
//! axis). Until `FtPause` the bodies are held still and the impulse is
//! dropped.
//!
//! Bodies touch the walls and each other as in DualSPHysics'
//! RigidAlgorithm 1 ("SPH" solid-solid interaction): a body's particles
//! pair with the wall particles and with the other bodies' particles
//! through the SPH pair terms, as fluid particles with a DBC wall
//! (`CpuFluid::set_bodies`), and the force of those pairs joins the fluid's
//! impulse. The fluid step moves the particles with the velocity the body
//! will have at the step's end ([`FloatingBodies::step_poses`]). A
//! body particle that still comes within dp/2 of a wall particle (fixed or
//! moving) or of another body's particle stops the run with that diagnosis
//! ([`FloatingBodies::check_contact`]); DualSPHysics' DEM and Chrono
//! contacts (friction, restitution by material) are not offered.

use crate::case::fluid::Floating;
use crate::model::walls::CaseParticles;
use std::collections::HashMap;

/// One rigid body's state and constants.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The `<setmkbound>` group.
    pub mk: u32,
    /// Mass \[kg per metre of thickness\].
    pub mass: f64,
    /// Moment of inertia about y through the centre \[kg m^2 per metre\].
    pub inertia: f64,
    /// Centre of mass (x, z) \[m\].
    pub center: [f64; 2],
    /// Velocity of the centre \[m/s\].
    pub vel: [f64; 2],
    /// Rotation about y since the start \[rad\].
    pub angle: f64,
    /// Angular velocity about y \[rad/s\].
    pub omega: f64,
    /// The fluid's force over the last step \[N per metre\].
    pub force: [f64; 2],
    /// The fluid's torque about the centre over the last step \[N m per metre\].
    pub torque: f64,
    /// Free motions: translation along x, along z, rotation about y
    /// (`<translationDOF>`, `<rotationDOF>`); a fixed one stays at rest.
    pub free: [bool; 3],
}

impl Body {
    /// The state as restart data: centre, velocity, angle, angular
    /// velocity, force, torque.
    pub fn state(&self) -> [f64; 9] {
        [
            self.center[0],
            self.center[1],
            self.vel[0],
            self.vel[1],
            self.angle,
            self.omega,
            self.force[0],
            self.force[1],
            self.torque,
        ]
    }

    fn set_state(&mut self, s: &[f64; 9]) {
        self.center = [s[0], s[1]];
        self.vel = [s[2], s[3]];
        (self.angle, self.omega) = (s[4], s[5]);
        self.force = [s[6], s[7]];
        self.torque = s[8];
    }
}

/// The vector `v` turned by `angle` about y (the sense of a body's
/// angle): x' = x cos + z sin, z' = -x sin + z cos.
fn rotated(angle: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] + s * v[1], -s * v[0] + c * v[1]]
}

/// The floating bodies of a case and their particles, in the order of the
/// fluid's moving range.
pub struct FloatingBodies {
    /// The bodies.
    pub bodies: Vec<Body>,
    /// Body and position relative to its centre at the start of each
    /// floating particle, in the order of the walls.
    parts: Vec<(usize, [f64; 2])>,
    /// Fixed wall particles in cells of dp (the passage check).
    walls: HashMap<(i64, i64), Vec<[f64; 2]>>,
    dp: f64,
    /// FtPause \[s\].
    pause: f64,
}

impl FloatingBodies {
    /// The bodies of `floatings` over `all.walls` (masses rhopbody dp^2
    /// per particle when given by density), `None` without floating
    /// bodies; `Err` for a group that draws no particle. `fixed(mk)`: the
    /// wall group `mk` neither floats nor moves.
    pub fn new(
        floatings: &[Floating],
        all: &CaseParticles,
        dp: f64,
        pause: f64,
        fixed: impl Fn(u32) -> bool,
    ) -> Result<Option<Self>, String> {
        if floatings.is_empty() {
            return Ok(None);
        }
        let w = &all.walls;
        let mut bodies = Vec::new();
        for f in floatings {
            let pts: Vec<[f64; 2]> = (0..w.len()).filter(|&i| w.mk[i] == f.mk).map(|i| w.pos[i]).collect();
            if pts.is_empty() {
                return Err(format!("floating body mk {} (line {}): the group has no particles", f.mk, f.line));
            }
            let n = pts.len() as f64;
            let mass = f.mass_of(pts.len(), dp);
            let centroid = pts.iter().fold([0.0; 2], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
            let center = f.center.unwrap_or(centroid);
            let inertia = f.inertia.unwrap_or_else(|| {
                // Point masses M/n, plus each particle's own square of side
                // dp (M/n dp^2/6), so that a body of one particle turns too.
                let m = mass / n;
                pts.iter()
                    .map(|p| m * ((p[0] - center[0]).powi(2) + (p[1] - center[1]).powi(2) + dp * dp / 6.0))
                    .sum()
            });
            bodies.push(Body {
                mk: f.mk,
                mass,
                inertia,
                center,
                vel: f.velini,
                angle: 0.0,
                omega: f.omegaini,
                force: [0.0; 2],
                torque: 0.0,
                free: f.free,
            });
        }
        let parts = (0..w.len())
            .filter_map(|i| {
                let k = floatings.iter().position(|f| f.mk == w.mk[i])?;
                let c = bodies[k].center;
                Some((k, [w.pos[i][0] - c[0], w.pos[i][1] - c[1]]))
            })
            .collect();
        let mut walls: HashMap<(i64, i64), Vec<[f64; 2]>> = HashMap::new();
        for i in (0..w.len()).filter(|&i| fixed(w.mk[i])) {
            let p = w.pos[i];
            walls.entry(cell(p, dp)).or_default().push(p);
        }
        Ok(Some(Self {
            bodies,
            parts,
            walls,
            dp,
            pause,
        }))
    }

    /// Number of floating particles.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// True without floating particles.
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// Body of each floating particle, in order.
    pub fn body_of(&self, k: usize) -> usize {
        self.parts[k].0
    }

    /// The vector `v` of floating particle `k` at the start (an mDBC
    /// ghost-node vector), turned as its body has turned since.
    pub fn turn(&self, k: usize, v: [f64; 2]) -> [f64; 2] {
        rotated(self.bodies[self.parts[k].0].angle, v)
    }

    /// Positions and velocities of the floating particles now.
    pub fn poses(&self) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        self.placed(|b| (b.vel, b.omega))
    }

    /// Positions of the floating particles now, and their velocities for
    /// the coming step of about `dt` from time `t` (the last step's dt):
    /// each body's velocity at the step's end as the last step's force and
    /// torque, with `gravity`, predict it (v + dt a, omega + dt alpha; a
    /// fixed DOF and a held body stay at rest). [`Self::advance`] moves a
    /// body over the step with its velocity at the end (the symplectic
    /// Euler step), so the fluid's continuity sees the particles close in
    /// on the walls and on each other as they will: with the velocity at
    /// the start instead, the densities of a contact lag its closing and
    /// opening by one step and a box thrown against a wall came back 2.7 %
    /// faster than it hit.
    pub fn step_poses(&self, dt: f64, gravity: [f64; 2], t: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let held = t + dt <= self.pause;
        self.placed(|b| {
            if held {
                return ([0.0; 2], 0.0);
            }
            let on = |k: usize| if b.free[k] { 1.0 } else { 0.0 };
            (
                [
                    on(0) * (b.vel[0] + dt * (b.force[0] / b.mass + gravity[0])),
                    on(1) * (b.vel[1] + dt * (b.force[1] / b.mass + gravity[1])),
                ],
                on(2) * (b.omega + dt * b.torque / b.inertia),
            )
        })
    }

    /// Each floating particle at its body's pose, moving with the body's
    /// velocity and angular velocity `motion(body)`.
    fn placed(&self, motion: impl Fn(&Body) -> ([f64; 2], f64)) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let motions: Vec<([f64; 2], f64)> = self.bodies.iter().map(motion).collect();
        self.parts
            .iter()
            .map(|&(k, r0)| {
                let b = &self.bodies[k];
                let (v, w) = motions[k];
                let r = rotated(b.angle, r0);
                let x = [b.center[0] + r[0], b.center[1] + r[1]];
                // omega about y: v = omega (z, -x) relative to the centre.
                (x, [v[0] + w * r[1], v[1] - w * r[0]])
            })
            .unzip()
    }

    /// Advances every body by `dt` from the fluid's impulse on each
    /// floating particle over the step (`impulse`, in order) acting at
    /// `pos` (the places where the fluid step evaluated it: the torque's
    /// arms from the centres at the step's start), with `gravity`; until
    /// FtPause (`t_end` is the step's end) the bodies stay still.
    pub fn advance(&mut self, impulse: &[[f64; 2]], pos: &[[f64; 2]], dt: f64, gravity: [f64; 2], t_end: f64) {
        let mut f = vec![[0.0f64; 3]; self.bodies.len()];
        for ((&(k, _), j), x) in self.parts.iter().zip(impulse).zip(pos) {
            let c = self.bodies[k].center;
            let r = [x[0] - c[0], x[1] - c[1]];
            f[k][0] += j[0];
            f[k][1] += j[1];
            // Torque about y (the sense of omega): r_z f_x - r_x f_z.
            f[k][2] += r[1] * j[0] - r[0] * j[1];
        }
        let held = t_end <= self.pause;
        for (b, f) in self.bodies.iter_mut().zip(&f) {
            b.force = [f[0] / dt, f[1] / dt];
            b.torque = f[2] / dt;
            if held {
                continue;
            }
            // A fixed DOF takes up the force along it (DualSPHysics'
            // constraints zero the acceleration and the velocity there).
            let on = |k: usize| if b.free[k] { 1.0 } else { 0.0 };
            b.vel[0] = on(0) * (b.vel[0] + dt * (b.force[0] / b.mass + gravity[0]));
            b.vel[1] = on(1) * (b.vel[1] + dt * (b.force[1] / b.mass + gravity[1]));
            b.omega = on(2) * (b.omega + dt * b.torque / b.inertia);
            b.center[0] += dt * b.vel[0];
            b.center[1] += dt * b.vel[1];
            b.angle += dt * b.omega;
        }
    }

    /// `Err` with the diagnosis when a floating particle at `pos` has come
    /// within dp/2 of a wall particle (a fixed one, or one of the `<motion>`
    /// walls now at `moving`) or of another body's particle at time `t`:
    /// the contact's repulsion (the DBC pressures of the pair terms,
    /// `CpuFluid::set_bodies`) did not hold it, and the body would pass
    /// into the wall or the other body.
    pub fn check_contact(&self, pos: &[[f64; 2]], moving: &[[f64; 2]], t: f64) -> Result<(), String> {
        let lim2 = 0.25 * self.dp * self.dp;
        let near = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) < lim2;
        let advice = "the contact's repulsion (the DBC pressures) did not hold it: lower the impact speed or raise the speed of sound (coefsound, speedsound)";
        let mut bodies: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        if self.bodies.len() > 1 {
            for (k, p) in pos.iter().enumerate() {
                bodies.entry(cell(*p, self.dp)).or_default().push(k);
            }
        }
        let mut walls_now: HashMap<(i64, i64), Vec<[f64; 2]>> = HashMap::new();
        for q in moving {
            walls_now.entry(cell(*q, self.dp)).or_default().push(*q);
        }
        for (k, p) in pos.iter().enumerate() {
            let (cx, cz) = cell(*p, self.dp);
            let mk = self.bodies[self.parts[k].0].mk;
            for dz in -1..=1 {
                for dx in -1..=1 {
                    let key = (cx + dx, cz + dz);
                    let wall = self
                        .walls
                        .get(&key)
                        .into_iter()
                        .chain(walls_now.get(&key))
                        .flatten()
                        .find(|q| near(*p, **q));
                    if let Some(q) = wall {
                        return Err(format!(
                            "the floating body mk {mk} passes into the walls at t = {t:.6e} s (a particle at ({:.6e}, {:.6e}) within dp/2 of the wall particle at ({:.6e}, {:.6e})): {advice}",
                            p[0], p[1], q[0], q[1]
                        ));
                    }
                    let other = bodies
                        .get(&key)
                        .into_iter()
                        .flatten()
                        .find(|&&m| self.parts[m].0 != self.parts[k].0 && near(*p, pos[m]));
                    if let Some(&m) = other {
                        return Err(format!(
                            "the floating bodies mk {mk} and mk {} pass into each other at t = {t:.6e} s (particles at ({:.6e}, {:.6e}) and ({:.6e}, {:.6e}), within dp/2): {advice}",
                            self.bodies[self.parts[m].0].mk,
                            p[0], p[1], pos[m][0], pos[m][1]
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The bodies' states (restart data), one per body.
    pub fn states(&self) -> Vec<[f64; 9]> {
        self.bodies.iter().map(Body::state).collect()
    }

    /// Restores the bodies' states of [`Self::states`]; `Err` when the
    /// count differs.
    pub fn restore(&mut self, states: &[[f64; 9]]) -> Result<(), String> {
        if states.len() != self.bodies.len() {
            return Err(format!(
                "the restart file holds {} floating bodies, the case {}",
                states.len(),
                self.bodies.len()
            ));
        }
        for (b, s) in self.bodies.iter_mut().zip(states) {
            b.set_state(s);
        }
        Ok(())
    }
}

fn cell(p: [f64; 2], dp: f64) -> (i64, i64) {
    ((p[0] / dp).floor() as i64, (p[1] / dp).floor() as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A free body: without impulse it falls as g; a pure couple turns it
    /// at T / I without moving its centre, and its particles keep their
    /// distances (a rigid motion) with the velocities of a rigid rotation.
    #[test]
    fn a_body_falls_and_turns_rigidly() {
        let pts = [[0.0, 0.0], [0.1, 0.0], [0.0, 0.1], [0.1, 0.1]];
        let mut b = FloatingBodies {
            bodies: vec![Body {
                mk: 1,
                mass: 2.0,
                inertia: 0.01,
                center: [0.05, 0.05],
                vel: [0.0; 2],
                angle: 0.0,
                omega: 0.0,
                force: [0.0; 2],
                torque: 0.0,
                free: [true; 3],
            }],
            parts: pts.iter().map(|p| (0, [p[0] - 0.05, p[1] - 0.05])).collect(),
            walls: HashMap::new(),
            dp: 0.1,
            pause: 0.0,
        };
        let (p0, _) = b.poses();
        b.advance(&[[0.0; 2]; 4], &p0, 0.01, [0.0, -9.81], 0.01);
        assert!((b.bodies[0].vel[1] + 0.0981).abs() < 1e-15 && b.bodies[0].omega == 0.0);
        // A couple: +x on the top particles (2, 3), -x on the bottom ones.
        let j = 1e-3;
        let imp = [[-j, 0.0], [-j, 0.0], [j, 0.0], [j, 0.0]];
        let mut g = b.bodies[0].clone();
        g.vel = [0.0; 2];
        b.bodies[0] = g;
        let (p, _) = b.poses();
        b.advance(&imp, &p, 0.01, [0.0; 2], 0.02);
        let body = &b.bodies[0];
        // Torque r_z f_x - r_x f_z = 4 * 0.05 * (j / dt).
        let torque = 4.0 * 0.05 * j / 0.01;
        assert!((body.torque - torque).abs() < 1e-15, "{}", body.torque);
        assert!((body.omega - 0.01 * torque / 0.01).abs() < 1e-12 && body.vel == [0.0; 2]);
        let (p, v) = b.poses();
        let d = |a: [f64; 2], c: [f64; 2]| ((a[0] - c[0]).powi(2) + (a[1] - c[1]).powi(2)).sqrt();
        assert!((d(p[0], p[3]) - d(pts[0], pts[3])).abs() < 1e-15, "rigid");
        for (x, v) in p.iter().zip(&v) {
            let r = [x[0] - body.center[0], x[1] - body.center[1]];
            assert!((v[0] - body.omega * r[1]).abs() < 1e-15 && (v[1] + body.omega * r[0]).abs() < 1e-15);
        }
        // Held by FtPause: no motion.
        b.pause = 1.0;
        let before = b.bodies[0].clone();
        b.advance(&imp, &p, 0.01, [0.0, -9.81], 0.03);
        assert_eq!((b.bodies[0].center, b.bodies[0].vel), (before.center, before.vel));
        // Fixed DOFs (translationDOF x = 0, rotationDOF y = 0): the same
        // impulse plus a push along x and gravity move it along z only.
        b.pause = 0.0;
        b.bodies[0].free = [false, true, false];
        let push = [[j, 0.0], [j, 0.0], [3.0 * j, 0.0], [3.0 * j, 0.0]];
        let before = b.bodies[0].clone();
        b.advance(&push, &p, 0.01, [0.0, -9.81], 0.04);
        let body = &b.bodies[0];
        assert!(body.force[0] > 0.0 && body.torque != 0.0, "the fluid pushes and turns it");
        assert_eq!((body.vel[0], body.omega), (0.0, 0.0), "x and the turn are fixed");
        assert_eq!((body.center[0], body.angle), (before.center[0], before.angle));
        assert!((body.vel[1] - (before.vel[1] - 0.0981)).abs() < 1e-15, "z is free: {}", body.vel[1]);
    }
}
