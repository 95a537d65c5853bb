//! Population studies: one task (a load held at a flexion angle) over a sample of people, each
//! a subject scaled to their own stature, body mass and hip-to-acromion length, and what share
//! of the sample exceeds the accepted limits on the L5/S1 joint force.
//!
//! The people are the ANSUR II survey's (4,082 men, 1,986 women; Gordon et al. 2014, a U.S.
//! Government work; the columns used are `data/ansur2-trunk-columns.csv`), resampled with
//! replacement by a seed ([`sample`] of [`Sample::Ansur2`]), or a parametric sample ([`Sample::Parametric`]: stature and
//! body mass by sex, bivariate normal with the survey's means, SDs and correlation). A person
//! becomes a subject by [`subject_for`]: the reference scaled to the stature and mass
//! (`Subject::scaled`), the hip-shoulder length set in proportion to the person's acromion
//! height minus trochanterion height (the hip-to-acromion length), and for a woman the segment
//! masses corrected by de Leva's (1996) female-to-male mass fractions ([`FEMALE_MASS_RATIO`]).
//! Everything else stays the reference man's (docs/own-subject.md).
//!
//! [`run`] solves every person in parallel (rayon), in the sample's order, so the result does
//! not depend on the thread count or on how a caller splits the sample; [`summarise`] gives
//! percentiles and the shares over 3400 N, 6400 N and 1000 N of shear with Wilson 95%
//! confidence intervals.
//!
//! ```
//! use lumbar_studies::population::{Sample, Task, run, sample, summarise};
//! let base = lumbar_response::reference_subject();
//! let people = sample(&Sample::Ansur2 { sex: lumbar_studies::population::SexFilter::Male }, 20, 7)?;
//! let task = Task::table_8_1(15.0, 45.0);
//! let rows = run(&base, &people, &task);
//! let s = summarise(&rows);
//! assert_eq!(s.people, 20);
//! # Ok::<(), lumbar_studies::population::PopulationError>(())
//! ```

use lumbar_anatomy::scale::{AreaRule, Scaling};
use lumbar_anatomy::{Level, Subject};
use lumbar_geom::si::{Kilograms, Newtons};
use lumbar_geom::{Angle, Inches, Pounds};
use lumbar_response::equalise::{Equalisation, Reaction};
use lumbar_response::point::{LoadCase, PointResult, respond};
use lumbar_response::presets::weights_at;
use rayon::prelude::*;
use serde::Serialize;

use crate::lift::limits::LIMITS;
use crate::sweep::Alpha0;

pub mod max_load;

/// The ANSUR II columns lumbar uses (`tools/make_population_columns.py`).
pub const ANSUR2_CSV: &str = include_str!("../data/ansur2-trunk-columns.csv");

/// The largest sample.
pub const MAX_PEOPLE: usize = 10_000_000;

/// The columns that name a person in every population table (people.csv, and the Python
/// tables): the ANSUR II id, sex, stature, mass and hip-to-acromion height.
pub const PERSON_COLUMNS: [&str; 5] = [
    "source_id",
    "sex",
    "stature_mm",
    "mass_kg",
    "hip_acromion_mm",
];

/// The columns of a person's lift in a motion population, after [`PERSON_COLUMNS`]: the
/// outcome, the frame counts, each L5/S1 peak with its time, frame and flexion, and the QP
/// solves.
pub const LIFT_COLUMNS: [&str; 14] = [
    "status",
    "error",
    "frames",
    "frames_equalised",
    "frames_without_values",
    "peak_compression_L5S1_n",
    "peak_compression_time_s",
    "peak_compression_frame",
    "peak_compression_flexion_deg",
    "peak_shear_L5S1_n",
    "peak_shear_time_s",
    "peak_shear_frame",
    "peak_shear_flexion_deg",
    "qp_solves",
];

/// The caps of a motion file a population lifts ([`LiftTask::motion`]): the motion is held in
/// memory for every person, so it has a size cap where a single lift streams it
/// ([`crate::lift::MOTION`]).
pub const MOTION: lumbar_anatomy::input::Caps = lumbar_anatomy::input::Caps {
    kind: "motion file",
    bytes: Some(16 << 20),
    line: 64 << 10,
    expected: "a population's motion is held in memory: at most 16 MiB (about 200,000 frames); `lumbar lift` streams longer ones for one subject",
};

/// Bad input to a population study.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PopulationError {
    /// An argument is out of range.
    #[error("`{input}`: {problem}")]
    Input {
        /// Which input.
        input: &'static str,
        /// What is wrong, with the value.
        problem: String,
    },
}

fn bad(input: &'static str, problem: impl Into<String>) -> PopulationError {
    PopulationError::Input {
        input,
        problem: problem.into(),
    }
}

/// Sex, as the survey records it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sex {
    /// Male.
    Male,
    /// Female.
    Female,
}

impl Sex {
    /// `male` or `female`.
    pub fn name(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }
}

