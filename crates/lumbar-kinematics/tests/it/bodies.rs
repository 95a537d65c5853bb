//! The body-motion rules: vertebrae follow their inferior endplates, the thorax follows the
//! hip-shoulder line carried by L1, the pelvis moves only in hip flexion; and what the
//! vertebra rule costs at the superior joint.

use lumbar_anatomy::{Body, Level, Subject};
use lumbar_geom::{Angle, Point2, Vec2};
use lumbar_kinematics::flex;

use crate::common::{
    LevelEdit, TABLE_8_1_ALPHA0_DEG, assert_close, deg, reference, subject_with_levels,
};

/// The flexion angles checked: the thesis's eight images and some in between.
fn alphas() -> impl Iterator<Item = f64> {
    (0..=36).map(|k| 2.5 * f64::from(k))
}

/// The rotation the superior-endplate rule gives vertebra `body` (L2..L5): the change of the
/// lower endplate of the disc above it, `(DA + DW) - (GAMMA + DWI)` at the level above.
fn superior_rule(s: &Subject, p: &lumbar_kinematics::Posture, body: Body) -> Angle {
    let above = body.vertebra_level().unwrap().above().unwrap();
    let g = &s.levels()[above];
    (p.disc_inclination(above) + p.disc_wedge(above)) - (g.disc_inclination + g.wedge_initial)
}

#[test]
fn on_the_reference_subject_both_endplate_rules_agree() {
    // tools/build_reference_subject.py chose DWT so that each of L2..L5 keeps its vertebral
    // wedge: then the inferior and superior endplates turn alike at every angle.
    let s = reference();
    for a0 in TABLE_8_1_ALPHA0_DEG {
        for a in alphas() {
            let p = flex(&s, deg(a0), deg(a)).unwrap();
            for body in [Body::L2, Body::L3, Body::L4, Body::L5] {
                let inferior = p.body_motion(body).rotation();
                let superior = superior_rule(&s, &p, body);
                assert!(
                    (inferior - superior).degrees().abs() < 1e-12,
                    "{body} at ALPHA = {a}, ALPHA_0 = {a0}: {} vs {} deg",
                    inferior.degrees(),
                    superior.degrees()
                );
            }
        }
    }
}

fn reference_levels() -> [LevelEdit; 5] {
    let s = reference();
    // File coordinates: the loader moved the origin to the hip; move it back.
    let doc: toml::Table = toml::from_str(crate::common::REFERENCE).unwrap();
    let hip = &doc["frame"]["hip_joint_centre"];
    let hip_in_file = Point2::new(
        hip["x_in"].as_float().unwrap(),
        hip["y_in"].as_float().unwrap(),
    );
    Level::ALL.map(|l| {
        let g = &s.levels()[l];
        LevelEdit {
            x_in: g.center_of_rotation.x + hip_in_file.x,
            y_in: g.center_of_rotation.y + hip_in_file.y,
            gamma_deg: g.disc_inclination.degrees(),
            dwi_deg: g.wedge_initial.degrees(),
            dwt_deg: g.wedge_terminal.degrees(),
        }
    })
}

#[test]
fn the_rules_differ_when_the_vertebral_wedge_changes() {
    // One more degree of DWT at L3/L4 narrows the vertebral wedge of L3 and of L4 by
    // frac * 1 deg by ALPHA_0: the inferior rule turns L3 1 deg less by ALPHA_0, the superior
    // rule turns L4 1 deg more. L2 and L5 do not see L3/L4's wedge.
    let mut levels = reference_levels();
    levels[Level::L3L4.index()].dwt_deg += 1.0;
    let s = subject_with_levels(&levels);
    let a0 = 40.0;
    for a in [0.0, 10.0, 20.0, 30.0, 40.0, 60.0] {
        let p = flex(&s, deg(a0), deg(a)).unwrap();
        let frac = (a / a0).min(1.0);
        for (body, expected_deg) in [
            (Body::L2, 0.0),
            (Body::L3, -frac),
            (Body::L4, -frac),
            (Body::L5, 0.0),
        ] {
            let diff = (p.body_motion(body).rotation() - superior_rule(&s, &p, body)).degrees();
            assert!(
                (diff - expected_deg).abs() < 1e-9,
                "{body} at {a}: {diff} vs {expected_deg}"
            );
        }
    }
    // The reference file itself still loads unchanged through the same path.
    let same = subject_with_levels(&reference_levels());
    for l in Level::ALL {
        assert_close(
            same.levels()[l].center_of_rotation,
            reference().levels()[l].center_of_rotation,
            1e-12,
            "round trip",
        );
    }
}

