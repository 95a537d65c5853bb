//! What a posture promises at its edges: where the shoulder is, which arc an angle falls on,
//! the values from ALPHA_0 on (A.41, A.43, A.45), and a posture that overflows.

use lumbar_anatomy::{Body, Level};
use lumbar_geom::{Angle, Inches, Point2};
use lumbar_kinematics::{Arc, KinematicsError, flex};

use crate::common::{deg, reference};

/// The frame: +x posterior, +y superior, origin at the hip. Flexing forward carries the
/// shoulder anterior (-x) of the hip, at the hip-shoulder length from it.
#[test]
fn the_shoulder_is_anterior_of_the_hip_in_flexion() {
    let s = reference();
    let length = s.load().hip_shoulder_length.0;
    let upright = flex(&s, deg(46.25), Angle::ZERO).unwrap();
    assert_eq!(upright.shoulder(), Point2::new(0.0, length));
    for alpha in [10.0, 30.0, 46.25, 70.0, 90.0] {
        let p = flex(&s, deg(46.25), deg(alpha)).unwrap();
        let sh = p.shoulder();
        assert!(
            sh.x < 0.0,
            "ALPHA = {alpha}: shoulder {sh:?} is not anterior of the hip"
        );
        assert!((sh.distance(Point2::ORIGIN) - length).abs() < 1e-12);
        let d = p.hip_shoulder_direction();
        assert!((Point2::ORIGIN + d * length).distance(sh) < 1e-12);
    }
    // At 30 deg: (-L sin 30, L cos 30).
    let p = flex(&s, deg(46.25), deg(30.0)).unwrap();
    assert!((p.shoulder().x + length / 2.0).abs() < 1e-12);
    assert!((p.shoulder().y - length * 3f64.sqrt() / 2.0).abs() < 1e-12);
    // Fully flexed the shoulder is level with the hip.
    let p = flex(&s, deg(46.25), deg(90.0)).unwrap();
    assert!(p.shoulder().y.abs() < 1e-12 && (p.shoulder().x + length).abs() < 1e-12);
}

#[test]
fn alpha0_itself_is_on_the_hip_flexion_arc() {
    let s = reference();
    let a0 = deg(29.0);
    assert_eq!(flex(&s, a0, deg(28.999)).unwrap().arc(), Arc::SpineFlexion);
    assert_eq!(flex(&s, a0, Angle::ZERO).unwrap().arc(), Arc::SpineFlexion);
    assert_eq!(flex(&s, a0, a0).unwrap().arc(), Arc::HipFlexion);
    assert_eq!(flex(&s, a0, deg(60.0)).unwrap().arc(), Arc::HipFlexion);
}

/// A.41, A.43 and A.45: from ALPHA_0 on, every disc is inclined at ALPHA and wedged at DWT,
/// exactly (not by interpolation to the end of the spine-flexion arc).
#[test]
fn from_alpha0_on_the_discs_are_at_alpha_and_the_terminal_wedge() {
    let s = reference();
    for a0 in [8.0, 29.0, 46.25] {
        for alpha in [a0, a0 + 10.0] {
            let p = flex(&s, deg(a0), deg(alpha)).unwrap();
            assert_eq!(p.alpha0(), deg(a0));
            assert_eq!(p.flexion(), deg(alpha));
            for l in Level::ALL {
                assert_eq!(p.disc_inclination(l), deg(alpha), "{l} at {alpha}");
                assert_eq!(
                    p.disc_wedge(l),
                    s.levels()[l].wedge_terminal,
                    "{l} at {alpha}"
                );
            }
            // The pelvis has turned by exactly ALPHA - ALPHA_0.
            let pelvis = p.body_motion(Body::Pelvis);
            assert_eq!(pelvis.rotation(), deg(alpha) - deg(a0));
        }
    }
}

/// A subject whose thorax carries a point near the largest f64: turned by the flexion, the
/// point overflows, and `flex` reports it instead of returning a posture with an infinity.
#[test]
fn a_posture_that_overflows_is_an_error() {
    let s = reference();
    let name = s
        .points()
        .iter()
        .find(|p| p.body == Body::Thorax)
        .unwrap()
        .name
        .clone();
    let huge = s
        .edit(|d| {
            assert!(d.set_point(&name, Point2::new(1.7e308, 1.7e308)));
        })
        .unwrap();
    // Upright nothing turns, so nothing overflows.
    let upright = flex(&huge, deg(46.25), Angle::ZERO).unwrap();
    assert!(upright.is_finite());
    match flex(&huge, deg(46.25), deg(45.0)) {
        Err(KinematicsError::NonFinitePosture { flexion_deg }) => {
            assert!((flexion_deg - 45.0).abs() < 1e-12);
        }
        other => panic!("expected NonFinitePosture, got {other:?}"),
    }
    // A long hip-shoulder line is not an overflow: the shoulder is on the unit circle times it.
    let long = s
        .edit(|d| d.set_hip_shoulder_length(Inches(1e300)))
        .unwrap();
    assert!(flex(&long, deg(46.25), deg(45.0)).unwrap().is_finite());
}
