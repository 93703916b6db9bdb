//! Lattice fill: sites at cell centres `((i + 1/2) dp, (k + 1/2) dp)`, anchored
//! at the origin of coordinates, inside the domain `[pointmin, pointmax]`.

use super::crack::{self, apply_cracks};
use crate::case::{Case, CaseError, Command};
use crate::model::fluid::FluidParticles;
use crate::model::lattice::{NO_NEIGHBOUR, SLOTS, SLOT_OFFSETS};
use crate::model::particles::SolidParticles;
use crate::model::walls::{CaseParticles, WallParticles};
use std::collections::HashMap;

/// What a site holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SiteKind {
    /// An LPM solid particle (`<setmksolid>`).
    Solid,
    /// A fixed wall particle (`<setmkbound>`).
    Wall,
    /// A fluid particle (`<setmkfluid>`).
    Fluid,
}

/// An occupied lattice site after the geometry commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Lattice coordinates (i, k).
    pub cell: [i32; 2],
    /// Group number.
    pub mk: u32,
    /// Solid, wall or fluid.
    pub kind: SiteKind,
}

/// Bits of a grid value that mark wall and fluid sites (mk < 2^30 leaves them free).
const WALL_BIT: u32 = 1 << 31;
const FLUID_BIT: u32 = 1 << 30;

