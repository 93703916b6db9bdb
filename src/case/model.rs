//! The validated case: what `gencase` builds particles from and what the
//! solver runs. All lengths in metres, times in seconds, stresses in pascals.

use crate::model::material::Material;

/// Geometry command of `<commands><mainlist>`, in document order.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// `<setmksolid mk="N"/>`: following shapes create particles of group N.
    SetMkSolid {
        /// The group number.
        mk: u32,
    },
    /// `<setmkbound mk="N"/>`: following shapes create fixed wall particles of
    /// group N (DualSPHysics boundary particles).
    SetMkBound {
        /// The group number.
        mk: u32,
    },
    /// `<setmkfluid mk="N"/>`: following shapes create fluid particles of group N.
    SetMkFluid {
        /// The group number.
        mk: u32,
    },
    /// `<setmkvoid/>` (DualSPHysics): following shapes remove the particles
    /// inside them, until the next `<setmk...>`.
    SetMkVoid,
    /// `<setdrawmode mode="full|void"/>`: fill shapes, or remove particles inside them.
    SetDrawMode {
        /// True for `void` (carve).
        void: bool,
    },
    /// A shape filled with lattice sites.
    Draw {
        /// The shape, in the coordinates of the domain (any `<move>`,
        /// `<rotate>` or `<scale>` before it already applied).
        shape: Shape,
        /// The element that drew it (`drawbox`, ...), for messages.
        element: &'static str,
        /// Source line, for messages.
        line: usize,
    },
    /// `<fillbox x= z=>` (DualSPHysics): a flood fill from the seed point
    /// through the 4-connected sites of the kinds `modefill` names, inside
    /// the box, with the current group (or carving, in void draw mode).
    /// `<fillpoint>` is the same fill bounded by the domain.
    Fill {
        /// Seed point (x, z).
        seed: [f64; 2],
        /// Lower corner of the box that bounds the fill (x, z).
        min: [f64; 2],
        /// Upper corner (x, z).
        max: [f64; 2],
        /// The exact region when the box of a `<fillbox>` was rotated (its
        /// sites must also lie inside it); `None`: the box `min .. max`.
        region: Option<Shape>,
        /// The kinds of site the fill goes through and replaces.
        modes: FillModes,
        /// `fillbox` or `fillpoint`, for messages.
        element: &'static str,
        /// Source line, for messages.
        line: usize,
    },
}

/// `<modefill>` of a `<fillbox>`: which sites the flood fill goes through
/// (`void | fluid | bound`, DualSPHysics names; at least one).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FillModes {
    /// Empty sites (`void`).
    pub void: bool,
    /// Fluid sites (`fluid`).
    pub fluid: bool,
    /// Wall sites (`bound`).
    pub bound: bool,
}

/// A 2D shape in the x-z plane.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// `<drawbox>`: axis-aligned box from `point` with `size`.
    Box {
        /// Lower corner (x, z).
        min: [f64; 2],
        /// Upper corner (x, z).
        max: [f64; 2],
    },
    /// `<drawpolygon>`: closed polygon (even-odd rule), vertices (x, z).
    Polygon {
        /// Vertices in order.
        points: Vec<[f64; 2]>,
    },
    /// `<drawbox>` with `<boxfill>` faces (DualSPHysics): the layer of
    /// sites just inside each chosen face of the box, `layer` (one dp)
    /// thick.
    BoxFaces {
        /// Lower corner (x, z).
        min: [f64; 2],
        /// Upper corner (x, z).
        max: [f64; 2],
        /// Faces drawn: bottom (z = min), top (z = max), left (x = min), right (x = max).
        faces: BoxFaces,
        /// Thickness of a face layer \[m\]: the particle spacing.
        layer: f64,
        /// `<layers vdp="0,1,2">`: the box is drawn once per entry, grown
        /// by that many layers on every side (negative: shrunk); `[0]`
        /// without `<layers>`.
        offsets: Vec<f64>,
    },
    /// `<drawcircle>` (DualSPHysics `drawcylinder` seen end-on): disk.
    Circle {
        /// Centre (x, z).
        center: [f64; 2],
        /// Radius.
        radius: f64,
    },
    /// A shape moved and rotated as a rigid body (the faces of a rotated
    /// `<boxfill>` box, whose layers must stay one dp thick): a point is
    /// inside when `to_local` takes it inside `shape`.
    Rigid {
        /// The shape in its own coordinates.
        shape: Box<Shape>,
        /// From the domain's coordinates to the shape's (a rotation and a
        /// translation).
        to_local: Transform2,
    },
}

