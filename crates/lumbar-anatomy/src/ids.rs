//! Typed indices: the thesis's small fixed sets are enums, the subject's open sets are ids.

use std::fmt;
use std::ops::{Index, IndexMut};

use serde::{Deserialize, Serialize};

/// A lumbar intervertebral level (IV joint), named after the joint: `L1L2` is the L1/L2 joint
/// and `L5S1` the lumbosacral joint (the vertebrae are [`Body`]'s `L1` to `L5`). The thesis
/// numbers the levels 1 to 5 from the top (appendix A, B).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Level {
    /// L1/L2, thesis level 1.
    #[serde(rename = "L1/L2")]
    L1L2,
    /// L2/L3, thesis level 2.
    #[serde(rename = "L2/L3")]
    L2L3,
    /// L3/L4, thesis level 3.
    #[serde(rename = "L3/L4")]
    L3L4,
    /// L4/L5, thesis level 4.
    #[serde(rename = "L4/L5")]
    L4L5,
    /// L5/S1, thesis level 5.
    #[serde(rename = "L5/S1")]
    L5S1,
}

impl Level {
    /// The five levels, L1/L2 first (the thesis's order and the order of every per-level array
    /// in lumbar's output).
    pub const ALL: [Level; 5] = [
        Level::L1L2,
        Level::L2L3,
        Level::L3L4,
        Level::L4L5,
        Level::L5S1,
    ];

    /// The 1-based number used in the thesis's equations (L1/L2 is 1).
    pub fn thesis_number(self) -> u8 {
        self as u8 + 1
    }

    /// Position in [`Level::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The joint's name, `"L1/L2"` to `"L5/S1"`.
    pub fn name(self) -> &'static str {
        ["L1/L2", "L2/L3", "L3/L4", "L4/L5", "L5/S1"][self.index()]
    }

    /// The level from its name (`"L1/L2"` ...), as written in files.
    pub fn from_name(name: &str) -> Option<Level> {
        Level::ALL.into_iter().find(|l| l.name() == name)
    }

    /// The body directly above this joint (the vertebra whose inferior endplate it is).
    pub fn body_above(self) -> Body {
        Body::ALL[self.index() + 1]
    }

    /// The body directly below this joint (the next vertebra, or the pelvis/sacrum at L5/S1).
    pub fn body_below(self) -> Body {
        Body::ALL[self.index() + 2]
    }

    /// The level below this one, if any.
    pub fn below(self) -> Option<Level> {
        Level::ALL.get(self.index() + 1).copied()
    }

    /// The level above this one, if any.
    pub fn above(self) -> Option<Level> {
        self.index().checked_sub(1).map(|i| Level::ALL[i])
    }
}

impl fmt::Display for Level {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One value per level, indexed by [`Level`], never by a bare integer. L1/L2 first.
#[derive(Copy, Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct PerLevel<T>(pub [T; 5]);

impl<T> PerLevel<T> {
    /// A value per level from a function of the level.
    pub fn from_fn(mut f: impl FnMut(Level) -> T) -> Self {
        PerLevel(std::array::from_fn(|i| f(Level::ALL[i])))
    }

    /// `(level, value)` pairs, L1/L2 first.
    pub fn iter(&self) -> impl Iterator<Item = (Level, &T)> {
        Level::ALL.into_iter().zip(self.0.iter())
    }

    /// The values, L1/L2 first.
    pub fn values(&self) -> &[T; 5] {
        &self.0
    }

    /// A new per-level value from this one.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> PerLevel<U> {
        PerLevel::from_fn(|l| f(&self[l]))
    }
}

impl<T> Index<Level> for PerLevel<T> {
    type Output = T;
    fn index(&self, l: Level) -> &T {
        &self.0[l.index()]
    }
}

impl<T> IndexMut<Level> for PerLevel<T> {
    fn index_mut(&mut self, l: Level) -> &mut T {
        &mut self.0[l.index()]
    }
}

