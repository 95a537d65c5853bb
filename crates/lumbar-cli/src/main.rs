//! The `lumbar` command line. Argument parsing, file IO and printing only: the model lives in
//! the library crates (see docs/ARCHITECTURE.md). Bad input exits with status 2 and a message
//! that names the file, field or value; nothing panics; result files are written atomically.

/// Writes a result to stdout; a closed pipe (`lumbar ... | head`) ends the output quietly
/// instead of panicking as `println!` does.
fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(source) => Err(CliError::Write {
            path: "<standard output>".into(),
            source,
        }),
    }
}

/// `print!` through [`emit`], returning its error from the enclosing function.
macro_rules! out {
    ($($arg:tt)*) => { emit(&format!($($arg)*))? };
}

/// `println!` through [`emit`].
macro_rules! outln {
    ($($arg:tt)*) => { emit(&format!("{}\n", format_args!($($arg)*)))? };
}

mod draw;
mod error;
mod heatmap;
mod io;
mod plot;
mod point;
mod qp_text;
mod reproduce;
mod subject;
mod sweep;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use lumbar_anatomy::Subject;
use lumbar_geom::Angle;
use lumbar_scenarios::equalise::Equalisation;
use lumbar_scenarios::figures::Figure;

use crate::error::CliError;

/// A muscular response model of the human lumbar spine in a sagittal-plane dead lift.
#[derive(Debug, Parser)]
#[command(name = "lumbar", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Json,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum QpFileFormat {
    Json,
    Toml,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum TableFormat {
    Text,
    Csv,
    Json,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a subject file and print a summary (bodies, muscles per group, strands per
    /// level, total area per group), or a scenario file (its subject, cases and sweep).
    Check {
        /// The subject or scenario file (TOML, schema 1; see docs/subject-format.md, docs/cli.md).
        file: PathBuf,
    },
    /// Every point of a grid of loads x flexion angles, in parallel: points.csv, points.json
    /// and SVG heatmaps of L5/S1 compression and of the largest activity.
    Sweep(Box<sweep::SweepArgs>),
    /// Draw a picture as SVG.
    Draw {
        #[command(subcommand)]
        what: DrawCommand,
    },
    /// The posture at one flexion angle (appendix A): centres of rotation, disc angles, shear
    /// and compression directions, every attachment point.
    Pose {
        /// The subject file.
        #[arg(long)]
        subject: PathBuf,
        /// ALPHA_0, degrees.
        #[arg(long = "alpha0-deg", allow_negative_numbers = true)]
        alpha0_deg: f64,
        /// The flexion angle ALPHA, degrees.
        #[arg(long = "flexion-deg", allow_negative_numbers = true)]
        flexion_deg: f64,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// One posture and load: the optimal activities (eqs. 7.1-7.5) and everything derived,
    /// or, with --activity-psi, the system evaluated at given activities.
    Solve {
        #[command(flatten)]
        point: point::PointArgs,
        /// Evaluate at these activities K1,...,K7 (psi, Table 5.1 order) instead of optimising.
        #[arg(
            long = "activity-psi",
            value_delimiter = ',',
            allow_hyphen_values = true
        )]
        activity_psi: Option<Vec<f64>>,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// The QP of one point in the QP file format (docs/qp-format.md), for other solvers or
    /// `lumbar qp solve`.
    ExportQp {
        #[command(flatten)]
        point: point::PointArgs,
        /// The QP file's format (docs/qp-format.md): JSON or TOML.
        #[arg(long, value_enum, default_value = "json")]
        format: QpFileFormat,
    },
    /// The QP solver on its own.
    Qp {
        #[command(subcommand)]
        what: QpCommand,
    },
    /// Refit the reference subject's calibrated parameters to Table 8.1's 0, 100 and 400 lb
    /// rows (within their plausible ranges) and print the parameters, their ranges and the
    /// residuals on every row.
    Calibrate {
        /// The subject to start from (default: the reference subject built into lumbar).
        #[arg(long)]
        subject: Option<PathBuf>,
        /// Objective evaluations allowed (each runs the three calibration rows).
        #[arg(long = "max-evaluations", default_value_t = 1500)]
        max_evaluations: usize,
        /// Widen every plausible range about its middle by this factor, to see what an
        /// implausible subject would need (1 = the plausible ranges; the report flags the rest).
        #[arg(
            long = "range-scale",
            default_value_t = 1.0,
            allow_negative_numbers = true
        )]
        range_scale: f64,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: Format,
    },
    /// Make a subject file: `subject scale` scales one to a stature and body mass.
    Subject {
        #[command(subcommand)]
        what: subject::SubjectCommand,
    },
    /// Reproduce a result of the thesis's chapter 8.
    Reproduce {
        #[command(subcommand)]
        what: ReproduceCommand,
    },
}