/// Which people a sample draws from.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum SexFilter {
    /// Men only.
    Male,
    /// Women only.
    Female,
    /// Everyone (ANSUR II: in the survey's proportions; parametric: half each).
    All,
}

impl SexFilter {
    /// `male`, `female` or `all`.
    pub fn parse(text: &str) -> Result<SexFilter, PopulationError> {
        match text {
            "male" => Ok(SexFilter::Male),
            "female" => Ok(SexFilter::Female),
            "all" => Ok(SexFilter::All),
            _ => Err(bad(
                "sex",
                format!("`{text}`: give \"male\", \"female\" or \"all\""),
            )),
        }
    }

    fn admits(self, s: Sex) -> bool {
        matches!(
            (self, s),
            (SexFilter::All, _) | (SexFilter::Male, Sex::Male) | (SexFilter::Female, Sex::Female)
        )
    }
}

/// One person of a sample.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Person {
    /// The survey's id (none for a parametric person).
    pub source_id: Option<u64>,
    /// Sex.
    pub sex: Sex,
    /// Stature, mm.
    pub stature_mm: f64,
    /// Body mass, kg.
    pub mass_kg: f64,
    /// Acromion height minus trochanterion height, mm: the hip-to-acromion length.
    pub hip_acromion_mm: f64,
}

/// The ANSUR II people, in the file's order.
pub fn ansur2() -> Vec<Person> {
    let mut out = Vec::with_capacity(6100);
    for line in ANSUR2_CSV.lines() {
        if line.starts_with('#') || line.starts_with("subject_id") || line.trim().is_empty() {
            continue;
        }
        let c: Vec<&str> = line.split(',').collect();
        let num = |i: usize| c.get(i).and_then(|v| v.trim().parse::<f64>().ok());
        let sex = match c.get(1).copied() {
            Some("male") => Sex::Male,
            Some("female") => Sex::Female,
            _ => continue,
        };
        if let (Some(st), Some(m), Some(acr), Some(tro)) = (num(2), num(3), num(4), num(5)) {
            out.push(Person {
                source_id: c.first().and_then(|v| v.trim().parse().ok()),
                sex,
                stature_mm: st,
                mass_kg: m,
                hip_acromion_mm: acr - tro,
            });
        }
    }
    out
}

/// The statistics of one sex in ANSUR II: means, SDs and the correlation of stature and mass,
/// and the mean ratio of the hip-to-acromion length to the stature.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct SexStatistics {
    /// People.
    pub n: usize,
    /// Mean stature, mm.
    pub stature_mean_mm: f64,
    /// SD of stature, mm.
    pub stature_sd_mm: f64,
    /// Mean body mass, kg.
    pub mass_mean_kg: f64,
    /// SD of body mass, kg.
    pub mass_sd_kg: f64,
    /// The correlation of stature and mass.
    pub correlation: f64,
    /// Mean hip-to-acromion length over stature.
    pub hip_acromion_ratio: f64,
}

/// ANSUR II's statistics for one sex.
pub fn statistics(people: &[Person], sex: Sex) -> SexStatistics {
    let p: Vec<&Person> = people.iter().filter(|p| p.sex == sex).collect();
    let n = p.len().max(1) as f64;
    let ms = p.iter().map(|p| p.stature_mm).sum::<f64>() / n;
    let mm = p.iter().map(|p| p.mass_kg).sum::<f64>() / n;
    let (mut ss, mut sm, mut cov, mut ratio) = (0.0, 0.0, 0.0, 0.0);
    for q in &p {
        ss += (q.stature_mm - ms).powi(2);
        sm += (q.mass_kg - mm).powi(2);
        cov += (q.stature_mm - ms) * (q.mass_kg - mm);
        ratio += q.hip_acromion_mm / q.stature_mm;
    }
    let d = (n - 1.0).max(1.0);
    SexStatistics {
        n: p.len(),
        stature_mean_mm: ms,
        stature_sd_mm: (ss / d).sqrt(),
        mass_mean_kg: mm,
        mass_sd_kg: (sm / d).sqrt(),
        correlation: cov / (ss.sqrt() * sm.sqrt()),
        hip_acromion_ratio: ratio / n,
    }
}

/// A deterministic generator (SplitMix64, Steele, Lea and Flood 2014): the same seed gives the
/// same sample on every machine.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// An index in 0..n (n > 0), by Lemire's multiply-shift (bias below 2^-64 n).
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// A standard normal pair (Box-Muller).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let t = std::f64::consts::TAU * u2;
        (r * t.cos(), r * t.sin())
    }
}

/// Where a sample's people come from.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Sample {
    /// ANSUR II, resampled with replacement.
    Ansur2 {
        /// Which people.
        sex: SexFilter,
    },
    /// Stature and body mass by sex, bivariate normal with ANSUR II's means, SDs and
    /// correlation; the hip-to-acromion length at the sex's mean ratio to stature.
    Parametric {
        /// Which sexes (all: alternately male and female).
        sex: SexFilter,
    },
}

