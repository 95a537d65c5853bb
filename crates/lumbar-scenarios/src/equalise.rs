//! The compression equalisation of section 8.5: the center of reaction of L5/S1 fixed at +0.4,
//! that of L1/L2 found so that the compression spread C5/C1 - 1 is 20% +/- 0.05%, L2/L3 to
//! L4/L5 interpolated linearly between them.
//!
//! The L1/L2 center is found by a bracketing root finder on g(x) = C5/C1 - 1 - 0.2: a scan of
//! the allowed range for sign changes, then the Illinois variant of regula falsi inside the
//! bracket nearest the disc centre, every QP warm-started from the previous one. g is
//! continuous where the optimal active set does not change and may jump where it does; a
//! bracket whose root does not reach the tolerance is rejected and the next one tried. If no
//! center gives the spread, the point is reported as not equalised. Scan points where the
//! statics has no answer (a center on a ligament line) or the QP is infeasible (no activities
//! keep every ligament tension >= 0) are stepped over.
//!
//! On the reference subject the spread changes sign exactly once over +/-1.5 at each of Table
//! 8.1's 56 points, so the root choice is unambiguous; the erect points' roots lie outside the
//! disc (+0.88 to +1.28). [`Equalisation::within_disc`] searches only the disc, as the thesis's
//! protocol does (ch. 6.2, figure 8.6); the default keeps +/-1.5 (docs/thesis-gaps.md, "Table
//! 8.1").

use lumbar_anatomy::{Level, PerLevel};
use lumbar_geom::Pounds;
use lumbar_statics::Weights;

use crate::error::ScenarioError;
use crate::response::{PreparedPosture, Responder, Response};

/// The protocol's numbers (section 8.5 and the search bracket).
#[derive(Copy, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Equalisation {
    /// The compression spread sought, C5/C1 - 1 (0.20: L5's centrum area is 1.2 times L1's).
    pub spread: f64,
    /// The tolerance on the spread (0.0005: "20% +/- .05%").
    pub tolerance: f64,
    /// The fixed center of reaction of L5/S1, fraction of the disc depth (+0.4).
    pub l5_fraction: f64,
    /// The search range for the L1/L2 center: [-bracket, +bracket] (at most the subject's
    /// reaction-fraction limit).
    pub bracket: f64,
    /// The thesis's range for a center of reaction, |fraction| <= 0.4 (ch. 6.2).
    pub thesis_range: f64,
    /// Scan points across the bracket before the root finder starts.
    pub scan_points: usize,
}

/// The most scan points a protocol may ask for: each is a QP solve (1,000 take a few
/// milliseconds a point).
pub const MAX_SCAN_POINTS: usize = 1000;

impl Equalisation {
    /// What is wrong with the protocol's numbers, in words naming the field and its value: the
    /// tolerance, bracket and thesis range must be finite and > 0, the spread and the L5/S1
    /// fraction finite, and the scan 2 to [`MAX_SCAN_POINTS`] points. `None` if nothing is.
    pub fn problem(&self) -> Option<String> {
        for (name, v) in [
            ("tolerance", self.tolerance),
            ("bracket", self.bracket),
            ("thesis_range", self.thesis_range),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Some(format!("equalise.{name} is {v}; it must be a number > 0"));
            }
        }
        for (name, v) in [("spread", self.spread), ("l5_fraction", self.l5_fraction)] {
            if !v.is_finite() {
                return Some(format!("equalise.{name} is {v}; it must be finite"));
            }
        }
        if !(2..=MAX_SCAN_POINTS).contains(&self.scan_points) {
            return Some(format!(
                "equalise.scan_points is {}; give 2 to {MAX_SCAN_POINTS} (each is a QP solve)",
                self.scan_points
            ));
        }
        None
    }

    /// Checks the protocol's numbers ([`Equalisation::problem`]).
    ///
    /// # Errors
    /// [`ScenarioError::Scenario`] naming the field and its value.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.problem()
            .map_or(Ok(()), |p| Err(ScenarioError::Scenario(p)))
    }
}

