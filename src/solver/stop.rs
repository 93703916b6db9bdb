//! Stopping a run early with a checkpoint: the signals of batch systems
//! and a wall-time budget.
//!
//! A batch system ends a job that reaches its time limit with SIGTERM (and
//! SIGKILL a grace period later: 30 s by default under Slurm); schedulers
//! also send SIGUSR1 or SIGXCPU as a warning a while before the limit, and
//! a user at a terminal presses Ctrl-C (SIGINT). Each of these asks the run
//! to stop at the next point where its state can be written exactly: the
//! time loop then writes an output there (snapshot, CSV rows and
//! `Restart.bin`, as at a scheduled output), logs one warning with the
//! reason and the way on, writes no `Run.summary` (whose presence marks a
//! complete run), and the solver exits with status [`EXIT_STOPPED`].
//! `lpmsph-solver --restart` continues from there. A
//! second SIGINT or SIGTERM while the first is being handled ends the
//! process at once.
//!
//! `--wall-max` asks for the same stop once the run (this invocation) has
//! used a given wall time, for jobs whose limit is known in advance.
//!
//! Where the stop lands: a coupled run stops at its next synchronisation
//! (solid and fluid at the same time, between two fluid steps), where the
//! extra output changes no arithmetic, so the continued run is the
//! uninterrupted one bit for bit (on the CPU; its outputs have one snapshot
//! and one CSV row more). A fluid-only run stops after its current step, as
//! exactly. A solid-only run stops after its current step; there the
//! leapfrog kick of that step is taken in two halves around the output, as
//! at every output, which changes the last bits of the velocities.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Exit status of a run that stopped early with a checkpoint
/// (`EX_TEMPFAIL` of sysexits.h: the work is not done, run it again with
/// `--restart`).
pub const EXIT_STOPPED: u8 = 75;

/// What may stop a run before its TimeMax.
#[derive(Clone, Debug)]
pub struct StopPolicy {
    /// Set by the signal handlers.
    requested: Arc<AtomicBool>,
    /// Number of the last signal received (0: none).
    signal: Arc<AtomicUsize>,
    /// Stop once this instant has passed (`--wall-max`).
    deadline: Option<(Instant, f64)>,
}

impl Default for StopPolicy {
    fn default() -> Self {
        Self::new(None)
    }
}

impl StopPolicy {
    /// A policy with no signal handlers: only `wall_max` seconds from now
    /// (if given) stop the run. Library use and tests.
    pub fn new(wall_max: Option<f64>) -> Self {
        Self {
            requested: Arc::new(AtomicBool::new(false)),
            signal: Arc::new(AtomicUsize::new(0)),
            deadline: wall_max.map(|s| (Instant::now(), s)),
        }
    }

    /// A policy that also catches SIGTERM, SIGINT, SIGUSR1 and SIGXCPU (the
    /// last two on Unix). A second SIGTERM or SIGINT ends the process with
    /// status 128 + the signal's number.
    pub fn with_signals(wall_max: Option<f64>) -> Result<Self, String> {
        use signal_hook::consts::signal::{SIGINT, SIGTERM};
        use signal_hook::flag;
        let p = Self::new(wall_max);
        let fail = |e: std::io::Error| format!("cannot install the signal handlers: {e}");
        for sig in [SIGTERM, SIGINT] {
            // Registered first, so it sees the flag as the previous signal left it.
            flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&p.requested)).map_err(fail)?;
        }
        #[cfg(unix)]
        let signals = [SIGTERM, SIGINT, signal_hook::consts::SIGUSR1, signal_hook::consts::SIGXCPU];
        #[cfg(not(unix))]
        let signals = [SIGTERM, SIGINT];
        for sig in signals {
            flag::register_usize(sig, Arc::clone(&p.signal), sig as usize).map_err(fail)?;
            flag::register(sig, Arc::clone(&p.requested)).map_err(fail)?;
        }
        Ok(p)
    }

    /// Asks for a stop, as a signal would (tests, embedding programs).
    pub fn request(&self) {
        self.requested.store(true, Ordering::SeqCst);
    }

    /// A signal (or [`StopPolicy::request`]) asked for a stop.
    pub fn requested(&self) -> bool {
        self.requested.load(Ordering::SeqCst)
    }

    /// Why the run should stop now, if it should.
    pub fn due(&self) -> Option<String> {
        if self.requested.load(Ordering::SeqCst) {
            let sig = self.signal.load(Ordering::SeqCst);
            return Some(match signal_name(sig) {
                Some(n) => format!("signal {n}"),
                None if sig != 0 => format!("signal {sig}"),
                None => "stop requested".to_string(),
            });
        }
        match self.deadline {
            Some((t0, s)) if t0.elapsed().as_secs_f64() >= s => Some(format!("wall-time limit of {s} s (--wall-max)")),
            _ => None,
        }
    }
}

