//! Regression tests for what the `qp_solve` fuzz target found (docs/reliability.md).

use lumbar_qp::faer::{Col, Mat};
use lumbar_qp::{ActiveSetSolver, ConstraintId, Problem, Settings, Status};

use crate::common::solver_on;

/// The solver declines to answer: a clean [`Status::NumericalBreakdown`] (no iterate, no NaN,
/// never a wrong `Optimal`) where a better answer exists (each test's doc gives it, computed
/// in exact rational arithmetic from the problem's f64 data). A solver that finds the better
/// answer fails this: then assert that answer instead.
#[track_caller]
fn open_gap(s: &ActiveSetSolver, status: Status) {
    assert_eq!(
        status,
        Status::NumericalBreakdown,
        "an open finding changed its answer: assert the better one now"
    );
    assert!(
        s.x().iter().all(|v| *v == 0.0),
        "a breakdown reports no iterate"
    );
}

/// fuzz/seeds/qp_solve/breakdown-linear-1e300: min 0.15 x^2 - 1e300 x subject to 0.785 x >=
/// -0.214. The optimum, 3.3e300, and the objective, -1.7e600, do not fit in f64: the solver
/// reports a numerical breakdown (no point), not a panic, not a NaN presented as an optimum.
/// The finding was the harness's, not the solver's: the target first counted every breakdown
/// as a failure (original message: `the solver answered NumericalBreakdown`); it now accepts
/// one when the data reach 1e150.
#[test]
fn a_linear_term_of_1e300_is_a_numerical_breakdown_not_a_panic() {
    let g = Mat::from_fn(1, 1, |_, _| 0.3016530694153644);
    let c = Col::from_fn(1, |_| -1e300);
    let a = Mat::from_fn(1, 1, |_, _| 0.7853871331482134);
    let b = Col::from_fn(1, |_| -0.2142030411466039);
    let p = Problem::new(g.as_ref(), c.as_ref())
        .unwrap()
        .with_inequalities(a.as_ref(), b.as_ref())
        .unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}