/// A 2D affine map of the x-z plane, `p -> a p + t`: the transformation
/// matrix of GenCase's `<move>`, `<rotate>`, `<scale>` and `<matrixreset>`,
/// reduced to the plane of a 2D case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform2 {
    /// Linear part, rows (x, z).
    pub a: [[f64; 2]; 2],
    /// Translation (x, z).
    pub t: [f64; 2],
}

impl Transform2 {
    /// The identity.
    pub const IDENTITY: Transform2 = Transform2 {
        a: [[1.0, 0.0], [0.0, 1.0]],
        t: [0.0, 0.0],
    };
    /// A translation by `d` (x, z).
    pub fn translation(d: [f64; 2]) -> Transform2 {
        Transform2 { t: d, ..Self::IDENTITY }
    }
    /// A scaling by `s` (x, z) about the origin.
    pub fn scaling(s: [f64; 2]) -> Transform2 {
        Transform2 {
            a: [[s[0], 0.0], [0.0, s[1]]],
            t: [0.0, 0.0],
        }
    }
    /// A rotation by `deg` degrees about the point `c` (x, z),
    /// counter-clockwise in a view with x to the right and z up.
    pub fn rotation_about(deg: f64, c: [f64; 2]) -> Transform2 {
        let r = deg.to_radians();
        // Exact quarter turns, so that a box turned by 90 degrees keeps its
        // edges on the lattice.
        let (sn, cs) = if deg.rem_euclid(90.0) == 0.0 {
            match (deg.rem_euclid(360.0) / 90.0) as i32 {
                0 => (0.0, 1.0),
                1 => (1.0, 0.0),
                2 => (0.0, -1.0),
                _ => (-1.0, 0.0),
            }
        } else {
            r.sin_cos()
        };
        let a = [[cs, -sn], [sn, cs]];
        let t = [c[0] - (a[0][0] * c[0] + a[0][1] * c[1]), c[1] - (a[1][0] * c[0] + a[1][1] * c[1])];
        Transform2 { a, t }
    }
    /// `self` after `other`: the map `p -> self(other(p))` (GenCase appends
    /// each new operation this way, so the last one written acts first on
    /// the shapes that follow).
    pub fn then_apply(&self, other: &Transform2) -> Transform2 {
        let (a, b) = (&self.a, &other.a);
        let m = [
            [a[0][0] * b[0][0] + a[0][1] * b[1][0], a[0][0] * b[0][1] + a[0][1] * b[1][1]],
            [a[1][0] * b[0][0] + a[1][1] * b[1][0], a[1][0] * b[0][1] + a[1][1] * b[1][1]],
        ];
        let t = self.apply(other.t);
        Transform2 { a: m, t }
    }
    /// The image of the point `p`.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let v = self.apply_vector(p);
        [v[0] + self.t[0], v[1] + self.t[1]]
    }
    /// The image of the vector `v` (the linear part alone: a direction or
    /// a displacement turns and stretches, it does not move).
    pub fn apply_vector(&self, v: [f64; 2]) -> [f64; 2] {
        [self.a[0][0] * v[0] + self.a[0][1] * v[1], self.a[1][0] * v[0] + self.a[1][1] * v[1]]
    }
    /// The inverse map (`None` when the linear part is singular).
    pub fn inverse(&self) -> Option<Transform2> {
        let a = &self.a;
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        if !(det.is_finite() && det != 0.0) {
            return None;
        }
        let m = [[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]];
        let t = [
            -(m[0][0] * self.t[0] + m[0][1] * self.t[1]),
            -(m[1][0] * self.t[0] + m[1][1] * self.t[1]),
        ];
        Some(Transform2 { a: m, t })
    }
    /// True for the identity.
    pub fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }
    /// True when the linear part is diagonal: moves and scales, no rotation
    /// (axis-aligned boxes stay axis-aligned).
    pub fn is_axis_aligned(&self) -> bool {
        self.a[0][1] == 0.0 && self.a[1][0] == 0.0
    }
    /// The scale factor when the linear part is a rotation (or reflection)
    /// times one scale, which keeps circles circles; `None` otherwise.
    pub fn similarity_scale(&self) -> Option<f64> {
        let a = &self.a;
        let (c0, c1) = (a[0][0].hypot(a[1][0]), a[0][1].hypot(a[1][1]));
        let dot = a[0][0] * a[0][1] + a[1][0] * a[1][1];
        let tol = 1e-12 * c0.max(c1);
        ((c0 - c1).abs() <= tol && dot.abs() <= tol * c0.max(c1)).then_some(c0)
    }
}

