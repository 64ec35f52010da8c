//! The `gbdem` binary: parse the command line, run the command, map errors to exit codes.
//! All the work happens in the library crates; this file stays short (ripgrep/nextest shape).

mod cli;
mod commands;
mod exit;
mod progress;
mod threads;

use clap::Parser;

/// glibc's malloc raises its mmap threshold each time a large block is freed, so after a few
/// neighbour-list rebuilds it keeps the old lists' memory for reuse and the process holds far
/// more than its live data. A fixed 128 KiB threshold hands every large array back to the
/// system when it is freed (the peak memory figures in the README are measured with it).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn tune_allocator() {
    // SAFETY: mallopt only changes allocator parameters; called before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 128 * 1024);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn tune_allocator() {}

fn main() {
    tune_allocator();
    let args = cli::Cli::parse();
    let code = match threads::with_pool(args.threads, || commands::run(args.command)) {
        Ok(()) => 0,
        Err(err) => exit::report(&err),
    };
    std::process::exit(code);
}
