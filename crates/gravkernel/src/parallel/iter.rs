//! The engine's task loops, written once: with the `parallel` feature these are rayon's
//! parallel iterators, without it the same calls on std's sequential iterators. Only the
//! handful of adapters the engine uses exist in the sequential form.

#[cfg(feature = "parallel")]
pub(crate) use rayon::prelude::*;

#[cfg(not(feature = "parallel"))]
pub(crate) use sequential::*;

#[cfg(not(feature = "parallel"))]
mod sequential {
    /// `par_iter` and `par_chunks` on slices, as std's `iter` and `chunks`.
    pub(crate) trait ParallelSlice<T> {
        fn par_iter(&self) -> std::slice::Iter<'_, T>;
        fn par_chunks(&self, size: usize) -> std::slice::Chunks<'_, T>;
    }

    impl<T> ParallelSlice<T> for [T] {
        fn par_iter(&self) -> std::slice::Iter<'_, T> {
            self.iter()
        }
        fn par_chunks(&self, size: usize) -> std::slice::Chunks<'_, T> {
            self.chunks(size)
        }
    }

    /// rayon's `map_init`: one state made by `init`, reused for every item (rayon makes one
    /// per split of the work; here there is a single split).
    pub(crate) trait MapInit: Iterator + Sized {
        fn map_init<S, R>(
            self,
            init: impl Fn() -> S,
            mut f: impl FnMut(&mut S, Self::Item) -> R,
        ) -> impl Iterator<Item = R> {
            let mut state = init();
            self.map(move |item| f(&mut state, item))
        }
    }

    impl<I: Iterator> MapInit for I {}
}
