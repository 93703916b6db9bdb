//! The solver's time loop.

use super::boundary::BoundarySetup;
use super::coupling::Coupling;
use super::outputs::{FractureWriter, ProbeWriter, ReactionWriter, RunWriter};
use crate::backend::cpu::CpuSolid;
use crate::backend::fluid::CoupledFluid;
use crate::backend::gpu::fluid::GpuFluid;
use crate::backend::gpu::{GpuContext, GpuSolid};
use crate::backend::{Damping, ForceInput, IntegrateInput, SolidBackend};
use crate::case::Case;
use crate::gen::select;
use crate::io::restart::{Restart, SolidLoop};
use crate::model::particles::SolidParticles;
use crate::model::real::Precision;
use crate::model::walls::WallParticles;
use crate::stages::{Stage, StagePlan};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Directory written by gencase (holds `case.xml` and `particles.lpm`).
    pub case_dir: PathBuf,
    /// Where outputs go (default: `case_dir`).
    pub out_dir: PathBuf,
    /// Arithmetic precision.
    pub precision: Precision,
    /// Worker threads (0 = all cores).
    pub threads: usize,
    /// No progress bar and only warnings.
    pub quiet: bool,
    /// Which backend runs the stages.
    pub backend: BackendChoice,
    /// Continue the run of `out_dir` from its restart file instead of
    /// starting afresh (see [`crate::io::restart`]).
    pub restart: bool,
    /// TimeMax to use instead of the case's \[s\] (to extend a run with
    /// `restart`, or to stop one early).
    pub time_max: Option<f64>,
    /// What stops the run before TimeMax with a checkpoint (signals,
    /// `--wall-max`; see [`super::stop`]).
    pub stop: super::stop::StopPolicy,
    /// Also write `Restart.bin` (alone: no snapshot, no CSV row) once this
    /// many seconds of wall time have passed since the last one, at the
    /// next point where a stop could be served (`--checkpoint-every`).
    pub checkpoint_every: Option<f64>,
}

/// `--backend`: where the stages run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BackendChoice {
    /// The CPU (rayon), in f32 or f64.
    Cpu,
    /// A GPU through wgpu (f32); an error when none can be opened.
    Gpu,
    /// The GPU when an adapter can be opened and the case runs there, else
    /// the CPU with a log line saying why.
    #[default]
    Auto,
}

impl BackendChoice {
    /// Parses `cpu`, `gpu` or `auto`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "cpu" => Some(Self::Cpu),
            "gpu" => Some(Self::Gpu),
            "auto" => Some(Self::Auto),
            _ => None,
        }
    }
}

/// Opens the backend the options ask for.
fn open_gpu(
    case: &Case,
    p: &SolidParticles,
    walls: &WallParticles,
    bc: &BoundarySetup,
    choice: BackendChoice,
) -> Result<Option<GpuSolid>, String> {
    let fallback = |why: String| -> Result<Option<GpuSolid>, String> {
        if choice == BackendChoice::Gpu {
            Err(format!("--backend gpu: {why}"))
        } else {
            log::info!("backend auto: {why}; running on the CPU");
            Ok(None)
        }
    };
    let ctx = match crate::backend::gpu::context::open_with(choice == BackendChoice::Gpu) {
        Ok(c) => std::sync::Arc::new(c),
        Err(e) => return fallback(e),
    };
    log_adapter(&ctx);
    match GpuSolid::new(ctx, case, p, walls, bc) {
        Ok(s) => {
            log::info!(
                "GPU memory: {:.1} MiB ({:.0} bytes per particle)",
                s.device_bytes() as f64 / (1 << 20) as f64,
                s.device_bytes() as f64 / p.len().max(1) as f64
            );
            Ok(Some(s))
        }
        Err(e) => fallback(e),
    }
}

fn log_adapter(ctx: &GpuContext) {
    log::info!("GPU adapter: {}", ctx.describe());
    log::info!("GPU limits: {}", ctx.describe_limits());
}

/// What a finished run reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Steps taken by this invocation (after the checkpoint of a restart).
    pub steps: u64,
    /// Final time \[s\].
    pub time: f64,
    /// Time step \[s\].
    pub dt: f64,
    /// Wall time of the time loop \[s\].
    pub wall: f64,
    /// Particles.
    pub particles: usize,
    /// Particle-bond pairs (each bond counted from both ends).
    pub particle_bonds: usize,
    /// Snapshots written.
    pub outputs: u32,
    /// Dynamic relaxation: converged (step, residual), if it did.
    pub converged: Option<(u64, f64)>,
    /// Last relative residual measured (NaN without relaxation).
    pub residual: f64,
    /// Why the run stopped before its TimeMax with a checkpoint (a signal,
    /// `--wall-max`), if it did.
    pub stopped: Option<String>,
}

impl RunSummary {
    /// Particle-bond updates per second.
    pub fn bond_updates_per_s(&self) -> f64 {
        self.particle_bonds as f64 * self.steps as f64 / self.wall.max(1e-12)
    }
}

/// The most worker threads per core `--threads` may ask for.
pub const MAX_THREADS_PER_CORE: usize = 16;

