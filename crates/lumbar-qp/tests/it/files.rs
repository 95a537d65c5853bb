//! The file format (a contract) and the report.

use crate::common::{random_shape, thesis_shape};
use lumbar_qp::file::{self, FileError, Format, ReportStatus};
use lumbar_qp::{ActiveSetSolver, QpError, Settings};

#[test]
fn problems_round_trip_through_json_and_toml_exactly() {
    for seed in 0..50 {
        let p = if seed % 2 == 0 {
            thesis_shape(seed, true, true).problem()
        } else {
            random_shape(seed, 6, 2, 5, true).problem()
        };
        for format in [Format::Json, Format::Toml] {
            let text = file::problem_to_string(&p, format).unwrap();
            let back = file::problem_from_str(&text, format).unwrap();
            assert_eq!(back, p, "{format:?}\n{text}");
        }
    }
}

const EXAMPLE: &str = r#"{
  "n": 2,
  "hessian": [[2.0, 0.0], [0.0, 2.0]],
  "linear": [-2.0, -5.0],
  "constant": 1.0,
  "inequalities": {"matrix": [[-1.0, -2.0]], "lower": [-4.0]},
  "bounds": {"lower": [0.0, null], "upper": [null, null]}
}"#;

#[test]
fn the_report_has_the_contract_keys_in_order() {
    let report = file::solve_report(EXAMPLE, Format::Json).unwrap();
    assert_eq!(report.status, ReportStatus::Optimal);
    let json = report.to_json_string().unwrap();
    let keys: Vec<&str> = [
        "\"status\"",
        "\"x\"",
        "\"objective\"",
        "\"iterations\"",
        "\"multipliers\"",
        "\"working_set\"",
        "\"kkt\"",
    ]
    .into_iter()
    .collect();
    let positions: Vec<usize> = keys
        .iter()
        .map(|k| {
            json.find(k)
                .unwrap_or_else(|| panic!("{k} missing in {json}"))
        })
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{json}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["status"], "optimal");
    assert!((v["x"][0].as_f64().unwrap() - 0.6).abs() < 1e-12);
    assert!((v["objective"].as_f64().unwrap() - (0.36 + 2.89 - 1.2 - 8.5 + 1.0)).abs() < 1e-12);
    assert_eq!(v["working_set"][0]["inequality"], 0);
    assert!((v["multipliers"]["inequalities"][0].as_f64().unwrap() - 0.8).abs() < 1e-12);
    // TOML report too (no nulls there)
    assert!(
        report
            .to_toml_string()
            .unwrap()
            .contains("status = \"optimal\"")
    );
}

/// `Report::to_string_as` writes the format it is asked for: EXAMPLE's optimum, worked by
/// hand (the projection of the unconstrained minimiser (1, 2.5) onto x0 + 2 x1 = 4 is
/// (0.6, 1.7), with multiplier 0.8 on the row), read back from the JSON text by serde_json
/// and from the TOML text by the toml crate.
#[test]
fn the_report_is_written_in_the_format_asked_for() {
    let report = file::solve_report(EXAMPLE, Format::Json).unwrap();
    let close = |v: f64, want: f64| (v - want).abs() < 1e-12;
    let json: serde_json::Value =
        serde_json::from_str(&report.to_string_as(Format::Json).unwrap()).unwrap();
    assert_eq!(json["status"], "optimal");
    assert!(close(json["x"][0].as_f64().unwrap(), 0.6), "{json}");
    assert!(close(json["x"][1].as_f64().unwrap(), 1.7), "{json}");
    let text = report.to_string_as(Format::Toml).unwrap();
    let toml: toml::Table = text.parse().unwrap();
    assert_eq!(toml["status"].as_str(), Some("optimal"), "{text}");
    let x = toml["x"].as_array().unwrap();
    assert!(close(x[0].as_float().unwrap(), 0.6), "{text}");
    assert!(close(x[1].as_float().unwrap(), 1.7), "{text}");
    let l = toml["multipliers"]["inequalities"].as_array().unwrap();
    assert!(close(l[0].as_float().unwrap(), 0.8), "{text}");
}

#[test]
fn toml_problems_use_inf_for_absent_bounds() {
    let toml_text = r#"
n = 2
hessian = [[2.0, 0.0], [0.0, 2.0]]
linear = [-2.0, -5.0]
constant = 1.0
[inequalities]
matrix = [[-1.0, -2.0]]
lower = [-4.0]
[bounds]
lower = [0.0, -inf]
upper = [inf, inf]
"#;
    let a = file::problem_from_toml(toml_text).unwrap();
    let b = file::problem_from_json(EXAMPLE).unwrap();
    assert_eq!(a, b);
}

