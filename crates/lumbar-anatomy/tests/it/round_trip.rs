//! A subject survives a TOML round trip unchanged, including after random edits of its numbers.

use lumbar_anatomy::Subject;
use proptest::prelude::*;

use crate::REFERENCE;

#[test]
fn reference_round_trips() {
    let s = Subject::from_toml_str(REFERENCE).unwrap();
    let text = s.to_toml_string();
    let back = Subject::from_toml_str(&text).unwrap();
    assert_eq!(back, s);
    // And a second trip writes the same text.
    assert_eq!(back.to_toml_string(), text);
}

/// Every numeric literal of the fixture that is not part of a name, with its byte range.
pub(crate) fn numeric_fields(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if !trimmed.starts_with('#')
            && !trimmed.starts_with("source")
            && !trimmed.starts_with("description")
            && !trimmed.starts_with("name")
        {
            // Values after `= ` up to `,`, ` ` or `}`.
            let bytes = line.as_bytes();
            let mut i = 0;
            while i < bytes.len() {
                if bytes[i] == b'=' {
                    let mut j = i + 1;
                    while j < bytes.len() && bytes[j] == b' ' {
                        j += 1;
                    }
                    let start = j;
                    while j < bytes.len()
                        && (bytes[j].is_ascii_digit()
                            || matches!(bytes[j], b'-' | b'.' | b'e' | b'+'))
                    {
                        j += 1;
                    }
                    if j > start
                        && line[start..j].parse::<f64>().is_ok()
                        && !line[..i].trim_end().ends_with("schema")
                    {
                        out.push((offset + start, offset + j));
                    }
                    i = j;
                } else {
                    i += 1;
                }
            }
        }
        offset += line.len();
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Perturb one number of the fixture by a small relative amount: whatever loads must
    /// round-trip exactly.
    #[test]
    fn perturbed_subjects_round_trip(pick in any::<prop::sample::Index>(), scale in 0.9..1.1f64) {
        let fields = numeric_fields(REFERENCE);
        let (a, b) = fields[pick.index(fields.len())];
        let value: f64 = REFERENCE[a..b].parse().unwrap();
        let text = format!("{}{:?}{}", &REFERENCE[..a], value * scale, &REFERENCE[b..]);
        if let Ok(s) = Subject::from_toml_str(&text) {
            let back = Subject::from_toml_str(&s.to_toml_string()).unwrap();
            prop_assert_eq!(back, s);
        }
    }
}