/// fuzz/seeds/qp_solve/optimal-but-infeasible-rows-3e105: x fixed at 70588 by its bounds, and
/// the rows -3.1e105 x >= -3.1e105 (x <= 1) and -3.1e105 x >= 70588 (x <= -2.3e-101) cannot
/// hold; the solver reports `Optimal` at x = 70588. (The same defect with rows of norm 1,
/// `x = 2` and `x <= 1`, is reported `infeasible`: the scale of the rows matters.)
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 2.2093772139802785e110, dual:
/// 0.0, complementarity: 0.0, stationarity: 0.0 }, x [70588.23531055274]`.
///
/// Root cause: phase 1 relaxed every row as `a'x + s >= b`, with the elastic variable's
/// coefficient 1 whatever `|a|`. Next to a row of norm 3e105 that 1 is below the dependency
/// tolerance, so the violated rows counted as dependent on the fixed variable, were skipped,
/// and phase 1 drove `s` to 0 past them. Phase 1 now relaxes `a'x + |a| s >= b` (`s` is a
/// distance in x-space), decides feasibility from fresh residuals, and names the conflict by
/// the multipliers of the normalised rows.
#[test]
fn a_fixed_variable_violating_rows_of_norm_3e105_is_not_optimal() {
    let text = r#"{"n": 1, "hessian": [[2214430.0137740034]], "linear": [70588.23531055274],
        "inequalities": {"matrix": [[-3.1299510524099795e105], [-3.1299510524099795e105], [70588.23531055274]],
                         "lower": [-3.1299510524099795e105, 70588.23531055274, 70588.23531055274]},
        "bounds": {"lower": [70588.23531055274], "upper": [70588.23531055274]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    assert!(matches!(status, Status::Infeasible { .. }), "{status:?}");
    // x = 70588 (fixed) and -3.1e105 x >= 70588 cannot hold together
    assert_eq!(
        s.conflicting(),
        &[ConstraintId::Inequality(1), ConstraintId::Lower(0)]
    );
}

/// fuzz/seeds/qp_solve/stationarity-1e-6-of-multipliers: a nearly singular G (L L' with
/// eigenvalues down to about 1e-10) and one row 6.7e-8 x0 >= 0 with a multiplier of 1.2e5.
/// The solver reports `Optimal` with a stationarity residual of 0.175 where |Gx| is about 85.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 0.0, dual: 0.0, complementarity:
/// 0.0, stationarity: 0.1751776708810051 }, scale 85.07486081862163, multipliers up to
/// 122235.98160052476`.
///
/// Root cause: not the conditioning of the answer but the crash's update. The unconstrained
/// minimiser is at |x| = 2.4e17; adding the row moves x by `tau z` of the same size to a point
/// of size 57, and `x + tau z` kept an absolute rounding error of 2.4e17 * 1e-16 (x came out
/// as (0, 5.0, 57.16, -4.140625), on a grid of 1/64). The crash now recomputes the minimiser
/// on the working set from scratch (and the residuals) when a move cancels more than three
/// digits of x. Measured after the fix: stationarity 1.2e-8 (it was 0.175), complementarity
/// 4.5e-9, primal and dual 0. The answer is nonetheless not certified: G's eigenvalues reach
/// below f64's rounding of its largest (numpy's `eigvalsh` gives -6e-21 beside 0.6, so
/// cond(G) > 1e19), the factor `J = L^-T Q` is of norm 6e9, and `n eps |G|_1 |J|_F^2` =
/// 1.9e4, far past the 0.1 under which `J` bounds the error of an answer by its residuals.
/// Expected and measured: `NumericalBreakdown` (the target classes it `hessian-condition`).
#[test]
fn a_numerically_singular_hessian_is_declined() {
    let text = r#"{"n": 4, "hessian": [
        [0.00020034571410351747, -0.005307965126271456, -1.2984534627140072e-9, -0.009288794288985405],
        [-0.005307965126271456, 0.14063033874302774, 3.4401719172081624e-8, 0.24592458942645212],
        [-1.2984534627140072e-9, 3.4401719172081624e-8, 9.168641191187975e-10, 6.011895411621122e-8],
        [-0.009288794288985405, 0.24592458942645212, 6.011895411621122e-8, 0.46191498888606697]],
        "linear": [5.634125447905054e-103, 0.21492987322384952, -0.0, 0.5078126962798707],
        "inequalities": {"matrix": [[6.65895641160149e-8, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]],
                         "lower": [0.0, 0.0, 0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    assert_eq!(status, Status::NumericalBreakdown);
    assert!(
        s.x().iter().all(|v| *v == 0.0),
        "a breakdown reports no iterate"
    );
}

/// fuzz/seeds/qp_solve/optimal-but-infeasible-hessian-4e-91: G = 4.5e-91 (positive, so the
/// Cholesky check passes), rows 0.35 x >= 0.35 (x >= 1) and bounds x <= 0.35: infeasible,
/// reported `Optimal` at x = 0 (with G = 1 it is reported `infeasible`).
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 0.35294117655276375, dual: 0.0,
/// complementarity: 1.588236121495525e-91, stationarity: 0.0 }, x [0.0]`.
///
/// Root cause: the same cancellation as in the nearly singular case. The unconstrained
/// minimiser is x = -7.9e89; the crash adds the lower bound and moves by +7.9e89 to x = 0, and
/// the rows' residuals, updated by `tau a'z` (2.8e89) instead of recomputed, lost their
/// right-hand side 0.35 to rounding and read 0: the crash saw a feasible point and phase 2
/// an optimum. With the recomputation the crash sees the violated row, phase 1 finds the
/// least violation (0.32, at x = 0.68) and the outcome is `Infeasible`.
#[test]
fn an_infeasible_problem_with_a_hessian_of_4e_91_is_not_optimal() {
    let text = r#"{"n": 1, "hessian": [[4.4759381595361623e-91]], "linear": [0.35294117655276375],
        "inequalities": {"matrix": [[0.35294117655276375], [0.35294117655276375], [0.35294117655276375]],
                         "lower": [0.35294117655276375, 0.35294117655276375, 0.35294117655276375]},
        "bounds": {"lower": [4.5000023431895825e-91], "upper": [0.3529440375757143]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    assert!(matches!(status, Status::Infeasible { .. }), "{status:?}");
    // x >= 1 (the rows) and x <= 0.353 (the bound)
    assert!(s.conflicting().contains(&ConstraintId::Upper(0)));
    assert!(
        s.conflicting()
            .iter()
            .any(|id| matches!(id, ConstraintId::Inequality(_)))
    );
}

/// fuzz/seeds/qp_solve/skipped-row-violated-hessian-scales-1e11 (found by the first run with
/// the exclusions removed; the old target skipped it, G's pivots being 7e-12 of each other):
/// G = diag(0.25, 3.6e10), x0 >= 12939 and the row -244 x0 - 4.7e-4 x1 >= -923065, which
/// forces x1 <= -4.8e9. Reported `Optimal` at x = (12939, -2.8e-11), where the row is
/// violated by 2.2e6.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 2235986.9013107726, dual: 0.0,
/// complementarity: 4836362662.62221, stationarity: 1.1641532182693481e-10 }, x
/// [12939.452665364115, -2.7774463489268397e-11]`.
///
/// Root cause: phase 2 stood on the bound at (12939, -4.8e9) and stepped towards x1 = 0; the
/// row blocked the step at once, but in the metric of G (J = L^-T = diag(2, 5e-6)) its part
/// outside the bound's span is 5e-12 of |J'a|, below the dependency tolerance (1e-11), so it
/// was skipped as dependent and the step crossed it. A blocking constraint is now added unless
/// its part is at rounding level (1e-14): the vertex is the optimum.
#[test]
fn a_blocking_row_that_looks_dependent_in_the_metric_of_g_is_not_crossed() {
    let text = r#"{"n": 2, "hessian": [[0.24585501395438566, 0.0], [0.0, 36247096803.79645]],
        "linear": [-531250.0007130438, -0.0004656612875245797],
        "inequalities": {"matrix": [[-244.14109077497437, -0.0004656612875245797],
                                    [89005.4181632611, -272600.68537322833],
                                    [1e-300, -132792.1478696131]],
                         "lower": [-923065.186442372, 935910.1811125457, -0.0004656612875245797]},
        "bounds": {"lower": [12939.452665364115, null], "upper": [null, null]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let (x, k) = (s.x(), s.kkt());
    // the row's scale at x: |a| |x| = 244 * 12939 + 4.7e-4 * 4.8e9 = 5.4e6
    assert!(k.primal <= 1e-9 * 5.4e6 && k.dual == 0.0, "{k:?}, x {x:?}");
    assert_eq!(x[0], 12939.452665364115);
    assert!((x[1] + 4.8017453e9).abs() < 1e-6 * 4.8e9, "{x:?}");
    assert_eq!(
        s.working_set(),
        &[ConstraintId::Lower(0), ConstraintId::Inequality(0)]
    );
}

/// fuzz/seeds/qp_solve/breakdown-row-1e300-dependency-overflow: G = diag(0.27, 3.6e10)
/// (condition 1.4e11) and the row -1e300 x0 + 2.1e5 x1 >= -4.1e5. In exact arithmetic the
/// optimum has the working set {row 2}, x = (4.07e-295, 1.28e-14), objective -3.0e-18.
/// Expected: that optimum or `NumericalBreakdown`. The rows are solved scaled by powers of 2
/// (the dependency test of a row of 1e300 would overflow), and the answer found there passes
/// the verification in the problem's own units (the complementarity measured with the row's
/// own norm, 1e300): x = (6.3e-30, 1.2846857502682903e-14), within 5e-16 of |x*| from x*,
/// the row active as a distance. (With the row stationary, x1 = -c1 / G11 to f64's precision:
/// the multiplier, 1.8e-299, moves it by 1e-290 relative.)
#[test]
fn a_row_of_1e300_beside_a_hessian_of_condition_1e11_is_solved() {
    let text = r#"{"n": 2, "hessian": [[0.2656195956587883, 0.0], [0.0, 36247096803.81621]],
        "linear": [-17.986632891924415, -0.0004656612875245797],
        "inequalities": {"matrix": [[0.19697472462289722, 0.0], [0.0, 0.0], [-1e+300, 214224.65528092562]],
                         "lower": [0.0, -868849.5349459581, -406993.6985182547]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let x = s.x();
    let x1 = 0.0004656612875245797 / 36247096803.81621;
    assert!((x[1] / x1 - 1.0).abs() < 1e-12, "{x:?}");
    // x0* = 4.07e-295: x0 within 1e-6 of |x*| = x1 from it
    assert!((x[0] - 4.0699369851825745e-295).abs() <= 1e-6 * x1, "{x:?}");
    assert_eq!(s.working_set(), &[ConstraintId::Inequality(2)]);
    // the row as a distance, (a'x - b) / |a|, from the scaled row (1e300 x0 overflows nothing)
    let distance = -x[0] + 214224.65528092562e-300 * x[1] + 406993.6985182547e-300;
    assert!(distance.abs() <= 1e-6 * x1, "{distance:e}");
}

/// Whether every row holds at the solver's `x` to `tol` as a distance: `(b - a'x)+ / |a|_inf`
/// (and `|a'x - b| / |a|_inf` for equalities) within `tol (1 + |x|_inf)`. With the settings'
/// feasibility tolerance, the promise for rows the solver scales (their residuals measured
/// in units of `|a|`).
fn row_distances_within(p: &Problem, s: &ActiveSetSolver, tol: f64) -> bool {
    let x = s.x();
    let xs = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let dist = |a: lumbar_qp::faer::RowRef<'_, f64>, b: f64, eq: bool| {
        // the row over |a| first: a'x itself overflows for rows of 1e300 at |x| = 1e8
        let an = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let s = if an == 0.0 { 1.0 } else { an };
        let ax: f64 = a.iter().zip(x.iter()).map(|(a, x)| (a / s) * x).sum();
        if eq {
            (ax - b / s).abs()
        } else {
            (b / s - ax).max(0.0)
        }
    };
    let (ae, ai) = (p.equality_matrix(), p.inequality_matrix());
    (0..ae.nrows()).all(|i| dist(ae.row(i), p.equality_rhs()[i], true) <= tol * (1.0 + xs))
        && (0..ai.nrows())
            .all(|i| dist(ai.row(i), p.inequality_lower()[i], false) <= tol * (1.0 + xs))
}

/// fuzz/seeds/qp_solve/breakdown-equality-forcing-x-1e205: the equality 9.5e-130 (x0 + x1 +
/// x2) = -2.9e76 forces |x| >= 1e205, so the objective at any feasible point is about 1e410
/// and does not fit in f64: a numerical breakdown is the honest answer. A harness error, as in
/// finding 1 (original message: `the solver answered NumericalBreakdown`): the target accepted
/// a breakdown only when the data themselves reached 1e150, and now also when the rows force
/// x beyond 1e150 (`|b| / |a|_1` of an equality, or of an inequality with b > 0).
#[test]
fn an_equality_forcing_x_beyond_1e205_is_a_numerical_breakdown() {
    let text = r#"{"n": 4, "hessian": [
        [0.5182007498221286, 0.14173010422284216, 1.753077790904404e-10, 1.753077790904404e-10],
        [0.14173010422284216, 1.0807007503459976, -1.739381867156247e-10, -1.739381867156247e-10],
        [1.753077790904404e-10, -1.739381867156247e-10, 0.3764706455992864, 6.505213040971478e-19],
        [1.753077790904404e-10, -1.739381867156247e-10, 6.505213040971478e-19, 0.7198649285786143]],
        "linear": [-0.3764705887886093, 0.2903995287094263, 9.532824124368238e-130, 9.532824124368238e-130],
        "equalities": {"matrix": [[9.532824124368238e-130, 9.532824124368238e-130, 9.532824124368238e-130, 0.0]],
                       "rhs": [-2.8777739825016108e+76]},
        "inequalities": {"matrix": [[2.4772714835020115e-05, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0],
                                    [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]],
                         "lower": [0.0, 0.0, 0.0, 0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}

/// fuzz/seeds/qp_solve/optimal-but-infeasible-linear-1e300-cancelled: c0 = -1e300 pushes x0
/// up against x0 <= -272600; G = diag(0.27, 3.6e10) and three moderate rows. Reported
/// `Optimal` at x = (0, 0), violating the bound by 2.7e5.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 272600.68537322833, dual: 0.0,
/// complementarity: 2.7260068537322833e305, stationarity: 531250.0007130438 }, x [0.0, 0.0]`.
///
/// Root cause: the iterates pass through |x| = 1e283 (the minimiser on a row, pushed along
/// it by c0) on the way to an optimum of size 3e5, and each move back cancels: x0 = 6e276
/// moved by -6e276 lands on 0, not on -272600, and phase 2 goes on from there. No single
/// update is wrong by more than rounding; the sum is. The solver now verifies an optimum from
/// fresh residuals and, if it violates a constraint beyond the feasibility tolerance (plus
/// the rounding of `a'x`), restarts once from the final working set, whose minimiser is
/// computed from scratch (a second failure would be a breakdown). The restart ends on the
/// bound. (At first x1 ended on the row x1 <= 2.98e-4, its multiplier, -24, lost next to
/// the bound's 1e300; since `J'g` leaves out the bounds' entries of g, finding 23, the row is
/// released and x1 = -c1 / G11 = 1.47e-5.)
#[test]
fn a_linear_term_of_1e300_does_not_lose_the_optimum_to_cancellation() {
    let text = r#"{"n": 2, "hessian": [[0.2654059726118138, 0.0], [0.0, 36247096803.815994]],
        "linear": [-1e+300, -531250.0007130438],
        "inequalities": {"matrix": [[-0.0004656612875245797, -0.0004656612875245797],
                                    [-978.5890583780543, -0.0004656612875245797],
                                    [-0.0004656612875245797, -425505.6387863614]],
                         "lower": [-0.0004656612875245797, -304687.50060754246, 0.0]},
        "bounds": {"lower": [null, null], "upper": [-272600.68537322833, 1e+300]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let (x, k) = (s.x(), s.kkt());
    assert_eq!(x[0], -272600.68537322833, "{x:?}");
    assert!(
        (x[1] - 531250.0007130438 / 36247096803.815994).abs() < 1e-20,
        "{x:?}"
    );
    assert!(k.primal == 0.0 && k.dual == 0.0, "{k:?}");
    assert_eq!(s.working_set(), &[ConstraintId::Upper(0)]);
}

/// fuzz/seeds/qp_solve/breakdown-objective-1e310: G = 1.2e103 I (nearly) and a row forcing
/// x1 >= 3.9e103, so the objective at any feasible point is at least 9e309 and does not fit
/// in f64: a numerical breakdown is the honest answer. A harness error (original message:
/// `the solver answered NumericalBreakdown`): the target now also accepts a breakdown when a
/// lower bound on the objective (Gershgorin's bound on G's smallest eigenvalue and the |x| the
/// rows force) reaches 1e300.
#[test]
fn a_hessian_of_1e103_and_a_row_forcing_x_to_4e103_is_a_numerical_breakdown() {
    let text = r#"{"n": 4, "hessian": [[1.2318596074304991e+103, 0.04761452245812022, 0.04761245698186288, 0.04761245698186288], [0.04761452245812022, 1.2318596074304991e+103, 0.2834737169619099, 0.28346635684011257], [0.04761245698186288, 0.2834737169619099, 1.2318596074304991e+103, 0.17421056328859252], [0.04761245698186288, 0.28346635684011257, 0.17421056328859252, 1.2318596074304991e+103]], "linear": [9.532824124387996e-130, 9.533998158311132e-130, 1.2904582893884505e+33, -0.3764858475776789], "inequalities": {"matrix": [[-0.3764705887886093, -0.3764901391121047, -0.3764705887886093, -0.3764705887886093], [-0.007790230683884691, 0.2968749996725819, 2.786639674005234e-127, 9.532824124368238e-130], [-2.8174656027045503e+76, 0.29021642324059105, -2.8777730624723683e+76, -0.3764705887886093], [0.29022216763823394, 6.7286706e-317, 0.0, 0.0]], "lower": [-0.3764705887886093, 1.1945305313864819e+103, -0.42855702127728473, 0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}

/// fuzz/seeds/qp_solve/breakdown-hessian-5e-324: G = 5e-324 I (the smallest subnormal), c = 0
/// and the equality 8.7e-5 x1 = 0: the optimum is x = 0. Reported `NumericalBreakdown` (by
/// the overflow check of finding 8): `J = L^-T = 4.5e161 I`, so `|J'a|^2` overflows.
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// Root cause: the scale of G itself. min 1/2 x'Gx + c'x has the same solution as
/// min 1/2 x'(sG)x + (sc)'x for any s > 0; the solver now factorises sG with s a power of 4
/// that brings G's largest diagonal entry near 1 (only when it is outside [2^-40, 2^40]), so
/// `J` is of order 1 (here 6.7e7: s is clamped at 2^1022), and divides the multipliers by s.
/// A power of 4 scales every product exactly, so x is what the unscaled solve would compute
/// wherever that does not overflow.
#[test]
fn a_hessian_of_5e_324_is_solved_not_a_breakdown() {
    let text = r#"{"n": 2, "hessian": [[5e-324, 0.0], [0.0, 5e-324]], "linear": [-0.0, -0.0], "equalities": {"matrix": [[-0.0, 8.70786607670964e-05]], "rhs": [0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!(s.x().iter().all(|&v| v == 0.0), "{:?}", s.x());
    let k = s.kkt();
    assert!(k.primal == 0.0 && k.stationarity == 0.0, "{k:?}");
}

/// fuzz/seeds/qp_solve/breakdown-unconstrained-optimum-1e326: G = 5e-324 I, c = (-863,
/// 8.7e-5), no constraints: the optimum -G^-1 c = (1.7e326, -1.8e319) does not fit in f64, so
/// a numerical breakdown is the honest answer. A harness error (original message: `the solver
/// answered NumericalBreakdown`): the target now accepts a breakdown of an unconstrained
/// problem when |c|_inf / (n max |G_ij|), a lower bound on |x*|, reaches 1e300. The next run
/// found the same with a zero equality row, `0 x = 0` (seed
/// `breakdown-unconstrained-optimum-zero-row`): zero rows now count as no constraint; and the
/// one after with rows that hold x1 = 0 but leave x0 free (seed
/// `breakdown-free-variable-optimum-1e329`: x0* = 8.6e5 / 5e-324): a free variable that no row
/// touches and G does not couple has x_j* = -c_j / G_jj, which the target now checks too;
/// and the one after that with x0 >= 0 beside c0 = -8.6e5 (seed
/// `breakdown-unstopped-variable-optimum-1e329`): a row that grows the way c pushes does not
/// stop the variable either.
#[test]
fn an_unconstrained_optimum_of_1e326_is_a_numerical_breakdown() {
    let text = r#"{"n": 2, "hessian": [[5e-324, 0.0], [0.0, 5e-324]], "linear": [-862.7450987057505, 8.70786607670964e-05]}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}

/// fuzz/seeds/qp_solve/breakdown-overflowing-minimiser-bounded-by-a-row: G = 5e-324 I
/// (the smallest subnormal), c = (-8.6e5, 5e-324), the row -862749 x0 >= 878431 and a zero
/// equality row. The unconstrained minimiser, 1.7e329, overflows; the row stops x0 at
/// -1.018. In exact arithmetic the optimum is x = (-1.0182, -1) (x1 = -c1 / G11). Expected:
/// that optimum or `NumericalBreakdown`, never x1 = 0: the solver reaches x0 exactly (its
/// overflowing first minimiser replaced by the working set's point of least G-norm, the
/// gradient scaled to about 1), but x1's gradient, at most 5e-324, underflows beside
/// g0 = -8.6e5, and the stationarity of x1's component, recomputed in the problem's units
/// (5e-324 against its own scale of 1e-323), is not within 1e-6: a `NumericalBreakdown`.
#[test]
fn an_overflowing_minimiser_bounded_by_a_row_is_not_misreported() {
    let text = r#"{"n": 2, "hessian": [[5e-324, 0.0], [0.0, 5e-324]], "linear": [-862775.6162838896, 5e-324], "equalities": {"matrix": [[-0.0, -0.0]], "rhs": [-0.0]}, "inequalities": {"matrix": [[-862749.0130545334, -0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]], "lower": [878431.4076781418, 0.0, 0.0, 0.0, 0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/optimal-without-multiplier-linear-5e303: n = 1, G = 4.7e-10, c =
/// -5.5e303 pushes x up against x <= -9.3e-10 (rows x <= 1 beside it). Reported `Optimal` at
/// x = 0 with no multiplier: a stationarity residual of 5.5e303.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 9.313225750491594e-10, dual:
/// 0.0, complementarity: 0.0, stationarity: 5.486129300609642e303 }`.
///
/// Root cause: `J'g = -5.5e303 * 4.6e4` overflows to -inf, and the stationarity test
/// `|J2'g| <= 1e-14 |J'g|` read `inf <= inf` as true: an empty working set "stationary" at
/// x = 0. `J'g` is now checked, and a gradient it would overflow is scaled down by a power of
/// 2 (phase 2 stretching its step by as much): the bound blocks the step and gets its
/// multiplier, 5.5e303.
#[test]
fn a_gradient_whose_transform_overflows_is_not_read_as_stationary() {
    let text = r#"{"n": 1, "hessian": [[4.656612877414201e-10]], "linear": [-5.486129300609642e+303], "inequalities": {"matrix": [[-4.656612875245797e-10], [-4.656612875245797e-10], [-4.656612875245797e-10]], "lower": [-4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10]}, "bounds": {"lower": [-0.0001525445841963145], "upper": [-9.313225750491594e-10]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert_eq!(s.working_set(), &[ConstraintId::Upper(0)]);
    let l = s.multipliers().upper[0];
    assert!((l / 5.486129300609642e303 - 1.0).abs() < 1e-12, "{l}");
    let k = s.kkt();
    assert!(
        k.primal <= 1e-9 && k.stationarity <= 1e-12 * 5.5e303,
        "{k:?}"
    );
}

/// fuzz/seeds/qp_solve/breakdown-objective-falls-along-a-row: G = 5e-324 I, c = (-8.6e5,
/// -4.7e-4), x0 >= 0.14 and x0 + x1 <= 1: the objective falls along the row until the
/// quadratic term stops it near |x| = 1.7e329, at an objective of about -7e334. A numerical
/// breakdown is the honest answer. A harness error (original message: `the solver answered
/// NumericalBreakdown`): the target now also accepts a breakdown when some c_j^2 / G_jj
/// reaches 1e300, a weaker check that no longer sees problems of that scale whose optimum is
/// moderate; those are covered here (`an_overflowing_minimiser_bounded_by_a_row_is_solved`,
/// `a_gradient_whose_transform_overflows_is_not_read_as_stationary`).
#[test]
fn an_objective_falling_along_a_row_to_7e334_is_a_numerical_breakdown() {
    let text = r#"{"n": 2, "hessian": [[5e-324, 0.0], [0.0, 5e-324]], "linear": [-862775.6162838896, -0.0004656612875245797], "inequalities": {"matrix": [[-0.0004656612875245797, -0.0004656612875245797], [-0.0004656612875245797, -0.0004656612875245797], [-0.0004656612875245797, -0.0004656612875245797]], "lower": [-0.0004656612875245797, -0.0004656612875245797, -0.0004656612875245797]}, "bounds": {"lower": [0.13643875724470184, null], "upper": [null, null]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}

/// fuzz/seeds/qp_solve/fixed-vertex-refined: four variables all fixed at 0.2118 by their
/// bounds, G nearly singular (G00 = 2e-4, strongly coupled to x1). Computed through the
/// ill-conditioned `J`, the vertex came out with x0 off by 1.5e-7; the verification of
/// finding 10 rejected it, the restart computed the same, and the answer was a breakdown
/// (before the verification it was `Optimal` with a violation of 1.5e-7).
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// Root cause: accuracy of `x = J1 R^-T b_W` when `J` is ill-conditioned. An optimum that
/// fails the verification now gets up to two steps of iterative refinement on its working
/// set, `x += J1 R^-T (b_W - N'x)`, before the restart: the violation goes to 2e-15.
#[test]
fn a_vertex_of_fixed_variables_on_a_nearly_singular_hessian_is_refined() {
    let text = r#"{"n": 4, "hessian": [[0.00020034571410351747, -0.005307965126271456, -1.2984534627140072e-09, -0.005328697677715566], [-0.005307965126271456, 0.14063033874302774, 0.0007110405147780652, 0.14080991279696423], [-1.2984534627140072e-09, 0.0007110405147780652, 0.5278930684914169, -0.27377570567563353], [-0.005328697677715566, 0.14080991279696423, -0.27377570567563353, 0.4254575227020328]], "linear": [0.0, 0.0, 0.21152056530654456, 0.21176470593165825], "bounds": {"lower": [0.21176470593165825, 0.21176470593165825, 0.21176470593165825, 0.21176470593165825], "upper": [0.21176470593165825, 0.21176470593165825, 0.21176470593165825, 0.21176470593165825]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!(s.kkt().primal <= 1e-14, "{:?}", s.kkt());
    assert!(
        s.x()
            .iter()
            .all(|&v| (v - 0.21176470593165825).abs() <= 1e-14)
    );
}

/// fuzz/seeds/qp_solve/optimal-but-infeasible-tolerance-overflow: six variables, rows of
/// 1e300 (one of them 1e300 (x4 + x5) >= 1e300), G nearly singular. Reported `Optimal` with
/// x4 + x5 = -2531, a violation of 2.5e303.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 2.5324105626298145e303, dual:
/// 0.0, complementarity: 7.998561613139634e-15, stationarity: 3.469446951953614e-18 }`.
///
/// Root cause: the verification of finding 10 was there, but its tolerance `ftol (1 + |b| +
/// |x| |a|)` overflowed (|x| = 1.3e8, |a| = 1.4e300): an infinite tolerance passes anything.
/// It is now formed as `ftol (1 + |b|) + (ftol |x|) |a|`, and the rejected optimum ends, after
/// refinement and a restart, as a breakdown (the data reach 1e300).
///
/// With rows scaled by powers of 2 to [1, 2) before the solve, the problem is solved: x4 + x5 = 1 (the row of 1e300 active), x1 = 1.3e8 from G11 = 4.7e-10,
/// the target's Kuhn-Tucker check passed, every row feasible as a distance.
#[test]
fn a_verification_tolerance_that_overflowed_passes_no_infeasible_point() {
    let text = r#"{"n": 6, "hessian": [[0.7443291058064564, 0.0, 0.0, 0.0, 4.0174699346884033e-10, 4.0174699346884033e-10], [0.0, 4.656612875245797e-10, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 4.656612875245797e-10, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 4.656612875245797e-10, 0.0, 0.0], [4.0174699346884033e-10, 0.0, 0.0, 0.0, 7.083173592040008e-06, -1.2789682519419345e-13], [4.0174699346884033e-10, 0.0, 0.0, 0.0, -1.2789682519419345e-13, 4.656612888256223e-10]], "linear": [-4.656612875245797e-10, -0.06250000049476512, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10], "inequalities": {"matrix": [[-4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10, -3.0430965139731283e-05, -4.656612875245797e-10], [-4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10, -0.06274509479419565, 1e+300, 1e+300], [1e+300, 1e+300, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10]], "lower": [-4.656612875245797e-10, 1e+300, 0.0078124995379766915]}}"#;
    let (p, s) = verified_optimum(text);
    assert!(
        row_distances_within(&p, &s, Settings::default().feasibility_tolerance),
        "{:?}",
        s.kkt()
    );
    assert!((s.x()[4] + s.x()[5] - 1.0).abs() < 1e-12, "{:?}", s.x());
}

/// fuzz/seeds/qp_solve/member-off-its-row-after-cancellation: four variables, six nearly
/// parallel rows (entries 0.706-0.741), x0 >= 0.737. The crash ends on a vertex of those rows
/// at |x| = 4e11; phase 2 walks back to an optimum of size 1, and the cancellation leaves the
/// active row 0 with a residual of 4.1e-5: `Optimal` with a complementarity of 2.6e-5
/// (multiplier 0.63).
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 0.0, dual: 0.0,
/// complementarity: 2.5942649865535544e-5, stationarity: 2.220446049250313e-16 }`.
///
/// Root cause: as finding 10, but the point stayed feasible: it was off an active row, not
/// across one. The verification now also asks every member of the working set to be active
/// to the feasibility tolerance; the refinement step puts x back on the row (complementarity
/// 7e-17, stationarity 1e-16).
#[test]
fn a_member_left_off_its_row_by_cancellation_is_refined() {
    let text = r#"{"n": 4, "hessian": [[0.5182006930114514, 4.47034836680623e-08, 1.1174994378120123e-05, 1.753077790904404e-10], [4.47034836680623e-08, 0.3764705887886234, 3.5247360618626132e-12, 5.551115128295662e-17], [1.1174994378120123e-05, 3.5247360618626132e-12, 0.37647058966972413, -3.455941640683945e-10], [1.753077790904404e-10, 5.551115128295662e-17, -3.455941640683945e-10, 1.0690531603988012]], "linear": [0.7372549021324398, 0.7372549021324398, -4.656612875245797e-10, 0.7058900123023847], "inequalities": {"matrix": [[0.7058823531055275, 0.7372559731534012, 0.7372549021324398, 0.7372549021324398], [0.7372549021324398, 0.7372549021324398, 0.7372549021324398, 0.7382314646328946], [0.7372549021324398, 0.7058828318053311, 0.7372549002697947, 0.7372549021324398], [0.7372549021324398, 0.7372587168297072, 0.7372549021324398, 0.7372549021324398], [0.741210937379492, 0.7372549021324398, 0.7372549021324398, 0.7372549021324398], [0.0063418149977651495, -0.3764705887886093, -0.3764705887886093, -0.3764705887886093]], "lower": [0.7372544252952814, 0.7372549021324398, 0.7372549021324398, -4.656612875245797e-10, 0.7372549021324398, -0.3764705887886093]}, "bounds": {"lower": [0.7372549021324398, null, null, null], "upper": [null, null, null, null]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let k = s.kkt();
    assert!(
        k.primal <= 1e-15 && k.complementarity <= 1e-15 && k.stationarity <= 1e-15,
        "{k:?}"
    );
    assert_eq!(
        s.working_set(),
        &[ConstraintId::Lower(0), ConstraintId::Inequality(0)]
    );
}

/// fuzz/seeds/qp_solve/fixed-variable-gradient-2.9e76-leaks: x1 fixed at -0.298 with c1 =
/// -2.9e76, the other three variables in boxes: a moderate optimum (a vertex of upper bounds),
/// with the fixed variable's multiplier 2.9e76. Reported `Optimal` at x = (-1.8e59, 5.6e41,
/// 0, 0), the fixed variable off by 5.6e41.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 5.571712405366817e41, dual: 0.0,
/// complementarity: 1.6034128998129067e118, stationarity: 6.457428153839578e59 }`.
///
/// Root causes: (1) the verification allowed a bound the rounding of `a'x` for rows, 1e-9
/// |x|_inf, and |x| = 1.8e59 excused x1's 5.6e41; a bound's residual has no rounding and is
/// now held to `ftol (1 + |b|)`; (2) the minimiser and the steps mixed g1 = 2.9e76 into the
/// other variables through `J` (rounding 1e-16 |g1| |J| = 1e60), and then the multipliers the
/// same way (-9e58). `J'g` now leaves out g's entries at the working set's bounds and the
/// multipliers take them back exactly (+-g_j for bound j): the vertex, with multipliers 0.22,
/// 2.9e76, 0.28, 0.21 and zero residuals.
#[test]
fn a_fixed_variable_with_a_gradient_of_3e76_does_not_leak_into_the_others() {
    let text = r#"{"n": 4, "hessian": [[0.5182006930114514, 0.14173010422284216, 0.14173010422284216, 0.14173010422284216], [0.14173010422284216, 0.6599307972342936, 0.14173010422284216, 0.2834602084456843], [0.14173010422284216, 0.14173010422284216, 0.6599284028907593, 0.2834590112688609], [0.14173010422284216, 0.2834602084456843, 0.2834590112688609, 0.9433910056799779]], "linear": [0.014154411393289646, -2.8777739824985547e+76, -0.002502474003705417, -4.656612875245797e-10], "bounds": {"lower": [null, -0.29803921622132845, -0.2980573360333486, -0.29803921622132845], "upper": [-0.29803921622132845, -0.29803921622132845, -0.29803921622132845, -4.656612875245797e-10]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let k = s.kkt();
    assert!(
        k.primal <= 1e-15 && k.dual == 0.0 && k.stationarity <= 1e-15,
        "{k:?}"
    );
    let x = s.x();
    assert!(x.iter().all(|&v| (-0.2981..=0.0).contains(&v)), "{x:?}");
    assert!((s.multipliers().upper[1] / 2.8777739824985547e76 - 1.0).abs() < 1e-15);
}

/// fuzz/seeds/qp_solve/bound-1e-8-beside-x-3e7: G diagonal about 4.7e-10, c0 = 0.016 (so
/// x0* = -3.4e7) and the bound x1 >= 1.3e-8 that the unconstrained minimiser (x1 = 0)
/// violates. Reported `NumericalBreakdown`.
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// Root cause: the crash allowed every constraint a rounding term of 1e-12 |x|_inf (3.4e-5
/// here) and so never added the bound; the verification (finding 23: bounds have no
/// rounding) rejected the point, refinement and restart computed the same, and the answer was
/// a breakdown (before the verification: `Optimal` with the bound violated by 1.3e-8, 13
/// times the tolerance). The crash now tests bounds without the |x| term, snapping members
/// onto their bounds so that rounding in x_j is not read as a violation.
#[test]
fn a_bound_of_1e_8_beside_x_of_3e7_is_not_left_violated() {
    let text = r#"{"n": 4, "hessian": [[4.656612877414201e-10, 0.0, -2.168404346990493e-19, 0.0], [0.0, 4.656612875245797e-10, 0.0, 0.0], [-2.168404346990493e-19, 0.0, 4.656612877414201e-10, 0.0], [0.0, 0.0, 0.0, 3.2474434595687916e-05]], "linear": [0.01562499954161467, 0.0, -8.894130591719472e-08, -0.0], "bounds": {"lower": [null, 1.3038516050688231e-08, null, null], "upper": [null, null, null, null]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert_eq!(s.x()[1], 1.3038516050688231e-8);
    assert_eq!(s.working_set(), &[ConstraintId::Lower(1)]);
    assert!(s.kkt().primal == 0.0, "{:?}", s.kkt());
}

/// fuzz/seeds/qp_solve/open-infeasible-tiny-row-beside-equality: the equality 0.97 sum(x) =
/// 0.97 and the row 9.5e-130 (x0 + x1 + x2 + x3) >= 10.6, whose third coefficient differs
/// from the others by 5e-13 relative. In exact arithmetic (rationals from the f64 data) the
/// problem is feasible only through that difference: its optimum has the working set
/// {equality 0, rows 3 and 4}, x = (-1.88e65, 1.4395e142, -2.1488e142, 7.09e141) and the
/// objective 6.640e284. Expected: `NumericalBreakdown`. The two normals, each of unit length,
/// are parallel to 5e-13, so the point where they meet carries f64's rounding amplified
/// about 2e12 times (the answer computed in f64 is 4.4e-4 from the optimum): the members'
/// condition exceeds `1 / dependency_tolerance` and the solver cannot certify any answer.
#[test]
fn a_row_parallel_to_an_equality_to_5e_13_is_not_certified() {
    let text = r#"{"n": 4, "hessian": [[1.1142791240571244, 0.14173010422284216, 0.14173027532323454, 0.1417310017986711], [0.14173010422284216, 1.6767791245809933, -0.14062266639970325, 0.14081116580658828], [0.14173027532323454, -0.14062266639970325, 1.3977396747038, -0.2239432305914796], [0.1417310017986711, 0.14081116580658828, -0.2239432305914796, 3.0059857340045344]], "linear": [0.9725490198342823, 0.9725490198342823, 0.9725490198342823, 0.9725490198342823], "equalities": {"matrix": [[0.9725490198342823, 0.9725490198342823, 0.9725490198342823, 0.9725490198342823]], "rhs": [0.9725489774591052]}, "inequalities": {"matrix": [[0.9725490198342823, 0.9725490198342823, 0.9725490198342823, 0.9725490198342823], [-4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10], [-4.656612875245797e-10, 0.6668790586604174, -0.3764705887886093, -0.3764705887886093], [9.532824124368238e-130, 9.532824124368238e-130, 9.532824124363318e-130, 9.532824124368238e-130], [-2.8777739825016108e+76, -0.3764705887886093, 2.4772714835020115e-05, 0.0]], "lower": [-0.0040134806204649995, -4.656612875245797e-10, 0.2901960812929068, 10.572549019607843, 0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    assert_eq!(status, Status::NumericalBreakdown);
    assert!(
        s.x().iter().all(|v| *v == 0.0),
        "a breakdown reports no iterate"
    );
}

/// fuzz/seeds/qp_solve/open-infeasible-nearly-parallel-equalities: two equalities whose
/// normals agree to 1e-7 (439.2 sum(x) = 439.2 and -541.18 x0 - 541.18 (x1 + ... + x5) =
/// 439.2), x3, x4, x5 fixed at 0 and x0 >= 439.2. Infeasible in exact arithmetic: with x1 and
/// x2 entering both equalities through x1 + x2, they force x0 = -1.6e7. Expected: not
/// `Optimal`. The solver's working set {both equalities, the fixed variables, x0's bound} is
/// exactly dependent (the bound's normal lies in the equalities' span); in f64 it looks
/// independent by 1e-9, and its "vertex" is at |x| = 3.4e16, feasible only to the rounding
/// of the equalities there. The members' condition (above 1e11) refuses it: the answer is a
/// `NumericalBreakdown` (`Infeasible` with a certificate would be better).
#[test]
fn an_infeasible_problem_with_nearly_parallel_equalities_is_not_optimal() {
    let text = r#"{"n": 6, "hessian": [[4983.1381799443425, -3.287020853879999e-05, -3.287020853879999e-05, -3.287020853879999e-05, -3.287020853879999e-05, 0.0], [-3.287020853879999e-05, 0.43921568637720637, 4.3368086939809856e-13, 4.3368086939809856e-13, -3.28839174079221e-05, 0.0], [-3.287020853879999e-05, 4.3368086939809856e-13, 0.4392156863774232, 6.505213040971478e-13, -6.57541259467221e-05, -3.287731396616421e-05], [-3.287020853879999e-05, 4.3368086939809856e-13, 6.505213040971478e-13, 0.43921568637764, -0.00010213391383468011, -6.57475225049642e-05], [-3.287020853879999e-05, -3.28839174079221e-05, -6.57541259467221e-05, -0.00010213391383468011, 16073.509810701149, 10498.963414598311], [0.0, 0.0, -3.287731396616421e-05, -6.57475225049642e-05, 10498.963414598311, 394526.00529484067]], "linear": [439.2156863767727, 439.2156863767727, 439.2156863767727, 439.2156863767727, 439.2156863767727, 439.2156863767727], "equalities": {"matrix": [[439.2156863767727, 439.2156863767727, 439.2156863767727, 439.2156863767727, 439.2156863767727, 439.2156863767727], [-541.1765317158664, -541.1764711798991, -541.1764711798991, -541.1764711798991, -541.1764711798991, -541.1764711798991]], "rhs": [439.2156863767727, 439.2157469127401]}, "inequalities": {"matrix": [[70.58823531055275, 70.58823531055275, 8.088274396997074, -0.0, -0.0, -0.0], [-0.0, -0.0, -0.0, -0.0, -0.0, -0.0]], "lower": [-0.0, -0.0]}, "bounds": {"lower": [439.2156863767727, null, null, -0.0, -0.0, -0.0], "upper": [null, null, -0.0, -0.0, -0.0, -0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/fixed-at-5e25-one-ulp-off (the 600 s run): x1, x2, x3 fixed at 5.1e25,
/// x0 in [0.54, 5.1e25]. Reported `Optimal` with x3 one ulp above its value: a violation of
/// 2.6e10, which the target measured against 1e-6 (1 + 0), its bounds not being counted among
/// the right-hand sides. Both halves are fixed: the target counts finite bounds in `bmax`, and
/// the solver reports a fixed variable as its bound exactly.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: 25769803776.0, dual: 0.0,
/// complementarity: 9.06850547653686e36, stationarity: 12884901887.74853 }`.
#[test]
fn variables_fixed_at_5e25_are_reported_at_their_bounds_exactly() {
    let text = r#"{"n": 4, "hessian": [[0.396401384777122, 0.01993086330670001, -0.1395155787565923, -0.13951557145940596], [0.01993086330670001, 0.4163323154022367, -0.2790316214433325, -0.27903161414612154], [-0.1395155787565923, -0.2790316214433325, 3.306297681932904, 2.9298270420639883], [-0.13951557145940596, -0.27903161414612154, 2.9298270420639883, 4.282906576766855]], "linear": [-0.2514705887304016, -0.3764705887886093, 0.0, 0.0], "bounds": {"lower": [0.5411929858574611, 5.142912663207646e+25, 5.142912663207646e+25, 5.142912663207646e+25], "upper": [5.142912663207646e+25, 5.142912663207646e+25, 5.142912663207646e+25, 5.142912663207646e+25]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    let x = s.x();
    assert!(
        x.iter().skip(1).all(|&v| v == 5.142912663207646e25),
        "{x:?}"
    );
    assert_eq!(s.kkt().primal, 0.0);
    // g0 = 0.396 x0 + (0.0199 - 0.1395 - 0.1395) 5.14e25 - 0.25 = 0: x0 = 3.36e25
    assert!((x[0] / 3.361567839466013e25 - 1.0).abs() < 1e-12, "{x:?}");
}

/// fuzz/seeds/qp_solve/stationarity-hessian-pivot-3e-13: G with G00 = 8.7e-14 beside entries
/// of 0.3, one equality and three rows. In exact arithmetic the optimum has the working set
/// {equality 0, row 0} and x* = (-0.117116, 1.486383, -0.374251). G's smallest eigenvalue is
/// 5e-24 beside 0.58 (numpy's `eigvalsh`): its inverse factor `J = L^-T Q` is not accurate
/// enough to bound the error of an answer by its residuals (`n eps |G|_1 |J|_F^2` = 7.7e7,
/// past 0.1), and the answer f64 gives, 1.4e-3 of |x*| from x* with residuals within the
/// tolerances, is not certified. Expected and measured: `NumericalBreakdown` (the target
/// classes it `hessian-condition`).
#[test]
fn a_hessian_with_a_pivot_of_3e_13_is_declined() {
    let text = r#"{"n": 3, "hessian": [[8.661127378923306e-14, -1.1541095456216313e-07, -1.1079451638515833e-07], [-1.1541095456216313e-07, 0.295517109657757, 0.28936562944766486], [-1.1079451638515833e-07, 0.28936562944766486, 0.2834602084456984]], "linear": [0.7058823531055275, 0.705877346315364, 0.7372549021324398], "equalities": {"matrix": [[0.7372549021324398, 0.7397268259617159, 0.7372549021324398]], "rhs": [0.7372549021324398]}, "inequalities": {"matrix": [[0.7058823549681726, 0.7372549021324398, 0.7372549021324398], [0.7372549021324398, 0.7372549021324398, -1.926813275519206e-05], [0.0, 0.0, -0.39215686330206545]], "lower": [0.7372549021324398, 0.019317626496459184, -0.39215686330206545]}, "bounds": {"lower": [-0.39215686330206545, null, null], "upper": [null, null, null]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    assert_eq!(status, Status::NumericalBreakdown);
    assert!(
        s.x().iter().all(|v| *v == 0.0),
        "a breakdown reports no iterate"
    );
}

/// The problem of a QP file solved by a default solver, asserted `Optimal` and passing the
/// target's Kuhn-Tucker check.
fn verified_optimum(text: &str) -> (Problem, ActiveSetSolver) {
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::Optimal);
    assert!(passes_the_targets_check(&p, &s), "{:?}", s.kkt());
    (p, s)
}

/// The target's Kuhn-Tucker check (fuzz_targets/qp_solve.rs), written out: dual, stationarity
/// and complementarity within 1e-6 of the data's largest magnitudes (`b` with finite bounds).
fn passes_the_targets_check(p: &Problem, s: &ActiveSetSolver) -> bool {
    let max = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0_f64, |a, b| a.max(b.abs()));
    let (g, ae, ai) = (p.hessian(), p.equality_matrix(), p.inequality_matrix());
    let gmax = max(&mut g
        .col_iter()
        .flat_map(|c| c.iter().copied().collect::<Vec<_>>()));
    let amax = max(&mut ae
        .row_iter()
        .chain(ai.row_iter())
        .flat_map(|r| r.iter().copied().collect::<Vec<_>>()));
    let cmax = max(&mut p.linear().iter().copied());
    let bmax = max(&mut p
        .equality_rhs()
        .iter()
        .chain(p.inequality_lower().iter())
        .chain(p.lower_bounds())
        .chain(p.upper_bounds())
        .copied()
        .filter(|b| b.is_finite()));
    let xmax = max(&mut s.x().iter().copied());
    let m = s.multipliers();
    let lmax = max(&mut m
        .equalities
        .iter()
        .chain(m.inequalities)
        .chain(m.lower)
        .chain(m.upper)
        .copied());
    let scale = 1.0 + (gmax + amax) * xmax + bmax + cmax + xmax;
    let k = s.kkt();
    k.dual <= 1e-6 * (1.0 + lmax)
        && k.stationarity <= 1e-6 * (scale + amax.max(1.0) * lmax)
        && k.complementarity <= 1e-6 * scale * (1.0 + lmax)
}

/// fuzz/seeds/qp_solve/stationarity-1e-2-of-745-refined: G = L L' + dI with entries of 1e11
/// to 3e12 (nearly singular), c = (743.7, 0, ...), the row 2899 x0 >= 0 and three zero rows.
/// In exact arithmetic the optimum is x = 0 with the row active (multiplier 743.67 / 2899.17
/// = 0.2565). Expected: that optimum or `NumericalBreakdown`. The computed vertex is x of
/// size 1e-19 to 1e-13, not 0, and with no absolute floor its residuals are measured against
/// its own size: it is not certified, and the answer is a `NumericalBreakdown`.
#[test]
fn the_vertex_x_0_of_a_hessian_of_1e12_is_declined_not_misreported() {
    let text = r#"{ "n": 6, "hessian": [ [ 135886197680.3156, 135886195963.02301, -2.00323889535453e-158, -280445982616.7428, 0.0, -138786514463.31555 ], [ 135886195963.02301, 141034608461.37665, -54588139183.48483, -225857839923.99225, -67562494741.5693, -165799200158.00372 ], [ -2.00323889535453e-158, -54588139183.48483, 1157585545978.3818, -578792772634.5544, -5640620080.951782, 780667060241.5953 ], [ -280445982616.7428, -225857839923.99225, -578792772634.5544, 1157585545269.8462, -716358612740.7542, 18824195.03918457 ], [ 0.0, -67562494741.5693, -5640620080.951782, -716358612740.7542, 3269508224359.5127, -1181590975429.8877 ], [ -138786514463.31555, -165799200158.00372, 780667060241.5953, 18824195.03918457, -1181590975429.8877, 1934361847972.9136 ] ], "linear": [ 743.6713207250793, 0.0, -0.0, 0.0, 0.0, 0.0 ], "constant": 0.0, "inequalities": { "matrix": [ [ 2899.169457563744, 0.0, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ] ], "lower": [ 0.0, 0.0, 0.0, 0.0 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/negative-multipliers-1e284: c2 = 1e300 held back by the row
/// 3.8e146 x2 >= 0.74, an equality and rows with coefficients of 1e-300. In exact arithmetic
/// the optimum has the working set {equality 0, row 0}, x = (244.17, -244.17, 0, -1.58e9) and
/// the objective -5.84e8. Expected: that optimum or `NumericalBreakdown`, never the vertex
/// x = (0, 0, 0, -1.96) that the solver reaches (objective -1.44), whose multipliers of
/// -1.6e284 are rounding only next to c2 = 1e300 and not next to the other components of
/// the gradient (of size 1): the stationarity and sign checks are made component by
/// component. The answer is a `NumericalBreakdown`.
#[test]
fn a_linear_term_of_1e300_held_by_a_row_is_not_a_wrong_optimum() {
    let text = r#"{ "n": 4, "hessian": [ [ 0.5435647315602448, 0.45139620759685806, -3.4331736422386404e-10, -3.4331736422386404e-10 ], [ 0.45139620759685806, 0.9183906613802633, -6.284112533071479e-10, -8.611206523449949e-8 ], [ -3.4331736422386404e-10, -6.284112533071479e-10, 4.65661288175101e-10, 5.464378954416042e-17 ], [ -3.4331736422386404e-10, -8.611206523449949e-8, 5.464378954416042e-17, 4.656748407022697e-10 ] ], "linear": [ -4.656612875245797e-10, 0.7372741697995338, 1e+300, 0.7372549771039071 ], "constant": 0.0, "equalities": { "matrix": [ [ -0.7921640438922514, -0.7921568633951978, 1e-300, 0.0 ] ], "rhs": [ 0.0 ] }, "inequalities": { "matrix": [ [ 0.0, 0.0, 3.7921287488141965e+146, -0.0 ], [ 0.0, 0.0, 0.0, 0.0 ], [ 1e-300, 0.741210937379492, 0.7372549021324398, -0.3764705887886093 ], [ 0.7421874249084794, -6.274320188106187e-6, 0.7372549021324398, 0.0 ], [ 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0 ] ], "lower": [ 0.0, 0.0, 0.7372530697552734, 0.0, 0.0, 0.0 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/hessian-1e-300-row-1e-300 (first named
/// `open-breakdown-on-g-1e-300`): G = 1e-300 I, c = (1e-300, 0.952), the row
/// 1e-300 (x0 + x1) >= 1e-300, x0 >= -0.945. The optimum fits f64: x0 = -x1 = 0.952 / 2e-300 = 4.76e299 (to
/// within 1 of each other), multiplier 4.76e299. Reported `NumericalBreakdown`.
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// Root cause: G is scaled up by 2^996 (to a diagonal near 1) and the row was left at
/// 1e-300, so its multiplier in the scaled problem was 2^996 x 4.8e299: past f64. Rows
/// whose largest coefficient is outside [2^-40, 2^40] are now scaled by a power of 2 into
/// [1, 2) before the solve (exact), and the multipliers scaled back (finding 31).
#[test]
fn a_hessian_and_a_row_of_1e_300_are_solved() {
    let text = r#"{ "n": 2, "hessian": [ [ 1e-300, 0.0 ], [ 0.0, 1e-300 ] ], "linear": [ 1e-300, 0.9523003105783371 ], "constant": 0.0, "inequalities": { "matrix": [ [ 1e-300, 1e-300 ] ], "lower": [ 1e-300 ] }, "bounds": { "lower": [ -0.9453125572508725, null ], "upper": [ null, null ] } }"#;
    let (_, s) = verified_optimum(text);
    let half = 0.9523003105783371 / 2e-300;
    let x = s.x();
    assert!((x[0] / half - 1.0).abs() < 1e-12 && (x[1] / -half - 1.0).abs() < 1e-12);
    assert!((s.multipliers().inequalities[0] / half - 1.0).abs() < 1e-12);
    assert_eq!(s.working_set(), &[ConstraintId::Inequality(0)]);
}

/// fuzz/seeds/qp_solve/iteration-limit-row-4e149 (first named
/// `open-iteration-limit-minimise`): G with entries of 0.54 (nearly singular), a row with
/// the coefficient 4.1e149 on x3 beside coefficients of 0.07-0.8, rows of norm 0.7.
/// Reported `IterationLimit { phase: Minimise }` after 5,000 iterations.
/// Original failure (fuzz target `qp_solve`): `the solver answered IterationLimit { phase:
/// Minimise }`.
///
/// Root cause: the row of 4e149 beside rows of norm 1 (not analysed further: the scaling of
/// finding 31, rows brought to [1, 2) by powers of 2, removed it). Measured after the fix:
/// `Optimal` in 3 iterations, the target's Kuhn-Tucker check passed.
#[test]
fn a_row_of_4e149_beside_rows_of_1_does_not_cycle() {
    let text = r#"{ "n": 4, "hessian": [ [ 0.5435647315602448, 0.5435547608150091, -3.4331736422386404e-10, 0.5435547608150091 ], [ 0.5435547608150091, 0.5435691217091072, 1.2196538386532257e-7, 0.5435447907206103 ], [ -3.4331736422386404e-10, 1.2196538386532257e-7, 0.5493936547714879, -6.884527598519275e-10 ], [ 0.5435547608150091, 0.5435447907206103, -6.884527598519275e-10, 0.5435447911848851 ] ], "linear": [ -0.001770019997735517, -0.3803892365565473, -0.7921568387151495, 0.7058823531055275 ], "constant": 0.0, "inequalities": { "matrix": [ [ 0.8074448303354181, 0.7372549021324398, 0.07230739205717453, 4.091632977071168e+149 ], [ 0.7372549021324398, 0.7372549021324398, -1.396983862573739e-7, 0.7372549021324398 ], [ 0.0731923622420022, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0 ] ], "lower": [ 0.7372549021324398, 0.7372549021324398, 0.0, 0.0, 0.0, 0.0 ] } }"#;
    let (p, s) = verified_optimum(text);
    assert!(
        row_distances_within(&p, &s, Settings::default().feasibility_tolerance),
        "{:?}",
        s.kkt()
    );
    assert!(s.iterations() <= 10, "{} iterations", s.iterations());
}

/// fuzz/seeds/qp_solve/bound-member-1e58-off-beside-x-1e74:
/// c2 = -2.9e76 drives x2 to 9.7e71 and x3 to -1.9e74 along the rows; x0 and x1 end on their
/// bounds (-0.376 and -0.066). Reported `NumericalBreakdown`: x0 came out at -2e58, the
/// rounding of |x| = 1e74 in `x = J1 R^-T b`, so the bounds in the working set were not
/// active and the verification, refinement and restart (x0 at 3e42, then 2e41) all failed.
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// Root cause: bounds are verified without an |x| allowance (finding 23), rightly, but a
/// member bound's x_j was still computed through J. Phase 2's bounds in the working set are
/// now set to their values exactly, as fixed variables were (finding 27); on the model's
/// problems this turns activities of 1e-15 psi at K_j >= 0 into exact zeros.
#[test]
fn a_bound_in_the_working_set_holds_exactly_beside_x_of_1e74() {
    let text = r#"{ "n": 4, "hessian": [ [ 0.5182155931618062, 0.14173757443899368, 4.3478614497505236e-8, -0.14634831215023797 ], [ 0.14173757443899368, 0.6599308379057013, 0.14117651451311214, -0.004610536698805845 ], [ 4.3478614497505236e-8, 0.14117651451311214, 0.5459813566702957, 0.20516066502078134 ], [ -0.14634831215023797, -0.004610536698805845, 0.20516066502078134, 0.8112322614498901 ] ], "linear": [ -0.37646999274216125, 0.014154411393289646, -2.877773982509086e+76, -0.002502474003705417 ], "constant": 0.0, "inequalities": { "matrix": [ [ -1.1175870900589913e-7, -4.656612875245797e-10, 0.3058517027207891, -0.29803921622132845 ], [ -0.29803921622132845, -0.29803921622132845, -0.2980392870018442, -0.29803921622132845 ], [ -1.8160790213458608e-8, -4.656612875245797e-10, -8.894130591719472e-8, -4.656612875245797e-10 ] ], "lower": [ 0.32696078406970985, -0.29803921622132845, -0.3764706828521894 ] }, "bounds": { "lower": [ -0.3764705887886093, -0.06625622700259845, 0.0, null ], "upper": [ 0.22614616864647072, -4.656612875245797e-10, null, null ] } }"#;
    let (p, s) = verified_optimum(text);
    assert!(row_distances_within(
        &p,
        &s,
        Settings::default().feasibility_tolerance
    ));
    assert_eq!(s.x()[0], -0.3764705887886093);
    assert_eq!(s.x()[1], -0.06625622700259845);
    assert_eq!(s.kkt().primal, 0.0);
}

/// fuzz/seeds/qp_solve/bound-component-below-step-tiny: x2 fixed at -4.7e-10 and
/// x3 <= -4.7e-10, while the row 0.741 x2 + 0.737 x3 >= -4.7e-10 asks x3 >= -1.6e-10:
/// infeasible in exact arithmetic, whatever x0 and x1 do (an equality and a row with
/// coefficients of 4.7e-10 push x0 to 1.3e12). Expected: not `Optimal`. The violation,
/// 2.2e-10, is within `feasibility_tolerance` of 1 but not of the row's own terms (x2 and x3,
/// both on their bounds exactly, of size 5e-10): a large `|x|` elsewhere excuses nothing in
/// a row of exactly held variables. The answer is a `NumericalBreakdown` (`Infeasible` with
/// a certificate would be better).
#[test]
fn an_infeasible_bound_beside_x_of_1e12_is_not_optimal() {
    let text = r#"{ "n": 4, "hessian": [ [ 1.2494470842001109, 0.5222700949594498, -3.4331736422386404e-10, -3.4331736422386404e-10 ], [ 0.5222700949594498, 1.2077163789353573, -3.275706783529133e-10, 1.2491888497842087e-7 ], [ -3.4331736422386404e-10, -3.275706783529133e-10, 0.7058823531055275, 3.6888565565538346e-10 ], [ -3.4331736422386404e-10, 1.2491888497842087e-7, 3.6888565565538346e-10, 1.8316546613418248 ] ], "linear": [ 0.7372559731534012, 0.7372549021324398, 0.7372549021324398, 0.7372549021324398 ], "constant": 0.0, "equalities": { "matrix": [ [ 0.7382314217920561, 0.7372549021324398, 0.7371323531200794, -0.00001926813275519206 ] ], "rhs": [ -4.656612875245797e-10 ] }, "inequalities": { "matrix": [ [ -4.656612875245797e-10, -4.656612875245797e-10, -0.7607842691991406, -0.7646905643701044 ], [ -0.0, -0.0, -0.0, -0.0 ], [ -0.0, -0.0, 0.741210937379492, 0.7372549021324398 ] ], "lower": [ 0.8207720591783394, -0.0, -4.656612875245797e-10 ] }, "bounds": { "lower": [ 0.7372545002667487, null, -4.656612875245797e-10, -0.000029683578773254332 ], "upper": [ null, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/open-hessian-condition-1e9: G with the
/// block [[0.5436, 0.5223], [0.5223, 0.5018]] (determinant 1e-10 of its entries' squares)
/// beside diagonal entries of 4.7e-10, three rows. Its pivots prove only cond(G) > 1.1e9 (the
/// target excuses breakdowns from 1e10). Measured: `NumericalBreakdown` (the answer should be
/// `Optimal` and pass the target's check; the test records the breakdown, `open_gap`). Eight of the run's 14 open inputs are of this kind
/// (pivot ratios 4e-10 to 3e-9).
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// **Open.** The rounding of `J = L^-T Q` at this condition is about 1e-7 relative, at the edge
/// of the verification's 1e-6; no refinement or restart recovers it.
#[test]
fn a_hessian_of_condition_1e9_gives_a_verified_optimum() {
    let text = r#"{ "n": 4, "hessian": [ [ 0.5435647315602448, 0.5222700949594498, -3.4331736422386404e-10, -3.4331736422386404e-10 ], [ 0.5222700949594498, 0.5018457043322441, -3.27073298437418e-10, -3.27073298437418e-10 ], [ -3.4331736422386404e-10, -3.27073298437418e-10, 4.65661288175101e-10, 6.505213040971478e-19 ], [ -3.4331736422386404e-10, -3.27073298437418e-10, 6.505213040971478e-19, 4.656612883919414e-10 ] ], "linear": [ -4.656612875245797e-10, -4.656612875245797e-10, -0.006500244609313199, 0.054687499559804564 ], "constant": 0.0, "inequalities": { "matrix": [ [ -4.656612875245797e-10, -4.656612875245797e-10, 0.7421874998799467, 0.7372549021324398 ], [ 0.7382314217920561, 0.7372549021324398, 0.7371323531200794, 0.7372549021324398 ], [ -0.0, -0.0, -0.0, -0.0 ] ], "lower": [ 0.7372549021324398, 0.7372549021324398, -0.0 ] }, "bounds": { "lower": [ -0.0, null, -0.0, -0.0 ], "upper": [ null, null, -0.0, -0.0 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/open-optimum-near-the-f64-limit: the equality 0.737 x0 + 0.237 x1 -
/// 0.580 x2 = 1.1e148 beside the row -0.745 x0 >= 0 and the bound x0 >= 3.7e-6: infeasible
/// in exact arithmetic (the row and the bound alone conflict). Expected: not `Optimal`; an
/// answer at |x| = 1.5e149 with x0 = 0 violates the bound by 3.7e-6, which a bound's exact
/// residual does not excuse whatever |x|. The answer is a `NumericalBreakdown` (`Infeasible`
/// with a certificate would be better).
#[test]
fn an_infeasible_problem_with_an_equality_of_1e148_is_not_optimal() {
    let text = r#"{ "n": 4, "hessian": [ [ 0.9513501501909967, 0.14173943024607422, 0.14173010422284216, 0.14173010422284216 ], [ 0.14173943024607422, 0.9513688028511251, 0.14173943024607422, 0.14173943024607422 ], [ 0.14173010422284216, 0.14173943024607422, 1.234810358636681, 0.5398042834785861 ], [ 0.14173010422284216, 0.14173943024607422, 0.5398042834785861, 1.6813795786566588 ] ], "linear": [ -0.0, -0.0, -0.7372549025981011, -0.0 ], "constant": 0.0, "equalities": { "matrix": [ [ 0.737132807605496, 0.23725502110889882, -0.5803921700363942, -5.802519778458978e-50 ] ], "rhs": [ 1.1080193519753038e+148 ] }, "inequalities": { "matrix": [ [ -0.7450980705884742, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0 ], [ 0.0, -0.3764705887886093, 0.7058900123023847, 1e-300 ] ], "lower": [ 0.0, 0.0, -0.7058823884957853 ] }, "bounds": { "lower": [ 3.733181725076002e-6, null, null, null ], "upper": [ null, null, null, null ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/open-nearly-parallel-equalities-x-1e49 (a 600 s run of this
/// session): two equalities that differ by 6e-6 in x3's coefficient, with x5 fixed at 0 and
/// x4 >= 0, hold together only with x0 (coefficient -5.8e-50) near 1e49 or beyond, where G00
/// = 0.74 makes the objective about 1e98: feasible in f64, hopeless in practice. Measured:
/// `NumericalBreakdown` (phase 2 ends with an equality of its working set off by 1.1; the
/// answer should be `Optimal`, or `Infeasible` if a rounding-aware argument says so; the test
/// records the breakdown, `open_gap`).
/// Original failure (fuzz target `qp_solve`): `the solver answered NumericalBreakdown`.
///
/// **Open**: whether a breakdown is the right answer here is itself open.
#[test]
fn nearly_parallel_equalities_needing_x_of_1e49_are_decided() {
    let text = r#"{ "n": 6, "hessian": [ [ 0.7422412799699198, 0.00034183309187746217, 0.0, 0.0, 0.052063229432429324, 0.0520632273278586 ], [ 0.00034183309187746217, 0.7372778554674113, 0.0, 0.0, 0.003568768465423841, 0.0035687683211622244 ], [ 0.0, 0.0, 0.7372544238982975, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 1.8918719708438259, -1.3100578649260566, -0.5371175120821637 ], [ 0.052063229432429324, 0.003568768465423841, 0.0, -1.3100578649260566, 3.8408468223831402, 2.128010459766909 ], [ 0.0520632273278586, 0.0035687683211622244, 0.0, -0.5371175120821637, 2.128010459766909, 3.3647747455426673 ] ], "linear": [ -0.0, -0.0, -0.0, 0.7407949560977495, 0.7393075938985253, -0.0 ], "constant": 0.0, "equalities": { "matrix": [ [ -0.0, -0.0, -0.0, 0.7372487032493803, 0.7372549021324398, -0.5803954166268909 ], [ -5.802519769622296e-50, 1.9702810872585333e-307, -0.0, 0.7372549426449718, 0.7372549021324398, -0.7607919735651426 ] ], "rhs": [ -5.802517118991169e-50, 0.7372549021324398 ] }, "inequalities": { "matrix": [ [ -0.6611825985187584, -0.0, 0.737254917033601, 0.7060049021178879, 0.7372544234326363, 0.7372549021324398 ], [ 0.7372549021324398, 0.7060049021178879, -0.7372544238982975, -0.0, -0.0, -0.0 ], [ 0.7060049021178879, 0.7372544234326363, 0.7372549021324398, 0.7060049021178879, 0.7372549021324398, 0.7060049021178879 ] ], "lower": [ 0.7060049021178879, 0.737254917033601, -0.7372544238982975 ] }, "bounds": { "lower": [ -0.0, null, null, null, -0.0, -0.0 ], "upper": [ null, null, null, null, null, -0.0 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/open-linear-3e76-beside-rows-of-1e-300: the equality 7.4e-6 x0 = 0.74
/// (x0 = 99163) beside the bound x0 <= 0.306: infeasible in exact arithmetic, while c2 =
/// -2.9e76 drives |x| to 1e76. Expected: not `Optimal` (an answer with x0 = 99163 violates
/// the bound, which |x| of 1e76 elsewhere does not excuse). The answer is a
/// `NumericalBreakdown` (`Infeasible` with a certificate would be better).
#[test]
fn an_infeasible_equality_beside_a_linear_term_of_3e76_is_not_optimal() {
    let text = r#"{ "n": 6, "hessian": [ [ 0.8788624387164701, 0.14173943024607422, 0.14173010422284216, 0.14173010422284216, -0.27885813188528397, 0.2982264640212816 ], [ 0.14173943024607422, 0.8788810913765985, 0.14173943024607422, 0.14173943024607422, -0.27887648110918856, 0.2982460877063634 ], [ 0.14173010422284216, 0.14173943024607422, 1.162322630332608, 0.4016608938404921, -0.833967689592529, 0.5964501885079015 ], [ 0.14173010422284216, 0.14173943024607422, 0.4016608938404921, 1.2609153594777318, -1.0654589267857022, 0.5964501945323923 ], [ -0.27885813188528397, -0.27887648110918856, -0.833967689592529, -1.0654589267857022, 3.459973040692112, -0.8482192225248325 ], [ 0.2982264640212816, 0.2982460877063634, 0.5964501885079015, 0.5964501945323923, -0.8482192225248325, 2.6818715800560784 ] ], "linear": [ -0.3764705887886093, 0.42040441158246455, -2.8777739825029324e+76, -0.6509752504764941, 0.7372549547521653, 0.7372549021324398 ], "constant": 0.0, "equalities": { "matrix": [ [ 7.434748116617439e-6, 0.0, 0.0, 0.0, 0.0, 0.0 ] ], "rhs": [ 0.7372549021324398 ] }, "inequalities": { "matrix": [ [ 0.7372587168297072, 0.7372549021324398, 0.7372445309242441, 0.7372549021324398, 0.7372549021324398, 0.7372549021324398 ], [ 0.7372549021324398, -0.3764705887886093, -0.0, 0.0, 0.7415162100184318, 4.0046870727113854e-8 ], [ 0.4375305480498497, 0.7058823531055275, 0.7371323531200794, -0.3764705887886093, 0.42040441158246455, -6.277445015133625e+66 ] ], "lower": [ 0.7372549021324398, 0.0, -0.39215686330206545 ] }, "bounds": { "lower": [ -5.74486330419074e-6, -0.0, null, null, null, null ], "upper": [ 0.30588235301239525, null, null, null, 0.7372456792449792, null ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    open_gap(&s, status);
}

/// fuzz/seeds/qp_solve/residual-of-rows-1e300-overflows:
/// six variables, four rows with coefficients of 1e300, an optimum at |x| = 1.6e8. Reported
/// `Optimal` with `kkt().primal` infinite: the rows were solved scaled to 1 (finding 31), but
/// their residuals were then recomputed from the rows of 1e300, and `a'x` (1e300 x 1.6e8,
/// six terms) overflowed.
/// Original failure (fuzz target `qp_solve`): `Kkt { primal: inf, dual: 0.0, complementarity:
/// 7.104316513183199e-9, stationarity: 4.964903738136073e-9 }`.
///
/// Root cause and fix: the residuals of scaled rows are the scaled residuals over the factors
/// (exact, finite: 1.3e-8 x 2^997 = 1.7e292 at most here), not recomputed. The answer is
/// nonetheless not certified: `|Z (Z'GZ)^-1 Z'|` is 5.2e9 beside |x| of 1.6e8, so the rounding
/// of the stationarity residual itself (about 1e-15 of its scale, 1.2e8) allows an error of
/// 1.5e3, past 5e-7 of |x| (80). Expected and measured: `NumericalBreakdown`, with no NaN or
/// infinite residual (`a_hessian_and_a_row_of_1e_300_are_solved` checks the unscaled
/// residuals of an answer that is certified).
#[test]
fn rows_of_1e300_beside_a_reduced_hessian_of_condition_5e9_are_declined() {
    let text = r#"{ "n": 6, "hessian": [ [ 0.7443291058064564, 0.0, 0.0, 4.0174699346884033e-10, 4.0174699346884033e-10, 4.0174699346884033e-10 ], [ 0.0, 4.656612875245797e-10, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.7443291371427222, 0.43137255903589083, 4.017470019256173e-10, 4.017470019256173e-10 ], [ 4.0174699346884033e-10, 0.0, 0.43137255903589083, 0.2500000011641532, 2.3283064452123137e-10, 2.3283064452123137e-10 ], [ 4.0174699346884033e-10, 0.0, 4.017470019256173e-10, 2.3283064452123137e-10, 4.656612886087819e-10, 1.1715671846354933e-14 ], [ 4.0174699346884033e-10, 0.0, 4.017470019256173e-10, 2.3283064452123137e-10, 1.1715671846354933e-14, 1.0983661952434375e-9 ] ], "linear": [ 0.00003051711247792333, -2.5611370813851883e-8, -0.14117647108676679, -0.14117647108676679, -0.14117647108676679, -0.14117647108676679 ], "constant": 0.0, "inequalities": { "matrix": [ [ -0.14117647108676679, -0.14117647108676679, -0.14117647108676679, -0.14117647108676679, -0.14117647108676679, -2.3283064376228985e-9 ], [ 1e+300, -1e+300, -0.00493259821316814, -4.656612875245797e-10, -4.656612875245797e-10, -4.656612875245797e-10 ], [ 0.4687417743116346, -0.4452819528269032, 1e+300, 1e+300, -0.0, 1e+300 ], [ 1e+300, 1e+300, 1e+300, 1e+300, 1e+300, 1e+300 ], [ 1e+300, -1e+300, 1e+300, 1e+300, 1e+300, 1e+300 ], [ 1e+300, 1e+300, 1e+300, 1e+300, 1e+300, 1e+300 ] ], "lower": [ 0.30588235301239525, -4.656612875245797e-10, 1e+300, 1e+300, 1e+300, -1e+300 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
    let k = s.kkt();
    assert!(k.primal.is_finite() && k.stationarity.is_finite(), "{k:?}");
    assert!(
        s.x().iter().all(|v| *v == 0.0),
        "a breakdown reports no iterate"
    );
}

/// fuzz/seeds/qp_solve/releases-cycle-hessian-pivot-1e-13 (a contract run, after
/// 520 s): G with a pivot 1.3e-13 of its diagonal (just above the not-positive-definite
/// threshold, 1e-14), two rows. Reported `IterationLimit { phase: Minimise }` after 5,000
/// iterations: phase 2 cycled between the vertex of both rows, the minimiser on one row (at
/// |x| = 4e12) and the empty working set, each release decided by a multiplier whose sign is
/// rounding.
/// Original failure (fuzz target `qp_solve`): `the solver answered IterationLimit { phase:
/// Minimise }`.
///
/// Root cause: appendix D's method relies on the objective falling from one stationary point
/// to the next, which rounding does not guarantee. Phase 2 now hands the current point to the
/// verification after 8 stationary points in a row (zero-length steps aside) whose objective
/// does not fall below the least seen; here it fails the dual check, the restart stalls the
/// same way, and the answer is a `NumericalBreakdown` after a few dozen iterations, which
/// the target accepts (the pivots prove cond(G) > 1e10).
#[test]
fn releases_that_cycle_on_rounding_stop_before_the_iteration_limit() {
    let text = r#"{ "n": 6, "hessian": [ [ 0.5787927722802866, 0.4302019661594698, 0.42961282907661363, 0.43210290236011323, 0.2685121108516793, -0.20512789503262438 ], [ 0.4302019661594698, 0.31978938423105047, 0.316166532769214, 0.31801909393934097, 0.20106751305381373, -0.15097707341499278 ], [ 0.42961282907661363, 0.316166532769214, 0.9566684800446608, 0.8216957023909319, 0.04871661776025599, -0.10353783715098369 ], [ 0.43210290236011323, 0.31801909393934097, 0.8216957023909319, 1.47869875641213, 0.04995550725038944, 0.11251835661305176 ], [ 0.2685121108516793, 0.20106751305381373, 0.04871661776025599, 0.04995550725038944, 0.19567864907732876, -0.024051282348877476 ], [ -0.20512789503262438, -0.15097707341499278, -0.10353783715098369, 0.11251835661305176, -0.024051282348877476, 0.5175121839641414 ] ], "linear": [ 0.0, 0.0, 0.0, 1e-300, -0.0073242192190718924, -4.656612875245797e-10 ], "constant": 0.0, "inequalities": { "matrix": [ [ 0.7600183681398716, -0.006433793812260867, -4.656612875245797e-10, -5.681067707799872e-8, -4.656612875245797e-10, -4.656612875245797e-10 ], [ 0.0, 0.0, 0.0, -0.007812495347025104, -4.656612875245797e-10, 1.1874362831876782e-7 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ], [ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 ] ], "lower": [ 0.0078124995379766915, 0.0, 0.0, 0.0, 0.0, 0.0 ] } }"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    assert!(
        matches!(status, Status::Optimal | Status::NumericalBreakdown),
        "{status:?}"
    );
    if status == Status::Optimal {
        assert!(passes_the_targets_check(&p, &s), "{:?}", s.kkt());
    }
    assert!(s.iterations() <= 200, "{} iterations", s.iterations());
}

/// fuzz/seeds/qp_solve/open-wrong-optimum-row-6e-10-from-two-bounds: G with the nearly
/// singular block [[0.5436, 0.5223], [0.5223, 0.5018]] beside diagonal entries of 4.7e-10,
/// x2 and x3 held at 0 by their bounds, and the row
/// `-4.7e-10 (x0 + x1) + 0.742 x2 + 0.737 x3 >= 0.737`, whose unit normal lies within 6e-10
/// of the span of the two bounds. In exact
/// arithmetic the optimum has the working set {x2 <= 0, x3 <= 0, row 0} and x* =
/// (3.7158195873e10, -3.8741438719e10, 0, 0). Expected: x* to 1e-6 of |x*|, or
/// `NumericalBreakdown`. The strict fuzz target's exact judge found an `Optimal` 1.4e7 (3.6e-4
/// of |x*|) from it, every residual within the verification's tolerances: the members'
/// condition (about 1e9) and the reduced Hessian's (2e3) each pass their checks, and their
/// product does not. Measured: `NumericalBreakdown`. The stationarity residual, 5,974 (1.4e-7
/// of its scale, 4.1e10), times `|Z (Z'GZ)^-1 Z'|` = 2,261 allows an error of 1.4e7, past
/// 1e-6 of |x| (the working set's error bound); refinement does not reduce it, as the
/// factor's null space is itself tilted by 3.4e-4 (the row's near-dependence on the bounds).
#[test]
fn a_row_6e_10_from_the_span_of_two_bounds_beside_a_nearly_singular_block_is_not_misreported() {
    let text = r#"{ "n": 4, "hessian": [ [ 0.5435647315602448, 0.5222700949594498, -3.4331736422386404e-10, -3.4331736422386404e-10 ], [ 0.5222700949594498, 0.5018457043322441, -3.27073298437418e-10, -3.27073298437418e-10 ], [ -3.4331736422386404e-10, -3.27073298437418e-10, 4.65661288175101e-10, 6.505213040971478e-19 ], [ -3.4331736422386404e-10, -3.27073298437418e-10, 6.505213040971478e-19, 4.656612883919414e-10 ] ], "linear": [ -4.656612875245797e-10, -4.656612875245797e-10, -0.006500244609313199, 0.054687499559804564 ], "constant": 0.0, "inequalities": { "matrix": [ [ -4.656612875245797e-10, -4.656612875245797e-10, 0.7421874998799467, 0.7372549021324398 ], [ 0.7382314217920561, -0.6666667422590157, 0.7395833333672878, 0.7058828318053311 ], [ 0.7372549021324398, 0.25883082964403126, -0.0, -0.0 ] ], "lower": [ 0.7372549021324398, 0.7372549002697947, -0.0 ] }, "bounds": { "lower": [ -0.0, null, -0.0, -0.0 ], "upper": [ null, null, -0.0, -0.0 ] }}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    if status == Status::Optimal {
        let exact = [37158195873.128265, -38741438719.128265, 0.0, 0.0];
        let err = (0..4).fold(0.0_f64, |m, j| m.max((s.x()[j] - exact[j]).abs()));
        assert!(
            err <= 1e-6 * 38741438719.128265,
            "{err:e} from the exact optimum"
        );
    } else {
        open_gap(&s, status);
    }
}

/// fuzz/seeds/qp_solve/subnormal-optimum-7e-322 (the strict target's exact judge): no
/// constraint, c = (2.2e-322, 0, ...) beside a G of entries 0.3-2.3. In exact arithmetic x* =
/// -G^-1 c = (-7.66e-322, 3.85e-322, -5e-324, -0, 0, -1e-323): subnormal, where f64's grid
/// has a spacing of 5e-324, so that no f64 answer is within 1e-6 of |x*|. The solver's
/// answer (-7.7e-322, 3.85e-322, 0, 0, 0, 0) had residuals that underflowed to 0. Expected
/// and measured: `NumericalBreakdown` (each residual is taken with the grid's rounding).
#[test]
fn a_subnormal_optimum_is_not_certified_below_f64s_grid() {
    let text = r#"{"n": 6, "hessian": [[0.5788199052607748, 0.578806338965816, 0.578806338965816, 0.578806338965816, 0.578806338965816, -0.2685184045105082], [0.578806338965816, 1.1575855459776443, 1.1578409362200133, 1.1575855459776443, 1.1575855459776443, -0.5370242220320607], [0.578806338965816, 1.1578409362200133, 1.7368892121412363, 1.7366337092088355, 1.7366337092088355, -0.805654813057365], [0.578806338965816, 1.1575855459776443, 1.7366337092088355, 2.3151710919552886, 1.6792029538669042, -0.8592387552512971], [0.578806338965816, 1.1575855459776443, 1.7366337092088355, 1.6792029538669042, 1.8665937944420192, -0.8035053787448768], [-0.2685184045105082, -0.5370242220320607, -0.805654813057365, -0.8592387552512971, -0.8035053787448768, 0.38271193347516114]], "linear": [2.2e-322, 0.0, 0.0, 0.0, 0.0, 0.0], "constant": 0.0}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    for small_path in [true, false] {
        let mut s = solver_on(small_path);
        let status = s.solve(&p).unwrap();
        assert_eq!(
            status,
            Status::NumericalBreakdown,
            "small path {small_path}"
        );
        assert!(
            s.x().iter().all(|v| *v == 0.0),
            "a breakdown reports no iterate"
        );
    }
}

/// fuzz/seeds/qp_solve/open-wrong-optimum-x-0-residuals-exact (the strict target's exact
/// judge): c = -0.165 (1, 1, 1, 1) parallel to the row -0.165 sum(x) >= 0, beside a G of
/// condition about 10. In exact arithmetic the optimum is x* = 0 with the row active
/// (multiplier 1). Expected: x* exactly (1e-6 of |x*| = 0), or `NumericalBreakdown`.
/// The strict target found the small path answering `Optimal` at |x| = 4.5e-17 (`-J2 J2'c`,
/// rounding of a `J2'c` that is 0 in exact arithmetic), with every residual it computes
/// exactly 0 (`Gx + c` rounds to `c`, which the multiplier 1 cancels). Measured:
/// `NumericalBreakdown`: the error bound takes each residual with its own rounding (f64's
/// epsilon times its scale, 0.33 here), which allows an error past 5e-7 of |x|.
#[test]
fn an_optimum_at_0_computed_as_4e_17_is_not_certified() {
    let text = r#"{"n": 4, "hessian": [[0.3064359870797932, 0.14173942323376304, 0.14173010422284216, 0.14173010422284216], [0.14173942323376304, 0.3064546257143768, 0.14173942323376304, 0.14173942323376304], [0.14173010422284216, 0.14173942323376304, 0.4481660913986358, 0.20374071356992607], [0.14173010422284216, 0.14173942323376304, 0.20374071356992607, 0.5024221469980108]], "linear": [-0.16470588285695104, -0.16470588285695104, -0.16470588285695104, -0.16470588285695104], "constant": 0.0, "inequalities": {"matrix": [[-0.16470588285695104, -0.16470588285695104, -0.16470588285695104, -0.16470588285695104], [-0.16470588285695104, -0.16470588285695104, -0.16470588285695104, -0.16470588285695104], [0.0, -0.16470588285695104, -0.16470588285695104, -0.16470588285695104]], "lower": [-0.16470588285695104, 0.0, 0.0]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    let status = s.solve(&p).unwrap();
    if status == Status::Optimal {
        assert!(
            s.x().iter().all(|v| *v == 0.0),
            "{:?} from the exact optimum 0",
            s.x()
        );
    } else {
        assert_eq!(status, Status::NumericalBreakdown);
    }
}

/// fuzz/seeds/qp_solve/open-wrong-optimum-row-violated-8e-59-at-x-0 (the strict target's
/// exact judge): G = 1.19e-7, c = 0 and the row 1e300 x >= 7.9e-59, whose exact optimum x* =
/// 7.9e-359 is below f64's smallest subnormal. Expected: `NumericalBreakdown` (no f64 is
/// within 1e-6 of x*, and x = 0 violates the row by 7.9e-59). Scaled by 2^-997 into [1, 2)
/// (crate docs, step 0), the row's right-hand side would round to 0 and x = 0 would look
/// feasible: the scaling stops where the bound stays a normal f64.
#[test]
fn a_row_of_1e300_whose_scaled_bound_underflows_is_not_misreported() {
    let text = r#"{"n": 1, "hessian": [[1.1874362831898466e-7]], "linear": [0.0], "constant": 0.0, "inequalities": {"matrix": [[1e+300]], "lower": [7.900684721692096e-59]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    let mut s = ActiveSetSolver::new(Settings::default()).unwrap();
    assert_eq!(s.solve(&p).unwrap(), Status::NumericalBreakdown);
}

/// fuzz/seeds/qp_solve/open-wrong-optimum-row-1e300-overflows-at-x-1e76 (the strict target's
/// exact judge): c1 = -2.9e76 pulls x1 towards 1e76, which the row 1e-300 (x0 + x2 + x3) - 1e300
/// x1 >= 1e-300 forbids (it asks x1 <= about 1e-600). At the answer the solver gave, x1 = 4.5e76,
/// the row's value is -4.5e376, past f64's range, and its feasibility tolerance, which scales
/// with |a| |x|, was infinite too. Expected: an optimum that satisfies the row (x1 <= 0 up to
/// 1e-6 of |x|), or `NumericalBreakdown`; never `Optimal` with the row violated. Measured:
/// `NumericalBreakdown` on both paths (an infinite scale certifies nothing).
/// Original failure (strict mode): `the working set's minimiser violates a constraint by inf
/// in exact arithmetic`, small path.
#[test]
fn a_row_of_1e300_whose_value_overflows_at_the_answer_is_not_misreported() {
    let text = r#"{"n": 4, "hessian": [[0.5182006930114514, 0.14173010422284216, 0.14173010422284216, 0.143393850779371], [0.14173010422284216, 0.6599307972342936, 0.14173010422284216, 0.28512395500221316], [0.14173010422284216, 0.14173010422284216, 0.6599284028907593, 0.28512275782538976], [0.143393850779371, 0.28512395500221316, 0.28512275782538976, 0.9467380292422619]], "linear": [0.014154411393289646, -2.8777739824985547e+76, -0.002502474003705417, -4.656612875245797e-10], "constant": 0.0, "inequalities": {"matrix": [[1e-300, -1e+300, 1e-300, 1e-300], [-0.29803921622132845, -0.29803921622132845, -0.29803921622132845, -0.2980573360333486], [-0.2980392185496349, -4.54811379525257e-06, -4.656612875245797e-10, -4.656612875245797e-10], [-4.656612875245797e-10, -4.656612875245797e-10, 0.31249999967985786, 1e-300]], "lower": [1e-300, -0.29803921622132845, -4.656612875245797e-10, -1e+300]}}"#;
    let p = lumbar_qp::file::problem_from_json(text).unwrap();
    for small_path in [true, false] {
        let mut s = solver_on(small_path);
        let status = s.solve(&p).unwrap();
        if status == Status::Optimal {
            let x = s.x();
            let scale = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            assert!(
                x[1] <= 1e-6 * scale,
                "small path {small_path}: x1 = {:e} violates the row (|x| {scale:e})",
                x[1]
            );
        } else {
            assert_eq!(
                status,
                Status::NumericalBreakdown,
                "small path {small_path}"
            );
        }
    }
}

/// min 1/2 |x|^2 + 1e305 (x0 + x1) subject to x0 + x1 >= -1 and the box [-5, 5]^2: the row
/// is active and x* = (-0.5, -0.5) exactly (the bounds inactive). Solved cold, the answer is
/// `NumericalBreakdown`. Warm-started from the bound x0 >= -5 (or from any of the working sets
/// below), the solver answers `Optimal` at the vertex (-5, 4), with the bound in its working
/// set and a multiplier of -4.5 in exact arithmetic, which the sign check takes for rounding
/// of the scale 1e305 of c. The answer is backward stable (c perturbed by 5e-305 relative
/// makes it exact) but 4.5 from x*: a wrong `Optimal`. Expected: x* or `NumericalBreakdown`.
/// Open: the certification bounds the error of x on its working set, not the error of a
/// working set that holds a member whose multiplier's sign is below its rounding.
#[test]
#[ignore = "open: a member whose multiplier's sign is below the rounding of c's scale is trusted"]
fn a_bound_whose_multiplier_sign_is_lost_in_1e305_is_not_certified() {
    let g = Mat::<f64>::identity(2, 2);
    let c = Col::from_fn(2, |_| 1e305);
    let a = Mat::from_fn(1, 2, |_, _| 1.0);
    let b = Col::from_fn(1, |_| -1.0);
    let p = Problem::new(g.as_ref(), c.as_ref())
        .unwrap()
        .with_inequalities(a.as_ref(), b.as_ref())
        .unwrap()
        .with_bounds(&[-5.0, -5.0], &[5.0, 5.0])
        .unwrap();
    let starts = [
        vec![],
        vec![ConstraintId::Lower(0)],
        vec![ConstraintId::Lower(0), ConstraintId::Inequality(0)],
        vec![ConstraintId::Upper(1)],
    ];
    for small_path in [true, false] {
        let mut s = solver_on(small_path);
        for start in &starts {
            let status = s.solve_from(&p, start).unwrap();
            if status == Status::Optimal {
                let x = s.x();
                assert!(
                    (x[0] + 0.5).abs() <= 5e-7 && (x[1] + 0.5).abs() <= 5e-7,
                    "small path {small_path}, from {start:?}: {x:?}, x* = (-0.5, -0.5)"
                );
            } else {
                assert_eq!(status, Status::NumericalBreakdown, "from {start:?}");
            }
        }
    }
}
