//! Bad input: every kind of broken case or case directory must give a non-zero
//! exit, exactly one line on stderr (no panic) that names the file, the line
//! and/or the element and says what was expected, and no output that looks
//! complete (gencase: no `case.xml`; solver: no `Run.summary`).

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::Output;

/// The good case every bad case is made from.
const GOOD: &str = include_str!("../xml_cases/uniaxial_tension/Uniaxial_Def.xml");

/// The good case with `from` replaced (once) by `to`; `from` must be there.
fn edit(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "the good case has no '{from}'");
    GOOD.replacen(from, to, 1)
}

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let i = text.find(needle).unwrap_or_else(|| panic!("'{needle}' not in the case text"));
    text[..i].matches('\n').count() + 1
}

/// Checks the common contract of a failed run and returns its one stderr line.
fn one_line_error(out: &Output, prog: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        matches!(out.status.code(), Some(c) if c != 0),
        "{prog}: expected a non-zero exit code, got {:?} (stderr: {err:?})",
        out.status
    );
    assert!(!err.contains("panicked"), "{prog} panicked: {err:?}");
    assert!(
        err.ends_with('\n') && err.matches('\n').count() == 1,
        "{prog}: expected exactly one line on stderr, got {err:?}"
    );
    let line = err.trim_end().to_string();
    let prefix = format!("{prog}: error: ");
    assert!(line.starts_with(&prefix), "{prog}: expected '{prefix}...', got {line:?}");
    println!("{line}");
    line
}

/// Asserts that `line` contains every one of `words`.
fn assert_says(line: &str, words: &[&str]) {
    for w in words {
        assert!(line.contains(w), "expected {w:?} in the message {line:?}");
    }
}

/// Writes `text` as `<scratch>/<file>` and runs gencase on it into `<scratch>/out`.
/// Returns the input path, the output directory and the error line, after
/// checking that the run failed cleanly and left no output behind.
fn gencase_fails(test: &str, file: &str, text: &str, vars: &[(&str, &str)]) -> (PathBuf, PathBuf, String) {
    let d = scratch(&format!("bad_input/{test}"));
    let input = d.join(file);
    std::fs::write(&input, text).unwrap();
    let out = d.join("out");
    let line = one_line_error(&gencase(input.to_str().unwrap(), &out, vars), "gencase");
    assert!(
        !out.join("case.xml").exists(),
        "gencase left {} behind",
        out.join("case.xml").display()
    );
    // Validation comes before any output is written.
    assert!(!out.join("particles.lpm").exists(), "gencase wrote particles.lpm for a bad case");
    (input, out, line)
}

/// `path:LINE:` as the error names a position in the case file.
fn at(input: &Path, line: usize) -> String {
    format!("{}:{line}:", input.display())
}

/// A good gencase directory to break; returns it and its particle file bytes.
fn good_casedir(test: &str) -> (PathBuf, Vec<u8>) {
    let d = scratch(&format!("bad_input/{test}"));
    let input = d.join("good.xml");
    std::fs::write(&input, GOOD).unwrap();
    let dir = d.join("out");
    let g = gencase(input.to_str().unwrap(), &dir, &[]);
    assert!(
        g.status.success(),
        "gencase failed on the good case: {}",
        String::from_utf8_lossy(&g.stderr)
    );
    let bytes = std::fs::read(dir.join("particles.lpm")).unwrap();
    assert_eq!(&bytes[..8], b"LPMSPHPF");
    (dir, bytes)
}

/// Runs the solver on `dir`, expects a clean failure and no `Run.summary`.
fn solver_fails(dir: &Path) -> String {
    let line = one_line_error(&solver(dir, &["--threads", "1"]), "lpmsph-solver");
    assert!(
        !dir.join("Run.summary").exists(),
        "the solver left a Run.summary behind in {}",
        dir.display()
    );
    line
}

#[test]
fn malformed_xml() {
    // Mismatched end tag: </drawbox> removed, so </mainlist> closes <drawbox>.
    let text = edit("</drawbox>", "");
    let (input, _, line) = gencase_fails("malformed_xml/mismatched", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "</mainlist>")), "malformed XML", "expected `</drawbox>`"],
    );

    // Unclosed tag: the file ends inside <drawbox>.
    let cut = GOOD.find("<size").unwrap();
    let text = GOOD[..cut].to_string();
    let (input, _, line) = gencase_fails("malformed_xml/unclosed", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<drawbox>")), "<drawbox>", "never closed"]);

    // Unterminated attribute value.
    let text = edit("E=\"1e9\"", "E=\"1e9");
    let (input, _, line) = gencase_fails("malformed_xml/quote", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<material ")), "malformed XML", "not closed"]);

    // A stray end tag after the root.
    let text = format!("{GOOD}</case>\n");
    let (input, _, line) = gencase_fails("malformed_xml/stray_end", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, GOOD.lines().count() + 1), "malformed XML", "</case>"]);

    // Text where only elements are expected.
    let text = edit("<solids>", "<solids>hello");
    let (input, _, line) = gencase_fails("malformed_xml/text", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<solids>")),
            "<solids>",
            "unexpected text 'hello'",
            "attributes",
        ],
    );

    // An empty file.
    let (input, _, line) = gencase_fails("malformed_xml/empty", "bad.xml", "", &[]);
    assert_says(&line, &[&at(&input, 1), "no root element", "expected <case>"]);
}

#[test]
fn unknown_element() {
    let text = edit("<drawbox>", "<drawbxo>").replacen("</drawbox>", "</drawbxo>", 1);
    let (input, _, line) = gencase_fails("unknown_element/command", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<drawbxo>")),
            "<drawbxo>",
            "unknown element inside <mainlist>",
            "expected one of",
            "<drawbox>",
        ],
    );

    let text = edit("<material ", "<materail ");
    let (input, _, line) = gencase_fails("unknown_element/material", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<materail ")),
            "<materail>",
            "unknown element inside <materials>",
            "<material>",
        ],
    );
}

#[test]
fn unknown_attribute() {
    let text = edit("E=\"1e9\"", "Young=\"1e9\"");
    let (input, _, line) = gencase_fails("unknown_attribute", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<material ")),
            "<material>",
            "unknown attribute 'Young'",
            "expected one of",
            " E,",
        ],
    );
}

#[test]
fn missing_value() {
    // A required attribute left out.
    let text = edit("E=\"1e9\" ", "");
    let (input, _, line) = gencase_fails("missing_value/absent", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<material ")), "<material>", "missing attribute 'E'"],
    );

    // A required attribute given empty.
    let text = edit("E=\"1e9\"", "E=\"\"");
    let (input, _, line) = gencase_fails("missing_value/empty", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<material ")),
            "<material>",
            "attribute 'E' is empty",
            "a value is expected",
        ],
    );

    // A traction with no component.
    let text = edit("face=\"xmin\" x=\"-1e5\"", "face=\"xmin\"");
    let (input, _, line) = gencase_fails("missing_value/traction", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "name=\"left\"")),
            "<traction>",
            "missing value",
            "'x' and/or 'z'",
        ],
    );
}

#[test]
fn zero_and_negative_dp() {
    for (name, dp) in [("zero", "0"), ("negative", "-2.5e-3")] {
        let text = edit("name=\"dp\" value=\"2.5e-3\"", &format!("name=\"dp\" value=\"{dp}\""));
        let (input, _, line) = gencase_fails(&format!("dp/{name}"), "bad.xml", &text, &[]);
        let shown = dp.parse::<f64>().unwrap();
        assert_says(
            &line,
            &[
                &at(&input, line_of(&text, "<definition")),
                "<definition>",
                &format!("dp = {shown}"),
                "must be positive",
            ],
        );
    }
    // The same through --var.
    let (input, _, line) = gencase_fails("dp/var", "bad.xml", GOOD, &[("dp", "0")]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(GOOD, "<definition")),
            "<definition>",
            "dp = 0",
            "must be positive",
        ],
    );
}

