//! The same inputs give byte-identical outputs across runs (the thread-count half of it, for
//! sweeps, is `sweep::output_is_byte_identical_whatever_the_thread_count`).

use crate::{lumbar, text};

#[track_caller]
fn stdout_of(args: &[&str]) -> Vec<u8> {
    let out = lumbar(args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(!out.stdout.is_empty());
    out.stdout
}

#[test]
fn the_same_inputs_give_byte_identical_outputs_across_runs() {
    let solve = [
        "solve",
        "--subject",
        "fixtures/subjects/reference.toml",
        "--load-lb",
        "25",
        "--flexion-deg",
        "40",
        "--alpha0-deg",
        "46.25",
        "--weights",
        "0.1,0.23,0.2,1,1",
        "--t-lim-lb",
        "130",
        "--format",
        "json",
    ];
    let commands: [&[&str]; 4] = [
        &solve,
        &["reproduce", "fig-8-5", "--format", "json"],
        &["reproduce", "table-8-1", "--format", "json"],
        &[
            "pose",
            "--subject",
            "fixtures/subjects/reference.toml",
            "--alpha0-deg",
            "29",
            "--flexion-deg",
            "35",
            "--format",
            "json",
        ],
    ];
    for args in commands {
        let first = stdout_of(args);
        assert_eq!(first, stdout_of(args), "{args:?}");
    }
    // A QP exported and solved twice: the same report, byte for byte.
    let mut export = solve.to_vec();
    export[0] = "export-qp";
    export.truncate(export.len() - 2);
    let qp = stdout_of(&export);
    assert_eq!(qp, stdout_of(&export));
    let path = std::env::temp_dir().join(format!("lumbar-determinism-{}.json", std::process::id()));
    std::fs::write(&path, &qp).unwrap();
    let p = path.to_str().unwrap();
    let report = stdout_of(&["qp", "solve", p, "--format", "json"]);
    assert_eq!(report, stdout_of(&["qp", "solve", p, "--format", "json"]));
    assert!(text(&report).contains("\"status\": \"optimal\""));
}
