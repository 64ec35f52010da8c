//! `gbdem reproduce --out DIR [--scale quick|paper]`: the seed paper's study end to end
//! (`gbdem_studies::run::reproduce`): the Table-1 tests, the clay-fraction and grain-count
//! sweeps over several seeds, then `report.md` and `report.html`; here the flags, the
//! progress and the verdicts.

use std::time::Instant;

use anyhow::Result;
use gbdem_run::MaterialRef;
use gbdem_studies::reproduce::Scale;
use gbdem_studies::run::reproduce::{Part, Reproduction};

use crate::cli::{ReproduceArgs, ReproducePart, ScaleArg};
use crate::progress::Console;

/// `gbdem reproduce`.
pub fn run(args: &ReproduceArgs) -> Result<()> {
    let started = Instant::now();
    let reproduction = Reproduction {
        out: args.out.clone(),
        scale: match args.scale {
            ScaleArg::Quick => Scale::Quick,
            ScaleArg::Paper => Scale::Paper,
        },
        seeds: args.seeds,
        material: match &args.config {
            Some(p) => MaterialRef::File(p.clone()),
            None => MaterialRef::Preset(args.preset.clone()),
        },
        overrides: args.set.clone(),
        parts: args
            .only
            .iter()
            .map(|p| match p {
                ReproducePart::Table1 => Part::Table1,
                ReproducePart::Clay => Part::Clay,
                ReproducePart::Grains => Part::Grains,
            })
            .collect(),
        report_only: args.report_only,
        plan_only: args.plan,
        threads_per_case: args.threads_per_case,
    };
    if args.slurm.slurm {
        let opts = super::common::slurm_options(&args.slurm, args.threads_per_case)?;
        let (out, n, sub) = gbdem_studies::run::reproduce::submit(&reproduction, &opts)?;
        let headline = format!("reproduce: {n} runs → {}", out.display());
        super::common::report_submitted("reproduce", headline, &sub);
        return Ok(());
    }
    let console = Console::study(args.quiet || args.report_only || args.plan);
    let outcome = gbdem_studies::run::reproduce::run(&reproduction, &console)?;
    drop(console);
    if !args.quiet {
        for v in outcome.verdicts() {
            eprintln!("- {v}");
        }
        if !outcome.missing.is_empty() {
            eprintln!(
                "{} of {} runs not finished",
                outcome.missing.len(),
                outcome.runs
            );
        }
        eprintln!(
            "→ {}/{stem}.md and {stem}.html ({:.1} min)",
            outcome.out.display(),
            started.elapsed().as_secs_f64() / 60.0,
            stem = outcome.stem
        );
    }
    Ok(())
}
