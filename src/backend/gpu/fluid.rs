//! GPU backend of the WCSPH fluid: the algorithm of
//! [`crate::backend::cpu_fluid::CpuFluid`] (same formulas, same order of
//! stages) as WGSL kernels (`kernels/sph_*.wgsl`) in float32, with positions
//! relative to the domain origin and densities stored as rho - rho0.
//!
//! A step is a fixed list of dispatches, recorded without any host value:
//! cell list (pressures and atomic counts, prefix sum, scatter, per-cell
//! order), SPS stresses (laminar+SPS only), interaction, the variable dt
//! (a reduction kept on the device), predictor, the cell list and interaction
//! again, corrector with the exclusions; with Verlet (`Integrator::Verlet`)
//! cell list, interaction, dt and the Verlet update with the exclusions
//! (`kernels/sph_verlet.wgsl`). Many steps go in one submission; the
//! device logs each step's dt, so the host reads the dt sequence, the step
//! count, the exclusion counts and a DtMin collapse in one small readback
//! ([`GpuFluid::sync`]). [`GpuFluid::advance`] runs until a target time: the
//! host sends the time left and the device stops starting steps once it has
//! elapsed, so the steps taken are the CPU loop's (step until t >= target).
//!
//! Solid dummies (coupled cases, `FluidKind::Solid`, one contiguous range)
//! are treated as `CpuFluid` treats them: the kernels that need it get the
//! range as pipeline overrides (`SOLID_A`, `SOLID_B`; nothing changes in a
//! case without dummies), a dummy partner has the mass m_i of the fluid
//! particle in every pair term and in the SPS velocity gradient, the dummies
//! move with the velocity the host sets ([`GpuFluid::set_solid_motion`]),
//! the interaction writes the fluid's force on each dummy, and the corrector
//! sums dt times it into an impulse buffer read back by
//! [`GpuFluid::take_impulse`]. [`GpuFluid::step_with`] lets the host choose
//! the step from the variable dt.

use super::fluid_kernels::{self as fk, binding, FluidParams, SphKernel, FS_LOG, LOG_CAP};
use super::params::WORKGROUP;
use super::pipeline::Pipe;
use super::GpuContext;
use crate::backend::cpu_fluid::{Exclusion, FluidKind, FluidSettings, Integrator, VerletPrevious};
use crate::backend::fluid::FluidState;
use crate::stages::sph::{DampingZones, DensityDiffusion, KernelKind, ShiftMode, ShiftSums, SlipMode, Viscosity, MAX_DAMPING_ZONES};
use std::sync::Arc;

/// Smagorinsky constant and Blin's CI of the SPS model (the values of
/// `CpuFluid`'s private constants, DualSPHysics').
pub const SPS_CS: f64 = 0.12;
/// Blin's CI of the SPS model.
pub const SPS_CI: f64 = 0.0066;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    Cells,
    Scan,
    Scatter,
    CellSort,
    /// mDBC walls (a case with `FluidSettings::mdbc` only).
    Mdbc,
    Sps,
    Interaction,
    /// The symplectic corrector's interaction with the shifting sums (a
    /// symplectic case with shifting only; there `Interaction`, at the
    /// start of the step, goes without them).
    InteractionShift,
    Dt,
    Predictor,
    Corrector,
    Verlet,
}

/// What a [`GpuFluid::sync`] found on the device.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidSync {
    /// Steps taken since the start.
    pub steps: u64,
    /// Simulated time \[s\] (f64 sum of the device's f32 steps).
    pub time: f64,
    /// Time step of the last step \[s\].
    pub last_dt: f64,
    /// Excluded fluid particles by reason (domain, density, non-finite).
    pub excluded: [usize; 3],
}

/// Fluid and boundary particles on a GPU (float32).
pub struct GpuFluid {
    ctx: Arc<GpuContext>,
    set: FluidSettings,
    kind: Vec<FluidKind>,
    mass: Vec<f64>,
    n: usize,
    ncells: usize,
    sps: bool,
    wg_n: [u32; 2],
    wg_c: [u32; 2],
    buffers: Vec<wgpu::Buffer>,
    params_buf: wgpu::Buffer,
    bg1: wgpu::BindGroup,
    pipes: Vec<(Stage, Pipe)>,
    /// Cumulative time after each step (times[s - 1] after step s).
    times: Vec<f64>,
    time: f64,
    last_dt: f64,
    excluded: [usize; 3],
    /// Steps recorded on the device but not yet read back (at most LOG_CAP).
    queued: usize,
    collapsed: Option<String>,
    bytes: u64,
    /// The solid dummies are particles solid_range.0..solid_range.1.
    solid_range: (usize, usize),
    /// Exclusions restored by [`GpuFluid::restore`] (their step on the
    /// device is unknown; empty otherwise).
    prior_exclusions: Vec<Option<(Exclusion, f64)>>,
    /// Verlet: the buffers one step back (vel0, rho0) hold the state of the
    /// step before (false at the start, after a restore without them, or
    /// after new velocities: the next step first copies the current state).
    primed: bool,
    /// mDBC: [`GpuFluid::set_normals`] gave some wall a ghost node.
    normals: bool,
    /// mDBC in a case with solid dummies (moving walls, floating bodies):
    /// the kernels keep the dummies' own velocities (binding::MOTION).
    solid_mdbc: bool,
    /// Each particle's floating body (0 none, k + 1 body k; empty without
    /// floating bodies), kept in the upper bits of its INFO word.
    body: Vec<u32>,
}

/// Word of the device's fluid state that counts the steps (FS_STEPS of sph_common.wgsl).
const FS_STEPS_WORD: usize = 2;
/// Word of the device's fluid state that makes the next Verlet step an
/// Euler step (FS_EULER of sph_common.wgsl).
const FS_EULER_WORD: usize = 11;

/// A particle's INFO word (sph_common.wgsl): bit 0 fluid, bits 1-2 the
/// exclusion (`why`, 0 none); a fluid particle's upper bits hold the step
/// of its exclusion (written by the kernels), a floating body's particle's
/// its body k + 1 (from `body`, empty without floating bodies).
fn info_word(kind: FluidKind, body: &[u32], i: usize, why: u32) -> u32 {
    let fluid = (kind == FluidKind::Fluid) as u32;
    let b = if body.is_empty() { 0 } else { body[i] };
    fluid | (why << 1) | (b << 3)
}

fn dispatch_dims(items: usize, max_dim: u32) -> [u32; 2] {
    let total = (items as u32).div_ceil(WORKGROUP).max(1);
    let wx = total.min(max_dim);
    [wx, total.div_ceil(wx)]
}

