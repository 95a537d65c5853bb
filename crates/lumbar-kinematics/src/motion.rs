//! Rigid motions of the plane: how a body gets from the erect stance to a posture.

use lumbar_geom::{Angle, Point2, Vec2};

/// A rigid motion of the sagittal plane (rotation and translation, no reflection), written as
/// a rotation by [`rotation`](Self::rotation) about a pivot that is carried from
/// [`pivot`](Self::pivot) (upright) to [`pivot_image`](Self::pivot_image):
///
/// `apply(p) = pivot_image + R(rotation) (p - pivot)`.
///
/// Counter-clockwise positive, as everywhere in lumbar ([`lumbar_geom`]): a positive rotation
/// flexes forward.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RigidMotion {
    rotation: Angle,
    pivot: Point2,
    pivot_image: Point2,
}

impl RigidMotion {
    /// The motion that moves nothing.
    pub const IDENTITY: RigidMotion = RigidMotion {
        rotation: Angle::ZERO,
        pivot: Point2::ORIGIN,
        pivot_image: Point2::ORIGIN,
    };

    /// Rotation by `rotation` about `pivot`, then the translation that takes `pivot` to
    /// `pivot_image`.
    pub fn new(rotation: Angle, pivot: Point2, pivot_image: Point2) -> Self {
        Self {
            rotation,
            pivot,
            pivot_image,
        }
    }

    /// Rotation by `angle` about a fixed `centre`.
    pub fn rotation_about(centre: Point2, angle: Angle) -> Self {
        Self::new(angle, centre, centre)
    }

    /// The rotation angle, counter-clockwise positive.
    pub fn rotation(&self) -> Angle {
        self.rotation
    }

    /// The pivot, in the erect stance.
    pub fn pivot(&self) -> Point2 {
        self.pivot
    }

    /// Where the pivot goes.
    pub fn pivot_image(&self) -> Point2 {
        self.pivot_image
    }

    /// Where the motion takes the point `p`.
    pub fn apply(&self, p: Point2) -> Point2 {
        self.pivot_image + (p - self.pivot).rotated(self.rotation)
    }

    /// How the motion turns a direction or a force (rotation only).
    pub fn apply_vec(&self, v: Vec2) -> Vec2 {
        v.rotated(self.rotation)
    }

    /// The translation part: where the motion takes the origin, as a vector.
    pub fn translation(&self) -> Vec2 {
        self.apply(Point2::ORIGIN) - Point2::ORIGIN
    }

    /// This motion followed by `next`.
    pub fn then(&self, next: &RigidMotion) -> RigidMotion {
        RigidMotion::new(
            self.rotation + next.rotation,
            self.pivot,
            next.apply(self.pivot_image),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turn_about_a_pivot_by_hand() {
        // Rotate (3, 1) by +90 deg about (1, 1): the arm (2, 0) becomes (0, 2), so (1, 3); then
        // carry the pivot to (5, 5): (5, 7).
        let m = RigidMotion::new(
            Angle::from_degrees(90.0),
            Point2::new(1.0, 1.0),
            Point2::new(5.0, 5.0),
        );
        let p = m.apply(Point2::new(3.0, 1.0));
        assert!(
            (p.x - 5.0).abs() < 1e-15 && (p.y - 7.0).abs() < 1e-15,
            "{p:?}"
        );
        assert_eq!(m.apply(Point2::new(1.0, 1.0)), Point2::new(5.0, 5.0));
        let v = m.apply_vec(Vec2::new(1.0, 0.0));
        assert!(v.x.abs() < 1e-15 && (v.y - 1.0).abs() < 1e-15);
    }

    #[test]
    fn composition_applies_in_order() {
        let a = RigidMotion::new(
            Angle::from_degrees(30.0),
            Point2::new(0.5, 2.0),
            Point2::new(-1.0, 3.0),
        );
        let b = RigidMotion::rotation_about(Point2::ORIGIN, Angle::from_degrees(25.0));
        let ab = a.then(&b);
        for p in [
            Point2::new(0.0, 0.0),
            Point2::new(3.0, -2.0),
            Point2::new(-7.0, 9.0),
        ] {
            let q1 = b.apply(a.apply(p));
            let q2 = ab.apply(p);
            assert!(q1.distance(q2) < 1e-13, "{q1:?} vs {q2:?}");
        }
        assert_eq!(
            RigidMotion::IDENTITY.apply(Point2::new(2.5, -1.0)),
            Point2::new(2.5, -1.0)
        );
        let t = a.translation();
        assert_eq!(Point2::ORIGIN + t, a.apply(Point2::ORIGIN));
    }
}
