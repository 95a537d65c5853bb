//! Bad input is an error; an outcome (infeasible, not convex, iteration limit) is a value.

use crate::ConstraintId;

/// A problem, a setting or a warm start that cannot be used as given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum QpError {
    /// The problem has no variables.
    #[error("the problem has n = 0 variables; give at least one (linear term of length n >= 1)")]
    Empty,
    /// A matrix or vector has the wrong size.
    #[error(
        "{field}: expected length {expected}, got {got}; every block must match n and its row count"
    )]
    DimensionMismatch {
        /// Which field (e.g. `inequalities.lower`).
        field: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        got: usize,
    },
    /// A NaN or infinite number where a finite one is needed.
    #[error(
        "{field}[{row}][{col}] = {value} is not finite; replace it by a finite number (only bounds may be infinite, -inf below and +inf above)"
    )]
    NonFinite {
        /// Which field.
        field: &'static str,
        /// Row (or index) of the entry.
        row: usize,
        /// Column of the entry (0 for vectors).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// `G` is not symmetric.
    #[error(
        "hessian is not symmetric: G[{row}][{col}] = {lower} but G[{col}][{row}] = {upper}; pass (G + G')/2"
    )]
    AsymmetricHessian {
        /// Row of the lower-triangle entry.
        row: usize,
        /// Column of the lower-triangle entry.
        col: usize,
        /// `G[row][col]`.
        lower: f64,
        /// `G[col][row]`.
        upper: f64,
    },
    /// A lower bound above its upper bound.
    #[error(
        "bounds of x[{index}]: lower = {lower} > upper = {upper}; swap them or fix the variable with lower == upper"
    )]
    BoundsCrossed {
        /// The variable.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A warm-start working set names a constraint that the problem does not have.
    #[error(
        "warm start: {id} does not exist in this problem (or is an infinite bound); pass a working set from a problem of the same shape"
    )]
    UnknownConstraint {
        /// The offending id.
        id: ConstraintId,
    },
    /// Invalid solver settings.
    #[error("bad settings: {0}")]
    Settings(#[from] SettingsError),
}

/// Invalid [`Settings`](crate::Settings).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SettingsError {
    /// A tolerance that is not a positive finite number.
    #[error("{field} must be a finite number > 0 (and < 1), got {value}")]
    Tolerance {
        /// Which setting.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// `max_iterations = 0`.
    #[error("max_iterations must be >= 1, got 0 (the default is 5000)")]
    ZeroIterations,
}
