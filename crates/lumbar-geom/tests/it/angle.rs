//! Angles: the arithmetic of the plane's one rotation parameter.

use lumbar_geom::Angle;
use proptest::prelude::*;

use crate::near;

#[test]
fn sums_differences_negation_and_scaling_of_angles() {
    let a = Angle::from_degrees(30.0);
    let b = Angle::from_degrees(45.0);
    near((a + b).degrees(), 75.0, 1e-12);
    near((b - a).degrees(), 15.0, 1e-12);
    near((a - b).degrees(), -15.0, 1e-12);
    near((-a).degrees(), -30.0, 1e-12);
    near((a * 3.0).degrees(), 90.0, 1e-12);
    near((a * 0.5).degrees(), 15.0, 1e-12);
    assert_eq!(a + Angle::ZERO, a);
    assert_eq!(Angle::ZERO.radians(), 0.0);
}

#[test]
fn sine_and_cosine_of_known_angles() {
    let (s, c) = Angle::from_degrees(30.0).sin_cos();
    near(s, 0.5, 1e-15);
    near(c, 3f64.sqrt() / 2.0, 1e-15);
    let (s, c) = Angle::from_degrees(-90.0).sin_cos();
    near(s, -1.0, 1e-15);
    near(c, 0.0, 1e-15);
    let (s, c) = Angle::from_degrees(180.0).sin_cos();
    near(s, 0.0, 1e-15);
    near(c, -1.0, 1e-15);
}

#[test]
fn degrees_and_radians_agree() {
    assert_eq!(Angle::from_radians(std::f64::consts::PI).degrees(), 180.0);
    near(
        Angle::from_degrees(-45.0).radians(),
        -std::f64::consts::FRAC_PI_4,
        1e-16,
    );
    assert_eq!(Angle::from_radians(0.25).radians(), 0.25);
}

#[test]
fn only_finite_angles_are_finite() {
    assert!(Angle::from_degrees(29.0).is_finite());
    assert!(Angle::ZERO.is_finite());
    assert!(!Angle::from_degrees(f64::NAN).is_finite());
    assert!(!Angle::from_radians(f64::INFINITY).is_finite());
    assert!(!Angle::from_radians(f64::NEG_INFINITY).is_finite());
}

#[test]
fn angles_order_by_size() {
    assert!(Angle::from_degrees(10.0) < Angle::from_degrees(20.0));
    assert!(Angle::from_degrees(-5.0) < Angle::ZERO);
}

#[test]
fn round_trip_degrees_of_an_awkward_angle() {
    // 0.1 rad is 5.729577951308232 deg: not a short decimal, so the nine-decimal candidate
    // does not read back and the search near `degrees()` must find the value that does.
    for rad in [0.1, 1.0, -2.5, 1e-7, 0.7853981633974484] {
        let a = Angle::from_radians(rad);
        let d = a.degrees_for_round_trip();
        assert_eq!(Angle::from_degrees(d), a, "{rad} rad gave {d} deg");
        near(d, a.degrees(), 1e-12 * a.degrees().abs().max(1.0));
    }
}

proptest! {
    #[test]
    fn addition_is_subtraction_undone(x in -400.0..400.0f64, y in -400.0..400.0f64) {
        let (a, b) = (Angle::from_degrees(x), Angle::from_degrees(y));
        prop_assert!((((a + b) - b).radians() - a.radians()).abs() <= 1e-12);
        prop_assert_eq!(a + b, b + a);
        prop_assert!(((a + b).degrees() - (x + y)).abs() <= 1e-9);
        prop_assert!(((a - b).degrees() - (x - y)).abs() <= 1e-9);
        prop_assert!(((a + (-b)).radians() - (a - b).radians()).abs() <= 1e-15 * (1.0 + x.abs() + y.abs()));
    }

    #[test]
    fn round_trip_degrees_of_any_radian_value(rad in -7.0..7.0f64) {
        // An angle that did not come from degrees: not every one has a degree value that reads
        // back, but when one lies within 16 ulps of `degrees()` it must be found.
        let a = Angle::from_radians(rad);
        let d = a.degrees_for_round_trip();
        prop_assert!((d - a.degrees()).abs() <= 1e-12 * a.degrees().abs().max(1.0));
        if Angle::from_degrees(d) != a {
            let (mut up, mut down) = (a.degrees(), a.degrees());
            for _ in 0..16 {
                prop_assert!(Angle::from_degrees(up) != a && Angle::from_degrees(down) != a);
                up = up.next_up();
                down = down.next_down();
            }
        }
    }
}
