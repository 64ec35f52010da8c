//! `gbdem ucs`, `gbdem brazilian`, `gbdem triaxial`, `gbdem characterize`: a lab command in
//! its run folder (`gbdem_run::lab`), with progress, Ctrl-C and the result on stderr (and the
//! Table-1 comparison of `characterize` on stdout).

use anyhow::Result;
use gbdem_run::{LabCommand, LabOutcome, LabRequest, RunFolder, RunSummary};

use crate::cli::{LabArgs, TriaxialArgs};
use crate::commands::common::model_source;
use crate::progress::Console;

/// Run `command` with the lab flags `args` and the confinements of `--confinement-mpa`.
pub fn run(args: &LabArgs, command: LabCommand, confinements_mpa: Option<Vec<f64>>) -> Result<()> {
    let folder = match &args.resume {
        Some(dir) => RunFolder::resume(dir, command)?,
        None => RunFolder::create(&LabRequest {
            command,
            model: model_source(&args.model),
            out: args.out.out.clone(),
            specimen: args.specimen.clone(),
            confinements_mpa,
        })?,
    };
    let console = Console::new(args.out.quiet);
    let outcome = folder.run(&console)?;
    let dir = folder.dir.display();
    match outcome {
        LabOutcome::Single(s) if !args.out.quiet => eprintln!("{} → {dir}", result_line(&s)),
        LabOutcome::Series(series, _) if !args.out.quiet => {
            eprintln!("Mohr–Coulomb: {} → {dir}", series.mohr_coulomb)
        }
        LabOutcome::Characterize(c) => {
            println!("{}", gbdem_run::outputs::table1_text(&c.table1))
        }
        _ => {}
    }
    Ok(())
}

/// `gbdem triaxial` and `gbdem characterize`.
pub fn series(args: &TriaxialArgs, command: LabCommand) -> Result<()> {
    run(&args.lab, command, args.confinement_mpa.clone())
}

/// The result of a UCS or Brazilian run in a line.
fn result_line(s: &RunSummary) -> String {
    match s.test.as_str() {
        "brazilian" => format!(
            "tensile strength {:.3} MPa, {} cracks",
            s.strength_mpa(),
            s.cracks.total
        ),
        _ => format!(
            "peak {:.2} MPa at {:.3}% strain, E {:.2} GPa, ν {:.3}, {} cracks",
            s.strength_mpa(),
            s.peak_axial_strain * 100.0,
            s.young_gpa.unwrap_or(f64::NAN),
            s.poisson.unwrap_or(f64::NAN),
            s.cracks.total
        ),
    }
}