#[test]
fn each_vertebra_follows_its_inferior_endplate() {
    let s = reference();
    for a0 in TABLE_8_1_ALPHA0_DEG {
        for a in alphas() {
            let p = flex(&s, deg(a0), deg(a)).unwrap();
            for l in Level::ALL {
                let g = &s.levels()[l];
                let m = p.body_motion(l.body_above());
                // The upright inferior endplate, anterior along GAMMA - DWI, turned by the
                // body's motion, lies along DA - DW.
                let endplate = Vec2::from_angle(deg(180.0) + g.disc_inclination - g.wedge_initial);
                let now = Vec2::from_angle(deg(180.0) + p.disc_inclination(l) - p.disc_wedge(l));
                assert!((m.apply_vec(endplate) - now).norm() < 1e-12, "{l}");
                assert_close(
                    m.apply(g.center_of_rotation),
                    p.center_of_rotation(l),
                    1e-12,
                    "pivot",
                );
            }
        }
    }
}

#[test]
fn the_thorax_follows_the_hip_shoulder_line_carried_by_l1() {
    let s = reference();
    let c1 = s.levels()[Level::L1L2].center_of_rotation;
    for a0 in TABLE_8_1_ALPHA0_DEG {
        for a in alphas() {
            let p = flex(&s, deg(a0), deg(a)).unwrap();
            let m = p.body_motion(Body::Thorax);
            assert!((m.rotation().degrees() - a).abs() < 1e-12);
            // The L1/L2 centre, carried as a thorax point and as an L1 point, lands in one place.
            assert_close(
                m.apply(c1),
                p.body_motion(Body::L1).apply(c1),
                1e-12,
                "L1/L2",
            );
            // A thorax direction turns with the hip-shoulder line.
            let up = m.apply_vec(Vec2::new(0.0, 1.0));
            assert!((up - p.hip_shoulder_direction()).norm() < 1e-12);
        }
    }
}

#[test]
fn the_pelvis_turns_about_the_hip_only_beyond_alpha0() {
    let s = reference();
    for a0 in TABLE_8_1_ALPHA0_DEG {
        for a in alphas() {
            let p = flex(&s, deg(a0), deg(a)).unwrap();
            let m = p.body_motion(Body::Pelvis);
            assert!((m.rotation().degrees() - (a - a0).max(0.0)).abs() < 1e-12);
            assert_eq!(m.apply(Point2::ORIGIN), Point2::ORIGIN);
            // L5's rotation centre moves with the pelvis: L5/S1 is on both bodies.
            let c5 = s.levels()[Level::L5S1].center_of_rotation;
            assert_close(
                m.apply(c5),
                p.center_of_rotation(Level::L5S1),
                1e-12,
                "L5/S1",
            );
        }
    }
}

#[test]
fn the_superior_joint_gap_is_the_chord_of_the_rotation_mismatch() {
    // Vertebra L_k carries its superior joint centre c_(k-1) to a point D_(k-1) from u_k, as
    // the two-arc places u_(k-1): the gap is the chord 2 D sin(delta / 2) of the difference
    // between the vertebra's rotation and the two-arc turn of the segment. Zero upright.
    let s = reference();
    for a0 in TABLE_8_1_ALPHA0_DEG {
        for a in alphas() {
            let p = flex(&s, deg(a0), deg(a)).unwrap();
            for body in [Body::L2, Body::L3, Body::L4, Body::L5] {
                let below = body.vertebra_level().unwrap();
                let above = below.above().unwrap();
                let (c_b, c_a) = (
                    s.levels()[below].center_of_rotation,
                    s.levels()[above].center_of_rotation,
                );
                let (u_b, u_a) = (p.center_of_rotation(below), p.center_of_rotation(above));
                let carried = p.body_motion(body).apply(c_a);
                let gap = carried.distance(u_a);
                let turn = (c_a - c_b).angle_to(u_a - u_b);
                let delta = (p.body_motion(body).rotation() - turn).radians();
                let chord = 2.0 * c_a.distance(c_b) * (delta / 2.0).sin().abs();
                assert!(
                    (gap - chord).abs() < 1e-12,
                    "{body} at {a}: {gap} vs {chord}"
                );
                if a == 0.0 {
                    assert!(gap < 1e-12);
                }
            }
        }
    }
}
