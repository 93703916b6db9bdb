//! GPU backend: the LPM solid step as WGSL compute kernels on wgpu, in f32
//! with the displacement formulation. The state stays on the device; calls
//! that return nothing are queued (one record of [`params::StepParams`] each,
//! bound with a dynamic offset) and submitted together, so thousands of steps
//! go in one submission; the host waits only where a call returns values.
//!
//! Only the kernels a case needs are compiled: relaxation without dynamic
//! relaxation is not built, the fracture check is compiled into the force
//! kernel (`override FRACTURE`) and the fracture kernel built only when a
//! material can fail.

pub mod context;
pub mod fluid;
pub mod fluid_kernels;
pub mod kernels;
pub mod params;
mod pipeline;

pub use context::GpuContext;
pub use fluid::GpuFluid;

use super::{Damping, Energies, ForceInput, ForceReductions, Health, IntegrateInput, RawState, SolidBackend, SolidCheckpoint, SolidFields};
use crate::case::Case;
use crate::model::lattice::{reference_length, reference_vector, NO_NEIGHBOUR, SLOTS};
use crate::model::particles::SolidParticles;
use crate::model::walls::{WallCells, WallParticles};
use crate::solver::boundary::BoundarySetup;
use kernels::{binding, Kernel, OUT_STRIDE};
use params::{
    GroupRow, MaterialRow, SceneParams, StepParams, FLAG_ADAPTIVE, FLAG_REDUCE, MAX_GROUPS, MAX_MATERIALS, STEP_BYTES, WORKGROUP,
};
use pipeline::Pipe;
use std::sync::Arc;

/// Records (queued calls) per submission.
const MAX_RECORDS: usize = 2048;
/// Particles per chunk of the output (stress) kernel: 12 MiB of output buffer.
const OUT_CHUNK: usize = 262_144;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum K {
    BondSums,
    BondForce,
    Relaxation,
    Fracture,
    Integrate,
    Stress,
    Health,
    CollisionClear,
    CollisionBin,
    Collision,
    WallContact,
}

impl K {
    fn kernel(self) -> Kernel {
        match self {
            K::BondSums => kernels::BOND_SUMS,
            K::BondForce => kernels::BOND_FORCE,
            K::Relaxation => kernels::RELAXATION,
            K::Fracture => kernels::FRACTURE,
            K::Integrate => kernels::INTEGRATE,
            K::Stress => kernels::STRESS,
            K::Health => kernels::HEALTH,
            K::CollisionClear => kernels::COLLISION_CLEAR,
            K::CollisionBin => kernels::COLLISION_BIN,
            K::Collision => kernels::COLLISION,
            K::WallContact => kernels::WALL_CONTACT,
        }
    }
}

#[derive(Clone, Copy)]
struct Op {
    kernel: K,
    record: u32,
    wg: [u32; 2],
    /// The stress kernel over the selection buffers instead of the chunk ones.
    selection: bool,
}

/// The solid on a GPU.
pub struct GpuSolid {
    ctx: Arc<GpuContext>,
    n: usize,
    /// Workgroups of a per-particle dispatch (x, y).
    wg: [u32; 2],
    buffers: Vec<Option<wgpu::Buffer>>,
    scene_buf: wgpu::Buffer,
    params_buf: wgpu::Buffer,
    bg1_layout: wgpu::BindGroupLayout,
    bg1: wgpu::BindGroup,
    pipes: Vec<(K, Pipe)>,
    /// Stress kernel bind group over the selection buffers.
    sel_bg: wgpu::BindGroup,
    sel_idx: wgpu::Buffer,
    sel_out: wgpu::Buffer,
    sel_capacity: usize,
    /// The chunk output buffer and how many particles it holds.
    chunk: usize,
    records: Vec<StepParams>,
    ops: Vec<Op>,
    fracture: bool,
    /// Failure-log count read by the last health check, valid until the next
    /// queued call.
    fail_count: Option<u32>,
    /// Collision cells (None without collisions).
    cells: Option<u32>,
    /// Solid-wall contact is built.
    walls: bool,
    fail_drained: u32,
    fixed_damping: f64,
    adaptive: bool,
    adaptive_started: bool,
    bytes: u64,
    /// 1 / m of each particle (external forces -> accelerations).
    inv_mass: Vec<f32>,
}

fn groups_of(loads: &[[f64; 2]], masks: &[u32], velocity: &[[f64; 2]]) -> [GroupRow; MAX_GROUPS] {
    let mut g = [GroupRow::default(); MAX_GROUPS];
    for (k, l) in loads.iter().enumerate().take(MAX_GROUPS) {
        g[k].load = [l[0] as f32, l[1] as f32];
    }
    for (k, m) in masks.iter().enumerate().take(MAX_GROUPS) {
        g[k].mask = if k == 0 { 0 } else { *m };
    }
    for (k, v) in velocity.iter().enumerate().take(MAX_GROUPS) {
        g[k].vel = [v[0] as f32, v[1] as f32];
    }
    g
}

