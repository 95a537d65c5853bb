//! Calibration of the reference subject against Table 8.1 (issue 6).
//!
//! The thesis's subject is lost; the reference subject is rebuilt from public data. Five
//! scalar parameters that the public data does not fix ([`PARAMETERS`]: body mass, the
//! upper-body centre of mass along and across the trunk, the midline ligament's sacral point and
//! the spinous tips' offset) are fitted to the **0, 100 and 400 lb rows** of Table 8.1 only (the
//! calibration rows); the 25, 50, 200 and 300 lb rows are then predictions. Every parameter has
//! a plausible range with its source (`../shared/data/anatomy/plausible_ranges.csv`,
//! `SOURCES.md`) and the fit stays inside it. [`CANDIDATES`] lists every candidate examined,
//! with the hip joint centre and the hip-shoulder length, which the table hardly depends on.
//!
//! The objective is the sum of squares of the twelve relative errors `ours / thesis - 1`
//! (C5, L5, M5 and the maximum activity of each calibration row), that is the square of their
//! RMS; a row with a point the equalisation cannot equalise adds a fixed penalty, and a row's
//! maxima are taken over its equalised points ([`equalised_results`]). The equalisation is
//! [`Equalisation::within_disc`]: the thesis's centers of reaction lie in the disc. The
//! optimiser is a deterministic Nelder-Mead on the box mapped to the unit cube and then
//! through `x = (1 - cos(pi u)) / 2` (any `u` maps into the box, so the simplex is never
//! clamped), restarted from its best point until it stops improving; about 300 evaluations of
//! three rows (24 equalised points each), under a second in release.
//!
//! For the CLI (`lumbar calibrate`): [`calibrate`] with [`CalibrationOptions::default`] on the
//! reference subject gives a [`CalibrationReport`] (parameters with ranges, sources and
//! `at_bound`, residuals of the calibration and prediction rows, RMS errors), which prints as a
//! table (`Display`) and serialises (`serde::Serialize`); [`apply`] makes the subject for given
//! values, [`CALIBRATED_VALUES`] are the ones recorded in the fixture.
//!
//! Parameters are absolute (a centre of mass, a point's position, an offset), never increments,
//! so [`apply`] gives the same subject whether it starts from the uncalibrated or the calibrated
//! fixture.

use std::fmt;

use lumbar_anatomy::{AnatomyError, Level, Subject, SubjectDraft};
use lumbar_geom::{Inches, Point2, Vec2};
use serde::Serialize;

use crate::equalise::Equalisation;
use crate::error::ScenarioError;
use crate::point::{PointSolver, Start};
use crate::table_8_1::{RowResults, TableRow, ThesisRow, equalised_maxima, run_row, thesis_rows};

const MM_PER_IN: f64 = 25.4;

/// What a parameter moves in the subject.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
pub enum Knob {
    /// The hip joint centre's anterior distance from the L5/S1 joint centre (mm).
    HipAnterior,
    /// The hip joint centre's distance below the L5/S1 joint centre (mm).
    HipInferior,
    /// The body mass (kg): every mass scales with it.
    BodyMass,
    /// The anterior offset of the centre of mass above L5/S1 from L5/S1 (mm), set by moving the
    /// thorax's centre of mass.
    UpperBodyComAnterior,
    /// The height of the centre of mass above L5/S1 over L5/S1 (mm), likewise.
    UpperBodyComHeight,
    /// The hip-shoulder length (mm).
    HipShoulderLength,
    /// The midline ligament's sacral point, mm posterior of L5/S1 on the dorsal-sacrum line.
    MidlineSacralPoint,
    /// The spinous tips' offset behind the multifidus spinous insertions (mm).
    SpinousTipOffset,
}

/// One calibration parameter: what it moves, its range and source.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct ParameterSpec {
    /// What it moves.
    pub knob: Knob,
    /// Name, with its unit.
    pub name: &'static str,
    /// Unit of `uncalibrated`, `lower`, `upper`.
    pub unit: &'static str,
    /// What it is, in the frame of `shared/data/anatomy` (mm, +x anterior, +y superior, origin
    /// at the L5/S1 joint centre) where it is a coordinate.
    pub meaning: &'static str,
    /// The uncalibrated reference subject's value.
    pub uncalibrated: f64,
    /// Lower end of the plausible range.
    pub lower: f64,
    /// Upper end of the plausible range.
    pub upper: f64,
    /// Where the range comes from, and how well it is backed.
    pub source: &'static str,
}

/// Candidate: hip_anterior_mm.
pub const HIP_ANTERIOR_MM: ParameterSpec = ParameterSpec {
    knob: Knob::HipAnterior,
    name: "hip_anterior_mm",
    unit: "mm",
    meaning: "hip joint centre anterior of the L5/S1 joint centre, upright",
    uncalibrated: 21.0,
    lower: 8.0,
    upper: 38.0,
    source: "plausible_ranges.csv hip_centre_rel_L5S1_x: 21, 8 to 38 mm (DERIVED from \
             Mac-Thiong 2011 pelvic tilt and sacral slope, pelvic thickness 95-120 mm)",
};