/// Runs `cmd` to its end and returns its output, as
/// [`std::process::Command::output`] does, passing a stop that `policy` is
/// asked for on to the child: SIGUSR1, which stops a solver with a
/// checkpoint like SIGTERM but is not the second signal that would end it
/// at once where the child had the same signal already (Ctrl-C reaches the
/// whole process group). For programs that run the solver (lpmsph-study).
pub fn output_passing_stops(cmd: &mut std::process::Command, policy: &StopPolicy) -> std::io::Result<std::process::Output> {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn()?;
    let drain = |r: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut v);
            }
            v
        })
    };
    let out = drain(child.stdout.take().map(|r| Box::new(r) as Box<dyn Read + Send>));
    let err = drain(child.stderr.take().map(|r| Box::new(r) as Box<dyn Read + Send>));
    let mut passed = false;
    let status = loop {
        if let Some(s) = child.try_wait()? {
            break s;
        }
        if policy.requested() && !passed {
            passed = true;
            #[cfg(unix)]
            // SAFETY: kill(2) on the pid of a child not yet reaped (try_wait
            // returned None), so the pid is still this child's.
            unsafe {
                libc::kill(child.id() as libc::pid_t, libc::SIGUSR1);
            }
            #[cfg(not(unix))]
            let _ = child.kill();
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    Ok(std::process::Output {
        status,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
    })
}

/// Parses a wall time of option `name` (`--wall-max`, `--checkpoint-every`;
/// solver and study): a finite number of seconds, zero or more; the error
/// is one line naming the option and the value.
pub fn parse_seconds(name: &str, s: Option<&str>) -> Result<Option<f64>, String> {
    match s.map(|t| (t, t.trim().parse::<f64>())) {
        None => Ok(None),
        Some((_, Ok(x))) if x.is_finite() && x >= 0.0 => Ok(Some(x)),
        Some((t, _)) => Err(format!("{name} {t}: expected a wall time in seconds (a finite number >= 0)")),
    }
}

/// The warning of a run that stopped early at time `t`, step `step`, with
/// its checkpoint in `out` and its last snapshot `snapshot`.
pub fn log_stop(why: &str, t: f64, step: u64, out: &std::path::Path, snapshot: &str) {
    log::warn!(
        "stopped by {why} at t = {t:.6e} s (step {step}) before TimeMax: the state is in {} and the snapshot {snapshot}; continue with `lpmsph-solver {} --restart`",
        out.join(crate::io::restart::FILE_NAME).display(),
        out.display()
    );
}

/// Name of the signals the policy catches.
fn signal_name(sig: usize) -> Option<&'static str> {
    use signal_hook::consts::signal::{SIGINT, SIGTERM};
    let s = sig as i32;
    #[cfg(unix)]
    {
        if s == signal_hook::consts::SIGUSR1 {
            return Some("SIGUSR1");
        }
        if s == signal_hook::consts::SIGXCPU {
            return Some("SIGXCPU");
        }
    }
    match s {
        x if x == SIGTERM => Some("SIGTERM"),
        x if x == SIGINT => Some("SIGINT"),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_stops_a_run_without_a_request_or_a_budget() {
        assert_eq!(StopPolicy::new(None).due(), None);
        assert_eq!(StopPolicy::new(Some(1e9)).due(), None);
    }

    #[test]
    fn a_request_and_a_spent_budget_stop_it_and_say_why() {
        let p = StopPolicy::new(None);
        p.request();
        assert_eq!(p.due().as_deref(), Some("stop requested"));
        let q = StopPolicy::new(Some(0.0));
        assert!(q.due().unwrap().contains("--wall-max"), "{:?}", q.due());
    }

    #[test]
    fn wall_times_are_finite_and_zero_or_more() {
        let parse_wall_max = |s| parse_seconds("--wall-max", s);
        assert_eq!(parse_wall_max(None), Ok(None));
        assert_eq!(parse_wall_max(Some("0")), Ok(Some(0.0)));
        assert_eq!(parse_wall_max(Some(" 3600 ")), Ok(Some(3600.0)));
        for bad in ["-1", "abc", "inf", "NaN", ""] {
            let e = parse_wall_max(Some(bad)).unwrap_err();
            assert!(e.starts_with(&format!("--wall-max {bad}:")), "{e}");
        }
    }
}
