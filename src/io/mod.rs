//! Files: the particle file written by `gencase`, binary snapshots, VTK
//! (.vtu + .pvd), CSV and restart files. Formats are documented in
//! `docs/file-formats.md`.

pub mod binary;
pub mod particle_file;
pub mod restart;
pub mod run_log;
pub mod snapshot;
pub mod vtk;

use std::path::Path;

/// Writes `bytes` to `path` atomically: a temporary file renamed into place,
/// so a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = tmp_path(path);
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}

/// `name.ext.tmp` beside `path`: where an atomic write puts the new file first.
fn tmp_path(path: &Path) -> std::path::PathBuf {
    path.with_extension(format!(
        "{}.tmp",
        path.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_default()
    ))
}

/// [`write_atomic`] that also flushes the new file to the disk before it
/// replaces the old one, so that a machine that goes down right after keeps
/// either the old file or the new one whole (for the restart file, which a
/// crashed batch job needs most).
pub fn write_atomic_synced(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let tmp = tmp_path(path);
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path)
}

/// 64-bit FNV-1a hash of `bytes` (offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3): the checksum that ends a restart file.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