/// The faces of a `<boxfill>` (2D: the y faces `front` and `back` do not exist).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BoxFaces {
    /// The face at z = min.
    pub bottom: bool,
    /// The face at z = max.
    pub top: bool,
    /// The face at x = min.
    pub left: bool,
    /// The face at x = max.
    pub right: bool,
}

impl Shape {
    /// True when the point lies inside the shape.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Shape::Box { min, max } => p[0] >= min[0] && p[0] <= max[0] && p[1] >= min[1] && p[1] <= max[1],
            Shape::BoxFaces {
                min,
                max,
                faces,
                layer,
                offsets,
            } => offsets.iter().any(|v| {
                // Inside the closed box (grown by v layers) and within one
                // layer of a chosen face: [min, min + layer) and
                // (max - layer, max], so each face takes exactly one row of
                // the lattice.
                let (min, max) = ([min[0] - v * layer, min[1] - v * layer], [max[0] + v * layer, max[1] + v * layer]);
                let inside = p[0] >= min[0] && p[0] <= max[0] && p[1] >= min[1] && p[1] <= max[1];
                inside
                    && ((faces.bottom && p[1] < min[1] + layer)
                        || (faces.top && p[1] > max[1] - layer)
                        || (faces.left && p[0] < min[0] + layer)
                        || (faces.right && p[0] > max[0] - layer))
            }),
            Shape::Circle { center, radius } => {
                let (dx, dz) = (p[0] - center[0], p[1] - center[1]);
                dx * dx + dz * dz <= radius * radius
            }
            Shape::Rigid { shape, to_local } => shape.contains(to_local.apply(p)),
            Shape::Polygon { points } => {
                let mut inside = false;
                let n = points.len();
                for i in 0..n {
                    let (a, b) = (points[i], points[(i + n - 1) % n]);
                    if (a[1] > p[1]) != (b[1] > p[1]) {
                        let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                        if p[0] < x {
                            inside = !inside;
                        }
                    }
                }
                inside
            }
        }
    }
    /// The shape moved by `m` (the current `<move>`/`<rotate>`/`<scale>`
    /// matrix): a box stays a box under moves and scales and becomes a
    /// polygon when rotated; a circle stays a circle under a similarity; the
    /// faces of a `<boxfill>` box are carried as a rigid body, so their
    /// layers stay one dp thick. The error says what cannot be drawn: a
    /// circle under unequal scales (an ellipse) and box faces both rotated
    /// and scaled.
    pub fn transformed(&self, m: &Transform2) -> Result<Shape, String> {
        if m.is_identity() {
            return Ok(self.clone());
        }
        let sorted = |a: [f64; 2], b: [f64; 2]| ([a[0].min(b[0]), a[1].min(b[1])], [a[0].max(b[0]), a[1].max(b[1])]);
        Ok(match self {
            Shape::Box { min, max } if m.is_axis_aligned() => {
                let (min, max) = sorted(m.apply(*min), m.apply(*max));
                Shape::Box { min, max }
            }
            Shape::Box { min, max } => Shape::Polygon {
                points: [[min[0], min[1]], [max[0], min[1]], [max[0], max[1]], [min[0], max[1]]]
                    .map(|c| m.apply(c))
                    .to_vec(),
            },
            Shape::Polygon { points } => Shape::Polygon {
                points: points.iter().map(|p| m.apply(*p)).collect(),
            },
            Shape::Circle { center, radius } => match m.similarity_scale() {
                Some(s) => Shape::Circle {
                    center: m.apply(*center),
                    radius: radius * s,
                },
                None => {
                    return Err(format!(
                    "a circle under the unequal scales ({}, {}) of the current <scale> would be an ellipse, which gencase does not draw",
                    m.a[0][0].hypot(m.a[1][0]),
                    m.a[0][1].hypot(m.a[1][1])
                ))
                }
            },
            Shape::BoxFaces {
                min,
                max,
                faces,
                layer,
                offsets,
            } if m.is_axis_aligned() => {
                // A mirror (negative scale) swaps the faces it turns over.
                let (sx, sz) = (m.a[0][0] < 0.0, m.a[1][1] < 0.0);
                let (min, max) = sorted(m.apply(*min), m.apply(*max));
                Shape::BoxFaces {
                    min,
                    max,
                    faces: BoxFaces {
                        bottom: if sz { faces.top } else { faces.bottom },
                        top: if sz { faces.bottom } else { faces.top },
                        left: if sx { faces.right } else { faces.left },
                        right: if sx { faces.left } else { faces.right },
                    },
                    layer: *layer,
                    offsets: offsets.clone(),
                }
            }
            // Carried as a rigid body, composed with any earlier motion.
            Shape::BoxFaces { .. } | Shape::Rigid { .. } => {
                let (inner, whole) = match self {
                    Shape::Rigid { shape, to_local } => (
                        shape.as_ref().clone(),
                        m.then_apply(&to_local.inverse().ok_or("singular transformation")?),
                    ),
                    _ => (self.clone(), *m),
                };
                if whole.similarity_scale().is_none_or(|s| (s - 1.0).abs() > 1e-12) {
                    return Err("the faces of a box both rotated and scaled: give the box its scaled size instead of a <scale>".into());
                }
                Shape::Rigid {
                    shape: Box::new(inner),
                    to_local: whole.inverse().ok_or("singular transformation")?,
                }
            }
        })
    }
    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Shape::Box { min, max } => (*min, *max),
            Shape::BoxFaces {
                min, max, layer, offsets, ..
            } => {
                let grow = offsets.iter().fold(0.0f64, |a, v| a.max(*v)) * layer;
                ([min[0] - grow, min[1] - grow], [max[0] + grow, max[1] + grow])
            }
            Shape::Circle { center, radius } => ([center[0] - radius, center[1] - radius], [center[0] + radius, center[1] + radius]),
            Shape::Rigid { shape, to_local } => {
                // The shape's own bounds, carried back to the domain.
                let (lo, hi) = shape.bounds();
                let back = to_local.inverse().unwrap_or(Transform2::IDENTITY);
                let corners = [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]].map(|c| back.apply(c));
                let mut b = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
                for c in corners {
                    for d in 0..2 {
                        b.0[d] = b.0[d].min(c[d]);
                        b.1[d] = b.1[d].max(c[d]);
                    }
                }
                b
            }
            Shape::Polygon { points } => {
                let mut lo = [f64::INFINITY; 2];
                let mut hi = [f64::NEG_INFINITY; 2];
                for p in points {
                    for d in 0..2 {
                        lo[d] = lo[d].min(p[d]);
                        hi[d] = hi[d].max(p[d]);
                    }
                }
                (lo, hi)
            }
        }
    }
}

