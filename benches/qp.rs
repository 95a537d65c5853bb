//! lumbar-qp against its peers, measured in the same run on the same problems: our solver cold,
//! our solver warm-started along a sequence, the quadprog crate (Goldfarb-Idnani) and clarabel
//! (interior point).
//!
//! The benchmark of record is the ratio harness (`ratio_tables`): sequences of *distinct*
//! problems, as the model makes them, (a) Table 8.1's four flexion walks from the reference
//! subject, (b) the equalisation's centre-of-reaction updates at one posture per walk, (c) the
//! random thesis-shaped family. Every call is timed on its own, the peers interleaved problem
//! by problem, and the tables give medians and p90s of per-problem ratios. A case that solves
//! one problem over and over says "cache hit" in its name: the solver keeps `G`'s
//! factorisation when `G` is bit-identical to the last solve's, which the model never does.
//! Criterion groups follow. `LUMBAR_QP_HARNESS_ONLY=1` skips them (what `tools/qp-ab.sh`
//! runs).
#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SupportedConeT, ZeroConeT,
};
use criterion::{BenchmarkId, Criterion};
use lumbar_anatomy::{Level, PerLevel, Subject};
use lumbar_geom::{Angle, Pounds};
use lumbar_qp::faer::{ColRef, MatRef};
use lumbar_qp::{ActiveSetSolver, ConstraintId, Problem, Settings, Status};
use lumbar_response::equalise::{Equalisation, equalise_by_scan, fractions};
use lumbar_response::response::{PreparedPosture, Responder};
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::table_8_1;
use lumbar_statics::Weights;
use lumbar_testkit::{maros_meszaros, qp};

// ---------------------------------------------------------------- problems

/// The thesis's shape of lumbar-testkit with the upper rows `T <= T_LIM` (17 rows with
/// `K >= 0` as rows, 10 with it as 7 bounds, the form lumbar-scenarios uses; quadprog always
/// gets rows, its only form), moved by `drift`: the problems at `drift` 0, 1, 2, ... of one
/// seed are a sequence of distinct, nearby problems, as a walk over postures is.
fn thesis_shape_at(seed: u64, drift: f64, as_bounds: bool) -> Problem {
    qp::thesis_shape_drifted(seed, drift, true, as_bounds).problem()
}

fn thesis_shape(seed: u64, as_bounds: bool) -> Problem {
    thesis_shape_at(seed, 0.0, as_bounds)
}

/// A sweep of the linear term and the row bounds only, `G` and the rows fixed: every solve
/// after the first finds `G` and the rows of the last solve (the solver's cache hit).
fn sweep_same_g(seed: u64, steps: usize) -> Vec<Problem> {
    let base = thesis_shape(seed, true);
    let c0: Vec<f64> = base.linear().iter().copied().collect();
    let b0: Vec<f64> = base.inequality_lower().iter().copied().collect();
    (0..steps)
        .map(|s| {
            let t = s as f64 * 0.01;
            let mut p = base.clone();
            let c: Vec<f64> = c0
                .iter()
                .enumerate()
                .map(|(i, v)| v * (1.0 + t) + 0.3 * t * (i as f64).sin())
                .collect();
            let b: Vec<f64> = b0.iter().map(|v| v - 0.2 * t).collect();
            p.set_linear(&c).unwrap();
            p.set_inequality_lower(&b).unwrap();
            p
        })
        .collect()
}

// ---------------------------------------------------------------- the model's problems

/// Table 8.1's rows timed: the heaviest, 100 lb, 25 lb and no load.
const WALK_LOADS_LB: [f64; 4] = [400.0, 100.0, 25.0, 0.0];

/// The reference subject, a Table 8.1 row's weights, and its ALPHA_0.
fn table_row(load_lb: f64) -> (Subject, Weights, Angle) {
    let subject = Subject::from_toml_str(REFERENCE_SUBJECT).unwrap();
    let table_8_1::ThesisTable81 { rows, p4, p5 } = table_8_1::thesis_rows();
    let row = rows.iter().find(|r| r.weight_lb == load_lb).unwrap();
    let weights = Weights::new([row.p1, row.p2, row.p3, p4, p5]).unwrap();
    (subject, weights, Angle::from_degrees(row.alpha0_deg))
}

