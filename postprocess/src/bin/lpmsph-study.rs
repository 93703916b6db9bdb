//! `lpmsph-study CASE.xml --dp A,B,C,...`: runs a case at several
//! resolutions (and backends, precisions), measures every run against the
//! references the case declares in `<validation>`, and writes
//!
//! - `study.csv`: one row per run and reference (resolution, particles, steps,
//!   wall time, CPU use, throughput, measured value, error, pass/fail);
//! - `orders.csv`: the observed order of convergence of each reference (slope
//!   of ln|error| against ln Dp), per backend and precision;
//! - `error_vs_dp.png`, `error_vs_wall.png`: |error| against Dp and against
//!   wall time (log-log);
//! - `study.summary`, last, when every run finished (a study without it is
//!   incomplete).
//!
//! Each run is `gencase CASE.xml OUT/runs/NAME --var dp=...` then
//! `lpmsph-solver`, the binaries next to this one, as a user would run them.
//! `--resume` goes on with a study that was stopped: finished runs are
//! measured again, unfinished ones continue from their restart file.

use clap::Parser;
use lpmsph::case::{read_case, Reference};
use lpmsph_postprocess::study::{measure_all, observed_order, summary, summary_value, Measured};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// Error against resolution and run time for one case.
#[derive(Parser, Debug)]
#[command(
    version,
    about = "Runs a case over resolutions, backends and precisions and reports its error against the references of <validation> (lpmsph)"
)]
struct Args {
    /// The case (XML with a <vars> entry for the resolution).
    case: PathBuf,
    /// Resolutions Dp [m], comma separated (the value of the variable --dp-var).
    #[arg(long, value_delimiter = ',', required_unless_present = "replot")]
    dp: Vec<f64>,
    /// The case variable that sets Dp.
    #[arg(long, default_value = "dp")]
    dp_var: String,
    /// Other variables for every run, NAME=VALUE (repeatable), as for gencase.
    #[arg(long = "var")]
    vars: Vec<String>,
    /// Backends, comma separated: cpu, gpu.
    #[arg(long, value_delimiter = ',', default_value = "cpu")]
    backends: Vec<String>,
    /// Precisions, comma separated: f32, f64 (f64 runs on the CPU only).
    #[arg(long, value_delimiter = ',', default_value = "f32")]
    precisions: Vec<String>,
    /// Solver threads (0: all cores).
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Output directory (default: study_<case name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Delete each run's snapshots (data/, vtk/) once it is measured.
    #[arg(long)]
    clean: bool,
    /// Run nothing: redraw the plots and orders from OUT/study.csv.
    #[arg(long)]
    replot: bool,
    /// Go on with the study in OUT: a run that finished with the same
    /// settings (case file, variables, Dp, backend, precision) is measured
    /// again without running; one that stopped part-way continues from its
    /// Restart.bin (`lpmsph-solver --restart`); the others run afresh.
    #[arg(long, conflicts_with = "replot")]
    resume: bool,
    /// Wall-time budget of the whole study [s] (a batch job's limit less a
    /// margin): each solver run gets what is left as its --wall-max. A run
    /// that stops there (or on SIGTERM/SIGINT) keeps its checkpoint and ends
    /// the study with exit status 75; --resume continues it.
    #[arg(long, value_name = "SECONDS", conflicts_with = "replot", allow_negative_numbers = true)]
    wall_max: Option<String>,
}

/// One run of the study.
struct Row {
    dp: f64,
    backend: String,
    precision: String,
    particles: usize,
    steps: u64,
    wall: f64,
    cpu: f64,
    particle_steps: f64,
    bond_updates: f64,
    results: Vec<Result<Measured, String>>,
    failed: Option<String>,
}

fn sibling(name: &str) -> Result<PathBuf, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot locate lpmsph-study: {e}"))?;
    let p = exe.with_file_name(name);
    if p.exists() {
        Ok(p)
    } else {
        Err(format!(
            "{}: not found next to lpmsph-study (build the workspace: cargo build --release --workspace)",
            p.display()
        ))
    }
}

