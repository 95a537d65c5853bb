//! The typed indices: levels, groups, bodies, level sets and the per-level / per-group arrays,
//! checked against the thesis's numbering (Table 5.1, appendix B) by hand.

use lumbar_anatomy::{Body, Level, LevelSet, MuscleGroup, PerGroup, PerLevel, crosses};

#[test]
fn levels_by_hand() {
    let names = ["L1/L2", "L2/L3", "L3/L4", "L4/L5", "L5/S1"];
    for (i, l) in Level::ALL.into_iter().enumerate() {
        assert_eq!(l.index(), i);
        assert_eq!(usize::from(l.thesis_number()), i + 1);
        assert_eq!(l.name(), names[i]);
        assert_eq!(l.to_string(), names[i]);
        assert_eq!(Level::from_name(names[i]), Some(l));
    }
    assert_eq!(Level::from_name("L5/L6"), None);
    assert_eq!(Level::from_name(""), None);
    assert_eq!(Level::L1L2.above(), None);
    assert_eq!(Level::L2L3.above(), Some(Level::L1L2));
    assert_eq!(Level::L5S1.above(), Some(Level::L4L5));
    assert_eq!(Level::L1L2.below(), Some(Level::L2L3));
    assert_eq!(Level::L4L5.below(), Some(Level::L5S1));
    assert_eq!(Level::L5S1.below(), None);
    // Joint k lies between vertebra L_k and the body below it.
    let bodies = [
        (Body::L1, Body::L2),
        (Body::L2, Body::L3),
        (Body::L3, Body::L4),
        (Body::L4, Body::L5),
        (Body::L5, Body::Pelvis),
    ];
    for (l, (above, below)) in Level::ALL.into_iter().zip(bodies) {
        assert_eq!(l.body_above(), above, "{l}");
        assert_eq!(l.body_below(), below, "{l}");
    }
}

#[test]
fn muscle_groups_by_hand() {
    let names = [
        "erector_spinae",
        "multifidus",
        "latissimus_dorsi",
        "quadratus_lumborum",
        "psoas",
        "rectus_abdominis",
        "obliques",
    ];
    for (i, g) in MuscleGroup::ALL.into_iter().enumerate() {
        assert_eq!(g.index(), i);
        assert_eq!(usize::from(g.thesis_number()), i + 1);
        assert_eq!(g.name(), names[i]);
        assert_eq!(g.to_string(), names[i]);
    }
}

#[test]
fn bodies_by_hand() {
    let names = ["thorax", "L1", "L2", "L3", "L4", "L5", "pelvis"];
    for (i, b) in Body::ALL.into_iter().enumerate() {
        assert_eq!(b.index(), i);
        assert_eq!(b.name(), names[i]);
        assert_eq!(b.to_string(), names[i]);
        assert_eq!(Body::from_name(names[i]), Some(b));
    }
    assert_eq!(Body::from_name("T12"), None);
    assert_eq!(Body::Thorax.vertebra_level(), None);
    assert_eq!(Body::Pelvis.vertebra_level(), None);
    assert_eq!(Body::L1.vertebra_level(), Some(Level::L1L2));
    assert_eq!(Body::L3.vertebra_level(), Some(Level::L3L4));
    assert_eq!(Body::L5.vertebra_level(), Some(Level::L5S1));
    // Above L3/L4: the thorax, L1, L2 and L3; below it: L4, L5 and the pelvis.
    for b in Body::ALL {
        let above = matches!(b, Body::Thorax | Body::L1 | Body::L2 | Body::L3);
        assert_eq!(b.is_above(Level::L3L4), above, "{b}");
    }
    assert!(Body::Thorax.is_above(Level::L1L2) && Body::L1.is_above(Level::L1L2));
    assert!(!Body::L2.is_above(Level::L1L2));
    assert!(Body::L5.is_above(Level::L5S1) && !Body::Pelvis.is_above(Level::L5S1));
    assert!(crosses(Body::L2, Body::L1, Level::L1L2));
    assert!(!crosses(Body::L2, Body::L3, Level::L1L2));
    assert!(!crosses(Body::Pelvis, Body::Pelvis, Level::L5S1));
}

#[test]
fn level_sets_by_hand() {
    let empty = LevelSet::EMPTY;
    assert!(empty.is_empty());
    assert_eq!(empty.len(), 0);
    assert_eq!(empty.iter().count(), 0);
    assert_eq!(LevelSet::default(), empty);
    let set = empty.with(Level::L4L5).with(Level::L2L3).with(Level::L4L5);
    assert!(!set.is_empty());
    assert_eq!(set.len(), 2);
    assert_eq!(set.iter().collect::<Vec<_>>(), [Level::L2L3, Level::L4L5]);
    for l in Level::ALL {
        assert_eq!(set.contains(l), l == Level::L2L3 || l == Level::L4L5, "{l}");
    }
    let all: LevelSet = Level::ALL.into_iter().collect();
    assert_eq!(all.len(), 5);
    assert!(Level::ALL.into_iter().all(|l| all.contains(l)));
    let one: LevelSet = [Level::L5S1].into_iter().collect();
    assert_eq!(one.iter().collect::<Vec<_>>(), [Level::L5S1]);
    assert!(!one.contains(Level::L1L2));
}

#[test]
fn per_level_and_per_group_arrays_are_indexed_by_their_type() {
    let mut p = PerLevel::from_fn(|l| 10 * l.thesis_number());
    assert_eq!(p.values(), &[10, 20, 30, 40, 50]);
    assert_eq!(p[Level::L4L5], 40);
    p[Level::L2L3] = 7;
    assert_eq!(p.0, [10, 7, 30, 40, 50]);
    let pairs: Vec<(Level, u8)> = p.iter().map(|(l, &v)| (l, v)).collect();
    assert_eq!(pairs.len(), 5);
    assert_eq!(pairs[0], (Level::L1L2, 10));
    assert_eq!(pairs[4], (Level::L5S1, 50));
    assert_eq!(p.map(|v| v + 1).0, [11, 8, 31, 41, 51]);

    let mut g = PerGroup::from_fn(|g| g.thesis_number());
    assert_eq!(g.values(), &[1, 2, 3, 4, 5, 6, 7]);
    assert_eq!(g[MuscleGroup::Obliques], 7);
    g[MuscleGroup::Psoas] = 50;
    assert_eq!(g.0, [1, 2, 3, 4, 50, 6, 7]);
    let pairs: Vec<(MuscleGroup, u8)> = g.iter().map(|(k, &v)| (k, v)).collect();
    assert_eq!(pairs.len(), 7);
    assert_eq!(pairs[4], (MuscleGroup::Psoas, 50));
    assert_eq!(pairs[6], (MuscleGroup::Obliques, 7));
}
