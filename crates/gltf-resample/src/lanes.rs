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
