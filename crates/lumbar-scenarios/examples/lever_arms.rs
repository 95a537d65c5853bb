//! The statics at one Table 8.1 point: muscle moment per psi (GM) per group and level, the
//! ligament lever arms, the external moment, and the tension and compression slopes.
//! `cargo run --release -p lumbar-scenarios --example lever_arms -- <load_lb> <alpha0_deg> <flexion_deg> <l1_fraction>`
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::{Level, MuscleGroup, Subject};
use lumbar_geom::{Angle, Pounds};
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::equalise::fractions;
use lumbar_scenarios::response::PreparedPosture;

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let s = Subject::from_toml_str(REFERENCE_SUBJECT).unwrap();
    let p = PreparedPosture::new(&s, Angle::from_degrees(a[1]), Angle::from_degrees(a[2])).unwrap();
    let sys = p.system(&fractions(a[3], 0.4), Pounds(a[0])).unwrap();
    for l in Level::ALL {
        let c = sys.centers_of_reaction[l];
        println!(
            "{l}: CoR ({:+.2}, {:+.2}) EM {:+.0}",
            c.x, c.y, sys.external_moment[l]
        );
        println!(
            "   GM/psi   {}",
            MuscleGroup::ALL
                .iter()
                .map(|&g| format!("{g}:{:+.2}", sys.muscle_moment[l][g]))
                .collect::<Vec<_>>()
                .join(" ")
        );
        println!(
            "   lig lever arms {:?}",
            sys.ligament_lever_arm[l].map(|d| (d * 100.0).round() / 100.0)
        );
        println!(
            "   dT/dK {} T0 {:+.0}",
            MuscleGroup::ALL
                .iter()
                .map(|&g| format!("{:+.2}", sys.tension.slope[l][g]))
                .collect::<Vec<_>>()
                .join(" "),
            sys.tension.offset[l]
        );
        println!(
            "   dC/dK {} C0 {:+.0}",
            MuscleGroup::ALL
                .iter()
                .map(|&g| format!("{:+.2}", sys.compression.slope[l][g]))
                .collect::<Vec<_>>()
                .join(" "),
            sys.compression.offset[l]
        );
    }
}
