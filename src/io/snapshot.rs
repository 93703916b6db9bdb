//! Binary snapshots `data/Part_NNNN.bin`: the full solid state at an output time.

use super::binary::{Decoder, Encoder};
use crate::backend::SolidFields;
use crate::case::CaseError;
use std::path::Path;

/// Magic bytes of a snapshot.
pub const MAGIC: &[u8; 8] = b"LPMSPHSN";
/// Snapshot format version.
pub const VERSION: u32 = 1;

/// A snapshot read back from disk.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Output number.
    pub index: u32,
    /// Simulated time \[s\].
    pub time: f64,
    /// Step number.
    pub step: u64,
    /// Precision the run used (`f32`/`f64`).
    pub precision: String,
    /// Fields.
    pub fields: SolidFields,
}

/// Encodes a snapshot.
pub fn encode(s: &Snapshot) -> Vec<u8> {
    let mut e = Encoder::default();
    e.bytes(MAGIC);
    e.u32(VERSION);
    e.u32(s.index);
    e.f64(s.time);
    e.u64(s.step);
    e.str(&s.precision);
    e.u64(s.fields.u.len() as u64);
    e.pod(&s.fields.u);
    e.pod(&s.fields.v);
    e.pod(&s.fields.stress);
    e.pod(&s.fields.intact);
    e.bytes(b"END.");
    e.buf
}

/// Decodes a snapshot.
pub fn decode(data: &[u8], file: &str) -> Result<Snapshot, CaseError> {
    let mut d = Decoder::new(data, file);
    d.header(MAGIC, VERSION, "snapshot", "", "")?;
    let index = d.u32("index")?;
    let time = d.f64("time")?;
    let step = d.u64("step")?;
    let precision = d.str("precision")?;
    let n = d.u64("particle count")? as usize;
    let fields = SolidFields {
        u: d.pod(n, "displacements")?,
        v: d.pod(n, "velocities")?,
        stress: d.pod(n, "stresses")?,
        intact: d.pod(n, "intact masks")?,
    };
    if d.take(4, "end marker")? != b"END." {
        return Err(d.error("missing end marker: the snapshot is corrupt".into()));
    }
    d.finish()?;
    Ok(Snapshot {
        index,
        time,
        step,
        precision,
        fields,
    })
}

/// Reads a snapshot file.
pub fn read(path: &Path) -> Result<Snapshot, CaseError> {
    let file = path.display().to_string();
    let data = std::fs::read(path).map_err(|e| CaseError::file(&file, format!("cannot read snapshot: {e}")))?;
    decode(&data, &file)
}

/// Lists the snapshots of a run directory in output order.
pub fn list(run_dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(run_dir.join("data"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "bin") && p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("Part_")))
        .collect();
    // Numeric order (Part_10000 after Part_9999).
    let num = |p: &std::path::PathBuf| {
        p.file_stem()
            .and_then(|s| s.to_string_lossy().trim_start_matches("Part_").parse::<u64>().ok())
            .unwrap_or(u64::MAX)
    };
    v.sort_by_key(num);
    v
}
