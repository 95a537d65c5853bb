//! Points and vectors of the sagittal plane. A point is a location; a vector is a displacement,
//! direction or force. Point − point = vector, point + vector = point, and there is
//! deliberately no point + point.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

use serde::{Deserialize, Serialize};

use crate::Angle;

/// A location in the reference frame, in inches (see the crate docs for the frame).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point2 {
    /// Posterior coordinate, in inches.
    pub x: f64,
    /// Superior coordinate, in inches.
    pub y: f64,
}

/// A displacement, direction or force in the sagittal plane (inches, pounds or dimensionless,
/// as the name of the value that holds it says).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    /// Posterior component.
    pub x: f64,
    /// Superior component.
    pub y: f64,
}

impl Point2 {
    /// The origin of the reference frame: the hip joint centre.
    pub const ORIGIN: Point2 = Point2 { x: 0.0, y: 0.0 };

    /// A point from its coordinates in inches.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The vector from the origin to this point.
    pub fn to_vec(self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Distance to another point.
    pub fn distance(self, other: Point2) -> f64 {
        (other - self).norm()
    }

    /// This point rotated by `angle` about `centre` (counter-clockwise positive).
    pub fn rotated_about(self, centre: Point2, angle: Angle) -> Point2 {
        centre + (self - centre).rotated(angle)
    }

    /// Whether both coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }

    /// The point a fraction `t` of the way from `self` to `other`.
    pub fn lerp(self, other: Point2, t: f64) -> Point2 {
        self + (other - self) * t
    }
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// A vector from its components.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector at `angle` counter-clockwise from +x.
    pub fn from_angle(angle: Angle) -> Self {
        let (s, c) = angle.sin_cos();
        Self::new(c, s)
    }

    /// Dot product.
    pub fn dot(self, other: Vec2) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// z-component of `self × other`: counter-clockwise positive (thesis eq. B.7b).
    pub fn cross(self, other: Vec2) -> f64 {
        self.x * other.y - self.y * other.x
    }

    /// Euclidean length.
    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }

    /// This vector scaled to unit length, or `None` if its length is not a positive finite
    /// number.
    pub fn normalized(self) -> Option<Vec2> {
        let n = self.norm();
        (n.is_finite() && n > 0.0).then(|| self / n)
    }

    /// This vector rotated by `angle` (counter-clockwise positive).
    pub fn rotated(self, angle: Angle) -> Vec2 {
        let (s, c) = angle.sin_cos();
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }

    /// This vector rotated by +90 degrees.
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }

    /// The signed angle from `self` to `other`, in (−180°, 180°], counter-clockwise positive.
    pub fn angle_to(self, other: Vec2) -> Angle {
        Angle::from_radians(self.cross(other).atan2(self.dot(other)))
    }

    /// The angle of this vector counter-clockwise from +x.
    pub fn angle(self) -> Angle {
        Angle::from_radians(self.y.atan2(self.x))
    }

    /// Whether both components are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Sub for Point2 {
    type Output = Vec2;
    fn sub(self, rhs: Point2) -> Vec2 {
        Vec2::new(self.x - rhs.x, self.y - rhs.y)
    }
}

impl Add<Vec2> for Point2 {
    type Output = Point2;
    fn add(self, rhs: Vec2) -> Point2 {
        Point2::new(self.x + rhs.x, self.y + rhs.y)
    }
}

impl Sub<Vec2> for Point2 {
    type Output = Point2;
    fn sub(self, rhs: Vec2) -> Point2 {
        Point2::new(self.x - rhs.x, self.y - rhs.y)
    }
}

impl AddAssign<Vec2> for Point2 {
    fn add_assign(&mut self, rhs: Vec2) {
        *self = *self + rhs;
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, rhs: Vec2) -> Vec2 {
        Vec2::new(self.x + rhs.x, self.y + rhs.y)
    }
}

impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, rhs: Vec2) -> Vec2 {
        Vec2::new(self.x - rhs.x, self.y - rhs.y)
    }
}

impl AddAssign for Vec2 {
    fn add_assign(&mut self, rhs: Vec2) {
        *self = *self + rhs;
    }
}

impl SubAssign for Vec2 {
    fn sub_assign(&mut self, rhs: Vec2) {
        *self = *self - rhs;
    }
}

impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, rhs: f64) -> Vec2 {
        Vec2::new(self.x * rhs, self.y * rhs)
    }
}

impl Mul<Vec2> for f64 {
    type Output = Vec2;
    fn mul(self, rhs: Vec2) -> Vec2 {
        rhs * self
    }
}

impl Div<f64> for Vec2 {
    type Output = Vec2;
    fn div(self, rhs: f64) -> Vec2 {
        Vec2::new(self.x / rhs, self.y / rhs)
    }
}

impl std::iter::Sum for Vec2 {
    fn sum<I: Iterator<Item = Vec2>>(iter: I) -> Vec2 {
        iter.fold(Vec2::ZERO, |a, b| a + b)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn coord() -> impl Strategy<Value = f64> {
        -100.0..100.0f64
    }

    proptest! {
        #[test]
        fn point_plus_difference_is_the_other_point(ax in coord(), ay in coord(), bx in coord(), by in coord()) {
            let a = Point2::new(ax, ay);
            let b = Point2::new(bx, by);
            let back = a + (b - a);
            prop_assert!((back.x - b.x).abs() <= 1e-12 && (back.y - b.y).abs() <= 1e-12);
        }

        #[test]
        fn cross_is_antisymmetric(ax in coord(), ay in coord(), bx in coord(), by in coord()) {
            let a = Vec2::new(ax, ay);
            let b = Vec2::new(bx, by);
            prop_assert_eq!(a.cross(b), -b.cross(a));
        }

        #[test]
        fn rotation_preserves_length_and_dot(ax in coord(), ay in coord(), bx in coord(), by in coord(), deg in -360.0..360.0f64) {
            let a = Vec2::new(ax, ay);
            let b = Vec2::new(bx, by);
            let r = Angle::from_degrees(deg);
            let scale = 1.0 + a.norm() * b.norm();
            prop_assert!((a.rotated(r).norm() - a.norm()).abs() <= 1e-12 * (1.0 + a.norm()));
            prop_assert!((a.rotated(r).dot(b.rotated(r)) - a.dot(b)).abs() <= 1e-11 * scale);
            prop_assert!((a.rotated(r).cross(b.rotated(r)) - a.cross(b)).abs() <= 1e-11 * scale);
        }

        #[test]
        fn angle_to_undoes_rotation(ax in coord(), ay in coord(), deg in -179.0..179.0f64) {
            let a = Vec2::new(ax, ay);
            prop_assume!(a.norm() > 1e-3);
            let r = Angle::from_degrees(deg);
            prop_assert!((a.angle_to(a.rotated(r)).degrees() - deg).abs() < 1e-9);
        }
    }

    #[test]
    fn perp_is_plus_ninety_degrees() {
        let v = Vec2::new(3.0, -2.0);
        let r = v.rotated(Angle::from_degrees(90.0));
        assert!((v.perp() - r).norm() < 1e-14);
        assert_eq!(v.cross(v.perp()), v.dot(v));
    }

    #[test]
    fn zero_vector_has_no_direction() {
        assert_eq!(Vec2::ZERO.normalized(), None);
        assert_eq!(Vec2::new(f64::NAN, 0.0).normalized(), None);
    }
}
