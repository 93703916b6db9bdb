//! What gencase writes besides the particle file: the resolved case and the
//! VTK files for a first look in ParaView.

use crate::case::xml::{to_xml, Element};
use crate::io::vtk::{write_vtu, Field};
use crate::model::lattice::{NO_NEIGHBOUR, SLOTS};
use crate::model::particles::SolidParticles;
use crate::model::walls::SiteParticles;
use std::path::Path;

/// Serialises the resolved case: the tree with variables applied, absolute
/// profile file names, and a `<resolved>` element with the computed values.
pub fn resolved_case_xml(tree: &Element, case_name: &str, case_dir: &Path, particles: usize, bonds: usize, dt_crit: f64) -> String {
    let mut t = tree.clone();
    if !t.attrs.iter().any(|(k, _)| k == "name") {
        t.attrs.push(("name".into(), case_name.to_string()));
    }
    absolutise_files(&mut t, case_dir);
    t.children.retain(|c| c.name != "resolved");
    t.children.push(Element {
        name: "resolved".into(),
        attrs: vec![
            ("particles".into(), particles.to_string()),
            ("bonds".into(), bonds.to_string()),
            ("dt_crit".into(), format!("{dt_crit:e}")),
            ("generator".into(), format!("gencase {}", env!("CARGO_PKG_VERSION"))),
            (
                "comment".into(),
                "computed by gencase; the solver checks the particle file against it".into(),
            ),
        ],
        children: Vec::new(),
        line: 0,
        text: String::new(),
    });
    to_xml(&t)
}

/// Makes the files a case names absolute (profile tables, references,
/// the `<file name>` of a movement read from a file), so that the resolved
/// case in the output folder finds them.
fn absolutise_files(el: &mut Element, dir: &Path) {
    let key = match el.name.as_str() {
        "profile" | "reference" => Some("file"),
        "file" => Some("name"),
        _ => None,
    };
    if let Some(key) = key {
        for (k, v) in el.attrs.iter_mut() {
            if k == key {
                let p = dir.join(&*v);
                *v = std::fs::canonicalize(&p).unwrap_or(p).display().to_string();
            }
        }
    }
    for c in el.children.iter_mut() {
        absolutise_files(c, dir);
    }
}

/// Writes the initial particles (mk, material, bond count) to a `.vtu`.
pub fn write_initial_vtu(path: &Path, p: &SolidParticles) -> Result<(), String> {
    let pts: Vec<[f64; 3]> = p.pos.iter().map(|q| [q[0], 0.0, q[1]]).collect();
    write_vtu(
        path,
        &pts,
        vec![
            Field::Int("Mk".into(), p.mk.iter().map(|&m| m as i32).collect()),
            Field::Int("Material".into(), p.material.iter().map(|&m| m as i32).collect()),
            Field::Int("Bonds".into(), p.initial.iter().map(|m| m.count_ones() as i32).collect()),
        ],
    )
}

/// Writes bond-free lattice particles (walls, the initial fluid) with their
/// group numbers to a `.vtu`.
pub fn write_sites_vtu(path: &Path, w: &SiteParticles) -> Result<(), String> {
    let pts: Vec<[f64; 3]> = w.pos.iter().map(|q| [q[0], 0.0, q[1]]).collect();
    write_vtu(path, &pts, vec![Field::Int("Mk".into(), w.mk.iter().map(|&m| m as i32).collect())])
}

/// [`write_sites_vtu`] for mDBC walls, with each particle's vector to its
/// boundary (`Normal`, half of `ghost`) and to its ghost node (`Ghost`),
/// zero for a particle that stays DBC (as DualSPHysics'
/// CfgInit_Normals.vtk and CfgInit_NormalsGhost.vtk).
pub fn write_walls_with_normals_vtu(path: &Path, w: &SiteParticles, ghost: &[[f64; 2]]) -> Result<(), String> {
    let pts: Vec<[f64; 3]> = w.pos.iter().map(|q| [q[0], 0.0, q[1]]).collect();
    let v = |s: f64| ghost.iter().map(|g| [s * g[0], 0.0, s * g[1]]).collect();
    write_vtu(
        path,
        &pts,
        vec![
            Field::Int("Mk".into(), w.mk.iter().map(|&m| m as i32).collect()),
            Field::Vector("Normal".into(), v(0.5)),
            Field::Vector("Ghost".into(), v(1.0)),
        ],
    )
}

/// Lattice bonds that the initial cracks removed, as (i, j) pairs.
pub fn removed_bonds(p: &SolidParticles) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for i in 0..p.len() {
        for s in 0..SLOTS {
            let j = p.nbr[i][s];
            if j != NO_NEIGHBOUR && (j as usize) > i && p.intact[i] & (1 << s) == 0 {
                out.push((i, j as usize));
            }
        }
    }
    out
}

/// Writes the removed bonds as line cells to a `.vtu` (ParaView
/// shows the crack as the set of cut bonds).
pub fn write_removed_bonds_vtu(path: &Path, p: &SolidParticles, bonds: &[(usize, usize)]) -> Result<(), String> {
    let pts: Vec<[f64; 3]> = bonds
        .iter()
        .flat_map(|&(i, j)| [[p.pos[i][0], 0.0, p.pos[i][1]], [p.pos[j][0], 0.0, p.pos[j][1]]])
        .collect();
    crate::io::vtk::write_segments(path, &pts)
}

/// Sanity check of an output directory name given by the user.
pub fn check_out_dir(dir: &Path) -> Result<(), String> {
    if dir.exists() && !dir.is_dir() {
        return Err(format!("{}: exists and is not a directory", dir.display()));
    }
    Ok(())
}
