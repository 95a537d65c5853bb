//! Dense sweeps: every point of a grid of loads x flexion angles, for one subject, ALPHA_0 rule,
//! weights, T_LIM and centers of reaction (fixed fractions, or the Table 8.1 protocol of
//! [`equalise`] at every point).
//!
//! The grid runs in parallel with rayon, one load row per task: a row is a march along the
//! angle axis with one [`Responder`], each QP warm-started from the previous point's working
//! set and, when equalising, each root search started from the previous point's L1/L2 center
//! ([`Start::Neighbour`]). A row depends on nothing but its load, so the result, in load-major
//! order, is the same whatever the number of threads (the caller chooses the pool with
//! `rayon::ThreadPool::install`).
//!
//! A point that cannot be solved (no activities satisfy T_LIM, a vanishing ligament lever arm,
//! a posture appendix A cannot place) is an [`Outcome`] with its message, never a NaN and
//! never an error of the whole sweep; only bad input ([`SweepError`]) stops it before it
//! starts.
//!
//! # The neighbour start and the full protocol
//!
//! [`equalise`] is the definition: a 13-point scan of the L1/L2 center over the search
//! bracket, then the root in the scan interval nearest the disc centre. The neighbour start
//! evaluates the spread at the previous angle's L1/L2 center, steps by secants (at most
//! [`NEIGHBOUR_STEP_MAX`] of the disc depth per step, [`NEIGHBOUR_PROBES`] steps) until the
//! spread changes sign, then runs the same Illinois iteration with the same stopping rule and
//! the same acceptance test (|C5/C1 - 1 - spread| <= tolerance) inside that bracket. If any
//! step fails (no sign change, a center with no solution, no convergence) the point is solved
//! by [`equalise`] itself. The first angle of every row always uses [`equalise`].
//!
//! Where the spread has one root in the bracket, both find it, to within the protocol's
//! tolerance (their iterates differ, so the digits beyond it may). Where it has several, the
//! neighbour start follows the root that continues the previous angle's, and [`equalise`]
//! takes the one in the scan interval nearest the disc centre: the two may then pick
//! different roots, both equalised. A point [`equalise`] reports as not equalised (its scan
//! saw no usable sign change) may be equalised by the neighbour start when a root lies within
//! a scan interval. `docs/performance.md` counts both cases on a measured grid.

use lumbar_anatomy::{Level, PerLevel, Subject};
use lumbar_geom::{Angle, Pounds};
use lumbar_kinematics::KinematicsError;
use lumbar_statics::{ConstraintKind, Weights};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::equalise::{Equalisation, EqualisedPoint, equalise, fractions, illinois};
use crate::error::ScenarioError;
use crate::response::{PointFields, PreparedPosture, Responder, Response};
use crate::scenario::{Reaction, Scenario};
use crate::table_8_1::thesis_rows;

/// The most points an axis may have (a guard against a step typed in the wrong unit).
pub const MAX_AXIS_POINTS: usize = 1_000_000;
/// The most points a grid may have (about 1.5 kB of results each).
pub const MAX_GRID_POINTS: usize = 20_000_000;
/// The largest secant step of the neighbour start, fraction of the disc depth.
pub const NEIGHBOUR_STEP_MAX: f64 = 0.1;
/// The first step of the neighbour start when no slope is known yet, fraction of the disc
/// depth.
pub const NEIGHBOUR_FIRST_STEP: f64 = 0.01;
/// Secant steps of the neighbour start before it gives up and runs the full protocol.
pub const NEIGHBOUR_PROBES: usize = 6;
/// How close (FROM - TO) / STEP must be to a whole number, relative to it.
const WHOLE_STEPS_RELATIVE: f64 = 1e-9;

/// One axis of the grid: FROM, FROM + STEP, ..., TO.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    from: f64,
    to: f64,
    step: f64,
    count: usize,
}

/// Why an axis is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AxisError {
    /// Not `FROM:TO:STEP` (or a single number).
    #[error("`{text}` is not FROM:TO:STEP (three numbers separated by colons) or one number")]
    Syntax {
        /// The text given.
        text: String,
    },
    /// A number is not finite.
    #[error("{what} is {value}; it must be a finite number")]
    NotFinite {
        /// FROM, TO or STEP.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// STEP is not > 0.
    #[error("STEP is {step}; it must be > 0")]
    NonPositiveStep {
        /// The value given.
        step: f64,
    },
    /// TO is below FROM.
    #[error("TO ({to}) is below FROM ({from}); the axis runs upwards")]
    Reversed {
        /// FROM.
        from: f64,
        /// TO.
        to: f64,
    },
    /// TO - FROM is not a whole number of steps.
    #[error(
        "TO - FROM = {span} is {steps} steps of {step}; it must be a whole number of steps so that TO is on the grid"
    )]
    NotWholeSteps {
        /// TO - FROM.
        span: f64,
        /// STEP.
        step: f64,
        /// (TO - FROM) / STEP.
        steps: f64,
    },
    /// Too many points.
    #[error("{count} points; an axis may have at most {max}")]
    TooMany {
        /// The points asked for.
        count: f64,
        /// [`MAX_AXIS_POINTS`].
        max: usize,
    },
}

