//! Why a posture could not be computed. Every message names the value and the valid range.

use lumbar_anatomy::Level;

/// Bad input to [`flex`](crate::flex) or [`Posture::center_of_reaction`](crate::Posture::center_of_reaction),
/// or an upright geometry for which appendix A's construction has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// ALPHA_0 is not a finite angle strictly between 0 and 90 degrees.
    #[error(
        "ALPHA_0 is {alpha0_deg} deg; it must be a finite angle in (0, 90) deg (Table 8.1 uses 8 to 48 deg)"
    )]
    Alpha0OutOfRange {
        /// The value given, in degrees.
        alpha0_deg: f64,
    },
    /// The flexion angle ALPHA is not a finite angle in [0, 90] degrees.
    #[error(
        "the flexion angle ALPHA is {flexion_deg} deg; it must be a finite angle in [0, 90] deg (0 is the erect stance)"
    )]
    FlexionOutOfRange {
        /// The value given, in degrees.
        flexion_deg: f64,
    },
    /// A center-of-reaction fraction is not finite or lies beyond the subject's limit.
    #[error(
        "center of reaction at {level}: the fraction of the disc depth is {fraction}; it must be finite and within [-{limit}, {limit}] (the subject's model.reaction_fraction_limit)"
    )]
    FractionOutOfRange {
        /// The level asked for.
        level: Level,
        /// The fraction given (positive anterior of the disc centre).
        fraction: f64,
        /// The subject's `reaction_fraction_limit`.
        limit: f64,
    },
    /// Appendix A step 1 has no answer: the line through L5/S1 misses the circle about the
    /// level below.
    #[error(
        "at ALPHA = {flexion_deg} deg the centre of rotation of {level} cannot be placed: the line through L5/S1 at slope angle {slope_deg} deg (eq. A.14) passes {gap_in} in outside the circle of radius D = {radius_in} in about the centre of {below} (eq. A.20); the line must meet the circle"
    )]
    LineMissesCircle {
        /// The level being placed.
        level: Level,
        /// The level below, the circle's centre.
        below: Level,
        /// The flexion angle, in degrees.
        flexion_deg: f64,
        /// The slope angle of eq. A.14, in degrees.
        slope_deg: f64,
        /// The circle's radius D_i (eq. A.1), in inches.
        radius_in: f64,
        /// How far outside the circle the line passes, in inches (> 0).
        gap_in: f64,
    },
    /// The upright centres do not stack: the root rule (the intersection farther along the
    /// line from L5/S1) would not give back the upright centre of `level` at ALPHA = 0.
    #[error(
        "upright geometry: the centre of rotation of {level} lies {along_in} in along the direction from L5/S1 to it, measured from the centre of {below}; it must lie beyond it (> {min_in} in) for appendix A's construction to give back the erect stance"
    )]
    UprightNotStacked {
        /// The level whose upright centre is out of place.
        level: Level,
        /// The level below it.
        below: Level,
        /// `(c_level - c_below) . (c_level - c_L5/S1) / |c_level - c_L5/S1|`, in inches.
        along_in: f64,
        /// The smallest accepted value, in inches.
        min_in: f64,
    },
    /// A coordinate of the posture overflowed (a subject with absurdly large numbers).
    #[error(
        "the posture at ALPHA = {flexion_deg} deg has a non-finite coordinate; the subject's lengths must be of human scale (inches)"
    )]
    NonFinitePosture {
        /// The flexion angle, in degrees.
        flexion_deg: f64,
    },
}
