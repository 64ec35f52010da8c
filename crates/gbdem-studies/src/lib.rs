//! gbdem studies: parameter sweeps, polynomial fits, automatic calibration, and the
//! end-to-end reproduction of the seed paper (Wang et al. 2025) with its report.
//!
//! The crate plans, runs and reduces: its cases run through the run layer (`gbdem-run`'s case
//! runner), and their typed summaries come back. The math lives in modules without I/O:
//!
//! * [`spec`] and [`cases`]: the sweep specification (`SWEEP.toml`) and its expansion into
//!   cases with stable ids and folder names;
//! * [`flatten`] and [`aggregate`]: summary JSON → numeric columns → per-point mean and
//!   standard deviation over seeds;
//! * [`fits`]: polynomial fits of chosen columns against a swept value;
//! * [`properties`] and [`failure`] (re-exported from the run layer): the six Table-1
//!   properties from a set of runs, and whether a run failed;
//! * [`calibrate`]: the calibration specification (`CAL.toml`), objective, the Nelder–Mead
//!   driver and its evaluation cache;
//! * [`reproduce`] and [`paper`]: the paper's study and its numbers;
//! * [`run`]: running a sweep, the reproduction and a calibration into their folders (the
//!   CLI's `sweep`, `reproduce`, `calibrate`);
//! * [`format`](mod@format): how numbers are written in tables, reports and progress lines;
//! * [`report`]: the comparison rules and the report documents (Markdown and HTML text).
//!
//! Only [`files`] reads and writes files (atomically, through gbdem-output).

#![warn(missing_docs)]

pub mod aggregate;
pub mod calibrate;
pub mod cases;
pub mod error;
pub mod files;
pub mod fits;
pub mod flatten;
pub mod format;
pub mod paper;
pub mod parse;
pub mod report;
pub mod reproduce;
pub mod run;
pub mod spec;

pub use error::{Result, StudyError};
/// The Table-1 properties and the failure readings live in the run layer, with the summary
/// type they read.
pub use gbdem_run::{failure, properties};