impl Axis {
    /// FROM, FROM + STEP, ..., TO; TO - FROM must be a whole number of steps.
    pub fn new(from: f64, to: f64, step: f64) -> Result<Axis, AxisError> {
        for (what, value) in [("FROM", from), ("TO", to), ("STEP", step)] {
            if !value.is_finite() {
                return Err(AxisError::NotFinite { what, value });
            }
        }
        if step <= 0.0 {
            return Err(AxisError::NonPositiveStep { step });
        }
        if to < from {
            return Err(AxisError::Reversed { from, to });
        }
        let steps = (to - from) / step;
        let whole = steps.round();
        if (steps - whole).abs() > WHOLE_STEPS_RELATIVE * whole.max(1.0) {
            return Err(AxisError::NotWholeSteps {
                span: to - from,
                step,
                steps,
            });
        }
        if whole + 1.0 > MAX_AXIS_POINTS as f64 {
            return Err(AxisError::TooMany {
                count: whole + 1.0,
                max: MAX_AXIS_POINTS,
            });
        }
        Ok(Axis {
            from,
            to,
            step,
            count: whole as usize + 1,
        })
    }

    /// Parses `FROM:TO:STEP`, or a single number (an axis of one point).
    pub fn parse(text: &str) -> Result<Axis, AxisError> {
        let syntax = || AxisError::Syntax { text: text.into() };
        let numbers: Vec<f64> = text
            .split(':')
            .map(|p| p.trim().parse::<f64>().map_err(|_| syntax()))
            .collect::<Result<_, _>>()?;
        match numbers[..] {
            [v] => Axis::new(v, v, 1.0),
            [from, to, step] => Axis::new(from, to, step),
            _ => Err(syntax()),
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether the axis has no points (never: an axis has one point at least).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// FROM.
    pub fn from(&self) -> f64 {
        self.from
    }

    /// TO.
    pub fn to(&self) -> f64 {
        self.to
    }

    /// STEP.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Point `i`: FROM and TO exactly at the ends, and in between the correctly rounded
    /// (FROM (n-1-i) + TO i) / (n-1), so that 0:70:0.1 gives 0.3, not 0.30000000000000004.
    pub fn value(&self, i: usize) -> f64 {
        assert!(i < self.count, "point {i} of an axis of {}", self.count);
        let last = self.count - 1;
        if i == 0 {
            self.from
        } else if i == last {
            self.to
        } else {
            (self.from * (last - i) as f64 + self.to * i as f64) / last as f64
        }
    }

    /// Every point, FROM first.
    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }
}

/// How ALPHA_0 (where spine flexion ends and hip flexion begins) is chosen for a load.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Alpha0 {
    /// The same ALPHA_0 at every load, degrees.
    FixedDeg(f64),
    /// Linear interpolation between (load lb, ALPHA_0 deg) pairs sorted by load, constant
    /// beyond the first and the last.
    InterpolatedDeg(Vec<(f64, f64)>),
}

impl Alpha0 {
    /// Table 8.1's (weight, ALPHA_0) pairs: 0 lb 48 deg, 25 lb 46.25, 50 lb 38.5, 100 lb 29,
    /// 200 lb 15.5, 300 lb 12, 400 lb 8 (the thesis's rows, interpolated linearly between
    /// them and held constant below 0 lb and above 400 lb).
    pub fn from_table_8_1() -> Alpha0 {
        let (rows, _, _) = thesis_rows();
        let mut pairs: Vec<(f64, f64)> = rows.iter().map(|r| (r.weight_lb, r.alpha0_deg)).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        Alpha0::InterpolatedDeg(pairs)
    }

    /// ALPHA_0 at this load, degrees.
    pub fn at(&self, load_lb: f64) -> f64 {
        match self {
            Alpha0::FixedDeg(a) => *a,
            Alpha0::InterpolatedDeg(pairs) => {
                let (Some(first), Some(last)) = (pairs.first(), pairs.last()) else {
                    return f64::NAN;
                };
                if load_lb <= first.0 {
                    return first.1;
                }
                if load_lb >= last.0 {
                    return last.1;
                }
                let k = pairs.partition_point(|p| p.0 <= load_lb);
                let ((w0, a0), (w1, a1)) = (pairs[k - 1], pairs[k]);
                if load_lb == w0 {
                    a0
                } else {
                    a0 + (a1 - a0) * (load_lb - w0) / (w1 - w0)
                }
            }
        }
    }
}

