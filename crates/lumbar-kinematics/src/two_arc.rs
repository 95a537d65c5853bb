//! The two arcs of appendix A, on the five centres of rotation alone.
//!
//! Levels are [`Level`]s (L1/L2 is the thesis's level 1, L5/S1 its level 5). `D_i` is the
//! distance from level i's centre to the centre of the level below it (eq. A.1).

use lumbar_anatomy::{Level, PerLevel};
use lumbar_geom::{Angle, COINCIDENT_IN, Circle, Line, LineCircle, Point2, Vec2};

use crate::error::KinematicsError;

/// The levels placed by spine flexion, in the order appendix A places them (i = 4 to 1).
pub(crate) const PLACED: [Level; 4] = [Level::L4L5, Level::L3L4, Level::L2L3, Level::L1L2];

/// The level directly below a placed level (L1..L4 each have one).
fn below(level: Level) -> Level {
    level.below().unwrap_or(Level::L5S1)
}

/// `D_i` (eq. A.1): the distance from level i's upright centre to that of the level below, in
/// inches. Zero at L5/S1, which has no lumbar level below.
pub(crate) fn center_distances(c: &PerLevel<Point2>) -> PerLevel<f64> {
    PerLevel::from_fn(|l| match l.below() {
        Some(b) => c[l].distance(c[b]),
        None => 0.0,
    })
}

/// `V̂` (eq. A.10): the unit vector from L5/S1 along which the centres lie at ALPHA_0, the
/// hip-shoulder direction rotated forward by ALPHA_0.
pub(crate) fn flexed_direction(alpha0: Angle) -> Vec2 {
    let (s, c) = alpha0.sin_cos();
    Vec2::new(-s, c)
}

/// `BETA_i` (eqs. A.10-A.12), signed: the counter-clockwise angle through which the level
/// vector `V_i = c_i - c_5` must turn to reach `V̂`. Eq. A.12 prints the unsigned arccos of
/// the same dot product; the two agree when `V_i` lies clockwise of `V̂`, which is what eq.
/// A.14 assumes (at `frac = 0` the slope angle must be the direction of `V_i`). Zero at L5/S1.
pub(crate) fn betas(c: &PerLevel<Point2>, alpha0: Angle) -> PerLevel<Angle> {
    let v_hat = flexed_direction(alpha0);
    PerLevel::from_fn(|l| match l {
        Level::L5S1 => Angle::ZERO,
        _ => (c[l] - c[Level::L5S1]).angle_to(v_hat),
    })
}

/// Checks that the upright centres stack, so that the root rule of [`spine_flexion`] gives the
/// erect stance back at ALPHA = 0: each centre must lie beyond the centre below it along the
/// direction from L5/S1 to it, `(c_i - c_{i+1}) . V_i / |V_i| > COINCIDENT_IN`.
pub(crate) fn check_stacked(c: &PerLevel<Point2>) -> Result<(), KinematicsError> {
    for level in PLACED {
        let v = c[level] - c[Level::L5S1];
        let along_in = match v.normalized() {
            Some(u) if v.norm() >= COINCIDENT_IN => (c[level] - c[below(level)]).dot(u),
            _ => 0.0,
        };
        if !along_in.is_finite() || along_in <= COINCIDENT_IN {
            return Err(KinematicsError::UprightNotStacked {
                level,
                below: below(level),
                along_in,
                min_in: COINCIDENT_IN,
            });
        }
    }
    Ok(())
}

/// The centres at ALPHA_0 (eqs. A.2-A.7): L5/S1 where it stands upright, the others collinear
/// along `V̂` at their distances `D_i`.
pub(crate) fn alpha0_image(c: &PerLevel<Point2>, alpha0: Angle) -> PerLevel<Point2> {
    let d = center_distances(c);
    let v_hat = flexed_direction(alpha0);
    let mut lt = PerLevel([c[Level::L5S1]; 5]);
    for level in PLACED {
        lt[level] = lt[below(level)] + v_hat * d[level];
    }
    lt
}