/// Candidate: body_mass_kg.
pub const BODY_MASS_KG: ParameterSpec = ParameterSpec {
    knob: Knob::BodyMass,
    name: "body_mass_kg",
    unit: "kg",
    meaning: "body mass; every mass above L5/S1 scales with it (Dempster and Pearsall \
              fractions unchanged)",
    uncalibrated: 75.0,
    lower: 57.2,
    upper: 77.0,
    source: "plausible_ranges.csv hip_shoulder_length row's population (ANSUR II males, \
             BMI 18.5-24.9, stature 1758 mm): BMI 18.5-24.9 at 1.758 m is 57.2-77.0 kg \
             (DERIVED here; the 75 kg of the uncalibrated subject is an ESTIMATE)",
};

/// Candidate: upper_body_com_anterior_mm.
pub const UPPER_BODY_COM_ANTERIOR_MM: ParameterSpec = ParameterSpec {
    knob: Knob::UpperBodyComAnterior,
    name: "upper_body_com_anterior_mm",
    unit: "mm",
    meaning: "centre of mass of everything above L5/S1 anterior of the L5/S1 joint centre, \
              upright (moves the thorax centre of mass)",
    uncalibrated: 10.0,
    lower: -20.0,
    upper: 25.0,
    source: "plausible_ranges.csv upper_body_com_rel_L5S1_x: 10, -20 to +25 mm (DERIVED, \
             POORLY CONSTRAINED, sign disputed)",
};

/// Candidate: upper_body_com_height_mm.
pub const UPPER_BODY_COM_HEIGHT_MM: ParameterSpec = ParameterSpec {
    knob: Knob::UpperBodyComHeight,
    name: "upper_body_com_height_mm",
    unit: "mm",
    meaning: "centre of mass of everything above L5/S1 above the L5/S1 joint centre, upright \
              (moves the thorax centre of mass)",
    uncalibrated: 240.0,
    lower: 200.0,
    upper: 280.0,
    source: "plausible_ranges.csv upper_body_com_rel_L5S1_y: 240, 200-280 mm (DERIVED from \
             de Leva 1996 and Christophy 2012)",
};

/// Candidate: hip_shoulder_length_mm.
pub const HIP_SHOULDER_LENGTH_MM: ParameterSpec = ParameterSpec {
    knob: Knob::HipShoulderLength,
    name: "hip_shoulder_length_mm",
    unit: "mm",
    meaning: "hip joint centre to shoulder along the hip-shoulder line (where the load hangs)",
    uncalibrated: 493.0,
    lower: 480.0,
    upper: 530.0,
    source: "plausible_ranges.csv hip_shoulder_length: 493, 480-530 mm (ANSUR II males, \
             SECONDARY; 530 is acromial minus trochanterion height)",
};

/// Candidate: midline_sacral_point_posterior_mm.
pub const MIDLINE_SACRAL_POINT_POSTERIOR_MM: ParameterSpec = ParameterSpec {
    knob: Knob::MidlineSacralPoint,
    name: "midline_sacral_point_posterior_mm",
    unit: "mm",
    meaning: "the midline ligament's sacral attachment, posterior of the L5/S1 joint centre, \
              on the dorsal sacrum (the line through the Christophy multifidus sacral \
              origins MF_sacral_P1 and MF_sacral_P4; its height follows that line)",
    uncalibrated: 33.9,
    lower: 23.5,
    upper: 54.3,
    source: "thesis_landmarks_sagittal.csv: the spread of the Christophy 2012 multifidus \
             sacral origins along the dorsal sacrum, MF_sacral_P1 (23.5 mm posterior) to \
             MF_sacral_P4 (54.3 mm); the uncalibrated midline_sacrum (33.9 mm) is their \
             mean (derived). Lumbar_C_210 has no ligaments: an ESTIMATE",
};

/// Candidate: hip_inferior_mm.
pub const HIP_INFERIOR_MM: ParameterSpec = ParameterSpec {
    knob: Knob::HipInferior,
    name: "hip_inferior_mm",
    unit: "mm",
    meaning: "hip joint centre below the L5/S1 joint centre, upright",
    uncalibrated: 106.0,
    lower: 93.0,
    upper: 123.0,
    source: "plausible_ranges.csv hip_centre_rel_L5S1_y: -106, -93 to -123 mm (DERIVED from \
             Mac-Thiong 2011 pelvic tilt and sacral slope, pelvic thickness 95-120 mm)",
};

