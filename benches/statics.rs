//! Criterion benchmark of lumbar-statics: assembling the system matrices for one posture of
//! the reference subject, in its two stages (the posture's terms; the centers of reaction's
//! 5 x 7 update), and building the objective of eq. 7.2.
#![allow(clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use lumbar_anatomy::{PerLevel, Subject};
use lumbar_geom::{Angle, Pounds};
use lumbar_kinematics::flex;
use lumbar_statics::{PlacedSpine, PostureTerms, Weights};

const REFERENCE: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../fixtures/subjects/reference.toml"
));

fn statics(c: &mut Criterion) {
    let subject = Subject::from_toml_str(REFERENCE).unwrap();
    let posture = flex(
        &subject,
        Angle::from_degrees(29.0),
        Angle::from_degrees(40.0),
    )
    .unwrap();
    let placed = PlacedSpine {
        subject: &subject,
        points: posture.points(),
        shear_unit: PerLevel::from_fn(|l| posture.shear_unit(l)),
        compression_unit: PerLevel::from_fn(|l| posture.compression_unit(l)),
        shoulder: posture.shoulder(),
    };
    let reactions = PerLevel::from_fn(|l| posture.center_of_reaction(l, 0.1).unwrap());
    let terms = PostureTerms::new(&placed).unwrap();
    let system = terms.system(&reactions, Pounds(100.0)).unwrap();
    let weights = Weights::new([0.0555, 0.0555, 0.0625, 1.0, 1.0]).unwrap();

    let mut group = c.benchmark_group("statics");
    group.bench_function("posture_terms", |b| {
        b.iter(|| PostureTerms::new(std::hint::black_box(&placed)).unwrap())
    });
    group.bench_function("system_at_reactions", |b| {
        b.iter(|| {
            terms
                .system(std::hint::black_box(&reactions), Pounds(100.0))
                .unwrap()
        })
    });
    group.bench_function("objective", |b| {
        b.iter(|| std::hint::black_box(&system).objective(&weights))
    });
    group.bench_function("full_assembly", |b| {
        b.iter(|| {
            let terms = PostureTerms::new(std::hint::black_box(&placed)).unwrap();
            let system = terms.system(&reactions, Pounds(100.0)).unwrap();
            system.objective(&weights)
        })
    });
    group.finish();
}

criterion_group!(benches, statics);
criterion_main!(benches);
