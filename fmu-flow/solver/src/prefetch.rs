//! Software prefetch: asks for the cache line holding a population before the step needs it.
//!
//! The hardware prefetchers follow the step's streams (a run reads nine direction arrays of
//! three rows, and writes twelve) too late on their own, and not at all across a row's end or
//! to the scattered sources of the general path's cells; a line asked for early has arrived
//! when it is needed (docs/performance.md, "Prefetch instructions, in-place streaming, the
//! coupling on both threads").
//! The hint changes no value, so results do not depend on it.
//!
//! On x86-64 it is the `prefetcht0` instruction through `safe_arch`'s safe wrapper (this crate
//! has no `unsafe` of its own); the instruction does not wait for the line, where a plain load
//! held up retirement until its miss was served. Elsewhere it is a plain load kept by
//! `black_box`.

/// Asks for the line holding `values[index]` in every cache level; does nothing past the end.
#[inline(always)]
pub(crate) fn prefetch(values: &[f32], index: usize) {
    if let Some(value) = values.get(index) {
        #[cfg(target_arch = "x86_64")]
        safe_arch::prefetch_t0(value);
        #[cfg(not(target_arch = "x86_64"))]
        std::hint::black_box(*value);
    }
}
