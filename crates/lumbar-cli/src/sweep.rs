//! `lumbar sweep`: every point of a load x flexion-angle grid (lumbar_scenarios::sweep), written
//! as `points.csv`, `points.json` and two SVG heatmaps; and the scenario branch of
//! `lumbar check`. Parsing, running, writing and plotting only.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::path::{Path, PathBuf};
use std::time::Instant;

use lumbar_anatomy::Subject;
use lumbar_geom::Pounds;
use lumbar_scenarios::equalise::Equalisation;
use lumbar_scenarios::point::PointStatus;
use lumbar_scenarios::response::{PointFields, describe};
use lumbar_scenarios::scenario::{Reaction, Scenario};
use lumbar_scenarios::sweep::{
    Alpha0, Axis, Input, Start, SweepError, SweepPoint, SweepRun, SweepSpec,
};
use lumbar_statics::Weights;
use rayon::prelude::*;
use serde::Serialize;

use crate::error::CliError;
use crate::heatmap::{Contour, Heatmap};
use crate::io;

/// How the root search of an equalised point starts.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub(crate) enum StartArg {
    /// From the previous angle's L1/L2 center, the full protocol where that fails.
    Neighbour,
    /// The full protocol (scan and root finding) at every point.
    FullProtocol,
}

/// The arguments of `lumbar sweep`.
#[derive(Debug, clap::Args)]
pub(crate) struct SweepArgs {
    /// The subject file.
    #[arg(long, required_unless_present = "scenario")]
    subject: Option<PathBuf>,
    /// The loads held in the hands, lb: FROM:TO:STEP (TO - FROM a whole number of steps) or
    /// one number.
    #[arg(
        long = "loads-lb",
        allow_hyphen_values = true,
        required_unless_present = "scenario"
    )]
    loads_lb: Option<String>,
    /// The flexion angles ALPHA, degrees: FROM:TO:STEP or one number.
    #[arg(
        long = "angles-deg",
        allow_hyphen_values = true,
        required_unless_present = "scenario"
    )]
    angles_deg: Option<String>,
    /// ALPHA_0, degrees, the same at every load.
    #[arg(
        long = "alpha0-deg",
        allow_negative_numbers = true,
        required_unless_present_any = ["scenario", "alpha0_from_table_8_1"],
        conflicts_with = "alpha0_from_table_8_1"
    )]
    alpha0_deg: Option<f64>,
    /// ALPHA_0 from Table 8.1's (weight, ALPHA_0) rows, interpolated linearly in the load
    /// (constant below 0 lb and above 400 lb).
    #[arg(long = "alpha0-from-table-8-1")]
    alpha0_from_table_8_1: bool,
    /// The weights P1,P2,P3,P4,P5 of eq. 7.1.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required_unless_present = "scenario"
    )]
    weights: Option<Vec<f64>>,
    /// An upper limit on the net ligament tension, T_LIM, lb (eq. 7.5).
    #[arg(long = "t-lim-lb", allow_negative_numbers = true)]
    t_lim_lb: Option<f64>,
    /// Apply the Table 8.1 protocol at every point (L5/S1 center at +0.4, L1/L2's found so
    /// that C5/C1 - 1 = 20% +/- 0.05%).
    #[arg(long, conflicts_with = "reaction")]
    equalise: bool,
    /// With --equalise: search the L1/L2 center of reaction within +/-BRACKET of the disc
    /// depth (default 0.5, within the disc, as `lumbar reproduce table-8-1`; 1.5 is the wide
    /// search that also equalises the erect stance outside the disc).
    #[arg(long, requires = "equalise", allow_negative_numbers = true)]
    bracket: Option<f64>,
    /// Fixed centers of reaction f1,...,f5 (fractions of the disc depth, positive anterior,
    /// L1/L2 first; default 0, the disc centres).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    reaction: Option<Vec<f64>>,
    /// Read everything but --threads, --start and --out from a scenario file with a `[sweep]`
    /// section (docs/cli.md).
    #[arg(
        long,
        conflicts_with_all = ["subject", "loads_lb", "angles_deg", "alpha0_deg", "alpha0_from_table_8_1", "weights", "t_lim_lb", "equalise", "bracket", "reaction"]
    )]
    scenario: Option<PathBuf>,
    /// How an equalised point's root search starts.
    #[arg(long, value_enum, default_value = "neighbour")]
    start: StartArg,
    /// Worker threads (default: one per core). The output does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// The directory to write points.csv, points.json, compression_l5s1.svg and
    /// max_activity.svg into.
    #[arg(long)]
    out: PathBuf,
}

