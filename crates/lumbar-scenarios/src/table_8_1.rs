//! Table 8.1 (section 8.5): stress-equalised lifts of 0 to 400 lb at flexion 0, 10, ..., 70
//! degrees, each row with the table's P1, P2, P3 and ALPHA_0 (P4 = P5 = 1, no T_LIM).

use lumbar_anatomy::{Level, Subject};
use lumbar_geom::{Angle, Pounds};
use lumbar_statics::Weights;
use serde::{Deserialize, Serialize};

use crate::equalise::{Equalisation, EqualisedPoint, equalise};
use crate::error::ScenarioError;
use crate::response::{PointFields, PreparedPosture, Responder};

/// The thesis's Table 8.1, transcribed in `fixtures/thesis/table_8_1.toml`.
pub const THESIS_TABLE_8_1: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/thesis/table_8_1.toml"
));

/// The flexion angles of the table, degrees (figure 5.20's eight images).
pub const FLEXION_DEG: [f64; 8] = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0];

/// The published results of one row (maxima over the angles).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RowResults {
    /// C5, the largest compression at L5/S1, lb.
    pub c5_lb: f64,
    /// L5, the largest ligament moment at L5/S1 (extension, as a magnitude), in·lb.
    pub l5_inlb: f64,
    /// M5, the largest muscle moment at L5/S1 (extension, as a magnitude), in·lb.
    pub m5_inlb: f64,
    /// The largest group activity, psi.
    pub max_activity_psi: f64,
}

/// One row of the thesis's table: inputs and published results.
#[derive(Copy, Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThesisRow {
    /// The load lifted, lb.
    pub weight_lb: f64,
    /// P1.
    pub p1: f64,
    /// P2.
    pub p2: f64,
    /// P3.
    pub p3: f64,
    /// ALPHA_0, degrees.
    pub alpha0_deg: f64,
    /// Published C5, lb.
    pub c5_lb: f64,
    /// Published L5, in·lb.
    pub l5_inlb: f64,
    /// Published M5, in·lb.
    pub m5_inlb: f64,
    /// Published maximum activity, psi.
    pub max_activity_psi: f64,
}

impl ThesisRow {
    /// The published results.
    pub fn results(&self) -> RowResults {
        RowResults {
            c5_lb: self.c5_lb,
            l5_inlb: self.l5_inlb,
            m5_inlb: self.m5_inlb,
            max_activity_psi: self.max_activity_psi,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ThesisTable {
    #[allow(dead_code, reason = "documentation in the file")]
    source: String,
    p4: f64,
    p5: f64,
    row: Vec<ThesisRow>,
}

/// The rows of Table 8.1 as published, heaviest first (the thesis's order), with P4 and P5.
pub fn thesis_rows() -> (Vec<ThesisRow>, f64, f64) {
    let t: ThesisTable = toml::from_str(THESIS_TABLE_8_1)
        .unwrap_or_else(|e| unreachable!("the transcription is valid TOML: {e}"));
    (t.row, t.p4, t.p5)
}

/// One equalised point of a row, in the JSON shape of `lumbar reproduce table-8-1`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TablePoint {
    /// The flexion angle, degrees.
    pub flexion_deg: f64,
    /// Whether the spread C5/C1 - 1 reached 20% +/- 0.05%.
    pub equalised: bool,
    /// Whether the L1/L2 center of reaction lies within the thesis's +/-0.4.
    pub within_thesis_range: bool,
    /// The spread reached.
    pub spread: f64,
    /// The point's fields.
    #[serde(flatten)]
    pub fields: PointFields,
    /// The objective of eq. 7.1 at the optimum.
    pub objective: f64,
    /// QP solves spent on the point (scan and root finding).
    pub qp_solves: usize,
}

impl TablePoint {
    fn new(flexion_deg: f64, p: &EqualisedPoint) -> Self {
        TablePoint {
            flexion_deg,
            equalised: p.equalised,
            within_thesis_range: p.within_thesis_range,
            spread: p.spread,
            fields: PointFields::new(&p.response.reaction_fraction, &p.response.evaluation),
            objective: p.response.objective,
            qp_solves: p.qp_solves,
        }
    }
}

/// One reproduced row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TableRow {
    /// The load lifted, lb.
    pub weight_lb: f64,
    /// P1.
    pub p1: f64,
    /// P2.
    pub p2: f64,
    /// P3.
    pub p3: f64,
    /// ALPHA_0, degrees.
    pub alpha0_deg: f64,
    /// Our maxima over the angles whose point was equalised ([`equalised_maxima`]).
    #[serde(flatten)]
    pub results: RowResults,
    /// The thesis's.
    pub thesis: RowResults,
    /// Whether every point of the row was equalised.
    pub all_equalised: bool,
    /// The eight points, 0 to 70 degrees.
    pub points: Vec<TablePoint>,
}

/// The reproduced table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// The rows, in the thesis's order.
    pub rows: Vec<TableRow>,
}

/// The maxima over the angles of one row's points.
pub fn row_results(points: &[TablePoint]) -> RowResults {
    let max =
        |f: &dyn Fn(&TablePoint) -> f64| points.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let l5 = Level::L5S1.index();
    RowResults {
        c5_lb: max(&|p| p.fields.compression_lb[l5]),
        l5_inlb: max(&|p| -p.fields.ligament_moment_inlb[l5]),
        m5_inlb: max(&|p| -p.fields.muscle_moment_inlb[l5]),
        max_activity_psi: max(&|p| {
            p.fields
                .activity_psi
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        }),
    }
}

/// The row's maxima over its equalised points (the thesis's maxima are over equalised
/// lifts); over all points if none was equalised, which `all_equalised = false` flags.
pub fn equalised_maxima(points: &[TablePoint]) -> RowResults {
    let equalised: Vec<TablePoint> = points.iter().filter(|p| p.equalised).cloned().collect();
    if equalised.is_empty() {
        row_results(points)
    } else {
        row_results(&equalised)
    }
}

/// Runs one row of the table on a subject.
pub fn run_row(
    subject: &Subject,
    row: &ThesisRow,
    p4: f64,
    p5: f64,
    protocol: &Equalisation,
    responder: &mut Responder,
) -> Result<TableRow, ScenarioError> {
    let weights = Weights::new([row.p1, row.p2, row.p3, p4, p5])?;
    let load = Pounds(row.weight_lb);
    let mut points = Vec::with_capacity(FLEXION_DEG.len());
    for &deg in &FLEXION_DEG {
        let prepared = PreparedPosture::new(
            subject,
            Angle::from_degrees(row.alpha0_deg),
            Angle::from_degrees(deg),
        )?;
        let p = equalise(responder, &prepared, load, &weights, None, protocol)?;
        points.push(TablePoint::new(deg, &p));
    }
    Ok(TableRow {
        weight_lb: row.weight_lb,
        p1: row.p1,
        p2: row.p2,
        p3: row.p3,
        alpha0_deg: row.alpha0_deg,
        results: equalised_maxima(&points),
        thesis: row.results(),
        all_equalised: points.iter().all(|p| p.equalised),
        points,
    })
}

/// Runs the whole table on a subject.
pub fn run(subject: &Subject, protocol: &Equalisation) -> Result<Table, ScenarioError> {
    let (rows, p4, p5) = thesis_rows();
    let mut responder = Responder::new();
    let rows = rows
        .iter()
        .map(|r| run_row(subject, r, p4, p5, protocol, &mut responder))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Table { rows })
}