/// How the root search of an equalised point starts.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// From the previous angle's L1/L2 center, falling back to [`equalise`] (module docs).
    Neighbour,
    /// [`equalise`] at every point.
    FullProtocol,
}

/// What to sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// The loads held in the hands, lb.
    pub loads_lb: Axis,
    /// The flexion angles ALPHA, degrees.
    pub angles_deg: Axis,
    /// ALPHA_0 as a function of the load.
    pub alpha0: Alpha0,
    /// P1..P5.
    pub weights: Weights,
    /// T_LIM, if any.
    pub t_lim: Option<Pounds>,
    /// The centers of reaction: fixed fractions, or the Table 8.1 protocol at every point.
    pub reaction: Reaction,
    /// How an equalised point's root search starts (unused for fixed fractions).
    pub start: Start,
}

/// The input a [`SweepError`] is about.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Input {
    /// The loads.
    Loads,
    /// The flexion angles.
    Angles,
    /// ALPHA_0.
    Alpha0,
    /// P1..P5.
    Weights,
    /// T_LIM.
    TLim,
    /// The centers of reaction or the equalisation protocol's numbers.
    Reaction,
}

/// Bad input to a sweep.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// One input is invalid.
    #[error("{problem}")]
    Input {
        /// Which input.
        input: Input,
        /// What is wrong, with the value.
        problem: String,
    },
    /// A scenario file has no `[sweep]` section.
    #[error("scenario `{name}` has no [sweep] section (loads_lb and angles_deg); see docs/cli.md")]
    NoSweepSection {
        /// The scenario's name.
        name: String,
    },
    /// The grid has too many points.
    #[error("{loads} loads x {angles} angles = {points} points; a sweep may have at most {max}")]
    TooLarge {
        /// Loads.
        loads: usize,
        /// Angles.
        angles: usize,
        /// Their product.
        points: usize,
        /// [`MAX_GRID_POINTS`].
        max: usize,
    },
}

fn input(input: Input, problem: impl Into<String>) -> SweepError {
    SweepError::Input {
        input,
        problem: problem.into(),
    }
}

/// An axis in a scenario file: `{ from = 0.0, to = 400.0, step = 1.0 }`.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSection {
    /// The first value.
    pub from: f64,
    /// The last value; TO - FROM must be a whole number of steps.
    pub to: f64,
    /// The step, > 0.
    pub step: f64,
}

/// The `[sweep]` section of a scenario file: the grid a `lumbar sweep --scenario` runs with
/// the scenario's subject, ALPHA_0, weights, T_LIM and centers of reaction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// The loads, lb.
    pub loads_lb: AxisSection,
    /// The flexion angles, degrees.
    pub angles_deg: AxisSection,
    /// ALPHA_0 from Table 8.1's (weight, ALPHA_0) pairs instead of the scenario's
    /// `alpha0_deg` ([`Alpha0::from_table_8_1`]).
    #[serde(default)]
    pub alpha0_from_table_8_1: bool,
}

impl SweepSpec {
    /// The sweep of a scenario file's `[sweep]` section, with the scenario's ALPHA_0 (unless
    /// the section asks for Table 8.1's), weights, T_LIM and centers of reaction, and the
    /// neighbour start. The scenario's `load_lb` and cases are not used.
    pub fn from_scenario(scenario: &Scenario) -> Result<SweepSpec, SweepError> {
        let section = scenario
            .sweep
            .as_ref()
            .ok_or_else(|| SweepError::NoSweepSection {
                name: scenario.name.clone(),
            })?;
        let axis = |which: Input, a: &AxisSection| {
            Axis::new(a.from, a.to, a.step).map_err(|e| input(which, e.to_string()))
        };
        Ok(SweepSpec {
            loads_lb: axis(Input::Loads, &section.loads_lb)?,
            angles_deg: axis(Input::Angles, &section.angles_deg)?,
            alpha0: if section.alpha0_from_table_8_1 {
                Alpha0::from_table_8_1()
            } else {
                Alpha0::FixedDeg(scenario.alpha0_deg)
            },
            weights: Weights::new(scenario.weights)
                .map_err(|e| input(Input::Weights, e.to_string()))?,
            t_lim: scenario.t_lim_lb.map(Pounds),
            reaction: scenario.reaction.clone(),
            start: Start::Neighbour,
        })
    }

