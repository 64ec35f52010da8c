//! One module per command.

mod bench;

use crate::cli::Command;

/// Run a command.
pub fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Bench(args) => bench::run(&args),
    }
}