#[test]
fn nu_out_of_range() {
    for (name, model, nu, hi) in [
        ("strain_half", "plane_strain", "0.5", "0.5"),
        ("stress_one", "plane_stress", "1", "1"),
        ("minus_one", "plane_strain", "-1", "0.5"),
    ] {
        let (input, _, line) = gencase_fails(&format!("nu/{name}"), "bad.xml", GOOD, &[("nu", nu), ("model", model)]);
        assert_says(
            &line,
            &[
                &at(&input, line_of(GOOD, "<material ")),
                "<material>",
                &format!("nu = {nu} is out of range"),
                &format!("-1 < nu < {hi}"),
            ],
        );
    }
}

#[test]
fn crack_outside_body() {
    for method in ["RB", "RP"] {
        let cracks = format!(
            "</solids>\n        <cracks>\n            <crack name=\"edge\" method=\"{method}\">\n                <start x=\"-0.05\" z=\"0.05\" />\n                <tip x=\"0.5\" z=\"0.05\" />\n            </crack>\n        </cracks>"
        );
        let text = edit("</solids>", &cracks);
        let (input, _, line) = gencase_fails(&format!("crack_outside_body/{method}"), "bad.xml", &text, &[]);
        assert_says(
            &line,
            &[
                &at(&input, line_of(&text, "<crack ")),
                "<crack>",
                "crack 'edge'",
                "outside the body",
                "tip must be inside",
            ],
        );
    }
}

#[test]
fn empty_geometry() {
    // The box lies outside pointmin..pointmax.
    let text = edit("<point x=\"0\" y=\"0\" z=\"0\" />", "<point x=\"1\" y=\"0\" z=\"1\" />");
    let (input, _, line) = gencase_fails("empty_geometry/outside", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<drawbox>")),
            "<drawbox>",
            "empty geometry",
            "pointmin",
            "pointmax",
        ],
    );

    // No shape at all.
    let (a, b) = (
        GOOD.find("<drawbox>").unwrap(),
        GOOD.find("</drawbox>").unwrap() + "</drawbox>".len(),
    );
    let text = format!("{}{}", &GOOD[..a], &GOOD[b..]);
    let (input, _, line) = gencase_fails("empty_geometry/no_shape", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<mainlist>")),
            "<mainlist>",
            "no shape is drawn",
            "expected at least one",
        ],
    );

    // Only walls: nothing for the solver to move.
    let text = edit("<setmksolid mk=\"1\" />", "<setmkbound mk=\"5\" />");
    let (input, _, line) = gencase_fails("empty_geometry/walls_only", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<drawbox>")), "<drawbox>", "no solid or fluid particle"],
    );

    // A group cannot be solid and wall at once.
    let text = edit("<setmksolid mk=\"1\" />", "<setmksolid mk=\"1\" /><setmkbound mk=\"1\" />");
    let (input, _, line) = gencase_fails("empty_geometry/wall_mk_is_solid", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<setmkbound")),
            "<setmkbound>",
            "mk 1 is a solid group",
            "mk numbers of their own",
        ],
    );

    // An inverted domain.
    let text = edit("<pointmax x=\"0.21\"", "<pointmax x=\"-0.02\"");
    let (input, _, line) = gencase_fails("empty_geometry/domain", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<pointmax")), "<pointmax>", "must exceed pointmin.x"],
    );

    // A domain too large for the lattice (a typo in an exponent), and a dp
    // far too small for the domain: refused before any allocation, not a
    // panic in the index arithmetic.
    let text = edit("<pointmax x=\"0.21\"", "<pointmax x=\"1e30\"");
    let (input, _, line) = gencase_fails("empty_geometry/huge", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<definition")),
            "<definition>",
            "lattice cells",
            "more than the limit 4e8",
        ],
    );
    let (input, _, line) = gencase_fails("empty_geometry/tiny_dp", "bad.xml", GOOD, &[("dp", "1e-9")]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(GOOD, "<definition")),
            "dp = 0.000000001",
            "more than the limit 4e8",
        ],
    );
}

#[test]
fn unreadable_file() {
    let d = scratch("bad_input/unreadable_file");
    // Tests run as root, so permissions cannot make a file unreadable: use a
    // path that does not exist, a directory, and a file that is not UTF-8.
    let missing = d.join("no_such_case.xml");
    let non_utf8 = d.join("latin1.xml");
    std::fs::write(&non_utf8, [b"\xff\xfe".as_slice(), GOOD.as_bytes()].concat()).unwrap();
    for (name, path, why) in [
        ("missing", &missing, "No such file"),
        ("directory", &d, "directory"),
        ("non_utf8", &non_utf8, "UTF-8"),
    ] {
        let out = d.join(format!("out_{name}"));
        let line = one_line_error(&gencase(path.to_str().unwrap(), &out, &[]), "gencase");
        assert_says(&line, &[&format!("{}: ", path.display()), "cannot read case file", why]);
        assert!(!out.join("case.xml").exists());
    }

    // The solver on a directory that does not exist, and on a file.
    let line = solver_fails(&d.join("no_such_dir"));
    assert_says(
        &line,
        &[
            &d.join("no_such_dir").join("case.xml").display().to_string(),
            "not found",
            "directory written by gencase",
        ],
    );
    let line = solver_fails(&non_utf8);
    assert_says(&line, &[&non_utf8.join("case.xml").display().to_string(), "not found"]);

    // The solver on a gencase directory whose particle file is missing or a directory.
    let (dir, _) = good_casedir("unreadable_file/particles");
    let part = dir.join("particles.lpm");
    std::fs::remove_file(&part).unwrap();
    let line = solver_fails(&dir);
    assert_says(&line, &[&part.display().to_string(), "cannot read particle file", "No such file"]);
    std::fs::create_dir(&part).unwrap();
    let line = solver_fails(&dir);
    assert_says(&line, &[&part.display().to_string(), "cannot read particle file", "directory"]);
}

#[test]
fn truncated_particle_file() {
    let (dir, bytes) = good_casedir("truncated_particle_file");
    let part = dir.join("particles.lpm");
    let n = bytes.len();
    // Inside the magic, the header, the arrays and the end marker.
    for len in [0, 5, 8, 10, 20, 30, 40, n / 2, n - 4, n - 1] {
        std::fs::write(&part, &bytes[..len]).unwrap();
        let line = solver_fails(&dir);
        assert_says(
            &line,
            &[
                &format!("{}: ", part.display()),
                "truncated file",
                "needs",
                &format!("(file is {len} bytes)"),
            ],
        );
    }
    // Trailing garbage is corrupt too.
    std::fs::write(&part, [bytes.as_slice(), b"junk"].concat()).unwrap();
    let line = solver_fails(&dir);
    assert_says(&line, &[&format!("{}: ", part.display()), "4 unexpected bytes after the end"]);
}

#[test]
fn wrong_version_particle_file() {
    let (dir, bytes) = good_casedir("wrong_version_particle_file");
    let part = dir.join("particles.lpm");
    for version in [0u32, 2, 4, u32::MAX] {
        let mut b = bytes.clone();
        b[8..12].copy_from_slice(&version.to_le_bytes());
        std::fs::write(&part, &b).unwrap();
        let line = solver_fails(&dir);
        assert_says(
            &line,
            &[
                &format!("{}: ", part.display()),
                &format!("particle file version {version}"),
                "this build reads version 3",
                "rerun gencase",
            ],
        );
    }
    // Not a particle file at all.
    let mut b = bytes.clone();
    b[..8].copy_from_slice(b"NOTLPMSP");
    std::fs::write(&part, &b).unwrap();
    let line = solver_fails(&dir);
    assert_says(
        &line,
        &[
            &format!("{}: ", part.display()),
            "not an lpmsph particle file",
            "expected a .lpm file",
        ],
    );
}