/// The direction of the line of eq. A.14 for a level with signed `beta` at `frac`: the slope
/// angle `90 + BETA (frac - 1) + ALPHA_0` is the direction of `V_i` turned by `frac * BETA`.
/// Written as the turn of `V_i`, so that at `frac = 0` it is `V_i`'s direction exactly.
pub(crate) fn line_direction(v_unit: Vec2, beta: Angle, frac: f64) -> Vec2 {
    v_unit.rotated(beta * frac)
}

/// Spine flexion (eqs. A.8-A.36), `0 <= alpha < alpha0`: L5/S1 stays put and levels 4 to 1
/// are placed one after another where the line through L5/S1 at the slope angle of eq. A.14
/// meets the circle of radius `D_i` about the level below.
///
/// **Root rule.** Of the two intersections, take the one farther along the line's direction
/// (the larger parameter `t` in `c_5 + t d`): the one on the superior side of the circle's
/// centre. At ALPHA = 0 this is the upright centre exactly when the centres stack
/// ([`check_stacked`]); the root is a continuous function of ALPHA while the line meets the
/// circle at two points, so it is the root the thesis's 10-degree march (closest to the
/// previous image, A.27-A.32) follows. `docs/kinematics.md` gives the argument; the tests check
/// it against the march.
pub(crate) fn spine_flexion(
    c: &PerLevel<Point2>,
    alpha0: Angle,
    alpha: Angle,
) -> Result<PerLevel<Point2>, KinematicsError> {
    let d = center_distances(c);
    let beta = betas(c, alpha0);
    let frac = alpha.radians() / alpha0.radians(); // eq. A.13
    let c5 = c[Level::L5S1];
    let mut uf = PerLevel([c5; 5]); // eqs. A.8-A.9 for L5/S1
    for level in PLACED {
        let b = below(level);
        let v_unit = (c[level] - c5)
            .normalized()
            .ok_or(KinematicsError::UprightNotStacked {
                level,
                below: b,
                along_in: 0.0,
                min_in: COINCIDENT_IN,
            })?;
        let direction = line_direction(v_unit, beta[level], frac);
        let line = Line {
            point: c5,
            direction,
        };
        let circle = Circle {
            centre: uf[b],
            radius: d[level],
        };
        match line.intersect(&circle) {
            LineCircle::Meet { t_high, .. } => uf[level] = line.at(t_high),
            LineCircle::Miss { gap } => {
                return Err(KinematicsError::LineMissesCircle {
                    level,
                    below: b,
                    flexion_deg: alpha.degrees(),
                    slope_deg: direction.angle().degrees(),
                    radius_in: d[level],
                    gap_in: gap,
                });
            }
        }
    }
    Ok(uf)
}