/// Occupied lattice sites after the geometry commands, in row order (z, then x).
pub fn fill_lattice(case: &Case) -> Result<Vec<Site>, CaseError> {
    let dp = case.dp;
    // Cell index range whose centres lie inside the domain.
    let lo = [0, 1].map(|d| (case.pointmin[d] / dp - 0.5).ceil() as i64);
    let hi = [0, 1].map(|d| (case.pointmax[d] / dp - 0.5).floor() as i64);
    let n = [0, 1].map(|d| (hi[d] - lo[d] + 1).max(0));
    let total = n[0] as f64 * n[1] as f64;
    if !(total <= crate::case::model::MAX_LATTICE_CELLS) {
        return Err(CaseError::file(
            &case.file,
            format!(
                "domain of {} x {} lattice cells at dp = {dp} is too large (limit 4e8 cells)",
                n[0], n[1]
            ),
        ));
    }
    let (nx, nz) = (n[0] as usize, n[1] as usize);
    // 0 = empty, mk + 1 otherwise, with WALL_BIT for wall sites.
    let mut grid = vec![0u32; nx * nz];
    let mut mk: Option<u32> = None;
    let mut void = false;
    for c in &case.commands {
        match c {
            Command::SetMkSolid { mk: m } => mk = Some(*m + 1),
            Command::SetMkBound { mk: m } => mk = Some((*m + 1) | WALL_BIT),
            Command::SetMkFluid { mk: m } => mk = Some((*m + 1) | FLUID_BIT),
            Command::SetDrawMode { void: v } => void = *v,
            // Group 0 is the empty site: drawing with it removes.
            Command::SetMkVoid => mk = Some(0),
            Command::Fill {
                seed,
                min,
                max,
                region,
                modes,
                element,
                line,
            } => {
                let Some(m) = mk.or(if void { Some(0) } else { None }) else {
                    return Err(CaseError::at(
                        &case.file,
                        *line,
                        element,
                        "a region is filled before any <setmksolid>, <setmkbound> or <setmkfluid>: which group should it fill?".into(),
                    ));
                };
                // The site whose cell holds the seed, and the sites whose
                // centres lie in the box.
                let (si, sk) = ((seed[0] / dp).floor() as i64, (seed[1] / dp).floor() as i64);
                let i_lo = ((min[0] / dp - 0.5).ceil() as i64).max(lo[0]);
                let i_hi = ((max[0] / dp - 0.5).floor() as i64).min(hi[0]);
                let k_lo = ((min[1] / dp - 0.5).ceil() as i64).max(lo[1]);
                let k_hi = ((max[1] / dp - 0.5).floor() as i64).min(hi[1]);
                // A rotated box: its sites must also lie inside it.
                let in_box = |i: i64, k: i64| {
                    i >= i_lo
                        && i <= i_hi
                        && k >= k_lo
                        && k <= k_hi
                        && region
                            .as_ref()
                            .is_none_or(|r| r.contains([(i as f64 + 0.5) * dp, (k as f64 + 0.5) * dp]))
                };
                let passes = |g: u32| match g {
                    0 => modes.void,
                    g if g & WALL_BIT != 0 => modes.bound,
                    g if g & FLUID_BIT != 0 => modes.fluid,
                    _ => false,
                };
                let kind = |g: u32| match g {
                    0 => "empty",
                    g if g & WALL_BIT != 0 => "a wall (bound) site",
                    g if g & FLUID_BIT != 0 => "a fluid site",
                    _ => "a solid site",
                };
                let idx = |i: i64, k: i64| (k - lo[1]) as usize * nx + (i - lo[0]) as usize;
                if !in_box(si, sk) {
                    return Err(CaseError::at(
                        &case.file,
                        *line,
                        element,
                        format!(
                            "the seed point ({}, {}) is not on a lattice site inside the region to fill and the domain at dp = {dp}",
                            seed[0], seed[1]
                        ),
                    ));
                }
                let g0 = grid[idx(si, sk)];
                if !passes(g0) {
                    return Err(CaseError::at(
                        &case.file,
                        *line,
                        element,
                        format!(
                            "the seed point ({}, {}) lies on {}, which <modefill> does not fill: move the seed into the region to fill",
                            seed[0],
                            seed[1],
                            kind(g0)
                        ),
                    ));
                }
                // 4-connected flood fill; every visited site is marked at
                // once, so each enters the stack at most once.
                let new = if void { 0 } else { m };
                let mut seen = vec![false; ((i_hi - i_lo + 1) * (k_hi - k_lo + 1)) as usize];
                let local = |i: i64, k: i64| ((k - k_lo) * (i_hi - i_lo + 1) + (i - i_lo)) as usize;
                let mut stack = vec![(si, sk)];
                seen[local(si, sk)] = true;
                while let Some((i, k)) = stack.pop() {
                    for (a, b) in [(i - 1, k), (i + 1, k), (i, k - 1), (i, k + 1)] {
                        if in_box(a, b) && !seen[local(a, b)] && passes(grid[idx(a, b)]) {
                            seen[local(a, b)] = true;
                            stack.push((a, b));
                        }
                    }
                    grid[idx(i, k)] = new;
                }
            }
            Command::Draw { shape, line, .. } => {
                let Some(m) = mk.or(if void { Some(0) } else { None }) else {
                    return Err(CaseError::at(
                        &case.file,
                        *line,
                        "mainlist",
                        "a shape is drawn before any <setmksolid>, <setmkbound> or <setmkfluid>: which group should it fill?".into(),
                    ));
                };
                let (bmin, bmax) = shape.bounds();
                let i0 = ((bmin[0] / dp - 0.5).floor() as i64).max(lo[0]);
                let i1 = ((bmax[0] / dp - 0.5).ceil() as i64).min(hi[0]);
                let k0 = ((bmin[1] / dp - 0.5).floor() as i64).max(lo[1]);
                let k1 = ((bmax[1] / dp - 0.5).ceil() as i64).min(hi[1]);
                for k in k0..=k1 {
                    for i in i0..=i1 {
                        let p = [(i as f64 + 0.5) * dp, (k as f64 + 0.5) * dp];
                        if shape.contains(p) {
                            let idx = (k - lo[1]) as usize * nx + (i - lo[0]) as usize;
                            grid[idx] = if void { 0 } else { m };
                        }
                    }
                }
            }
        }
    }
    let mut sites = Vec::new();
    for k in 0..nz {
        for i in 0..nx {
            let g = grid[k * nx + i];
            if g != 0 {
                sites.push(Site {
                    cell: [(i as i64 + lo[0]) as i32, (k as i64 + lo[1]) as i32],
                    mk: (g & !(WALL_BIT | FLUID_BIT)) - 1,
                    kind: if g & WALL_BIT != 0 {
                        SiteKind::Wall
                    } else if g & FLUID_BIT != 0 {
                        SiteKind::Fluid
                    } else {
                        SiteKind::Solid
                    },
                });
            }
        }
    }
    if !sites.iter().any(|s| s.kind != SiteKind::Wall) {
        let msg = format!(
            "empty geometry: the commands place no solid or fluid particle inside pointmin ({}, {}) .. pointmax ({}, {}) at dp = {dp} (check the shapes, the domain and setdrawmode)",
            case.pointmin[0], case.pointmin[1], case.pointmax[0], case.pointmax[1]
        );
        // Point at the first shape drawn: the geometry starts there.
        let first = case.commands.iter().find_map(|c| match c {
            Command::Draw { element, line, .. } => Some((*element, *line)),
            _ => None,
        });
        return Err(match first {
            Some((element, line)) => CaseError::at(&case.file, line, element, msg),
            None => CaseError::file(&case.file, msg),
        });
    }
    Ok(sites)
}

