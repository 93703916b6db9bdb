//! Restart files `Restart.bin`: the whole state of a run right after its
//! latest output, rewritten (atomically) at every output, from which
//! `lpmsph-solver --restart` continues the run. On the CPU the continued run
//! is the run that was never interrupted, bit for bit: the file holds the
//! solid's displacement with its rounding compensation, velocity,
//! acceleration and bond masks, the fluid's positions, velocities and
//! densities (the symplectic step starts from them alone; a Verlet run also
//! keeps the velocities and densities one step back), the counters and
//! schedules of the time loop, and the length of every CSV at that instant
//! (rows written after it are cut off on restart). Layout: docs/file-formats.md.

use super::binary::{Decoder, Encoder};
use crate::backend::cpu_fluid::{Exclusion, VerletPrevious};
use crate::backend::fluid::FluidState;
use crate::backend::SolidCheckpoint;
use crate::case::CaseError;
use std::path::Path;

/// Magic bytes of a restart file.
pub const MAGIC: &[u8; 8] = b"LPMSPHRS";
/// Restart format version (2: ends with a checksum; 3: the fluid's Verlet
/// state one step back).
pub const VERSION: u32 = 4;
/// Name of the restart file in a run's output directory.
pub const FILE_NAME: &str = "Restart.bin";

/// The solid's time loop at the checkpoint.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolidLoop {
    /// Solid step number.
    pub step: u64,
    /// Solid time step \[s\].
    pub dt: f64,
    /// Precision of the solid (`f32`/`f64`).
    pub precision: String,
    /// Time of the next output \[s\].
    pub next_out: f64,
    /// Time of the next probe row \[s\].
    pub next_probe: f64,
    /// Something did work on the body since the last output.
    pub driven: bool,
    /// The loads of the last force stage are non-zero.
    pub loaded: bool,
    /// Failed particles so far.
    pub failures_total: u64,
    /// Failed particles at the last output.
    pub failures_at_output: u64,
    /// First failure (time, step, particle).
    pub first_failure: Option<(f64, u64, u64)>,
    /// Energy and time at the start of the current quiet stretch.
    pub energy_reference: Option<(f64, f64)>,
    /// Largest energy seen \[J\].
    pub energy_max: f64,
    /// Dynamic relaxation: last residual, best residual, checks since it improved.
    pub residual: f64,
    /// Best residual so far.
    pub best_residual: f64,
    /// Checks since the residual last improved.
    pub stale_checks: u32,
    /// Displacement norms of the last checks.
    pub mu2_history: Vec<f64>,
    /// The solid backend's state.
    pub state: SolidCheckpoint,
}

/// The fluid's time loop at the checkpoint.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FluidLoop {
    /// Particles (fluid, walls, solid dummies).
    pub state: FluidState,
    /// Fluid time \[s\], steps, last dt \[s\].
    pub counters: (f64, u64, f64),
    /// Time of the next fluid output (fluid-only runs) \[s\].
    pub next_out: f64,
    /// Time of the next gauge row \[s\].
    pub next_gauge: f64,
    /// Entries of `PartFluid.pvd`.
    pub pvd: Vec<(f64, String)>,
    /// Coupled runs: solid step of the next synchronisation, synchronisations
    /// so far, most solid steps per synchronisation.
    pub coupling: [u64; 3],
    /// Coupled runs: time of the next `Fsi.csv` row \[s\].
    pub next_row: f64,
    /// Coupled runs: hydrodynamic force on each solid particle over the last
    /// interval \[N\] (the next `Fsi.csv` row reports it).
    pub forces: Vec<[f64; 2]>,
    /// Floating bodies: each one's centre, velocity, angle, angular
    /// velocity, force and torque (`solver::floating::Body::state`).
    pub bodies: Vec<[f64; 9]>,
}

