//! Moving boundaries: DualSPHysics' `<motion>` for a 2D (x-z) case. Each
//! `<objreal ref="MK">` moves the wall particles of `<setmkbound mk="MK">`
//! rigidly along a chain of movements (`<begin mov start [finish]>`, then
//! each movement's `next`): `wait`, `mvrect`, `mvrectace`, `mvrot`,
//! `mvrotace`, `mvrectsinu`, `mvrotsinu`, the movements read from a file
//! (`mvrectfile`, `mvrotfile`: [`MotionTable`]) and `mvnull`, with DualSPHysics'
//! rules for what a movement takes from the one before (the velocity of an
//! `mvrectace`/`mvrotace` without `<velini>`, the phase of a sinusoid
//! without `<phase>`). Rotations are about an axis along y through
//! `axisp1`, in GenCase's sense (a positive angle about +y turns x towards
//! z, as `<rotateline>`).
//!
//! The pose of an object is a closed function of time ([`MotionObject::pose_at`]):
//! the run places the moving particles at their pose and gives them its
//! velocity at the start of every fluid step, so the motion does not drift
//! with the number of steps and a restart continues it exactly.

use super::error::CaseError;
use super::model::Transform2;
use super::parse::{Ctx, R};
use super::xml::Element;

/// One movement of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Movement {
    /// `id` in the file.
    pub id: u32,
    /// `duration` \[s\] (positive).
    pub duration: f64,
    /// Index (in [`MotionObject::moves`]) of the movement that follows, if any.
    pub next: Option<usize>,
    /// What it does.
    pub kind: MoveKind,
}

/// What a movement does over its duration (angles in radians, angular
/// velocities in rad/s, positive from +x towards +z).
#[derive(Clone, Debug, PartialEq)]
pub enum MoveKind {
    /// `wait`: at rest.
    Wait,
    /// `mvrect`: constant velocity (x, z) \[m/s\].
    Rect {
        /// Velocity.
        vel: [f64; 2],
    },
    /// `mvrectace`: constant acceleration from `vel_ini`, or from the
    /// velocity at the end of the movement before when `<velini>` is absent.
    RectAce {
        /// Acceleration \[m/s^2\].
        ace: [f64; 2],
        /// Initial velocity \[m/s\] (None: the one before's).
        vel_ini: Option<[f64; 2]>,
    },
    /// `mvrot`: constant angular velocity about `centre`.
    Rot {
        /// Angular velocity.
        omega: f64,
        /// Point of the axis (x, z).
        centre: [f64; 2],
    },
    /// `mvrotace`: constant angular acceleration about `centre`.
    RotAce {
        /// Angular acceleration \[rad/s^2\].
        alpha: f64,
        /// Initial angular velocity (None: the one before's).
        omega_ini: Option<f64>,
        /// Point of the axis (x, z).
        centre: [f64; 2],
    },
    /// `mvrectsinu`: displacement ampl (sin(phase + 2 pi freq tau) - sin(phase)) per axis.
    RectSinu {
        /// Frequency \[Hz\] (x, z).
        freq: [f64; 2],
        /// Amplitude \[m\] (x, z).
        ampl: [f64; 2],
        /// Phase \[rad\] (None: the phase reached by the movement before).
        phase: Option<[f64; 2]>,
    },
    /// `mvrotsinu`: angle ampl (sin(phase + 2 pi freq tau) - sin(phase)) about `centre`.
    RotSinu {
        /// Frequency \[Hz\].
        freq: f64,
        /// Amplitude \[rad\].
        ampl: f64,
        /// Phase \[rad\] (None: the phase reached by the movement before).
        phase: Option<f64>,
        /// Point of the axis (x, z).
        centre: [f64; 2],
    },
    /// `mvrectfile`: the displacement (x, z) of a table read from a file,
    /// from its first row (DualSPHysics' JMotionMovRectFile).
    RectFile {
        /// Times and positions (x, z) \[m\].
        table: MotionTable,
    },
    /// `mvrotfile`: the angle of a table read from a file, from its first
    /// row, about `centre` (values\[0\] of the table, in radians with the
    /// axis' sign).
    RotFile {
        /// Times and angles (\[rad\], 0).
        table: MotionTable,
        /// Point of the axis (x, z).
        centre: [f64; 2],
    },
    /// A piston wave paddle of `<special><wavepaddles><piston>`
    /// (regular waves, first order): the displacement along `dir` that
    /// [`WavePiston::at`] gives.
    WavePiston(WavePiston),
    /// `mvnull`: ends the chain.
    Null,
}

/// A piston wave paddle (DualSPHysics `<wavepaddles><piston>`, regular
/// waves of first order): linear wavemaker theory's stroke for the wave
/// height (Biesel; Dean & Dalrymple sec. 6.2), S0 = H / m1 with
/// m1 = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh), and X(t) = S0/2 sin(theta),
/// theta = omega t + phase; k solves the dispersion relation
/// omega^2 = g k tanh kh. Over the first `ramp` seconds the displacement
/// grows linearly from nothing; without a ramp it is X(t) - X(0), so that
/// the piston starts where it is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WavePiston {
    /// Unit direction of the stroke in x-z.
    pub dir: [f64; 2],
    /// Wave height H \[m\], period T \[s\] and depth h \[m\] asked for.
    pub height: f64,
    /// Wave period T \[s\].
    pub period: f64,
    /// Water depth h at the paddle \[m\].
    pub depth: f64,
    /// Wave number k \[1/m\] from the dispersion relation.
    pub k: f64,
    /// Amplitude S0 / 2 \[m\].
    pub a1: f64,
    /// Initial phase \[rad\] (DualSPHysics' `phase` times pi).
    pub phase: f64,
    /// Length of the initial ramp \[s\] (DualSPHysics' `ramp` periods times T).
    pub ramp: f64,
}

impl WavePiston {
    /// The paddle for waves of height `height`, period `period` in water
    /// `depth` deep under gravity `g` (> 0); `phase` \[rad\], `ramp` \[s\].
    pub fn new(dir: [f64; 2], height: f64, period: f64, depth: f64, g: f64, phase: f64, ramp: f64) -> Self {
        let omega = 2.0 * std::f64::consts::PI / period;
        let k = wave_number(omega, depth, g);
        let kh = k * depth;
        let m1 = 2.0 * ((2.0 * kh).cosh() - 1.0) / ((2.0 * kh).sinh() + 2.0 * kh);
        let a1 = 0.5 * height / m1;
        Self {
            dir,
            height,
            period,
            depth,
            k,
            a1,
            phase,
            ramp,
        }
    }