fn vec2s(b: &[u8]) -> Vec<[f64; 2]> {
    bytemuck::cast_slice::<u8, [f32; 2]>(b)
        .iter()
        .map(|x| [x[0] as f64, x[1] as f64])
        .collect()
}

impl GpuSolid {
    /// Uploads a particle set with its materials and BC groups; `Err` when the
    /// case needs something this device or backend cannot do.
    pub fn new(ctx: Arc<GpuContext>, case: &Case, p: &SolidParticles, walls: &WallParticles, bc: &BoundarySetup) -> Result<Self, String> {
        let n = p.len();
        if case.materials.len() > MAX_MATERIALS {
            return Err(format!(
                "the GPU backend holds {MAX_MATERIALS} materials, the case defines {}",
                case.materials.len()
            ));
        }
        let groups = bc.load_groups.len().max(bc.constraint_groups.len());
        if groups > MAX_GROUPS {
            return Err(format!(
                "the GPU backend holds {} boundary-condition groups per call, the case needs {groups}: combine boundary conditions or use --backend cpu",
                MAX_GROUPS - 1
            ));
        }
        let lim = &ctx.limits;
        let max_bind = lim.max_storage_buffer_binding_size as u64;
        let widest = 16 * n as u64; // nbr_a / nbr_b
        if widest > max_bind || widest > lim.max_buffer_size {
            return Err(format!(
                "{n} particles need {} MiB storage bindings; this GPU allows {} MiB (at most {} particles)",
                widest >> 20,
                max_bind >> 20,
                max_bind / 16
            ));
        }
        let total_wg = (n as u32).div_ceil(WORKGROUP).max(1);
        let wx = total_wg.min(lim.max_compute_workgroups_per_dimension);
        let wg = [wx, total_wg.div_ceil(wx)];
        let fracture = case.materials.iter().any(|m| m.failure.is_some());
        let relaxation = case.relaxation.is_some();
        let dev = &ctx.device;

        // Host-side arrays.
        let consts: Vec<_> = case.materials.iter().map(|m| m.lattice_constants(p.dp)).collect();
        let mut nbr_a = vec![[0u32; 4]; n];
        let mut nbr_b = vec![[0u32; 4]; n];
        for (i, nb) in p.nbr.iter().enumerate() {
            for s in 0..SLOTS {
                let j = if nb[s] == NO_NEIGHBOUR { i as u32 } else { nb[s] };
                if s < 4 {
                    nbr_a[i][s] = j;
                } else {
                    nbr_b[i][s - 4] = j;
                }
            }
        }
        let meta: Vec<u32> = (0..n)
            .map(|i| {
                let lg = bc.load_group.get(i).copied().unwrap_or(0) as u32;
                let cg = bc.constraint_group.get(i).copied().unwrap_or(0) as u32;
                p.material[i] as u32 | (lg << 8) | (cg << 20)
            })
            .collect();
        let mut scene = SceneParams {
            slot: [[0.0; 4]; 8],
            materials: [MaterialRow::default(); MAX_MATERIALS],
            n: n as u32,
            uniform_k: p.material.iter().all(|&m| m == p.material[0]) as u32,
            pad: [0; 2],
            grid: [0.0; 4],
            grid_n: [0; 4],
        };
        // Collision cells of size Dp over the case's domain, corners on
        // multiples of Dp (the walls sit at cell centres).
        let wall_cells =
            (case.collision.is_some() && !walls.is_empty()).then(|| WallCells::for_domain(walls, case.pointmin, case.pointmax, p.dp));
        let collision = case.collision.map(|c| {
            let g = wall_cells
                .clone()
                .unwrap_or_else(|| WallCells::for_domain(&WallParticles::default(), case.pointmin, case.pointmax, p.dp));
            let (nx, nz) = (g.n[0] as u32, g.n[1] as u32);
            scene.grid = [
                (g.origin[0] as f64 * p.dp) as f32,
                (g.origin[1] as f64 * p.dp) as f32,
                p.dp as f32,
                c.k as f32,
            ];
            scene.grid_n = [nx, nz, nx * nz, params::CELL_CAP];
            nx as u64 * nz as u64
        });
        for s in 0..SLOTS {
            let x = reference_vector(s, p.dp);
            scene.slot[s] = [x[0] as f32, x[1] as f32, reference_length(s, p.dp) as f32, 0.0];
        }
        for (m, c) in consts.iter().enumerate() {
            let thr = case.materials[m].failure.map(|f| f.threshold(p.dp)).unwrap_or(f64::INFINITY);
            scene.materials[m] = MaterialRow {
                k: [c.k1 as f32, c.k2 as f32],
                t: c.t as f32,
                mass: c.mass as f32,
                inv_mass: (1.0 / c.mass) as f32,
                inv_2v: (0.5 / c.volume) as f32,
                threshold: thr as f32,
                rho: case.materials[m].density as f32,
                shear: case.materials[m].mu() as f32,
                pad: [0.0; 3],
            };
        }

        // wgpu's error scopes are a per-device stack: solids built on one
        // device from several threads must not interleave them.
        static BUILD: std::sync::Mutex<()> = std::sync::Mutex::new(());
        let _guard = BUILD.lock().unwrap_or_else(|e| e.into_inner());
        let scope = dev.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let mut bytes = 0u64;
        let mut make = |label: &str, size: u64| -> wgpu::Buffer {
            let size = size.max(16).next_multiple_of(16);
            bytes += size;
            dev.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: storage,
                mapped_at_creation: false,
            })
        };
        let n8 = 8 * n as u64;
        let mut buffers: Vec<Option<wgpu::Buffer>> = (0..binding::COUNT).map(|_| None).collect();
        buffers[binding::U as usize] = Some(make("u", n8));
        buffers[binding::U_COMP as usize] = Some(make("u_comp", n8));
        buffers[binding::V as usize] = Some(make("v", n8));
        buffers[binding::ACC as usize] = Some(make("acc", n8));
        buffers[binding::TS as usize] = Some(make("ts", n8));
        buffers[binding::NBR_A as usize] = Some(make("nbr_a", 2 * n8));
        buffers[binding::NBR_B as usize] = Some(make("nbr_b", 2 * n8));
        buffers[binding::INTACT as usize] = Some(make("intact", 4 * n as u64));
        buffers[binding::META as usize] = Some(make("meta", 4 * n as u64));
        let (failed_len, log_len) = if fracture {
            (4 * n as u64, 4 * (1 + 2 * n as u64))
        } else {
            (16, 16)
        };
        buffers[binding::FAILED as usize] = Some(make("failed", failed_len));
        buffers[binding::FAIL_LOG as usize] = Some(make("fail_log", log_len));
        buffers[binding::PARTIALS as usize] = Some(make("partials", 16 * (wg[0] * wg[1]) as u64));
        buffers[binding::STATE as usize] = Some(make("state", 32));
        buffers[binding::IDX as usize] = Some(make("idx", 4 * n as u64));
        if let Some(cells) = collision {
            buffers[binding::POS as usize] = Some(make("pos", n8));
            buffers[binding::CELL_COUNT as usize] = Some(make("cell_count", 4 * (cells + 1)));
            buffers[binding::CELL_ITEMS as usize] = Some(make("cell_items", 4 * params::CELL_CAP as u64 * cells));
        }
        if let Some(w) = &wall_cells {
            buffers[binding::WALL_START as usize] = Some(make("wall_start", 4 * w.start.len() as u64));
            buffers[binding::WALL_POS as usize] = Some(make("wall_pos", 8 * w.order.len() as u64));
        }
        // Output chunk: as many particles as one binding holds.
        let chunk = n
            .min(OUT_CHUNK)
            .min(((max_bind / (4 * OUT_STRIDE as u64)) as usize / 256 * 256).max(256));
        buffers[binding::OUT as usize] = Some(make("out", (4 * OUT_STRIDE * chunk) as u64));
        let sel_capacity = 256;
        let sel_idx = make("sel_idx", 4 * sel_capacity as u64);
        let sel_out = make("sel_out", (4 * OUT_STRIDE * sel_capacity) as u64);
        let uniform = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        let scene_buf = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("scene"),
            size: std::mem::size_of::<SceneParams>() as u64,
            usage: uniform,
            mapped_at_creation: false,
        });
        let params_buf = dev.create_buffer(&wgpu::BufferDescriptor {
            label: Some("params"),
            size: STEP_BYTES * MAX_RECORDS as u64,
            usage: uniform,
            mapped_at_creation: false,
        });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(format!("the GPU has not enough memory for {n} particles: {e}"));
        }
        let q = &ctx.queue;
        let buf = |b: u32| buffers[b as usize].as_ref().expect("allocated");
        q.write_buffer(buf(binding::NBR_A), 0, bytemuck::cast_slice(&nbr_a));
        q.write_buffer(buf(binding::NBR_B), 0, bytemuck::cast_slice(&nbr_b));
        q.write_buffer(buf(binding::INTACT), 0, bytemuck::cast_slice(&p.intact));
        q.write_buffer(buf(binding::META), 0, bytemuck::cast_slice(&meta));
        let ident: Vec<u32> = (0..n as u32).collect();
        q.write_buffer(buf(binding::IDX), 0, bytemuck::cast_slice(&ident));
        q.write_buffer(&scene_buf, 0, bytemuck::bytes_of(&scene));
        if collision.is_some() {
            let pos: Vec<[f32; 2]> = p.pos.iter().map(|x| [x[0] as f32, x[1] as f32]).collect();
            q.write_buffer(buf(binding::POS), 0, bytemuck::cast_slice(&pos));
        }
        if let Some(w) = &wall_cells {
            let sorted: Vec<[f32; 2]> = w.order.iter().map(|&j| walls.pos[j as usize].map(|x| x as f32)).collect();
            q.write_buffer(buf(binding::WALL_START), 0, bytemuck::cast_slice(&w.start));
            q.write_buffer(buf(binding::WALL_POS), 0, bytemuck::cast_slice(&sorted));
        }
        for b in [
            binding::U,
            binding::U_COMP,
            binding::V,
            binding::ACC,
            binding::TS,
            binding::FAILED,
            binding::FAIL_LOG,
            binding::STATE,
        ] {
            let size = buf(b).size();
            q.write_buffer(buf(b), 0, &vec![0u8; size as usize]);
        }

        let bg1_layout = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("uniforms"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: true,
                        min_binding_size: wgpu::BufferSize::new(STEP_BYTES),
                    },
                    count: None,
                },
            ],
        });
        let bg1 = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("uniforms"),
            layout: &bg1_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: scene_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &params_buf,
                        offset: 0,
                        size: wgpu::BufferSize::new(STEP_BYTES),
                    }),
                },
            ],
        });

        let mut wanted = vec![
            (K::BondSums, kernels::BOND_SUMS),
            (K::BondForce, kernels::BOND_FORCE),
            (K::Integrate, kernels::INTEGRATE),
            (K::Stress, kernels::STRESS),
            (K::Health, kernels::HEALTH),
        ];
        if relaxation {
            wanted.push((K::Relaxation, kernels::RELAXATION));
        }
        if fracture {
            wanted.push((K::Fracture, kernels::FRACTURE));
        }
        if collision.is_some() {
            wanted.push((K::CollisionClear, kernels::COLLISION_CLEAR));
            wanted.push((K::CollisionBin, kernels::COLLISION_BIN));
            wanted.push((K::Collision, kernels::COLLISION));
        }
        if wall_cells.is_some() {
            wanted.push((K::WallContact, kernels::WALL_CONTACT));
        }
        let scope = dev.push_error_scope(wgpu::ErrorFilter::Validation);
        let mut pipes = Vec::new();
        for (k, kernel) in wanted {
            let constants: &[(&str, f64)] = if k == K::BondForce && fracture { &[("FRACTURE", 1.0)] } else { &[] };
            pipes.push((k, build_pipe(dev, &kernel, constants, &bg1_layout, &buffers)));
        }
        let stress_layout = &pipes.iter().find(|(k, _)| *k == K::Stress).expect("built").1.layout;
        let sel_bg = stress_bind_group(dev, stress_layout, &buffers, &sel_idx, &sel_out);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(format!("GPU kernels failed to build: {e}"));
        }
        Ok(Self {
            ctx,
            n,
            wg,
            buffers,
            scene_buf,
            params_buf,
            bg1_layout,
            bg1,
            pipes,
            sel_bg,
            sel_idx,
            sel_out,
            sel_capacity,
            chunk,
            records: Vec::new(),
            ops: Vec::new(),
            fracture,
            fail_count: None,
            cells: collision.map(|c| c as u32),
            walls: wall_cells.is_some(),
            fail_drained: 0,
            fixed_damping: 0.0,
            adaptive: false,
            adaptive_started: false,
            bytes,
            inv_mass: p.material.iter().map(|&m| (1.0 / consts[m as usize].mass) as f32).collect(),
        })
    }

    /// Device memory of the solid's buffers \[bytes\].
    pub fn device_bytes(&self) -> u64 {
        self.bytes + self.params_buf.size() + self.scene_buf.size()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Names of the kernels built for this case (stage file names).
    pub fn built_kernels(&self) -> Vec<&'static str> {
        self.pipes.iter().map(|(k, _)| k.kernel().name).collect()
    }

    /// The context this solid runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The context, shared (a coupled fluid runs on the solid's device).
    pub fn shared_context(&self) -> Arc<GpuContext> {
        self.ctx.clone()
    }

    fn buf(&self, b: u32) -> &wgpu::Buffer {
        self.buffers[b as usize].as_ref().expect("allocated")
    }

    fn push(&mut self, kernel: K, rec: StepParams, wg: [u32; 2], selection: bool) {
        self.fail_count = None;
        if self.records.len() == MAX_RECORDS {
            self.submit(&[]);
        }
        self.records.push(rec);
        self.ops.push(Op {
            kernel,
            record: (self.records.len() - 1) as u32,
            wg,
            selection,
        });
    }

    /// Submits the queued calls, then copies `reads` (buffer, offset, bytes)
    /// to the host and returns them (waiting for the device when any).
    fn submit(&mut self, reads: &[(&wgpu::Buffer, u64, u64)]) -> Vec<Vec<u8>> {
        let dev = &self.ctx.device;
        if !self.records.is_empty() {
            self.ctx
                .queue
                .write_buffer(&self.params_buf, 0, bytemuck::cast_slice(&self.records));
        }
        let mut enc = dev.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("lpm steps") });
        if !self.ops.is_empty() {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("lpm steps"),
                timestamp_writes: None,
            });
            for op in &self.ops {
                let pipe = &self
                    .pipes
                    .iter()
                    .find(|(k, _)| *k == op.kernel)
                    .expect("kernel built for this case")
                    .1;
                pass.set_pipeline(&pipe.pipeline);
                pass.set_bind_group(0, if op.selection { &self.sel_bg } else { &pipe.bg0 }, &[]);
                pass.set_bind_group(1, &self.bg1, &[op.record * STEP_BYTES as u32]);
                pass.dispatch_workgroups(op.wg[0], op.wg[1], 1);
            }
        }
        let staging = self.ctx.stage_reads(&mut enc, reads);
        self.ctx.queue.submit([enc.finish()]);
        self.ops.clear();
        self.records.clear();
        if staging.is_empty() {
            return Vec::new();
        }
        self.ctx.finish_reads(&staging, reads)
    }

    /// Reads whole buffers by binding.
    fn read(&mut self, bindings: &[u32]) -> Vec<Vec<u8>> {
        let bufs: Vec<wgpu::Buffer> = bindings.iter().map(|&b| self.buf(b).clone()).collect();
        let reads: Vec<(&wgpu::Buffer, u64, u64)> = bufs
            .iter()
            .zip(bindings)
            .map(|(b, &k)| {
                let per = match k {
                    binding::INTACT | binding::META | binding::FAILED | binding::IDX => 4,
                    binding::NBR_A | binding::NBR_B => 16,
                    _ => 8,
                };
                (b, 0, (per * self.n) as u64)
            })
            .collect();
        self.submit(&reads)
    }

    /// Runs the stress kernel over `idx` and returns its output rows.
    fn stress_rows(&mut self, idx: &[usize]) -> Vec<[f32; OUT_STRIDE]> {
        if idx.is_empty() {
            return Vec::new();
        }
        self.submit(&[]);
        if idx.len() > self.sel_capacity {
            self.sel_capacity = idx.len().next_power_of_two();
            let dev = &self.ctx.device;
            let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
            self.sel_idx = dev.create_buffer(&wgpu::BufferDescriptor {
                label: Some("sel_idx"),
                size: 4 * self.sel_capacity as u64,
                usage,
                mapped_at_creation: false,
            });
            self.sel_out = dev.create_buffer(&wgpu::BufferDescriptor {
                label: Some("sel_out"),
                size: (4 * OUT_STRIDE * self.sel_capacity) as u64,
                usage,
                mapped_at_creation: false,
            });
            let layout = &self.pipes.iter().find(|(k, _)| *k == K::Stress).expect("built").1.layout;
            self.sel_bg = stress_bind_group(dev, layout, &self.buffers, &self.sel_idx, &self.sel_out);
        }
        let list: Vec<u32> = idx.iter().map(|&i| i as u32).collect();
        self.ctx.queue.write_buffer(&self.sel_idx, 0, bytemuck::cast_slice(&list));
        let rec = StepParams {
            count: list.len() as u32,
            ..StepParams::default()
        };
        self.push(K::Stress, rec, [(list.len() as u32).div_ceil(WORKGROUP), 1], true);
        let out = self.sel_out.clone();
        let bytes = self.submit(&[(&out, 0, (4 * OUT_STRIDE * list.len()) as u64)]);
        bytemuck::cast_slice::<u8, [f32; OUT_STRIDE]>(&bytes[0]).to_vec()
    }
}