#[derive(Debug, Subcommand)]
enum DrawCommand {
    /// The subject's sagittal geometry in the erect stance: labelled points, strands coloured
    /// by muscle group, the midline ligament, the centres of rotation and disc bisectors.
    Subject {
        /// The subject file.
        #[arg(long)]
        subject: PathBuf,
        /// Where to write the SVG.
        #[arg(long)]
        out: PathBuf,
    },
    /// The eight images of figure 5.20: the subject at flexion 0, 10, ..., 70 degrees.
    Motion {
        /// The subject file.
        #[arg(long)]
        subject: PathBuf,
        /// ALPHA_0, degrees.
        #[arg(long = "alpha0-deg", allow_negative_numbers = true)]
        alpha0_deg: f64,
        /// Where to write the SVG.
        #[arg(long)]
        out: PathBuf,
    },
}

#[derive(Debug, Subcommand)]
enum QpCommand {
    /// Solve a QP file (JSON, or TOML by its extension) and print the report.
    Solve {
        /// The problem file.
        file: PathBuf,
        /// Output format (the report's JSON contract, or a short text).
        #[arg(long, value_enum, default_value = "json")]
        format: Format,
    },
}

#[derive(Debug, Subcommand)]
enum ReproduceCommand {
    /// Table 8.1: stress-equalised lifts of 0-400 lb on the reference subject.
    #[command(name = "table-8-1")]
    Table81(FigArgs),
    /// Figure 8.4a: erector spinae and multifidus activity, 25 lb lift.
    #[command(name = "fig-8-4a")]
    Fig84a(FigArgs),
    /// Figure 8.4b: the same with P3 lowered at 60 and 70 degrees.
    #[command(name = "fig-8-4b")]
    Fig84b(FigArgs),
    /// Figure 8.5: the Floyd and Silver shut-off (T_LIM = 130 lb until 48 degrees).
    #[command(name = "fig-8-5")]
    Fig85(FigArgs),
    /// Figure 8.6: the L1/L2 center of reaction against flexion for each weight of Table 8.1.
    #[command(name = "fig-8-6")]
    Fig86(FigArgs),
}

/// The arguments of `lumbar reproduce ...`.
#[derive(Debug, clap::Args)]
struct FigArgs {
    /// Output format on stdout.
    #[arg(long, value_enum, default_value = "text")]
    format: TableFormat,
    /// Also write the result as JSON and CSV, and its SVG plots, into this directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The subject (default: the reference subject built into lumbar).
    #[arg(long)]
    subject: Option<PathBuf>,
    /// For table-8-1 and fig-8-6: search the L1/L2 center of reaction within +/-BRACKET of the
    /// disc depth (default 0.5: within the disc, as the thesis's figure 8.6; 1.5 is the wide
    /// search that equalises the erect stance outside the disc).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    bracket: f64,
}

/// The Table 8.1 protocol with the given search bracket; a bad bracket is bad input.
fn protocol(bracket: f64) -> Result<Equalisation, CliError> {
    if !(bracket.is_finite() && bracket > 0.0) {
        return Err(CliError::Argument {
            arg: "--bracket",
            problem: format!("{bracket} is not a positive number of disc depths"),
        });
    }
    Ok(Equalisation {
        bracket,
        ..Equalisation::within_disc()
    })
}

fn subject_or_reference(path: Option<&Path>) -> Result<Subject, CliError> {
    match path {
        Some(p) => io::read_subject(p),
        None => Ok(Subject::from_toml_str(lumbar_scenarios::REFERENCE_SUBJECT)
            .unwrap_or_else(|e| unreachable!("the built-in reference subject is valid: {e}"))),
    }
}

