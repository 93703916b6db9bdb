//! The fluid part of a case, as a DualSPHysics user writes it: the
//! `<constantsdef>` constants (rhop0, hswl, gamma, coefsound / speedsound,
//! coefh / hdp, cflnumber) and the SPH `<parameter>` keys of `<execution>`
//! (Kernel, ViscoTreatment, Visco, ViscoBoundFactor, DensityDT,
//! DensityDTvalue, CoefDtMin, DtMin, RhopOutMin, RhopOutMax, PartsOutMax),
//! with numbers or names for the options. See `docs/case-format.md`.

use super::parse::{Ctx, R};
use super::xml::Element;
use crate::stages::sph::{
    DampingZone, DampingZones, DensityDiffusion, Integrator, KernelKind, Mdbc, ShiftMode, Shifting, SlipMode, Viscosity, MAX_DAMPING_ZONES,
};

/// A value that may be given or computed (`auto="true"` or absent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Auto {
    /// Computed by gencase / the solver.
    Auto,
    /// Given.
    Value(f64),
}

/// `<constantsdef>` constants of the fluid (DualSPHysics names and defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidConstants {
    /// Reference density rhop0 \[kg/m^3\] (default 1000).
    pub rhop0: f64,
    /// Still-water height hswl \[m\] (auto: the height of the fluid).
    pub hswl: Auto,
    /// Polytropic index gamma (default 7).
    pub gamma: f64,
    /// c0 = coefsound sqrt(|g| hswl) unless speedsound is given (default 20).
    pub coefsound: f64,
    /// Speed of sound c0 \[m/s\] (auto: from coefsound).
    pub speedsound: Auto,
    /// h = coefh sqrt(2) dp (2D; default 1), unless hdp is given.
    pub coefh: f64,
    /// h = hdp dp when given (the paper uses 1.5).
    pub hdp: Option<f64>,
    /// CFL number of the variable step (default 0.2).
    pub cfl: f64,
}

impl Default for FluidConstants {
    fn default() -> Self {
        Self {
            rhop0: 1000.0,
            hswl: Auto::Auto,
            gamma: 7.0,
            coefsound: 20.0,
            speedsound: Auto::Auto,
            coefh: 1.0,
            hdp: None,
            cfl: 0.2,
        }
    }
}

impl FluidConstants {
    /// Smoothing length for particle spacing `dp`.
    pub fn h(&self, dp: f64) -> f64 {
        match self.hdp {
            Some(k) => k * dp,
            None => self.coefh * 2f64.sqrt() * dp,
        }
    }

    /// Speed of sound for |g| and the still-water height.
    pub fn c0(&self, g: f64, hswl: f64) -> f64 {
        match self.speedsound {
            Auto::Value(c) => c,
            Auto::Auto => self.coefsound * (g * hswl).sqrt(),
        }
    }
}

/// SPH options of `<execution><parameters>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphOptions {
    /// Kernel (key `Kernel`: 1 / cubic, 2 / wendland; default wendland).
    pub kernel: KernelKind,
    /// Viscosity (keys `ViscoTreatment`: 1 / artificial, 2 / laminar+sps,
    /// 3 / laminar (DualSPHysics 5.4: without the SPS stresses), and `Visco`).
    pub viscosity: Viscosity,
    /// `ViscoBoundFactor` (default 1).
    pub visco_bound_factor: f64,
    /// Density diffusion (`DensityDT`: 0 / none, 1 / molteni, 2 / fourtakas; `DensityDTvalue`, default 0.1).
    pub diffusion: DensityDiffusion,
    /// DtMin = CoefDtMin h / c0 (`CoefDtMin`, default 0.05) unless `DtMin` is given.
    pub coef_dt_min: f64,
    /// `DtMin` \[s\] when given.
    pub dt_min: Option<f64>,
    /// `DtFixed` \[s\] when positive: the time step of every step.
    pub dt_fixed: Option<f64>,
    /// `RhopOutMin`, `RhopOutMax` (default 700, 1300).
    pub rho_limits: (f64, f64),
    /// `PartsOutMax`: fraction of fluid particles that may be excluded before the run stops (default 1).
    pub parts_out_max: f64,
    /// Time integration (`StepAlgorithm`: 1 / verlet with `VerletSteps`,
    /// default 40; 2 / symplectic, the default here; DualSPHysics' is 1).
    pub integrator: Integrator,
    /// `StepAlgorithm` was given (without it gencase warns that
    /// DualSPHysics' default differs).
    pub step_algorithm_given: bool,
    /// Particle shifting (`Shifting`: 0 / none, the default; 1 / nobound,
    /// 2 / nofixed, 3 / full; `ShiftCoef`, default -2; `ShiftTFS`, default
    /// 0, no free-surface threshold).
    pub shifting: Option<Shifting>,
    /// Modified DBC (`Boundary`: 1 / dbc, the default; 2 / mdbc, with
    /// `SlipMode` 1 / vel0 or 2 / noslip and `MdbcThreshold`, default 0).
    pub mdbc: Option<Mdbc>,
}

impl Default for SphOptions {
    fn default() -> Self {
        Self {
            kernel: KernelKind::Wendland,
            viscosity: Viscosity::Artificial(0.01),
            visco_bound_factor: 1.0,
            diffusion: DensityDiffusion::None,
            coef_dt_min: 0.05,
            dt_min: None,
            dt_fixed: None,
            rho_limits: (700.0, 1300.0),
            parts_out_max: 1.0,
            integrator: Integrator::Symplectic,
            step_algorithm_given: false,
            shifting: None,
            mdbc: None,
        }
    }
}

/// The `<parameters>` keys of the fluid's SPH options (StepAlgorithm,
/// Kernel, viscosity, density diffusion, DtMin, exclusion limits).
pub const SPH_KEYS: [&str; 32] = [
    "SavePosDouble",
    "PosDouble",
    "Boundary",
    "SlipMode",
    "MdbcThreshold",
    "MdbcFastSingle",
    "NoPenetration",
    "MinFluidStop",
    "WrnPartsOut",
    "IncZ",
    "VerletSteps",
    "Shifting",
    "ShiftCoef",
    "ShiftTFS",
    "RigidAlgorithm",
    "FtPause",
    "DtFixed",
    "DtFixedFile",
    "DtAllParticles",
    "StepAlgorithm",
    "Kernel",
    "ViscoTreatment",
    "Visco",
    "ViscoBoundFactor",
    "DensityDT",
    "DensityDTvalue",
    "CoefDtMin",
    "DtMin",
    "DtIni",
    "RhopOutMin",
    "RhopOutMax",
    "PartsOutMax",
];

/// Where an mDBC normal operation takes the boundary from
/// (DualSPHysics' `<special><initialize>` `boundnormal_*`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NormalShape {
    /// `<boundnormal_set>`: every particle the same vector to the
    /// boundary, `<normal x z>` \[m\].
    Set {
        /// The vector from each particle to the boundary \[m\].
        normal: [f64; 2],
    },
    /// `<boundnormal_plane>`: the boundary is the line through `point`
    /// (or, `<point auto="true">`, past the group's outermost particles by
    /// `<limitdist vdp>` times dp, default 0.5) with the unit normal
    /// `<normal>` pointing into the fluid; particles further than
    /// `<maxdisth v>` h (default 2; 0: no limit) from it get no normal.
    Plane {
        /// A point of the line, None for `auto`.
        point: Option<[f64; 2]>,
        /// `limitdist` \[dp\] of the automatic point.
        limitdist: f64,
        /// Unit normal (x, z) towards the fluid.
        normal: [f64; 2],
        /// Largest distance to the boundary \[h\] (0: none).
        maxdisth: f64,
    },
    /// `<boundnormal_sphere>` (in 2D a circle in x-z): the boundary is the
    /// circle of `<center>` and `<radius>`; `<inside v="true">`: the wall
    /// particles lie inside it (a body), else outside (a round tank).
    Sphere {
        /// Centre (x, z) \[m\].
        center: [f64; 2],
        /// Radius \[m\].
        radius: f64,
        /// The wall particles lie inside the circle.
        inside: bool,
        /// Largest distance to the boundary \[h\] (0: none).
        maxdisth: f64,
    },
}