/// The most worker threads `--threads` may ask for: beyond the largest machines' cores, far
/// below the thousands that stalled a 2-core machine (issue 17).
const MAX_THREADS: usize = 256;

fn argument(arg: &'static str, problem: impl Into<String>) -> CliError {
    CliError::Argument {
        arg,
        problem: problem.into(),
    }
}

fn axis(arg: &'static str, text: &str) -> Result<Axis, CliError> {
    Axis::parse(text).map_err(|e| argument(arg, format!("`{text}`: {e}")))
}

/// The argument (or scenario field) an input error is about.
fn input_name(input: Input, from_scenario: bool) -> &'static str {
    if from_scenario {
        return input.scenario_field();
    }
    match input {
        Input::Loads => "--loads-lb",
        Input::Angles => "--angles-deg",
        Input::Alpha0 => "--alpha0-deg",
        Input::Weights => "--weights",
        Input::TLim => "--t-lim-lb",
        Input::Reaction => "--reaction",
        _ => "sweep",
    }
}

fn sweep_error(e: SweepError, scenario: Option<&Path>) -> CliError {
    match (&e, scenario) {
        (SweepError::Input { input, problem }, None) => {
            argument(input_name(*input, false), problem.clone())
        }
        (SweepError::Input { input, problem }, Some(path)) => CliError::Argument {
            arg: "--scenario",
            problem: format!(
                "{}: `{}`: {problem}",
                path.display(),
                input_name(*input, true)
            ),
        },
        (_, Some(path)) => argument("--scenario", format!("{}: {e}", path.display())),
        (_, None) => argument("--loads-lb", e.to_string()),
    }
}

/// A scenario file's problem: `scenario: PATH: what`, the file's own errors without the
/// library's `scenario: ` prefix.
fn scenario_error(path: &Path, e: &lumbar_scenarios::ScenarioError) -> CliError {
    let problem = match e {
        lumbar_scenarios::ScenarioError::File(f) => f.to_string(),
        other => other.to_string(),
    };
    CliError::Scenario {
        path: path.to_owned(),
        problem,
    }
}

/// A scenario file and its subject (relative to the file; the built-in reference subject if
/// it names none).
pub(crate) fn read_scenario(path: &Path) -> Result<(Scenario, Subject, String), CliError> {
    let text = io::read_text(path)?;
    let scenario = Scenario::from_toml_str(&text).map_err(|e| scenario_error(path, &e))?;
    let (subject, name) = match &scenario.subject {
        Some(rel) => {
            let p = path.parent().unwrap_or(Path::new(".")).join(rel);
            (io::read_subject(&p)?, p.display().to_string())
        }
        None => (
            Subject::from_toml_str(lumbar_scenarios::REFERENCE_SUBJECT)
                .unwrap_or_else(|e| unreachable!("the built-in reference subject is valid: {e}")),
            "reference (built in)".to_owned(),
        ),
    };
    Ok((scenario, subject, name))
}

