//! Lane types for the contact kernels: one contact per f64, or four contacts side by side in
//! [`F64x4`] (x86-64 AVX, chosen at run time).
//!
//! Every lane operation is one IEEE-754 operation (add, subtract, multiply, divide, square
//! root: correctly rounded; no fused multiply–add, no reassociation), and the selects and
//! maxima pick exactly as the f64 versions do. So a contact computed in any lane of `F64x4`
//! is bit-identical to the same contact computed in f64, and the engine's results do not
//! depend on whether the CPU has AVX.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number type the contact kernels run on: f64, or several f64 lanes at once.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a lane-wise comparison.
    type Mask: Copy;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Square root (correctly rounded).
    fn sqrt(self) -> Self;
    /// `self` where `self > o`, else `o` (so `max(-0.0, 0.0)` is `0.0`).
    fn max(self, o: Self) -> Self;
    /// `self > o` per lane (false for NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// `self == o` per lane (false for NaN).
    fn eq(self, o: Self) -> Self::Mask;
    /// `t` where `mask` is set, else `f`.
    fn select(mask: Self::Mask, t: Self, f: Self) -> Self;
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        if self > o { self } else { o }
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(mask: bool, t: Self, f: Self) -> Self {
        if mask { t } else { f }
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::F64x4;

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::{
        __m256d, _CMP_EQ_OQ, _CMP_GT_OQ, _mm256_add_pd, _mm256_blendv_pd, _mm256_cmp_pd,
        _mm256_div_pd, _mm256_loadu_pd, _mm256_max_pd, _mm256_mul_pd, _mm256_permute2f128_pd,
        _mm256_set1_pd, _mm256_sqrt_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_unpackhi_pd,
        _mm256_unpacklo_pd, _mm256_xor_pd,
    };
    use std::ops::{Add, Div, Mul, Neg, Sub};

    use super::Lane;

    /// Four f64 lanes in one AVX register.
    ///
    /// Only ever created inside a function compiled with `#[target_feature(enable = "avx")]`
    /// that is called after `is_x86_feature_detected!("avx")` (see
    /// [`avx_available`]); the always-inlined methods below inherit that feature there, which
    /// is what makes their `unsafe` intrinsic calls sound.
    #[derive(Clone, Copy, Debug)]
    pub struct F64x4(__m256d);

    /// Whether this CPU runs AVX, detected once.
    pub fn avx_available() -> bool {
        std::is_x86_feature_detected!("avx")
    }

    impl F64x4 {
        /// The four values as lanes.
        #[inline(always)]
        pub fn from_array(v: [f64; 4]) -> Self {
            // SAFETY: see the type's documentation (AVX is available); `v` is 4 f64.
            Self(unsafe { _mm256_loadu_pd(v.as_ptr()) })
        }

        /// Four rows of four as four columns: lane l of column c is `rows[l][c]` (loads four
        /// records' fields into lanes with eight shuffles instead of sixteen inserts).
        #[inline(always)]
        pub fn transpose(rows: [&[f64; 4]; 4]) -> [Self; 4] {
            // SAFETY: see the type's documentation; each row is 4 f64.
            unsafe {
                let [a, b, c, d] = [0, 1, 2, 3].map(|l| rows[l].as_ptr());
                let (a, b) = (_mm256_loadu_pd(a), _mm256_loadu_pd(b));
                let (c, d) = (_mm256_loadu_pd(c), _mm256_loadu_pd(d));
                let (ab_even, ab_odd) = (_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b));
                let (cd_even, cd_odd) = (_mm256_unpacklo_pd(c, d), _mm256_unpackhi_pd(c, d));
                [
                    Self(_mm256_permute2f128_pd::<0x20>(ab_even, cd_even)),
                    Self(_mm256_permute2f128_pd::<0x20>(ab_odd, cd_odd)),
                    Self(_mm256_permute2f128_pd::<0x31>(ab_even, cd_even)),
                    Self(_mm256_permute2f128_pd::<0x31>(ab_odd, cd_odd)),
                ]
            }
        }

        /// The lanes as an array.
        #[inline(always)]
        pub fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: see the type's documentation; `out` holds 4 f64.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
    }

    /// One AVX operation on the lanes (sound: see [`F64x4`]).
    macro_rules! avx {
        ($e:expr) => {
            // SAFETY: F64x4 exists only where AVX is available (see the type's documentation).
            unsafe { $e }
        };
    }

    /// `impl $op for F64x4` by the one AVX instruction `$f` (IEEE-754, correctly rounded).
    macro_rules! lane_op {
        ($op:ident, $method:ident, $f:ident) => {
            impl $op for F64x4 {
                type Output = Self;
                #[inline(always)]
                fn $method(self, o: Self) -> Self {
                    Self(avx!($f(self.0, o.0)))
                }
            }
        };
    }
    lane_op!(Add, add, _mm256_add_pd);
    lane_op!(Sub, sub, _mm256_sub_pd);
    lane_op!(Mul, mul, _mm256_mul_pd);
    lane_op!(Div, div, _mm256_div_pd);

    impl Neg for F64x4 {
        type Output = Self;
        /// Flips the sign bit, as f64 negation does.
        #[inline(always)]
        fn neg(self) -> Self {
            Self(avx!(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))))
        }
    }

    impl Lane for F64x4 {
        type Mask = __m256d;
        #[inline(always)]
        fn splat(x: f64) -> Self {
            Self(avx!(_mm256_set1_pd(x)))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            Self(avx!(_mm256_sqrt_pd(self.0)))
        }
        /// `vmaxpd a, b` returns `a > b ? a : b` per lane, exactly the f64 rule.
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            Self(avx!(_mm256_max_pd(self.0, o.0)))
        }
        #[inline(always)]
        fn gt(self, o: Self) -> __m256d {
            avx!(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0))
        }
        #[inline(always)]
        fn eq(self, o: Self) -> __m256d {
            avx!(_mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0))
        }
        #[inline(always)]
        fn select(mask: __m256d, t: Self, f: Self) -> Self {
            Self(avx!(_mm256_blendv_pd(f.0, t.0, mask)))
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// Each lane operation against its f64 twin, bit for bit, on awkward values.
        #[test]
        fn lanes_match_f64_bit_for_bit() {
            if !avx_available() {
                return;
            }
            #[target_feature(enable = "avx")]
            fn check() {
                let a = [1.0, -0.0, 3.0e-300, 7.25];
                let b = [3.0, 0.0, -2.0, 7.25];
                let (x, y) = (F64x4::from_array(a), F64x4::from_array(b));
                let bits = |v: [f64; 4]| v.map(f64::to_bits);
                let each = |f: fn(f64, f64) -> f64| bits(std::array::from_fn(|k| f(a[k], b[k])));
                assert_eq!(bits((x + y).to_array()), each(|p, q| p + q));
                assert_eq!(bits((x - y).to_array()), each(|p, q| p - q));
                assert_eq!(bits((x * y).to_array()), each(|p, q| p * q));
                assert_eq!(bits((x / y).to_array()), each(|p, q| p / q));
                assert_eq!(bits((-x).to_array()), each(|p, _| -p));
                assert_eq!(bits(x.max(y).to_array()), each(Lane::max));
                assert_eq!(bits(y.max(x).to_array()), each(|p, q| Lane::max(q, p)));
                assert_eq!(bits(y.sqrt().to_array()), each(|_, q| q.sqrt()));
                let pick = |m, t: F64x4, f: F64x4| bits(F64x4::select(m, t, f).to_array());
                assert_eq!(pick(x.gt(y), x, y), each(|p, q| if p > q { p } else { q }));
                assert_eq!(pick(x.eq(y), x, y), each(|p, q| if p == q { p } else { q }));
                let rows: [[f64; 4]; 4] =
                    std::array::from_fn(|r| std::array::from_fn(|c| (4 * r + c) as f64));
                let cols = F64x4::transpose([&rows[0], &rows[1], &rows[2], &rows[3]]);
                for (c, col) in cols.iter().enumerate() {
                    assert_eq!(col.to_array(), std::array::from_fn(|l| rows[l][c]));
                }
            }
            // SAFETY: AVX was detected above.
            unsafe { check() }
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::avx_available;

/// Whether this CPU runs AVX (never, off x86-64).
#[cfg(not(target_arch = "x86_64"))]
pub fn avx_available() -> bool {
    false
}
