//! `gencase CASE.xml OUTDIR`: validates a case, builds its particles, bonds and
//! cracks, and writes `OUTDIR/particles.lpm`, `OUTDIR/case.xml` (resolved),
//! `OUTDIR/initial.vtu` and `OUTDIR/removed_bonds.vtu`.

use clap::Parser;
use lpmsph::case::parse_case_tree;
use lpmsph::fracture::crack_fronts;
use lpmsph::gen::{build_case_particles, summary};
use lpmsph::solver::boundary::BoundarySetup;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Builds the particles of an lpmsph case.
#[derive(Parser, Debug)]
#[command(version, about = "XML case -> particles, bonds, cracks (lpmsph)")]
struct Args {
    /// The case file (XML).
    case: PathBuf,
    /// Output directory (created if missing).
    outdir: PathBuf,
    /// Override a variable of <casedef><vars> or a DualSPHysics <newvar>/<newvarcte>, e.g. --var dp=2e-5 (repeatable).
    #[arg(long = "var", value_name = "NAME=VALUE")]
    vars: Vec<String>,
    /// The particle spacing, replacing <definition dp> (GenCase's -dp:, for files that write dp as a number); same as --var @dp=VALUE.
    #[arg(long, value_name = "METRES")]
    dp: Option<String>,
    /// Print only errors.
    #[arg(long)]
    quiet: bool,
}

