//! Boundary conditions resolved onto particles: every particle gets a load
//! group and a constraint group (0 = none); the small per-group tables are
//! evaluated on the host at each step from the BC time profiles.

use crate::case::{BcKind, Case, CaseError};
use crate::gen::select;
use crate::model::particles::SolidParticles;
use std::collections::HashMap;

/// One BC's share in a load group: force per particle = value x scale.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadShare {
    /// Index into `case.boundaries`.
    pub bc: usize,
    /// Multiplier of the BC value: Dp x thickness for a traction, 1/count for a force.
    pub scale: f64,
}

/// Boundary conditions mapped to particles.
#[derive(Clone, Debug, Default)]
pub struct BoundarySetup {
    /// Load group per particle (empty when the case has no loads).
    pub load_group: Vec<u16>,
    /// Contributions of each load group (index 0 unused).
    pub load_groups: Vec<Vec<LoadShare>>,
    /// Constraint group per particle (empty when nothing is constrained).
    pub constraint_group: Vec<u16>,
    /// BC prescribing each component of each constraint group (index 0 unused).
    pub constraint_groups: Vec<[Option<usize>; 2]>,
    /// Particles selected by each BC (for reactions and summaries).
    pub members: Vec<Vec<usize>>,
}

/// Per-step values of the groups.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BoundaryTables {
    /// Force per particle of each load group (x, z) \[N\].
    pub loads: Vec<[f64; 2]>,
    /// Constrained-component mask (bit 0 x, bit 1 z) of each constraint group.
    pub masks: Vec<u32>,
    /// Prescribed velocity of each constraint group (x, z) \[m/s\].
    pub velocity: Vec<[f64; 2]>,
}

impl BoundarySetup {
    /// Resolves the case's BCs on the particles; errors on empty selections and
    /// on two BCs prescribing the same component of one particle.
    pub fn new(case: &Case, p: &SolidParticles) -> Result<Self, CaseError> {
        let n = p.len();
        let mut members = Vec::new();
        let mut loads_of: Vec<Vec<LoadShare>> = vec![Vec::new(); n];
        let mut cons_of: Vec<[Option<usize>; 2]> = vec![[None, None]; n];
        for (b, bc) in case.boundaries.iter().enumerate() {
            let sel = select(p, &bc.selection);
            if sel.is_empty() {
                return Err(CaseError::at(
                    &case.file,
                    bc.line,
                    bc.kind.element(),
                    format!("boundary condition '{}' selects no particle", bc.name),
                ));
            }
            for &i in &sel {
                match &bc.kind {
                    BcKind::Traction { .. } => {
                        let t = case.materials[p.material[i] as usize].thickness;
                        loads_of[i].push(LoadShare { bc: b, scale: case.dp * t });
                    }
                    BcKind::Force { .. } => loads_of[i].push(LoadShare {
                        bc: b,
                        scale: 1.0 / sel.len() as f64,
                    }),
                    k => {
                        for (d, on) in k.constrained().iter().enumerate() {
                            if *on {
                                if let Some(other) = cons_of[i][d] {
                                    return Err(CaseError::at(
                                        &case.file,
                                        bc.line,
                                        bc.kind.element(),
                                        format!(
                                            "boundary condition '{}' constrains the {} component of particle {i} that '{}' already constrains",
                                            bc.name,
                                            ["x", "z"][d],
                                            case.boundaries[other].name
                                        ),
                                    ));
                                }
                                cons_of[i][d] = Some(b);
                            }
                        }
                    }
                }
            }
            members.push(sel);
        }
        let mut setup = BoundarySetup {
            members,
            ..Default::default()
        };
        if loads_of.iter().any(|l| !l.is_empty()) {
            let mut ids: HashMap<Vec<(usize, u64)>, u16> = HashMap::new();
            setup.load_groups.push(Vec::new());
            setup.load_group = vec![0; n];
            for i in 0..n {
                if loads_of[i].is_empty() {
                    continue;
                }
                let key: Vec<(usize, u64)> = loads_of[i].iter().map(|s| (s.bc, s.scale.to_bits())).collect();
                let next = setup.load_groups.len();
                let id = *ids.entry(key).or_insert_with(|| {
                    setup.load_groups.push(loads_of[i].clone());
                    next as u16
                });
                setup.load_group[i] = id;
            }
        }
        if cons_of.iter().any(|c| c[0].is_some() || c[1].is_some()) {
            let mut ids: HashMap<[Option<usize>; 2], u16> = HashMap::new();
            setup.constraint_groups.push([None, None]);
            setup.constraint_group = vec![0; n];
            for i in 0..n {
                if cons_of[i] == [None, None] {
                    continue;
                }
                let next = setup.constraint_groups.len();
                let id = *ids.entry(cons_of[i]).or_insert_with(|| {
                    setup.constraint_groups.push(cons_of[i]);
                    next as u16
                });
                setup.constraint_group[i] = id;
            }
        }
        if setup.load_groups.len() > u16::MAX as usize || setup.constraint_groups.len() > u16::MAX as usize {
            return Err(CaseError::file(
                &case.file,
                "too many distinct boundary-condition combinations (limit 65535)".into(),
            ));
        }
        Ok(setup)
    }

    /// Group values at time `t`.
    pub fn tables(&self, case: &Case, t: f64) -> BoundaryTables {
        let loads = self
            .load_groups
            .iter()
            .map(|g| {
                let mut f = [0.0; 2];
                for s in g {
                    let bc = &case.boundaries[s.bc];
                    let v = match bc.kind {
                        BcKind::Traction { traction } => traction,
                        BcKind::Force { force } => force,
                        _ => [0.0; 2],
                    };
                    let a = bc.profile.factor(t) * s.scale;
                    f[0] += v[0] * a;
                    f[1] += v[1] * a;
                }
                f
            })
            .collect();
        let mut masks = Vec::with_capacity(self.constraint_groups.len());
        let mut velocity = Vec::with_capacity(self.constraint_groups.len());
        for g in &self.constraint_groups {
            let mut m = 0;
            let mut v = [0.0; 2];
            for d in 0..2 {
                if let Some(b) = g[d] {
                    m |= 1 << d;
                    let bc = &case.boundaries[b];
                    if let BcKind::Velocity { velocity: vel } = bc.kind {
                        v[d] = vel[d].unwrap_or(0.0) * bc.profile.factor(t);
                    }
                }
            }
            masks.push(m);
            velocity.push(v);
        }
        BoundaryTables { loads, masks, velocity }
    }
}
