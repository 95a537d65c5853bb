//! The corpus of bad subject files under `fixtures/invalid/subject-*.toml`: each one is
//! rejected with the error its first line announces (`# expect: Variant: text in the message`).

use lumbar_anatomy::{AnatomyError, Subject};

fn variant(e: &AnatomyError) -> &'static str {
    match e {
        AnatomyError::Toml(_) => "Toml",
        AnatomyError::UnsupportedSchema { .. } => "UnsupportedSchema",
        AnatomyError::NonFinite { .. } => "NonFinite",
        AnatomyError::OutOfRange { .. } => "OutOfRange",
        AnatomyError::UnknownName { .. } => "UnknownName",
        AnatomyError::DuplicateName { .. } => "DuplicateName",
        AnatomyError::LevelTable { .. } => "LevelTable",
        AnatomyError::ZeroLengthStrand { .. } => "ZeroLengthStrand",
        AnatomyError::LevelNotCrossed { .. } => "LevelNotCrossed",
        AnatomyError::NoLevels { .. } => "NoLevels",
        AnatomyError::MuscleWithoutStrand { .. } => "MuscleWithoutStrand",
        AnatomyError::EmptyGroup { .. } => "EmptyGroup",
        AnatomyError::LigamentPattern { .. } => "LigamentPattern",
        AnatomyError::LigamentLeverArm { .. } => "LigamentLeverArm",
        _ => "unknown",
    }
}

#[test]
fn every_bad_subject_file_gets_its_error() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/invalid");
    let mut checked = 0;
    let mut failures = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !(name.starts_with("subject-") && name.ends_with(".toml")) {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{name}: first line must be `# expect: Variant: text`"));
        let (want_variant, want_text) = expect.split_once(": ").unwrap();
        match Subject::from_toml_str(&text) {
            Ok(_) => failures.push(format!("{name}: accepted, expected {want_variant}")),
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
        checked += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked >= 20, "only {checked} bad subject files found");
}
