//! `lumbar population`: one task over a sample of people (`lumbar_studies::population`),
//! written as `people.csv` (one row per person, the point in SI) and `summary.json`
//! (percentiles, the shares over the limits with their 95% intervals).

use std::path::PathBuf;

use lumbar_geom::si::UnitSystem;
use lumbar_response::units::{Fields, columns};
use lumbar_studies::lift::limits::{Bound, LIMITS};
use lumbar_studies::population::max_load::{self, MaxLoadOutcome, MaxLoadReport, MaxLoadSpec};
use lumbar_studies::population::{self, Cohort, PopulationError, Sample, SexFilter, Task};

use crate::error::CliError;
use crate::io;
use crate::plot::{Chart, Curve, Style};

/// The arguments of `lumbar population`.
#[derive(Debug, clap::Args)]
pub(crate) struct PopulationArgs {
    /// The load held in the hands as a mass, kg (not with --max-load).
    #[arg(long = "load-kg", allow_negative_numbers = true)]
    pub(crate) load_kg: Option<f64>,
    /// The flexion angle, degrees.
    #[arg(long = "flexion-deg", allow_negative_numbers = true)]
    pub(crate) flexion_deg: Option<f64>,
    /// Instead of one task: the largest load for which --share of the sample stays under
    /// --limit, by bisection on the load, at each posture of --angles-deg (max-load.csv,
    /// max-load.json, max-load.svg).
    #[arg(long = "max-load")]
    pub(crate) max_load: bool,
    /// Instead of a posture: a motion file every person lifts, as `lumbar lift` solves it
    /// (docs/lift.md); each person's row holds their peaks over the motion. --load-kg is then
    /// the load at every frame when the file has no load column.
    #[arg(long, conflicts_with = "max_load")]
    pub(crate) motion: Option<PathBuf>,
    /// With --max-load: the flexion angles, FROM:TO:STEP or one angle, degrees.
    #[arg(long = "angles-deg", allow_hyphen_values = true)]
    pub(crate) angles_deg: Option<String>,
    /// With --max-load: the share of the sample that must stay at or under the limit.
    #[arg(long, default_value_t = 0.9, allow_negative_numbers = true)]
    pub(crate) share: f64,
    /// With --max-load: the limit, niosh_action_limit (3400 N of L5/S1 compression),
    /// niosh_maximum_permissible (6400 N) or shear_occasional (1000 N of L5/S1 shear).
    #[arg(long, default_value = "niosh_action_limit")]
    pub(crate) limit: String,
    /// With --max-load: another value for the limit, N (on the quantity --limit bounds).
    #[arg(long = "limit-n", allow_negative_numbers = true)]
    pub(crate) limit_n: Option<f64>,
    /// With --max-load: the loads the answer is sought between, LOW:HIGH, kg.
    #[arg(
        long = "bracket-kg",
        default_value = "0:100",
        allow_hyphen_values = true
    )]
    pub(crate) bracket_kg: String,
    /// With --max-load: the bisection stops when its bracket is at most this wide, kg.
    #[arg(
        long = "tolerance-kg",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    pub(crate) tolerance_kg: f64,
    /// People in the sample.
    #[arg(long, default_value_t = 1000)]
    pub(crate) n: usize,
    /// Which people: male, female or all.
    #[arg(long, default_value = "male")]
    pub(crate) sex: String,
    /// The sample's seed (the same seed, the same people).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// ansur2 (the ANSUR II people, resampled) or parametric (stature and mass by sex,
    /// bivariate normal with ANSUR II's statistics).
    #[arg(long, default_value = "ansur2")]
    pub(crate) sample: String,
    /// The subject each person scales (default: the reference subject built into lumbar).
    #[arg(long)]
    pub(crate) subject: Option<PathBuf>,
    /// Worker threads (default one per core); the files do not depend on it.
    #[arg(long)]
    pub(crate) threads: Option<usize>,
    /// The directory to write people.csv and summary.json into.
    #[arg(long)]
    pub(crate) out: PathBuf,
}

