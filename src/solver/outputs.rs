//! Writers of a run directory: `data/Part_NNNN.bin`, `vtk/Part_NNNN.vtu`,
//! `Part.pvd`, `Run.csv` and `Probe_<name>.csv`; each starts a fresh run or
//! continues the one of a restart file.

use crate::backend::{Energies, SolidFields};
use crate::case::Face;
use crate::io::snapshot::{self, Snapshot};
use crate::io::vtk::{self, Field};
use crate::model::particles::{damage_of, SolidParticles};
use crate::stages::bond::principal_stresses;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// How far a run is and how long it has left, for the output log lines
/// (as DualSPHysics prints at every part): the fraction of TimeMax
/// simulated and the wall time left at this invocation's rate so far.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// When this invocation's time loop started.
    start: std::time::Instant,
    /// Simulated time then \[s\].
    t0: f64,
    /// TimeMax \[s\].
    t_max: f64,
}

impl Progress {
    /// Starts counting now, from simulated time `t0`, towards `t_max`.
    pub fn new(t0: f64, t_max: f64) -> Self {
        Self {
            start: std::time::Instant::now(),
            t0,
            t_max,
        }
    }

    /// `", 14.3 % done, about 7 h 48 min left"` at simulated time `t`
    /// (without the estimate before the rate is known; `", done"` at the end).
    pub fn line(&self, t: f64) -> String {
        let done = if self.t_max > 0.0 { (t / self.t_max).clamp(0.0, 1.0) } else { 1.0 };
        if done >= 1.0 - 1e-9 {
            return ", done".to_string();
        }
        let spent = self.start.elapsed().as_secs_f64();
        let left = if t > self.t0 && spent > 0.0 {
            let s = (self.t_max - t) * spent / (t - self.t0);
            format!(", about {} left", duration_words(s))
        } else {
            String::new()
        };
        format!(", {:.1} % done{left}", 100.0 * done)
    }
}

/// A duration in the words of a log line: `42 s`, `12 min`, `7 h 48 min`, `3.2 days`.
pub fn duration_words(s: f64) -> String {
    if !s.is_finite() {
        return "an unknown time".to_string();
    }
    let s = s.max(0.0);
    if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 3600.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 48.0 * 3600.0 {
        let m = (s / 60.0).round() as u64;
        format!("{} h {} min", m / 60, m % 60)
    } else {
        format!("{:.1} days", s / 86400.0)
    }
}

/// Files that say a run finished or how it measured (`Run.summary`, written
/// last by the solver; `Validation.csv`, by lpmsph-validate): every run
/// deletes them from its output directory first, so that an earlier run's
/// never passes for its own.
pub const COMPLETION_FILES: [&str; 2] = ["Run.summary", "Validation.csv"];

/// The CSV files a run writes, with their lengths when the run continues a
/// restart (`None`: a fresh run).
pub type Resume<'a> = Option<&'a [(String, u64)]>;

/// Opens CSV `name` under `dir`. A fresh run creates it empty (the `bool`
/// is true: write the header); a restart cuts it back to its length at the
/// checkpoint, dropping the rows written after it, and appends.
pub fn open_csv(dir: &Path, name: &str, resume: Resume) -> Result<(BufWriter<File>, bool), String> {
    let path = dir.join(name);
    let err = |e: std::io::Error| format!("{}: {e}", path.display());
    let Some(files) = resume else {
        return Ok((BufWriter::new(File::create(&path).map_err(err)?), true));
    };
    let Some(&(_, len)) = files.iter().find(|(n, _)| n == name) else {
        return Err(format!(
            "{}: the restart file lists no {name}: the checkpoint comes from a run of another case or version",
            dir.join(crate::io::restart::FILE_NAME).display()
        ));
    };
    let have = std::fs::metadata(&path)
        .map(|m| m.len())
        .map_err(|e| format!("{}: {e}: the restart needs the outputs of the run it continues", path.display()))?;
    if have < len {
        return Err(format!(
            "{}: {have} bytes, but it had {len} at the checkpoint: the file was changed since, the run cannot continue it",
            path.display()
        ));
    }
    let mut f = std::fs::OpenOptions::new().write(true).open(&path).map_err(err)?;
    f.set_len(len).map_err(err)?;
    std::io::Seek::seek(&mut f, std::io::SeekFrom::End(0)).map_err(err)?;
    Ok((BufWriter::new(f), false))
}

