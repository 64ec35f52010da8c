//! # gbdem-run
//!
//! The run layer of gbdem: everything between a resolved material model and a finished run
//! folder, for the CLI, a script or a cluster job alike.
//!
//! * [`model`]: where a material comes from ([`ModelSource`]) and what it resolves to
//!   ([`Model`]);
//! * [`specimen`]: genesis from a model, the specimen folder, loading a specimen back;
//! * [`lab`]: the lab commands in run folders ([`RunFolder`]: create, resume, run), with
//!   checkpoints, stops on request and the folder's plan;
//! * [`outputs`]: the files of a finished run (summary, CSV, figures, snapshots, Table 1), with
//!   [`report`] (the crack and AE analysis files, history and crack CSVs, snapshots, the
//!   specimen's VTU and picture);
//! * [`summary`]: `summary.json` as types ([`RunSummary`] and the others), versioned;
//! * [`properties`] and [`failure`]: the Table-1 properties of a set of runs, and whether a run
//!   failed;
//! * [`case`], [`test_spec`] and [`runner`]: the cases of a study, the test each runs, and the
//!   parallel case runner;
//! * [`state`]: the checkpoint payload of a lab run and the checks of a loaded one;
//! * [`slurm`]: a study's batch scripts for a Slurm cluster and their submission;
//! * [`folder`]: making and locking folders; [`observe`]: progress and events out;
//!   [`error`]: input errors and interrupted runs.
//!
//! No printing: what a run has to say goes to an [`Observer`].

pub mod case;
pub mod error;
pub mod failure;
pub mod folder;
pub mod lab;
pub mod model;
pub mod observe;
pub mod outputs;
pub mod properties;
pub mod report;
pub mod runner;
pub mod slurm;
pub mod specimen;
pub mod state;
pub mod summary;
pub mod test_spec;

pub use case::{Job, JobResult};
pub use lab::{LabCommand, LabOutcome, LabRequest, RunFolder};
pub use model::{MaterialRef, Model, ModelSource};
pub use observe::{LabProgress, Observer, Silent};
pub use summary::RunSummary;
pub use test_spec::TestSpec;
