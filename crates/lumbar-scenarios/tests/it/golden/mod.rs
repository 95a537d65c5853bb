//! The golden record (issue 14): every number lumbar reproduces of the thesis's chapter 8, on
//! the calibrated reference subject, checked by `cargo test` against `fixtures/golden/`.
//!
//! - `table-8-1.txt`: Table 8.1 under the calibration's protocol (the L1/L2 center searched
//!   within the disc; `lumbar reproduce table-8-1`'s default): each row's maxima and, at each
//!   of the 56 points, the reaction fractions, activities, shear, compression, net and strand
//!   ligament tensions and the three moments at all five levels, equalised or not. Figure 8.6
//!   is this table's L1/L2 centers (tested below to be the same points).
//! - `table-8-1-wide-bracket.txt`: the same under the +/-1.5 bracket.
//! - `figures.txt`: the curves of figures 8.4a, 8.4b and 8.5, every field of every point.
//! - `calibration.txt`: the calibration's fitted parameters and its residuals per row.
//! - `thesis-gaps.txt`: the agreement with the thesis as data: each Table 8.1 entry (the
//!   thesis's value, ours, the relative error, within 10% or not) and each shape that sections
//!   8.4-8.5 describe (reproduced or not).
//! - `variant-latissimus-measured-pcsa.txt`: Table 8.1 and figure 8.4a on the variant subject
//!   with latissimus dorsi at its measured cross-section, and its agreement with the thesis.
//!
//! Re-record everything (these files and the generated parts of docs/) with
//! `LUMBAR_RECORD=1 cargo test --workspace golden`, then review the diff.

mod docs;
mod record;
mod variant;

use std::sync::OnceLock;

use lumbar_anatomy::{MuscleGroup, Subject};
use lumbar_scenarios::REFERENCE_SUBJECT;
use lumbar_scenarios::calibrate::{
    CALIBRATED_VALUES, CalibrationReport, equalised_results, is_calibration_row, report,
};
use lumbar_scenarios::equalise::Equalisation;
use lumbar_scenarios::figures::{Figure, fig_8_6, figure};
use lumbar_scenarios::scenario::ScenarioRun;
use lumbar_scenarios::table_8_1::{RowResults, Table, ThesisRow, run, thesis_rows};
use serde::Serialize;

/// The tolerance for an entry of Table 8.1 to count as reproduced.
pub(crate) const TABLE_8_1_REL_TOL: f64 = 0.10;

/// The smallest change in activity that counts as a rise or a fall, in psi: far above the
/// QP's rounding, far below the tens of psi the thesis plots.
const ACTIVITY_STEP_PSI: f64 = 0.05;

/// The calibrated reference subject.
pub(crate) fn subject() -> &'static Subject {
    static S: OnceLock<Subject> = OnceLock::new();
    S.get_or_init(|| Subject::from_toml_str(REFERENCE_SUBJECT).unwrap())
}

/// Table 8.1 under the calibration's protocol (the L1/L2 center searched within the disc).
pub(crate) fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(|| run(subject(), &Equalisation::within_disc()).unwrap())
}

/// Table 8.1 under the default protocol (the L1/L2 search bracket +/-1.5 disc depths).
pub(crate) fn table_wide_bracket() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(|| run(subject(), &Equalisation::default()).unwrap())
}

/// Figures 8.4a, 8.4b and 8.5, in that order.
fn figures() -> &'static [ScenarioRun; 3] {
    static F: OnceLock<[ScenarioRun; 3]> = OnceLock::new();
    F.get_or_init(|| {
        [Figure::Fig84a, Figure::Fig84b, Figure::Fig85].map(|f| figure(subject(), f).unwrap())
    })
}

fn calibration() -> &'static CalibrationReport {
    static R: OnceLock<CalibrationReport> = OnceLock::new();
    R.get_or_init(|| {
        report(
            subject(),
            &CALIBRATED_VALUES,
            &Equalisation::within_disc(),
            0,
        )
        .unwrap()
    })
}