impl Default for Equalisation {
    fn default() -> Self {
        Equalisation {
            spread: 0.20,
            tolerance: 0.0005,
            l5_fraction: 0.4,
            bracket: 1.5,
            thesis_range: 0.4,
            scan_points: 13,
        }
    }
}

/// The fractions at every level for an L1/L2 fraction `x`: linear from `x` at L1/L2 to the
/// L5/S1 fraction.
pub fn fractions(x: f64, l5: f64) -> PerLevel<f64> {
    PerLevel::from_fn(|l: Level| x + (l5 - x) * (l.index() as f64 / 4.0))
}

impl Equalisation {
    /// The protocol with the L1/L2 search limited to the disc, |fraction| <= 0.5: ch. 6.2
    /// places the center of reaction "on the disc bisector between the anterior and posterior
    /// edges of the disc" (and allows +/-0.4); figure 8.6's axis runs from +0.5 to -0.5. The
    /// default's +/-1.5 finds roots outside the disc on the rebuilt subject in the erect stance
    /// only, where a center of reaction beyond the disc's anterior edge makes the optimum
    /// co-contract rectus abdominis (docs/thesis-gaps.md, "Table 8.1"). Table 8.1's regression
    /// tests and the calibration use this protocol; a point it cannot equalise is reported as
    /// not equalised.
    pub fn within_disc() -> Self {
        Equalisation {
            bracket: 0.5,
            ..Equalisation::default()
        }
    }
}

/// An equalised (or not) point.
#[derive(Clone, Debug, PartialEq)]
pub struct EqualisedPoint {
    /// Whether the spread is within tolerance.
    pub equalised: bool,
    /// The spread reached, C5/C1 - 1.
    pub spread: f64,
    /// Whether the L1/L2 center lies within the thesis's +/-0.4.
    pub within_thesis_range: bool,
    /// The response at the chosen centers (for a point that is not equalised: at the L1/L2
    /// center of the scan whose spread came closest, flagged by `equalised = false`).
    pub response: Response,
    /// QP solves spent on this point.
    pub qp_solves: usize,
}

fn spread_of(r: &Response) -> f64 {
    let c = &r.evaluation.compression_lb;
    let c1 = c[Level::L1L2];
    if c1 > 0.0 {
        c[Level::L5S1] / c1 - 1.0
    } else {
        f64::NAN
    }
}