/// `n` people drawn from `sample` with `seed`.
pub fn sample(sample: &Sample, n: usize, seed: u64) -> Result<Vec<Person>, PopulationError> {
    if n == 0 || n > MAX_PEOPLE {
        return Err(bad("n", format!("{n}: give 1 to {MAX_PEOPLE} people")));
    }
    let all = ansur2();
    let mut rng = Rng::new(seed);
    match *sample {
        Sample::Ansur2 { sex } => {
            let pool: Vec<&Person> = all.iter().filter(|p| sex.admits(p.sex)).collect();
            Ok((0..n).map(|_| *pool[rng.below(pool.len())]).collect())
        }
        Sample::Parametric { sex } => {
            let stats = [
                (Sex::Male, statistics(&all, Sex::Male)),
                (Sex::Female, statistics(&all, Sex::Female)),
            ];
            Ok((0..n)
                .map(|i| {
                    let s = match sex {
                        SexFilter::Male => Sex::Male,
                        SexFilter::Female => Sex::Female,
                        SexFilter::All if i % 2 == 0 => Sex::Male,
                        SexFilter::All => Sex::Female,
                    };
                    let (_, st) = stats[usize::from(s == Sex::Female)];
                    let (z1, z2) = rng.normal_pair();
                    let r = st.correlation;
                    let stature = st.stature_mean_mm + st.stature_sd_mm * z1;
                    let mass = st.mass_mean_kg
                        + st.mass_sd_kg * (r * z1 + (1.0 - r * r).max(0.0).sqrt() * z2);
                    // Within the scaling's plausible ranges (stature 140-210 cm, BMI 15-45).
                    let stature = stature.clamp(1450.0, 2050.0);
                    let h = stature / 1000.0;
                    let mass = mass.clamp(15.5 * h * h, 44.5 * h * h);
                    Person {
                        source_id: None,
                        sex: s,
                        stature_mm: stature,
                        mass_kg: mass,
                        hip_acromion_mm: st.hip_acromion_ratio * stature,
                    }
                })
                .collect())
        }
    }
}

/// de Leva (1996) female / male segment mass fractions, applied to a woman's scaled masses:
/// head + upper trunk + both arms (0.3111 / 0.3278) on the mass above the lumbar spine,
/// middle + lower trunk (0.2712 / 0.2750) on the L1-L4 slices, lower trunk (0.1247 / 0.1117) on
/// the L5 slice. Female fractions from de Leva's female table as tabulated in BMClab/BMC
/// `data/BSPfemale_ZdeLeva.txt` (commit 2367332); male from `body_segment_parameters.csv`.
pub const FEMALE_MASS_RATIO: [(&str, f64); 6] = [
    ("head_arms_thorax", 0.3111 / 0.3278),
    ("L1_slice", 0.2712 / 0.2750),
    ("L2_slice", 0.2712 / 0.2750),
    ("L3_slice", 0.2712 / 0.2750),
    ("L4_slice", 0.2712 / 0.2750),
    ("L5_slice", 0.1247 / 0.1117),
];

/// The mean hip-to-acromion length of ANSUR II's men, mm: the length the reference subject's
/// hip-shoulder line stands for (the reference is ANSUR II's mean man).
pub fn reference_hip_acromion_mm() -> f64 {
    let all = ansur2();
    let men: Vec<f64> = all
        .iter()
        .filter(|p| p.sex == Sex::Male)
        .map(|p| p.hip_acromion_mm)
        .collect();
    men.iter().sum::<f64>() / men.len().max(1) as f64
}

/// A person's subject: `base` scaled to their stature and mass, its hip-shoulder length in
/// proportion to their hip-to-acromion length (against `reference_hip_acromion_mm`), and a
/// woman's segment masses by [`FEMALE_MASS_RATIO`]. The subject is made to be computed with,
/// never written out: it carries no description and no sources
/// ([`Subject::scaled_for_computing`]), which keeps a sample's subjects small and quick to
/// make.
pub fn subject_for(
    base: &Subject,
    p: &Person,
    reference_hip_acromion_mm: f64,
) -> Result<Subject, String> {
    let length =
        Inches(base.load().hip_shoulder_length.0 * p.hip_acromion_mm / reference_hip_acromion_mm);
    // One draft, validated once: the scaling, then the person's own length and masses.
    base.scaled_for_computing(
        &Scaling {
            stature_mm: p.stature_mm,
            body_mass_kg: p.mass_kg,
            area_rule: AreaRule::BodyMassTwoThirds,
        },
        |d| {
            d.set_hip_shoulder_length(length);
            if p.sex == Sex::Female {
                for (name, ratio) in FEMALE_MASS_RATIO {
                    if let Some(w) = d.mass_weight(name) {
                        d.set_mass_weight(name, Pounds(w.0 * ratio));
                    }
                }
            }
        },
    )
    .map_err(|e| e.to_string())
}

/// The task every person does: a load held at a flexion angle, solved in Table 8.1's
/// configuration (its weights and ALPHA_0 for the load, the equalisation within the disc).
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The load in the hands.
    pub load: Pounds,
    /// The flexion angle, deg.
    pub flexion_deg: f64,
    /// The centers of reaction.
    pub reaction: Reaction,
}

