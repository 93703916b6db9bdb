//! `lpmsph-solver OUTDIR`: runs a case prepared by gencase and writes
//! snapshots, VTK, Run.csv and probe CSVs; `--restart` continues a run from
//! the restart file of its latest output.

use clap::Parser;
use lpmsph::model::real::Precision;
use lpmsph::solver::{run_case, BackendChoice, RunOptions, StopPolicy, EXIT_STOPPED};
use std::path::PathBuf;
use std::process::ExitCode;

/// Runs an lpmsph case.
#[derive(Parser, Debug)]
#[command(version, about = "SPH-LPM solver (lpmsph): runs a directory prepared by gencase")]
struct Args {
    /// Directory written by gencase.
    casedir: PathBuf,
    /// Output directory (default: the case directory).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Arithmetic precision: f32 (default) or f64 (reference).
    #[arg(long, default_value = "f32", value_parser = ["f32", "f64"])]
    precision: String,
    /// Where the stages run: gpu (wgpu; an error without an adapter), cpu
    /// (rayon) or auto (the GPU when one opens, else the CPU). WGPU_BACKEND and
    /// WGPU_ADAPTER_NAME choose the adapter.
    #[arg(long, default_value = "auto", value_parser = ["auto", "gpu", "cpu"])]
    backend: String,
    /// Worker threads (default: all cores; at most 16 per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar, warnings and errors only.
    #[arg(long)]
    quiet: bool,
    /// Continue the run in the output directory from its Restart.bin (the
    /// state at its latest output) instead of starting afresh: for runs
    /// stopped by a batch system's time limit, a crash, or --time-max.
    #[arg(long)]
    restart: bool,
    /// Simulate up to this time [s] instead of the case's TimeMax (a later
    /// one extends a finished run with --restart).
    #[arg(long, value_name = "SECONDS")]
    time_max: Option<f64>,
    /// Stop with a checkpoint once this invocation has run this many seconds
    /// of wall time (set it a few minutes below a batch job's limit). The
    /// run writes an output where it stops, Run.summary says `status
    /// stopped`, the exit status is 75, and --restart continues it. SIGTERM,
    /// SIGINT (Ctrl-C), SIGUSR1 and SIGXCPU stop the run the same way; a
    /// second SIGTERM or SIGINT ends it at once.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    wall_max: Option<String>,
    /// Also write Restart.bin every this many seconds of wall time, between
    /// outputs (alone: no snapshot, no CSV row), so that a run killed
    /// without warning (SIGKILL, a node that goes down) loses at most that
    /// much work. A coupled or fluid run with such checkpoints is the run
    /// without them, bit for bit.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    checkpoint_every: Option<String>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let level = if args.quiet { "warn" } else { "info" };
    let stderr_log = env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(level))
        .format_target(false)
        .build();
    // The log also goes to OUT/Run.log (a new --out of a gencase directory
    // is made here so that the log starts with the run).
    let out_dir = args.out.clone().unwrap_or_else(|| args.casedir.clone());
    if !out_dir.exists() && args.casedir.join("particles.lpm").is_file() {
        let _ = std::fs::create_dir_all(&out_dir);
    }
    if let Err(e) = lpmsph::io::run_log::RunLog::install(stderr_log, &out_dir, args.restart, &["lpmsph", "lpmsph_solver"]) {
        eprintln!("lpmsph-solver: error: cannot start the log: {e}");
        return ExitCode::FAILURE;
    }
    use lpmsph::solver::stop::parse_seconds;
    let parsed = parse_seconds("--checkpoint-every", args.checkpoint_every.as_deref()).and_then(|every| {
        let stop = parse_seconds("--wall-max", args.wall_max.as_deref()).and_then(StopPolicy::with_signals)?;
        Ok((stop, every))
    });
    let (stop, checkpoint_every) = match parsed {
        Ok(p) => p,
        Err(e) => {
            eprintln!("lpmsph-solver: error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let opts = RunOptions {
        out_dir,
        case_dir: args.casedir,
        precision: Precision::parse(&args.precision).expect("clap checked the value"),
        threads: args.threads,
        quiet: args.quiet,
        backend: BackendChoice::parse(&args.backend).expect("clap checked the value"),
        restart: args.restart,
        time_max: args.time_max,
        stop,
        checkpoint_every,
    };
    match run_case(&opts) {
        Ok(s) => {
            if !args.quiet && s.stopped.is_none() {
                lpmsph::say!(
                    "lpmsph-solver: {} steps, t = {:.6e} s, {:.2} s wall, {}{}",
                    s.steps,
                    s.time,
                    s.wall,
                    if s.particle_bonds > 0 {
                        format!("{:.3e} particle-bond updates/s", s.bond_updates_per_s())
                    } else {
                        format!("{:.3e} particle-steps/s", s.particles as f64 * s.steps as f64 / s.wall.max(1e-12))
                    },
                    match s.converged {
                        Some((st, r)) => format!(", relaxation converged at step {st} (residual {r:.2e})"),
                        None => String::new(),
                    }
                );
            }
            // A stopped run has said so in its warning (shown with --quiet too).
            if s.stopped.is_some() {
                ExitCode::from(EXIT_STOPPED)
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(e) => {
            eprintln!("lpmsph-solver: error: {e}");
            ExitCode::FAILURE
        }
    }
}
