//! Bad input is a typed error naming the value; nothing panics and no posture holds a NaN.

use lumbar_anatomy::Level;
use lumbar_geom::{Angle, Point2, Vec2};
use lumbar_kinematics::{KinematicsError, flex};

use crate::common::{LevelEdit, deg, reference, subject_with_levels};

#[test]
fn alpha0_must_be_inside_zero_to_ninety() {
    let s = reference();
    for bad in [
        0.0,
        90.0,
        -8.0,
        120.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        match flex(&s, deg(bad), deg(10.0)) {
            Err(KinematicsError::Alpha0OutOfRange { alpha0_deg }) => {
                assert!(
                    alpha0_deg.is_nan() && bad.is_nan()
                        || alpha0_deg == bad
                        || (alpha0_deg - bad).abs() < 1e-12
                );
                let msg = KinematicsError::Alpha0OutOfRange { alpha0_deg }.to_string();
                assert!(msg.contains("(0, 90)"), "{msg}");
            }
            other => panic!("ALPHA_0 = {bad}: expected Alpha0OutOfRange, got {other:?}"),
        }
    }
    for ok in [1e-6, 8.0, 89.999] {
        assert!(flex(&s, deg(ok), deg(10.0)).is_ok(), "ALPHA_0 = {ok}");
    }
}

#[test]
fn flexion_must_be_inside_zero_to_ninety() {
    let s = reference();
    for bad in [-1e-9, -10.0, 90.000_001, 180.0, f64::NAN, f64::INFINITY] {
        match flex(&s, deg(46.25), deg(bad)) {
            Err(e @ KinematicsError::FlexionOutOfRange { .. }) => {
                assert!(e.to_string().contains("[0, 90]"), "{e}");
            }
            other => panic!("ALPHA = {bad}: expected FlexionOutOfRange, got {other:?}"),
        }
    }
    for ok in [0.0, 90.0] {
        let p = flex(&s, deg(46.25), deg(ok)).unwrap();
        assert!(p.is_finite());
    }
}

#[test]
fn fractions_beyond_the_subject_limit_are_rejected() {
    let s = reference();
    let limit = s.limits().reaction_fraction_limit;
    let p = flex(&s, deg(46.25), deg(20.0)).unwrap();
    for bad in [
        limit + 1e-9,
        -limit - 1e-9,
        10.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        match p.center_of_reaction(Level::L3L4, bad) {
            Err(KinematicsError::FractionOutOfRange {
                level, limit: l, ..
            }) => {
                assert_eq!(level, Level::L3L4);
                assert_eq!(l, limit);
            }
            other => panic!("fraction {bad}: expected FractionOutOfRange, got {other:?}"),
        }
    }
    for ok in [limit, -limit, 0.0, 0.4] {
        assert!(p.center_of_reaction(Level::L3L4, ok).unwrap().is_finite());
    }
}

#[test]
fn center_of_reaction_on_the_disc_bisector() {
    // f = -1/6 is the centre of rotation (posterior third), f = 0 the disc centre depth/6
    // anterior of it, f = +1/2 the anterior edge.
    let s = reference();
    let p = flex(&s, deg(46.25), deg(20.0)).unwrap();
    for l in Level::ALL {
        let u = p.center_of_rotation(l);
        let depth = s.levels()[l].disc_depth.0;
        let at = |f: f64| p.center_of_reaction(l, f).unwrap();
        assert!(at(-1.0 / 6.0).distance(u) < 1e-15);
        let centre = at(0.0);
        assert!(centre.distance(p.disc_center(l)) < 1e-15);
        assert_eq!(p.disc_depth(l).0, depth);
        assert!(((centre - u).dot(p.shear_unit(l)) - depth / 6.0).abs() < 1e-14);
        assert!((centre - u).cross(p.shear_unit(l)).abs() < 1e-14);
        assert!(((at(0.5) - u).norm() - 2.0 * depth / 3.0).abs() < 1e-14);
        assert!(
            ((at(-0.5) - u).dot(p.shear_unit(l)) + depth / 3.0).abs() < 1e-14,
            "posterior edge"
        );
    }
}

#[test]
fn a_line_that_misses_its_circle_is_an_error() {
    // The geometry of two_arc's unit test `a_line_that_misses_the_circle_is_an_error`, as a
    // subject file: L3/L4 just beyond tangency, L2/L3 20 deg further anterior.
    let t3 = |th: f64| 4.0 * th.cos() + (2.05f64.powi(2) - 16.0 * th.sin().powi(2)).sqrt();
    let dir = |d: f64| Vec2::from_angle(Angle::from_degrees(d));
    let (th3, th2) = (30f64.to_radians(), 20f64.to_radians());
    let c3 = Point2::ORIGIN + dir(120.0) * t3(th3);
    let d2 = t3(th3) * th2.sin() + 0.05;
    let t2 = t3(th3) * th2.cos() + (d2 * d2 - (t3(th3) * th2.sin()).powi(2)).sqrt();
    let c2 = Point2::ORIGIN + dir(140.0) * t2;
    let c1 = c2 + dir(140.0);
    let xy = [c1, c2, c3, Point2::new(0.0, 4.0), Point2::ORIGIN];
    let levels = std::array::from_fn(|i| LevelEdit {
        x_in: xy[i].x,
        y_in: xy[i].y,
        gamma_deg: 0.0,
        dwi_deg: 3.0,
        dwt_deg: 0.0,
    });
    let s = subject_with_levels(&levels);
    assert!(flex(&s, deg(50.0), deg(0.0)).is_ok());
    match flex(&s, deg(50.0), deg(5.0)) {
        Err(
            e @ KinematicsError::LineMissesCircle {
                level: Level::L2L3, ..
            },
        ) => {
            let msg = e.to_string();
            assert!(msg.contains("L2/L3") && msg.contains("L3/L4"), "{msg}");
        }
        other => panic!("expected LineMissesCircle at L2/L3, got {other:?}"),
    }
    // Hip flexion needs no intersection: beyond ALPHA_0 the posture exists.
    assert!(flex(&s, deg(50.0), deg(60.0)).is_ok());
}

#[test]
fn centres_that_do_not_stack_are_an_error() {
    // L2/L3 below L3/L4 on the line from L5/S1.
    let xy = [(0.0, 6.0), (0.0, 2.0), (0.0, 3.0), (0.0, 1.5), (0.0, 0.0)];
    let levels = std::array::from_fn(|i| LevelEdit {
        x_in: xy[i].0,
        y_in: xy[i].1,
        gamma_deg: 0.0,
        dwi_deg: 3.0,
        dwt_deg: 0.0,
    });
    let s = subject_with_levels(&levels);
    match flex(&s, deg(40.0), deg(10.0)) {
        Err(KinematicsError::UprightNotStacked {
            level,
            below,
            along_in,
            ..
        }) => {
            assert_eq!((level, below), (Level::L2L3, Level::L3L4));
            assert!((along_in - (-1.0)).abs() < 1e-12);
        }
        other => panic!("expected UprightNotStacked, got {other:?}"),
    }
}
