//! Post-processing of lpmsph runs: shared loading of a run directory and the
//! small helpers the binaries use (`lpmsph-sif`, `lpmsph-probe`, `lpmsph-vtk`),
//! and the measurements of `lpmsph-study` ([`study`]).
#![warn(missing_docs)]

pub mod study;

use lpmsph::case::Case;
use lpmsph::io::snapshot;
use lpmsph::model::particles::SolidParticles;
use std::path::{Path, PathBuf};

/// A run read back from disk.
pub struct Run {
    /// The resolved case.
    pub case: Case,
    /// The particles.
    pub particles: SolidParticles,
    /// Snapshot files in output order.
    pub snapshots: Vec<PathBuf>,
}

/// Loads the case and particles of `case_dir` and lists the snapshots of `run_dir`.
pub fn load_run(run_dir: &Path, case_dir: &Path) -> Result<Run, String> {
    let case = lpmsph::case::read_case(&case_dir.join("case.xml"), &[]).map_err(|e| e.to_string())?;
    let particles = lpmsph::io::particle_file::read(&case_dir.join("particles.lpm"))
        .map_err(|e| e.to_string())?
        .solid;
    let snapshots = snapshot::list(run_dir);
    if snapshots.is_empty() {
        return Err(format!(
            "{}: no snapshots (data/Part_*.bin): has lpmsph-solver run here?",
            run_dir.display()
        ));
    }
    Ok(Run {
        case,
        particles,
        snapshots,
    })
}

/// Reads a snapshot and checks it matches the particle set.
pub fn read_snapshot(run: &Run, path: &Path) -> Result<snapshot::Snapshot, String> {
    let s = snapshot::read(path).map_err(|e| e.to_string())?;
    if s.fields.u.len() != run.particles.len() {
        return Err(format!(
            "{}: {} particles, the case has {}: snapshot from another run",
            path.display(),
            s.fields.u.len(),
            run.particles.len()
        ));
    }
    Ok(s)
}

/// Parses "x,z" (metres) into a point; NaN and infinite coordinates are rejected.
pub fn parse_point(s: &str) -> Result<[f64; 2], String> {
    let v: Vec<&str> = s.split(',').collect();
    let num = |t: &str| match t.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("--point {s}: '{t}' is not a finite number (expected X,Z in metres)")),
        Err(_) => Err(format!("--point {s}: '{t}' is not a number (expected X,Z in metres)")),
    };
    match v.as_slice() {
        [x, z] => Ok([num(x)?, num(z)?]),
        _ => Err(format!("--point {s}: expected X,Z in metres")),
    }
}

/// Ends a post-processing binary: exit code 0, or the error as one line
/// `TOOL: error: ...` on stderr and exit code 1.
pub fn finish(tool: &str, result: Result<(), String>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{tool}: error: {}", e.replace('\n', " "));
            std::process::ExitCode::FAILURE
        }
    }
}

/// Writes a text file, the error naming the path.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The crack fronts of a run's case; an error naming the case file when the
/// case has no `<crack>` (`why` says what the tool needed them for).
pub fn crack_fronts_of(run: &Run, case_dir: &Path, why: &str) -> Result<Vec<lpmsph::fracture::CrackFront>, String> {
    let fronts = lpmsph::fracture::crack_fronts(&run.case, &run.particles);
    if fronts.is_empty() {
        return Err(format!("{}: the case has no <crack>: {why}", case_dir.join("case.xml").display()));
    }
    Ok(fronts)
}