/// `<solid mk material>`: which material a group of particles is made of.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidDef {
    /// Group number.
    pub mk: u32,
    /// Index into [`Case::materials`].
    pub material: usize,
}

/// How an initial crack is represented (paper Fig. 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrackMethod {
    /// Remove Bonds crossing the crack segment (K_I by paper Eq. 6).
    RemoveBonds,
    /// Remove the Particles on the crack segment (K_I by paper Eq. 5).
    RemoveParticles,
}

impl CrackMethod {
    /// The XML name: `RB` or `RP`.
    pub fn name(self) -> &'static str {
        match self {
            Self::RemoveBonds => "RB",
            Self::RemoveParticles => "RP",
        }
    }
    /// Geometry factor c in K_I = c sigma_1 sqrt(pi Dp): Eq. 6 (RB) or Eq. 5 (RP).
    pub fn sif_factor(self) -> f64 {
        match self {
            Self::RemoveBonds => {
                let s2 = std::f64::consts::SQRT_2;
                8.0 * 2f64.powf(0.25) / ((4.0 + s2) * (2.0 + s2).sqrt())
            }
            Self::RemoveParticles => 1.0,
        }
    }
}

/// An initial crack: a segment from `start` (usually on or outside the surface) to `tip`.
#[derive(Clone, Debug, PartialEq)]
pub struct Crack {
    /// Name used in outputs.
    pub name: String,
    /// RB or RP.
    pub method: CrackMethod,
    /// Start point (x, z) as written.
    pub start: [f64; 2],
    /// Tip (x, z) as written.
    pub tip: [f64; 2],
    /// Snap an axis-aligned crack onto the lattice so that Fig. 2 holds.
    pub snap: bool,
    /// Source line.
    pub line: usize,
}