/// (a) One of Table 8.1's flexion walks: the row's load, weights and ALPHA_0, flexion 0-70
/// deg in 2-deg steps, centres of reaction at the disc centres (`lumbar export-qp`'s
/// default): 36 problems, `G` and the rows different at every step.
fn flexion_walk(load_lb: f64) -> Vec<Problem> {
    let (subject, weights, alpha0) = table_row(load_lb);
    (0..=35)
        .map(|i| {
            let prepared =
                PreparedPosture::new(&subject, alpha0, Angle::from_degrees(2.0 * i as f64))
                    .unwrap();
            let system = prepared
                .system(&PerLevel([0.0; 5]), Pounds(load_lb))
                .unwrap();
            Responder::problem(&system, &weights, None).unwrap().0
        })
        .collect()
}

/// (b) The problems the scan-and-bracket equalisation makes at one posture (the row's load,
/// 40 deg): `Equalisation::within_disc`'s 13-point scan of the L1/L2 centre of reaction and
/// the Illinois iteration from the bracket nearest the disc centre, re-run here so that each
/// problem it solves can be kept (the rule of `lumbar_response::equalise_by_scan`, which
/// `equalise` falls back on; the count is checked against its `qp_solves`). Points where the
/// statics or the QP has no answer are left out (the protocol steps over them too).
fn equalisation_sequence(load_lb: f64) -> Vec<Problem> {
    let (subject, weights, alpha0) = table_row(load_lb);
    let flexion = Angle::from_degrees(40.0);
    let prepared = PreparedPosture::new(&subject, alpha0, flexion).unwrap();
    let protocol = Equalisation::within_disc();
    let load = Pounds(load_lb);
    let bracket = protocol
        .bracket
        .min(prepared.posture.reaction_fraction_limit());
    let mut problems = Vec::new();
    let mut attempts = 0usize;
    let mut responder = Responder::new();
    let mut eval = |x: f64, problems: &mut Vec<Problem>| -> Option<f64> {
        let fr = fractions(x, protocol.l5_fraction);
        let system = prepared.system(&fr, load).ok()?;
        attempts += 1;
        let (problem, _) = Responder::problem(&system, &weights, None).ok()?;
        let r = responder.solve(&system, &fr, &weights, None).ok()?;
        problems.push(problem);
        let c = &r.evaluation.compression_lb;
        let g = c[Level::L5S1] / c[Level::L1L2] - 1.0 - protocol.spread;
        g.is_finite().then_some(g)
    };
    let n = protocol.scan_points;
    let xs: Vec<f64> = (0..n)
        .map(|i| -bracket + 2.0 * bracket * i as f64 / (n - 1) as f64)
        .collect();
    let gs: Vec<Option<f64>> = xs.iter().map(|&x| eval(x, &mut problems)).collect();
    let mut brackets: Vec<usize> = (0..n - 1)
        .filter(|&i| match (gs[i], gs[i + 1]) {
            (Some(a), Some(b)) => a.signum() != b.signum() || a == 0.0 || b == 0.0,
            _ => false,
        })
        .collect();
    brackets.sort_by(|&i, &j| {
        let mid = |k: usize| (0.5 * (xs[k] + xs[k + 1])).abs();
        mid(i).total_cmp(&mid(j))
    });
    let i = brackets[0];
    let (mut a, mut ga, mut b, mut gb) = (xs[i], gs[i].unwrap(), xs[i + 1], gs[i + 1].unwrap());
    let mut side = 0i8;
    for _ in 0..60 {
        let x = if ga != gb {
            b - gb * (b - a) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        let x = if x > a.min(b) && x < a.max(b) {
            x
        } else {
            0.5 * (a + b)
        };
        let Some(g) = eval(x, &mut problems) else {
            break;
        };
        if g.abs() <= protocol.tolerance * 1e-3 || (b - a).abs() < 1e-12 {
            break;
        }
        if g.signum() == gb.signum() {
            (b, gb) = (x, g);
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            (a, ga) = (x, g);
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    let point = equalise_by_scan(
        &mut Responder::new(),
        &prepared,
        load,
        &weights,
        None,
        &protocol,
    )
    .unwrap();
    assert_eq!(
        attempts, point.qp_solves,
        "the bench's equalisation at {load_lb} lb made as many solves as `equalise_by_scan`"
    );
    problems
}

/// A named sequence of distinct problems; `runs` are the stretches a warm start follows
/// (each walk, each equalisation), starting cold.
struct Case {
    name: &'static str,
    problems: Vec<Problem>,
    runs: Vec<std::ops::Range<usize>>,
}

fn case_from(name: &'static str, runs: Vec<Vec<Problem>>) -> Case {
    let mut problems = Vec::new();
    let mut ranges = Vec::new();
    for run in runs {
        let start = problems.len();
        problems.extend(run);
        ranges.push(start..problems.len());
    }
    for w in problems.windows(2) {
        assert!(
            w[0] != w[1],
            "{name}: two consecutive problems are the same"
        );
    }
    Case {
        name,
        problems,
        runs: ranges,
    }
}

fn cases() -> Vec<Case> {
    vec![
        case_from(
            "(a) Table 8.1 walks",
            WALK_LOADS_LB.iter().map(|&l| flexion_walk(l)).collect(),
        ),
        case_from(
            "(b) equalisation",
            WALK_LOADS_LB
                .iter()
                .map(|&l| equalisation_sequence(l))
                .collect(),
        ),
        case_from(
            "(c) random family",
            (0..20u64)
                .map(|seed| {
                    (0..10)
                        .map(|s| thesis_shape_at(seed, f64::from(s), true))
                        .collect()
                })
                .collect(),
        ),
    ]
}

/// The Maros-Meszaros problems of lumbar-testkit (none if ../shared is absent: it says so).
fn maros_meszaros() -> Vec<(&'static str, Problem)> {
    maros_meszaros::all()
        .into_iter()
        .map(|mm| (mm.name, mm.problem))
        .collect()
}

// ---------------------------------------------------------------- peers

/// quadprog's input (row-major; rows `A x <= b`, equalities first), with a buffer for the
/// Hessian it overwrites, so that a timed call copies 49 numbers and allocates only inside
/// quadprog itself.
struct Quadprog {
    g: Vec<f64>,
    work: Vec<f64>,
    c: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    meq: usize,
}

impl Quadprog {
    fn new(p: &Problem) -> Self {
        let n = p.n();
        let g: Vec<f64> = (0..n * n).map(|k| p.hessian()[(k / n, k % n)]).collect();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let ae = p.equality_matrix();
        for i in 0..ae.nrows() {
            a.extend((0..n).map(|j| ae[(i, j)]));
            b.push(p.equality_rhs()[i]);
        }
        let ai = p.inequality_matrix();
        for i in 0..ai.nrows() {
            a.extend((0..n).map(|j| -ai[(i, j)]));
            b.push(-p.inequality_lower()[i]);
        }
        for j in 0..n {
            let mut e = vec![0.0; n];
            if p.lower_bounds()[j].is_finite() {
                e[j] = -1.0;
                a.extend_from_slice(&e);
                b.push(-p.lower_bounds()[j]);
            }
            if p.upper_bounds()[j].is_finite() {
                e[j] = 1.0;
                a.extend_from_slice(&e);
                b.push(p.upper_bounds()[j]);
            }
        }
        Self {
            work: g.clone(),
            g,
            c: p.linear().iter().copied().collect(),
            a,
            b,
            meq: ae.nrows(),
        }
    }

    /// The copy of `G` that quadprog overwrites (outside the timed call, as the `Problem`'s
    /// construction is for lumbar-qp).
    fn prepare(&mut self) {
        self.work.copy_from_slice(&self.g);
    }

    /// One solve of the prepared copy: the timed call.
    fn solve_prepared(&mut self) -> f64 {
        quadprog::solve_qp(&mut self.work, &self.c, &self.a, &self.b, self.meq, false)
            .map_or(f64::NAN, |s| s.obj)
    }

    fn solve(&mut self) -> f64 {
        self.prepare();
        self.solve_prepared()
    }
}

/// clarabel's input: upper triangle of P, rows `A x + s = b`, `s` in the zero cone
/// (equalities) or the nonnegative cone. A timed call is set-up plus solve, as a cold solve.
struct Clarabel {
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Clarabel {
    fn new(pb: &Problem) -> Self {
        let n = pb.n();
        let pu: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if j >= i { pb.hessian()[(i, j)] } else { 0.0 })
                    .collect()
            })
            .collect();
        let q = Quadprog::new(pb);
        let rows: Vec<Vec<f64>> = q.a.chunks(n).map(<[f64]>::to_vec).collect();
        Self {
            p: CscMatrix::from(&pu),
            q: q.c.clone(),
            a: CscMatrix::from(&rows),
            b: q.b.clone(),
            cones: vec![ZeroConeT(q.meq), NonnegativeConeT(rows.len() - q.meq)],
        }
    }

    fn setup(&self) -> DefaultSolver<f64> {
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        DefaultSolver::new(&self.p, &self.q, &self.a, &self.b, &self.cones, settings).unwrap()
    }

    /// Set-up plus solve.
    fn solve(&self) -> f64 {
        let mut s = self.setup();
        s.solve();
        s.solution.obj_val
    }
}

// ---------------------------------------------------------------- the ratio harness

/// Nanoseconds of one call of `f`, less the cost of reading the clock twice.
#[inline(never)]
fn once<R>(overhead: f64, f: impl FnOnce() -> R) -> f64 {
    let t = Instant::now();
    black_box(f());
    (t.elapsed().as_nanos() as f64 - overhead).max(1.0)
}

/// The median cost of two `Instant::now()` (subtracted from every timed call).
fn clock_overhead_ns() -> f64 {
    let v: Vec<f64> = (0..10_001)
        .map(|_| {
            let t = Instant::now();
            t.elapsed().as_nanos() as f64
        })
        .collect();
    quantile(&v, 0.5)
}

/// Nanoseconds per call: the least, over `rounds`, of the mean over `reps` calls (for the
/// Maros-Meszaros table, where one problem is solved over and over: a cache hit).
fn time_ns(rounds: usize, reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..rounds {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t.elapsed().as_nanos() as f64 / reps as f64);
    }
    best
}

