//! Progress display: a bar with step, strain, stress, cracks and ETA on a terminal; nothing
//! with `--quiet` or without a terminal.
//!
//! The studies runner shows one bar per running case under a line of finished cases: it runs
//! each case inside [`with_case`], and the lab run's [`bar`] then joins the runner's
//! [`MultiProgress`], labelled with the case, whatever `quiet` the case was started with.

use std::cell::RefCell;
use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{MultiProgress, ProgressBar, ProgressFinish, ProgressStyle};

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
