//! Scenario files (TOML, schema 1): a subject, loads, angles, ALPHA_0, weights, an optional
//! ligament limit and the centers of reaction, as cases run one after another. Every
//! scenario of the thesis is one file under `fixtures/scenarios/`; copy one to make your own.
//! The schema is documented in `docs/cli.md`.

use lumbar_anatomy::{PerLevel, Subject};
use lumbar_geom::{Angle, Pounds};
use lumbar_statics::Weights;
use serde::{Deserialize, Serialize};

use crate::equalise::{Equalisation, equalise};
use crate::error::ScenarioError;
use crate::response::{PointFields, PreparedPosture, Responder};

/// How the centers of reaction are chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Reaction {
    /// Fixed fractions of the disc depth from the disc centre, positive anterior, L1/L2 first.
    Fractions([f64; 5]),
    /// The Table 8.1 protocol (section 8.5): L5/S1 at +0.4, L1/L2 found so that C5/C1 - 1 is
    /// 20% +/- 0.05%, the levels between interpolated.
    Equalise(Equalisation),
}

/// One case: a set of flexion angles with the same inputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// A label for output (e.g. "P3 = 0.19").
    #[serde(default)]
    pub label: String,
    /// The flexion angles, degrees.
    pub flexion_deg: Vec<f64>,
    /// The load in the hands, lb (default: the scenario's).
    pub load_lb: Option<f64>,
    /// ALPHA_0, degrees (default: the scenario's).
    pub alpha0_deg: Option<f64>,
    /// P1..P5 (default: the scenario's).
    pub weights: Option<[f64; 5]>,
    /// T_LIM, lb; `t_lim_lb = 0` is not allowed, leave it out for no limit (default: the
    /// scenario's).
    pub t_lim_lb: Option<f64>,
    /// Set to true to drop the scenario's T_LIM in this case.
    #[serde(default)]
    pub no_t_lim: bool,
    /// The centers of reaction (default: the scenario's).
    pub reaction: Option<Reaction>,
}

/// A scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The schema, 1.
    pub schema: u32,
    /// The scenario's name.
    pub name: String,
    /// What it reproduces or explores.
    #[serde(default)]
    pub description: String,
    /// Where its inputs come from (thesis section, or a choice documented in
    /// docs/thesis-gaps.md).
    pub source: String,
    /// The subject file, relative to the scenario file; absent for the built-in reference
    /// subject.
    pub subject: Option<String>,
    /// The load in the hands, lb.
    pub load_lb: f64,
    /// ALPHA_0, degrees.
    pub alpha0_deg: f64,
    /// P1..P5.
    pub weights: [f64; 5],
    /// T_LIM, lb, if any.
    pub t_lim_lb: Option<f64>,
    /// The centers of reaction.
    pub reaction: Reaction,
    /// The cases, run in order (none if the file has a `[sweep]` section instead).
    #[serde(default)]
    pub case: Vec<Case>,
    /// A grid of loads x angles for `lumbar sweep --scenario` (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<crate::sweep::SweepSection>,
}

impl Scenario {
    /// Parses a scenario file; errors carry the TOML line and column.
    pub fn from_toml_str(text: &str) -> Result<Scenario, ScenarioError> {
        let s: Scenario =
            toml::from_str(text).map_err(|e| ScenarioError::Scenario(e.to_string()))?;
        if s.schema != 1 {
            return Err(ScenarioError::Scenario(format!(
                "`schema` is {}; this version reads schema 1",
                s.schema
            )));
        }
        if s.case.is_empty() && s.sweep.is_none() {
            return Err(ScenarioError::Scenario(
                "no `[[case]]` and no `[sweep]`: give one at least".into(),
            ));
        }
        for (i, c) in s.case.iter().enumerate() {
            if c.flexion_deg.is_empty() {
                return Err(ScenarioError::Scenario(format!(
                    "case[{i}].flexion_deg is empty"
                )));
            }
        }
        // An equalisation protocol's numbers (found by the scenario_toml fuzz target: a scan of
        // 2^64 - 1 points was a capacity-overflow panic).
        let reactions = std::iter::once(("reaction".to_string(), &s.reaction)).chain(
            s.case
                .iter()
                .enumerate()
                .filter_map(|(i, c)| Some((format!("case[{i}].reaction"), c.reaction.as_ref()?))),
        );
        for (field, r) in reactions {
            if let Reaction::Equalise(q) = r
                && let Some(problem) = q.problem()
            {
                return Err(ScenarioError::Scenario(format!("{field}: {problem}")));
            }
        }
        Ok(s)
    }
}

