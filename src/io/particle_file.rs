//! The particle file `particles.lpm` written by `gencase`: the solid lattice,
//! groups, materials and bonds, then the wall and the fluid particles (see
//! `docs/file-formats.md`).

use super::binary::{Decoder, Encoder};
use crate::case::CaseError;
use crate::model::lattice::SLOTS;
use crate::model::particles::SolidParticles;
use crate::model::walls::{CaseParticles, SiteParticles};
use std::path::Path;

/// Magic bytes at the start of a particle file.
pub const MAGIC: &[u8; 8] = b"LPMSPHPF";
/// Format version this build writes and reads.
pub const VERSION: u32 = 3;

/// Encodes the particles of a case.
pub fn encode(all: &CaseParticles) -> Vec<u8> {
    let p = &all.solid;
    let w = &all.walls;
    let mut e = Encoder::default();
    e.bytes(MAGIC);
    e.u32(VERSION);
    e.u32(2); // dimension
    e.u32(SLOTS as u32);
    e.u64(p.len() as u64);
    e.f64(p.dp);
    e.pod(&p.pos);
    e.pod(&p.cell);
    e.pod(&p.mk);
    e.pod(&p.material);
    e.pod(&p.nbr);
    e.pod(&p.intact);
    e.pod(&p.initial);
    for (marker, sites) in [(b"WALL", w), (b"FLUI", &all.fluid)] {
        e.bytes(marker);
        e.u64(sites.len() as u64);
        e.pod(&sites.pos);
        e.pod(&sites.cell);
        e.pod(&sites.mk);
    }
    e.bytes(b"END.");
    e.buf
}

/// Decodes the particles of a case; errors name the file and what is wrong.
pub fn decode(data: &[u8], file: &str) -> Result<CaseParticles, CaseError> {
    let mut d = Decoder::new(data, file);
    d.header(
        MAGIC,
        VERSION,
        "particle file",
        "; expected a .lpm file written by gencase",
        ": rerun gencase",
    )?;
    let dim = d.u32("dimension")?;
    let slots = d.u32("slots")?;
    if dim != 2 || slots as usize != SLOTS {
        return Err(d.error(format!(
            "dimension {dim} with {slots} bond slots: this build reads 2D files with {SLOTS} slots"
        )));
    }
    let n = d.u64("particle count")? as usize;
    let dp = d.f64("dp")?;
    if !(dp > 0.0 && dp.is_finite()) {
        return Err(d.error(format!("dp = {dp} in the header is not a positive number")));
    }
    let p = SolidParticles {
        dp,
        pos: d.pod(n, "positions")?,
        cell: d.pod(n, "cells")?,
        mk: d.pod(n, "mk")?,
        material: d.pod(n, "materials")?,
        nbr: d.pod(n, "neighbours")?,
        intact: d.pod(n, "intact masks")?,
        initial: d.pod(n, "initial masks")?,
    };
    let walls = sites(&mut d, b"WALL", "wall")?;
    let fluid = sites(&mut d, b"FLUI", "fluid")?;
    if d.take(4, "end marker")? != b"END." {
        return Err(d.error("missing end marker: the file is corrupt".into()));
    }
    d.finish()?;
    for (i, nb) in p.nbr.iter().enumerate() {
        if nb.iter().any(|&j| j != u32::MAX && j as usize >= n) {
            return Err(d.error(format!("particle {i} refers to a neighbour outside 0..{n}: the file is corrupt")));
        }
    }
    Ok(CaseParticles { solid: p, walls, fluid })
}

/// Reads a section of site particles (walls, fluid) after its marker.
fn sites(d: &mut Decoder, marker: &[u8; 4], what: &str) -> Result<SiteParticles, CaseError> {
    if d.take(4, &format!("{what} section marker"))? != marker {
        return Err(d.error(format!("missing {what} section marker: the file is corrupt")));
    }
    let n = d.u64(&format!("{what} particle count"))? as usize;
    Ok(SiteParticles {
        pos: d.pod(n, &format!("{what} positions"))?,
        cell: d.pod(n, &format!("{what} cells"))?,
        mk: d.pod(n, &format!("{what} mk"))?,
    })
}

/// Writes a particle file atomically.
pub fn write(path: &Path, p: &CaseParticles) -> std::io::Result<()> {
    super::write_atomic(path, &encode(p))
}

/// Reads a particle file.
pub fn read(path: &Path) -> Result<CaseParticles, CaseError> {
    let file = path.display().to_string();
    let data = std::fs::read(path).map_err(|e| CaseError::file(&file, format!("cannot read particle file: {e}")))?;
    decode(&data, &file)
}
