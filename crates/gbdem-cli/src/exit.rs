//! Exit codes: 0 success, 1 a run that failed (engine fault, I/O), 2 bad input, 130 a run
//! interrupted by Ctrl-C (its state saved for `--resume`).

/// An error caused by the user's input (bad flag value, bad material file): exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Build an input error.
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// A run stopped by Ctrl-C after saving its state: exit code 130.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}

/// Print `err` and return its exit code: 2 for bad input, 130 for an interrupted run, else 1.
pub fn report(err: &anyhow::Error) -> i32 {
    if err.chain().any(|e| e.is::<Interrupted>()) {
        eprintln!("{err:#}");
        return 130;
    }
    eprintln!("error: {err:#}");
    if err.chain().any(|e| e.is::<InputError>()) {
        2
    } else {
        1
    }
}