/// Reads a gencase directory and runs it; writes every output under `out_dir`.
pub fn run_case(opts: &RunOptions) -> Result<RunSummary, String> {
    // A summary from an earlier run must not survive a failed one.
    let _ = std::fs::remove_file(opts.out_dir.join("Run.summary"));
    let case_path = opts.case_dir.join("case.xml");
    let part_path = opts.case_dir.join("particles.lpm");
    if !case_path.exists() {
        return Err(format!(
            "{}: not found: is '{}' a directory written by gencase?",
            case_path.display(),
            opts.case_dir.display()
        ));
    }
    let mut case = crate::case::read_case(&case_path, &[]).map_err(|e| e.to_string())?;
    if let Some(t) = opts.time_max {
        if !(t > 0.0 && t.is_finite()) {
            return Err(format!("--time-max {t}: expected a positive time in seconds"));
        }
        case.exec.time_max = t;
    }
    let case = case;
    let all = crate::io::particle_file::read(&part_path).map_err(|e| e.to_string())?;
    let particles = &all.solid;
    // The solid's contact walls: the fixed ones. Walls that
    // follow a <motion> are the fluid's (PartFluid), and the coupling stops
    // a run whose solid reaches them (solver::coupling).
    let fixed_walls;
    let walls = match &case.fluid {
        Some(f) if !f.motion.is_empty() => {
            fixed_walls = all.walls.of_groups(|mk| !f.moves(mk));
            &fixed_walls
        }
        _ => &all.walls,
    };
    if let Some(r) = &case.resolved {
        if r.particles != particles.len() || r.bonds != particles.intact_bond_count() {
            return Err(format!(
                "{}: holds {} particles and {} bonds but {} records {} and {}: the two files come from different gencase runs",
                part_path.display(),
                particles.len(),
                particles.intact_bond_count(),
                case_path.display(),
                r.particles,
                r.bonds
            ));
        }
    }
    if let Some(m) = particles.material.iter().find(|&&m| m as usize >= case.materials.len()) {
        return Err(format!(
            "{}: material index {m} but the case defines {} materials",
            part_path.display(),
            case.materials.len()
        ));
    }
    std::fs::create_dir_all(&opts.out_dir).map_err(|e| format!("{}: cannot create output directory: {e}", opts.out_dir.display()))?;
    let resume = if opts.restart {
        Some(check_restart(&case, &all, opts)?)
    } else {
        None
    };
    let resume = resume.as_ref();
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let threads = if opts.threads == 0 { cores } else { opts.threads };
    // Far more threads than cores only slows the run (and 1e5 OS threads
    // take minutes to start): most likely a typo.
    if threads > MAX_THREADS_PER_CORE * cores {
        return Err(format!(
            "--threads {threads}: this machine has {cores} core(s); more than {MAX_THREADS_PER_CORE} threads per core ({}) is refused as a likely typo",
            MAX_THREADS_PER_CORE * cores
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} threads: {e}"))?;
    if !all.fluid.is_empty() && case.fluid.is_none() {
        return Err(format!("{}: fluid particles but no fluid in the case", part_path.display()));
    }
    // The walls are static: one file for ParaView beside the run's outputs.
    if !all.walls.is_empty() && std::fs::canonicalize(&opts.out_dir).ok() != std::fs::canonicalize(&opts.case_dir).ok() {
        crate::gen::summary::write_sites_vtu(&opts.out_dir.join("Walls.vtu"), &all.walls)?;
    }
    let coupled = match (&case.fluid, all.fluid.is_empty(), particles.is_empty()) {
        (Some(f), false, true) => return pool.install(|| super::fluid_run::run_fluid(&case, f, &all, opts, threads, resume)),
        (Some(f), false, false) => Some(f),
        _ => None,
    };
    let bc = BoundarySetup::new(&case, particles).map_err(|e| e.to_string())?;
    let coupling = || -> Result<Option<Coupling>, String> {
        match coupled {
            Some(f) => Ok(Some(Coupling::new(&case, f, &all, &opts.out_dir, resume)?)),
            None => Ok(None),
        }
    };
    let gpu = match (opts.backend, opts.precision) {
        (BackendChoice::Gpu, Precision::F64) => return Err(
            "--precision f64 runs on the CPU only (the GPU kernels are float32, which every GPU has): use --backend cpu or --precision f32"
                .into(),
        ),
        (BackendChoice::Cpu, _) | (BackendChoice::Auto, Precision::F64) => None,
        (choice, Precision::F32) => open_gpu(&case, particles, walls, &bc, choice)?,
    };
    // A coupled case on the GPU: the fluid on the solid's device.
    let (case_ref, all_ref, out_ref) = (&case, &all, &opts.out_dir);
    let gpu_coupling = |ctx: std::sync::Arc<GpuContext>| {
        move || -> Result<Option<Coupling<GpuFluid>>, String> {
            match coupled {
                Some(f) => Ok(Some(Coupling::with_fluid(case_ref, f, all_ref, out_ref, resume, |cpu| {
                    let mut g = GpuFluid::new(
                        ctx.clone(),
                        cpu.set,
                        cpu.kind.clone(),
                        cpu.pos.clone(),
                        cpu.rho.clone(),
                        cpu.mass.clone(),
                    )
                    .map_err(|e| format!("the GPU fluid of the coupled case: {e}"))?;
                    g.set_velocities(&cpu.vel)?;
                    if cpu.set.mdbc.is_some() {
                        g.set_normals(cpu.normals())?;
                    }
                    log::info!("fluid backend: {}", g.describe());
                    Ok(g)
                })?)),
                None => Ok(None),
            }
        }
    };
    pool.install(|| match (gpu, opts.precision) {
        (Some(g), _) if coupled.is_some() => {
            let make = gpu_coupling(g.shared_context());
            run_with(&case, particles, &bc, opts, g, "f32", Some(&make), resume)
        }
        (Some(g), _) => run_with(
            &case,
            particles,
            &bc,
            opts,
            g,
            "f32",
            None::<&dyn Fn() -> Result<Option<Coupling>, String>>,
            resume,
        ),
        (None, Precision::F32) => run_with(
            &case,
            particles,
            &bc,
            opts,
            CpuSolid::<f32>::new(&case, particles, walls, &bc, threads),
            "f32",
            Some(&coupling),
            resume,
        ),
        (None, Precision::F64) => run_with(
            &case,
            particles,
            &bc,
            opts,
            CpuSolid::<f64>::new(&case, particles, walls, &bc, threads),
            "f64",
            Some(&coupling),
            resume,
        ),
    })
}

/// Reads the restart file of `opts.out_dir` and checks that it belongs to
/// this case and can go on.
fn check_restart(case: &Case, all: &crate::model::walls::CaseParticles, opts: &RunOptions) -> Result<Restart, String> {
    let r = crate::io::restart::read(&opts.out_dir)?;
    let file = opts.out_dir.join(crate::io::restart::FILE_NAME);
    let n_fluid = all.fluid.len() + all.walls.len() + all.solid.len();
    let solid_n = r.solid.as_ref().map(|s| s.state.u.len());
    let fluid_n = r.fluid.as_ref().map(|f| f.state.pos.len());
    let want_solid = (!all.solid.is_empty()).then_some(all.solid.len());
    let want_fluid = (!all.fluid.is_empty()).then_some(n_fluid);
    if r.case != case.name || solid_n != want_solid || fluid_n != want_fluid {
        return Err(format!(
            "{}: written by a run of case '{}' with {} solid and {} fluid-side particles, but this is case '{}' with {} and {}: --restart continues the run of the same gencase output",
            file.display(),
            r.case,
            solid_n.unwrap_or(0),
            fluid_n.unwrap_or(0),
            case.name,
            want_solid.unwrap_or(0),
            want_fluid.unwrap_or(0)
        ));
    }
    if let Some(s) = &r.solid {
        let want = match opts.precision {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        };
        if s.precision != want {
            return Err(format!(
                "{}: the run was in {} and this one would be in {want}: continue it with --precision {}",
                file.display(),
                s.precision,
                s.precision
            ));
        }
    }
    if let (Some(s), Some(f)) = (&r.solid, &r.fluid) {
        if f.forces.len() != s.state.u.len() {
            return Err(format!(
                "{}: {} hydrodynamic forces for {} solid particles: the file is corrupt",
                file.display(),
                f.forces.len(),
                s.state.u.len()
            ));
        }
    }
    let eps = 1e-9 * r.solid.as_ref().map(|s| s.dt).unwrap_or(1e-12 * case.exec.time_max.abs());
    if r.time >= case.exec.time_max - eps {
        return Err(format!(
            "{}: the run already reached t = {:e} s, TimeMax = {:e} s: nothing to continue (give a later --time-max to extend it)",
            file.display(),
            r.time,
            case.exec.time_max
        ));
    }
    log::info!(
        "restart: continuing the run of {} from t = {:e} s (output {})",
        opts.out_dir.display(),
        r.time,
        r.outputs
            .max(r.fluid.as_ref().map(|f| f.pvd.len() as u32).unwrap_or(0))
            .saturating_sub(1)
    );
    Ok(r)
}

/// Materials that some `<solid>` uses.
pub fn used_materials(case: &Case) -> impl Iterator<Item = &crate::model::material::Material> {
    case.materials
        .iter()
        .enumerate()
        .filter(|(i, _)| case.solids.iter().any(|s| s.material == *i))
        .map(|(_, m)| m)
}

/// The time step the case will use and the stable bound.
pub fn time_step(case: &Case) -> (f64, f64) {
    let dt_crit = used_materials(case)
        .map(|m| m.lattice_constants(case.dp).dt_crit)
        .fold(f64::INFINITY, f64::min);
    (case.exec.dt_fixed.unwrap_or(case.exec.dt_safety * dt_crit), dt_crit)
}

#[allow(clippy::too_many_arguments)]
fn run_with<B: SolidBackend, F: CoupledFluid>(
    case: &Case,
    p: &SolidParticles,
    bc: &BoundarySetup,
    opts: &RunOptions,
    mut solid: B,
    precision: &str,
    coupling: Option<&dyn Fn() -> Result<Option<Coupling<F>>, String>>,
    resume: Option<&Restart>,
) -> Result<RunSummary, String> {
    let resume_solid = resume.map(|r| r.solid_loop(&opts.out_dir)).transpose()?;
    let plan = StagePlan::for_case(case);
    let (mut dt, dt_crit) = time_step(case);
    // The fluid of a coupled case; its step may shorten the solid's.
    let mut fsi = match coupling {
        Some(make) => make()?,
        None => None,
    };
    if let Some(c) = fsi.as_mut() {
        if case.exec.dt_fixed.is_none() {
            let fitted = c.fit_solid_dt(dt);
            if fitted < dt {
                log::info!(
                    "coupling: solid dt {dt:.4e} s -> {fitted:.4e} s, a whole fraction of the fluid's acoustic step, so the fluid is not held to the solid's step"
                );
            }
            dt = fitted;
        }
        c.set_solid_dt(dt);
        c.set_constraints(bc);
    }
    let c_max = used_materials(case).map(|m| m.c_longitudinal()).fold(0.0, f64::max);
    log::info!(
        "case '{}': {} particles, {} bonds, dp = {:e} m",
        case.name,
        p.len(),
        p.intact_bond_count(),
        p.dp
    );
    log::info!("stages: {plan}");
    log::info!("backend: {}", solid.describe());
    let solid_steps = (case.exec.time_max / dt).ceil();
    let steps_text = if solid_steps < 1e9 {
        format!("{solid_steps:.0}")
    } else {
        format!("{solid_steps:.3e}")
    };
    log::info!(
        "dt = {dt:.4e} s ({:.3} x the stable {dt_crit:.4e} s), TimeMax = {:e} s ({steps_text} steps), TimeOut = {:e} s",
        dt / dt_crit,
        case.exec.time_max,
        case.exec.time_out
    );
    if solid_steps > 1e9 {
        log::warn!(
            "TimeMax / dt = {solid_steps:.3e} steps: at 1e8 particle-bond updates/s this run would take {:.1e} s; check E, rho, Dp and TimeMax",
            solid_steps * p.particle_bond_count() as f64 / 1e8
        );
    }
    if dt > dt_crit {
        log::warn!("the forced time step Dt = {dt:e} s exceeds the stable bound {dt_crit:e} s: expect the health checks to stop the run");
    }
    let particle_bonds = p.particle_bond_count();

    if let Some(s) = resume_solid {
        if s.dt != dt {
            return Err(format!(
                "{}: the run used the time step {:e} s, this case gives {dt:e} s: it comes from another set-up of the case",
                opts.out_dir.join(crate::io::restart::FILE_NAME).display(),
                s.dt
            ));
        }
    }
    let files = resume.map(|r| r.files.as_slice());
    let mut writer = match resume {
        Some(r) => RunWriter::resume(&opts.out_dir, r)?,
        None => RunWriter::new(&opts.out_dir).map_err(|e| format!("{}: cannot prepare outputs: {e}", opts.out_dir.display()))?,
    };

    // Probes: nearest particle of each point.
    let probe_idx: Vec<usize> = case
        .probes
        .iter()
        .flat_map(|pr| pr.points.iter())
        .map(|q| {
            select(
                p,
                &crate::case::Selection {
                    near: Some(q.pos),
                    ..Default::default()
                },
            )[0]
        })
        .collect();
    // Reactions of the kinematic boundary conditions (velocity, fixed).
    let reaction_bcs: Vec<usize> = case
        .boundaries
        .iter()
        .enumerate()
        .filter(|(_, b)| b.kind.constrained() != [false, false])
        .map(|(i, _)| i)
        .collect();
    let mut reactions = if reaction_bcs.is_empty() {
        None
    } else {
        let info: Vec<_> = reaction_bcs
            .iter()
            .map(|&b| {
                let m = &bc.members[b];
                let t = case.materials[p.material[m[0]] as usize].thickness;
                (
                    case.boundaries[b].name.clone(),
                    case.boundaries[b].selection.face,
                    m.len() as f64 * case.dp * t,
                )
            })
            .collect();
        Some(ReactionWriter::new(&opts.out_dir, info, files)?)
    };
    let mut fracture_log = FractureWriter::new(&opts.out_dir, plan.has(Stage::Fracture), files)?;
    let mut failures = FailureTally::default();
    let mut probes = match &case.probes {
        Some(pr) => {
            let info: Vec<_> = pr
                .points
                .iter()
                .zip(&probe_idx)
                .map(|(q, &i)| (q.name.clone(), q.pos, i, p.pos[i]))
                .collect();
            Some(ProbeWriter::new(&opts.out_dir, &info, files)?)
        }
        None => None,
    };
    let probe_interval = case.probes.as_ref().map(|p| p.interval).unwrap_or(0.0);

    let total_steps = (case.exec.time_max / dt).ceil() as u64;
    let bar = if !opts.quiet && std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(total_steps);
        b.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps ({eta} left) {msg}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        Some(b)
    } else {
        None
    };

    let relax = case.relaxation.clone();
    // Fixed damping, or adaptive (the backend updates it after every force stage).
    let damping_mode = match relax.as_ref() {
        None => Damping::Fixed(0.0),
        Some(r) => match r.coefficient {
            Some(c) => Damping::Fixed(c),
            None => Damping::Adaptive {
                initial: 0.0,
                max: 0.5 / dt,
            },
        },
    };
    let mut residual = f64::NAN;
    let mut converged = None;
    // Convergence of dynamic relaxation needs both a small force residual and a
    // stationary displacement norm: slow modes (bending) keep creeping while the
    // residual is already small. In f32 the residual has a rounding floor; a
    // residual that stopped improving counts as at the floor.
    let (mut best_residual, mut stale_checks) = (f64::INFINITY, 0u32);
    let mut mu2_history: std::collections::VecDeque<f64> = std::collections::VecDeque::new();
    const WINDOW: u32 = 20;
    const STATIONARY: f64 = 1e-6;
    let eps = 1e-9 * dt;
    let mut t = 0.0f64;
    let mut step: u64 = 0;
    let mut next_out = 0.0f64;
    let mut next_probe = 0.0f64;
    let start = Instant::now();
    let cpu_start = process_cpu_seconds();

    let tables = |t: f64| bc.tables(case, t);
    let force_input = |t: f64, step: u64, reductions: bool| {
        let tb = tables(t);
        ForceInput {
            loads: tb.loads,
            masks: tb.masks,
            gravity: case.gravity,
            damping: damping_mode,
            reductions,
            step,
        }
    };
    let integrate_input = |t: f64, kick: f64, drift: f64| {
        let tb = tables(t);
        IntegrateInput {
            kick,
            drift,
            masks: tb.masks,
            velocity: tb.velocity,
        }
    };

    if resume_solid.is_none() && !case.initial_velocities.is_empty() {
        let v: Vec<[f64; 2]> = (0..p.len())
            .map(|i| {
                case.initial_velocities
                    .iter()
                    .find(|iv| iv.mk == p.mk[i])
                    .map(|iv| iv.velocity)
                    .unwrap_or([0.0; 2])
            })
            .collect();
        solid.set_state(&vec![[0.0; 2]; p.len()], &v);
    }
    if resume_solid.is_none() {
        solid.bond_sums();
        solid.bond_force(&force_input(0.0, 0, false));
        if plan.has(Stage::Collision) {
            solid.collide(dt);
        }
    }
    let health_every = 200u64;
    // Something did work on the body since the last output (gravity always does).
    let mut driven = case.gravity != [0.0, 0.0] || fsi.is_some();
    // The loads of the last force stage are non-zero.
    let mut loaded = bc.tables(case, 0.0).loads.iter().any(|f| f[0] != 0.0 || f[1] != 0.0);
    let mut energy = EnergyWatch::default();
    let mut failures_at_output = 0usize;
    // Wall and CPU time of the earlier segments of a restarted run.
    let (mut wall0, mut cpu0) = (0.0, 0.0);
    if let (Some(s), Some(r)) = (resume_solid, resume) {
        solid.restore(&s.state)?;
        (t, step, next_out, next_probe) = (r.time, s.step, s.next_out, s.next_probe);
        (driven, loaded) = (s.driven, s.loaded);
        failures.total = s.failures_total as usize;
        failures.first = s.first_failure.map(|(t, st, i)| (t, st, i as usize));
        failures_at_output = s.failures_at_output as usize;
        energy = EnergyWatch {
            reference: s.energy_reference,
            max_seen: s.energy_max,
        };
        (residual, best_residual, stale_checks) = (s.residual, s.best_residual, s.stale_checks);
        mu2_history = s.mu2_history.iter().copied().collect();
        (wall0, cpu0) = (r.wall, r.cpu);
    }
    let step0 = step;
    let progress = super::outputs::Progress::new(t, case.exec.time_max);
    // The first pass of a restarted run starts right after the output of
    // its checkpoint: probes, reactions, the first half kick and the output
    // are done.
    let mut resumed = resume_solid.is_some();
    // Why the run stops early (a signal, --wall-max), once it does.
    let mut stopped: Option<String> = None;
    // When Restart.bin was last written (--checkpoint-every).
    let mut last_checkpoint = Instant::now();
    loop {
        let finished = t >= case.exec.time_max - eps || converged.is_some();
        let skip = std::mem::take(&mut resumed);
        let sync_due = fsi.as_ref().is_some_and(|c| c.due(step));
        // Where the state is written exactly (a synchronisation of a
        // coupled run, any step of a solid-only one; super::stop), after
        // one step at least, so that every invocation makes progress: a
        // stop request is served there by an output, and a checkpoint
        // between outputs is written there.
        let exact_point = !skip && step > step0 && (fsi.is_none() || sync_due);
        if stopped.is_none() && !finished && exact_point {
            stopped = opts.stop.due();
        }
        let output_due = step == 0 || t >= next_out - eps || finished || stopped.is_some();
        let output_due = output_due && !skip;
        // A checkpoint between outputs (--checkpoint-every): Restart.bin
        // alone, no snapshot and no rows.
        let checkpoint_due =
            !output_due && exact_point && opts.checkpoint_every.is_some_and(|s| last_checkpoint.elapsed().as_secs_f64() >= s);
        let probe_due = !skip && plan.has(Stage::Probes) && (probe_interval == 0.0 || t >= next_probe - eps);
        if probe_due {
            let samples = solid.sample(&probe_idx);
            probes.as_mut().expect("probes exist").write(t, &samples)?;
            while next_probe <= t + eps && probe_interval > 0.0 {
                next_probe += probe_interval;
            }
        }
        if let Some(rw) = reactions.as_mut() {
            if probe_due || output_due {
                let rows: Vec<[f64; 2]> = reaction_bcs
                    .iter()
                    .map(|&b| {
                        let f = solid.internal_forces(&bc.members[b]);
                        // The support holds the particles against the body: -sum F_int.
                        f.iter().fold([0.0, 0.0], |a, x| [a[0] - x[0], a[1] - x[1]])
                    })
                    .collect();
                rw.write(t, &rows)?;
            }
        }
        if !skip && (output_due || sync_due || checkpoint_due) {
            // Velocity at the integer time for the output, the checkpoint or
            // the fluid, then the second half kick.
            solid.integrate(&integrate_input(t, if step == 0 { 0.0 } else { 0.5 * dt }, 0.0));
        }
        if output_due || checkpoint_due {
            let h = solid.health();
            if let Some(i) = h.non_finite {
                return Err(diagnose_non_finite(case, p, i, t, step, &writer));
            }
            check_speed(&h, c_max, p, t, step, &writer)?;
            record_failures(&mut solid, &mut failures, dt, p, &mut fracture_log)?;
            let damping = solid.damping();
            let t_fields = Instant::now();
            let (fields, energies) = solid.fields();
            log::debug!("fields computed in {:.3} s", t_fields.elapsed().as_secs_f64());
            // The solid's part of this output's restart file (u, v and the
            // bond masks from the fields just read).
            let solid_checkpoint = solid.checkpoint(&fields);
            let fluid = if checkpoint_due {
                fsi.as_mut().map(|c| c.checkpoint())
            } else {
                // Energy may only grow through work: loads, gravity, imposed
                // velocities; failures (a broken bond with T < 0 can release
                // non-local energy) also reset the reference.
                let quiet = !driven && failures.total == failures_at_output;
                if let Err((e0, t0)) = energy.check(energies.kinetic + energies.strain, t, quiet) {
                    return Err(format!(
                    "health check failed at step {step}, t = {t:.6e} s: the total energy (kinetic + strain) grew from {e0:.6e} J at t = {t0:.6e} s to {:.6e} J (+{:.2} %) with no load, gravity or imposed velocity acting and no particle failing: the time integration is unstable; usually the time step is above the stable bound (a forced Dt, or DtSafety > 1) or the collision factor K is extreme. Last good snapshot: {}",
                    energies.kinetic + energies.strain,
                    100.0 * ((energies.kinetic + energies.strain) / e0 - 1.0),
                    last(&writer)
                ));
                }
                // The second half kick after the output still uses this step's
                // forces: a load in them does work in the next interval.
                driven = case.gravity != [0.0, 0.0] || loaded || fsi.is_some();
                failures_at_output = failures.total;
                writer.output(
                    p,
                    fields,
                    energies,
                    t,
                    step,
                    dt,
                    residual,
                    damping,
                    wall0 + start.elapsed().as_secs_f64(),
                    precision,
                )?;
                log::info!(
                    "output {:4}: t = {t:.6e} s, step {step}, kinetic {:.4e} J, strain {:.4e} J{}{}",
                    writer.outputs - 1,
                    energies.kinetic,
                    energies.strain,
                    if relax.is_some() {
                        format!(", residual {residual:.3e}")
                    } else {
                        String::new()
                    },
                    progress.line(t)
                );
                while next_out <= t + eps {
                    next_out += case.exec.time_out;
                }
                match fsi.as_mut() {
                    Some(c) => Some(c.output(wall0 + start.elapsed().as_secs_f64())?),
                    None => None,
                }
            };
            // The checkpoint of this output: everything the loop needs to
            // go on from here, and the length of every CSV.
            let t_checkpoint = Instant::now();
            if let Some(pw) = probes.as_mut() {
                pw.flush()?;
            }
            if let Some(rw) = reactions.as_mut() {
                rw.flush()?;
            }
            fracture_log.flush()?;
            if let Some(c) = fsi.as_mut() {
                c.finish()?;
            }
            let restart = Restart {
                case: case.name.clone(),
                time: t,
                wall: wall0 + start.elapsed().as_secs_f64(),
                cpu: cpu0 + cpu_start.zip(process_cpu_seconds()).map(|(a, b)| b - a).unwrap_or(f64::NAN),
                outputs: writer.outputs,
                pvd: writer.pvd().to_vec(),
                files: super::outputs::csv_lengths(&opts.out_dir)?,
                solid: Some(SolidLoop {
                    step,
                    dt,
                    precision: precision.to_string(),
                    next_out,
                    next_probe,
                    driven,
                    loaded,
                    failures_total: failures.total as u64,
                    failures_at_output: failures_at_output as u64,
                    first_failure: failures.first.map(|(t, s, i)| (t, s, i as u64)),
                    energy_reference: energy.reference,
                    energy_max: energy.max_seen,
                    residual,
                    best_residual,
                    stale_checks,
                    mu2_history: mu2_history.iter().copied().collect(),
                    state: solid_checkpoint,
                }),
                fluid,
            };
            crate::io::restart::write(&opts.out_dir, &restart)?;
            log::debug!("Restart.bin written in {:.3} s", t_checkpoint.elapsed().as_secs_f64());
            last_checkpoint = Instant::now();
            if output_due && (finished || stopped.is_some()) {
                break;
            }
        }
        if let (true, Some(c)) = (sync_due, fsi.as_mut()) {
            // The fluid moves on to the next output at most.
            let target = next_out.min(case.exec.time_max) - eps;
            let mut s_out = (target / dt).ceil().max(step as f64 + 1.0) as u64;
            while s_out > step + 1 && (s_out - 1) as f64 * dt >= target {
                s_out -= 1;
            }
            while (s_out as f64) * dt < target {
                s_out += 1;
            }
            c.sync(&mut solid, step, s_out - step)?;
        }
        if skip || output_due || sync_due || checkpoint_due {
            let ii = integrate_input(t + 0.5 * dt, 0.5 * dt, dt);
            driven |= ii.velocity.iter().any(|v| v[0] != 0.0 || v[1] != 0.0);
            solid.integrate(&ii);
        } else {
            let ii = integrate_input(t + 0.5 * dt, dt, dt);
            driven |= ii.velocity.iter().any(|v| v[0] != 0.0 || v[1] != 0.0);
            solid.integrate(&ii);
        }
        t = (step + 1) as f64 * dt;
        step += 1;
        solid.bond_sums();
        let want = relax.as_ref().is_some_and(|r| step % r.check_every as u64 == 0);
        let fi = force_input(t, step, want);
        loaded = fi.loads.iter().any(|f| f[0] != 0.0 || f[1] != 0.0);
        driven |= loaded;
        let red = solid.bond_force(&fi);
        if plan.has(Stage::Collision) {
            solid.collide(dt);
        }
        if plan.has(Stage::Fracture) {
            solid.fracture();
        }
        if let Some(r) = &relax {
            if want {
                residual = if red.reference2 > 0.0 {
                    (red.residual2 / red.reference2).sqrt()
                } else if red.residual2 == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                };
                if residual < 0.9 * best_residual {
                    best_residual = residual;
                    stale_checks = 0;
                } else {
                    stale_checks += 1;
                }
                mu2_history.push_back(red.m_u2);
                if mu2_history.len() > WINDOW as usize + 1 {
                    mu2_history.pop_front();
                }
                let window_steps = WINDOW as usize * r.check_every;
                let stationary = mu2_history.len() == WINDOW as usize + 1 && (red.m_u2 - mu2_history[0]).abs() <= STATIONARY * red.m_u2;
                if r.stop && converged.is_none() {
                    if stationary && residual < r.tolerance {
                        converged = Some((step, residual));
                        log::info!(
                                "dynamic relaxation converged at step {step} (t = {t:.6e} s): residual {residual:.3e} < {:.1e}, displacement norm stationary to {STATIONARY:.0e} over {window_steps} steps",
                                r.tolerance
                            );
                    } else if stationary && stale_checks >= WINDOW && best_residual < 1e-2 {
                        converged = Some((step, residual));
                        log::info!(
                                "dynamic relaxation reached the {} rounding floor at step {step} (t = {t:.6e} s): residual {residual:.3e} (tolerance {:.1e}) has not improved for {window_steps} steps and the displacement norm is stationary to {STATIONARY:.0e}",
                                precision,
                                r.tolerance
                            );
                    }
                }
            }
        }
        if step % health_every == 0 {
            if let Some(e) = solid.fault() {
                return Err(format!(
                    "the backend failed at step {step}, t = {t:.6e} s: {e}. Last good snapshot: {}",
                    last(&writer)
                ));
            }
            let h = solid.health();
            if let Some(i) = h.non_finite {
                return Err(diagnose_non_finite(case, p, i, t, step, &writer));
            }
            record_failures(&mut solid, &mut failures, dt, p, &mut fracture_log)?;
            check_speed(&h, c_max, p, t, step, &writer)?;
        }
        if let Some(b) = &bar {
            b.set_position(step);
            if relax.is_some() {
                b.set_message(format!("residual {residual:.2e}"));
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if let Some(pw) = probes.as_mut() {
        pw.flush()?;
    }
    if let Some(rw) = reactions.as_mut() {
        rw.flush()?;
    }
    record_failures(&mut solid, &mut failures, dt, p, &mut fracture_log)?;
    if let Some(e) = solid.fault() {
        return Err(format!("the backend failed by the end of the run: {e}"));
    }
    fracture_log.flush()?;
    if let Some(c) = fsi.as_mut() {
        c.finish()?;
    }
    let (total_failed, first_failure) = (failures.total, failures.first);
    let wall = start.elapsed().as_secs_f64();
    if let (Some(r), None, None) = (&relax, converged, &stopped) {
        if r.stop {
            log::warn!(
                "dynamic relaxation did not converge by TimeMax = {:e} s: last residual {residual:.3e} (tolerance {:.1e})",
                case.exec.time_max,
                r.tolerance
            );
        }
    }
    let summary = RunSummary {
        steps: step - step0,
        time: t,
        dt,
        wall,
        particles: p.len(),
        particle_bonds,
        outputs: writer.outputs,
        converged,
        residual,
        stopped: stopped.clone(),
    };
    let cpu_used = match (cpu_start, process_cpu_seconds()) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let cpu = cpu_used.map(|c| format!("{c:.3}")).unwrap_or_else(|| "NaN".to_string());
    let text = format!(
        "status completed\ncase {}\nbackend {}\nparticles {}\nparticle_bonds {}\nsteps {}\ntime {:e}\ndt {:e}\nwall_s {:.3}\ncpu_s {cpu}\nparticle_steps_per_s {:.4e}\nbond_updates_per_s {:.4e}\nrelaxation {}\nresidual {:e}\nfailed_particles {}\nfirst_fracture {}\n{}",
        case.name,
        solid.describe(),
        p.len(),
        particle_bonds,
        step,
        t,
        dt,
        wall,
        p.len() as f64 * (step - step0) as f64 / wall.max(1e-12),
        summary.bond_updates_per_s(),
        match (&relax, converged) {
            (None, _) => "none".to_string(),
            (Some(_), Some((s, r))) => format!("converged at step {s} with residual {r:e}"),
            (Some(_), None) => "not converged".to_string(),
        },
        residual,
        total_failed,
        match first_failure {
            Some((t, s, i)) => format!("t {t:e} step {s} particle {i}"),
            None => "none".to_string(),
        },
        resume
            .map(|r| crate::io::restart::summary_lines(r, step0, wall, cpu_used))
            .unwrap_or_default()
    );
    let text = match &fsi {
        Some(c) => text + &c.summary_lines(wall),
        None => text,
    };
    // Run.summary marks a complete run: a stopped one has none, and says so.
    match &stopped {
        None => {
            crate::io::write_atomic(&opts.out_dir.join("Run.summary"), text.as_bytes()).map_err(|e| format!("Run.summary: {e}"))?;
            log::info!(
                "done: {} steps in {wall:.2} s ({:.3e} particle-bond updates/s)",
                step - step0,
                summary.bond_updates_per_s()
            );
        }
        Some(why) => super::stop::log_stop(why, t, step, &opts.out_dir, &last(&writer)),
    }
    Ok(summary)
}

/// Failures counted so far and the first one (time, step, particle).
#[derive(Default)]
struct FailureTally {
    total: usize,
    first: Option<(f64, u64, usize)>,
}

/// Moves the failures the backend found since the last call to Fracture.csv
/// (one row per step, at the time of the step's force stage).
fn record_failures<B: SolidBackend>(
    solid: &mut B,
    tally: &mut FailureTally,
    dt: f64,
    p: &SolidParticles,
    log: &mut FractureWriter,
) -> Result<(), String> {
    let failed = solid.take_failures();
    for chunk in failed.chunk_by(|a, b| a.0 == b.0) {
        let step = chunk[0].0;
        let t = step as f64 * dt;
        let idx: Vec<usize> = chunk.iter().map(|e| e.1).collect();
        tally.total += idx.len();
        if tally.first.is_none() {
            let i = idx[0];
            tally.first = Some((t, step, i));
            log::info!(
                "first fracture at t = {t:.6e} s (step {step}): particle {i} (mk {}) at x = {:.5e}, z = {:.5e} m",
                p.mk[i],
                p.pos[i][0],
                p.pos[i][1]
            );
        }
        log.write(t, step, &idx, tally.total, p)?;
    }
    Ok(())
}

/// CPU time (user + system, all threads) of this process so far, from
/// `/proc/self/stat` (Linux; clock ticks of 1/100 s); `None` elsewhere.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces) in parentheses.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Relative growth of the total energy that the health check tolerates while
/// nothing does work: the leapfrog energy measured at output times oscillates
/// by (omega dt)^2-sized amounts, well below this for the cases here.
pub const ENERGY_GROWTH_TOLERANCE: f64 = 0.01;

/// Watches the total energy across outputs: while nothing does work on the
/// body it must not grow beyond [`ENERGY_GROWTH_TOLERANCE`] of its value at
/// the start of the quiet stretch.
#[derive(Default)]
struct EnergyWatch {
    /// Energy and time at the start of the current quiet stretch.
    reference: Option<(f64, f64)>,
    /// Largest energy seen (sets the absolute floor of the test).
    max_seen: f64,
}

impl EnergyWatch {
    /// `quiet`: nothing did work since the previous output. `Err` gives the
    /// reference energy and its time when the energy grew.
    fn check(&mut self, e: f64, t: f64, quiet: bool) -> Result<(), (f64, f64)> {
        self.max_seen = self.max_seen.max(e.abs());
        match (quiet, self.reference) {
            (true, Some((e0, t0))) => {
                if e > e0 * (1.0 + ENERGY_GROWTH_TOLERANCE) + 1e-9 * self.max_seen {
                    return Err((e0, t0));
                }
            }
            _ => self.reference = Some((e, t)),
        }
        Ok(())
    }
}

/// Stops the run when a particle moves faster than the fastest wave.
fn check_speed(h: &crate::backend::Health, c_max: f64, p: &SolidParticles, t: f64, step: u64, w: &RunWriter) -> Result<(), String> {
    let (vmax, i) = (h.max_speed, h.fastest);
    if vmax > c_max {
        return Err(format!(
            "health check failed at step {step}, t = {t:.6e} s: particle {i} (mk {}, at x = {:.4e}, z = {:.4e} m) moves at {vmax:.4e} m/s, faster than the P-wave speed {c_max:.4e} m/s; usually the time step is above the stable bound or a load is far beyond what the material can carry. Last good snapshot: {}",
            p.mk[i],
            p.pos[i][0],
            p.pos[i][1],
            last(w)
        ));
    }
    Ok(())
}

fn last(w: &RunWriter) -> String {
    w.last_snapshot
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "none".into())
}

fn diagnose_non_finite(case: &Case, p: &SolidParticles, i: usize, t: f64, step: u64, w: &RunWriter) -> String {
    format!(
        "health check failed at step {step}, t = {t:.6e} s: particle {i} (mk {}, at x = {:.4e}, z = {:.4e} m) has a NaN or infinite displacement/velocity; usually the time step is above the stable bound (DtSafety, Dt) or a material constant is extreme (case {}). Last good snapshot: {}",
        p.mk[i], p.pos[i][0], p.pos[i][1], case.name, last(w)
    )
}