#[test]
fn bad_validation_references() {
    let with = |r: &str| {
        edit(
            "</execution>",
            &format!("</execution>\n    <validation>\n        {r}\n    </validation>"),
        )
    };
    // An unknown quantity.
    let text = with(r#"<reference name="E" quantity="youngs_modulus" value="1e9" />"#);
    let (input, _, line) = gencase_fails("bad_validation/quantity", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<reference")),
            "<reference>",
            "quantity = 'youngs_modulus'",
            "expected sif, sif_history",
        ],
    );
    // An output reference with an unknown statistic, and one naming a path.
    let text = with(r#"<reference name="p" quantity="output" output="Gauges.csv" column="p [Pa]" statistic="median" value="1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/statistic", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<reference")),
            "statistic = 'median'",
            "expected mean, min, max",
        ],
    );
    let text = with(r#"<reference name="p" quantity="output" output="../x.csv" column="p" statistic="mean" value="1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/output_path", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<reference")), "output = '../x.csv'", "run directory"],
    );
    // A history compares with a curve: a value there is not silently ignored.
    let text = with(r#"<reference name="p" quantity="output" output="Gauges.csv" column="p" statistic="history" value="1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/history_value", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<reference")), "unknown attribute 'value'"]);
    // A settling time takes a band strictly between 0 and 1; other statistics none.
    let text =
        with(r#"<reference name="t" quantity="output" output="Gauges.csv" column="p" statistic="settle_time" fraction="1.5" value="1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/settle_fraction", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<reference")), "fraction = 1.5", "between 0 and 1"],
    );
    let text = with(r#"<reference name="t" quantity="output" output="Gauges.csv" column="p" statistic="max" fraction="0.1" value="1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/max_fraction", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<reference")), "unknown attribute 'fraction'"]);
    // A SIF in a case without cracks.
    let text = with(r#"<reference name="K" quantity="sif" value="1e6" />"#);
    let (input, _, line) = gencase_fails("bad_validation/no_crack", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<reference")), "the case has no <crack>", "needs one"],
    );
    // A reaction on a boundary that is not kinematic.
    let text = with(r#"<reference name="s" quantity="reaction_stress_at_first_fracture" boundary="right" value="1e6" />"#);
    let (input, _, line) = gencase_fails("bad_validation/reaction", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<reference")),
            "boundary 'right'",
            "<velocity> or <fixed>",
        ],
    );
    // A separation from a boundary the case does not have.
    let text = with(r#"<reference name="s" quantity="separation_time" boundary="nope" x="0" z="0" value="0.1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/separation", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<reference")),
            "boundary 'nope'",
            "<velocity> or <fixed>",
        ],
    );
    // A curve file that is not there, and one with a missing column.
    let text = with(r#"<reference name="c" quantity="first_fracture_time" file="nowhere.csv" value="1" />"#);
    let (input, _, line) = gencase_fails("bad_validation/attr", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<reference")), "unknown attribute 'file'"]);
    let d = scratch("bad_input/bad_validation/curve");
    std::fs::write(d.join("curve.csv"), "# a curve\nt,k\n0,1\n1,2\n").unwrap();
    let base = include_str!("../xml_cases/C_dynamic_sif/CaseC_step_Def.xml");
    let bad = base.replace(r#"y_column="step" x_scale"#, r#"y_column="stepp" x_scale"#);
    let (input, _, line) = gencase_fails(
        "bad_validation/column",
        "bad.xml",
        &bad.replace("freund_curve.csv", &d.join("curve_missing.csv").display().to_string()),
        &[],
    );
    assert_says(&line, &[&at(&input, line_of(&bad, "<reference")), "cannot read reference curve"]);
    let (input, _, line) = gencase_fails(
        "bad_validation/column2",
        "bad.xml",
        &bad.replace("freund_curve.csv", &d.join("curve.csv").display().to_string()),
        &[],
    );
    // The element that names the column, and the curve's header line.
    assert_says(
        &line,
        &[
            &at(&input, line_of(&bad, r#"y_column="stepp""#)),
            "column 't_over_tc'",
            "curve.csv' has no such column (its header, line 2, has: t, k)",
        ],
    );
}

#[test]
fn bad_fluid_input() {
    let tank = include_str!("../xml_cases/hydrostatic_tank/Tank_Def.xml");
    // An unknown kernel.
    let text = tank.replace(r#"<parameter key="Kernel" value="2""#, r#"<parameter key="Kernel" value="3""#);
    let (input, _, line) = gencase_fails("bad_fluid/kernel", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, r#"key="Kernel""#)),
            "<parameter>",
            "Kernel = '3'",
            "1 (cubic), 2 (wendland)",
        ],
    );
    // Verlet with a VerletSteps that is not a whole number of steps.
    for bad in ["0", "2.5", "-40"] {
        let text = tank.replace(
            r#"<parameter key="StepAlgorithm" value="${step}""#,
            &format!(r#"<parameter key="VerletSteps" value="{bad}" /><parameter key="StepAlgorithm" value="${{step}}""#),
        );
        let (input, _, line) = gencase_fails("bad_fluid/verlet_steps", "bad.xml", &text, &[("step", "1")]);
        assert_says(
            &line,
            &[
                &at(&input, line_of(&text, r#"key="VerletSteps""#)),
                &format!("VerletSteps = {bad}"),
                "a whole number of steps of at least 1",
            ],
        );
    }
    // An SPH parameter in a solid case.
    let text = edit(
        "<parameters>",
        "<parameters>\n            <parameter key=\"Visco\" value=\"0.1\" />",
    );
    let (input, _, line) = gencase_fails("bad_fluid/no_fluid", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, r#"key="Visco""#)), "the geometry draws no fluid"],
    );
    // No gravity and an automatic speed of sound: c0 would be 0.
    let text = tank.replace(r#"<gravity x="0" y="0" z="-9.81""#, r#"<gravity x="0" y="0" z="0""#);
    let (input, _, line) = gencase_fails("bad_fluid/no_gravity", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<gravity")),
            "<gravity>",
            "no gravity",
            "<speedsound value=",
        ],
    );
    // An automatic constant whose ignored value is not a number.
    let text = tank.replace(r#"<hswl value="0" auto="true""#, r#"<hswl value="abc" auto="true""#);
    let (input, _, line) = gencase_fails("bad_fluid/auto_value", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<hswl")), "<hswl>", "'value' = 'abc' is not a number"],
    );
    // DualSPHysics constants that cannot be honoured: the body-centred
    // lattice, a given h (gencase computes it), a first dt.
    let text = tank.replace("<gamma", "<lattice bound=\"1\" fluid=\"2\" />\n            <gamma");
    let (input, _, line) = gencase_fails("bad_fluid/lattice", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<lattice")),
            "<lattice>",
            "fluid = 2",
            "square lattice only",
        ],
    );
    let text = tank.replace("<gamma", "<h value=\"0.02\" />\n            <gamma");
    let (input, _, line) = gencase_fails("bad_fluid/h_given", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<h ")),
            "<h>",
            "without auto=\"true\"",
            "gencase computes it",
        ],
    );
    let text = tank.replace(
        r#"<parameter key="Kernel""#,
        "<parameter key=\"DtIni\" value=\"1e-4\" />\n            <parameter key=\"Kernel\"",
    );
    let (input, _, line) = gencase_fails("bad_fluid/dtini", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "DtIni")), "DtIni = 0.0001", "give 0 or leave DtIni out"],
    );
    // Both coefh and hdp.
    let text = tank.replace("<cflnumber", "<coefh value=\"1.2\" />\n            <cflnumber");
    let (input, _, line) = gencase_fails("bad_fluid/coefh_hdp", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<hdp")), "either <coefh> or <hdp>"]);
    // An initial velocity for a fluid group the geometry does not draw, and
    // one naming both a solid and a fluid group.
    let text = tank.replace("</geometry>", "</geometry><initials><velocity mkfluid=\"7\" x=\"1\" /></initials>");
    let (input, _, line) = gencase_fails("bad_fluid/initial_mkfluid", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<velocity")),
            "mkfluid 7 is not a fluid group",
            "<setmkfluid mk=\"7\">",
        ],
    );
    let text = tank.replace(
        "</geometry>",
        "</geometry><initials><velocity mk=\"1\" mkfluid=\"0\" x=\"1\" /></initials>",
    );
    let (input, _, line) = gencase_fails("bad_fluid/initial_both", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<velocity")), "either mk (a solid) or mkfluid (a fluid)"],
    );
}

#[test]
fn unknown_var() {
    let (input, _, line) = gencase_fails("unknown_var", "bad.xml", GOOD, &[("foo", "1")]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(GOOD, "<vars>")),
            "<vars>",
            "--var foo=1",
            "defines no variable 'foo'",
            "defined: dp, nu, model",
        ],
    );
}

#[test]
fn unwritable_output() {
    // OUTDIR is a file.
    let d = scratch("bad_input/unwritable_output");
    let input = d.join("good.xml");
    std::fs::write(&input, GOOD).unwrap();
    let file = d.join("a_file");
    std::fs::write(&file, "x").unwrap();
    let line = one_line_error(&gencase(input.to_str().unwrap(), &file, &[]), "gencase");
    assert_says(&line, &[&format!("{}: ", file.display()), "exists and is not a directory"]);

    // An output cannot be written (a directory in its place) in a directory
    // holding an earlier complete run: the old case.xml must not survive
    // next to the new particle file.
    let (dir, _) = good_casedir("unwritable_output/rerun");
    let vtu = dir.join("initial.vtu");
    std::fs::remove_file(&vtu).unwrap();
    std::fs::create_dir(&vtu).unwrap();
    let input = dir.parent().unwrap().join("good.xml");
    let line = one_line_error(&gencase(input.to_str().unwrap(), &dir, &[]), "gencase");
    assert_says(&line, &[&vtu.display().to_string(), "cannot write"]);
    assert!(!dir.join("case.xml").exists(), "a stale case.xml survived a failed gencase");
}

/// Runs the solver with extra arguments and environment; expects a clean failure.
fn solver_fails_with(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> String {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_lpmsph-solver"));
    c.arg(dir).arg("--quiet").args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    let line = one_line_error(&c.output().expect("solver runs"), "lpmsph-solver");
    assert!(!dir.join("Run.summary").exists(), "the solver left a Run.summary behind");
    line
}

#[test]
fn gpu_backend_choices_fail_clearly() {
    let (dir, _) = good_casedir("gpu_choices");
    let line = solver_fails_with(&dir, &["--backend", "gpu", "--precision", "f64"], &[]);
    assert_says(&line, &["--precision f64", "CPU only", "--backend cpu"]);
    let line = solver_fails_with(&dir, &["--backend", "gpu"], &[("WGPU_BACKEND", "vulkan,bogus")]);
    assert_says(
        &line,
        &[
            "--backend gpu",
            "WGPU_BACKEND='vulkan,bogus'",
            "unknown backend 'bogus'",
            "vulkan, metal, dx12, gl",
        ],
    );
    let line = solver_fails_with(&dir, &["--backend", "gpu"], &[("WGPU_ADAPTER_NAME", "no-such-gpu-9000")]);
    assert_says(&line, &["--backend gpu", "WGPU_ADAPTER_NAME='no-such-gpu-9000'"]);
    // auto falls back to the CPU with the same environment, and says so in the log.
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_lpmsph-solver"));
    let out = c
        .arg(&dir)
        .args(["--backend", "auto", "--threads", "1"])
        .env("WGPU_BACKEND", "bogus")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "auto must fall back to the CPU: {err}");
    assert!(
        err.contains("backend auto: WGPU_BACKEND='bogus'") && err.contains("running on the CPU"),
        "{err}"
    );
    let summary = std::fs::read_to_string(dir.join("Run.summary")).unwrap();
    assert!(summary.contains("backend cpu f32"), "{summary}");
}

#[test]
fn absurd_thread_count_is_refused() {
    // --threads 100000 (a typo for 10) would start 1e5 OS threads, which
    // takes minutes; the solver refuses it at once.
    let (dir, _) = good_casedir("threads");
    let line = solver_fails_with(&dir, &["--backend", "cpu", "--threads", "100000"], &[]);
    assert_says(&line, &["--threads 100000", "core(s)", "threads per core", "likely typo"]);
}

#[test]
fn a_run_of_more_than_a_billion_steps_is_announced() {
    // E = 1e30 Pa (a typo for 1e10): the stable step falls to ~1e-17 s and
    // TimeMax needs ~1e15 steps (8.5e14). The solver says so in a warning at once,
    // with the step count in its dt line; the run is stopped here.
    let d = scratch("bad_input/billion_steps");
    let input = d.join("stiff.xml");
    std::fs::write(&input, edit("E=\"1e9\"", "E=\"1e30\"")).unwrap();
    let dir = d.join("out");
    let g = gencase(input.to_str().unwrap(), &dir, &[]);
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_lpmsph-solver"))
        .arg(&dir)
        .args(["--backend", "cpu", "--threads", "1"])
        .env("RUST_LOG", "info")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("solver starts");
    let mut lines = std::io::BufRead::lines(std::io::BufReader::new(child.stderr.take().unwrap()));
    let mut seen = Vec::new();
    let warning = loop {
        match lines.next() {
            Some(Ok(l)) if l.contains("WARN") => break l,
            Some(Ok(l)) => seen.push(l),
            _ => panic!("no warning before the solver's stderr closed: {seen:?}"),
        }
    };
    let _ = child.kill();
    let _ = child.wait();
    println!("{warning}");
    let dt_line = seen.iter().find(|l| l.contains("x the stable")).expect("the dt line");
    assert!(dt_line.contains("e14 steps)") || dt_line.contains("e15 steps)"), "{dt_line}");
    assert!(
        warning.contains("TimeMax / dt = ") && warning.contains("check E, rho, Dp and TimeMax"),
        "{warning}"
    );
}

#[test]
fn bad_boxfill_and_fillbox() {
    let with_boxfill = |faces: &str| {
        edit(
            "<drawbox>",
            &format!("<drawbox>\n                        <boxfill>{faces}</boxfill>"),
        )
    };
    // Only y faces: nothing to draw in a 2D case.
    let text = with_boxfill("front | back")
        .replacen(r#"<point x="0" y="0" z="0" />"#, r#"<point x="0" y="-1" z="0" />"#, 1)
        .replacen(r#"<size x="0.2" y="0" z="0.1" />"#, r#"<size x="0.2" y="2" z="0.1" />"#, 1);
    let (input, _, line) = gencase_fails("boxfill/front_back", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<boxfill>")),
            "<boxfill>",
            "leaves no face to draw",
            "add nothing to a 2D case",
        ],
    );
    // A solid box has no shells, and a layer marked for <shapeout>.
    let text = edit("</drawbox>", "    <layers vdp=\"0,1\" />\n                    </drawbox>");
    let (input, _, line) = gencase_fails("boxfill/solid_layers", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<layers")), "<layers>", "give <boxfill> faces"]);
    let text = with_boxfill("bottom").replacen("</drawbox>", "    <layers vdp=\"0,1*\" />\n                    </drawbox>", 1);
    let (_, _, line) = gencase_fails("boxfill/shapeout_layer", "bad.xml", &text, &[]);
    assert_says(&line, &["<layers>", "'1*'", "<shapeout>"]);
    // A face that does not exist, and solid joined with faces.
    let text = with_boxfill("bottom | lft");
    let (input, _, line) = gencase_fails("boxfill/unknown", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<boxfill>")),
            "'lft': expected solid, or faces joined by |",
        ],
    );
    let text = with_boxfill("solid | top");
    let (_, _, line) = gencase_fails("boxfill/solid_and_face", "bad.xml", &text, &[]);
    assert_says(&line, &["'solid' (the whole box) cannot be joined with faces"]);
    // Text stays an error where no option takes it.
    let text = edit("<drawbox>", "<drawbox>solid");
    let (input, _, line) = gencase_fails("boxfill/text_in_drawbox", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<drawbox>")), "unexpected text 'solid'"]);

    // GenCase's shape files are not written: <shapeout> says so; a
    // <setshapemode> is read and must be valid.
    let text = edit("</drawbox>", "</drawbox>\n                    <shapeout file=\"\" />");
    let (input, _, line) = gencase_fails("shapeout", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<shapeout")),
            "<shapeout>",
            "initial.vtu",
            "remove <shapeout>",
        ],
    );
    let text = edit(
        "<drawbox>",
        "<setshapemode>dp | boundary</setshapemode>\n                    <drawbox>",
    );
    let (input, _, line) = gencase_fails("setshapemode", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<setshapemode>")),
            "'boundary': expected actual, real, dp, bound or fluid",
        ],
    );
    // A cylinder whose axis does not run along y cannot be seen end-on.
    let text = edit(
        "</drawbox>",
        "</drawbox>\n                    <drawcylinder radius=\"0.01\">\n                        <point x=\"0.1\" y=\"0\" z=\"0\" />\n                        <point x=\"0.1\" y=\"0\" z=\"0.05\" />\n                    </drawcylinder>",
    );
    let (input, _, line) = gencase_fails("drawcylinder/axis", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<drawcylinder")),
            "<drawcylinder>",
            "does not run along y",
            "end-on",
        ],
    );

    let fillbox = |seed: &str, mode: &str| {
        edit(
            "</drawbox>",
            &format!(
                "</drawbox>\n                    <setmksolid mk=\"1\" />\n                    <fillbox {seed}>\n                        <modefill>{mode}</modefill>\n                        <point x=\"0\" y=\"0\" z=\"0\" />\n                        <size x=\"0.2\" y=\"0\" z=\"0.1\" />\n                    </fillbox>"
            ),
        )
    };
    // An unknown fill mode.
    let text = fillbox(r#"x="0.1" y="0" z="0.05""#, "empty");
    let (input, _, line) = gencase_fails("fillbox/mode", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<modefill>")),
            "<modefill>",
            "'empty': expected void, fluid or bound",
        ],
    );
    // A seed outside its box.
    let text = fillbox(r#"x="0.5" y="0" z="0.05""#, "void");
    let (input, _, line) = gencase_fails("fillbox/outside", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<fillbox")),
            "<fillbox>",
            "seed point (0.5, 0.05) lies outside the box",
        ],
    );
    // A seed on the solid that a void fill cannot fill: an error, not an empty fill.
    let text = fillbox(r#"x="0.1" y="0" z="0.05""#, "void");
    let (input, _, line) = gencase_fails("fillbox/on_solid", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<fillbox")),
            "<fillbox>",
            "lies on a solid site",
            "<modefill> does not fill",
        ],
    );
    // No <modefill>.
    let text = fillbox(r#"x="0.1" y="0" z="0.05""#, "void").replace("<modefill>void</modefill>", "");
    let (input, _, line) = gencase_fails("fillbox/no_mode", "bad.xml", &text, &[]);
    assert_says(&line, &[&at(&input, line_of(&text, "<fillbox")), "<modefill>"]);
}

#[test]
fn bad_transformations() {
    // A turn about an axis that leaves the x-z plane.
    let text = edit(
        "<drawbox>",
        "<rotate ang=\"30\" x=\"1\" y=\"0\" z=\"0\" />\n                    <drawbox>",
    );
    let (input, _, line) = gencase_fails("transform/rotate_x", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<rotate")),
            "<rotate>",
            "not along y",
            "about an axis along y",
        ],
    );
    // A matrix loaded that was never saved.
    let text = edit("<drawbox>", "<matrixload />\n                    <drawbox>");
    let (input, _, line) = gencase_fails("transform/load_unsaved", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[&at(&input, line_of(&text, "<matrixload")), "<matrixload>", "no <matrixsave>"],
    );
    // A scale that flattens, and a move that is not a number.
    let text = edit("<drawbox>", "<scale x=\"1\" y=\"1\" z=\"0\" />\n                    <drawbox>");
    let (_, _, line) = gencase_fails("transform/flat_scale", "bad.xml", &text, &[]);
    assert_says(&line, &["<scale>", "non-zero factors"]);
    let text = edit("<drawbox>", "<move x=\"0\" y=\"0\" z=\"inf\" />\n                    <drawbox>");
    let (_, _, line) = gencase_fails("transform/move_inf", "bad.xml", &text, &[]);
    assert_says(&line, &["<move>", "'z' = 'inf' is not a finite number"]);
}

#[test]
fn bad_expressions() {
    // A '#' expression over a variable nobody defined.
    let text = edit(
        "<definition",
        "<predefinition><newvar w=\"0.2\" /></predefinition>\n            <definition",
    )
    .replacen(r#"<size x="0.2""#, r##"<size x="#w*q""##, 1);
    let (input, _, line) = gencase_fails("expr/unknown", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<size")),
            "<size>",
            "attribute 'x' = '#w*q'",
            "unknown variable 'q'",
        ],
    );
    // A --var value for a <newvar> that is not an expression.
    let text = text.replacen("#w*q", "#w", 1);
    let (input, _, line) = gencase_fails("expr/bad_override", "bad.xml", &text, &[("w", "2*")]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<newvar")),
            "<newvar>",
            "w = '2*'",
            "ends where a value was expected",
        ],
    );
    // A constant changed.
    let text = edit(
        "<definition",
        "<predefinition><newvarcte w=\"0.2\" /><setvar w=\"1\" /></predefinition>\n            <definition",
    );
    let (_, _, line) = gencase_fails("expr/constant", "bad.xml", &text, &[]);
    assert_says(&line, &["<setvar>", "'w' is a constant"]);
}

#[test]
fn bad_dualsphysics_gauges_and_options() {
    // The DualSPHysics dam break, broken one option at a time.
    const DS: &str = include_str!("../xml_cases/dam_break/DamBreakDS_Def.xml");
    let broken = |from: &str, to: &str| {
        assert!(DS.contains(from), "DamBreakDS_Def.xml has no '{from}'");
        DS.replacen(from, to, 1)
    };
    // (test, from, to, the text on the line of the error, element, message)
    for (test, from, to, needle, element, says) in [
        (
            "ds/computedt_0",
            r#"<_computedt value="0.001""#,
            r#"<computedt value="0""#,
            "<computedt",
            "<computedt>",
            "0 (every step) is not offered",
        ),
        (
            "ds/masslimit_value",
            r#"<pointdp coefdp="0.5" />"#,
            r#"<pointdp coefdp="0.5" /><masslimit value="0.1" />"#,
            "<masslimit",
            "<masslimit>",
            "give the coefficient",
        ),
        (
            "ds/force_mk",
            "</gauges>",
            r#"<force name="F" mkbound="7" /></gauges>"#,
            "<force",
            "<force>",
            "mkbound = 7: no <setmkbound mk=\"7\">",
        ),
        (
            "ds/mesh",
            "</gauges>",
            r#"<mesh name="M" /></gauges>"#,
            "<mesh",
            "<mesh>",
            "not offered",
        ),
        (
            "ds/shifting",
            r#"key="Shifting" value="0""#,
            r#"key="Shifting" value="4""#,
            "Shifting",
            "<parameter>",
            "Shifting = '4': expected 0 (none), 1 (nobound), 2 (nofixed), 3 (full)",
        ),
        (
            "ds/shiftcoef",
            r#"key="ShiftCoef" value="-2""#,
            r#"key="ShiftCoef" value="2""#,
            "ShiftCoef",
            "<parameter>",
            "ShiftCoef = 2: expected a negative coefficient",
        ),
        (
            "ds/shifttfs",
            r#"key="ShiftCoef" value="-2""#,
            r#"key="ShiftCoef" value="-2" /><parameter key="ShiftTFS" value="2.5""#,
            "ShiftTFS",
            "<parameter>",
            "ShiftTFS = 2.5: expected 0 (no free-surface threshold) or a threshold of div r below 2",
        ),
        (
            "ds/dtfixedfile",
            r#"value="NONE""#,
            r#"value="dt.csv""#,
            "dt.csv",
            "<parameter>",
            "DtFixedFile = 'dt.csv'",
        ),
        (
            "ds/dtfixed_negative",
            r#"<parameter key="DtFixed" value="0""#,
            r#"<parameter key="DtFixed" value="-1e-4""#,
            r#"key="DtFixed""#,
            "<parameter>",
            "DtFixed = -0.0001: expected a time step in seconds, or 0 for the variable (CFL) step",
        ),
        (
            "ds/domain_spec",
            r#"z="default + 50%""#,
            r#"z="default * 2""#,
            "default * 2",
            "<posmax>",
            "z = 'default * 2': expected default, default + D",
        ),
    ] {
        let text = broken(from, to);
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&at(&input, line_of(&text, needle)), element, says]);
    }
    // DualSPHysics features this version does not offer say what they are.
    for (test, from, to, says) in [
        (
            "ds/normals",
            "<geometry>",
            "<normals active=\"true\" />\n        <geometry>",
            "normals from geometry files (<normals><norgeometry>) are not offered here",
        ),
        (
            "ds/motion_file",
            "</casedef>",
            "<motion><objreal ref=\"0\"><begin mov=\"1\" start=\"0\" /><mvfile id=\"1\" duration=\"1\"><file name=\"m.csv\" fields=\"2\" fieldtime=\"0\" fieldx=\"1\" /></mvfile></objreal></motion>\n    </casedef>",
            "this movement from a file is not offered here: give the positions with <mvrectfile>",
        ),
        (
            "ds/stl",
            "<setmkbound mk=\"0\" />",
            "<setmkbound mk=\"0\" /><drawfilestl file=\"tank.stl\" />",
            "geometry from files",
        ),
        (
            "ds/shifting_zones",
            "<special>",
            "<special><shifting><mode value=\"3\" /></shifting>",
            "shifting zones are not offered here: switch particle shifting on for the whole fluid with the <parameter> keys Shifting",
        ),
        (
            "ds/damping_no_limitmax",
            "<special>",
            r#"<special><damping><dampingzone><limitmin x="1" y="0" z="0" /><overlimit value="1" /></dampingzone></damping>"#,
            "missing child element <limitmax>",
        ),
        (
            "ds/damping_same_points",
            "<special>",
            r#"<special><damping><dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="1" y="0" z="0" /><overlimit value="1" /></dampingzone></damping>"#,
            "<limitmax> is the point <limitmin>",
        ),
        (
            "ds/damping_3d",
            "<special>",
            r#"<special><damping><dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="1.5" y="0.2" z="0" /><overlimit value="1" /></dampingzone></damping>"#,
            "differs from <limitmin> y = 0: this version is 2D",
        ),
        (
            "ds/damping_negative",
            "<special>",
            r#"<special><damping><dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="1.5" y="0" z="0" /><overlimit value="1" /><redumax value="-10" /></dampingzone></damping>"#,
            "value = -10 must not be negative",
        ),
        (
            "ds/damping_box",
            "<special>",
            r#"<special><damping><dampingbox /></damping>"#,
            "<dampingbox> is not offered here: give a <dampingzone>",
        ),
        (
            "ds/damping_domain",
            "<special>",
            r#"<special><damping><dampingzone><limitmin x="1" y="0" z="0" /><limitmax x="1.5" y="0" z="0" /><overlimit value="1" /><domain zmin="0" zmax="1" /></dampingzone></damping>"#,
            "a <domain> limit of a damping zone is not offered here",
        ),
    ] {
        let text = broken(from, to);
        let (_, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[says]);
    }
    // A domain that leaves particles outside it at the start.
    let text = broken(r#"z="default + 50%""#, r#"z="0.1""#);
    let (input, _, line) = gencase_fails("ds/domain_small", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "<simulationdomain comment")),
            "<simulationdomain>",
            "leaves",
            "particles outside it at the start",
        ],
    );
}

