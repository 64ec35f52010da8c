//! What a run tells its caller while it works (events out, no printing): information and
//! warnings, the progress of each lab run, each finished case of a study, and whether to
//! stop. The CLI shows these as lines and progress bars; a script or a cluster job may log
//! them or ignore them. Every method has a do-nothing default, and [`Silent`] is the observer
//! that uses them all.

/// Where one lab run reports its progress; dropping it ends the run's display.
pub trait LabProgress {
    /// The run reached `fraction` (0–1) of its strain limit; `message` says where it is
    /// (step, strain, stress, cracks).
    fn update(&self, fraction: f64, message: &str);
}

impl LabProgress for () {
    fn update(&self, _fraction: f64, _message: &str) {}
}

/// Receives what runs and studies report. Called from the threads the runs work on, hence
/// `Sync`.
pub trait Observer: Sync {
    /// A line of information (a specimen being generated, a study's plan).
    fn note(&self, _line: &str) {}

    /// A warning about the model or a result (a packing that did not converge, a specimen
    /// that had not failed at the strain limit, a disc that crushed).
    fn warning(&self, _line: &str) {}

    /// A lab test (`ucs`, `brazilian`, `triaxial`) starts loading: where its progress goes.
    fn lab_progress(&self, _test: &str) -> Box<dyn LabProgress + '_> {
        Box::new(())
    }

    /// Whether the run should stop now, at step `step`, saving its state for a resume
    /// (Ctrl-C, SIGTERM, a deadline).
    fn should_stop(&self, _step: u64) -> bool {
        false
    }

    /// A study is about to run `cases` cases (some of which may have finished earlier).
    fn cases_planned(&self, _cases: usize) {}

    /// A study's case runs `case` on this thread: the place to show the case's progress
    /// under `label`.
    fn around_case(&self, _label: &str, case: &mut dyn FnMut()) {
        case()
    }

    /// A study's case finished: the `k`-th of `n` to end, `label`, a one-line result, and
    /// whether it had finished before (read back) or ran for `seconds` here.
    fn case_finished(
        &self,
        _k: usize,
        _n: usize,
        _label: &str,
        _line: &str,
        _earlier: bool,
        _seconds: f64,
    ) {
    }
}

/// An observer that ignores everything and never asks to stop.
pub struct Silent;

impl Observer for Silent {}
