//! The time loop: stages on a backend, boundary tables, dynamic relaxation,
//! outputs (snapshots, VTK, CSV), probes and health checks.

pub mod boundary;
pub mod outputs;
pub mod run;

pub use run::{run_case, BackendChoice, RunOptions, RunSummary};