// ---- the agreement with the thesis, as data ----

/// A column of Table 8.1.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Column {
    C5,
    L5,
    M5,
    Act,
}

impl Column {
    pub(crate) const ALL: [Column; 4] = [Column::C5, Column::L5, Column::M5, Column::Act];

    pub(crate) fn name(self) -> &'static str {
        ["C5", "L5", "M5", "Act"][self as usize]
    }

    fn of(self, r: &RowResults) -> f64 {
        match self {
            Column::C5 => r.compression_l5s1_lb,
            Column::L5 => r.ligament_moment_l5s1_inlb,
            Column::M5 => r.muscle_moment_l5s1_inlb,
            Column::Act => r.max_activity_psi,
        }
    }
}

/// One entry of Table 8.1 against the thesis.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct Gap {
    pub(crate) weight_lb: f64,
    pub(crate) column: &'static str,
    /// Whether the row calibrated the subject (else it is a prediction).
    pub(crate) calibration_row: bool,
    pub(crate) thesis: f64,
    pub(crate) ours: f64,
    pub(crate) relative_error: f64,
    pub(crate) within_10_percent: bool,
}

/// The 28 entries, in the thesis's row order, columns C5, L5, M5, Act.
pub(crate) fn gaps(table: &Table, thesis: &[ThesisRow]) -> Vec<Gap> {
    let mut out = Vec::new();
    for t in thesis {
        let row = table
            .rows
            .iter()
            .find(|r| r.weight_lb == t.weight_lb)
            .unwrap();
        let ours = equalised_results(row);
        for c in Column::ALL {
            let (o, w) = (c.of(&ours), c.of(&t.results()));
            let rel = o / w - 1.0;
            out.push(Gap {
                weight_lb: t.weight_lb,
                column: c.name(),
                calibration_row: is_calibration_row(t.weight_lb),
                thesis: w,
                ours: o,
                relative_error: rel,
                within_10_percent: rel.abs() <= TABLE_8_1_REL_TOL,
            });
        }
    }
    out
}

/// A statement of sections 8.4-8.5 about a figure's shape, and whether our curves bear it out.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct Claim {
    pub(crate) name: &'static str,
    pub(crate) thesis_says: &'static str,
    pub(crate) reproduced: bool,
}

fn activity(run: &ScenarioRun, g: MuscleGroup) -> Vec<(f64, f64)> {
    run.points
        .iter()
        .map(|p| {
            (
                p.flexion_deg,
                p.values().unwrap().fields.activity_psi[g.index()],
            )
        })
        .collect()
}

fn at(curve: &[(f64, f64)], deg: f64) -> f64 {
    curve.iter().find(|p| p.0 == deg).unwrap().1
}

/// Whether a curve never falls by a step worth the name from one angle to the next (a rising
/// curve in the thesis's sense, not one that dips and recovers).
fn never_falls(curve: &[(f64, f64)]) -> bool {
    curve.windows(2).all(|w| !higher(w[0].1, w[1].1))
}

fn higher(b: f64, a: f64) -> bool {
    b > a + ACTIVITY_STEP_PSI
}

fn spread_within(p: &lumbar_scenarios::table_8_1::TablePoint) -> bool {
    let c = p.values().unwrap().fields.compression_lb;
    p.equalised() && (c[4] / c[0] - 1.2).abs() <= 0.0005
}

