//! points.csv and points.json: one row per grid point, each load row formatted on the thread
//! that computed it and appended to the files in load order as soon as it is the next one
//! (`Sink`), the files written atomically.

use std::io::Write as _;

use lumbar_anatomy::Subject;
use lumbar_geom::si::{Quantity, UnitSystem};
use lumbar_scenarios::forces::{muscle_names, strand_names};
use lumbar_scenarios::point::PointStatus;
use lumbar_scenarios::response::describe;
use lumbar_scenarios::scenario::Reaction;
#[cfg(test)]
use lumbar_scenarios::sweep::SweepRun;
use lumbar_scenarios::sweep::{Alpha0, Axis, Start, SweepPoint, SweepSpec};
use lumbar_scenarios::units::{Fields, FieldsOrNull, ForceFields, Named, columns, force_columns};
#[cfg(test)]
use rayon::prelude::*;
use serde::Serialize;

use super::args::{GivenLoads, LoadUnit};
use crate::io::csv_quote;

/// The inputs, written at the head of points.json, in the output's units.
#[derive(Serialize)]
pub(super) struct Header<'a> {
    subject: &'a str,
    #[serde(flatten)]
    loads: NamedAxis,
    /// The loads as given with --loads-kg or --loads-n.
    #[serde(flatten)]
    given_loads: Option<NamedAxis>,
    angles_deg: &'a Axis,
    alpha0: &'a Alpha0,
    weights: [f64; 5],
    #[serde(flatten)]
    t_lim: NamedOrNull,
    reaction: &'a Reaction,
    start: Start,
    /// Whether every point held K <= K_max (`--enforce-max-stress`).
    enforce_max_stress: bool,
    counts: std::collections::BTreeMap<PointStatus, usize>,
    qp_solves: usize,
    /// The names of the points' `muscle_tension` and `strand_tension` entries, in order.
    muscle_names: Vec<String>,
    strand_names: Vec<String>,
    #[serde(flatten)]
    max_stress: Named7,
}

/// Each group's maximum stress as `max_stress_psi` or `max_stress_kpa`.
struct Named7 {
    name: String,
    values: [f64; 7],
}

impl Serialize for Named7 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap as _;
        let mut map = s.serialize_map(Some(1))?;
        map.serialize_entry(&self.name, &self.values)?;
        map.end()
    }
}

/// An axis under its unit-carrying name (`loads_lb`, `loads_n`, `loads_kg`):
/// `{from, to, step, count}`.
struct NamedAxis {
    name: String,
    from: f64,
    to: f64,
    step: f64,
    count: usize,
}

impl NamedAxis {
    /// The axis, its numbers scaled by `f` (a unit conversion).
    fn new(name: String, axis: &Axis, f: impl Fn(f64) -> f64) -> Self {
        NamedAxis {
            name,
            from: f(axis.from()),
            to: f(axis.to()),
            step: f(axis.step()),
            count: axis.len(),
        }
    }

    /// The load axis in the output's units (`loads_lb` or `loads_n`), and the loads as given
    /// in kg or N when that is another field (with --loads-n in SI, `loads_n` is the given
    /// axis itself).
    fn loads(
        lb: &Axis,
        units: UnitSystem,
        given: Option<&GivenLoads>,
    ) -> (NamedAxis, Option<NamedAxis>) {
        let name = Quantity::Force.field("loads", units);
        match given {
            Some(g) if g.unit == LoadUnit::N && units == UnitSystem::Si => {
                (NamedAxis::new(name, &g.axis, |x| x), None)
            }
            Some(g) => (
                NamedAxis::new(name, lb, |x| Quantity::Force.convert(units, x)),
                Some(NamedAxis::new(
                    format!("loads_{}", g.unit.suffix()),
                    &g.axis,
                    |x| x,
                )),
            ),
            None => (
                NamedAxis::new(name, lb, |x| Quantity::Force.convert(units, x)),
                None,
            ),
        }
    }
}