impl Task {
    /// A load of `load_kg` at `flexion_deg`, Table 8.1's configuration.
    pub fn table_8_1(load_kg: f64, flexion_deg: f64) -> Task {
        Task {
            load: Kilograms(load_kg).weight(),
            flexion_deg,
            reaction: Reaction::Equalise(Equalisation::within_disc()),
        }
    }

    /// The task's case (checked by the point pipeline when solved).
    pub fn case(&self) -> Result<LoadCase, String> {
        let weights = weights_at(self.load.0).map_err(|e| e.to_string())?;
        let alpha0 = Alpha0::from_table_8_1().at(self.load.0);
        Ok(LoadCase {
            load: self.load,
            flexion: Angle::from_degrees(self.flexion_deg),
            alpha0: Angle::from_degrees(alpha0),
            weights,
            t_lim: None,
            reaction: self.reaction.clone(),
            enforce_max_stress: false,
        })
    }
}

/// One person's result.
#[derive(Clone, Debug, PartialEq)]
pub struct PersonResult {
    /// The person.
    pub person: Person,
    /// The point, or why the person's subject could not be made.
    pub result: Result<PointResult, String>,
}

impl PersonResult {
    /// L5/S1 compression, N (none without values).
    pub fn compression_l5s1_n(&self) -> Option<f64> {
        let v = self.result.as_ref().ok()?.values()?;
        Some(Newtons::from(Pounds(v.fields.compression_lb[Level::L5S1.index()])).0)
    }

    /// L5/S1 shear, N (signed, + anterior; none without values).
    pub fn shear_l5s1_n(&self) -> Option<f64> {
        let v = self.result.as_ref().ok()?.values()?;
        Some(Newtons::from(Pounds(v.fields.shear_lb[Level::L5S1.index()])).0)
    }
}

/// The distinct people of a sample and, for each person of the sample, the index of their
/// distinct entry: a sample drawn with replacement holds the same person many times (10,000
/// draws from the 4,082 men hold about 3,700 distinct ones), and a person's point depends on
/// that person alone, so each is solved once.
#[derive(Clone, Debug, PartialEq)]
pub struct Distinct {
    /// The distinct people, in the order of their first appearance.
    pub people: Vec<Person>,
    /// For each person of the sample, their index in `people`.
    pub index: Vec<usize>,
}

impl Distinct {
    /// The distinct people of `people` (equal in every field, bit for bit).
    pub fn of(people: &[Person]) -> Distinct {
        let key = |p: &Person| {
            (
                p.source_id,
                p.sex,
                p.stature_mm.to_bits(),
                p.mass_kg.to_bits(),
                p.hip_acromion_mm.to_bits(),
            )
        };
        let mut seen = std::collections::HashMap::with_capacity(people.len());
        let mut distinct = Vec::new();
        let index = people
            .iter()
            .map(|p| {
                *seen.entry(key(p)).or_insert_with(|| {
                    distinct.push(*p);
                    distinct.len() - 1
                })
            })
            .collect();
        Distinct {
            people: distinct,
            index,
        }
    }

    /// One answer per person of the sample, in its order, from one per distinct person (each
    /// moved to its last use and cloned for the others).
    pub fn spread<T: Clone>(&self, answers: Vec<T>) -> Vec<T> {
        let mut uses = vec![0usize; answers.len()];
        for &i in &self.index {
            uses[i] += 1;
        }
        let mut answers: Vec<Option<T>> = answers.into_iter().map(Some).collect();
        self.index
            .iter()
            .filter_map(|&i| {
                uses[i] -= 1;
                if uses[i] == 0 {
                    answers[i].take()
                } else {
                    answers[i].clone()
                }
            })
            .collect()
    }
}

/// Every person of `people` doing `task`, in parallel on the current rayon pool, in order.
pub fn run(base: &Subject, people: &[Person], task: &Task) -> Vec<PersonResult> {
    Cohort::new(base, people.to_vec()).run(task)
}

/// The most distinct people whose subjects a [`Cohort`] keeps between tasks (a lean subject
/// takes about 20 kB); a larger sample makes each person's subject again for every task.
pub const KEPT_SUBJECTS: usize = 8192;

/// A sample ready for tasks: its distinct people ([`Distinct`]), each with their subject
/// made once ([`subject_for`]) when there are at most [`KEPT_SUBJECTS`] of them, so that one
/// sample goes through many tasks (a list of postures, a bisection on the load) without
/// remaking them.
#[derive(Clone, Debug)]
pub struct Cohort {
    people: Vec<Person>,
    distinct: Distinct,
    /// The base without its sources (each person's subject drops them: dropping them once
    /// spares copying them into every draft).
    lean: Result<Subject, String>,
    reference_hip_acromion_mm: f64,
    kept: Option<Vec<Result<Subject, String>>>,
}

