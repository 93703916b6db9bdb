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

/// `println!` that ignores a closed standard output (`gencase ... | head`
/// must not panic with a broken pipe).
#[macro_export]
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}
