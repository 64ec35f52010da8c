//! One module per command.

mod analyze;
mod bench;
mod calibrate;
mod case;
mod check;
mod common;
mod keys;
mod lab;
mod preset;
mod reproduce;
mod specimen;
mod sweep;

use gbdem_run::LabCommand;

use crate::cli::{CaseCommand, Command, StudyCommand};

/// Run a command.
pub fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Preset(args) => preset::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Keys(args) => keys::run(&args),
        Command::Specimen(args) => specimen::run(&args),
        Command::Ucs(args) => lab::run(&args, LabCommand::Ucs, None),
        Command::Brazilian(args) => lab::run(&args, LabCommand::Brazilian, None),
        Command::Triaxial(args) => lab::series(&args, LabCommand::Triaxial),
        Command::Characterize(args) => lab::series(&args, LabCommand::Characterize),
        Command::Analyze(args) => analyze::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Reproduce(args) => reproduce::run(&args),
        Command::Case(CaseCommand::Run(args)) => case::run(&args),
        Command::Study(StudyCommand::Status(args)) => case::status(&args),
    }
}
