//! Physical model data: precision, materials and their LPM constants, the
//! lattice, the solid particle set and the fixed wall particles.

pub mod lattice;
pub mod material;
pub mod particles;
pub mod real;
pub mod walls;
