//! The case runner of the studies: `threads / per_case` workers (at least one), each running
//! one case at a time in its own rayon pool of `per_case` threads, so every case gives the
//! same result whatever the thread counts. A stop request (the observer's) stops every
//! running case at its next check with its state saved; the runner then starts no new case
//! and returns the error, and running the same jobs again continues.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};

use crate::case::{Job, JobResult};
use crate::observe::Observer;
use crate::summary::RunSummary;

/// What a case's lab run may tell the study's observer: its progress, its warnings (named by
/// the case), and whether to stop; its notes stay quiet.
struct CaseObserver<'a> {
    label: &'a str,
    study: &'a dyn Observer,
}

impl Observer for CaseObserver<'_> {
    fn warning(&self, line: &str) {
        self.study.warning(&format!("case {}: {line}", self.label));
    }

    fn lab_progress(&self, test: &str) -> Box<dyn crate::LabProgress + '_> {
        self.study.lab_progress(test)
    }

    fn should_stop(&self, step: u64) -> bool {
        self.study.should_stop(step)
    }
}

/// How many cases run at once when each takes `per_case` threads of the current pool: the
/// pool's threads divided by `per_case` (at least 1, at most the number of jobs).
pub fn worker_count(per_case: usize, jobs: usize) -> usize {
    (rayon::current_num_threads() / per_case.max(1)).clamp(1, jobs.max(1))
}

/// A one-line digest of a run (strength, E, cracks, seconds) for progress lines.
pub fn digest(s: &RunSummary) -> String {
    let mut parts = Vec::new();
    if let Some(v) = s.tensile_strength_mpa {
        parts.push(format!("tensile strength {v:.3} MPa"));
    }
    if let Some(v) = s.peak_sigma1_mpa {
        parts.push(format!("peak σ1 {v:.2} MPa"));
    } else if let Some(v) = s.ucs_mpa {
        parts.push(format!("UCS {v:.2} MPa"));
    }
    if s.test != "brazilian"
        && let Some(v) = s.young_gpa
    {
        parts.push(format!("E {v:.2} GPa"));
    }
    parts.push(format!("{} cracks", s.cracks.total));
    parts.push(format!("{:.1} s", s.wall_seconds));
    parts.join(", ")
}

/// Run the jobs on [`worker_count`] workers, one case each at a time, each case in a pool of
/// `per_case` threads (results are identical for any value); results in job order. Each case
/// runs inside `observer.around_case`, and its end is told to `observer.case_finished`.
/// `on_done` is called on the worker's thread after each case that this call ran to its end
/// (not for cases read back). The first error stops the dispatch of new jobs and is returned
/// once the running ones have stopped.
pub fn run_jobs(
    jobs: &[Job],
    per_case: usize,
    observer: &dyn Observer,
    on_done: &(dyn Fn() + Sync),
) -> Result<Vec<JobResult>> {
    let workers = worker_count(per_case, jobs.len());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<JobResult>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let n = jobs.len();
    observer.cases_planned(n);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                let pool = match rayon::ThreadPoolBuilder::new()
                    .num_threads(per_case.max(1))
                    .build()
                {
                    Ok(p) => p,
                    Err(e) => {
                        stop.store(true, Ordering::SeqCst);
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i < n
                            && let Ok(mut r) = results.lock()
                        {
                            r[i] = Some(Err(anyhow::anyhow!("cannot start a worker: {e}")));
                        }
                        return;
                    }
                };
                loop {
                    if stop.load(Ordering::SeqCst) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= n {
                        break;
                    }
                    let job = &jobs[i];
                    let t = Instant::now();
                    let mut outcome = None;
                    pool.install(|| {
                        let case = CaseObserver {
                            label: &job.label,
                            study: observer,
                        };
                        observer.around_case(&job.label, &mut || {
                            outcome = Some(job.execute(&case));
                        })
                    });
                    let r = outcome
                        .unwrap_or_else(|| Err(anyhow::anyhow!("the case did not run")))
                        .with_context(|| format!("case {}", job.label));
                    let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                    match &r {
                        Ok(res) => observer.case_finished(
                            k,
                            n,
                            &job.label,
                            &digest(&res.summary),
                            res.earlier,
                            t.elapsed().as_secs_f64(),
                        ),
                        Err(_) => stop.store(true, Ordering::SeqCst),
                    }
                    let fresh = matches!(&r, Ok(res) if !res.earlier);
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(r);
                    }
                    if fresh {
                        on_done();
                    }
                }
            });
        }
    });
    let results = results
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a worker panicked"))?;
    let mut out = Vec::with_capacity(n);
    let mut first_err = None;
    for r in results {
        match r {
            Some(Ok(v)) => out.push(v),
            Some(Err(e)) if first_err.is_none() => first_err = Some(e),
            _ => {}
        }
    }
    if let Some(e) = first_err {
        let finished = out.len();
        return Err(e.context(format!(
            "stopped with {finished} of {n} cases finished; run the same command again to continue (finished cases are not run again)"
        )));
    }
    Ok(out)
}
