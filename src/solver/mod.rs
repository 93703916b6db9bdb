//! The time loop: stages on a backend, boundary tables, dynamic relaxation,
//! outputs (snapshots, VTK, CSV), probes and health checks; the fluid-only
//! loop in [`fluid_run`].

pub mod boundary;
pub mod coupling;
pub mod floating;
pub mod fluid_run;
pub mod outputs;
pub mod run;
pub mod stop;

pub use run::{run_case, BackendChoice, RunOptions, RunSummary};
pub use stop::{StopPolicy, EXIT_STOPPED};
