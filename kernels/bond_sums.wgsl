// bond_sums.wgsl: stage 1 of the LPM step. Same-layer elongation sums
// S_I^l = sum over intact bonds of layer l of dL_IJ, stored scaled as
// T_I S_I^l for the force stage. CPU twin: CpuSolid::bond_sums.

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read_write> ts: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> nbr_a: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> nbr_b: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read> intact: array<u32>;
@group(0) @binding(8) var<storage, read> pinfo: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= scene.n) {
        return;
    }
    let ui = u[i];
    let m = intact[i];
    let a = nbr_a[i];
    let b = nbr_b[i];
    var s = vec2<f32>(0.0, 0.0);
    for (var slot = 0u; slot < SLOTS; slot++) {
        let j = neighbour(a, b, slot);
        let x = scene.slot[slot];
        let dl = elongation(x.xy, x.z, ui - u[j]);
        let on = select(0.0, 1.0, ((m >> slot) & 1u) == 1u);
        s[layer_of(slot)] += on * dl;
    }
    let t = scene.materials[material_of(pinfo[i])].t;
    ts[i] = vec2<f32>(t * s.x, t * s.y);
}