fn argument(e: PopulationError) -> CliError {
    let PopulationError::Input { input, problem } = e;
    CliError::Argument {
        arg: match input {
            "sex" => "--sex",
            "n" => "--n",
            "share" => "--share",
            "bracket_kg" => "--bracket-kg",
            "tolerance_kg" => "--tolerance-kg",
            "limit" => "--limit",
            "limit_n" => "--limit-n",
            "flexion_deg" => "--angles-deg",
            "load_kg" => "--bracket-kg",
            _ => "--sample",
        },
        problem,
    }
}

/// The sample the arguments ask for.
fn sample_of(args: &PopulationArgs) -> Result<Sample, CliError> {
    let filter = SexFilter::parse(&args.sex).map_err(argument)?;
    match args.sample.as_str() {
        "ansur2" => Ok(Sample::Ansur2 { sex: filter }),
        "parametric" => Ok(Sample::Parametric { sex: filter }),
        other => Err(CliError::Argument {
            arg: "--sample",
            problem: format!("`{other}`: give ansur2 or parametric"),
        }),
    }
}

/// The worker threads the arguments ask for.
fn pool_of(args: &PopulationArgs) -> Result<rayon::ThreadPool, CliError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(n.clamp(1, 256));
    }
    pool.build().map_err(|e| CliError::Argument {
        arg: "--threads",
        problem: e.to_string(),
    })
}

/// A flag that the chosen mode does not take.
fn not_with(arg: &'static str, given: bool, mode: &str) -> Result<(), CliError> {
    if given {
        return Err(CliError::Argument {
            arg,
            problem: format!("is not taken {mode}"),
        });
    }
    Ok(())
}

/// A flag that the chosen mode needs.
fn needed<T: Copy>(arg: &'static str, value: Option<T>, mode: &str) -> Result<T, CliError> {
    value.ok_or_else(|| CliError::Argument {
        arg,
        problem: format!("is required {mode}"),
    })
}

/// Runs `lumbar population`.
pub(crate) fn run(args: &PopulationArgs) -> Result<(), CliError> {
    if args.max_load {
        return run_max_load(args);
    }
    if args.motion.is_some() {
        return run_motion(args);
    }
    let mode = "without --max-load or --motion";
    let load_kg = needed("--load-kg", args.load_kg, mode)?;
    let flexion_deg = needed("--flexion-deg", args.flexion_deg, mode)?;
    not_with("--angles-deg", args.angles_deg.is_some(), mode)?;
    let subject = io::subject_or_reference(args.subject.as_deref())?;
    let sample = sample_of(args)?;
    let task = Task::table_8_1(load_kg, flexion_deg);
    let case = task.case().map_err(|problem| CliError::Argument {
        arg: "--load-kg",
        problem,
    })?;
    case.validate(&subject).map_err(|e| match e {
        lumbar_response::ResponseError::Input { input, problem } => CliError::Argument {
            arg: match input {
                lumbar_response::Input::Angles => "--flexion-deg",
                _ => "--load-kg",
            },
            problem,
        },
        other => CliError::Point {
            message: other.to_string(),
        },
    })?;
    let people = population::sample(&sample, args.n, args.seed).map_err(argument)?;
    io::check_out_dir(&args.out)?;
    let pool = pool_of(args)?;
    let started = std::time::Instant::now();
    let rows = pool.install(|| population::run(&subject, &people, &task));
    let seconds = started.elapsed().as_secs_f64();
    let summary = population::summarise(&rows);
    let mut head = person_head();
    head.extend(["status", "error", "within_thesis_range", "spread"].map(String::from));
    head.extend(columns(UnitSystem::Si));
    head.push("qp_solves".into());
    let csv = csv_bytes(
        &head,
        rows.iter().map(|r| {
            let mut row = person_cells(&r.person);
            match &r.result {
                Ok(point) => {
                    row.push(point.status().name().to_owned());
                    row.push(point.outcome.error().unwrap_or_default().to_owned());
                    let v = point.values();
                    row.push(
                        v.map(|v| v.within_thesis_range.to_string())
                            .unwrap_or_default(),
                    );
                    row.push(v.and_then(|v| v.spread).map(num).unwrap_or_default());
                    match v {
                        Some(v) => {
                            for arr in Fields::new(&v.fields, UnitSystem::Si).arrays() {
                                row.extend(arr.iter().map(|&x| num(x)));
                            }
                        }
                        None => row.extend(std::iter::repeat_n(String::new(), 47)),
                    }
                    row.push(point.qp_solves.to_string());
                }
                Err(e) => {
                    row.extend(["failed".to_owned(), e.clone(), String::new(), String::new()]);
                    row.extend(std::iter::repeat_n(String::new(), 47));
                    row.push("0".into());
                }
            }
            row
        }),
    )?;
    let values = |f: fn(&population::PersonResult) -> Option<f64>| -> Vec<f64> {
        rows.iter().filter_map(f).collect()
    };
    write_population(
        args,
        &Written {
            csv,
            summary,
            compression_n: values(population::PersonResult::compression_l5s1_n),
            shear_n: values(|r| r.shear_l5s1_n().map(f64::abs)),
            load_kg: Some(load_kg),
            flexion_deg: Some(flexion_deg),
            motion: None,
            task: format!("{load_kg} kg at {flexion_deg} deg"),
            seconds,
        },
    )
}

