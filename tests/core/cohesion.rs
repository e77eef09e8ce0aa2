//! Cohesion (thesis §2.3, eqs 9–15; docs/MODEL.md §Cohesion): constants, force law, range, pair sums.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;

use stokesbed::cohesion::*;
use stokesbed::Error;

/// `shared/reference/checks.json`, "cohesion_constants" (also docs/MODEL.md §Reference numbers):
/// (m, n, S_F0, F_max) → (a, b, S_at_Fmax).
const CHECKS: [([f64; 4], [f64; 3]); 3] = [
    ([4.0, 2.0, 0.05, 5.0], [2.1012279439e-6, 1.6809823551e-3, 0.0645497224]),
    ([2.0, 1.0, 0.05, 5.0], [2.109375e-3, 8.4375e-2, 0.075]),
    ([1.0, 0.5, 0.05, 20.0], [0.47407407407, 4.240247424, 0.0888888889]),
];

fn params(p: [f64; 4]) -> CohesionParams {
    CohesionParams { m: p[0], n: p[1], s_f0: p[2], f_max: p[3] }
}

fn law(p: [f64; 4]) -> Cohesion {
    Cohesion::new(params(p)).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn constants_match_checks() {
    for (p, [a, b, s_max]) in CHECKS {
        let c = law(p);
        // The checks carry 11 significant digits; S_at_Fmax 9.
        assert!(rel(c.a(), a) < 1e-9, "{p:?}: a = {:e}, want {a:e}", c.a());
        assert!(rel(c.b(), b) < 1e-9, "{p:?}: b = {:e}, want {b:e}", c.b());
        assert!(rel(c.s_at_fmax(), s_max) < 1e-9, "{p:?}: S_at_Fmax = {}", c.s_at_fmax());
        // The raw eq-10 form with these a, b agrees with the scaled evaluation.
        let (m, n) = (p[0], p[1]);
        for s in [0.06_f64, 0.1, 0.5] {
            let raw = -c.a() * m / s.powf(m + 1.0) + c.b() * n / s.powf(n + 1.0);
            assert!((c.force_untruncated(s) - raw).abs() < 1e-12 * p[3], "{p:?} S = {s}");
        }
    }
}

#[test]
fn force_law_shape() {
    for (p, _) in CHECKS {
        let c = law(p);
        let s_max = c.s_at_fmax();
        assert!(rel(c.force(s_max), p[3]) < 1e-12, "{p:?}: F(S_at_Fmax) = {}", c.force(s_max));
        let h = 1e-5 * s_max;
        let slope = (c.force(s_max + h) - c.force(s_max - h)) / (2.0 * h);
        assert!(slope.abs() * s_max < 1e-6 * p[3], "{p:?}: F' = {slope}");
        // F(S_F0) = 0 at the potential minimum, and the repulsive side is dropped.
        assert!(c.force_untruncated(p[2]).abs() < 1e-12 * p[3]);
        assert_eq!(c.force(p[2]), 0.0);
        for s in [-0.5, 0.0, 0.5 * p[2], 0.999 * p[2]] {
            assert_eq!(c.force(s), 0.0, "S = {s}");
        }
        let h = 1e-6 * p[2];
        let v_min = c.potential(p[2]);
        assert!(c.potential(p[2] + 10.0 * h) > v_min && c.potential(p[2] - 10.0 * h) > v_min);
        // F = dV/dS by central differences of V.
        for s in [0.055, 0.07, 0.1, 0.3] {
            let h = 1e-6 * s;
            let dv = (c.potential(s + h) - c.potential(s - h)) / (2.0 * h);
            assert!((c.force(s) - dv).abs() < 1e-6 * p[3], "{p:?} S = {s}: F = {}, dV/dS = {dv}", c.force(s));
        }
    }
}

#[test]
fn range_follows_exponents() {
    let long = law([1.0, 0.5, 0.05, 20.0]);
    assert!((long.force(1.0) - 1.65).abs() < 0.01, "F(1) = {}", long.force(1.0));
    assert!(long.range() > 1.0, "range {}", long.range());
    let short = law([4.0, 2.0, 0.05, 5.0]);
    let mid = law([2.0, 1.0, 0.05, 5.0]);
    assert!(short.range() < 0.1 * long.range() && short.range() < mid.range());
    for c in [long, mid, short] {
        let (r, f_max) = (c.range(), c.params().f_max);
        assert_eq!(c.cutoff(), 2.0 + r);
        // F = DEFAULT_CUTOFF_FRACTION · F_max at the range, 0 beyond.
        assert!(rel(c.force_untruncated(r), DEFAULT_CUTOFF_FRACTION * f_max) < 1e-9);
        assert!(c.force(0.999 * r) > 0.0);
        assert_eq!(c.force(1.001 * r), 0.0);
    }
    let none = law([2.0, 1.0, 0.05, 0.0]);
    assert_eq!((none.range(), none.force(0.07)), (0.0, 0.0));
}

#[test]
fn third_law_and_mixing_rule() {
    let c = law([2.0, 1.0, 0.05, 5.0]);
    let cell = [17.5, 2.0, 50.0];
    let mut rng = Rng(7);
    let pos: Vec<[f64; 2]> = (0..60).map(|_| [rng.next() * 8.0, rng.next() * 8.0]).collect();
    let cohesive: Vec<bool> = (0..60).map(|_| rng.next() < 0.7).collect();
    let pairs = pairs_within(cell, &pos, c.cutoff());
    let mut f = vec![[0.0; 2]; pos.len()];
    add_forces(&c, &cohesive, pairs.iter().copied(), &mut f);
    let (sum, mag) = f.iter().fold(([0.0; 2], 0.0), |(s, m), g| ([s[0] + g[0], s[1] + g[1]], m + g[0].hypot(g[1])));
    assert!(mag > 1.0, "no cohesion acted");
    assert!(sum[0].abs() + sum[1].abs() < 1e-12 * mag, "net force {sum:?}");
    for (i, g) in f.iter().enumerate() {
        if !cohesive[i] {
            assert_eq!(*g, [0.0; 2], "non-cohesive sphere {i} felt {g:?}");
        }
    }
    // Two spheres at S = 0.1: attraction only if both are cohesive, along the line of centres.
    let pair = [(0, 1, [2.1, 0.0, 0.0])];
    for (flags, attract) in [([true, true], true), ([true, false], false), ([false, true], false)] {
        let mut f = vec![[0.0; 2]; 2];
        add_forces(&c, &flags, pair, &mut f);
        if attract {
            assert!(f[0][0] > 0.0 && f[1][0] == -f[0][0] && f[0][1] == 0.0, "{f:?}");
            assert!(rel(f[0][0], c.force(0.1)) < 1e-15);
        } else {
            assert_eq!(f, vec![[0.0; 2]; 2]);
        }
    }
    // Own images are skipped.
    let mut f = vec![[0.0; 2]; 1];
    add_forces(&c, &[true], [(0, 0, [2.1, 0.0, 0.0])], &mut f);
    assert_eq!(f[0], [0.0; 2]);
}

#[test]
fn y_images_sum() {
    // (4, 2): cutoff ≈ 2.88, so with L2 = 2 exactly n_y = −1, 0, 1 contribute.
    let c = law([4.0, 2.0, 0.05, 5.0]);
    assert!(c.cutoff() > 2.0 && c.cutoff() < 4.0);
    let cell = [17.5, 2.0, 50.0];
    for d in [[2.03, 0.0], [1.2, 1.5], [0.3, 2.1], [2.5, -0.8]] {
        let direct: Vec<[f64; 3]> = (-1..=1).map(|ny| c.pair_force3([d[0], 2.0 * ny as f64, d[1]])).collect();
        let fy: f64 = direct.iter().map(|g| g[1]).sum();
        assert!(fy.abs() < 1e-15, "y-components {fy}");
        let want = [direct.iter().map(|g| g[0]).sum::<f64>(), direct.iter().map(|g| g[2]).sum::<f64>()];
        assert!(want[0].abs() + want[1].abs() > 0.0, "{d:?} out of reach");
        let got = c.pair_force_y_images(d, 2.0);
        assert!((got[0] - want[0]).abs() + (got[1] - want[1]).abs() < 1e-14, "{d:?}: {got:?} vs {want:?}");
        // The same through the neighbour search and add_forces.
        let pos = [[5.0, 10.0], [5.0 + d[0], 10.0 + d[1]]];
        let mut f = vec![[0.0; 2]; 2];
        add_forces(&c, &[true, true], pairs_within(cell, &pos, c.cutoff()), &mut f);
        // (positions round d at 1e-15; F' is O(100) near contact)
        assert!((f[0][0] - want[0]).abs() + (f[0][1] - want[1]).abs() < 1e-11, "{d:?}: {f:?}");
    }
}

/// The core's neighbour search (src/neighbors.rs) as (i, j, d) triples, the form add_forces takes.
fn pairs_within(cell: [f64; 3], pos: &[[f64; 2]], cutoff: f64) -> Vec<(usize, usize, [f64; 3])> {
    let cell = stokesbed::cell::Cell::new(cell).unwrap();
    stokesbed::neighbors::pairs_within(&cell, pos, cutoff).unwrap().iter().map(|p| (p.i, p.j, p.d)).collect()
}

/// Every image of every pair i < j, from raw (unwrapped) differences and a generous image range.
fn brute(cell: [f64; 3], pos: &[[f64; 2]], cutoff: f64) -> Vec<(usize, usize, [f64; 3])> {
    let k = |l: f64| (cutoff / l).ceil() as i64 + 2;
    let mut out = Vec::new();
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            for ix in -k(cell[0]) - 1..=k(cell[0]) + 1 {
                for iy in -k(cell[1])..=k(cell[1]) {
                    for iz in -k(cell[2]) - 1..=k(cell[2]) + 1 {
                        let d = [
                            pos[j][0] - pos[i][0] + ix as f64 * cell[0],
                            iy as f64 * cell[1],
                            pos[j][1] - pos[i][1] + iz as f64 * cell[2],
                        ];
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cutoff * cutoff {
                            out.push((i, j, d));
                        }
                    }
                }
            }
        }
    }
    out
}

