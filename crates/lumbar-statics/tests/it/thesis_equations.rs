//! The thesis's equations read off the assembled system: the net ligament tension of
//! B.66-B.70, the constraints 7.3-7.5, the muscle-stress weights of C.33 (P4 for groups 1-6,
//! P5 for group 7), and the checks on the geometry handed in.

use lumbar_anatomy::{Level, MuscleGroup, PerGroup, PerLevel};
use lumbar_geom::{Point2, Pounds, Vec2};
use lumbar_statics::{ConstraintKind, PostureTerms, StaticsError, SystemMatrices, Weights};
use proptest::prelude::*;

use crate::{RandomPosture, activities, close, random_posture, reference};

fn erect() -> RandomPosture {
    let s = reference();
    RandomPosture {
        points: s.points().iter().map(|p| p.upright).collect(),
        inclination_deg: [10.0, 5.0, 0.0, -10.0, -25.0],
        shoulder: Point2::new(-2.0, 19.0),
        reaction_offset_in: [(0.0, 0.0); 5],
    }
}

fn erect_system(load_lb: f64) -> SystemMatrices {
    let s = reference();
    let p = erect();
    PostureTerms::new(&p.placed(&s))
        .unwrap()
        .system(&p.reactions(&s), Pounds(load_lb))
        .unwrap()
}

const K: PerGroup<f64> = PerGroup([12.0, 3.0, 7.5, 1.0, 20.0, 4.0, 9.0]);

/// B.67-B.70, as printed: the net tension is strand i's at levels 1-3, and the sum of strands
/// 3 to i at levels 4 and 5 (the reference subject's midline ligament: ML3, ML4 and ML5 run to
/// the sacrum).
#[test]
fn net_tension_is_the_sum_of_the_strands_b66_to_b70() {
    let system = erect_system(60.0);
    let (t, m) = (&system.tension, &system.strand_tension);
    for (l, strands) in [
        (Level::L1L2, &[Level::L1L2][..]),
        (Level::L2L3, &[Level::L2L3]),
        (Level::L3L4, &[Level::L3L4]),
        (Level::L4L5, &[Level::L3L4, Level::L4L5]),
        (Level::L5S1, &[Level::L3L4, Level::L4L5, Level::L5S1]),
    ] {
        let offset: f64 = strands.iter().map(|&n| m.offset[n]).sum();
        close(t.offset[l], offset, offset, 1e-12, "HMTNK");
        for g in MuscleGroup::ALL {
            let slope: f64 = strands.iter().map(|&n| m.slope[n][g]).sum();
            close(t.slope[l][g], slope, slope, 1e-12, "HMTN");
        }
    }
    // The same at one activity vector, from the evaluated strand tensions.
    let e = system.evaluate(&K);
    let ts = e.ligament_strand_tension_lb;
    let by_hand = PerLevel([
        ts[Level::L1L2],
        ts[Level::L2L3],
        ts[Level::L3L4],
        ts[Level::L3L4] + ts[Level::L4L5],
        ts[Level::L3L4] + ts[Level::L4L5] + ts[Level::L5S1],
    ]);
    for l in Level::ALL {
        let want = by_hand[l];
        close(e.net_ligament_tension_lb[l], want, want, 1e-12, "T_N");
    }
    // The strands are not all slack, so a wrong sign in the sum would show.
    assert!(ts.values().iter().all(|t| t.abs() > 1.0), "{ts:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// 7.4 is `T_N >= 0` and 7.5 is `T_N <= T_LIM`: each row's slack `row . K - lower` is the
    /// evaluated net tension, or the limit minus it.
    #[test]
    fn constraint_rows_read_as_7_3_to_7_5(p in random_posture(), k in activities(), t_lim in 1.0..500.0f64) {
        let s = reference();
        let Ok(system) = PostureTerms::new(&p.placed(&s)).unwrap().system(&p.reactions(&s), Pounds(80.0)) else { return Ok(()); };
        let rows = system.constraints(Some(Pounds(t_lim))).unwrap();
        prop_assert_eq!(rows.len(), 17);
        let tn = system.evaluate(&k).net_ligament_tension_lb;
        let slack = |i: usize| -> f64 {
            (0..7).map(|j| rows[i].row[j] * k.0[j]).sum::<f64>() - rows[i].lower
        };
        for (i, g) in MuscleGroup::ALL.into_iter().enumerate() {
            prop_assert_eq!(rows[i].kind, ConstraintKind::ActivityNonNegative { group: g });
            prop_assert_eq!(slack(i), k[g]);
        }
        for (i, l) in Level::ALL.into_iter().enumerate() {
            let scale = tn[l].abs() + t_lim;
            prop_assert_eq!(rows[7 + i].kind, ConstraintKind::TensionNonNegative { level: l });
            close(slack(7 + i), tn[l], scale, 1e-9, "7.4: T_N");
            prop_assert_eq!(rows[12 + i].kind, ConstraintKind::TensionLimit { level: l });
            close(slack(12 + i), t_lim - tn[l], scale, 1e-9, "7.5: T_LIM - T_N");
        }
        // Without a limit only 7.3 and 7.4.
        let rows = system.constraints(None).unwrap();
        prop_assert_eq!(rows.len(), 12);
        let limits = rows.iter().filter(|r| matches!(r.kind, ConstraintKind::TensionLimit { .. })).count();
        prop_assert_eq!(limits, 0);
    }
}

#[test]
fn a_tension_limit_must_be_finite_and_positive() {
    let system = erect_system(0.0);
    for bad in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                system.constraints(Some(Pounds(bad))),
                Err(StaticsError::TensionLimit { .. })
            ),
            "T_LIM = {bad}"
        );
    }
    assert!(system.constraints(Some(Pounds(1e-3))).is_ok());
}