fn stress_bind_group(
    dev: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    buffers: &[Option<wgpu::Buffer>],
    idx: &wgpu::Buffer,
    out: &wgpu::Buffer,
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = kernels::STRESS
        .bindings
        .iter()
        .map(|&(b, _)| wgpu::BindGroupEntry {
            binding: b,
            resource: match b {
                binding::IDX => idx.as_entire_binding(),
                binding::OUT => out.as_entire_binding(),
                _ => buffers[b as usize].as_ref().expect("allocated").as_entire_binding(),
            },
        })
        .collect();
    dev.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("stress selection"),
        layout,
        entries: &entries,
    })
}

/// The pipeline of a solid kernel over the backend's buffers.
fn build_pipe(
    dev: &wgpu::Device,
    kernel: &Kernel,
    constants: &[(&str, f64)],
    bg1_layout: &wgpu::BindGroupLayout,
    buffers: &[Option<wgpu::Buffer>],
) -> Pipe {
    pipeline::build_pipe(dev, kernel.name, kernel.source(), kernel.bindings, constants, bg1_layout, |b| {
        buffers[b as usize]
            .as_ref()
            .unwrap_or_else(|| panic!("kernel {}: binding {b} has no buffer", kernel.name))
    })
}

impl SolidBackend for GpuSolid {
    fn describe(&self) -> String {
        format!("gpu f32, {}", self.ctx.describe())
    }

