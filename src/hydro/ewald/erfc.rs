//! The error function erfc / erf of the Ewald kernels (thesis eq 31), to full double precision
//! without libm's erf: a Maclaurin series near 0, Taylor series about tabulated centres on
//! [0.5, 3) and Laplace's continued fraction beyond; `erfc_fast` is the hot-path variant that
//! reuses exp(−x²).

use super::TWO_OVER_SQRT_PI;

/// (erfc(c), exp(−c²)) at the Taylor centres c = 0.625 + 0.25 j, j = 0…9 (40-digit reference).
const ERFC_CENTRES: [(f64, f64); 10] = [
    (0.376759117811582, 0.676633846161729),
    (0.21592493894014034, 0.4650431881340563),
    (0.11161176829829224, 0.28206295169381546),
    (0.051829927217909674, 0.1509774184559146),
    (0.021556266760016336, 0.07131668269775804),
    (0.00800994232988003, 0.02972921638615875),
    (0.0026540293594823415, 0.010936767510604966),
    (0.0007829382178911192, 0.003550648557242539),
    (0.00020537573614121745, 0.0010172778436147007),
    (4.785483974377341e-05, 0.00025720811880066503),
];

/// erf(x)/x by its Maclaurin series, for |x| < 0.5 (terms fall by > 4 each).
pub(super) fn erf_over_x_series(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = 1.0; // (−1)^n x^{2n} / n!
    let mut sum = 1.0;
    for n in 1..40 {
        term *= -x2 / n as f64;
        let t = term / (2 * n + 1) as f64;
        sum += t;
        if t.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    TWO_OVER_SQRT_PI * sum
}

/// erfc(x) for x ≥ 3 by the even contraction of Laplace's continued fraction
/// erfc x = (2x/√π) e^{−x²} / (2x²+1 − 1·2/(2x²+5 − 3·4/(2x²+9 − …))), depth chosen so the
/// truncation is below 2e-17 relative (checked against 40-digit values). `emx2` = exp(−x²).
fn erfc_cf(x: f64, emx2: f64) -> f64 {
    let depth = if x < 3.5 {
        16
    } else if x < 4.0 {
        13
    } else if x < 5.0 {
        11
    } else if x < 6.0 {
        8
    } else if x < 8.0 {
        7
    } else {
        5
    };
    let b = 2.0 * x * x + 1.0;
    let mut t = 0.0;
    for n in (1..=depth).rev() {
        let nf = n as f64;
        t = ((2.0 * nf - 1.0) * (2.0 * nf)) / (b + 4.0 * nf - t);
    }
    TWO_OVER_SQRT_PI * x * emx2 / (b - t)
}

/// erfc(c + h) for x in [0.5, 3): Taylor series about the nearest centre, using
/// dⁿ erfc/dxⁿ = (−1)ⁿ (2/√π) H_{n−1}(x) e^{−x²} (Hermite polynomials), |h| ≤ 1/8.
fn erfc_taylor(x: f64) -> f64 {
    let j = (((x - 0.5) * 4.0) as usize).min(9);
    let c = 0.625 + 0.25 * j as f64;
    let (ec, emc2) = ERFC_CENTRES[j];
    let h = x - c;
    let mut hm2 = 0.0; // H_{n-2}
    let mut hm1 = 1.0; // H_{n-1}, starting with H_0
    let mut p = 1.0; // (−h)^n / n!
    let mut sum = 0.0;
    for n in 1..40 {
        p *= -h / n as f64;
        let t = p * hm1;
        sum += t;
        if t.abs() < 1e-18 && n > 2 {
            break;
        }
        // H_n = 2c H_{n−1} − 2(n−1) H_{n−2}
        let hn = 2.0 * c * hm1 - 2.0 * (n - 1) as f64 * hm2;
        hm2 = hm1;
        hm1 = hn;
    }
    ec + TWO_OVER_SQRT_PI * emc2 * sum
}

/// exp(−x²) to full relative accuracy (x² split exactly: x = hi + lo with a 26-bit hi).
fn exp_mx2(x: f64) -> f64 {
    let hi = f64::from_bits(x.to_bits() & 0xffff_ffff_f800_0000);
    let lo = x - hi;
    (-hi * hi).exp() * (-lo * (x + hi)).exp()
}

/// Complementary error function erfc x = (2/√π) ∫ₓ^∞ e^{−t²} dt (thesis eq 31).
/// Relative error ≲ 1e-15 for all finite x (until underflow near x = 27.3).
pub fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        x
    } else if x < 0.0 {
        2.0 - erfc(-x)
    } else if x < 0.5 {
        1.0 - x * erf_over_x_series(x)
    } else if x < 3.0 {
        erfc_taylor(x)
    } else if x < 27.3 {
        erfc_cf(x, exp_mx2(x))
    } else {
        0.0
    }
}

/// Error function erf x = 1 − erfc x (series near 0 for full relative accuracy).
pub fn erf(x: f64) -> f64 {
    if x.abs() < 0.5 {
        x * erf_over_x_series(x)
    } else {
        1.0 - erfc(x)
    }
}

/// erfc for the Ewald hot path, given exp(−x²) (absolute accuracy ~1e-16 is all that is needed).
#[inline]
pub(super) fn erfc_fast(x: f64, emx2: f64) -> f64 {
    if x >= 3.0 {
        if x < 27.3 {
            erfc_cf(x, emx2)
        } else {
            0.0
        }
    } else {
        erfc(x)
    }
}