/// Runs a command; `Err` holds its last stderr line.
fn run_tool(cmd: &mut Command, what: &str) -> Result<(), String> {
    let out = cmd.output().map_err(|e| format!("{what}: cannot start: {e}"))?;
    if out.status.success() {
        return Ok(());
    }
    let err = String::from_utf8_lossy(&out.stderr);
    Err(err.lines().last().unwrap_or("failed without a message").trim().to_string())
}

/// How a solver run of the study ended, when it did not finish.
enum SolveError {
    /// It stopped early with a checkpoint (exit status
    /// [`lpmsph::solver::EXIT_STOPPED`]: a signal or `--wall-max`).
    Stopped(String),
    /// It failed (the last line of its error output).
    Failed(String),
}

/// Runs the solver, passing a stop of the study on to it; a stopped run is
/// not a failed one.
fn run_solver(cmd: &mut Command, stop: &lpmsph::solver::StopPolicy) -> Result<(), SolveError> {
    // A signal to the study alone (kill PID) reaches the solver too.
    let out = lpmsph::solver::stop::output_passing_stops(cmd, stop)
        .map_err(|e| SolveError::Failed(format!("lpmsph-solver: cannot start: {e}")))?;
    if out.status.success() {
        return Ok(());
    }
    let err = String::from_utf8_lossy(&out.stderr);
    let last = err.lines().last().unwrap_or("failed without a message").trim().to_string();
    if out.status.code() == Some(lpmsph::solver::EXIT_STOPPED.into()) {
        Err(SolveError::Stopped(last))
    } else {
        Err(SolveError::Failed(last))
    }
}

fn num(s: &[(String, String)], key: &str) -> f64 {
    summary_value(s, key).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

fn csv_text(case: &str, refs: &[Reference], rows: &[Row]) -> String {
    let mut s = String::from(
        "case,dp [m],backend,precision,particles,steps,wall [s],cpu_use [-],particle_steps_per_s,bond_updates_per_s,reference,quantity,measured,target,error [-],worst_at,samples,tolerance [-],pass\n",
    );
    for r in rows {
        // The run's own columns, the same on each of its reference rows.
        let run = format!(
            "{case},{:e},{},{},{},{},{:.3},{:.3},{:.4e},{:.4e}",
            r.dp,
            r.backend,
            r.precision,
            r.particles,
            r.steps,
            r.wall,
            r.cpu / r.wall,
            r.particle_steps,
            r.bond_updates
        );
        for (k, re) in refs.iter().enumerate() {
            let head = format!("{run},{},{}", re.name, re.quantity.keyword());
            let tol = re.tolerance.map(|t| t.to_string()).unwrap_or_default();
            let cells = match (&r.failed, r.results.get(k)) {
                (Some(e), _) => format!(",,,,,,{tol},run failed: {}", e.replace(',', ";")),
                (None, Some(Ok(m))) => {
                    let (at, n) = m.worst_at.map(|(x, n)| (format!("{x:.6e}"), n.to_string())).unwrap_or_default();
                    let pass = match m.within(re.tolerance) {
                        Some(true) => "yes",
                        Some(false) => "no",
                        None => "",
                    };
                    format!(",{:.6e},{:.6e},{:+.6e},{at},{n},{tol},{pass}", m.value, m.target, m.error)
                }
                (None, Some(Err(e))) => format!(",,,,,,{tol},not measured: {}", e.replace(',', ";")),
                (None, None) => format!(",,,,,,{tol},"),
            };
            s.push_str(&head);
            s.push_str(&cells);
            s.push('\n');
        }
        if refs.is_empty() {
            s.push_str(&format!(
                "{run},,,,,,,,,{}\n",
                r.failed
                    .as_deref()
                    .map(|e| format!("run failed: {}", e.replace(',', ";")))
                    .unwrap_or_default()
            ));
        }
    }
    s
}

/// (series label, points (x, |error|)) for every reference, backend and precision.
fn series(refs: &[Reference], rows: &[Row], x: impl Fn(&Row) -> f64) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut out: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (k, re) in refs.iter().enumerate() {
        for r in rows {
            let Some(Ok(m)) = r.results.get(k) else { continue };
            if !(m.error.is_finite() && m.error != 0.0) {
                continue;
            }
            let label = format!("{} ({} {})", re.name, r.backend, r.precision);
            match out.iter_mut().find(|s| s.0 == label) {
                Some(s) => s.1.push((x(r), m.error.abs())),
                None => out.push((label, vec![(x(r), m.error.abs())])),
            }
        }
    }
    for s in &mut out {
        s.1.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// `x` in exponent notation with at most three significant digits and no
/// trailing zeros: 1.25e-3, 5e-3, 1e2.
fn short_e(x: f64) -> String {
    let s = format!("{x:.2e}");
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        _ => s,
    }
}

/// The x ticks of a log axis: the powers of ten inside [x0, x1] where the
/// range spans a decade, else the distinct x of the data (a study over a
/// factor of 4 in Dp would otherwise show a single labelled tick).
fn key_points(all: &[(f64, f64)], x0: f64, x1: f64) -> Vec<f64> {
    let decades: Vec<f64> = ((x0.log10().ceil() as i32)..=(x1.log10().floor() as i32))
        .map(|k| 10f64.powi(k))
        .collect();
    if decades.len() >= 2 {
        return decades;
    }
    let mut xs: Vec<f64> = all.iter().map(|p| p.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a / *b - 1.0).abs() < 1e-9);
    xs
}