    fn bond_sums(&mut self) {
        let rec = StepParams::default();
        self.push(K::BondSums, rec, self.wg, false);
    }

    fn bond_force(&mut self, input: &ForceInput) -> ForceReductions {
        let (damping, adaptive_max) = match input.damping {
            Damping::Fixed(c) => (c, None),
            Damping::Adaptive { initial, max } => {
                if !self.adaptive_started {
                    self.submit(&[]);
                    self.ctx
                        .queue
                        .write_buffer(self.buf(binding::STATE), 0, bytemuck::cast_slice(&[initial as f32, 0.0, 0.0, 0.0]));
                    self.adaptive_started = true;
                }
                (0.0, Some(max))
            }
        };
        self.fixed_damping = damping;
        self.adaptive = adaptive_max.is_some();
        let reduce = input.reductions || self.adaptive;
        let mut flags = 0;
        if reduce {
            flags |= FLAG_REDUCE;
        }
        if self.adaptive {
            flags |= FLAG_ADAPTIVE;
        }
        let rec = StepParams {
            damping: damping as f32,
            damping_max: adaptive_max.unwrap_or(0.0) as f32,
            gravity: [input.gravity[0] as f32, input.gravity[1] as f32],
            step: input.step as u32,
            flags,
            groups: groups_of(&input.loads, &input.masks, &[]),
            ..StepParams::default()
        };
        self.push(K::BondForce, rec, self.wg, false);
        if reduce {
            if !self.pipes.iter().any(|(k, _)| *k == K::Relaxation) {
                // Reductions asked for by a case without relaxation (checks):
                // build the kernel on first use.
                let layout = &self.bg1_layout;
                let pipe = build_pipe(&self.ctx.device, &kernels::RELAXATION, &[], layout, &self.buffers);
                self.pipes.push((K::Relaxation, pipe));
            }
            let rec = StepParams {
                damping_max: adaptive_max.unwrap_or(0.0) as f32,
                flags,
                count: self.wg[0] * self.wg[1],
                ..StepParams::default()
            };
            self.push(K::Relaxation, rec, [1, 1], false);
        }
        if !input.reductions {
            return ForceReductions::default();
        }
        let state = self.buf(binding::STATE).clone();
        let b = self.submit(&[(&state, 16, 16)]);
        let s: &[f32] = bytemuck::cast_slice(&b[0]);
        ForceReductions {
            u_dot_f: s[0] as f64,
            m_u2: s[1] as f64,
            residual2: s[2] as f64,
            reference2: s[3] as f64,
        }
    }

