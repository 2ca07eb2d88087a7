//! Where the work runs: a small cache of rayon pools by size (feature `parallel`), or the
//! calling thread alone (without it). Results are the same either way, bit for bit: work is
//! split into independent tasks whose sums each run in a fixed order.
//!
//! `iter` gives the engine one way to write its task loops (`par_iter`, `par_chunks`,
//! `map_init`) that is rayon's with the feature and std's iterators without it.

pub(crate) mod iter;
#[cfg(feature = "parallel")]
mod pools;

use crate::error::Result;
pub use crate::limits::MAX_THREADS;
#[cfg(feature = "parallel")]
pub use pools::{cached_pool_sizes, live_pool_threads, CACHED_POOLS, CACHED_POOL_THREADS};

/// Runs `work` on a pool of `threads` threads (`None`: one per core). Results never depend on
/// the thread count: work is split into independent tasks whose sums are each computed in a
/// fixed order.
///
/// At most [`CACHED_POOLS`] pools (and [`CACHED_POOL_THREADS`] threads) are kept, so that
/// calls with many different thread counts do not leave thousands of threads behind; a pool
/// still in use when it is evicted lives until its call ends. An evicted pool's threads are
/// joined by whoever drops its last reference (outside the cache's lock): when that returns,
/// their work has ended ([`live_pool_threads`] no longer counts them), though the OS may list
/// them for a moment more, until the kernel has reaped them.
///
/// Pools are cached per process id: a child made by `fork` (e.g. multiprocessing's default
/// start method on Linux) inherits the parent's pools without their threads, and would wait
/// on them forever; it gets fresh pools instead. rayon's global pool is never used here for
/// the same reason.
///
/// Refuses a count outside 1 ..= [`MAX_THREADS`] with [`Error::OutOfRange`](crate::Error),
/// or one the system cannot start.
#[cfg(feature = "parallel")]
pub fn with_threads<R: Send>(threads: Option<usize>, work: impl FnOnce() -> R + Send) -> Result<R> {
    let n = match threads {
        Some(n) => {
            crate::error::check_count("threads", n, 1, MAX_THREADS)?;
            n
        }
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    pools::install(n, work)
}

/// Runs `work` on the calling thread: this build has no thread pools (the `parallel` feature
/// is off). A count outside 1 ..= [`MAX_THREADS`] is still refused, so that a caller's
/// mistake does not depend on the build.
#[cfg(not(feature = "parallel"))]
pub fn with_threads<R: Send>(threads: Option<usize>, work: impl FnOnce() -> R + Send) -> Result<R> {
    if let Some(n) = threads {
        crate::error::check_count("threads", n, 1, MAX_THREADS)?;
    }
    Ok(work())
}

#[cfg(test)]
mod tests {
    use super::with_threads;

    #[test]
    fn a_thread_count_outside_the_range_is_refused_in_every_build() {
        for n in [0, MAX_THREADS + 1] {
            let err = with_threads(Some(n), || ()).unwrap_err().to_string();
            assert!(err.contains("threads"), "{err}");
        }
        assert_eq!(with_threads(Some(3), || 7).unwrap(), 7);
    }

    #[cfg(not(feature = "parallel"))]
    #[test]
    fn without_the_parallel_feature_work_runs_on_the_calling_thread() {
        let caller = std::thread::current().id();
        assert_eq!(
            with_threads(Some(8), || std::thread::current().id()).unwrap(),
            caller
        );
        assert_eq!(
            with_threads(None, || std::thread::current().id()).unwrap(),
            caller
        );
    }

    use super::MAX_THREADS;
}