/// One mDBC normal operation of `<special><initialize>`: the wall
/// particles of its groups (within `<onlypos>`) get the vector to the
/// boundary that `shape` gives; later operations overwrite earlier ones
/// on the particles they select, as in DualSPHysics. The ghost node of a
/// particle lies twice that vector away.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalOp {
    /// Source line, for messages.
    pub line: usize,
    /// The `<setmkbound>` groups (`mkbound="1,3-4"`).
    pub mk: Vec<u32>,
    /// `<onlypos><posmin/><posmax/>`: only particles inside this box.
    pub onlypos: Option<([f64; 2], [f64; 2])>,
    /// The boundary's shape.
    pub shape: NormalShape,
}

impl NormalOp {
    /// Writes into `normal` the vector from each selected wall particle
    /// (`pos`, `mk`) to the boundary (zero beyond `maxdisth` h), with the
    /// smoothing length `h` and spacing `dp`.
    pub fn apply(&self, pos: &[[f64; 2]], mk: &[u32], h: f64, dp: f64, normal: &mut [[f64; 2]]) {
        let inside = |p: [f64; 2]| {
            self.onlypos
                .is_none_or(|(lo, hi)| p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1])
        };
        let maxdist = |m: f64| if m > 0.0 { m * h } else { f64::INFINITY };
        for &group in &self.mk {
            let sel: Vec<usize> = (0..pos.len()).filter(|&i| mk[i] == group && inside(pos[i])).collect();
            if sel.is_empty() {
                continue;
            }
            match self.shape {
                NormalShape::Set { normal: n } => sel.iter().for_each(|&i| normal[i] = n),
                NormalShape::Plane {
                    point,
                    limitdist,
                    normal: n,
                    maxdisth,
                } => {
                    // The line's point: given, or past the group's
                    // outermost particle along n by limitdist dp.
                    let point = point.unwrap_or_else(|| {
                        let far = sel
                            .iter()
                            .map(|&i| pos[i][0] * n[0] + pos[i][1] * n[1])
                            .fold(f64::NEG_INFINITY, f64::max);
                        let lim = far + limitdist * dp;
                        [lim * n[0], lim * n[1]]
                    });
                    let md = maxdist(maxdisth);
                    for &i in &sel {
                        let p = pos[i];
                        let dist = (point[0] - p[0]) * n[0] + (point[1] - p[1]) * n[1];
                        normal[i] = if dist.abs() < md { [dist * n[0], dist * n[1]] } else { [0.0; 2] };
                    }
                }
                NormalShape::Sphere {
                    center,
                    radius,
                    inside: body,
                    maxdisth,
                } => {
                    let md = maxdist(maxdisth);
                    for &i in &sel {
                        let p = pos[i];
                        let d = [p[0] - center[0], p[1] - center[1]];
                        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                        let to_surface = radius - r;
                        let ok = r > 0.0
                            && if body {
                                to_surface > 0.0 && to_surface <= md
                            } else {
                                to_surface < 0.0 && -to_surface <= md
                            };
                        normal[i] = if ok {
                            [d[0] / r * to_surface, d[1] / r * to_surface]
                        } else {
                            [0.0; 2]
                        };
                    }
                }
            }
        }
    }
}

/// The mass of a floating body as the case gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FloatingMass {
    /// `<massbody value>`: the body's mass \[kg per metre of thickness\].
    Body(f64),
    /// `rhopbody` (attribute or `<rhopbody value>`): its density
    /// \[kg/m^3\]; the mass is rhopbody n dp^2 over its n particles.
    Density(f64),
}

/// A floating body (DualSPHysics `<casedef><floatings><floating>`): the
/// wall particles of group `mk` move as one rigid body under gravity and
/// the fluid's force on them (Newton-Euler in the x-z plane).
#[derive(Clone, Debug, PartialEq)]
pub struct Floating {
    /// Source line, for messages.
    pub line: usize,
    /// The `<setmkbound>` group.
    pub mk: u32,
    /// Its mass.
    pub mass: FloatingMass,
    /// `<center x z>`: the centre of mass \[m\] (default: the particles'
    /// centroid).
    pub center: Option<[f64; 2]>,
    /// `<inertia y>`: the moment of inertia about y through the centre
    /// \[kg m^2 per metre\] (default: sum m_p |r_p - c|^2 of the particles).
    pub inertia: Option<f64>,
    /// `<velini x z>`: the initial velocity \[m/s\].
    pub velini: [f64; 2],
    /// `<omegaini y>`: the initial angular velocity about y \[rad/s\]
    /// (positive turns x towards -z, as DualSPHysics' y axis does).
    pub omegaini: f64,
    /// DualSPHysics' `<translationDOF x z>` and `<rotationDOF y>`: which of
    /// the body's motions in the x-z plane are free (translation along x,
    /// along z, rotation about y; default all). A fixed one keeps its
    /// velocity at zero: the fluid's force and gravity along it are taken
    /// up by the constraint.
    pub free: [bool; 3],
}

impl Floating {
    /// The fixed DOFs in words (`", fixed along x and in rotation"`;
    /// empty for a free body), for the logs.
    pub fn fixed_words(&self) -> String {
        let names = ["along x", "along z", "in rotation"];
        let fixed: Vec<&str> = (0..3).filter(|&k| !self.free[k]).map(|k| names[k]).collect();
        if fixed.is_empty() {
            String::new()
        } else {
            format!(", fixed {} (translationDOF / rotationDOF)", fixed.join(" and "))
        }
    }

    /// The body's mass \[kg per metre\] over its `n` particles of spacing
    /// `dp` (rhopbody n dp^2 when given by density).
    pub fn mass_of(&self, n: usize, dp: f64) -> f64 {
        match self.mass {
            FloatingMass::Body(m) => m,
            FloatingMass::Density(r) => r * n as f64 * dp * dp,
        }
    }
}