    fn damping(&mut self) -> f64 {
        if !self.adaptive {
            return self.fixed_damping;
        }
        let state = self.buf(binding::STATE).clone();
        let b = self.submit(&[(&state, 0, 4)]);
        bytemuck::cast_slice::<u8, f32>(&b[0])[0] as f64
    }

    fn collide(&mut self, dt: f64) {
        let Some(cells) = self.cells else { return };
        let total = (cells + 1).div_ceil(WORKGROUP);
        let wx = total.min(self.ctx.limits.max_compute_workgroups_per_dimension);
        let rec = StepParams::default();
        self.push(K::CollisionClear, rec, [wx, total.div_ceil(wx)], false);
        self.push(K::CollisionBin, rec, self.wg, false);
        let rec = StepParams { dt: dt as f32, ..rec };
        self.push(K::Collision, rec, self.wg, false);
        if self.walls {
            self.push(K::WallContact, rec, self.wg, false);
        }
    }

    fn fracture(&mut self) {
        if self.fracture {
            let rec = StepParams::default();
            self.push(K::Fracture, rec, self.wg, false);
        }
    }

    fn take_failures(&mut self) -> Vec<(u64, usize)> {
        if !self.fracture {
            return Vec::new();
        }
        let log = self.buf(binding::FAIL_LOG).clone();
        let count = match self.fail_count.take() {
            Some(c) => c,
            None => bytemuck::cast_slice::<u8, u32>(&self.submit(&[(&log, 0, 4)])[0])[0],
        }
        .min(self.n as u32);
        if count <= self.fail_drained {
            return Vec::new();
        }
        let from = self.fail_drained as u64;
        let b = self.submit(&[(&log, 4 + 8 * from, 8 * (count as u64 - from))]);
        self.fail_drained = count;
        let mut out: Vec<(u64, usize)> = bytemuck::cast_slice::<u8, [u32; 2]>(&b[0])
            .iter()
            .map(|e| (e[1] as u64, e[0] as usize))
            .collect();
        out.sort_unstable();
        out
    }

