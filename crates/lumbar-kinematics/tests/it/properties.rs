//! Property tests over random subjects (the reference subject with a random level table),
//! random ALPHA_0 and random ALPHA.

use lumbar_anatomy::{Body, Level, Subject};
use lumbar_geom::{Angle, Point2, Vec2};
use lumbar_kinematics::{Posture, flex};
use proptest::prelude::*;

use crate::common::{deg, random_subject, upright_centres};

/// Lengths computed along different paths agree to this, in inches (lengths are ~1-30 in;
/// rounding is ~1e-14 in).
const LENGTH_TOL_IN: f64 = 1e-9;

fn posture(s: &Subject, alpha0_deg: f64, alpha_deg: f64) -> Posture {
    flex(s, deg(alpha0_deg), deg(alpha_deg)).unwrap()
}

fn neighbour_distances(p: &[Point2; 5]) -> [f64; 4] {
    std::array::from_fn(|i| p[i].distance(p[i + 1]))
}

fn centres(p: &Posture) -> [Point2; 5] {
    Level::ALL.map(|l| p.center_of_rotation(l))
}

/// The largest distance between corresponding points and centres of two postures.
fn max_gap(a: &Posture, b: &Posture) -> f64 {
    let pts = a
        .points()
        .iter()
        .zip(b.points())
        .map(|(p, q)| p.distance(*q));
    let cs = Level::ALL
        .iter()
        .map(|&l| a.center_of_rotation(l).distance(b.center_of_rotation(l)));
    pts.chain(cs).fold(0.0, f64::max)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn neighbouring_centres_keep_their_distances(s in random_subject(), a0 in 1.0..89.0f64, a in 0.0..=90.0f64) {
        let d0 = neighbour_distances(&upright_centres(&s));
        let d = neighbour_distances(&centres(&posture(&s, a0, a)));
        for i in 0..4 {
            prop_assert!((d[i] - d0[i]).abs() <= LENGTH_TOL_IN, "D_{} {} vs {}", i + 1, d[i], d0[i]);
        }
    }

    #[test]
    fn at_alpha0_the_centres_are_collinear_as_a6_a7(s in random_subject(), a0 in 1.0..89.0f64) {
        let c = upright_centres(&s);
        let p = posture(&s, a0, a0);
        let (sa, ca) = a0.to_radians().sin_cos();
        let v_hat = Vec2::new(-sa, ca);
        let mut lt = c[4];
        prop_assert_eq!(p.center_of_rotation(Level::L5S1), c[4]);
        for i in (0..4).rev() {
            let d = c[i].distance(c[i + 1]);
            lt = Point2::new(lt.x - d * sa, lt.y + d * ca); // A.6-A.7
            let u = p.center_of_rotation(Level::ALL[i]);
            prop_assert!(u.distance(lt) <= LENGTH_TOL_IN);
            prop_assert!((u - c[4]).cross(v_hat).abs() <= LENGTH_TOL_IN, "collinear along V̂");
            prop_assert!((u - c[4]).dot(v_hat) > 0.0);
        }
    }

    #[test]
    fn the_posture_is_continuous_at_alpha0(s in random_subject(), a0 in 5.0..85.0f64) {
        // A jump (a wrong root, a wrong formula on one side) would be of inches; the motion
        // over 1e-10 rad is below 1e-7 in for any point within 100 in of the hip.
        let eps = Angle::from_radians(1e-10);
        let at = flex(&s, deg(a0), deg(a0)).unwrap();
        let below = flex(&s, deg(a0), deg(a0) - eps).unwrap();
        let above = flex(&s, deg(a0), deg(a0) + eps).unwrap();
        prop_assert!(max_gap(&at, &below) < 1e-6, "from below: {}", max_gap(&at, &below));
        prop_assert!(max_gap(&at, &above) < 1e-6, "from above: {}", max_gap(&at, &above));
        for l in Level::ALL {
            prop_assert!((at.disc_inclination(l) - below.disc_inclination(l)).radians().abs() < 1e-8);
            prop_assert!((at.disc_wedge(l) - below.disc_wedge(l)).radians().abs() < 1e-8);
        }
    }

    #[test]
    fn zero_flexion_is_the_erect_stance_whatever_alpha0(s in random_subject(), a0 in 0.01..89.99f64) {
        let p = posture(&s, a0, 0.0);
        for (i, l) in Level::ALL.into_iter().enumerate() {
            let g = &s.levels()[l];
            prop_assert!(p.center_of_rotation(l).distance(g.center_of_rotation) <= 1e-12, "{l}");
            prop_assert_eq!(p.disc_inclination(l), g.disc_inclination);
            prop_assert_eq!(p.disc_wedge(l), g.wedge_initial);
            prop_assert!(upright_centres(&s)[i] == g.center_of_rotation);
        }
        for (q, a) in p.points().iter().zip(s.points()) {
            prop_assert!(q.distance(a.upright) <= 1e-12, "{}", a.name);
        }
        for b in Body::ALL {
            prop_assert_eq!(p.body_motion(b).rotation(), Angle::ZERO);
        }
    }

    #[test]
    fn the_pelvis_is_still_during_spine_flexion(s in random_subject(), a0 in 1.0..89.0f64, f in 0.0..=1.0f64) {
        let p = posture(&s, a0, a0 * f);
        for (q, a) in p.points().iter().zip(s.points()) {
            if a.body == Body::Pelvis {
                prop_assert_eq!(*q, a.upright, "{}", &a.name);
            }
        }
        prop_assert_eq!(p.center_of_rotation(Level::L5S1), s.levels()[Level::L5S1].center_of_rotation);
    }

    #[test]
    fn hip_flexion_is_the_alpha0_posture_turned_about_the_hip(s in random_subject(), a0 in 1.0..89.0f64, a in 0.0..=90.0f64) {
        prop_assume!(a > a0);
        let at = posture(&s, a0, a0);
        let p = posture(&s, a0, a);
        let ang = deg(a - a0);
        let n = p.points().len();
        for i in 0..n {
            let turned = at.points()[i].rotated_about(Point2::ORIGIN, ang);
            prop_assert!(p.points()[i].distance(turned) <= LENGTH_TOL_IN);
            for j in (i + 1)..n {
                let d = p.points()[i].distance(p.points()[j]);
                let d0 = at.points()[i].distance(at.points()[j]);
                prop_assert!((d - d0).abs() <= LENGTH_TOL_IN);
            }
        }
        for l in Level::ALL {
            let turned = at.center_of_rotation(l).rotated_about(Point2::ORIGIN, ang);
            prop_assert!(p.center_of_rotation(l).distance(turned) <= LENGTH_TOL_IN);
        }
    }

    #[test]
    fn disc_inclinations_follow_a40_to_a43(s in random_subject(), a0 in 1.0..89.0f64, a in 0.0..=90.0f64) {
        let p = posture(&s, a0, a);
        let at = posture(&s, a0, a0);
        for l in Level::ALL {
            let gamma = s.levels()[l].disc_inclination.degrees();
            let expected = if a < a0 { gamma * (1.0 - a / a0) + a } else { a };
            prop_assert!((p.disc_inclination(l).degrees() - expected).abs() < 1e-9);
            prop_assert!((at.disc_inclination(l).degrees() - a0).abs() < 1e-12);
            let (dwi, dwt) = (s.levels()[l].wedge_initial.degrees(), s.levels()[l].wedge_terminal.degrees());
            let dw = if a < a0 { dwi + (dwt - dwi) * a / a0 } else { dwt };
            prop_assert!((p.disc_wedge(l).degrees() - dw).abs() < 1e-9);
        }
    }

    #[test]
    fn every_body_moves_rigidly(s in random_subject(), a0 in 1.0..89.0f64, a in 0.0..=90.0f64) {
        let p = posture(&s, a0, a);
        let pts = s.points();
        for i in 0..pts.len() {
            for j in (i + 1)..pts.len() {
                if pts[i].body == pts[j].body {
                    let d = p.points()[i].distance(p.points()[j]);
                    let d0 = pts[i].upright.distance(pts[j].upright);
                    prop_assert!((d - d0).abs() <= LENGTH_TOL_IN, "{} - {}", pts[i].name, pts[j].name);
                }
            }
        }
        // Each vertebra carries its inferior joint's centre to the posture's centre.
        for l in Level::ALL {
            let m = p.body_motion(l.body_above());
            let carried = m.apply(s.levels()[l].center_of_rotation);
            prop_assert!(carried.distance(p.center_of_rotation(l)) <= LENGTH_TOL_IN);
        }
    }

    #[test]
    fn shear_and_compression_units(s in random_subject(), a0 in 1.0..89.0f64, a in 0.0..=90.0f64) {
        let p = posture(&s, a0, a);
        let h = p.hip_shoulder_direction();
        for l in Level::ALL {
            let (sh, co) = (p.shear_unit(l), p.compression_unit(l));
            prop_assert!((sh.norm() - 1.0).abs() < 1e-15 && (co.norm() - 1.0).abs() < 1e-15);
            prop_assert!((co - sh.perp()).norm() < 1e-15, "compression = shear turned +90 deg");
            if a >= a0 {
                prop_assert!(sh.dot(h).abs() < 1e-12, "perpendicular to the hip-shoulder line");
                prop_assert!(co.dot(h) < -0.999_999, "towards the joint below");
            }
        }
        let shoulder = p.shoulder();
        let len = s.load().hip_shoulder_length.0;
        prop_assert!((shoulder.distance(Point2::ORIGIN) - len).abs() < 1e-12);
        prop_assert!((shoulder - Point2::ORIGIN).cross(h).abs() < 1e-12);
    }
}
