//! What the commands share: loading the material model, preparing the output folder, writing
//! JSON, and turning library errors into the right exit code.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use gbdem_io::config::{MaterialFile, ResolvedConfig};

use crate::cli::ModelArgs;
use crate::exit::input;

/// The material model of a run: the (overridden) file text and its SI resolution.
pub struct Model {
    /// The file after `--set`, as written into the run folder.
    pub text: String,
    /// The resolved configuration (quick variant applied when asked).
    pub config: ResolvedConfig,
    /// Seed of the genesis.
    pub seed: u64,
    /// Short name for default folder names.
    pub name: String,
}

/// Load, override, validate and resolve the material model. Every error is an input error
/// (exit code 2) that names the file and the key.
pub fn load_model(args: &ModelArgs) -> Result<Model> {
    let file = match &args.config {
        Some(path) => MaterialFile::load_with_overrides(path, &args.set),
        None => MaterialFile::preset(&args.preset).and_then(|f| f.with_overrides(&args.set)),
    }
    .map_err(|e| input(e.to_string()))?;
    let config = file
        .resolve_with(args.quick)
        .map_err(|e| input(e.to_string()))?;
    let text = file.to_toml_string().map_err(|e| input(e.to_string()))?;
    let seed = args.seed.unwrap_or(config.seed);
    let mut name = config.name.clone();
    if args.quick {
        name.push_str("-quick");
    }
    Ok(Model {
        text,
        config,
        seed,
        name,
    })
}

/// The lock file of a run or study folder.
pub const LOCK_FILE: &str = ".gbdem.lock";

/// An exclusive lock on a run or study folder, held while a command works in it, so two
/// processes never write the same folder. The operating system releases it when the process
/// ends, however it ends; the (empty) lock file stays.
pub struct FolderLock {
    _file: std::fs::File,
}

/// Lock `dir` (which must exist) for this process; another gbdem process working in it is an
/// input error. Where the file system cannot lock, the folder is used unlocked.
pub fn lock_folder(dir: &Path) -> Result<FolderLock> {
    let path = dir.join(LOCK_FILE);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .with_context(|| format!("creating {}", path.display()))?;
    match file.try_lock() {
        Ok(()) | Err(std::fs::TryLockError::Error(_)) => Ok(FolderLock { _file: file }),
        Err(std::fs::TryLockError::WouldBlock) => Err(input(format!(
            "{}: another gbdem process is working in this folder; wait for it to finish (or stop it) first",
            dir.display()
        ))),
    }
}

/// How many folders above a run folder may hold the lock of the command that runs it (a sweep
/// or reproduction locks `OUT`, and its cases live in `OUT/<part>/cases/<point>/seed<n>`).
const LOCK_ANCESTORS: usize = 5;

/// Lock a finished run folder for a command that rewrites its files (`analyze`): like
/// [`lock_folder`], and also refused while a gbdem process holds the lock of a folder above it
/// (a triaxial, sweep or reproduction that may still be writing this case).
pub fn lock_run_folder(dir: &Path) -> Result<FolderLock> {
    for above in dir.ancestors().skip(1).take(LOCK_ANCESTORS) {
        let path = above.join(LOCK_FILE);
        let Ok(file) = std::fs::OpenOptions::new().write(true).open(&path) else {
            continue;
        };
        if let Err(std::fs::TryLockError::WouldBlock) = file.try_lock() {
            return Err(input(format!(
                "{}: another gbdem process is working in {}, which holds this run; wait for it \
                 to finish (or stop it) first",
                dir.display(),
                above.display()
            )));
        }
    }
    lock_folder(dir)
}

/// Create the output folder: `out`, or `runs/<default>`; it must not exist or be empty (a
/// lock file alone counts as empty).
pub fn prepare_out(out: &Option<PathBuf>, default: &str) -> Result<PathBuf> {
    let dir = out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(default));
    if dir.exists() && !dir.is_dir() {
        return Err(input(format!(
            "--out {}: expected a folder, but this is a file",
            dir.display()
        )));
    }
    if dir.exists() {
        let non_empty = std::fs::read_dir(&dir)
            .with_context(|| format!("reading {}", dir.display()))?
            .filter_map(|e| e.ok())
            .any(|e| e.file_name() != LOCK_FILE);
        if non_empty {
            return Err(input(format!(
                "{}: the output folder exists and is not empty; choose another --out, or continue an interrupted run with --resume {}",
                dir.display(),
                dir.display()
            )));
        }
    }
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}

/// Write `value` as pretty JSON to `path` atomically.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value)? + "\n";
    gbdem_io::atomic::write_atomic(path, text.as_bytes())?;
    Ok(())
}

/// The gbdem version string.
pub fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// Map a library error: input errors (naming a key) get exit code 2.
pub fn lab_error(e: gbdem_lab::LabError) -> anyhow::Error {
    match e {
        gbdem_lab::LabError::Invalid { .. } | gbdem_lab::LabError::Specimen(_) => {
            input(e.to_string())
        }
        other => anyhow::Error::new(other),
    }
}

/// Map a specimen error: input errors get exit code 2.
pub fn specimen_error(e: gbdem_specimen::SpecimenError) -> anyhow::Error {
    match e {
        gbdem_specimen::SpecimenError::Invalid { .. }
        | gbdem_specimen::SpecimenError::Grains(_) => input(e.to_string()),
        other => anyhow::Error::new(other),
    }
}
