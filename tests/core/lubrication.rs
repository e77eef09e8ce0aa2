//! Two-sphere lubrication (Jeffrey & Onishi 1984, λ = 1): recurrences, reference values,
//! limits and the tabulation used by the integrator.
use std::sync::OnceLock;
use stokesbed::hydro::lubrication::*;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn lub() -> &'static Lubrication {
    static L: OnceLock<Lubrication> = OnceLock::new();
    L.get_or_init(Lubrication::new)
}

fn arr(p: PairScalars) -> [f64; 4] {
    [p.x11, p.x12, p.y11, p.y12]
}

/// f_m(1), m = 0…11, from docs/MODEL.md §Reference numbers (X^A integers; Y^A numerator / 2^m).
const XA_F1: [f64; 12] = [1.0, 3.0, 9.0, 19.0, 93.0, 387.0, 1197.0, 5331.0, 19821.0, 76115.0, 320173.0, 1178451.0];
const YA_F1_NUM: [f64; 12] =
    [1.0, 3.0, 9.0, 59.0, 465.0, 2259.0, 14745.0, 89643.0, 570017.0, 4451395.0, 33678825.0, 266862875.0];

/// `shared/reference/checks.json`, "jeffrey_onishi_lambda1" rows: s, then X11A, X12A, Y11A,
/// Y12A, X11inf, X12inf, Y11inf, Y12inf. X from exact bispherical solutions, Y from a 300-term
/// JO series (abs. uncertainty ~2e-6 at s <= 2.001), *inf = inverse two-sphere RPY.
const CHECKS: [(f64, [f64; 8]); 4] = [
    (
        2.0001,
        [
            2503.0677245702914,
            -2502.4225773329413,
            2.5333910615733704,
            -1.808721317707808,
            1.6409625280291749,
            -1.0255708119709361,
            1.236677341558028,
            -0.5410115577000214,
        ],
    ),
    (
        2.01,
        [
            27.03400786619243,
            -26.388285787723,
            1.7669600257512381,
            -1.0414382777331033,
            1.6347477873959133,
            -1.018652316052892,
            1.2329991242099414,
            -0.5359922724186805,
        ],
    ),
    (
        2.1,
        [
            4.032098875535825,
            -3.381198731020941,
            1.3930062706813138,
            -0.6598752547160845,
            1.5812951335722902,
            -0.9587487501358828,
            1.2034130278102184,
            -0.49476245582414496,
        ],
    ),
    (
        4.0,
        [
            1.1694701422825209,
            -0.4272118572134349,
            1.0433030159334888,
            -0.20447685805511295,
            1.1483038968320718,
            -0.41267171292402577,
            1.0396598768957421,
            -0.20305856970619962,
        ],
    ),
];
/// checks.json "contact_sums".
const CONTACT_X: f64 = 0.645141;
const CONTACT_Y: f64 = 0.724661;
/// Own-image diagonal addition for L2 = 2 (docs/MODEL.md §Near field).
const OWN_IMAGE_L2_2: f64 = 0.058018;

#[test]
fn f_m_lambda1_match_model_lists() {
    let nl = multipole_limit(11);
    let (fx, fy) = (xa_f_scaled(11, nl), ya_f_scaled(11, nl));
    let (lx, ly) = (lub().xa_coefficients(), lub().ya_coefficients());
    for m in 0..12 {
        let x = fx[m] * 4f64.powi(m as i32);
        let y = fy[m] * 8f64.powi(m as i32); // f_m · 2^m = numerator
                                             // Exact up to f64 round-off of the rational recurrence coefficients.
        assert!((x - XA_F1[m]).abs() <= 1e-13 * XA_F1[m], "X f_{m} = {x}");
        assert!((y - YA_F1_NUM[m]).abs() <= 1e-13 * YA_F1_NUM[m], "Y f_{m} = {y}");
        assert_eq!(x.round(), XA_F1[m]);
        assert_eq!(y.round(), YA_F1_NUM[m]);
        assert!((lx[m] - fx[m]).abs() <= 1e-14 * fx[m] && (ly[m] - fy[m]).abs() <= 1e-14 * fy[m]);
    }
}

#[test]
fn multipole_truncation_is_negligible() {
    let nl = multipole_limit(N_TERMS);
    for f in [xa_f_scaled, ya_f_scaled] {
        let (a, b) = (f(N_TERMS, nl), f(N_TERMS, nl + 60));
        let d = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(d < 1e-14, "max |Δ f_m/4^m| = {d:e}");
    }
}

