//! `<validation>`: the reference values and curves a case declares, so that
//! every run of it (and `lpmsph-study` over resolutions) can report its error.
//! See `docs/case-format.md`, section `<validation>`.

use super::error::CaseError;
use super::model::{BoundaryCondition, Crack};
use super::parse::{Ctx, R};
use super::xml::Element;

/// What a reference measures on a run.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// K_I of a crack in the last snapshot \[Pa m^0.5\].
    Sif {
        /// Index of the crack.
        crack: usize,
        /// From sigma_n (the stress normal to the crack plane) instead of sigma_1 (paper Eq. 5/6).
        sigma_n: bool,
    },
    /// K_I of a crack in every snapshot, against a curve.
    SifHistory {
        /// Index of the crack.
        crack: usize,
        /// From sigma_n instead of sigma_1.
        sigma_n: bool,
    },
    /// Time of the first particle failure \[s\] (`Run.summary`).
    FirstFractureTime,
    /// Normal traction of a kinematic boundary condition (`Reactions.csv`,
    /// tension positive) at the time of the first failure \[Pa\].
    ReactionStressAtFirstFracture {
        /// Index of the boundary condition.
        boundary: usize,
    },
    /// Time \[s\] of the first snapshot in which the solid particle nearest
    /// to `point` has no path of intact bonds left to the particles of a
    /// kinematic boundary condition: the body is detached from its support.
    SeparationTime {
        /// Index of the boundary condition (the support).
        boundary: usize,
        /// The point (x, z) \[m\] of the detached part.
        point: [f64; 2],
    },
    /// A column of one of the run's CSV outputs (`Gauges.csv`,
    /// `Probe_<name>.csv`, `Fsi.csv`, `RunFluid.csv`, `Run.csv`, ...), whose
    /// first column is the time: a statistic over a time window, or the
    /// whole history against a curve.
    Output {
        /// File name in the run directory.
        file: String,
        /// Column header, as written (`p_bottom [Pa]`, `uz [m]`).
        column: String,
        /// What is taken of the column.
        statistic: Statistic,
        /// Time window \[s\] of the statistic.
        window: (f64, f64),
    },
}

/// What a `quantity="output"` reference takes of its column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Statistic {
    /// Mean over the window.
    Mean,
    /// Smallest value.
    Min,
    /// Largest value.
    Max,
    /// Time of the smallest value \[s\].
    TimeOfMin,
    /// Time of the largest value \[s\].
    TimeOfMax,
    /// Largest |value - first value| over the window, relative to |first value|.
    Drift,
    /// The whole history (time, value), compared with a curve.
    History,
    /// Settling time \[s\]: the last time the column is farther from its
    /// final value than the given fraction of its largest distance from it
    /// (the end of a motion, or the time a load is gone for good).
    SettleTime(f64),
}

impl Statistic {
    /// Parses `statistic=`.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "mean" => Self::Mean,
            "min" => Self::Min,
            "max" => Self::Max,
            "time_of_min" => Self::TimeOfMin,
            "time_of_max" => Self::TimeOfMax,
            "drift" => Self::Drift,
            "history" => Self::History,
            "settle_time" => Self::SettleTime(0.05),
            _ => return None,
        })
    }
}

impl Quantity {
    /// The keyword of `quantity=`.
    pub fn keyword(&self) -> &'static str {
        match self {
            Quantity::Sif { .. } => "sif",
            Quantity::SifHistory { .. } => "sif_history",
            Quantity::FirstFractureTime => "first_fracture_time",
            Quantity::ReactionStressAtFirstFracture { .. } => "reaction_stress_at_first_fracture",
            Quantity::SeparationTime { .. } => "separation_time",
            Quantity::Output { .. } => "output",
        }
    }
}

/// How the distance between a measured and a reference curve is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Norm {
    /// Largest relative error max |y / y_ref - 1| over the samples.
    Max,
    /// Relative L2 error sqrt(sum (y - y_ref)^2 / sum y_ref^2).
    L2,
}

