//! lumbar-qp against its peers, measured in the same run on the same problems: our solver cold,
//! our solver warm-started along a sweep, the quadprog crate (Goldfarb-Idnani) and clarabel
//! (interior point). First a custom harness prints per-problem ratio tables (the targets are
//! medians of per-problem ratios), then criterion groups measure the same peers.
#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::time::{Duration, Instant};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SupportedConeT, ZeroConeT,
};
use criterion::{BenchmarkId, Criterion};
use lumbar_qp::faer::{ColRef, Mat};
use lumbar_qp::{ActiveSetSolver, ConstraintId, Problem, Settings, Status};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde_json::Value;

const MM_DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/data/qp/maros-meszaros"
);
const MM_NAMES: [&str; 10] = [
    "HS21", "HS35", "HS35MOD", "HS76", "HS118", "QPTEST", "DUAL2", "DUAL4", "DUALC5", "KSIP",
];

// ---------------------------------------------------------------- problems

fn unif(r: &mut StdRng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * r.random::<f64>()
}

/// The thesis's shape (as in lumbar-qp's tests): 7 activities `K >= 0`, 5 affine rows
/// `0 <= H K + h <= T_LIM` (10 rows), `G = 2 D'D + diag` from a random 15 x 7 `D`,
/// `c = 2 D'e`; feasible by construction, `x = 0` often infeasible. `K >= 0` is given as 7
/// bounds (`as_bounds`, the form lumbar-scenarios uses) or as 7 more rows (17 rows); quadprog
/// always gets 17 rows, its only form.
fn thesis_shape(seed: u64, as_bounds: bool) -> Problem {
    let mut r = StdRng::seed_from_u64(seed);
    let n = 7;
    let d: Vec<f64> = (0..15 * n).map(|_| unif(&mut r, -1.0, 1.0)).collect();
    let mut g = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            g[(i, j)] = 2.0 * (0..15).map(|k| d[k * n + i] * d[k * n + j]).sum::<f64>();
        }
    }
    for i in 0..n {
        g[(i, i)] += unif(&mut r, 0.01, 1.0);
    }
    let e: Vec<f64> = (0..15).map(|_| unif(&mut r, -2.0, 2.0)).collect();
    let c: Vec<f64> = (0..n)
        .map(|j| 2.0 * (0..15).map(|k| d[k * n + j] * e[k]).sum::<f64>())
        .collect();
    let k_star: Vec<f64> = (0..n)
        .map(|_| {
            if r.random::<f64>() < 0.4 {
                0.0
            } else {
                unif(&mut r, 0.0, 1.0)
            }
        })
        .collect();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut lower = Vec::new();
    if !as_bounds {
        for j in 0..n {
            let mut a = vec![0.0; n];
            a[j] = 1.0;
            rows.push(a);
            lower.push(0.0);
        }
    }
    let mut upper_rows = Vec::new();
    for _ in 0..5 {
        let h_row: Vec<f64> = (0..n).map(|_| unif(&mut r, -1.0, 1.0)).collect();
        let tlim = unif(&mut r, 0.5, 2.0);
        let t_star = unif(&mut r, 0.0, tlim);
        let h = t_star - h_row.iter().zip(&k_star).map(|(a, b)| a * b).sum::<f64>();
        rows.push(h_row.clone());
        lower.push(-h);
        upper_rows.push((h_row.iter().map(|v| -v).collect::<Vec<f64>>(), h - tlim));
    }
    for (a, b) in upper_rows {
        rows.push(a);
        lower.push(b);
    }
    let a = Mat::from_fn(rows.len(), n, |i, j| rows[i][j]);
    let p = Problem::new(g.as_ref(), ColRef::from_slice(&c))
        .unwrap()
        .with_inequalities(a.as_ref(), ColRef::from_slice(&lower))
        .unwrap();
    if as_bounds {
        p.with_bounds(&[0.0; 7], &[f64::INFINITY; 7]).unwrap()
    } else {
        p
    }
}