/// A log-log plot of |error| with one line per series and the tolerance bands.
fn plot(path: &Path, title: &str, xlabel: &str, data: &[(String, Vec<(f64, f64)>)], bands: &[(String, f64)]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let all: Vec<(f64, f64)> = data.iter().flat_map(|s| s.1.iter().copied()).collect();
    if all.is_empty() {
        return Err(format!("{}: no finite, non-zero error to plot", path.display()));
    }
    let (mut x0, mut x1) = all.iter().fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
    let (mut y0, mut y1) = all.iter().fold((f64::INFINITY, 0.0f64), |a, p| (a.0.min(p.1), a.1.max(p.1)));
    for (_, t) in bands {
        y0 = y0.min(*t);
        y1 = y1.max(*t);
    }
    if x1 <= x0 {
        x0 /= 2.0;
        x1 *= 2.0;
    }
    // Whole decades in y, so that the log axis has labelled ticks.
    (x0, x1) = (x0 / 1.3, x1 * 1.3);
    (y0, y1) = (10f64.powf((y0 * 0.9).log10().floor()), 10f64.powf((y1 * 1.1).log10().ceil()));
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d((x0..x1).log_scale().with_key_points(key_points(&all, x0, x1)), (y0..y1).log_scale())
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(xlabel)
        .y_desc("|relative error|")
        .x_labels(6)
        .y_labels(12)
        .x_label_formatter(&|x| short_e(*x))
        .y_label_formatter(&|y| format!("{y:.1e}"))
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(&e))?;
    let colours = [
        RED,
        BLUE,
        GREEN,
        MAGENTA,
        CYAN,
        BLACK,
        RGBColor(230, 130, 0),
        RGBColor(120, 60, 160),
    ];
    for (k, (name, pts)) in data.iter().enumerate() {
        let c = colours[k % colours.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
            .map_err(|e| err(&e))?;
    }
    for (k, (name, t)) in bands.iter().enumerate() {
        let c = colours[(data.len() + k) % colours.len()].mix(0.6);
        chart
            .draw_series(LineSeries::new([(x0, *t), (x1, *t)], c.stroke_width(1)))
            .map_err(|e| err(&e))?
            .label(format!("tolerance {name}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(1)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

fn run(a: &Args, stop: &lpmsph::solver::StopPolicy) -> Result<Ended, String> {
    for b in &a.backends {
        if b != "cpu" && b != "gpu" {
            return Err(format!("--backends: '{b}' is not a backend (expected cpu or gpu)"));
        }
    }
    for p in &a.precisions {
        if p != "f32" && p != "f64" {
            return Err(format!("--precisions: '{p}' is not a precision (expected f32 or f64)"));
        }
    }
    if let Some(d) = a.dp.iter().find(|d| !(**d > 0.0 && d.is_finite())) {
        return Err(format!("--dp: {d} is not a positive resolution"));
    }
    let mut overrides: Vec<(String, String)> = Vec::new();
    for v in &a.vars {
        let (k, x) = v.split_once('=').ok_or_else(|| format!("--var {v}: expected NAME=VALUE"))?;
        overrides.push((k.trim().into(), x.trim().into()));
    }
    // Read the case once (at the first resolution) for its name and references.
    let mut first = overrides.clone();
    if let Some(d) = a.dp.first() {
        first.push((a.dp_var.clone(), d.to_string()));
    }
    let case = read_case(&a.case, &first).map_err(|e| e.to_string())?;
    // The variable must set the resolution: a <var>, a DualSPHysics
    // <newvar>/<newvarcte> the dp is computed from, or @dp (<definition dp>).
    if let Some(d) = a.dp.first() {
        if (case.dp - d).abs() > 1e-9 * d.abs() {
            return Err(format!(
                "{}: --dp-var {} = {d} leaves the case's dp at {} m: it does not set the resolution (name the variable <definition dp> is computed from, or @dp for <definition dp> itself)",
                a.case.display(),
                a.dp_var,
                case.dp
            ));
        }
    }
    let refs = case.references.clone();
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("study_{}", case.name)));
    let rows = if a.replot {
        read_rows(&out.join("study.csv"), &refs)?
    } else {
        match run_all(a, &case.name, &refs, &out, stop)? {
            (rows, None) => rows,
            (_, Some(why)) => return Ok(Ended::Stopped(why)),
        }
    };
    // Observed orders per reference, backend and precision.
    let (backends, precisions): (Vec<String>, Vec<String>) = if a.replot {
        let mut b: Vec<String> = rows.iter().map(|r| r.backend.clone()).collect();
        let mut p: Vec<String> = rows.iter().map(|r| r.precision.clone()).collect();
        b.dedup();
        p.sort();
        p.dedup();
        (b, p)
    } else {
        (a.backends.clone(), a.precisions.clone())
    };
    finish_study(a, &case.name, &refs, &rows, &out, &backends, &precisions).map(Ended::Done)
}

/// Rows of an earlier study.csv (for --replot).
fn read_rows(path: &Path, refs: &[Reference]) -> Result<Vec<Row>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e} (run the study first)", path.display()))?;
    let mut rows: Vec<Row> = Vec::new();
    for (n, l) in text.lines().enumerate().skip(1) {
        let c: Vec<&str> = l.split(',').collect();
        if c.len() < 19 {
            return Err(format!("{}:{}: expected 19 columns, found {}", path.display(), n + 1, c.len()));
        }
        let f = |k: usize| c[k].parse::<f64>().unwrap_or(f64::NAN);
        let (dp, backend, precision) = (f(1), c[2].to_string(), c[3].to_string());
        let k = refs.iter().position(|r| r.name == c[10]);
        let idx = match rows
            .iter()
            .position(|r| r.dp == dp && r.backend == backend && r.precision == precision)
        {
            Some(i) => i,
            None => {
                rows.push(Row {
                    dp,
                    backend,
                    precision,
                    particles: f(4) as usize,
                    steps: f(5) as u64,
                    wall: f(6),
                    cpu: f(7) * f(6),
                    particle_steps: f(8),
                    bond_updates: f(9),
                    results: refs.iter().map(|_| Err("not in study.csv".to_string())).collect(),
                    failed: c[18].starts_with("run failed").then(|| c[18].to_string()),
                });
                rows.len() - 1
            }
        };
        if let Some(k) = k {
            if c[14].is_empty() {
                rows[idx].results[k] = Err(c[18].to_string());
            } else {
                rows[idx].results[k] = Ok(Measured {
                    value: f(12),
                    target: f(13),
                    error: f(14),
                    worst_at: (!c[15].is_empty()).then(|| (f(15), f(16) as usize)),
                });
            }
        }
    }
    Ok(rows)
}