/// The spec from the command line or the scenario file, with the subject and its name.
fn spec(args: &SweepArgs) -> Result<(SweepSpec, Subject, String), CliError> {
    let start = match args.start {
        StartArg::Neighbour => Start::Neighbour,
        StartArg::FullProtocol => Start::FullProtocol,
    };
    if let Some(path) = &args.scenario {
        let (scenario, subject, name) = read_scenario(path)?;
        let mut spec =
            SweepSpec::from_scenario(&scenario).map_err(|e| sweep_error(e, Some(path)))?;
        spec.start = start;
        return Ok((spec, subject, name));
    }
    // clap enforces these when there is no --scenario.
    let missing = |arg| argument(arg, "is required without --scenario");
    let subject_path = args.subject.as_ref().ok_or_else(|| missing("--subject"))?;
    let subject = io::read_subject(subject_path)?;
    let loads_lb = axis(
        "--loads-lb",
        args.loads_lb
            .as_deref()
            .ok_or_else(|| missing("--loads-lb"))?,
    )?;
    let angles_deg = axis(
        "--angles-deg",
        args.angles_deg
            .as_deref()
            .ok_or_else(|| missing("--angles-deg"))?,
    )?;
    let w = args
        .weights
        .as_deref()
        .ok_or_else(|| missing("--weights"))?;
    let w: [f64; 5] = w.try_into().map_err(|_| {
        argument(
            "--weights",
            format!(
                "expected 5 comma-separated numbers (P1,P2,P3,P4,P5), got {}",
                w.len()
            ),
        )
    })?;
    let weights = Weights::new(w).map_err(|e| argument("--weights", e.to_string()))?;
    let alpha0 = match (args.alpha0_deg, args.alpha0_from_table_8_1) {
        (Some(a), false) => Alpha0::FixedDeg(a),
        (None, true) => Alpha0::from_table_8_1(),
        _ => return Err(missing("--alpha0-deg")),
    };
    let reaction = if args.equalise {
        let bracket = args.bracket.unwrap_or(Equalisation::within_disc().bracket);
        if !(bracket.is_finite() && bracket > 0.0) {
            return Err(argument(
                "--bracket",
                format!("{bracket} is not a positive number of disc depths"),
            ));
        }
        Reaction::Equalise(Equalisation {
            bracket,
            ..Equalisation::within_disc()
        })
    } else {
        match &args.reaction {
            Some(v) => Reaction::Fractions(v.as_slice().try_into().map_err(|_| {
                argument(
                    "--reaction",
                    format!(
                        "expected 5 comma-separated numbers (one fraction per level, L1/L2 first), got {}",
                        v.len()
                    ),
                )
            })?),
            None => Reaction::Fractions([0.0; 5]),
        }
    };
    Ok((
        SweepSpec {
            loads_lb,
            angles_deg,
            alpha0,
            weights,
            t_lim: args.t_lim_lb.map(Pounds),
            reaction,
            start,
        },
        subject,
        subject_path.display().to_string(),
    ))
}

/// Runs `lumbar sweep`.
pub(crate) fn run(args: &SweepArgs) -> Result<(), CliError> {
    let (spec, subject, subject_name) = spec(args)?;
    let scenario = args.scenario.as_deref();
    spec.validate(&subject)
        .map_err(|e| sweep_error(e, scenario))?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        if n == 0 {
            return Err(argument("--threads", "is 0; give 1 or more"));
        }
        if n > MAX_THREADS {
            return Err(argument(
                "--threads",
                format!(
                    "is {n}; at most {MAX_THREADS} (more threads than points of work only                      stall the machine; the default is one per core)"
                ),
            ));
        }
        pool = pool.num_threads(n);
    }
    let pool = pool
        .build()
        .map_err(|e| argument("--threads", e.to_string()))?;
    let total = spec.loads_lb.len() * spec.angles_deg.len();
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} points ({per_sec}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let started = Instant::now();
    let progress = |n: usize| {
        if let Some(b) = &bar {
            b.inc(n as u64);
        }
    };
    let result = pool
        .install(|| lumbar_scenarios::sweep::run(&subject, &spec, &progress))
        .map_err(|e| sweep_error(e, scenario))?;
    let computed = started.elapsed();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }

    // Everything is computed before the first file is written.
    let plots = plots(&result).map_err(|p| argument("--out", p))?;
    let header = Header::new(&spec, &subject_name, &result);
    let head = format!(
        "{},\n\"points\": [\n",
        json_text(&header).trim_end_matches('}')
    );
    io::create_dir(&args.out)?;
    // The two big files are formatted (row by row, in parallel) and written side by side.
    let (csv, json) = pool.install(|| {
        rayon::join(
            || {
                let rows = csv_rows(&result);
                write_streamed(&args.out.join("points.csv"), &csv_header(), &rows, "")
            },
            || {
                let rows = json_rows(&result);
                write_streamed(&args.out.join("points.json"), &head, &rows, "\n]}\n")
            },
        )
    });
    csv?;
    json?;
    for (name, svg) in &plots {
        io::write_atomic(&args.out.join(name), svg.as_bytes())?;
    }
    let written = started.elapsed();

    let counts: Vec<String> = result
        .counts()
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(s, n)| format!("{n} {}", s.name()))
        .collect();
    let threads = pool.current_num_threads();
    let secs = computed.as_secs_f64();
    eprintln!(
        "swept {total} points ({} loads x {} angles): {}; {} QP solves ({:.2} per point); computed in {secs:.2} s on {threads} threads ({:.0} points/s per thread), written in {:.2} s; wrote points.csv, points.json, {} in {}",
        spec.loads_lb.len(),
        spec.angles_deg.len(),
        counts.join(", "),
        result.qp_solves(),
        result.qp_solves() as f64 / total.max(1) as f64,
        total as f64 / secs.max(1e-9) / threads as f64,
        (written - computed).as_secs_f64(),
        plots.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "),
        args.out.display()
    );
    Ok(())
}