impl Serialize for NamedAxis {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap as _;
        #[derive(Serialize)]
        struct Numbers {
            from: f64,
            to: f64,
            step: f64,
            count: usize,
        }
        let mut map = s.serialize_map(Some(1))?;
        map.serialize_entry(
            &self.name,
            &Numbers {
                from: self.from,
                to: self.to,
                step: self.step,
                count: self.count,
            },
        )?;
        map.end()
    }
}

/// A point's load: the output's `load_lb` or `load_n`, and the load as given in kg or N when
/// that is another field (with --loads-n in SI, `load_n` is the given value itself).
fn load_fields(
    p: &SweepPoint,
    i: usize,
    units: UnitSystem,
    given: Option<&GivenLoads>,
) -> (Named, Option<Named>) {
    let mut load = Named::new("load", Quantity::Force, units, p.load_lb);
    let Some(g) = given else {
        return (load, None);
    };
    let value = g.axis.value(i);
    if g.unit == LoadUnit::N && units == UnitSystem::Si {
        load.value = value;
        return (load, None);
    }
    (
        load,
        Some(Named {
            name: format!("load_{}", g.unit.suffix()),
            value,
        }),
    )
}

/// An optional force under its unit-carrying name, `null` when absent.
struct NamedOrNull {
    name: String,
    value: Option<f64>,
}

impl Serialize for NamedOrNull {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap as _;
        let mut map = s.serialize_map(Some(1))?;
        map.serialize_entry(&self.name, &self.value)?;
        map.end()
    }
}

impl<'a> Header<'a> {
    pub(super) fn new(
        spec: &'a SweepSpec,
        (subject, name): (&Subject, &'a str),
        (counts, qp_solves): ([usize; 5], usize),
        units: UnitSystem,
        given: Option<&GivenLoads>,
    ) -> Self {
        let w = &spec.weights;
        let (loads, given_loads) = NamedAxis::loads(&spec.loads_lb, units, given);
        Header {
            loads,
            given_loads,
            subject: name,
            muscle_names: muscle_names(subject),
            strand_names: strand_names(subject),
            max_stress: Named7 {
                name: Quantity::Stress.field("max_stress", units),
                values: subject
                    .max_stress()
                    .per_group_psi()
                    .0
                    .map(|x| Quantity::Stress.convert(units, x)),
            },
            angles_deg: &spec.angles_deg,
            alpha0: &spec.alpha0,
            weights: [w.p1, w.p2, w.p3, w.p4, w.p5],
            t_lim: NamedOrNull {
                name: Quantity::Force.field("t_lim", units),
                value: spec.t_lim.map(|t| Quantity::Force.convert(units, t.0)),
            },
            reaction: &spec.reaction,
            start: spec.start,
            enforce_max_stress: spec.enforce_max_stress,
            counts: PointStatus::ALL.into_iter().zip(counts).collect(),
            qp_solves,
        }
    }
}

pub(super) fn json_text<T: Serialize>(value: &T) -> String {
    // Plain data with string keys and finite numbers serialises.
    serde_json::to_string(value).unwrap_or_else(|e| unreachable!("serialisable: {e}"))
}

/// One point in points.json: every key present, null where the point has no value; numbers
/// and names in the output's units.
#[derive(Serialize)]
struct JsonPoint<'a> {
    #[serde(flatten)]
    load: Named,
    /// The load as given with --loads-kg or --loads-n.
    #[serde(flatten)]
    given_load: Option<Named>,
    flexion_deg: f64,
    alpha0_deg: f64,
    status: PointStatus,
    error: Option<&'a str>,
    within_thesis_range: Option<bool>,
    spread: Option<f64>,
    #[serde(flatten)]
    fields: FieldsOrNull,
    objective: Option<f64>,
    active_constraints: Option<Vec<String>>,
    qp_solves: usize,
    from_neighbour: bool,
    #[serde(flatten)]
    forces: ForceFields,
    warnings: Option<Vec<String>>,
}

/// A point's forces and its warnings (groups above their maximum stress), in `units`.
fn forces_of(
    p: &SweepPoint,
    subject: &Subject,
    units: UnitSystem,
) -> (ForceFields, Option<Vec<String>>) {
    let forces = p.result.values().map(|v| v.forces(subject));
    let warnings = forces.as_ref().map(|f| {
        f.over_max_stress()
            .iter()
            .map(|o| o.message(units))
            .collect()
    });
    (ForceFields::new(forces.as_ref(), units, false), warnings)
}