/// Hip flexion (eqs. A.37-A.39), `alpha >= alpha0`: the centres at ALPHA_0 turned about the
/// hip (the origin) by `ANG = alpha - alpha0`.
pub(crate) fn hip_flexion(c: &PerLevel<Point2>, alpha0: Angle, alpha: Angle) -> PerLevel<Point2> {
    let ang = alpha - alpha0; // eq. A.37
    alpha0_image(c, alpha0).map(|&lt| lt.rotated_about(Point2::ORIGIN, ang))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(d: f64) -> Angle {
        Angle::from_degrees(d)
    }

    #[track_caller]
    fn assert_near(p: Point2, x: f64, y: f64, tol: f64) {
        assert!(
            (p.x - x).abs() <= tol && (p.y - y).abs() <= tol,
            "expected ({x}, {y}), got ({}, {})",
            p.x,
            p.y
        );
    }

    /// Centres listed L5/S1 first, as the thesis builds them.
    fn centres(
        l5: (f64, f64),
        l4: (f64, f64),
        l3: (f64, f64),
        l2: (f64, f64),
        l1: (f64, f64),
    ) -> PerLevel<Point2> {
        let p = |(x, y): (f64, f64)| Point2::new(x, y);
        PerLevel([p(l1), p(l2), p(l3), p(l4), p(l5)])
    }

    /// A 3-4-5 spine: L4/L5 4 in straight above L5/S1, L3/L4 3 in anterior of L4/L5, so that
    /// `V_3 = (-3, 4)` has length 5. With sin(ALPHA_0) = 0.6, `V̂ = (-0.6, 0.8)` is `V_3`'s
    /// direction: BETA_3 = 0, BETA_4 = ALPHA_0 = 36.87 deg.
    fn three_four_five() -> (PerLevel<Point2>, Angle) {
        (
            centres(
                (0.0, 0.0),
                (0.0, 4.0),
                (-3.0, 4.0),
                (-3.0, 5.0),
                (-3.0, 6.0),
            ),
            Angle::from_radians(0.6f64.asin()),
        )
    }

    #[test]
    fn a1_distances_by_hand() {
        let (c, _) = three_four_five();
        let d = center_distances(&c);
        assert_eq!(d[Level::L4L5], 4.0);
        assert_eq!(d[Level::L3L4], 3.0);
        assert_eq!(d[Level::L2L3], 1.0);
        assert_eq!(d[Level::L1L2], 1.0);
        assert_eq!(d[Level::L5S1], 0.0);
    }

    #[test]
    fn a4_to_a7_at_thirty_degrees_by_hand() {
        // sin 30 = 1/2, cos 30 = sqrt(3)/2. L5/S1 at (1, 4); D = 1, 2, 3, 4 from L1 down.
        let c = centres(
            (1.0, 4.0),
            (1.0, 8.0),
            (1.0, 11.0),
            (1.0, 13.0),
            (1.0, 14.0),
        );
        let lt = alpha0_image(&c, deg(30.0));
        let h = 3f64.sqrt() / 2.0;
        assert_eq!(lt[Level::L5S1], Point2::new(1.0, 4.0)); // A.2-A.3
        assert_near(lt[Level::L4L5], 1.0 - 4.0 * 0.5, 4.0 + 4.0 * h, 1e-14); // A.4-A.5
        assert_near(lt[Level::L3L4], 1.0 - 7.0 * 0.5, 4.0 + 7.0 * h, 1e-14); // A.6-A.7
        assert_near(lt[Level::L2L3], 1.0 - 9.0 * 0.5, 4.0 + 9.0 * h, 1e-14);
        assert_near(lt[Level::L1L2], 1.0 - 10.0 * 0.5, 4.0 + 10.0 * h, 1e-14);
    }

    #[test]
    fn betas_of_the_three_four_five_spine() {
        let (c, alpha0) = three_four_five();
        let b = betas(&c, alpha0);
        assert!((b[Level::L4L5].radians() - alpha0.radians()).abs() < 1e-15);
        assert!(b[Level::L3L4].radians().abs() < 1e-15);
        assert_eq!(b[Level::L5S1], Angle::ZERO);
    }

    #[test]
    fn spine_flexion_at_half_alpha0_by_hand() {
        // frac = 1/2. ALPHA_0 / 2 = atan(1/3), so L4's line (turned by BETA_4 / 2 from the
        // vertical) is (-1, 3)/sqrt(10): u_4 = 4 (-1, 3) / sqrt(10).
        // L3's line keeps V_3's direction (-0.6, 0.8) (BETA_3 = 0). On it, t (-0.6, 0.8) is at
        // distance 3 from u_4 where t^2 - 2 t (d . u_4) + |u_4|^2 - 9 = 0, d . u_4 =
        // (4/sqrt(10)) (0.6 + 2.4) = 12/sqrt(10): t = 12/sqrt(10) +- sqrt(14.4 - 7).
        let (c, alpha0) = three_four_five();
        let uf = spine_flexion(&c, alpha0, alpha0 * 0.5).unwrap();
        let s10 = 10f64.sqrt();
        assert_near(uf[Level::L5S1], 0.0, 0.0, 0.0);
        assert_near(uf[Level::L4L5], -4.0 / s10, 12.0 / s10, 1e-14);
        let t = 12.0 / s10 + 7.4f64.sqrt();
        assert_near(uf[Level::L3L4], -0.6 * t, 0.8 * t, 1e-14);
        // The other root, t = 12/sqrt(10) - sqrt(7.4) = 1.0744 in, is 3.9 in from the upright
        // L3/L4 centre (-3, 4); this one is 1.5 in from it: the thesis's closest-to-previous
        // choice (A.27-A.32) with the upright image as the previous one agrees.
        let other = Point2::new(-0.6, 0.8).to_vec() * (12.0 / s10 - 7.4f64.sqrt());
        let upright = c[Level::L3L4];
        assert!(uf[Level::L3L4].distance(upright) < (Point2::ORIGIN + other).distance(upright));
    }

    #[test]
    fn upright_roots_of_the_three_four_five_spine() {
        // At ALPHA = 0 L3's line is V_3's direction and the circle about (0, 4) has radius 3:
        // t^2 - 6.4 t + 7 = 0, t = 5 or 1.4; the rule takes 5, the upright (-3, 4).
        let (c, alpha0) = three_four_five();
        let uf = spine_flexion(&c, alpha0, Angle::ZERO).unwrap();
        for l in Level::ALL {
            assert!(
                uf[l].distance(c[l]) < 1e-14,
                "{l}: {:?} vs {:?}",
                uf[l],
                c[l]
            );
        }
    }

    #[test]
    fn a14_slope_angle_is_the_turned_level_vector() {
        // Eq. A.14 literally: slope = 90 + BETA (frac - 1) + ALPHA_0, for a level vector 10 deg
        // posterior of the vertical (angle 80 deg from +x) and ALPHA_0 = 40: BETA = 50 deg.
        let v_unit = Vec2::from_angle(deg(80.0));
        let beta = deg(50.0);
        for frac in [0.0, 0.25, 0.5, 0.9] {
            let slope_deg = 90.0 + 50.0 * (frac - 1.0) + 40.0;
            let d = line_direction(v_unit, beta, frac);
            let (s, c) = deg(slope_deg).sin_cos();
            assert!(
                (d.x - c).abs() < 1e-15 && (d.y - s).abs() < 1e-15,
                "frac {frac}"
            );
        }
    }

    #[test]
    fn signed_beta_when_the_level_is_anterior_of_the_alpha0_line() {
        // V_4 = (-1, 1) leans 45 deg anterior; V̂ at ALPHA_0 = 8 deg leans 8 deg. The turn from
        // V_4 to V̂ is -37 deg (backwards); the unsigned arccos of A.12 gives +37 deg, and A.14
        // at frac = 0 would then point at 90 - 37 + 8 = 61 deg instead of V_4's 135 deg.
        let c = centres(
            (0.0, 0.0),
            (-1.0, 1.0),
            (-1.0, 2.0),
            (-1.0, 3.0),
            (-1.0, 4.0),
        );
        let b = betas(&c, deg(8.0));
        assert!((b[Level::L4L5].degrees() - (-37.0)).abs() < 1e-12);
        let uf = spine_flexion(&c, deg(8.0), Angle::ZERO).unwrap();
        for l in Level::ALL {
            assert!(uf[l].distance(c[l]) < 1e-14, "{l}");
        }
    }

    #[test]
    fn hip_flexion_a38_a39_by_hand() {
        // Rotating the ALPHA_0 image by ANG = 90 deg maps (x, y) to (-y, x).
        let (c, alpha0) = three_four_five();
        let lt = alpha0_image(&c, alpha0);
        let xr = hip_flexion(&c, alpha0, alpha0 + deg(90.0));
        for l in Level::ALL {
            assert_near(xr[l], -lt[l].y, lt[l].x, 1e-14);
        }
        // L3's image at ALPHA_0: 7 in along (-0.6, 0.8) from the origin.
        assert_near(lt[Level::L3L4], -4.2, 5.6, 1e-14);
    }

    #[test]
    fn a_line_that_misses_the_circle_is_an_error() {
        // L4/L5 4 in above L5/S1; L3/L4 on the line 30 deg anterior of the vertical, just
        // beyond tangency with the circle of radius D_3 = 2.05 about L4/L5 (4 sin 30 = 2), so
        // that its distance from L5/S1 grows fast as the two lines close:
        // t_3(theta) = 4 cos(theta) + sqrt(2.05^2 - 16 sin^2(theta)), theta = 30 deg (1 - frac).
        // L2/L3 on the line 20 deg further anterior, 0.05 in beyond the upright tangency.
        let t3 =
            |theta: f64| 4.0 * theta.cos() + (2.05f64.powi(2) - 16.0 * theta.sin().powi(2)).sqrt();
        let (th3, th2) = (30f64.to_radians(), 20f64.to_radians());
        let dir = |deg: f64| Vec2::from_angle(Angle::from_degrees(deg));
        let c3 = Point2::ORIGIN + dir(120.0) * t3(th3);
        let d2 = t3(th3) * th2.sin() + 0.05;
        let t2 = t3(th3) * th2.cos() + (d2 * d2 - (t3(th3) * th2.sin()).powi(2)).sqrt();
        let c2 = Point2::ORIGIN + dir(140.0) * t2;
        let c1 = c2 + dir(140.0);
        let c = PerLevel([c1, c2, c3, Point2::new(0.0, 4.0), Point2::ORIGIN]);
        assert!((c[Level::L3L4].distance(c[Level::L4L5]) - 2.05).abs() < 1e-12);
        assert!(check_stacked(&c).is_ok());
        assert!(spine_flexion(&c, deg(50.0), Angle::ZERO).is_ok());
        // frac = 0.1: L3/L4 is t_3(27 deg) = 4.515 in out and L2/L3's line has closed to 18
        // deg from L3's: it passes 4.515 sin 18 = 1.395 in from L3/L4, beyond D_2 = 1.389 in.
        let gap_expected = t3(0.9 * th3) * (0.9 * th2).sin() - d2;
        assert!(gap_expected > 0.005);
        match spine_flexion(&c, deg(50.0), deg(5.0)) {
            Err(KinematicsError::LineMissesCircle {
                level,
                below,
                gap_in,
                radius_in,
                ..
            }) => {
                assert_eq!((level, below), (Level::L2L3, Level::L3L4));
                assert!(
                    (gap_in - gap_expected).abs() < 1e-12,
                    "{gap_in} vs {gap_expected}"
                );
                assert!((radius_in - d2).abs() < 1e-12);
            }
            other => panic!("expected LineMissesCircle at L2/L3, got {other:?}"),
        }
    }

    #[test]
    fn centres_that_do_not_stack_are_rejected() {
        // L3/L4 below L4/L5 on the line from L5/S1: the upper root would not give it back.
        let c = centres((0.0, 0.0), (0.0, 4.0), (0.0, 3.0), (0.0, 5.0), (0.0, 6.0));
        match check_stacked(&c) {
            Err(KinematicsError::UprightNotStacked {
                level, along_in, ..
            }) => {
                assert_eq!(level, Level::L3L4);
                assert_eq!(along_in, -1.0);
            }
            other => panic!("expected UprightNotStacked, got {other:?}"),
        }
        let (ok, _) = three_four_five();
        assert!(check_stacked(&ok).is_ok());
    }
}