fn quantile(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s[((s.len() - 1) as f64 * q).round() as usize]
}

fn median(v: &[f64]) -> f64 {
    quantile(v, 0.5)
}

/// Per-problem timings of one case: each entry the median over the rounds.
struct Timings {
    cold: Vec<f64>,
    warm: Vec<f64>,
    quadprog: Vec<f64>,
    quadprog_warm_pass: Vec<f64>,
    clarabel: Vec<f64>,
    clarabel_solve_only: Vec<f64>,
    iterations_cold: Vec<f64>,
    iterations_warm: Vec<f64>,
}

const ROUNDS: usize = 60;
const CLARABEL_ROUNDS: usize = 3;

/// Times one case. Each round is two passes over the problems in order: cold (`solve`, the
/// solver reused, so that it sees the previous, different problem) interleaved problem by
/// problem with quadprog, then warm along each run (`solve_from` the previous working set)
/// interleaved with quadprog again. Clarabel (set-up + solve, and `solve()` alone on a
/// solver set up outside the timing) runs a few rounds after.
fn time_case(case: &Case, overhead: f64) -> Timings {
    let n = case.problems.len();
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let mut qps: Vec<Quadprog> = case.problems.iter().map(Quadprog::new).collect();
    let cls: Vec<Clarabel> = case.problems.iter().map(Clarabel::new).collect();
    // the three agree on every optimum
    let (mut it_cold, mut it_warm) = (vec![0.0; n], vec![0.0; n]);
    for (i, p) in case.problems.iter().enumerate() {
        assert_eq!(
            solver.solve(p).unwrap(),
            Status::Optimal,
            "{} #{i}",
            case.name
        );
        it_cold[i] = solver.iterations() as f64;
        let f = solver.objective();
        let fq = qps[i].solve() + p.constant();
        let fc = cls[i].solve() + p.constant();
        let scale = f.abs().max(1.0);
        assert!(
            (f - fq).abs() <= 1e-9 * scale,
            "{} #{i}: {f} vs quadprog {fq}",
            case.name
        );
        assert!(
            (f - fc).abs() <= 1e-5 * scale,
            "{} #{i}: {f} vs clarabel {fc}",
            case.name
        );
    }
    let mut ws: Vec<ConstraintId> = Vec::with_capacity(32);
    for run in &case.runs {
        ws.clear();
        for i in run.clone() {
            solver.solve_from(&case.problems[i], &ws).unwrap();
            it_warm[i] = solver.iterations() as f64;
            ws.clear();
            ws.extend_from_slice(solver.working_set());
        }
    }
    let mut samples = vec![[const { Vec::new() }; 4]; n];
    for _ in 0..ROUNDS {
        for (i, p) in case.problems.iter().enumerate() {
            samples[i][0].push(once(overhead, || solver.solve(black_box(p)).unwrap()));
            qps[i].prepare();
            samples[i][1].push(once(overhead, || qps[i].solve_prepared()));
        }
        for run in &case.runs {
            ws.clear();
            for i in run.clone() {
                let p = &case.problems[i];
                samples[i][2].push(once(overhead, || {
                    solver.solve_from(black_box(p), &ws).unwrap()
                }));
                ws.clear();
                ws.extend_from_slice(solver.working_set());
                qps[i].prepare();
                samples[i][3].push(once(overhead, || qps[i].solve_prepared()));
            }
        }
    }
    let (mut cl, mut cl_solve) = (vec![Vec::new(); n], vec![Vec::new(); n]);
    for _ in 0..CLARABEL_ROUNDS {
        for i in 0..n {
            cl[i].push(once(overhead, || cls[i].solve()));
            let mut s = cls[i].setup();
            cl_solve[i].push(once(overhead, || s.solve()));
        }
    }
    let med = |k: usize| -> Vec<f64> { samples.iter().map(|s| median(&s[k])).collect() };
    Timings {
        cold: med(0),
        quadprog: med(1),
        warm: med(2),
        quadprog_warm_pass: med(3),
        clarabel: cl.iter().map(|v| median(v)).collect(),
        clarabel_solve_only: cl_solve.iter().map(|v| median(v)).collect(),
        iterations_cold: it_cold,
        iterations_warm: it_warm,
    }
}

