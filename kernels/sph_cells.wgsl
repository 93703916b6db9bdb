// sph_cells.wgsl: first pass of the cell list (counting sort by cell of size
// 2h, rebuilt before every interaction): the Tait pressure of every particle,
// the cell of each active particle at its current position (NONE outside the
// grid) and its slot in the cell from an atomic count. The counts are zero on
// entry (sph_scan clears them after reading). Along a periodic axis the
// grid holds the period in whole cells (peri / n, at least 2h) and the
// cell index wraps, so a particle a little past the period's end (a
// predictor's midpoint, a moving wall) still lies in the grid.
// CPU twin: the pressure loop and Cells::build in CpuFluid::interact.

@group(0) @binding(0) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> rho: array<f32>;
@group(0) @binding(4) var<storage, read> info: array<u32>;
@group(0) @binding(8) var<storage, read_write> press: array<f32>;
@group(0) @binding(11) var<storage, read_write> cell: array<u32>;
@group(0) @binding(12) var<storage, read_write> rank: array<u32>;
@group(0) @binding(13) var<storage, read_write> count: array<atomic<u32>>;
@group(0) @binding(16) var<storage, read_write> fs: array<atomic<u32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= fp.n || halted()) {
        return;
    }
    press[i] = pressure_of(rho[i]);
    var c = NONE;
    let p = pos[i];
    if (is_active(info[i]) && !non_finite(p.x) && !non_finite(p.y)) {
        c = cell_of(p);
    }
    cell[i] = c;
    if (c != NONE) {
        rank[i] = atomicAdd(&count[c], 1u);
    }
}
