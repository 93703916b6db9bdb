// collision_clear.wgsl: first pass of the collision stage: empties the cells
// (and the overflow counter after the last cell).

@group(0) @binding(16) var<storage, read_write> cell_count: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let c = linear_index(gid, nwg);
    if (c <= scene.grid_n.z) {
        cell_count[c] = 0u;
    }
}