/// Writes a head, the chunks and a tail atomically (`io::write_atomic_with`), without holding
/// the whole file in memory twice.
fn write_streamed(path: &Path, head: &str, chunks: &[Vec<u8>], tail: &str) -> Result<(), CliError> {
    io::write_atomic_with(path, |f| {
        f.write_all(head.as_bytes())?;
        for c in chunks {
            f.write_all(c)?;
        }
        f.write_all(tail.as_bytes())
    })
}

/// The inputs, written at the head of points.json.
#[derive(Serialize)]
struct Header<'a> {
    subject: &'a str,
    loads_lb: &'a Axis,
    angles_deg: &'a Axis,
    alpha0: &'a Alpha0,
    weights: [f64; 5],
    t_lim_lb: Option<f64>,
    reaction: &'a Reaction,
    start: Start,
    counts: std::collections::BTreeMap<PointStatus, usize>,
    qp_solves: usize,
}

impl<'a> Header<'a> {
    fn new(spec: &'a SweepSpec, subject: &'a str, run: &SweepRun) -> Self {
        let w = &spec.weights;
        Header {
            subject,
            loads_lb: &spec.loads_lb,
            angles_deg: &spec.angles_deg,
            alpha0: &spec.alpha0,
            weights: [w.p1, w.p2, w.p3, w.p4, w.p5],
            t_lim_lb: spec.t_lim.map(|t| t.0),
            reaction: &spec.reaction,
            start: spec.start,
            counts: run.counts().into_iter().collect(),
            qp_solves: run.qp_solves(),
        }
    }
}

fn json_text<T: Serialize>(value: &T) -> String {
    // Plain data with string keys and finite numbers serialises.
    serde_json::to_string(value).unwrap_or_else(|e| unreachable!("serialisable: {e}"))
}

/// One point in points.json: every key present, null where the point has no value.
#[derive(Serialize)]
struct JsonPoint<'a> {
    load_lb: f64,
    flexion_deg: f64,
    alpha0_deg: f64,
    status: PointStatus,
    error: Option<&'a str>,
    within_thesis_range: Option<bool>,
    spread: Option<f64>,
    reaction_fraction: Option<[f64; 5]>,
    activity_psi: Option<[f64; 7]>,
    shear_lb: Option<[f64; 5]>,
    compression_lb: Option<[f64; 5]>,
    net_ligament_tension_lb: Option<[f64; 5]>,
    ligament_strand_tension_lb: Option<[f64; 5]>,
    muscle_moment_inlb: Option<[f64; 5]>,
    ligament_moment_inlb: Option<[f64; 5]>,
    external_moment_inlb: Option<[f64; 5]>,
    objective: Option<f64>,
    active_constraints: Option<Vec<String>>,
    qp_solves: usize,
    from_neighbour: bool,
}

fn json_point(p: &SweepPoint) -> JsonPoint<'_> {
    let v = p.result.outcome.values();
    let f = v.map(|v| &v.fields);
    JsonPoint {
        load_lb: p.load_lb,
        flexion_deg: p.flexion_deg,
        alpha0_deg: p.alpha0_deg,
        status: p.result.outcome.status(),
        error: p.result.outcome.error(),
        within_thesis_range: v.map(|v| v.within_thesis_range),
        spread: v.and_then(|v| v.spread),
        reaction_fraction: f.map(|f| f.reaction_fraction),
        activity_psi: f.map(|f| f.activity_psi),
        shear_lb: f.map(|f| f.shear_lb),
        compression_lb: f.map(|f| f.compression_lb),
        net_ligament_tension_lb: f.map(|f| f.net_ligament_tension_lb),
        ligament_strand_tension_lb: f.map(|f| f.ligament_strand_tension_lb),
        muscle_moment_inlb: f.map(|f| f.muscle_moment_inlb),
        ligament_moment_inlb: f.map(|f| f.ligament_moment_inlb),
        external_moment_inlb: f.map(|f| f.external_moment_inlb),
        objective: v.map(|v| v.objective),
        active_constraints: v.map(|v| v.active.iter().map(|&k| describe(k)).collect()),
        qp_solves: p.result.qp_solves,
        from_neighbour: p.result.from_neighbour,
    }
}

