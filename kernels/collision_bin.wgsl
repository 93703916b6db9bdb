// collision_bin.wgsl: second pass of the collision stage: sorts the
// particles into cells of size Dp at their current positions (counting sort
// into fixed-capacity cells: CELL_CAP particles each; a fuller cell counts
// in the overflow word after the last cell, which the host reports).
// Particles outside the case's domain (pointmin..pointmax) take no part.

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(15) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(16) var<storage, read_write> cell_count: array<atomic<u32>>;
@group(0) @binding(17) var<storage, read_write> cell_items: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= scene.n) {
        return;
    }
    let c = cell_of(pos[i] + u[i]);
    if (c == 0xffffffffu) {
        return;
    }
    let r = atomicAdd(&cell_count[c], 1u);
    if (r < CELL_CAP) {
        cell_items[c * CELL_CAP + r] = i;
    } else if (r == CELL_CAP) {
        atomicAdd(&cell_count[scene.grid_n.z], 1u);
    }
}
