//! Result files are written atomically (a temporary file in the same directory, then a rename):
//! a run that fails half-way through its files leaves every file it wrote complete, the one it
//! failed on untouched, and no temporary file. The failure is made by a directory standing
//! where the second result file goes (the tests run as root, so a read-only directory would
//! not stop them).

use std::path::{Path, PathBuf};

use crate::{lumbar, text};

fn fresh(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumbar-atomic-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `args --out DIR` with `blocked` a directory inside DIR; returns DIR and a clean run's.
fn fail_on(name: &str, args: &[&str], blocked: &str) -> (PathBuf, PathBuf) {
    let good = fresh(&format!("{name}-good"));
    let mut all = args.to_vec();
    all.extend(["--out", good.to_str().unwrap()]);
    let out = lumbar(&all);
    assert!(out.status.success(), "{}", text(&out.stderr));

    let bad = fresh(name);
    std::fs::create_dir(bad.join(blocked)).unwrap();
    let mut all = args.to_vec();
    all.extend(["--out", bad.to_str().unwrap()]);
    let out = lumbar(&all);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write") && stderr.contains(blocked),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    let left = entries(&bad);
    assert!(
        left.iter().all(|n| !n.contains(".tmp-")),
        "a temporary file is left: {left:?}"
    );
    // The blocking directory is as it was: empty, not replaced by a partial file.
    assert!(bad.join(blocked).is_dir());
    assert!(entries(&bad.join(blocked)).is_empty());
    (bad, good)
}

#[test]
fn a_reproduce_run_failing_on_its_second_file_leaves_no_partial_file() {
    let args = ["reproduce", "fig-8-5", "--format", "csv"];
    let (bad, good) = fail_on("fig-8-5", &args, "fig-8-5.csv");
    // The first file was written whole; the third was never started.
    assert_eq!(entries(&bad), ["fig-8-5.csv", "fig-8-5.json"]);
    assert_eq!(
        std::fs::read(bad.join("fig-8-5.json")).unwrap(),
        std::fs::read(good.join("fig-8-5.json")).unwrap()
    );
}

#[test]
fn a_sweep_failing_on_one_of_its_files_leaves_no_partial_file() {
    let args = [
        "sweep",
        "--subject",
        "fixtures/subjects/reference.toml",
        "--loads-lb",
        "0:100:50",
        "--angles-deg",
        "0:40:20",
        "--alpha0-deg",
        "29",
        "--weights",
        "0.0555,0.0555,0.0625,1,1",
        "--threads",
        "2",
    ];
    let (bad, good) = fail_on("sweep", &args, "points.json");
    // points.csv is written beside points.json: whole if it is there at all; no SVG follows.
    let left = entries(&bad);
    assert!(
        left == ["points.csv", "points.json"] || left == ["points.json"],
        "{left:?}"
    );
    if left.len() == 2 {
        assert_eq!(
            std::fs::read(bad.join("points.csv")).unwrap(),
            std::fs::read(good.join("points.csv")).unwrap()
        );
    }
}