impl Cohort {
    /// The people of a sample, each to be scaled from `base` (their subjects made here, in
    /// parallel on the current rayon pool, when there are at most [`KEPT_SUBJECTS`]).
    pub fn new(base: &Subject, people: Vec<Person>) -> Cohort {
        let distinct = Distinct::of(&people);
        let lean = base.edit(|d| d.drop_sources()).map_err(|e| e.to_string());
        let reference = reference_hip_acromion_mm();
        let kept = (distinct.people.len() <= KEPT_SUBJECTS).then(|| {
            distinct
                .people
                .par_iter()
                .map(|p| subject_of(&lean, p, reference))
                .collect()
        });
        Cohort {
            people,
            distinct,
            lean,
            reference_hip_acromion_mm: reference,
            kept,
        }
    }

    /// Checks a task's inputs against the base subject (the ranges of the load and the
    /// flexion angle, as [`LoadCase::validate`] does), so that bad input is an error rather
    /// than every person's failure.
    ///
    /// # Errors
    /// [`PopulationError::Input`] naming `load_kg` or `flexion_deg`.
    pub fn check_task(&self, task: &Task) -> Result<(), PopulationError> {
        let case = task.case().map_err(|p| bad("load_kg", p))?;
        let base = self.lean.as_ref().map_err(|e| bad("subject", e.clone()))?;
        case.validate(base).map_err(|e| match e {
            lumbar_response::ResponseError::Input {
                input: lumbar_response::Input::Angles,
                problem,
            } => bad("flexion_deg", problem),
            lumbar_response::ResponseError::Input { problem, .. } => bad("load_kg", problem),
            other => bad("task", other.to_string()),
        })
    }

    /// The sample's people, in order.
    pub fn people(&self) -> &[Person] {
        &self.people
    }

    /// The distinct people.
    pub fn distinct(&self) -> &Distinct {
        &self.distinct
    }

    /// Each distinct person's answer to `solve` (given their subject, or why it could not be
    /// made), in parallel on the current rayon pool, in the distinct people's order.
    pub fn each<T: Send>(&self, solve: impl Fn(Result<&Subject, &str>) -> T + Sync) -> Vec<T> {
        match &self.kept {
            Some(subjects) => subjects
                .par_iter()
                .map(|s| solve(s.as_ref().map_err(String::as_str)))
                .collect(),
            None => self
                .distinct
                .people
                .par_iter()
                .map(|p| {
                    let s = subject_of(&self.lean, p, self.reference_hip_acromion_mm);
                    solve(s.as_ref().map_err(String::as_str))
                })
                .collect(),
        }
    }

    /// Each distinct person doing `task`, in the distinct people's order.
    pub fn answers(&self, task: &Task) -> Vec<Result<PointResult, String>> {
        let case = task.case();
        self.each(|s| {
            let (s, case) = (s?, case.as_ref()?);
            respond(s, case).map_err(|e| e.to_string())
        })
    }

    /// Every person doing `task`, in the sample's order.
    pub fn run(&self, task: &Task) -> Vec<PersonResult> {
        let answers = self.distinct.spread(self.answers(task));
        self.people
            .iter()
            .zip(answers)
            .map(|(p, result)| PersonResult { person: *p, result })
            .collect()
    }
}

fn subject_of(
    lean: &Result<Subject, String>,
    p: &Person,
    reference: f64,
) -> Result<Subject, String> {
    subject_for(lean.as_ref()?, p, reference)
}

/// A task as a motion: every person lifts the same motion file, solved frame by frame as
/// `lumbar lift` solves it ([`Lift`](crate::lift::Lift)), and each person's answer is their
/// lift's summary: the peak L5/S1 compression and |shear| over the motion, with their frames.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftTask {
    /// The motion file's bytes (CSV or OpenSim `.mot`/`.sto`, docs/lift.md).
    pub motion: Vec<u8>,
    /// How the file is read beyond what it says itself.
    pub options: crate::lift::MotionOptions,
    /// How each frame is solved.
    pub spec: crate::lift::LiftSpec,
}

impl LiftTask {
    /// The lift of `subject`: its summary and the QP solves it took.
    ///
    /// # Errors
    /// The motion's errors ([`MotionError`](crate::lift::MotionError)): a bad file or a bad
    /// row, a cell out of the model's range.
    pub fn lift(
        &self,
        subject: &Subject,
    ) -> Result<(crate::lift::LiftSummary, usize), crate::lift::MotionError> {
        let motion = crate::lift::Motion::with_options(&self.motion[..], &self.options)?;
        let mut lift = crate::lift::Lift::new(subject, self.spec.clone(), motion)?;
        let mut summary = crate::lift::Summary::new();
        for frame in &mut lift {
            summary.push(&frame?);
        }
        Ok((summary.finish(), lift.qp_solves()))
    }
}

/// One person's lift.
#[derive(Clone, Debug, PartialEq)]
pub struct PersonLift {
    /// The person.
    pub person: Person,
    /// Their lift's summary and its QP solves, or why it could not be made.
    pub result: Result<(crate::lift::LiftSummary, usize), String>,
}

