//! Interpreter exit while other threads are inside an engine call.
//!
//! A computation runs with the GIL released (see [`crate::errors::interruptible`]) and takes it
//! back to look for Ctrl-C and at its end. On CPython < 3.14, a thread other than the
//! finalising one that asks for the GIL once the interpreter has begun to finalise is ended
//! with `pthread_exit`: a forced unwind through this extension's frames, which Rust does not
//! define, and which crashed the process (SIGSEGV) now and then at `sys.exit` in the
//! distributed wheel when a thread was still sweeping. A thread is still sweeping at exit when
//! it is a daemon, and also when a `Thread.join` was interrupted by Ctrl-C: CPython 3.9 to
//! 3.12 then mark the thread finished although it still runs (bpo-45274's fix).
//!
//! So gravpy's `atexit` hook ([`prepare_shutdown`]), which CPython runs before it starts to
//! finalise, stops every running call and lets each thread that is about to take the GIL back
//! do so while that is still safe. From then on, such a thread does not ask for the GIL: a
//! call stops as if interrupted and its thread sleeps until the process ends (what CPython
//! 3.14 does to every such thread itself). The finalising thread is left alone: code that
//! `atexit` runs after this hook may still compute.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::thread::ThreadId;
use std::time::{Duration, Instant};

/// Set by [`prepare_shutdown`]: the interpreter is about to finalise.
static SHUTTING_DOWN: AtomicBool = AtomicBool::new(false);
/// Threads between deciding to take the GIL back and having it ([`GilReturn`] guards).
static RETURNING: AtomicUsize = AtomicUsize::new(0);
/// The thread that ran [`prepare_shutdown`], which finalises the interpreter.
static FINALISING_THREAD: OnceLock<ThreadId> = OnceLock::new();

/// How long [`prepare_shutdown`] waits for the threads already on their way back to the GIL.
/// They are a lock acquisition away from it, so this bounds a hang, not an expected wait.
const RETURN_WAIT: Duration = Duration::from_secs(1);

/// Stops every engine call running on any thread, waits (at most [`RETURN_WAIT`], with the GIL
/// released) for the threads that are taking the GIL back, and keeps every other thread from
/// taking it from now on. gravpy registers it with `atexit`.
#[pyfunction]
pub fn prepare_shutdown(py: Python<'_>) {
    let _ = FINALISING_THREAD.set(std::thread::current().id());
    SHUTTING_DOWN.store(true, Ordering::SeqCst);
    gravkernel::cancel::interrupt_all();
    py.detach(|| {
        let started = Instant::now();
        while RETURNING.load(Ordering::SeqCst) > 0 && started.elapsed() < RETURN_WAIT {
            std::thread::sleep(Duration::from_millis(1));
        }
    });
}

/// Held from the moment a thread decides to take the GIL back until it has it: while any is
/// held, [`prepare_shutdown`] keeps the GIL released for it.
#[must_use = "the GIL is safe to take only while this guard lives"]
pub struct GilReturn {
    counted: bool,
}

impl Drop for GilReturn {
    fn drop(&mut self) {
        if self.counted {
            RETURNING.fetch_sub(1, Ordering::SeqCst);
        }
    }
}

/// Permission to take the GIL back on this thread, or `None` once the interpreter is shutting
/// down (and this is not the thread that finalises it).
pub fn gil_return() -> Option<GilReturn> {
    // Counted before the flag is read, and the flag set before the count is read (both
    // sequentially consistent): either this thread sees the shutdown, or the shutdown waits
    // for this thread.
    RETURNING.fetch_add(1, Ordering::SeqCst);
    if !SHUTTING_DOWN.load(Ordering::SeqCst) {
        return Some(GilReturn { counted: true });
    }
    RETURNING.fetch_sub(1, Ordering::SeqCst);
    if FINALISING_THREAD.get() == Some(&std::thread::current().id()) {
        return Some(GilReturn { counted: false });
    }
    None
}

/// Blocks this thread until the process ends: what a thread does instead of taking the GIL
/// back after [`prepare_shutdown`].
pub fn sleep_until_exit() -> ! {
    loop {
        std::thread::park();
    }
}
