//! What the user sees: [`Console`], the observer of every command (lines on stderr, a
//! progress bar with step, strain, stress, cracks and ETA on a terminal; nothing but errors
//! with `--quiet`, no bars without a terminal), and Ctrl-C.
//!
//! A study shows one bar per running case under a line of finished cases: the runner runs
//! each case inside [`with_case`], and the lab run's [`bar`] then joins the study's
//! [`MultiProgress`], labelled with the case.

use std::cell::RefCell;
use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use gbdem_run::{LabProgress, Observer};
use indicatif::{MultiProgress, ProgressBar, ProgressFinish, ProgressStyle};

/// The Ctrl-C flag, its handler installed on first use.
fn interrupted() -> Arc<AtomicBool> {
    static FLAG: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
    FLAG.get_or_init(|| {
        let f = Arc::new(AtomicBool::new(false));
        let g = f.clone();
        let _ = ctrlc::set_handler(move || g.store(true, Ordering::SeqCst));
        f
    })
    .clone()
}

/// The observer of a command: `quiet` silences notes and warnings; a study's display (one
/// bar per running case) when `cases` is given and stderr is a terminal.
pub struct Console {
    quiet: bool,
    stop: Arc<AtomicBool>,
    /// Test hook (`GBDEM_TEST_INTERRUPT_AT_STEP`): behave as if Ctrl-C arrived at this step.
    interrupt_at: Option<u64>,
    display: Option<(MultiProgress, ProgressBar)>,
}

impl Console {
    /// The observer of a single run.
    pub fn new(quiet: bool) -> Console {
        Console {
            quiet,
            stop: interrupted(),
            interrupt_at: std::env::var("GBDEM_TEST_INTERRUPT_AT_STEP")
                .ok()
                .and_then(|v| v.parse().ok()),
            display: None,
        }
    }

