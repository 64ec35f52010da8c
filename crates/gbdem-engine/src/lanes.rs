//! Four-lane f64 arithmetic for the batched contact kernel (`step/batch.rs`), on AVX.
//!
//! [`F4`] holds one f64 per lane (an AVX register), [`V4`] one [`crate::Vec3`] per lane (three
//! [`F4`]s), [`M4`] one flag per lane (a compare mask). Every operation is the lane-wise IEEE
//! operation (add, sub, mul, div, sqrt, ordered compares, sign flip for negation), with no
//! fused multiply–add and no reassociation, so each lane computes bitwise what the scalar
//! code computes.
//!
//! These types are only used inside functions compiled with AVX2 enabled
//! (`#[target_feature(enable = "avx2")]`), which the force pass calls only after checking
//! that the CPU has AVX2; that is what makes the `unsafe` intrinsic calls below sound.

#![allow(unsafe_code)]

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::math::Vec3;

/// Number of lanes.
pub(crate) const LANES: usize = 4;

/// One f64 per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct F4(__m256d);

/// One flag per lane (all bits set = true).
#[derive(Clone, Copy, Debug)]
pub(crate) struct M4(__m256d);

/// One vector per lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V4 {
    pub x: F4,
    pub y: F4,
    pub z: F4,
}

macro_rules! avx {
    ($e:expr) => {
        // SAFETY: only reached from AVX2-enabled code on a CPU with AVX2 (module docs).
        unsafe { $e }
    };
}

impl F4 {
    /// All lanes zero.
    #[inline(always)]
    pub fn zero() -> F4 {
        F4(avx!(_mm256_setzero_pd()))
    }

    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> F4 {
        F4(avx!(_mm256_set1_pd(v)))
    }

    /// Lanes from an array (lane 0 first).
    #[inline(always)]
    pub fn from_array(v: [f64; LANES]) -> F4 {
        F4(avx!(_mm256_set_pd(v[3], v[2], v[1], v[0])))
    }

    /// The lanes as an array (lane 0 first).
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        avx!(_mm256_storeu_pd(out.as_mut_ptr(), self.0));
        out
    }

    /// Lane-wise square root (IEEE, correctly rounded like `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> F4 {
        F4(avx!(_mm256_sqrt_pd(self.0)))
    }

    /// Lanes where `self < o` (false for NaN, like `<`).
    #[inline(always)]
    pub fn lt(self, o: F4) -> M4 {
        M4(avx!(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0)))
    }

    /// Lanes where `self > o`.
    #[inline(always)]
    pub fn gt(self, o: F4) -> M4 {
        M4(avx!(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0)))
    }

    /// Lanes where `self >= o`.
    #[inline(always)]
    pub fn ge(self, o: F4) -> M4 {
        M4(avx!(_mm256_cmp_pd::<_CMP_GE_OQ>(self.0, o.0)))
    }

    /// Lanes where `self <= o`.
    #[inline(always)]
    pub fn le(self, o: F4) -> M4 {
        M4(avx!(_mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0)))
    }

    /// Lanes where `self == o` (−0 equals 0, NaN equals nothing, like `==`).
    #[inline(always)]
    pub fn eq(self, o: F4) -> M4 {
        M4(avx!(_mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, o.0)))
    }
}

impl M4 {
    /// Lane-wise and.
    #[inline(always)]
    pub fn and(self, o: M4) -> M4 {
        M4(avx!(_mm256_and_pd(self.0, o.0)))
    }

    /// Lane-wise or.
    #[inline(always)]
    pub fn or(self, o: M4) -> M4 {
        M4(avx!(_mm256_or_pd(self.0, o.0)))
    }

    /// Lane-wise not.
    #[inline(always)]
    pub fn not(self) -> M4 {
        let ones = avx!(_mm256_castsi256_pd(_mm256_set1_epi64x(-1)));
        M4(avx!(_mm256_xor_pd(self.0, ones)))
    }

    /// Bit l set when lane l is set.
    #[inline(always)]
    pub fn bits(self) -> u32 {
        avx!(_mm256_movemask_pd(self.0)) as u32
    }

    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.bits() != 0
    }

    /// Number of lanes set.
    #[inline(always)]
    pub fn count(self) -> usize {
        self.bits().count_ones() as usize
    }

    /// `a` where the lane is set, else `b`.
    #[inline(always)]
    pub fn select(self, a: F4, b: F4) -> F4 {
        F4(avx!(_mm256_blendv_pd(b.0, a.0, self.0)))
    }

    /// `a` where the lane is set, else `b` (vectors).
    #[inline(always)]
    pub fn select_v(self, a: V4, b: V4) -> V4 {
        V4 {
            x: self.select(a.x, b.x),
            y: self.select(a.y, b.y),
            z: self.select(a.z, b.z),
        }
    }
}

/// The lane-wise IEEE binary operators of [`F4`].
macro_rules! f4_binary {
    ($($trait:ident $method:ident $intrinsic:ident),*) => {$(
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, o: F4) -> F4 {
                F4(avx!($intrinsic(self.0, o.0)))
            }
        }
    )*};
}

