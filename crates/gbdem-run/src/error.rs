//! The two kinds of error a caller must tell apart from a failed run: bad input (the CLI's
//! exit code 2, a Python `ValueError`) and a run stopped on request after saving its state
//! (exit code 130). Everything else is a run that failed. Errors are `anyhow` errors; test
//! for these two with [`is_input`] and [`is_interrupted`].

/// An error caused by the user's input (a bad flag value, material file, folder or spec).
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// A run stopped on request (Ctrl-C, SIGTERM) after saving its state for a resume.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}

/// An input error with this message.
pub fn input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(msg.into()))
}

/// Whether `err` (or any error in its chain) is an input error.
pub fn is_input(err: &anyhow::Error) -> bool {
    err.chain().any(|e| e.is::<InputError>())
}

/// Whether `err` (or any error in its chain) is an interrupted run.
pub fn is_interrupted(err: &anyhow::Error) -> bool {
    err.chain().any(|e| e.is::<Interrupted>())
}

/// A lab error: the ones naming an input key are input errors.
pub fn lab_error(e: gbdem_lab::LabError) -> anyhow::Error {
    match e {
        gbdem_lab::LabError::Invalid { .. } | gbdem_lab::LabError::Specimen(_) => {
            input(e.to_string())
        }
        other => anyhow::Error::new(other),
    }
}

/// A specimen error: the ones naming an input key are input errors.
pub fn specimen_error(e: gbdem_specimen::SpecimenError) -> anyhow::Error {
    match e {
        gbdem_specimen::SpecimenError::Invalid { .. }
        | gbdem_specimen::SpecimenError::Grains(_) => input(e.to_string()),
        other => anyhow::Error::new(other),
    }
}