/// What both files write of a point, computed once for both: its forces and warnings in the
/// output's units, and the names of its active constraints.
struct PointText {
    forces: ForceFields,
    warnings: Option<Vec<String>>,
    active: Option<Vec<String>>,
}

impl PointText {
    fn of(p: &SweepPoint, subject: &Subject, units: UnitSystem) -> Self {
        let (forces, warnings) = forces_of(p, subject, units);
        PointText {
            forces,
            warnings,
            active: p
                .result
                .values()
                .map(|v| v.active.iter().map(|&k| describe(k)).collect()),
        }
    }
}

/// Point `p` of load `i`.
fn json_point<'a>(
    (i, p): (usize, &'a SweepPoint),
    text: PointText,
    units: UnitSystem,
    given: Option<&GivenLoads>,
) -> JsonPoint<'a> {
    let v = p.result.outcome.values();
    let (load, given_load) = load_fields(p, i, units, given);
    JsonPoint {
        forces: text.forces,
        warnings: text.warnings,
        load,
        given_load,
        flexion_deg: p.flexion_deg,
        alpha0_deg: p.alpha0_deg,
        status: p.result.outcome.status(),
        error: p.result.outcome.error(),
        within_thesis_range: v.map(|v| v.within_thesis_range),
        spread: v.and_then(|v| v.spread),
        fields: FieldsOrNull::new(v.map(|v| &v.fields), units),
        objective: v.map(|v| v.objective),
        active_constraints: text.active,
        qp_solves: p.result.qp_solves,
        from_neighbour: p.result.from_neighbour,
    }
}

/// How the rows are formatted: for which subject, in which units, with the loads as given.
#[derive(Clone, Copy)]
pub(super) struct RowFormat<'a> {
    pub(super) subject: &'a Subject,
    pub(super) units: UnitSystem,
    pub(super) given: Option<&'a GivenLoads>,
    /// Points in the grid: the grid's last point is the one JSON point with no comma after it.
    pub(super) total: usize,
}

impl RowFormat<'_> {
    /// Appends load row `i`'s lines of points.csv to `csv` and its points of points.json to
    /// `json`.
    pub(super) fn row(&self, i: usize, row: &[SweepPoint], csv: &mut Vec<u8>, json: &mut Vec<u8>) {
        let n = row.len();
        for (j, p) in row.iter().enumerate() {
            let text = PointText::of(p, self.subject, self.units);
            csv_point(csv, (i, p), &text, self.subject, self.given);
            // Plain data with string keys and finite numbers serialises.
            let _ = serde_json::to_writer(
                &mut *json,
                &json_point((i, p), text, self.units, self.given),
            );
            if i * n + j + 1 < self.total {
                json.extend_from_slice(b",\n");
            }
        }
    }
}

/// The rows of a collected grid, one string per load row: the reference the streamed rows are
/// tested against.
#[cfg(test)]
pub(super) fn json_rows(
    run: &SweepRun,
    subject: &Subject,
    units: UnitSystem,
    given: Option<&GivenLoads>,
) -> Vec<Vec<u8>> {
    let n = run.angles_deg.len();
    let total = run.points.len();
    run.points
        .par_chunks(n.max(1))
        .enumerate()
        .map(|(i, row)| {
            let mut s = Vec::with_capacity(row.len() * 1500);
            for (j, p) in row.iter().enumerate() {
                // Plain data with string keys and finite numbers serialises.
                let text = PointText::of(p, subject, units);
                let _ = serde_json::to_writer(&mut s, &json_point((i, p), text, units, given));
                if i * n + j + 1 < total {
                    s.extend_from_slice(b",\n");
                }
            }
            s
        })
        .collect()
}

