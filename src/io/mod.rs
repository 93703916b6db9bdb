//! Files: the particle file written by `gencase`, binary snapshots, VTK
//! (.vtu + .pvd), CSV and restart files. Formats are documented in
//! `docs/file-formats.md`.

pub mod binary;
pub mod particle_file;
pub mod restart;
pub mod snapshot;
pub mod vtk;

use std::path::Path;

/// Writes `bytes` to `path` atomically: a temporary file renamed into place,
/// so a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default()
    ));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}
