//! Reads a case file: XML tree -> variable substitution -> schema walk with
//! checks -> [`Case`]. Every error names the file, line and element.

use super::error::CaseError;
use super::model::*;
use super::xml::{self, Element};
use crate::model::material::{Failure, Material, PlaneModel};
use std::collections::BTreeMap;
use std::path::Path;

/// Attributes accepted on every element (DualSPHysics style documentation).
const DOC_ATTRS: [&str; 2] = ["comment", "units_comment"];

pub(super) struct Ctx<'a> {
    pub(super) file: &'a str,
    pub(super) dir: &'a Path,
}

pub(super) type R<T> = Result<T, CaseError>;

impl Ctx<'_> {
    pub(super) fn err(&self, el: &Element, msg: String) -> CaseError {
        CaseError::at(self.file, el.line, &el.name, msg)
    }

    /// Rejects unknown attributes and children.
    pub(super) fn check(&self, el: &Element, attrs: &[&str], children: &[&str]) -> R<()> {
        for (k, _) in &el.attrs {
            if !attrs.contains(&k.as_str()) && !DOC_ATTRS.contains(&k.as_str()) {
                let mut expected: Vec<&str> = attrs.to_vec();
                expected.extend(DOC_ATTRS);
                return Err(self.err(el, format!("unknown attribute '{k}' (expected one of: {})", expected.join(", "))));
            }
        }
        for c in &el.children {
            if !children.contains(&c.name.as_str()) {
                let what = if children.is_empty() {
                    format!("<{}> takes no child elements", el.name)
                } else {
                    format!(
                        "expected one of: {}",
                        children.iter().map(|c| format!("<{c}>")).collect::<Vec<_>>().join(", ")
                    )
                };
                if let Some(why) = not_offered(&c.name) {
                    return Err(CaseError::at(self.file, c.line, &c.name, why.to_string()));
                }
                return Err(CaseError::at(
                    self.file,
                    c.line,
                    &c.name,
                    format!("unknown element inside <{}> ({what})", el.name),
                ));
            }
        }
        Ok(())
    }

    pub(super) fn attr<'e>(&self, el: &'e Element, name: &str) -> Option<&'e str> {
        el.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }

    pub(super) fn req_str<'e>(&self, el: &'e Element, name: &str) -> R<&'e str> {
        match self.attr(el, name) {
            Some(v) if !v.trim().is_empty() => Ok(v.trim()),
            Some(_) => Err(self.err(el, format!("attribute '{name}' is empty: a value is expected"))),
            None => Err(self.err(el, format!("missing attribute '{name}'"))),
        }
    }

    pub(super) fn num(&self, el: &Element, name: &str, v: &str) -> R<f64> {
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| self.err(el, format!("attribute '{name}' = '{v}' is not a number")))?;
        if !x.is_finite() {
            return Err(self.err(el, format!("attribute '{name}' = '{v}' is not a finite number")));
        }
        Ok(x)
    }

    pub(super) fn req_f64(&self, el: &Element, name: &str) -> R<f64> {
        let v = self.req_str(el, name)?;
        self.num(el, name, v)
    }

    pub(super) fn opt_f64(&self, el: &Element, name: &str) -> R<Option<f64>> {
        match self.attr(el, name) {
            None => Ok(None),
            Some(_) => Ok(Some(self.req_f64(el, name)?)),
        }
    }

    pub(super) fn positive(&self, el: &Element, name: &str) -> R<f64> {
        let x = self.req_f64(el, name)?;
        if x <= 0.0 {
            return Err(self.err(el, format!("attribute '{name}' = {x} must be positive")));
        }
        Ok(x)
    }

    pub(super) fn u32_attr(&self, el: &Element, name: &str) -> R<Option<u32>> {
        match self.attr(el, name) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<u32>()
                .map(Some)
                .map_err(|_| self.err(el, format!("attribute '{name}' = '{v}' is not a non-negative integer"))),
        }
    }

    pub(super) fn bool_attr(&self, el: &Element, name: &str, default: bool) -> R<bool> {
        match self.attr(el, name) {
            None => Ok(default),
            Some("true") | Some("1") => Ok(true),
            Some("false") | Some("0") => Ok(false),
            Some(v) => Err(self.err(el, format!("attribute '{name}' = '{v}': expected true or false"))),
        }
    }

    pub(super) fn one_child<'e>(&self, el: &'e Element, name: &str) -> R<Option<&'e Element>> {
        let mut it = el.children.iter().filter(|c| c.name == name);
        let first = it.next();
        if let Some(second) = it.next() {
            return Err(CaseError::at(
                self.file,
                second.line,
                name,
                format!("<{name}> given twice inside <{}>", el.name),
            ));
        }
        Ok(first)
    }

    pub(super) fn req_child<'e>(&self, el: &'e Element, name: &str) -> R<&'e Element> {
        self.one_child(el, name)?
            .ok_or_else(|| self.err(el, format!("missing child element <{name}>")))
    }

    /// A point given by x, (y), z attributes; y ignored in 2D but must be a number.
    pub(super) fn point(&self, el: &Element, extra: &[&str]) -> R<[f64; 2]> {
        let mut allowed = vec!["x", "y", "z"];
        allowed.extend_from_slice(extra);
        self.check(el, &allowed, &[])?;
        self.opt_f64(el, "y")?;
        Ok([self.req_f64(el, "x")?, self.req_f64(el, "z")?])
    }
}

/// What a DualSPHysics element that this version does not offer would
/// have done, for its one-line error (instead of "unknown element").
fn not_offered(name: &str) -> Option<&'static str> {
    Some(match name {
        "drawfilestl" | "drawfileply" | "drawfilevtk" | "drawfilecsv" => {
            "geometry from files (STL, PLY, VTK, CSV) is not offered here: draw with <drawbox>, <drawpolygon>, <drawcircle>"
        }
        "drawsphere" | "drawprism" | "drawpyramid" | "drawbeach" | "drawextrude" | "drawellipsoid" | "drawcone" => {
            "a 3D shape: this version is 2D (x-z); draw its section with <drawpolygon> or <drawcircle>"
        }
        "drawline" | "drawlines" | "drawtriangle" | "drawpoint" | "drawpoints" => {
            "not offered here: draw the wall as a <drawbox> one dp thick, or as a <drawpolygon>"
        }
        "normals" => "mDBC normals from geometry files (<normals><norgeometry>) are not offered here: give them with <execution><special><initialize> <boundnormal_plane>, <boundnormal_sphere> or <boundnormal_set>",
        "setmknextbound" | "setmknextfluid" => "not offered here: give the next mk with <setmkbound mk> / <setmkfluid mk>",
        // DualSPHysics' <special> features.
        "shifting" => "shifting zones are not offered here: switch particle shifting on for the whole fluid with the <parameter> keys Shifting, ShiftCoef and ShiftTFS",
        "inout" => "inflow and outflow boundaries (inlet/outlet) are not offered here",
        "mlayerpistons" => "multi-layer pistons are not offered here: a <wavepaddles> <piston>, or a piston moved by <motion>",
        "relaxationzones" => "relaxation zones (wave generation and absorption) are not offered here",
        "accinputs" => "external accelerations (<accinputs>) are not offered here: give the body acceleration as <gravity>",
        "chrono" | "moorings" => "coupling with Project Chrono or MoorDyn is not offered here (a moving solid is an LPM <solid>)",
        // (Text variables are refused before, where the variables are read:
        // expr.rs.)
        _ => return None,
    })
}

/// The override name that sets `<definition dp>` itself (gencase `--dp`,
/// or `--var @dp=...`), for case files that write dp as a number, as
/// DualSPHysics files do.
pub const DP_OVERRIDE: &str = "@dp";

/// Reads and validates a case file, applying `overrides` (from `--var name=value`).
pub fn read_case(path: &Path, overrides: &[(String, String)]) -> Result<Case, CaseError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CaseError::file(&file, format!("cannot read case file: {e}")))?;
    parse_case(&text, &file, path.parent().unwrap_or(Path::new(".")), overrides)
}

/// Parses case text (see [`read_case`]); `dir` resolves relative file names.
pub fn parse_case(text: &str, file: &str, dir: &Path, overrides: &[(String, String)]) -> Result<Case, CaseError> {
    parse_case_tree(text, file, dir, overrides).map(|(c, _)| c)
}