/// What the measured quantity is compared with.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// One value; the error is measured / value - 1.
    Value(f64),
    /// A curve (x, y) in SI units (after the scales); samples with x in
    /// `[from, to]` (SI) are compared by linear interpolation.
    Curve {
        /// Points, x increasing.
        points: Vec<(f64, f64)>,
        /// First x compared \[SI\].
        from: f64,
        /// Last x compared \[SI\].
        to: f64,
        /// The error norm.
        norm: Norm,
    },
}

/// One `<reference>` of `<validation>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Name used in study outputs.
    pub name: String,
    /// What is measured.
    pub quantity: Quantity,
    /// What it is compared with.
    pub target: Target,
    /// Acceptance band of the error (relative), if the case states one.
    pub tolerance: Option<f64>,
    /// Where the reference comes from (`source=`).
    pub source: String,
    /// Source line.
    pub line: usize,
}

/// A number or a product of numbers `a*b*c` (so that a scale can combine
/// `${var}` values without arithmetic in the variables).
fn product(cx: &Ctx, el: &Element, name: &str) -> R<Option<f64>> {
    let Some(v) = cx.attr(el, name) else { return Ok(None) };
    let mut x = 1.0;
    for part in v.split('*') {
        x *= cx.num(el, name, part)?;
    }
    if x == 0.0 || !x.is_finite() {
        return Err(cx.err(el, format!("attribute '{name}' = '{v}' must be a non-zero number")));
    }
    Ok(Some(x))
}

/// Reads a curve: a CSV whose first non-comment line names the columns.
fn read_curve(cx: &Ctx, el: &Element, file: &str, xc: &str, yc: &str) -> R<Vec<(f64, f64)>> {
    let path = cx.dir.join(file);
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| cx.err(el, format!("cannot read reference curve '{shown}': {e}")))?;
    let mut head: Option<Vec<String>> = None;
    let mut idx = (0, 0);
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if head.is_none() {
            let h: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
            let find = |c: &str| {
                h.iter().position(|x| x == c).ok_or_else(|| {
                    cx.err(
                        el,
                        format!(
                            "column '{c}': the reference curve '{shown}' has no such column (its header, line {}, has: {})",
                            i + 1,
                            h.join(", ")
                        ),
                    )
                })
            };
            idx = (find(xc)?, find(yc)?);
            head = Some(h);
            continue;
        }
        let get = |k: usize| cells.get(k).and_then(|s| s.parse::<f64>().ok()).filter(|x| x.is_finite());
        // An empty cell is a point the curve does not have (a table with
        // several curves sampled at different x).
        let empty = |k: usize| cells.get(k).is_none_or(|c| c.is_empty());
        match (get(idx.0), get(idx.1)) {
            (Some(x), Some(y)) => points.push((x, y)),
            _ if empty(idx.0) || empty(idx.1) => {}
            _ => {
                return Err(CaseError::at(
                    &shown,
                    i + 1,
                    "",
                    format!(
                        "expected numbers in columns '{xc}' and '{yc}' of {} columns, found '{l}'",
                        head.as_ref().map_or(0, |h| h.len())
                    ),
                ))
            }
        }
    }
    if points.len() < 2 {
        return Err(cx.err(
            el,
            format!("reference curve '{shown}' has {} points: at least 2 are needed", points.len()),
        ));
    }
    if points.windows(2).any(|w| w[1].0 <= w[0].0) {
        return Err(cx.err(el, format!("reference curve '{shown}': column '{xc}' must increase strictly")));
    }
    Ok(points)
}

