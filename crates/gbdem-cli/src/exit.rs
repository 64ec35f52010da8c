//! Exit codes: 0 success, 1 a run that failed (engine fault, I/O), 2 bad input, 130 a run
//! interrupted by Ctrl-C (its state saved for `--resume`).

pub use gbdem_run::error::input;
use gbdem_run::error::{is_input, is_interrupted};

/// Print `err` and return its exit code: 2 for bad input, 130 for an interrupted run, else 1.
pub fn report(err: &anyhow::Error) -> i32 {
    if is_interrupted(err) {
        eprintln!("{err:#}");
        return 130;
    }
    eprintln!("error: {err:#}");
    if is_input(err) { 2 } else { 1 }
}
