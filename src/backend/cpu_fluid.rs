//! CPU backend of the WCSPH fluid (rayon, float64): fluid particles and
//! dynamic boundary (DBC) particles, a cell-linked list rebuilt by a counting
//! sort before every interaction, the pair terms of [`crate::stages::sph`],
//! DualSPHysics' two integrators (symplectic, and Verlet with its periodic
//! Euler step; [`Integrator`]) with the variable time step, and the
//! exclusion of particles that leave the domain or the density limits.
//!
//! Boundary particles obey continuity (fluid neighbours only) and the
//! equation of state, never move, and keep rho >= rho0.
//!
//! Solid particles (the LPM solid of a coupled case, paper Eq. 18-20) are
//! DBC dummies that move as the solid moves: their density follows
//! continuity with the fluid neighbours (rho >= rho0), their pressure the
//! equation of state, and in a pair with fluid particle i a dummy I has the
//! mass m_I = m_i (so V_I = m_i / rho_I). The force of each such pair on the
//! fluid is summed back onto the dummy with the opposite sign, from the same
//! pair term, so fluid plus solid conserve momentum pair by pair.

use crate::model::walls::counting_sort;
pub use crate::stages::sph::Integrator;
use crate::stages::sph::{
    in_support, pair, pair_terms, DampingZones, GhostSums, Mdbc, Periodic, ShiftSums, Shifting, Side, SphConstants, Viscosity,
};
use rayon::prelude::*;

/// What kind of particle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FluidKind {
    /// A fluid particle.
    Fluid,
    /// A fixed boundary (DBC) particle.
    Bound,
    /// A particle of the LPM solid acting as a moving DBC dummy (coupling).
    Solid,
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

/// Velocities and densities one step back (n - 1), which a Verlet step
/// starts from besides the state at n.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VerletPrevious {
    /// Velocities at n - 1 \[m/s\].
    pub vel: Vec<[f64; 2]>,
    /// Densities at n - 1 \[kg/m^3\].
    pub rho: Vec<f64>,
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
    /// DualSPHysics' `DtFixed`: every step takes this dt \[s\] instead of
    /// the CFL condition's (None: the variable step). No DtMin check then:
    /// a step too long for the flow shows as non-finite or excluded
    /// particles, which stop the run.
    pub dt_fixed: Option<f64>,
    /// Time integration.
    pub integrator: Integrator,
    /// Verlet: a step whose dt is not the previous step's (beyond 1e-9
    /// relative: the equal sub-steps of an interval differ by rounding) is
    /// an Euler step. Set for coupled runs, whose fluid steps are fitted to
    /// the solid's step and so may jump (to a fraction dt_s / k with
    /// another k) from one step to the next: the leapfrog kick 2 dt a^n
    /// stands for the two steps around step n only where they are equal.
    /// A fluid-only run's dt varies smoothly, as DualSPHysics' does, and
    /// keeps its plain schedule.
    pub euler_when_dt_changes: bool,
    /// Particle shifting (DualSPHysics `Shifting` 1-3), None for 0: the
    /// sums come from the interaction whose forces finish the step (the
    /// symplectic corrector's, the Verlet step's one) and the shift is
    /// added to the fluid positions the step computes.
    pub shifting: Option<Shifting>,
    /// Damping zones (DualSPHysics `<special><damping>`; none by default):
    /// after each step the velocity of a fluid particle in a zone is
    /// reduced at its new position ([`DampingZones::apply`]).
    pub damping: DampingZones,
    /// Periodic boundaries (DualSPHysics `XPeriodicIncZ`, `ZPeriodicIncX`;
    /// [`Periodic::NONE`] by default): along a periodic axis the fluid
    /// leaves at one end and comes back at the other, the pairs see each
    /// other across the ends, and no particle leaves the domain that way.
    /// The period spans the domain along that axis.
    pub periodic: Periodic,
    /// Modified dynamic boundary conditions (DualSPHysics `Boundary 2`;
    /// None: DBC): the fixed wall particles given a normal
    /// ([`CpuFluid::set_normals`]) take the density (and, no-slip, the
    /// velocity) extrapolated from the fluid at their ghost nodes before the
    /// interaction at the start of each step (Verlet's one, the symplectic
    /// predictor's: DualSPHysics does not correct again for the corrector).
    pub mdbc: Option<Mdbc>,
}

impl FluidSettings {
    /// True when a Verlet step of `dt` after `steps_before` steps, the last
    /// of them `last_dt`, is an Euler step out of its schedule
    /// ([`Self::euler_when_dt_changes`]): the one rule of both backends
    /// (`CpuFluid::verlet_step`, the host's FS_EULER word on the GPU).
    pub fn forced_euler(&self, steps_before: u64, dt: f64, last_dt: f64) -> bool {
        self.euler_when_dt_changes && steps_before > 0 && (dt - last_dt).abs() > 1e-9 * dt
    }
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
    excluded: Vec<Option<(Exclusion, f64)>>,
    /// Excluded particles so far by reason (domain, density, non-finite).
    excluded_by: [usize; 3],
    acc: Vec<[f64; 2]>,
    drho: Vec<f64>,
    visc_dt: Vec<f64>,
    /// SPS stress per particle (xx, zz, xz) of the last interaction, stored
    /// as tau / rho^2 (the form in which the momentum equation takes it).
    tau: Vec<[f64; 3]>,
    /// Shifting sums of each fluid particle at the last interaction (with
    /// shifting only; empty otherwise).
    shift: Vec<ShiftSums>,
    /// Neighbours of each fluid particle and their kernel factors, kept by
    /// the SPS strain-rate pass for the force pass of the same interaction.
    near: NearList,
    /// Each particle's state as the pair terms take it (with its pressure
    /// and volume m / rho) at the last interaction, one cache line each, so
    /// that gathering a neighbour reads one line rather than six arrays.
    sides: Vec<Packed>,
    /// Impulse of the fluid on each particle since the last
    /// [`CpuFluid::take_impulse`] \[N s per metre of thickness\] (solid dummies only).
    impulse: Vec<[f64; 2]>,
    /// State at the start of the step (the symplectic corrector starts from it).
    start: (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<f64>),
    /// Verlet: the velocities and densities at n - 1 (None before the first
    /// step, or after a restore without them: then the state at n).
    previous: Option<VerletPrevious>,
    /// Simulated time.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Time step of the last step.
    pub last_dt: f64,
    cells: Cells,
    /// The solid dummies are particles solid_range.0..solid_range.1.
    solid_range: (usize, usize),
    /// mDBC: x_g - x_b of each particle (zero for all but the walls with a
    /// normal; empty without mDBC normals).
    normals: Vec<[f64; 2]>,
    /// mDBC on moving walls (some solid dummy has a normal): each solid
    /// dummy's own velocity, saved by the correction before it gives the
    /// dummy its no-slip velocity; the step moves the dummies with it.
    motion: Option<Vec<[f64; 2]>>,
    /// Floating bodies' contact (DualSPHysics' RigidAlgorithm 1): each
    /// particle's body, 0 for none and k + 1 for body k; empty without
    /// floating bodies ([`Self::set_bodies`]).
    body: Vec<u32>,
}

/// Cell-linked list over the domain, cells of size 2h (along a periodic
/// axis the period divided into whole cells of at least 2h, which wrap).
#[derive(Default)]
struct Cells {
    origin: [f64; 2],
    /// Cell size along x and z.
    size: [f64; 2],
    /// support^2 (1 + 1e-12): the squared reach of [`Self::for_in_support`].
    reach2: f64,
    n: [usize; 2],
    /// The periodic boundaries: the cells wrap along a periodic axis.
    periodic: Periodic,
    /// Particles of cell c: order[start[c]..start[c + 1]].
    start: Vec<u32>,
    order: Vec<u32>,
}

impl Cells {
    /// The cells over `domain` for the kernel support `support`, wrapping
    /// along the periodic axes of `periodic` (whose period is the domain's
    /// extent along them).
    ///
    /// # Panics
    /// When a period holds too few cells ([`Periodic::cells`]; the case
    /// set-up refuses such a case first).
    fn new(domain: ([f64; 2], [f64; 2]), support: f64, periodic: Periodic) -> Self {
        let mut size = [support; 2];
        let n = [0, 1].map(|d| {
            let w = domain.1[d] - domain.0[d];
            if periodic.along(d) {
                let n = periodic.cells(d, support).unwrap_or_else(|e| panic!("{e}"));
                size[d] = periodic.length[d] / n as f64;
                n
            } else {
                ((w / support).floor() as usize + 1).max(1)
            }
        });
        Self {
            origin: domain.0,
            size,
            reach2: support * support * (1.0 + 1e-12),
            n,
            periodic,
            start: vec![0; n[0] * n[1] + 1],
            order: Vec::new(),
        }
    }