fn json<T: serde::Serialize>(value: &T) -> String {
    // Plain data with string keys and finite numbers serialises.
    serde_json::to_string_pretty(value).unwrap_or_else(|e| unreachable!("serialisable: {e}"))
}

/// Writes result files into `dir`, each atomically, after every file was computed.
fn write_all<N: AsRef<str>>(dir: &Path, files: &[(N, String)]) -> Result<(), CliError> {
    io::create_dir(dir)?;
    for (name, text) in files {
        io::write_atomic(&dir.join(name.as_ref()), text.as_bytes())?;
    }
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_ref()).collect();
    eprintln!("wrote {} in {}", names.join(", "), dir.display());
    Ok(())
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Check { file } if sweep::is_scenario(&io::read_text(&file)?) => {
            out!("{}", sweep::check_scenario(&file)?);
        }
        Command::Sweep(args) => sweep::run(&args)?,
        Command::Subject { what } => outln!("{}", subject::run(&what)?),
        Command::Check { file } => {
            let subject = io::read_subject(&file)?;
            outln!("{}: ok", file.display());
            outln!("{}", subject.summary());
        }
        Command::Draw { what } => match what {
            DrawCommand::Subject { subject, out } => {
                let s = io::read_subject(&subject)?;
                io::write_atomic(&out, draw::subject_svg(&s).as_bytes())?;
                outln!("wrote {}", out.display());
            }
            DrawCommand::Motion {
                subject,
                alpha0_deg,
                out,
            } => {
                let s = io::read_subject(&subject)?;
                let svg = draw::motion_svg(&s, Angle::from_degrees(alpha0_deg))?;
                io::write_atomic(&out, svg.as_bytes())?;
                outln!("wrote {}", out.display());
            }
        },
        Command::Pose {
            subject,
            alpha0_deg,
            flexion_deg,
            format,
        } => {
            let s = io::read_subject(&subject)?;
            let posture = lumbar_kinematics::flex(
                &s,
                Angle::from_degrees(alpha0_deg),
                Angle::from_degrees(flexion_deg),
            )?;
            let report = lumbar_kinematics::PoseReport::new(&s, &posture);
            match format {
                Format::Json => outln!("{}", json(&report)),
                Format::Text => outln!("{report}"),
            }
        }
        Command::Solve {
            point,
            activity_psi,
            format,
        } => {
            let s = io::read_subject(&point.subject)?;
            let report = point::solve(&point, &s, activity_psi.as_deref())?;
            match format {
                Format::Json => outln!("{}", json(&report)),
                Format::Text => outln!("{report}"),
            }
        }
        Command::Calibrate {
            subject,
            max_evaluations,
            range_scale,
            format,
        } => {
            let s = subject_or_reference(subject.as_deref())?;
            let options = lumbar_scenarios::calibrate::CalibrationOptions {
                max_evaluations,
                range_scale,
                ..Default::default()
            };
            let report = lumbar_scenarios::calibrate::calibrate(&s, &options)?;
            match format {
                Format::Json => outln!("{}", json(&report)),
                Format::Text => outln!("{report}"),
            }
        }
        Command::ExportQp { point, format } => {
            let s = io::read_subject(&point.subject)?;
            let format = match format {
                QpFileFormat::Json => lumbar_qp::file::Format::Json,
                QpFileFormat::Toml => lumbar_qp::file::Format::Toml,
            };
            outln!("{}", point::export_qp(&point, &s, format)?);
        }
        Command::Qp {
            what: QpCommand::Solve { file, format },
        } => {
            let text = io::read_text(&file)?;
            let file_format = if file.extension().is_some_and(|e| e == "toml") {
                lumbar_qp::file::Format::Toml
            } else {
                lumbar_qp::file::Format::Json
            };
            let report = lumbar_qp::file::solve_report(&text, file_format).map_err(|source| {
                CliError::QpFile {
                    path: file.clone(),
                    source,
                }
            })?;
            match format {
                Format::Json => outln!(
                    "{}",
                    report.to_json_string().map_err(|source| CliError::QpFile {
                        path: file.clone(),
                        source
                    })?
                ),
                Format::Text => outln!("{}", qp_text::report_text(&report)),
            }
        }
        Command::Reproduce {
            what: ReproduceCommand::Table81(args),
        } => {
            let FigArgs {
                format,
                out,
                subject,
                bracket,
            } = args;
            let s = subject_or_reference(subject.as_deref())?;
            let table = lumbar_scenarios::table_8_1::run(&s, &protocol(bracket)?)?;
            reproduce::require_solved(
                table.rows.iter().flat_map(|r| &r.points).map(|p| &p.result),
            )?;
            match format {
                TableFormat::Text => out!("{}", reproduce::table_text(&table)),
                TableFormat::Csv => out!("{}", reproduce::table_csv(&table)),
                TableFormat::Json => outln!("{}", json(&table)),
            }
            if let Some(dir) = out {
                let mut files = vec![
                    ("table_8_1.json", json(&table)),
                    ("table_8_1.csv", reproduce::table_csv(&table)),
                ];
                files.extend(reproduce::table_plots(&table).map_err(|problem| {
                    CliError::Argument {
                        arg: "--out",
                        problem,
                    }
                })?);
                write_all(&dir, &files)?;
            }
        }
        Command::Reproduce {
            what: ReproduceCommand::Fig86(args),
        } => {
            let s = subject_or_reference(args.subject.as_deref())?;
            let fig = lumbar_scenarios::figures::fig_8_6(&s, &protocol(args.bracket)?)?;
            reproduce::require_solved(
                fig.weights
                    .iter()
                    .flat_map(|c| &c.points)
                    .map(|p| &p.result),
            )?;
            match args.format {
                TableFormat::Text => out!("{}", reproduce::fig86_text(&fig)),
                TableFormat::Csv => out!("{}", reproduce::fig86_csv(&fig)),
                TableFormat::Json => outln!("{}", json(&fig)),
            }
            if let Some(dir) = &args.out {
                let svg = reproduce::fig86_plot(&fig).map_err(|problem| CliError::Argument {
                    arg: "--out",
                    problem,
                })?;
                write_all(
                    dir,
                    &[
                        ("fig-8-6.json", json(&fig)),
                        ("fig-8-6.csv", reproduce::fig86_csv(&fig)),
                        ("fig-8-6.svg", svg),
                    ],
                )?;
            }
        }
        Command::Reproduce { what } => {
            let (fig, args, title) = match what {
                ReproduceCommand::Fig84a(a) => (
                    Figure::Fig84a,
                    a,
                    "Figure 8.4a: erector spinae and multifidus activity, 25 lb",
                ),
                ReproduceCommand::Fig84b(a) => (
                    Figure::Fig84b,
                    a,
                    "Figure 8.4b: P3 = .19 at 60 deg, .18 at 70 deg",
                ),
                ReproduceCommand::Fig85(a) => (
                    Figure::Fig85,
                    a,
                    "Figure 8.5: T_LIM = 130 lb until 48 deg (Floyd and Silver)",
                ),
                ReproduceCommand::Table81(_) | ReproduceCommand::Fig86(_) => {
                    unreachable!("matched above")
                }
            };
            let s = subject_or_reference(args.subject.as_deref())?;
            let run = lumbar_scenarios::figures::figure(&s, fig)?;
            reproduce::require_solved(run.points.iter().map(|p| &p.result))?;
            match args.format {
                TableFormat::Text => out!("{}", reproduce::run_text(&run)),
                TableFormat::Csv => out!("{}", reproduce::run_csv(&run)),
                TableFormat::Json => outln!("{}", json(&run)),
            }
            if let Some(dir) = &args.out {
                let svg =
                    reproduce::run_plot(&run, title).map_err(|problem| CliError::Argument {
                        arg: "--out",
                        problem,
                    })?;
                let name = fig.name();
                write_all(
                    dir,
                    &[
                        (format!("{name}.json"), json(&run)),
                        (format!("{name}.csv"), reproduce::run_csv(&run)),
                        (format!("{name}.svg"), svg),
                    ],
                )?;
            }
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with status 0; usage errors exit with status 2.
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    io::remove_temporaries_on_signal();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