impl PersonLift {
    /// The peak L5/S1 compression over the motion, N (none without a frame with values).
    pub fn compression_l5s1_n(&self) -> Option<f64> {
        let (s, _) = self.result.as_ref().ok()?;
        Some(s.peak_compression_l5s1?.value_n)
    }

    /// The peak |L5/S1 shear| over the motion, N.
    pub fn shear_l5s1_n(&self) -> Option<f64> {
        let (s, _) = self.result.as_ref().ok()?;
        Some(s.peak_shear_l5s1?.value_n)
    }

    /// The frames that were equalised (none without a lift).
    pub fn frames_equalised(&self) -> usize {
        self.result.as_ref().map_or(0, |(s, _)| {
            s.statuses
                .get(&lumbar_response::point::PointStatus::Equalised)
                .copied()
                .unwrap_or(0)
        })
    }

    /// `equalised` (every frame was), `partly_equalised`, or `failed` (no lift).
    pub fn status(&self) -> &'static str {
        match (&self.result, self.all_equalised()) {
            (Err(_), _) => "failed",
            (Ok(_), true) => "equalised",
            (Ok(_), false) => "partly_equalised",
        }
    }

    /// Whether every frame was equalised.
    pub fn all_equalised(&self) -> bool {
        self.result.as_ref().is_ok_and(|(s, _)| {
            s.frames > 0
                && s.statuses
                    .keys()
                    .all(|&k| k == lumbar_response::point::PointStatus::Equalised)
        })
    }
}

impl Cohort {
    /// Checks a lift's motion and settings on the base subject (a lift of the base over the
    /// whole motion), so that a bad file is one error rather than every person's failure.
    ///
    /// # Errors
    /// The motion's error, as [`LiftTask::lift`] gives it.
    pub fn check_lift(&self, task: &LiftTask) -> Result<(), String> {
        let base = self.lean.as_ref()?;
        task.lift(base).map(|_| ()).map_err(|e| e.to_string())
    }

    /// Every person lifting `task`'s motion, in the sample's order (the distinct people in
    /// parallel on the current rayon pool).
    pub fn lift(&self, task: &LiftTask) -> Vec<PersonLift> {
        let answers = self.each(|s| task.lift(s?).map_err(|e| e.to_string()));
        self.people
            .iter()
            .zip(self.distinct.spread(answers))
            .map(|(p, result)| PersonLift { person: *p, result })
            .collect()
    }
}

/// The summary of a population's lifts: the percentiles and shares of each person's peak
/// L5/S1 compression and |shear| over the motion (`equalised`: people whose every frame was).
pub fn summarise_lifts(rows: &[PersonLift]) -> PopulationSummary {
    let c: Vec<Option<f64>> = rows.iter().map(PersonLift::compression_l5s1_n).collect();
    let s: Vec<Option<f64>> = rows.iter().map(PersonLift::shear_l5s1_n).collect();
    let equalised = rows.iter().filter(|r| r.all_equalised()).count();
    summarise_values(&c, &s, equalised)
}

/// A share of the people with values over a limit, with its Wilson 95% interval.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Share {
    /// People over the limit.
    pub over: usize,
    /// Their share of the people with values.
    pub share: f64,
    /// The Wilson score interval's lower end (95%).
    pub ci95_low: f64,
    /// Its upper end.
    pub ci95_high: f64,
}

impl Share {
    /// `over` of `n`, with the Wilson score interval at 95% (z = 1.959964).
    pub fn of(over: usize, n: usize) -> Share {
        if n == 0 {
            return Share {
                over,
                share: 0.0,
                ci95_low: 0.0,
                ci95_high: 1.0,
            };
        }
        let z = 1.959_963_984_540_054_f64;
        let nf = n as f64;
        let p = over as f64 / nf;
        let d = 1.0 + z * z / nf;
        let centre = (p + z * z / (2.0 * nf)) / d;
        let half = z * (p * (1.0 - p) / nf + z * z / (4.0 * nf * nf)).sqrt() / d;
        Share {
            over,
            share: p,
            ci95_low: (centre - half).max(0.0),
            ci95_high: (centre + half).min(1.0),
        }
    }
}

/// The percentiles of a quantity (linear interpolation between order statistics).
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Percentiles {
    /// 5th.
    pub p5: f64,
    /// 25th.
    pub p25: f64,
    /// Median.
    pub p50: f64,
    /// 75th.
    pub p75: f64,
    /// 95th.
    pub p95: f64,
    /// Mean.
    pub mean: f64,
}

fn percentiles(values: &mut [f64]) -> Option<Percentiles> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let at = |q: f64| {
        let x = q * (values.len() - 1) as f64;
        let (i, f) = (x.floor() as usize, x - x.floor());
        let j = (i + 1).min(values.len() - 1);
        values[i] + f * (values[j] - values[i])
    };
    Some(Percentiles {
        p5: at(0.05),
        p25: at(0.25),
        p50: at(0.5),
        p75: at(0.75),
        p95: at(0.95),
        mean: values.iter().sum::<f64>() / values.len() as f64,
    })
}

