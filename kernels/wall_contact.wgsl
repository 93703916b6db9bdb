// wall_contact.wgsl: last pass of the collision stage: pin-ball contact
// (paper Eq. 26-29) of every solid particle with the fixed wall particles
// closer than Dp, in the rigid-wall limit (m_J, G_J -> infinity):
// F = K min(F1, F2) along r_I - r_J, F1 = m_I pdot / dt, m_I = rho_I R^3,
// F2 = G_I sqrt(R / 2) p^1.5, R = Dp / 2, p = Dp - |r_I - r_J|, pdot the
// approach rate; none while separating. The walls were sorted by cell once
// on the host (cells of size Dp with the walls at their centres): the walls
// of cell c are wall_pos[wall_start[c] .. wall_start[c + 1]]. Added to the
// accelerations of the force stage. CPU twin: CpuSolid::wall_forces.

@group(0) @binding(0) var<storage, read> u: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read> v: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> acc: array<vec2<f32>>;
@group(0) @binding(8) var<storage, read> pinfo: array<u32>;
@group(0) @binding(15) var<storage, read> pos: array<vec2<f32>>;
@group(0) @binding(18) var<storage, read> wall_start: array<u32>;
@group(0) @binding(19) var<storage, read> wall_pos: array<vec2<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = linear_index(gid, nwg);
    if (i >= scene.n) {
        return;
    }
    let xi = pos[i] + u[i];
    let h = scene.grid.z;
    let c = floor((xi - scene.grid.xy) / h);
    if (!(c.x >= -1.0 && c.y >= -1.0 && c.x <= f32(scene.grid_n.x) && c.y <= f32(scene.grid_n.y))) {
        return; // also NaN: no wall cell is near
    }
    let cx = i32(c.x);
    let cz = i32(c.y);
    let r = 0.5 * h;
    let mat_i = scene.materials[material_of(pinfo[i])];
    let mi = mat_i.rho * r * r * r;
    let g = mat_i.shear * sqrt(r * r / (r + r));
    let vi = v[i];
    var f = vec2<f32>(0.0, 0.0);
    for (var dz = -1; dz <= 1; dz++) {
        for (var dx = -1; dx <= 1; dx++) {
            let x = cx + dx;
            let z = cz + dz;
            if (x < 0 || z < 0 || x >= i32(scene.grid_n.x) || z >= i32(scene.grid_n.y)) {
                continue;
            }
            let cell = u32(x) + u32(z) * scene.grid_n.x;
            for (var k = wall_start[cell]; k < wall_start[cell + 1u]; k++) {
                let d = xi - wall_pos[k];
                let dist = sqrt(d.x * d.x + d.y * d.y);
                if (dist >= h || dist == 0.0) {
                    continue;
                }
                let e = d / dist;
                let pdot = -dot(vi, e);
                if (pdot <= 0.0) {
                    continue;
                }
                let p = h - dist;
                f += scene.grid.w * min(mi * pdot / prm.dt, g * p * sqrt(p)) * e;
            }
        }
    }
    acc[i] += f * mat_i.inv_mass;
}