/// C.33: `Σ_{i=1}^{6} (P4 K_i)² + (P5 K_7)²`, with P4 != P5 so that swapping them shows.
#[test]
fn p4_weights_groups_1_to_6_and_p5_group_7() {
    let w = Weights::new([0.0, 0.0, 0.0, 0.5, 3.0]).unwrap();
    for g in MuscleGroup::ALL {
        let want = if g.thesis_number() == 7 { 3.0 } else { 0.5 };
        assert_eq!(w.activity_weight(g), want, "{g}");
    }
    let system = erect_system(40.0);
    let o = system.objective(&w);
    // With P1 = P2 = P3 = 0 the objective is the muscle stress alone.
    let one = |g: MuscleGroup, v: f64| PerGroup::from_fn(|h| if h == g { v } else { 0.0 });
    let k7 = one(MuscleGroup::Obliques, 2.0);
    assert_eq!(o.value(&k7), 36.0); // (3 * 2)^2
    assert_eq!(system.objective_terms(&w, &k7), 36.0);
    let k1 = one(MuscleGroup::ErectorSpinae, 2.0);
    assert_eq!(o.value(&k1), 1.0); // (0.5 * 2)^2
    assert_eq!(system.objective_terms(&w, &k1), 1.0);
    // All seven: 0.25 * (sum of the squares of K_1..K_6) + 9 * K_7^2.
    let want = 0.25 * (144.0 + 9.0 + 56.25 + 1.0 + 400.0 + 16.0) + 9.0 * 81.0;
    close(o.value(&K), want, want, 1e-12, "O(K)");
    close(system.objective_terms(&w, &K), want, want, 1e-12, "eq. 7.1");
    assert_eq!(o.constant, 0.0);
    assert_eq!(o.linear, [0.0; 7]);
    let mut g = [[0.0; 7]; 7];
    for i in 0..6 {
        g[i][i] = 0.5;
    }
    g[6][6] = 18.0;
    assert_eq!(o.hessian, g);
}

/// Each of P1, P2 and P3 weights its own quantity (eq. 7.1): shear, compression, net tension.
#[test]
fn p1_p2_p3_weight_shear_compression_and_tension() {
    let system = erect_system(40.0);
    let e = system.evaluate(&K);
    let sum_sq = |v: &PerLevel<f64>| v.values().iter().map(|x| x * x).sum::<f64>();
    let muscle = 0.25 * K.values().iter().map(|k| k * k).sum::<f64>();
    for (p, q) in [
        ([0.3, 0.0, 0.0, 0.5, 0.5], sum_sq(&e.shear_lb)),
        ([0.0, 0.3, 0.0, 0.5, 0.5], sum_sq(&e.compression_lb)),
        (
            [0.0, 0.0, 0.3, 0.5, 0.5],
            sum_sq(&e.net_ligament_tension_lb),
        ),
    ] {
        let w = Weights::new(p).unwrap();
        let want = 0.09 * q + muscle;
        close(system.objective(&w).value(&K), want, want, 1e-9, "O(K)");
        close(system.objective_terms(&w, &K), want, want, 1e-9, "eq. 7.1");
    }
}