/// A run's state at one output.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Restart {
    /// Case name.
    pub case: String,
    /// Simulated time \[s\].
    pub time: f64,
    /// Wall time of the run so far, every earlier segment included \[s\].
    pub wall: f64,
    /// CPU time (all threads) of the run so far, every earlier segment
    /// included \[s\] (NaN where the platform does not report it).
    pub cpu: f64,
    /// Solid snapshots written (`Part_NNNN`).
    pub outputs: u32,
    /// Entries of `Part.pvd`.
    pub pvd: Vec<(f64, String)>,
    /// Each CSV of the run with its length in bytes at the checkpoint.
    pub files: Vec<(String, u64)>,
    /// The solid's loop (solid and coupled runs).
    pub solid: Option<SolidLoop>,
    /// The fluid's loop (fluid and coupled runs).
    pub fluid: Option<FluidLoop>,
}

fn put_opt(e: &mut Encoder, x: Option<(f64, f64)>) {
    match x {
        Some((a, b)) => {
            e.u32(1);
            e.f64(a);
            e.f64(b);
        }
        None => e.u32(0),
    }
}

fn get_flag(d: &mut Decoder, what: &str) -> Result<bool, CaseError> {
    match d.u32(what)? {
        0 => Ok(false),
        1 => Ok(true),
        x => Err(d.error(format!("{what}: flag {x}, expected 0 or 1"))),
    }
}

fn get_opt(d: &mut Decoder, what: &str) -> Result<Option<(f64, f64)>, CaseError> {
    Ok(if get_flag(d, what)? {
        Some((d.f64(what)?, d.f64(what)?))
    } else {
        None
    })
}

fn put_pvd(e: &mut Encoder, pvd: &[(f64, String)]) {
    e.u64(pvd.len() as u64);
    for (t, f) in pvd {
        e.f64(*t);
        e.str(f);
    }
}

fn get_pvd(d: &mut Decoder, what: &str) -> Result<Vec<(f64, String)>, CaseError> {
    let n = d.u64(what)?;
    (0..n).map(|_| Ok((d.f64(what)?, d.str(what)?))).collect()
}

/// Encodes a restart file.
pub fn encode(r: &Restart) -> Vec<u8> {
    let mut e = Encoder::default();
    e.bytes(MAGIC);
    e.u32(VERSION);
    e.str(&r.case);
    e.f64(r.time);
    e.f64(r.wall);
    e.f64(r.cpu);
    e.u32(r.outputs);
    put_pvd(&mut e, &r.pvd);
    e.u64(r.files.len() as u64);
    for (name, len) in &r.files {
        e.str(name);
        e.u64(*len);
    }
    match &r.solid {
        None => e.u32(0),
        Some(s) => {
            e.u32(1);
            e.u64(s.step);
            e.f64(s.dt);
            e.str(&s.precision);
            e.f64(s.next_out);
            e.f64(s.next_probe);
            e.u32(s.driven as u32);
            e.u32(s.loaded as u32);
            e.u64(s.failures_total);
            e.u64(s.failures_at_output);
            match s.first_failure {
                Some((t, st, i)) => {
                    e.u32(1);
                    e.f64(t);
                    e.u64(st);
                    e.u64(i);
                }
                None => e.u32(0),
            }
            put_opt(&mut e, s.energy_reference);
            e.f64(s.energy_max);
            e.f64(s.residual);
            e.f64(s.best_residual);
            e.u32(s.stale_checks);
            e.u64(s.mu2_history.len() as u64);
            e.pod(&s.mu2_history);
            let c = &s.state;
            e.u64(c.u.len() as u64);
            e.pod(&c.u);
            e.pod(&c.u_comp);
            e.pod(&c.v);
            e.pod(&c.acc);
            e.pod(&c.intact);
            put_opt(&mut e, c.adaptive_damping.map(|d| (d, 0.0)));
        }
    }
    match &r.fluid {
        None => e.u32(0),
        Some(f) => {
            e.u32(1);
            let st = &f.state;
            e.u64(st.pos.len() as u64);
            e.pod(&st.pos);
            e.pod(&st.vel);
            e.pod(&st.rho);
            for x in &st.excluded {
                match x {
                    None => {
                        e.u32(0);
                        e.f64(0.0);
                    }
                    Some((why, t)) => {
                        e.u32(*why as u32 + 1);
                        e.f64(*t);
                    }
                }
            }
            e.f64(f.counters.0);
            e.u64(f.counters.1);
            e.f64(f.counters.2);
            e.f64(f.next_out);
            e.f64(f.next_gauge);
            put_pvd(&mut e, &f.pvd);
            e.pod(&f.coupling);
            e.f64(f.next_row);
            e.u64(f.forces.len() as u64);
            e.pod(&f.forces);
            match &st.previous {
                None => e.u32(0),
                Some(p) => {
                    e.u32(1);
                    e.pod(&p.vel);
                    e.pod(&p.rho);
                }
            }
            e.u64(f.bodies.len() as u64);
            e.pod(&f.bodies);
        }
    }
    e.bytes(b"END.");
    let sum = super::fnv1a64(&e.buf);
    e.u64(sum);
    e.buf
}

