//! The rayon pool of a run, sized by `--threads`.

/// Run `f` inside a rayon pool of `threads` threads (all cores when `None`).
pub fn with_pool<T>(
    threads: Option<usize>,
    f: impl FnOnce() -> anyhow::Result<T> + Send,
) -> anyhow::Result<T>
where
    T: Send,
{
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(crate::exit::input("--threads must be at least 1"));
        }
        b = b.num_threads(n);
    }
    let pool = b
        .build()
        .map_err(|e| crate::exit::input(format!("--threads: cannot start the threads: {e}")))?;
    pool.install(f)
}

/// Number of threads of the current pool.
pub fn current() -> usize {
    rayon::current_num_threads()
}