    /// Checks every input before a point is run, so that a bad one is named once instead of
    /// failing every point.
    pub fn validate(&self, subject: &Subject) -> Result<(), SweepError> {
        let (nl, na) = (self.loads_lb.len(), self.angles_deg.len());
        if nl.saturating_mul(na) > MAX_GRID_POINTS {
            return Err(SweepError::TooLarge {
                loads: nl,
                angles: na,
                points: nl.saturating_mul(na),
                max: MAX_GRID_POINTS,
            });
        }
        if self.loads_lb.from() < 0.0 {
            return Err(input(
                Input::Loads,
                format!(
                    "the smallest load is {} lb; a load in the hands must be >= 0 lb",
                    self.loads_lb.from()
                ),
            ));
        }
        if let Alpha0::InterpolatedDeg(pairs) = &self.alpha0
            && pairs.is_empty()
        {
            return Err(input(
                Input::Alpha0,
                "no (load, ALPHA_0) pairs to interpolate",
            ));
        }
        if let Some(Pounds(t)) = self.t_lim
            && !(t.is_finite() && t > 0.0)
        {
            return Err(input(
                Input::TLim,
                format!("T_LIM is {t} lb; it must be a number > 0 lb (leave it out for no limit)"),
            ));
        }
        // ALPHA_0 at every load of the grid, and both ends of the angle axis.
        let mut first = None;
        for i in 0..nl {
            let a0 = self.alpha0.at(self.loads_lb.value(i));
            if !(a0.is_finite() && a0 > 0.0 && a0 < 90.0) {
                return Err(input(
                    Input::Alpha0,
                    KinematicsError::Alpha0OutOfRange { alpha0_deg: a0 }.to_string(),
                ));
            }
            first.get_or_insert(a0);
        }
        let a0 = first.unwrap_or(45.0);
        let mut prepared = None;
        for deg in [self.angles_deg.from(), self.angles_deg.to()] {
            match PreparedPosture::new(subject, Angle::from_degrees(a0), Angle::from_degrees(deg)) {
                Ok(p) => prepared = Some(p),
                Err(ScenarioError::Kinematics(e @ KinematicsError::FlexionOutOfRange { .. })) => {
                    return Err(input(Input::Angles, e.to_string()));
                }
                Err(ScenarioError::Kinematics(e @ KinematicsError::Alpha0OutOfRange { .. })) => {
                    return Err(input(Input::Alpha0, e.to_string()));
                }
                // Other failures (a posture appendix A cannot place) are outcomes of points.
                Err(_) => {}
            }
        }
        let check_fractions = |f: &PerLevel<f64>| -> Result<(), SweepError> {
            if let Some(p) = &prepared {
                p.centers_of_reaction(f)
                    .map_err(|e| input(Input::Reaction, e.to_string()))?;
            }
            Ok(())
        };
        match &self.reaction {
            Reaction::Fractions(f) => check_fractions(&PerLevel(*f))?,
            Reaction::Equalise(q) => {
                if let Some(problem) = q.problem() {
                    return Err(input(Input::Reaction, problem));
                }
                check_fractions(&fractions(0.0, q.l5_fraction))?;
            }
        }
        Ok(())
    }
}

/// What a point of the grid computed.
#[derive(Clone, Debug, PartialEq)]
pub struct PointValues {
    /// Whether the L1/L2 center lies within the thesis's +/-0.4.
    pub within_thesis_range: bool,
    /// The compression spread C5/C1 - 1 (none if C1 <= 0).
    pub spread: Option<f64>,
    /// The point's fields.
    pub fields: PointFields,
    /// The objective of eq. 7.1 at the optimum.
    pub objective: f64,
    /// The constraints active at the optimum.
    pub active: Vec<ConstraintKind>,
}

/// The outcome of one point.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Optimal at the given (fixed) centers of reaction.
    Optimal(PointValues),
    /// Equalised: the spread within the protocol's tolerance.
    Equalised(PointValues),
    /// No center of reaction gave the spread; the values at the closest scan point.
    NotEqualised(PointValues),
    /// No activities satisfy the constraints (T_LIM too low for the load).
    Infeasible {
        /// Which constraints cannot hold together.
        error: String,
    },
    /// The point has no answer (a vanishing ligament lever arm, a posture appendix A cannot
    /// place, a QP that did not finish).
    Failed {
        /// Why.
        error: String,
    },
}

/// An outcome's name, as output files write it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// [`Outcome::Optimal`].
    Optimal,
    /// [`Outcome::Equalised`].
    Equalised,
    /// [`Outcome::NotEqualised`].
    NotEqualised,
    /// [`Outcome::Infeasible`].
    Infeasible,
    /// [`Outcome::Failed`].
    Failed,
}

impl Status {
    /// Every status, in output order.
    pub const ALL: [Status; 5] = [
        Status::Optimal,
        Status::Equalised,
        Status::NotEqualised,
        Status::Infeasible,
        Status::Failed,
    ];

    /// The name in output files: `optimal`, `equalised`, `not_equalised`, `infeasible`,
    /// `failed`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Equalised => "equalised",
            Status::NotEqualised => "not_equalised",
            Status::Infeasible => "infeasible",
            Status::Failed => "failed",
        }
    }
}