    /// Cell index along axis `d` of the scaled coordinate `x` (position
    /// over cell size from the origin): None outside the grid, except
    /// along a periodic axis, where it wraps.
    #[inline(always)]
    fn index(&self, d: usize, x: f64) -> Option<usize> {
        // For x >= 0 the cast truncates as floor would (without a libm call
        // on targets without SSE4.1); NaN fails the test.
        if x >= 0.0 && (x as usize) < self.n[d] {
            Some(x as usize)
        } else if self.periodic.along(d) && x.is_finite() {
            Some((x.floor() as i64).rem_euclid(self.n[d] as i64) as usize)
        } else {
            None
        }
    }

    #[inline(always)]
    fn cell_xy(&self, p: [f64; 2]) -> Option<(usize, usize)> {
        let x = (p[0] - self.origin[0]) / self.size[0];
        let z = (p[1] - self.origin[1]) / self.size[1];
        Some((self.index(0, x)?, self.index(1, z)?))
    }

    /// Counting sort of the active particles by cell.
    fn build(&mut self, pos: &[[f64; 2]], active: impl Fn(usize) -> bool) {
        let cell: Vec<u32> = pos
            .iter()
            .enumerate()
            .map(|(i, p)| match (active(i), self.cell_xy(*p)) {
                (true, Some((x, z))) => (x + z * self.n[0]) as u32,
                _ => u32::MAX,
            })
            .collect();
        counting_sort(&cell, self.n[0] * self.n[1], &mut self.start, &mut self.order);
    }

    /// Calls `f(j)` for every particle in the 3 x 3 cells around `p` of a
    /// grid without periodic axes.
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

    /// [`Self::for_in_support`] with periodic boundaries: the test on the
    /// nearest image of each neighbour.
    #[inline]
    fn for_in_support_periodic(&self, pos: &[[f64; 2]], p: [f64; 2], mut f: impl FnMut(usize)) {
        let Some((cx, cz)) = self.cell_xy(p) else { return };
        self.for_near_periodic(cx, cz, |j| {
            let pj = self.periodic.image(p, pos[j]);
            let d = [p[0] - pj[0], p[1] - pj[1]];
            if d[0] * d[0] + d[1] * d[1] < self.reach2 {
                f(j);
            }
        });
    }

    /// [`Self::for_near`] around cell (cx, cz) of a grid that wraps along
    /// its periodic axes: up to three rows (wrapped along a periodic z),
    /// in each the columns x0..=x1 and, along a periodic x at an end of the
    /// grid, the column across the period's end; gathered as ranges of
    /// `order` first, so that `f` has one call site.
    #[inline]
    fn for_near_periodic(&self, cx: usize, cz: usize, mut f: impl FnMut(usize)) {
        let [nx, nz] = self.n;
        let (x0, x1, across) = if !self.periodic.along(0) {
            (cx.saturating_sub(1), (cx + 1).min(nx - 1), None)
        } else if cx == 0 {
            (0, 1, Some(nx - 1))
        } else if cx == nx - 1 {
            (nx - 2, nx - 1, Some(0))
        } else {
            (cx - 1, cx + 1, None)
        };
        let (rows, nrows) = if self.periodic.along(1) {
            ([(cz + nz - 1) % nz, cz, (cz + 1) % nz], 3)
        } else {
            let z0 = cz.saturating_sub(1);
            ([z0, z0 + 1, z0 + 2], (cz + 1).min(nz - 1) + 1 - z0)
        };
        let mut ranges = [(0usize, 0usize); 6];
        let mut n = 0;
        for &z in &rows[..nrows] {
            let row = z * nx;
            ranges[n] = (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize);
            n += 1;
            if let Some(c) = across {
                ranges[n] = (self.start[row + c] as usize, self.start[row + c + 1] as usize);
                n += 1;
            }
        }
        for &(a, b) in &ranges[..n] {
            for &j in &self.order[a..b] {
                f(j as usize);
            }
        }
    }

    /// Calls `f(j)` for the particles of the 3 x 3 cells around `p`
    /// (positions `pos`) that may lie within the kernel support, the cell
    /// size: a test on the positions alone, before a neighbour's state is
    /// gathered. Its margin of 1e-12 on r^2 only lets through pairs that the
    /// pair terms' own support tests (on r^2 or on r) then reject, so they
    /// still decide, bit for bit.
    ///
    /// `P`: the grid has periodic axes (then the neighbours' nearest
    /// images are tested). A constant, so that each caller's closure has
    /// one call site, in the loop of its own case, and is inlined there.
    #[inline]
    fn for_in_support<const P: bool>(&self, pos: &[[f64; 2]], p: [f64; 2], mut f: impl FnMut(usize)) {
        if P {
            return self.for_in_support_periodic(pos, p, f);
        }
        self.for_near(p, |j| {
            let d = [p[0] - pos[j][0], p[1] - pos[j][1]];
            if d[0] * d[0] + d[1] * d[1] < self.reach2 {
                f(j);
            }
        });
    }
}

/// The neighbours of each fluid particle inside the kernel support, in the
/// order of the cell traversal, with their kernel factor F(r): recorded by
/// the SPS strain-rate pass and read by the force pass of the same
/// interaction (the positions have not moved in between), so that the force
/// pass neither searches the cells nor evaluates sqrt and F again. The pairs
/// are those [`pair`] accepts and F is computed as it computes it, so the
/// forces are the same bit for bit as from a search. The list takes 12
/// bytes a neighbour; beyond [`NearList::BUDGET`] bytes only the first
/// particles are listed and the others searched.
struct NearList {
    /// Room per particle.
    cap: usize,
    /// Particles listed: 0..listed (the others are searched).
    listed: usize,
    /// Most bytes the list may take.
    budget: usize,
    /// Neighbours listed for each particle, or [`NearList::NONE`].
    len: Vec<u16>,
    /// Neighbour j of particle i at `cap i + k`.
    j: Vec<u32>,
    /// F(r_ij) at `cap i + k`.
    f: Vec<f64>,
}

impl NearList {
    /// No list for this particle (not a fluid particle, excluded, or more
    /// neighbours than room): the force pass searches the cells.
    const NONE: u16 = u16::MAX;

    /// Default budget: 4 GiB, about 6 million particles at h = 1.5 dp.
    const BUDGET: usize = 4 << 30;

    /// Room for `n` particles (as many as the budget allows) with
    /// `support / dp` the support in particle spacings: twice the neighbours
    /// of a square lattice, which a fluid stays far below (WCSPH keeps its
    /// density within about 1 %).
    fn reserve(&mut self, n: usize, support_over_dp: f64) {
        let cap = ((2.0 * std::f64::consts::PI * support_over_dp * support_over_dp).ceil() as usize).clamp(16, 1024);
        let listed = n.min(self.budget / (cap * (std::mem::size_of::<u32>() + std::mem::size_of::<f64>())));
        if self.cap != cap || self.len.len() != n || self.listed != listed {
            self.cap = cap;
            self.listed = listed;
            self.len = vec![Self::NONE; n];
            self.j = vec![0; listed * cap];
            self.f = vec![0.0; listed * cap];
        }
    }

    /// Neighbours and kernel factors of particle `i`, `None` without a list.
    #[inline]
    fn of(&self, i: usize) -> Option<(&[u32], &[f64])> {
        let n = *self.len.get(i)?;
        if n == Self::NONE {
            return None;
        }
        let a = i * self.cap;
        let b = a + n as usize;
        Some((&self.j[a..b], &self.f[a..b]))
    }
}

impl Default for NearList {
    fn default() -> Self {
        Self {
            cap: 0,
            listed: 0,
            budget: Self::BUDGET,
            len: Vec::new(),
            j: Vec::new(),
            f: Vec::new(),
        }
    }
}

/// A particle's [`Side`] on a cache line of its own.
#[derive(Clone, Copy)]
#[repr(align(64))]
struct Packed(Side);

/// Smagorinsky constant and Blin's CI of the SPS model (DualSPHysics).
const SPS_CS: f64 = 0.12;
const SPS_CI: f64 = 0.0066;

impl CpuFluid {
    /// Fluid and boundary particles: positions, kinds, initial densities and masses.
    ///
    /// # Panics
    /// When the arrays differ in length or the solid dummies are not one
    /// contiguous range.
    pub fn new(set: FluidSettings, kind: Vec<FluidKind>, pos: Vec<[f64; 2]>, rho: Vec<f64>, mass: Vec<f64>) -> Self {
        let n = pos.len();
        assert!(
            kind.len() == n && rho.len() == n && mass.len() == n,
            "one kind, density and mass per particle"
        );
        let first = kind.iter().position(|&k| k == FluidKind::Solid).unwrap_or(n);
        let count = kind.iter().filter(|&&k| k == FluidKind::Solid).count();
        assert!(
            kind[first..first + count].iter().all(|&k| k == FluidKind::Solid),
            "solid dummies must be contiguous"
        );
        let cells = Cells::new(set.domain, set.sph.kernel.support(), set.periodic);
        Self {
            set,
            vel: vec![[0.0; 2]; n],
            pos,
            rho,
            mass,
            excluded: vec![None; n],
            excluded_by: [0; 3],
            acc: vec![[0.0; 2]; n],
            drho: vec![0.0; n],
            visc_dt: vec![0.0; n],
            tau: vec![[0.0; 3]; n],
            shift: Vec::new(),
            near: NearList::default(),
            sides: Vec::new(),
            impulse: vec![[0.0; 2]; n],
            start: (Vec::new(), Vec::new(), Vec::new()),
            previous: None,
            time: 0.0,
            steps: 0,
            last_dt: 0.0,
            solid_range: (first, first + count),
            kind,
            cells,
            normals: Vec::new(),
            motion: None,
            body: Vec::new(),
        }
    }

