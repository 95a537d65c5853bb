//! The group activities of figure 8.4a's scenario on a subject (the reference, or `BASE=path`),
//! with the calibrated parameters applied to it when `APPLY=1`: how the calibration changes
//! which muscles carry the 25 lb lift.
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::Subject;
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::calibrate::{CANDIDATES, apply_set};
use lumbar_scenarios::figures::{Figure, figure};

fn main() {
    let text = match std::env::var("BASE") {
        Ok(path) => std::fs::read_to_string(path).unwrap(),
        Err(_) => REFERENCE_SUBJECT.to_string(),
    };
    let mut s = Subject::from_toml_str(&text).unwrap();
    // SET=name,... VALUES=v,...: those candidates applied to the subject first.
    if let (Ok(names), Ok(values)) = (std::env::var("SET"), std::env::var("VALUES")) {
        let specs: Vec<_> = names
            .split(',')
            .map(|n| *CANDIDATES.iter().find(|p| p.name == n).unwrap())
            .collect();
        let v: Vec<f64> = values.split(',').map(|x| x.parse().unwrap()).collect();
        s = apply_set(&s, &specs, &v, true).unwrap();
    }
    for fig in [Figure::Fig84a] {
        let run = figure(&s, fig).unwrap();
        println!("{fig:?}");
        for p in &run.points {
            println!(
                "  {:>4} K {:?} TN5 {:.0} f {:?}",
                p.flexion_deg,
                p.fields.activity_psi.map(|k| (k * 10.0).round() / 10.0),
                p.fields.net_ligament_tension_lb[4],
                p.fields
                    .reaction_fraction
                    .map(|f| (f * 100.0).round() / 100.0)
            );
        }
    }
}