impl Outcome {
    /// The outcome's status.
    pub fn status(&self) -> Status {
        match self {
            Outcome::Optimal(_) => Status::Optimal,
            Outcome::Equalised(_) => Status::Equalised,
            Outcome::NotEqualised(_) => Status::NotEqualised,
            Outcome::Infeasible { .. } => Status::Infeasible,
            Outcome::Failed { .. } => Status::Failed,
        }
    }

    /// The computed values, if any.
    pub fn values(&self) -> Option<&PointValues> {
        match self {
            Outcome::Optimal(v) | Outcome::Equalised(v) | Outcome::NotEqualised(v) => Some(v),
            Outcome::Infeasible { .. } | Outcome::Failed { .. } => None,
        }
    }

    /// The error message, if the point has no values.
    pub fn error(&self) -> Option<&str> {
        match self {
            Outcome::Infeasible { error } | Outcome::Failed { error } => Some(error),
            _ => None,
        }
    }
}

/// One point of the grid.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// The load, lb.
    pub load_lb: f64,
    /// The flexion angle, degrees.
    pub flexion_deg: f64,
    /// ALPHA_0, degrees.
    pub alpha0_deg: f64,
    /// What the point computed.
    pub outcome: Outcome,
    /// QP solves spent on the point.
    pub qp_solves: usize,
    /// Whether an equalised point came from the neighbour start (false: from [`equalise`],
    /// and always false for fixed centers of reaction).
    pub from_neighbour: bool,
}

/// A sweep's points, load-major: point `i * angles + j` is load `i`, angle `j`.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRun {
    /// The loads.
    pub loads_lb: Axis,
    /// The angles.
    pub angles_deg: Axis,
    /// The points.
    pub points: Vec<SweepPoint>,
}

impl SweepRun {
    /// The point at load `i`, angle `j`.
    pub fn at(&self, i: usize, j: usize) -> &SweepPoint {
        &self.points[i * self.angles_deg.len() + j]
    }

    /// How many points have each status, in [`Status::ALL`] order.
    pub fn counts(&self) -> [(Status, usize); 5] {
        Status::ALL.map(|s| {
            (
                s,
                self.points
                    .iter()
                    .filter(|p| p.outcome.status() == s)
                    .count(),
            )
        })
    }

    /// QP solves over the whole grid.
    pub fn qp_solves(&self) -> usize {
        self.points.iter().map(|p| p.qp_solves).sum()
    }
}

fn spread_of(r: &Response) -> Option<f64> {
    let c = &r.evaluation.compression_lb;
    let s = c[Level::L5S1] / c[Level::L1L2] - 1.0;
    (c[Level::L1L2] > 0.0 && s.is_finite()).then_some(s)
}

fn values(r: &Response, within_thesis_range: bool) -> PointValues {
    PointValues {
        within_thesis_range,
        spread: spread_of(r),
        fields: PointFields::new(&r.reaction_fraction, &r.evaluation),
        objective: r.objective,
        active: r.active.clone(),
    }
}

fn failure(e: &ScenarioError) -> Outcome {
    match e {
        ScenarioError::Infeasible { .. } => Outcome::Infeasible {
            error: e.to_string(),
        },
        _ => Outcome::Failed {
            error: e.to_string(),
        },
    }
}

/// Where the previous angle's root search ended: its L1/L2 center and, once known, the
/// slope of the spread there.
#[derive(Copy, Clone, Debug)]
struct Guess {
    x: f64,
    slope: Option<f64>,
}

struct Found {
    point: EqualisedPoint,
    slope: Option<f64>,
}

/// The neighbour start (module docs). `None`: fall back to [`equalise`].
fn equalise_near(
    responder: &mut Responder,
    prepared: &PreparedPosture,
    load: Pounds,
    weights: &Weights,
    t_lim: Option<Pounds>,
    protocol: &Equalisation,
    guess: Guess,
) -> Option<Found> {
    let start = responder.solves();
    let mut found = search_near(responder, prepared, load, weights, t_lim, protocol, guess)?;
    found.point.qp_solves = responder.solves() - start;
    Some(found)
}