/// A population's results against the limits.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PopulationSummary {
    /// People in the sample.
    pub people: usize,
    /// People with values (solved; equalised or not).
    pub with_values: usize,
    /// People whose point was equalised.
    pub equalised: usize,
    /// L5/S1 compression, N.
    pub compression_l5s1_n: Option<Percentiles>,
    /// |L5/S1 shear|, N.
    pub shear_l5s1_n: Option<Percentiles>,
    /// L5/S1 compression above the NIOSH action limit, 3400 N.
    pub share_over_3400_n: Share,
    /// L5/S1 compression above the NIOSH maximum permissible limit, 6400 N.
    pub share_over_6400_n: Share,
    /// |L5/S1 shear| above 1000 N.
    pub share_shear_over_1000_n: Share,
    /// The limits, with their sources.
    pub limits: Vec<LimitJson>,
}

/// A limit as the summary names it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LimitJson {
    /// Its name.
    pub name: &'static str,
    /// N.
    pub limit_n: f64,
    /// Where it comes from.
    pub source: &'static str,
}

/// The summary of L5/S1 compression and shear over people (`None`: no values), and how many
/// points were equalised: the same numbers however the people were computed or split.
pub fn summarise_values(
    compression_n: &[Option<f64>],
    shear_n: &[Option<f64>],
    equalised: usize,
) -> PopulationSummary {
    let mut c: Vec<f64> = compression_n.iter().flatten().copied().collect();
    let mut s: Vec<f64> = shear_n.iter().flatten().map(|x| x.abs()).collect();
    let n = c.len();
    let over = |v: &[f64], limit: f64| v.iter().filter(|&&x| x > limit).count();
    PopulationSummary {
        people: compression_n.len(),
        with_values: n,
        equalised,
        share_over_3400_n: Share::of(over(&c, 3400.0), n),
        share_over_6400_n: Share::of(over(&c, 6400.0), n),
        share_shear_over_1000_n: Share::of(over(&s, 1000.0), s.len()),
        compression_l5s1_n: percentiles(&mut c),
        shear_l5s1_n: percentiles(&mut s),
        limits: LIMITS
            .iter()
            .map(|l| LimitJson {
                name: l.name,
                limit_n: l.limit_n,
                source: l.source,
            })
            .collect(),
    }
}

/// The summary of a run.
pub fn summarise(rows: &[PersonResult]) -> PopulationSummary {
    let c: Vec<Option<f64>> = rows.iter().map(PersonResult::compression_l5s1_n).collect();
    let s: Vec<Option<f64>> = rows.iter().map(PersonResult::shear_l5s1_n).collect();
    let equalised = rows
        .iter()
        .filter(|r| {
            r.result
                .as_ref()
                .is_ok_and(|p| p.status() == lumbar_response::point::PointStatus::Equalised)
        })
        .count();
    summarise_values(&c, &s, equalised)
}

#[cfg(test)]
#[allow(clippy::unwrap_used, reason = "a test fails loudly")]
mod tests {
    use super::*;

    #[test]
    fn the_survey_has_its_people_and_statistics() {
        let all = ansur2();
        let men = statistics(&all, Sex::Male);
        let women = statistics(&all, Sex::Female);
        // SOURCES.md: men 1756 mm (SD 69), 85.5 kg (SD 14.2), r 0.47; women 1628 (64), 67.8
        // (11.0), r 0.53; 4,082 men and 1,986 women.
        assert_eq!((men.n, women.n), (4082, 1986));
        assert!(
            (men.stature_mean_mm - 1756.0).abs() < 1.0 && (men.stature_sd_mm - 69.0).abs() < 1.0
        );
        assert!((men.mass_mean_kg - 85.5).abs() < 0.1 && (men.mass_sd_kg - 14.2).abs() < 0.1);
        assert!((men.correlation - 0.47).abs() < 0.01 && (women.correlation - 0.53).abs() < 0.01);
        assert!(
            (women.stature_mean_mm - 1628.0).abs() < 1.0 && (women.mass_mean_kg - 67.8).abs() < 0.1
        );
    }

    #[test]
    fn a_seed_gives_one_sample_and_another_seed_another() {
        let s = Sample::Ansur2 {
            sex: SexFilter::Female,
        };
        let a = sample(&s, 50, 1).unwrap();
        assert_eq!(a, sample(&s, 50, 1).unwrap());
        assert_ne!(a, sample(&s, 50, 2).unwrap());
        assert!(a.iter().all(|p| p.sex == Sex::Female));
        let p = sample(
            &Sample::Parametric {
                sex: SexFilter::All,
            },
            4000,
            3,
        )
        .unwrap();
        let men: Vec<&Person> = p.iter().filter(|p| p.sex == Sex::Male).collect();
        let mean = men.iter().map(|p| p.stature_mm).sum::<f64>() / men.len() as f64;
        assert!((mean - 1756.0).abs() < 6.0, "{mean}");
        assert!(sample(&s, 0, 1).is_err());
    }

