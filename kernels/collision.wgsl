// collision.wgsl: third pass of the collision stage: pin-ball contact
// (paper Eq. 26-29) between particles closer than Dp that share no intact
// bond, from the particles of the 3 x 3 cells around each one:
// F = K min(F1, F2) along r_I - r_J, F1 = m_I m_J / (m_I + m_J) pdot / dt,
// F2 = G* sqrt(R* ) p^1.5 with m = rho R^3, R = Dp / 2, p = Dp - |r_I - r_J|
// and pdot the approach rate; none while separating. Added to the
// accelerations of the force stage. CPU twin: CpuSolid::collide.

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> v: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> acc: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> nbr_a: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> nbr_b: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read> intact: array<u32>;
@group(0) @binding(8) var<storage, read> pinfo: array<u32>;
@group(0) @binding(15) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(16) var<storage, read> cell_count: array<u32>;
@group(0) @binding(17) var<storage, read> cell_items: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= scene.n) {
        return;
    }
    let xi = pos[i] + u[i];
    let ci = cell_of(xi);
    if (ci == 0xffffffffu) {
        return;
    }
    let h = scene.grid.z;
    let r = 0.5 * h;
    let r3 = r * r * r;
    let mat_i = scene.materials[material_of(pinfo[i])];
    let vi = v[i];
    let m = intact[i];
    let a = nbr_a[i];
    let b = nbr_b[i];
    let cx = i32(ci % scene.grid_n.x);
    let cz = i32(ci / scene.grid_n.x);
    var f = vec2<f32>(0.0, 0.0);
    for (var dz = -1; dz <= 1; dz++) {
        for (var dx = -1; dx <= 1; dx++) {
            let x = cx + dx;
            let z = cz + dz;
            if (x < 0 || z < 0 || x >= i32(scene.grid_n.x) || z >= i32(scene.grid_n.y)) {
                continue;
            }
            let c = u32(x) + u32(z) * scene.grid_n.x;
            let count = min(cell_count[c], CELL_CAP);
            for (var k = 0u; k < count; k++) {
                let j = cell_items[c * CELL_CAP + k];
                if (j == i) {
                    continue;
                }
                let d = xi - (pos[j] + u[j]);
                let dist = sqrt(d.x * d.x + d.y * d.y);
                if (dist >= h || dist == 0.0) {
                    continue;
                }
                var bonded = false;
                for (var s = 0u; s < SLOTS; s++) {
                    if (neighbour(a, b, s) == j && ((m >> s) & 1u) == 1u) {
                        bonded = true;
                    }
                }
                if (bonded) {
                    continue;
                }
                let e = d / dist;
                let vj = v[j];
                let pdot = -dot(vi - vj, e);
                if (pdot <= 0.0) {
                    continue;
                }
                let mat_j = scene.materials[material_of(pinfo[j])];
                let mi = mat_i.rho * r3;
                let mj = mat_j.rho * r3;
                let f1 = mi * mj / (mi + mj) * pdot / prm.dt;
                let g = mat_i.shear * mat_j.shear / (mat_i.shear + mat_j.shear);
                let p = h - dist;
                let f2 = g * sqrt(r * r / (r + r)) * p * sqrt(p);
                f += scene.grid.w * min(f1, f2) * e;
            }
        }
    }
    acc[i] += f * mat_i.inv_mass;
}
