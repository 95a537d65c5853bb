//! Points and vectors: rotations keep lengths and turn counter-clockwise for a positive angle,
//! interpolation runs from one end to the other, a normalised vector has length one.

use lumbar_geom::{Angle, Point2, Vec2};
use proptest::prelude::*;

use crate::near;

fn coord() -> impl Strategy<Value = f64> {
    -50.0..50.0f64
}

#[test]
fn a_quarter_turn_about_a_centre_by_hand() {
    // (3, 1) about (1, 1) by +90 deg: the arm (2, 0) becomes (0, 2), so the point is (1, 3).
    let p = Point2::new(3.0, 1.0).rotated_about(Point2::new(1.0, 1.0), Angle::from_degrees(90.0));
    near(p.x, 1.0, 1e-15);
    near(p.y, 3.0, 1e-15);
    // By -90 deg it goes the other way, to (1, -1).
    let q = Point2::new(3.0, 1.0).rotated_about(Point2::new(1.0, 1.0), Angle::from_degrees(-90.0));
    near(q.x, 1.0, 1e-15);
    near(q.y, -1.0, 1e-15);
}

#[test]
fn a_vector_turns_counter_clockwise_for_a_positive_angle() {
    // +x by +90 deg is +y; by +30 deg it is (cos 30, sin 30).
    let v = Vec2::new(2.0, 0.0).rotated(Angle::from_degrees(90.0));
    near(v.x, 0.0, 1e-15);
    near(v.y, 2.0, 1e-15);
    let w = Vec2::new(1.0, 0.0).rotated(Angle::from_degrees(30.0));
    near(w.x, 3f64.sqrt() / 2.0, 1e-15);
    near(w.y, 0.5, 1e-15);
    // A general vector: (1, 2) by +90 deg is (-2, 1).
    let u = Vec2::new(1.0, 2.0).rotated(Angle::from_degrees(90.0));
    near(u.x, -2.0, 1e-15);
    near(u.y, 1.0, 1e-15);
    assert!(Vec2::new(1.0, 2.0).cross(u) > 0.0);
}

#[test]
fn lerp_gives_the_ends_and_the_middle() {
    let a = Point2::new(1.0, -2.0);
    let b = Point2::new(5.0, 6.0);
    assert_eq!(a.lerp(b, 0.0), a);
    assert_eq!(a.lerp(b, 1.0), b);
    assert_eq!(a.lerp(b, 0.5), Point2::new(3.0, 2.0));
    assert_eq!(a.lerp(b, 0.25), Point2::new(2.0, 0.0));
}

#[test]
fn distances_and_lengths_by_hand() {
    assert_eq!(Point2::new(1.0, 1.0).distance(Point2::new(4.0, 5.0)), 5.0);
    assert_eq!(Point2::new(4.0, 5.0).distance(Point2::new(1.0, 1.0)), 5.0);
    assert_eq!(Vec2::new(-3.0, 4.0).norm(), 5.0);
    assert_eq!(Vec2::new(2.0, 3.0).dot(Vec2::new(4.0, -5.0)), -7.0);
    assert_eq!(Vec2::new(2.0, 3.0).cross(Vec2::new(4.0, -5.0)), -22.0);
    assert_eq!(Point2::new(2.5, -1.0).to_vec(), Vec2::new(2.5, -1.0));
}

#[test]
fn normalized_has_length_one_and_keeps_the_direction() {
    let n = Vec2::new(3.0, -4.0).normalized().unwrap();
    assert_eq!(n, Vec2::new(0.6, -0.8));
    let tiny = Vec2::new(1e-300, 0.0).normalized().unwrap();
    assert_eq!(tiny, Vec2::new(1.0, 0.0));
    assert_eq!(Vec2::ZERO.normalized(), None);
    assert_eq!(Vec2::new(f64::INFINITY, 1.0).normalized(), None);
    assert_eq!(Vec2::new(0.0, f64::NAN).normalized(), None);
}

#[test]
fn directions_and_angles_of_vectors() {
    let up = Vec2::from_angle(Angle::from_degrees(90.0));
    near(up.x, 0.0, 1e-15);
    near(up.y, 1.0, 1e-15);
    let d = Vec2::from_angle(Angle::from_degrees(60.0));
    near(d.x, 0.5, 1e-15);
    near(d.y, 3f64.sqrt() / 2.0, 1e-15);
    near(Vec2::new(-1.0, 1.0).angle().degrees(), 135.0, 1e-12);
    near(Vec2::new(0.0, -2.0).angle().degrees(), -90.0, 1e-12);
    // From +x to +y is a quarter turn counter-clockwise; back is clockwise.
    near(
        Vec2::new(1.0, 0.0).angle_to(Vec2::new(0.0, 3.0)).degrees(),
        90.0,
        1e-12,
    );
    near(
        Vec2::new(0.0, 3.0).angle_to(Vec2::new(1.0, 0.0)).degrees(),
        -90.0,
        1e-12,
    );
    near(
        Vec2::new(1.0, 0.0).angle_to(Vec2::new(-1.0, 0.0)).degrees(),
        180.0,
        1e-12,
    );
    near(
        Vec2::new(1.0, 1.0).angle_to(Vec2::new(2.0, 2.0)).degrees(),
        0.0,
        1e-12,
    );
}

