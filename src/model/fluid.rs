//! Fluid particles as gencase places them: the sites of the shapes drawn
//! after a DualSPHysics-style `<setmkfluid>`, on the lattice of spacing Dp.
//! Their density, pressure and velocity live in the fluid backend.

/// Fluid particles (`<setmkfluid>`): initial positions, lattice cells and
/// mkfluid groups.
pub type FluidParticles = super::walls::SiteParticles;