/// The CSV files of a run directory with their lengths (for a restart file;
/// flush the writers first).
pub fn csv_lengths(dir: &Path) -> Result<Vec<(String, u64)>, String> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".csv") && !COMPLETION_FILES.contains(&name.as_str()) {
            let len = e.metadata().map_err(|x| format!("{}: {x}", e.path().display()))?.len();
            out.push((name, len));
        }
    }
    out.sort();
    Ok(out)
}

/// Removes the numbered outputs `dir/prefixNNNN.ext` with NNNN >= `from`
/// (written after the checkpoint a run continues from).
pub fn remove_outputs_from(dir: &Path, prefix: &str, ext: &str, from: usize) -> Result<(), String> {
    let Ok(list) = std::fs::read_dir(dir) else { return Ok(()) };
    for e in list.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let idx = name
            .strip_prefix(prefix)
            .and_then(|r| r.strip_suffix(ext))
            .and_then(|n| n.parse::<usize>().ok());
        if idx.is_some_and(|k| k >= from) {
            std::fs::remove_file(e.path()).map_err(|x| format!("{}: {x}", e.path().display()))?;
        }
    }
    Ok(())
}

/// The VTK fields of a snapshot (names as in ParaView).
pub fn vtk_fields(p: &SolidParticles, f: &SolidFields) -> Vec<Field> {
    let n = p.len();
    let s1: Vec<f64> = (0..n).map(|i| principal_stresses(f.stress[i]).0).collect();
    vec![
        Field::Vector("Displacement".into(), f.u.iter().map(|u| [u[0], 0.0, u[1]]).collect()),
        Field::Vector("Velocity".into(), f.v.iter().map(|v| [v[0], 0.0, v[1]]).collect()),
        Field::Tensor(
            "Stress".into(),
            f.stress.iter().map(|s| [s[0], 0.0, s[2], 0.0, 0.0, 0.0, s[2], 0.0, s[1]]).collect(),
        ),
        Field::Scalar("Sigma1".into(), s1),
        Field::Scalar("Damage".into(), (0..n).map(|i| damage_of(p.initial[i], f.intact[i])).collect()),
        Field::Int("Mk".into(), p.mk.iter().map(|&m| m as i32).collect()),
    ]
}

/// Current positions (x, 0, z) of the particles.
pub fn current_points(p: &SolidParticles, u: &[[f64; 2]]) -> Vec<[f64; 3]> {
    p.pos.iter().zip(u).map(|(x, d)| [x[0] + d[0], 0.0, x[1] + d[1]]).collect()
}

/// Output writers of one run.
pub struct RunWriter {
    dir: PathBuf,
    pvd: Vec<(f64, String)>,
    run_csv: BufWriter<File>,
    /// Number of snapshots written.
    pub outputs: u32,
    /// Path of the last complete snapshot.
    pub last_snapshot: Option<PathBuf>,
}