    /// Angular frequency omega = 2 pi / T \[1/s\].
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.period
    }

    /// X(theta) and dX/dt at `tau` after the start, without the ramp.
    fn raw(&self, tau: f64) -> (f64, f64) {
        let w = self.omega();
        let th = w * tau + self.phase;
        (self.a1 * th.sin(), w * self.a1 * th.cos())
    }

    /// Displacement along `dir` \[m\] and its rate \[m/s\] at `tau` after
    /// the paddle starts.
    pub fn at(&self, tau: f64) -> (f64, f64) {
        let (x, v) = self.raw(tau);
        if self.ramp > 0.0 {
            if tau < self.ramp {
                let f = tau / self.ramp;
                return (f * x, f * v + x / self.ramp);
            }
            return (x, v);
        }
        (x - self.raw(0.0).0, v)
    }
}

/// The wave number k of angular frequency `omega` in water `depth` deep
/// under gravity `g`: the root of omega^2 = g k tanh(k depth) (Newton from
/// the deep-water value; quadratic convergence, to 1e-15 relative).
pub fn wave_number(omega: f64, depth: f64, g: f64) -> f64 {
    let mut k = (omega * omega / g).max(omega / (g * depth).sqrt());
    for _ in 0..100 {
        let t = (k * depth).tanh();
        let f = g * k * t - omega * omega;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let dk = f / df;
        k -= dk;
        if dk.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// The samples of a movement read from a file: times from the file's
/// first (the movement's time runs from `times[0]` at its start, as in
/// DualSPHysics), values linearly interpolated between them, the last
/// one held after the last time.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionTable {
    /// Times \[s\], increasing strictly.
    pub times: Vec<f64>,
    /// Values at those times (positions x, z; or angle, 0).
    pub values: Vec<[f64; 2]>,
}

impl MotionTable {
    /// The value at `t` and its rate of change there (the slope of the
    /// segment; zero before the first time and from the last one on).
    pub fn at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let n = self.times.len();
        if t <= self.times[0] {
            return (self.values[0], [0.0; 2]);
        }
        if t >= self.times[n - 1] {
            return (self.values[n - 1], [0.0; 2]);
        }
        // times[i] <= t < times[i + 1].
        let i = self.times.partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let (a, b) = (self.values[i], self.values[i + 1]);
        let f = (t - t0) / (t1 - t0);
        let slope = [(b[0] - a[0]) / (t1 - t0), (b[1] - a[1]) / (t1 - t0)];
        ([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])], slope)
    }

    /// The change of the value from the first row to the movement's time
    /// `tau` after its start, and its rate then.
    fn displacement(&self, tau: f64) -> ([f64; 2], [f64; 2]) {
        let (v, rate) = self.at(self.times[0] + tau);
        ([v[0] - self.values[0][0], v[1] - self.values[0][1]], rate)
    }
}

/// One moving group: `<objreal ref>` with its movements.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionObject {
    /// The `<setmkbound>` group it moves.
    pub mk: u32,
    /// Source line of `<objreal>`.
    pub line: usize,
    /// `<begin start>` \[s\].
    pub start: f64,
    /// `<begin finish>` \[s\]: the motion stops there (None: never).
    pub finish: Option<f64>,
    /// Index of `<begin mov>` in `moves`.
    pub first: usize,
    /// The movements as written.
    pub moves: Vec<Movement>,
}

/// The rigid motion of an object at one time: where a point of the
/// initial configuration is, and how fast it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Initial position -> position now.
    pub map: Transform2,
    /// Translational velocity now \[m/s\].
    pub vel: [f64; 2],
    /// Angular velocity now \[rad/s\] about `centre`.
    pub omega: f64,
    /// Centre of the rotation now.
    pub centre: [f64; 2],
}

impl Pose {
    /// Position and velocity now of the point at `x0` initially.
    pub fn point(&self, x0: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let x = self.map.apply(x0);
        let r = [x[0] - self.centre[0], x[1] - self.centre[1]];
        (x, [self.vel[0] - self.omega * r[1], self.vel[1] + self.omega * r[0]])
    }
}

/// What a movement hands to the next: the velocity, angular velocity and
/// phases at its end (DualSPHysics' JMotionMovActive Vel, VelAng, Phase,
/// PhaseUni).
#[derive(Clone, Copy, Debug, Default)]
struct Carry {
    vel: [f64; 2],
    omega: f64,
    phase: [f64; 2],
    phase_uni: f64,
}

fn rotation(angle: f64, c: [f64; 2]) -> Transform2 {
    Transform2::rotation_about(angle.to_degrees(), c)
}

/// Where the walk along an object's chain of movements stands: the
/// movements before `next` are done, `start` is when `next` begins, `map`
/// the pose they left and `carry` what they hand on. A run's times only
/// grow, so [`MotionObject::pose_from`] resumes from here instead of
/// walking the chain from its beginning at every step.
#[derive(Clone, Copy, Debug)]
pub struct Cursor {
    start: f64,
    next: Option<usize>,
    map: Transform2,
    carry: Carry,
    /// The chain ended (mvnull, finish or no next movement): at rest.
    done: bool,
}

impl MotionObject {
    /// A cursor at the start of the chain.
    pub fn cursor(&self) -> Cursor {
        Cursor {
            start: self.start,
            next: Some(self.first),
            map: Transform2::IDENTITY,
            carry: Carry::default(),
            done: false,
        }
    }

    /// The pose at time `t` \[s\]: at rest (identity) before `start`, then
    /// the chain of movements, each for its duration, to `finish` or the
    /// end of the chain, where the object stays.
    pub fn pose_at(&self, t: f64) -> Pose {
        self.pose_from(&mut self.cursor(), t)
    }