#[test]
fn perp_turns_a_quarter_counter_clockwise() {
    assert_eq!(Vec2::new(1.0, 0.0).perp(), Vec2::new(0.0, 1.0));
    assert_eq!(Vec2::new(2.0, 5.0).perp(), Vec2::new(-5.0, 2.0));
}

#[test]
fn finiteness_checks_each_coordinate() {
    assert!(Point2::new(1.0, 2.0).is_finite());
    assert!(!Point2::new(f64::NAN, 2.0).is_finite());
    assert!(!Point2::new(1.0, f64::INFINITY).is_finite());
    assert!(Vec2::new(-1.0, 0.0).is_finite());
    assert!(!Vec2::new(f64::NAN, 0.0).is_finite());
    assert!(!Vec2::new(0.0, f64::NEG_INFINITY).is_finite());
}

#[test]
fn operators_by_hand() {
    let p = Point2::new(1.0, 2.0);
    let v = Vec2::new(0.5, -3.0);
    let w = Vec2::new(2.0, 4.0);
    assert_eq!(p + v, Point2::new(1.5, -1.0));
    assert_eq!(p - v, Point2::new(0.5, 5.0));
    assert_eq!(Point2::new(4.0, 3.0) - p, Vec2::new(3.0, 1.0));
    let mut q = p;
    q += v;
    assert_eq!(q, Point2::new(1.5, -1.0));
    assert_eq!(v + w, Vec2::new(2.5, 1.0));
    assert_eq!(w - v, Vec2::new(1.5, 7.0));
    let mut u = v;
    u += w;
    assert_eq!(u, Vec2::new(2.5, 1.0));
    u -= w;
    assert_eq!(u, v);
    u -= w;
    assert_eq!(u, Vec2::new(-1.5, -7.0));
    assert_eq!(-v, Vec2::new(-0.5, 3.0));
    assert_eq!(w * 1.5, Vec2::new(3.0, 6.0));
    assert_eq!(1.5 * w, Vec2::new(3.0, 6.0));
    assert_eq!(w / 4.0, Vec2::new(0.5, 1.0));
    let total: Vec2 = [v, w, Vec2::new(1.0, 1.0)].into_iter().sum();
    assert_eq!(total, Vec2::new(3.5, 2.0));
    let none: Vec2 = std::iter::empty().sum();
    assert_eq!(none, Vec2::ZERO);
}

proptest! {
    #[test]
    fn rotation_about_a_centre_keeps_distances_and_the_centre(
        px in coord(), py in coord(), qx in coord(), qy in coord(),
        cx in coord(), cy in coord(), deg in -360.0..360.0f64,
    ) {
        let (p, q, c) = (Point2::new(px, py), Point2::new(qx, qy), Point2::new(cx, cy));
        let a = Angle::from_degrees(deg);
        let (p2, q2) = (p.rotated_about(c, a), q.rotated_about(c, a));
        let tol = 1e-12 * (1.0 + p.distance(c) + q.distance(c));
        prop_assert!((p2.distance(q2) - p.distance(q)).abs() <= tol);
        prop_assert!((p2.distance(c) - p.distance(c)).abs() <= tol);
        prop_assert_eq!(c.rotated_about(c, a), c);
        // The arm from the centre turns by the angle, counter-clockwise positive.
        prop_assume!(p.distance(c) > 1e-3 && deg.abs() < 179.0);
        prop_assert!(((p - c).angle_to(p2 - c).degrees() - deg.rem_euclid(360.0)).abs() < 1e-8
            || ((p - c).angle_to(p2 - c).degrees() - deg).abs() < 1e-8);
    }

    #[test]
    fn lerp_lies_on_the_segment_in_proportion(ax in coord(), ay in coord(), bx in coord(), by in coord(), t in 0.0..1.0f64) {
        let (a, b) = (Point2::new(ax, ay), Point2::new(bx, by));
        let m = a.lerp(b, t);
        let d = a.distance(b);
        prop_assert!((a.distance(m) - t * d).abs() <= 1e-12 * (1.0 + d));
        prop_assert!((m.distance(b) - (1.0 - t) * d).abs() <= 1e-12 * (1.0 + d));
    }

    #[test]
    fn normalized_is_a_unit_vector_along_the_original(x in coord(), y in coord()) {
        let v = Vec2::new(x, y);
        prop_assume!(v.norm() > 1e-9);
        let n = v.normalized().unwrap();
        prop_assert!((n.norm() - 1.0).abs() <= 1e-15);
        prop_assert!(n.cross(v).abs() <= 1e-12 * v.norm());
        prop_assert!(n.dot(v) > 0.0);
    }

    #[test]
    fn from_angle_is_a_unit_vector_at_that_angle(deg in -179.0..179.0f64) {
        let v = Vec2::from_angle(Angle::from_degrees(deg));
        prop_assert!((v.norm() - 1.0).abs() <= 1e-15);
        prop_assert!((v.angle().degrees() - deg).abs() <= 1e-9);
    }

    #[test]
    fn dot_and_cross_of_a_vector_with_itself(x in coord(), y in coord()) {
        let v = Vec2::new(x, y);
        prop_assert!((v.dot(v) - v.norm() * v.norm()).abs() <= 1e-11 * (1.0 + v.dot(v)));
        prop_assert_eq!(v.cross(v), 0.0);
        prop_assert_eq!(v.dot(v.perp()), 0.0);
    }
}