impl GpuFluid {
    /// Uploads fluid and boundary particles (the inputs of `CpuFluid::new`);
    /// `Err` when the device cannot hold them or the kernels do not build.
    pub fn new(
        ctx: Arc<GpuContext>,
        set: FluidSettings,
        kind: Vec<FluidKind>,
        pos: Vec<[f64; 2]>,
        rho: Vec<f64>,
        mass: Vec<f64>,
    ) -> Result<Self, String> {
        Self::with_bodies(ctx, set, kind, pos, rho, mass, Vec::new())
    }

    /// [`Self::new`] with floating bodies' contact: `body[i]` is k + 1 for
    /// a particle of floating body k, 0 for any other (empty: none), as
    /// `CpuFluid::set_bodies`; the contact pairs are compiled into the
    /// interaction (override CONTACT) only when some particle floats.
    pub fn with_bodies(
        ctx: Arc<GpuContext>,
        set: FluidSettings,
        kind: Vec<FluidKind>,
        pos: Vec<[f64; 2]>,
        rho: Vec<f64>,
        mass: Vec<f64>,
        body: Vec<u32>,
    ) -> Result<Self, String> {
        let n = pos.len();
        if kind.len() != n || rho.len() != n || mass.len() != n || !(body.is_empty() || body.len() == n) {
            return Err(format!(
                "GpuFluid: {n} positions but {} kinds, {} densities, {} masses, {} body entries",
                kind.len(),
                rho.len(),
                mass.len(),
                body.len()
            ));
        }
        if body.iter().zip(&kind).any(|(b, k)| *b != 0 && *k != FluidKind::Solid) {
            return Err("GpuFluid: only solid dummies belong to floating bodies".into());
        }
        let body = if body.iter().any(|&b| b != 0) { body } else { Vec::new() };
        let c = &set.sph;
        let (lo, hi) = set.domain;
        let size = c.kernel.support();
        let mut nxz = [0, 1].map(|d| (((hi[d] - lo[d]) / size).floor() as usize + 1).max(1));
        for d in (0..2).filter(|&d| set.periodic.along(d)) {
            if set.periodic.origin[d] != lo[d] || set.periodic.length[d] != hi[d] - lo[d] {
                return Err("GpuFluid: a period must span the domain along its axis".into());
            }
            nxz[d] = set.periodic.cells(d, size)?;
        }
        let ncells = nxz[0] * nxz[1];
        let lim = &ctx.limits;
        let max_bind = lim.max_storage_buffer_binding_size as u64;
        let widest = (16 * n as u64).max(4 * (ncells as u64 + 1));
        if widest > max_bind || widest > lim.max_buffer_size {
            return Err(format!(
                "{n} fluid particles and {ncells} cells need {} MiB storage bindings; this GPU allows {} MiB",
                widest >> 20,
                max_bind >> 20
            ));
        }
        let first = kind.iter().position(|&k| k == FluidKind::Solid).unwrap_or(n);
        let count = kind.iter().filter(|&&k| k == FluidKind::Solid).count();
        if !kind[first..first + count].iter().all(|&k| k == FluidKind::Solid) {
            return Err("GpuFluid: the solid dummies must be contiguous".into());
        }
        let solid_range = (first, first + count);
        // mDBC with moving walls or floating bodies: the dummies' own
        // velocities are kept apart from the no-slip ones (binding::MOTION).
        let solid_mdbc = set.mdbc.is_some() && count > 0;
        let sps = matches!(c.viscosity, Viscosity::LaminarSps(_));
        let e = &c.eos;
        let (visc, visco) = match c.viscosity {
            Viscosity::Artificial(a) => (0, a),
            Viscosity::LaminarSps(nu) | Viscosity::Laminar(nu) => (1, nu),
        };
        let (diff, delta) = match c.diffusion {
            DensityDiffusion::None => (0, 0.0),
            DensityDiffusion::Molteni(d) => (1, d),
            DensityDiffusion::Fourtakas(d) => (2, d),
        };
        let h = c.kernel.h;
        let prm = FluidParams {
            n: n as u32,
            ncells: ncells as u32,
            nx: nxz[0] as u32,
            nz: nxz[1] as u32,
            cell: size as f32,
            h: h as f32,
            ad: c.kernel.ad as f32,
            inv_w_dp: c.kernel.inv_w_dp as f32,
            kernel: (c.kernel.kind == KernelKind::Cubic) as u32,
            visc,
            diff,
            log_cap: LOG_CAP as u32,
            rho0: e.rho0 as f32,
            gamma: e.gamma as f32,
            c0: e.c0 as f32,
            b: e.b as f32,
            visco: visco as f32,
            visco_bound: c.visco_bound_factor as f32,
            delta: delta as f32,
            g: c.g as f32,
            gravity: set.gravity.map(|x| x as f32),
            cfl: set.cfl as f32,
            dt_min: set.dt_min as f32,
            domain: [(hi[0] - lo[0]) as f32, (hi[1] - lo[1]) as f32],
            rho_min: (set.rho_limits.0 - e.rho0) as f32,
            rho_max: (set.rho_limits.1 - e.rho0) as f32,
            sps_k: (SPS_CS * set.dp).powi(2) as f32,
            sps_ci: (SPS_CI * set.dp * set.dp) as f32,
            eta2: (0.01 * h * h) as f32,
            inv_gamma: e.inv_gamma as f32,
            shift_coef_h: set.shifting.map_or(0.0, |s| (s.coef * h) as f32),
            shift_tfs: set.shifting.map_or(0.0, |s| s.tfs as f32),
            shift_max: (0.1 * set.dp) as f32,
            shift_mode: match set.shifting.map(|s| s.mode) {
                None => 0,
                Some(ShiftMode::NoBound) => 1,
                Some(ShiftMode::NoFixed) => 2,
                Some(ShiftMode::Full) => 3,
            },
            damp_n: set.damping.zones().len() as u32,
            dt_fixed: set.dt_fixed.map_or(0.0, |d| d as f32),
            peri: set.periodic.length.map(|l| l as f32),
            damp: damping_rows(&set.damping, lo),
        };

        let dev = &ctx.device;
        static BUILD: std::sync::Mutex<()> = std::sync::Mutex::new(());
        let _guard = BUILD.lock().unwrap_or_else(|e| e.into_inner());
        let scope = dev.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let mut bytes = 0u64;
        let n64 = n as u64;
        let sizes: [(&str, u64); binding::COUNT_ALL] = [
            ("pos", 8 * n64),
            ("vel", 8 * n64),
            ("rho", 4 * n64),
            ("mass", 4 * n64),
            ("info", 4 * n64),
            ("pos0", 8 * n64),
            ("vel0", 8 * n64),
            ("rho0", 4 * n64),
            ("press", 4 * n64),
            ("ace", 16 * n64),
            ("tau", if sps { 16 * n64 } else { 16 }),
            ("cell", 4 * n64),
            ("rank", 4 * n64),
            ("count", 4 * ncells as u64),
            ("start", 4 * (ncells as u64 + 1)),
            ("order", 4 * n64),
            ("fstate", 4 * (FS_LOG + LOG_CAP) as u64),
            ("impulse", 8 * (solid_range.1 - solid_range.0) as u64),
            ("shift", if set.shifting.is_some() { 16 * n64 } else { 16 }),
            ("normal", if set.mdbc.is_some() { 8 * n64 } else { 16 }),
            (
                "motion",
                if solid_mdbc {
                    8 * (solid_range.1 - solid_range.0) as u64
                } else {
                    16
                },
            ),
        ];
        let buffers: Vec<wgpu::Buffer> = sizes
            .iter()
            .map(|&(label, size)| {
                let size = size.max(16).next_multiple_of(16);
                bytes += size;
                dev.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            })
            .collect();
        let params_buf = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("fluid params"),
            size: std::mem::size_of::<FluidParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(format!("the GPU has not enough memory for {n} fluid particles: {e}"));
        }
        let q = &ctx.queue;
        for b in &buffers {
            q.write_buffer(b, 0, &vec![0u8; b.size() as usize]);
        }
        let pos32: Vec<[f32; 2]> = pos.iter().map(|p| [(p[0] - lo[0]) as f32, (p[1] - lo[1]) as f32]).collect();
        let rho32: Vec<f32> = rho.iter().map(|r| (r - e.rho0) as f32).collect();
        let mass32: Vec<f32> = mass.iter().map(|&m| m as f32).collect();
        let info: Vec<u32> = (0..n).map(|i| info_word(kind[i], &body, i, 0)).collect();
        q.write_buffer(&buffers[binding::POS as usize], 0, bytemuck::cast_slice(&pos32));
        q.write_buffer(&buffers[binding::RHO as usize], 0, bytemuck::cast_slice(&rho32));
        q.write_buffer(&buffers[binding::MASS as usize], 0, bytemuck::cast_slice(&mass32));
        q.write_buffer(&buffers[binding::INFO as usize], 0, bytemuck::cast_slice(&info));
        q.write_buffer(&params_buf, 0, bytemuck::bytes_of(&prm));

