//! Test helpers of the gbdem crates (not part of the API): a self-deleting temporary folder
//! (no extra dev-dependency).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh folder under the system temp dir, removed with its content on drop.
pub struct TempDir {
    path: PathBuf,
}

impl TempDir {
    /// Creates a new unique folder.
    pub fn new() -> Self {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!("gbdem-test-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        TempDir { path }
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Default for TempDir {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if std::env::var_os("GBDEM_KEEP_TEST_FILES").is_none() {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}
