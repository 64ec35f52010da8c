//! Crash-safe file writes: write a temporary file in the target's folder, flush and sync it, then
//! rename it over the target.
//!
//! A reader (or a crash) therefore sees either the old file or the complete new one, never a
//! half-written file. The folder must already exist. If the target is a symbolic link, the link
//! itself is replaced by a regular file. On failure the temporary file is removed and the target
//! is left untouched.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::IoError;

/// Counter that keeps temporary names unique between threads of one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically (see the [module docs](self)).
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), IoError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes `path` atomically from a streaming writer: `write` receives a buffered writer on a
/// temporary file; when it returns `Ok`, the file is flushed, synced and renamed over `path`.
///
/// If `write` returns an error (or panics), the temporary file is deleted and `path` is unchanged.
/// An error from `write` is reported as [`IoError::Write`] naming `path`.
pub fn write_atomic_with<F>(path: impl AsRef<Path>, write: F) -> Result<(), IoError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let path = path.as_ref();
    let werr = |error| IoError::Write {
        path: path.to_path_buf(),
        error,
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| IoError::invalid(path, "the path does not name a file"))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };

    let (file, temp) = create_temp(dir, file_name).map_err(werr)?;
    let guard = TempGuard { path: Some(temp) };

    let mut writer = BufWriter::with_capacity(1 << 16, file);
    write(&mut writer).map_err(werr)?;
    let file = writer.into_inner().map_err(|e| werr(e.into_error()))?;
    file.sync_all().map_err(werr)?;
    drop(file);

    let temp = guard.commit();
    if let Err(error) = fs::rename(&temp, path) {
        let _ = fs::remove_file(&temp);
        return Err(werr(error));
    }
    sync_dir(dir);
    Ok(())
}

/// Creates a fresh temporary file `.<name>.<pid>.<n>.tmp` next to the target.
fn create_temp(dir: &Path, file_name: &std::ffi::OsStr) -> io::Result<(File, PathBuf)> {
    let pid = std::process::id();
    loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut name = std::ffi::OsString::from(".");
        name.push(file_name);
        name.push(format!(".{pid}.{n}.tmp"));
        let temp = dir.join(name);
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(f) => return Ok((f, temp)),
            // A stale file from a crashed process with a recycled pid: try the next number.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Makes the rename durable by syncing the folder. Best effort: some file systems refuse to sync
/// a directory, and the file content is already safe at this point.
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

/// Deletes the temporary file unless the write was committed.
struct TempGuard {
    path: Option<PathBuf>,
}

impl TempGuard {
    fn commit(mut self) -> PathBuf {
        self.path.take().unwrap_or_default()
    }
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.path.take() {
            let _ = fs::remove_file(p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::TempDir;

    fn leftovers(dir: &Path) -> Vec<String> {
        fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    }

    #[test]
    fn writes_and_replaces() {
        let dir = TempDir::new();
        let p = dir.path().join("a.txt");
        write_atomic(&p, b"first").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"first");
        write_atomic(&p, b"second, longer").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"second, longer");
        write_atomic(&p, b"").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"");
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn streaming_writer() {
        let dir = TempDir::new();
        let p = dir.path().join("s.txt");
        write_atomic_with(&p, |w| {
            for i in 0..1000 {
                writeln!(w, "line {i}")?;
            }
            Ok(())
        })
        .unwrap();
        let text = fs::read_to_string(&p).unwrap();
        assert_eq!(text.lines().count(), 1000);
        assert!(text.ends_with("line 999\n"));
    }

    #[test]
    fn failed_write_keeps_old_file_and_cleans_up() {
        let dir = TempDir::new();
        let p = dir.path().join("keep.txt");
        write_atomic(&p, b"old").unwrap();
        let err = write_atomic_with(&p, |w| {
            w.write_all(b"partial new content")?;
            Err(io::Error::other("simulated failure"))
        })
        .unwrap_err();
        assert!(matches!(err, IoError::Write { .. }));
        let msg = err.to_string();
        assert!(
            msg.contains("keep.txt") && msg.contains("simulated failure"),
            "{msg}"
        );
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn panicking_writer_cleans_up() {
        let dir = TempDir::new();
        let p = dir.path().join("panic.txt");
        let r = std::panic::catch_unwind(|| {
            let _ = write_atomic_with(&p, |_w| panic!("boom"));
        });
        assert!(r.is_err());
        assert!(!p.exists());
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn missing_folder_is_an_error_naming_the_file() {
        let dir = TempDir::new();
        let p = dir.path().join("no_such_dir").join("x.bin");
        let err = write_atomic(&p, b"x").unwrap_err();
        assert!(matches!(err, IoError::Write { .. }));
        assert!(err.to_string().contains("x.bin"));
        assert_eq!(err.path(), p);
    }

    #[test]
    fn path_without_file_name_is_rejected() {
        let err = write_atomic("..", b"x").unwrap_err();
        assert!(matches!(err, IoError::InvalidInput { .. }), "{err}");
    }

    #[test]
    fn concurrent_writers_to_one_target() {
        let dir = TempDir::new();
        let p = dir.path().join("race.txt");
        std::thread::scope(|s| {
            for t in 0..4u8 {
                let p = &p;
                s.spawn(move || {
                    for _ in 0..20 {
                        write_atomic(p, &[b'a' + t; 4096]).unwrap();
                    }
                });
            }
        });
        let content = fs::read(&p).unwrap();
        assert_eq!(content.len(), 4096);
        assert!(content.iter().all(|&b| b == content[0]));
        assert!(leftovers(dir.path()).is_empty());
    }
}
