// fracture.wgsl: breaks every bond of the particles the force stage flagged
// this step, irreversibly (D_IJ = 1 for good). Gather form: each particle
// clears its own bits, the slots whose neighbour failed and all of them when
// it failed itself, so no atomics are needed and the result does not depend
// on the order. CPU twin: CpuSolid::fracture.

@group(0) @binding(5) var<storage, read> nbr_a: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> nbr_b: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read_write> intact: array<u32>;
@group(0) @binding(9) var<storage, read> failed: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= scene.n) {
        return;
    }
    var m = intact[i];
    if (m == 0u) {
        return;
    }
    if (failed[i] != 0u) {
        intact[i] = 0u;
        return;
    }
    let a = nbr_a[i];
    let b = nbr_b[i];
    for (var slot = 0u; slot < SLOTS; slot++) {
        if (((m >> slot) & 1u) == 1u && failed[neighbour(a, b, slot)] != 0u) {
            m = m & ~(1u << slot);
        }
    }
    intact[i] = m;
}
