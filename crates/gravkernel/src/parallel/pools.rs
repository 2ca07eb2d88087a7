//! The cache of rayon pools by size (feature `parallel`).

use crate::error::{Error, Result};
use rayon::ThreadPool;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// Pools kept for reuse; the least recently used beyond this is dropped (its threads end).
pub const CACHED_POOLS: usize = 4;
/// Threads kept in cached pools at most; least recently used pools beyond it are dropped.
pub const CACHED_POOL_THREADS: usize = 512;

/// Threads of cached or evicted pools whose work has not ended: counted in before a thread is
/// spawned and out when its rayon loop has returned (also by a panic), so that it reads the
/// same whatever the load. The OS may list a thread a little longer: the kernel reaps it
/// moments after it has been joined.
static LIVE_POOL_THREADS: AtomicUsize = AtomicUsize::new(0);

/// Counts one pool thread out of [`LIVE_POOL_THREADS`] when dropped, at the thread's end.
struct CountedOut;

impl Drop for CountedOut {
    fn drop(&mut self) {
        LIVE_POOL_THREADS.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Threads of this crate's pools that are still running their work: each is counted in
/// before it is spawned and out on the thread itself when its rayon loop has returned, so that
/// the figure is exact whatever the load. After an eviction has returned it is exactly the
/// threads of the cached pools (the OS may list a joined thread a moment longer).
pub fn live_pool_threads() -> usize {
    LIVE_POOL_THREADS.load(Ordering::SeqCst)
}

/// A rayon pool that waits for its threads to end when it is dropped. rayon's own drop only
/// asks them to end, so a caller cycling through many thread counts would see the threads of
/// evicted pools pile up faster than they exit.
struct JoinedPool {
    /// `Some` for the pool's whole life; taken only by `drop`.
    pool: Option<ThreadPool>,
    threads: Arc<Mutex<Vec<JoinHandle<()>>>>,
}

impl JoinedPool {
    fn build(n: usize) -> std::result::Result<Self, rayon::ThreadPoolBuildError> {
        let threads: Arc<Mutex<Vec<JoinHandle<()>>>> = Arc::default();
        let record = Arc::clone(&threads);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .spawn_handler(move |thread| {
                let mut b = std::thread::Builder::new();
                if let Some(name) = thread.name() {
                    b = b.name(name.to_owned());
                }
                if let Some(size) = thread.stack_size() {
                    b = b.stack_size(size);
                }
                LIVE_POOL_THREADS.fetch_add(1, Ordering::SeqCst);
                let counted = CountedOut;
                // A failed spawn drops the closure, and with it counts the thread out.
                let handle = b.spawn(move || {
                    let _counted = counted;
                    thread.run()
                })?;
                lock(&record).push(handle);
                Ok(())
            })
            .build()?;
        Ok(Self {
            pool: Some(pool),
            threads,
        })
    }

    fn install<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => pool.install(work),
            None => work(), // unreachable: the pool is taken only while being dropped
        }
    }
}

impl Drop for JoinedPool {
    fn drop(&mut self) {
        let Some(pool) = self.pool.take() else { return };
        // Dropped from one of its own threads (a nested call), it cannot wait for itself: its
        // threads are left to end on their own.
        let inside = pool.current_thread_index().is_some();
        drop(pool);
        if inside {
            return;
        }
        for handle in std::mem::take(&mut *lock(&self.threads)) {
            // A thread that panicked has ended as well; there is nothing more to do for it.
            let _ = handle.join();
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The cached pools of one process, most recently used last.
struct Pools {
    pid: u32,
    pools: Vec<(usize, Arc<JoinedPool>)>,
}

static POOLS: Mutex<Pools> = Mutex::new(Pools {
    pid: 0,
    pools: Vec::new(),
});

/// Runs `work` on the cached pool of `n` threads (see [`super::with_threads`]).
pub(super) fn install<R: Send>(n: usize, work: impl FnOnce() -> R + Send) -> Result<R> {
    let pool = pool_of(n)?;
    Ok(pool.install(work))
}

/// The cached pool of `n` threads, built if needed.
fn pool_of(n: usize) -> Result<Arc<JoinedPool>> {
    let mut evicted = Vec::new();
    let pool = {
        let mut cache = lock(&POOLS);
        cached_or_built(&mut cache, n, &mut evicted)?
    };
    // Joined here, after the lock is released, so that other calls are not held up.
    drop(evicted);
    Ok(pool)
}

fn cached_or_built(
    cache: &mut Pools,
    n: usize,
    evicted: &mut Vec<(usize, Arc<JoinedPool>)>,
) -> Result<Arc<JoinedPool>> {
    let pid = std::process::id();
    if cache.pid != pid {
        // Inherited across a fork: never dropped, as dropping one would signal threads that
        // do not exist in this process (and may wait on locks they held).
        for (_, pool) in cache.pools.drain(..) {
            std::mem::forget(pool);
        }
        cache.pid = pid;
    }
    if let Some(i) = cache.pools.iter().position(|(size, _)| *size == n) {
        let entry = cache.pools.remove(i);
        let pool = Arc::clone(&entry.1);
        cache.pools.push(entry);
        return Ok(pool);
    }
    let pool = JoinedPool::build(n).map_err(|e| Error::OutOfRange {
        field: "threads".into(),
        value: n as f64,
        allowed: format!("a count the system can start ({e})"),
    })?;
    let pool = Arc::new(pool);
    cache.pools.push((n, Arc::clone(&pool)));
    // Evict least recently used pools, never the one just made.
    while cache.pools.len() > 1
        && (cache.pools.len() > CACHED_POOLS
            || cache.pools.iter().map(|(size, _)| size).sum::<usize>() > CACHED_POOL_THREADS)
    {
        evicted.push(cache.pools.remove(0));
    }
    Ok(pool)
}

/// Sizes of the pools cached in this process, least recently used first (for tests).
pub fn cached_pool_sizes() -> Vec<usize> {
    let cache = lock(&POOLS);
    if cache.pid != std::process::id() {
        return Vec::new();
    }
    cache.pools.iter().map(|(size, _)| *size).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pool_cache_stays_small_whatever_the_thread_counts() {
        // Other tests share the cache and may run meanwhile: only bounds are checked.
        for n in 1..=40 {
            let used = crate::parallel::with_threads(Some(n), rayon::current_num_threads).unwrap();
            assert_eq!(used, n);
            let sizes = cached_pool_sizes();
            assert!(sizes.len() <= CACHED_POOLS, "{sizes:?}");
            assert!(
                sizes.iter().sum::<usize>() <= CACHED_POOL_THREADS + 64,
                "{sizes:?}"
            );
        }
    }
}