    #[test]
    fn the_wilson_interval_is_the_textbooks() {
        // Newcombe 1998, Table I: 81 of 263, Wilson 0.2553 to 0.3662.
        let s = Share::of(81, 263);
        assert!((s.ci95_low - 0.2553).abs() < 5e-5 && (s.ci95_high - 0.3662).abs() < 5e-5);
        let none = Share::of(0, 10);
        assert_eq!(none.ci95_low, 0.0);
        assert!((none.ci95_high - 0.2775).abs() < 5e-5);
    }

    #[test]
    fn a_woman_is_not_a_scaled_man() {
        let base = lumbar_response::reference_subject();
        let r = reference_hip_acromion_mm();
        let man = Person {
            source_id: None,
            sex: Sex::Male,
            stature_mm: 1650.0,
            mass_kg: 65.0,
            hip_acromion_mm: 560.0,
        };
        let woman = Person {
            sex: Sex::Female,
            ..man
        };
        let (m, w) = (
            subject_for(&base, &man, r).unwrap(),
            subject_for(&base, &woman, r).unwrap(),
        );
        let weight =
            |s: &Subject, name: &str| s.masses().iter().find(|x| x.name == name).unwrap().weight.0;
        assert!(
            (weight(&w, "head_arms_thorax") / weight(&m, "head_arms_thorax") - 0.3111 / 0.3278)
                .abs()
                < 1e-12
        );
        assert!((weight(&w, "L5_slice") / weight(&m, "L5_slice") - 0.1247 / 0.1117).abs() < 1e-12);
        assert_eq!(m.load().hip_shoulder_length, w.load().hip_shoulder_length);
        let taller = Person {
            hip_acromion_mm: 616.0,
            ..man
        };
        let t = subject_for(&base, &taller, r).unwrap();
        assert!(
            (t.load().hip_shoulder_length.0 / m.load().hip_shoulder_length.0 - 1.1).abs() < 1e-12
        );
    }

    #[test]
    fn a_person_drawn_twice_is_solved_once_and_answers_as_without_sources() {
        let base = lumbar_response::reference_subject();
        let people = sample(
            &Sample::Ansur2 {
                sex: SexFilter::All,
            },
            400,
            4,
        )
        .unwrap();
        let d = Distinct::of(&people);
        assert!(
            d.people.len() < people.len(),
            "400 draws of 6,068 repeat someone"
        );
        assert!(d.index.iter().zip(&people).all(|(&i, p)| d.people[i] == *p));
        // Each person's point from a subject scaled the recorded way (every source noted, two
        // edits), for the first 12 people: the rows of a run are these, bit for bit.
        let r = reference_hip_acromion_mm();
        let task = Task::table_8_1(15.0, 45.0);
        let case = task.case().unwrap();
        let rows = run(&base, &people[..12], &task);
        for (row, p) in rows.iter().zip(&people) {
            let scaled = base
                .scaled(&Scaling {
                    stature_mm: p.stature_mm,
                    body_mass_kg: p.mass_kg,
                    area_rule: AreaRule::BodyMassTwoThirds,
                })
                .unwrap();
            let weights: Vec<(String, f64)> = scaled
                .masses()
                .iter()
                .map(|m| (m.name.clone(), m.weight.0))
                .collect();
            let recorded = scaled
                .edit(|e| {
                    e.set_hip_shoulder_length(Inches(
                        base.load().hip_shoulder_length.0 * p.hip_acromion_mm / r,
                    ));
                    if p.sex == Sex::Female {
                        for (name, ratio) in FEMALE_MASS_RATIO {
                            let w = weights.iter().find(|(n, _)| n == name).unwrap().1;
                            e.set_mass_weight(name, Pounds(w * ratio));
                        }
                    }
                })
                .unwrap();
            assert_eq!(row.result, Ok(respond(&recorded, &case).unwrap()));
        }
        // A cohort too large to keep its subjects answers the same.
        let kept = Cohort::new(&base, people.clone());
        assert!(kept.kept.is_some());
        let mut remade = kept.clone();
        remade.kept = None;
        let few = Task::table_8_1(5.0, 30.0);
        assert_eq!(kept.run(&few), remade.run(&few));
    }

    #[test]
    fn a_run_does_not_depend_on_how_the_sample_is_split() {
        let base = lumbar_response::reference_subject();
        let people = sample(
            &Sample::Ansur2 {
                sex: SexFilter::All,
            },
            12,
            9,
        )
        .unwrap();
        let task = Task::table_8_1(15.0, 45.0);
        let whole = run(&base, &people, &task);
        let mut parts = run(&base, &people[..5], &task);
        parts.extend(run(&base, &people[5..], &task));
        assert_eq!(whole, parts);
        let s = summarise(&whole);
        assert_eq!(s.people, 12);
        assert!(s.with_values > 0);
        let c = s.compression_l5s1_n.unwrap();
        assert!(c.p5 <= c.p50 && c.p50 <= c.p95);
    }
}
