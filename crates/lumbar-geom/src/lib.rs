//! Sagittal-plane geometry for lumbar: the one home of points, vectors, angles, unit-carrying
//! types, the reference frame and its sign conventions.
//!
//! # Reference frame (the thesis's own)
//!
//! Sagittal plane. **+y is superior. The subject faces −x, so +x is posterior.** Appendix A
//! moves the flexing spine towards −x (eqs. A.4–A.7) and rotates about the origin for hip
//! flexion (A.38–A.39), so **the origin is the hip joint centre**. **Angles and moments are
//! counter-clockwise positive** (eq. B.7b): forward flexion is a positive rotation, a load held
//! in the hands has a positive (flexing) moment at every level, and the erector spinae's moment
//! is negative. 0° flexion is the erect stance (ch. 5.5). Shear is positive anterior along the
//! disc bisector; compression is positive towards the joint below (ch. 6.2).
//!
//! Source data in other frames (`shared/data/anatomy` is +x anterior, origin at L5/S1, in
//! millimetres) is converted once, when a fixture is built, with [`MM_PER_IN`].
//!
//! # Units
//!
//! All of lumbar works in the thesis's units: inches, pounds (force), lb/in² (psi), in·lb, and
//! degrees at input and output. For statics these units are coherent, so no conversion factor
//! appears inside the model. [`Angle`] stores radians and reads and writes degrees. Raw `f64`
//! values carry their unit in their name (`_in`, `_lb`, `_psi`, `_deg`, `_inlb`, `_in2`).
//! Results are converted to SI for users (N, N·m, mm, kPa) in one module, [`si`], with exact
//! factors.
//!
//! ```
//! use lumbar_geom::{Angle, Point2, Vec2};
//! let l5s1 = Point2::new(1.0, 5.4);
//! let hands = Point2::new(-12.0, 10.0);          // in front of L5/S1: anterior is -x
//! let weight = Vec2::new(0.0, -50.0);            // 50 lb, downwards
//! let moment_inlb = (hands - l5s1).cross(weight);
//! assert!(moment_inlb > 0.0);                    // a load in the hands flexes the spine
//! let flexed = Vec2::new(0.0, 1.0).rotated(Angle::from_degrees(90.0));
//! assert!((flexed.x + 1.0).abs() < 1e-15);       // +90 deg turns "up" into "anterior"
//! ```

#![warn(clippy::disallowed_methods)]

mod angle;
mod line;
mod point;
pub mod si;
mod units;

pub use angle::Angle;
pub use line::{Circle, Line, LineCircle};
pub use point::{Point2, Vec2};
pub use units::{InchPounds, Inches, Pounds, Psi, SquareInches};

/// Millimetres per inch, exact (also [`si::MM_PER_IN`]).
pub const MM_PER_IN: f64 = si::MM_PER_IN;

/// A length below which two points are taken to coincide, in inches (0.0001 in = 2.5 µm: far
/// below any anatomical measurement, far above rounding error at human scale).
pub const COINCIDENT_IN: f64 = 1e-4;

/// The unit vector pointing anterior in the upright reference frame: the subject faces −x.
pub const ANTERIOR: Vec2 = Vec2 { x: -1.0, y: 0.0 };
/// The unit vector pointing superior in the upright reference frame.
pub const SUPERIOR: Vec2 = Vec2 { x: 0.0, y: 1.0 };

/// Converts a point given in the shared anatomy data's frame (millimetres, +x anterior, +y
/// superior, any origin) to the thesis's axes (inches, +x posterior, +y superior, same origin).
///
/// This is the single place where the data's axes meet ours; the origin is moved separately
/// (subject files give the hip joint centre in their own coordinates).
pub fn from_anterior_mm(x_anterior_mm: f64, y_superior_mm: f64) -> Point2 {
    Point2::new(-x_anterior_mm / MM_PER_IN, y_superior_mm / MM_PER_IN)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pins the frame: when someone flips an axis, this test fails first.
    #[test]
    fn a_load_in_the_hands_flexes_the_spine() {
        let l5s1 = Point2::new(1.0, 5.4); // above and behind the hip
        let hands = Point2::new(-12.0, 10.0); // in front of L5/S1 (anterior is -x)
        let weight = Vec2::new(0.0, -50.0); // 50 lb, downwards
        let moment = (hands - l5s1).cross(weight); // +650 in*lb
        assert!(
            moment > 0.0,
            "flexing moments are counter-clockwise (positive), got {moment}"
        );
        assert_eq!(moment, 650.0);
    }

    #[test]
    fn forward_flexion_is_a_positive_rotation_towards_anterior() {
        let trunk = SUPERIOR.rotated(Angle::from_degrees(30.0));
        assert!(trunk.dot(ANTERIOR) > 0.0, "flexed trunk must lean anterior");
        assert!((trunk.x - (-0.5)).abs() < 1e-15);
    }

    #[test]
    fn erector_spinae_behind_the_joint_extends() {
        // A muscle behind the joint (posterior, +x) pulling down has a negative moment.
        let joint = Point2::new(0.0, 0.0);
        let insertion = Point2::new(2.0, 3.0);
        let pull = Vec2::new(0.0, -10.0);
        assert!((insertion - joint).cross(pull) < 0.0);
    }

    #[test]
    fn data_frame_anterior_becomes_negative_x() {
        let p = from_anterior_mm(25.4, 50.8);
        assert_eq!(p, Point2::new(-1.0, 2.0));
        assert!((p - Point2::ORIGIN).dot(ANTERIOR) > 0.0);
    }
}