    /// Floating bodies (DualSPHysics' RigidAlgorithm 1, "SPH" solid-solid
    /// interaction): `body[i]` is k + 1 for a particle of body k, 0 for
    /// any other. A body's particles then interact through the SPH pair
    /// terms with the wall particles (fixed and moving) and with the
    /// particles of the other bodies, as a fluid particle does with a DBC
    /// wall, each side with its own mass (a body's particle M / n): both
    /// densities rise by continuity as they close in, their Tait pressures
    /// push them apart, and the force on the body's particle joins the
    /// fluid's ([`Self::take_impulse`]). The walls' motion is prescribed,
    /// so they take no force.
    ///
    /// # Panics
    /// When there is not one entry per particle, or a particle that is not
    /// a solid dummy has a body.
    pub fn set_bodies(&mut self, body: Vec<u32>) {
        assert_eq!(body.len(), self.len(), "one body entry per particle");
        assert!(
            body.iter().zip(&self.kind).all(|(b, k)| *b == 0 || *k == FluidKind::Solid),
            "only solid dummies belong to floating bodies"
        );
        self.body = if body.iter().any(|&b| b != 0) { body } else { Vec::new() };
    }

    /// Each particle's floating body as [`Self::set_bodies`] took it
    /// (empty without floating bodies).
    pub fn bodies(&self) -> &[u32] {
        &self.body
    }

    /// True when non-fluid particles `i` and `j` are in contact pairs: one
    /// of them belongs to a floating body and the other to no body or
    /// another one ([`Self::set_bodies`]).
    #[inline(always)]
    fn touches(&self, i: usize, j: usize) -> bool {
        !self.body.is_empty() && {
            let (a, b) = (self.body[i], self.body[j]);
            a != b && (a | b) != 0
        }
    }

    /// mDBC: the vector from each particle to its ghost node, x_g - x_b
    /// (twice the vector to the boundary; zero: a DBC particle). Fixed walls
    /// ([`FluidKind::Bound`]) and moving walls or floating bodies (solid
    /// dummies, [`FluidKind::Solid`]) may have one; a moving wall's turns
    /// with it ([`Self::set_solid_normals`]). Used with
    /// [`FluidSettings::mdbc`].
    ///
    /// # Panics
    /// When there is not one entry per particle, or a fluid particle has a
    /// non-zero normal.
    pub fn set_normals(&mut self, normals: Vec<[f64; 2]>) {
        assert_eq!(normals.len(), self.len(), "one normal per particle");
        assert!(
            normals
                .iter()
                .zip(&self.kind)
                .all(|(n, k)| *n == [0.0; 2] || *k != FluidKind::Fluid),
            "only walls take mDBC normals"
        );
        let (a, b) = self.solid_range;
        self.motion = normals[a..b].iter().any(|n| *n != [0.0; 2]).then(|| self.vel[a..b].to_vec());
        self.normals = normals;
    }

    /// mDBC on moving walls: the ghost-node vectors of the solid dummies now
    /// (one per dummy, in order; as the walls have turned since
    /// [`Self::set_normals`]).
    ///
    /// # Panics
    /// Without normals on some solid dummy, or not one entry per dummy.
    pub fn set_solid_normals(&mut self, normals: &[[f64; 2]]) {
        let (a, b) = self.solid_range;
        assert!(self.motion.is_some(), "set_solid_normals without mDBC normals on the moving walls");
        self.normals[a..b].copy_from_slice(normals);
    }

    /// The mDBC ghost-node vectors (empty without them).
    pub fn normals(&self) -> &[[f64; 2]] {
        &self.normals
    }

    /// mDBC ([`Mdbc`]): every fixed wall particle with a normal takes the
    /// density (and, no-slip, the velocity) extrapolated from the fluid at
    /// its ghost node; the cell list must hold the current positions.
    fn mdbc_correct(&mut self) {
        let Some(m) = self.set.mdbc else { return };
        if self.normals.is_empty() {
            return;
        }
        // Moving walls: their own velocity, kept for the step that moves
        // them (no-slip gives them another).
        let (a, b) = self.solid_range;
        if let Some(mv) = &mut self.motion {
            mv.copy_from_slice(&self.vel[a..b]);
        }
        let this = &*self;
        let k = &this.set.sph.kernel;
        let rho0 = this.set.sph.eos.rho0;
        let periodic = this.set.periodic.any();
        let sup2 = k.support() * k.support();
        let out: Vec<Option<(f64, [f64; 2])>> = (0..this.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|i| {
                let n = this.normals[i];
                if n == [0.0; 2] || !this.is_active(i) {
                    return None;
                }
                let p = this.pos[i];
                let mut g = [p[0] + n[0], p[1] + n[1]];
                let mut s = GhostSums::default();
                let mut add = |j: usize, g: [f64; 2]| {
                    if this.kind[j] != FluidKind::Fluid {
                        return;
                    }
                    let pj = this.pos_from(g, j);
                    let d = [g[0] - pj[0], g[1] - pj[1]];
                    let r2 = d[0] * d[0] + d[1] * d[1];
                    // A fluid particle on the node itself counts (W(0), no
                    // gradient): on a lattice the ghost of the first wall
                    // layer falls on the first fluid layer.
                    if r2 >= sup2 {
                        return;
                    }
                    let r = r2.sqrt();
                    let rj = this.rho[j];
                    s.add(this.mass[j] / rj, rj - rho0, this.vel[j], d, k.w(r), k.f(r));
                };
                if periodic {
                    g = this.set.periodic.wrap(g);
                    this.cells.for_in_support::<true>(&this.pos, g, |j| add(j, g));
                } else {
                    this.cells.for_in_support::<false>(&this.pos, g, |j| add(j, g));
                }
                // Fixed walls: v_wall = 0; moving ones their own.
                let wall = if this.kind[i] == FluidKind::Solid { this.vel[i] } else { [0.0; 2] };
                s.finish(&m, n, rho0, wall)
            })
            .collect();
        for (i, o) in out.into_iter().enumerate() {
            if let Some((r, v)) = o {
                self.rho[i] = r;
                self.vel[i] = v;
            }
        }
    }

