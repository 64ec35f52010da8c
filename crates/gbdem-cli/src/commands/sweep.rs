//! `gbdem sweep SWEEP.toml --out DIR`: a lab test over a list or grid of material values and
//! several seeds (`gbdem_studies::run::sweep`), cases in parallel, finished cases skipped on a
//! re-run; then `sweep.csv`, `points.csv`, `fits.json` and the fit figures, and a digest here.

use anyhow::Result;

use crate::cli::SweepArgs;
use crate::progress::Console;

/// `gbdem sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    if args.slurm.slurm {
        let opts = super::common::slurm_options(&args.slurm, args.threads_per_case)?;
        let (spec, out, n, sub) =
            gbdem_studies::run::sweep::submit_sweep(&args.spec, args.out.clone(), &opts)?;
        let headline = format!("sweep {}: {n} cases → {}", spec.name, out.display());
        super::common::report_submitted("sweep", headline, &sub);
        return Ok(());
    }
    if args.plan {
        let (spec, out, jobs, _lock) =
            gbdem_studies::run::sweep::plan_sweep(&args.spec, args.out.clone())?;
        if !args.quiet {
            eprintln!(
                "sweep {}: {} cases planned → {}/cases.json (run them with `gbdem case run {} --index N`, N = 0 … {})",
                spec.name,
                jobs.len(),
                out.display(),
                out.display(),
                jobs.len().saturating_sub(1)
            );
        }
        return Ok(());
    }
    let console = Console::study(args.quiet || args.report_only);
    let (spec, out, outcome) = if args.report_only {
        let (spec, out, outcome, missing) =
            gbdem_studies::run::sweep::report_sweep(&args.spec, args.out.clone())?;
        if !missing.is_empty() {
            eprintln!("not finished: {}", missing.join(", "));
        }
        (spec, out, outcome)
    } else {
        gbdem_studies::run::sweep::run_sweep(
            &args.spec,
            args.out.clone(),
            args.threads_per_case,
            &console,
        )?
    };
    drop(console);
    if args.quiet {
        return Ok(());
    }
    let col = spec.test.strength_column();
    for (p, s) in outcome.points.iter().zip(&outcome.stats) {
        if let Some(st) = s.get(&outcome.table, col) {
            eprintln!(
                "{}: {col} {} (n = {})",
                p.folder,
                gbdem_studies::report::pm(st.mean, st.std, 3),
                st.n
            );
        }
    }
    for f in &outcome.fits {
        match &f.fit {
            Ok(fit) => eprintln!(
                "fit {} against {}{}: {} (R² {:.4})",
                f.column,
                f.against,
                if f.group.is_empty() {
                    String::new()
                } else {
                    format!(" [{}]", f.group_label())
                },
                gbdem_studies::fits::equation(&fit.coefficients, "x"),
                fit.r_squared
            ),
            Err(e) => eprintln!("fit {}: {e}", f.column),
        }
    }
    eprintln!(
        "→ {}/sweep.csv, points.csv, fits.json{}",
        out.display(),
        outcome
            .figures
            .iter()
            .map(|f| format!(", {f}"))
            .collect::<String>()
    );
    Ok(())
}