        let bg1_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("fluid uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bg1 = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fluid uniforms"),
            layout: &bg1_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: params_buf.as_entire_binding(),
            }],
        });
        // The solid dummies' range, compiled into the kernels that treat
        // them apart (only in a case that has them).
        type Constants = Vec<(&'static str, f64)>;
        let solid_c: Constants = if count > 0 {
            vec![("SOLID_A", first as f64), ("SOLID_B", (first + count) as f64)]
        } else {
            Vec::new()
        };
        let with =
            |extra: &[(&'static str, f64)]| -> Vec<(&'static str, f64)> { extra.iter().copied().chain(solid_c.iter().copied()).collect() };
        // Shifting, compiled into the interaction and the step's update.
        let shift_c: &[(&'static str, f64)] = if set.shifting.is_some() { &[("SHIFT", 1.0)] } else { &[] };
        let sps_c: Constants = if sps { vec![("SPS", 1.0)] } else { Vec::new() };
        let with_shift = |extra: &[(&'static str, f64)]| -> Constants { with(&[extra, shift_c].concat()) };
        // Damping zones, compiled into the step's last update.
        let damp_c: &[(&'static str, f64)] = if set.damping.is_empty() { &[] } else { &[("DAMP", 1.0)] };
        let with_shift_damp = |extra: &[(&'static str, f64)]| -> Constants { with_shift(&[extra, damp_c].concat()) };
        // The interaction's own switches: SPS, and the floating bodies' contact pairs.
        let mut inter_c = sps_c.clone();
        if !body.is_empty() {
            inter_c.push(("CONTACT", 1.0));
        }
        let motion_c: Constants = if solid_mdbc { vec![("SOLID_MDBC", 1.0)] } else { Vec::new() };
        let mut wanted: Vec<(Stage, SphKernel, Constants)> = vec![
            (Stage::Cells, fk::SPH_CELLS, Vec::new()),
            (Stage::Scan, fk::SPH_SCAN, Vec::new()),
            (Stage::Scatter, fk::SPH_SCATTER, Vec::new()),
            (Stage::CellSort, fk::SPH_CELL_SORT, Vec::new()),
            // With shifting, Verlet's one interaction sums for the shift; the
            // symplectic step's first one does not (InteractionShift below).
            (
                Stage::Interaction,
                fk::SPH_INTERACTION,
                if matches!(set.integrator, Integrator::Verlet { .. }) {
                    with_shift(&inter_c)
                } else {
                    with(&inter_c)
                },
            ),
            (Stage::Dt, fk::SPH_DT, Vec::new()),
        ];
        // Only the update of the case's integrator is built.
        match set.integrator {
            Integrator::Symplectic => {
                wanted.push((Stage::Predictor, fk::SPH_INTEGRATE, with(&motion_c)));
                wanted.push((
                    Stage::Corrector,
                    fk::SPH_INTEGRATE,
                    with_shift_damp(&[&[("CORRECTOR", 1.0)], &motion_c[..]].concat()),
                ));
                if set.shifting.is_some() {
                    wanted.push((Stage::InteractionShift, fk::SPH_INTERACTION, with_shift(&inter_c)));
                }
            }
            Integrator::Verlet { steps } => {
                wanted.push((
                    Stage::Verlet,
                    fk::SPH_VERLET,
                    with_shift_damp(&[&[("VERLET_STEPS", f64::from(steps.max(1)))], &motion_c[..]].concat()),
                ));
            }
        }
        if sps {
            wanted.insert(4, (Stage::Sps, fk::SPH_SPS, with(&[])));
        }
        if let Some(m) = set.mdbc {
            let mut c: Constants = vec![("MDBC_THRESHOLD", m.threshold)];
            if m.slip == SlipMode::NoSlip {
                c.push(("NOSLIP", 1.0));
            }
            c.extend(motion_c.iter().copied());
            wanted.push((Stage::Mdbc, fk::SPH_MDBC, with(&c)));
        }
        let scope = dev.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipes = wanted
            .into_iter()
            .map(|(s, k, consts)| (s, build_pipe(dev, &k, &consts, &bg1_layout, &buffers)))
            .collect();
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(format!("GPU fluid kernels failed to build: {e}"));
        }
        let max_dim = lim.max_compute_workgroups_per_dimension;
        let mut f = Self {
            wg_n: dispatch_dims(n, max_dim),
            wg_c: dispatch_dims(ncells, max_dim),
            ctx,
            set,
            kind,
            mass,
            n,
            ncells,
            sps,
            buffers,
            params_buf,
            bg1,
            pipes,
            times: Vec::new(),
            time: 0.0,
            last_dt: 0.0,
            excluded: [0; 3],
            queued: 0,
            collapsed: None,
            bytes,
            solid_range,
            prior_exclusions: Vec::new(),
            primed: false,
            normals: false,
            solid_mdbc,
            body,
        };
        f.arm(f32::INFINITY);
        Ok(f)
    }

    /// Number of particles (fluid and boundary, excluded ones included).
    pub fn len(&self) -> usize {
        self.n
    }

    /// True without particles.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The settings it was built with.
    pub fn settings(&self) -> &FluidSettings {
        &self.set
    }

    /// Kind of each particle.
    pub fn kind(&self) -> &[FluidKind] {
        &self.kind
    }

    /// Masses.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// Simulated time \[s\] at the last sync.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken at the last sync.
    pub fn steps(&self) -> u64 {
        self.times.len() as u64
    }

    /// Time step of the last step \[s\] (0 before the first).
    pub fn last_dt(&self) -> f64 {
        self.last_dt
    }

    /// Excluded fluid particles by reason (domain, density, non-finite) at the last sync.
    pub fn excluded_counts(&self) -> [usize; 3] {
        self.excluded
    }

    /// Cells of the cell list (size 2h over the domain).
    pub fn cells(&self) -> usize {
        self.ncells
    }

    /// Device memory of the fluid's buffers \[bytes\].
    pub fn device_bytes(&self) -> u64 {
        self.bytes + self.params_buf.size()
    }

    /// Names of the kernels built (stage file names; with the symplectic
    /// step `sph_integrate` twice: predictor and corrector, and with
    /// shifting `sph_interaction` twice: the corrector's sums for the
    /// shift; with Verlet `sph_verlet` instead).
    pub fn built_kernels(&self) -> Vec<&'static str> {
        self.pipes.iter().map(|(s, _)| stage_kernel(*s).name).collect()
    }

    /// One line for logs: backend, precision, adapter.
    pub fn describe(&self) -> String {
        format!(
            "gpu f32 fluid{}{}{}, {}",
            if self.sps { " (laminar+SPS)" } else { "" },
            if self.set.shifting.is_some() { " (shifting)" } else { "" },
            if self.set.damping.is_empty() { "" } else { " (damping zones)" },
            self.ctx.describe()
        )
    }

    /// The context this fluid runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    fn buf(&self, b: u32) -> &wgpu::Buffer {
        &self.buffers[b as usize]
    }

    /// Clears a stop and sets the time the next steps may take.
    fn arm(&mut self, remain: f32) {
        let fs = self.buf(binding::FSTATE);
        let q = &self.ctx.queue;
        // Words 7-11: elapsed, its compensation, time left, stop flag, no
        // forced Euler step.
        q.write_buffer(fs, 28, bytemuck::cast_slice(&[0.0f32, 0.0, remain, 0.0, 0.0]));
    }

    fn pipe(&self, s: Stage) -> &Pipe {
        &self.pipes.iter().find(|(k, _)| *k == s).expect("stage built").1
    }

    fn dispatch(&self, pass: &mut wgpu::ComputePass<'_>, s: Stage) {
        let p = self.pipe(s);
        pass.set_pipeline(&p.pipeline);
        pass.set_bind_group(0, &p.bg0, &[]);
        pass.set_bind_group(1, &self.bg1, &[]);
        let wg = match s {
            Stage::Scan | Stage::Dt => [1, 1],
            Stage::CellSort => self.wg_c,
            _ => self.wg_n,
        };
        pass.dispatch_workgroups(wg[0], wg[1], 1);
    }

    /// Cell list and interaction at the current state; `for_shift`: the
    /// interaction whose shifting sums move the particles (the symplectic
    /// corrector's; Verlet's one interaction sums them in any case);
    /// `mdbc`: the mDBC walls' correction first (the interaction at the
    /// start of a step, as `CpuFluid::interact`).
    fn record_interaction(&self, pass: &mut wgpu::ComputePass<'_>, for_shift: bool, mdbc: bool) {
        for s in [Stage::Cells, Stage::Scan, Stage::Scatter, Stage::CellSort] {
            self.dispatch(pass, s);
        }
        // With moving walls the pass also saves their own velocities
        // (binding::MOTION), which the step moves them with.
        if mdbc && (self.normals || self.solid_mdbc) {
            self.dispatch(pass, Stage::Mdbc);
        }
        if self.sps {
            self.dispatch(pass, Stage::Sps);
        }
        let shifting_pass = for_shift && self.pipes.iter().any(|(k, _)| *k == Stage::InteractionShift);
        let stage = if shifting_pass {
            Stage::InteractionShift
        } else {
            Stage::Interaction
        };
        self.dispatch(pass, stage);
    }

    /// Records what `record` dispatches in one compute pass named `label`
    /// and submits it (no wait).
    fn submit_pass(&self, label: &str, record: impl FnOnce(&mut wgpu::ComputePass<'_>)) {
        let mut enc = self
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(label),
                timestamp_writes: None,
            });
            record(&mut pass);
        }
        self.ctx.queue.submit([enc.finish()]);
    }

    fn verlet(&self) -> bool {
        matches!(self.set.integrator, Integrator::Verlet { .. })
    }

    /// Verlet: before a step, when the buffers one step back do not hold
    /// the state of the step before, copies the current velocities and
    /// densities into them (DualSPHysics' VelrhopM1 = Velrhop at the start).
    fn prime(&mut self) {
        if !self.verlet() || self.primed {
            return;
        }
        let mut enc = self.ctx.device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("verlet prime"),
        });
        let n = self.n as u64;
        enc.copy_buffer_to_buffer(self.buf(binding::VEL), 0, self.buf(binding::VEL0), 0, 8 * n);
        enc.copy_buffer_to_buffer(self.buf(binding::RHO), 0, self.buf(binding::RHO0), 0, 4 * n);
        self.ctx.queue.submit([enc.finish()]);
        self.primed = true;
    }

    /// Records the update of a step after its dt (predictor, interaction,
    /// corrector; or the Verlet update).
    fn record_update(&self, pass: &mut wgpu::ComputePass<'_>) {
        if self.verlet() {
            self.dispatch(pass, Stage::Verlet);
        } else {
            self.dispatch(pass, Stage::Predictor);
            self.record_interaction(pass, true, false);
            self.dispatch(pass, Stage::Corrector);
        }
    }

    /// Records `k` steps in one compute pass and submits them (no wait).
    fn submit_steps(&mut self, k: usize) {
        self.prime();
        self.submit_pass("sph steps", |pass| {
            for _ in 0..k {
                self.record_interaction(pass, false, true);
                self.dispatch(pass, Stage::Dt);
                self.record_update(pass);
            }
        });
        self.queued += k;
    }

    /// Copies `reads` (buffer, offset, bytes) to the host after the work
    /// submitted so far and returns them.
    fn read(&self, reads: &[(&wgpu::Buffer, u64, u64)]) -> Vec<Vec<u8>> {
        let dev = &self.ctx.device;
        let mut enc = dev.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("sph readback"),
        });
        let staging = self.ctx.stage_reads(&mut enc, reads);
        self.ctx.queue.submit([enc.finish()]);
        self.ctx.finish_reads(&staging, reads)
    }

    /// Waits for the queued steps and reads the device state: the dt of each
    /// new step (time accumulated in f64), the exclusion counts and a DtMin
    /// collapse. `Err` on a collapse (as `CpuFluid::step`) or a GPU error.
    pub fn sync(&mut self) -> Result<FluidSync, String> {
        let fs = self.buf(binding::FSTATE).clone();
        let b = self.read(&[(&fs, 0, 4 * (FS_LOG + LOG_CAP) as u64)]);
        let w: &[u32] = bytemuck::cast_slice(&b[0]);
        self.queued = 0;
        if let Some(e) = self.ctx.take_error() {
            return Err(format!("GPU fluid: {e}"));
        }
        let steps = w[2] as u64;
        let mut s = self.times.len() as u64;
        while s < steps {
            let dt = f32::from_bits(w[FS_LOG + (s as usize) % LOG_CAP]) as f64;
            self.time += dt;
            self.last_dt = dt;
            self.times.push(self.time);
            s += 1;
        }
        self.excluded = [w[3] as usize, w[4] as usize, w[5] as usize];
        if w[1] == 1 && self.collapsed.is_none() {
            let dt = f32::from_bits(w[6]);
            self.collapsed = Some(format!(
                "the time step collapsed to {dt:.3e} s (below DtMin = {:.3e} s) at t = {:.6e} s: particles are accelerating without bound; usually a too low speed of sound (c0 < 10 |v_max|), too few boundary layers or a CFL number above 0.3",
                self.set.dt_min, self.time
            ));
        }
        if let Some(e) = &self.collapsed {
            return Err(e.clone());
        }
        Ok(FluidSync {
            steps,
            time: self.time,
            last_dt: self.last_dt,
            excluded: self.excluded,
        })
    }

    /// Queues `k` steps without a stop time (submitted in blocks; the host
    /// reads the dt log between blocks of `LOG_CAP` steps). Call
    /// [`GpuFluid::sync`] for the results.
    pub fn queue_steps(&mut self, k: u64) -> Result<(), String> {
        if let Some(e) = &self.collapsed {
            return Err(e.clone());
        }
        self.arm(f32::INFINITY);
        let mut left = k as usize;
        while left > 0 {
            if self.queued == LOG_CAP {
                self.sync()?;
            }
            let chunk = left.min(LOG_CAP - self.queued).min(64);
            self.submit_steps(chunk);
            left -= chunk;
        }
        Ok(())
    }

    /// One step, waiting for it; returns the step used. `Err`
    /// when dt falls below DtMin (the state is then left as it was).
    pub fn step(&mut self) -> Result<f64, String> {
        let before = self.steps();
        self.queue_steps(1)?;
        self.sync()?;
        if self.steps() == before {
            return Err("GPU fluid: the step did not run".into());
        }
        Ok(self.last_dt)
    }

    /// Steps until the time reaches `t_target` (the CPU loop's
    /// `while time < t_target { step() }`) or `max_steps` were taken; returns
    /// the steps taken. Few waits: the device stops starting steps once the
    /// time left is used, so the host queues an estimate and reads once.
    pub fn advance(&mut self, t_target: f64, max_steps: u64) -> Result<u64, String> {
        if self.queued > 0 {
            // Steps queued by queue_steps: their dt first (the log holds LOG_CAP).
            self.sync()?;
        }
        let mut taken = 0u64;
        while taken < max_steps && self.time < t_target {
            if let Some(e) = &self.collapsed {
                return Err(e.clone());
            }
            let left = t_target - self.time;
            self.arm((left as f32).max(f32::MIN_POSITIVE));
            let est = if self.last_dt > 0.0 {
                ((left / self.last_dt) * 1.05).ceil() as u64 + 2
            } else {
                1
            };
            let chunk = est.min(max_steps - taken).min(LOG_CAP as u64) as usize;
            let before = self.steps();
            let mut sent = 0;
            while sent < chunk {
                let c = (chunk - sent).min(64);
                self.submit_steps(c);
                sent += c;
            }
            self.sync()?;
            let done = self.steps() - before;
            if done == 0 {
                return Err("GPU fluid: no step ran although time was left".into());
            }
            taken += done;
        }
        Ok(taken)
    }

    /// mDBC: the vector from each particle to its ghost node (the input of
    /// `CpuFluid::set_normals`: zero but for walls); `Err` when the case
    /// has no mDBC, the count differs or a fluid particle has one.
    pub fn set_normals(&mut self, normals: &[[f64; 2]]) -> Result<(), String> {
        if self.set.mdbc.is_none() {
            return Err("GpuFluid: mDBC normals for a case without mDBC (FluidSettings::mdbc)".into());
        }
        if normals.len() != self.n {
            return Err(format!("GpuFluid: {} normals for {} particles", normals.len(), self.n));
        }
        if normals
            .iter()
            .zip(&self.kind)
            .any(|(n, k)| *n != [0.0; 2] && *k == FluidKind::Fluid)
        {
            return Err("GpuFluid: only walls take mDBC normals".into());
        }
        self.write_normals(0, normals);
        self.normals = normals.iter().any(|n| *n != [0.0; 2]);
        Ok(())
    }

    /// mDBC on moving walls: the solid dummies' ghost-node vectors now (one
    /// per dummy, in order; as `CpuFluid::set_solid_normals`).
    pub fn set_solid_normals(&mut self, normals: &[[f64; 2]]) -> Result<(), String> {
        let (a, b) = self.solid_range;
        if !self.solid_mdbc {
            return Err("GpuFluid: mDBC normals for solid dummies in a case without mDBC or dummies".into());
        }
        if normals.len() != b - a {
            return Err(format!("GpuFluid: {} normals for {} solid dummies", normals.len(), b - a));
        }
        self.write_normals(a, normals);
        self.normals |= normals.iter().any(|n| *n != [0.0; 2]);
        Ok(())
    }

    /// Writes `normals` (f32) into the ghost-node vectors from particle
    /// `first` on.
    fn write_normals(&self, first: usize, normals: &[[f64; 2]]) {
        let n32: Vec<[f32; 2]> = normals.iter().map(|n| [n[0] as f32, n[1] as f32]).collect();
        self.ctx
            .queue
            .write_buffer(self.buf(binding::NORMAL), 8 * first as u64, bytemuck::cast_slice(&n32));
    }

    /// Sets every particle's velocity (the constructor starts at rest, as
    /// `CpuFluid::new`); waits for the queued steps first.
    pub fn set_velocities(&mut self, vel: &[[f64; 2]]) -> Result<(), String> {
        if vel.len() != self.n {
            return Err(format!("GpuFluid: {} velocities for {} particles", vel.len(), self.n));
        }
        self.sync()?;
        let v: Vec<[f32; 2]> = vel.iter().map(|v| [v[0] as f32, v[1] as f32]).collect();
        self.ctx.queue.write_buffer(self.buf(binding::VEL), 0, bytemuck::cast_slice(&v));
        self.primed = false;
        Ok(())
    }

    /// Puts back a state and its counters (time, steps, last dt) for a
    /// restart: positions, velocities, densities and flags on the device and
    /// the device's step and exclusion counters. Particles excluded before
    /// the restart keep the exclusion time of `state` (held on the host).
    pub fn restore(&mut self, state: &FluidState, counters: (f64, u64, f64)) -> Result<(), String> {
        let n = self.n;
        if [state.pos.len(), state.vel.len(), state.rho.len(), state.excluded.len()] != [n; 4] {
            return Err(format!(
                "the checkpoint holds {} fluid-side particles, the case {n}",
                state.pos.len()
            ));
        }
        if counters.1 >= (1 << 29) {
            return Err(format!("{} fluid steps: more than the GPU's step counter holds", counters.1));
        }
        if self.queued > 0 {
            self.sync()?;
        }
        let lo = self.set.domain.0;
        let rho0 = self.set.sph.eos.rho0;
        let pos32: Vec<[f32; 2]> = state.pos.iter().map(|p| [(p[0] - lo[0]) as f32, (p[1] - lo[1]) as f32]).collect();
        let vel32: Vec<[f32; 2]> = state.vel.iter().map(|v| [v[0] as f32, v[1] as f32]).collect();
        let rho32: Vec<f32> = state.rho.iter().map(|r| (r - rho0) as f32).collect();
        let mut excluded = [0u32; 3];
        let info: Vec<u32> = (0..n)
            .map(|i| {
                let why = match state.excluded[i] {
                    None => 0,
                    Some((e, _)) => {
                        excluded[e as usize] += 1;
                        e as u32 + 1
                    }
                };
                info_word(self.kind[i], &self.body, i, why)
            })
            .collect();
        let mut words = [0u32; 7];
        words[FS_STEPS_WORD] = counters.1 as u32;
        words[3..6].copy_from_slice(&excluded);
        let q = &self.ctx.queue;
        q.write_buffer(self.buf(binding::POS), 0, bytemuck::cast_slice(&pos32));
        q.write_buffer(self.buf(binding::VEL), 0, bytemuck::cast_slice(&vel32));
        q.write_buffer(self.buf(binding::RHO), 0, bytemuck::cast_slice(&rho32));
        q.write_buffer(self.buf(binding::INFO), 0, bytemuck::cast_slice(&info));
        q.write_buffer(self.buf(binding::FSTATE), 0, bytemuck::cast_slice(&words));
        self.primed = false;
        if let (Some(p), true) = (&state.previous, self.verlet()) {
            if p.vel.len() != n || p.rho.len() != n {
                return Err(format!(
                    "the checkpoint's Verlet state holds {} particles, the case {n}",
                    p.vel.len()
                ));
            }
            let v: Vec<[f32; 2]> = p.vel.iter().map(|v| [v[0] as f32, v[1] as f32]).collect();
            let r: Vec<f32> = p.rho.iter().map(|r| (r - rho0) as f32).collect();
            q.write_buffer(self.buf(binding::VEL0), 0, bytemuck::cast_slice(&v));
            q.write_buffer(self.buf(binding::RHO0), 0, bytemuck::cast_slice(&r));
            self.primed = true;
        }
        self.time = counters.0;
        self.times = vec![counters.0; counters.1 as usize];
        self.last_dt = counters.2;
        self.excluded = excluded.map(|x| x as usize);
        self.collapsed = None;
        self.prior_exclusions = state.excluded.clone();
        Ok(())
    }

    /// True when some particles are solid dummies (a coupled case).
    pub fn has_solid(&self) -> bool {
        self.solid_range.1 > self.solid_range.0
    }

    /// Moves the solid dummies to the positions and velocities of the solid
    /// (one entry per solid particle, in order; as `CpuFluid::set_solid_motion`).
    pub fn set_solid_motion(&mut self, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> Result<(), String> {
        let (a, b) = self.solid_range;
        if pos.len() != b - a || vel.len() != b - a {
            return Err(format!(
                "GpuFluid: {} positions and {} velocities for {} solid dummies",
                pos.len(),
                vel.len(),
                b - a
            ));
        }
        if a == b {
            return Ok(());
        }
        let lo = self.set.domain.0;
        let p: Vec<[f32; 2]> = pos.iter().map(|p| [(p[0] - lo[0]) as f32, (p[1] - lo[1]) as f32]).collect();
        let v: Vec<[f32; 2]> = vel.iter().map(|v| [v[0] as f32, v[1] as f32]).collect();
        let q = &self.ctx.queue;
        q.write_buffer(self.buf(binding::POS), 8 * a as u64, bytemuck::cast_slice(&p));
        q.write_buffer(self.buf(binding::VEL), 8 * a as u64, bytemuck::cast_slice(&v));
        Ok(())
    }

    /// The impulse of the fluid on each solid dummy since the last call
    /// \[N s per metre of thickness\], in the order of the solid (summed on
    /// the device in float32); resets it.
    pub fn take_impulse(&mut self) -> Result<Vec<[f64; 2]>, String> {
        let (a, b) = self.solid_range;
        if a == b {
            return Ok(Vec::new());
        }
        let imp = self.buf(binding::IMPULSE).clone();
        let bytes = 8 * (b - a) as u64;
        let r = self.read(&[(&imp, 0, bytes)]);
        if let Some(e) = self.ctx.take_error() {
            return Err(format!("GPU fluid: {e}"));
        }
        self.ctx.queue.write_buffer(&imp, 0, &vec![0u8; bytes as usize]);
        Ok(bytemuck::cast_slice::<u8, [f32; 2]>(&r[0])
            .iter()
            .map(|j| [j[0] as f64, j[1] as f64])
            .collect())
    }

    /// Sets the simulated time (the coupling ends an interval exactly at a
    /// solid step).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
        if let Some(last) = self.times.last_mut() {
            *last = t;
        }
    }

    /// One step whose dt is `choose(variable dt)` (at most the variable
    /// dt), as `CpuFluid::step_with`: the first interaction and the
    /// variable dt run and are read back (one small readback), the host
    /// writes the chosen dt to the device, then predictor, interaction and
    /// corrector (or the Verlet update) run. The host's time advances by the chosen dt in f64 (the
    /// device steps with it rounded to f32). `Err` when dt falls below DtMin.
    pub fn step_with(&mut self, choose: impl FnOnce(f64) -> f64) -> Result<f64, String> {
        if self.queued > 0 {
            self.sync()?;
        }
        if let Some(e) = &self.collapsed {
            return Err(e.clone());
        }
        self.arm(f32::INFINITY);
        self.prime();
        self.submit_pass("sph dt", |pass| {
            self.record_interaction(pass, false, true);
            self.dispatch(pass, Stage::Dt);
        });
        let fs = self.buf(binding::FSTATE).clone();
        let b = self.read(&[(&fs, 0, 4 * FS_LOG as u64)]);
        let w: Vec<u32> = bytemuck::cast_slice(&b[0]).to_vec();
        if let Some(e) = self.ctx.take_error() {
            return Err(format!("GPU fluid: {e}"));
        }
        if w[1] == 1 {
            self.sync()?;
            return Err(self.collapsed.clone().unwrap_or_else(|| "GPU fluid: dt collapsed".into()));
        }
        let steps = w[2] as usize;
        if steps != self.times.len() + 1 {
            return Err(format!("GPU fluid: {steps} steps on the device, {} known", self.times.len()));
        }
        let dt_var = f32::from_bits(w[0]) as f64;
        let dt = choose(dt_var).min(dt_var);
        let dt32 = dt as f32;
        let q = &self.ctx.queue;
        q.write_buffer(&fs, 0, bytemuck::bytes_of(&dt32.to_bits()));
        // The device's step count includes this step.
        let euler = self.set.forced_euler(steps as u64 - 1, dt, self.last_dt);
        q.write_buffer(&fs, 4 * FS_EULER_WORD as u64, bytemuck::bytes_of(&(euler as u32)));
        q.write_buffer(
            &fs,
            4 * (FS_LOG + (steps - 1) % LOG_CAP) as u64,
            bytemuck::bytes_of(&dt32.to_bits()),
        );
        self.submit_pass("sph step", |pass| self.record_update(pass));
        self.queued += 1;
        let t0 = self.time;
        self.sync()?;
        self.set_time(t0 + dt);
        self.last_dt = dt;
        Ok(dt)
    }

    /// Reads the particles back (positions in the case's coordinates),
    /// after the queued steps (synced first, so exclusion times are known;
    /// a collapse is reported by the next stepping call).
    pub fn read_state(&mut self) -> FluidState {
        if self.queued > 0 {
            let _ = self.sync();
        }
        // A Verlet run's state one step back comes in the same readback.
        let previous = self.verlet() && self.primed;
        let mut wanted = vec![(binding::POS, 8), (binding::VEL, 8), (binding::RHO, 4), (binding::INFO, 4)];
        if previous {
            wanted.extend([(binding::VEL0, 8), (binding::RHO0, 4)]);
        }
        let n = self.n as u64;
        let bufs: Vec<(wgpu::Buffer, u64)> = wanted.iter().map(|&(b, size)| (self.buf(b).clone(), size * n)).collect();
        let reads: Vec<(&wgpu::Buffer, u64, u64)> = bufs.iter().map(|(b, bytes)| (b, 0, *bytes)).collect();
        let b = self.read(&reads);
        let lo = self.set.domain.0;
        let rho0 = self.set.sph.eos.rho0;
        let v2 = |b: &[u8]| -> Vec<[f32; 2]> { bytemuck::cast_slice::<u8, [f32; 2]>(b).to_vec() };
        let pos = v2(&b[0]).iter().map(|p| [p[0] as f64 + lo[0], p[1] as f64 + lo[1]]).collect();
        let vel = v2(&b[1]).iter().map(|v| [v[0] as f64, v[1] as f64]).collect();
        let rho = bytemuck::cast_slice::<u8, f32>(&b[2]).iter().map(|&r| r as f64 + rho0).collect();
        let excluded = bytemuck::cast_slice::<u8, u32>(&b[3])
            .iter()
            .enumerate()
            .map(|(i, &w)| {
                let why = match (w >> 1) & 3 {
                    0 => return None,
                    1 => Exclusion::OutOfDomain,
                    2 => Exclusion::Density,
                    _ => Exclusion::NonFinite,
                };
                let s = (w >> 3) as usize;
                if let Some(Some(e)) = self.prior_exclusions.get(i).filter(|_| s == 0) {
                    return Some(*e);
                }
                Some((
                    why,
                    if s == 0 {
                        0.0
                    } else {
                        self.times.get(s - 1).copied().unwrap_or(self.time)
                    },
                ))
            })
            .collect();
        let previous = previous.then(|| VerletPrevious {
            vel: v2(&b[4]).iter().map(|v| [v[0] as f64, v[1] as f64]).collect(),
            rho: bytemuck::cast_slice::<u8, f32>(&b[5]).iter().map(|&r| r as f64 + rho0).collect(),
        });
        FluidState {
            pos,
            vel,
            rho,
            excluded,
            previous,
        }
    }

    /// Total momentum \[kg m/s\] and kinetic energy \[J\] of the active fluid
    /// particles, reading back only velocities and flags (12 bytes per
    /// particle; the coupling's `Fsi.csv` rows).
    pub fn momentum_energy(&mut self) -> ([f64; 2], f64) {
        if self.queued > 0 {
            let _ = self.sync();
        }
        let (vb, ib) = (self.buf(binding::VEL).clone(), self.buf(binding::INFO).clone());
        let n = self.n as u64;
        let b = self.read(&[(&vb, 0, 8 * n), (&ib, 0, 4 * n)]);
        let vel = bytemuck::cast_slice::<u8, [f32; 2]>(&b[0]);
        let info = bytemuck::cast_slice::<u8, u32>(&b[1]);
        let (mut p, mut e) = ([0.0f64; 2], 0.0f64);
        for i in 0..self.n {
            // Active fluid: bit 0 set, exclusion bits clear.
            if info[i] & 7 == 1 {
                let (vx, vz) = (vel[i][0] as f64, vel[i][1] as f64);
                p[0] += self.mass[i] * vx;
                p[1] += self.mass[i] * vz;
                e += 0.5 * self.mass[i] * (vx * vx + vz * vz);
            }
        }
        (p, e)
    }

    /// Kinetic energy of the active fluid particles \[J\] (reads the state back).
    pub fn kinetic_energy(&mut self) -> f64 {
        self.read_state().kinetic_energy(&self.kind, &self.mass)
    }

    /// Total momentum of the active fluid particles \[kg m/s\] (reads the state back).
    pub fn momentum(&mut self) -> [f64; 2] {
        self.read_state().momentum(&self.kind, &self.mass)
    }

    /// Diagnostics (parity tests): builds the cell list and runs the
    /// interaction at the current state without stepping, and returns per
    /// particle (acceleration x, z, density rate, viscous dt term); for a
    /// solid dummy the first two are the fluid's force on it \[N per metre\].
    pub fn interaction_terms(&mut self) -> Result<Vec<[f64; 4]>, String> {
        if let Some(e) = &self.collapsed {
            return Err(e.clone());
        }
        self.arm(f32::INFINITY);
        self.submit_pass("sph interaction", |pass| self.record_interaction(pass, true, true));
        let ace = self.buf(binding::ACE).clone();
        let b = self.read(&[(&ace, 0, 16 * self.n as u64)]);
        if let Some(e) = self.ctx.take_error() {
            return Err(format!("GPU fluid: {e}"));
        }
        Ok(bytemuck::cast_slice::<u8, [f32; 4]>(&b[0])
            .iter()
            .map(|a| a.map(|x| x as f64))
            .collect())
    }

    /// Diagnostics: the cell list of the last build: `start` (cells + 1
    /// entries) and `order` (the particles of cell c are
    /// `order[start[c]..start[c + 1]]`).
    pub fn cell_list(&mut self) -> (Vec<u32>, Vec<u32>) {
        let (s, o) = (self.buf(binding::START).clone(), self.buf(binding::ORDER).clone());
        let b = self.read(&[(&s, 0, 4 * (self.ncells as u64 + 1)), (&o, 0, 4 * self.n as u64)]);
        let start: Vec<u32> = bytemuck::cast_slice(&b[0]).to_vec();
        let mut order: Vec<u32> = bytemuck::cast_slice(&b[1]).to_vec();
        order.truncate(start[self.ncells] as usize);
        (start, order)
    }

    /// Diagnostics: the SPS stresses tau / rho (xx, zz, xz) of the last
    /// interaction (zeros without laminar+SPS viscosity).
    pub fn sps_tau(&mut self) -> Vec<[f64; 3]> {
        if !self.sps {
            return vec![[0.0; 3]; self.n];
        }
        let t = self.buf(binding::TAU).clone();
        let b = self.read(&[(&t, 0, 16 * self.n as u64)]);
        bytemuck::cast_slice::<u8, [f32; 4]>(&b[0])
            .iter()
            .map(|a| [a[0] as f64, a[1] as f64, a[2] as f64])
            .collect()
    }

    /// Diagnostics: the shifting sums of each active fluid particle at the
    /// last interaction (None without shifting); zeros for the other
    /// particles. The twin of `CpuFluid::shift_sums`.
    pub fn shift_sums(&mut self) -> Option<Vec<ShiftSums>> {
        self.set.shifting?;
        let (t, info) = (self.buf(binding::SHIFT).clone(), self.buf(binding::INFO).clone());
        let b = self.read(&[(&t, 0, 16 * self.n as u64), (&info, 0, 4 * self.n as u64)]);
        // Active fluid particles (info: bit 0 fluid, bits 1-2 the exclusion).
        let fluid = bytemuck::cast_slice::<u8, u32>(&b[1]).iter().map(|&w| w & 7 == 1);
        Some(
            bytemuck::cast_slice::<u8, [f32; 4]>(&b[0])
                .iter()
                .zip(fluid)
                .map(|(a, f)| match f {
                    true => ShiftSums {
                        grad: [a[0] as f64, a[1] as f64],
                        div: a[2] as f64,
                        blocked: a[3] != 0.0,
                    },
                    false => ShiftSums::default(),
                })
                .collect(),
        )
    }
}