#[test]
fn infeasible_and_nonconvex_problems_are_reports_not_errors() {
    let infeasible = r#"{"n": 1, "hessian": [[1]], "linear": [0], "inequalities": {"matrix": [[1], [-1]], "lower": [1, 0]}}"#;
    let r = file::solve_report(infeasible, Format::Json).unwrap();
    assert_eq!(r.status, ReportStatus::Infeasible);
    let json = r.to_json_string().unwrap();
    assert!(
        json.contains("\"x\": null") && json.contains("\"conflicting\""),
        "{json}"
    );
    let indefinite = r#"{"n": 2, "hessian": [[1, 2], [2, 1]], "linear": [0, 0]}"#;
    assert_eq!(
        file::solve_report(indefinite, Format::Json).unwrap().status,
        ReportStatus::NotPositiveDefinite
    );
}

#[test]
fn bad_files_are_typed_errors() {
    let unknown = r#"{"n": 1, "hessian": [[1]], "linear": [0], "hesian": 1}"#;
    let err = file::problem_from_json(unknown).unwrap_err();
    assert!(
        matches!(err, FileError::Json(_)) && err.to_string().contains("hesian"),
        "{err}"
    );
    let ragged = r#"{"n": 2, "hessian": [[1, 0], [0]], "linear": [0, 0]}"#;
    assert!(matches!(
        file::problem_from_json(ragged).unwrap_err(),
        FileError::Ragged {
            field: "hessian",
            row: 1,
            got: 1,
            expected: 2
        }
    ));
    let wrong_n = r#"{"n": 3, "hessian": [[1, 0], [0, 1]], "linear": [0, 0]}"#;
    assert!(matches!(
        file::problem_from_json(wrong_n).unwrap_err(),
        FileError::Problem(QpError::DimensionMismatch {
            field: "linear",
            ..
        })
    ));
    let crossed =
        r#"{"n": 1, "hessian": [[1]], "linear": [0], "bounds": {"lower": [2], "upper": [1]}}"#;
    assert!(matches!(
        file::problem_from_json(crossed).unwrap_err(),
        FileError::Problem(QpError::BoundsCrossed { .. })
    ));
    let nan_toml = "n = 1\nhessian = [[1.0]]\nlinear = [nan]\n";
    assert!(matches!(
        file::problem_from_toml(nan_toml).unwrap_err(),
        FileError::Problem(QpError::NonFinite {
            field: "linear",
            ..
        })
    ));
    assert!(matches!(
        file::problem_from_toml("n = 1\nhessian = [[1.0]]\n").unwrap_err(),
        FileError::Toml(_)
    ));
}

#[test]
fn a_saved_problem_replays_to_the_same_answer() {
    let p = thesis_shape(3, true, false).problem();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    s.solve(&p).unwrap();
    let x: Vec<f64> = s.x().iter().copied().collect();
    let replay = file::solve_report(&file::problem_to_json(&p).unwrap(), Format::Json).unwrap();
    assert_eq!(replay.x.unwrap(), x);
}

/// A reader past the cap stops one byte past it, whatever follows (here an endless stream of
/// spaces, which JSON would otherwise skip for ever).
#[test]
fn a_problem_file_past_its_cap_stops_at_the_cap() {
    let endless = std::io::repeat(b' ');
    let e = file::problem_from_reader(endless, Format::Json).unwrap_err();
    assert!(matches!(e, FileError::TooLarge), "{e}");
    assert!(e.to_string().contains("64 MiB"), "{e}");
    let e = file::solve_report_from_reader(&b"{\"n\": \xff}"[..], Format::Json).unwrap_err();
    assert!(matches!(e, FileError::NotText), "{e}");
    let with_bom = format!("\u{feff}{EXAMPLE}");
    let r = file::solve_report_from_reader(with_bom.as_bytes(), Format::Json).unwrap();
    assert_eq!(r.status, ReportStatus::Optimal);
}

/// No message echoes more than 80 characters of a token.
#[test]
fn a_long_unknown_field_is_clipped_in_the_message() {
    let long = "k".repeat(5_000);
    let text = format!("{{\"n\": 1, \"{long}\": 1}}");
    let e = file::problem_from_str(&text, Format::Json)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("{}\u{2026} (5000 characters)", "k".repeat(80))),
        "{e}"
    );
    assert!(!e.contains(&"k".repeat(81)), "{e}");
    let toml = format!("n = 1\n{long} = 1\n");
    let e = file::problem_from_str(&toml, Format::Toml)
        .unwrap_err()
        .to_string();
    assert!(!e.contains(&"k".repeat(81)), "{e}");
}
