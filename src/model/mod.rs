//! Physical model data: precision, materials and their LPM constants, the
//! lattice and the particle set.

pub mod lattice;
pub mod material;
pub mod particles;
pub mod real;