/// A face of a particle selection: the outermost lattice column or row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Face {
    /// Smallest x.
    XMin,
    /// Largest x.
    XMax,
    /// Smallest z.
    ZMin,
    /// Largest z.
    ZMax,
}

impl Face {
    /// Parses `xmin|xmax|zmin|zmax`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "xmin" => Some(Self::XMin),
            "xmax" => Some(Self::XMax),
            "zmin" => Some(Self::ZMin),
            "zmax" => Some(Self::ZMax),
            _ => None,
        }
    }
}

/// Which particles a boundary condition or probe acts on: the intersection of
/// the filters that are given (none given: every solid particle).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Selection {
    /// Only particles of this group.
    pub mk: Option<u32>,
    /// Only the outermost column/row on this side (of the mk-filtered set).
    pub face: Option<Face>,
    /// Only particles inside this box (min, max).
    pub region: Option<([f64; 2], [f64; 2])>,
    /// Only the particle(s) nearest to this point (ties within 1e-6 Dp all taken).
    pub near: Option<[f64; 2]>,
}

/// Time profile multiplying a boundary condition's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Profile {
    /// Always 1.
    Constant,
    /// 0 before `start`, 1 from `start` on.
    Step {
        /// Switch-on time.
        start: f64,
    },
    /// 0 before `start`, then (t - start) / duration, held at 1 if `saturate`.
    Ramp {
        /// Start time.
        start: f64,
        /// Time to reach 1.
        duration: f64,
        /// Hold at 1 after `start + duration` (otherwise grows without bound).
        saturate: bool,
    },
    /// Piecewise linear through (t, factor) points, constant outside.
    Table {
        /// Points with increasing t.
        points: Vec<(f64, f64)>,
    },
}