/// Applies the protocol at one posture and load.
pub fn equalise(
    responder: &mut Responder,
    prepared: &PreparedPosture,
    load: Pounds,
    weights: &Weights,
    t_lim: Option<Pounds>,
    protocol: &Equalisation,
) -> Result<EqualisedPoint, ScenarioError> {
    protocol.validate()?;
    let start = responder.solves();
    let limit = prepared.posture.reaction_fraction_limit();
    let bracket = protocol.bracket.min(limit);
    let target = protocol.spread;
    let mut eval = |x: f64| -> Result<Option<(f64, Response)>, ScenarioError> {
        match responder.respond(
            prepared,
            &fractions(x, protocol.l5_fraction),
            load,
            weights,
            t_lim,
        ) {
            Ok(r) => {
                let g = spread_of(&r) - target;
                Ok(g.is_finite().then_some((g, r)))
            }
            // A center on a ligament line has no answer, and at some centers no activities
            // keep every ligament tension >= 0; the scan steps over both.
            Err(ScenarioError::Statics(_) | ScenarioError::Infeasible { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    };

    let n = protocol.scan_points;
    let xs: Vec<f64> = (0..n)
        .map(|i| -bracket + 2.0 * bracket * i as f64 / (n - 1) as f64)
        .collect();
    let mut scan: Vec<(f64, Option<(f64, Response)>)> = Vec::with_capacity(n);
    for &x in &xs {
        scan.push((x, eval(x)?));
    }
    // Brackets: neighbouring scan points with g of opposite signs, nearest the centre first.
    let mut brackets: Vec<(usize, usize)> = (0..n - 1)
        .filter(|&i| match (&scan[i].1, &scan[i + 1].1) {
            (Some((a, _)), Some((b, _))) => a.signum() != b.signum() || *a == 0.0 || *b == 0.0,
            _ => false,
        })
        .map(|i| (i, i + 1))
        .collect();
    brackets.sort_by(|a, b| {
        let mid = |(i, j): (usize, usize)| (0.5 * (xs[i] + xs[j])).abs();
        mid(*a).total_cmp(&mid(*b))
    });

    for (i, j) in brackets {
        let g_at = |k: usize| scan[k].1.as_ref().map_or(f64::NAN, |v| v.0);
        let end = illinois(
            ((xs[i], g_at(i)), (xs[j], g_at(j))),
            protocol.tolerance * 1e-3,
            &mut eval,
        )?;
        if let Some(end) = end
            && end.g.abs() <= protocol.tolerance
        {
            return Ok(EqualisedPoint {
                equalised: true,
                spread: end.g + target,
                within_thesis_range: end.x.abs() <= protocol.thesis_range,
                response: end.response,
                qp_solves: responder.solves() - start,
            });
        }
    }

    // Not equalised: report the scan point that came closest, flagged.
    let closest = scan
        .into_iter()
        .filter_map(|(x, v)| v.map(|(g, r)| (x, g, r)))
        .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    match closest {
        Some((x, g, r)) => Ok(EqualisedPoint {
            equalised: false,
            spread: g + target,
            within_thesis_range: x.abs() <= protocol.thesis_range,
            response: r,
            qp_solves: responder.solves() - start,
        }),
        None => Err(ScenarioError::Solver {
            reason:
                "no center of reaction in the search bracket gives a positive L1/L2 compression"
                    .into(),
        }),
    }
}

/// Where the Illinois iteration ended: the evaluated point with the smallest |g|, and the slope
/// of g between the last two points it evaluated (a neighbouring search can start from it).
pub(crate) struct IllinoisEnd {
    /// The L1/L2 fraction.
    pub(crate) x: f64,
    /// g there: the spread minus its target.
    pub(crate) g: f64,
    /// The response there.
    pub(crate) response: Response,
    /// dg/dx between the last two evaluations, if there were two.
    pub(crate) slope: Option<f64>,
}

/// The Illinois variant of regula falsi on `g` between the two ends of `bracket`, `(x, g(x))`
/// with g of opposite signs: at most 60 steps, stopping when |g| <= `stop`, when the bracket has
/// shrunk to nothing, or when `eval` has no answer at a point (a center of reaction on a
/// ligament line, say). `eval` gives `(g, response)`. Returns the evaluated point closest to the
/// root (`None` if `eval` never answered); whether it is close enough is the caller's rule.
pub(crate) fn illinois<E>(
    bracket: ((f64, f64), (f64, f64)),
    stop: f64,
    mut eval: impl FnMut(f64) -> Result<Option<(f64, Response)>, E>,
) -> Result<Option<IllinoisEnd>, E> {
    let ((mut a, mut ga), (mut b, mut gb)) = bracket;
    let mut best: Option<(f64, f64, Response)> = None;
    let mut last: Option<(f64, f64)> = None;
    let mut slope = None;
    let mut side = 0i8;
    for _ in 0..60 {
        // Regula falsi, which halves the weight of an end kept twice in a row; the bisection
        // when the secant leaves the bracket.
        let x = if ga != gb {
            b - gb * (b - a) / (gb - ga)
        } else {
            0.5 * (a + b)
        };
        let x = if x > a.min(b) && x < a.max(b) {
            x
        } else {
            0.5 * (a + b)
        };
        let Some((g, r)) = eval(x)? else { break };
        if let Some((xl, gl)) = last
            && x != xl
        {
            slope = Some((g - gl) / (x - xl));
        }
        last = Some((x, g));
        let done = g.abs() <= stop || (b - a).abs() < 1e-12;
        if best.as_ref().is_none_or(|(_, bg, _)| g.abs() < bg.abs()) {
            best = Some((x, g, r));
        }
        if done {
            break;
        }
        if g.signum() == gb.signum() {
            b = x;
            gb = g;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = x;
            ga = g;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(best.map(|(x, g, response)| IllinoisEnd {
        x,
        g,
        response,
        slope,
    }))
}
