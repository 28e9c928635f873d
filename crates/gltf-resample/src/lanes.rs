//! The widest vector lanes the CPU offers, chosen at run time for the loops that write the
//! output (the sample times and the kernels' blocks).
//!
//! x86-64 builds target SSE2 only, four f32 lanes; nearly every x86-64 CPU in use has AVX2,
//! eight. [`widest`] runs a closure compiled a second time with AVX2 enabled when the CPU
//! has it. Only the lane width changes: no fused multiply-add is enabled (Rust never fuses
//! on its own either), so both builds compute every value with the same operations in the
//! same order, and write the same bits.

/// Runs `body`, compiled with AVX2 where the CPU has it. Everything `body` calls that should
/// use the wider lanes must be `#[inline(always)]`: a function that is not inlined keeps
/// the baseline build.
#[inline(always)]
pub(crate) fn widest<R>(body: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            #[target_feature(enable = "avx2")]
            fn with_avx2<R>(body: impl FnOnce() -> R) -> R {
                body()
            }
            // SAFETY: the CPU has AVX2, checked just above.
            return unsafe { with_avx2(body) };
        }
    }
    body()
}

/// How far ahead of the writing [`WriteAhead`] asks for cache lines: about what memory
/// delivers in the time one line takes to arrive (7 GB/s × 100 ns).
const AHEAD_BYTES: usize = 1024;

/// Prefetches the cache lines of an output buffer a little ahead of where a loop writes.
///
/// A store to a line not in the cache must first read it (to own it), and stores waiting on
/// those reads fill the store buffer and stall the loop's arithmetic: the two add up instead
/// of overlapping. Asking for the lines ahead of time lets them arrive while the loop
/// computes. A prefetch only hints: it never faults, changes no value, and is skipped off
/// x86-64.
pub(crate) struct WriteAhead {
    /// Byte offset (from the buffer's start) of the next line to ask for.
    next: usize,
}

impl WriteAhead {
    pub(crate) fn new() -> Self {
        // The first stretch is written before a line asked for could arrive: not asked for.
        WriteAhead { next: AHEAD_BYTES }
    }

    /// Asks for every line up to `AHEAD_BYTES` past element `end` of `buf` (those past
    /// the buffer's end are not asked for).
    #[inline(always)]
    pub(crate) fn up_to<T>(&mut self, buf: &[T], end: usize) {
        let limit = (end * std::mem::size_of::<T>() + AHEAD_BYTES).min(std::mem::size_of_val(buf));
        while self.next < limit {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: a prefetch reads nothing and cannot fault; the address lies inside `buf`.
            unsafe {
                use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
                _mm_prefetch::<_MM_HINT_T0>(buf.as_ptr().cast::<i8>().add(self.next));
            }
            self.next += 64;
        }
    }
}
