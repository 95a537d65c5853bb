//! Measures what the body-motion rule costs on the reference subject: how far each vertebra's
//! rigid motion puts its superior joint centre from where the two-arc construction puts it,
//! and how far the thorax-carried shoulder is from the shoulder on the hip-shoulder line.
//! Run with `cargo run -p lumbar-kinematics --example mismatch`; docs/kinematics.md quotes it.
#![allow(clippy::unwrap_used, clippy::print_stdout)]

use lumbar_anatomy::{Body, Level, Subject};
use lumbar_geom::{Angle, Point2};
use lumbar_kinematics::flex;

const REFERENCE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/subjects/reference.toml"
));

fn main() {
    let s = Subject::from_toml_str(REFERENCE).unwrap();
    let shoulder_upright = Point2::new(0.0, s.load().hip_shoulder_length.0);
    println!(
        "superior joint centre gap (in): the largest over ALPHA in 0..90 step 0.25 deg, at ALPHA (deg)"
    );
    println!(
        "ALPHA_0   L2            L3            L4            L5            | at ALPHA_0: L2..L5                  | thorax: shoulder gap max (in), thorax - L1 rotation at ALPHA_0 (deg)"
    );
    for a0 in [8.0, 12.0, 15.5, 29.0, 38.5, 46.25, 48.0] {
        let mut worst = [(0.0f64, 0.0f64); 4];
        let mut shoulder_worst = 0.0f64;
        for k in 0..=360 {
            let a = 0.25 * f64::from(k);
            let p = flex(&s, Angle::from_degrees(a0), Angle::from_degrees(a)).unwrap();
            for (j, body) in [Body::L2, Body::L3, Body::L4, Body::L5]
                .into_iter()
                .enumerate()
            {
                let above = body.vertebra_level().unwrap().above().unwrap();
                let gap = p
                    .body_motion(body)
                    .apply(s.levels()[above].center_of_rotation)
                    .distance(p.center_of_rotation(above));
                if gap > worst[j].0 {
                    worst[j] = (gap, a);
                }
            }
            let carried = p.body_motion(Body::Thorax).apply(shoulder_upright);
            shoulder_worst = shoulder_worst.max(carried.distance(p.shoulder()));
        }
        let p = flex(&s, Angle::from_degrees(a0), Angle::from_degrees(a0)).unwrap();
        let at_a0: Vec<String> = [Body::L2, Body::L3, Body::L4, Body::L5]
            .into_iter()
            .map(|body| {
                let above = body.vertebra_level().unwrap().above().unwrap();
                let gap = p
                    .body_motion(body)
                    .apply(s.levels()[above].center_of_rotation)
                    .distance(p.center_of_rotation(above));
                format!("{gap:.4}")
            })
            .collect();
        let rel =
            (p.body_motion(Body::Thorax).rotation() - p.body_motion(Body::L1).rotation()).degrees();
        print!("{a0:>6.2}  ");
        for (gap, a) in worst {
            print!(" {gap:.4} @{a:>5.2}");
        }
        println!("  | {}  | {shoulder_worst:.3}, {rel:+.2}", at_a0.join(" "));
    }
    // The root rule against the 10-degree march: the smallest ratio of the previous image's
    // distance to the other root to its distance to the root taken (> 1: the march agrees).
    let mut worst = (f64::INFINITY, 0.0, 0.0, Level::L1L2);
    for a0 in [8.0, 12.0, 15.5, 29.0, 38.5, 46.25, 48.0] {
        let mut previous = flex(&s, Angle::from_degrees(a0), Angle::ZERO).unwrap();
        for k in 1..=7 {
            let a = 10.0 * f64::from(k);
            if a >= a0 {
                break;
            }
            let p = flex(&s, Angle::from_degrees(a0), Angle::from_degrees(a)).unwrap();
            let c5 = p.center_of_rotation(Level::L5S1);
            for l in [Level::L4L5, Level::L3L4, Level::L2L3, Level::L1L2] {
                let u = p.center_of_rotation(l);
                let d = (u - c5) * (1.0 / (u - c5).norm());
                let below = p.center_of_rotation(l.below().unwrap());
                let foot = c5 + d * (below - c5).dot(d);
                let other = foot + (foot - u);
                let prev = previous.center_of_rotation(l);
                let ratio = prev.distance(other) / prev.distance(u);
                if ratio < worst.0 {
                    worst = (ratio, a0, a, l);
                }
            }
            previous = p;
        }
    }
    println!(
        "root rule vs 10-degree march: smallest (distance from the previous image to the other root / to the root taken) = {:.2} at ALPHA_0 = {}, ALPHA = {}, {}",
        worst.0, worst.1, worst.2, worst.3
    );
}