/// Like [`parse_case`], and also returns the XML tree with the variables
/// substituted and overridden (what gencase writes back as the resolved case).
pub fn parse_case_tree(text: &str, file: &str, dir: &Path, overrides: &[(String, String)]) -> Result<(Case, Element), CaseError> {
    let (mut root, mut warnings) = xml::parse_document_with_warnings(text, file)?;
    let cx = Ctx { file, dir };
    if root.name != "case" {
        return Err(cx.err(&root, "root element must be <case>".into()));
    }
    cx.check(&root, &["name"], &["casedef", "execution", "validation", "resolved"])?;
    // Variables first: they may be used anywhere else.
    let mut vars: BTreeMap<String, String> = BTreeMap::new();
    let mut var_order = Vec::new();
    let casedef_el = cx.req_child(&root, "casedef")?;
    let vars_el = cx.one_child(casedef_el, "vars")?;
    if let Some(vs) = vars_el {
        cx.check(vs, &[], &["var"])?;
        for v in &vs.children {
            cx.check(v, &["name", "value"], &[])?;
            let name = cx.req_str(v, "name")?.to_string();
            let value = cx.req_str(v, "value")?.to_string();
            if vars.insert(name.clone(), value).is_some() {
                return Err(cx.err(v, format!("variable '{name}' defined twice")));
            }
            var_order.push(name);
        }
    }
    // --var names a <var>, or else a DualSPHysics <newvar>/<newvarcte>;
    // the name @dp (gencase --dp) sets <definition dp>.
    let mut numeric_overrides = BTreeMap::new();
    let mut dp_override = None;
    for (k, v) in overrides {
        if k == DP_OVERRIDE {
            dp_override = Some(v.as_str());
        } else if vars.contains_key(k) {
            vars.insert(k.clone(), v.clone());
        } else {
            numeric_overrides.insert(k.clone(), v.clone());
        }
    }
    let unknown_var = |k: &str, root: &Element| {
        let known: Vec<&str> = var_order.iter().map(|s| s.as_str()).collect();
        let at = root
            .children
            .iter()
            .find(|c| c.name == "casedef")
            .map(|c| c.children.iter().find(|v| v.name == "vars").unwrap_or(c))
            .unwrap_or(root);
        cx.err(
            at,
            format!(
                "--var {k}={}: the case defines no variable '{k}' (defined: {} in <vars>; no <newvar> or <newvarcte> of that name)",
                overrides.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str()).unwrap_or(""),
                if known.is_empty() { "none".to_string() } else { known.join(", ") }
            ),
        )
    };
    xml::substitute(&mut root, &vars, file)?;
    // DualSPHysics' numeric variables and '#' expressions.
    if let Some(k) = super::expr::evaluate(&mut root, file, &numeric_overrides, dp_override)?.first() {
        return Err(unknown_var(k, &root));
    }
    // Record the overrides in the <var> elements themselves.
    for c in root.children.iter_mut().filter(|c| c.name == "casedef") {
        for vs in c.children.iter_mut().filter(|c| c.name == "vars") {
            for v in vs.children.iter_mut() {
                let name = v
                    .attrs
                    .iter()
                    .find(|(k, _)| k == "name")
                    .map(|(_, v)| v.clone())
                    .unwrap_or_default();
                if let Some(val) = vars.get(&name) {
                    for (k, x) in v.attrs.iter_mut() {
                        if k == "value" {
                            *x = val.clone();
                        }
                    }
                }
            }
        }
    }
    let casedef = cx.req_child(&root, "casedef")?;
    cx.check(
        casedef,
        &[],
        &[
            "vars",
            "mkconfig",
            "constantsdef",
            "geometry",
            "materials",
            "solids",
            "cracks",
            "boundaries",
            "collisions",
            "initials",
            "motion",
            "floatings",
        ],
    )?;

    // DualSPHysics' mk ranges: the mk numbers here are kept as written, so
    // the counts only have to be valid.
    if let Some(m) = cx.one_child(casedef, "mkconfig")? {
        cx.check(m, &["boundcount", "fluidcount"], &[])?;
        cx.u32_attr(m, "boundcount")?;
        cx.u32_attr(m, "fluidcount")?;
    }
    let mut gravity = [0.0, 0.0];
    let mut fluid_constants = super::fluid::FluidConstants::default();
    let mut constants_el = None;
    let constantsdef = cx.one_child(casedef, "constantsdef")?;
    if let Some(c) = constantsdef {
        const CONSTANTS: [&str; 15] = [
            "lattice",
            "gravity",
            "rhop0",
            "hswl",
            "gamma",
            "speedsystem",
            "coefsound",
            "speedsound",
            "coefh",
            "hdp",
            "cflnumber",
            "h",
            "b",
            "massbound",
            "massfluid",
        ];
        cx.check(c, &[], &CONSTANTS)?;
        for name in CONSTANTS {
            cx.one_child(c, name)?;
        }
        if let Some(g) = cx.one_child(c, "gravity")? {
            gravity = cx.point(g, &[])?;
        }
        fluid_constants = super::fluid::parse_fluid_constants(&cx, c)?;
        constants_el = c.children.iter().find(|e| e.name != "gravity" && e.name != "lattice");
    }

    // Geometry.
    let geo = cx.req_child(casedef, "geometry")?;
    cx.check(geo, &[], &["definition", "commands"])?;
    let def = cx.req_child(geo, "definition")?;
    cx.check(def, &["dp"], &["pointmin", "pointmax"])?;
    let dp = cx.req_f64(def, "dp")?;
    if dp <= 0.0 {
        return Err(cx.err(def, format!("dp = {dp}: the particle spacing must be positive")));
    }
    let pmin_el = cx.req_child(def, "pointmin")?;
    let pmax_el = cx.req_child(def, "pointmax")?;
    let pointmin = cx.point(pmin_el, &[])?;
    let pointmax = cx.point(pmax_el, &[])?;
    let (ymin, ymax) = (cx.opt_f64(pmin_el, "y")?.unwrap_or(0.0), cx.opt_f64(pmax_el, "y")?.unwrap_or(0.0));
    if ymin != ymax {
        return Err(cx.err(
            pmax_el,
            format!(
                "pointmin.y = {ymin} differs from pointmax.y = {ymax}: that is a 3D case, and this version builds 2D (x-z) lattices only"
            ),
        ));
    }
    for d in 0..2 {
        if pointmax[d] <= pointmin[d] {
            let axis = ["x", "z"][d];
            return Err(cx.err(
                pmax_el,
                format!("pointmax.{axis} = {} must exceed pointmin.{axis} = {}", pointmax[d], pointmin[d]),
            ));
        }
    }
    // The lattice is a grid of cells over the domain: refuse one too large
    // to allocate before any index arithmetic can overflow.
    let cells: f64 = (0..2).map(|d| ((pointmax[d] - pointmin[d]) / dp).ceil()).product();
    if !(cells <= MAX_LATTICE_CELLS) {
        return Err(cx.err(
            def,
            format!(
                "the domain from pointmin to pointmax holds {cells:.3e} lattice cells at dp = {dp}, more than the limit {MAX_LATTICE_CELLS:.0e}: use a larger dp or a smaller domain"
            ),
        ));
    }
    let cmds = cx.req_child(geo, "commands")?;
    cx.check(cmds, &[], &["mainlist"])?;
    let main = cx.req_child(cmds, "mainlist")?;
    cx.check(
        main,
        &[],
        &[
            "setmksolid",
            "setmkbound",
            "setmkfluid",
            "setdrawmode",
            "drawbox",
            "drawpolygon",
            "drawcircle",
            "fillbox",
            "fillpoint",
            "setmkvoid",
            "drawcylinder",
            "setshapemode",
            "shapeout",
            "move",
            "rotate",
            "rotateline",
            "scale",
            "matrixreset",
            "matrixsave",
            "matrixload",
        ],
    )?;
    for c in &main.children {
        match c.name.as_str() {
            // GenCase's mode for its shape files (<shapeout>): valid, and
            // without effect on the particles.
            "setshapemode" => {
                cx.check(c, &[], &[])?;
                for w in c.text.split('|').map(str::trim) {
                    if !["actual", "real", "dp", "bound", "fluid"].contains(&w) {
                        return Err(cx.err(c, format!("'{w}': expected actual, real, dp, bound or fluid, joined by |")));
                    }
                }
            }
            "shapeout" => {
                return Err(cx.err(
                    c,
                    "GenCase's shape files are not written by this version: gencase writes initial.vtu (every particle) and the solver Walls.vtu; remove <shapeout>".into(),
                ))
            }
            _ => {}
        }
    }
    let mut commands = Vec::new();
    // GenCase's transformation matrix, applied to every shape and seed
    // that follows, and its stack of <matrixsave>.
    let mut m = Transform2::IDENTITY;
    let mut saved: Vec<Transform2> = Vec::new();
    for c in main.children.iter().filter(|c| c.name != "setshapemode") {
        if let Some(op) = transform_op(&cx, c, &m, &mut saved)? {
            m = op;
            continue;
        }
        let draw = |shape: Shape, element: &'static str| -> R<Command> {
            Ok(Command::Draw {
                shape: shape.transformed(&m).map_err(|e| cx.err(c, e))?,
                element,
                line: c.line,
            })
        };
        commands.push(match c.name.as_str() {
            "setmksolid" => {
                cx.check(c, &["mk"], &[])?;
                let mk = cx.u32_attr(c, "mk")?.ok_or_else(|| cx.err(c, "missing attribute 'mk'".into()))?;
                if mk >= 1 << 30 {
                    return Err(cx.err(c, format!("mk = {mk}: group numbers must be below 2^30")));
                }
                Command::SetMkSolid { mk }
            }
            "setmkbound" => {
                cx.check(c, &["mk"], &[])?;
                let mk = cx.u32_attr(c, "mk")?.ok_or_else(|| cx.err(c, "missing attribute 'mk'".into()))?;
                if mk >= 1 << 30 {
                    return Err(cx.err(c, format!("mk = {mk}: group numbers must be below 2^30")));
                }
                Command::SetMkBound { mk }
            }
            "setmkfluid" => {
                cx.check(c, &["mk"], &[])?;
                let mk = cx.u32_attr(c, "mk")?.ok_or_else(|| cx.err(c, "missing attribute 'mk'".into()))?;
                if mk >= 1 << 30 {
                    return Err(cx.err(c, format!("mk = {mk}: group numbers must be below 2^30")));
                }
                Command::SetMkFluid { mk }
            }
            "setdrawmode" => {
                cx.check(c, &["mode"], &[])?;
                match cx.req_str(c, "mode")? {
                    "full" => Command::SetDrawMode { void: false },
                    "void" => Command::SetDrawMode { void: true },
                    m => return Err(cx.err(c, format!("mode = '{m}': expected full or void"))),
                }
            }
            "drawbox" => {
                cx.check(c, &[], &["boxfill", "point", "size", "layers"])?;
                let (min, max) = box_of(&cx, c)?;
                let faces = match cx.one_child(c, "boxfill")? {
                    None => None,
                    Some(b) => box_faces(&cx, b)?,
                };
                let offsets = match cx.one_child(c, "layers")? {
                    None => vec![0.0],
                    Some(l) if faces.is_some() => layer_offsets(&cx, l)?,
                    Some(l) => {
                        return Err(cx.err(
                            l,
                            "layers are shells of the faces of a box: give <boxfill> faces (bottom, top, left, right, all); a solid box has none".into(),
                        ))
                    }
                };
                draw(
                    match faces {
                        None => Shape::Box { min, max },
                        Some(faces) => Shape::BoxFaces {
                            min,
                            max,
                            faces,
                            layer: dp,
                            offsets,
                        },
                    },
                    "drawbox",
                )?
            }
            "fillbox" | "fillpoint" => {
                let fillbox = c.name == "fillbox";
                if fillbox {
                    cx.check(c, &["x", "y", "z"], &["modefill", "point", "size"])?;
                } else {
                    cx.check(c, &["x", "y", "z"], &["modefill"])?;
                }
                cx.opt_f64(c, "y")?;
                let local_seed = [cx.req_f64(c, "x")?, cx.req_f64(c, "z")?];
                // <fillpoint> is bounded by the domain only (which no
                // transformation moves); the box of a <fillbox> and its
                // seed are checked where they are written, then moved.
                let seed = if fillbox { local_seed } else { m.apply(local_seed) };
                let (min, max) = if fillbox { box_of(&cx, c)? } else { (pointmin, pointmax) };
                if !(seed[0] >= min[0] && seed[0] <= max[0] && seed[1] >= min[1] && seed[1] <= max[1]) {
                    return Err(cx.err(
                        c,
                        format!(
                            "the seed point ({}, {}) lies outside the {} ({}, {}) .. ({}, {}) that bounds the fill",
                            seed[0],
                            seed[1],
                            if fillbox { "box" } else { "domain" },
                            min[0],
                            min[1],
                            max[0],
                            max[1]
                        ),
                    ));
                }
                let modes = fill_modes(&cx, cx.req_child(c, "modefill")?)?;
                let (seed, min, max, region) = if !fillbox || m.is_identity() {
                    (seed, min, max, None)
                } else {
                    let region = Shape::Box { min, max }.transformed(&m).map_err(|e| cx.err(c, e))?;
                    let (lo, hi) = region.bounds();
                    (m.apply(seed), lo, hi, (!m.is_axis_aligned()).then_some(region))
                };
                Command::Fill {
                    seed,
                    min,
                    max,
                    region,
                    modes,
                    element: if fillbox { "fillbox" } else { "fillpoint" },
                    line: c.line,
                }
            }
            "drawpolygon" => {
                cx.check(c, &[], &["point"])?;
                let pts = c.children.iter().map(|p| cx.point(p, &[])).collect::<R<Vec<_>>>()?;
                if pts.len() < 3 {
                    return Err(cx.err(c, format!("a polygon needs at least 3 <point> vertices, found {}", pts.len())));
                }
                draw(Shape::Polygon { points: pts }, "drawpolygon")?
            }
            "setmkvoid" => {
                cx.check(c, &[], &[])?;
                Command::SetMkVoid
            }
            "drawcylinder" => {
                // A 2D case sees a cylinder end-on: its axis must run along y.
                cx.check(c, &["radius"], &["point"])?;
                let pts = c.children.iter().map(|p| cx.point(p, &[])).collect::<R<Vec<_>>>()?;
                if pts.len() != 2 {
                    return Err(cx.err(c, format!("a cylinder takes 2 <point> (the ends of its axis), found {}", pts.len())));
                }
                if pts[0] != pts[1] {
                    return Err(cx.err(
                        c,
                        format!(
                            "the axis from ({}, {}) to ({}, {}) in x-z does not run along y: a 2D (x-z) case can only draw a cylinder seen end-on, as a disk",
                            pts[0][0], pts[0][1], pts[1][0], pts[1][1]
                        ),
                    ));
                }
                draw(
                    Shape::Circle {
                        center: pts[0],
                        radius: cx.positive(c, "radius")?,
                    },
                    "drawcylinder",
                )?
            }
            "drawcircle" => {
                cx.check(c, &["radius"], &["point"])?;
                let center = cx.point(cx.req_child(c, "point")?, &[])?;
                let radius = cx.positive(c, "radius")?;
                draw(Shape::Circle { center, radius }, "drawcircle")?
            }
            _ => unreachable!("checked above"),
        });
    }
    if !commands.iter().any(|c| matches!(c, Command::Draw { .. } | Command::Fill { .. })) {
        return Err(cx.err(
            main,
            "no shape is drawn: expected at least one <drawbox>, <drawpolygon>, <drawcircle>, <drawcylinder>, <fillbox> or <fillpoint>"
                .into(),
        ));
    }

    // The boundary, fluid and solid groups of the geometry (gauges, initial
    // velocities and motion name them).
    let of = |pick: fn(&Command) -> Option<u32>| -> Vec<u32> { commands.iter().filter_map(pick).collect() };
    let bound_mks = of(|c| match c {
        Command::SetMkBound { mk } => Some(*mk),
        _ => None,
    });
    let fluid_mks = of(|c| match c {
        Command::SetMkFluid { mk } => Some(*mk),
        _ => None,
    });
    let solid_mks = of(|c| match c {
        Command::SetMkSolid { mk } => Some(*mk),
        _ => None,
    });

    // Materials and solids.
    // A fluid-only case needs no materials and no solids.
    let no_solid = solid_mks.is_empty();
    let empty = |name: &str| Element {
        name: name.into(),
        attrs: Vec::new(),
        children: Vec::new(),
        line: casedef.line,
        text: String::new(),
    };
    let (empty_mats, empty_solids) = (empty("materials"), empty("solids"));
    let mats_el = match cx.one_child(casedef, "materials")? {
        Some(e) => e,
        None if no_solid => &empty_mats,
        None => return Err(cx.err(casedef, "missing child element <materials>".into())),
    };
    cx.check(mats_el, &[], &["material"])?;
    let mut materials: Vec<Material> = Vec::new();
    for m in &mats_el.children {
        cx.check(
            m,
            &[
                "name",
                "E",
                "nu",
                "rho",
                "model",
                "thickness",
                "sigma_uts",
                "K_IC",
                "criterion",
                "sif_factor",
            ],
            &[],
        )?;
        let name = cx.req_str(m, "name")?.to_string();
        if materials.iter().any(|x| x.name == name) {
            return Err(cx.err(m, format!("material '{name}' defined twice")));
        }
        let plane = match cx.req_str(m, "model")? {
            s => PlaneModel::parse(s).ok_or_else(|| cx.err(m, format!("model = '{s}': expected plane_strain or plane_stress")))?,
        };
        let young = cx.positive(m, "E")?;
        let poisson = cx.req_f64(m, "nu")?;
        let (lo, hi) = plane.nu_range();
        if poisson <= lo || poisson >= hi {
            return Err(cx.err(m, format!("nu = {poisson} is out of range: {} needs -1 < nu < {hi}", plane.name())));
        }
        let density = cx.positive(m, "rho")?;
        let thickness = match cx.attr(m, "thickness") {
            None => 1.0,
            Some(_) => cx.positive(m, "thickness")?,
        };
        let failure = parse_failure(&cx, m)?;
        materials.push(Material {
            name,
            young,
            poisson,
            density,
            plane,
            thickness,
            failure,
        });
    }
    if materials.is_empty() && !no_solid {
        return Err(cx.err(mats_el, "no <material> defined".into()));
    }
    let solids_el = match cx.one_child(casedef, "solids")? {
        Some(e) => e,
        None if no_solid => &empty_solids,
        None => return Err(cx.err(casedef, "missing child element <solids>".into())),
    };
    cx.check(solids_el, &[], &["solid"])?;
    let mut solids = Vec::new();
    for s in &solids_el.children {
        cx.check(s, &["mk", "material"], &[])?;
        let mk = cx.u32_attr(s, "mk")?.ok_or_else(|| cx.err(s, "missing attribute 'mk'".into()))?;
        let mname = cx.req_str(s, "material")?;
        let material = materials.iter().position(|m| m.name == mname).ok_or_else(|| {
            cx.err(
                s,
                format!(
                    "material '{mname}' is not defined in <materials> (defined: {})",
                    materials.iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        if solids.iter().any(|x: &SolidDef| x.mk == mk) {
            return Err(cx.err(s, format!("mk {mk} given a material twice")));
        }
        solids.push(SolidDef { mk, material });
    }
    for c in &commands {
        if let Command::SetMkSolid { mk } = c {
            if !solids.iter().any(|s| s.mk == *mk) {
                let line = main
                    .children
                    .iter()
                    .find(|e| e.name == "setmksolid" && cx.attr(e, "mk").map(|v| v.trim().parse::<u32>().ok()) == Some(Some(*mk)))
                    .map(|e| e.line)
                    .unwrap_or(main.line);
                return Err(CaseError::at(
                    file,
                    line,
                    "setmksolid",
                    format!("mk {mk} has no <solid> entry giving its material"),
                ));
            }
        }
    }
    // A group is either solid or wall: boundary conditions, probes and
    // outputs name groups by mk alone.
    for e in main.children.iter().filter(|e| e.name == "setmkbound" || e.name == "setmkfluid") {
        let mk = cx.u32_attr(e, "mk")?.unwrap_or(0);
        let what = if e.name == "setmkbound" { "wall" } else { "fluid" };
        if solids.iter().any(|s| s.mk == mk) {
            return Err(cx.err(
                e,
                format!("mk {mk} is a solid group (it has a <solid> entry): {what} groups need mk numbers of their own"),
            ));
        }
    }

    // Cracks.
    let mut cracks = Vec::new();
    if let Some(cs) = cx.one_child(casedef, "cracks")? {
        cx.check(cs, &[], &["crack"])?;
        for c in &cs.children {
            cx.check(c, &["name", "method", "snap"], &["start", "tip"])?;
            let name = cx
                .attr(c, "name")
                .map(str::to_string)
                .unwrap_or_else(|| format!("crack{}", cracks.len() + 1));
            let method = match cx.req_str(c, "method")? {
                "RB" => CrackMethod::RemoveBonds,
                "RP" => CrackMethod::RemoveParticles,
                m => return Err(cx.err(c, format!("method = '{m}': expected RB (remove bonds) or RP (remove particles)"))),
            };
            let start = cx.point(cx.req_child(c, "start")?, &[])?;
            let tip = cx.point(cx.req_child(c, "tip")?, &[])?;
            if start == tip {
                return Err(cx.err(c, "crack start and tip coincide: a crack needs a length".into()));
            }
            let snap = cx.bool_attr(c, "snap", true)?;
            cracks.push(Crack {
                name,
                method,
                start,
                tip,
                snap,
                line: c.line,
            });
        }
    }

    // Boundary conditions.
    let mut boundaries = Vec::new();
    if let Some(bs) = cx.one_child(casedef, "boundaries")? {
        cx.check(bs, &[], &["traction", "force", "velocity", "fixed"])?;
        for b in &bs.children {
            let sel_attrs = ["name", "mk", "face"];
            let sel_children = ["region", "near", "profile"];
            let kind = match b.name.as_str() {
                "traction" | "force" => {
                    let mut a = sel_attrs.to_vec();
                    a.extend(["x", "y", "z"]);
                    cx.check(b, &a, &sel_children)?;
                    cx.opt_f64(b, "y")?;
                    let v = [cx.opt_f64(b, "x")?.unwrap_or(0.0), cx.opt_f64(b, "z")?.unwrap_or(0.0)];
                    if cx.attr(b, "x").is_none() && cx.attr(b, "z").is_none() {
                        return Err(cx.err(b, "missing value: give attribute 'x' and/or 'z'".into()));
                    }
                    if b.name == "traction" {
                        BcKind::Traction { traction: v }
                    } else {
                        BcKind::Force { force: v }
                    }
                }
                "velocity" => {
                    let mut a = sel_attrs.to_vec();
                    a.extend(["x", "y", "z"]);
                    cx.check(b, &a, &sel_children)?;
                    let v = [cx.opt_f64(b, "x")?, cx.opt_f64(b, "z")?];
                    if v[0].is_none() && v[1].is_none() {
                        return Err(cx.err(
                            b,
                            "missing value: give attribute 'x' and/or 'z' (a component left out is free)".into(),
                        ));
                    }
                    BcKind::Velocity { velocity: v }
                }
                "fixed" => {
                    let mut a = sel_attrs.to_vec();
                    a.push("components");
                    cx.check(b, &a, &["region", "near"])?;
                    let comp = cx.req_str(b, "components")?;
                    let c: String = comp.chars().filter(|c| !c.is_whitespace() && *c != ',').collect();
                    let components = match c.as_str() {
                        "x" => [true, false],
                        "z" => [false, true],
                        "xz" | "zx" => [true, true],
                        _ => return Err(cx.err(b, format!("components = '{comp}': expected x, z or xz"))),
                    };
                    BcKind::Fixed { components }
                }
                _ => unreachable!("checked above"),
            };
            let name = cx
                .attr(b, "name")
                .map(str::to_string)
                .unwrap_or_else(|| format!("{}{}", b.name, boundaries.len() + 1));
            let selection = parse_selection(&cx, b)?;
            let profile = match cx.one_child(b, "profile")? {
                None => Profile::Constant,
                Some(p) => parse_profile(&cx, p)?,
            };
            boundaries.push(BoundaryCondition {
                name,
                kind,
                selection,
                profile,
                line: b.line,
            });
        }
    }

    // Execution.
    let exe = cx.req_child(&root, "execution")?;
    cx.check(exe, &[], &["special", "parameters"])?;
    let mut relaxation = None;
    let mut probes = None;
    let mut gauges = None;
    let mut damping = crate::stages::sph::DampingZones::default();
    let mut paddles = Vec::new();
    let mut paddles_el = None;
    let mut normal_ops = Vec::new();
    let mut initialize_el = None;
    if let Some(sp) = cx.one_child(exe, "special")? {
        cx.check(sp, &[], &["relaxation", "probes", "gauges", "damping", "wavepaddles", "initialize"])?;
        if let Some(i) = cx.one_child(sp, "initialize")? {
            normal_ops = super::fluid::parse_initialize(&cx, i, &bound_mks)?;
            initialize_el = Some(i);
        }
        if let Some(w) = cx.one_child(sp, "wavepaddles")? {
            paddles = super::motion::parse_wavepaddles(&cx, w, gravity, &mut warnings)?;
            paddles_el = Some(w);
        }
        if let Some(d) = cx.one_child(sp, "damping")? {
            if !commands.iter().any(|c| matches!(c, Command::SetMkFluid { .. })) {
                return Err(cx.err(
                    d,
                    "<damping> slows the fluid, but the geometry draws no fluid (<setmkfluid>)".into(),
                ));
            }
            damping = super::fluid::parse_damping(&cx, d)?;
        }
        if let Some(g) = cx.one_child(sp, "gauges")? {
            if !commands.iter().any(|c| matches!(c, Command::SetMkFluid { .. })) {
                return Err(cx.err(
                    g,
                    "<gauges> measure the fluid, but the geometry draws no fluid (<setmkfluid>)".into(),
                ));
            }
            gauges = Some(super::fluid::parse_gauges(&cx, g, dp, fluid_constants.h(dp), &bound_mks)?);
        }
        if let Some(r) = cx.one_child(sp, "relaxation")? {
            cx.check(r, &["coefficient", "tolerance", "check_every", "stop"], &[])?;
            let coefficient = match cx.attr(r, "coefficient") {
                None | Some("adaptive") | Some("auto") => None,
                Some(_) => Some(cx.positive(r, "coefficient")?),
            };
            let tolerance = match cx.attr(r, "tolerance") {
                None => 1e-5,
                Some(_) => cx.positive(r, "tolerance")?,
            };
            let check_every = match cx.u32_attr(r, "check_every")? {
                None => 50,
                Some(0) => return Err(cx.err(r, "check_every must be at least 1".into())),
                Some(n) => n as usize,
            };
            relaxation = Some(Relaxation {
                coefficient,
                tolerance,
                check_every,
                stop: cx.bool_attr(r, "stop", true)?,
            });
        }
        if let Some(p) = cx.one_child(sp, "probes")? {
            cx.check(p, &["interval"], &["probe"])?;
            let interval = cx.opt_f64(p, "interval")?.unwrap_or(0.0);
            if interval < 0.0 {
                return Err(cx.err(p, "interval must be >= 0 (0 samples every step)".into()));
            }
            let mut points = Vec::new();
            for q in &p.children {
                let pos = cx.point(q, &["name"])?;
                let name = cx
                    .attr(q, "name")
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("p{}", points.len() + 1));
                if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                    return Err(cx.err(
                        q,
                        format!("probe name '{name}' must use letters, digits, '_' or '-' (it names a file)"),
                    ));
                }
                if points.iter().any(|x: &ProbePoint| x.name == name) {
                    return Err(cx.err(q, format!("probe name '{name}' used twice (each probe writes Probe_<name>.csv)")));
                }
                points.push(ProbePoint { name, pos });
            }
            if points.is_empty() {
                return Err(cx.err(p, "<probes> has no <probe>".into()));
            }
            probes = Some(Probes { interval, points });
        }
    }
    let params = cx.req_child(exe, "parameters")?;
    cx.check(params, &[], &["parameter", "simulationdomain"])?;
    let mut simulation_domain = match cx.one_child(params, "simulationdomain")? {
        None => None,
        Some(sd) => {
            if !commands.iter().any(|c| matches!(c, Command::SetMkFluid { .. })) {
                return Err(cx.err(
                    sd,
                    "<simulationdomain> bounds the fluid, but the geometry draws no fluid (<setmkfluid>)".into(),
                ));
            }
            Some(parse_simulation_domain(&cx, sd)?)
        }
    };
    let mut map: BTreeMap<&str, (&Element, &str)> = BTreeMap::new();
    // Periodic boundaries: (element, axis) of each XPeriodicInc*/ZPeriodicInc* key.
    let mut periodic_keys: Vec<(&Element, usize)> = Vec::new();
    let keys: Vec<&str> = ["TimeMax", "TimeOut", "DtSafety", "Dt"]
        .into_iter()
        .chain(super::fluid::SPH_KEYS)
        .collect();
    for p in params.children.iter().filter(|p| p.name == "parameter") {
        cx.check(p, &["key", "value", "auto"], &[])?;
        let key = cx.req_str(p, "key")?;
        if key.contains("Periodic") {
            periodic_keys.push(parse_periodic_key(&cx, p, key)?);
            continue;
        }
        if !keys.contains(&key) {
            return Err(cx.err(p, format!("unknown parameter key '{key}' (expected one of: {})", keys.join(", "))));
        }
        if cx.bool_attr(p, "auto", false)? && key != "DtMin" && key != "Dt" {
            return Err(cx.err(
                p,
                format!("parameter '{key}' has no automatic value (auto=\"true\" applies to Dt and DtMin)"),
            ));
        }
        let val = if cx.bool_attr(p, "auto", false)? {
            "auto"
        } else {
            cx.req_str(p, "value")?
        };
        if map.insert(key, (p, val)).is_some() {
            return Err(cx.err(p, format!("parameter '{key}' given twice")));
        }
    }
    let get = |key: &str| -> R<Option<f64>> {
        match map.get(key) {
            None => Ok(None),
            Some((el, v)) => {
                if *v == "auto" && key == "Dt" {
                    return Ok(None);
                }
                let x = cx.num(el, "value", v)?;
                if x <= 0.0 {
                    return Err(cx.err(el, format!("parameter {key} = {x} must be positive")));
                }
                Ok(Some(x))
            }
        }
    };
    // DualSPHysics' older way to give the domain: the particles' bounds,
    // the top raised by IncZ times the particles' height (the same as
    // <posmax z="default + IncZ*100%">); it does not combine with
    // <simulationdomain>, as in DualSPHysics.
    if let Some((el, v)) = map.get("IncZ").copied() {
        let inc = cx.num(el, "value", v)?;
        if inc < 0.0 {
            return Err(cx.err(
                el,
                format!("IncZ = {inc} must not be negative (a fraction of the particles' height)"),
            ));
        }
        if simulation_domain.is_some() {
            return Err(cx.err(
                el,
                "IncZ with <simulationdomain>: give the domain one way (DualSPHysics refuses the combination too)".into(),
            ));
        }
        simulation_domain = Some(SimulationDomain {
            line: el.line,
            min: [DomainBound::DEFAULT; 2],
            max: [
                DomainBound::DEFAULT,
                DomainBound::Default {
                    offset: 100.0 * inc,
                    percent: true,
                },
            ],
        });
    }
    let time_max = get("TimeMax")?.ok_or_else(|| cx.err(params, "missing <parameter key=\"TimeMax\">".into()))?;
    let time_out = get("TimeOut")?.ok_or_else(|| cx.err(params, "missing <parameter key=\"TimeOut\">".into()))?;
    let dt_safety = get("DtSafety")?.unwrap_or(0.8);
    if dt_safety > 1.0 {
        let (el, _) = map["DtSafety"];
        return Err(cx.err(
            el,
            format!("DtSafety = {dt_safety} must lie in (0, 1]: above 1 the explicit step is unstable (use key Dt to force a step)"),
        ));
    }
    let exec = ExecParams {
        time_max,
        time_out,
        dt_safety,
        dt_fixed: get("Dt")?,
    };
    // The fluid: present when the geometry draws fluid particles.
    let has_fluid = commands.iter().any(|c| matches!(c, Command::SetMkFluid { .. }));
    let sph_given: Vec<&Element> = super::fluid::SPH_KEYS.iter().filter_map(|k| map.get(k).map(|(e, _)| *e)).collect();
    let fluid = if has_fluid {
        // c0 = coefsound sqrt(|g| hswl) needs gravity (hswl is positive:
        // given so, or the height of the fluid).
        if fluid_constants.speedsound == super::fluid::Auto::Auto && gravity == [0.0, 0.0] {
            let c = constantsdef.and_then(|c| c.children.iter().find(|e| e.name == "speedsound" || e.name == "gravity"));
            return Err(cx.err(
                c.or(constantsdef).unwrap_or(casedef),
                "with no gravity the automatic speed of sound coefsound x sqrt(|g| hswl) is 0: give <speedsound value=\"...\"> in <constantsdef>".into(),
            ));
        }
        let lookup = |k: &str| -> Option<(&Element, String)> { map.get(k).filter(|(_, v)| *v != "auto").map(|(e, v)| (*e, v.to_string())) };
        let options = super::fluid::parse_sph_options(&cx, &lookup)?;
        // Options that change nothing here, said once.
        for (key, off, why) in [
            (
                "MdbcFastSingle",
                None,
                "mDBC is computed in the backend's precision (float64 on the CPU, float32 on the GPU)",
            ),
            ("SlipMode", None, "it applies to mDBC walls only (these are DBC: Boundary 1)"),
            ("MdbcThreshold", None, "it applies to mDBC walls only (these are DBC: Boundary 1)"),
            (
                "WrnPartsOut",
                Some("1"),
                "excluded particles are always reported (RunFluid.csv, Run.summary)",
            ),
        ] {
            if let Some((el, v)) = map.get(key) {
                if matches!(key, "SlipMode" | "MdbcThreshold") && options.mdbc.is_some() {
                    continue;
                }
                if off.is_none_or(|o| *v != o) {
                    warnings.push(cx.err(el, format!("{key} = {v} left out: {why}")).to_string());
                }
            }
        }
        if !options.step_algorithm_given {
            warnings.push(
                cx.err(
                    params,
                    "no <parameter key=\"StepAlgorithm\">: the fluid uses the symplectic step (2); DualSPHysics would use Verlet (1) here; give the key to choose".into(),
                )
                .to_string(),
            );
        }
        let mut motion = match cx.one_child(casedef, "motion")? {
            None => Vec::new(),
            // With an LPM solid too: the moving walls precede the solid's
            // dummies in the fluid (solver::coupling).
            Some(m) => super::motion::parse_motion(&cx, m, &bound_mks, &fluid_mks, &solid_mks)?,
        };
        super::motion::apply_paddles(&cx, &mut motion, &paddles)?;
        // Floating bodies: fluid-only cases, groups that no <motion> moves.
        let floatings = match cx.one_child(casedef, "floatings")? {
            None => Vec::new(),
            Some(fl) => {
                if !no_solid {
                    return Err(cx.err(
                        fl,
                        "<floatings> with an LPM solid: floating bodies are offered in fluid-only cases (the solid's particles are the fluid's moving boundary in a coupled case)".into(),
                    ));
                }
                let list = super::fluid::parse_floatings(&cx, fl, &bound_mks, &mut warnings)?;
                for b in &list {
                    if motion.iter().any(|o| o.mk == b.mk) {
                        let el = fl.children.iter().find(|c| c.line == b.line).unwrap_or(fl);
                        return Err(cx.err(
                            el,
                            format!(
                                "mkbound = {}: the group moves by <motion>; a group either floats or follows a motion",
                                b.mk
                            ),
                        ));
                    }
                }
                list
            }
        };
        if let Some((el, v)) = map.get("RigidAlgorithm") {
            if !floatings.is_empty() && cx.num(el, "value", v)? != 1.0 {
                return Err(cx.err(
                    el,
                    format!("RigidAlgorithm = {v}: the floating bodies move by the SPH forces (1); DEM (2) and Chrono (3) contacts are not offered"),
                ));
            }
        }
        let ft_pause = match map.get("FtPause") {
            Some((el, v)) => {
                let t = cx.num(el, "value", v)?;
                if !(t >= 0.0) {
                    return Err(cx.err(el, format!("FtPause = {t}: expected a time of at least 0 s")));
                }
                t
            }
            None => 0.0,
        };
        // mDBC normals: on fixed walls, moving walls and floating bodies
        // (they turn with them), and asked for by Boundary 2.
        match (options.mdbc.is_some(), normal_ops.is_empty()) {
            (true, true) => {
                let (el, _) = map["Boundary"];
                return Err(cx.err(
                    el,
                    "Boundary = 2 (mDBC) needs the walls' normals: give <execution><special><initialize> with a <boundnormal_plane>, <boundnormal_sphere> or <boundnormal_set> per wall group".into(),
                ));
            }
            (false, false) => warnings.push(
                cx.err(
                    initialize_el.expect("ops come from <initialize>"),
                    "the mDBC normals of <initialize> left out: the walls are DBC (give <parameter key=\"Boundary\" value=\"2\"> for mDBC)"
                        .into(),
                )
                .to_string(),
            ),
            _ => {}
        }
        let mut periodic = [false; 2];
        for &(el, axis) in &periodic_keys {
            if !no_solid {
                return Err(cx.err(
                    el,
                    format!(
                        "{}: periodic boundaries with an LPM solid are not offered: the solid's bonds and contacts do not wrap (periodic boundaries are for fluid-only cases)",
                        cx.attr(el, "key").unwrap_or_default()
                    ),
                ));
            }
            periodic[axis] = true;
        }
        Some(FluidSetup {
            floatings,
            ft_pause,
            normals: normal_ops,
            periodic,
            motion,
            constants: fluid_constants,
            options,
            gauges: gauges.clone(),
            initial_velocities: Vec::new(),
            simulation_domain,
            damping,
        })
    } else {
        if let Some(m) = cx.one_child(casedef, "motion")? {
            return Err(cx.err(
                m,
                "<motion> moves boundaries of a fluid, but the geometry draws no fluid (<setmkfluid>)".into(),
            ));
        }
        if let Some(w) = paddles_el {
            return Err(cx.err(
                w,
                "<wavepaddles> move boundaries of a fluid, but the geometry draws no fluid (<setmkfluid>)".into(),
            ));
        }
        if let Some(fl) = cx.one_child(casedef, "floatings")? {
            return Err(cx.err(
                fl,
                "<floatings> float in a fluid, but the geometry draws no fluid (<setmkfluid>)".into(),
            ));
        }
        if let Some(i) = initialize_el {
            return Err(cx.err(
                i,
                "<initialize> gives mDBC normals for the fluid's walls, but the geometry draws no fluid (<setmkfluid>)".into(),
            ));
        }
        if let Some(&(el, _)) = periodic_keys.first() {
            return Err(cx.err(
                el,
                format!(
                    "{}: periodic boundaries apply to the fluid, but the geometry draws no fluid (<setmkfluid>)",
                    cx.attr(el, "key").unwrap_or_default()
                ),
            ));
        }
        if let Some(e) = sph_given.first().copied().or(constants_el) {
            return Err(cx.err(
                e,
                "a fluid constant or SPH parameter is given but the geometry draws no fluid (<setmkfluid>)".into(),
            ));
        }
        None
    };

    let resolved = match cx.one_child(&root, "resolved")? {
        None => None,
        Some(r) => {
            cx.check(r, &["particles", "bonds", "dt_crit", "generator"], &[])?;
            Some(Resolved {
                particles: cx.u32_attr(r, "particles")?.unwrap_or(0) as usize,
                bonds: cx.u32_attr(r, "bonds")?.unwrap_or(0) as usize,
                dt_crit: cx.req_f64(r, "dt_crit")?,
            })
        }
    };

    let name = cx.attr(&root, "name").map(str::to_string).unwrap_or_else(|| {
        Path::new(file)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    let collision = match cx.one_child(casedef, "collisions")? {
        None => None,
        Some(c) => {
            cx.check(c, &["K"], &[])?;
            Some(Collision { k: cx.positive(c, "K")? })
        }
    };
    let mut initial_velocities = Vec::new();
    let mut fluid = fluid;
    if let Some(ini) = cx.one_child(casedef, "initials")? {
        cx.check(ini, &[], &["velocity"])?;
        for v in &ini.children {
            cx.check(v, &["mk", "mkfluid", "x", "y", "z"], &[])?;
            cx.opt_f64(v, "y")?;
            let velocity = [cx.opt_f64(v, "x")?.unwrap_or(0.0), cx.opt_f64(v, "z")?.unwrap_or(0.0)];
            match (cx.u32_attr(v, "mk")?, cx.u32_attr(v, "mkfluid")?) {
                (Some(mk), None) => {
                    if !solids.iter().any(|s| s.mk == mk) {
                        return Err(cx.err(v, format!("mk {mk} is not a <solid> of the case (a fluid takes mkfluid)")));
                    }
                    initial_velocities.push(InitialVelocity { mk, velocity });
                }
                (None, Some(mk)) => match fluid.as_mut() {
                    Some(f) if fluid_mks.contains(&mk) => f.initial_velocities.push(InitialVelocity { mk, velocity }),
                    _ => {
                        return Err(cx.err(
                            v,
                            format!("mkfluid {mk} is not a fluid group of the geometry (<setmkfluid mk=\"{mk}\">)"),
                        ))
                    }
                },
                _ => return Err(cx.err(v, "give either mk (a solid) or mkfluid (a fluid)".into())),
            }
        }
    }
    let vars = var_order.iter().map(|k| (k.clone(), vars[k].clone())).collect();
    let references = super::references::parse_validation(&cx, cx.one_child(&root, "validation")?, &cracks, &boundaries)?;
    if let Some(f) = &fluid {
        warnings.extend(f.gauges.iter().flat_map(|g| g.warnings.iter().cloned()));
    }
    let case = Case {
        warnings,
        fluid,
        references,
        collision,
        initial_velocities,
        file: file.to_string(),
        name,
        vars,
        dp,
        pointmin,
        pointmax,
        gravity,
        commands,
        materials,
        solids,
        cracks,
        boundaries,
        relaxation,
        probes,
        exec,
        resolved,
    };
    Ok((case, root))
}

/// Failure attributes of a `<material>`: `sigma_uts` enables fracture;
/// `criterion` is `sif` (needs `K_IC`; the default when `K_IC` is given) or
/// `rankine` (sigma_UTS alone); `sif_factor` defaults to paper Eq. 6.
fn parse_failure(cx: &Ctx, m: &Element) -> R<Option<Failure>> {
    let uts = match cx.attr(m, "sigma_uts") {
        None => None,
        Some(_) => Some(cx.positive(m, "sigma_uts")?),
    };
    let k_ic = match cx.attr(m, "K_IC") {
        None => None,
        Some(_) => Some(cx.positive(m, "K_IC")?),
    };
    let factor = match cx.attr(m, "sif_factor") {
        None => CrackMethod::RemoveBonds.sif_factor(),
        Some(_) => cx.positive(m, "sif_factor")?,
    };
    let criterion = cx.attr(m, "criterion").map(str::trim);
    let Some(sigma_uts) = uts else {
        if k_ic.is_some() || criterion.is_some() || cx.attr(m, "sif_factor").is_some() {
            return Err(cx.err(
                m,
                "fracture attributes without sigma_uts: give sigma_uts (Pa) to make the material breakable".into(),
            ));
        }
        return Ok(None);
    };
    let k_ic = match (criterion, k_ic) {
        (None, k) => k,
        (Some("sif"), Some(k)) => Some(k),
        (Some("sif"), None) => return Err(cx.err(m, "criterion = 'sif' needs K_IC (Pa m^0.5)".into())),
        (Some("rankine"), None) => None,
        (Some("rankine"), Some(_)) => {
            return Err(cx.err(
                m,
                "criterion = 'rankine' uses sigma_uts alone: remove K_IC or use criterion = 'sif'".into(),
            ))
        }
        (Some(c), _) => return Err(cx.err(m, format!("criterion = '{c}': expected sif or rankine"))),
    };
    Ok(Some(Failure {
        sigma_uts,
        k_ic,
        sif_factor: factor,
    }))
}

fn parse_selection(cx: &Ctx, b: &Element) -> R<Selection> {
    let mk = cx.u32_attr(b, "mk")?;
    let face = match cx.attr(b, "face") {
        None => None,
        Some(f) => Some(Face::parse(f).ok_or_else(|| cx.err(b, format!("face = '{f}': expected xmin, xmax, zmin or zmax")))?),
    };
    let region = match cx.one_child(b, "region")? {
        None => None,
        Some(r) => {
            cx.check(r, &[], &["pointmin", "pointmax"])?;
            let lo = cx.point(cx.req_child(r, "pointmin")?, &[])?;
            let hi = cx.point(cx.req_child(r, "pointmax")?, &[])?;
            if hi[0] < lo[0] || hi[1] < lo[1] {
                return Err(cx.err(r, "region pointmax must not be below pointmin".into()));
            }
            Some((lo, hi))
        }
    };
    let near = match cx.one_child(b, "near")? {
        None => None,
        Some(n) => Some(cx.point(n, &[])?),
    };
    Ok(Selection { mk, face, region, near })
}

fn parse_profile(cx: &Ctx, p: &Element) -> R<Profile> {
    let ty = cx.req_str(p, "type")?;
    let allowed: &[&str] = match ty {
        "constant" => &["type"],
        "step" => &["type", "start"],
        "ramp" => &["type", "start", "duration", "saturate"],
        "table" => &["type", "file"],
        t => return Err(cx.err(p, format!("type = '{t}': expected constant, step, ramp or table"))),
    };
    for (k, _) in &p.attrs {
        if !allowed.contains(&k.as_str()) && !DOC_ATTRS.contains(&k.as_str()) {
            return Err(cx.err(
                p,
                format!(
                    "attribute '{k}' does not apply to a {ty} profile (it takes: {})",
                    allowed.join(", ")
                ),
            ));
        }
    }
    cx.check(p, allowed, &["point"])?;
    if ty == "table" && cx.attr(p, "file").is_some() && !p.children.is_empty() {
        return Err(cx.err(p, "a table profile takes either file= or <point> children, not both".into()));
    }
    let start = cx.opt_f64(p, "start")?.unwrap_or(0.0);
    let prof = match ty {
        "constant" => Profile::Constant,
        "step" => Profile::Step { start },
        "ramp" => Profile::Ramp {
            start,
            duration: cx.positive(p, "duration")?,
            saturate: cx.bool_attr(p, "saturate", true)?,
        },
        "table" => {
            let mut points = Vec::new();
            if let Some(f) = cx.attr(p, "file") {
                let path = cx.dir.join(f);
                let shown = path.display().to_string();
                let text = std::fs::read_to_string(&path).map_err(|e| cx.err(p, format!("cannot read profile file '{shown}': {e}")))?;
                for (i, line) in text.lines().enumerate() {
                    let l = line.trim();
                    if l.is_empty() || l.starts_with('#') || (i == 0 && l.chars().next().is_some_and(|c| c.is_alphabetic())) {
                        continue;
                    }
                    let cols: Vec<&str> = l.split([',', ';', ' ', '\t']).filter(|s| !s.is_empty()).collect();
                    let parse = |s: &str| s.parse::<f64>().ok().filter(|x| x.is_finite());
                    match (cols.first().and_then(|s| parse(s)), cols.get(1).and_then(|s| parse(s))) {
                        (Some(t), Some(v)) if cols.len() == 2 => points.push((t, v)),
                        _ => {
                            return Err(CaseError::at(
                                &shown,
                                i + 1,
                                "",
                                format!("expected two numbers 'time,factor', found '{l}'"),
                            ))
                        }
                    }
                }
            } else {
                for q in &p.children {
                    cx.check(q, &["t", "v"], &[])?;
                    points.push((cx.req_f64(q, "t")?, cx.req_f64(q, "v")?));
                }
            }
            if points.is_empty() {
                return Err(cx.err(p, "a table profile needs <point t v/> children or a file".into()));
            }
            if points.windows(2).any(|w| w[1].0 <= w[0].0) {
                return Err(cx.err(p, "table profile times must increase strictly".into()));
            }
            Profile::Table { points }
        }
        t => return Err(cx.err(p, format!("type = '{t}': expected constant, step, ramp or table"))),
    };
    if !matches!(prof, Profile::Table { .. }) && !p.children.is_empty() {
        return Err(CaseError::at(
            cx.file,
            p.children[0].line,
            &p.children[0].name,
            "only a table profile takes <point> children".into(),
        ));
    }
    Ok(prof)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = include_str!("../../xml_cases/uniaxial_tension/Uniaxial_Def.xml");

    #[test]
    fn vars_are_substituted_and_overridden() {
        let c = parse_case(
            BASE,
            "u.xml",
            Path::new("."),
            &[("dp".into(), "5e-3".into()), ("model".into(), "plane_stress".into())],
        )
        .unwrap();
        assert_eq!(c.dp, 5e-3);
        assert_eq!(c.materials[0].plane, PlaneModel::PlaneStress);
        assert!(c.vars.iter().any(|(k, v)| k == "dp" && v == "5e-3"));
    }

    #[test]
    fn table_profile_from_file() {
        let dir = std::env::temp_dir().join(format!("lpmsph_profile_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("p.csv"), "time,factor\n0,0\n1e-3,1\n2e-3,0.5\n").unwrap();
        let text = BASE.replace(
            r#"<traction name="right" mk="1" face="xmax" x="1e5" units_comment="Pa" />"#,
            r#"<traction name="right" mk="1" face="xmax" x="1e5"><profile type="table" file="p.csv"/></traction>"#,
        );
        let c = parse_case(&text, "u.xml", &dir, &[]).unwrap();
        let p = &c.boundaries[1].profile;
        assert_eq!((p.factor(5e-4), p.factor(1.5e-3), p.factor(1.0)), (0.5, 0.75, 0.5));
        std::fs::write(dir.join("p.csv"), "0,0\n1e-3,x\n").unwrap();
        let e = parse_case(&text, "u.xml", &dir, &[]).unwrap_err();
        assert!(e.to_string().contains("p.csv:2"), "{e}");
    }

    #[test]
    fn profile_attributes_must_fit_the_type() {
        let text = BASE.replace(
            r#"<traction name="right" mk="1" face="xmax" x="1e5" units_comment="Pa" />"#,
            r#"<traction name="right" mk="1" face="xmax" x="1e5"><profile type="step" duration="1"/></traction>"#,
        );
        let e = parse_case(&text, "u.xml", Path::new("."), &[]).unwrap_err();
        assert!(e.to_string().contains("does not apply to a step profile"), "{e}");
    }

    #[test]
    fn damping_zones_take_dualsphysics_defaults_and_switches() {
        const FLUME: &str = include_str!("../../xml_cases/wavemaker/WavemakerDamping_Def.xml");
        let damping = |text: &str| parse_case(text, "w.xml", Path::new("."), &[]).unwrap().fluid.unwrap().damping;
        let d = damping(FLUME);
        assert_eq!(d.zones().len(), 1);
        let z = d.zones()[0];
        assert_eq!(
            (z.origin, z.normal, z.dist, z.over, z.redumax, z.factor),
            ([2.6, 0.0], [1.0, 0.0], 4.0 - 2.6, 1.0, 40.0, [1.0, 1.0])
        );
        // DualSPHysics' defaults: overlimit 0, redumax 10, factors 1.
        let bare = FLUME
            .replace(
                r#"<overlimit value="1" comment="the largest reduction goes on 1 m past limitmax" />"#,
                "",
            )
            .replace(
                r##"<redumax value="#redumax" comment="largest reduction rate, 1/s (DualSPHysics' default 10)" />"##,
                "",
            )
            .replace(r#"<factorxyz x="1" y="1" z="1" />"#, r#"<factorxyz z="0.5" />"#);
        let z = damping(&bare).zones()[0];
        assert_eq!((z.over, z.redumax, z.factor), (0.0, 10.0, [1.0, 0.5]));
        // active="false" on the list or on the zone: no zone.
        assert!(damping(&FLUME.replace("<damping>", r#"<damping active="false">"#)).is_empty());
        assert!(damping(&FLUME.replace("<dampingzone comment", r#"<dampingzone active="false" comment"#)).is_empty());
    }

    /// `<mvrotfile>` reads time and angle rows (degrees here) and turns in
    /// the sense of `<mvrot>` about the same axis: a file from 0 to 90
    /// degrees over 1 s gives, at 0.5 s, the pose of `<mvrot>` at
    /// 90 degrees/s; `<mvrectfile>` reads the columns it is told to.
    #[test]
    fn movements_from_files_read_their_columns_and_turn_as_mvrot() {
        const FLAP: &str = include_str!("../../xml_cases/wavemaker/Flap_Def.xml");
        let dir = std::env::temp_dir().join(format!("lpmsph_motion_files_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("ang.csv"), "# time, angle\n0, 0\n1, 90\n").unwrap();
        std::fs::write(dir.join("pos.txt"), "t dummy z x\n0 9 0 0.5\n2 9 0.2 0.3\n").unwrap();
        let old = &FLAP[FLAP.find("<mvrotsinu").unwrap()..FLAP.find("</mvrotsinu>").unwrap() + "</mvrotsinu>".len()];
        let axis = r#"<axisp1 x="0" y="-1" z="0" /><axisp2 x="0" y="1" z="0" />"#;
        let pose = |movement: &str, t: f64| {
            let c = parse_case(&FLAP.replace(old, movement), "f.xml", &dir, &[]).unwrap();
            c.fluid.unwrap().motion[0].pose_at(t).point([0.1, 0.3])
        };
        let from_file = pose(
            &format!(r#"<mvrotfile id="1" duration="100" anglesunits="degrees"><file name="ang.csv" />{axis}</mvrotfile>"#),
            0.5,
        );
        let analytic = pose(
            &format!(r#"<mvrot id="1" duration="100" anglesunits="degrees"><vel ang="90" />{axis}</mvrot>"#),
            0.5,
        );
        for k in 0..2 {
            assert!((from_file.0[k] - analytic.0[k]).abs() < 1e-12, "{from_file:?} against {analytic:?}");
            assert!((from_file.1[k] - analytic.1[k]).abs() < 1e-12, "{from_file:?} against {analytic:?}");
        }
        let rect = pose(
            r#"<mvrectfile id="1" duration="100"><file name="pos.txt" fields="4" fieldtime="0" fieldx="3" fieldz="2" /></mvrectfile>"#,
            1.0,
        );
        let want = ([0.1 - 0.1, 0.3 + 0.1], [-0.1, 0.1]);
        assert!(
            (rect.0[0] - want.0[0]).abs() < 1e-12 && (rect.0[1] - want.0[1]).abs() < 1e-12,
            "{rect:?}"
        );
        assert!(
            (rect.1[0] - want.1[0]).abs() < 1e-12 && (rect.1[1] - want.1[1]).abs() < 1e-12,
            "{rect:?}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// DualSPHysics 5 parameters that a file carries: Boundary 1 (DBC),
    /// SlipMode (mDBC only: a warning), MinFluidStop (PartsOutMax = 1 -
    /// MinFluidStop), WrnPartsOut, PosDouble, and IncZ, which gives the
    /// domain as `<posmax z="default + IncZ*100%">` does; the periodic keys
    /// XPeriodicIncY/Z and ZPeriodicIncX/Y with zero increments make x or z
    /// periodic; mDBC, other increments, Y or unknown periodic keys, IncZ
    /// with `<simulationdomain>` and MinFluidStop with PartsOutMax are
    /// refused.
    #[test]
    fn dualsphysics_5_parameters_are_read() {
        const DS: &str = include_str!("../../xml_cases/dam_break/DamBreakDS_Def.xml");
        let sd_start = DS.find("<simulationdomain comment").unwrap();
        let sd_end = DS.find("</simulationdomain>").unwrap() + "</simulationdomain>".len();
        let with = |keys: &str, keep_domain: bool| {
            let mut t = DS.to_string();
            if !keep_domain {
                t.replace_range(sd_start..sd_end, "");
            }
            t.replacen("<parameter key=\"TimeMax\"", &format!("{keys}<parameter key=\"TimeMax\""), 1)
        };
        let keys = r#"<parameter key="Boundary" value="1" /><parameter key="SlipMode" value="1" /><parameter key="MinFluidStop" value="0.02" /><parameter key="WrnPartsOut" value="1" /><parameter key="PosDouble" value="0" /><parameter key="IncZ" value="0.5" />"#;
        let c = parse_case(&with(keys, false), "ds.xml", Path::new("."), &[]).unwrap();
        let f = c.fluid.as_ref().unwrap();
        assert_eq!(f.periodic, [false; 2], "not periodic without the keys");
        for (keys, want) in [
            (
                r#"<parameter key="XPeriodicIncY" value="0" /><parameter key="XPeriodicIncZ" value="0" />"#,
                [true, false],
            ),
            (r#"<parameter key="ZPeriodicIncX" value="0" />"#, [false, true]),
            (
                r#"<parameter key="XPeriodicIncZ" value="0" /><parameter key="ZPeriodicIncY" value="0" />"#,
                [true, true],
            ),
        ] {
            let p = parse_case(&with(keys, true), "ds.xml", Path::new("."), &[]).unwrap();
            assert_eq!(p.fluid.unwrap().periodic, want, "{keys}");
        }
        assert!((f.options.parts_out_max - 0.98).abs() < 1e-15, "{}", f.options.parts_out_max);
        let with_sd = parse_case(&with("", true), "ds.xml", Path::new("."), &[]).unwrap();
        let (a, b) = (f.simulation_domain.unwrap(), with_sd.fluid.unwrap().simulation_domain.unwrap());
        assert_eq!((a.min, a.max), (b.min, b.max), "IncZ 0.5 is <posmax z=\"default + 50%\">");
        assert!(
            c.warnings
                .iter()
                .any(|w| w.contains("SlipMode = 1 left out: it applies to mDBC walls only (these are DBC")),
            "{:?}",
            c.warnings
        );
        assert!(!c.warnings.iter().any(|w| w.contains("WrnPartsOut")), "{:?}", c.warnings);
        for (keys, keep, says) in [
            (
                r#"<parameter key="Boundary" value="2" />"#,
                true,
                "Boundary = 2 (mDBC) needs the walls' normals",
            ),
            (
                r#"<parameter key="XPeriodicIncZ" value="0.1" />"#,
                true,
                "XPeriodicIncZ = 0.1: only a zero increment is offered",
            ),
            (
                r#"<parameter key="YPeriodicIncX" value="0" />"#,
                true,
                "YPeriodicIncX: periodic in y cannot be used in 2D",
            ),
            (
                r#"<parameter key="XYPeriodic" value="1" />"#,
                true,
                "unknown periodic key 'XYPeriodic'",
            ),
            (
                r#"<parameter key="ZPeriodicIncX" value="zero" />"#,
                true,
                "attribute 'value' = 'zero' is not a number",
            ),
            (r#"<parameter key="IncZ" value="0.5" />"#, true, "IncZ with <simulationdomain>"),
            (r#"<parameter key="IncZ" value="-1" />"#, false, "IncZ = -1 must not be negative"),
            (
                r#"<parameter key="MinFluidStop" value="0.1" /><parameter key="PartsOutMax" value="0.9" />"#,
                true,
                "MinFluidStop and PartsOutMax both given",
            ),
            (
                r#"<parameter key="MinFluidStop" value="2" />"#,
                true,
                "MinFluidStop = 2 must lie in [0, 1]",
            ),
            (
                r#"<parameter key="SlipMode" value="7" />"#,
                true,
                "SlipMode = '7': expected 1 (vel0), 2 (noslip), 3 (freeslip)",
            ),
        ] {
            let e = parse_case(&with(keys, keep), "ds.xml", Path::new("."), &[])
                .unwrap_err()
                .to_string();
            assert!(e.contains(says) && e.starts_with("ds.xml:"), "{keys}: {e}");
        }
    }
}

/// The box of a `<drawbox>` or `<fillbox>`: `<point>` and `<size>` (x and z
/// positive) as (min, max).
fn box_of(cx: &Ctx, c: &Element) -> R<([f64; 2], [f64; 2])> {
    let p = cx.point(cx.req_child(c, "point")?, &[])?;
    let s_el = cx.req_child(c, "size")?;
    let s = cx.point(s_el, &[])?;
    if s[0] <= 0.0 || s[1] <= 0.0 {
        return Err(cx.err(s_el, format!("box size ({}, {}) must be positive in x and z", s[0], s[1])));
    }
    Ok((p, [p[0] + s[0], p[1] + s[1]]))
}

/// GenCase's transformations of the shapes that follow: `<move x z>`,
/// `<rotate ang x y z>` and `<rotateline ang>` (about an axis along y: the
/// only rotation that keeps a 2D case in its plane), `<scale x z>`,
/// `<matrixreset>`, `<matrixsave>` and `<matrixload>`. Each new operation
/// acts first on the shapes, before those already in the matrix (GenCase
/// appends it on the right). Returns the new matrix, or `None` when `c` is
/// not a transformation.
fn transform_op(cx: &Ctx, c: &Element, m: &Transform2, saved: &mut Vec<Transform2>) -> R<Option<Transform2>> {
    // (req_f64 refuses what is not a finite number.)
    // A turn by `ang` degrees about the axis `d` through the point `at`
    // (x, z). Positive: from +x towards +z about +y, counter-clockwise with
    // x to the right and z up (GenCase's sense: a right-handed turn by -ang
    // about the axis); about -y, the other way. No turn (a multiple of 360
    // degrees) is allowed about any axis: DesignSPHysics writes ang="0"
    // about z for every unrotated object.
    let turn = |ang: f64, d: [f64; 3], at: [f64; 2], what: &str| -> R<Transform2> {
        if ang.rem_euclid(360.0) == 0.0 {
            return Ok(Transform2::IDENTITY);
        }
        if d[0] != 0.0 || d[2] != 0.0 || d[1] == 0.0 {
            return Err(cx.err(
                c,
                format!(
                    "{what} ({}, {}, {}) is not along y: a 2D (x-z) case can only rotate about an axis along y",
                    d[0], d[1], d[2]
                ),
            ));
        }
        Ok(Transform2::rotation_about(d[1].signum() * ang, at))
    };
    let op = match c.name.as_str() {
        "move" => {
            cx.check(c, &["x", "y", "z"], &[])?;
            cx.opt_f64(c, "y")?;
            Transform2::translation([cx.req_f64(c, "x")?, cx.req_f64(c, "z")?])
        }
        "scale" => {
            cx.check(c, &["x", "y", "z"], &[])?;
            cx.opt_f64(c, "y")?;
            let s = [cx.req_f64(c, "x")?, cx.req_f64(c, "z")?];
            if s[0] == 0.0 || s[1] == 0.0 {
                return Err(cx.err(
                    c,
                    format!(
                        "scale ({}, {}) in x-z would flatten the shapes: expected non-zero factors",
                        s[0], s[1]
                    ),
                ));
            }
            Transform2::scaling(s)
        }
        "rotate" => {
            cx.check(c, &["ang", "x", "y", "z"], &[])?;
            let axis = [cx.req_f64(c, "x")?, cx.req_f64(c, "y")?, cx.req_f64(c, "z")?];
            turn(cx.req_f64(c, "ang")?, axis, [0.0, 0.0], "the axis")?
        }
        "rotateline" => {
            cx.check(c, &["ang"], &["point"])?;
            if c.children.len() != 2 {
                return Err(cx.err(c, format!("expected 2 <point> (the ends of the axis), found {}", c.children.len())));
            }
            let mut p = [[0.0; 3]; 2];
            for (k, e) in c.children.iter().enumerate() {
                let xz = cx.point(e, &[])?;
                p[k] = [xz[0], cx.opt_f64(e, "y")?.unwrap_or(0.0), xz[1]];
            }
            let d = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
            turn(
                cx.req_f64(c, "ang")?,
                d,
                [p[0][0], p[0][2]],
                "the axis from the first <point> to the second",
            )?
        }
        "matrixreset" => {
            cx.check(c, &[], &[])?;
            return Ok(Some(Transform2::IDENTITY));
        }
        "matrixsave" => {
            cx.check(c, &[], &[])?;
            saved.push(*m);
            return Ok(Some(*m));
        }
        "matrixload" => {
            cx.check(c, &[], &[])?;
            return match saved.pop() {
                Some(s) => Ok(Some(s)),
                None => Err(cx.err(c, "no <matrixsave> before it: there is no saved matrix to load".into())),
            };
        }
        _ => return Ok(None),
    };
    Ok(Some(m.then_apply(&op)))
}

/// A DualSPHysics periodic key (`<parameter key="XPeriodicIncZ"
/// value="0"/>`): the axis it makes periodic (0 x, 1 z). The increments
/// (the shift of the other coordinate on crossing) must be zero; Y keys
/// are refused in 2D, as DualSPHysics refuses them, and any other key
/// with "Periodic" in it is unknown.
fn parse_periodic_key<'e>(cx: &Ctx, p: &'e Element, key: &str) -> R<(&'e Element, usize)> {
    let axis = match key {
        "XPeriodicIncY" | "XPeriodicIncZ" => 0,
        "ZPeriodicIncX" | "ZPeriodicIncY" => 1,
        "YPeriodicIncX" | "YPeriodicIncZ" => {
            return Err(cx.err(
                p,
                format!("{key}: periodic in y cannot be used in 2D (the cases lie in the x-z plane; DualSPHysics refuses it too): use XPeriodicIncZ or ZPeriodicIncX"),
            ))
        }
        _ => {
            return Err(cx.err(
                p,
                format!("unknown periodic key '{key}' (expected XPeriodicIncY, XPeriodicIncZ, ZPeriodicIncX or ZPeriodicIncY)"),
            ))
        }
    };
    let v = cx.req_str(p, "value")?;
    let inc = cx.num(p, "value", v)?;
    if inc != 0.0 {
        return Err(cx.err(
            p,
            format!("{key} = {inc}: only a zero increment is offered (a straight period; the shifted, inclined periodicity is not)"),
        ));
    }
    Ok((p, axis))
}

/// `<simulationdomain>` (DualSPHysics): `<posmin>` and `<posmax>` with `x`,
/// `z` (`y` read, ignored) each `default`, `default + D`, `default - D`,
/// `default + P%` or a number; a missing element or attribute is `default`.
fn parse_simulation_domain(cx: &Ctx, sd: &Element) -> R<SimulationDomain> {
    cx.check(sd, &[], &["posmin", "posmax"])?;
    let bound = |e: &Element, k: &str| -> R<DomainBound> {
        let Some(v) = cx.attr(e, k) else {
            return Ok(DomainBound::DEFAULT);
        };
        let t: String = v.chars().filter(|c| !c.is_whitespace()).collect();
        let bad = || {
            cx.err(
                e,
                format!("{k} = '{v}': expected default, default + D, default - D, default + P% or a number (m)"),
            )
        };
        let Some(rest) = t.strip_prefix("default") else {
            return cx.num(e, k, &t).map(DomainBound::Value);
        };
        if rest.is_empty() {
            return Ok(DomainBound::DEFAULT);
        }
        let (sign, num) = match rest.split_at(1) {
            ("+", n) => (1.0, n),
            ("-", n) => (-1.0, n),
            _ => return Err(bad()),
        };
        let (num, percent) = match num.strip_suffix('%') {
            Some(n) => (n, true),
            None => (num, false),
        };
        let x: f64 = num.parse().map_err(|_| bad())?;
        if !x.is_finite() || x < 0.0 {
            return Err(bad());
        }
        Ok(DomainBound::Default { offset: sign * x, percent })
    };
    let mut d = SimulationDomain {
        line: sd.line,
        min: [DomainBound::DEFAULT; 2],
        max: [DomainBound::DEFAULT; 2],
    };
    for (name, up) in [("posmin", false), ("posmax", true)] {
        if let Some(e) = cx.one_child(sd, name)? {
            cx.check(e, &["x", "y", "z"], &[])?;
            if cx.attr(e, "y").is_some() {
                bound(e, "y")?;
            }
            let b = [bound(e, "x")?, bound(e, "z")?];
            if up {
                d.max = b;
            } else {
                d.min = b;
            }
        }
    }
    Ok(d)
}

/// `<layers vdp="0,1,2">`: offsets in layers (dp), outwards positive.
fn layer_offsets(cx: &Ctx, l: &Element) -> R<Vec<f64>> {
    cx.check(l, &["vdp"], &[])?;
    let text = cx.req_str(l, "vdp")?;
    let mut v = Vec::new();
    for w in text.split(',').map(str::trim) {
        if w.ends_with('*') {
            return Err(cx.err(
                l,
                format!("vdp entry '{w}': '*' marks a layer for <shapeout>, which this version does not have"),
            ));
        }
        v.push(cx.num(l, "vdp", w)?);
    }
    Ok(v)
}

/// `<boxfill>`: `solid` (None: the whole box) or faces joined by `|`
/// (bottom, top, left, right, front, back, all), less any named after `^`
/// (`all^top`: the open tank). The y faces `front` and `back`, which 2D
/// DualSPHysics cases often name out of 3D habit, add nothing to a 2D
/// case: its boxes are drawn by their x-z edges.
fn box_faces(cx: &Ctx, b: &Element) -> R<Option<BoxFaces>> {
    cx.check(b, &[], &[])?;
    let expected = "expected solid, or faces joined by | (bottom, top, left, right, front, back, all), less faces after ^";
    let mut parts = b.text.split('^');
    let words: Vec<&str> = parts.next().unwrap_or("").split('|').map(str::trim).collect();
    let removed: Vec<&str> = parts.flat_map(|p| p.split('|')).map(str::trim).collect();
    if words == [""] {
        return Err(cx.err(b, format!("empty: {expected}")));
    }
    if words == ["solid"] && removed.is_empty() {
        return Ok(None);
    }
    let mut f = BoxFaces::default();
    let (mut front, mut back) = (false, false);
    for (k, w) in words.iter().chain(&removed).enumerate() {
        let on = k < words.len();
        match *w {
            "bottom" => f.bottom = on,
            "top" => f.top = on,
            "left" => f.left = on,
            "right" => f.right = on,
            "front" => front = on,
            "back" => back = on,
            "all" if on => {
                f = BoxFaces {
                    bottom: true,
                    top: true,
                    left: true,
                    right: true,
                };
                (front, back) = (true, true);
            }
            "solid" => return Err(cx.err(b, "'solid' (the whole box) cannot be joined with faces".into())),
            _ => return Err(cx.err(b, format!("'{w}': {expected}"))),
        }
    }
    if f == BoxFaces::default() {
        let why = if front || back {
            " (front and back, the y faces, add nothing to a 2D case)"
        } else {
            ""
        };
        return Err(cx.err(b, format!("'{}' leaves no face to draw in the x-z plane{why}", b.text)));
    }
    Ok(Some(f))
}

/// `<modefill>`: the kinds of site a fill goes through, joined by `|`.
fn fill_modes(cx: &Ctx, m: &Element) -> R<FillModes> {
    cx.check(m, &[], &[])?;
    let mut f = FillModes::default();
    for w in m.text.split('|').map(str::trim) {
        match w {
            "void" => f.void = true,
            "fluid" => f.fluid = true,
            "bound" => f.bound = true,
            _ => return Err(cx.err(m, format!("'{w}': expected void, fluid or bound, or several joined by |"))),
        }
    }
    Ok(f)
}