/// Builds the solid and the walls of a case.
pub fn build_case_particles(case: &Case) -> Result<CaseParticles, CaseError> {
    let sites = fill_lattice(case)?;
    let mut walls = WallParticles::default();
    let mut fluid = FluidParticles::default();
    let centre = |s: &Site| [(s.cell[0] as f64 + 0.5) * case.dp, (s.cell[1] as f64 + 0.5) * case.dp];
    for s in &sites {
        match s.kind {
            SiteKind::Wall => {
                walls.pos.push(centre(s));
                walls.cell.push(s.cell);
                walls.mk.push(s.mk);
            }
            SiteKind::Fluid => {
                fluid.pos.push(centre(s));
                fluid.cell.push(s.cell);
                fluid.mk.push(s.mk);
            }
            SiteKind::Solid => {}
        }
    }
    // Moving boundary groups (<motion>, <floatings>) after the fixed walls,
    // each group in its order: the fluid's backends hold them as one
    // contiguous range.
    if let Some(f) = case.fluid.as_ref().filter(|f| !f.motion.is_empty() || !f.floatings.is_empty()) {
        let moving = |mk: u32| f.moves(mk);
        let order: Vec<usize> = (0..walls.mk.len())
            .filter(|&i| !moving(walls.mk[i]))
            .chain((0..walls.mk.len()).filter(|&i| moving(walls.mk[i])))
            .collect();
        walls = WallParticles {
            pos: order.iter().map(|&i| walls.pos[i]).collect(),
            cell: order.iter().map(|&i| walls.cell[i]).collect(),
            mk: order.iter().map(|&i| walls.mk[i]).collect(),
        };
    }
    let solid = if sites.iter().any(|s| s.kind == SiteKind::Solid) {
        solid_from_sites(case, &sites)?
    } else {
        SolidParticles {
            dp: case.dp,
            ..Default::default()
        }
    };
    Ok(CaseParticles { solid, walls, fluid })
}

/// Builds the solid particle set of a case: fill, RP cracks, bonds, RB cracks.
pub fn build_particles(case: &Case) -> Result<SolidParticles, CaseError> {
    solid_from_sites(case, &fill_lattice(case)?)
}

/// The solid from the filled sites: RP cracks, bonds, RB cracks.
fn solid_from_sites(case: &Case, sites: &[Site]) -> Result<SolidParticles, CaseError> {
    let dp = case.dp;
    let mut p = SolidParticles { dp, ..Default::default() };
    for Site { cell, mk, .. } in sites.iter().filter(|s| s.kind == SiteKind::Solid) {
        let mat = case.solids.iter().find(|s| s.mk == *mk).map(|s| s.material).ok_or_else(|| {
            CaseError::file(
                &case.file,
                format!("mk {mk} has particles but no <solid mk=\"{mk}\" material=\"...\"/>"),
            )
        })?;
        p.pos.push([(cell[0] as f64 + 0.5) * dp, (cell[1] as f64 + 0.5) * dp]);
        p.cell.push(*cell);
        p.mk.push(*mk);
        p.material.push(mat as u32);
    }
    // Cracks that remove particles go first, then bonds are built, then bonds are cut.
    let removed = crack::particles_removed_by_cracks(case, &p)?;
    if !removed.is_empty() {
        let keep: Vec<bool> = (0..p.len()).map(|i| !removed.contains(&i)).collect();
        let mut q = SolidParticles { dp, ..Default::default() };
        for i in 0..p.len() {
            if keep[i] {
                q.pos.push(p.pos[i]);
                q.cell.push(p.cell[i]);
                q.mk.push(p.mk[i]);
                q.material.push(p.material[i]);
            }
        }
        p = q;
    }
    if p.is_empty() {
        return Err(CaseError::file(&case.file, "the cracks remove every particle".into()));
    }
    build_bonds(&mut p);
    apply_cracks(case, &mut p)?;
    // Paper Eq. 8: N_b counts the bonds at the start of the simulation, after
    // the initial cracks were cut.
    p.initial = p.intact.clone();
    Ok(p)
}

