//! lpmsph: weakly-compressible SPH coupled with the Lattice Particle Method for
//! fluid-structure interaction with brittle fracture.
//!
//! Data flow: [`case`] (XML) -> [`gen`] (particles, bonds, cracks) ->
//! [`io::particle_file`] -> [`solver`] running [`stages`] on a [`backend`] ->
//! snapshots, VTK and CSV in [`io`] -> post-processing ([`fracture`] and the
//! `postprocess` crate).
#![warn(missing_docs)]

pub mod backend;
pub mod case;
pub mod fracture;
pub mod gen;
pub mod io;
pub mod model;
pub mod solver;
pub mod stages;
