//! The bad QP files under `fixtures/invalid/qp-*.json` (tools/make_invalid_other.py): each is
//! rejected with the error `fixtures/invalid/qp-expectations.txt` announces
//! (`file: Variant: text`), and every QP file there is listed.

use lumbar_qp::file::{FileError, Format, solve_report};

fn variant(e: &FileError) -> &'static str {
    match e {
        FileError::Json(_) => "Json",
        FileError::Toml(_) => "Toml",
        FileError::Ragged { .. } => "Ragged",
        FileError::Problem(_) => "Problem",
        _ => "unknown",
    }
}

#[test]
fn every_bad_qp_file_gets_its_error() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/invalid");
    let expectations = std::fs::read_to_string(format!("{dir}/qp-expectations.txt")).unwrap();
    let mut listed = Vec::new();
    let mut failures = Vec::new();
    for line in expectations.lines().filter(|l| !l.starts_with('#')) {
        let (name, expect) = line.split_once(": ").unwrap();
        let (want_variant, want_text) = expect.split_once(": ").unwrap();
        let text = std::fs::read_to_string(format!("{dir}/{name}")).unwrap();
        match solve_report(&text, Format::Json) {
            Ok(r) => failures.push(format!("{name}: accepted ({:?})", r.status)),
            Err(e) if variant(&e) != want_variant => {
                failures.push(format!(
                    "{name}: got {} ({e}), expected {want_variant}",
                    variant(&e)
                ));
            }
            Err(e) if !e.to_string().contains(want_text) => {
                failures.push(format!("{name}: message `{e}` lacks `{want_text}`"));
            }
            Err(_) => {}
        }
        listed.push(name.to_owned());
    }
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("qp-") && n.ends_with(".json"))
        .collect();
    files.sort();
    listed.sort();
    assert_eq!(
        files, listed,
        "qp-expectations.txt must list every qp-*.json"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(listed.len() >= 10, "only {} bad QP files", listed.len());
}