/// Candidate: spinous_tip_offset_mm.
pub const SPINOUS_TIP_OFFSET_MM: ParameterSpec = ParameterSpec {
    knob: Knob::SpinousTipOffset,
    name: "spinous_tip_offset_mm",
    unit: "mm",
    meaning: "the L1-L5 spinous tips (midline ligament, fascia and latissimus attachments) \
              posterior of the Christophy multifidus spinous insertions L1..L5_SP_MF, at the \
              same height; the T11 and T12 tips move with L1's",
    uncalibrated: 15.0,
    lower: 15.0,
    upper: 25.0,
    source: "plausible_ranges.csv SSL_lever_arm, method: spinous tip ~15-25 mm beyond the \
             Christophy spinous attachment points (ESTIMATE, POORLY CONSTRAINED; the SSL lever \
             arm 50-75 mm it gives is checked in docs/validation.md)",
};

/// Every candidate examined (issue 6's list); [`PARAMETERS`] are the five calibrated. The hip
/// joint centre and the hip-shoulder length keep their documented means: Table 8.1's equalised
/// points hardly depend on them (calibration RMS 23.0-23.5% over the hip's 8-38 mm, 22.9% at
/// 480 mm against 23.2% at 493 mm; docs/validation.md), so a fit would only push them to a bound.
pub const CANDIDATES: [ParameterSpec; 8] = [
    HIP_ANTERIOR_MM,
    HIP_INFERIOR_MM,
    BODY_MASS_KG,
    UPPER_BODY_COM_ANTERIOR_MM,
    UPPER_BODY_COM_HEIGHT_MM,
    HIP_SHOULDER_LENGTH_MM,
    MIDLINE_SACRAL_POINT_POSTERIOR_MM,
    SPINOUS_TIP_OFFSET_MM,
];

/// The calibrated parameters, in the order of `values` in [`apply`].
pub const PARAMETERS: [ParameterSpec; 5] = [
    BODY_MASS_KG,
    UPPER_BODY_COM_ANTERIOR_MM,
    UPPER_BODY_COM_HEIGHT_MM,
    MIDLINE_SACRAL_POINT_POSTERIOR_MM,
    SPINOUS_TIP_OFFSET_MM,
];

/// The dorsal-sacrum line the midline ligament's sacral point moves on (data frame, mm,
/// +x anterior): Christophy multifidus sacral origins MF_sacral_P1 and MF_sacral_P4.
const SACRAL_LINE_MM: [(f64, f64); 2] = [(-23.5, 12.6), (-54.3, -28.4)];

/// The values recorded in the calibrated reference subject (`fixtures/subjects/reference.toml`,
/// written by `tools/build_reference_subject.py`'s CALIBRATED section), in the order of
/// [`PARAMETERS`]: the result of [`calibrate`] with [`CalibrationOptions::default`] from the
/// uncalibrated subject, rounded to 0.01 (all five lie at a bound of their ranges;
/// docs/validation.md).
pub const CALIBRATED_VALUES: [f64; 5] = [77.0, 25.0, 280.0, 54.3, 25.0];

/// The uncalibrated reference subject's body mass, kg.
pub const UNCALIBRATED_BODY_MASS_KG: f64 = 75.0;
/// The uncalibrated reference subject's weight above L5/S1 (its six masses), lb.
const UNCALIBRATED_WEIGHT_ABOVE_L5S1_LB: f64 = 65.643 + 4.0 * 5.746 + 4.299;

/// The rows of Table 8.1 used to calibrate (lb); the others are predictions.
pub const CALIBRATION_WEIGHTS_LB: [f64; 3] = [0.0, 100.0, 400.0];

/// Whether a row is a calibration row.
pub fn is_calibration_row(weight_lb: f64) -> bool {
    CALIBRATION_WEIGHTS_LB.contains(&weight_lb)
}

fn anatomy(e: AnatomyError) -> ScenarioError {
    ScenarioError::Solver {
        reason: format!("calibrated subject is invalid: {e}"),
    }
}

fn bad(reason: String) -> ScenarioError {
    ScenarioError::Solver { reason }
}

/// Data frame (mm, +x anterior, origin L5/S1) to the subject's frame (in, +x posterior,
/// origin at the hip), given the L5/S1 joint centre in the subject's frame.
fn to_subject(l5s1: Point2, x_ant_mm: f64, y_sup_mm: f64) -> Point2 {
    Point2::new(l5s1.x - x_ant_mm / MM_PER_IN, l5s1.y + y_sup_mm / MM_PER_IN)
}

fn get(d: &SubjectDraft, name: &str) -> Result<Point2, ScenarioError> {
    d.point(name)
        .ok_or_else(|| bad(format!("the base subject has no point {name:?}")))
}

/// The reference subject with the calibrated parameters set to `values` (in the order and
/// units of [`PARAMETERS`]); every value must lie in its plausible range. The base must have
/// the reference subject's named points and masses (`thorax_com`, `midline_sacrum`,
/// `L1..L5_SP_MF`, `L1..L5_SP_tip_est`, mass `head_arms_thorax`).
pub fn apply(base: &Subject, values: &[f64]) -> Result<Subject, ScenarioError> {
    apply_set(base, &PARAMETERS, values, true)
}