#[test]
fn weights_keep_their_order_and_accept_zero_p1_to_p3() {
    let w = Weights::new([0.0, 0.2, 0.3, 0.4, 0.5]).unwrap();
    assert_eq!(w.as_array(), [0.0, 0.2, 0.3, 0.4, 0.5]);
    assert_eq!((w.p1, w.p2, w.p3, w.p4, w.p5), (0.0, 0.2, 0.3, 0.4, 0.5));
    assert!(Weights::new([0.1, 0.0, 0.0, 1.0, 1.0]).is_ok());
    for (p, name) in [
        ([0.1, -1e-9, 0.1, 1.0, 1.0], "P2"),
        ([0.1, 0.1, -2.0, 1.0, 1.0], "P3"),
        ([0.1, 0.1, 0.1, f64::INFINITY, 1.0], "P4"),
        ([0.1, 0.1, 0.1, 1.0, 0.0], "P5"),
    ] {
        assert!(
            matches!(Weights::new(p), Err(StaticsError::Weight { name: n, .. }) if n == name),
            "{p:?}"
        );
    }
}

/// A shear or compression direction handed in must be a finite unit vector.
#[test]
fn direction_vectors_must_be_units() {
    let s = reference();
    let p = erect();
    let good = p.placed(&s);
    assert!(PostureTerms::new(&good).is_ok());
    for (field, bad) in [
        ("shear_unit", Vec2::new(2.0, 0.0)),
        ("shear_unit", Vec2::new(0.6, 0.6)),
        ("shear_unit", Vec2::new(f64::NAN, 1.0)),
        ("compression_unit", Vec2::new(0.0, -0.5)),
        ("compression_unit", Vec2::new(1.0, f64::INFINITY)),
    ] {
        let mut placed = p.placed(&s);
        if field == "shear_unit" {
            placed.shear_unit[Level::L4L5] = bad;
        } else {
            placed.compression_unit[Level::L4L5] = bad;
        }
        let err = PostureTerms::new(&placed).unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, StaticsError::NonFinite { .. })
                && msg.contains(field)
                && msg.contains("L4/L5"),
            "{field} = {bad:?}: {msg}"
        );
    }
}

#[test]
fn the_geometry_must_place_every_point_and_a_finite_shoulder() {
    let s = reference();
    let mut p = erect();
    p.points.pop();
    assert!(matches!(
        PostureTerms::new(&p.placed(&s)),
        Err(StaticsError::PointCount { expected, found }) if found + 1 == expected
    ));
    let mut p = erect();
    p.shoulder = Point2::new(f64::NAN, 19.0);
    let err = PostureTerms::new(&p.placed(&s)).unwrap_err();
    assert!(err.to_string().contains("shoulder.x_in"), "{err}");
    p.shoulder = Point2::new(0.0, f64::NEG_INFINITY);
    let err = PostureTerms::new(&p.placed(&s)).unwrap_err();
    assert!(err.to_string().contains("shoulder.y_in"), "{err}");
}

/// The smallest lever arm accepted is `MIN_LIGAMENT_LEVER_ARM_IN` itself: strand ML1 made
/// vertical, and L1/L2's center of reaction exactly 0.001 in beside it (every number exact in
/// binary), is accepted; a little closer is refused.
#[test]
fn a_ligament_lever_arm_of_exactly_the_minimum_is_accepted() {
    let s = reference();
    let mut p = erect();
    let ml1 = &s.ligament().strands[0];
    let (upper, lower) = (ml1.from.index(), ml1.to.index());
    assert_eq!(s.point(ml1.from).body, lumbar_anatomy::Body::L1);
    p.points[upper] = Point2::new(0.0, 10.0);
    p.points[lower] = Point2::new(0.0, 8.0);
    let terms = PostureTerms::new(&p.placed(&s)).unwrap();
    let mut reactions = p.reactions(&s);
    reactions[Level::L1L2] = Point2::new(lumbar_statics::MIN_LIGAMENT_LEVER_ARM_IN, 9.0);
    let system = terms.system(&reactions, Pounds(10.0)).unwrap();
    assert_eq!(
        system.ligament_lever_arm[Level::L1L2][0],
        lumbar_statics::MIN_LIGAMENT_LEVER_ARM_IN
    );
    reactions[Level::L1L2] = Point2::new(0.000_999, 9.0);
    assert!(matches!(
        terms.system(&reactions, Pounds(10.0)),
        Err(StaticsError::LigamentLeverArm {
            level: Level::L1L2,
            ..
        })
    ));
}