    /// [`Self::pose_at`] from `cursor`, which moves on over the movements
    /// that end at or before `t` (a `t` before the cursor starts it again
    /// from the beginning). The same arithmetic as from the start: the same
    /// pose to the bit.
    pub fn pose_from(&self, cursor: &mut Cursor, t: f64) -> Pose {
        if t < cursor.start && cursor.start > self.start {
            *cursor = self.cursor();
        }
        let mut pose = Pose {
            map: cursor.map,
            vel: [0.0; 2],
            omega: 0.0,
            centre: [0.0; 2],
        };
        if t <= self.start || cursor.done {
            return pose;
        }
        let finish = self.finish.unwrap_or(f64::INFINITY);
        let (mut s, mut k, mut carry) = (cursor.start, cursor.next, cursor.carry);
        while let Some(i) = k {
            let m = &self.moves[i];
            let end = (s + m.duration).min(finish);
            let tau = t.min(end) - s;
            let now = t < end;
            let mut c = Carry::default();
            let step = match &m.kind {
                MoveKind::Null => break,
                MoveKind::Wait => Transform2::IDENTITY,
                &MoveKind::Rect { vel } => {
                    c.vel = vel;
                    Transform2::translation([vel[0] * tau, vel[1] * tau])
                }
                &MoveKind::RectAce { ace, vel_ini } => {
                    let v0 = vel_ini.unwrap_or(carry.vel);
                    c.vel = [v0[0] + ace[0] * tau, v0[1] + ace[1] * tau];
                    Transform2::translation([v0[0] * tau + 0.5 * ace[0] * tau * tau, v0[1] * tau + 0.5 * ace[1] * tau * tau])
                }
                &MoveKind::Rot { omega, centre } => {
                    c.omega = omega;
                    pose.centre = centre;
                    rotation(omega * tau, centre)
                }
                &MoveKind::RotAce { alpha, omega_ini, centre } => {
                    let w0 = omega_ini.unwrap_or(carry.omega);
                    c.omega = w0 + alpha * tau;
                    pose.centre = centre;
                    rotation(w0 * tau + 0.5 * alpha * tau * tau, centre)
                }
                &MoveKind::RectSinu { freq, ampl, phase } => {
                    let ph0 = phase.unwrap_or(carry.phase);
                    let mut d = [0.0; 2];
                    for a in 0..2 {
                        if ampl[a] != 0.0 {
                            let w = 2.0 * std::f64::consts::PI * freq[a];
                            c.phase[a] = ph0[a] + w * tau;
                            d[a] = ampl[a] * (c.phase[a].sin() - ph0[a].sin());
                            c.vel[a] = ampl[a] * w * c.phase[a].cos();
                        } else {
                            c.phase[a] = ph0[a];
                        }
                    }
                    Transform2::translation(d)
                }
                &MoveKind::RotSinu { freq, ampl, phase, centre } => {
                    let ph0 = phase.unwrap_or(carry.phase_uni);
                    let w = 2.0 * std::f64::consts::PI * freq;
                    c.phase_uni = ph0 + w * tau;
                    c.omega = ampl * w * c.phase_uni.cos();
                    pose.centre = centre;
                    rotation(ampl * (c.phase_uni.sin() - ph0.sin()), centre)
                }
                MoveKind::RectFile { table } => {
                    let (d, v) = table.displacement(tau);
                    c.vel = v;
                    Transform2::translation(d)
                }
                MoveKind::RotFile { table, centre } => {
                    let (d, v) = table.displacement(tau);
                    c.omega = v[0];
                    pose.centre = *centre;
                    rotation(d[0], *centre)
                }
                MoveKind::WavePiston(w) => {
                    let (d, v) = w.at(tau);
                    c.vel = [v * w.dir[0], v * w.dir[1]];
                    Transform2::translation([d * w.dir[0], d * w.dir[1]])
                }
            };
            pose.map = step.then_apply(&pose.map);
            if now {
                // A sinusoid's velocity is its derivative; the others' is
                // what they hand on.
                pose.vel = if matches!(
                    m.kind,
                    MoveKind::Rot { .. } | MoveKind::RotAce { .. } | MoveKind::RotSinu { .. } | MoveKind::RotFile { .. }
                ) {
                    [0.0; 2]
                } else {
                    c.vel
                };
                pose.omega = c.omega;
                return pose;
            }
            // The sinusoids hand on their phase, not a velocity (DualSPHysics
            // resets Vel and VelAng for them), and the file movements
            // nothing (theirs are never set).
            if matches!(
                m.kind,
                MoveKind::RectSinu { .. } | MoveKind::RectFile { .. } | MoveKind::WavePiston(_)
            ) {
                c.vel = [0.0; 2];
            }
            if matches!(m.kind, MoveKind::RotSinu { .. } | MoveKind::RotFile { .. }) {
                c.omega = 0.0;
            }
            // This movement is done by t: the cursor moves past it.
            (carry, s, k) = (c, end, m.next);
            *cursor = Cursor {
                start: s,
                next: k,
                map: pose.map,
                carry,
                done: end >= finish || k.is_none(),
            };
            if cursor.done {
                break;
            }
        }
        if k.is_some() && !cursor.done {
            // An mvnull: the chain ends here.
            cursor.done = true;
            cursor.map = pose.map;
        }
        pose_at_rest(pose)
    }
}

fn pose_at_rest(mut p: Pose) -> Pose {
    p.vel = [0.0; 2];
    p.omega = 0.0;
    p
}