/// A sweep: `steps` nearby problems, the linear term and the row bounds varying slowly, as in
/// a sweep over flexion angles.
fn sweep(seed: u64, steps: usize, as_bounds: bool) -> Vec<Problem> {
    let base = thesis_shape(seed, as_bounds);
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

fn load_mm(text: &str) -> Problem {
    let v: Value = serde_json::from_str(text).unwrap();
    let n = v["n"].as_u64().unwrap() as usize;
    let rows = |x: &Value| -> Vec<Vec<f64>> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|e| e.as_f64().unwrap())
                    .collect()
            })
            .collect()
    };
    let vec_or = |x: &Value, inf: f64| -> Vec<f64> {
        x.as_array()
            .unwrap()
            .iter()
            .map(|e| e.as_f64().unwrap_or(inf))
            .collect()
    };
    let p = rows(&v["P"]);
    let a = rows(&v["A"]);
    let q = vec_or(&v["q"], 0.0);
    let (l, u) = (
        vec_or(&v["l"], f64::NEG_INFINITY),
        vec_or(&v["u"], f64::INFINITY),
    );
    let (lb, ub) = (
        vec_or(&v["lb"], f64::NEG_INFINITY),
        vec_or(&v["ub"], f64::INFINITY),
    );
    let (mut eq, mut eb, mut iq, mut ib) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in 0..a.len() {
        if l[i] == u[i] {
            eq.push(a[i].clone());
            eb.push(l[i]);
            continue;
        }
        if l[i].is_finite() {
            iq.push(a[i].clone());
            ib.push(l[i]);
        }
        if u[i].is_finite() {
            iq.push(a[i].iter().map(|x| -x).collect());
            ib.push(-u[i]);
        }
    }
    let g = Mat::from_fn(n, n, |i, j| p[i][j]);
    let mut pb = Problem::new(g.as_ref(), ColRef::from_slice(&q))
        .unwrap()
        .with_constant(v["r"].as_f64().unwrap())
        .unwrap();
    if !eq.is_empty() {
        pb = pb
            .with_equalities(
                Mat::from_fn(eq.len(), n, |i, j| eq[i][j]).as_ref(),
                ColRef::from_slice(&eb),
            )
            .unwrap();
    }
    if !iq.is_empty() {
        pb = pb
            .with_inequalities(
                Mat::from_fn(iq.len(), n, |i, j| iq[i][j]).as_ref(),
                ColRef::from_slice(&ib),
            )
            .unwrap();
    }
    pb.with_bounds(&lb, &ub).unwrap()
}

fn maros_meszaros() -> Vec<(&'static str, Problem)> {
    let dir = std::path::Path::new(MM_DIR);
    if !dir.is_dir() {
        eprintln!("maros-meszaros: {} is absent, skipped", dir.display());
        return Vec::new();
    }
    MM_NAMES
        .iter()
        .map(|name| {
            (
                *name,
                load_mm(&std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap()),
            )
        })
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

    fn solve(&mut self) -> f64 {
        self.work.copy_from_slice(&self.g);
        quadprog::solve_qp(&mut self.work, &self.c, &self.a, &self.b, self.meq, false)
            .map_or(f64::NAN, |s| s.obj)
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

    fn solve(&self) -> f64 {
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut s =
            DefaultSolver::new(&self.p, &self.q, &self.a, &self.b, &self.cones, settings).unwrap();
        s.solve();
        s.solution.obj_val
    }
}

// ---------------------------------------------------------------- the ratio harness

/// Nanoseconds per call: the least, over `rounds`, of the mean over `reps` calls (the least
/// is the run least disturbed by the other work on this shared machine).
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

fn thesis_tables(as_bounds: bool) {
    const PROBLEMS: usize = 200;
    const SWEEPS: usize = 40;
    const STEPS: usize = 50;
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let (mut ours, mut qp, mut cl, mut iters) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for seed in 0..PROBLEMS as u64 {
        let p = thesis_shape(seed, as_bounds);
        let mut q = Quadprog::new(&p);
        let c = Clarabel::new(&p);
        assert_eq!(solver.solve(&p).unwrap(), Status::Optimal);
        let f = solver.objective();
        assert!((f - q.solve()).abs() <= 1e-9 * f.abs().max(1.0));
        iters.push(solver.iterations() as f64);
        ours.push(time_ns(5, 200, || {
            black_box(solver.solve(black_box(&p)).unwrap());
        }));
        qp.push(time_ns(5, 200, || {
            black_box(q.solve());
        }));
        cl.push(time_ns(3, 5, || {
            black_box(c.solve());
        }));
    }
    if std::env::var_os("LUMBAR_QP_DUMP").is_some() {
        for i in 0..PROBLEMS {
            eprintln!("DUMP {} {:.0} {:.0}", iters[i], ours[i], qp[i]);
        }
    }
    let ratio =
        |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x / y).collect() };
    let cold_vs_qp = ratio(&ours, &qp);
    let cl_vs_cold = ratio(&cl, &ours);
    let form = if as_bounds {
        "K >= 0 as 7 bounds + 10 rows; quadprog gets 17 rows"
    } else {
        "K >= 0 as rows: 17 rows"
    };
    eprintln!(
        "\n## lumbar-qp ratio harness: {PROBLEMS} thesis-shape problems (7 variables; {form})"
    );
    eprintln!("| measure | median | p90 |");
    eprintln!("| --- | --- | --- |");
    eprintln!(
        "| ours cold (ns) | {:.0} | {:.0} |",
        quantile(&ours, 0.5),
        quantile(&ours, 0.9)
    );
    eprintln!(
        "| quadprog (ns) | {:.0} | {:.0} |",
        quantile(&qp, 0.5),
        quantile(&qp, 0.9)
    );
    eprintln!(
        "| clarabel (ns) | {:.0} | {:.0} |",
        quantile(&cl, 0.5),
        quantile(&cl, 0.9)
    );
    eprintln!(
        "| ours iterations | {:.0} | {:.0} |",
        quantile(&iters, 0.5),
        quantile(&iters, 0.9)
    );
    eprintln!(
        "| cold / quadprog, per problem (target <= 0.7) | {:.3} | {:.3} |",
        quantile(&cold_vs_qp, 0.5),
        quantile(&cold_vs_qp, 0.9)
    );
    eprintln!(
        "| p90 cold / p90 quadprog (target <= 1.5) | {:.3} | |",
        quantile(&ours, 0.9) / quantile(&qp, 0.9)
    );
    eprintln!(
        "| clarabel / cold, per problem (target >= 40) | {:.1} | |",
        quantile(&cl_vs_cold, 0.5)
    );

    // warm along sweeps vs quadprog cold on the same sweep problems
    let (mut warm_ratio, mut warm_ns, mut warm_it) = (Vec::new(), Vec::new(), Vec::new());
    let mut ws: Vec<ConstraintId> = Vec::with_capacity(16);
    for seed in 0..SWEEPS as u64 {
        let problems = sweep(10_000 + seed, STEPS, as_bounds);
        let mut qps: Vec<Quadprog> = problems.iter().map(Quadprog::new).collect();
        let mut total_it = 0;
        let t_warm = time_ns(5, 4, || {
            ws.clear();
            total_it = 0;
            for p in &problems {
                black_box(solver.solve_from(p, &ws).unwrap());
                total_it += solver.iterations();
                ws.clear();
                ws.extend_from_slice(solver.working_set());
            }
        }) / STEPS as f64;
        let t_qp = time_ns(5, 4, || {
            for q in qps.iter_mut() {
                black_box(q.solve());
            }
        }) / STEPS as f64;
        warm_ratio.push(t_warm / t_qp);
        warm_ns.push(t_warm);
        warm_it.push(total_it as f64 / STEPS as f64);
    }
    eprintln!(
        "| ours warm along a sweep (ns per problem) | {:.0} | {:.0} |",
        quantile(&warm_ns, 0.5),
        quantile(&warm_ns, 0.9)
    );
    eprintln!(
        "| warm iterations per problem | {:.2} | {:.2} |",
        quantile(&warm_it, 0.5),
        quantile(&warm_it, 0.9)
    );
    eprintln!(
        "| warm / quadprog cold, per sweep of {STEPS} (target <= 0.45) | {:.3} | {:.3} |",
        quantile(&warm_ratio, 0.5),
        quantile(&warm_ratio, 0.9)
    );
}