fn run(args: &Args) -> Result<(), String> {
    let mut overrides = Vec::new();
    for v in &args.vars {
        let (k, val) = v.split_once('=').ok_or_else(|| format!("--var {v}: expected NAME=VALUE"))?;
        overrides.push((k.trim().to_string(), val.trim().to_string()));
    }
    if let Some(dp) = &args.dp {
        overrides.push((lpmsph::case::DP_OVERRIDE.to_string(), dp.trim().to_string()));
    }
    let file = args.case.display().to_string();
    let text = std::fs::read_to_string(&args.case).map_err(|e| format!("{file}: cannot read case file: {e}"))?;
    let dir = args.case.parent().map(Path::to_path_buf).unwrap_or_default();
    let (case, tree) = parse_case_tree(&text, &file, &dir, &overrides).map_err(|e| e.to_string())?;
    let all = build_case_particles(&case).map_err(|e| e.to_string())?;
    let particles = &all.solid;
    let bc = BoundarySetup::new(&case, particles).map_err(|e| e.to_string())?;
    let (dt, mut dt_crit) = lpmsph::solver::run::time_step(&case);
    let fluid = match &case.fluid {
        Some(f) if !all.fluid.is_empty() => Some(lpmsph::solver::fluid_run::resolve(&case, f, &all)?),
        _ => None,
    };
    if particles.is_empty() {
        // Fluid only: the resolved step is the fluid's initial CFL h / c0.
        if let (Some(r), Some(f)) = (&fluid, &case.fluid) {
            dt_crit = f.constants.cfl * r.h / r.c0;
        }
    }
    let fronts = crack_fronts(&case, particles);
    let removed = summary::removed_bonds(particles);
    summary::check_out_dir(&args.outdir)?;
    std::fs::create_dir_all(&args.outdir).map_err(|e| format!("{}: cannot create: {e}", args.outdir.display()))?;
    // Stale outputs of an earlier run would look like results of this one.
    for stale in [
        "Run.summary",
        "Run.log",
        "Run.csv",
        "Part.pvd",
        "SIF.csv",
        "Validation.csv",
        "Probes.csv",
        "Walls.vtu",
        "Fluid.vtu",
        "initial.vtu",
        "removed_bonds.vtu",
        "RunFluid.csv",
        "PartFluid.pvd",
        "Gauges.csv",
    ] {
        let _ = std::fs::remove_file(args.outdir.join(stale));
    }
    // An earlier resolved case would make a half-written directory look
    // complete; it is written again last (unless it is the input itself).
    let resolved = args.outdir.join("case.xml");
    if std::fs::canonicalize(&resolved).ok() != std::fs::canonicalize(&args.case).ok() {
        let _ = std::fs::remove_file(&resolved);
    }
    for sub in ["data", "vtk"] {
        let _ = std::fs::remove_dir_all(args.outdir.join(sub));
    }
    for old in std::fs::read_dir(&args.outdir).into_iter().flatten().flatten() {
        let n = old.file_name().to_string_lossy().into_owned();
        if n.starts_with("Probe_") && n.ends_with(".csv") {
            let _ = std::fs::remove_file(old.path());
        }
    }
    let w = |r: Result<(), String>| r;
    w(lpmsph::io::particle_file::write(&args.outdir.join("particles.lpm"), &all).map_err(|e| format!("{}: {e}", args.outdir.display())))?;
    if !particles.is_empty() {
        w(summary::write_initial_vtu(&args.outdir.join("initial.vtu"), particles))?;
        w(summary::write_removed_bonds_vtu(
            &args.outdir.join("removed_bonds.vtu"),
            particles,
            &removed,
        ))?;
    }
    // mDBC: the walls' normals, for a look in ParaView (Glyph) before the
    // run, as DualSPHysics' CfgInit_Normals.vtk.
    let mdbc_normals = match (&case.fluid, &fluid) {
        (Some(f), Some(r)) if f.options.mdbc.is_some() => {
            let g = lpmsph::solver::fluid_run::ghost_vectors(f, &all, r.h, case.dp);
            Some(g[all.fluid.len()..all.fluid.len() + all.walls.len()].to_vec())
        }
        _ => None,
    };
    for (sites, file) in [(&all.walls, "Walls.vtu"), (&all.fluid, "Fluid.vtu")] {
        if sites.is_empty() {
            continue;
        }
        match (&mdbc_normals, file) {
            (Some(g), "Walls.vtu") => w(summary::write_walls_with_normals_vtu(&args.outdir.join(file), sites, g))?,
            _ => w(summary::write_sites_vtu(&args.outdir.join(file), sites))?,
        }
    }
    let xml = summary::resolved_case_xml(&tree, &case.name, &dir, particles.len(), particles.intact_bond_count(), dt_crit);
    // The resolved case is written last: a directory without it is incomplete.
    lpmsph::io::write_atomic(&args.outdir.join("case.xml"), xml.as_bytes()).map_err(|e| format!("{}: {e}", args.outdir.display()))?;
    // What the reader left out (even with --quiet: they are warnings),
    // once the case is built: a failed run prints its one error line only.
    for w in &case.warnings {
        eprintln!("gencase: warning: {w}");
    }
    if !args.quiet {
        lpmsph::say!("gencase: case '{}' -> {}", case.name, args.outdir.display());
        if !particles.is_empty() || all.fluid.is_empty() {
            lpmsph::say!(
                "  dp = {:e} m, {} particles, {} bonds ({} removed by cracks)",
                case.dp,
                particles.len(),
                particles.intact_bond_count(),
                removed.len()
            );
        }
        if let (Some(r), Some(f)) = (&fluid, &case.fluid) {
            lpmsph::say!(
                "  fluid: {} particles (dp = {:e} m), h = {:.4e} m, c0 = {:.3} m/s, hswl = {:.4} m, rhop0 = {}, gamma = {}, B = {:.4e} Pa, CFL {}, initial dt ~ {:.3e} s",
                all.fluid.len(),
                case.dp,
                r.h,
                r.c0,
                r.hswl,
                f.constants.rhop0,
                f.constants.gamma,
                r.c0 * r.c0 * f.constants.rhop0 / f.constants.gamma,
                f.constants.cfl,
                f.constants.cfl * r.h / r.c0
            );
        }
        let motion = case.fluid.as_ref().map_or(&[][..], |f| &f.motion[..]);
        for o in motion {
            let n = all.walls.mk.iter().filter(|&&m| m == o.mk).count();
            if let Some(lpmsph::case::motion::MoveKind::WavePiston(w)) = o.moves.first().map(|m| &m.kind) {
                lpmsph::say!(
                    "  {n} wall particles of mk {} are a wave paddle (<wavepaddles><piston>, from t = {} s): H = {} m, T = {} s, depth {} m, k = {:.4} 1/m (L = {:.4} m, kh = {:.4}), stroke S0 = {:.6} m (first order)",
                    o.mk,
                    o.start,
                    w.height,
                    w.period,
                    w.depth,
                    w.k,
                    2.0 * std::f64::consts::PI / w.k,
                    w.k * w.depth,
                    2.0 * w.a1
                );
                continue;
            }
            lpmsph::say!(
                "  {n} wall particles of mk {} move (<motion>: {} movement(s) from t = {} s)",
                o.mk,
                o.moves.len(),
                o.start
            );
        }
        if let Some(g) = &mdbc_normals {
            let with = g.iter().filter(|n| **n != [0.0; 2]).count();
            lpmsph::say!(
                "  mDBC: {with} of {} wall particles have a ghost node (Walls.vtu: Normal, to the boundary, and Ghost, to the ghost node); the others stay DBC",
                all.walls.len()
            );
        }
        for b in case.fluid.as_ref().map_or(&[][..], |f| &f.floatings[..]) {
            let n = all.walls.mk.iter().filter(|&&m| m == b.mk).count();
            let mass = b.mass_of(n, case.dp);
            lpmsph::say!(
                "  {n} wall particles of mk {} are a floating body (<floatings>): mass {mass:.6e} kg per metre{}",
                b.mk,
                b.fixed_words()
            );
        }
        if !all.walls.is_empty() {
            let moving = all
                .walls
                .mk
                .iter()
                .filter(|&&m| case.fluid.as_ref().is_some_and(|f| f.moves(m)))
                .count();
            lpmsph::say!(
                "  {} wall particles ({}; {})",
                all.walls.len(),
                if moving == 0 {
                    "fixed".to_string()
                } else {
                    format!("{} fixed, {moving} moving", all.walls.len() - moving)
                },
                if !all.fluid.is_empty() {
                    "the fluid's dynamic boundary"
                } else if case.collision.is_some() {
                    "the solid meets them through the pin-ball contact of <collisions>"
                } else {
                    "no <collisions>: the solid passes through them"
                }
            );
        }
        for (m, mat) in case.materials.iter().enumerate() {
            let c = mat.lattice_constants(case.dp);
            let count = particles.material.iter().filter(|&&x| x as usize == m).count();
            lpmsph::say!(
                "  material '{}': {count} particles, {}, k1 = {:.4e}, k2 = {:.4e}, T = {:.4e} N/m, c_L = {:.1} m/s, dt_crit = {:.4e} s",
                mat.name,
                mat.plane.name(),
                c.k1,
                c.k2,
                c.t,
                mat.c_longitudinal(),
                c.dt_crit
            );
        }
        for (b, m) in case.boundaries.iter().zip(&bc.members) {
            lpmsph::say!("  boundary '{}' ({}): {} particles", b.name, b.kind.element(), m.len());
        }
        for f in &fronts {
            lpmsph::say!(
                "  crack '{}' ({}): start ({:e}, {:e}), tip ({:e}, {:e}) m on the lattice, {} crack-front particle(s)",
                f.crack.name,
                f.crack.method.name(),
                f.crack.start[0],
                f.crack.start[1],
                f.crack.tip[0],
                f.crack.tip[1],
                f.particles.len()
            );
        }
        if !particles.is_empty() {
            lpmsph::say!(
                "  dt = {dt:.4e} s ({:.3} x stable), {} steps to TimeMax = {:e} s",
                dt / dt_crit,
                (case.exec.time_max / dt).ceil(),
                case.exec.time_max
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gencase: error: {e}");
            ExitCode::FAILURE
        }
    }
}
