//! Bad input gets a typed error naming the level, strand or weight.

use lumbar_anatomy::{Level, PerLevel};
use lumbar_geom::{Point2, Pounds};
use lumbar_statics::{PostureTerms, StaticsError, Weights};

use crate::{RandomPosture, reference};

fn erect() -> RandomPosture {
    let s = reference();
    RandomPosture {
        points: s.points().iter().map(|p| p.upright).collect(),
        inclination_deg: [0.0; 5],
        shoulder: Point2::new(-2.0, 19.0),
        reaction_offset_in: [(0.0, 0.0); 5],
    }
}

#[test]
fn a_center_of_reaction_on_the_ligament_line_is_an_error() {
    let s = reference();
    let p = erect();
    let terms = PostureTerms::new(&p.placed(&s)).unwrap();
    let mut reactions = p.reactions(&s);
    // Put L2/L3's center of reaction on strand ML2's line (its two ends' midpoint).
    let ml2 = &s.ligament().strands[1];
    reactions[Level::L2L3] = p.points[ml2.from.index()].lerp(p.points[ml2.to.index()], 0.5);
    let err = terms.system(&reactions, Pounds(0.0)).unwrap_err();
    assert!(
        matches!(
            err,
            StaticsError::LigamentLeverArm {
                level: Level::L2L3,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("midline/ML2"), "{err}");
}

#[test]
fn p4_or_p5_not_positive_is_an_error() {
    for (p, name) in [
        ([0.1, 0.1, 0.1, 0.0, 1.0], "P4"),
        ([0.1, 0.1, 0.1, 1.0, -1.0], "P5"),
    ] {
        let err = Weights::new(p).unwrap_err();
        assert!(
            matches!(err, StaticsError::Weight { name: n, .. } if n == name),
            "{err}"
        );
        assert!(err.to_string().contains("positive definite"));
    }
    assert!(Weights::new([f64::NAN, 0.1, 0.1, 1.0, 1.0]).is_err());
    assert!(Weights::new([-0.1, 0.1, 0.1, 1.0, 1.0]).is_err());
}

#[test]
fn non_finite_inputs_are_errors() {
    let s = reference();
    let mut p = erect();
    let terms = PostureTerms::new(&p.placed(&s)).unwrap();
    let r = p.reactions(&s);
    assert!(matches!(
        terms.system(&r, Pounds(f64::NAN)),
        Err(StaticsError::NonFinite { .. })
    ));
    assert!(matches!(
        terms.system(&r, Pounds(-1.0)),
        Err(StaticsError::NegativeLoad { .. })
    ));
    let bad = PerLevel::from_fn(|l| {
        if l == Level::L3L4 {
            Point2::new(f64::INFINITY, 0.0)
        } else {
            r[l]
        }
    });
    let err = terms.system(&bad, Pounds(1.0)).unwrap_err();
    assert!(err.to_string().contains("L3/L4"), "{err}");
    p.points[3].y = f64::NAN;
    let err = PostureTerms::new(&p.placed(&s)).unwrap_err();
    assert!(err.to_string().contains(&s.points()[3].name), "{err}");
}

#[test]
fn a_tension_limit_must_be_positive() {
    let s = reference();
    let p = erect();
    let system = PostureTerms::new(&p.placed(&s))
        .unwrap()
        .system(&p.reactions(&s), Pounds(0.0))
        .unwrap();
    assert_eq!(system.constraints(None).unwrap().len(), 12);
    assert_eq!(system.constraints(Some(Pounds(130.0))).unwrap().len(), 17);
    assert!(matches!(
        system.constraints(Some(Pounds(0.0))),
        Err(StaticsError::TensionLimit { .. })
    ));
}
