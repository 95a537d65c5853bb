//! Corrupting one numeric field of the reference fixture never panics. NaN and infinity are
//! always rejected; so are negative and zero values in fields that must be positive (areas,
//! lengths, depths, the reaction-fraction limit) and negative weights (a weight of zero is a
//! massless part, which is allowed). Signed fields (coordinates, angles) may legitimately be
//! zero or negative: for them the test asserts a typed error or a valid, finite subject.

use lumbar_anatomy::{AnatomyError, Subject};
use proptest::prelude::*;

use crate::REFERENCE;
use crate::round_trip::numeric_fields;

/// The key of the `key = value` pair that the value at `start` belongs to.
fn key_of(text: &str, start: usize) -> &str {
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..start];
    let eq = before.rfind('=').unwrap();
    let key_start = before[..eq].rfind(['{', ',']).map_or(0, |i| i + 1);
    before[key_start..eq].trim()
}

const POSITIVE_KEYS: [&str; 4] = [
    "area_in2",
    "disc_depth_in",
    "hip_shoulder_length_in",
    "reaction_fraction_limit",
];

const CORRUPTIONS: [&str; 5] = ["nan", "inf", "-inf", "-1.5", "0.0"];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn corrupted_numbers_are_errors_not_panics(pick in any::<prop::sample::Index>(), bad in 0usize..5) {
        let fields = numeric_fields(REFERENCE);
        let (a, b) = fields[pick.index(fields.len())];
        let key = key_of(REFERENCE, a);
        let replacement = CORRUPTIONS[bad];
        let text = format!("{}{}{}", &REFERENCE[..a], replacement, &REFERENCE[b..]);
        let non_finite = bad < 3;
        let must_fail = non_finite
            || POSITIVE_KEYS.contains(&key)
            || (key == "weight_lb" && replacement == "-1.5");
        match Subject::from_toml_str(&text) {
            Err(e @ (AnatomyError::NonFinite { .. } | AnatomyError::OutOfRange { .. })) => {
                // Range errors about this field name it; a moved point may instead make two
                // centres of rotation coincide, which names the level.
                let message = e.to_string();
                prop_assert!(message.contains(key) || message.contains("center_of_rotation"),
                    "error for `{}` = {} does not name it: {}", key, replacement, message);
            }
            Err(_) => prop_assert!(!non_finite, "a non-finite `{}` must be a NonFinite error", key),
            Ok(s) => {
                prop_assert!(!must_fail, "`{}` = {} was accepted", key, replacement);
                prop_assert!(s.points().iter().all(|p| p.upright.is_finite()));
            }
        }
    }
}