/// Reads `<casedef><floatings>`: the floating bodies, each on a wall
/// group of `bound_mks`.
pub(super) fn parse_floatings(cx: &Ctx, el: &Element, bound_mks: &[u32], warnings: &mut Vec<String>) -> R<Vec<Floating>> {
    cx.check(el, &[], &["floating"])?;
    let mut out: Vec<Floating> = Vec::new();
    for e in &el.children {
        cx.check(
            e,
            &["mkbound", "rhopbody", "property"],
            &[
                "massbody",
                "rhopbody",
                "center",
                "inertia",
                "velini",
                "linearvelini",
                "omegaini",
                "angularvelini",
                "translationDOF",
                "rotationDOF",
            ],
        )?;
        let mk = cx
            .u32_attr(e, "mkbound")?
            .ok_or_else(|| cx.err(e, "missing attribute 'mkbound' (the <setmkbound> group that floats)".into()))?;
        if !bound_mks.contains(&mk) {
            return Err(cx.err(e, format!("mkbound = {mk}: no <setmkbound mk=\"{mk}\"> draws walls of that group")));
        }
        if out.iter().any(|f| f.mk == mk) {
            return Err(cx.err(e, format!("mkbound = {mk}: the group floats twice (one <floating> per group)")));
        }
        if cx.attr(e, "property").is_some() {
            warnings.push(
                cx.err(
                    e,
                    "property left out: it names the contact material of DualSPHysics' DEM or Chrono, which are not offered".into(),
                )
                .to_string(),
            );
        }
        let value = |c: &Element| -> R<f64> {
            cx.check(c, &["value", "comment", "units_comment"], &[])?;
            cx.positive(c, "value")
        };
        let mass_el = cx.one_child(e, "massbody")?;
        let rho_el = cx.one_child(e, "rhopbody")?;
        let rho_attr = match cx.attr(e, "rhopbody") {
            Some(_) => Some(cx.positive(e, "rhopbody")?),
            None => None,
        };
        let mass = match (mass_el, rho_el, rho_attr) {
            (Some(m), None, None) => FloatingMass::Body(value(m)?),
            (None, Some(r), None) => FloatingMass::Density(value(r)?),
            (None, None, Some(r)) => FloatingMass::Density(r),
            (None, None, None) => return Err(cx.err(e, "the body needs its mass: give <massbody value> or rhopbody".into())),
            _ => return Err(cx.err(e, "give the mass once: <massbody>, <rhopbody> or the rhopbody attribute".into())),
        };
        let center = match cx.one_child(e, "center")? {
            Some(c) => Some(cx.point(c, &["comment", "units_comment"])?),
            None => None,
        };
        let inertia = match cx.one_child(e, "inertia")? {
            None => None,
            Some(c) => {
                cx.check(c, &["x", "y", "z", "comment", "units_comment"], &[])?;
                for k in ["x", "z"] {
                    cx.opt_f64(c, k)?;
                }
                Some(cx.positive(c, "y")?)
            }
        };
        // DualSPHysics 5 names the initial velocities linearvelini and
        // angularvelini, earlier versions velini and omegaini.
        let either = |a: &str, b: &str| -> R<Option<&Element>> {
            match (cx.one_child(e, a)?, cx.one_child(e, b)?) {
                (Some(_), Some(c)) => Err(cx.err(c, format!("<{b}> and <{a}> give the same velocity: keep one"))),
                (x, y) => Ok(x.or(y)),
            }
        };
        let mut velini = match either("velini", "linearvelini")? {
            Some(c) => cx.point(c, &["comment", "units_comment"])?,
            None => [0.0; 2],
        };
        // A DOF switch: 1 free, 0 fixed.
        let dof = |c: &Element, k: &str| -> R<bool> {
            match cx.opt_f64(c, k)? {
                None => Ok(true),
                Some(v) if v == 1.0 => Ok(true),
                Some(v) if v == 0.0 => Ok(false),
                Some(v) => Err(cx.err(c, format!("{k} = {v}: expected 1 (free) or 0 (fixed)"))),
            }
        };
        let mut free = [true; 3];
        if let Some(c) = cx.one_child(e, "translationDOF")? {
            cx.check(c, &["x", "y", "z", "comment", "units_comment"], &[])?;
            dof(c, "y")?;
            free[0] = dof(c, "x")?;
            free[1] = dof(c, "z")?;
        }
        if let Some(c) = cx.one_child(e, "rotationDOF")? {
            cx.check(c, &["x", "y", "z", "comment", "units_comment"], &[])?;
            dof(c, "x")?;
            dof(c, "z")?;
            free[2] = dof(c, "y")?;
        }
        let omegaini = match either("omegaini", "angularvelini")? {
            None => 0.0,
            Some(c) => {
                cx.check(c, &["x", "y", "z", "comment", "units_comment"], &[])?;
                for k in ["x", "z"] {
                    if cx.opt_f64(c, k)?.unwrap_or(0.0) != 0.0 {
                        return Err(cx.err(c, format!("{k} must be 0: in 2D (x-z) a body turns about y only")));
                    }
                }
                cx.opt_f64(c, "y")?.unwrap_or(0.0)
            }
        };
        let mut omegaini = omegaini;
        // An initial velocity along a fixed DOF is dropped, as DualSPHysics
        // drops it at the first step.
        for (k, axis) in [(0, "x"), (1, "z")] {
            if !free[k] && velini[k] != 0.0 {
                warnings.push(
                    cx.err(
                        e,
                        format!(
                            "the initial velocity {axis} = {} m/s left out: translationDOF {axis} = 0 fixes the body along {axis}",
                            velini[k]
                        ),
                    )
                    .to_string(),
                );
                velini[k] = 0.0;
            }
        }
        if !free[2] && omegaini != 0.0 {
            warnings.push(
                cx.err(
                    e,
                    format!("the initial angular velocity y = {omegaini} rad/s left out: rotationDOF y = 0 keeps the body from turning"),
                )
                .to_string(),
            );
            omegaini = 0.0;
        }
        out.push(Floating {
            line: e.line,
            mk,
            mass,
            center,
            inertia,
            velini,
            omegaini,
            free,
        });
    }
    Ok(out)
}

/// Reads DualSPHysics' `<special><initialize>`: the mDBC normal
/// operations (`boundnormal_set`, `boundnormal_plane`,
/// `boundnormal_sphere`) on the wall groups `bound_mks`. Fluid velocities
/// are given in `<initials>` here.
pub(super) fn parse_initialize(cx: &Ctx, el: &Element, bound_mks: &[u32]) -> R<Vec<NormalOp>> {
    cx.check(
        el,
        &["active"],
        &[
            "boundnormal_set",
            "boundnormal_plane",
            "boundnormal_sphere",
            "boundnormal_cylinder",
            "fluidvelocity",
        ],
    )?;
    if !cx.bool_attr(el, "active", true)? {
        return Ok(Vec::new());
    }
    let mut ops = Vec::new();
    for e in &el.children {
        if !cx.bool_attr(e, "active", true)? {
            continue;
        }
        let own: &[&str] =
            match e.name.as_str() {
                "fluidvelocity" => return Err(cx.err(
                    e,
                    "<fluidvelocity> is not read here: give the initial velocity of a fluid group in <casedef><initials><velocity mkfluid>"
                        .into(),
                )),
                "boundnormal_cylinder" => {
                    return Err(cx.err(
                        e,
                        "<boundnormal_cylinder> is a 3D shape: in 2D (x-z) give a <boundnormal_sphere> (a circle) or <boundnormal_plane>"
                            .into(),
                    ))
                }
                "boundnormal_set" => &["normal"],
                "boundnormal_plane" => &["point", "limitdist", "normal", "maxdisth"],
                _ => &["center", "radius", "inside", "maxdisth"],
            };
        let mut children = vec!["onlypos"];
        children.extend_from_slice(own);
        cx.check(e, &["mkbound", "active", "comment"], &children)?;
        let mk = parse_mk_list(cx, e, bound_mks)?;
        let onlypos = match cx.one_child(e, "onlypos")? {
            None => None,
            Some(o) => {
                cx.check(o, &["comment"], &["posmin", "posmax"])?;
                let lo = cx.one_child(o, "posmin")?.map(|p| cx.point(p, &["comment"])).transpose()?;
                let hi = cx.one_child(o, "posmax")?.map(|p| cx.point(p, &["comment"])).transpose()?;
                Some((lo.unwrap_or([f64::NEG_INFINITY; 2]), hi.unwrap_or([f64::INFINITY; 2])))
            }
        };
        let v = |name: &str, default: f64| -> R<f64> {
            match cx.one_child(e, name)? {
                None => Ok(default),
                Some(c) => {
                    cx.check(c, &["v", "vdp", "comment"], &[])?;
                    let key = if name == "limitdist" { "vdp" } else { "v" };
                    let x = cx.req_f64(c, key)?;
                    if !(x >= 0.0) {
                        return Err(cx.err(c, format!("{key} = {x} must not be negative")));
                    }
                    Ok(x)
                }
            }
        };
        let normal_of = |unit: bool| -> R<[f64; 2]> {
            let c = cx.req_child(e, "normal")?;
            let n = cx.point(c, &["comment"])?;
            if cx.opt_f64(c, "y")?.unwrap_or(0.0) != 0.0 {
                return Err(cx.err(c, "y must be 0: this version is 2D (x-z), the normal lies in x-z".into()));
            }
            let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
            if !(len > 0.0) {
                return Err(cx.err(c, "the normal is the zero vector: give its direction (x, z)".into()));
            }
            Ok(if unit { [n[0] / len, n[1] / len] } else { n })
        };
        let shape = match e.name.as_str() {
            "boundnormal_set" => NormalShape::Set { normal: normal_of(false)? },
            "boundnormal_plane" => {
                let p = cx.req_child(e, "point")?;
                let point = if cx.bool_attr(p, "auto", false)? {
                    cx.check(p, &["auto", "comment"], &[])?;
                    None
                } else {
                    Some(cx.point(p, &["auto", "comment"])?)
                };
                NormalShape::Plane {
                    point,
                    limitdist: v("limitdist", 0.5)?,
                    normal: normal_of(true)?,
                    maxdisth: v("maxdisth", 2.0)?,
                }
            }
            _ => {
                let c = cx.req_child(e, "center")?;
                let r = cx.req_child(e, "radius")?;
                cx.check(r, &["v", "comment"], &[])?;
                let radius = cx.positive(r, "v")?;
                let i = cx.req_child(e, "inside")?;
                cx.check(i, &["v", "comment"], &[])?;
                NormalShape::Sphere {
                    center: cx.point(c, &["comment"])?,
                    radius,
                    inside: cx.bool_attr(i, "v", true)?,
                    maxdisth: v("maxdisth", 2.0)?,
                }
            }
        };
        ops.push(NormalOp {
            line: e.line,
            mk,
            onlypos,
            shape,
        });
    }
    Ok(ops)
}