/// The thesis's descriptions of its figures and of its protocol, evaluated on our results.
pub(crate) fn claims(table: &Table, figs: &[ScenarioRun; 3]) -> Vec<Claim> {
    let [a, b, f85] = figs;
    let es_a = activity(a, MuscleGroup::ErectorSpinae);
    let es_b = activity(b, MuscleGroup::ErectorSpinae);
    let mf_a = activity(a, MuscleGroup::Multifidus);
    let es_85 = activity(f85, MuscleGroup::ErectorSpinae);
    for deg in [0.0, 10.0, 20.0, 30.0, 40.0, 50.0] {
        assert_eq!(
            at(&es_a, deg),
            at(&es_b, deg),
            "8.4a and 8.4b share inputs to 50 deg"
        );
    }
    let rise = |c: &[(f64, f64)]| at(c, 70.0) - at(c, 50.0);
    // Figure 8.5: the peak while T_LIM holds, the trough after it, and the last point.
    let (peak_i, peak) = es_85
        .iter()
        .enumerate()
        .filter(|(_, p)| p.0 <= 48.0)
        .map(|(i, p)| (i, p.1))
        .fold((0, f64::NEG_INFINITY), |m, x| if x.1 > m.1 { x } else { m });
    let after = &es_85[peak_i + 1..];
    let (trough_i, trough) = after
        .iter()
        .enumerate()
        .map(|(i, p)| (i, p.1))
        .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
    let last = es_85.last().unwrap().1;
    let all_points = table.rows.iter().flat_map(|r| &r.points);
    vec![
        Claim {
            name: "8.4a erector spinae",
            thesis_says: "the erector spinae's activity rises from 0 to 50 deg, never falling, and keeps rising after 50",
            reproduced: never_falls(&es_a)
                && higher(at(&es_a, 50.0), at(&es_a, 0.0))
                && higher(at(&es_a, 60.0), at(&es_a, 50.0))
                && higher(at(&es_a, 70.0), at(&es_a, 60.0)),
        },
        Claim {
            name: "8.4a multifidus",
            thesis_says: "the multifidus's activity rises with flexion (above 1 psi at 50 deg, more than at 10)",
            reproduced: at(&mf_a, 50.0) > 1.0 && at(&mf_a, 50.0) > at(&mf_a, 10.0),
        },
        Claim {
            name: "8.4b bend",
            thesis_says: "P3 = .19 at 60 and .18 at 70 deg bends the erector spinae's curve after 50 deg",
            reproduced: higher(at(&es_a, 60.0), at(&es_b, 60.0))
                && higher(at(&es_a, 70.0), at(&es_b, 70.0))
                && higher(rise(&es_a), rise(&es_b)),
        },
        Claim {
            name: "8.5 peak and fall-off",
            thesis_says: "with T_LIM = 130 lb until 48 deg the erector spinae peaks, then falls off",
            reproduced: peak > 5.0 && trough < 0.6 * peak,
        },
        Claim {
            name: "8.5 rise again",
            thesis_says: "after the fall-off the erector spinae's activity rises again",
            reproduced: trough < 0.6 * peak
                && trough_i + 1 < after.len()
                && last > trough + 0.1 * peak,
        },
        Claim {
            name: "Table 8.1 all 56 points equalised",
            thesis_says: "a spread of compression between L1 and L5 of 20% +/- .05% for all angles (Table 8.1, L1/L2 center in the disc)",
            reproduced: all_points.clone().all(spread_within),
        },
        Claim {
            name: "8.6 posterior migration",
            thesis_says: "the L1/L2 center moves posteriorly with flexion, at smaller angles for lower weights",
            reproduced: posterior_migration(table),
        },
    ]
}

/// Figure 8.6's statement on the equalised centers (the test `fig_8_6_l1_center_migrates_...`
/// in figures.rs asserts it with messages).
fn posterior_migration(table: &Table) -> bool {
    let f = |r: &lumbar_scenarios::table_8_1::TableRow| -> Vec<f64> {
        r.points
            .iter()
            .map(|p| p.values().unwrap().fields.reaction_fraction[0])
            .collect()
    };
    let moves_back = table.rows.iter().all(|r| {
        let f = f(r);
        f.last() < f.first() && f[1..].windows(2).all(|w| w[1] <= w[0] + 1e-9)
    });
    let (heavy, light) = (&table.rows[0], table.rows.last().unwrap());
    let earlier = heavy
        .points
        .iter()
        .zip(&light.points)
        .skip(3)
        .all(|(h, l)| {
            l.values().unwrap().fields.reaction_fraction[0]
                < h.values().unwrap().fields.reaction_fraction[0]
        });
    moves_back && earlier
}