fn search_near(
    responder: &mut Responder,
    prepared: &PreparedPosture,
    load: Pounds,
    weights: &Weights,
    t_lim: Option<Pounds>,
    protocol: &Equalisation,
    guess: Guess,
) -> Option<Found> {
    let bracket = protocol
        .bracket
        .min(prepared.posture.reaction_fraction_limit());
    let target = protocol.spread;
    let stop = protocol.tolerance * 1e-3;
    let mut eval = |x: f64| -> Option<(f64, Response)> {
        let r = responder
            .respond(
                prepared,
                &fractions(x, protocol.l5_fraction),
                load,
                weights,
                t_lim,
            )
            .ok()?;
        let g = spread_of(&r)? - target;
        Some((g, r))
    };
    let accept = |x: f64, g: f64, r: Response, slope: Option<f64>| Found {
        point: EqualisedPoint {
            equalised: true,
            spread: g + target,
            within_thesis_range: x.abs() <= protocol.thesis_range,
            response: r,
            qp_solves: 0, // set by `equalise_near`
        },
        slope: slope.filter(|s| s.is_finite() && *s != 0.0),
    };

    let mut x0 = guess.x.clamp(-bracket, bracket);
    let (mut g0, r0) = eval(x0)?;
    if g0.abs() <= stop {
        return Some(accept(x0, g0, r0, guess.slope));
    }
    // Secant steps towards the root until the spread changes sign.
    let mut slope = guess.slope;
    let mut bracketed = None;
    for _ in 0..NEIGHBOUR_PROBES {
        let d = match slope {
            Some(s) if s.is_finite() && s != 0.0 => {
                (-g0 / s).clamp(-NEIGHBOUR_STEP_MAX, NEIGHBOUR_STEP_MAX)
            }
            _ => NEIGHBOUR_FIRST_STEP,
        };
        let x1 = (x0 + d).clamp(-bracket, bracket);
        if x1 == x0 {
            return None;
        }
        let (g1, r1) = eval(x1)?;
        let s = (g1 - g0) / (x1 - x0);
        slope = Some(s);
        if g1.abs() <= stop {
            return Some(accept(x1, g1, r1, slope));
        }
        if g1.signum() != g0.signum() {
            bracketed = Some(((x0, g0), (x1, g1)));
            break;
        }
        (x0, g0) = (x1, g1);
    }
    // The Illinois iteration of `equalise`, with its stopping rule.
    let end = match illinois(bracketed?, stop, |x| {
        Ok::<_, std::convert::Infallible>(eval(x))
    }) {
        Ok(end) => end?,
        Err(never) => match never {},
    };
    (end.g.abs() <= protocol.tolerance)
        .then(|| accept(end.x, end.g, end.response, end.slope.or(slope)))
}

/// Runs load row `i` of the grid, angle by angle, with a responder of its own (the QP
/// solver's state carries from solve to solve, and a solve's last digits can depend on it):
/// the same points in the same order whatever thread runs it and whatever ran before. Does
/// not validate (see [`run`]).
pub fn run_row(subject: &Subject, spec: &SweepSpec, i: usize) -> Vec<SweepPoint> {
    run_row_with(subject, spec, i, None)
}

/// The postures of the grid's angles, one per angle, when every load has the same ALPHA_0
/// (then every row flexes the same way, and the posture terms, which do not depend on the
/// load, can be shared); `None` when ALPHA_0 varies with the load.
fn shared_postures(
    subject: &Subject,
    spec: &SweepSpec,
) -> Option<Vec<Result<PreparedPosture, ScenarioError>>> {
    let a0 = spec.alpha0.at(spec.loads_lb.value(0));
    let same = (0..spec.loads_lb.len())
        .all(|i| spec.alpha0.at(spec.loads_lb.value(i)).to_bits() == a0.to_bits());
    same.then(|| {
        (0..spec.angles_deg.len())
            .into_par_iter()
            .map(|j| {
                PreparedPosture::new(
                    subject,
                    Angle::from_degrees(a0),
                    Angle::from_degrees(spec.angles_deg.value(j)),
                )
            })
            .collect()
    })
}