/// A DualSPHysics mk list, `mkbound="0,2-4"`, each a `<setmkbound>` group.
fn parse_mk_list(cx: &Ctx, e: &Element, bound_mks: &[u32]) -> R<Vec<u32>> {
    let text = cx.req_str(e, "mkbound")?;
    let bad = || {
        cx.err(
            e,
            format!("mkbound = '{text}': expected the mk of <setmkbound> groups, as a list like 1 or 0,2-4"),
        )
    };
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim) {
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (
                a.trim().parse::<u32>().map_err(|_| bad())?,
                b.trim().parse::<u32>().map_err(|_| bad())?,
            ),
            None => {
                let a = part.parse::<u32>().map_err(|_| bad())?;
                (a, a)
            }
        };
        if a > b {
            return Err(bad());
        }
        for m in a..=b {
            if !bound_mks.contains(&m) {
                return Err(cx.err(
                    e,
                    format!("mkbound = '{text}': no <setmkbound mk=\"{m}\"> draws walls of group {m}"),
                ));
            }
            out.push(m);
        }
    }
    Ok(out)
}

/// Reads the fluid constants of `<constantsdef>` (children other than `<gravity>`).
pub(super) fn parse_fluid_constants(cx: &Ctx, c: &Element) -> R<FluidConstants> {
    let mut k = FluidConstants::default();
    let value = |el: &Element| -> R<f64> {
        cx.check(el, &["value", "auto"], &[])?;
        let v = cx.req_f64(el, "value")?;
        Ok(v)
    };
    let positive = |el: &Element| -> R<f64> {
        let v = value(el)?;
        if v <= 0.0 {
            return Err(cx.err(el, format!("value = {v} must be positive")));
        }
        Ok(v)
    };
    let auto = |el: &Element| -> R<Auto> {
        cx.check(el, &["value", "auto"], &[])?;
        if cx.bool_attr(el, "auto", false)? {
            // DualSPHysics ignores the value of an automatic constant, but a
            // value that is not a number is still a mistake in the file.
            cx.opt_f64(el, "value")?;
            return Ok(Auto::Auto);
        }
        let v = cx.req_f64(el, "value")?;
        if v <= 0.0 {
            return Err(cx.err(el, format!("value = {v} must be positive (or auto=\"true\")")));
        }
        Ok(Auto::Value(v))
    };
    for el in &c.children {
        match el.name.as_str() {
            "gravity" => {}
            "rhop0" => k.rhop0 = positive(el)?,
            "hswl" => k.hswl = auto(el)?,
            "gamma" => k.gamma = positive(el)?,
            "speedsystem" => {
                auto(el)?;
            }
            "coefsound" => k.coefsound = positive(el)?,
            "speedsound" => k.speedsound = auto(el)?,
            "coefh" => k.coefh = positive(el)?,
            "hdp" => k.hdp = Some(positive(el)?),
            // DualSPHysics' particle arrangement: 1 is the square (cubic)
            // lattice, the only one here.
            "lattice" => {
                cx.check(el, &["bound", "fluid"], &[])?;
                for k in ["bound", "fluid"] {
                    if let Some(v) = cx.opt_f64(el, k)? {
                        if v != 1.0 {
                            return Err(cx.err(
                                el,
                                format!("{k} = {v}: this version builds the square lattice only (1); 2 (body-centred) is not available"),
                            ));
                        }
                    }
                }
            }
            // Values GenCase computes: here too, from dp, rhop0, c0 and the
            // material; a given value would be ignored, so it is refused.
            "h" | "b" | "massbound" | "massfluid" => {
                cx.check(el, &["value", "auto"], &[])?;
                cx.opt_f64(el, "value")?;
                if !cx.bool_attr(el, "auto", false)? {
                    return Err(cx.err(
                        el,
                        format!(
                            "<{}> without auto=\"true\": gencase computes it (h from coefh or hdp, b from rhop0, c0 and gamma, the masses from rhop0 dp^2), so a given value would not be used",
                            el.name
                        ),
                    ));
                }
            }
            "cflnumber" => {
                let v = positive(el)?;
                if v > 0.5 {
                    return Err(cx.err(
                        el,
                        format!("cflnumber = {v}: above 0.5 the symplectic step is unstable (DualSPHysics uses 0.1-0.3)"),
                    ));
                }
                k.cfl = v;
            }
            _ => unreachable!("checked by the caller"),
        }
    }
    if c.children.iter().any(|e| e.name == "coefh") && k.hdp.is_some() {
        let el = c.children.iter().find(|e| e.name == "hdp").expect("present");
        return Err(cx.err(el, "give either <coefh> or <hdp>, not both".into()));
    }
    Ok(k)
}

