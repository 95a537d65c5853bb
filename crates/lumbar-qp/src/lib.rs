//! lumbar-qp: a dense, strictly convex quadratic program solver.
//!
//! ```text
//! minimise    F(x) = 1/2 x'Gx + c'x + a                 (thesis D.1)
//! subject to  a_i'x  = b_i,  i in E                     (D.2, equalities)
//!             a_i'x >= b_i,  i in I                     (D.3, inequalities)
//!             l_j <= x_j <= u_j                         (bounds, infinite where absent)
//! ```
//!
//! with `G` symmetric positive definite, by the primal active-set method of the thesis's
//! appendix D: from a feasible point, the step that keeps the working set active
//! (`p = -Z (Z'GZ)^-1 Z'(Gx + c)`, D.12-D.17), the ratio test (D.18-D.23), the Kuhn-Tucker
//! multipliers from `R lambda = Q_1 grad F` (D.29-D.33), and the release of the most negative
//! multiplier. The solution `x*` is optimal when it is feasible and
//!
//! ```text
//! Gx* + c = sum_E lambda_i a_i + sum_I lambda_i a_i,  lambda_i >= 0 and lambda_i (a_i'x* - b_i) = 0 on I.
//! ```
//!
//! The solver works on the Cholesky-transformed problem (`J = L^-T Q`, so `Z'GZ = I`); it adds
//! a phase 1, anti-cycling, dependency checks, infeasibility certificates and an iteration
//! limit that appendix D leaves out. See [`ActiveSetSolver`] for the details.
//!
//! * Dense and small (7 to ~100 variables); after the workspace is sized a solve does not
//!   allocate. Inner loops are hand-written over contiguous slices of faer storage; faer's
//!   kernels take the cubic set-up from 24 variables on.
//! * Warm start: [`ActiveSetSolver::solve_from`] takes the previous working set and first
//!   checks, at the cost of one factorisation, whether it is still optimal.
//! * Bad input is a [`QpError`]; infeasibility, a non-positive-definite `G` and the iteration
//!   limit are outcomes ([`Status`], [`Outcome`]).
//! * Problems and reports are saved and replayed as JSON or TOML: [`mod@file`].
//!
//! ```
//! use lumbar_qp::{ActiveSetSolver, ConstraintId, Problem, Settings, Status};
//! use lumbar_qp::faer::{col, mat};
//!
//! // min x0^2 + x1^2 - 2 x0 - 5 x1  s.t.  x0 + 2 x1 <= 4,  x >= 0  (the start x = 0 is feasible)
//! let problem = Problem::new(mat![[2.0, 0.0], [0.0, 2.0]].as_ref(), col![-2.0, -5.0].as_ref())?
//!     .with_inequalities(mat![[-1.0, -2.0]].as_ref(), col![-4.0].as_ref())?
//!     .with_bounds(&[0.0, 0.0], &[f64::INFINITY, f64::INFINITY])?;
//! let mut solver = ActiveSetSolver::new(Settings::default())?;
//! assert_eq!(solver.solve(&problem)?, Status::Optimal);
//! let x = solver.x();
//! assert!((x[0] - 0.6).abs() < 1e-12 && (x[1] - 1.7).abs() < 1e-12);
//! assert_eq!(solver.working_set(), &[ConstraintId::Inequality(0)]);
//! assert!((solver.multipliers().inequalities[0] - 0.8).abs() < 1e-12);
//! assert!(solver.kkt().stationarity < 1e-12);
//! # Ok::<(), lumbar_qp::QpError>(())
//! ```

#![warn(clippy::disallowed_methods)]

pub use faer;

mod error;
pub mod file;
mod kernels;
mod outcome;
mod problem;
mod settings;
mod solver;

pub use error::{QpError, SettingsError};
pub use outcome::{Kkt, Multipliers, MultipliersRef, Outcome, Solution};
pub use problem::{ConstraintId, Problem};
pub use settings::Settings;
pub use solver::{ActiveSetSolver, Phase, Status, solve};