/// `lumbar population --motion`: every person lifts the motion, as `lumbar lift` solves it.
fn run_motion(args: &PopulationArgs) -> Result<(), CliError> {
    let mode = "with --motion";
    not_with("--flexion-deg", args.flexion_deg.is_some(), mode)?;
    not_with("--angles-deg", args.angles_deg.is_some(), mode)?;
    let path = args
        .motion
        .as_deref()
        .unwrap_or_else(|| unreachable!("run_motion is called with --motion"));
    let text = io::read_text(path, population::MOTION)?;
    let subject = io::subject_or_reference(args.subject.as_deref())?;
    let sample = sample_of(args)?;
    let task = population::LiftTask {
        motion: text.into_bytes(),
        options: lumbar_studies::lift::MotionOptions {
            load: args
                .load_kg
                .map(|kg| (lumbar_studies::lift::LoadColumn::Kilograms, kg)),
            ..lumbar_studies::lift::MotionOptions::default()
        },
        spec: lumbar_studies::lift::LiftSpec::table_8_1_equalised(),
    };
    let people = population::sample(&sample, args.n, args.seed).map_err(argument)?;
    io::check_out_dir(&args.out)?;
    let pool = pool_of(args)?;
    let started = std::time::Instant::now();
    let rows = pool.install(|| {
        let cohort = Cohort::new(&subject, people);
        cohort
            .check_lift(&task)
            .map_err(|problem| CliError::Argument {
                arg: "--motion",
                problem: format!("{}: {problem}", path.display()),
            })?;
        Ok::<_, CliError>(cohort.lift(&task))
    })?;
    let seconds = started.elapsed().as_secs_f64();
    let summary = population::summarise_lifts(&rows);
    let mut head = person_head();
    head.extend(population::LIFT_COLUMNS.map(String::from));
    let csv = csv_bytes(
        &head,
        rows.iter().map(|r| {
            let mut row = person_cells(&r.person);
            match &r.result {
                Ok((s, solves)) => {
                    row.push(r.status().to_owned());
                    row.push(String::new());
                    row.push(s.frames.to_string());
                    row.push(r.frames_equalised().to_string());
                    row.push(s.frames_without_values.len().to_string());
                    for peak in [s.peak_compression_l5s1, s.peak_shear_l5s1] {
                        match peak {
                            Some(p) => row.extend([
                                num(p.value_n),
                                num(p.time_s),
                                p.frame.to_string(),
                                num(p.flexion_deg),
                            ]),
                            None => row.extend(std::iter::repeat_n(String::new(), 4)),
                        }
                    }
                    row.push(solves.to_string());
                }
                Err(e) => {
                    row.extend([r.status().to_owned(), e.clone()]);
                    // every lift column but the status, the error and the QP solves is empty
                    let empty = population::LIFT_COLUMNS.len() - 3;
                    row.extend(std::iter::repeat_n(String::new(), empty));
                    row.push("0".into());
                }
            }
            row
        }),
    )?;
    let values = |f: fn(&population::PersonLift) -> Option<f64>| -> Vec<f64> {
        rows.iter().filter_map(f).collect()
    };
    write_population(
        args,
        &Written {
            csv,
            summary,
            compression_n: values(population::PersonLift::compression_l5s1_n),
            shear_n: values(population::PersonLift::shear_l5s1_n),
            load_kg: args.load_kg,
            flexion_deg: None,
            motion: Some(path.display().to_string()),
            task: format!("peaks over {}", path.display()),
            seconds,
        },
    )
}