/// Reads the SPH options from the `(element, value)` of each parameter key.
pub(super) fn parse_sph_options<'e>(cx: &Ctx, get: &dyn Fn(&str) -> Option<(&'e Element, String)>) -> R<SphOptions> {
    let mut o = SphOptions::default();
    let num = |key: &str| -> R<Option<(f64, &'e Element)>> {
        match get(key) {
            None => Ok(None),
            Some((el, v)) => Ok(Some((cx.num(el, "value", &v)?, el))),
        }
    };
    let choice = |key: &str, options: &[(&str, &str)]| -> R<Option<(usize, &'e Element)>> {
        let Some((el, v)) = get(key) else { return Ok(None) };
        match options.iter().position(|(n, name)| *n == v || name.eq_ignore_ascii_case(&v)) {
            Some(k) => Ok(Some((k, el))),
            None => Err(cx.err(
                el,
                format!(
                    "{key} = '{v}': expected {}",
                    options
                        .iter()
                        .map(|(n, name)| format!("{n} ({name})"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        }
    };
    let verlet_steps = match num("VerletSteps")? {
        None => 40,
        Some((v, el)) => {
            if !(v >= 1.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX)) {
                return Err(cx.err(
                    el,
                    format!("VerletSteps = {v}: expected a whole number of steps of at least 1 (DualSPHysics uses 40)"),
                ));
            }
            v as u32
        }
    };
    if let Some((k, _)) = choice("StepAlgorithm", &[("1", "verlet"), ("2", "symplectic")])? {
        o.step_algorithm_given = true;
        if k == 0 {
            o.integrator = Integrator::Verlet { steps: verlet_steps };
        }
    }
    // Particle shifting. ShiftCoef and ShiftTFS are read (and checked)
    // without it too, as DualSPHysics' files carry them with Shifting 0.
    let coef = match num("ShiftCoef")? {
        None => -2.0,
        Some((v, el)) => {
            if !(v < 0.0) {
                return Err(cx.err(
                    el,
                    format!("ShiftCoef = {v}: expected a negative coefficient (a shift down the concentration gradient; DualSPHysics' default is -2)"),
                ));
            }
            v
        }
    };
    let tfs = match num("ShiftTFS")? {
        None => 0.0,
        Some((v, el)) => {
            if !(0.0..2.0).contains(&v) {
                return Err(cx.err(
                    el,
                    format!("ShiftTFS = {v}: expected 0 (no free-surface threshold) or a threshold of div r below 2, its value inside the fluid in 2D (DualSPHysics suggests 1.5)"),
                ));
            }
            v
        }
    };
    let modes = [("0", "none"), ("1", "nobound"), ("2", "nofixed"), ("3", "full")];
    o.shifting = match choice("Shifting", &modes)?.map(|m| m.0) {
        Some(1) => Some(ShiftMode::NoBound),
        Some(2) => Some(ShiftMode::NoFixed),
        Some(3) => Some(ShiftMode::Full),
        _ => None,
    }
    .map(|mode| Shifting { mode, coef, tfs });
    // DualSPHysics options that a file may carry at their "off" values.
    // SavePosDouble (and its old name PosDouble): positions are kept in
    // float64 on the CPU and written so; RigidAlgorithm and FtPause:
    // floating bodies only (checked with <floatings> by parse_case);
    // WrnPartsOut: exclusions are always reported (the warnings are
    // gencase's).
    for k in ["SavePosDouble", "PosDouble", "RigidAlgorithm", "FtPause", "WrnPartsOut"] {
        num(k)?;
    }
    // Boundary 2: mDBC (English et al. 2022, DualSPHysics 5.0's form).
    let mdbc = matches!(choice("Boundary", &[("1", "dbc"), ("2", "mdbc")])?, Some((1, _)));
    let slip = match choice("SlipMode", &[("1", "vel0"), ("2", "noslip"), ("3", "freeslip")])? {
        None | Some((0, _)) => SlipMode::Vel0,
        Some((1, _)) => SlipMode::NoSlip,
        Some((_, el)) => {
            return Err(cx.err(
                el,
                "SlipMode = 3: free slip is not offered (DualSPHysics 5.0's mDBC has none; 5.4's is another formulation): give 1 (vel=0) or 2 (no-slip)".into(),
            ))
        }
    };
    let threshold = match num("MdbcThreshold")? {
        None => 0.0,
        Some((v, el)) => {
            if !(v >= 0.0) {
                return Err(cx.err(
                    el,
                    format!("MdbcThreshold = {v}: expected a kernel sum of at least 0 (0, the default, corrects every wall particle with a normal)"),
                ));
            }
            v
        }
    };
    if let Some((v, el)) = num("NoPenetration")? {
        if v != 0.0 {
            return Err(cx.err(
                el,
                format!("NoPenetration = {v}: the penetration control of DualSPHysics 5.4's mDBC is not offered: give 0"),
            ));
        }
    }
    num("MdbcFastSingle")?;
    o.mdbc = mdbc.then_some(Mdbc { slip, threshold });
    // DualSPHysics' fixed step: 0 is off.
    if let Some((v, el)) = num("DtFixed")? {
        if v < 0.0 {
            return Err(cx.err(
                el,
                format!("DtFixed = {v}: expected a time step in seconds, or 0 for the variable (CFL) step"),
            ));
        }
        o.dt_fixed = (v > 0.0).then_some(v);
    }
    for (k, off, what) in [(
        "DtAllParticles",
        "0",
        "the time step always comes from the fluid's particles: give 0",
    )] {
        if let Some((v, el)) = num(k)? {
            if v != off.parse::<f64>().unwrap_or(0.0) {
                return Err(cx.err(el, format!("{k} = {v}: {what}")));
            }
        }
    }
    if let Some((el, v)) = get("DtFixedFile") {
        if v != "NONE" {
            return Err(cx.err(
                el,
                format!("DtFixedFile = '{v}': time steps from a file are not offered: give NONE"),
            ));
        }
    }
    if let Some((k, _)) = choice("Kernel", &[("1", "cubic"), ("2", "wendland")])? {
        o.kernel = if k == 0 { KernelKind::Cubic } else { KernelKind::Wendland };
    }
    let visco = num("Visco")?;
    if let Some((v, el)) = visco {
        if v < 0.0 {
            return Err(cx.err(el, format!("Visco = {v} must not be negative")));
        }
    }
    let treatment = choice("ViscoTreatment", &[("1", "artificial"), ("2", "laminar+sps"), ("3", "laminar")])?;
    o.viscosity = match treatment.map(|t| t.0) {
        Some(1) => Viscosity::LaminarSps(visco.map(|v| v.0).unwrap_or(1e-6)),
        Some(2) => Viscosity::Laminar(visco.map(|v| v.0).unwrap_or(1e-6)),
        _ => Viscosity::Artificial(visco.map(|v| v.0).unwrap_or(0.01)),
    };
    if let Some((v, el)) = num("ViscoBoundFactor")? {
        if v < 0.0 {
            return Err(cx.err(el, format!("ViscoBoundFactor = {v} must not be negative")));
        }
        o.visco_bound_factor = v;
    }
    let delta = match num("DensityDTvalue")? {
        Some((v, el)) if !(0.0..=1.0).contains(&v) => {
            return Err(cx.err(el, format!("DensityDTvalue = {v} must lie in [0, 1] (usually 0.1)")))
        }
        Some((v, _)) => v,
        None => 0.1,
    };
    if let Some((k, _)) = choice(
        "DensityDT",
        &[("0", "none"), ("1", "molteni"), ("2", "fourtakas"), ("3", "fourtakas_full")],
    )? {
        o.diffusion = match k {
            0 => DensityDiffusion::None,
            1 => DensityDiffusion::Molteni(delta),
            _ => DensityDiffusion::Fourtakas(delta),
        };
    }
    if let Some((v, el)) = num("CoefDtMin")? {
        if v <= 0.0 {
            return Err(cx.err(el, format!("CoefDtMin = {v} must be positive")));
        }
        o.coef_dt_min = v;
    }
    // DualSPHysics: 0 gives the default, CoefDtMin h / c0.
    if let Some((v, el)) = num("DtMin")? {
        if v < 0.0 {
            return Err(cx.err(el, format!("DtMin = {v} must be positive (or 0: CoefDtMin h / c0)")));
        }
        o.dt_min = (v > 0.0).then_some(v);
    }
    // DualSPHysics' first time step (0: its default, h / c0). Here every
    // step, the first included, takes its dt from the forces at its start
    // (CFL), so only 0 is meaningful.
    if let Some((v, el)) = num("DtIni")? {
        if v != 0.0 {
            return Err(cx.err(
                el,
                format!(
                    "DtIni = {v}: the first step takes its dt from the initial forces (CFL), as every step does; give 0 or leave DtIni out"
                ),
            ));
        }
    }
    let lo = num("RhopOutMin")?.map(|v| v.0).unwrap_or(700.0);
    let hi = num("RhopOutMax")?;
    let hi_v = hi.map(|v| v.0).unwrap_or(1300.0);
    if !(lo < hi_v) {
        let el = hi.map(|v| v.1).or(get("RhopOutMin").map(|x| x.0)).expect("one of them is given");
        return Err(cx.err(el, format!("RhopOutMin = {lo} must be below RhopOutMax = {hi_v}")));
    }
    o.rho_limits = (lo, hi_v);
    if let Some((v, el)) = num("PartsOutMax")? {
        if !(0.0..=1.0).contains(&v) {
            return Err(cx.err(
                el,
                format!("PartsOutMax = {v} must lie in [0, 1] (a fraction of the fluid particles)"),
            ));
        }
        o.parts_out_max = v;
    }
    // DualSPHysics' newer form of the same limit: the run stops when fewer
    // than this fraction of the fluid particles are left.
    if let Some((v, el)) = num("MinFluidStop")? {
        if get("PartsOutMax").is_some() {
            return Err(cx.err(
                el,
                "MinFluidStop and PartsOutMax both given: they set the same limit (PartsOutMax = 1 - MinFluidStop); give one".into(),
            ));
        }
        if !(0.0..=1.0).contains(&v) {
            return Err(cx.err(
                el,
                format!("MinFluidStop = {v} must lie in [0, 1] (a fraction of the fluid particles)"),
            ));
        }
        o.parts_out_max = 1.0 - v;
    }
    Ok(o)
}

/// A fluid gauge of `<special><gauges>`.
#[derive(Clone, Debug, PartialEq)]
pub enum Gauge {
    /// Pressure at a point (Shepard-normalised SPH interpolation) \[Pa\].
    Pressure {
        /// Column name.
        name: String,
        /// The point (x, z).
        point: [f64; 2],
    },
    /// Velocity at a point \[m/s\].
    Velocity {
        /// Column name.
        name: String,
        /// The point (x, z).
        point: [f64; 2],
    },
    /// Surge front: the largest x reached by the fluid (particle centre plus
    /// dp/2) among the particles with z in [z0, z1] \[m\].
    Front {
        /// Column name.
        name: String,
        /// Lowest and highest z considered.
        z: (f64, f64),
    },
    /// Free-surface elevation on the vertical x between z0 and z1 \[m\]: the
    /// highest z where the SPH-interpolated fluid fraction is at least 0.5.
    Swl {
        /// Column name.
        name: String,
        /// Abscissa of the vertical line.
        x: f64,
        /// Lowest and highest z searched.
        z: (f64, f64),
    },
    /// DualSPHysics `<swl>` (`<point0>`, `<point2>`, `<pointdp>`,
    /// `<masslimit>`): the free surface along any line, as GenCase's gauge
    /// finds it. From `p0` towards `p2`, every `step`, the SPH fluid
    /// fraction sum_j (m_j / rho_j) W is computed; the surface is where it
    /// first falls below `limit` after having been above, interpolated
    /// linearly between the two points (at `p2` when it never falls, at
    /// `p0` when it is never above) \[m, x and z\].
    SwlLine {
        /// Column name.
        name: String,
        /// Start of the line (x, z).
        p0: [f64; 2],
        /// End of the line (x, z).
        p2: [f64; 2],
        /// Distance between the check points \[m\].
        step: f64,
        /// Fluid fraction at the surface (DualSPHysics' masslimit
        /// coefficient; 0.4 in 2D).
        limit: f64,
    },
    /// DualSPHysics `<force mkbound>`: the pressure force of the fluid on
    /// the wall particles of group `mk`, as DualSPHysics' force gauge sums
    /// it: sum over the walls b of m_b sum over the fluid j of
    /// -m_j (p_b + p_j) / (rho_b rho_j) grad W_bj (viscosity left out), per
    /// metre of depth \[N/m, x and z\].
    Force {
        /// Column name.
        name: String,
        /// The wall group (`<setmkbound mk>`).
        mk: u32,
    },
    /// DualSPHysics `<maxz>`: the highest z of the fluid particles within
    /// `dist` of the vertical line x, between z0 and z0 + height (z0 when
    /// there is none) \[m\].
    MaxZ {
        /// Column name.
        name: String,
        /// Abscissa of the vertical line.
        x: f64,
        /// Bottom of the line.
        z0: f64,
        /// Height searched above z0.
        height: f64,
        /// Horizontal distance from the line within which particles count.
        dist: f64,
    },
}

impl Gauge {
    /// Column name.
    pub fn name(&self) -> &str {
        match self {
            Gauge::Pressure { name, .. }
            | Gauge::Velocity { name, .. }
            | Gauge::Front { name, .. }
            | Gauge::Swl { name, .. }
            | Gauge::SwlLine { name, .. }
            | Gauge::Force { name, .. }
            | Gauge::MaxZ { name, .. } => name,
        }
    }
}

/// `<gauges interval="...">`: sampling interval (0: every output) and gauges.
#[derive(Clone, Debug, PartialEq)]
pub struct Gauges {
    /// Sampling interval \[s\]; 0 samples at every output.
    pub interval: f64,
    /// The gauges.
    pub list: Vec<Gauge>,
    /// Interval of each gauge \[s\]: `interval`, or its own (DualSPHysics'
    /// per-gauge `<computedt>`).
    pub intervals: Vec<f64>,
    /// Time window of each gauge (DualSPHysics `<computetime start end>`;
    /// the whole run by default): outside it its cells are left empty.
    pub windows: Vec<(f64, f64)>,
    /// What the DualSPHysics form of the gauges sets that changes nothing
    /// here (the case's warnings).
    pub warnings: Vec<String>,
}

/// The DualSPHysics timing options of `<default>` or of one gauge.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Timing {
    /// `<computedt value>` \[s\].
    dt: Option<f64>,
    /// `<computetime start end>` \[s\].
    window: (Option<f64>, Option<f64>),
}

/// Names of the DualSPHysics timing and output options of a gauge.
const TIMING: [&str; 6] = ["computedt", "computetime", "output", "outputdt", "outputtime", "savevtkpart"];

/// Reads the DualSPHysics timing and output options among the children of
/// `e`, with what they set that changes nothing here in `warnings`.
/// `inherited`: the interval the element's gauges get when it gives no
/// `<computedt>` (the default's), to tell an `<outputdt>` that thins the
/// measurements (a warning) from one that repeats the interval.
fn timing(cx: &Ctx, e: &Element, inherited: Option<f64>, warnings: &mut Vec<String>) -> R<Timing> {
    let mut t = Timing::default();
    let own_dt = match e.children.iter().find(|c| c.name == "computedt") {
        Some(c) => cx.opt_f64(c, "value")?,
        None => None,
    };
    let effective = own_dt.or(inherited);
    for c in e.children.iter().filter(|c| TIMING.contains(&c.name.as_str())) {
        let note = |w: String| cx.err(c, w).to_string();
        match c.name.as_str() {
            "computedt" | "outputdt" => {
                cx.check(c, &["value"], &[])?;
                let v = cx.req_f64(c, "value")?;
                if v < 0.0 {
                    return Err(cx.err(c, format!("value = {v} must not be negative")));
                }
                if c.name == "computedt" {
                    if v == 0.0 {
                        return Err(cx.err(
                            c,
                            "0 (every step) is not offered: give the time between measurements (at least the time step)".into(),
                        ));
                    }
                    t.dt = Some(v);
                } else if v != 0.0 && Some(v) != effective {
                    // outputdt: every computed value is written.
                    warnings.push(note(format!(
                        "outputdt = {v} left out: Gauges.csv holds every measurement (set the interval with <computedt>)"
                    )));
                }
            }
            "computetime" | "outputtime" => {
                cx.check(c, &["start", "end"], &[])?;
                let (a, b) = (cx.opt_f64(c, "start")?, cx.opt_f64(c, "end")?);
                if let (Some(a), Some(b)) = (a, b) {
                    if b < a {
                        return Err(cx.err(c, format!("end = {b} comes before start = {a}")));
                    }
                }
                if c.name == "computetime" {
                    t.window = (a, b);
                } else {
                    warnings.push(note(
                        "outputtime left out: Gauges.csv holds every measurement (set the window with <computetime>)".into(),
                    ));
                }
            }
            "output" => {
                cx.check(c, &["value"], &[])?;
                if !cx.bool_attr(c, "value", true)? {
                    warnings.push(note("output = false left out: Gauges.csv is always written".into()));
                }
            }
            _ => {
                cx.check(c, &["value"], &[])?;
                if cx.bool_attr(c, "value", false)? {
                    warnings.push(note("savevtkpart left out: no VTK files of the gauges are written".into()));
                }
            }
        }
    }
    Ok(t)
}

/// A DualSPHysics point child (`<point0>`, ...): x, z (y read and ignored).
fn point_child(cx: &Ctx, e: &Element, name: &str) -> R<[f64; 2]> {
    cx.point(cx.req_child(e, name)?, &[])
}

/// A DualSPHysics length option: `value` \[m\], `coefdp` (times dp) or
/// `coefh` (times h), one of them.
fn length_child(cx: &Ctx, e: &Element, name: &str, dp: f64, h: f64, coefh: bool) -> R<Option<f64>> {
    let Some(c) = cx.one_child(e, name)? else {
        return Ok(None);
    };
    let allowed: &[&str] = if coefh {
        &["value", "coefdp", "coefh"]
    } else {
        &["value", "coefdp"]
    };
    cx.check(c, allowed, &[])?;
    let given: Vec<&str> = allowed.iter().copied().filter(|k| cx.attr(c, k).is_some()).collect();
    if given.len() != 1 {
        return Err(cx.err(c, format!("give one of {}", allowed.join(", "))));
    }
    let v = cx.positive(c, given[0])?;
    Ok(Some(match given[0] {
        "coefdp" => v * dp,
        "coefh" => v * h,
        _ => v,
    }))
}

/// Reads DualSPHysics' `<special><damping>`: `<dampingzone>` children
/// with `<limitmin>`, `<limitmax>` (x, y, z; y the same in both, the case
/// is 2D), `<overlimit value>` (default 0, >= 0), `<redumax value>`
/// (default 10, >= 0) and `<factorxyz>` (x, z; default 1, >= 0; y read and
/// ignored). `active="false"` switches the whole list or one zone off, as
/// in DualSPHysics. DualSPHysics' box and cylinder zones and the
/// `<domain>` limit of a plane zone are refused with what to do instead.
pub(super) fn parse_damping(cx: &Ctx, d: &Element) -> R<DampingZones> {
    cx.check(d, &["active"], &["dampingzone", "dampingbox", "dampingcylinder"])?;
    let mut zones = Vec::new();
    if !cx.bool_attr(d, "active", true)? {
        return Ok(DampingZones::default());
    }
    for z in &d.children {
        if z.name != "dampingzone" {
            return Err(cx.err(
                z,
                format!(
                    "<{}> is not offered here: give a <dampingzone> (a zone past a line, from <limitmin> to <limitmax>)",
                    z.name
                ),
            ));
        }
        cx.check(
            z,
            &["active"],
            &["limitmin", "limitmax", "overlimit", "redumax", "factorxyz", "domain"],
        )?;
        if !cx.bool_attr(z, "active", true)? {
            continue;
        }
        if let Some(dom) = cx.one_child(z, "domain")? {
            return Err(cx.err(
                dom,
                "a <domain> limit of a damping zone is not offered here: the zone acts past its line over the whole flume".into(),
            ));
        }
        let (lo_el, hi_el) = (cx.req_child(z, "limitmin")?, cx.req_child(z, "limitmax")?);
        let lo = cx.point(lo_el, &[])?;
        let hi = cx.point(hi_el, &[])?;
        let (ylo, yhi) = (cx.opt_f64(lo_el, "y")?.unwrap_or(0.0), cx.opt_f64(hi_el, "y")?.unwrap_or(0.0));
        if ylo != yhi {
            return Err(cx.err(
                hi_el,
                format!("y = {yhi} differs from <limitmin> y = {ylo}: this version is 2D (x-z), the zone's direction must lie in x-z"),
            ));
        }
        let value = |name: &str, default: f64| -> R<f64> {
            let Some(e) = cx.one_child(z, name)? else {
                return Ok(default);
            };
            cx.check(e, &["value"], &[])?;
            let v = cx.req_f64(e, "value")?;
            if v < 0.0 {
                return Err(cx.err(e, format!("value = {v} must not be negative")));
            }
            Ok(v)
        };
        let over = value("overlimit", 0.0)?;
        let redumax = value("redumax", 10.0)?;
        let factor = match cx.one_child(z, "factorxyz")? {
            None => [1.0, 1.0],
            Some(f) => {
                cx.check(f, &["x", "y", "z"], &[])?;
                cx.opt_f64(f, "y")?;
                let mut out = [1.0, 1.0];
                for (k, name) in ["x", "z"].into_iter().enumerate() {
                    if let Some(v) = cx.opt_f64(f, name)? {
                        if v < 0.0 {
                            return Err(cx.err(f, format!("{name} = {v} must not be negative (a factor of the reduction)")));
                        }
                        out[k] = v;
                    }
                }
                out
            }
        };
        let Some(zone) = DampingZone::new(lo, hi, over, redumax, factor) else {
            return Err(cx.err(
                hi_el,
                "<limitmax> is the point <limitmin>: the two give the zone's direction and must differ".into(),
            ));
        };
        if zones.len() == MAX_DAMPING_ZONES {
            return Err(cx.err(
                z,
                format!("more than {MAX_DAMPING_ZONES} damping zones: at most {MAX_DAMPING_ZONES} are offered"),
            ));
        }
        zones.push(zone);
    }
    Ok(DampingZones::new(&zones).expect("at most MAX_DAMPING_ZONES zones"))
}

/// Reads `<gauges>`: lpmsph's form (`interval`, gauges with attributes) or
/// DualSPHysics' (`<default>` and per-gauge timing, `<velocity>` with a
/// `<point>`, `<swl>` along a line, `<maxz>`, `<force>`). `dp` and `h` turn
/// the `coefdp` and `coefh` of DualSPHysics' lengths into metres;
/// `bound_mks` are the wall groups the geometry draws.
pub(super) fn parse_gauges(cx: &Ctx, g: &Element, dp: f64, h: f64, bound_mks: &[u32]) -> R<Gauges> {
    cx.check(
        g,
        &["interval"],
        &["default", "pressure", "velocity", "swl", "front", "maxz", "force", "mesh"],
    )?;
    let mut warnings = Vec::new();
    let default = match cx.one_child(g, "default")? {
        Some(d) => {
            cx.check(d, &[], &TIMING)?;
            timing(cx, d, None, &mut warnings)?
        }
        None => Timing::default(),
    };
    let interval = match (cx.opt_f64(g, "interval")?, default.dt) {
        (Some(_), Some(_)) => {
            return Err(cx.err(g, "give the interval once: interval= or <default><computedt>, not both".into()));
        }
        (Some(t), None) if t < 0.0 => return Err(cx.err(g, format!("interval = {t} must not be negative"))),
        (t, d) => t.or(d).unwrap_or(0.0),
    };
    let mut list: Vec<Gauge> = Vec::new();
    let mut windows = Vec::new();
    let mut intervals = Vec::new();
    for e in g.children.iter().filter(|e| e.name != "default") {
        if e.name == "mesh" {
            return Err(cx.err(
                e,
                "the DualSPHysics <mesh> gauge is not offered: gauges here are pressure, velocity, swl, maxz, force and front".into(),
            ));
        }
        let name = cx.req_str(e, "name")?.to_string();
        if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(cx.err(
                e,
                format!("gauge name '{name}' must use letters, digits, '_' or '-' (it names a CSV column)"),
            ));
        }
        if list.iter().any(|x| x.name() == name) {
            return Err(cx.err(e, format!("gauge name '{name}' given twice")));
        }
        // The DualSPHysics form: options as child elements.
        let ds = !e.children.is_empty() || e.name == "maxz" || e.name == "force";
        let mut window = default.window;
        let mut own = None;
        if ds {
            let t = timing(cx, e, default.dt, &mut warnings)?;
            own = t.dt;
            if t.window != (None, None) {
                window = t.window;
            }
        }
        list.push(match (e.name.as_str(), ds) {
            ("pressure", _) | ("velocity", false) => {
                let point = cx.point(e, &["name"])?;
                if e.name == "pressure" {
                    Gauge::Pressure { name, point }
                } else {
                    Gauge::Velocity { name, point }
                }
            }
            ("velocity", true) => {
                cx.check(e, &["name"], &[&TIMING[..], &["point"]].concat())?;
                Gauge::Velocity {
                    name,
                    point: point_child(cx, e, "point")?,
                }
            }
            ("swl", true) => {
                cx.check(e, &["name"], &[&TIMING[..], &["point0", "point2", "pointdp", "masslimit"]].concat())?;
                let (p0, p2) = (point_child(cx, e, "point0")?, point_child(cx, e, "point2")?);
                if p0 == p2 {
                    return Err(cx.err(e, "point0 and point2 are the same point: the gauge needs a line".into()));
                }
                let step = length_child(cx, e, "pointdp", dp, h, false)?.unwrap_or(0.5 * dp);
                let limit = match cx.one_child(e, "masslimit")? {
                    None => 0.4,
                    Some(m) => {
                        cx.check(m, &["coef", "value"], &[])?;
                        if cx.attr(m, "value").is_some() {
                            return Err(cx.err(
                                m,
                                "give the coefficient (coef, the fluid fraction at the surface; 0.4 in 2D) rather than a mass value".into(),
                            ));
                        }
                        let c = cx.positive(m, "coef")?;
                        if c >= 1.0 {
                            return Err(cx.err(m, format!("coef = {c}: the fluid fraction at the surface lies below 1")));
                        }
                        c
                    }
                };
                let n = ((p2[0] - p0[0]).hypot(p2[1] - p0[1]) / step).ceil();
                if n > 1e6 {
                    return Err(cx.err(e, format!("{n} check points along the line: give a larger <pointdp>")));
                }
                Gauge::SwlLine { name, p0, p2, step, limit }
            }
            ("force", _) => {
                cx.check(e, &["name", "mkbound"], &TIMING)?;
                let mk = cx
                    .u32_attr(e, "mkbound")?
                    .ok_or_else(|| cx.err(e, "missing attribute 'mkbound'".into()))?;
                if !bound_mks.contains(&mk) {
                    return Err(cx.err(
                        e,
                        format!(
                            "mkbound = {mk}: no <setmkbound mk=\"{mk}\"> draws walls of that group (the forces on a solid are in Fsi.csv)"
                        ),
                    ));
                }
                Gauge::Force { name, mk }
            }
            ("maxz", _) => {
                cx.check(e, &["name"], &[&TIMING[..], &["point0", "height", "distlimit"]].concat())?;
                let p0 = point_child(cx, e, "point0")?;
                let hel = cx.req_child(e, "height")?;
                cx.check(hel, &["value"], &[])?;
                Gauge::MaxZ {
                    name,
                    x: p0[0],
                    z0: p0[1],
                    height: cx.positive(hel, "value")?,
                    dist: length_child(cx, e, "distlimit", dp, h, true)?
                        .ok_or_else(|| cx.err(e, "missing child element <distlimit>".into()))?,
                }
            }
            (kind, _) => {
                let attrs: &[&str] = if kind == "swl" {
                    &["name", "x", "z0", "z1"]
                } else {
                    &["name", "z0", "z1"]
                };
                cx.check(e, attrs, &[])?;
                let (z0, z1) = (cx.req_f64(e, "z0")?, cx.req_f64(e, "z1")?);
                if z1 <= z0 {
                    return Err(cx.err(e, format!("z1 = {z1} must exceed z0 = {z0}")));
                }
                if kind == "swl" {
                    Gauge::Swl {
                        name,
                        x: cx.req_f64(e, "x")?,
                        z: (z0, z1),
                    }
                } else {
                    Gauge::Front { name, z: (z0, z1) }
                }
            }
        });
        windows.push((window.0.unwrap_or(f64::NEG_INFINITY), window.1.unwrap_or(f64::INFINITY)));
        intervals.push(own.unwrap_or(interval));
    }
    if list.is_empty() {
        return Err(cx.err(g, "<gauges> holds no <pressure>, <velocity>, <swl>, <maxz> or <front>".into()));
    }
    Ok(Gauges {
        interval,
        list,
        intervals,
        windows,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn op(mk: u32, onlypos: Option<([f64; 2], [f64; 2])>, shape: NormalShape) -> NormalOp {
        NormalOp {
            line: 1,
            mk: vec![mk],
            onlypos,
            shape,
        }
    }

    /// The mDBC normal operations: a plane with an automatic point lies
    /// limitdist dp past the group's outermost particle (per group, within
    /// onlypos), particles beyond maxdisth h get none; a circle's normals
    /// point to it from inside (a body) or outside (a round tank); a set
    /// gives its vector; later operations overwrite earlier ones only on
    /// the particles they select.
    #[test]
    fn normal_operations_give_the_vector_to_the_boundary() {
        let (h, dp) = (0.015, 0.01);
        // A floor of three layers (z = -0.005, -0.015, -0.025) of group 0
        // and a particle of group 1.
        let mut pos = Vec::new();
        let mut mk = Vec::new();
        for l in 0..3 {
            for i in 0..4 {
                pos.push([0.01 * f64::from(i), -0.005 - 0.01 * f64::from(l)]);
                mk.push(0);
            }
        }
        pos.push([0.5, 0.5]);
        mk.push(1);
        let mut n = vec![[0.0; 2]; pos.len()];
        let up = NormalShape::Plane {
            point: None,
            limitdist: 0.5,
            normal: [0.0, 1.0],
            maxdisth: 2.0,
        };
        op(0, None, up).apply(&pos, &mk, h, dp, &mut n);
        for (i, p) in pos.iter().enumerate().take(12) {
            let want = -p[1];
            assert!((n[i][1] - want).abs() < 1e-15 && n[i][0] == 0.0, "particle {i}: {:?}", n[i]);
        }
        assert_eq!(n[12], [0.0; 2], "another group is left alone");
        // maxdisth 1.2 (0.018 m): the third layer (0.025 from z = 0) gets none.
        let near = NormalShape::Plane {
            point: Some([0.0, 0.0]),
            limitdist: 0.5,
            normal: [0.0, 1.0],
            maxdisth: 1.2,
        };
        op(0, None, near).apply(&pos, &mk, h, dp, &mut n);
        assert!(n[4][1] > 0.0 && n[8] == [0.0; 2], "{:?} {:?}", n[4], n[8]);
        // onlypos: a set on the first column only.
        op(0, Some(([-1.0, -1.0], [0.001, 1.0])), NormalShape::Set { normal: [0.3, 0.0] }).apply(&pos, &mk, h, dp, &mut n);
        assert_eq!((n[0], n[4]), ([0.3, 0.0], [0.3, 0.0]));
        assert!(n[1][1] > 0.0, "outside onlypos untouched: {:?}", n[1]);
        // A circle of radius 0.1 about (0.5, 0.4): group 1's particle sits
        // outside it, 0.0 above; inside = false reaches it, inside = true not.
        let circle = |inside| NormalShape::Sphere {
            center: [0.5, 0.4],
            radius: 0.09,
            inside,
            maxdisth: 2.0,
        };
        op(1, None, circle(true)).apply(&pos, &mk, h, dp, &mut n);
        assert_eq!(n[12], [0.0; 2]);
        op(1, None, circle(false)).apply(&pos, &mk, h, dp, &mut n);
        assert!(n[12][0].abs() < 1e-15 && (n[12][1] + 0.01).abs() < 1e-12, "{:?}", n[12]);
    }
}