fn ratios(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x / y).collect()
}

fn report_case(case: &Case, t: &Timings, targets: bool) {
    let n = case.problems.len();
    let cold = ratios(&t.cold, &t.quadprog);
    let warm = ratios(&t.warm, &t.quadprog_warm_pass);
    let cl = ratios(&t.clarabel, &t.cold);
    let cl_solve = ratios(&t.clarabel_solve_only, &t.cold);
    let p90_ratio = quantile(&t.cold, 0.9) / quantile(&t.quadprog, 0.9);
    let tgt = |s: &'static str| if targets { s } else { "" };
    eprintln!(
        "\n## {}: {n} distinct problems in {} runs",
        case.name,
        case.runs.len()
    );
    eprintln!("| measure | median | p10 | p90 | target |");
    eprintln!("| --- | --- | --- | --- | --- |");
    let row = |name: &str, v: &[f64], digits: usize, target: &str| {
        eprintln!(
            "| {name} | {:.digits$} | {:.digits$} | {:.digits$} | {target} |",
            median(v),
            quantile(v, 0.1),
            quantile(v, 0.9)
        );
    };
    row("lumbar-qp cold (ns)", &t.cold, 0, "");
    row("lumbar-qp warm along each run (ns)", &t.warm, 0, "");
    row("quadprog (ns)", &t.quadprog, 0, "");
    row("clarabel set-up + solve (ns)", &t.clarabel, 0, "");
    row("clarabel solve() alone (ns)", &t.clarabel_solve_only, 0, "");
    row("iterations cold", &t.iterations_cold, 0, "");
    row("iterations warm", &t.iterations_warm, 0, "");
    row("cold / quadprog, per problem", &cold, 3, tgt("<= 0.5"));
    row("warm / quadprog, per problem", &warm, 3, tgt("<= 0.3"));
    eprintln!(
        "| p90 cold / p90 quadprog | {p90_ratio:.3} | | | {} |",
        tgt("<= 1.5")
    );
    row("clarabel (set-up + solve) / cold", &cl, 1, tgt(">= 40"));
    row("clarabel solve() / cold", &cl_solve, 1, "");
    // one line per measure for tools/qp-ab.sh
    let slug = case.name.split(' ').next().unwrap_or(case.name);
    eprintln!(
        "ab: {slug} cold/quadprog {:.3} p90 {:.3} | warm/quadprog {:.3} p90 {:.3} | p90cold/p90quadprog {p90_ratio:.3} | clarabel/cold {:.1} | cold {:.0} ns warm {:.0} ns quadprog {:.0} ns",
        median(&cold),
        quantile(&cold, 0.9),
        median(&warm),
        quantile(&warm, 0.9),
        median(&cl),
        median(&t.cold),
        median(&t.warm),
        median(&t.quadprog),
    );
}