impl Profile {
    /// Factor at time `t`.
    pub fn factor(&self, t: f64) -> f64 {
        match self {
            Profile::Constant => 1.0,
            Profile::Step { start } => {
                if t >= *start {
                    1.0
                } else {
                    0.0
                }
            }
            Profile::Ramp { start, duration, saturate } => {
                let f = ((t - start) / duration).max(0.0);
                if *saturate {
                    f.min(1.0)
                } else {
                    f
                }
            }
            Profile::Table { points } => {
                if t <= points[0].0 {
                    return points[0].1;
                }
                for w in points.windows(2) {
                    if t <= w[1].0 {
                        let s = (t - w[0].0) / (w[1].0 - w[0].0);
                        return w[0].1 + s * (w[1].1 - w[0].1);
                    }
                }
                points[points.len() - 1].1
            }
        }
    }
}

/// What a boundary condition does.
#[derive(Clone, Debug, PartialEq)]
pub enum BcKind {
    /// Traction vector (Pa) on a face: each particle gets t Dp thickness.
    Traction {
        /// Traction (x, z) \[Pa\].
        traction: [f64; 2],
    },
    /// Total force (N) shared equally by the selected particles.
    Force {
        /// Force (x, z) \[N\].
        force: [f64; 2],
    },
    /// Imposed velocity on the given components (None = free).
    Velocity {
        /// Velocity (x, z) \[m/s\].
        velocity: [Option<f64>; 2],
    },
    /// Zero displacement on the given components (both: clamped; one: roller).
    Fixed {
        /// Which components (x, z) are fixed.
        components: [bool; 2],
    },
}

impl BcKind {
    /// The XML element name.
    pub fn element(&self) -> &'static str {
        match self {
            BcKind::Traction { .. } => "traction",
            BcKind::Force { .. } => "force",
            BcKind::Velocity { .. } => "velocity",
            BcKind::Fixed { .. } => "fixed",
        }
    }
    /// Components this condition constrains kinematically.
    pub fn constrained(&self) -> [bool; 2] {
        match self {
            BcKind::Velocity { velocity } => [velocity[0].is_some(), velocity[1].is_some()],
            BcKind::Fixed { components } => *components,
            _ => [false, false],
        }
    }
}

/// A boundary condition on a particle selection.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryCondition {
    /// Name used in outputs and messages.
    pub name: String,
    /// What it does.
    pub kind: BcKind,
    /// Where.
    pub selection: Selection,
    /// When (multiplies the value; ignored by `fixed`).
    pub profile: Profile,
    /// Source line.
    pub line: usize,
}

/// Dynamic relaxation: mass-proportional damping to reach a static equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct Relaxation {
    /// Damping coefficient c \[1/s\]; None = adaptive (c = 2 omega, omega from the
    /// Rayleigh quotient of the current displacement, Underwood's ADR).
    pub coefficient: Option<f64>,
    /// Converged when |residual force| / |reference force| falls below this.
    pub tolerance: f64,
    /// Steps between convergence checks.
    pub check_every: usize,
    /// Stop the run when converged (otherwise carry on to TimeMax).
    pub stop: bool,
}

/// A probe point.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbePoint {
    /// Name (file `Probe_<name>.csv`).
    pub name: String,
    /// Position (x, z); the nearest particle is sampled.
    pub pos: [f64; 2],
}

/// Probes and their sampling interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Probes {
    /// Sampling interval \[s\]; 0 = every step.
    pub interval: f64,
    /// Points.
    pub points: Vec<ProbePoint>,
}

/// `<execution><parameters>`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecParams {
    /// End time \[s\].
    pub time_max: f64,
    /// Output interval \[s\].
    pub time_out: f64,
    /// Fraction of the stable time step used (0, 1].
    pub dt_safety: f64,
    /// A forced time step \[s\] instead of the automatic one.
    pub dt_fixed: Option<f64>,
}

/// Pin-ball collision (paper Eq. 26-29) between solid particles that share no
/// intact bond: F = K min(F1, F2) along the line of centres while they overlap
/// (distance < Dp).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// The case-dependent factor K of Eq. 26 \[-\].
    pub k: f64,
}