/// The seven muscle groups of Table 5.1. A group's muscles share one activity.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MuscleGroup {
    /// Group 1: medialis spinalis, iliocostalis lumborum, sacrospinalis.
    ErectorSpinae,
    /// Group 2: multifidus.
    Multifidus,
    /// Group 3: latissimus dorsi.
    LatissimusDorsi,
    /// Group 4: quadratus lumborum.
    QuadratusLumborum,
    /// Group 5: psoas.
    Psoas,
    /// Group 6: rectus abdominis.
    RectusAbdominis,
    /// Group 7: external obliques (posterior part), internal obliques and transversus
    /// abdominis (the last two acting through the lumbodorsal fascia).
    Obliques,
}

impl MuscleGroup {
    /// The seven groups in Table 5.1 order (the order of every per-group array in output).
    pub const ALL: [MuscleGroup; 7] = [
        MuscleGroup::ErectorSpinae,
        MuscleGroup::Multifidus,
        MuscleGroup::LatissimusDorsi,
        MuscleGroup::QuadratusLumborum,
        MuscleGroup::Psoas,
        MuscleGroup::RectusAbdominis,
        MuscleGroup::Obliques,
    ];

    /// The 1-based group number of Table 5.1.
    pub fn thesis_number(self) -> u8 {
        self as u8 + 1
    }

    /// Position in [`MuscleGroup::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in files (`"erector_spinae"` ...).
    pub fn name(self) -> &'static str {
        [
            "erector_spinae",
            "multifidus",
            "latissimus_dorsi",
            "quadratus_lumborum",
            "psoas",
            "rectus_abdominis",
            "obliques",
        ][self.index()]
    }
}

impl fmt::Display for MuscleGroup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One value per muscle group, indexed by [`MuscleGroup`]. Table 5.1 order.
#[derive(Copy, Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct PerGroup<T>(pub [T; 7]);

impl<T> PerGroup<T> {
    /// A value per group from a function of the group.
    pub fn from_fn(mut f: impl FnMut(MuscleGroup) -> T) -> Self {
        PerGroup(std::array::from_fn(|i| f(MuscleGroup::ALL[i])))
    }

    /// `(group, value)` pairs in Table 5.1 order.
    pub fn iter(&self) -> impl Iterator<Item = (MuscleGroup, &T)> {
        MuscleGroup::ALL.into_iter().zip(self.0.iter())
    }

    /// The values in Table 5.1 order.
    pub fn values(&self) -> &[T; 7] {
        &self.0
    }
}

impl<T> Index<MuscleGroup> for PerGroup<T> {
    type Output = T;
    fn index(&self, g: MuscleGroup) -> &T {
        &self.0[g.index()]
    }
}

impl<T> IndexMut<MuscleGroup> for PerGroup<T> {
    fn index_mut(&mut self, g: MuscleGroup) -> &mut T {
        &mut self.0[g.index()]
    }
}

/// The rigid bodies of the model, top to bottom (chapter 5: thoracic, vertebral and
/// pelvic-sacral attachment regions).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Body {
    /// The thorax, with the ribs and the thoracic vertebrae (T11, T12).
    #[serde(rename = "thorax")]
    Thorax,
    /// The first lumbar vertebra.
    L1,
    /// The second lumbar vertebra.
    L2,
    /// The third lumbar vertebra.
    L3,
    /// The fourth lumbar vertebra.
    L4,
    /// The fifth lumbar vertebra.
    L5,
    /// The pelvis and sacrum, one rigid body.
    #[serde(rename = "pelvis")]
    Pelvis,
}

impl Body {
    /// The bodies, top to bottom.
    pub const ALL: [Body; 7] = [
        Body::Thorax,
        Body::L1,
        Body::L2,
        Body::L3,
        Body::L4,
        Body::L5,
        Body::Pelvis,
    ];