/// The same problem solved over and over (the solver's cache of `G` fires after the first
/// call): kept to show what the cache is worth, never as a benchmark of record.
fn cache_hit_table(case: &Case, overhead: f64) {
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for p in &case.problems {
        let mut q = Quadprog::new(p);
        solver.solve(p).unwrap();
        let mut a = Vec::new();
        let mut b = Vec::new();
        for _ in 0..30 {
            a.push(once(overhead, || solver.solve(black_box(p)).unwrap()));
            q.prepare();
            b.push(once(overhead, || q.solve_prepared()));
        }
        ours.push(median(&a));
        theirs.push(median(&b));
    }
    let r = ratios(&ours, &theirs);
    eprintln!(
        "\n{}, each problem solved 30 times in a row (cache hit): cold / quadprog median {:.3}, p90 {:.3}",
        case.name,
        median(&r),
        quantile(&r, 0.9)
    );
}

/// The model's QP step along the walks: a `Problem` built from the model's numbers (views of
/// row-major data, as `Responder::problem` builds it) and solved warm, against one `Problem`
/// updated in place (`set_hessian`, `set_linear`, `set_constant`, `set_inequalities`, as
/// `Responder` does) and solved warm; quadprog's solve alone as the yardstick.
fn model_step_table(case: &Case, overhead: f64) {
    // the model's numbers of each problem, row-major as lumbar-statics hands them over:
    // G, c, the constant, the rows, their lower sides
    type Numbers = (Vec<f64>, Vec<f64>, f64, Vec<f64>, Vec<f64>);
    let data: Vec<Numbers> = case
        .problems
        .iter()
        .map(|p| {
            let n = p.n();
            let g = (0..n * n).map(|k| p.hessian()[(k / n, k % n)]).collect();
            let a = p.inequality_matrix();
            let rows = (0..a.nrows() * n).map(|k| a[(k / n, k % n)]).collect();
            let c = p.linear().iter().copied().collect();
            let b = p.inequality_lower().iter().copied().collect();
            (g, c, p.constant(), rows, b)
        })
        .collect();
    let views = |i: usize| {
        let (g, c, _, a, b) = &data[i];
        (
            MatRef::from_row_major_slice(g, 7, 7),
            ColRef::from_slice(c),
            MatRef::from_row_major_slice(a, b.len(), 7),
            ColRef::from_slice(b),
        )
    };
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let mut kept = case.problems[0].clone();
    let mut qps: Vec<Quadprog> = case.problems.iter().map(Quadprog::new).collect();
    let mut ws: Vec<ConstraintId> = Vec::with_capacity(32);
    let n = case.problems.len();
    let mut samples = vec![[const { Vec::new() }; 3]; n];
    for _ in 0..ROUNDS {
        for run in &case.runs {
            ws.clear();
            for i in run.clone() {
                let (g, c, a, b) = views(i);
                let constant = data[i].2;
                samples[i][0].push(once(overhead, || {
                    let p = Problem::new(g, c)
                        .unwrap()
                        .with_constant(constant)
                        .unwrap()
                        .with_bounds(&[0.0; 7], &[f64::INFINITY; 7])
                        .unwrap()
                        .with_inequalities(a, b)
                        .unwrap();
                    solver.solve_from(&p, &ws).unwrap()
                }));
                ws.clear();
                ws.extend_from_slice(solver.working_set());
            }
            ws.clear();
            for i in run.clone() {
                let (g, _, a, b) = views(i);
                let (_, cv, constant, _, _) = &data[i];
                samples[i][1].push(once(overhead, || {
                    kept.set_hessian(g).unwrap();
                    kept.set_linear(cv).unwrap();
                    kept.set_constant(*constant).unwrap();
                    kept.set_inequalities(a, b).unwrap();
                    solver.solve_from(&kept, &ws).unwrap()
                }));
                ws.clear();
                ws.extend_from_slice(solver.working_set());
                qps[i].prepare();
                samples[i][2].push(once(overhead, || qps[i].solve_prepared()));
            }
        }
    }
    let med = |k: usize| -> Vec<f64> { samples.iter().map(|s| median(&s[k])).collect() };
    let (built, updated, q) = (med(0), med(1), med(2));
    eprintln!(
        "\n## {}: the model's QP step (the problem's data handed over, then a warm solve)",
        case.name
    );
    eprintln!("| measure | median | p90 |");
    eprintln!("| --- | --- | --- |");
    for (name, v) in [
        ("built (`Problem::new` + with_*) + warm solve (ns)", &built),
        ("updated in place (set_*) + warm solve (ns)", &updated),
        ("quadprog solve alone (ns)", &q),
    ] {
        eprintln!("| {name} | {:.0} | {:.0} |", median(v), quantile(v, 0.9));
    }
    let r = ratios(&updated, &built);
    eprintln!(
        "| updated / built, per problem | {:.3} | {:.3} |",
        median(&r),
        quantile(&r, 0.9)
    );
}