/// The damping zones as the uniform's rows (`damp` in sph_common.wgsl),
/// with each zone's depth measured from the domain origin `lo`, where the
/// device's positions start.
fn damping_rows(d: &DampingZones, lo: [f64; 2]) -> [[f32; 4]; 2 * MAX_DAMPING_ZONES] {
    let mut rows = [[0.0f32; 4]; 2 * MAX_DAMPING_ZONES];
    for (k, z) in d.zones().iter().enumerate() {
        rows[2 * k] = [z.normal[0] as f32, z.normal[1] as f32, z.depth(lo) as f32, z.dist as f32];
        rows[2 * k + 1] = [z.over as f32, z.redumax as f32, z.factor[0] as f32, z.factor[1] as f32];
    }
    rows
}

fn stage_kernel(s: Stage) -> SphKernel {
    match s {
        Stage::Cells => fk::SPH_CELLS,
        Stage::Scan => fk::SPH_SCAN,
        Stage::Scatter => fk::SPH_SCATTER,
        Stage::CellSort => fk::SPH_CELL_SORT,
        Stage::Sps => fk::SPH_SPS,
        Stage::Mdbc => fk::SPH_MDBC,
        Stage::Interaction | Stage::InteractionShift => fk::SPH_INTERACTION,
        Stage::Dt => fk::SPH_DT,
        Stage::Predictor | Stage::Corrector => fk::SPH_INTEGRATE,
        Stage::Verlet => fk::SPH_VERLET,
    }
}

/// The pipeline of a fluid kernel over the backend's buffers.
fn build_pipe(
    dev: &wgpu::Device,
    kernel: &SphKernel,
    constants: &[(&str, f64)],
    bg1_layout: &wgpu::BindGroupLayout,
    buffers: &[wgpu::Buffer],
) -> Pipe {
    super::pipeline::build_pipe(dev, kernel.name, kernel.source(), kernel.bindings, constants, bg1_layout, |b| {
        &buffers[b as usize]
    })
}