/// Decodes a restart file (`file` names it in errors).
pub fn decode(data: &[u8], file: &str) -> Result<Restart, CaseError> {
    let mut d = Decoder::new(data, file);
    d.header(
        MAGIC,
        VERSION,
        "restart file",
        "",
        ": it was written by another build of lpmsph-solver; continue it with that build, or rerun from the start",
    )?;
    // The checksum (FNV-1a of every byte before it) is checked before any
    // field is read: a damaged or cut file is refused as a whole rather than
    // continued from wrong numbers.
    let body = data
        .len()
        .checked_sub(8)
        .filter(|&n| n >= d.position())
        .ok_or_else(|| d.error("truncated file: no checksum".into()))?;
    let stored = u64::from_le_bytes(data[body..].try_into().expect("8 bytes"));
    let computed = super::fnv1a64(&data[..body]);
    if stored != computed {
        return Err(d.error(format!(
            "checksum mismatch (stored {stored:016x}, computed {computed:016x}): the restart file is truncated or damaged; continue from a copy of it, or rerun from the start"
        )));
    }
    let mut d = Decoder::new(&data[..body], file);
    d.header(MAGIC, VERSION, "restart file", "", "")?;
    let case = d.str("case name")?;
    let time = d.f64("time")?;
    let wall = d.f64("wall time")?;
    let cpu = d.f64("CPU time")?;
    let outputs = d.u32("output count")?;
    let pvd = get_pvd(&mut d, "Part.pvd entries")?;
    let nfiles = d.u64("file count")?;
    let files = (0..nfiles)
        .map(|_| Ok((d.str("file name")?, d.u64("file length")?)))
        .collect::<Result<Vec<_>, CaseError>>()?;
    let solid = if get_flag(&mut d, "solid section")? {
        let step = d.u64("step")?;
        let dt = d.f64("dt")?;
        let precision = d.str("precision")?;
        let next_out = d.f64("next output")?;
        let next_probe = d.f64("next probe")?;
        let driven = get_flag(&mut d, "driven")?;
        let loaded = get_flag(&mut d, "loaded")?;
        let failures_total = d.u64("failures")?;
        let failures_at_output = d.u64("failures at output")?;
        let first_failure = if get_flag(&mut d, "first failure")? {
            Some((d.f64("first failure")?, d.u64("first failure")?, d.u64("first failure")?))
        } else {
            None
        };
        let energy_reference = get_opt(&mut d, "energy reference")?;
        let energy_max = d.f64("largest energy")?;
        let residual = d.f64("residual")?;
        let best_residual = d.f64("best residual")?;
        let stale_checks = d.u32("stale checks")?;
        let nm = d.u64("displacement norms")? as usize;
        let mu2_history = d.pod(nm, "displacement norms")?;
        let n = d.u64("particle count")? as usize;
        let state = SolidCheckpoint {
            u: d.pod(n, "displacements")?,
            u_comp: d.pod(n, "displacement compensations")?,
            v: d.pod(n, "velocities")?,
            acc: d.pod(n, "accelerations")?,
            intact: d.pod(n, "intact masks")?,
            adaptive_damping: get_opt(&mut d, "damping")?.map(|x| x.0),
        };
        Some(SolidLoop {
            step,
            dt,
            precision,
            next_out,
            next_probe,
            driven,
            loaded,
            failures_total,
            failures_at_output,
            first_failure,
            energy_reference,
            energy_max,
            residual,
            best_residual,
            stale_checks,
            mu2_history,
            state,
        })
    } else {
        None
    };
    let fluid = if get_flag(&mut d, "fluid section")? {
        let n = d.u64("fluid particle count")? as usize;
        let pos = d.pod(n, "fluid positions")?;
        let vel = d.pod(n, "fluid velocities")?;
        let rho = d.pod(n, "fluid densities")?;
        let excluded = (0..n)
            .map(|_| {
                let code = d.u32("exclusion")?;
                let t = d.f64("exclusion time")?;
                Ok(match code {
                    0 => None,
                    1 => Some((Exclusion::OutOfDomain, t)),
                    2 => Some((Exclusion::Density, t)),
                    3 => Some((Exclusion::NonFinite, t)),
                    x => return Err(d.error(format!("exclusion code {x}, expected 0 to 3"))),
                })
            })
            .collect::<Result<Vec<_>, CaseError>>()?;
        let counters = (d.f64("fluid time")?, d.u64("fluid steps")?, d.f64("fluid dt")?);
        let next_out = d.f64("next fluid output")?;
        let next_gauge = d.f64("next gauge")?;
        let pvd = get_pvd(&mut d, "PartFluid.pvd entries")?;
        let c: Vec<u64> = d.pod(3, "coupling counters")?;
        let next_row = d.f64("next Fsi.csv row")?;
        let nfo = d.u64("hydrodynamic force count")? as usize;
        let forces = d.pod(nfo, "hydrodynamic forces")?;
        let previous = if get_flag(&mut d, "Verlet section")? {
            Some(VerletPrevious {
                vel: d.pod(n, "Verlet velocities one step back")?,
                rho: d.pod(n, "Verlet densities one step back")?,
            })
        } else {
            None
        };
        let nb = d.u64("floating body count")? as usize;
        let bodies = d.pod(nb, "floating bodies")?;
        Some(FluidLoop {
            state: FluidState {
                pos,
                vel,
                rho,
                excluded,
                previous,
            },
            counters,
            next_out,
            next_gauge,
            pvd,
            coupling: [c[0], c[1], c[2]],
            next_row,
            forces,
            bodies,
        })
    } else {
        None
    };
    if d.take(4, "end marker")? != b"END." {
        return Err(d.error("missing end marker: the restart file is corrupt".into()));
    }
    d.finish()?;
    Ok(Restart {
        case,
        time,
        wall,
        cpu,
        outputs,
        pvd,
        files,
        solid,
        fluid,
    })
}

