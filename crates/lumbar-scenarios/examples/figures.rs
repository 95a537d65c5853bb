//! Prints the curves of figures 8.4a, 8.4b and 8.5 on the reference subject.
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::Subject;
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::figures::{Figure, figure};

fn main() {
    let subject = Subject::from_toml_str(REFERENCE_SUBJECT).unwrap();
    for fig in [Figure::Fig84a, Figure::Fig84b, Figure::Fig85] {
        let run = figure(&subject, fig).unwrap();
        println!("{}", fig.name());
        for p in &run.points {
            let k = p.values().unwrap().fields.activity_psi;
            println!(
                "  {:>4} ES {:>7.2} MF {:>6.2} LD {:>6.2} QL {:>5.2} PS {:>5.2} RA {:>6.2} OB {:>5.2} T5 {:>7.1} LM5 {:>7.0} RM5 {:>7.0}",
                p.flexion_deg,
                k[0],
                k[1],
                k[2],
                k[3],
                k[4],
                k[5],
                k[6],
                p.values().unwrap().fields.net_ligament_tension_lb[4],
                p.values().unwrap().fields.ligament_moment_inlb[4],
                p.values().unwrap().fields.muscle_moment_inlb[4]
            );
        }
    }
}