/// Reads `<motion>` (a child of `<casedef>`): `bound_mks` are the groups of
/// `<setmkbound>` in the geometry, `fluid_mks` those of `<setmkfluid>`.
pub(super) fn parse_motion(cx: &Ctx, m: &Element, bound_mks: &[u32], fluid_mks: &[u32], solid_mks: &[u32]) -> R<Vec<MotionObject>> {
    cx.check(m, &[], &["objreal", "obj"])?;
    let mut out: Vec<MotionObject> = Vec::new();
    for o in &m.children {
        if o.name == "obj" {
            return Err(cx.err(
                o,
                "<obj> (a motion group without particles, whose movement its children inherit) is not offered here: give each moving group its own <objreal ref> with the whole movement".into(),
            ));
        }
        const MOVES: [&str; 10] = [
            "wait",
            "mvrect",
            "mvrectace",
            "mvrot",
            "mvrotace",
            "mvrectsinu",
            "mvrotsinu",
            "mvrectfile",
            "mvrotfile",
            "mvnull",
        ];
        for c in &o.children {
            if let Some(why) = match c.name.as_str() {
                "obj" | "objreal" => {
                    Some("nested motion objects are not offered here: give each moving group its own <objreal> directly in <motion>")
                }
                "mvcir" | "mvcirace" | "mvcirsinu" => {
                    Some("circular movements (a translation along a circle) are not offered here: use mvrot / mvrotsinu for a rotation")
                }
                "mvpredef" | "mvfile" => Some(
                    "this movement from a file is not offered here: give the positions with <mvrectfile> or the angles with <mvrotfile>",
                ),
                _ => None,
            } {
                return Err(cx.err(c, why.into()));
            }
        }
        let mut allowed: Vec<&str> = MOVES.to_vec();
        allowed.push("begin");
        cx.check(o, &["ref"], &allowed)?;
        let mk = cx
            .u32_attr(o, "ref")?
            .ok_or_else(|| cx.err(o, "missing attribute 'ref' (the mk of the <setmkbound> group it moves)".into()))?;
        if !bound_mks.contains(&mk) {
            let what = if fluid_mks.contains(&mk) {
                "is a fluid group: only boundary groups (<setmkbound>) move"
            } else if solid_mks.contains(&mk) {
                "is an LPM solid (<setmksolid>): the solid moves by its bonds, loads and <boundaries>; <motion> moves boundary groups (<setmkbound>)"
            } else {
                "is not a boundary group of the geometry (<setmkbound mk>)"
            };
            return Err(cx.err(o, format!("ref = {mk} {what}")));
        }
        if out.iter().any(|x| x.mk == mk) {
            return Err(cx.err(
                o,
                format!("ref = {mk} is moved by an earlier <objreal>: give one <objreal> per group"),
            ));
        }
        let mut moves = Vec::new();
        let mut nexts = Vec::new();
        for c in o.children.iter().filter(|c| c.name != "begin") {
            let (m, next) = parse_movement(cx, c)?;
            if moves.iter().any(|x: &Movement| x.id == m.id) {
                return Err(cx.err(c, format!("id = {}: a movement of this object already has it", m.id)));
            }
            moves.push(m);
            nexts.push((c, next));
        }
        for (i, (c, next)) in nexts.iter().enumerate() {
            if let Some(n) = next {
                let j = moves
                    .iter()
                    .position(|x| x.id == *n)
                    .ok_or_else(|| cx.err(c, format!("next = {n}: no movement of this object has that id")))?;
                moves[i].next = Some(j);
            }
        }
        let begins: Vec<&Element> = o.children.iter().filter(|c| c.name == "begin").collect();
        let b = match begins.as_slice() {
            [] => return Err(cx.err(o, "missing <begin mov start>: which movement starts, and when".into())),
            [b] => *b,
            [_, b2, ..] => return Err(cx.err(b2, "a second <begin>: this version runs one chain of movements per object".into())),
        };
        cx.check(b, &["mov", "start", "finish"], &[])?;
        let mov = cx.u32_attr(b, "mov")?.ok_or_else(|| cx.err(b, "missing attribute 'mov'".into()))?;
        let first = moves
            .iter()
            .position(|x| x.id == mov)
            .ok_or_else(|| cx.err(b, format!("mov = {mov}: no movement of this object has that id")))?;
        let start = cx.req_f64(b, "start")?;
        if start < 0.0 {
            return Err(cx.err(b, format!("start = {start} must not be negative")));
        }
        let finish = match cx.opt_f64(b, "finish")? {
            // DualSPHysics: a negative finish is none.
            Some(f) if f >= 0.0 => {
                if f <= start {
                    return Err(cx.err(b, format!("finish = {f} must be after start = {start}")));
                }
                Some(f)
            }
            _ => None,
        };
        out.push(MotionObject {
            mk,
            line: o.line,
            start,
            finish,
            first,
            moves,
        });
    }
    Ok(out)
}

/// One movement element, with its `next` id.
fn parse_movement(cx: &Ctx, c: &Element) -> R<(Movement, Option<u32>)> {
    let id = cx.u32_attr(c, "id")?.ok_or_else(|| cx.err(c, "missing attribute 'id'".into()))?;
    if c.name == "mvnull" {
        cx.check(c, &["id"], &[])?;
        return Ok((
            Movement {
                id,
                duration: f64::INFINITY,
                next: None,
                kind: MoveKind::Null,
            },
            None,
        ));
    }
    let children: &[&str] = match c.name.as_str() {
        "wait" => &[],
        "mvrect" => &["vel"],
        "mvrectace" => &["ace", "velini"],
        "mvrot" => &["vel", "axisp1", "axisp2"],
        "mvrotace" => &["ace", "velini", "axisp1", "axisp2"],
        "mvrectsinu" => &["freq", "ampl", "phase"],
        "mvrectfile" => &["file"],
        "mvrotfile" => &["file", "axisp1", "axisp2"],
        _ => &["freq", "ampl", "phase", "axisp1", "axisp2"],
    };
    cx.check(c, &["id", "duration", "next", "anglesunits"], children)?;
    let duration = cx.req_f64(c, "duration")?;
    if duration <= 0.0 {
        return Err(cx.err(
            c,
            format!("duration = {duration}: a movement lasts a positive time (DualSPHysics' instantaneous movements, duration < 0, are not offered)"),
        ));
    }
    let next = cx.u32_attr(c, "next")?.filter(|&n| n != 0);
    let to_rad = match cx.attr(c, "anglesunits").map(str::trim) {
        None | Some("degrees") => std::f64::consts::PI / 180.0,
        Some("radians") => 1.0,
        Some(u) => return Err(cx.err(c, format!("anglesunits = '{u}': expected degrees or radians"))),
    };
    let vec = |name: &str| -> R<[f64; 2]> { cx.point(cx.req_child(c, name)?, &[]) };
    let opt_vec = |name: &str| -> R<Option<[f64; 2]>> { cx.one_child(c, name)?.map(|e| cx.point(e, &[])).transpose() };
    // A scalar <name ATTR=".."/>.
    let scalar = |name: &str, attr: &str| -> R<Option<f64>> {
        match cx.one_child(c, name)? {
            None => Ok(None),
            Some(e) => {
                cx.check(e, &[attr], &[])?;
                Ok(Some(cx.req_f64(e, attr)?))
            }
        }
    };
    let req_scalar = |name: &str, attr: &str| -> R<f64> {
        scalar(name, attr)?.ok_or_else(|| cx.err(c, format!("missing child element <{name} {attr}=\"...\">")))
    };
    // The axis: through axisp1 and axisp2, along y; the sign of the turn
    // follows its direction, as <rotateline>.
    let axis = || -> R<(f64, [f64; 2])> {
        let (e1, e2) = (cx.req_child(c, "axisp1")?, cx.req_child(c, "axisp2")?);
        let y = |e: &Element| -> R<f64> { Ok(cx.opt_f64(e, "y")?.unwrap_or(0.0)) };
        let (p1, p2) = (cx.point(e1, &[])?, cx.point(e2, &[])?);
        let dy = y(e2)? - y(e1)?;
        if p1 != p2 || dy == 0.0 {
            return Err(cx.err(
                e2,
                format!(
                    "the axis from ({}, {}) to ({}, {}) (x, z) is not along y: a 2D (x-z) case can only rotate about an axis along y",
                    p1[0], p1[1], p2[0], p2[1]
                ),
            ));
        }
        Ok((dy.signum(), p1))
    };
    let kind = match c.name.as_str() {
        "wait" => MoveKind::Wait,
        "mvrect" => MoveKind::Rect { vel: vec("vel")? },
        "mvrectace" => MoveKind::RectAce {
            ace: vec("ace")?,
            vel_ini: opt_vec("velini")?,
        },
        "mvrot" => {
            let (s, centre) = axis()?;
            MoveKind::Rot {
                omega: s * req_scalar("vel", "ang")? * to_rad,
                centre,
            }
        }
        "mvrotace" => {
            let (s, centre) = axis()?;
            MoveKind::RotAce {
                alpha: s * req_scalar("ace", "ang")? * to_rad,
                omega_ini: scalar("velini", "ang")?.map(|w| s * w * to_rad),
                centre,
            }
        }
        "mvrectfile" => MoveKind::RectFile {
            table: read_table(cx, cx.req_child(c, "file")?, None)?,
        },
        "mvrotfile" => {
            let (s, centre) = axis()?;
            MoveKind::RotFile {
                table: read_table(cx, cx.req_child(c, "file")?, Some(s * to_rad))?,
                centre,
            }
        }
        "mvrectsinu" => {
            let freq = vec("freq")?;
            if freq.iter().any(|&f| f < 0.0) {
                return Err(cx.err(c, format!("freq ({}, {}) must not be negative", freq[0], freq[1])));
            }
            MoveKind::RectSinu {
                freq,
                ampl: vec("ampl")?,
                phase: opt_vec("phase")?.map(|p| [p[0] * to_rad, p[1] * to_rad]),
            }
        }
        _ => {
            let (s, centre) = axis()?;
            let freq = req_scalar("freq", "v")?;
            if freq < 0.0 {
                return Err(cx.err(c, format!("freq = {freq} must not be negative")));
            }
            MoveKind::RotSinu {
                freq,
                ampl: s * req_scalar("ampl", "v")? * to_rad,
                phase: scalar("phase", "v")?.map(|p| p * to_rad),
                centre,
            }
        }
    };
    Ok((
        Movement {
            id,
            duration,
            next: None,
            kind,
        },
        next,
    ))
}

