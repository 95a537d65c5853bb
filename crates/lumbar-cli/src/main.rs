//! The `lumbar` command line. Argument parsing, file IO and printing only: the model lives in
//! the library crates (see docs/ARCHITECTURE.md). Bad input exits with status 2 and a message
//! that names the file, field or value; nothing panics; result files are written atomically.

#![allow(clippy::print_stdout, reason = "printing results is this crate's job")]

mod draw;
mod error;
mod io;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// A muscular response model of the human lumbar spine in a sagittal-plane dead lift.
#[derive(Debug, Parser)]
#[command(name = "lumbar", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a subject file and print a summary (bodies, muscles per group, strands per
    /// level, total area per group).
    Check {
        /// The subject file (TOML, schema 1; see docs/subject-format.md).
        file: PathBuf,
    },
    /// Draw a picture of a subject as SVG.
    Draw {
        #[command(subcommand)]
        what: DrawCommand,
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
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Check { file } => {
            let subject = io::read_subject(&file)?;
            println!("{}: ok", file.display());
            println!("{}", subject.summary());
            Ok(())
        }
        Command::Draw {
            what: DrawCommand::Subject { subject, out },
        } => {
            let s = io::read_subject(&subject)?;
            io::write_atomic(&out, draw::subject_svg(&s).as_bytes())?;
            println!("wrote {}", out.display());
            Ok(())
        }
    }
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
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
