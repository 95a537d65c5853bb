//! Why the system equations could not be built.

use lumbar_anatomy::Level;

/// Bad input to the statics layer. Each message names the level, strand or weight and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StaticsError {
    /// A number that must be finite is not.
    #[error("`{field}` must be a finite number, got {value}")]
    NonFinite {
        /// What the number is.
        field: String,
        /// The value found.
        value: f64,
    },
    /// The load in the hands is negative.
    #[error("`load_lb` is {value}; the load held in the hands must be >= 0 lb")]
    NegativeLoad {
        /// The value found.
        value: f64,
    },
    /// The placed points do not match the subject.
    #[error("the geometry places {found} points but the subject has {expected}")]
    PointCount {
        /// Points in the subject.
        expected: usize,
        /// Points given.
        found: usize,
    },
    /// A strand's two ends coincide in this posture, so it has no line of action.
    #[error(
        "strand `{strand}` has no line of action in this posture: its ends are {length_in} in apart"
    )]
    CollapsedStrand {
        /// The strand (muscle/strand or ligament/strand).
        strand: String,
        /// The distance between its ends, in inches.
        length_in: f64,
    },
    /// The midline-ligament strand that is new at a level has (almost) no lever arm about that
    /// level's center of reaction, so eqs. B.47-B.63 divide by zero.
    #[error(
        "ligament strand `{strand}` has a lever arm of {lever_arm_in} in about the center of reaction of {level} (eqs. B.47-B.63 divide by it); it must be at least {minimum_in} in: move the strand's attachment points or the center of reaction"
    )]
    LigamentLeverArm {
        /// The level.
        level: Level,
        /// The strand.
        strand: String,
        /// The signed lever arm found, in inches.
        lever_arm_in: f64,
        /// The smallest |lever arm| accepted, in inches.
        minimum_in: f64,
    },
    /// A weight of eq. 7.1 is out of range.
    #[error("weight `{name}` is {value}; {valid}")]
    Weight {
        /// P1 .. P5.
        name: &'static str,
        /// The value found.
        value: f64,
        /// What would be valid.
        valid: &'static str,
    },
    /// The ligament tension limit is not a positive number.
    #[error("`t_lim_lb` is {value}; the ligament tension limit T_LIM must be a number > 0 lb")]
    TensionLimit {
        /// The value found.
        value: f64,
    },
}

pub(crate) fn finite(field: impl FnOnce() -> String, value: f64) -> Result<f64, StaticsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(StaticsError::NonFinite {
            field: field(),
            value,
        })
    }
}