/// The person's columns of people.csv.
fn person_head() -> Vec<String> {
    population::PERSON_COLUMNS.map(String::from).to_vec()
}

/// A number as JSON writes it (full precision).
fn num(x: f64) -> String {
    serde_json::to_string(&x).unwrap_or_default()
}

/// The person's cells of people.csv.
fn person_cells(p: &population::Person) -> Vec<String> {
    vec![
        p.source_id.map(|x| x.to_string()).unwrap_or_default(),
        p.sex.name().to_owned(),
        num(p.stature_mm),
        num(p.mass_kg),
        num(p.hip_acromion_mm),
    ]
}

/// A CSV file's bytes.
fn csv_bytes(
    head: &[String],
    rows: impl Iterator<Item = Vec<String>>,
) -> Result<Vec<u8>, CliError> {
    let csv_error = |e: csv::Error| CliError::Argument {
        arg: "--out",
        problem: e.to_string(),
    };
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(head).map_err(csv_error)?;
    for row in rows {
        csv.write_record(&row).map_err(csv_error)?;
    }
    csv.into_inner().map_err(|e| CliError::Argument {
        arg: "--out",
        problem: e.to_string(),
    })
}

/// What a population run writes.
struct Written {
    csv: Vec<u8>,
    summary: population::PopulationSummary,
    compression_n: Vec<f64>,
    shear_n: Vec<f64>,
    load_kg: Option<f64>,
    flexion_deg: Option<f64>,
    motion: Option<String>,
    task: String,
    seconds: f64,
}

/// Writes people.csv, summary.json and the histograms, and says so.
fn write_population(args: &PopulationArgs, w: &Written) -> Result<(), CliError> {
    let summary = &w.summary;
    let histograms = histograms(w, args)?;
    #[derive(serde::Serialize)]
    struct SummaryJson<'a> {
        load_kg: Option<f64>,
        flexion_deg: Option<f64>,
        #[serde(skip_serializing_if = "Option::is_none")]
        motion: Option<&'a str>,
        n: usize,
        sex: &'a str,
        seed: u64,
        sample: &'a str,
        #[serde(flatten)]
        summary: &'a population::PopulationSummary,
        /// The histograms written beside it.
        plots: [&'a str; 2],
    }
    let json = io::json(&SummaryJson {
        load_kg: w.load_kg,
        flexion_deg: w.flexion_deg,
        motion: w.motion.as_deref(),
        n: args.n,
        sex: &args.sex,
        seed: args.seed,
        sample: &args.sample,
        summary,
        plots: HISTOGRAMS.map(|h| h.0),
    }) + "\n";
    io::create_dir(&args.out)?;
    io::write_atomic(&args.out.join("people.csv"), &w.csv)?;
    io::write_atomic(&args.out.join("summary.json"), json.as_bytes())?;
    for (name, svg) in &histograms {
        io::write_atomic(&args.out.join(name), svg.as_bytes())?;
    }
    let share = |s: &population::Share| {
        format!(
            "{} ({:.1}%, 95% CI {:.1}-{:.1}%)",
            s.over,
            100.0 * s.share,
            100.0 * s.ci95_low,
            100.0 * s.ci95_high
        )
    };
    let peak = if w.motion.is_some() { "peak " } else { "" };
    crate::io::emit(&format!(
        "{} people, {} with values, {} equalised, solved in {:.2} s; {peak}L5/S1 compression > 3400 N: {}; > 6400 N: {}; {peak}|shear| > 1000 N: {}; wrote people.csv, summary.json, {} in {}\n",
        summary.people,
        summary.with_values,
        summary.equalised,
        w.seconds,
        share(&summary.share_over_3400_n),
        share(&summary.share_over_6400_n),
        share(&summary.share_shear_over_1000_n),
        HISTOGRAMS.map(|h| h.0).join(", "),
        args.out.display()
    ))?;
    Ok(())
}