    fn internal_forces(&mut self, idx: &[usize]) -> Vec<[f64; 2]> {
        self.stress_rows(idx).iter().map(|r| [r[3] as f64, r[4] as f64]).collect()
    }

    fn integrate(&mut self, input: &IntegrateInput) {
        let rec = StepParams {
            kick: input.kick as f32,
            drift: input.drift as f32,
            groups: groups_of(&[], &input.masks, &input.velocity),
            ..StepParams::default()
        };
        self.push(K::Integrate, rec, self.wg, false);
    }

    fn fields(&mut self) -> (SolidFields, Energies) {
        let n = self.n;
        let mut f = SolidFields {
            u: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            stress: Vec::with_capacity(n),
            intact: Vec::new(),
        };
        let mut e = Energies::default();
        let out = self.buf(binding::OUT).clone();
        let mut base = 0usize;
        while base < n {
            let count = self.chunk.min(n - base);
            let rec = StepParams {
                count: count as u32,
                base: base as u32,
                ..StepParams::default()
            };
            let total = (count as u32).div_ceil(WORKGROUP);
            let wx = total.min(self.ctx.limits.max_compute_workgroups_per_dimension);
            self.push(K::Stress, rec, [wx, total.div_ceil(wx)], false);
            let b = self.submit(&[(&out, 0, (4 * OUT_STRIDE * count) as u64)]);
            for r in bytemuck::cast_slice::<u8, [f32; OUT_STRIDE]>(&b[0]) {
                f.stress.push([r[0] as f64, r[1] as f64, r[2] as f64]);
                e.strain += r[5] as f64;
                e.kinetic += r[6] as f64;
                f.u.push([r[7] as f64, r[8] as f64]);
                f.v.push([r[9] as f64, r[10] as f64]);
            }
            base += count;
        }
        let b = self.read(&[binding::INTACT]);
        f.intact = bytemuck::cast_slice::<u8, u32>(&b[0]).to_vec();
        (f, e)
    }

