//! Why a scenario could not be run. Bad input is an error; an infeasible ligament limit is
//! reported here too, because a response that cannot carry the load has no activities.

use lumbar_anatomy::AnatomyError;
use lumbar_kinematics::KinematicsError;
use lumbar_statics::StaticsError;

/// A response problem or scenario that cannot be solved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The subject file is invalid.
    #[error(transparent)]
    Anatomy(#[from] AnatomyError),
    /// The posture cannot be computed (ALPHA_0, flexion angle, fraction out of range...).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The system equations cannot be built (a vanishing ligament lever arm, bad weights...).
    #[error(transparent)]
    Statics(#[from] StaticsError),
    /// No activity carries the load within the constraints.
    #[error("no muscle activity satisfies the constraints: {conflict}")]
    Infeasible {
        /// The constraints that cannot hold together, in words (which level's limit).
        conflict: String,
    },
    /// The QP solver did not finish (iteration limit, numerical breakdown).
    #[error("the QP solver did not reach an optimum: {reason}")]
    Solver {
        /// What happened.
        reason: String,
    },
    /// A scenario file is invalid.
    #[error("scenario: {0}")]
    Scenario(String),
}
