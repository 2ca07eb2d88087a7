//! Thread pools by size, built once per process and reused.

use crate::error::{Error, Result};
use rayon::ThreadPool;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Largest thread count accepted.
pub const MAX_THREADS: usize = 1024;

/// Runs `work` on a pool of `threads` threads (`None`: one per core). Results never depend on
/// the thread count: work is split into independent tasks whose sums are each computed in a
/// fixed order.
///
/// Pools are cached per process id: a child made by `fork` (e.g. multiprocessing's default
/// start method on Linux) inherits the parent's pools without their threads, and would wait
/// on them forever; it gets fresh pools instead. rayon's global pool is never used here for
/// the same reason.
pub fn with_threads<R: Send>(threads: Option<usize>, work: impl FnOnce() -> R + Send) -> Result<R> {
    let n = match threads {
        Some(n) => {
            crate::error::check_count("threads", n, 1, MAX_THREADS)?;
            n
        }
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    type Pools = Mutex<HashMap<(u32, usize), Arc<ThreadPool>>>;
    static POOLS: OnceLock<Pools> = OnceLock::new();
    let key = (std::process::id(), n);
    let pool = {
        let mut pools = POOLS
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        match pools.get(&key) {
            Some(p) => Arc::clone(p),
            None => {
                let p = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| Error::OutOfRange {
                        field: "threads".into(),
                        value: n as f64,
                        allowed: format!("a count the system can start ({e})"),
                    })?;
                let p = Arc::new(p);
                pools.insert(key, Arc::clone(&p));
                // Pools inherited across a fork are kept (never dropped): dropping one would
                // signal threads that do not exist in this process.
                p
            }
        }
    };
    Ok(pool.install(work))
}