fn ratio_tables() {
    let overhead = clock_overhead_ns();
    eprintln!("\n# lumbar-qp benchmark of record (clock overhead {overhead:.0} ns, subtracted)");
    let cases = cases();
    for (i, case) in cases.iter().enumerate() {
        let t = time_case(case, overhead);
        report_case(case, &t, i < 2);
    }
    model_step_table(&cases[0], overhead);
    cache_hit_table(&cases[0], overhead);

    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let mm = maros_meszaros();
    if !mm.is_empty() {
        eprintln!(
            "\n## Maros-Meszaros (cold, one problem repeated: cache hit; each the least of 3 rounds)"
        );
        eprintln!(
            "| problem | n | rows | ours iterations | ours (us) | quadprog (us) | clarabel (us) | ours / quadprog |"
        );
        eprintln!("| --- | --- | --- | --- | --- | --- | --- | --- |");
        for (name, p) in &mm {
            let mut q = Quadprog::new(p);
            let c = Clarabel::new(p);
            assert_eq!(solver.solve(p).unwrap(), Status::Optimal, "{name}");
            let it = solver.iterations();
            let reps = if p.n() > 50 || p.n_inequalities() > 100 {
                5
            } else {
                200
            };
            let t = time_ns(3, reps, || {
                black_box(solver.solve(black_box(p)).unwrap());
            });
            let tq = time_ns(3, reps, || {
                black_box(q.solve());
            });
            let tc = time_ns(3, 2, || {
                black_box(c.solve());
            });
            eprintln!(
                "| {name} | {} | {} | {it} | {:.2} | {:.2} | {:.1} | {:.2} |",
                p.n(),
                p.n_equalities() + p.n_inequalities(),
                t / 1e3,
                tq / 1e3,
                tc / 1e3,
                t / tq
            );
        }
    }
    eprintln!();
}