/// Connects every particle to the occupied sites around it (all slots).
pub fn build_bonds(p: &mut SolidParticles) {
    let index: HashMap<[i32; 2], u32> = p.cell.iter().enumerate().map(|(i, c)| (*c, i as u32)).collect();
    p.nbr = Vec::with_capacity(p.len());
    p.intact = Vec::with_capacity(p.len());
    for c in &p.cell {
        let mut nb = [NO_NEIGHBOUR; SLOTS];
        let mut mask = 0u32;
        for (s, (di, dk)) in SLOT_OFFSETS.iter().enumerate() {
            if let Some(&j) = index.get(&[c[0] + di, c[1] + dk]) {
                nb[s] = j;
                mask |= 1 << s;
            }
        }
        p.nbr.push(nb);
        p.intact.push(mask);
    }
    p.initial = p.intact.clone();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::parse_case;
    use std::path::Path;

    fn case_with(mainlist: &str, dp: f64) -> Case {
        let text = format!(
            r#"<case><casedef><geometry><definition dp="{dp}"><pointmin x="-1" y="0" z="-1"/><pointmax x="1" y="0" z="1"/></definition>
<commands><mainlist>{mainlist}</mainlist></commands></geometry>
<materials><material name="m" E="1e9" nu="0.3" rho="1000" model="plane_strain"/></materials>
<solids><solid mk="1" material="m"/><solid mk="2" material="m"/></solids></casedef>
<execution><parameters><parameter key="TimeMax" value="1"/><parameter key="TimeOut" value="1"/></parameters></execution></case>"#
        );
        parse_case(&text, "t.xml", Path::new("."), &[]).unwrap()
    }

    /// (solid sites of mk 1, of mk 2, wall sites).
    fn counts(sites: &[Site]) -> (usize, usize, usize) {
        let n = |f: &dyn Fn(&Site) -> bool| sites.iter().filter(|s| f(s)).count();
        (
            n(&|s| s.kind == SiteKind::Solid && s.mk == 1),
            n(&|s| s.kind == SiteKind::Solid && s.mk == 2),
            n(&|s| s.kind == SiteKind::Wall),
        )
    }

    const BOX: &str = r#"<point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.1"/>"#;

    #[test]
    fn boxfill_draws_one_layer_inside_each_chosen_face() {
        // 20 x 10 sites; a face is one row or column of them.
        for (faces, n) in [
            ("bottom", 20),
            ("left | right", 20),
            ("bottom | left | right", 38),
            ("all", 56),
            ("solid", 200),
        ] {
            let c = case_with(
                &format!(r#"<setmksolid mk="1"/><drawbox><boxfill>{faces}</boxfill>{BOX}</drawbox>"#),
                0.01,
            );
            assert_eq!(counts(&fill_lattice(&c).unwrap()).0, n, "{faces}");
        }
        // At another dp the faces are still one site thick: 40 + 2 x 19.
        let c = case_with(
            &format!(r#"<setmksolid mk="1"/><drawbox><boxfill>bottom|left|right</boxfill>{BOX}</drawbox>"#),
            0.005,
        );
        assert_eq!(counts(&fill_lattice(&c).unwrap()).0, 78);
    }

    #[test]
    fn boxfill_y_faces_layers_and_exceptions_follow_gencase() {
        let n = |drawbox: &str, dp: f64| counts(&fill_lattice(&case_with(&format!(r#"<setmksolid mk="1"/>{drawbox}"#), dp)).unwrap()).0;
        let u = n(&format!("<drawbox><boxfill>bottom | left | right</boxfill>{BOX}</drawbox>"), 0.01);
        // The 2D dam break of DualSPHysics: its y faces (front, back) add
        // nothing to a 2D case, whatever the box's y range.
        let ds = r#"<drawbox><boxfill>bottom | left | right | front | back</boxfill><point x="0" y="-1" z="0"/><size x="0.2" y="2" z="0.1"/></drawbox>"#;
        assert_eq!(n(ds, 0.01), u);
        assert_eq!(
            n(
                &format!("<drawbox><boxfill>bottom | left | right | front | back</boxfill>{BOX}</drawbox>"),
                0.01
            ),
            u
        );
        // all^top: the open tank.
        let open_top = r#"<drawbox><boxfill>all^top</boxfill><point x="0" y="-1" z="0"/><size x="0.2" y="2" z="0.1"/></drawbox>"#;
        assert_eq!(n(open_top, 0.01), u);
        // Layers 0, 1, 2: the box and two shells grown by dp and 2 dp, each
        // face one site thick: 38, then 22 + 2 x 11 = 44, then 24 + 2 x 13 = 50.
        let layers = format!(r#"<drawbox><boxfill>bottom | left | right</boxfill>{BOX}<layers vdp="0,1,2"/></drawbox>"#);
        assert_eq!(n(&layers, 0.01), 38 + 44 + 50);
        // Negative: shrunk inwards, into the box (-1: 18 + 2 x 7 = 32).
        let inwards = format!(r#"<drawbox><boxfill>bottom | left | right</boxfill>{BOX}<layers vdp="0,-1"/></drawbox>"#);
        assert_eq!(n(&inwards, 0.01), 38 + 32);
    }

    #[test]
    fn setmkvoid_carves_and_drawcylinder_is_a_disk_seen_end_on() {
        let n = |list: &str| counts(&fill_lattice(&case_with(list, 0.01)).unwrap()).0;
        let full = format!(r#"<setmksolid mk="1"/><drawbox>{BOX}</drawbox>"#);
        let hole = r#"<drawbox><point x="0.05" y="0" z="0.02"/><size x="0.1" y="0" z="0.06"/></drawbox>"#;
        // setmkvoid removes the 10 x 6 sites of the hole, like setdrawmode void.
        assert_eq!(n(&format!("{full}<setmkvoid/>{hole}")), 200 - 60);
        assert_eq!(n(&format!(r#"{full}<setdrawmode mode="void"/>{hole}"#)), 200 - 60);
        // ... and the next setmk draws again.
        assert_eq!(n(&format!(r#"{full}<setmkvoid/>{hole}<setmksolid mk="1"/>{hole}"#)), 200);
        let disk = r#"<drawcircle radius="0.3"><point x="0" y="0" z="0"/></drawcircle>"#;
        let cyl = r#"<drawcylinder radius="0.3"><point x="0" y="-1" z="0"/><point x="0" y="1" z="0"/></drawcylinder>"#;
        assert_eq!(
            n(&format!(r#"<setmksolid mk="1"/>{cyl}"#)),
            n(&format!(r#"<setmksolid mk="1"/>{disk}"#))
        );
    }

    #[test]
    fn fillbox_floods_the_void_it_is_seeded_in_within_its_box() {
        let u = format!(r#"<setmksolid mk="1"/><drawbox><boxfill>bottom | left | right</boxfill>{BOX}</drawbox>"#);
        let fill = |seed: &str, mode: &str| format!(r#"<setmksolid mk="2"/><fillbox {seed}><modefill>{mode}</modefill>{BOX}</fillbox>"#);
        // Inside the U: every site of the box but the U's 38.
        let c = case_with(&(u.clone() + &fill(r#"x="0.1" y="0" z="0.05""#, "void")), 0.01);
        assert_eq!(counts(&fill_lattice(&c).unwrap()), (38, 162, 0));
        // A wall column splits the box: the fill stays on the seed's side.
        let column = r#"<setmkbound mk="0"/><drawbox><point x="0.1" y="0" z="0"/><size x="0.01" y="0" z="0.1"/></drawbox>"#;
        let c = case_with(&format!("{column}{}", fill(r#"x="0.03" y="0" z="0.05""#, "void")), 0.01);
        assert_eq!(counts(&fill_lattice(&c).unwrap()), (0, 100, 10));
        // modefill bound goes through the wall sites (only) and replaces them.
        let c = case_with(&format!("{column}{}", fill(r#"x="0.105" y="0" z="0.05""#, "bound")), 0.01);
        assert_eq!(counts(&fill_lattice(&c).unwrap()), (0, 10, 0));
        // void | bound: through the column to both sides.
        let c = case_with(&format!("{column}{}", fill(r#"x="0.03" y="0" z="0.05""#, "void | bound")), 0.01);
        assert_eq!(counts(&fill_lattice(&c).unwrap()), (0, 200, 0));
        // A seed on a site the mode does not fill is an error, not an empty fill.
        let c = case_with(&(u + &fill(r#"x="0.005" y="0" z="0.05""#, "void")), 0.01);
        let e = fill_lattice(&c).unwrap_err().to_string();
        assert!(
            e.contains("<fillbox>") && e.contains("lies on a solid site") && e.contains("<modefill> does not fill"),
            "{e}"
        );
    }

    #[test]
    fn fillpoint_floods_the_region_walls_enclose_up_to_the_domain() {
        // A closed ring of solid (all four faces of the 20 x 10 box) in a
        // domain of 200 x 200 sites at dp = 0.01.
        let ring = format!(r#"<setmksolid mk="1"/><drawbox><boxfill>all</boxfill>{BOX}</drawbox><setmksolid mk="2"/>"#);
        let fill = |x: &str, z: &str| format!(r#"<fillpoint x="{x}" y="0" z="{z}"><modefill>void</modefill></fillpoint>"#);
        let c = case_with(&(ring.clone() + &fill("0.1", "0.05")), 0.01);
        assert_eq!(counts(&fill_lattice(&c).unwrap()), (56, 144, 0), "inside the ring");
        let c = case_with(&(ring + &fill("-0.5", "-0.5")), 0.01);
        assert_eq!(
            counts(&fill_lattice(&c).unwrap()),
            (56, 40_000 - 200, 0),
            "outside it, to the domain's edges"
        );
    }

    /// The cells of the sites a main list places (all kinds), sorted.
    fn cells(list: &str, dp: f64) -> Vec<[i32; 2]> {
        let mut v: Vec<_> = fill_lattice(&case_with(list, dp)).unwrap().iter().map(|s| s.cell).collect();
        v.sort();
        v
    }

    #[test]
    fn move_rotate_and_scale_act_on_the_shapes_that_follow_in_gencase_order() {
        let dp = 0.01;
        let at = |x: &str, z: &str, sx: &str, sz: &str| {
            format!(r#"<setmksolid mk="1"/><drawbox><point x="{x}" y="0" z="{z}"/><size x="{sx}" y="0" z="{sz}"/></drawbox>"#)
        };
        // A move is the box drawn where it lands.
        assert_eq!(
            cells(&format!(r#"<move x="0.3" y="5" z="-0.2"/>{}"#, at("0", "0", "0.2", "0.1")), dp),
            cells(&at("0.3", "-0.2", "0.2", "0.1"), dp)
        );
        // The last operation written acts first: rotate by 90 degrees
        // (counter-clockwise, x towards z, about +y), then move.
        let turned = format!(
            r#"<move x="0.5" y="0" z="0"/><rotate ang="90" x="0" y="1" z="0"/>{}"#,
            at("0", "0", "0.1", "0.2")
        );
        assert_eq!(cells(&turned, dp), cells(&at("0.3", "0", "0.2", "0.1"), dp));
        // About -y the same angle turns the other way.
        let back = format!(r#"<rotate ang="90" x="0" y="-1" z="0"/>{}"#, at("0", "0", "0.1", "0.2"));
        assert_eq!(cells(&back, dp), cells(&at("0", "-0.1", "0.2", "0.1"), dp));
        // rotateline: about an axis along y through (0.1, 0.1).
        let about = format!(
            r#"<rotateline ang="180"><point x="0.1" y="0" z="0.1"/><point x="0.1" y="1" z="0.1"/></rotateline>{}"#,
            at("0", "0", "0.1", "0.05")
        );
        assert_eq!(cells(&about, dp), cells(&at("0.1", "0.15", "0.1", "0.05"), dp));
        // matrixsave / matrixload / matrixreset.
        let two = format!(
            r#"<move x="0.2" y="0" z="0"/><matrixsave/><move x="0" y="0" z="0.5"/>{a}<matrixload/>{a}<matrixreset/>{a}"#,
            a = at("0", "0", "0.1", "0.1")
        );
        let expect = format!(
            "{}{}{}",
            at("0.2", "0.5", "0.1", "0.1"),
            at("0.2", "0", "0.1", "0.1"),
            at("0", "0", "0.1", "0.1")
        );
        assert_eq!(cells(&two, dp), cells(&expect, dp));
        // A scale scales the box and the radius of a circle.
        assert_eq!(
            cells(&format!(r#"<scale x="2" y="1" z="3"/>{}"#, at("0", "0", "0.1", "0.1")), dp),
            cells(&at("0", "0", "0.2", "0.3"), dp)
        );
        let disk = |r: &str| format!(r#"<setmksolid mk="1"/><drawcircle radius="{r}"><point x="0.1" y="0" z="0"/></drawcircle>"#);
        assert_eq!(
            cells(&format!(r#"<scale x="2" y="7" z="2"/>{}"#, disk("0.1")), dp),
            cells(&format!(r#"<move x="0.1" y="0" z="0"/>{}"#, disk("0.2")), dp)
        );
    }

    #[test]
    fn a_box_rotated_by_45_degrees_is_the_rotated_square() {
        // The square [0, 0.2]^2 turned by 45 degrees about the origin: a
        // diamond with corners (0, 0), (0.141, 0.141), (0, 0.283) and
        // (-0.141, 0.141).
        let dp = 0.005;
        let list = r#"<setmksolid mk="1"/><rotate ang="45" x="0" y="1" z="0"/><drawbox><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.2"/></drawbox>"#;
        let c = cells(list, dp);
        // Its area, 0.04 m^2 = 1600 cells, to within its perimeter's cells.
        assert!((c.len() as f64 - 1600.0).abs() < 0.8 * 4.0 * 0.2 / dp, "{} sites", c.len());
        let has = |x: f64, z: f64| c.contains(&[(x / dp).floor() as i32, (z / dp).floor() as i32]);
        assert!(has(0.0, 0.25) && has(-0.12, 0.14) && has(0.12, 0.14));
        // Outside the diamond, inside the unrotated square.
        assert!(!has(0.15, 0.02) && !has(0.19, 0.19));
    }

    #[test]
    fn rotated_box_faces_and_fills_turn_with_the_box() {
        let dp = 0.01;
        // Turned by 90 degrees about the origin, the faces left, right,
        // bottom of a box become its bottom, top and right.
        let open = r#"<setmksolid mk="1"/><rotate ang="90" x="0" y="1" z="0"/><drawbox><boxfill>all^top</boxfill><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.1"/></drawbox>"#;
        let turned = r#"<setmksolid mk="1"/><drawbox><boxfill>all^left</boxfill><point x="-0.1" y="0" z="0"/><size x="0.1" y="0" z="0.2"/></drawbox>"#;
        assert_eq!(cells(open, dp), cells(turned, dp));
        // At 30 degrees each face is still a band one dp across: at most
        // about (1 + tan 30) sites per dp of its length, at least one per
        // column it crosses.
        let u = r#"<setmksolid mk="1"/><rotate ang="30" x="0" y="1" z="0"/><drawbox><boxfill>bottom</boxfill><point x="0" y="0" z="0"/><size x="0.4" y="0" z="0.1"/></drawbox>"#;
        let n = cells(u, dp).len() as f64;
        assert!(
            n >= 0.4 * 30f64.to_radians().cos() / dp && n <= 1.1 * (1.0 + 30f64.to_radians().tan()) * 0.4 / dp,
            "{n}"
        );
        // A <fillbox> under a rotation fills the rotated box only: turned by
        // 90 degrees, the 20 x 10 sites of [0, 0.2] x [0, 0.1] land on
        // [-0.1, 0] x [0, 0.2] (the seed turns with it).
        let fill = r#"<setmksolid mk="2"/><rotate ang="90" x="0" y="1" z="0"/><fillbox x="0.1" y="0" z="0.05"><modefill>void</modefill><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.1"/></fillbox>"#;
        let plain = r#"<setmksolid mk="2"/><drawbox><point x="-0.1" y="0" z="0"/><size x="0.1" y="0" z="0.2"/></drawbox>"#;
        assert_eq!(cells(fill, dp), cells(plain, dp));
        // At 45 degrees, the fill covers the diamond, not its bounding box.
        let fill45 = fill.replace(r#"ang="90""#, r#"ang="45""#);
        let n = cells(&fill45, dp).len() as f64;
        assert!((n - 200.0).abs() < 0.8 * 0.6 / dp, "{n} sites, the box has 200");
    }

    #[test]
    fn transformations_that_leave_the_plane_are_errors_with_their_line() {
        let err = |list: &str| {
            let text = format!(
                r#"<case><casedef><geometry><definition dp="0.01"><pointmin x="-1" y="0" z="-1"/><pointmax x="1" y="0" z="1"/></definition>
<commands><mainlist><setmksolid mk="1"/>{list}<drawbox><point x="0" y="0" z="0"/><size x="0.1" y="0" z="0.1"/></drawbox></mainlist></commands></geometry>
<materials><material name="m" E="1e9" nu="0.3" rho="1000" model="plane_strain"/></materials>
<solids><solid mk="1" material="m"/></solids></casedef>
<execution><parameters><parameter key="TimeMax" value="1"/><parameter key="TimeOut" value="1"/></parameters></execution></case>"#
            );
            parse_case(&text, "t.xml", Path::new("."), &[]).unwrap_err().to_string()
        };
        let e = err(r#"<rotate ang="30" x="1" y="0" z="0"/>"#);
        assert!(e.starts_with("t.xml:2: <rotate>") && e.contains("not along y"), "{e}");
        let e = err(r#"<rotateline ang="30"><point x="0" y="0" z="0"/><point x="0" y="0" z="1"/></rotateline>"#);
        assert!(e.contains("<rotateline>") && e.contains("not along y"), "{e}");
        let e = err("<matrixload/>");
        assert!(e.contains("<matrixload>") && e.contains("no <matrixsave>"), "{e}");
        let e = err(r#"<scale x="0" y="1" z="1"/>"#);
        assert!(e.contains("<scale>") && e.contains("non-zero"), "{e}");
        let e = err(r#"<move x="abc" y="0" z="0"/>"#);
        assert!(e.contains("<move>") && e.contains("abc"), "{e}");
        let e = err(r#"<scale x="2" y="1" z="1"/><drawcircle radius="0.1"><point x="0" y="0" z="0"/></drawcircle>"#);
        assert!(e.contains("<drawcircle>") && e.contains("ellipse"), "{e}");
        let e = err(
            r#"<scale x="2" y="1" z="2"/><rotate ang="30" x="0" y="1" z="0"/><drawbox><boxfill>bottom</boxfill><point x="0" y="0" z="0"/><size x="0.1" y="0" z="0.1"/></drawbox>"#,
        );
        assert!(e.contains("<drawbox>") && e.contains("rotated and scaled"), "{e}");
    }

    #[test]
    fn box_fills_exactly_its_cells() {
        let c = case_with(
            r#"<setmksolid mk="1"/><drawbox><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.1"/></drawbox>"#,
            0.01,
        );
        let sites = fill_lattice(&c).unwrap();
        assert_eq!(sites.len(), 20 * 10);
    }

    #[test]
    fn circle_and_polygon_fill_their_area() {
        let dp = 0.005;
        let c = case_with(
            r#"<setmksolid mk="1"/><drawcircle radius="0.3"><point x="0" y="0" z="0"/></drawcircle>"#,
            dp,
        );
        let area = fill_lattice(&c).unwrap().len() as f64 * dp * dp;
        let exact = std::f64::consts::PI * 0.09;
        assert!((area / exact - 1.0).abs() < 0.01, "circle area {area} vs {exact}");
        // A right triangle with legs 0.4 and 0.6.
        let c = case_with(
            r#"<setmksolid mk="1"/><drawpolygon><point x="0" y="0" z="0"/><point x="0.4" y="0" z="0"/><point x="0" y="0" z="0.6"/></drawpolygon>"#,
            dp,
        );
        let area = fill_lattice(&c).unwrap().len() as f64 * dp * dp;
        assert!((area / 0.12 - 1.0).abs() < 0.02, "triangle area {area}");
    }

    #[test]
    fn later_shapes_overwrite_and_void_carves() {
        let c = case_with(
            r#"<setmksolid mk="1"/><drawbox><point x="0" y="0" z="0"/><size x="0.4" y="0" z="0.4"/></drawbox>
<setmksolid mk="2"/><drawbox><point x="0" y="0" z="0"/><size x="0.2" y="0" z="0.4"/></drawbox>
<setdrawmode mode="void"/><drawcircle radius="0.05"><point x="0.3" y="0" z="0.2"/></drawcircle>"#,
            0.01,
        );
        let sites = fill_lattice(&c).unwrap();
        let mk2 = sites.iter().filter(|s| s.mk == 2).count();
        let mk1 = sites.iter().filter(|s| s.mk == 1).count();
        assert_eq!(mk2, 20 * 40);
        let hole = 20 * 40 - mk1;
        let exact = std::f64::consts::PI * 25.0; // radius 5 cells
        assert!((hole as f64 / exact - 1.0).abs() < 0.1, "hole of {hole} sites");
        // Bonds: an interior particle has all 8 slots, a corner 3.
        let p = build_particles(&c).unwrap();
        let max = p.intact.iter().map(|m| m.count_ones()).max().unwrap();
        let min = p.intact.iter().map(|m| m.count_ones()).min().unwrap();
        assert_eq!((max, min), (8, 3));
        assert_eq!(p.initial_bond_count(), p.intact_bond_count());
    }
}
