//! Prints the posture of the reference subject as a text table:
//! `cargo run -p lumbar-kinematics --example pose -- ALPHA_0_DEG ALPHA_DEG` (default 46.25 30).
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::Subject;
use lumbar_geom::Angle;
use lumbar_kinematics::{PoseReport, flex};

const REFERENCE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/subjects/reference.toml"
));

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let alpha0_deg = args.first().copied().unwrap_or(46.25);
    let alpha_deg = args.get(1).copied().unwrap_or(30.0);
    let subject = Subject::from_toml_str(REFERENCE).unwrap();
    match flex(
        &subject,
        Angle::from_degrees(alpha0_deg),
        Angle::from_degrees(alpha_deg),
    ) {
        Ok(posture) => println!("{}", PoseReport::new(&subject, &posture)),
        Err(e) => println!("error: {e}"),
    }
}
