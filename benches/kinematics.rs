//! Criterion benchmark of lumbar-kinematics: one posture of the reference subject, on each arc.
#![allow(clippy::unwrap_used)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use lumbar_anatomy::Subject;
use lumbar_geom::Angle;
use lumbar_kinematics::flex;

const REFERENCE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../fixtures/subjects/reference.toml"
));

fn kinematics(c: &mut Criterion) {
    let subject = Subject::from_toml_str(REFERENCE).unwrap();
    let alpha0 = Angle::from_degrees(46.25);
    let mut group = c.benchmark_group("kinematics/flex");
    for (case, flexion_deg) in [
        ("upright", 0.0),
        ("spine_flexion_30deg", 30.0),
        ("hip_flexion_70deg", 70.0),
    ] {
        let flexion = Angle::from_degrees(flexion_deg);
        group.bench_with_input(
            BenchmarkId::from_parameter(case),
            &flexion,
            |b, &flexion| {
                b.iter(|| {
                    flex(
                        std::hint::black_box(&subject),
                        alpha0,
                        std::hint::black_box(flexion),
                    )
                    .unwrap()
                });
            },
        );
    }
    group.finish();
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
