//! `lumbar draw subject`.

use crate::{assert_bad_input, lumbar, text};

#[test]
fn draws_the_reference_subject() {
    let dir = std::env::temp_dir().join(format!("lumbar-draw-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_path = dir.join("subject.svg");
    let out = lumbar(&[
        "draw",
        "subject",
        "--subject",
        "fixtures/subjects/reference.toml",
        "--out",
        out_path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let svg = std::fs::read_to_string(&out_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for label in [
        "psoas_pelvic_brim",
        "L5/S1",
        "midline ligament",
        "1 erector_spinae",
    ] {
        assert!(svg.contains(label), "the drawing lacks `{label}`");
    }
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_subject_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("lumbar-draw-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_path = dir.join("subject.svg");
    let out = lumbar(&[
        "draw",
        "subject",
        "--subject",
        "fixtures/invalid/subject-nan-coordinate.toml",
        "--out",
        out_path.to_str().unwrap(),
    ]);
    assert_bad_input(&out, "x_in");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