    /// A CPU fluid holding a state read from another backend (a GPU), with
    /// its exclusions and counters, for the gauges and outputs.
    pub fn from_state(
        set: FluidSettings,
        kind: &[FluidKind],
        mass: &[f64],
        state: &crate::backend::fluid::FluidState,
        counters: (f64, u64, f64),
    ) -> Self {
        let mut f = Self::new(set, kind.to_vec(), state.pos.clone(), state.rho.clone(), mass.to_vec());
        f.vel.clone_from(&state.vel);
        f.excluded.clone_from(&state.excluded);
        for e in state.excluded.iter().flatten() {
            f.excluded_by[e.0 as usize] += 1;
        }
        (f.time, f.steps, f.last_dt) = counters;
        f.previous.clone_from(&state.previous);
        f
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

    /// Puts back a state and its counters (time, steps, last dt) for a
    /// restart; `Err` when the particle count differs.
    pub fn restore(&mut self, state: &crate::backend::fluid::FluidState, counters: (f64, u64, f64)) -> Result<(), String> {
        let n = self.len();
        if [state.pos.len(), state.vel.len(), state.rho.len(), state.excluded.len()] != [n; 4] {
            return Err(format!(
                "the checkpoint holds {} fluid-side particles, the case {n}",
                state.pos.len()
            ));
        }
        self.pos.clone_from(&state.pos);
        self.vel.clone_from(&state.vel);
        self.rho.clone_from(&state.rho);
        self.excluded.clone_from(&state.excluded);
        self.excluded_by = [0; 3];
        for e in state.excluded.iter().flatten() {
            self.excluded_by[e.0 as usize] += 1;
        }
        if let Some(p) = &state.previous {
            if p.vel.len() != n || p.rho.len() != n {
                return Err(format!(
                    "the checkpoint's Verlet state holds {} particles, the case {n}",
                    p.vel.len()
                ));
            }
        }
        self.previous.clone_from(&state.previous);
        (self.time, self.steps, self.last_dt) = counters;
        Ok(())
    }

    /// Verlet: the velocities and densities at n - 1 once a step was taken
    /// (None with the symplectic step).
    pub fn previous(&self) -> Option<&VerletPrevious> {
        self.previous.as_ref()
    }

    /// False once particle `i` is excluded.
    pub fn is_active(&self, i: usize) -> bool {
        self.excluded[i].is_none()
    }

    /// Why and when particle `i` was excluded.
    pub fn exclusion(&self, i: usize) -> Option<(Exclusion, f64)> {
        self.excluded[i]
    }

    /// The state of particle `i` as the pair terms see it.
    #[inline(always)]
    fn side(&self, i: usize) -> Side {
        self.sides[i].0
    }

    /// Particle `j` as partner of particle `si`: at its image nearest to
    /// `si` across periodic boundaries, and a solid dummy takes the mass
    /// of the particle it interacts with (paper Eq. 19).
    /// `P`: the case has periodic boundaries (a constant, so that the pair
    /// loop of a case without them holds no test for them).
    #[inline(always)]
    fn partner<const P: bool>(&self, j: usize, si: &Side) -> Side {
        let mut s = self.side(j);
        if self.kind[j] == FluidKind::Solid {
            s.mass = si.mass;
            s.vol = self.partner_vol(j, si.mass);
        }
        if P {
            s.pos = self.set.periodic.image(si.pos, s.pos);
        }
        s
    }

    /// Position of particle `j` seen from `p`: its nearest image across
    /// periodic boundaries.
    #[inline(always)]
    fn pos_from(&self, p: [f64; 2], j: usize) -> [f64; 2] {
        if self.set.periodic.any() {
            self.set.periodic.image(p, self.pos[j])
        } else {
            self.pos[j]
        }
    }

    /// Volume of particle `j` as partner of a particle of mass `m_i`: its
    /// own m_j / rho_j, or m_i / rho_J for a solid dummy (paper Eq. 19).
    #[inline]
    fn partner_vol(&self, j: usize, m_i: f64) -> f64 {
        if self.kind[j] == FluidKind::Solid {
            m_i / self.rho[j]
        } else {
            self.sides[j].0.vol
        }
    }

    /// Acceleration of fluid particle `i` due to particle `j` (pressure,
    /// viscosity and, with `tau`, the SPS stresses), its density rate and
    /// its viscous dt term; `None` beyond the support.
    #[inline(always)]
    fn pair_of<const P: bool>(&self, i: usize, si: &Side, j: usize, tau: Option<&[[f64; 3]]>) -> Option<([f64; 2], f64, f64, f64)> {
        let sj = self.partner::<P>(j, si);
        let t = pair(&self.set.sph, si, &sj, true, self.kind[j] == FluidKind::Fluid)?;
        Some(self.with_sps(i, si, j, &sj, t, tau))
    }

    /// [`Self::pair_of`] for a listed neighbour `j` with its kernel factor `f`.
    #[inline(always)]
    fn listed_pair_of<const P: bool>(&self, i: usize, si: &Side, j: usize, f: f64, tau: Option<&[[f64; 3]]>) -> ([f64; 2], f64, f64, f64) {
        let sj = self.partner::<P>(j, si);
        let t = pair_terms(&self.set.sph, si, &sj, true, self.kind[j] == FluidKind::Fluid, f);
        self.with_sps(i, si, j, &sj, t, tau)
    }

    /// The pair's terms with, given `tau`, the SPS stresses added:
    /// acceleration, density rate, viscous dt term and the kernel factor F.
    #[inline(always)]
    fn with_sps(
        &self,
        i: usize,
        si: &Side,
        j: usize,
        sj: &Side,
        t: crate::stages::sph::PairTerms,
        tau: Option<&[[f64; 3]]>,
    ) -> ([f64; 2], f64, f64, f64) {
        let mut a = t.acc;
        if let Some(tau) = tau {
            // SPS part of Eq. 17: m_j (tau_i/rho_i^2 + tau_j/rho_j^2) . grad W,
            // with tau stored as tau / rho^2.
            let d = [si.pos[0] - sj.pos[0], si.pos[1] - sj.pos[1]];
            let f = t.f;
            let (ti, tj) = (tau[i], tau[j]);
            let s = |k: usize| ti[k] + tj[k];
            a[0] += sj.mass * (s(0) * d[0] + s(2) * d[1]) * f;
            a[1] += sj.mass * (s(2) * d[0] + s(1) * d[1]) * f;
        }
        (a, t.drho, t.visc_dt, t.f)
    }

    /// SPS stress of fluid particle `i` (xx, zz, xz) as tau / rho^2, the
    /// form the momentum equation takes, from its velocity gradient
    /// du_a/dx_b = -sum_j V_j (v_ij)_a F (r_ij)_b. Lists the neighbours of
    /// `i` that the pair terms take, with their F, in `near_j` and `near_f`
    /// and returns their count ([`NearList::NONE`] when they do not fit, or
    /// for a particle without SPS stress).
    fn sps_tau<const P: bool>(&self, i: usize, near_j: &mut [u32], near_f: &mut [f64]) -> ([f64; 3], u16) {
        if self.kind[i] != FluidKind::Fluid || !self.is_active(i) {
            return ([0.0; 3], NearList::NONE);
        }
        let mut listed = 0usize;
        let mut fits = true;
        let c = &self.set.sph;
        let delta = self.set.dp;
        let (pi, vi) = (self.pos[i], self.vel[i]);
        let mut g = [[0.0f64; 2]; 2];
        self.cells.for_in_support::<P>(&self.pos, pi, |j| {
            if j == i {
                return;
            }
            let pj = if P { self.set.periodic.image(pi, self.pos[j]) } else { self.pos[j] };
            let d = [pi[0] - pj[0], pi[1] - pj[1]];
            let r2 = d[0] * d[0] + d[1] * d[1];
            let r = r2.sqrt();
            let f = c.kernel.f(r);
            if in_support(&c.kernel, r2) {
                if listed < near_j.len() {
                    (near_j[listed], near_f[listed]) = (j as u32, f);
                    listed += 1;
                } else {
                    fits = false;
                }
            }
            if r >= c.kernel.support() || r == 0.0 {
                return;
            }
            let vj = self.partner_vol(j, self.mass[i]);
            let vel_j = self.sides[j].0.vel;
            let dv = [vi[0] - vel_j[0], vi[1] - vel_j[1]];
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
        // tau / rho from the model, then / rho once here rather than in every pair.
        let r = self.rho[i];
        let tau = [(2.0 * nu_t * sxx - iso) / r, (2.0 * nu_t * szz - iso) / r, (2.0 * nu_t * sxz) / r];
        (tau, if fits { listed as u16 } else { NearList::NONE })
    }

    /// [`Self::forces_of`] for this case's periodicity.
    #[inline]
    fn forces_with<const SHIFT: bool>(&self, i: usize, tau: Option<&[[f64; 3]]>) -> ([f64; 2], f64, f64, ShiftSums) {
        if self.set.periodic.any() {
            self.forces_of::<SHIFT, true>(i, tau)
        } else {
            self.forces_of::<SHIFT, false>(i, tau)
        }
    }

    /// [`Self::sps_tau`] for this case's periodicity.
    #[inline]
    fn sps_tau_of(&self, i: usize, near_j: &mut [u32], near_f: &mut [f64]) -> ([f64; 3], u16) {
        if self.set.periodic.any() {
            self.sps_tau::<true>(i, near_j, near_f)
        } else {
            self.sps_tau::<false>(i, near_j, near_f)
        }
    }

    /// Acceleration, density rate and viscous dt term of particle `i` from
    /// its neighbours (`tau`: the SPS stresses, with laminar+SPS viscosity),
    /// with its shifting sums when `SHIFT` (fluid particles only; a case
    /// without shifting runs the loop without their code).
    #[inline]
    fn forces_of<const SHIFT: bool, const P: bool>(&self, i: usize, tau: Option<&[[f64; 3]]>) -> ([f64; 2], f64, f64, ShiftSums) {
        if !self.is_active(i) {
            return ([0.0; 2], 0.0, 0.0, ShiftSums::default());
        }
        let c = &self.set.sph;
        let si = self.side(i);
        let (mut a, mut drho, mut vdt) = ([0.0f64; 2], 0.0f64, 0.0f64);
        if self.kind[i] != FluidKind::Fluid {
            // A boundary or a solid dummy: continuity with the fluid
            // neighbours and, in contact pairs of floating bodies, with the
            // other non-fluid particles (their own masses).
            self.cells.for_in_support::<P>(&self.pos, si.pos, |j| {
                if j == i || (self.kind[j] != FluidKind::Fluid && !self.touches(i, j)) {
                    return;
                }
                let mut sj = self.side(j);
                if P {
                    sj.pos = self.set.periodic.image(si.pos, sj.pos);
                }
                if let Some(t) = pair(c, &si, &sj, false, true) {
                    drho += t.drho;
                }
            });
            return ([0.0; 2], drho, 0.0, ShiftSums::default());
        }
        let mut shift = ShiftSums::default();
        let mut add = |j: usize, (aj, dj, vj, f): ([f64; 2], f64, f64, f64)| {
            a[0] += aj[0];
            a[1] += aj[1];
            drho += dj;
            vdt = vdt.max(vj);
            if let (true, Some(s)) = (SHIFT, &self.set.shifting) {
                // The partner's state is on the cache line the pair term read.
                let mut pj = self.sides[j].0.pos;
                if P {
                    pj = self.set.periodic.image(si.pos, pj);
                }
                let kj = self.kind[j];
                let d = [si.pos[0] - pj[0], si.pos[1] - pj[1]];
                shift.add(
                    s,
                    self.partner_vol(j, si.mass),
                    f,
                    d,
                    kj != FluidKind::Fluid,
                    kj == FluidKind::Bound,
                );
            }
        };
        match self.near.of(i).filter(|_| tau.is_some()) {
            Some((js, fs)) => {
                for (&j, &f) in js.iter().zip(fs) {
                    add(j as usize, self.listed_pair_of::<P>(i, &si, j as usize, f, tau));
                }
            }
            None => self.cells.for_in_support::<P>(&self.pos, si.pos, |j| {
                if j != i {
                    if let Some(t) = self.pair_of::<P>(i, &si, j, tau) {
                        add(j, t);
                    }
                }
            }),
        }
        ([a[0] + self.set.gravity[0], a[1] + self.set.gravity[1]], drho, vdt, shift)
    }

    /// Force of the fluid on solid dummy `k` at the current state \[N per
    /// metre\]: minus the sum over its fluid neighbours i of m_i times the
    /// acceleration the pair gives i (the same pair term as in
    /// [`Self::forces_of`], so the pair conserves momentum); for a floating
    /// body's particle plus the force of its contact pairs
    /// ([`Self::set_bodies`]).
    fn reaction_of(&self, k: usize, tau: Option<&[[f64; 3]]>) -> [f64; 2] {
        if self.set.periodic.any() {
            self.reaction_with::<true>(k, tau)
        } else {
            self.reaction_with::<false>(k, tau)
        }
    }

    /// [`Self::reaction_of`]; `P`: periodic boundaries.
    fn reaction_with<const P: bool>(&self, k: usize, tau: Option<&[[f64; 3]]>) -> [f64; 2] {
        let mut f = [0.0f64; 2];
        if self.kind[k] != FluidKind::Solid {
            return f;
        }
        // A floating body's particle also takes the force of its contact
        // pairs: the pair's acceleration of k times its own mass (no SPS:
        // the stresses of non-fluid particles are zero).
        let contact = !self.body.is_empty() && self.body[k] != 0;
        let sk = self.side(k);
        self.cells.for_in_support::<P>(&self.pos, sk.pos, |j| {
            if self.kind[j] == FluidKind::Fluid {
                if !self.is_active(j) {
                    return;
                }
                let sj = self.side(j);
                if let Some((a, ..)) = self.pair_of::<P>(j, &sj, k, tau) {
                    f[0] -= sj.mass * a[0];
                    f[1] -= sj.mass * a[1];
                }
            } else if contact && self.touches(k, j) {
                let mut sj = self.side(j);
                if P {
                    sj.pos = self.set.periodic.image(sk.pos, sj.pos);
                }
                // Artificial viscosity: a body's partner as a fluid one
                // (alpha), a wall's with ViscoBoundFactor.
                if let Some(t) = pair(&self.set.sph, &sk, &sj, true, self.body[j] != 0) {
                    f[0] += sk.mass * t.acc[0];
                    f[1] += sk.mass * t.acc[1];
                }
            }
        });
        f
    }

    /// Forces and density rates at the current state (two passes with SPS:
    /// strain rates, then forces), into the particles' buffers, with the
    /// shifting sums when the case shifts and `with_shift` (the symplectic
    /// predictor's interaction goes without: the corrector's sums move the
    /// particles); `mdbc`: first the mDBC walls' correction (the interaction
    /// at the start of a step).
    fn interact(&mut self, with_shift: bool, mdbc: bool) {
        let excluded = &self.excluded;
        self.cells.build(&self.pos, |i| excluded[i].is_none());
        if mdbc {
            self.mdbc_correct();
        }
        let eos = self.set.sph.eos;
        let mut sides = std::mem::take(&mut self.sides);
        sides.resize(self.len(), Packed(Side::new([0.0; 2], [0.0; 2], 1.0, 0.0, 0.0)));
        let this = &*self;
        sides.par_iter_mut().enumerate().with_min_len(1024).for_each(|(i, s)| {
            let r = this.rho[i];
            *s = Packed(Side::new(this.pos[i], this.vel[i], r, eos.pressure(r), this.mass[i]));
        });
        self.sides = sides;
        let sps = matches!(self.set.sph.viscosity, Viscosity::LaminarSps(_));
        let mut tau = std::mem::take(&mut self.tau);
        if sps {
            let mut near = std::mem::take(&mut self.near);
            near.reserve(self.len(), self.set.sph.kernel.support() / self.set.dp);
            let this = &*self;
            let (cap, m) = (near.cap, near.listed);
            let (tau_listed, tau_searched) = tau.split_at_mut(m);
            let (len_listed, len_searched) = near.len.split_at_mut(m);
            tau_listed
                .par_iter_mut()
                .zip(len_listed.par_iter_mut())
                .zip(near.j.par_chunks_mut(cap).zip(near.f.par_chunks_mut(cap)))
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, ((t, n), (js, fs)))| (*t, *n) = this.sps_tau_of(i, js, fs));
            tau_searched
                .par_iter_mut()
                .zip(len_searched.par_iter_mut())
                .enumerate()
                .with_min_len(256)
                .for_each(|(k, (t, n))| (*t, *n) = this.sps_tau_of(m + k, &mut [], &mut []));
            self.near = near;
        }
        let (mut acc, mut drho, mut vdt, mut shift) = (
            std::mem::take(&mut self.acc),
            std::mem::take(&mut self.drho),
            std::mem::take(&mut self.visc_dt),
            std::mem::take(&mut self.shift),
        );
        let this = &*self;
        if this.set.shifting.is_some() && with_shift {
            shift.resize(this.len(), ShiftSums::default());
            acc.par_iter_mut()
                .zip(drho.par_iter_mut().zip(vdt.par_iter_mut().zip(shift.par_iter_mut())))
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, (a, (d, (v, s))))| (*a, *d, *v, *s) = this.forces_with::<true>(i, sps.then_some(&tau[..])));
        } else {
            acc.par_iter_mut()
                .zip(drho.par_iter_mut().zip(vdt.par_iter_mut()))
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, (a, (d, v)))| (*a, *d, *v, _) = this.forces_with::<false>(i, sps.then_some(&tau[..])));
        }
        (self.acc, self.drho, self.visc_dt, self.tau, self.shift) = (acc, drho, vdt, tau, shift);
    }

    /// Adds dt times the fluid's force of the last interaction to the
    /// impulse of each solid dummy (nothing without dummies).
    fn add_impulse(&mut self, dt: f64) {
        if !self.has_solid() {
            return;
        }
        let sps = matches!(self.set.sph.viscosity, Viscosity::LaminarSps(_));
        let mut imp = std::mem::take(&mut self.impulse);
        let this = &*self;
        imp.par_iter_mut().enumerate().with_min_len(256).for_each(|(k, m)| {
            if this.kind[k] == FluidKind::Solid {
                let f = this.reaction_of(k, sps.then_some(&this.tau[..]));
                m[0] += dt * f[0];
                m[1] += dt * f[1];
            }
        });
        self.impulse = imp;
    }

    /// Diagnostics: the shifting sums of each active fluid particle at the
    /// last interaction (None without shifting); zeros for the other
    /// particles.
    pub fn shift_sums(&self) -> Option<Vec<ShiftSums>> {
        self.set.shifting?;
        Some((0..self.len()).map(|i| self.shift.get(i).copied().unwrap_or_default()).collect())
    }

    /// Diagnostics (parity tests): builds the cell list and runs the
    /// interaction at the current state without stepping, and returns per
    /// particle (acceleration x, z, density rate, viscous dt term); for a
    /// solid dummy the first two are the fluid's force on it \[N per metre\]
    /// (minus the sum over its fluid neighbours of their mass times the
    /// acceleration the pair gives them). The twin of
    /// `GpuFluid::interaction_terms`.
    pub fn interaction_terms(&mut self) -> Vec<[f64; 4]> {
        self.interact(true, true);
        let sps = matches!(self.set.sph.viscosity, Viscosity::LaminarSps(_));
        (0..self.len())
            .map(|i| {
                if self.kind[i] == FluidKind::Solid && self.is_active(i) {
                    let f = self.reaction_of(i, sps.then_some(&self.tau[..]));
                    [f[0], f[1], self.drho[i], 0.0]
                } else {
                    [self.acc[i][0], self.acc[i][1], self.drho[i], self.visc_dt[i]]
                }
            })
            .collect()
    }

    /// True when some particles are solid dummies (a coupled case).
    pub fn has_solid(&self) -> bool {
        self.solid_range.1 > self.solid_range.0
    }

    /// Moves the solid dummies `solid_range` to the positions and velocities
    /// of the solid (one entry per solid particle, in order).
    pub fn set_solid_motion(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) {
        let (a, b) = self.solid_range;
        assert_eq!(pos.len(), b - a, "one position per solid dummy");
        self.pos[a..b].copy_from_slice(pos);
        self.vel[a..b].copy_from_slice(vel);
    }

    /// The velocity that moves solid dummy `i` over the step: its own,
    /// saved by the mDBC correction where that gave it a no-slip velocity
    /// `v` for the fluid's viscous terms ([`Self::set_normals`]), else `v`.
    fn own_velocity(&self, i: usize, v: [f64; 2]) -> [f64; 2] {
        match &self.motion {
            Some(m) => m[i - self.solid_range.0],
            None => v,
        }
    }

    /// The impulse of the fluid on each solid dummy since the last call
    /// \[N s per metre of thickness\], in the order of the solid; resets it.
    pub fn take_impulse(&mut self) -> Vec<[f64; 2]> {
        let (a, b) = self.solid_range;
        let out = self.impulse[a..b].to_vec();
        self.impulse[a..b].fill([0.0; 2]);
        out
    }

    /// The variable time step from the last interaction (DualSPHysics):
    /// dt = CFL min(min_i sqrt(h / |a_i|), min_i h / (c0 + max_j |h v_ij . r_ij / (r^2 + eta^2)|)).
    fn variable_dt(&self) -> f64 {
        let h = self.set.sph.kernel.h;
        let c0 = self.set.sph.eos.c0;
        let (amax, vmax) = (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.is_active(i))
            .fold((0.0f64, 0.0f64), |(a, v), i| {
                let ai = (self.acc[i][0].powi(2) + self.acc[i][1].powi(2)).sqrt();
                (a.max(ai), v.max(self.visc_dt[i]))
            });
        let dt_f = if amax > 0.0 { (h / amax).sqrt() } else { f64::INFINITY };
        let dt_cv = h / (c0 + vmax);
        self.set.cfl * dt_f.min(dt_cv)
    }

    /// One step of the case's integrator (symplectic: predictor at n,
    /// interaction at n + 1/2, corrector; Verlet: one interaction) with the
    /// variable dt; returns the step used. `Err` when dt falls below DtMin.
    pub fn step(&mut self) -> Result<f64, String> {
        self.step_with(|dt| dt)
    }

    /// Advances by exactly `duration` in equal steps no longer than the
    /// variable dt, the solid dummies moving with their velocities; `Err`
    /// when dt falls below DtMin. Returns the number of steps.
    pub fn advance_by(&mut self, duration: f64) -> Result<u32, String> {
        let t_end = self.time + duration;
        let mut n = 0;
        loop {
            let left = t_end - self.time;
            if !(left > 1e-12 * duration) {
                break;
            }
            self.step_with(|dt| if dt >= left { left } else { left / (left / dt).ceil() })?;
            n += 1;
        }
        self.time = t_end;
        Ok(n)
    }

    /// The variable dt of the interaction just run, or the DtMin stop.
    fn checked_dt(&self) -> Result<f64, String> {
        if let Some(dt) = self.set.dt_fixed {
            return Ok(dt);
        }
        let dt_var = self.variable_dt();
        if !(dt_var >= self.set.dt_min) {
            return Err(format!(
                "the time step collapsed to {dt_var:.3e} s (below DtMin = {:.3e} s) at t = {:.6e} s: particles are accelerating without bound; usually a too low speed of sound (c0 < 10 |v_max|), too few boundary layers or a CFL number above 0.3",
                self.set.dt_min, self.time
            ));
        }
        Ok(dt_var)
    }

    /// One step of the case's integrator whose dt is `choose(variable dt)`
    /// (at most the variable dt). Solid dummies move with their velocity
    /// (prescribed motion); the fluid's impulse on them is accumulated (see
    /// [`Self::take_impulse`]).
    pub fn step_with(&mut self, choose: impl FnOnce(f64) -> f64) -> Result<f64, String> {
        match self.set.integrator {
            Integrator::Symplectic => self.symplectic_step(choose),
            Integrator::Verlet { steps } => self.verlet_step(choose, steps),
        }
    }

    /// DualSPHysics' Verlet step ([`Integrator::Verlet`]): one interaction
    /// at n, dt from it, then the leapfrog update from n - 1 (or, every
    /// `every`-th step or, with `euler_when_dt_changes`, where dt changed,
    /// the Euler update from n). Boundaries stay at rest
    /// with rho >= rho0; solid dummies move r += dt v with rho >= rho0 and
    /// receive dt times the fluid's force at n. Shifting moves the new fluid
    /// positions; damping zones reduce the new fluid velocities there.
    fn verlet_step(&mut self, choose: impl FnOnce(f64) -> f64, every: u32) -> Result<f64, String> {
        self.interact(true, true);
        let dt_var = self.checked_dt()?;
        let dt = choose(dt_var).min(dt_var);
        self.add_impulse(dt);
        let VerletPrevious {
            vel: mut vm1,
            rho: mut rm1,
        } = self.previous.take().unwrap_or_else(|| VerletPrevious {
            vel: self.vel.clone(),
            rho: self.rho.clone(),
        });
        let euler = (self.steps + 1).is_multiple_of(u64::from(every.max(1))) || self.set.forced_euler(self.steps, dt, self.last_dt);
        let dt2 = if euler { dt } else { dt + dt };
        let dt205 = 0.5 * dt * dt;
        let rho_floor = self.set.sph.eos.rho0;
        for i in 0..self.len() {
            let (v, r) = (self.vel[i], self.rho[i]);
            let (vb, rb) = if euler { (v, r) } else { (vm1[i], rm1[i]) };
            vm1[i] = v;
            rm1[i] = r;
            if !self.is_active(i) {
                continue;
            }
            let rnew = rb + dt2 * self.drho[i];
            match self.kind[i] {
                FluidKind::Fluid => {
                    let a = self.acc[i];
                    let p = self.pos[i];
                    self.pos[i] = [p[0] + v[0] * dt + a[0] * dt205, p[1] + v[1] * dt + a[1] * dt205];
                    if self.set.shifting.is_some() {
                        let s = self.shift_of(i, v, dt);
                        self.pos[i] = [self.pos[i][0] + s[0], self.pos[i][1] + s[1]];
                    }
                    self.vel[i] = self.set.damping.apply(self.pos[i], [vb[0] + a[0] * dt2, vb[1] + a[1] * dt2], dt);
                    self.rho[i] = rnew;
                }
                FluidKind::Solid => {
                    let (p, w) = (self.pos[i], self.own_velocity(i, v));
                    self.pos[i] = [p[0] + dt * w[0], p[1] + dt * w[1]];
                    self.rho[i] = rnew.max(rho_floor);
                }
                FluidKind::Bound => {
                    self.vel[i] = [0.0; 2];
                    self.rho[i] = rnew.max(rho_floor);
                }
            }
        }
        self.previous = Some(VerletPrevious { vel: vm1, rho: rm1 });
        self.time += dt;
        self.steps += 1;
        self.last_dt = dt;
        self.exclude();
        Ok(dt)
    }

    /// The symplectic step ([`Integrator::Symplectic`]); the corrector
    /// shifts the new fluid positions and damps the new velocities there.
    fn symplectic_step(&mut self, choose: impl FnOnce(f64) -> f64) -> Result<f64, String> {
        self.interact(false, true);
        let dt_var = self.checked_dt()?;
        let dt = choose(dt_var).min(dt_var);
        // The start of the step, in buffers kept from step to step.
        let (mut r0, mut v0, mut rho0) = std::mem::take(&mut self.start);
        r0.clone_from(&self.pos);
        v0.clone_from(&self.vel);
        rho0.clone_from(&self.rho);
        let rho_floor = self.set.sph.eos.rho0;
        // Predictor to n + 1/2.
        for i in 0..self.len() {
            if !self.is_active(i) {
                continue;
            }
            self.rho[i] = rho0[i] + 0.5 * dt * self.drho[i];
            match self.kind[i] {
                FluidKind::Fluid => {
                    self.vel[i] = [v0[i][0] + 0.5 * dt * self.acc[i][0], v0[i][1] + 0.5 * dt * self.acc[i][1]];
                    self.pos[i] = [r0[i][0] + 0.5 * dt * v0[i][0], r0[i][1] + 0.5 * dt * v0[i][1]];
                }
                FluidKind::Solid => {
                    let w = self.own_velocity(i, v0[i]);
                    self.pos[i] = [r0[i][0] + 0.5 * dt * w[0], r0[i][1] + 0.5 * dt * w[1]];
                    self.rho[i] = self.rho[i].max(rho_floor);
                }
                FluidKind::Bound => self.rho[i] = self.rho[i].max(rho_floor),
            }
        }
        self.interact(true, false);
        self.add_impulse(dt);
        // Corrector.
        for i in 0..self.len() {
            if !self.is_active(i) {
                continue;
            }
            let eps = -(self.drho[i] / self.rho[i]) * dt;
            self.rho[i] = rho0[i] * (2.0 - eps) / (2.0 + eps);
            match self.kind[i] {
                FluidKind::Fluid => {
                    let v = [v0[i][0] + dt * self.acc[i][0], v0[i][1] + dt * self.acc[i][1]];
                    self.pos[i] = [r0[i][0] + 0.5 * dt * (v0[i][0] + v[0]), r0[i][1] + 0.5 * dt * (v0[i][1] + v[1])];
                    if self.set.shifting.is_some() {
                        // |v| at n + 1/2, where the sums were taken.
                        let s = self.shift_of(i, self.vel[i], dt);
                        self.pos[i] = [self.pos[i][0] + s[0], self.pos[i][1] + s[1]];
                    }
                    self.vel[i] = self.set.damping.apply(self.pos[i], v, dt);
                }
                FluidKind::Solid => {
                    let w = self.own_velocity(i, v0[i]);
                    self.pos[i] = [r0[i][0] + dt * w[0], r0[i][1] + dt * w[1]];
                    self.rho[i] = self.rho[i].max(rho_floor);
                }
                FluidKind::Bound => {
                    self.vel[i] = [0.0; 2];
                    self.rho[i] = self.rho[i].max(rho_floor);
                }
            }
        }
        self.start = (r0, v0, rho0);
        self.time += dt;
        self.steps += 1;
        self.last_dt = dt;
        self.exclude();
        Ok(dt)
    }

    /// The shift of fluid particle `i` over a step `dt` at velocity `vel`
    /// from the sums of the last interaction ([`Shifting`]; zero without
    /// shifting).
    #[inline]
    fn shift_of(&self, i: usize, vel: [f64; 2], dt: f64) -> [f64; 2] {
        match &self.set.shifting {
            Some(s) => {
                let speed = (vel[0] * vel[0] + vel[1] * vel[1]).sqrt();
                s.displacement(&self.shift[i], speed, dt, self.set.sph.kernel.h, self.set.dp)
            }
            None => [0.0; 2],
        }
    }

    /// Excludes the fluid particles that left the domain or the density
    /// limits, or hold non-finite values.
    ///
    /// Along a periodic axis nothing leaves: the fluid particles are
    /// brought back into the period first.
    fn exclude(&mut self) {
        let (mut lo, mut hi) = self.set.domain;
        let (rmin, rmax) = self.set.rho_limits;
        let periodic = self.set.periodic;
        for d in 0..2 {
            if periodic.along(d) {
                (lo[d], hi[d]) = (f64::NEG_INFINITY, f64::INFINITY);
            }
        }
        for i in 0..self.len() {
            if self.kind[i] != FluidKind::Fluid || !self.is_active(i) {
                continue;
            }
            if periodic.any() {
                self.pos[i] = periodic.wrap(self.pos[i]);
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
                self.excluded_by[w as usize] += 1;
                self.vel[i] = [0.0; 2];
            }
        }
    }

    /// Number of excluded fluid particles by reason (domain, density, non-finite).
    pub fn excluded_counts(&self) -> [usize; 3] {
        self.excluded_by
    }

    /// Kinetic energy of the active fluid particles \[J\] (per unit thickness).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.is_active(i))
            .map(|i| 0.5 * self.mass[i] * (self.vel[i][0].powi(2) + self.vel[i][1].powi(2)))
            .sum()
    }

    /// Total momentum of the active fluid particles \[kg m/s\].
    pub fn momentum(&self) -> [f64; 2] {
        (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.is_active(i))
            .fold([0.0; 2], |m, i| {
                [m[0] + self.mass[i] * self.vel[i][0], m[1] + self.mass[i] * self.vel[i][1]]
            })
    }

    /// Kernel sum at a point: calls `add(i, w_i)` for every active fluid
    /// particle with w_i = W(|x - x_i|) m_i / rho_i, and returns the sum of
    /// the w_i (1 inside the fluid, about 0.5 at its surface).
    fn kernel_sum(&self, x: [f64; 2], mut add: impl FnMut(usize, f64)) -> f64 {
        let k = &self.set.sph.kernel;
        let mut den = 0.0;
        for i in 0..self.len() {
            if self.kind[i] != FluidKind::Fluid || !self.is_active(i) {
                continue;
            }
            let pi = self.pos_from(x, i);
            let r = ((x[0] - pi[0]).powi(2) + (x[1] - pi[1]).powi(2)).sqrt();
            let w = k.w(r) * self.mass[i] / self.rho[i];
            if w > 0.0 {
                add(i, w);
                den += w;
            }
        }
        den
    }

    /// Pressure at a point: the Shepard-normalised SPH interpolation of the
    /// fluid particles' pressures (DualSPHysics' MeasureTool), NaN when no
    /// fluid particle is within 2h.
    pub fn pressure_at(&self, x: [f64; 2]) -> f64 {
        let mut num = 0.0;
        let den = self.kernel_sum(x, |i, w| num += w * self.pressure(i));
        if den > 0.0 {
            num / den
        } else {
            f64::NAN
        }
    }

    /// Velocity at a point (Shepard-normalised), NaN when no fluid is near.
    pub fn velocity_at(&self, x: [f64; 2]) -> [f64; 2] {
        let mut num = [0.0; 2];
        let den = self.kernel_sum(x, |i, w| {
            num[0] += w * self.vel[i][0];
            num[1] += w * self.vel[i][1];
        });
        if den > 0.0 {
            [num[0] / den, num[1] / den]
        } else {
            [f64::NAN; 2]
        }
    }

    /// Free-surface elevation on the vertical `x` between `z.0` and `z.1`:
    /// the highest z (in steps of dp/4) where the kernel sum of the fluid is
    /// at least 0.5; NaN when there is none.
    pub fn free_surface(&self, x: f64, z: (f64, f64)) -> f64 {
        let dz = 0.25 * self.set.dp;
        let mut top = f64::NAN;
        let mut zz = z.0;
        while zz <= z.1 {
            if self.kernel_sum([x, zz], |_, _| {}) >= 0.5 {
                top = zz;
            }
            zz += dz;
        }
        top
    }

    /// The free surface along the line from `p0` to `p2` as DualSPHysics'
    /// `<swl>` gauge finds it: the fluid fraction sum_j (m_j / rho_j) W at
    /// check points `step` apart from `p0`; the first point where it falls
    /// below `limit` after one above it, interpolated linearly between the
    /// two; `p2` (the last check point) when it never falls, `p0` when it is
    /// never above.
    pub fn surface_along(&self, p0: [f64; 2], p2: [f64; 2], step: f64, limit: f64) -> [f64; 2] {
        let len = (p2[0] - p0[0]).hypot(p2[1] - p0[1]);
        let n = (len / step).ceil().max(1.0) as usize;
        let d = [(p2[0] - p0[0]) / n as f64, (p2[1] - p0[1]) / n as f64];
        let at = |k: f64| [p0[0] + d[0] * k, p0[1] + d[1] * k];
        let mut above = None;
        for k in 0..=n {
            let f = self.kernel_sum(at(k as f64), |_, _| {});
            if f > limit {
                above = Some(f);
            } else if let (true, Some(fa)) = (f < limit, above) {
                // Between the check points k - 1 (fa > limit) and k.
                return at(k as f64 - 1.0 + (limit - fa) / (f - fa));
            }
        }
        if above.is_some() {
            at(n as f64)
        } else {
            p0
        }
    }

    /// The pressure force of the fluid on the boundary particles `walls`
    /// (DualSPHysics' `<force>` gauge): sum over b of m_b sum over the
    /// active fluid j within 2h of -m_j (p_b + p_j) / (rho_b rho_j) F(r) r_bj,
    /// with F(r) = (1/r) dW/dr; the viscous part is left out, as there
    /// \[N per metre of depth\].
    pub fn pressure_force_on(&self, walls: &[usize]) -> [f64; 2] {
        let k = &self.set.sph.kernel;
        // The active fluid and its pressures, once for every wall.
        let fluid: Vec<(usize, f64)> = (0..self.len())
            .filter(|&j| self.kind[j] == FluidKind::Fluid && self.is_active(j))
            .map(|j| (j, self.pressure(j)))
            .collect();
        let mut total = [0.0; 2];
        for &b in walls {
            let (pb, rb) = (self.pressure(b), self.rho[b]);
            let mut a = [0.0; 2];
            for &(j, pj) in &fluid {
                let xj = self.pos_from(self.pos[b], j);
                let d = [self.pos[b][0] - xj[0], self.pos[b][1] - xj[1]];
                let r2 = d[0] * d[0] + d[1] * d[1];
                if !crate::stages::sph::in_support(k, r2) {
                    continue;
                }
                let c = -self.mass[j] * (pb + pj) / (rb * self.rho[j]) * k.f(r2.sqrt());
                a[0] += c * d[0];
                a[1] += c * d[1];
            }
            total[0] += self.mass[b] * a[0];
            total[1] += self.mass[b] * a[1];
        }
        total
    }

    /// The highest z of the active fluid particles within `dist` of the
    /// vertical line x, with z in `[z0, z0 + height]`; z0 when there is none
    /// (DualSPHysics' `<maxz>` gauge).
    pub fn max_z(&self, x: f64, z0: f64, height: f64, dist: f64) -> f64 {
        (0..self.len())
            .filter(|&i| {
                self.kind[i] == FluidKind::Fluid
                    && self.is_active(i)
                    && (self.pos_from([x, 0.0], i)[0] - x).abs() <= dist
                    && (z0..=z0 + height).contains(&self.pos[i][1])
            })
            .map(|i| self.pos[i][1])
            .fold(z0, f64::max)
    }

    /// Surge front: the largest x of the active fluid particles with z in
    /// `[z.0, z.1]`, plus dp/2 (NaN when there is none).
    pub fn front(&self, z: (f64, f64)) -> f64 {
        (0..self.len())
            .filter(|&i| self.kind[i] == FluidKind::Fluid && self.is_active(i) && (z.0..=z.1).contains(&self.pos[i][1]))
            .map(|i| self.pos[i][0] + 0.5 * self.set.dp)
            .fold(f64::NAN, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stages::sph::{DensityDiffusion, Kernel, KernelKind, Tait};

    /// A stirred block of fluid (perturbed lattice, varied velocities and
    /// densities) over three layers of DBC floor and beside a column of
    /// solid dummies, with laminar + SPS viscosity.
    fn stirred_block() -> CpuFluid {
        let dp = 1e-3;
        let h = 1.5 * dp;
        let set = FluidSettings {
            sph: SphConstants {
                kernel: Kernel::new(KernelKind::Wendland, h, dp),
                eos: Tait::new(1000.0, 7.0, 20.0),
                viscosity: Viscosity::LaminarSps(1e-6),
                visco_bound_factor: 1.0,
                diffusion: DensityDiffusion::Fourtakas(0.1),
                g: 9.81,
            },
            gravity: [0.0, -9.81],
            cfl: 0.2,
            dp,
            domain: ([-0.01, -0.01], [0.04, 0.04]),
            rho_limits: (700.0, 1300.0),
            dt_min: 1e-9,
            dt_fixed: None,
            integrator: Integrator::Symplectic,
            euler_when_dt_changes: false,
            shifting: None,
            damping: DampingZones::default(),
            periodic: Periodic::NONE,
            mdbc: None,
        };
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut kind, mut pos, mut vel, mut rho) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for iz in 0..20 {
            for ix in 0..20 {
                let x = [(ix as f64 + 0.5 + 0.2 * rnd()) * dp, (iz as f64 + 0.5 + 0.2 * rnd()) * dp];
                kind.push(FluidKind::Fluid);
                pos.push(x);
                vel.push([0.3 * rnd(), 0.3 * rnd()]);
                rho.push(1000.0 + 5.0 * rnd());
            }
        }
        for iz in 1..=3 {
            for ix in -3..23 {
                kind.push(FluidKind::Bound);
                pos.push([(ix as f64 + 0.5) * dp, -(iz as f64 - 0.5) * dp]);
                vel.push([0.0; 2]);
                rho.push(1000.0);
            }
        }
        for iz in 0..20 {
            kind.push(FluidKind::Solid);
            pos.push([20.5 * dp, (iz as f64 + 0.5) * dp]);
            vel.push([0.01 * rnd(), 0.0]);
            rho.push(1000.0 + rnd());
        }
        let mass = vec![1000.0 * dp * dp; kind.len()];
        let mut f = CpuFluid::new(set, kind, pos, rho, mass);
        f.vel = vel;
        f
    }

    /// Forces of `f` at its current state from the neighbour lists (the
    /// interaction) and from a search of the cells, per particle, as bits.
    fn listed_and_searched(f: &mut CpuFluid) -> (Vec<[u64; 4]>, Vec<[u64; 4]>) {
        f.interact(true, true);
        assert!(
            (0..f.len()).any(|i| f.kind[i] == FluidKind::Fluid && f.tau[i] != [0.0; 3]),
            "the SPS stresses are exercised"
        );
        let bits = |(a, d, v): ([f64; 2], f64, f64)| [a[0].to_bits(), a[1].to_bits(), d.to_bits(), v.to_bits()];
        let listed = (0..f.len()).map(|i| bits((f.acc[i], f.drho[i], f.visc_dt[i]))).collect();
        let (tau, near) = (f.tau.clone(), std::mem::take(&mut f.near));
        let searched = (0..f.len())
            .map(|i| {
                let (a, d, v, _) = f.forces_with::<false>(i, Some(&tau));
                bits((a, d, v))
            })
            .collect();
        f.near = near;
        (listed, searched)
    }

    /// The force pass over the neighbour lists that the SPS pass keeps gives
    /// the same accelerations, density rates and viscous dt terms, bit for
    /// bit, as the pass that searches the cells.
    #[test]
    fn listed_neighbours_give_the_searched_forces_bit_for_bit() {
        let mut f = stirred_block();
        let (listed, searched) = listed_and_searched(&mut f);
        let fluid: Vec<usize> = (0..f.len()).filter(|&i| f.kind[i] == FluidKind::Fluid).collect();
        assert!(
            fluid.iter().all(|&i| f.near.of(i).is_some_and(|(js, _)| js.len() >= 8)),
            "every fluid particle has a list"
        );
        for i in 0..f.len() {
            assert_eq!(listed[i], searched[i], "particle {i} ({:?})", f.kind[i]);
        }
    }

    /// Beyond its memory budget the list holds the first particles only; the
    /// others are searched, with the same forces bit for bit.
    #[test]
    fn a_list_over_its_budget_lists_the_first_particles_only() {
        let mut f = stirred_block();
        f.near.budget = 100 * 57 * 12;
        let (listed, searched) = listed_and_searched(&mut f);
        assert_eq!(f.near.listed, 100);
        assert!((0..100).all(|i| f.near.of(i).is_some()) && (100..f.len()).all(|i| f.near.of(i).is_none()));
        assert_eq!(listed, searched);
    }

    /// A particle with more neighbours than its room gets no list (the
    /// force pass then searches the cells) but the same SPS stress.
    #[test]
    fn a_full_list_falls_back_to_the_search() {
        let mut f = stirred_block();
        f.interact(true, true);
        let i = 210; // inside the block
        let (mut js, mut fs) = (vec![0u32; 64], vec![0.0; 64]);
        let (tau, n) = f.sps_tau_of(i, &mut js, &mut fs);
        assert!(n != NearList::NONE && n > 20, "{n}");
        let (mut js, mut fs) = (vec![0u32; 8], vec![0.0; 8]);
        let (tau_short, n_short) = f.sps_tau_of(i, &mut js, &mut fs);
        assert_eq!((n_short, tau_short), (NearList::NONE, tau));
    }

    /// DualSPHysics' Verlet recurrence on a falling particle (no
    /// neighbours: a = g exactly, so dt is constant): the state one step
    /// back starts as the initial state, so step 1 gives v = v0 + 2 dt g;
    /// leapfrog steps v^{n+1} = v^{n-1} + 2 dt g; the Euler step (every
    /// `steps`-th) v^n + dt g; always z^{n+1} = z^n + dt v^n + dt^2 g / 2.
    #[test]
    fn verlet_steps_follow_dualsphysics_recurrence() {
        let dp = 1e-3;
        let g = 9.81;
        let set = FluidSettings {
            sph: SphConstants {
                kernel: Kernel::new(KernelKind::Wendland, 1.5 * dp, dp),
                eos: Tait::new(1000.0, 7.0, 20.0),
                viscosity: Viscosity::Artificial(0.01),
                visco_bound_factor: 1.0,
                diffusion: DensityDiffusion::None,
                g,
            },
            gravity: [0.0, -g],
            cfl: 0.2,
            dp,
            domain: ([0.0, 0.0], [1.0, 1.0]),
            rho_limits: (700.0, 1300.0),
            dt_min: 1e-9,
            dt_fixed: None,
            integrator: Integrator::Verlet { steps: 4 },
            euler_when_dt_changes: false,
            shifting: None,
            damping: DampingZones::default(),
            periodic: Periodic::NONE,
            mdbc: None,
        };
        let mut f = CpuFluid::new(set, vec![FluidKind::Fluid], vec![[0.5, 0.9]], vec![1000.0], vec![1e-3]);
        let dt = 0.2 * (1.5 * dp / g).sqrt().min(1.5 * dp / 20.0);
        // v in units of dt g after steps 1..8: leapfrog pairs, Euler at 4 and 8.
        let expected_v = [-2.0, -2.0, -4.0, -5.0, -6.0, -7.0, -8.0, -9.0];
        let (mut z, mut v) = (0.9, 0.0);
        for (k, ev) in expected_v.iter().enumerate() {
            let used = f.step().unwrap();
            assert!((used / dt - 1.0).abs() < 1e-12, "step {k}: dt {used} vs {dt}");
            z += dt * v - 0.5 * dt * dt * g;
            v = ev * dt * g;
            assert!(
                (f.vel[0][1] - v).abs() < 1e-12 * v.abs(),
                "step {}: v {} vs {v}",
                k + 1,
                f.vel[0][1]
            );
            assert!((f.pos[0][1] - z).abs() < 1e-14, "step {}: z {} vs {z}", k + 1, f.pos[0][1]);
            assert_eq!(f.vel[0][0], 0.0);
        }
        let prev = f.previous().expect("kept");
        assert!(
            (prev.vel[0][1] - (-8.0 * dt * g)).abs() < 1e-12,
            "v one step back {:?}",
            prev.vel[0]
        );
    }
}