/// Reads the `<file>` of an `mvrectfile` (`angle` None: `name`, `fields`
/// columns per row, the 0-based columns `fieldtime` and `fieldx`, `fieldy`,
/// `fieldz`, at least one of them; y must not change in a 2D case) or of
/// an `mvrotfile` (`angle` Some(radians per unit of the file, with the
/// axis' sign): `name` only, rows of time and angle). The file: numbers
/// separated by commas, semicolons, spaces or tabs; empty lines and lines
/// from `#` skipped, and a first line that starts with a letter (a
/// header); times increasing strictly. `name` is relative to the case
/// file's folder.
fn read_table(cx: &Ctx, f: &Element, angle: Option<f64>) -> R<MotionTable> {
    let col = |name: &str| -> R<Option<usize>> {
        match cx.attr(f, name) {
            None => Ok(None),
            // DualSPHysics: a negative field is none.
            Some(v) if v.trim().starts_with('-') => {
                cx.num(f, name, v)?;
                Ok(None)
            }
            Some(_) => Ok(cx.u32_attr(f, name)?.map(|x| x as usize)),
        }
    };
    let (fields, ct, cols) = if angle.is_some() {
        cx.check(f, &["name"], &[])?;
        (2, 0, [Some(1), None, None])
    } else {
        cx.check(f, &["name", "fields", "fieldtime", "fieldx", "fieldy", "fieldz"], &[])?;
        let fields = col("fields")?.ok_or_else(|| cx.err(f, "missing attribute 'fields' (the number of columns of each row)".into()))?;
        if fields < 2 {
            return Err(cx.err(f, format!("fields = {fields}: a row holds at least a time and a position")));
        }
        let ct = col("fieldtime")?.ok_or_else(|| cx.err(f, "missing attribute 'fieldtime' (the column of the time, from 0)".into()))?;
        let cols = [col("fieldx")?, col("fieldy")?, col("fieldz")?];
        if cols.iter().all(Option::is_none) {
            return Err(cx.err(f, "give the column of a position: fieldx, fieldy or fieldz (from 0)".into()));
        }
        for (name, c) in [
            ("fieldtime", Some(ct)),
            ("fieldx", cols[0]),
            ("fieldy", cols[1]),
            ("fieldz", cols[2]),
        ] {
            if let Some(c) = c.filter(|&c| c >= fields) {
                return Err(cx.err(
                    f,
                    format!("{name} = {c}: the rows have {fields} columns (0 to {})", fields.saturating_sub(1)),
                ));
            }
        }
        (fields, ct, cols)
    };
    let name = cx.req_str(f, "name")?;
    let path = cx.dir.join(name);
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| cx.err(f, format!("cannot read motion file '{shown}': {e}")))?;
    let mut table = MotionTable {
        times: Vec::new(),
        values: Vec::new(),
    };
    let mut y0 = None;
    let what = if angle.is_some() {
        "time and angle".to_string()
    } else {
        format!("{fields} numbers")
    };
    for (i, line) in text.lines().enumerate() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() || (table.times.is_empty() && l.chars().next().is_some_and(|c| c.is_alphabetic())) {
            continue;
        }
        let bad = |why: String| CaseError::at(&shown, i + 1, "", why);
        let nums: Vec<f64> = l
            .split([',', ';', ' ', '\t'])
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .ok_or_else(|| bad(format!("expected {what} per row, found '{l}'")))?;
        if nums.len() != fields {
            return Err(bad(format!("expected {what} per row, found {} in '{l}'", nums.len())));
        }
        let t = nums[ct];
        if table.times.last().is_some_and(|&last| t <= last) {
            return Err(bad(format!(
                "time {t} does not come after the row before: times must increase strictly"
            )));
        }
        if let Some(cy) = cols[1] {
            let y = nums[cy];
            if y0.is_some_and(|y0| y0 != y) {
                return Err(bad(format!(
                    "y = {y} differs from the first row's {}: this version is 2D (x-z), the motion must stay in x-z",
                    y0.unwrap_or(y)
                )));
            }
            y0 = Some(y);
        }
        let v = |c: Option<usize>| c.map_or(0.0, |c| nums[c]);
        table.times.push(t);
        table.values.push(match angle {
            Some(k) => [k * v(cols[0]), 0.0],
            None => [v(cols[0]), v(cols[2])],
        });
    }
    if table.times.is_empty() {
        return Err(cx.err(f, format!("motion file '{shown}' has no rows of {what}")));
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wave paddle against linear theory, computed independently: the
    /// flume of xml_cases/wavemaker (T = 1 s, h = 0.3 m), where Biesel's H
    /// for the stroke 0.04 m is 0.05196 m.
    #[test]
    fn wave_piston_stroke_follows_biesel() {
        let (g, h, t) = (9.81, 0.3, 1.0);
        let w = 2.0 * std::f64::consts::PI / t;
        let k = wave_number(w, h, g);
        assert!((w * w - g * k * (k * h).tanh()).abs() < 1e-12 * w * w, "dispersion");
        assert!((k - 4.5764159).abs() < 1e-6, "k = {k}");
        // Deep and shallow limits.
        assert!((wave_number(w, 100.0, g) - w * w / g).abs() < 1e-9);
        assert!((wave_number(0.01, 1.0, g) / (0.01 / g.sqrt()) - 1.0).abs() < 1e-5);
        let p1 = WavePiston::new([1.0, 0.0], 0.0519564304, t, h, g, 0.0, 0.0);
        let kh = k * h;
        let m1 = 2.0 * ((2.0 * kh).cosh() - 1.0) / ((2.0 * kh).sinh() + 2.0 * kh);
        assert!(
            (m1 - 1.2989108).abs() < 1e-6 && (p1.a1 - 0.02).abs() < 1e-10,
            "m1 {m1}, S0/2 = {}",
            p1.a1
        );
        // X(t) = 0.02 sin(2 pi t), from rest where it is drawn.
        for tau in [0.0, 0.1, 0.25, 0.6, 3.3] {
            let (x, v) = p1.at(tau);
            assert!((x - 0.02 * (w * tau).sin()).abs() < 1e-10 && (v - 0.02 * w * (w * tau).cos()).abs() < 1e-9);
        }
        // A phase without a ramp starts from the drawn place; a ramp of
        // two periods grows the displacement linearly from nothing.
        let ph = WavePiston::new([1.0, 0.0], 0.0519564304, t, h, g, 0.5 * std::f64::consts::PI, 0.0);
        assert!(ph.at(0.0).0.abs() < 1e-15 && (ph.at(0.5).0 + 0.04).abs() < 1e-9);
        let r = WavePiston::new([0.6, 0.8], 0.0519564304, t, h, g, 0.0, 2.0);
        assert_eq!(r.at(0.0), (0.0, 0.0));
        assert!((r.at(0.25).0 - 0.125 * 0.02).abs() < 1e-10 && (r.at(2.25).0 - 0.02).abs() < 1e-10);
        // Along its direction: an object moved by it.
        let o = MotionObject {
            mk: 1,
            line: 1,
            start: 0.5,
            finish: None,
            first: 0,
            moves: vec![Movement {
                id: 1,
                duration: f64::INFINITY,
                next: None,
                kind: MoveKind::WavePiston(r),
            }],
        };
        let (x, v) = o.pose_at(2.75).point([1.0, 2.0]);
        assert!(
            (x[0] - 1.0 - 0.6 * 0.02).abs() < 1e-10 && (x[1] - 2.0 - 0.8 * 0.02).abs() < 1e-10,
            "{x:?}"
        );
        assert!(v[0].abs() < 1e-9 && v[1].abs() < 1e-9, "{v:?}");
    }

    fn obj(moves: Vec<(f64, Option<usize>, MoveKind)>, start: f64) -> MotionObject {
        MotionObject {
            mk: 1,
            line: 1,
            start,
            finish: None,
            first: 0,
            moves: moves
                .into_iter()
                .enumerate()
                .map(|(i, (duration, next, kind))| Movement {
                    id: i as u32 + 1,
                    duration,
                    next,
                    kind,
                })
                .collect(),
        }
    }

    fn close(a: [f64; 2], b: [f64; 2], what: &str) {
        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12, "{what}: {a:?} vs {b:?}");
    }

    /// A chain by hand: wait 0.5 s, 1 m/s in x for 1 s, then accelerate
    /// at 2 m/s^2 in z from the velocity before (1, 0) for 1 s, then stop.
    #[test]
    fn a_chain_of_translations_hands_its_velocity_on() {
        let o = obj(
            vec![
                (0.5, Some(1), MoveKind::Wait),
                (1.0, Some(2), MoveKind::Rect { vel: [1.0, 0.0] }),
                (
                    1.0,
                    None,
                    MoveKind::RectAce {
                        ace: [0.0, 2.0],
                        vel_ini: None,
                    },
                ),
            ],
            0.25,
        );
        let x0 = [0.1, 0.2];
        for (t, x, v) in [
            (0.0, [0.1, 0.2], [0.0, 0.0]),
            (0.5, [0.1, 0.2], [0.0, 0.0]),
            (1.25, [0.6, 0.2], [1.0, 0.0]),
            (2.25, [1.6, 0.45], [1.0, 1.0]),
            (2.5, [1.85, 0.7625], [1.0, 1.5]),
            (9.0, [2.1, 1.2], [0.0, 0.0]),
        ] {
            let (p, w) = o.pose_at(t).point(x0);
            close(p, x, &format!("position at {t}"));
            close(w, v, &format!("velocity at {t}"));
        }
    }

    /// A sinusoid starts at its phase, and one without <phase> goes on from
    /// the phase the one before reached; a rotation turns about its axis
    /// point with the velocity omega x r.
    #[test]
    fn sinusoids_and_rotations() {
        use std::f64::consts::PI;
        let o = obj(
            vec![
                (
                    0.25,
                    Some(1),
                    MoveKind::RectSinu {
                        freq: [1.0, 0.0],
                        ampl: [0.1, 0.0],
                        phase: Some([0.0, 0.0]),
                    },
                ),
                (
                    0.25,
                    None,
                    MoveKind::RectSinu {
                        freq: [1.0, 0.0],
                        ampl: [0.1, 0.0],
                        phase: None,
                    },
                ),
            ],
            0.0,
        );
        // A quarter period: +0.1 m at rest; half: back at 0 moving at -0.1 * 2 pi.
        close(o.pose_at(0.25).point([0.0; 2]).0, [0.1, 0.0], "quarter");
        let (x, v) = o.pose_at(0.5 - 1e-12).point([0.0; 2]);
        assert!(x[0].abs() < 1e-9 && (v[0] + 0.2 * PI).abs() < 1e-9, "{x:?} {v:?}");
        let r = obj(
            vec![(
                1.0,
                None,
                MoveKind::Rot {
                    omega: PI / 2.0,
                    centre: [1.0, 0.0],
                },
            )],
            0.0,
        );
        // Half a second at 90 degrees/s: (2, 0) goes to 1 + (cos 45, sin 45).
        let (x, v) = r.pose_at(0.5).point([2.0, 0.0]);
        let s = 0.5f64.sqrt();
        close(x, [1.0 + s, s], "rotated point");
        close(v, [-PI / 2.0 * s, PI / 2.0 * s], "omega x r");
        close(r.pose_at(5.0).point([2.0, 0.0]).0, [1.0, 1.0], "a quarter turn, then rest");
    }

    /// A looping chain walked by a cursor, as a run walks it, gives the
    /// poses of the walk from the start bit for bit, and a time before the
    /// cursor starts it again.
    #[test]
    fn a_cursor_resumes_the_walk_exactly() {
        use std::f64::consts::PI;
        let o = obj(
            vec![
                (
                    0.013,
                    Some(1),
                    MoveKind::RectSinu {
                        freq: [3.0, 1.0],
                        ampl: [0.1, 0.05],
                        phase: None,
                    },
                ),
                (
                    0.007,
                    Some(2),
                    MoveKind::Rot {
                        omega: PI,
                        centre: [0.2, 0.1],
                    },
                ),
                (
                    0.011,
                    Some(0),
                    MoveKind::RectAce {
                        ace: [1.0, -2.0],
                        vel_ini: None,
                    },
                ),
            ],
            0.004,
        );
        let mut c = o.cursor();
        let x0 = [0.3, 0.05];
        for k in 0..3000 {
            let t = k as f64 * 1.7e-4;
            assert_eq!(o.pose_from(&mut c, t).point(x0), o.pose_at(t).point(x0), "t = {t}");
        }
        assert_eq!(o.pose_from(&mut c, 0.1).point(x0), o.pose_at(0.1).point(x0), "back in time");
    }

    /// A movement read from a file moves by the table's change from its
    /// first row, interpolated linearly, with the segment's slope as its
    /// velocity; the file's time runs from its first row at the
    /// movement's start; after the last row the object stays; the next
    /// movement does not inherit a velocity. A rotation from a file turns
    /// about its axis point.
    #[test]
    fn movements_from_a_table_interpolate_and_hold_the_last_row() {
        let table = MotionTable {
            times: vec![10.0, 11.0, 13.0],
            values: vec![[1.0, 2.0], [1.5, 2.0], [1.5, 3.0]],
        };
        assert_eq!(table.at(9.0), ([1.0, 2.0], [0.0, 0.0]));
        assert_eq!(table.at(10.5), ([1.25, 2.0], [0.5, 0.0]));
        assert_eq!(table.at(12.0), ([1.5, 2.5], [0.0, 0.5]));
        assert_eq!(table.at(13.0), ([1.5, 3.0], [0.0, 0.0]));
        let o = obj(
            vec![
                (4.0, Some(1), MoveKind::RectFile { table: table.clone() }),
                (
                    1.0,
                    None,
                    MoveKind::RectAce {
                        ace: [1.0, 0.0],
                        vel_ini: None,
                    },
                ),
            ],
            1.0,
        );
        let x0 = [0.0, 0.0];
        for (t, x, v) in [
            (1.0, [0.0, 0.0], [0.0, 0.0]),
            (1.5, [0.25, 0.0], [0.5, 0.0]),
            (3.0, [0.5, 0.5], [0.0, 0.5]),
            (4.5, [0.5, 1.0], [0.0, 0.0]),
            // The acceleration from rest: the file hands on no velocity.
            (5.5, [0.625, 1.0], [0.5, 0.0]),
        ] {
            let (p, w) = o.pose_at(t).point(x0);
            close(p, x, &format!("position at {t}"));
            close(w, v, &format!("velocity at {t}"));
        }
        let angles = MotionTable {
            times: vec![0.0, 1.0],
            values: vec![[0.0, 0.0], [std::f64::consts::FRAC_PI_2, 0.0]],
        };
        let r = obj(
            vec![(
                2.0,
                None,
                MoveKind::RotFile {
                    table: angles,
                    centre: [1.0, 0.0],
                },
            )],
            0.0,
        );
        let (p, w) = r.pose_at(0.5).point([2.0, 0.0]);
        let h = std::f64::consts::FRAC_PI_4;
        close(p, [1.0 + h.cos(), h.sin()], "turned by pi/4 about (1, 0)");
        close(
            w,
            [-std::f64::consts::FRAC_PI_2 * h.sin(), std::f64::consts::FRAC_PI_2 * h.cos()],
            "omega x r",
        );
        close(r.pose_at(3.0).point([2.0, 0.0]).0, [1.0, 1.0], "after the last row");
    }
}

