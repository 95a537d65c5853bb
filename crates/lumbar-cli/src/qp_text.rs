//! `lumbar qp solve --format text`: the solve report as a person reads it.

use std::fmt::Write as _;

use lumbar_qp::file::{Report, ReportStatus};

/// The report: status, objective, iterations, x, the working set with each member's
/// multiplier, and the Kuhn-Tucker residuals.
pub(crate) fn report_text(r: &Report) -> String {
    let mut s = String::new();
    let status = match r.status {
        ReportStatus::Optimal => "optimal",
        ReportStatus::Infeasible => "infeasible",
        ReportStatus::NotPositiveDefinite => "not positive definite (G)",
        ReportStatus::IterationLimit => "iteration limit reached",
        ReportStatus::NumericalBreakdown => "numerical breakdown",
    };
    let _ = write!(s, "status: {status}; {} iterations", r.iterations);
    if let Some(f) = r.objective {
        let _ = write!(s, "; objective {}", num(f));
    }
    s.push('\n');
    if let Some(x) = &r.x {
        s.push_str("x:\n");
        for (j, v) in x.iter().enumerate() {
            let _ = writeln!(s, "  x[{j}] = {}", num(*v));
        }
    }
    if r.working_set.is_empty() {
        s.push_str("active set: none\n");
    } else {
        s.push_str("active set (constraint: multiplier):\n");
        for id in &r.working_set {
            match r.multipliers.as_ref().and_then(|m| m.get(*id)) {
                Some(v) => {
                    let _ = writeln!(s, "  {id}: {}", num(v));
                }
                None => {
                    let _ = writeln!(s, "  {id}");
                }
            }
        }
    }
    if let Some(k) = &r.kkt {
        let _ = writeln!(
            s,
            "Kuhn-Tucker residuals: primal {:.2e}, dual {:.2e}, stationarity {:.2e}, \
             complementarity {:.2e}",
            k.primal, k.dual, k.stationarity, k.complementarity
        );
    }
    if !r.conflicting.is_empty() {
        let ids: Vec<String> = r.conflicting.iter().map(ToString::to_string).collect();
        let _ = writeln!(
            s,
            "constraints that cannot hold together: {}",
            ids.join(", ")
        );
    }
    if let Some(d) = r.detail {
        let _ = writeln!(s, "detail: {}", num(d));
    }
    s.trim_end().to_owned()
}

/// Six decimals for everyday magnitudes, scientific notation beyond them (and 0 as 0).
fn num(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e7).contains(&v.abs()) {
        format!("{v:.6}")
    } else {
        format!("{v:.6e}")
    }
}
