//! The dense kernels against their definitions: C Cᵀ = A for the Cholesky factor and the
//! triangular product K = I + Cᵀ G summed term by term. Natively the two-lane kernels run on
//! plain pairs and `dense::` on faer; in the wasm worker both run wasm SIMD.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;
use stokesbed::hydro::dense::{self, small, Lower};

/// Every tile shape and tail of the kernels: orders ≡ 0, 1, 2, 3 (mod 4), below and above 8.
const ORDERS: [usize; 14] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 14, 31, 64, 130, 211];

/// A = B Bᵀ / n + I, symmetric positive definite, column-major.
fn spd(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Rng(seed);
    let b: Vec<f64> = (0..n * n).map(|_| rng.next() - 0.5).collect();
    let mut a = vec![0.0; n * n];
    for j in 0..n {
        for i in 0..n {
            a[j * n + i] = (0..n).map(|p| b[p * n + i] * b[p * n + j]).sum::<f64>() / n as f64;
        }
        a[j * n + j] += 1.0;
    }
    a
}

/// max |(C Cᵀ − A)_ij| with C the lower triangle of `c`, and whether the strict upper is zero.
fn reconstruction_error(c: &[f64], a: &[f64], n: usize) -> (f64, bool) {
    let mut err: f64 = 0.0;
    for j in 0..n {
        for i in 0..n {
            let s: f64 = (0..=i.min(j)).map(|p| c[p * n + i] * c[p * n + j]).sum();
            err = err.max((s - a[j * n + i]).abs());
        }
    }
    let upper_zero = (0..n).all(|j| (0..j).all(|i| c[j * n + i] == 0.0));
    (err, upper_zero)
}

#[test]
fn cholesky_factors_reproduce_the_matrix() {
    for (n, seed) in ORDERS.iter().zip(1..) {
        let a = spd(*n, seed);
        for (name, factor) in [("small", small::cholesky as fn(&mut [f64], usize) -> bool), ("dense", dense::cholesky)]
        {
            let mut c = a.clone();
            assert!(factor(&mut c, *n), "{name}: n = {n} refused a positive-definite matrix");
            let (err, upper_zero) = reconstruction_error(&c, &a, *n);
            assert!(err < 1e-13, "{name}: n = {n}: |C Cᵀ − A| = {err:e}");
            assert!(upper_zero, "{name}: n = {n}: strict upper triangle not zeroed");
            assert!((0..*n).all(|i| c[i * n + i] > 0.0), "{name}: n = {n}: non-positive pivot");
        }
    }
}

#[test]
fn cholesky_refuses_indefinite_and_nan_matrices() {
    for n in [3, 9, 64] {
        let mut indefinite = spd(n, 7);
        indefinite[(n - 1) * n + n - 1] = -1.0; // a negative diagonal entry: xᵀAx < 0 for x = e_n
        let mut with_nan = spd(n, 8);
        with_nan[n / 2] = f64::NAN;
        with_nan[(n / 2) * n] = f64::NAN;
        for (name, factor) in [("small", small::cholesky as fn(&mut [f64], usize) -> bool), ("dense", dense::cholesky)]
        {
            assert!(!factor(&mut indefinite.clone(), n), "{name}: n = {n} factored an indefinite matrix");
            assert!(!factor(&mut with_nan.clone(), n), "{name}: n = {n} factored a matrix with NaN");
        }
    }
}

/// K = I + Cᵀ G on the trailing block of a larger array (stride ≠ order), with the strict upper
/// triangle of C's storage filled with garbage the kernels must not read.
#[test]
fn identity_plus_ct_g_matches_its_sum() {
    for (m, seed) in ORDERS.iter().zip(40..) {
        let (skip, m) = (3, *m);
        let ld = m + skip;
        let mut rng = Rng(seed);
        let mut storage: Vec<f64> = (0..ld * ld).map(|_| rng.next() - 0.5).collect();
        for j in skip..ld {
            for i in skip..j {
                storage[j * ld + i] = 1e300; // strict upper of the trailing block
            }
        }
        let c = Lower::trailing(&storage, ld, skip);
        let g: Vec<f64> = (0..m * m).map(|_| rng.next() - 0.5).collect();
        let at = |i: usize, j: usize| storage[(skip + j) * ld + skip + i];
        for (name, product) in [
            ("small", small::identity_plus_ct_g as fn(Lower<'_>, &[f64], &mut [f64])),
            ("dense", dense::identity_plus_ct_g),
        ] {
            let mut k = vec![f64::NAN; m * m];
            product(c, &g, &mut k);
            for j in 0..m {
                for i in j..m {
                    let want = f64::from(u8::from(i == j)) + (i..m).map(|p| at(p, i) * g[j * m + p]).sum::<f64>();
                    let got = k[j * m + i];
                    assert!((got - want).abs() < 1e-13 * m as f64, "{name}: m = {m}: K[{i},{j}] = {got}, sum {want}");
                }
            }
        }
    }
}
