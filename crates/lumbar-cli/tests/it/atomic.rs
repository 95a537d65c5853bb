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

/// The sweep the signal tests interrupt: 7,171 points, points.json about 10 MB, so that each
/// result file spends tens of milliseconds as a temporary file.
const BIG_SWEEP: [&str; 11] = [
    "sweep",
    "--subject",
    "fixtures/subjects/reference.toml",
    "--loads-lb",
    "0:400:4",
    "--angles-deg",
    "0:70:1",
    "--alpha0-deg",
    "29",
    "--weights",
    "0.0555,0.0555,0.0625,1,1",
];

/// Starts the big sweep into `dir` and sends `signal` (a `kill -s` name) as soon as a temporary
/// result file appears, that is, while a result file is being written. Returns the run's
/// output and the temporary file seen, or `None` if the run ended before one was seen.
fn interrupt_while_writing(dir: &Path, signal: &str) -> Option<(std::process::Output, String)> {
    use std::process::{Command, Stdio};
    let mut args = BIG_SWEEP.to_vec();
    args.extend(["--out", dir.to_str().unwrap()]);
    let child = Command::new(env!("CARGO_BIN_EXE_lumbar"))
        .args(&args)
        .current_dir(crate::root())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id().to_string();
    let start = std::time::Instant::now();
    let seen = loop {
        let tmp = std::fs::read_dir(dir).ok().and_then(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .find(|n| n.contains(".tmp-"))
        });
        if let Some(t) = tmp {
            let status = Command::new("kill")
                .args(["-s", signal, &pid])
                .status()
                .unwrap();
            assert!(status.success(), "kill -s {signal} {pid}");
            break Some(t);
        }
        if start.elapsed() > std::time::Duration::from_secs(120) {
            break None;
        }
        std::thread::yield_now();
    };
    let out = child.wait_with_output().unwrap();
    seen.map(|t| (out, t))
}

/// The big sweep run to its end, into a fresh directory named after `name`.
fn clean_big_sweep(name: &str) -> PathBuf {
    let good = fresh(name);
    let mut args = BIG_SWEEP.to_vec();
    args.extend(["--out", good.to_str().unwrap()]);
    let out = lumbar(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    good
}

/// Every file in `dir` whose name is a result's is byte-identical to the clean run's.
fn assert_whole(dir: &Path, good: &Path) {
    for name in entries(dir).iter().filter(|n| !n.starts_with('.')) {
        assert_eq!(
            std::fs::read(dir.join(name)).unwrap(),
            std::fs::read(good.join(name)).unwrap(),
            "{name} differs from the clean run's"
        );
    }
}

/// Interrupts the big sweep until a signal lands while a file is being written (the run may
/// finish first on a fast machine: up to 10 tries), and returns what the run left.
fn interrupted(name: &str, signal: &str) -> (PathBuf, std::process::Output, String) {
    for attempt in 0..10 {
        let dir = fresh(&format!("{name}-{attempt}"));
        if let Some((out, tmp)) = interrupt_while_writing(&dir, signal) {
            if out.status.success() {
                // The signal came after the last rename, as the process exited.
                continue;
            }
            return (dir, out, tmp);
        }
    }
    panic!("10 runs of the sweep ended before a SIG{signal} could land while it wrote");
}

#[test]
fn a_sweep_interrupted_while_writing_removes_its_temporary_files_and_leaves_no_partial_file() {
    let good = clean_big_sweep("signal-good");
    for signal in ["INT", "TERM", "HUP"] {
        let (dir, out, tmp) = interrupted(&format!("sig{signal}"), signal);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "SIG{signal}: {stderr}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        let left = entries(&dir);
        assert!(
            left.iter().all(|n| !n.contains(".tmp-")),
            "SIG{signal} while {tmp} was written left a temporary file: {left:?}"
        );
        // The file being written when the signal came is absent, or whole if its rename won.
        assert_whole(&dir, &good);
        let _ = std::fs::remove_dir_all(&dir);
    }
    let _ = std::fs::remove_dir_all(&good);
}

#[test]
fn a_sweep_killed_while_writing_leaves_no_partial_file_under_a_result_name() {
    let good = clean_big_sweep("kill-good");
    let (dir, out, tmp) = interrupted("sigkill", "KILL");
    assert_eq!(out.status.code(), None, "killed by the signal");
    // SIGKILL cannot be caught: the file being written may stay behind as a hidden temporary
    // file (docs/reliability.md), but every file under a result's name is whole.
    assert_whole(&dir, &good);
    for name in entries(&dir) {
        assert!(
            !name.starts_with('.') || name.contains(".tmp-"),
            "{name} (seen while writing: {tmp})"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&good);
}
