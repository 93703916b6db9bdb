//! `lpmsph-validate RUNDIR`: measures one finished run against the references
//! its case declares in `<validation>` (the same code as `lpmsph-study`, for a
//! run made by hand or by a batch job), prints one line per reference and
//! writes `RUNDIR/Validation.csv`.
//!
//! Exit status, for shell pipelines and batch jobs:
//! - 0: every reference was measured, and each one with a `tolerance` is
//!   within it;
//! - 2: a reference is outside its tolerance or could not be measured (the
//!   table says which and why); `Validation.csv` is still written;
//! - 1: nothing measured: no case, no `<validation>`, or the run did not
//!   complete (`Run.summary` missing or not `status completed`); one line
//!   `lpmsph-validate: error: ...` on stderr.

use clap::Parser;
use lpmsph::case::{read_case, Reference};
use lpmsph_postprocess::study::{measure_all, summary, summary_value, Measured};
use std::path::PathBuf;
use std::process::ExitCode;

/// A run against the references of its case's `<validation>`.
#[derive(Parser, Debug)]
#[command(
    version,
    about = "Measures a finished run against the references of its case's <validation> (exit 0: all within tolerance, 2: one is not, 1: error)"
)]
struct Args {
    /// Run directory (holds Run.summary and data/Part_*.bin).
    rundir: PathBuf,
    /// Directory written by gencase (default: RUNDIR).
    #[arg(long)]
    case: Option<PathBuf>,
    /// Output CSV (default: RUNDIR/Validation.csv).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The verdict on one reference.
fn verdict(r: &Reference, m: &Result<Measured, String>) -> (&'static str, bool) {
    match m.as_ref().map(|m| m.within(r.tolerance)) {
        Err(_) => ("not measured", false),
        Ok(Some(true)) => ("pass", true),
        Ok(Some(false)) => ("FAIL", false),
        Ok(None) => ("(no tolerance)", true),
    }
}

/// CSV cell: commas would split it.
fn cell(s: &str) -> String {
    s.replace(',', ";")
}

/// The CSV of the measured references.
fn csv_text(refs: &[Reference], measured: &[Result<Measured, String>]) -> String {
    let mut s = String::from("reference,quantity,measured,target,error [-],worst_at,samples,tolerance [-],result,source\n");
    for (r, m) in refs.iter().zip(measured) {
        let tol = r.tolerance.map(|t| t.to_string()).unwrap_or_default();
        let (word, _) = verdict(r, m);
        let cells = match m {
            Ok(m) => {
                let (at, n) = m.worst_at.map(|(x, n)| (format!("{x:.6e}"), n.to_string())).unwrap_or_default();
                format!("{:.6e},{:.6e},{:+.6e},{at},{n},{tol},{word}", m.value, m.target, m.error)
            }
            Err(e) => format!(",,,,,{tol},{word}: {}", cell(e)),
        };
        s.push_str(&format!("{},{},{cells},{}\n", cell(&r.name), r.quantity.keyword(), cell(&r.source)));
    }
    s
}

/// Measures the run; `Ok(true)` when every reference passes.
fn run(a: &Args) -> Result<bool, String> {
    let case_dir = a.case.clone().unwrap_or_else(|| a.rundir.clone());
    let case_file = case_dir.join("case.xml");
    if !case_file.exists() {
        return Err(format!(
            "{}: not found (expected a directory written by gencase)",
            case_file.display()
        ));
    }
    let case = read_case(&case_file, &[]).map_err(|e| e.to_string())?;
    if case.references.is_empty() {
        return Err(format!(
            "{}: the case has no <validation> references: nothing to measure",
            case_file.display()
        ));
    }
    // A run that stopped (or is still going) must not look validated.
    let s = summary(&a.rundir)?;
    match summary_value(&s, "status").as_deref() {
        Some("completed") => {}
        other => {
            return Err(format!(
                "{}: status '{}', expected 'completed': the run did not finish, nothing measured",
                a.rundir.join("Run.summary").display(),
                other.unwrap_or("missing")
            ))
        }
    }
    let measured = measure_all(&case.references, &a.rundir, &case_dir);
    let width = case.references.iter().map(|r| r.name.len()).max().unwrap_or(0);
    let qwidth = case.references.iter().map(|r| r.quantity.keyword().len()).max().unwrap_or(0);
    let mut all = true;
    for (r, m) in case.references.iter().zip(&measured) {
        let (word, ok) = verdict(r, m);
        all &= ok;
        let tol = match r.tolerance.map(|t| 100.0 * t) {
            Some(t) if t >= 0.01 => format!("{t:.2} %"),
            Some(t) => format!("{t:.1e} %"),
            None => "-".into(),
        };
        match m {
            Ok(m) => {
                let at = m
                    .worst_at
                    .map(|(x, n)| format!(" (worst at {x:.4e} of {n} samples)"))
                    .unwrap_or_default();
                lpmsph::say!(
                    "{:width$}  {:qwidth$}  measured {:.6e}  reference {:.6e}  error {:+.3} %  tolerance {tol}  {word}{at}",
                    r.name,
                    r.quantity.keyword(),
                    m.value,
                    m.target,
                    100.0 * m.error
                );
            }
            Err(e) => lpmsph::say!("{:width$}  {:qwidth$}  {word}: {e}", r.name, r.quantity.keyword()),
        }
    }
    let out = a.out.clone().unwrap_or_else(|| a.rundir.join("Validation.csv"));
    lpmsph_postprocess::write_text(&out, &csv_text(&case.references, &measured))?;
    lpmsph::say!(
        "wrote {}; {}",
        out.display(),
        if all {
            "every reference within its tolerance"
        } else {
            "NOT every reference within its tolerance"
        }
    );
    Ok(all)
}

fn main() -> ExitCode {
    let a = Args::parse();
    match run(&a) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(2),
        Err(e) => lpmsph_postprocess::finish("lpmsph-validate", Err(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lpmsph::case::{Quantity, Target};

    fn reference(tolerance: Option<f64>) -> Reference {
        Reference {
            name: "t, first".into(),
            quantity: Quantity::FirstFractureTime,
            target: Target::Value(0.1),
            tolerance,
            source: "paper, Fig. 1".into(),
            line: 1,
        }
    }

    fn measured(value: f64) -> Result<Measured, String> {
        Ok(Measured {
            value,
            target: 0.1,
            error: value / 0.1 - 1.0,
            worst_at: None,
        })
    }

    #[test]
    fn verdicts_follow_the_tolerance() {
        assert_eq!(verdict(&reference(Some(0.25)), &measured(0.12)), ("pass", true));
        assert_eq!(verdict(&reference(Some(0.25)), &measured(0.13)), ("FAIL", false));
        assert_eq!(verdict(&reference(None), &measured(0.5)), ("(no tolerance)", true));
        assert_eq!(
            verdict(&reference(None), &Err("no particle failed".into())),
            ("not measured", false)
        );
    }

    #[test]
    fn csv_keeps_one_row_per_reference_and_no_stray_commas() {
        let refs = [reference(Some(0.25)), reference(None)];
        let text = csv_text(&refs, &[measured(0.13), Err("a, b".into())]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        let n = lines[0].split(',').count();
        assert!(lines.iter().all(|l| l.split(',').count() == n), "{text}");
        assert!(
            lines[1].contains(",FAIL,") && lines[1].starts_with("t; first,first_fracture_time,1.3"),
            "{}",
            lines[1]
        );
        assert!(lines[2].contains("not measured: a; b"), "{}", lines[2]);
    }
}