/// points.csv's header: the columns of `lumbar reproduce`'s CSV, plus the sweep's, in the
/// output's units; last, the load as given with --loads-kg or --loads-n (`load_kg`, or
/// `load_n` in the thesis's units).
pub(crate) fn csv_header(
    subject: &Subject,
    units: UnitSystem,
    given: Option<&GivenLoads>,
) -> String {
    let mut h: Vec<String> = vec![Quantity::Force.field("load", units)];
    h.extend(
        [
            "flexion_deg",
            "alpha0_deg",
            "status",
            "error",
            "within_thesis_range",
            "spread",
        ]
        .map(String::from),
    );
    h.extend(columns(units));
    h.extend(
        [
            "objective",
            "active_constraints",
            "qp_solves",
            "from_neighbour",
        ]
        .map(String::from),
    );
    h.extend(force_columns(subject, units));
    h.push("warnings".into());
    if let Some(g) = given.filter(|g| !(g.unit == LoadUnit::N && units == UnitSystem::Si)) {
        h.push(format!("load_{}", g.unit.suffix()));
    }
    h.join(",") + "\n"
}

/// Appends a number as JSON writes it (shortest round-trip digits, exponent for very small or
/// large values): the CSV and the JSON carry the same text for the same number.
fn number(s: &mut Vec<u8>, x: f64) {
    // Writing a finite f64 into a Vec cannot fail.
    let _ = serde_json::to_writer(&mut *s, &x);
}

/// Point `p` of load `i`.
fn csv_point(
    s: &mut Vec<u8>,
    (i, p): (usize, &SweepPoint),
    text: &PointText,
    subject: &Subject,
    given: Option<&GivenLoads>,
) {
    let units = text.forces.units;
    let (load, given_load) = load_fields(p, i, units, given);
    for x in [load.value, p.flexion_deg, p.alpha0_deg] {
        number(s, x);
        s.push(b',');
    }
    s.extend_from_slice(p.result.outcome.status().name().as_bytes());
    s.push(b',');
    if let Some(e) = p.result.outcome.error() {
        s.extend_from_slice(csv_quote(e).as_bytes());
    }
    match p.result.outcome.values() {
        Some(v) => {
            let _ = write!(s, ",{},", v.within_thesis_range);
            if let Some(x) = v.spread {
                number(s, x);
            }
            for arr in Fields::new(&v.fields, units).arrays() {
                for &x in arr {
                    s.push(b',');
                    number(s, x);
                }
            }
            s.push(b',');
            number(s, v.objective);
            let active = text.active.as_deref().unwrap_or_default();
            let _ = write!(s, ",{}", csv_quote(&active.join("; ")));
        }
        // within_thesis_range, spread, 47 fields, objective, active_constraints: empty.
        None => s.extend_from_slice(",".repeat(2 + 47 + 2).as_bytes()),
    }
    let _ = write!(s, ",{},{}", p.result.qp_solves, p.result.from_neighbour);
    match text.forces.arrays() {
        Some(arrays) => {
            for &x in arrays.iter().flat_map(|a| a.iter()) {
                s.push(b',');
                number(s, x);
            }
        }
        None => {
            let n = 14 + subject.muscles().len() + subject.strands().len();
            s.extend_from_slice(",".repeat(n).as_bytes());
        }
    }
    s.push(b',');
    if let Some(w) = text.warnings.as_ref().filter(|w| !w.is_empty()) {
        s.extend_from_slice(csv_quote(&w.join("; ")).as_bytes());
    }
    if let Some(g) = given_load {
        s.push(b',');
        number(s, g.value);
    }
    s.push(b'\n');
}

/// The CSV rows of a collected grid, one string per load row (see [`json_rows`]).
#[cfg(test)]
pub(super) fn csv_rows(
    run: &SweepRun,
    subject: &Subject,
    units: UnitSystem,
    given: Option<&GivenLoads>,
) -> Vec<Vec<u8>> {
    run.points
        .par_chunks(run.angles_deg.len().max(1))
        .enumerate()
        .map(|(i, row)| {
            let mut s = Vec::with_capacity(row.len() * 1100);
            for p in row {
                let text = PointText::of(p, subject, units);
                csv_point(&mut s, (i, p), &text, subject, given);
            }
            s
        })
        .collect()
}