impl RunWriter {
    /// Continues the outputs of a restart: keeps the snapshots up to the
    /// checkpoint (removing later ones) and appends to `Run.csv`.
    pub fn resume(dir: &Path, r: &crate::io::restart::Restart) -> Result<Self, String> {
        for f in COMPLETION_FILES {
            let _ = std::fs::remove_file(dir.join(f));
        }
        remove_outputs_from(&dir.join("data"), "Part_", ".bin", r.outputs as usize)?;
        remove_outputs_from(&dir.join("vtk"), "Part_", ".vtu", r.outputs as usize)?;
        let (run_csv, _) = open_csv(dir, "Run.csv", Some(&r.files))?;
        vtk::write_pvd(&dir.join("Part.pvd"), &r.pvd).map_err(|e| format!("Part.pvd: {e}"))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            pvd: r.pvd.clone(),
            run_csv,
            outputs: r.outputs,
            last_snapshot: r.outputs.checked_sub(1).map(|k| dir.join("data").join(format!("Part_{k:04}.bin"))),
        })
    }

    /// Entries of `Part.pvd` so far.
    pub fn pvd(&self) -> &[(f64, String)] {
        &self.pvd
    }

    /// Creates `data/`, `vtk/` and `Run.csv` under `dir` (removing old outputs).
    pub fn new(dir: &Path) -> std::io::Result<Self> {
        for sub in ["data", "vtk"] {
            let d = dir.join(sub);
            if d.exists() {
                std::fs::remove_dir_all(&d)?;
            }
            std::fs::create_dir_all(&d)?;
        }
        for old in std::fs::read_dir(dir)?.flatten() {
            let name = old.file_name().to_string_lossy().into_owned();
            if name.starts_with("Probe_") && name.ends_with(".csv")
                || COMPLETION_FILES.contains(&name.as_str())
                || ["Reactions.csv", "Fracture.csv", crate::io::restart::FILE_NAME].contains(&name.as_str())
            {
                std::fs::remove_file(old.path())?;
            }
        }
        let mut run_csv = BufWriter::new(File::create(dir.join("Run.csv"))?);
        writeln!(
            run_csv,
            "time [s],step,dt [s],kinetic_energy [J],strain_energy [J],residual [-],damping [1/s],wall_time [s]"
        )?;
        run_csv.flush()?;
        Ok(Self {
            dir: dir.to_path_buf(),
            pvd: Vec::new(),
            run_csv,
            outputs: 0,
            last_snapshot: None,
        })
    }

    /// Writes snapshot, VTK and a Run.csv row.
    #[allow(clippy::too_many_arguments)]
    pub fn output(
        &mut self,
        p: &SolidParticles,
        fields: SolidFields,
        energies: Energies,
        time: f64,
        step: u64,
        dt: f64,
        residual: f64,
        damping: f64,
        wall: f64,
        precision: &str,
    ) -> Result<(), String> {
        let idx = self.outputs;
        let name = format!("Part_{idx:04}");
        let vtu = format!("vtk/{name}.vtu");
        let t0 = std::time::Instant::now();
        vtk::write_vtu(&self.dir.join(&vtu), &current_points(p, &fields.u), vtk_fields(p, &fields))?;
        log::debug!("{vtu}: written in {:.3} s", t0.elapsed().as_secs_f64());
        let snap = Snapshot {
            index: idx,
            time,
            step,
            precision: precision.to_string(),
            fields,
        };
        let path = self.dir.join("data").join(format!("{name}.bin"));
        crate::io::write_atomic(&path, &snapshot::encode(&snap)).map_err(|e| format!("{}: {e}", path.display()))?;
        self.pvd.push((time, vtu));
        vtk::write_pvd(&self.dir.join("Part.pvd"), &self.pvd).map_err(|e| format!("Part.pvd: {e}"))?;
        writeln!(
            self.run_csv,
            "{time:.9e},{step},{dt:.6e},{:.9e},{:.9e},{residual:.6e},{damping:.6e},{wall:.3}",
            energies.kinetic, energies.strain
        )
        .and_then(|_| self.run_csv.flush())
        .map_err(|e| format!("Run.csv: {e}"))?;
        self.outputs += 1;
        self.last_snapshot = Some(path);
        Ok(())
    }
}

/// One CSV per probe.
pub struct ProbeWriter {
    files: Vec<BufWriter<File>>,
}

impl ProbeWriter {
    /// Creates `Probe_<name>.csv` files with headers naming the sampled
    /// particle (or continues them, see [`open_csv`]).
    pub fn new(dir: &Path, probes: &[(String, [f64; 2], usize, [f64; 2])], resume: Resume) -> Result<Self, String> {
        let mut files = Vec::new();
        for (name, want, idx, at) in probes {
            let file = format!("Probe_{name}.csv");
            let (mut f, fresh) = open_csv(dir, &file, resume)?;
            if fresh {
                writeln!(
                    f,
                    "# probe {name} at x = {:e} m, z = {:e} m: nearest particle {idx} at x = {:e} m, z = {:e} m\ntime [s],ux [m],uz [m],sxx [Pa],szz [Pa],sxz [Pa],sigma1 [Pa]",
                    want[0], want[1], at[0], at[1]
                )
                .map_err(|e| format!("{file}: {e}"))?;
            }
            files.push(f);
        }
        Ok(Self { files })
    }

    /// Appends one sample per probe.
    pub fn write(&mut self, time: f64, samples: &[([f64; 2], [f64; 3])]) -> Result<(), String> {
        for (f, (u, s)) in self.files.iter_mut().zip(samples) {
            let s1 = principal_stresses(*s).0;
            writeln!(
                f,
                "{time:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                u[0], u[1], s[0], s[1], s[2], s1
            )
            .map_err(|e| format!("probe CSV: {e}"))?;
        }
        Ok(())
    }

    /// Flushes all files.
    pub fn flush(&mut self) -> Result<(), String> {
        for f in &mut self.files {
            f.flush().map_err(|e| format!("probe CSV: {e}"))?;
        }
        Ok(())
    }
}

/// `Reactions.csv`: the force each kinematic boundary condition applies to the
/// body (-sum of the bond forces on its particles) and, for a face, the mean
/// normal traction (force . outward normal / face area; tension positive).
pub struct ReactionWriter {
    file: BufWriter<File>,
    info: Vec<(String, Option<Face>, f64)>,
}