/// What decides a run's results: the case file's bytes, the variables, Dp,
/// backend and precision (not the threads). Written to `study.args` in the
/// run's directory; `--resume` reuses a run only when it matches.
fn run_key(a: &Args, dp: f64, backend: &str, precision: &str) -> Result<String, String> {
    let bytes = std::fs::read(&a.case).map_err(|e| format!("{}: {e}", a.case.display()))?;
    // FNV-1a of the case file.
    let hash = bytes
        .iter()
        .fold(0xcbf29ce484222325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3));
    Ok(format!(
        "case {} fnv1a {hash:016x}\n{}={dp:e}\nvars {}\nbackend {backend}\nprecision {precision}\n",
        a.case.display(),
        a.dp_var,
        a.vars.join(" ")
    ))
}

/// Runs every resolution, backend and precision.
/// Runs and measures every resolution, backend and precision; the rows so
/// far and why, when a run stopped early (the study stops with it).
fn run_all(
    a: &Args,
    case_name: &str,
    refs: &[Reference],
    out: &Path,
    stop: &lpmsph::solver::StopPolicy,
) -> Result<(Vec<Row>, Option<String>), String> {
    std::fs::create_dir_all(out.join("runs")).map_err(|e| format!("{}: {e}", out.display()))?;
    for stale in ["study.summary", "study.csv", "orders.csv", "error_vs_dp.png", "error_vs_wall.png"] {
        let _ = std::fs::remove_file(out.join(stale));
    }
    let (gencase, solver) = (sibling("gencase")?, sibling("lpmsph-solver")?);
    let study_start = std::time::Instant::now();
    let wall_max = lpmsph::solver::stop::parse_seconds("--wall-max", a.wall_max.as_deref())?;
    if refs.is_empty() {
        lpmsph::say!("{}: no <validation> references: the study reports cost only", a.case.display());
    }
    let mut rows = Vec::new();
    for &dp in &a.dp {
        for backend in &a.backends {
            for precision in &a.precisions {
                if backend == "gpu" && precision == "f64" {
                    lpmsph::say!("dp = {dp:e}: gpu f64 skipped (the GPU kernels are float32)");
                    continue;
                }
                let name = format!("dp{dp:e}_{backend}_{precision}");
                let dir = out.join("runs").join(&name);
                let key = run_key(a, dp, backend, precision)?;
                let key_file = dir.join("study.args");
                let same = a.resume && std::fs::read_to_string(&key_file).ok().as_deref() == Some(key.as_str());
                let finished = same && summary(&dir).is_ok_and(|s| summary_value(&s, "status").as_deref() == Some("completed"));
                let restart = same && !finished && dir.join(lpmsph::io::restart::FILE_NAME).exists();
                let gen = || -> Result<(), String> {
                    let mut g = Command::new(&gencase);
                    g.arg(&a.case)
                        .arg(&dir)
                        .arg("--quiet")
                        .arg("--var")
                        .arg(format!("{}={dp}", a.dp_var));
                    for v in &a.vars {
                        g.arg("--var").arg(v);
                    }
                    run_tool(&mut g, "gencase")?;
                    std::fs::write(&key_file, &key).map_err(|e| format!("{}: {e}", key_file.display()))
                };
                if !finished && !restart {
                    gen()?;
                }
                let solve = |restart: bool| {
                    let mut s = Command::new(&solver);
                    s.arg(&dir)
                        .args(["--quiet", "--backend", backend, "--precision", precision, "--threads"])
                        .arg(a.threads.to_string());
                    if restart {
                        s.arg("--restart");
                    }
                    if let Some(w) = wall_max {
                        let left = (w - study_start.elapsed().as_secs_f64()).max(0.0);
                        s.arg("--wall-max").arg(format!("{left:.3}"));
                    }
                    run_solver(&mut s, stop)
                };
                let solved = if finished {
                    lpmsph::say!("{name}: finished by an earlier study with the same settings: measured again");
                    Ok(())
                } else if restart {
                    lpmsph::say!("{name}: continuing from its Restart.bin");
                    match solve(true) {
                        Err(SolveError::Failed(e)) => {
                            lpmsph::say!("{name}: the restart failed ({e}): running it afresh");
                            gen()?;
                            solve(false)
                        }
                        r => r,
                    }
                } else {
                    solve(false)
                };
                // A run stopped by a signal or --wall-max (a batch job at its
                // time limit) stops the study too, its checkpoint kept.
                let solved = match solved {
                    Err(SolveError::Stopped(e)) => {
                        let why = format!("{name} stopped before its end ({e}); run the study again with --resume to continue it");
                        return Ok((rows, Some(why)));
                    }
                    Err(SolveError::Failed(e)) => Err(e),
                    Ok(()) => Ok(()),
                };
                if let Some(why) = stop.due() {
                    let why = format!("stopped after {name} by {why}; run the study again with --resume to continue");
                    return Ok((rows, Some(why)));
                }
                let mut row = Row {
                    dp,
                    backend: backend.clone(),
                    precision: precision.clone(),
                    particles: 0,
                    steps: 0,
                    wall: f64::NAN,
                    cpu: f64::NAN,
                    particle_steps: f64::NAN,
                    bond_updates: f64::NAN,
                    results: Vec::new(),
                    failed: None,
                };
                match solved {
                    Err(e) => {
                        lpmsph::say!("{name}: the solver failed: {e}");
                        row.failed = Some(e);
                    }
                    Ok(()) => {
                        let sm = summary(&dir)?;
                        // A coupled run: the fluid side (fluid, walls and the
                        // solid's particles as dummies) holds every particle;
                        // the throughput adds the fluid's to the solid's.
                        let fluid_side = summary_value(&sm, "fluid_side_particles").and_then(|v| v.parse::<f64>().ok());
                        row.particles = fluid_side.unwrap_or_else(|| num(&sm, "particles")) as usize;
                        row.steps = num(&sm, "steps") as u64;
                        // A continued run: the wall and CPU time of every segment.
                        let total = |k: &str, seg: &str| summary_value(&sm, k).map(|_| num(&sm, k)).unwrap_or_else(|| num(&sm, seg));
                        row.wall = total("wall_total_s", "wall_s");
                        row.cpu = total("cpu_total_s", "cpu_s");
                        row.particle_steps = num(&sm, "particle_steps_per_s")
                            + if fluid_side.is_some() {
                                num(&sm, "fluid_particle_steps_per_s")
                            } else {
                                0.0
                            };
                        row.bond_updates = num(&sm, "bond_updates_per_s");
                        row.results = measure_all(&refs, &dir, &dir);
                        let mut line = format!("{name}: {} particles, {} steps, {:.2} s", row.particles, row.steps, row.wall);
                        for (r, m) in refs.iter().zip(&row.results) {
                            match m {
                                Ok(m) => line.push_str(&format!("; {} error {:+.3} %", r.name, 100.0 * m.error)),
                                Err(e) => line.push_str(&format!("; {}: {e}", r.name)),
                            }
                        }
                        lpmsph::say!("{line}");
                    }
                }
                if a.clean {
                    let _ = std::fs::remove_dir_all(dir.join("data"));
                    let _ = std::fs::remove_dir_all(dir.join("vtk"));
                }
                rows.push(row);
                // Rewritten after every run: a study stopped half-way keeps what it measured.
                lpmsph::io::write_atomic(&out.join("study.csv"), csv_text(case_name, refs, &rows).as_bytes())
                    .map_err(|e| format!("{}: {e}", out.join("study.csv").display()))?;
            }
        }
    }
    Ok((rows, None))
}