// ---- the record ----

#[test]
fn table_8_1_within_the_disc() {
    record::check(
        "table-8-1",
        "Table 8.1 on the calibrated reference subject, L1/L2 center searched within the disc \
         (lumbar reproduce table-8-1)",
        &record::lines("", &table().rows),
    );
}

#[test]
fn table_8_1_with_the_wide_bracket() {
    record::check(
        "table-8-1-wide-bracket",
        "Table 8.1 on the calibrated reference subject, L1/L2 center searched within +/-1.5 \
         disc depths (lumbar reproduce table-8-1 --bracket 1.5)",
        &record::lines("", &table_wide_bracket().rows),
    );
}

#[test]
fn figures_8_4a_8_4b_8_5() {
    let mut lines = Vec::new();
    for run in figures() {
        lines.extend(record::lines(&run.name, &run.points));
    }
    record::check(
        "figures",
        "figures 8.4a, 8.4b and 8.5 on the calibrated reference subject (lumbar reproduce \
         fig-8-4a, fig-8-4b, fig-8-5)",
        &lines,
    );
}

/// Figure 8.6 is Table 8.1's points (so `table-8-1.txt` records its curves).
#[test]
fn figure_8_6_is_the_recorded_table() {
    let fig = fig_8_6(subject(), &Equalisation::within_disc()).unwrap();
    assert_eq!(fig.weights.len(), table().rows.len());
    for (c, r) in fig.weights.iter().zip(&table().rows) {
        assert_eq!((c.weight_lb, c.alpha0_deg), (r.weight_lb, r.alpha0_deg));
        assert_eq!(c.points, r.points);
    }
}

#[test]
fn calibration_parameters_and_residuals() {
    record::check(
        "calibration",
        "the calibration's fitted parameters (CALIBRATED_VALUES) and its residuals per Table 8.1 \
         row (lumbar calibrate's report at the recorded values)",
        &record::lines("", calibration()),
    );
}

#[test]
fn thesis_gaps() {
    let thesis = thesis_rows().rows;
    let mut lines = Vec::new();
    for g in gaps(table(), &thesis) {
        let key = format!("table_8_1.{} lb.{}", g.weight_lb, g.column);
        lines.extend(record::lines(&key, &g));
    }
    for c in claims(table(), figures()) {
        lines.push(format!("claims.{}.reproduced = {}", c.name, c.reproduced));
    }
    record::check(
        "thesis-gaps",
        "the agreement with the thesis: each Table 8.1 entry against fixtures/thesis/ (within 10% \
         or not) and each shape sections 8.4-8.5 describe (reproduced or not)",
        &lines,
    );
}

/// The entries of Table 8.1 within 10% of the thesis in the record: a change may bring more
/// within 10%, never push one of these out (a change to this list is the lead's to review).
#[test]
fn the_entries_within_10_percent_stay_within_10_percent() {
    const WITHIN: [(f64, Column); 7] = [
        (100.0, Column::C5),
        (50.0, Column::C5),
        (50.0, Column::M5),
        (25.0, Column::C5),
        (25.0, Column::M5),
        (25.0, Column::Act),
        (0.0, Column::C5),
    ];
    let thesis = thesis_rows().rows;
    let gaps = gaps(table(), &thesis);
    for (w, c) in WITHIN {
        let g = gaps
            .iter()
            .find(|g| g.weight_lb == w && g.column == c.name())
            .unwrap();
        assert!(
            g.within_10_percent,
            "{w} lb {}: ours {:.1} vs thesis {:.1} ({:+.1}%, tolerance 10%)",
            g.column,
            g.ours,
            g.thesis,
            100.0 * g.relative_error
        );
    }
}
