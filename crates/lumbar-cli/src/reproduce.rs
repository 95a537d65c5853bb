//! `lumbar reproduce table-8-1`: the thesis's Table 8.1 beside ours.

use std::fmt::Write as _;

use lumbar_scenarios::table_8_1::{RowResults, Table};

fn rel(ours: f64, thesis: f64) -> f64 {
    (ours - thesis) / thesis.abs()
}

/// The table as text: ours, the thesis's and the relative error, per column.
pub(crate) fn table_text(t: &Table) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table 8.1 reproduced (ours / thesis / error); maxima over flexion 0-70 deg; P4 = P5 = 1"
    );
    let _ = writeln!(
        s,
        "{:>6} {:>6} {:>6} {:>6} {:>6} | {:>22} | {:>22} | {:>22} | {:>20} | equalised",
        "lb", "P1", "P2", "P3", "ALPHA0", "C5 lb", "L5 in-lb", "M5 in-lb", "activity psi"
    );
    for r in &t.rows {
        let col = |o: f64, th: f64, prec: usize| {
            format!("{o:>7.prec$} {th:>7.prec$} {:>+6.1}%", 100.0 * rel(o, th))
        };
        let (o, th): (&RowResults, &RowResults) = (&r.results, &r.thesis);
        let eq = r.points.iter().filter(|p| p.equalised).count();
        let out = r.points.iter().filter(|p| !p.within_thesis_range).count();
        let _ = writeln!(
            s,
            "{:>6} {:>6} {:>6} {:>6} {:>6} | {} | {} | {} | {} | {eq}/{}{}",
            r.weight_lb,
            r.p1,
            r.p2,
            r.p3,
            r.alpha0_deg,
            col(o.c5_lb, th.c5_lb, 0),
            col(o.l5_inlb, th.l5_inlb, 0),
            col(o.m5_inlb, th.m5_inlb, 0),
            col(o.max_activity_psi, th.max_activity_psi, 1).replacen("  ", "", 1),
            r.points.len(),
            if out > 0 {
                format!(", {out} with L1 center outside +/-0.4")
            } else {
                String::new()
            }
        );
    }
    s
}

/// One CSV row per point, every field, units in the column names.
pub(crate) fn table_csv(t: &Table) -> String {
    let mut s = String::new();
    let levels = ["L1L2", "L2L3", "L3L4", "L4L5", "L5S1"];
    let groups = ["es", "mf", "ld", "ql", "ps", "ra", "ob"];
    let mut header = vec![
        "weight_lb".to_owned(),
        "alpha0_deg".into(),
        "flexion_deg".into(),
        "equalised".into(),
        "within_thesis_range".into(),
        "spread".into(),
    ];
    header.extend(levels.iter().map(|l| format!("reaction_fraction_{l}")));
    header.extend(groups.iter().map(|g| format!("activity_{g}_psi")));
    for name in [
        "shear_lb",
        "compression_lb",
        "net_ligament_tension_lb",
        "ligament_strand_tension_lb",
        "muscle_moment_inlb",
        "ligament_moment_inlb",
        "external_moment_inlb",
    ] {
        let (stem, unit) = name.rsplit_once('_').unwrap_or((name, ""));
        header.extend(levels.iter().map(|l| format!("{stem}_{l}_{unit}")));
    }
    header.push("objective".into());
    header.push("qp_solves".into());
    let _ = writeln!(s, "{}", header.join(","));
    for r in &t.rows {
        for p in &r.points {
            let f = &p.fields;
            let mut cells = vec![
                r.weight_lb.to_string(),
                r.alpha0_deg.to_string(),
                p.flexion_deg.to_string(),
                p.equalised.to_string(),
                p.within_thesis_range.to_string(),
                p.spread.to_string(),
            ];
            for arr in [
                &f.reaction_fraction[..],
                &f.activity_psi[..],
                &f.shear_lb[..],
                &f.compression_lb[..],
                &f.net_ligament_tension_lb[..],
                &f.ligament_strand_tension_lb[..],
                &f.muscle_moment_inlb[..],
                &f.ligament_moment_inlb[..],
                &f.external_moment_inlb[..],
            ] {
                cells.extend(arr.iter().map(|v| v.to_string()));
            }
            cells.push(p.objective.to_string());
            cells.push(p.qp_solves.to_string());
            let _ = writeln!(s, "{}", cells.join(","));
        }
    }
    s
}
