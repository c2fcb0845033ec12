//! Multiply-add kernels of the hot loops, compiled twice (with and without FMA) and chosen at
//! run time, and the 2x2 block products they are made of.

/// Multiply-add `a b + c`: fused (one rounding) where the CPU has FMA, plain otherwise. The
/// hot loops are compiled twice, with and without FMA, and chosen at run time; both are exact
/// to round-off (they differ in the last bits only).
pub trait MultiplyAdd {
    /// `a b + c`.
    fn madd(a: f64, b: f64, c: f64) -> f64;
}

/// Separate multiply and add.
pub struct Plain;
impl MultiplyAdd for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

#[cfg(target_arch = "x86_64")]
/// Fused multiply-add (one rounding).
pub struct Fused;
#[cfg(target_arch = "x86_64")]
impl MultiplyAdd for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

/// True when the CPU has AVX2 and FMA (x86_64, detected at run time).
pub fn has_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma") && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `b x + c` for a 2x2 row-major block.
#[inline(always)]
pub fn mul_add<A: MultiplyAdd>(b: &[f64; 4], x0: f64, x1: f64, c0: f64, c1: f64) -> (f64, f64) {
    (
        A::madd(b[1], x1, A::madd(b[0], x0, c0)),
        A::madd(b[3], x1, A::madd(b[2], x0, c1)),
    )
}

/// `b^T x + c` for a 2x2 row-major block.
#[inline(always)]
pub fn mul_transposed_add<A: MultiplyAdd>(
    b: &[f64; 4],
    x0: f64,
    x1: f64,
    c0: f64,
    c1: f64,
) -> (f64, f64) {
    (
        A::madd(b[2], x1, A::madd(b[0], x0, c0)),
        A::madd(b[3], x1, A::madd(b[1], x0, c1)),
    )
}