    /// Position in [`Body::ALL`], 0 for the thorax.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in files.
    pub fn name(self) -> &'static str {
        ["thorax", "L1", "L2", "L3", "L4", "L5", "pelvis"][self.index()]
    }

    /// The body from its name in a file.
    pub fn from_name(name: &str) -> Option<Body> {
        Body::ALL.into_iter().find(|b| b.name() == name)
    }

    /// Whether this body lies above the joint `level` (moves with the spine above it).
    pub fn is_above(self, level: Level) -> bool {
        self.index() <= level.index() + 1
    }

    /// The lumbar vertebra this body is, if it is one.
    pub fn vertebra_level(self) -> Option<Level> {
        // L_k sits directly above joint k.
        (1..=5)
            .contains(&self.index())
            .then(|| Level::ALL[self.index() - 1])
    }
}

impl fmt::Display for Body {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether a line between two bodies crosses the joint `level`: one end above it, one below.
pub fn crosses(a: Body, b: Body, level: Level) -> bool {
    a.is_above(level) != b.is_above(level)
}

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub(crate) u16);

        impl $name {
            /// Position of the item in the subject's list.
            pub fn index(self) -> usize {
                usize::from(self.0)
            }
        }
    };
}

id_type!(
    /// An attachment point of a subject.
    PointId
);
id_type!(
    /// A muscle of a subject.
    MuscleId
);
id_type!(
    /// A muscle strand of a subject (the fascia's strands included).
    StrandId
);

/// A set of levels, in level order.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub struct LevelSet(u8);

impl LevelSet {
    /// The empty set.
    pub const EMPTY: LevelSet = LevelSet(0);

    /// Whether `level` is in the set.
    pub fn contains(self, level: Level) -> bool {
        self.0 & (1 << level.index()) != 0
    }

    /// The set with `level` added.
    pub fn with(self, level: Level) -> LevelSet {
        LevelSet(self.0 | (1 << level.index()))
    }

    /// The levels in the set, L1/L2 first.
    pub fn iter(self) -> impl Iterator<Item = Level> {
        Level::ALL.into_iter().filter(move |&l| self.contains(l))
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The number of levels in the set.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }
}

impl FromIterator<Level> for LevelSet {
    fn from_iter<I: IntoIterator<Item = Level>>(iter: I) -> Self {
        iter.into_iter().fold(LevelSet::EMPTY, LevelSet::with)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_numbering_is_one_based_and_top_down() {
        assert_eq!(Level::L1L2.thesis_number(), 1);
        assert_eq!(Level::L5S1.thesis_number(), 5);
        assert_eq!(MuscleGroup::ErectorSpinae.thesis_number(), 1);
        assert_eq!(MuscleGroup::Obliques.thesis_number(), 7);
        assert_eq!(Level::L5S1.body_below(), Body::Pelvis);
        assert_eq!(Level::L1L2.body_above(), Body::L1);
    }

    #[test]
    fn crossing_follows_the_bodies() {
        // Psoas from L3 to the pelvis crosses L3/L4, L4/L5, L5/S1 (eq. B.9).
        let levels: Vec<Level> = Level::ALL
            .into_iter()
            .filter(|&l| crosses(Body::L3, Body::Pelvis, l))
            .collect();
        assert_eq!(levels, vec![Level::L3L4, Level::L4L5, Level::L5S1]);
        // Medialis spinalis from the thorax to L4 crosses L1/L2 .. L3/L4 (eq. B.15).
        assert!(crosses(Body::Thorax, Body::L4, Level::L3L4));
        assert!(!crosses(Body::Thorax, Body::L4, Level::L4L5));
        // Thorax to L1 crosses no modelled joint.
        assert!(
            Level::ALL
                .iter()
                .all(|&l| !crosses(Body::Thorax, Body::L1, l))
        );
    }

    #[test]
    fn names_round_trip() {
        for l in Level::ALL {
            assert_eq!(Level::from_name(l.name()), Some(l));
        }
        for b in Body::ALL {
            assert_eq!(Body::from_name(b.name()), Some(b));
        }
    }
}