f4_binary!(
    Add add _mm256_add_pd,
    Sub sub _mm256_sub_pd,
    Mul mul _mm256_mul_pd,
    Div div _mm256_div_pd
);

impl Neg for F4 {
    type Output = F4;
    /// Flips the sign bit, as f64 negation does.
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(avx!(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))))
    }
}

impl V4 {
    /// All lanes zero.
    #[inline(always)]
    pub fn zero() -> V4 {
        V4 {
            x: F4::zero(),
            y: F4::zero(),
            z: F4::zero(),
        }
    }

    /// The vectors `f(0) … f(3)` in the four lanes.
    #[inline(always)]
    pub fn gather(f: impl Fn(usize) -> Vec3) -> V4 {
        let v = [f(0), f(1), f(2), f(3)];
        V4 {
            x: F4::from_array([v[0].x, v[1].x, v[2].x, v[3].x]),
            y: F4::from_array([v[0].y, v[1].y, v[2].y, v[3].y]),
            z: F4::from_array([v[0].z, v[1].z, v[2].z, v[3].z]),
        }
    }

    /// The four vectors (lane 0 first).
    #[inline(always)]
    pub fn to_vecs(self) -> [Vec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|l| Vec3::new(x[l], y[l], z[l]))
    }

    /// Lane-wise dot product, `(x·x) + (y·y) + (z·z)` as glam sums it.
    #[inline(always)]
    pub fn dot(self, o: V4) -> F4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Lane-wise cross product, in glam's operation order.
    #[inline(always)]
    pub fn cross(self, o: V4) -> V4 {
        V4 {
            x: self.y * o.z - o.y * self.z,
            y: self.z * o.x - o.z * self.x,
            z: self.x * o.y - o.x * self.y,
        }
    }

    /// Lane-wise squared length.
    #[inline(always)]
    pub fn length_squared(self) -> F4 {
        self.dot(self)
    }

    /// Lanes whose vector equals zero component-wise (−0 counts as zero, as with `==`).
    #[inline(always)]
    pub fn is_zero(self) -> M4 {
        let zero = F4::zero();
        self.x.eq(zero).and(self.y.eq(zero)).and(self.z.eq(zero))
    }
}

/// Component-wise addition and subtraction of [`V4`].
macro_rules! v4_binary {
    ($($trait:ident $method:ident),*) => {$(
        impl $trait for V4 {
            type Output = V4;
            #[inline(always)]
            fn $method(self, o: V4) -> V4 {
                V4 {
                    x: self.x.$method(o.x),
                    y: self.y.$method(o.y),
                    z: self.z.$method(o.z),
                }
            }
        }
    )*};
}

v4_binary!(Add add, Sub sub);

impl Mul<F4> for V4 {
    type Output = V4;
    #[inline(always)]
    fn mul(self, s: F4) -> V4 {
        V4 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

impl Neg for V4 {
    type Output = V4;
    #[inline(always)]
    fn neg(self) -> V4 {
        V4 {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[target_feature(enable = "avx2")]
    fn check() {
        let a = [
            Vec3::new(0.1, -2.0, 3.3),
            Vec3::new(1e-9, 7.0, -0.25),
            Vec3::new(-5.5, 0.0, 1.0 / 3.0),
            Vec3::new(2.0f64.sqrt(), -1e12, 4.0),
        ];
        let b = [
            Vec3::new(-0.7, 0.3, 9.1),
            Vec3::new(3.0, -1.0 / 7.0, 2.0),
            Vec3::new(1e-300, 5.0, -6.0),
            Vec3::new(0.5, 0.5, -0.5),
        ];
        let va = V4::gather(|l| a[l]);
        let vb = V4::gather(|l| b[l]);
        let cross = va.cross(vb).to_vecs();
        let dot = va.dot(vb).to_array();
        let len = va.length_squared().sqrt().to_array();
        let proj = (va - vb * va.dot(vb)).to_vecs();
        let neg = (-va).to_vecs();
        let quot = (va.x / vb.y).to_array();
        for l in 0..LANES {
            assert_eq!(cross[l], a[l].cross(b[l]));
            assert_eq!(dot[l].to_bits(), a[l].dot(b[l]).to_bits());
            assert_eq!(len[l].to_bits(), a[l].length().to_bits());
            assert_eq!(proj[l], a[l] - b[l] * a[l].dot(b[l]));
            assert_eq!(
                neg[l].to_array().map(f64::to_bits),
                (-a[l]).to_array().map(f64::to_bits)
            );
            assert_eq!(quot[l].to_bits(), (a[l].x / b[l].y).to_bits());
        }
        let m = va.x.lt(F4::zero());
        assert_eq!(m.bits(), 0b0100);
        assert_eq!(m.not().count(), 3);
        assert_eq!(
            m.select(F4::splat(1.0), F4::zero()).to_array(),
            [0.0, 0.0, 1.0, 0.0]
        );
        assert_eq!(va.y.eq(F4::splat(-0.0)).bits(), 0b0100);
        assert!(V4::zero().is_zero().any());
    }

    #[test]
    fn lanes_match_glam_bitwise() {
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 is present.
            unsafe { check() }
        }
    }
}