// ---------------------------------------------------------------- criterion

fn criterion_groups(c: &mut Criterion) {
    let problems: Vec<Problem> = (0..32).map(|s| thesis_shape(s, true)).collect();
    let walk = flexion_walk(100.0);
    let sweep_problems = sweep_same_g(20_000, 32);
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let mut ws: Vec<ConstraintId> = Vec::with_capacity(16);
    {
        let mut g = c.benchmark_group("qp_thesis_shape_32");
        g.sample_size(20)
            .measurement_time(Duration::from_secs(2))
            .warm_up_time(Duration::from_millis(500));
        g.bench_function(BenchmarkId::new("lumbar_qp_cold", "random"), |b| {
            b.iter(|| {
                for p in &problems {
                    black_box(solver.solve(p).unwrap());
                }
            });
        });
        g.bench_function(
            BenchmarkId::new("lumbar_qp_warm", "sweep_of_c_and_b_cache_hit"),
            |b| {
                b.iter(|| {
                    ws.clear();
                    for p in &sweep_problems {
                        black_box(solver.solve_from(p, &ws).unwrap());
                        ws.clear();
                        ws.extend_from_slice(solver.working_set());
                    }
                });
            },
        );
        let mut qps: Vec<Quadprog> = problems.iter().map(Quadprog::new).collect();
        g.bench_function(BenchmarkId::new("quadprog", "random"), |b| {
            b.iter(|| {
                for q in qps.iter_mut() {
                    black_box(q.solve());
                }
            });
        });
        let cls: Vec<Clarabel> = problems.iter().map(Clarabel::new).collect();
        g.bench_function(BenchmarkId::new("clarabel", "random"), |b| {
            b.iter(|| {
                for c in &cls {
                    black_box(c.solve());
                }
            });
        });
        g.finish();
    }
    {
        let mut g = c.benchmark_group("qp_table_8_1_walk_100lb");
        g.sample_size(20)
            .measurement_time(Duration::from_secs(2))
            .warm_up_time(Duration::from_millis(500));
        g.bench_function("lumbar_qp_cold", |b| {
            b.iter(|| {
                for p in &walk {
                    black_box(solver.solve(p).unwrap());
                }
            });
        });
        g.bench_function("lumbar_qp_warm", |b| {
            b.iter(|| {
                ws.clear();
                for p in &walk {
                    black_box(solver.solve_from(p, &ws).unwrap());
                    ws.clear();
                    ws.extend_from_slice(solver.working_set());
                }
            });
        });
        let mut qps: Vec<Quadprog> = walk.iter().map(Quadprog::new).collect();
        g.bench_function("quadprog", |b| {
            b.iter(|| {
                for q in qps.iter_mut() {
                    black_box(q.solve());
                }
            });
        });
        g.finish();
    }
    let mm = maros_meszaros();
    if mm.is_empty() {
        return;
    }
    let mut g = c.benchmark_group("qp_maros_meszaros_cache_hit");
    g.sample_size(10)
        .measurement_time(Duration::from_millis(800))
        .warm_up_time(Duration::from_millis(200));
    for (name, p) in &mm {
        g.bench_with_input(BenchmarkId::new("lumbar_qp_cold", name), p, |b, p| {
            b.iter(|| black_box(solver.solve(p).unwrap()))
        });
        let mut q = Quadprog::new(p);
        g.bench_function(BenchmarkId::new("quadprog", name), |b| {
            b.iter(|| black_box(q.solve()))
        });
        let cl = Clarabel::new(p);
        g.bench_function(BenchmarkId::new("clarabel", name), |b| {
            b.iter(|| black_box(cl.solve()))
        });
    }
    g.finish();
}

