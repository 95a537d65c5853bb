//! Runs the calibration fit on the uncalibrated values and prints the report.
//! `cargo run --release -p lumbar-scenarios --example calibrate_fit [max_evaluations] [v1 .. v6]`
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::Subject;
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::calibrate::{CalibrationOptions, calibrate};

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let base = Subject::from_toml_str(REFERENCE_SUBJECT).unwrap();
    let mut o = CalibrationOptions::default();
    if let Some(&n) = a.first() {
        o.max_evaluations = n as usize;
    }
    if let Ok(v) = std::env::var("RANGE_SCALE") {
        o.range_scale = v.parse().unwrap();
    }
    if a.len() == 7 {
        o.start = Some([a[1], a[2], a[3], a[4], a[5], a[6]]);
    }
    let t = std::time::Instant::now();
    let r = calibrate(&base, &o).unwrap();
    println!("{r}");
    println!(
        "values: {:?}",
        r.parameters.iter().map(|p| p.value).collect::<Vec<_>>()
    );
    println!("{:?}", t.elapsed());
}