/// `<initials><velocity mk x z/>`: the velocity of a group at t = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialVelocity {
    /// Group.
    pub mk: u32,
    /// Velocity (x, z) \[m/s\].
    pub velocity: [f64; 2],
}

/// Values computed by `gencase` and recorded in the resolved case.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// Number of particles.
    pub particles: usize,
    /// Number of bonds at the start (each counted once, cracks removed).
    pub bonds: usize,
    /// Stable time step of the lattice \[s\].
    pub dt_crit: f64,
}

/// A whole, validated case.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// File the case was read from.
    pub file: String,
    /// What the reader left out of the file, one `file:line: <element>: ...`
    /// line each (gencase prints them): notes in text, DualSPHysics gauge
    /// options that change nothing here.
    pub warnings: Vec<String>,
    /// Case name (`<case name>` or the file stem).
    pub name: String,
    /// Variables after command-line overrides (name, value as text).
    pub vars: Vec<(String, String)>,
    /// Lattice spacing Dp \[m\].
    pub dp: f64,
    /// Domain lower corner (x, z).
    pub pointmin: [f64; 2],
    /// Domain upper corner (x, z).
    pub pointmax: [f64; 2],
    /// Gravity (x, z) \[m/s^2\].
    pub gravity: [f64; 2],
    /// Geometry commands.
    pub commands: Vec<Command>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Groups made of each material.
    pub solids: Vec<SolidDef>,
    /// Initial cracks.
    pub cracks: Vec<Crack>,
    /// Boundary conditions.
    pub boundaries: Vec<BoundaryCondition>,
    /// Dynamic relaxation, if the case asks for a static solution.
    pub relaxation: Option<Relaxation>,
    /// Probes, if any.
    pub probes: Option<Probes>,
    /// Execution parameters.
    pub exec: ExecParams,
    /// Present in a case written by gencase.
    pub resolved: Option<Resolved>,
    /// Pin-ball collision between non-bonded solid particles, if enabled.
    pub collision: Option<Collision>,
    /// Initial velocities by group.
    pub initial_velocities: Vec<InitialVelocity>,
    /// Reference values and curves of `<validation>`.
    pub references: Vec<super::references::Reference>,
    /// The fluid's constants and SPH options (None without `<setmkfluid>`).
    pub fluid: Option<FluidSetup>,
}

/// The most lattice cells (domain area / dp^2) a case may span: the
/// generator keeps one 4-byte grid value per cell (1.6 GB at the limit).
pub const MAX_LATTICE_CELLS: f64 = 4e8;

/// The fluid of a case: `<constantsdef>` constants and SPH parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct FluidSetup {
    /// rhop0, hswl, gamma, speed of sound, h, CFL.
    pub constants: super::fluid::FluidConstants,
    /// Kernel, viscosity, density diffusion, time-step floor, exclusion limits.
    pub options: super::fluid::SphOptions,
    /// Fluid gauges of `<special><gauges>`.
    pub gauges: Option<super::fluid::Gauges>,
    /// Initial velocities of fluid groups (`<initials><velocity mkfluid>`).
    pub initial_velocities: Vec<InitialVelocity>,
    /// DualSPHysics `<simulationdomain>`: the box outside which fluid
    /// particles are excluded (default: pointmin .. pointmax).
    pub simulation_domain: Option<SimulationDomain>,
    /// Moving boundary groups (DualSPHysics `<motion>`).
    pub motion: Vec<super::motion::MotionObject>,
    /// Damping zones (DualSPHysics `<special><damping>`; empty without).
    pub damping: crate::stages::sph::DampingZones,
    /// Periodic axes (x, z): DualSPHysics' `XPeriodicIncZ` / `XPeriodicIncY`
    /// make x periodic, `ZPeriodicIncX` / `ZPeriodicIncY` z, with zero
    /// increments. The period along such an axis is the particles' extent
    /// plus dp (their bounds moved out by dp/2), as DualSPHysics takes it.
    pub periodic: [bool; 2],
    /// mDBC normal operations (DualSPHysics `<special><initialize>`
    /// `boundnormal_*`), in order; used with `Boundary 2`.
    pub normals: Vec<super::fluid::NormalOp>,
    /// Floating bodies (DualSPHysics `<casedef><floatings>`).
    pub floatings: Vec<super::fluid::Floating>,
    /// DualSPHysics `FtPause` \[s\]: the floating bodies are held still
    /// until this time (0: they move from the start).
    pub ft_pause: f64,
}