#[test]
fn reference_rows_to_1e6_relative() {
    // All eight numbers at 1e-6 relative. Measured worst: Y12A at s = 2.0001, 2.5e-7, which is
    // the 300-term truncation of the reference itself (ours uses 400 terms); X agrees with the
    // exact bispherical values to 2e-9.
    for (s, r) in CHECKS {
        let e = arr(lub().exact(s));
        let es = arr(lub().exact_series(s));
        let f = arr(far_field_two_body(s));
        for i in 0..4 {
            let rel = |v: f64, r: f64| ((v - r) / r).abs();
            assert!(rel(e[i], r[i]) < 1e-6, "s={s} scalar {i}: {} vs {}", e[i], r[i]);
            assert!(rel(es[i], r[i]) < 1e-6, "s={s} series {i}: {} vs {}", es[i], r[i]);
            assert!(rel(f[i], r[i + 4]) < 1e-12, "s={s} far {i}: {} vs {}", f[i], r[i + 4]);
        }
        let c = arr(lub().correction(s));
        for i in 0..4 {
            assert!((c[i] - (r[i] - r[i + 4])).abs() < 1e-6 * r[i].abs());
        }
    }
}

#[test]
fn contact_sums() {
    let (x, y) = lub().pair_sums(2.0);
    // checks.json gives 6 decimals; our 400-term truncation is 3.3e-7 (X) and 1e-8 (Y).
    assert!((x - CONTACT_X).abs() < 1e-6, "X11+X12 at contact {x}");
    assert!((y - CONTACT_Y).abs() < 1e-6, "Y11+Y12 at contact {y}");
    let e = lub().exact(2.0 + 1e-6);
    assert!((e.x11 + e.x12 - CONTACT_X).abs() < 1e-6, "{}", e.x11 + e.x12);
    assert!((e.y11 + e.y12 - CONTACT_Y).abs() < 1e-6, "{}", e.y11 + e.y12);
    // Near-contact constants of docs/MODEL.md §Near field (0.9953609 − 0.3502195 = 0.6451414, …).
    let a = lub().contact_constants();
    for (i, (v, m)) in a.iter().zip(MODEL_CONTACT_CONSTANTS).enumerate() {
        assert!((v - m).abs() < 1e-6, "contact constant {i}: {v} vs {m}");
    }
    assert!((a[0] - a[1] - 0.6451414).abs() < 1e-6 && (a[2] - a[3] - CONTACT_Y).abs() < 1e-6);
}

#[test]
fn near_contact_forms_join_the_series() {
    // The series is used down to ξ = 0 (no switch); the O(ξ ln ξ) near-contact forms agree
    // to < 1e-7 at ξ = 1e-6 and < 1e-6 at ξ = 1e-5, with the difference shrinking ~ξ.
    let diff = |xi: f64| {
        let (a, b) = (arr(lub().exact_series(2.0 + xi)), arr(lub().near_contact(2.0 + xi)));
        (0..4).map(|i| ((a[i] - b[i]) / a[i]).abs()).fold(0.0, f64::max)
    };
    let (d6, d5) = (diff(1e-6), diff(1e-5));
    assert!(d6 < 1e-7, "{d6:e}");
    assert!(d5 < 1e-6, "{d5:e}");
    assert!(d5 / d6 > 5.0 && d5 / d6 < 20.0, "{}", d5 / d6);
    // exact() is finite and continuous right down to the floor.
    let (a, b) = (lub().exact(2.0 + 1e-12), lub().exact(2.0 + 1.000001e-12));
    assert!(a.x11.is_finite() && (a.x11 - b.x11).abs() < 1e-5 * a.x11);
    assert!((a.y11 - b.y11).abs() < 1e-6);
}

#[test]
fn x11a_and_friends_decrease_with_s() {
    let mut prev = arr(lub().exact(2.0 + 1e-6));
    for i in 1..=4000 {
        let s = 2.0 + 1e-6 * (1e7f64).powf(i as f64 / 4000.0); // 2+1e-6 … 12
        let e = arr(lub().exact(s));
        assert!(e[0] < prev[0], "X11A not decreasing at s = {s}");
        assert!(-e[1] < -prev[1], "-X12A not decreasing at s = {s}");
        assert!(e[2] < prev[2], "Y11A not decreasing at s = {s}");
        assert!(-e[3] < -prev[3], "-Y12A not decreasing at s = {s}");
        assert!(e[0] > 1.0 && e[2] > 1.0 && e[1] < 0.0 && e[3] < 0.0);
        prev = e;
    }
}

