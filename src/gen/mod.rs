//! Case -> particles: the lattice fill of the geometry commands (solid and
//! wall sites), the bonds,
//! the initial cracks (RB/RP) and the particle selections of boundary
//! conditions and probes.

pub mod crack;
pub mod fill;
pub mod selection;
pub mod summary;

pub use crack::{apply_cracks, snapped_crack, SnappedCrack};
pub use fill::{build_case_particles, build_particles, fill_lattice, Site, SiteKind};
pub use selection::select;