/// One computed point of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioPoint {
    /// The case's label.
    pub case: String,
    /// The load, lb.
    pub load_lb: f64,
    /// ALPHA_0, degrees.
    pub alpha0_deg: f64,
    /// The flexion angle, degrees.
    pub flexion_deg: f64,
    /// P1..P5.
    pub weights: [f64; 5],
    /// T_LIM, lb, if any.
    pub t_lim_lb: Option<f64>,
    /// Whether the centers of reaction equalise compression (always true for fixed
    /// fractions).
    pub equalised: bool,
    /// Whether the L1/L2 center lies within the thesis's +/-0.4.
    pub within_thesis_range: bool,
    /// The compression spread C5/C1 - 1.
    pub spread: f64,
    /// The point's fields.
    #[serde(flatten)]
    pub fields: PointFields,
    /// The objective of eq. 7.1 at the optimum.
    pub objective: f64,
    /// The constraints active at the optimum, in words.
    pub active_constraints: Vec<String>,
    /// QP solves spent on the point.
    pub qp_solves: usize,
}

/// A scenario's points, in order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioRun {
    /// The scenario's name.
    pub name: String,
    /// The points.
    pub points: Vec<ScenarioPoint>,
}

/// Runs a scenario on a subject.
pub fn run(scenario: &Scenario, subject: &Subject) -> Result<ScenarioRun, ScenarioError> {
    let mut responder = Responder::new();
    let mut points = Vec::new();
    for case in &scenario.case {
        let load = case.load_lb.unwrap_or(scenario.load_lb);
        let alpha0 = case.alpha0_deg.unwrap_or(scenario.alpha0_deg);
        let w = case.weights.unwrap_or(scenario.weights);
        let weights = Weights::new(w)?;
        let t_lim = if case.no_t_lim {
            None
        } else {
            case.t_lim_lb.or(scenario.t_lim_lb)
        };
        let reaction = case.reaction.as_ref().unwrap_or(&scenario.reaction);
        for &deg in &case.flexion_deg {
            let prepared = PreparedPosture::new(
                subject,
                Angle::from_degrees(alpha0),
                Angle::from_degrees(deg),
            )?;
            let before = responder.solves();
            let (equalised, within, spread, response) = match reaction {
                Reaction::Fractions(f) => {
                    let r = responder.respond(
                        &prepared,
                        &PerLevel(*f),
                        Pounds(load),
                        &weights,
                        t_lim.map(Pounds),
                    )?;
                    let c = &r.evaluation.compression_lb.0;
                    (true, f[0].abs() <= 0.4, c[4] / c[0] - 1.0, r)
                }
                Reaction::Equalise(protocol) => {
                    let p = equalise(
                        &mut responder,
                        &prepared,
                        Pounds(load),
                        &weights,
                        t_lim.map(Pounds),
                        protocol,
                    )?;
                    (p.equalised, p.within_thesis_range, p.spread, p.response)
                }
            };
            points.push(ScenarioPoint {
                case: case.label.clone(),
                load_lb: load,
                alpha0_deg: alpha0,
                flexion_deg: deg,
                weights: w,
                t_lim_lb: t_lim,
                equalised,
                within_thesis_range: within,
                spread,
                fields: PointFields::new(&response.reaction_fraction, &response.evaluation),
                objective: response.objective,
                active_constraints: response
                    .active
                    .iter()
                    .map(|&k| crate::response::describe(k))
                    .collect(),
                qp_solves: responder.solves() - before,
            });
        }
    }
    Ok(ScenarioRun {
        name: scenario.name.clone(),
        points,
    })
}

/// The scenario files of the thesis's figures, built into the library (the same text as
/// `fixtures/scenarios/*.toml`).
pub mod builtin {
    /// Figure 8.4a.
    pub const FIG_8_4A: &str = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/scenarios/fig-8-4a.toml"
    ));
    /// Figure 8.4b.
    pub const FIG_8_4B: &str = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/scenarios/fig-8-4b.toml"
    ));
    /// Figure 8.5.
    pub const FIG_8_5: &str = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/scenarios/fig-8-5.toml"
    ));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_scenarios_parse() {
        for text in [builtin::FIG_8_4A, builtin::FIG_8_4B, builtin::FIG_8_5] {
            Scenario::from_toml_str(text).unwrap();
        }
        let table = include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/scenarios/table-8-1.toml"
        ));
        assert_eq!(Scenario::from_toml_str(table).unwrap().case.len(), 7);
    }

    #[test]
    fn a_typo_is_an_error_with_its_line() {
        let bad = builtin::FIG_8_4A.replace("load_lb", "load_kg");
        let e = Scenario::from_toml_str(&bad).unwrap_err().to_string();
        assert!(e.contains("load_kg") && e.contains("line"), "{e}");
    }
}