fn ratio_tables() {
    thesis_tables(true);
    thesis_tables(false);
    let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
    let mm = maros_meszaros();
    if !mm.is_empty() {
        eprintln!("\n## Maros-Meszaros (cold; each the least of 3 rounds)");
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
    let sweep_problems = sweep(20_000, 32, true);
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
        g.bench_function(BenchmarkId::new("lumbar_qp_warm", "sweep"), |b| {
            b.iter(|| {
                ws.clear();
                for p in &sweep_problems {
                    black_box(solver.solve_from(p, &ws).unwrap());
                    ws.clear();
                    ws.extend_from_slice(solver.working_set());
                }
            });
        });
        let mut qps: Vec<Quadprog> = problems.iter().map(Quadprog::new).collect();
        g.bench_function(BenchmarkId::new("quadprog", "random"), |b| {
            b.iter(|| {
                for q in qps.iter_mut() {
                    black_box(q.solve());
                }
            });
        });
        let mut qps_sweep: Vec<Quadprog> = sweep_problems.iter().map(Quadprog::new).collect();
        g.bench_function(BenchmarkId::new("quadprog", "sweep"), |b| {
            b.iter(|| {
                for q in qps_sweep.iter_mut() {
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
    let mm = maros_meszaros();
    if mm.is_empty() {
        return;
    }
    let mut g = c.benchmark_group("qp_maros_meszaros");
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
    // `LUMBAR_QP_PROFILE=1 cargo bench --bench qp`: only cold solves of the thesis-shape
    // problems for a few seconds, for `perf record`.
    if std::env::var_os("LUMBAR_QP_PROFILE").is_some() {
        let problems: Vec<Problem> = (0..200).map(|s| thesis_shape(s, true)).collect();
        let mut solver = ActiveSetSolver::new(Settings::default()).unwrap();
        let mut qps: Vec<Quadprog> = problems.iter().map(Quadprog::new).collect();
        let (mut ours, mut theirs) = (0.0, 0.0);
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(4) {
            let t0 = Instant::now();
            for p in &problems {
                black_box(solver.solve(p).unwrap());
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
    let mut c = Criterion::default().configure_from_args();
    criterion_groups(&mut c);
    c.final_summary();
}