/// [`apply`] without the range check: for exploring what a fit outside the plausible ranges
/// would need (never a calibration result).
pub fn apply_unchecked(base: &Subject, values: &[f64]) -> Result<Subject, ScenarioError> {
    apply_set(base, &PARAMETERS, values, false)
}

/// [`apply`] for any set of candidate parameters (each knob at most once); the knobs not in
/// `specs` keep the base's values.
pub fn apply_set(
    base: &Subject,
    specs: &[ParameterSpec],
    values: &[f64],
    check_ranges: bool,
) -> Result<Subject, ScenarioError> {
    if values.len() != specs.len() {
        return Err(bad(format!(
            "{} calibration values given, {} expected",
            values.len(),
            specs.len()
        )));
    }
    if check_ranges {
        for (v, p) in values.iter().zip(specs) {
            if !(p.lower..=p.upper).contains(v) {
                return Err(bad(format!(
                    "{} = {v} {} lies outside its plausible range {}..{}",
                    p.name, p.unit, p.lower, p.upper
                )));
            }
        }
    }
    let value = |k: Knob| {
        specs
            .iter()
            .zip(values)
            .find(|(p, _)| p.knob == k)
            .map(|(_, &v)| v)
    };
    // The L5/S1 joint centre in the base's frame (origin at the base's hip).
    let l5s1 = base.centers_of_rotation()[Level::L5S1];
    // Masses above L5/S1: all the reference subject's masses (thorax and L1-L5 slices).
    let masses: Vec<(String, f64, Point2)> = base
        .masses_above(Level::L5S1)
        .map(|m| {
            (
                m.name.clone(),
                m.weight.0,
                base.point(m.center_of_mass).upright,
            )
        })
        .collect();
    let total_lb: f64 = masses.iter().map(|m| m.1).sum();
    let thorax = base
        .masses()
        .iter()
        .find(|m| m.name == "head_arms_thorax")
        .ok_or_else(|| bad("the base subject has no mass head_arms_thorax".into()))?;
    let thorax_point = base.point(thorax.center_of_mass).name.clone();
    let composite = masses.iter().fold(Vec2::new(0.0, 0.0), |a, m| {
        a + Vec2::new(m.2.x, m.2.y) * (m.1 / total_lb)
    });
    // Composite centre of mass, data frame (mm, +x anterior, from L5/S1).
    let com_now = (
        (l5s1.x - composite.x) * MM_PER_IN,
        (composite.y - l5s1.y) * MM_PER_IN,
    );
    let com_target = (
        value(Knob::UpperBodyComAnterior).unwrap_or(com_now.0),
        value(Knob::UpperBodyComHeight).unwrap_or(com_now.1),
    );
    let target = to_subject(l5s1, com_target.0, com_target.1);
    let com_shift =
        Vec2::new(target.x - composite.x, target.y - composite.y) * (total_lb / thorax.weight.0);
    let sacral = value(Knob::MidlineSacralPoint).map(|post| {
        let t = (-post - SACRAL_LINE_MM[0].0) / (SACRAL_LINE_MM[1].0 - SACRAL_LINE_MM[0].0);
        let y = SACRAL_LINE_MM[0].1 + t * (SACRAL_LINE_MM[1].1 - SACRAL_LINE_MM[0].1);
        to_subject(l5s1, -post, y)
    });
    // The base's body mass, from its masses (the uncalibrated reference carries 75 kg).
    let base_mass_kg = UNCALIBRATED_BODY_MASS_KG * total_lb / UNCALIBRATED_WEIGHT_ABOVE_L5S1_LB;
    let mass_scale = value(Knob::BodyMass).map_or(1.0, |m| m / base_mass_kg);
    // The hip, relative to L5/S1 (data frame), as a move of the base's hip (at the origin).
    // (anterior, superior) of the base's hip from L5/S1.
    let hip_now = (l5s1.x * MM_PER_IN, -l5s1.y * MM_PER_IN);
    let hip = to_subject(
        l5s1,
        value(Knob::HipAnterior).unwrap_or(hip_now.0),
        value(Knob::HipInferior).map_or(hip_now.1, |below| -below),
    );
    let hip_delta = Vec2::new(hip.x, hip.y);
    let tip_offset = value(Knob::SpinousTipOffset);
    let hip_shoulder = value(Knob::HipShoulderLength);

    let mut missing = None;
    let subject = base
        .edit(|d| {
            let mut fail = |e| missing = Some(e);
            match get(d, &thorax_point) {
                Ok(p) => {
                    d.set_point(&thorax_point, p + com_shift);
                }
                Err(e) => return fail(e),
            }
            if let Some(sacral) = sacral
                && !d.set_point("midline_sacrum", sacral)
            {
                return fail(bad(
                    "the base subject has no point \"midline_sacrum\"".into()
                ));
            }
            if let Some(offset) = tip_offset {
                // L1..L5 tips at the offset behind their multifidus insertions, same height;
                // T11 and T12 move with L1's tip.
                let mut l1_move = Vec2::new(0.0, 0.0);
                for k in 1..=5 {
                    let (Ok(mf), Ok(tip)) = (
                        get(d, &format!("L{k}_SP_MF")),
                        get(d, &format!("L{k}_SP_tip_est")),
                    ) else {
                        return fail(bad(format!("the base subject has no L{k} spinous points")));
                    };
                    let new = Point2::new(mf.x + offset / MM_PER_IN, tip.y);
                    if k == 1 {
                        l1_move = new - tip;
                    }
                    d.set_point(&format!("L{k}_SP_tip_est"), new);
                }
                for t in ["T11_SP_tip_est", "T12_SP_tip_est"] {
                    if let Ok(p) = get(d, t) {
                        d.set_point(t, p + l1_move);
                    }
                }
            }
            if mass_scale != 1.0 {
                // Every segment mass and the stated body mass (`[anthropometry]`).
                d.scale_masses(mass_scale);
            }
            if let Some(l) = hip_shoulder {
                d.set_hip_shoulder_length(Inches(l / MM_PER_IN));
            }
            // Point edits are in the base's frame; the hip moves last.
            d.move_hip_joint_centre(hip_delta);
            d.note(&format!(
                "CALIBRATED (lumbar calibrate, calibrate::apply): {}",
                specs
                    .iter()
                    .zip(values)
                    .map(|(p, v)| format!("{} = {v:.2}", p.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        })
        .map_err(anatomy)?;
    if let Some(e) = missing {
        return Err(e);
    }
    Ok(subject)
}

/// The uncalibrated values, in the order of [`PARAMETERS`].
pub fn uncalibrated_values() -> Vec<f64> {
    PARAMETERS.iter().map(|p| p.uncalibrated).collect()
}

/// How to run the fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CalibrationOptions {
    /// Objective evaluations allowed (each runs the three calibration rows: 24 equalised
    /// points).
    pub max_evaluations: usize,
    /// Stop a Nelder-Mead run when the simplex's objective values agree to this.
    pub tolerance: f64,
    /// Where to start, in the order of [`PARAMETERS`] (the uncalibrated values if `None`).
    pub start: Option<Vec<f64>>,
    /// The equalisation protocol ([`Equalisation::within_disc`] by default: the thesis's
    /// centers of reaction lie in the disc).
    pub protocol: Equalisation,
    /// Each range widened about its middle by this factor (1: the plausible ranges). Above
    /// 1 the fit explores what an implausible subject would need; the report flags it and its
    /// values are not a calibration.
    pub range_scale: f64,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        CalibrationOptions {
            max_evaluations: 1500,
            tolerance: 1e-7,
            start: None,
            protocol: Equalisation::within_disc(),
            range_scale: 1.0,
        }
    }
}

/// One calibrated parameter in a report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CalibratedParameter {
    /// Name, with its unit.
    pub name: &'static str,
    /// The fitted value.
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// The uncalibrated value.
    pub uncalibrated: f64,
    /// The plausible range.
    pub range: [f64; 2],
    /// Its source.
    pub source: &'static str,
    /// Whether the value lies within 0.5% of the range's width of an end.
    pub at_bound: bool,
    /// Whether the value lies outside the plausible range (only with `range_scale > 1`: not
    /// a calibration result).
    pub outside_range: bool,
}

/// The relative errors of one row, ours / thesis - 1.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowResidual {
    /// The load, lb.
    pub weight_lb: f64,
    /// Whether the row was used for the fit.
    pub calibration: bool,
    /// Ours.
    pub ours: RowResults,
    /// The thesis's.
    pub thesis: RowResults,
    /// Relative errors: C5, L5, M5, maximum activity.
    pub relative_error: [f64; 4],
    /// Whether every point of the row was equalised.
    pub all_equalised: bool,
    /// How many of its 8 points were equalised (the maxima are over these).
    pub equalised_points: usize,
    /// The largest |L1/L2 center of reaction| of the row (fraction of the disc depth).
    pub max_abs_l1_fraction: f64,
}