/// The histograms `population` writes: file name, the quantity, its bound.
const HISTOGRAMS: [(&str, &str, Bound); 2] = [
    (
        "histogram-compression.svg",
        "L5/S1 compression",
        Bound::CompressionL5S1,
    ),
    ("histogram-shear.svg", "|L5/S1 shear|", Bound::ShearL5S1),
];

/// The bins of a histogram.
const BINS: usize = 40;

/// The people per bin of `values` over `BINS` equal bins from their least to their largest,
/// as the outline of the bars: (x, count) corners.
fn outline(values: &[f64]) -> Vec<(f64, f64)> {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return Vec::new();
    }
    let width = if hi > lo {
        (hi - lo) / BINS as f64
    } else {
        1.0
    };
    let mut counts = [0usize; BINS];
    for &v in values {
        let i = (((v - lo) / width) as usize).min(BINS - 1);
        counts[i] += 1;
    }
    let mut pts = vec![(lo, 0.0)];
    for (i, &c) in counts.iter().enumerate() {
        let (a, b) = (lo + width * i as f64, lo + width * (i + 1) as f64);
        pts.push((a, c as f64));
        pts.push((b, c as f64));
    }
    pts.push((lo + width * BINS as f64, 0.0));
    pts
}

/// The histograms of L5/S1 compression and |shear| over the people with values, with the
/// limits on each drawn as vertical lines.
fn histograms(w: &Written, args: &PopulationArgs) -> Result<Vec<(String, String)>, CliError> {
    let summary = &w.summary;
    HISTOGRAMS
        .iter()
        .map(|&(name, quantity, bound)| {
            let values = match bound {
                Bound::CompressionL5S1 => &w.compression_n,
                Bound::ShearL5S1 => &w.shear_n,
            };
            let bars = outline(values);
            let top = bars.iter().map(|p| p.1).fold(1.0, f64::max);
            let mut curves = vec![Curve {
                label: format!("{} people", values.len()),
                points: bars,
                style: Style::Plain,
                band: None,
            }];
            for l in LIMITS.iter().filter(|l| l.bound == bound) {
                curves.push(Curve {
                    label: format!("{} N", l.limit_n),
                    points: vec![(l.limit_n, 0.0), (l.limit_n, top)],
                    style: Style::Plain,
                    band: None,
                });
            }
            let peak = if w.motion.is_some() {
                "each person's peak over the motion; "
            } else {
                ""
            };
            let notes = LIMITS
                .iter()
                .filter(|l| l.bound == bound)
                .map(|l| format!("{} N: {}", l.limit_n, l.source))
                .chain(std::iter::once(format!(
                    "{peak}{BINS} bins from the least to the largest value; {} of {} people have values; summary.json has the shares over each limit with their 95% intervals",
                    summary.with_values, summary.people
                )))
                .collect();
            let chart = Chart {
                title: format!("{quantity} over {} people", summary.people),
                subtitle: format!(
                    "{} sample, {}, seed {}; {}; subject {}",
                    args.sample,
                    args.sex,
                    args.seed,
                    w.task,
                    subject_name(args)
                ),
                x_label: format!("{quantity} (N)"),
                y_label: "people".into(),
                curves,
                notes,
            };
            let svg = chart.render().map_err(|problem| CliError::Argument {
                arg: "--out",
                problem,
            })?;
            Ok((name.to_owned(), svg))
        })
        .collect()
}