impl Restart {
    /// The solid's loop, or an error naming the restart file of `dir`.
    pub fn solid_loop(&self, dir: &Path) -> Result<&SolidLoop, String> {
        self.solid.as_ref().ok_or_else(|| missing(dir, "solid"))
    }
    /// The fluid's loop, or an error naming the restart file of `dir`.
    pub fn fluid_loop(&self, dir: &Path) -> Result<&FluidLoop, String> {
        self.fluid.as_ref().ok_or_else(|| missing(dir, "fluid"))
    }
}

fn missing(dir: &Path, what: &str) -> String {
    format!(
        "{}: the restart file holds no {what}, the case has one",
        dir.join(FILE_NAME).display()
    )
}

/// The lines of `Run.summary` for a run continued from `r` at step `step`
/// (solid or fluid steps) that ran `wall` and `cpu` seconds itself:
/// `restarted_from` and the totals of every segment.
pub fn summary_lines(r: &Restart, step: u64, wall: f64, cpu: Option<f64>) -> String {
    format!(
        "restarted_from t {:e} step {step} (wall_s, cpu_s and the rates are this segment's; {:.3} s before it)\nwall_total_s {:.3}\ncpu_total_s {:.3}\n",
        r.time,
        r.wall,
        r.wall + wall,
        cpu.map(|c| r.cpu + c).unwrap_or(f64::NAN)
    )
}

