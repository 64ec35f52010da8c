//! `gbdem case run DIR --index N` and `gbdem study status DIR`: one case of a study folder on
//! its own (`gbdem_run::case`), and the state of all of them.

use anyhow::Result;
use gbdem_run::case::{CaseStatus, run_case, status as case_status};
use gbdem_run::runner::digest;

use crate::cli::{CaseRunArgs, StudyStatusArgs};
use crate::progress::Console;

/// `gbdem case run`.
pub fn run(args: &CaseRunArgs) -> Result<()> {
    let console = Console::new(args.quiet);
    let r = run_case(&args.study_dir, args.index, &console)?;
    if !args.quiet {
        eprintln!(
            "case {}: {}{}",
            args.index,
            digest(&r.summary),
            if r.earlier { " (finished earlier)" } else { "" }
        );
    }
    Ok(())
}

/// `gbdem study status`: the counts on stderr, then one line per case on stdout (index,
/// status, label, tab-separated).
pub fn status(args: &StudyStatusArgs) -> Result<()> {
    let cases = case_status(&args.study_dir)?;
    let count = |s: CaseStatus| cases.iter().filter(|(_, c)| *c == s).count();
    eprintln!(
        "{}: {} cases: {} finished, {} running, {} stopped, {} failed, {} not started",
        args.study_dir.display(),
        cases.len(),
        count(CaseStatus::Finished),
        count(CaseStatus::Running),
        count(CaseStatus::Stopped),
        count(CaseStatus::Failed),
        count(CaseStatus::NotStarted)
    );
    if let Some(line) = gbdem_run::slurm::status_line(&args.study_dir) {
        eprintln!("{line}");
    }
    for (k, (job, s)) in cases.iter().enumerate() {
        println!("{k}\t{}\t{}", s.name(), job.label);
    }
    Ok(())
}
