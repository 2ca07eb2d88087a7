//! Thread pools by size, built once and reused.

use crate::error::{Error, Result};
use rayon::ThreadPool;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Largest thread count accepted.
pub const MAX_THREADS: usize = 1024;

/// Runs `work` on a pool of `threads` threads (`None`: rayon's global pool, all cores).
/// Results never depend on the thread count: work is split into independent tasks whose sums
/// are each computed in a fixed order.
pub fn with_threads<R: Send>(threads: Option<usize>, work: impl FnOnce() -> R + Send) -> Result<R> {
    let Some(n) = threads else {
        return Ok(work());
    };
    crate::error::check_count("threads", n, 1, MAX_THREADS)?;
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<ThreadPool>>>> = OnceLock::new();
    let pool = {
        let mut pools = POOLS
            .get_or_init(Default::default)
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        match pools.get(&n) {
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
                pools.insert(n, Arc::clone(&p));
                p
            }
        }
    };
    Ok(pool.install(work))
}