#[test]
fn pairs_within_matches_brute_force() {
    let mut rng = Rng(11);
    // Small cells so that some cutoffs exceed L1/2 and L3/2 (even L1, L3).
    for (cell, cutoffs) in [
        ([17.5, 2.0, 50.0], vec![2.9, 6.1, 23.7]),
        ([6.0, 2.0, 9.0], vec![2.9, 4.5, 7.3, 12.0]),
        ([5.0, 1.5, 4.0], vec![3.3, 6.5]),
    ] {
        for cutoff in cutoffs {
            let pos: Vec<[f64; 2]> = (0..12).map(|_| [rng.next() * cell[0], rng.next() * cell[2]]).collect();
            let fast = pairs_within(cell, &pos, cutoff);
            let slow = brute(cell, &pos, cutoff);
            assert_eq!(fast.len(), slow.len(), "cell {cell:?} cutoff {cutoff}");
            assert!(!slow.is_empty());
            for (i, j, d) in &slow {
                let hit =
                    fast.iter().filter(|(a, b, e)| a == i && b == j && (0..3).all(|k| (d[k] - e[k]).abs() < 1e-9));
                assert_eq!(hit.count(), 1, "cell {cell:?} cutoff {cutoff}: ({i}, {j}, {d:?})");
            }
        }
    }
}