/// A fluid case without `StepAlgorithm` runs the symplectic step, where
/// DualSPHysics would run Verlet: gencase says so (a warning; the case is
/// built).
#[test]
fn a_fluid_case_without_step_algorithm_is_warned() {
    let tank = include_str!("../xml_cases/hydrostatic_tank/Tank_Def.xml");
    let line = r#"            <parameter key="StepAlgorithm" value="${step}" comment="2 symplectic, 1 Verlet" />
"#;
    assert!(tank.contains(line));
    let text = tank.replace(line, "");
    let d = scratch("bad_input/no_step_algorithm");
    let input = d.join("tank.xml");
    std::fs::write(&input, &text).unwrap();
    let o = gencase(input.to_str().unwrap(), &d.join("out"), &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let w: Vec<&str> = err.lines().filter(|l| l.contains("StepAlgorithm")).collect();
    println!("{w:?}");
    assert_eq!(w.len(), 1, "one warning: {err}");
    assert_says(
        w[0],
        &[
            "gencase: warning: ",
            &at(&input, line_of(&text, "<parameters>")),
            "symplectic step (2)",
            "DualSPHysics would use Verlet (1)",
        ],
    );
    assert!(d.join("out/case.xml").exists());
}

/// Bad `<motion>` (DualSPHysics moving boundaries): one line naming the
/// element and what was expected.
#[test]
fn bad_motion() {
    const DS: &str = include_str!("../xml_cases/dam_break/DamBreakDS_Def.xml");
    let with = |motion: &str| DS.replacen("</casedef>", &format!("<motion>{motion}</motion>\n    </casedef>"), 1);
    let good = r#"<objreal ref="0"><begin mov="1" start="0" /><mvrect id="1" duration="1"><vel x="0.1" y="0" z="0" /></mvrect></objreal>"#;
    // (test, motion, the text on the line of the error, message)
    for (test, motion, needle, says) in [
        ("motion/fluid_ref", good.replace(r#"ref="0""#, r#"ref="7""#), "<objreal", "ref = 7 is not a boundary group"),
        ("motion/no_begin", good.replace(r#"<begin mov="1" start="0" />"#, ""), "<objreal", "missing <begin mov start>"),
        ("motion/bad_mov", good.replace(r#"mov="1""#, r#"mov="2""#), "<begin", "mov = 2: no movement of this object has that id"),
        ("motion/bad_next", good.replace(r#"duration="1""#, r#"duration="1" next="5""#), "<mvrect", "next = 5: no movement"),
        ("motion/zero_duration", good.replace(r#"duration="1""#, r#"duration="0""#), "<mvrect", "duration = 0: a movement lasts a positive time"),
        ("motion/no_vel", good.replace(r#"<vel x="0.1" y="0" z="0" />"#, ""), "<mvrect", "missing child element <vel>"),
        ("motion/twice", format!("{good}{good}"), "<objreal", "is moved by an earlier <objreal>"),
        (
            "motion/axis",
            r#"<objreal ref="0"><begin mov="1" start="0" /><mvrot id="1" duration="1"><vel ang="10" /><axisp1 x="0" y="0" z="0" /><axisp2 x="0" y="0" z="1" /></mvrot></objreal>"#.to_string(),
            "<axisp2",
            "is not along y",
        ),
        (
            "motion/nested",
            r#"<obj><objreal ref="0" /></obj>"#.to_string(),
            "<obj>",
            "<obj> (a motion group without particles",
        ),
        (
            "motion/units",
            good.replace(r#"duration="1""#, r#"duration="1" anglesunits="grad""#),
            "<mvrect",
            "anglesunits = 'grad': expected degrees or radians",
        ),
    ] {
        let text = with(&motion);
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        // The motion is one line of the file: every element of it is there.
        assert!(motion.contains(needle.trim_start_matches('<')), "{test}");
        assert_says(&line, &[&at(&input, line_of(&text, "<motion>")), says]);
    }
    // Movements read from a file: bad attributes (the case's line) and bad
    // files (the motion file's line). The files lie in a folder of their
    // own (gencase_fails clears the case's), named by their full path.
    let file_move = |file: &str| {
        format!(r#"<objreal ref="0"><begin mov="1" start="0" /><mvrectfile id="1" duration="1"><file {file} /></mvrectfile></objreal>"#)
    };
    let motion_file = |test: &str, rows: &str| -> String {
        let p = scratch(&format!("bad_input/{test}_file")).join("m.csv");
        std::fs::write(&p, rows).unwrap();
        p.display().to_string()
    };
    for (test, attrs, rows, says) in [
        (
            "motion/file_missing",
            r#"fields="2" fieldtime="0" fieldx="1""#,
            None,
            "cannot read motion file",
        ),
        (
            "motion/file_no_fields",
            r#"fieldtime="0" fieldx="1""#,
            Some("0;0\n"),
            "missing attribute 'fields'",
        ),
        (
            "motion/file_no_position",
            r#"fields="2" fieldtime="0""#,
            Some("0;0\n"),
            "give the column of a position",
        ),
        (
            "motion/file_field_range",
            r#"fields="2" fieldtime="0" fieldx="2""#,
            Some("0;0\n"),
            "fieldx = 2: the rows have 2 columns (0 to 1)",
        ),
        (
            "motion/file_empty",
            r#"fields="2" fieldtime="0" fieldx="1""#,
            Some("time;x\n"),
            "has no rows of 2 numbers",
        ),
    ] {
        let name = match rows {
            Some(rows) => motion_file(test, rows),
            None => "none.csv".into(),
        };
        let text = with(&file_move(&format!(r#"name="{name}" {attrs}"#)));
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&at(&input, line_of(&text, "<motion>")), "<file>", says]);
    }
    for (test, rows, bad_line, says) in [
        (
            "motion/file_row",
            "time;x\n0;0\n0.5;abc\n",
            3,
            "expected 2 numbers per row, found '0.5;abc'",
        ),
        (
            "motion/file_columns",
            "0;0\n0.5;0.1;0.2\n",
            2,
            "expected 2 numbers per row, found 3 in '0.5;0.1;0.2'",
        ),
        (
            "motion/file_times",
            "0;0\n0.5;0.1\n0.5;0.2\n",
            3,
            "time 0.5 does not come after the row before",
        ),
        (
            "motion/file_y",
            "0 0 0\n1 0.1 0.05\n",
            2,
            "y = 0.05 differs from the first row's 0: this version is 2D",
        ),
    ] {
        let name = motion_file(test, rows);
        let attrs = if test.ends_with("_y") {
            r#"fields="3" fieldtime="0" fieldx="1" fieldy="2""#
        } else {
            r#"fields="2" fieldtime="0" fieldx="1""#
        };
        let text = with(&file_move(&format!(r#"name="{name}" {attrs}"#)));
        let (_, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&format!("{name}:{bad_line}:"), says]);
    }
    // A motion that takes the walls out of the domain: the solver says so
    // before the first step.
    let wave = include_str!("../xml_cases/wavemaker/Wavemaker_Def.xml").replacen(r#"<ampl x="0.02""#, r#"<ampl x="1""#, 1);
    let d = scratch("bad_input/motion_out");
    std::fs::write(d.join("w.xml"), &wave).unwrap();
    assert!(gencase(d.join("w.xml").to_str().unwrap(), &d.join("out"), &[]).status.success());
    let line = solver_fails_with(&d.join("out"), &["--backend", "cpu"], &[]);
    assert_says(
        &line,
        &["the moving walls of mk 10 leave the domain", "at t = ", "enlarge pointmin/pointmax"],
    );
    assert!(!d.join("out/Run.summary").exists(), "no Run.summary for a run that did not start");
    // A fluid-less case refuses <motion>; a coupled one moves boundary
    // groups, not the solid.
    let solid = edit("</casedef>", &format!("<motion>{good}</motion>\n    </casedef>"));
    let (_, _, line) = gencase_fails("motion/no_fluid", "bad.xml", &solid, &[]);
    assert_says(&line, &["<motion>", "the geometry draws no fluid"]);
    let boxc = include_str!("../xml_cases/fsi_momentum/Box_Def.xml");
    let text = boxc.replacen(
        "</casedef>",
        &format!("<motion>{}</motion>\n    </casedef>", good.replace(r#"ref="0""#, r#"ref="1""#)),
        1,
    );
    let (_, _, line) = gencase_fails("motion/coupled", "bad.xml", &text, &[]);
    assert_says(&line, &["<objreal>", "ref = 1 is an LPM solid", "<boundaries>"]);
}

/// Bad periodic boundaries (DualSPHysics' `XPeriodicInc*` / `ZPeriodicInc*`
/// keys): one line naming the file, the parameter and what was expected.
#[test]
fn bad_periodic() {
    const P: &str = include_str!("../xml_cases/poiseuille/Poiseuille_Def.xml");
    let key = r#"<parameter key="XPeriodicIncZ" value="0" comment="periodic along x, no shift in z" />"#;
    assert!(P.contains(key));
    for (test, to, says) in [
        (
            "periodic/increment",
            r#"<parameter key="XPeriodicIncZ" value="0.0001" />"#,
            "XPeriodicIncZ = 0.0001: only a zero increment is offered",
        ),
        (
            "periodic/y",
            r#"<parameter key="YPeriodicIncZ" value="0" />"#,
            "YPeriodicIncZ: periodic in y cannot be used in 2D",
        ),
        (
            "periodic/unknown",
            r#"<parameter key="XPeriodic" value="1" />"#,
            "unknown periodic key 'XPeriodic'",
        ),
        (
            "periodic/no_value",
            r#"<parameter key="ZPeriodicIncX" />"#,
            "missing attribute 'value'",
        ),
    ] {
        let text = P.replacen(key, to, 1);
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&at(&input, line_of(&text, to)), says]);
    }
    // A period shorter than three cells of 2h (here two: 0.2 mm against 2h = 75 um).
    let (input, _, line) = gencase_fails("periodic/short", "bad.xml", P, &[("period", "0.0002")]);
    assert_says(
        &line,
        &[
            &input.display().to_string(),
            "XPeriodicInc",
            "period along x (2.0000e-4 m",
            "holds 2 cells of 2h",
            "at least 3",
        ],
    );
    // Periodic keys where no fluid is drawn, and with an LPM solid.
    let solid = edit(r#"<parameter key="TimeMax""#, &format!(r#"{key}<parameter key="TimeMax""#));
    let (_, _, line) = gencase_fails("periodic/no_fluid", "bad.xml", &solid, &[]);
    assert_says(&line, &["XPeriodicIncZ", "the geometry draws no fluid"]);
    let boxc = include_str!("../xml_cases/fsi_momentum/Box_Def.xml");
    let text = boxc.replacen(r#"<parameter key="TimeMax""#, &format!(r#"{key}<parameter key="TimeMax""#), 1);
    let (_, _, line) = gencase_fails("periodic/coupled", "bad.xml", &text, &[]);
    assert_says(&line, &["periodic boundaries with an LPM solid are not offered"]);
}

/// Bad wave paddles (`<special><wavepaddles>`): one line naming the file,
/// the line of the element and what was expected.
#[test]
fn bad_wave_paddles() {
    const W: &str = include_str!("../xml_cases/wavemaker/WavemakerPaddle_Def.xml");
    let order = r#"<waveorder value="1" comment="first order (2 is refused: docs/VALIDATION.md)" />"#;
    let dir = r#"<pistondir x="1" y="0" z="0" />"#;
    let height = r#"<waveheight value="0.0519564304" units_comment="m: Biesel's H for the stroke 0.04 m of the mvrectsinu piston" />"#;
    let depth = r#"<depth value="0.3" units_comment="m" />"#;
    let null = r#"<mvnull id="1" />"#;
    for n in [order, dir, height, depth, null] {
        assert!(W.contains(n), "{n}");
    }
    // (test, replaced, by, the text on the error's line, message)
    for (test, from, to, needle, says) in [
        (
            "paddle/order",
            order,
            r#"<waveorder value="3" />"#,
            "<waveorder",
            "waveorder = 3: expected 1 (first order)",
        ),
        (
            "paddle/second_order",
            order,
            r#"<waveorder value="2" />"#,
            "<waveorder",
            "waveorder = 2: second-order generation (Madsen's correction) is not offered here",
        ),
        (
            "paddle/dir",
            dir,
            r#"<pistondir x="1" y="1" z="0" />"#,
            "<pistondir",
            "expected a direction in the x-z plane",
        ),
        (
            "paddle/height",
            height,
            r#"<waveheight value="-0.1" />"#,
            "<waveheight",
            "waveheight = -0.1 must be positive",
        ),
        (
            "paddle/no_depth",
            depth,
            "",
            "                <piston>",
            "missing child element <depth value>",
        ),
        (
            "paddle/flap",
            "                <piston>",
            "                <flap>",
            "<flap>",
            "flap wave paddles are not offered here",
        ),
        (
            "paddle/moving",
            null,
            r#"<mvrect id="1" duration="1"><vel x="0.1" y="0" z="0" /></mvrect>"#,
            "                <piston>",
            "the group moves by its <objreal>",
        ),
        (
            "paddle/spectrum",
            "            <wavepaddles>",
            "            <wavepaddles><piston_spectrum />",
            "<piston_spectrum",
            "irregular waves (a spectrum) are not offered",
        ),
        (
            "paddle/awas",
            depth,
            &format!("{depth}<awas_zsurf />"),
            "<awas_zsurf",
            "active wave absorption (AWAS) is not offered",
        ),
    ] {
        let mut text = W.replacen(from, to, 1);
        if test == "paddle/flap" {
            text = text.replacen("</piston>", "</flap>", 1);
        }
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&at(&input, line_of(&text, needle)), says]);
    }
    // The paddle's group without a <motion> entry.
    let a = W.find("<motion>").unwrap();
    let b = W.find("</motion>").unwrap() + "</motion>".len();
    let mut text = W.to_string();
    text.replace_range(a..b, "");
    let (input, _, line) = gencase_fails("paddle/no_motion", "bad.xml", &text, &[]);
    assert_says(
        &line,
        &[
            &at(&input, line_of(&text, "                <piston>")),
            "a paddle's particles must be a moving group of <motion>",
        ],
    );
}

/// mDBC input (`xml_cases/poiseuille/PoiseuilleMdbc_Def.xml` edited): each
/// refusal one line naming the file, the line and what was expected.
#[test]
fn bad_mdbc() {
    const P: &str = include_str!("../xml_cases/poiseuille/PoiseuilleMdbc_Def.xml");
    let plane = r#"<normal x="0" y="0" z="1" />"#;
    let slip = r#"<parameter key="SlipMode" value="2" comment="no-slip" />"#;
    assert!(P.contains(plane) && P.contains(slip));
    for (test, from, to, says) in [
        (
            "mdbc/freeslip",
            slip,
            r#"<parameter key="SlipMode" value="3" />"#,
            "SlipMode = 3: free slip is not offered",
        ),
        (
            "mdbc/slip_word",
            slip,
            r#"<parameter key="SlipMode" value="sticky" />"#,
            "SlipMode = 'sticky': expected 1 (vel0), 2 (noslip), 3 (freeslip)",
        ),
        (
            "mdbc/threshold",
            slip,
            r#"<parameter key="MdbcThreshold" value="-1" />"#,
            "MdbcThreshold = -1: expected a kernel sum of at least 0",
        ),
        (
            "mdbc/nopenetration",
            slip,
            r#"<parameter key="NoPenetration" value="1" />"#,
            "NoPenetration = 1: the penetration control",
        ),
        (
            "mdbc/zero_normal",
            plane,
            r#"<normal x="0" y="0" z="0" />"#,
            "the normal is the zero vector",
        ),
        (
            "mdbc/normal_y",
            plane,
            r#"<normal x="0" y="1" z="1" />"#,
            "y must be 0: this version is 2D",
        ),
        (
            "mdbc/mk",
            r#"<boundnormal_plane mkbound="0""#,
            r#"<boundnormal_plane mkbound="7""#,
            "mkbound = '7': no <setmkbound mk=\"7\"> draws walls of group 7",
        ),
        (
            "mdbc/mk_list",
            r#"<boundnormal_plane mkbound="0""#,
            r#"<boundnormal_plane mkbound="0-x""#,
            "mkbound = '0-x': expected the mk of <setmkbound> groups, as a list like 1 or 0,2-4",
        ),
        (
            "mdbc/cylinder",
            r#"<boundnormal_plane mkbound="0""#,
            r#"<boundnormal_cylinder mkbound="0"/><boundnormal_plane mkbound="0""#,
            "<boundnormal_cylinder> is a 3D shape",
        ),
        (
            "mdbc/maxdisth",
            plane,
            r#"<normal x="0" y="0" z="1" /><maxdisth v="-2" />"#,
            "v = -2 must not be negative",
        ),
    ] {
        assert!(P.contains(from), "{test}: {from}");
        let text = P.replacen(from, to, 1);
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&at(&input, line_of(&text, to)), says]);
    }
    // Boundary 2 without normals.
    let bare = {
        // (The case's comment names <special><initialize> too.)
        let a = P.find("            <initialize>").unwrap();
        let b = P.find("</initialize>").unwrap() + "</initialize>".len();
        format!("{}{}", &P[..a], &P[b..])
    };
    let (input, _, line) = gencase_fails("mdbc/no_normals", "bad.xml", &bare, &[]);
    assert_says(
        &line,
        &[
            &input.display().to_string(),
            "Boundary = 2 (mDBC) needs the walls' normals",
            "<boundnormal_plane>",
        ],
    );
}

/// Floating-body input (`xml_cases/floating/FloatingBox_Def.xml` edited):
/// each refusal one line naming the file, the line and what was expected.
#[test]
fn bad_floatings() {
    const F: &str = include_str!("../xml_cases/floating/FloatingBox_Def.xml");
    let head = r#"<floating mkbound="1" rhopbody="${rhob}">"#;
    let omega = r#"<omegaini x="0" y="${wy}" z="0" units_comment="rad/s" />"#;
    let ra = r#"<parameter key="RigidAlgorithm" value="1" comment="SPH forces" />"#;
    let pause = r#"<parameter key="FtPause" value="0" units_comment="s" />"#;
    for (test, from, to, says) in [
        (
            "floating/no_mass",
            head,
            r#"<floating mkbound="1">"#,
            "the body needs its mass: give <massbody value> or rhopbody",
        ),
        (
            "floating/two_masses",
            head,
            r#"<floating mkbound="1" rhopbody="500"><massbody value="3" />"#,
            "give the mass once",
        ),
        (
            "floating/mk",
            head,
            r#"<floating mkbound="5" rhopbody="500">"#,
            "mkbound = 5: no <setmkbound mk=\"5\">",
        ),
        ("floating/density", head, r#"<floating mkbound="1" rhopbody="-500">"#, "rhopbody"),
        (
            "floating/omega_x",
            omega,
            r#"<omegaini x="1" y="0" z="0" />"#,
            "x must be 0: in 2D (x-z) a body turns about y only",
        ),
        (
            "floating/dof",
            omega,
            r#"<translationDOF x="2" y="1" z="1" />"#,
            "x = 2: expected 1 (free) or 0 (fixed)",
        ),
        (
            "floating/rotation_dof",
            omega,
            r#"<rotationDOF x="1" y="0.5" z="1" />"#,
            "y = 0.5: expected 1 (free) or 0 (fixed)",
        ),
        (
            "floating/velini_twice",
            omega,
            r#"<linearvelini x="1" y="0" z="0" />"#,
            "<linearvelini> and <velini> give the same velocity: keep one",
        ),
        (
            "floating/dem",
            ra,
            r#"<parameter key="RigidAlgorithm" value="2" />"#,
            "RigidAlgorithm = 2: the floating bodies move by the SPH forces (1)",
        ),
        (
            "floating/pause",
            pause,
            r#"<parameter key="FtPause" value="-1" />"#,
            "FtPause = -1: expected a time of at least 0 s",
        ),
    ] {
        assert!(F.contains(from), "{test}: {from}");
        let text = F.replacen(from, to, 1);
        let (input, _, line) = gencase_fails(test, "bad.xml", &text, &[]);
        assert_says(&line, &[&at(&input, line_of(&text, to)), says]);
    }
    // A group that floats and follows a <motion>.
    let moving = F.replacen(
        "</casedef>",
        r#"<motion><objreal ref="1"><begin mov="1" start="0" /><mvnull id="1" /></objreal></motion></casedef>"#,
        1,
    );
    let (_, _, line) = gencase_fails("floating/moving", "bad.xml", &moving, &[]);
    assert_says(
        &line,
        &["mkbound = 1: the group moves by <motion>; a group either floats or follows a motion"],
    );
    // <floatings> in a case without fluid.
    let dry = {
        let a = F.find("<setmkfluid").unwrap();
        let b = F.find("<setmkbound mk=\"1\" />").unwrap();
        format!("{}{}", &F[..a], &F[b..])
    };
    let (_, _, line) = gencase_fails("floating/no_fluid", "bad.xml", &dry, &[]);
    assert_says(&line, &["the geometry draws no fluid"]);
}
