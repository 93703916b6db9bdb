//! The case: a DualSPHysics-style XML file read into a validated [`Case`]
//! (see `docs/case-format.md`).

pub mod error;
pub mod expr;
pub mod fluid;
pub mod model;
pub mod motion;
pub mod parse;
pub mod references;
pub mod xml;

pub use error::CaseError;
pub use model::*;
pub use parse::{parse_case, parse_case_tree, read_case, DP_OVERRIDE};
pub use references::{Norm, Quantity, Reference, Statistic, Target};
