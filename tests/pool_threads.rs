//! Thread pools are bounded and their threads are joined when they are evicted: a caller that
//! cycles through many thread counts is left with at most the cached pools' threads.
//!
//! What eviction guarantees is that an evicted pool's threads have ended their work and been
//! joined when it returns: `live_pool_threads` counts them out on the threads themselves, so
//! that figure is exact whatever the load. The OS lists a joined thread until the kernel has
//! reaped it, moments later but unboundedly so on a busy machine (issue 23, item 8: "435
//! threads, base 2 + cached 394" under three busy loops), so the OS count is only required to
//! come down within a generous timeout.
//!
//! One test in its own binary, so that no other test's pools change the thread count it reads.

#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use gravkernel::low_level::{cached_pool_sizes, live_pool_threads, CACHED_POOL_THREADS};
use gravkernel::with_threads;
use std::time::{Duration, Instant};

/// How long the kernel may take to reap joined threads on a loaded machine.
const REAP_TIMEOUT: Duration = Duration::from_secs(30);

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
    let base = os_threads();
    let mut peak = 0;
    for _round in 0..2 {
        for n in 1..=100 {
            assert_eq!(
                with_threads(Some(n), rayon::current_num_threads).unwrap(),
                n
            );
            // Exact right after each call: every evicted pool's threads have been joined.
            let cached: usize = cached_pool_sizes().iter().sum();
            assert_eq!(
                live_pool_threads(),
                cached,
                "pools {:?}",
                cached_pool_sizes()
            );
            peak = peak.max(live_pool_threads());
        }
    }
    // The cache holds at most CACHED_POOL_THREADS threads, plus the pool just used (up to 100).
    let bound = CACHED_POOL_THREADS + 100;
    assert!(
        peak <= bound,
        "{peak} live pool threads at the peak, over {bound}"
    );
    let Some(base) = base else { return };
    // The OS forgets the joined threads once the kernel has reaped them.
    let cached: usize = cached_pool_sizes().iter().sum();
    let start = Instant::now();
    let mut listed = os_threads().unwrap();
    while listed > base + cached && start.elapsed() < REAP_TIMEOUT {
        std::thread::sleep(Duration::from_millis(20));
        listed = os_threads().unwrap();
    }
    assert!(
        listed <= base + cached,
        "{listed} threads after {:?}, base {base} + cached {cached}",
        start.elapsed()
    );
}
