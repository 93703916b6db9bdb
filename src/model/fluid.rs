//! Fluid particles as gencase places them: the sites of the shapes drawn
//! after a DualSPHysics-style `<setmkfluid>`, on the lattice of spacing Dp.
//! Their density, pressure and velocity live in the fluid backend.

/// Fluid particles, struct of arrays, in row order (z, then x).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FluidParticles {
    /// Initial positions `(x, z)` \[m\] (lattice site centres).
    pub pos: Vec<[f64; 2]>,
    /// Integer lattice coordinates `(i, k)`.
    pub cell: Vec<[i32; 2]>,
    /// Group number (mkfluid) of each particle.
    pub mk: Vec<u32>,
}

impl FluidParticles {
    /// Number of fluid particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    /// True when the case has no fluid.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
