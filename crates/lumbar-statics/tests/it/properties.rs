//! Property tests: equilibrium, affinity in K, the standard form of the objective, a positive
//! definite G, and linearity in the hand load.

use lumbar_anatomy::{Level, MuscleGroup, PerGroup};
use lumbar_geom::Pounds;
use lumbar_statics::{PostureTerms, Weights};
use proptest::prelude::*;

use crate::{activities, close, random_posture, reference};

fn weights() -> impl Strategy<Value = Weights> {
    (
        0.0..0.5f64,
        0.0..0.5f64,
        0.0..0.5f64,
        0.05..2.0f64,
        0.05..2.0f64,
    )
        .prop_map(|(a, b, c, d, e)| Weights::new([a, b, c, d, e]).unwrap())
}

/// Cholesky without pivoting; `None` if a pivot is not positive.
fn cholesky_min_pivot(g: &[[f64; 7]; 7]) -> Option<f64> {
    let mut l = [[0.0; 7]; 7];
    let mut min = f64::INFINITY;
    for j in 0..7 {
        let mut d = g[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d <= 0.0 {
            return None;
        }
        min = min.min(d);
        l[j][j] = d.sqrt();
        for i in j + 1..7 {
            let mut s = g[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s / l[j][j];
        }
    }
    Some(min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn moment_equilibrium_at_every_level(p in random_posture(), k in activities(), load in 0.0..400.0f64) {
        let s = reference();
        let Ok(system) = PostureTerms::new(&p.placed(&s)).unwrap().system(&p.reactions(&s), Pounds(load)) else { return Ok(()); };
        let e = system.evaluate(&k);
        for l in Level::ALL {
            let (em, rm, lm) = (e.external_moment_inlb[l], e.muscle_moment_inlb[l], e.ligament_moment_inlb[l]);
            let scale = em.abs() + rm.abs() + lm.abs();
            close(em + rm + lm, 0.0, scale, 1e-9, "EM + RM + LM (B.36)");
        }
    }

    #[test]
    fn outputs_are_affine_in_k(p in random_posture(), k1 in activities(), k2 in activities(), a in -1.0..2.0f64) {
        let s = reference();
        let Ok(system) = PostureTerms::new(&p.placed(&s)).unwrap().system(&p.reactions(&s), Pounds(100.0)) else { return Ok(()); };
        let mix = PerGroup::from_fn(|g| a * k1[g] + (1.0 - a) * k2[g]);
        let (e1, e2, em) = (system.evaluate(&k1), system.evaluate(&k2), system.evaluate(&mix));
        for l in Level::ALL {
            for (name, f) in [
                ("shear", (|e: &lumbar_statics::Evaluation, l| e.shear_lb[l]) as fn(&lumbar_statics::Evaluation, Level) -> f64),
                ("compression", |e, l| e.compression_lb[l]),
                ("tension", |e, l| e.net_ligament_tension_lb[l]),
                ("strand", |e, l| e.ligament_strand_tension_lb[l]),
                ("muscle moment", |e, l| e.muscle_moment_inlb[l]),
            ] {
                let want = a * f(&e1, l) + (1.0 - a) * f(&e2, l);
                close(f(&em, l), want, f(&e1, l).abs() + f(&e2, l).abs(), 1e-9, name);
            }
        }
    }

    #[test]
    fn standard_form_equals_eq_7_1(p in random_posture(), k in activities(), w in weights(), load in 0.0..400.0f64) {
        let s = reference();
        let Ok(system) = PostureTerms::new(&p.placed(&s)).unwrap().system(&p.reactions(&s), Pounds(load)) else { return Ok(()); };
        let o = system.objective(&w);
        let direct = system.objective_terms(&w, &k);
        close(o.value(&k), direct, direct, 1e-9, "O(K)");
        // The constant is O(0).
        close(o.constant, system.objective_terms(&w, &PerGroup([0.0; 7])), o.constant, 1e-12, "A = O(0)");
    }

    #[test]
    fn hessian_is_symmetric_positive_definite(p in random_posture(), w in weights()) {
        let s = reference();
        let Ok(system) = PostureTerms::new(&p.placed(&s)).unwrap().system(&p.reactions(&s), Pounds(50.0)) else { return Ok(()); };
        let g = system.objective(&w).hessian;
        for i in 0..7 {
            for j in 0..7 {
                prop_assert_eq!(g[i][j], g[j][i]);
            }
        }
        // G = 2 (P4² or P5²) I + a positive semidefinite sum, so every pivot is at least the
        // smallest diagonal of the muscle-stress term, up to rounding.
        let floor = 2.0 * w.p4.min(w.p5).powi(2);
        let min_pivot = cholesky_min_pivot(&g);
        prop_assert!(min_pivot.is_some_and(|m| m >= floor * (1.0 - 1e-6)), "pivot {:?} < {}", min_pivot, floor);
    }

    #[test]
    fn loads_scale_linearly_with_the_hand_load(p in random_posture(), k in activities(), w1 in 0.0..400.0f64) {
        let s = reference();
        let terms = PostureTerms::new(&p.placed(&s)).unwrap();
        let r = p.reactions(&s);
        let (Ok(s0), Ok(s1), Ok(sw)) = (terms.system(&r, Pounds(0.0)), terms.system(&r, Pounds(1.0)), terms.system(&r, Pounds(w1))) else { return Ok(()); };
        let (e0, e1, ew) = (s0.evaluate(&k), s1.evaluate(&k), sw.evaluate(&k));
        for l in Level::ALL {
            let pred = |f: fn(&lumbar_statics::Evaluation, Level) -> f64| f(&e0, l) + w1 * (f(&e1, l) - f(&e0, l));
            let scale = ew.compression_lb[l].abs() + ew.shear_lb[l].abs() + ew.net_ligament_tension_lb[l].abs();
            close(ew.shear_lb[l], pred(|e, l| e.shear_lb[l]), scale, 1e-9, "shear");
            close(ew.compression_lb[l], pred(|e, l| e.compression_lb[l]), scale, 1e-9, "compression");
            close(ew.net_ligament_tension_lb[l], pred(|e, l| e.net_ligament_tension_lb[l]), scale, 1e-9, "tension");
        }
        // The group columns do not depend on the load at all.
        prop_assert_eq!(s0.shear.slope, sw.shear.slope);
        prop_assert_eq!(s0.muscle_moment, sw.muscle_moment);
        let _ = MuscleGroup::ALL;
    }
}
