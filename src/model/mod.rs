//! Physical model data: precision, materials and their LPM constants, the
//! lattice, the solid particle set, the fixed wall particles and the fluid
//! particles.

pub mod fluid;
pub mod lattice;
pub mod material;
pub mod particles;
pub mod real;
pub mod walls;