    /// The observer of a study (its display counts the cases the runner plans).
    pub fn study(quiet: bool) -> Console {
        let display = visible(quiet).then(|| {
            let multi = MultiProgress::new();
            let overall = multi.add(ProgressBar::new(0));
            overall.set_style(
                ProgressStyle::with_template(
                    "{prefix:>10} [{elapsed_precise}] {pos}/{len} cases finished",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            overall.set_prefix("cases");
            overall.enable_steady_tick(Duration::from_millis(1000));
            (multi, overall)
        });
        let mut console = Console::new(quiet);
        console.display = display;
        console
    }

    fn say(&self, line: &str) {
        match &self.display {
            Some((multi, _)) => {
                let _ = multi.println(line);
            }
            None => eprintln!("{line}"),
        }
    }
}

impl Drop for Console {
    fn drop(&mut self) {
        if let Some((_, overall)) = &self.display {
            overall.finish_and_clear();
        }
    }
}

/// A lab run's bar over permille of its strain limit.
struct Bar(ProgressBar);

impl LabProgress for Bar {
    fn update(&self, fraction: f64, message: &str) {
        self.0
            .set_position((fraction * 1000.0).clamp(0.0, 1000.0) as u64);
        self.0.set_message(message.to_string());
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

impl Observer for Console {
    fn note(&self, line: &str) {
        if !self.quiet {
            self.say(line);
        }
    }

    fn warning(&self, line: &str) {
        if !self.quiet {
            self.say(&format!("warning: {line}"));
        }
    }

    fn lab_progress(&self, test: &str) -> Box<dyn LabProgress + '_> {
        Box::new(Bar(bar(1000, self.quiet, test)))
    }

    fn should_stop(&self, step: u64) -> bool {
        if self.interrupt_at.is_some_and(|n| step >= n) {
            self.stop.store(true, Ordering::SeqCst);
        }
        self.stop.load(Ordering::SeqCst)
    }

    fn cases_planned(&self, cases: usize) {
        if let Some((_, overall)) = &self.display {
            overall.set_length(cases as u64);
        }
    }

    fn around_case(&self, label: &str, case: &mut dyn FnMut()) {
        match &self.display {
            Some((multi, _)) => with_case(multi, label, case),
            None => case(),
        }
    }

    fn case_finished(
        &self,
        k: usize,
        n: usize,
        label: &str,
        line: &str,
        earlier: bool,
        seconds: f64,
    ) {
        if let Some((_, overall)) = &self.display {
            overall.set_position(k as u64);
        }
        if !self.quiet {
            let when = if earlier {
                " (finished earlier)".to_string()
            } else {
                format!(" ({seconds:.0} s here)")
            };
            self.say(&format!("[{k}/{n}] {label}: {line}{when}"));
        }
    }
}

/// Whether progress is shown: not `quiet` and stderr is a terminal.
pub fn visible(quiet: bool) -> bool {
    !quiet && std::io::stderr().is_terminal()
}

struct Case {
    multi: MultiProgress,
    label: String,
    /// "preparing" line shown until the case's first lab bar appears (specimen genesis).
    waiting: Option<ProgressBar>,
}

thread_local! {
    static CASE: RefCell<Option<Case>> = const { RefCell::new(None) };
}

/// Run `f` on this thread with the bars of its lab runs added to `multi`, prefixed `label`.
/// Puts the previous case back (and clears a "preparing" line still shown) when dropped, so
/// an early return or a panic in the case leaves nothing behind.
struct Restore(Option<Case>);

impl Drop for Restore {
    fn drop(&mut self) {
        if let Some(Case {
            waiting: Some(w), ..
        }) = CASE.with(|c| c.replace(self.0.take()))
        {
            w.finish_and_clear();
        }
    }
}

/// Until the first lab bar, the case shows a "preparing" line.
pub fn with_case<R>(multi: &MultiProgress, label: &str, f: impl FnOnce() -> R) -> R {
    let waiting = multi.add(ProgressBar::new_spinner().with_finish(ProgressFinish::AndClear));
    waiting.set_style(
        ProgressStyle::with_template("{prefix:>10} [{elapsed_precise}] {spinner} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    waiting.set_prefix(label.to_string());
    waiting.set_message("preparing (specimen genesis, or reading a checkpoint)");
    waiting.enable_steady_tick(Duration::from_millis(500));
    let previous = CASE.with(|c| {
        c.replace(Some(Case {
            multi: multi.clone(),
            label: label.to_string(),
            waiting: Some(waiting),
        }))
    });
    let _restore = Restore(previous);
    f()
}

/// A bar that clears itself when dropped unfinished (a run that ends in an error).
fn styled(len: u64, prefix: &str) -> ProgressBar {
    let pb = ProgressBar::new(len).with_finish(ProgressFinish::AndClear);
    pb.set_style(
        ProgressStyle::with_template("{prefix:>10} [{elapsed_precise}] {wide_bar} {msg} ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    pb.set_prefix(prefix.to_string());
    pb
}

/// A progress bar over `len` units (e.g. permille of the strain limit), hidden when `quiet`
/// or when stderr is not a terminal; inside [`with_case`] a bar of the runner's display.
pub fn bar(len: u64, quiet: bool, prefix: &str) -> ProgressBar {
    let case = CASE.with(|c| {
        c.borrow_mut().as_mut().map(|c| {
            if let Some(w) = c.waiting.take() {
                w.finish_and_clear();
            }
            (c.multi.clone(), c.label.clone())
        })
    });
    if let Some((multi, label)) = case {
        let pb = multi.add(styled(len, &label));
        pb.enable_steady_tick(Duration::from_millis(500));
        return pb;
    }
    if !visible(quiet) {
        return ProgressBar::hidden();
    }
    let pb = styled(len, prefix);
    pb.enable_steady_tick(Duration::from_millis(500));
    pb
}

#[cfg(test)]
mod tests {
    use super::*;
    use indicatif::ProgressDrawTarget;

    #[test]
    fn lab_bars_join_the_runner_display_inside_a_case() {
        let multi = MultiProgress::with_draw_target(ProgressDrawTarget::hidden());
        let inside = with_case(&multi, "clay/h=0.3/seed1", || bar(1000, true, "ucs"));
        assert_eq!(inside.prefix(), "clay/h=0.3/seed1");
        assert_eq!(inside.length(), Some(1000));
        // outside a case, a quiet bar is hidden and nothing of the case is left over
        let outside = bar(1000, true, "ucs");
        assert!(outside.is_hidden());
        assert_ne!(outside.prefix(), "clay/h=0.3/seed1");
        // nested cases restore the outer one
        with_case(&multi, "outer", || {
            with_case(&multi, "inner", || {});
            assert_eq!(bar(1, true, "x").prefix(), "outer");
        });
    }
}
