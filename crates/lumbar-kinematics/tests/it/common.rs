//! Shared fixtures: the reference subject, and random subjects made by editing its level table.

use lumbar_anatomy::{Level, Subject};
use lumbar_geom::{Angle, Point2};
use proptest::prelude::*;

pub(crate) const REFERENCE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/subjects/reference.toml"
));

/// The ALPHA_0 values of Table 8.1, in degrees.
pub(crate) const TABLE_8_1_ALPHA0_DEG: [f64; 7] = [8.0, 12.0, 15.5, 29.0, 38.5, 46.25, 48.0];

pub(crate) fn reference() -> Subject {
    Subject::from_toml_str(REFERENCE).unwrap()
}

pub(crate) fn deg(d: f64) -> Angle {
    Angle::from_degrees(d)
}

/// One level's upright numbers, as written in a subject file (file coordinates: origin at the
/// file's own origin, the loader moves it to the hip).
#[derive(Clone, Debug)]
pub(crate) struct LevelEdit {
    pub(crate) x_in: f64,
    pub(crate) y_in: f64,
    pub(crate) gamma_deg: f64,
    pub(crate) dwi_deg: f64,
    pub(crate) dwt_deg: f64,
}

/// The reference subject with its level table replaced (L1/L2 first).
pub(crate) fn subject_with_levels(levels: &[LevelEdit; 5]) -> Subject {
    let mut doc: toml::Table = toml::from_str(REFERENCE).unwrap();
    let table = doc.get_mut("level").unwrap().as_array_mut().unwrap();
    for (entry, edit) in table.iter_mut().zip(levels) {
        let entry = entry.as_table_mut().unwrap();
        let mut c = toml::Table::new();
        c.insert("x_in".into(), edit.x_in.into());
        c.insert("y_in".into(), edit.y_in.into());
        entry.insert("center_of_rotation".into(), c.into());
        entry.insert("disc_inclination_deg".into(), edit.gamma_deg.into());
        entry.insert("wedge_initial_deg".into(), edit.dwi_deg.into());
        entry.insert("wedge_terminal_deg".into(), edit.dwt_deg.into());
    }
    Subject::from_toml_str(&toml::to_string(&doc).unwrap()).unwrap()
}

/// A random lumbar spine: L5/S1 near the file origin, each centre 0.9-1.8 in above the one
/// below it, leaning up to 25 deg either way from the vertical (a lordosis, a kyphosis or a
/// zigzag); random GAMMA, DWI, DWT within the ranges subject files allow.
pub(crate) fn random_subject() -> impl Strategy<Value = Subject> {
    let segment = (0.9..1.8f64, -25.0..25.0f64);
    let angles = (-35.0..35.0f64, 0.0..10.0f64, -8.0..6.0f64);
    (
        (-1.0..1.0f64, -1.0..1.0f64),
        proptest::array::uniform4(segment),
        proptest::array::uniform5(angles),
    )
        .prop_map(|((x5, y5), segments, angles)| {
            // segments[0] is L5/S1 -> L4/L5, ..., segments[3] is L2/L3 -> L1/L2.
            let mut xy = [(0.0, 0.0); 5]; // L1/L2 first
            xy[4] = (x5, y5);
            for (k, (len, lean_deg)) in segments.iter().enumerate() {
                let (s, c) = lean_deg.to_radians().sin_cos();
                let (bx, by) = xy[4 - k];
                xy[3 - k] = (bx - len * s, by + len * c); // lean > 0 is anterior (-x)
            }
            let levels: [LevelEdit; 5] = std::array::from_fn(|i| LevelEdit {
                x_in: xy[i].0,
                y_in: xy[i].1,
                gamma_deg: angles[i].0,
                dwi_deg: angles[i].1,
                dwt_deg: angles[i].2,
            });
            subject_with_levels(&levels)
        })
}

/// The upright centres, L1/L2 first.
pub(crate) fn upright_centres(subject: &Subject) -> [Point2; 5] {
    Level::ALL.map(|l| subject.levels()[l].center_of_rotation)
}

#[track_caller]
pub(crate) fn assert_close(a: Point2, b: Point2, tol_in: f64, what: &str) {
    let d = a.distance(b);
    assert!(
        d <= tol_in,
        "{what}: {a:?} vs {b:?}, {d:e} in apart (tolerance {tol_in:e} in)"
    );
}
