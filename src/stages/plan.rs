//! The stage list of a case: only what the scene needs is allocated and run.

use crate::case::{BcKind, Case};
use std::fmt;

/// A stage of the solid step or of the fluid step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Same-layer elongation sums S_I^l.
    BondSums,
    /// Bond forces -> accelerations.
    BondForce,
    /// External loads (tractions, point forces) added in the force stage.
    ExternalLoads,
    /// Uniform body acceleration (gravity).
    Gravity,
    /// Mass-proportional damping of dynamic relaxation, with its convergence check.
    Relaxation,
    /// Pin-ball collision between non-bonded solid particles (paper Eq. 26-29).
    Collision,
    /// Brittle failure: sigma_1 (and K_I) of every particle against its
    /// material's threshold each step; failed particles lose all their bonds.
    Fracture,
    /// Velocity Verlet update of v and u.
    Integrate,
    /// Imposed velocities and fixed components.
    Constraints,
    /// Virial stress, sigma_1 and strain energy (at outputs and probe times).
    Stress,
    /// Probe sampling.
    Probes,
    /// Fluid: cell list by counting sort (cells of 2h), before every interaction.
    SphCells,
    /// Fluid: continuity, pressure, viscosity (and SPS) pair sums.
    SphInteraction,
    /// Fluid: symplectic predictor/corrector with the variable dt, DBC clamp, exclusions.
    SphIntegrate,
    /// Fluid: Verlet update (StepAlgorithm 1) with the variable dt, DBC clamp, exclusions.
    SphVerlet,
    /// Coupling: the solid's particles as moving dummies of the fluid, their
    /// forces returned to the solid, the solid sub-cycled (paper Eq. 18-20).
    FsiCoupling,
}

impl Stage {
    /// Name printed in the stage list and used by the GPU kernels' file names.
    pub fn name(self) -> &'static str {
        match self {
            Stage::BondSums => "bond_sums",
            Stage::BondForce => "bond_force",
            Stage::ExternalLoads => "external_loads",
            Stage::Gravity => "gravity",
            Stage::Relaxation => "relaxation",
            Stage::Collision => "collision",
            Stage::Fracture => "fracture",
            Stage::Integrate => "integrate",
            Stage::Constraints => "constraints",
            Stage::Stress => "stress",
            Stage::Probes => "probes",
            Stage::SphCells => "sph_cells",
            Stage::SphInteraction => "sph_interaction",
            Stage::SphIntegrate => "sph_integrate",
            Stage::SphVerlet => "sph_verlet",
            Stage::FsiCoupling => "fsi_coupling",
        }
    }
}

/// The stages a case needs, in execution order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StagePlan {
    /// Stages in order.
    pub stages: Vec<Stage>,
}

impl StagePlan {
    /// Builds the plan from what the case contains.
    pub fn for_case(case: &Case) -> Self {
        let mut stages = Vec::new();
        let solid = !case.solids.is_empty();
        if solid {
            stages.extend(Self::solid_stages(case));
        }
        if let Some(f) = &case.fluid {
            let update = match f.options.integrator {
                crate::stages::sph::Integrator::Symplectic => Stage::SphIntegrate,
                crate::stages::sph::Integrator::Verlet { .. } => Stage::SphVerlet,
            };
            stages.extend([Stage::SphCells, Stage::SphInteraction, update]);
            if solid {
                stages.push(Stage::FsiCoupling);
            }
        }
        Self { stages }
    }

    /// The LPM stages of a case with a solid.
    fn solid_stages(case: &Case) -> Vec<Stage> {
        let mut stages = vec![Stage::BondSums, Stage::BondForce];
        if case
            .boundaries
            .iter()
            .any(|b| matches!(b.kind, BcKind::Traction { .. } | BcKind::Force { .. }))
        {
            stages.push(Stage::ExternalLoads);
        }
        if case.gravity != [0.0, 0.0] {
            stages.push(Stage::Gravity);
        }
        if case.relaxation.is_some() {
            stages.push(Stage::Relaxation);
        }
        if case.collision.is_some() {
            stages.push(Stage::Collision);
        }
        if crate::solver::run::used_materials(case).any(|m| m.failure.is_some()) {
            stages.push(Stage::Fracture);
        }
        stages.push(Stage::Integrate);
        if case.boundaries.iter().any(|b| b.kind.constrained() != [false, false]) {
            stages.push(Stage::Constraints);
        }
        stages.push(Stage::Stress);
        if case.probes.is_some() {
            stages.push(Stage::Probes);
        }
        stages
    }

    /// True when the plan holds `s`.
    pub fn has(&self, s: Stage) -> bool {
        self.stages.contains(&s)
    }
}

impl fmt::Display for StagePlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.stages.iter().map(|s| s.name()).collect();
        write!(f, "{}", names.join(" -> "))
    }
}
