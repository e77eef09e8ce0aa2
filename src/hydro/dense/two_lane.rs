//! Two f64 lanes for the kernels of `small.rs`: wasm's 128-bit SIMD where the target has it
//! (`+simd128`, .cargo/config.toml), a plain pair elsewhere (the native tests run that one).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod lanes {
    use core::arch::wasm32::{f64x2_add, f64x2_extract_lane, f64x2_mul, f64x2_splat, v128, v128_load};

    #[derive(Clone, Copy)]
    pub struct F64x2(v128);

    impl F64x2 {
        #[inline(always)]
        pub fn zero() -> Self {
            F64x2(f64x2_splat(0.0))
        }

        /// Lanes `s[i]`, `s[i + 1]`.
        #[inline(always)]
        pub fn load(s: &[f64], i: usize) -> Self {
            let pair = &s[i..i + 2];
            // SAFETY: `pair` is 16 readable bytes and v128.load has no alignment requirement.
            F64x2(unsafe { v128_load(pair.as_ptr().cast::<v128>()) })
        }

        #[inline(always)]
        pub fn splat(v: f64) -> Self {
            F64x2(f64x2_splat(v))
        }

        /// self + a·b, lane by lane (a multiply and an add: wasm SIMD has no fused form).
        #[inline(always)]
        pub fn mul_add(self, a: Self, b: Self) -> Self {
            F64x2(f64x2_add(self.0, f64x2_mul(a.0, b.0)))
        }

        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            [f64x2_extract_lane::<0>(self.0), f64x2_extract_lane::<1>(self.0)]
        }
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
mod lanes {
    #[derive(Clone, Copy)]
    pub struct F64x2([f64; 2]);

    impl F64x2 {
        #[inline(always)]
        pub fn zero() -> Self {
            F64x2([0.0; 2])
        }

        /// Lanes `s[i]`, `s[i + 1]`.
        #[inline(always)]
        pub fn load(s: &[f64], i: usize) -> Self {
            F64x2([s[i], s[i + 1]])
        }

        #[inline(always)]
        pub fn splat(v: f64) -> Self {
            F64x2([v; 2])
        }

        /// self + a·b, lane by lane, unfused as in the wasm build.
        #[inline(always)]
        pub fn mul_add(self, a: Self, b: Self) -> Self {
            F64x2([self.0[0] + a.0[0] * b.0[0], self.0[1] + a.0[1] * b.0[1]])
        }

        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            self.0
        }
    }
}

pub use lanes::F64x2;