/// Reads `dir/Restart.bin`.
pub fn read(dir: &Path) -> Result<Restart, String> {
    let path = dir.join(FILE_NAME);
    let data = std::fs::read(&path).map_err(|e| {
        format!(
            "{}: cannot read the restart file ({e}): --restart continues a run from the Restart.bin that every output of an earlier run in this output directory writes",
            path.display()
        )
    })?;
    decode(&data, &path.display().to_string()).map_err(|e| e.to_string())
}

/// Writes `dir/Restart.bin` atomically, flushed to the disk.
pub fn write(dir: &Path, r: &Restart) -> Result<(), String> {
    let path = dir.join(FILE_NAME);
    super::write_atomic_synced(&path, &encode(r)).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restart_round_trips_and_rejects_truncation() {
        let r = Restart {
            case: "c".into(),
            time: 1.5e-3,
            wall: 2.0,
            cpu: 3.5,
            outputs: 3,
            pvd: vec![(0.0, "vtk/Part_0000.vtu".into())],
            files: vec![("Run.csv".into(), 120)],
            solid: Some(SolidLoop {
                step: 7,
                dt: 1e-6,
                precision: "f32".into(),
                first_failure: Some((1e-3, 5, 9)),
                energy_reference: Some((1.0, 0.5)),
                mu2_history: vec![1.0, 2.0],
                state: SolidCheckpoint {
                    u: vec![[1.0, 2.0]],
                    u_comp: vec![[0.0, 1e-9]],
                    v: vec![[3.0, 4.0]],
                    acc: vec![[5.0, 6.0]],
                    intact: vec![0xff],
                    adaptive_damping: Some(3.0),
                },
                ..Default::default()
            }),
            fluid: Some(FluidLoop {
                state: FluidState {
                    pos: vec![[0.1, 0.2], [0.3, 0.4]],
                    vel: vec![[0.0; 2]; 2],
                    rho: vec![1000.0, 1001.0],
                    excluded: vec![None, Some((Exclusion::Density, 0.25))],
                    previous: Some(VerletPrevious {
                        vel: vec![[0.5, -0.5], [0.0; 2]],
                        rho: vec![999.0, 1002.0],
                    }),
                },
                counters: (1.5e-3, 40, 3e-5),
                pvd: vec![(0.0, "vtk/PartFluid_0000.vtu".into())],
                coupling: [7, 2, 4],
                forces: vec![[1.0, -2.0]],
                bodies: vec![[0.4, 0.3, 0.01, -0.02, 0.05, 0.1, 2.0, 98.1, -0.5]],
                ..Default::default()
            }),
        };
        let b = encode(&r);
        assert_eq!(decode(&b, "r").unwrap(), r);
        let e = decode(&b[..b.len() - 9], "Restart.bin").unwrap_err().to_string();
        assert!(e.contains("Restart.bin") && e.contains("truncated"), "{e}");
        // One flipped bit anywhere after the header is caught by the checksum.
        for k in [12, b.len() / 2, b.len() - 9, b.len() - 1] {
            let mut c = b.clone();
            c[k] ^= 0x10;
            let e = decode(&c, "Restart.bin").unwrap_err().to_string();
            assert!(e.contains("checksum mismatch") && e.contains("damaged"), "byte {k}: {e}");
        }
        // A file of the previous version is refused by its version, with the way out.
        let mut old = b.clone();
        old[8..12].copy_from_slice(&1u32.to_le_bytes());
        let e = decode(&old, "Restart.bin").unwrap_err().to_string();
        assert!(
            e.contains(&format!("version 1, this build reads version {VERSION}")) && e.contains("rerun from the start"),
            "{e}"
        );
    }
}