    fn sample(&mut self, idx: &[usize]) -> Vec<([f64; 2], [f64; 3])> {
        self.stress_rows(idx)
            .iter()
            .map(|r| ([r[7] as f64, r[8] as f64], [r[0] as f64, r[1] as f64, r[2] as f64]))
            .collect()
    }

    fn health(&mut self) -> Health {
        let rec = StepParams::default();
        self.push(K::Health, rec, self.wg, false);
        // One wait for the health partials, the collision-cell overflow word
        // and the failure count (which take_failures, called next by the time
        // loop, then needs not read again).
        let partials = self.buf(binding::PARTIALS).clone();
        let counts = self.cells.map(|_| self.buf(binding::CELL_COUNT).clone());
        let log = self.fracture.then(|| self.buf(binding::FAIL_LOG).clone());
        let mut reads = vec![(&partials, 0, 16 * (self.wg[0] * self.wg[1]) as u64)];
        if let (Some(c), Some(cells)) = (&counts, self.cells) {
            reads.push((c, 4 * cells as u64, 4));
        }
        if let Some(l) = &log {
            reads.push((l, 0, 4));
        }
        let b = self.submit(&reads);
        let word = |k: usize| bytemuck::cast_slice::<u8, u32>(&b[k])[0];
        if log.is_some() {
            self.fail_count = Some(word(b.len() - 1));
        }
        if self.cells.is_some() {
            let over = word(1);
            if over > 0 {
                if let Ok(mut slot) = self.ctx.error.lock() {
                    slot.get_or_insert_with(|| {
                        format!("{over} collision cells held more than {} particles: bodies interpenetrate (time step too large for the impact speed, or K of <collisions> too small)", params::CELL_CAP)
                    });
                }
            }
        }
        let mut h = Health::default();
        let mut best = 0u32;
        for p in bytemuck::cast_slice::<u8, [u32; 4]>(&b[0]) {
            if p[0] > best {
                best = p[0];
                h.fastest = p[1] as usize;
            }
            if p[2] != u32::MAX {
                h.non_finite = Some(h.non_finite.map_or(p[2] as usize, |x: usize| x.min(p[2] as usize)));
            }
        }
        h.max_speed = (f32::from_bits(best) as f64).sqrt();
        h
    }

