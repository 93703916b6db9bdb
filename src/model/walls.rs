//! Fixed wall (boundary) particles: the shapes drawn after a DualSPHysics-style
//! `<setmkbound>`. They sit on the same lattice as the solid, never move and
//! carry no bonds. A solid particle closer than Dp to a wall particle is pushed
//! back by the pin-ball contact of paper Eq. 26-29 in its rigid-wall limit
//! (see [`WallParticles`]); the fluid's dynamic boundary particles will be these.

/// Particles on lattice sites that carry no bonds (walls, fluid), struct of
/// arrays, in row order (z, then x).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SiteParticles {
    /// Positions `(x, z)` \[m\] (lattice site centres).
    pub pos: Vec<[f64; 2]>,
    /// Integer lattice coordinates `(i, k)` (position = ((i + 1/2) dp, (k + 1/2) dp)).
    pub cell: Vec<[i32; 2]>,
    /// Group number (mkbound or mkfluid) of each particle.
    pub mk: Vec<u32>,
}

impl SiteParticles {
    /// The particles whose group `keep` accepts, in order (the fixed walls
    /// of a case with `<motion>` walls).
    pub fn of_groups(&self, keep: impl Fn(u32) -> bool) -> Self {
        let mut out = Self::default();
        for i in (0..self.len()).filter(|&i| keep(self.mk[i])) {
            out.pos.push(self.pos[i]);
            out.cell.push(self.cell[i]);
            out.mk.push(self.mk[i]);
        }
        out
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}

/// Wall particles (`<setmkbound>`).
///
/// Contact with a wall is the pin-ball model of Eq. 26-29 with the wall taken
/// as rigid and immovable: the reduced mass `m_I m_J / (m_I + m_J)` of Eq. 27
/// becomes `m_I` (m_J -> infinity) and the reduced shear modulus of Eq. 28
/// becomes `G_I` (G_J -> infinity); both radii are Dp / 2. For a fluid they
/// are its dynamic boundary particles.
pub type WallParticles = SiteParticles;

/// The wall particles binned into square cells of size Dp whose corners lie
/// on multiples of Dp, so that every wall particle sits at the centre of its
/// cell: a solid particle within Dp of it is then in one of the 3 x 3 cells
/// around it whatever the rounding of its own cell index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallCells {
    /// Lattice index of the grid's first cell (x, z).
    pub origin: [i64; 2],
    /// Cells in x and z.
    pub n: [usize; 2],
    /// Wall particles of cell `c` are `order[start[c]..start[c + 1]]`.
    pub start: Vec<u32>,
    /// Wall particle indices sorted by cell.
    pub order: Vec<u32>,
}

impl WallCells {
    /// Bins `walls` into the grid of `n` cells from lattice index `origin`;
    /// `None` if a wall particle lies outside it.
    pub fn new(walls: &WallParticles, origin: [i64; 2], n: [usize; 2]) -> Option<Self> {
        let cells = n[0] * n[1];
        let mut cell_of = Vec::with_capacity(walls.len());
        for c in &walls.cell {
            let (x, z) = (c[0] as i64 - origin[0], c[1] as i64 - origin[1]);
            if x < 0 || z < 0 || x >= n[0] as i64 || z >= n[1] as i64 {
                return None;
            }
            cell_of.push((x as usize + z as usize * n[0]) as u32);
        }
        let (mut start, mut order) = (Vec::new(), Vec::new());
        counting_sort(&cell_of, cells, &mut start, &mut order);
        Some(Self { origin, n, start, order })
    }

    /// The grid of cells of size `dp` that covers the domain
    /// `[pointmin, pointmax]` and every wall particle (corners on multiples of
    /// `dp`), with `walls` in it.
    pub fn for_domain(walls: &WallParticles, pointmin: [f64; 2], pointmax: [f64; 2], dp: f64) -> Self {
        let mut lo = [0, 1].map(|d| (pointmin[d] / dp).floor() as i64);
        let mut hi = [0, 1].map(|d| (pointmax[d] / dp).floor() as i64);
        for c in &walls.cell {
            for d in 0..2 {
                lo[d] = lo[d].min(c[d] as i64);
                hi[d] = hi[d].max(c[d] as i64);
            }
        }
        let n = [0, 1].map(|d| (hi[d] - lo[d] + 1) as usize);
        Self::new(walls, lo, n).expect("the grid covers every wall particle")
    }

    /// Wall particles in cell (x, z) of the grid (empty outside it).
    pub fn cell(&self, x: i64, z: i64) -> &[u32] {
        if x < 0 || z < 0 || x >= self.n[0] as i64 || z >= self.n[1] as i64 {
            return &[];
        }
        let c = x as usize + z as usize * self.n[0];
        &self.order[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// Counting sort of items by cell: afterwards the items of cell c are
/// `order[start[c]..start[c + 1]]`, in increasing item order. Items whose cell
/// is `u32::MAX` are left out. Both vectors are resized (and reused) here.
pub fn counting_sort(cell_of: &[u32], cells: usize, start: &mut Vec<u32>, order: &mut Vec<u32>) {
    start.clear();
    start.resize(cells + 1, 0);
    for &c in cell_of {
        if c != u32::MAX {
            start[c as usize + 1] += 1;
        }
    }
    for c in 0..cells {
        start[c + 1] += start[c];
    }
    let mut fill = start[..cells].to_vec();
    order.clear();
    order.resize(start[cells] as usize, 0);
    for (i, &c) in cell_of.iter().enumerate() {
        if c != u32::MAX {
            order[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
    }
}

/// Everything gencase builds from a case: the solid lattice, the walls and
/// the fluid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaseParticles {
    /// The LPM solid (empty in a fluid-only case).
    pub solid: super::particles::SolidParticles,
    /// The fixed wall particles (empty without `<setmkbound>`).
    pub walls: WallParticles,
    /// The fluid particles (empty without `<setmkfluid>`).
    pub fluid: super::fluid::FluidParticles,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_hold_each_wall_once_in_its_cell() {
        let cell: Vec<[i32; 2]> = vec![[0, 0], [3, 1], [0, 0], [-2, 4], [1, 1]];
        let w = WallParticles {
            pos: cell.iter().map(|c| [c[0] as f64 + 0.5, c[1] as f64 + 0.5]).collect(),
            cell: cell.clone(),
            mk: vec![0; 5],
        };
        let g = WallCells::new(&w, [-2, 0], [6, 5]).unwrap();
        assert_eq!(g.order.len(), 5);
        assert_eq!(g.cell(2, 0), &[0, 2]);
        assert_eq!(g.cell(5, 1), &[1]);
        assert_eq!(g.cell(0, 4), &[3]);
        assert!(g.cell(1, 1).is_empty() && g.cell(-1, 0).is_empty() && g.cell(6, 0).is_empty());
        assert!(WallCells::new(&w, [-1, 0], [6, 5]).is_none());
    }
}