/// Orders, plots and the summary of a study.
fn finish_study(
    a: &Args,
    case_name: &str,
    refs: &[Reference],
    rows: &[Row],
    out: &Path,
    backends: &[String],
    precisions: &[String],
) -> Result<bool, String> {
    let mut orders = String::from("reference,backend,precision,resolutions,observed_order\n");
    let mut order_lines = Vec::new();
    for (k, re) in refs.iter().enumerate() {
        for backend in backends {
            for precision in precisions {
                let (d, e): (Vec<f64>, Vec<f64>) = rows
                    .iter()
                    .filter(|r| &r.backend == backend && &r.precision == precision)
                    .filter_map(|r| match r.results.get(k) {
                        Some(Ok(m)) => Some((r.dp, m.error)),
                        _ => None,
                    })
                    .unzip();
                if d.is_empty() {
                    continue;
                }
                let p = observed_order(&d, &e);
                let shown = p.map(|p| format!("{p:.3}")).unwrap_or_else(|| "n/a".into());
                orders.push_str(&format!("{},{backend},{precision},{},{shown}\n", re.name, d.len()));
                order_lines.push(format!(
                    "{} ({backend} {precision}): observed order {shown} over {} resolutions",
                    re.name,
                    d.len()
                ));
            }
        }
    }
    lpmsph_postprocess::write_text(&out.join("orders.csv"), &orders)?;
    let mut made = Vec::new();
    if !refs.is_empty() {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| "cannot load the embedded DejaVu Sans font".to_string())?;
        let bands: Vec<(String, f64)> = refs.iter().filter_map(|r| r.tolerance.map(|t| (r.name.clone(), t))).collect();
        let by_dp = series(refs, rows, |r| r.dp);
        let by_wall = series(refs, rows, |r| r.wall);
        if !by_dp.is_empty() {
            plot(
                &out.join("error_vs_dp.png"),
                &format!("{case_name}: error against resolution"),
                "Dp [m]",
                &by_dp,
                &bands,
            )?;
            plot(
                &out.join("error_vs_wall.png"),
                &format!("{case_name}: error against run time"),
                "wall time [s]",
                &by_wall,
                &bands,
            )?;
            made.extend(["error_vs_dp.png", "error_vs_wall.png"]);
        }
    }
    let failed = rows.iter().filter(|r| r.failed.is_some()).count();
    let mut text = format!(
        "status {}\ncase {}\nfile {}\nruns {}\nfailed_runs {failed}\n",
        if failed == 0 { "completed" } else { "completed with failed runs" },
        case_name,
        a.case.display(),
        rows.len()
    );
    for l in &order_lines {
        text.push_str(&format!("order {l}\n"));
        lpmsph::say!("{l}");
    }
    lpmsph::io::write_atomic(&out.join("study.summary"), text.as_bytes()).map_err(|e| format!("{}: {e}", out.display()))?;
    lpmsph::say!(
        "wrote {}/{}orders.csv{}{}",
        out.display(),
        if a.replot { "" } else { "study.csv, " },
        if made.is_empty() { "" } else { ", " },
        made.join(", ")
    );
    Ok(failed == 0)
}

