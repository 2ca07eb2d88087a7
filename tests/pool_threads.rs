//! Thread pools are bounded and their threads are joined when they are evicted: a caller that
//! cycles through many thread counts is left with at most the cached pools' threads.
//!
//! One test in its own binary, so that no other test's pools change the thread count it reads.

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use gravkernel::low_level::CACHED_POOL_THREADS;
use gravkernel::with_threads;

/// Threads of this process, from /proc (Linux); `None` elsewhere.
fn os_threads() -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("Threads:"))
        .and_then(|n| n.trim().parse().ok())
}

#[test]
fn evicted_pools_leave_no_threads_behind() {
    let Some(base) = os_threads() else { return };
    let mut peak = base;
    for _round in 0..2 {
        for n in 1..=100 {
            assert_eq!(
                with_threads(Some(n), rayon::current_num_threads).unwrap(),
                n
            );
            peak = peak.max(os_threads().unwrap());
        }
    }
    // The cache holds at most CACHED_POOL_THREADS threads, plus the pool just used (up to 100).
    let bound = base + CACHED_POOL_THREADS + 100;
    assert!(peak <= bound, "{peak} threads at the peak, over {bound}");
    // Sampled right after the calls, with nothing left to finish: every evicted thread joined.
    let cached: usize = gravkernel::low_level::cached_pool_sizes().iter().sum();
    assert!(
        os_threads().unwrap() <= base + cached,
        "{} threads, base {base} + cached {cached}",
        os_threads().unwrap()
    );
}