/// Parses `<validation>` (`None` element: no references).
pub(super) fn parse_validation(cx: &Ctx, el: Option<&Element>, cracks: &[Crack], boundaries: &[BoundaryCondition]) -> R<Vec<Reference>> {
    let Some(v) = el else { return Ok(Vec::new()) };
    cx.check(v, &[], &["reference"])?;
    let mut out: Vec<Reference> = Vec::new();
    for r in &v.children {
        let name = cx.req_str(r, "name")?.to_string();
        if out.iter().any(|o| o.name == name) {
            return Err(cx.err(r, format!("reference name '{name}' given twice")));
        }
        let q = cx.req_str(r, "quantity")?;
        let crack = || -> R<usize> {
            match cx.attr(r, "crack") {
                Some(c) => cracks.iter().position(|k| k.name == c.trim()).ok_or_else(|| {
                    cx.err(
                        r,
                        format!(
                            "crack '{c}' is not a <crack> of the case (cracks: {})",
                            cracks.iter().map(|k| k.name.as_str()).collect::<Vec<_>>().join(", ")
                        ),
                    )
                }),
                None if cracks.len() == 1 => Ok(0),
                None if cracks.is_empty() => Err(cx.err(r, format!("the case has no <crack>: a {q} reference needs one"))),
                None => Err(cx.err(r, format!("the case has {} cracks: say which with crack=\"NAME\"", cracks.len()))),
            }
        };
        // The <velocity> or <fixed> condition named by `boundary` (on a face
        // where `on_face`); `why` ends the error that says it is not one.
        let kinematic_boundary = |on_face: bool, why: &str| -> R<usize> {
            let b = cx.req_str(r, "boundary")?;
            boundaries
                .iter()
                .position(|x| x.name == b && x.kind.constrained() != [false, false] && (!on_face || x.selection.face.is_some()))
                .ok_or_else(|| cx.err(r, format!("boundary '{b}' is not a <velocity> or <fixed> condition {why}")))
        };
        let sigma_n = || -> R<bool> {
            match cx.attr(r, "estimator").map(str::trim) {
                None | Some("sigma_1") => Ok(false),
                Some("sigma_n") => Ok(true),
                Some(e) => Err(cx.err(r, format!("estimator = '{e}': expected sigma_1 (paper Eq. 5/6) or sigma_n"))),
            }
        };
        let common = ["name", "quantity", "tolerance", "source"];
        // The attributes of a reference curve (sif_history, output history).
        const CURVE: [&str; 8] = ["file", "x_column", "y_column", "x_scale", "y_scale", "from", "to", "norm"];
        let value_attrs: Vec<&str> = common.iter().copied().chain(["value"]).collect();
        let (quantity, curve) = match q {
            "sif" => {
                let mut a = value_attrs.clone();
                a.extend(["crack", "estimator"]);
                cx.check(r, &a, &[])?;
                (
                    Quantity::Sif {
                        crack: crack()?,
                        sigma_n: sigma_n()?,
                    },
                    false,
                )
            }
            "sif_history" => {
                let mut a: Vec<&str> = common.to_vec();
                a.extend(["crack", "estimator"]);
                a.extend(CURVE);
                cx.check(r, &a, &[])?;
                (
                    Quantity::SifHistory {
                        crack: crack()?,
                        sigma_n: sigma_n()?,
                    },
                    true,
                )
            }
            "first_fracture_time" => {
                cx.check(r, &value_attrs, &[])?;
                (Quantity::FirstFractureTime, false)
            }
            "reaction_stress_at_first_fracture" => {
                let mut a = value_attrs.clone();
                a.push("boundary");
                cx.check(r, &a, &[])?;
                let boundary = kinematic_boundary(true, "on a face (only those have a reaction stress)")?;
                (Quantity::ReactionStressAtFirstFracture { boundary }, false)
            }
            "separation_time" => {
                let mut a = value_attrs.clone();
                a.extend(["boundary", "x", "z"]);
                cx.check(r, &a, &[])?;
                let boundary = kinematic_boundary(false, "(the support a part separates from)")?;
                let point = [cx.req_f64(r, "x")?, cx.req_f64(r, "z")?];
                (Quantity::SeparationTime { boundary, point }, false)
            }
            "output" => {
                let st = cx.req_str(r, "statistic")?.trim();
                let mut statistic = Statistic::parse(st).ok_or_else(|| {
                    cx.err(
                        r,
                        format!(
                            "statistic = '{st}': expected mean, min, max, time_of_min, time_of_max, drift, settle_time or history"
                        ),
                    )
                })?;
                // A history takes a curve, every other statistic a value;
                // only a settling time takes a fraction.
                let mut a: Vec<&str> = common.to_vec();
                a.extend(["output", "column", "statistic", "over_from", "over_to"]);
                if statistic == Statistic::History {
                    a.extend(CURVE);
                } else {
                    a.push("value");
                }
                if let Statistic::SettleTime(_) = statistic {
                    a.push("fraction");
                }
                cx.check(r, &a, &[])?;
                if let Statistic::SettleTime(default) = statistic {
                    let f = cx.opt_f64(r, "fraction")?.unwrap_or(default);
                    if !(f > 0.0 && f < 1.0) {
                        return Err(cx.err(r, format!("fraction = {f}: expected a number between 0 and 1 (exclusive)")));
                    }
                    statistic = Statistic::SettleTime(f);
                }
                let file = cx.req_str(r, "output")?.trim().to_string();
                if file.is_empty() || file.contains('/') || file.contains('\\') || !file.ends_with(".csv") {
                    return Err(cx.err(
                        r,
                        format!("output = '{file}': expected the name of a CSV file of the run directory (e.g. Gauges.csv)"),
                    ));
                }
                let column = cx.req_str(r, "column")?.to_string();
                let window = (
                    cx.opt_f64(r, "over_from")?.unwrap_or(f64::NEG_INFINITY),
                    cx.opt_f64(r, "over_to")?.unwrap_or(f64::INFINITY),
                );
                if !(window.0 < window.1) {
                    return Err(cx.err(r, "over_from must be below over_to".into()));
                }
                (
                    Quantity::Output {
                        file,
                        column,
                        statistic,
                        window,
                    },
                    statistic == Statistic::History,
                )
            }
            other => {
                return Err(cx.err(
                    r,
                    format!(
                        "quantity = '{other}': expected sif, sif_history, first_fracture_time, reaction_stress_at_first_fracture, separation_time or output"
                    ),
                ))
            }
        };
        let target = if curve {
            let file = cx.req_str(r, "file")?;
            let (xc, yc) = (cx.req_str(r, "x_column")?, cx.req_str(r, "y_column")?);
            let xs = product(cx, r, "x_scale")?.unwrap_or(1.0);
            let ys = product(cx, r, "y_scale")?.unwrap_or(1.0);
            let points: Vec<(f64, f64)> = read_curve(cx, r, file, xc, yc)?
                .into_iter()
                .map(|(x, y)| (x * xs, y * ys))
                .collect();
            let (lo, hi) = (points[0].0, points[points.len() - 1].0);
            let from = cx.opt_f64(r, "from")?.map(|x| x * xs).unwrap_or(lo);
            let to = cx.opt_f64(r, "to")?.map(|x| x * xs).unwrap_or(hi);
            if !(from < to && from >= lo - 1e-12 * lo.abs() && to <= hi + 1e-12 * hi.abs()) {
                return Err(cx.err(
                    r,
                    format!(
                        "from/to must give an interval inside the curve's x range ({} .. {} before x_scale)",
                        lo / xs,
                        hi / xs
                    ),
                ));
            }
            let norm = match cx.attr(r, "norm").map(str::trim) {
                None | Some("max") => Norm::Max,
                Some("l2") => Norm::L2,
                Some(n) => return Err(cx.err(r, format!("norm = '{n}': expected max or l2"))),
            };
            Target::Curve { points, from, to, norm }
        } else {
            Target::Value(cx.req_f64(r, "value")?)
        };
        let tolerance = match cx.opt_f64(r, "tolerance")? {
            Some(t) if t <= 0.0 => return Err(cx.err(r, format!("tolerance = {t} must be positive (a relative error)"))),
            t => t,
        };
        out.push(Reference {
            name,
            quantity,
            target,
            tolerance,
            source: cx.attr(r, "source").unwrap_or("").to_string(),
            line: r.line,
        });
    }
    Ok(out)
}
