//! An independent oracle: for a given K, the forces are summed strand by strand, the ligament
//! tensions are solved level by level from the moment balance, and the net force is projected
//! directly — no matrices, no moments about the origin. It must agree with the matrix form.

use lumbar_anatomy::{Level, MuscleGroup, PerGroup, PerLevel, Subject};
use lumbar_geom::{Point2, Pounds, Vec2};
use lumbar_statics::PostureTerms;
use proptest::prelude::*;

use crate::{RandomPosture, activities, close, random_posture, reference};

struct Direct {
    shear: [f64; 5],
    compression: [f64; 5],
    strand_tension: [f64; 5],
    muscle_moment: [f64; 5],
}

/// The end of a line on the body above `level`, and the other end.
fn upper_lower(
    subject: &Subject,
    pts: &[Point2],
    a: lumbar_anatomy::PointId,
    b: lumbar_anatomy::PointId,
    level: Level,
) -> (Point2, Point2) {
    if subject.point(a).body.is_above(level) {
        (pts[a.index()], pts[b.index()])
    } else {
        (pts[b.index()], pts[a.index()])
    }
}

fn direct(
    subject: &Subject,
    p: &RandomPosture,
    reactions: &PerLevel<Point2>,
    load_lb: f64,
    k: &PerGroup<f64>,
) -> Direct {
    let pts = &p.points;
    let placed = p.placed(subject);
    let mut out = Direct {
        shear: [0.0; 5],
        compression: [0.0; 5],
        strand_tension: [0.0; 5],
        muscle_moment: [0.0; 5],
    };
    for level in Level::ALL {
        let r = reactions[level];
        let mut force = Vec2::ZERO;
        let mut moment = 0.0;
        // Body weight above the level, and the load at the shoulder.
        for m in subject.masses_above(level) {
            let w = Vec2::new(0.0, -m.weight.0);
            force += w;
            moment += (pts[m.center_of_mass.index()] - r).cross(w);
        }
        let hand = Vec2::new(0.0, -load_lb);
        force += hand;
        moment += (p.shoulder - r).cross(hand);
        // Muscles, strand by strand.
        let mut muscle = 0.0;
        for st in subject
            .strands()
            .iter()
            .filter(|s| s.levels.contains(level))
        {
            let g = subject.muscle(st.muscle).group;
            let (up, low) = upper_lower(subject, pts, st.from, st.to, level);
            let dir = (low - up).normalized().unwrap().rotated(st.line_rotation);
            let f = dir * (st.area.0 * k[g]);
            force += f;
            muscle += (up - r).cross(f);
        }
        moment += muscle;
        out.muscle_moment[level.index()] = muscle;
        // Ligament: strands above this one are known; this level's strand balances the rest.
        let lig = &subject.ligament().strands;
        let mut own = (0.0, Vec2::ZERO);
        for (j, st) in lig.iter().enumerate() {
            if !st.levels.contains(level) {
                continue;
            }
            let (up, low) = upper_lower(subject, pts, st.from, st.to, Level::ALL[j]);
            let u = (low - up).normalized().unwrap();
            let arm = (up - r).cross(u);
            if j < level.index() {
                let t = out.strand_tension[j];
                moment += t * arm;
                force += u * t;
            } else {
                own = (arm, u);
            }
        }
        let t = -moment / own.0;
        out.strand_tension[level.index()] = t;
        force += own.1 * t;
        out.shear[level.index()] = force.dot(placed.shear_unit[level]);
        out.compression[level.index()] = force.dot(placed.compression_unit[level]);
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn matrices_agree_with_strand_by_strand_sums(p in random_posture(), k in activities(), load_lb in 0.0..400.0f64) {
        let subject = reference();
        let reactions = p.reactions(&subject);
        let placed = p.placed(&subject);
        let terms = PostureTerms::new(&placed).unwrap();
        let Ok(system) = terms.system(&reactions, Pounds(load_lb)) else {
            // A random posture may put a center of reaction on a ligament line.
            return Ok(());
        };
        let e = system.evaluate(&k);
        let d = direct(&subject, &p, &reactions, load_lb, &k);
        for l in Level::ALL {
            let i = l.index();
            let scale = d.compression[i].abs() + d.shear[i].abs() + d.strand_tension[i].abs();
            close(e.shear_lb[l], d.shear[i], scale, 1e-9, "shear");
            close(e.compression_lb[l], d.compression[i], scale, 1e-9, "compression");
            close(e.ligament_strand_tension_lb[l], d.strand_tension[i], scale, 1e-9, "strand tension");
            close(e.muscle_moment_inlb[l], d.muscle_moment[i], d.muscle_moment[i], 1e-9, "muscle moment");
        }
    }
}

/// A hand-checked case: in the erect stance of the reference subject with all muscles off,
/// compression at L5/S1 along a vertical compression direction is the weight above it plus the
/// load, minus nothing else but the ligament's pull (computed independently here).
#[test]
fn erect_no_muscles_compression_is_weight_plus_ligament_pull() {
    let subject = reference();
    let points: Vec<Point2> = subject.points().iter().map(|p| p.upright).collect();
    let flat = PerLevel([Vec2::new(-1.0, 0.0); 5]);
    let placed = lumbar_statics::PlacedSpine {
        subject: &subject,
        points: &points,
        shear_unit: flat,
        compression_unit: flat.map(|s| s.perp()),
        shoulder: Point2::new(0.0, 19.4),
    };
    let reactions = subject.centers_of_rotation();
    let system = PostureTerms::new(&placed)
        .unwrap()
        .system(&reactions, Pounds(50.0))
        .unwrap();
    let e = system.evaluate(&PerGroup([0.0; 7]));
    let weight: f64 = subject.masses().iter().map(|m| m.weight.0).sum();
    // With no muscle the ligament alone balances the external moment at every level.
    for l in Level::ALL {
        close(
            e.ligament_moment_inlb[l],
            -e.external_moment_inlb[l],
            e.external_moment_inlb[l],
            1e-12,
            "ligament balances",
        );
    }
    // Compression (0, -1) direction: weight + load + vertical part of the ligament pulls.
    let lig_vertical: f64 = (0..5)
        .filter(|&j| subject.ligament().strands[j].levels.contains(Level::L5S1))
        .map(|j| {
            let st = &subject.ligament().strands[j];
            let (a, b) = (points[st.from.index()], points[st.to.index()]);
            let (up, low) = if subject.point(st.from).body.is_above(Level::L5S1) {
                (a, b)
            } else {
                (b, a)
            };
            -(low - up).normalized().unwrap().y * e.ligament_strand_tension_lb[Level::ALL[j]]
        })
        .sum();
    close(
        e.compression_lb[Level::L5S1],
        weight + 50.0 + lig_vertical,
        weight,
        1e-12,
        "L5/S1 compression",
    );
    assert_eq!(MuscleGroup::ALL.len(), 7);
}