/// The rows of the grid, one string per load row (formatted in parallel, joined in order).
fn json_rows(run: &SweepRun) -> Vec<Vec<u8>> {
    let n = run.angles_deg.len();
    let total = run.points.len();
    run.points
        .par_chunks(n.max(1))
        .enumerate()
        .map(|(i, row)| {
            let mut s = Vec::with_capacity(row.len() * 1500);
            for (j, p) in row.iter().enumerate() {
                // Plain data with string keys and finite numbers serialises.
                let _ = serde_json::to_writer(&mut s, &json_point(p));
                if i * n + j + 1 < total {
                    s.extend_from_slice(b",\n");
                }
            }
            s
        })
        .collect()
}

/// points.csv's header: the columns of `lumbar reproduce`'s CSV, plus the sweep's.
pub(crate) fn csv_header() -> String {
    let mut h: Vec<String> = [
        "load_lb",
        "flexion_deg",
        "alpha0_deg",
        "status",
        "error",
        "within_thesis_range",
        "spread",
    ]
    .map(String::from)
    .to_vec();
    h.extend(crate::reproduce::fields_header());
    h.extend(
        [
            "objective",
            "active_constraints",
            "qp_solves",
            "from_neighbour",
        ]
        .map(String::from),
    );
    h.join(",") + "\n"
}

fn csv_quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

/// Appends a number as JSON writes it (shortest round-trip digits, exponent for very small or
/// large values): the CSV and the JSON carry the same text for the same number.
fn number(s: &mut Vec<u8>, x: f64) {
    // Writing a finite f64 into a Vec cannot fail.
    let _ = serde_json::to_writer(&mut *s, &x);
}

fn csv_point(s: &mut Vec<u8>, p: &SweepPoint) {
    for x in [p.load_lb, p.flexion_deg, p.alpha0_deg] {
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
            for arr in crate::reproduce::fields_arrays(&v.fields) {
                for &x in arr {
                    s.push(b',');
                    number(s, x);
                }
            }
            s.push(b',');
            number(s, v.objective);
            let active: Vec<String> = v.active.iter().map(|&k| describe(k)).collect();
            let _ = write!(s, ",{}", csv_quote(&active.join("; ")));
        }
        // within_thesis_range, spread, 47 fields, objective, active_constraints: empty.
        None => s.extend_from_slice(",".repeat(2 + 47 + 2).as_bytes()),
    }
    let _ = writeln!(s, ",{},{}", p.result.qp_solves, p.result.from_neighbour);
}

fn csv_rows(run: &SweepRun) -> Vec<Vec<u8>> {
    run.points
        .par_chunks(run.angles_deg.len().max(1))
        .map(|row| {
            let mut s = Vec::with_capacity(row.len() * 1100);
            for p in row {
                csv_point(&mut s, p);
            }
            s
        })
        .collect()
}

/// The NIOSH limits for L5/S1 compression (revised lifting equation, Waters et al. 1993):
/// the action limit, 3400 N, and the maximum, 6400 N.
pub(crate) const NIOSH_ACTION_LIMIT_N: f64 = 3400.0;
/// See [`NIOSH_ACTION_LIMIT_N`].
pub(crate) const NIOSH_MAXIMUM_N: f64 = 6400.0;

fn niosh_contours() -> Vec<Contour> {
    [
        (NIOSH_ACTION_LIMIT_N, "NIOSH action limit"),
        (NIOSH_MAXIMUM_N, "NIOSH maximum"),
    ]
    .into_iter()
    .map(|(n, what)| {
        let lbf = n / lumbar_geom::si::N_PER_LBF;
        Contour {
            level: lbf,
            label: format!("{what}: L5/S1 compression {n:.0} N ({lbf:.1} lbf)"),
        }
    })
    .collect()
}