fn main() {
    // `LUMBAR_QP_PROFILE=1 cargo bench --bench qp`: only cold solves of the Table 8.1 walks
    // (distinct problems) for a few seconds, for `perf record`; `LUMBAR_QP_PROFILE=warm`: warm
    // solves along each walk instead.
    if let Some(mode) = std::env::var_os("LUMBAR_QP_PROFILE") {
        let warm = mode == "warm";
        let problems: Vec<Problem> = WALK_LOADS_LB
            .iter()
            .flat_map(|&l| flexion_walk(l))
            .collect();
        let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
        let mut qps: Vec<Quadprog> = problems.iter().map(Quadprog::new).collect();
        let (mut ours, mut theirs) = (0.0, 0.0);
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(4) {
            let t0 = Instant::now();
            let mut ws: Vec<ConstraintId> = Vec::with_capacity(32);
            for (i, p) in problems.iter().enumerate() {
                if !warm || i % 36 == 0 {
                    ws.clear(); // each walk (36 problems, `flexion_walk`) starts cold
                }
                black_box(solver.solve_from(p, &ws).unwrap());
                if warm {
                    ws.clear();
                    ws.extend_from_slice(solver.working_set());
                }
            }
            ours += t0.elapsed().as_secs_f64();
            let t0 = Instant::now();
            for q in qps.iter_mut() {
                black_box(q.solve());
            }
            theirs += t0.elapsed().as_secs_f64();
        }
        eprintln!("profile: ours / quadprog total time = {:.3}", ours / theirs);
        return;
    }
    ratio_tables();
    if std::env::var_os("LUMBAR_QP_HARNESS_ONLY").is_some() {
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    criterion_groups(&mut c);
    c.final_summary();
}
