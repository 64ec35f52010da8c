//! One module per command.

pub mod analyze;
mod bench;
mod calibrate;
mod check;
#[cfg(test)]
mod checkpoint_layout;
pub mod common;
mod keys;
pub mod lab;
pub mod outputs;
mod preset;
mod reproduce;
pub mod specimen;
pub mod sweep;

use gbdem_lab::TestKind;

use crate::cli::Command;

/// Run a command.
pub fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Preset(args) => preset::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Keys(args) => keys::run(&args),
        Command::Specimen(args) => specimen::run(&args),
        Command::Ucs(args) => lab::single(&args, TestKind::Ucs),
        Command::Brazilian(args) => lab::single(&args, TestKind::Brazilian),
        Command::Triaxial(args) => lab::triaxial(&args),
        Command::Characterize(args) => lab::characterize(&args),
        Command::Analyze(args) => analyze::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Reproduce(args) => reproduce::run(&args),
    }
}