/// [`run_row`], with the postures of every angle given when they are shared.
fn run_row_with(
    subject: &Subject,
    spec: &SweepSpec,
    i: usize,
    shared: Option<&[Result<PreparedPosture, ScenarioError>]>,
) -> Vec<SweepPoint> {
    let mut responder = Responder::new();
    let responder = &mut responder;
    let load_lb = spec.loads_lb.value(i);
    let load = Pounds(load_lb);
    let alpha0_deg = spec.alpha0.at(load_lb);
    let alpha0 = Angle::from_degrees(alpha0_deg);
    let mut guess: Option<Guess> = None;
    let mut out = Vec::with_capacity(spec.angles_deg.len());
    for j in 0..spec.angles_deg.len() {
        let flexion_deg = spec.angles_deg.value(j);
        let before = responder.solves();
        let mut from_neighbour = false;
        let owned;
        let prepared = match shared {
            Some(postures) => postures[j].as_ref(),
            None => {
                owned = PreparedPosture::new(subject, alpha0, Angle::from_degrees(flexion_deg));
                owned.as_ref()
            }
        };
        let outcome = match prepared {
            Err(e) => failure(e),
            Ok(prepared) => match &spec.reaction {
                Reaction::Fractions(f) => {
                    match responder.respond(
                        prepared,
                        &PerLevel(*f),
                        load,
                        &spec.weights,
                        spec.t_lim,
                    ) {
                        Ok(r) => Outcome::Optimal(values(
                            &r,
                            f[0].abs() <= Equalisation::default().thesis_range,
                        )),
                        Err(e) => failure(&e),
                    }
                }
                Reaction::Equalise(protocol) => {
                    let near = match (spec.start, guess) {
                        (Start::Neighbour, Some(g)) => equalise_near(
                            responder,
                            prepared,
                            load,
                            &spec.weights,
                            spec.t_lim,
                            protocol,
                            g,
                        ),
                        _ => None,
                    };
                    let result = match near {
                        Some(found) => {
                            from_neighbour = true;
                            Ok((found.point, found.slope))
                        }
                        None => equalise(
                            responder,
                            prepared,
                            load,
                            &spec.weights,
                            spec.t_lim,
                            protocol,
                        )
                        .map(|p| (p, None)),
                    };
                    match result {
                        Ok((p, slope)) => {
                            let v = values(&p.response, p.within_thesis_range);
                            if p.equalised {
                                let x = p.response.reaction_fraction[Level::L1L2];
                                // Keep the slope across a fallback if it is all we know.
                                let slope = slope.or(guess.and_then(|g| g.slope));
                                guess = Some(Guess { x, slope });
                                Outcome::Equalised(v)
                            } else {
                                guess = None;
                                Outcome::NotEqualised(v)
                            }
                        }
                        Err(e) => {
                            guess = None;
                            failure(&e)
                        }
                    }
                }
            },
        };
        if matches!(outcome, Outcome::Infeasible { .. } | Outcome::Failed { .. }) {
            // The warm start of a failed solve is stale.
            responder.reset();
        }
        out.push(SweepPoint {
            load_lb,
            flexion_deg,
            alpha0_deg,
            outcome,
            qp_solves: responder.solves() - before,
            from_neighbour,
        });
    }
    out
}

