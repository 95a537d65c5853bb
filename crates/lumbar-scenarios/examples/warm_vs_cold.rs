//! Checks that a reused (warm) responder gives the same equalised points as fresh ones, over
//! the whole Table 8.1 (both brackets), and prints the largest differences.
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::Subject;
use lumbar_geom::{Angle, Pounds};
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::equalise::{Equalisation, equalise};
use lumbar_scenarios::response::{PreparedPosture, Responder};
use lumbar_scenarios::table_8_1::{FLEXION_DEG, thesis_rows};
use lumbar_statics::Weights;

fn main() {
    let subject = Subject::from_toml_str(REFERENCE_SUBJECT).unwrap();
    let (rows, p4, p5) = thesis_rows();
    for protocol in [Equalisation::within_disc(), Equalisation::default()] {
        let mut warm = Responder::new();
        let mut worst = (0.0f64, String::new());
        for r in &rows {
            let w = Weights::new([r.p1, r.p2, r.p3, p4, p5]).unwrap();
            for &deg in &FLEXION_DEG {
                let prepared = PreparedPosture::new(
                    &subject,
                    Angle::from_degrees(r.alpha0_deg),
                    Angle::from_degrees(deg),
                )
                .unwrap();
                let a = equalise(
                    &mut warm,
                    &prepared,
                    Pounds(r.weight_lb),
                    &w,
                    None,
                    &protocol,
                )
                .unwrap();
                let b = equalise(
                    &mut Responder::new(),
                    &prepared,
                    Pounds(r.weight_lb),
                    &w,
                    None,
                    &protocol,
                )
                .unwrap();
                let df =
                    (a.response.reaction_fraction.0[0] - b.response.reaction_fraction.0[0]).abs();
                let dk = a
                    .response
                    .evaluation
                    .activity_psi
                    .0
                    .iter()
                    .zip(b.response.evaluation.activity_psi.0.iter())
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                if df.max(dk) > worst.0 {
                    worst = (
                        df.max(dk),
                        format!(
                            "{} lb {} deg: f1 {} vs {}, max |dK| {dk}, eq {} vs {}",
                            r.weight_lb,
                            deg,
                            a.response.reaction_fraction.0[0],
                            b.response.reaction_fraction.0[0],
                            a.equalised,
                            b.equalised
                        ),
                    );
                }
            }
        }
        println!(
            "bracket {}: worst {:e}: {}",
            protocol.bracket, worst.0, worst.1
        );
    }
}
