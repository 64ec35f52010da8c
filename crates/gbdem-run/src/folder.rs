//! Run and study folders: making them (never over another run's files), locking them for one
//! process, and writing JSON into them atomically.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::error::input;

/// The lock file of a run or study folder.
pub const LOCK_FILE: &str = ".gbdem.lock";

/// How many folders above a run folder may hold the lock of the command that runs it (a sweep
/// or reproduction locks `OUT`, and its cases live in `OUT/<part>/cases/<point>/seed<n>`).
const LOCK_ANCESTORS: usize = 5;

/// The gbdem version string, written into every summary and checkpoint.
pub fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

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
    // a lock held for a moment ([`is_locked`] probing it) is waited out
    for attempt in 0.. {
        match file.try_lock() {
            Ok(()) | Err(std::fs::TryLockError::Error(_)) => return Ok(FolderLock { _file: file }),
            Err(std::fs::TryLockError::WouldBlock) if attempt < LOCK_RETRIES => {
                std::thread::sleep(std::time::Duration::from_millis(50));
            }
            Err(std::fs::TryLockError::WouldBlock) => break,
        }
    }
    Err(input(format!(
        "{}: another gbdem process is working in this folder; wait for it to finish (or stop it) first",
        dir.display()
    )))
}

/// How many times (50 ms apart) [`lock_folder`] tries a lock another process holds.
const LOCK_RETRIES: u32 = 20;

/// Whether a gbdem process holds the lock of `dir` now (it runs there). Probes with a shared
/// lock, released at once; a process locking the folder at that moment waits it out.
pub fn is_locked(dir: &Path) -> bool {
    let Ok(file) = std::fs::File::open(dir.join(LOCK_FILE)) else {
        return false;
    };
    matches!(
        file.try_lock_shared(),
        Err(std::fs::TryLockError::WouldBlock)
    )
}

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

/// Whether `dir` holds anything but a lock file.
fn holds_files(dir: &Path) -> Result<bool> {
    Ok(std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok())
        .any(|e| e.file_name() != LOCK_FILE))
}

/// Create the output folder of a run: `out`, or `runs/<default>`; it must not exist or be
/// empty (a lock file alone counts as empty).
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
    if dir.exists() && holds_files(&dir)? {
        return Err(input(format!(
            "{}: the output folder exists and is not empty; choose another --out, or continue an interrupted run with --resume {}",
            dir.display(),
            dir.display()
        )));
    }
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    Ok(dir)
}

/// Make (or reopen) the output folder of a study: it must not exist, be empty, or hold a
/// study of this kind (its `marker` file).
pub fn prepare_study_dir(out: &Path, marker: &str) -> Result<()> {
    if out.exists() && holds_files(out)? && !out.join(marker).exists() {
        return Err(input(format!(
            "{}: the folder exists and does not hold a study of this kind (no {marker}); choose another --out",
            out.display()
        )));
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    Ok(())
}

/// Write `value` as pretty JSON (and a final newline) to `path` atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<()> {
    // through a `Value`, so object keys come out sorted, as in every summary gbdem wrote
    let value = serde_json::to_value(value)?;
    let text = serde_json::to_string_pretty(&value)? + "\n";
    gbdem_output::atomic::write_atomic(path, text.as_bytes())?;
    Ok(())
}