/// Validates the spec and runs every point, the load rows in parallel on the current rayon
/// pool; `progress` is called with the number of points each time a row finishes (from any
/// thread, in any order). The result does not depend on the pool's size.
pub fn run(
    subject: &Subject,
    spec: &SweepSpec,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepRun, SweepError> {
    spec.validate(subject)?;
    let shared = shared_postures(subject, spec);
    let rows: Vec<Vec<SweepPoint>> = (0..spec.loads_lb.len())
        .into_par_iter()
        .map(|i| {
            let row = run_row_with(subject, spec, i, shared.as_deref());
            progress(row.len());
            row
        })
        .collect();
    Ok(SweepRun {
        loads_lb: spec.loads_lb,
        angles_deg: spec.angles_deg,
        points: rows.into_iter().flatten().collect(),
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, reason = "a test fails loudly")]
mod tests {
    use super::*;

    #[test]
    fn axes_hit_both_ends_and_round_nicely() {
        let a = Axis::parse("0:70:0.1").unwrap();
        assert_eq!(a.len(), 701);
        assert_eq!(a.value(0), 0.0);
        assert_eq!(a.value(3), 0.3);
        assert_eq!(a.value(700), 70.0);
        assert_eq!(a.value(355).to_string(), "35.5");
        assert_eq!(Axis::parse("25").unwrap().values(), vec![25.0]);
        assert_eq!(Axis::parse("0:400:1").unwrap().len(), 401);
        let v = Axis::parse("0:70:0.1").unwrap().values();
        assert!(v.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn bad_axes_are_typed_errors() {
        assert!(matches!(Axis::parse("0:70"), Err(AxisError::Syntax { .. })));
        assert!(matches!(
            Axis::parse("a:1:1"),
            Err(AxisError::Syntax { .. })
        ));
        assert!(matches!(
            Axis::parse("0:1:0"),
            Err(AxisError::NonPositiveStep { .. })
        ));
        assert!(matches!(
            Axis::parse("5:1:1"),
            Err(AxisError::Reversed { .. })
        ));
        assert!(matches!(
            Axis::parse("0:1:0.3"),
            Err(AxisError::NotWholeSteps { .. })
        ));
        assert!(matches!(
            Axis::parse("0:inf:1"),
            Err(AxisError::NotFinite { .. })
        ));
        assert!(matches!(
            Axis::parse("0:1e9:1"),
            Err(AxisError::TooMany { .. })
        ));
    }

    fn subject() -> Subject {
        Subject::from_toml_str(crate::REFERENCE_SUBJECT).unwrap()
    }

    fn spec(reaction: Reaction) -> SweepSpec {
        SweepSpec {
            loads_lb: Axis::parse("0:200:100").unwrap(),
            angles_deg: Axis::parse("0:70:10").unwrap(),
            alpha0: Alpha0::from_table_8_1(),
            weights: Weights::new([0.0555, 0.0555, 0.0625, 1.0, 1.0]).unwrap(),
            t_lim: None,
            reaction,
            start: Start::Neighbour,
        }
    }

    #[track_caller]
    fn rejects(spec: SweepSpec, want: Input) {
        match spec.validate(&subject()) {
            Err(SweepError::Input { input, problem }) => {
                assert_eq!(input, want, "{problem}")
            }
            other => panic!("expected an error about {want:?}, got {other:?}"),
        }
    }

    #[test]
    fn bad_inputs_are_named_before_any_point_runs() {
        let base = spec(Reaction::Fractions([0.0; 5]));
        base.validate(&subject()).unwrap();
        let mut s = base.clone();
        s.loads_lb = Axis::parse("-10:10:10").unwrap();
        rejects(s, Input::Loads);
        let mut s = base.clone();
        s.angles_deg = Axis::parse("0:100:10").unwrap();
        rejects(s, Input::Angles);
        let mut s = base.clone();
        s.alpha0 = Alpha0::FixedDeg(95.0);
        rejects(s, Input::Alpha0);
        let mut s = base.clone();
        s.t_lim = Some(Pounds(0.0));
        rejects(s, Input::TLim);
        let mut s = base.clone();
        s.reaction = Reaction::Fractions([5.0, 0.0, 0.0, 0.0, 0.0]);
        rejects(s, Input::Reaction);
        let mut s = base;
        s.reaction = Reaction::Equalise(Equalisation {
            tolerance: 0.0,
            ..Equalisation::default()
        });
        rejects(s, Input::Reaction);
    }

    #[test]
    fn the_result_does_not_depend_on_the_pool_size() {
        let subject = subject();
        let spec = spec(Reaction::Equalise(Equalisation::default()));
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| run(&subject, &spec, &|_| {}).unwrap())
        };
        let one = on(1);
        assert_eq!(one.points.len(), 3 * 8);
        assert_eq!(one, on(2));
        assert_eq!(one, on(3));
        // Load-major order.
        assert_eq!(
            (one.at(1, 0).load_lb, one.at(1, 0).flexion_deg),
            (100.0, 0.0)
        );
        assert_eq!(one.at(2, 7).flexion_deg, 70.0);
    }

    #[test]
    fn shared_postures_give_the_points_of_rows_that_flex_each_point() {
        let subject = subject();
        for reaction in [
            Reaction::Fractions([0.0, 0.1, 0.2, 0.3, 0.4]),
            Reaction::Equalise(Equalisation::default()),
        ] {
            let mut s = spec(reaction);
            s.alpha0 = Alpha0::FixedDeg(29.0);
            assert!(shared_postures(&subject, &s).is_some());
            let rows: Vec<SweepPoint> = (0..s.loads_lb.len())
                .flat_map(|i| run_row(&subject, &s, i))
                .collect();
            assert_eq!(run(&subject, &s, &|_| {}).unwrap().points, rows);
        }
        // ALPHA_0 from Table 8.1 differs between 0, 100 and 200 lb: nothing to share.
        let s = spec(Reaction::Fractions([0.0; 5]));
        assert!(shared_postures(&subject, &s).is_none());
    }

    #[test]
    fn an_infeasible_limit_is_an_outcome_of_the_point() {
        let mut s = spec(Reaction::Fractions([0.0; 5]));
        s.t_lim = Some(Pounds(1.0));
        let r = run(&subject(), &s, &|_| {}).unwrap();
        let counts = r.counts();
        let infeasible = counts
            .iter()
            .find(|(st, _)| *st == Status::Infeasible)
            .unwrap()
            .1;
        assert!(infeasible > 0, "{counts:?}");
        for p in &r.points {
            match &p.outcome {
                Outcome::Infeasible { error } => assert!(error.contains("T_LIM"), "{error}"),
                Outcome::Optimal(v) => {
                    assert!(v.fields.compression_lb.iter().all(|c| c.is_finite()))
                }
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn table_8_1_alpha0_interpolates_between_rows() {
        let a = Alpha0::from_table_8_1();
        assert_eq!(a.at(0.0), 48.0);
        assert_eq!(a.at(100.0), 29.0);
        assert_eq!(a.at(400.0), 8.0);
        assert_eq!(a.at(150.0), 0.5 * (29.0 + 15.5));
        assert_eq!(a.at(500.0), 8.0);
        assert_eq!(a.at(-1.0), 48.0);
        let mut last = f64::INFINITY;
        for w in 0..=400 {
            let v = a.at(w as f64);
            assert!(v <= last, "ALPHA_0 rises at {w} lb");
            last = v;
        }
    }
}