    fn motion_acc(&mut self) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>) {
        let b = self.read(&[binding::U, binding::V, binding::ACC]);
        (vec2s(&b[0]), vec2s(&b[1]), vec2s(&b[2]))
    }

    /// The forces become accelerations f / m (f32) in a per-particle buffer
    /// that the integrate kernel adds; the buffer and that kernel's variant
    /// are built on the first call (coupled cases only).
    fn set_external_forces(&mut self, f: &[[f64; 2]]) -> Result<(), String> {
        if f.len() != self.n {
            return Err(format!("{} external forces for {} particles", f.len(), self.n));
        }
        // The queued integrate calls keep the forces they were queued with.
        self.submit(&[]);
        if self.buffers[binding::EXT as usize].is_none() {
            let dev = &self.ctx.device;
            let size = (8 * self.n as u64).max(16).next_multiple_of(16);
            let buf = dev.create_buffer(&wgpu::BufferDescriptor {
                label: Some("ext"),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            self.bytes += size;
            self.buffers[binding::EXT as usize] = Some(buf);
            let scope = dev.push_error_scope(wgpu::ErrorFilter::Validation);
            let pipe = build_pipe(dev, &kernels::INTEGRATE_EXT, &[], &self.bg1_layout, &self.buffers);
            if let Some(e) = pollster::block_on(scope.pop()) {
                return Err(format!("GPU integrate kernel with external forces failed to build: {e}"));
            }
            if let Some(slot) = self.pipes.iter_mut().find(|(k, _)| *k == K::Integrate) {
                slot.1 = pipe;
            }
        }
        let a: Vec<[f32; 2]> = f
            .iter()
            .zip(&self.inv_mass)
            .map(|(x, &im)| [x[0] as f32 * im, x[1] as f32 * im])
            .collect();
        self.ctx.queue.write_buffer(self.buf(binding::EXT), 0, bytemuck::cast_slice(&a));
        Ok(())
    }

    fn set_state(&mut self, u: &[[f64; 2]], v: &[[f64; 2]]) {
        self.submit(&[]);
        let f = |a: &[[f64; 2]]| -> Vec<[f32; 2]> { a.iter().map(|x| [x[0] as f32, x[1] as f32]).collect() };
        let q = &self.ctx.queue;
        q.write_buffer(self.buf(binding::U), 0, bytemuck::cast_slice(&f(u)));
        q.write_buffer(self.buf(binding::V), 0, bytemuck::cast_slice(&f(v)));
        q.write_buffer(self.buf(binding::U_COMP), 0, &vec![0u8; 8 * self.n]);
    }

    fn raw_state(&mut self) -> RawState {
        let b = self.read(&[binding::U, binding::V, binding::ACC, binding::TS, binding::INTACT]);
        RawState {
            u: vec2s(&b[0]),
            v: vec2s(&b[1]),
            acc: vec2s(&b[2]),
            ts: vec2s(&b[3]),
            intact: bytemuck::cast_slice::<u8, u32>(&b[4]).to_vec(),
        }
    }

    fn checkpoint(&mut self, fields: &SolidFields) -> SolidCheckpoint {
        let b = self.read(&[binding::U_COMP, binding::ACC]);
        let adaptive_damping = if self.adaptive_started {
            let state = self.buf(binding::STATE).clone();
            let s = self.submit(&[(&state, 0, 4)]);
            Some(bytemuck::cast_slice::<u8, f32>(&s[0])[0] as f64)
        } else {
            None
        };
        SolidCheckpoint {
            u: fields.u.clone(),
            u_comp: vec2s(&b[0]),
            v: fields.v.clone(),
            acc: vec2s(&b[1]),
            intact: fields.intact.clone(),
            adaptive_damping,
        }
    }

    fn restore(&mut self, c: &SolidCheckpoint) -> Result<(), String> {
        let n = self.n;
        if [c.u.len(), c.u_comp.len(), c.v.len(), c.acc.len(), c.intact.len()] != [n; 5] {
            return Err(format!("the checkpoint holds {} particles, the case {n}", c.u.len()));
        }
        self.submit(&[]);
        let f = |a: &[[f64; 2]]| -> Vec<[f32; 2]> { a.iter().map(|x| [x[0] as f32, x[1] as f32]).collect() };
        let q = &self.ctx.queue;
        q.write_buffer(self.buf(binding::U), 0, bytemuck::cast_slice(&f(&c.u)));
        q.write_buffer(self.buf(binding::U_COMP), 0, bytemuck::cast_slice(&f(&c.u_comp)));
        q.write_buffer(self.buf(binding::V), 0, bytemuck::cast_slice(&f(&c.v)));
        q.write_buffer(self.buf(binding::ACC), 0, bytemuck::cast_slice(&f(&c.acc)));
        q.write_buffer(self.buf(binding::INTACT), 0, bytemuck::cast_slice(&c.intact));
        if let Some(d) = c.adaptive_damping {
            q.write_buffer(self.buf(binding::STATE), 0, bytemuck::cast_slice(&[d as f32, 0.0, 0.0, 0.0]));
            self.adaptive_started = true;
        }
        Ok(())
    }

    fn fault(&mut self) -> Option<String> {
        self.ctx.take_error()
    }
}