#[test]
fn correction_at_cutoff_is_small_and_smooth() {
    // R2B − R2B∞ does not vanish at s = 4: X11 0.02117, X12 −0.01454, Y11 0.003643, Y12 −0.001418.
    let c = arr(lub().correction(4.0));
    let want = [0.021166, -0.014540, 0.003643, -0.001418];
    for i in 0..4 {
        assert!((c[i] - want[i]).abs() < 2e-6, "{i}: {}", c[i]);
    }
    let h = 1e-3;
    let (a, b) = (arr(lub().correction(4.0 - h)), arr(lub().correction(4.0 + h)));
    for i in 0..4 {
        let d1 = (b[i] - a[i]) / (2.0 * h);
        let d2 = (b[i] - 2.0 * c[i] + a[i]) / (h * h);
        assert!(d1.abs() < 0.03 && d2.abs() < 0.1, "{i}: {d1} {d2}");
    }
    // … and dies off far away (∝ s⁻⁴ or faster).
    assert!(arr(lub().correction(100.0)).iter().all(|v| v.abs() < 1e-6));
}

#[test]
fn own_image_diagonal() {
    let d = lub().own_image_diagonal(2.0, 4.0);
    assert!((d - OWN_IMAGE_L2_2).abs() < 1e-6, "{d}");
    // = 2 · [(Y11A+Y12A)(2) − 1/(1 + y12a(2))], y12a(2) = 7/16.
    let (_, y) = lub().pair_sums(2.0);
    assert!((d - 2.0 * (y - 16.0 / 23.0)).abs() < 1e-12);
    assert_eq!(lub().own_image_diagonal(5.0, 4.0), 0.0);
}

#[test]
fn table_matches_full_series() {
    // Measured max relative error 6.4e-12 (Y12A) on 200 000 points; here a lighter grid.
    let mut worst = 0.0f64;
    let mut check = |s: f64| {
        let (a, b) = (arr(lub().exact(s)), arr(lub().exact_series(s)));
        for i in 0..4 {
            worst = worst.max(((a[i] - b[i]) / b[i]).abs());
        }
    };
    for i in 1..=5000 {
        check(2.0 + 1e-4 + (2.0 - 1e-4) * i as f64 / 5000.0);
    }
    for i in 0..=500 {
        check(2.0 + 1e-4 * (1e-8f64).powf(i as f64 / 500.0)); // gaps 1e-12 … 1e-4
        check(4.0 * 250f64.powf(i as f64 / 500.0)); // 4 … 1000
    }
    assert!(worst < 1e-10, "table error {worst:e}");
}

#[test]
fn in_plane_block_projects_x_e_e_plus_y_perp() {
    let (x, y) = (3.7, 1.3);
    for k in 0..12 {
        let th = k as f64 * 0.5;
        let e = [th.cos(), 0.0, th.sin()];
        let b = in_plane_block(x, y, e);
        let (ex, ez) = (e[0], e[2]);
        let want = [
            [x * ex * ex + y * (1.0 - ex * ex), (x - y) * ex * ez],
            [(x - y) * ez * ex, x * ez * ez + y * (1.0 - ez * ez)],
        ];
        for i in 0..2 {
            for j in 0..2 {
                assert!((b[i][j] - want[i][j]).abs() < 1e-14);
            }
        }
    }
    assert_eq!(in_plane_block(x, y, [0.0, 1.0, 0.0]), [[y, 0.0], [0.0, y]]);
    // Tilted out of plane: the (x, z) restriction of the full 3×3 tensor.
    let n = (0.3f64 * 0.3 + 0.8 * 0.8 + 0.5 * 0.5).sqrt();
    let e = [0.3 / n, 0.8 / n, 0.5 / n];
    let b = in_plane_block(x, y, e);
    let t = |i: usize, j: usize| x * e[i] * e[j] + y * (f64::from(u8::from(i == j)) - e[i] * e[j]);
    for (bi, i) in [0usize, 2].iter().enumerate() {
        for (bj, j) in [0usize, 2].iter().enumerate() {
            assert!((b[bi][bj] - t(*i, *j)).abs() < 1e-14);
        }
    }
}

#[test]
fn add_pair_blocks_places_11_and_12() {
    let n = 6; // three spheres, x1 z1 x2 z2 x3 z3
    let mut m = vec![0.0; n * n];
    let c = lub().correction(2.3);
    let e = [0.6, 0.0, 0.8];
    add_pair_blocks(&mut m, n, 0, 2, c, e);
    let (b11, b12) = (in_plane_block(c.x11, c.y11, e), in_plane_block(c.x12, c.y12, e));
    for a in 0..2 {
        for b in 0..2 {
            assert_eq!(m[a * n + b], b11[a][b]);
            assert_eq!(m[(4 + a) * n + 4 + b], b11[a][b]);
            assert_eq!(m[a * n + 4 + b], b12[a][b]);
            assert_eq!(m[(4 + a) * n + b], b12[a][b]);
            assert_eq!(m[(2 + a) * n + 2 + b], 0.0);
        }
    }
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m[i * n + j], m[j * n + i]);
        }
    }
}