impl FluidSetup {
    /// True when wall group `mk` moves: by `<motion>` or as a floating
    /// body. Moving groups come after the fixed walls (`gen::fill`), one
    /// contiguous range of moving dummies in the fluid's backends.
    pub fn moves(&self, mk: u32) -> bool {
        self.motion.iter().any(|o| o.mk == mk) || self.floatings.iter().any(|b| b.mk == mk)
    }
}

/// `<parameters><simulationdomain>` (DualSPHysics): each bound of the
/// domain in x and z, from the particles' bounds or given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationDomain {
    /// Source line of `<simulationdomain>`, for messages.
    pub line: usize,
    /// Lower bounds (x, z).
    pub min: [DomainBound; 2],
    /// Upper bounds (x, z).
    pub max: [DomainBound; 2],
}

/// One bound of a [`SimulationDomain`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DomainBound {
    /// A coordinate \[m\].
    Value(f64),
    /// `default`, `default + 0.1`, `default - 10%`: the bound of all the
    /// particles (fluid, walls, solid) in that axis, moved outwards by
    /// `offset` metres or, with `percent`, by `offset` % of the particles'
    /// extent in that axis (a negative offset moves it inwards).
    Default {
        /// Distance added outwards (m, or % of the extent).
        offset: f64,
        /// `offset` is a percentage of the extent.
        percent: bool,
    },
}

impl DomainBound {
    /// `default`: the particles' bound itself.
    pub const DEFAULT: DomainBound = DomainBound::Default {
        offset: 0.0,
        percent: false,
    };
}

impl SimulationDomain {
    /// The domain (min, max) for particles whose bounds in x and z are
    /// `lo` .. `hi`.
    pub fn resolve(&self, lo: [f64; 2], hi: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let one = |b: DomainBound, d: usize, up: bool| match b {
            DomainBound::Value(v) => v,
            DomainBound::Default { offset, percent } => {
                let by = if percent { offset / 100.0 * (hi[d] - lo[d]) } else { offset };
                if up {
                    hi[d] + by
                } else {
                    lo[d] - by
                }
            }
        };
        (
            [one(self.min[0], 0, false), one(self.min[1], 1, false)],
            [one(self.max[0], 0, true), one(self.max[1], 1, true)],
        )
    }
}

impl Case {
    /// The material of a group, if the group is declared.
    pub fn material_of_mk(&self, mk: u32) -> Option<&Material> {
        self.solids.iter().find(|s| s.mk == mk).map(|s| &self.materials[s.material])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles() {
        assert_eq!(Profile::Constant.factor(-1.0), 1.0);
        let s = Profile::Step { start: 1.0 };
        assert_eq!((s.factor(0.999), s.factor(1.0)), (0.0, 1.0));
        let r = Profile::Ramp {
            start: 1.0,
            duration: 2.0,
            saturate: true,
        };
        assert_eq!((r.factor(0.0), r.factor(2.0), r.factor(10.0)), (0.0, 0.5, 1.0));
        let u = Profile::Ramp {
            start: 0.0,
            duration: 2.0,
            saturate: false,
        };
        assert_eq!(u.factor(10.0), 5.0);
        let t = Profile::Table {
            points: vec![(0.0, 0.0), (1.0, 2.0), (3.0, 0.0)],
        };
        assert_eq!((t.factor(-1.0), t.factor(0.5), t.factor(2.0), t.factor(9.0)), (0.0, 1.0, 1.0, 0.0));
    }
}
