//! Lines and circles, and their intersection (appendix A, step 2), written as a point and a
//! direction so that the thesis's vertical-line special case (step 2.6) does not arise.

use crate::{Point2, Vec2};

/// An infinite line through `point` with unit `direction`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Line {
    /// A point on the line.
    pub point: Point2,
    /// The line's direction, of unit length.
    pub direction: Vec2,
}

/// A circle of `radius` inches about `centre`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Circle {
    /// The centre.
    pub centre: Point2,
    /// The radius, in inches.
    pub radius: f64,
}

/// Where a line meets a circle: two points, ordered by their parameter along the line
/// (`near` has the smaller `t` in `point + t * direction`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum LineCircle {
    /// The line misses the circle; `gap` is how far it passes outside, in inches.
    Miss {
        /// Distance from the circle to the line, in inches (> 0).
        gap: f64,
    },
    /// The line meets the circle at `t_low <= t_high` (equal when tangent).
    Meet {
        /// Parameter of the first intersection.
        t_low: f64,
        /// Parameter of the second intersection.
        t_high: f64,
    },
}

impl Line {
    /// The line through `point` along `direction`; `None` if `direction` has no length.
    pub fn new(point: Point2, direction: Vec2) -> Option<Line> {
        Some(Line {
            point,
            direction: direction.normalized()?,
        })
    }

    /// The point at parameter `t` (inches along the direction).
    pub fn at(&self, t: f64) -> Point2 {
        self.point + self.direction * t
    }

    /// Intersects this line with a circle (eqs. A.19–A.26, solved in the line's own parameter,
    /// which is well conditioned for every direction, vertical included).
    pub fn intersect(&self, circle: &Circle) -> LineCircle {
        // |p + t d - c|^2 = r^2 with |d| = 1: t^2 + 2 t (d . w) + |w|^2 - r^2 = 0, w = p - c.
        let w = self.point - circle.centre;
        let b = self.direction.dot(w);
        // Distance from the centre to the line, computed without cancellation.
        let h = self.direction.cross(w).abs();
        let r = circle.radius;
        if h > r {
            return LineCircle::Miss { gap: h - r };
        }
        let half = ((r - h) * (r + h)).sqrt();
        LineCircle::Meet {
            t_low: -b - half,
            t_high: -b + half,
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::Angle;

    proptest! {
        #[test]
        fn intersections_lie_on_both(px in -10.0..10.0f64, py in -10.0..10.0f64, deg in 0.0..360.0f64,
                                     cx in -10.0..10.0f64, cy in -10.0..10.0f64, r in 0.1..20.0f64) {
            let line = Line::new(Point2::new(px, py), Vec2::from_angle(Angle::from_degrees(deg))).unwrap();
            let circle = Circle { centre: Point2::new(cx, cy), radius: r };
            match line.intersect(&circle) {
                LineCircle::Miss { gap } => {
                    prop_assert!(gap > 0.0);
                    let foot = line.at(-line.direction.dot(line.point - circle.centre));
                    prop_assert!((foot.distance(circle.centre) - r - gap).abs() < 1e-9);
                }
                LineCircle::Meet { t_low, t_high } => {
                    prop_assert!(t_low <= t_high);
                    for t in [t_low, t_high] {
                        prop_assert!((line.at(t).distance(circle.centre) - r).abs() < 1e-9);
                    }
                }
            }
        }
    }

    #[test]
    fn vertical_line_needs_no_special_case() {
        // Thesis step 2.6: a vertical line through (0, 0) and a circle of radius 5 about (3, 1).
        let line = Line::new(Point2::ORIGIN, Vec2::new(0.0, 1.0)).unwrap();
        let circle = Circle {
            centre: Point2::new(3.0, 1.0),
            radius: 5.0,
        };
        let LineCircle::Meet { t_high, .. } = line.intersect(&circle) else {
            panic!("the line meets the circle");
        };
        // A.34: y = cy + sqrt(r^2 - (x - cx)^2) = 1 + 4.
        assert!((line.at(t_high).y - 5.0).abs() < 1e-14);
        assert_eq!(line.at(t_high).x, 0.0);
    }
}