/// `lumbar population --max-load`: the largest load at each posture of --angles-deg.
fn run_max_load(args: &PopulationArgs) -> Result<(), CliError> {
    let mode = "with --max-load";
    not_with("--load-kg", args.load_kg.is_some(), mode)?;
    not_with("--flexion-deg", args.flexion_deg.is_some(), mode)?;
    let angles = needed("--angles-deg", args.angles_deg.as_deref(), mode)?;
    let angles = lumbar_studies::sweep::Axis::parse(angles)
        .map_err(|e| CliError::Argument {
            arg: "--angles-deg",
            problem: e.to_string(),
        })?
        .values();
    let bracket = {
        let bad = || CliError::Argument {
            arg: "--bracket-kg",
            problem: format!("`{}`: give LOW:HIGH in kg, such as 0:100", args.bracket_kg),
        };
        let (lo, hi) = args.bracket_kg.split_once(':').ok_or_else(bad)?;
        (
            lo.trim().parse::<f64>().map_err(|_| bad())?,
            hi.trim().parse::<f64>().map_err(|_| bad())?,
        )
    };
    let spec = MaxLoadSpec {
        limit: max_load::limit_named(&args.limit, args.limit_n).map_err(argument)?,
        share: args.share,
        bracket_kg: bracket,
        tolerance_kg: args.tolerance_kg,
    };
    spec.check().map_err(argument)?;
    let subject = io::subject_or_reference(args.subject.as_deref())?;
    let sample = sample_of(args)?;
    let people = population::sample(&sample, args.n, args.seed).map_err(argument)?;
    io::check_out_dir(&args.out)?;
    let pool = pool_of(args)?;
    let started = std::time::Instant::now();
    let answers = pool.install(|| {
        let cohort = Cohort::new(&subject, people);
        max_load::max_loads(&cohort, &angles, &spec)
    });
    let answers = answers.map_err(argument)?;
    let seconds = started.elapsed().as_secs_f64();

    let opt = |x: Option<f64>| x.map(num).unwrap_or_default();
    let csv = csv_bytes(
        &[
            "flexion_deg",
            "outcome",
            "max_load_kg",
            "max_load_lb",
            "max_load_n",
            "share_under",
            "failing_load_kg",
            "share_under_at_failing_load",
            "loads_tried",
        ]
        .map(String::from),
        answers.iter().map(|m| {
            vec![
                num(m.flexion_deg),
                outcome_name(m.outcome).to_owned(),
                opt(m.max_load_kg),
                opt(m.max_load_lb),
                opt(m.max_load_n),
                num(m.share_under),
                opt(m.failing_load_kg),
                opt(m.share_under_at_failing_load),
                m.loads_tried.to_string(),
            ]
        }),
    )?;
    #[derive(serde::Serialize)]
    struct MaxLoadJson<'a> {
        n: usize,
        sex: &'a str,
        seed: u64,
        sample: &'a str,
        #[serde(flatten)]
        report: &'a MaxLoadReport,
    }
    let report = MaxLoadReport::new(&spec, answers);
    let json = io::json(&MaxLoadJson {
        n: args.n,
        sex: &args.sex,
        seed: args.seed,
        sample: &args.sample,
        report: &report,
    }) + "\n";
    let answers = &report.postures;

    let limit_words = match spec.limit.name {
        "niosh_action_limit" => "the NIOSH action limit",
        "niosh_maximum_permissible" => "the NIOSH maximum permissible limit",
        _ => "the shear limit for occasional lifts",
    };
    let what = format!(
        "{:.0}% of {} people ({}, {}, seed {}) stay at or under {limit_words} ({} {} N{})",
        100.0 * spec.share,
        args.n,
        args.sample,
        args.sex,
        args.seed,
        spec.limit.bound.describe(),
        spec.limit.limit_n,
        if args.limit_n.is_some() {
            ", --limit-n"
        } else {
            ""
        }
    );
    let method = format!(
        "bisection on the load from {} to {} kg, to {} kg",
        bracket.0, bracket.1, spec.tolerance_kg
    );
    let found: Vec<(f64, f64)> = answers
        .iter()
        .filter_map(|m| m.max_load_kg.map(|kg| (m.flexion_deg, kg)))
        .collect();
    let mut notes = vec![
        format!("The largest load for which {what}; {method}."),
        "A person whose point has no values (infeasible) counts as over.".to_owned(),
    ];
    for m in answers
        .iter()
        .filter(|m| m.outcome != MaxLoadOutcome::Found)
    {
        notes.push(format!(
            "{} deg: no answer in the bracket, {} ({:.1}% under)",
            m.flexion_deg,
            m.outcome.describe(),
            100.0 * m.share_under
        ));
    }
    let chart = Chart {
        title: format!(
            "Largest load for {:.0}% under {} N, {} people",
            100.0 * spec.share,
            spec.limit.limit_n,
            args.n
        ),
        subtitle: format!(
            "{} sample, {}, seed {}; subject {}",
            args.sample,
            args.sex,
            args.seed,
            subject_name(args)
        ),
        x_label: "flexion (deg)".into(),
        y_label: "load (kg)".into(),
        curves: vec![Curve {
            label: format!("max load ({:.0}%)", 100.0 * spec.share),
            points: found,
            style: Style::Line,
            band: None,
        }],
        notes,
    };
    let svg = chart.render().map_err(|problem| CliError::Argument {
        arg: "--out",
        problem,
    })?;
    io::create_dir(&args.out)?;
    io::write_atomic(&args.out.join("max-load.csv"), &csv)?;
    io::write_atomic(&args.out.join("max-load.json"), json.as_bytes())?;
    io::write_atomic(&args.out.join("max-load.svg"), svg.as_bytes())?;

    let mut text = format!("Largest load for which {what};\n{method}, solved in {seconds:.2} s:\n");
    text.push_str(&format!(
        "{:>11}  {:>11}  {:>11}  {:>11}  {}\n",
        "flexion_deg", "max_load_kg", "max_load_lb", "share_under", "outcome"
    ));
    for m in answers {
        let cell = |x: Option<f64>| x.map_or_else(|| "-".to_owned(), |x| format!("{x:.1}"));
        text.push_str(&format!(
            "{:>11}  {:>11}  {:>11}  {:>10.1}%  {}\n",
            format!("{:.1}", m.flexion_deg),
            cell(m.max_load_kg),
            cell(m.max_load_lb),
            100.0 * m.share_under,
            m.outcome.describe()
        ));
    }
    text.push_str(&format!(
        "wrote max-load.csv, max-load.json, max-load.svg in {}\n",
        args.out.display()
    ));
    io::emit(&text)
}

/// An outcome's name in max-load.csv (as in max-load.json).
fn outcome_name(o: MaxLoadOutcome) -> &'static str {
    match o {
        MaxLoadOutcome::Found => "found",
        MaxLoadOutcome::OverAtBracketLow => "over_at_bracket_low",
        MaxLoadOutcome::UnderAtBracketHigh => "under_at_bracket_high",
    }
}

/// The subject each person scales, for plot subtitles.
fn subject_name(args: &PopulationArgs) -> String {
    args.subject.as_ref().map_or_else(
        || "the reference (built in)".to_owned(),
        |p| p.display().to_string(),
    )
}