/// One `<special><wavepaddles><piston>`: the moving group it drives and
/// its paddle, applied to that group's `<objreal>` by [`apply_paddles`].
#[derive(Clone, Debug)]
pub(super) struct PaddleSpec {
    /// `<mkbound value>`.
    mk: u32,
    /// Source line of `<piston>`, for messages.
    line: usize,
    /// `<start value>` \[s\].
    start: f64,
    /// `<duration value>` \[s\] (None: to the end of the run).
    duration: Option<f64>,
    /// The paddle.
    piston: WavePiston,
}

/// Reads `<special><wavepaddles>` (DualSPHysics' JWaveGen XML): regular
/// waves of first order from `<piston>` paddles under gravity `gravity`
/// (x, z); second order and the other generators are refused in one line.
/// Returns the paddles and, in `warnings`, what is read and left out.
pub(super) fn parse_wavepaddles(cx: &Ctx, w: &Element, gravity: [f64; 2], warnings: &mut Vec<String>) -> R<Vec<PaddleSpec>> {
    let mut out = Vec::new();
    for p in &w.children {
        match p.name.as_str() {
            "piston" => {}
            "flap" => {
                return Err(cx.err(
                    p,
                    "flap wave paddles are not offered here: turn the flap with <motion> <mvrotsinu> (linear flap theory gives its angle for a wave height)".into(),
                ))
            }
            "piston_spectrum" | "flap_spectrum" => {
                return Err(cx.err(
                    p,
                    "irregular waves (a spectrum) are not offered here: move the piston along a series of your own with <motion> <mvrectfile>".into(),
                ))
            }
            "piston_solitary" => {
                return Err(cx.err(
                    p,
                    "solitary waves are not offered here: move the piston along their stroke with <motion> <mvrectfile>".into(),
                ))
            }
            other => {
                return Err(cx.err(
                    p,
                    format!("unknown wave paddle <{other}> (expected <piston>, regular waves of first or second order)"),
                ))
            }
        }
        cx.check(
            p,
            &[],
            &[
                "mkbound",
                "waveorder",
                "start",
                "duration",
                "depth",
                "pistondir",
                "waveheight",
                "waveperiod",
                "phase",
                "ramp",
                "savemotion",
                "awas_zsurf",
            ],
        )?;
        if let Some(a) = cx.one_child(p, "awas_zsurf")? {
            return Err(cx.err(
                a,
                "active wave absorption (AWAS) is not offered here: absorb the waves with a <damping> zone before the end wall".into(),
            ));
        }
        let value = |name: &str| -> R<Option<(f64, &Element)>> {
            match cx.one_child(p, name)? {
                None => Ok(None),
                Some(e) => {
                    cx.check(e, &["value"], &[])?;
                    Ok(Some((cx.req_f64(e, "value")?, e)))
                }
            }
        };
        let required =
            |name: &str| -> R<(f64, &Element)> { value(name)?.ok_or_else(|| cx.err(p, format!("missing child element <{name} value>"))) };
        let (mk, mk_el) = required("mkbound")?;
        if mk < 0.0 || mk.fract() != 0.0 {
            return Err(cx.err(mk_el, format!("mkbound = {mk}: expected the mk of a <setmkbound> group")));
        }
        match value("waveorder")? {
            None => {}
            Some((o, _)) if o == 1.0 => {}
            Some((o, e)) if o == 2.0 => {
                return Err(cx.err(
                    e,
                    "waveorder = 2: second-order generation (Madsen's correction) is not offered here: it could not be validated (docs/VALIDATION.md \"Wave paddles\"); give waveorder 1".into(),
                ))
            }
            Some((o, e)) => return Err(cx.err(e, format!("waveorder = {o}: expected 1 (first order)"))),
        }
        let positive = |name: &str| -> R<f64> {
            let (v, e) = required(name)?;
            if !(v > 0.0) {
                return Err(cx.err(e, format!("{name} = {v} must be positive")));
            }
            Ok(v)
        };
        let (depth, height, period) = (positive("depth")?, positive("waveheight")?, positive("waveperiod")?);
        let start = match value("start")? {
            Some((v, e)) if v < 0.0 => return Err(cx.err(e, format!("start = {v} must not be negative"))),
            v => v.map_or(0.0, |v| v.0),
        };
        let duration = match value("duration")? {
            Some((v, e)) if v < 0.0 => return Err(cx.err(e, format!("duration = {v} must not be negative (0: to the end of the run)"))),
            Some((v, _)) if v > 0.0 => Some(v),
            _ => None,
        };
        let ramp = match value("ramp")? {
            Some((v, e)) if v < 0.0 => return Err(cx.err(e, format!("ramp = {v} must not be negative (periods of the initial ramp)"))),
            v => v.map_or(0.0, |v| v.0),
        };
        let phase = value("phase")?.map_or(0.0, |v| v.0) * std::f64::consts::PI;
        let dir = match cx.one_child(p, "pistondir")? {
            None => [1.0, 0.0],
            Some(e) => {
                let d = cx.point(e, &[])?;
                let y = cx.opt_f64(e, "y")?.unwrap_or(0.0);
                let n = d[0].hypot(d[1]);
                if y != 0.0 || !(n > 0.0) {
                    return Err(cx.err(
                        e,
                        format!("pistondir ({}, {y}, {}): expected a direction in the x-z plane (y = 0)", d[0], d[1]),
                    ));
                }
                [d[0] / n, d[1] / n]
            }
        };
        let g = -gravity[1];
        if !(g > 0.0) {
            return Err(cx.err(
                p,
                format!(
                    "a wave paddle needs gravity downwards along z (the dispersion relation): gravity z = {}",
                    gravity[1]
                ),
            ));
        }
        if let Some(e) = cx.one_child(p, "savemotion")? {
            warnings.push(cx.err(e, "<savemotion> left out: the piston's motion is in the wall particles of PartFluid_NNNN.vtu, and <force mkbound> gauges give its load".into()).to_string());
        }
        out.push(PaddleSpec {
            mk: mk as u32,
            line: p.line,
            start,
            duration,
            piston: WavePiston::new(dir, height, period, depth, g, phase, ramp * period),
        });
    }
    if out.is_empty() {
        return Err(cx.err(w, "<wavepaddles> holds no <piston>".into()));
    }
    Ok(out)
}

