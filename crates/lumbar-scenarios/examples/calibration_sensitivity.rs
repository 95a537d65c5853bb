//! Sensitivity of Table 8.1's calibration rows (0, 100, 400 lb) to each calibration parameter:
//! every parameter at its lower and upper plausible bound, the others at their uncalibrated
//! values. `cargo run --release -p lumbar-scenarios --example calibration_sensitivity [one value per calibrate::PARAMETERS]`
//! (with six values: the full table at those values instead).
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::Subject;
use lumbar_scenarios::calibrate::{PARAMETERS, apply, residuals, uncalibrated_values};
use lumbar_scenarios::{REFERENCE_SUBJECT, equalise::Equalisation};

fn protocol() -> Equalisation {
    let mut e = Equalisation::default();
    if let Ok(b) = std::env::var("BRACKET") {
        e.bracket = b.parse().unwrap();
    }
    e
}

fn line(label: &str, values: &[f64], base: &Subject, all: bool) {
    let s = apply(base, values).unwrap();
    let rows = residuals(&s, &protocol()).unwrap();
    let mut out = format!("{label:<44}");
    let mut sq = 0.0;
    let mut n = 0;
    for r in rows.iter().filter(|r| all || r.calibration) {
        out += &format!(
            " | {:>3}: {:>5.0} {:>5.0} {:>5.0} {:>5.1}{}{:.2}",
            r.weight_lb,
            r.ours.c5_lb,
            r.ours.l5_inlb,
            r.ours.m5_inlb,
            r.ours.max_activity_psi,
            if r.all_equalised { " " } else { "!" },
            r.max_abs_l1_fraction
        );
        if r.calibration {
            sq += r.relative_error.iter().map(|e| e * e).sum::<f64>();
            n += 4;
        }
    }
    println!("{out} | rms {:.1}%", 100.0 * (sq / n as f64).sqrt());
}

fn main() {
    let base = Subject::from_toml_str(REFERENCE_SUBJECT).unwrap();
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    if args.len() == PARAMETERS.len() {
        line("given", &args, &base, true);
        let s = apply(&base, &args).unwrap();
        let t = lumbar_scenarios::table_8_1::run(&s, &protocol()).unwrap();
        for r in &t.rows {
            println!("{} lb", r.weight_lb);
            for p in &r.points {
                println!(
                    "  {:>4} f1 {:+.3} K {:?} C5 {:.0} LM5 {:.0} RM5 {:.0} EM5 {:.0}",
                    p.flexion_deg,
                    p.fields.reaction_fraction[0],
                    p.fields.activity_psi.map(|k| (k * 10.0).round() / 10.0),
                    p.fields.compression_lb[4],
                    p.fields.ligament_moment_inlb[4],
                    p.fields.muscle_moment_inlb[4],
                    p.fields.external_moment_inlb[4],
                );
            }
        }
        return;
    }
    let u = uncalibrated_values();
    line("uncalibrated", &u, &base, false);
    for (i, p) in PARAMETERS.iter().enumerate() {
        for v in [p.lower, p.upper] {
            let mut x = u.clone();
            x[i] = v;
            line(&format!("{} = {v}", p.name), &x, &base, false);
        }
    }
}