/// The result of a fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CalibrationReport {
    /// The parameters.
    pub parameters: Vec<CalibratedParameter>,
    /// The calibration rows (0, 100, 400 lb), heaviest first.
    pub calibration_rows: Vec<RowResidual>,
    /// The prediction rows (25, 50, 200, 300 lb), heaviest first.
    pub prediction_rows: Vec<RowResidual>,
    /// RMS of the 12 relative errors of the calibration rows.
    pub calibration_rms: f64,
    /// RMS of the 16 relative errors of the prediction rows.
    pub prediction_rms: f64,
    /// RMS of the calibration rows with the uncalibrated values.
    pub uncalibrated_calibration_rms: f64,
    /// Objective evaluations spent.
    pub evaluations: usize,
    /// The norm minimised.
    pub norm: &'static str,
}

/// A row's maxima over its equalised points only (Table 8.1 publishes equalised points; a
/// point the protocol cannot equalise has no answer under it). All the points if none is.
pub fn equalised_results(row: &TableRow) -> RowResults {
    // One rule, kept in table_8_1 (it is also what `TableRow::results` holds).
    equalised_maxima(&row.points)
}

/// The relative errors of one row of a subject.
pub fn row_residual(
    subject: &Subject,
    row: &ThesisRow,
    p4: f64,
    p5: f64,
    protocol: &Equalisation,
    solver: &mut PointSolver,
) -> Result<RowResidual, ScenarioError> {
    let r = run_row(subject, row, p4, p5, protocol, solver)?;
    // A residual needs every point: a row with a point that has no solution has none.
    if let Some((p, error)) = r
        .points
        .iter()
        .find_map(|p| Some((p, p.result.outcome.error()?)))
    {
        return Err(ScenarioError::Unsolved {
            weight_lb: row.weight_lb,
            flexion_deg: p.flexion_deg,
            error: error.to_owned(),
        });
    }
    let ours = equalised_results(&r);
    let rel = |a: f64, b: f64| a / b - 1.0;
    Ok(RowResidual {
        weight_lb: row.weight_lb,
        calibration: is_calibration_row(row.weight_lb),
        relative_error: [
            rel(ours.compression_l5s1_lb, r.thesis.compression_l5s1_lb),
            rel(
                ours.ligament_moment_l5s1_inlb,
                r.thesis.ligament_moment_l5s1_inlb,
            ),
            rel(
                ours.muscle_moment_l5s1_inlb,
                r.thesis.muscle_moment_l5s1_inlb,
            ),
            rel(ours.max_activity_psi, r.thesis.max_activity_psi),
        ],
        equalised_points: r.points.iter().filter(|p| p.result.equalised()).count(),
        ours,
        thesis: r.thesis,
        all_equalised: r.all_equalised,
        max_abs_l1_fraction: r
            .points
            .iter()
            .filter_map(|p| p.result.values())
            .map(|v| v.fields.reaction_fraction[0].abs())
            .fold(0.0, f64::max),
    })
}