#[test]
fn invalid_params_name_the_field() {
    let ok = [2.0, 1.0, 0.05, 5.0];
    let cases: [(usize, f64, &str); 10] = [
        (0, f64::NAN, "cohesion.m"),
        (0, 30.0, "cohesion.m"),
        (0, -1.0, "cohesion.m"),
        (1, 0.0, "cohesion.n"),
        (1, 2.0, "cohesion.n"),
        (1, f64::INFINITY, "cohesion.n"),
        (2, 0.0, "cohesion.s_f0"),
        (2, 2.0, "cohesion.s_f0"),
        (3, -1.0, "cohesion.f_max"),
        (3, 1e4, "cohesion.f_max"),
    ];
    for (k, v, field) in cases {
        let mut p = ok;
        p[k] = v;
        match Cohesion::new(params(p)) {
            Err(Error::Invalid { field: f, .. }) => assert_eq!(f, field, "{p:?}"),
            other => panic!("{p:?}: {other:?}"),
        }
    }
    // A range beyond MAX_RANGE (tiny exponents) is refused, naming n.
    match Cohesion::new(params([0.1, 0.05, 1.0, 5.0])) {
        Err(Error::Invalid { field, .. }) => assert_eq!(field, "cohesion.n"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Cohesion::with_cutoff_fraction(params(ok), 1.5),
        Err(Error::Invalid { field, .. }) if field == "cohesion.cutoff_fraction"
    ));
}