/// Drives the moving groups of `motion` by the wave paddles `paddles`: as
/// in DualSPHysics, a paddle's particles must be a moving group whose
/// `<objreal>` holds only an `<mvnull>` (the paddle gives its motion from
/// the paddle's `start` for its `duration`; `<begin finish>` still ends it).
pub(super) fn apply_paddles(cx: &Ctx, motion: &mut [MotionObject], paddles: &[PaddleSpec]) -> R<()> {
    for p in paddles {
        let Some(o) = motion.iter_mut().find(|o| o.mk == p.mk) else {
            return Err(CaseError::at(
                cx.file,
                p.line,
                "piston",
                format!(
                    "mkbound = {}: a paddle's particles must be a moving group of <motion>, as in DualSPHysics: add <objreal ref=\"{}\"><begin mov=\"1\" start=\"0\" /><mvnull id=\"1\" /></objreal>",
                    p.mk, p.mk
                ),
            ));
        };
        if !matches!(o.moves[o.first].kind, MoveKind::Null) {
            return Err(CaseError::at(
                cx.file,
                p.line,
                "piston",
                format!(
                    "mkbound = {}: the group moves by its <objreal> (line {}) and by this paddle: give the <objreal> only an <mvnull>",
                    p.mk, o.line
                ),
            ));
        }
        o.start = p.start;
        o.first = 0;
        o.moves = vec![Movement {
            id: 1,
            duration: p.duration.unwrap_or(f64::INFINITY),
            next: None,
            kind: MoveKind::WavePiston(p.piston),
        }];
    }
    Ok(())
}