/// The residuals of every row of Table 8.1 for a subject, heaviest row first.
pub fn residuals(
    subject: &Subject,
    protocol: &Equalisation,
) -> Result<Vec<RowResidual>, ScenarioError> {
    let thesis = thesis_rows();
    let mut solver = PointSolver::new(Start::FullProtocol);
    thesis
        .rows
        .iter()
        .map(|r| row_residual(subject, r, thesis.p4, thesis.p5, protocol, &mut solver))
        .collect()
}

fn rms(rows: &[RowResidual]) -> f64 {
    let v: Vec<f64> = rows.iter().flat_map(|r| r.relative_error).collect();
    (v.iter().map(|e| e * e).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Penalty for a calibration row with a point the equalisation could not equalise.
const NOT_EQUALISED_PENALTY: f64 = 1.0;

/// The objective: the sum of squares of the 12 relative errors of the calibration rows.
#[allow(clippy::too_many_arguments, reason = "private helper of the fit")]
fn objective(
    base: &Subject,
    specs: &[ParameterSpec],
    values: &[f64],
    rows: &[ThesisRow],
    p4: f64,
    p5: f64,
    protocol: &Equalisation,
    solver: &mut PointSolver,
) -> f64 {
    let Ok(subject) = apply_set(base, specs, values, false) else {
        return f64::INFINITY;
    };
    let mut sum = 0.0;
    for row in rows {
        match row_residual(&subject, row, p4, p5, protocol, solver) {
            Ok(r) => {
                sum += r.relative_error.iter().map(|e| e * e).sum::<f64>();
                if !r.all_equalised {
                    sum += NOT_EQUALISED_PENALTY;
                }
            }
            Err(_) => return f64::INFINITY,
        }
    }
    if sum.is_finite() { sum } else { f64::INFINITY }
}

/// The search box: each plausible range widened about its middle by `scale`.
fn search_box(specs: &[ParameterSpec], scale: f64) -> Vec<(f64, f64)> {
    specs
        .iter()
        .map(|p| {
            let (mid, half) = (0.5 * (p.lower + p.upper), 0.5 * (p.upper - p.lower) * scale);
            (mid - half, mid + half)
        })
        .collect()
}

fn from_unit(u: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    u.iter()
        .zip(bounds)
        .map(|(&u, &(lo, hi))| {
            let s = 0.5 * (1.0 - (std::f64::consts::PI * u).cos());
            (lo + s * (hi - lo)).clamp(lo, hi)
        })
        .collect()
}

fn to_unit(x: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    x.iter()
        .zip(bounds)
        .map(|(&x, &(lo, hi))| {
            let s = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
            (1.0 - 2.0 * s).acos() / std::f64::consts::PI
        })
        .collect()
}

/// Nelder-Mead (standard coefficients) from `x0` with initial step `step` in every
/// coordinate. Returns the best point, its value and the evaluations spent.
fn nelder_mead(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    max_evaluations: usize,
    tolerance: f64,
) -> (Vec<f64>, f64, usize) {
    let n = x0.len();
    let mut evals = 0usize;
    let mut eval = |x: &[f64], evals: &mut usize| {
        *evals += 1;
        f(x)
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let v0 = eval(x0, &mut evals);
    simplex.push((x0.to_vec(), v0));
    for i in 0..n {
        let mut x = x0.to_vec();
        // Step towards the middle of the unit interval so the first simplex spans the box.
        x[i] += if x[i] > 0.5 { -step } else { step };
        let v = eval(&x, &mut evals);
        simplex.push((x, v));
    }
    while evals < max_evaluations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (best, worst) = (simplex[0].1, simplex[n].1);
        if (worst - best).abs() <= tolerance * (1e-12 + best.abs()) + 1e-14 {
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|(x, _)| x[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n)
                .map(|j| centroid[j] + t * (simplex[n].0[j] - centroid[j]))
                .collect()
        };
        let xr = along(-1.0);
        let fr = eval(&xr, &mut evals);
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = eval(&xe, &mut evals);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr < simplex[n].1 {
                let xc = along(-0.5);
                let fc = eval(&xc, &mut evals);
                (xc, fc)
            } else {
                let xc = along(0.5);
                let fc = eval(&xc, &mut evals);
                (xc, fc)
            };
            if fc < simplex[n].1.min(fr) {
                simplex[n] = (xc, fc);
            } else {
                let x_best = simplex[0].0.clone();
                for item in simplex.iter_mut().skip(1) {
                    let xs: Vec<f64> = (0..n)
                        .map(|j| x_best[j] + 0.5 * (item.0[j] - x_best[j]))
                        .collect();
                    let v = eval(&xs, &mut evals);
                    *item = (xs, v);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (x, v) = simplex.swap_remove(0);
    (x, v, evals)
}

/// Fits the parameters to the calibration rows and reports the fit on every row.
pub fn calibrate(
    base: &Subject,
    options: &CalibrationOptions,
) -> Result<CalibrationReport, ScenarioError> {
    calibrate_set(base, &PARAMETERS, options)
}

/// [`calibrate`] for any set of candidate parameters (`options.start`, if given, has one
/// value per parameter).
pub fn calibrate_set(
    base: &Subject,
    specs: &[ParameterSpec],
    options: &CalibrationOptions,
) -> Result<CalibrationReport, ScenarioError> {
    let thesis = thesis_rows();
    let (p4, p5) = (thesis.p4, thesis.p5);
    let rows: Vec<ThesisRow> = thesis
        .rows
        .iter()
        .copied()
        .filter(|r| is_calibration_row(r.weight_lb))
        .collect();
    let protocol = options.protocol;
    if !(options.range_scale.is_finite() && options.range_scale > 0.0) {
        return Err(bad(format!(
            "range_scale must be positive, not {}",
            options.range_scale
        )));
    }
    let bounds = search_box(specs, options.range_scale);
    let mut solver = PointSolver::new(Start::FullProtocol);
    let mut f = |u: &[f64]| {
        objective(
            base,
            specs,
            &from_unit(u, &bounds),
            &rows,
            p4,
            p5,
            &protocol,
            &mut solver,
        )
    };
    let start: Vec<f64> = match &options.start {
        Some(v) if specs.len() == v.len() => v.clone(),
        Some(v) => {
            return Err(bad(format!(
                "{} start values given for {} parameters",
                v.len(),
                specs.len()
            )));
        }
        None => specs.iter().map(|p| p.uncalibrated).collect(),
    };
    let mut u = to_unit(&start, &bounds);
    let mut best = f(&u);
    let mut evaluations = 1;
    let mut step = 0.25;
    while evaluations < options.max_evaluations {
        let (x, v, used) = nelder_mead(
            &mut f,
            &u,
            step,
            options.max_evaluations - evaluations,
            options.tolerance,
        );
        evaluations += used;
        let improved = v < best * (1.0 - 1e-6);
        if v < best {
            best = v;
            u = x;
        }
        if !improved {
            break;
        }
        step = (step * 0.5).max(0.02);
    }
    let values = from_unit(&u, &bounds);
    report_set(base, specs, &values, &protocol, evaluations)
}

/// The report for given parameter values (the fit's result or any other).
pub fn report(
    base: &Subject,
    values: &[f64],
    protocol: &Equalisation,
    evaluations: usize,
) -> Result<CalibrationReport, ScenarioError> {
    report_set(base, &PARAMETERS, values, protocol, evaluations)
}

/// [`report`] for any set of candidate parameters.
pub fn report_set(
    base: &Subject,
    specs: &[ParameterSpec],
    values: &[f64],
    protocol: &Equalisation,
    evaluations: usize,
) -> Result<CalibrationReport, ScenarioError> {
    let subject = apply_set(base, specs, values, false)?;
    let all = residuals(&subject, protocol)?;
    let uncalibrated: Vec<f64> = specs.iter().map(|p| p.uncalibrated).collect();
    let uncal = apply_set(base, specs, &uncalibrated, false)?;
    let uncal_rows: Vec<RowResidual> = residuals(&uncal, protocol)?
        .into_iter()
        .filter(|r| r.calibration)
        .collect();
    let (calibration_rows, prediction_rows): (Vec<_>, Vec<_>) =
        all.into_iter().partition(|r| r.calibration);
    Ok(CalibrationReport {
        parameters: specs
            .iter()
            .zip(values)
            .map(|(p, &v)| CalibratedParameter {
                name: p.name,
                value: v,
                unit: p.unit,
                uncalibrated: p.uncalibrated,
                range: [p.lower, p.upper],
                source: p.source,
                at_bound: (v - p.lower).abs().min((p.upper - v).abs())
                    <= 0.005 * (p.upper - p.lower),
                outside_range: v < p.lower || v > p.upper,
            })
            .collect(),
        calibration_rms: rms(&calibration_rows),
        prediction_rms: rms(&prediction_rows),
        uncalibrated_calibration_rms: rms(&uncal_rows),
        calibration_rows,
        prediction_rows,
        evaluations,
        norm: "sum of squares of the 12 relative errors (ours/thesis - 1) of C5, L5, M5 and the \
               maximum activity on the 0, 100 and 400 lb rows; +1 per row with a point not \
               equalised",
    })
}

impl fmt::Display for CalibrationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Calibrated parameters (fit to the 0, 100, 400 lb rows of Table 8.1)"
        )?;
        writeln!(
            f,
            "  {:<36} {:>9} {:>9}  {:<15} source",
            "parameter", "value", "uncal.", "range"
        )?;
        for p in &self.parameters {
            writeln!(
                f,
                "  {:<36} {:>9.2} {:>9.2}  {:<15} {}{}",
                p.name,
                p.value,
                p.uncalibrated,
                format!("{}..{}", p.range[0], p.range[1]),
                if p.outside_range {
                    "[OUTSIDE THE PLAUSIBLE RANGE: not a result] "
                } else if p.at_bound {
                    "[AT BOUND] "
                } else {
                    ""
                },
                p.source
            )?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "  {:>6} {:<11} {:>16} {:>16} {:>16} {:>14}  eq. max|f1|",
            "lb", "row", "C5 (thesis)", "L5 (thesis)", "M5 (thesis)", "act (thesis)"
        )?;
        let mut rows: Vec<&RowResidual> = self
            .calibration_rows
            .iter()
            .chain(&self.prediction_rows)
            .collect();
        rows.sort_by(|a, b| b.weight_lb.total_cmp(&a.weight_lb));
        for r in rows {
            let cell = |ours: f64, thesis: f64, e: f64| {
                format!("{ours:.0}/{thesis:.0} {:+.0}%", 100.0 * e)
            };
            writeln!(
                f,
                "  {:>6} {:<11} {:>16} {:>16} {:>16} {:>14}  {}/8 {:.2}",
                r.weight_lb,
                if r.calibration {
                    "calibration"
                } else {
                    "prediction"
                },
                cell(
                    r.ours.compression_l5s1_lb,
                    r.thesis.compression_l5s1_lb,
                    r.relative_error[0]
                ),
                cell(
                    r.ours.ligament_moment_l5s1_inlb,
                    r.thesis.ligament_moment_l5s1_inlb,
                    r.relative_error[1]
                ),
                cell(
                    r.ours.muscle_moment_l5s1_inlb,
                    r.thesis.muscle_moment_l5s1_inlb,
                    r.relative_error[2]
                ),
                format!(
                    "{:.1}/{:.1} {:+.0}%",
                    r.ours.max_activity_psi,
                    r.thesis.max_activity_psi,
                    100.0 * r.relative_error[3]
                ),
                r.equalised_points,
                r.max_abs_l1_fraction
            )?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "RMS relative error: calibration rows {:.1}% (uncalibrated {:.1}%), prediction rows \
             {:.1}%; {} evaluations",
            100.0 * self.calibration_rms,
            100.0 * self.uncalibrated_calibration_rms,
            100.0 * self.prediction_rms,
            self.evaluations
        )?;
        writeln!(
            f,
            "(eq.: points equalised within the protocol's bracket; maxima over those)"
        )?;
        write!(f, "norm: {}", self.norm)
    }
}