impl ReactionWriter {
    /// Creates the file (or continues it, see [`open_csv`]); `info` = (BC
    /// name, face, face area \[m^2\]) per BC.
    pub fn new(dir: &Path, info: Vec<(String, Option<Face>, f64)>, resume: Resume) -> Result<Self, String> {
        let (mut file, fresh) = open_csv(dir, "Reactions.csv", resume)?;
        if fresh {
            let mut head = String::from("time [s]");
            for (name, _, _) in &info {
                head.push_str(&format!(",{name} Fx [N],{name} Fz [N],{name} sigma_n [Pa]"));
            }
            writeln!(file, "{head}").map_err(|e| format!("Reactions.csv: {e}"))?;
        }
        Ok(Self { file, info })
    }

    /// Appends one row: the support force of each BC.
    pub fn write(&mut self, time: f64, forces: &[[f64; 2]]) -> Result<(), String> {
        let mut row = format!("{time:.9e}");
        for ((_, face, area), f) in self.info.iter().zip(forces) {
            let n = match face {
                Some(Face::XMin) => Some([-1.0, 0.0]),
                Some(Face::XMax) => Some([1.0, 0.0]),
                Some(Face::ZMin) => Some([0.0, -1.0]),
                Some(Face::ZMax) => Some([0.0, 1.0]),
                None => None,
            };
            let sn = n.map(|n| format!("{:.9e}", (f[0] * n[0] + f[1] * n[1]) / area)).unwrap_or_default();
            row.push_str(&format!(",{:.9e},{:.9e},{sn}", f[0], f[1]));
        }
        writeln!(self.file, "{row}").map_err(|e| format!("Reactions.csv: {e}"))
    }

    /// Flushes the file.
    pub fn flush(&mut self) -> Result<(), String> {
        self.file.flush().map_err(|e| format!("Reactions.csv: {e}"))
    }
}

/// `Fracture.csv`: one row per step in which particles failed.
pub struct FractureWriter {
    file: Option<BufWriter<File>>,
}

impl FractureWriter {
    /// Creates the file when the case has a fracture stage (or continues
    /// it, see [`open_csv`]).
    pub fn new(dir: &Path, enabled: bool, resume: Resume) -> Result<Self, String> {
        if !enabled {
            let _ = std::fs::remove_file(dir.join("Fracture.csv"));
            return Ok(Self { file: None });
        }
        let (mut f, fresh) = open_csv(dir, "Fracture.csv", resume)?;
        if fresh {
            writeln!(f, "time [s],step,failed_now,failed_total,first_particle,x [m],z [m]").map_err(|e| format!("Fracture.csv: {e}"))?;
        }
        Ok(Self { file: Some(f) })
    }

    /// Records the particles that failed at this step.
    pub fn write(&mut self, time: f64, step: u64, failed: &[usize], total: usize, p: &SolidParticles) -> Result<(), String> {
        if let Some(f) = self.file.as_mut() {
            let i = failed[0];
            writeln!(
                f,
                "{time:.9e},{step},{},{total},{i},{:.9e},{:.9e}",
                failed.len(),
                p.pos[i][0],
                p.pos[i][1]
            )
            .map_err(|e| format!("Fracture.csv: {e}"))?;
        }
        Ok(())
    }

    /// Flushes the file.
    pub fn flush(&mut self) -> Result<(), String> {
        match self.file.as_mut() {
            Some(f) => f.flush().map_err(|e| format!("Fracture.csv: {e}")),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_words() {
        assert_eq!(duration_words(42.4), "42 s");
        assert_eq!(duration_words(720.0), "12 min");
        assert_eq!(duration_words(7.0 * 3600.0 + 48.0 * 60.0), "7 h 48 min");
        assert_eq!(duration_words(3.2 * 86400.0), "3.2 days");
        assert_eq!(duration_words(f64::INFINITY), "an unknown time");
    }

    #[test]
    fn progress_gives_the_fraction_and_the_time_left_at_the_rate_so_far() {
        let p = Progress::new(0.01, 0.03);
        assert_eq!(p.line(0.01), ", 33.3 % done");
        assert_eq!(p.line(0.03), ", done");
        std::thread::sleep(std::time::Duration::from_millis(20));
        // 0.005 s simulated in >= 20 ms: 0.015 s left takes >= 60 ms.
        let l = p.line(0.015);
        assert!(l.starts_with(", 50.0 % done, about ") && l.ends_with(" s left"), "{l}");
        let secs: f64 = l
            .trim_start_matches(", 50.0 % done, about ")
            .trim_end_matches(" s left")
            .parse()
            .unwrap();
        assert!(secs >= 0.0 && secs < 90.0, "{l}");
    }
}
