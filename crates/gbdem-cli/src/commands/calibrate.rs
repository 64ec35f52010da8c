//! `gbdem calibrate CAL.toml --out DIR`: tune micro-parameters so the seed-averaged lab
//! properties meet the targets (`gbdem_studies::run::calibrate`); one line per evaluation on
//! stderr unless `--quiet`, the target table on stdout.

use anyhow::Result;
use gbdem_studies::report::{calibration::target_rows, pct, sig};

use crate::cli::CalibrateArgs;
use crate::progress::Console;

/// `gbdem calibrate`.
pub fn run(args: &CalibrateArgs) -> Result<()> {
    if args.slurm.slurm {
        let opts = super::common::slurm_options(&args.slurm, args.threads_per_case)?;
        let (out, cpus, sub) =
            gbdem_studies::run::calibrate::submit(&args.spec, args.out.clone(), &opts)?;
        let headline = format!("calibrate: one job on {cpus} CPUs → {}", out.display());
        super::common::report_submitted("calibrate", headline, &sub);
        return Ok(());
    }
    let console = Console::new(args.quiet);
    let cal = gbdem_studies::run::calibrate::run(
        &args.spec,
        args.out.clone(),
        args.threads_per_case,
        &console,
    )?;
    if !args.quiet {
        let best = cal.outcome.best();
        eprintln!("stopped: {}", cal.outcome.stop.text());
        for (p, x) in cal.problem.parameters.iter().zip(&best.params) {
            eprintln!("  {} = {}", p.name, sig(*x, 6));
        }
    }
    println!("| property | target | achieved | difference (%) |\n|---|---|---|---|");
    for (label, target, got, d) in target_rows(&cal.problem, &cal.outcome) {
        println!(
            "| {label} | {} | {} | {} |",
            sig(target, 4),
            sig(got, 4),
            pct(d)
        );
    }
    if !args.quiet {
        eprintln!(
            "→ {}/{} and calibration.md",
            cal.out.display(),
            gbdem_studies::files::calibration::MATERIAL_FILE
        );
    }
    Ok(())
}