/// The two heatmaps, with the NIOSH compression contours on both.
fn plots(run: &SweepRun) -> Result<Vec<(&'static str, String)>, String> {
    let (nl, na) = (run.loads_lb.len(), run.angles_deg.len());
    let grid = |f: &dyn Fn(&PointFields) -> f64| -> Vec<Option<f64>> {
        run.points
            .iter()
            .map(|p| p.result.outcome.values().map(|v| f(&v.fields)))
            .collect()
    };
    let compression = grid(&|f| f.compression_lb[4]);
    let activity = grid(&|f| {
        f.activity_psi
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    });
    let base = |title: &str, values: Vec<Option<f64>>, unit: &str| Heatmap {
        title: title.to_owned(),
        x_label: "load in the hands (lb)".into(),
        y_label: "flexion angle ALPHA (deg)".into(),
        value_label: unit.to_owned(),
        xs: run.loads_lb.values(),
        ys: run.angles_deg.values(),
        values,
        marked: run
            .points
            .iter()
            .map(|p| p.result.outcome.status() == PointStatus::NotEqualised)
            .collect(),
        marked_label: "not equalised (the scan point closest to the spread)".into(),
        contour_values: compression.clone(),
        contours: niosh_contours(),
    };
    debug_assert_eq!(compression.len(), nl * na);
    Ok(vec![
        (
            "compression_l5s1.svg",
            base(
                "L5/S1 compression over load and flexion",
                compression.clone(),
                "L5/S1 compression (lb)",
            )
            .render()?,
        ),
        (
            "max_activity.svg",
            base(
                "Largest muscle-group activity over load and flexion",
                activity,
                "largest group activity (psi)",
            )
            .render()?,
        ),
    ])
}

/// The scenario branch of `lumbar check`: the file parses, its subject loads, and the
/// library's [`Scenario::validate`] accepts it. Returns the summary to print.
pub(crate) fn check_scenario(path: &Path) -> Result<String, CliError> {
    let (scenario, subject, subject_name) = read_scenario(path)?;
    scenario
        .validate(&subject)
        .map_err(|e| scenario_error(path, &e))?;
    let mut s = String::new();
    let _ = writeln!(s, "{}: ok", path.display());
    let _ = writeln!(
        s,
        "scenario `{}` (schema {}), subject {subject_name}",
        scenario.name, scenario.schema
    );
    let reaction = |r: &Reaction| match r {
        Reaction::Fractions(f) => format!("fixed centers of reaction {f:?}"),
        Reaction::Equalise(_) => "equalised (Table 8.1 protocol)".to_owned(),
    };
    for (i, c) in scenario.cases().iter().enumerate() {
        let (lo, hi) = c.angle_range_deg();
        let _ = writeln!(
            s,
            "  case {i} `{}`: {} angles {lo}-{hi} deg, load {} lb, ALPHA_0 {} deg, {}{}",
            c.label,
            c.flexion_deg.len(),
            c.load_lb,
            c.alpha0_deg,
            reaction(&c.reaction),
            c.t_lim_lb
                .map_or(String::new(), |t| format!(", T_LIM {t} lb"))
        );
    }
    if scenario.sweep.is_some() {
        let spec = SweepSpec::from_scenario(&scenario).map_err(|e| sweep_error(e, Some(path)))?;
        let alpha0 = match &spec.alpha0 {
            Alpha0::FixedDeg(a) => format!("ALPHA_0 {a} deg"),
            Alpha0::InterpolatedDeg(_) => "ALPHA_0 from Table 8.1".to_owned(),
        };
        let _ = writeln!(
            s,
            "  sweep: {} loads {}-{} lb x {} angles {}-{} deg = {} points, {alpha0}, {}",
            spec.loads_lb.len(),
            spec.loads_lb.from(),
            spec.loads_lb.to(),
            spec.angles_deg.len(),
            spec.angles_deg.from(),
            spec.angles_deg.to(),
            spec.loads_lb.len() * spec.angles_deg.len(),
            reaction(&spec.reaction)
        );
    }
    Ok(s)
}

/// Whether a TOML file is a scenario (it has `case`, `sweep` or `reaction` at the top) rather
/// than a subject.
pub(crate) fn is_scenario(text: &str) -> bool {
    text.parse::<toml::Table>().is_ok_and(|t| {
        t.contains_key("case") || t.contains_key("sweep") || t.contains_key("reaction")
    })
}
