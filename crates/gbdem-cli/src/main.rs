//! The `gbdem` binary: parse the command line, run the command, map errors to exit codes.
//! All the work happens in the library crates; this file stays short (ripgrep/nextest shape).

mod cli;
mod commands;
mod exit;
mod progress;
mod threads;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    let code = match threads::with_pool(args.threads, || commands::run(args.command)) {
        Ok(()) => 0,
        Err(err) => exit::report(&err),
    };
    std::process::exit(code);
}
