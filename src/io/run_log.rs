//! `Run.log`: the solver's log kept in the run's output directory, as
//! DualSPHysics keeps its `Run.out` beside the results, so that the log of
//! every segment of a restarted run travels with the run whatever the batch
//! system did with stderr.
//!
//! The file takes every record of this program at level info and above
//! (and warnings and errors of the libraries) whatever `--quiet` or
//! `RUST_LOG` let through to stderr, one line each, written through as it
//! comes so that a killed run keeps its log up to its last line. A fresh
//! run starts the file afresh; `--restart` appends to it after a line that
//! says so. A file that cannot be written costs the run nothing: one
//! warning on stderr, and the log goes on there.

use log::{Level, LevelFilter, Log, Metadata, Record};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;
use std::time::{SystemTime, UNIX_EPOCH};

/// Name of the log in a run's output directory.
pub const FILE_NAME: &str = "Run.log";

/// A logger that writes to stderr (filtered as `env_logger` is told) and
/// to `Run.log`.
pub struct RunLog {
    stderr: env_logger::Logger,
    file: Mutex<Option<File>>,
    /// This program's crates (records of other targets go to the file at
    /// warning level and above only).
    own: &'static [&'static str],
}

impl RunLog {
    /// Installs the logger: `stderr` as configured, and `dir/Run.log`
    /// (appended to when `append`, else started afresh) where `dir`
    /// exists. Returns an error only when a logger is already installed.
    pub fn install(stderr: env_logger::Logger, dir: &Path, append: bool, own: &'static [&'static str]) -> Result<(), String> {
        let file = if dir.is_dir() {
            let path = dir.join(FILE_NAME);
            let opened = if append {
                OpenOptions::new().create(true).append(true).open(&path)
            } else {
                File::create(&path)
            };
            match opened {
                Ok(mut f) => {
                    if append {
                        let _ = writeln!(
                            f,
                            "{} ---- lpmsph-solver --restart: the run goes on ----",
                            timestamp(SystemTime::now())
                        );
                    }
                    Some(f)
                }
                Err(e) => {
                    eprintln!(
                        "lpmsph-solver: warning: {}: cannot write the log ({e}); it goes to stderr only",
                        path.display()
                    );
                    None
                }
            }
        } else {
            None
        };
        let max = stderr
            .filter()
            .max(if file.is_some() { LevelFilter::Info } else { LevelFilter::Off });
        let logger = Self {
            stderr,
            file: Mutex::new(file),
            own,
        };
        log::set_boxed_logger(Box::new(logger)).map_err(|e| e.to_string())?;
        log::set_max_level(max);
        Ok(())
    }

    fn to_file(&self, m: &Metadata) -> bool {
        let own = self
            .own
            .iter()
            .any(|c| m.target() == *c || m.target().starts_with(&format!("{c}::")));
        m.level() <= if own { Level::Info } else { Level::Warn }
    }
}

impl Log for RunLog {
    fn enabled(&self, m: &Metadata) -> bool {
        self.stderr.enabled(m) || self.to_file(m)
    }

    fn log(&self, r: &Record) {
        if self.stderr.matches(r) {
            self.stderr.log(r);
        }
        if !self.to_file(r.metadata()) {
            return;
        }
        let mut guard = self.file.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(f) = guard.as_mut() {
            let line = format!("[{} {:5}] {}\n", timestamp(SystemTime::now()), r.level(), r.args());
            if let Err(e) = f.write_all(line.as_bytes()) {
                eprintln!("lpmsph-solver: warning: {FILE_NAME}: {e}; the log goes on on stderr only");
                *guard = None;
            }
        }
    }

    fn flush(&self) {
        self.stderr.flush();
        if let Some(f) = self.file.lock().unwrap_or_else(|p| p.into_inner()).as_mut() {
            let _ = f.flush();
        }
    }
}

/// `2026-12-20T08:26:51Z`: UTC to the second.
pub fn timestamp(t: SystemTime) -> String {
    let s = t.duration_since(UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let (days, rem) = ((s / 86400) as i64, s % 86400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn timestamps_are_utc_civil_dates() {
        let at = |s: u64| timestamp(UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        // 2000-02-29 (a leap day of a year divisible by 400) and 2026-12-20.
        assert_eq!(at(951_782_400 + 3661), "2000-02-29T01:01:01Z");
        assert_eq!(at(1_797_726_411), "2026-12-20T00:26:51Z");
        assert_eq!(at(4_107_542_399), "2100-02-28T23:59:59Z");
    }
}