/// How a study ended.
enum Ended {
    /// Every run was measured; `false`: some failed.
    Done(bool),
    /// A run stopped early (a signal, `--wall-max`), and the study with it.
    Stopped(String),
}

fn main() -> ExitCode {
    let args = Args::parse();
    // SIGTERM and SIGINT reach the solver too (the same process group): the
    // study waits for its checkpoint instead of dying first.
    let stop = match lpmsph::solver::StopPolicy::with_signals(None) {
        Ok(p) => p,
        Err(e) => return lpmsph_postprocess::finish("lpmsph-study", Err(e)),
    };
    match run(&args, &stop) {
        Ok(Ended::Done(true)) => ExitCode::SUCCESS,
        Ok(Ended::Done(false)) => {
            eprintln!("lpmsph-study: error: some runs failed (see study.csv)");
            ExitCode::FAILURE
        }
        Ok(Ended::Stopped(why)) => {
            eprintln!("lpmsph-study: {why}");
            ExitCode::from(lpmsph::solver::EXIT_STOPPED)
        }
        Err(e) => lpmsph_postprocess::finish("lpmsph-study", Err(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::{key_points, short_e};

    #[test]
    fn log_axis_ticks_are_decades_or_the_data() {
        let data = [(5e-3, 0.15), (2.5e-3, 0.18), (1.25e-3, 0.19)];
        // Less than two decades inside the axis: the data's Dp, each once.
        assert_eq!(key_points(&data, 1.25e-3 / 1.3, 5e-3 * 1.3), vec![1.25e-3, 2.5e-3, 5e-3]);
        assert_eq!(key_points(&[(1e-3, 1.0), (1e-3, 2.0)], 5e-4, 2e-3), vec![1e-3]);
        // Two decades or more: the powers of ten.
        assert_eq!(key_points(&[(13.0, 0.1), (860.0, 0.2)], 10.0, 1100.0), vec![10.0, 100.0, 1000.0]);
        assert_eq!(short_e(1.25e-3), "1.25e-3");
        assert_eq!(short_e(5e-3), "5e-3");
        assert_eq!(short_e(100.0), "1e2");
        assert_eq!(short_e(857.378), "8.57e2");
    }
}
