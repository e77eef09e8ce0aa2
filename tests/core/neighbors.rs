//! Cell-list neighbour search against brute force over all pairs and periodic images,
//! y-images included (docs/MODEL.md §Near field: minimum image is wrong in y when L2 = 2).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;

use stokesbed::cell::{min_image, Cell};
use stokesbed::neighbors::{closest_pair, pairs_within, Pair};
use stokesbed::Error;

/// Every pair i < j and every image (n1, n2, n3) in a generous box, kept if |d| < cutoff.
fn brute_force(cell: &Cell, pos: &[[f64; 2]], cutoff: f64) -> Vec<Pair> {
    let [l1, l2, l3] = cell.l;
    let k = |l: f64| (cutoff / l).ceil() as i64 + 1;
    let mut out = Vec::new();
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            for n1 in -k(l1)..=k(l1) {
                for n2 in -k(l2)..=k(l2) {
                    for n3 in -k(l3)..=k(l3) {
                        let d = [
                            pos[j][0] - pos[i][0] + n1 as f64 * l1,
                            n2 as f64 * l2,
                            pos[j][1] - pos[i][1] + n3 as f64 * l3,
                        ];
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cutoff * cutoff {
                            out.push(Pair { i, j, d });
                        }
                    }
                }
            }
        }
    }
    out
}

fn sorted(mut v: Vec<Pair>) -> Vec<Pair> {
    v.sort_by(|a, b| (a.i, a.j).cmp(&(b.i, b.j)).then(a.d.partial_cmp(&b.d).unwrap()));
    v
}

fn assert_same(cell: &Cell, pos: &[[f64; 2]], cutoff: f64) -> usize {
    let a = sorted(pairs_within(cell, pos, cutoff).unwrap());
    let b = sorted(brute_force(cell, pos, cutoff));
    assert_eq!(a.len(), b.len(), "cell {:?} cutoff {cutoff}", cell.l);
    for (p, q) in a.iter().zip(&b) {
        assert_eq!((p.i, p.j), (q.i, q.j));
        for c in 0..3 {
            assert!((p.d[c] - q.d[c]).abs() < 1e-12, "{p:?} vs {q:?}");
        }
    }
    a.len()
}

#[test]
fn cell_lists_equal_brute_force_on_random_configurations() {
    let mut rng = Rng(7);
    // Thesis cell; a cell narrower than 2·cutoff in x (several x-images); L2 < 2; a cell
    // exactly 3 bins wide; a tiny cell where every bin neighbours every other.
    for (l, n, cutoff) in [
        ([17.5, 2.0, 50.0], 120, 4.0),
        ([6.0, 2.0, 30.0], 40, 4.0),
        ([17.5, 1.5, 12.0], 50, 4.0),
        ([12.0, 2.0, 12.0], 40, 4.0),
        ([5.0, 2.0, 5.0], 8, 4.0),
        ([17.5, 2.0, 50.0], 100, 7.0),
    ] {
        let cell = Cell::new(l).unwrap();
        let pos: Vec<[f64; 2]> = (0..n).map(|_| [rng.next() * l[0], rng.next() * l[2]]).collect();
        let found = assert_same(&cell, &pos, cutoff);
        assert!(found > 0);
    }
}

#[test]
fn y_images_are_separate_pairs_with_their_own_separation() {
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    // In-plane distance 3: the image itself (s = 3) and both y-images (s = √13 < 4).
    let p = pairs_within(&cell, &[[5.0, 5.0], [8.0, 5.0]], 4.0).unwrap();
    let mut s: Vec<f64> = p.iter().map(Pair::distance).collect();
    s.sort_by(f64::total_cmp);
    assert_eq!(s.len(), 3);
    assert!((s[0] - 3.0).abs() < 1e-14 && (s[1] - 13f64.sqrt()).abs() < 1e-14 && s[1] == s[2]);
    assert_eq!(p.iter().map(|q| q.d[1]).filter(|&y| y != 0.0).count(), 2);
    // In-plane 3.5: the y-images are at √16.25 > 4; across the periodic boundary in x.
    let p = pairs_within(&cell, &[[0.5, 5.0], [14.5, 5.0]], 4.0).unwrap();
    assert_eq!(p.len(), 1);
    assert!((p[0].d[0] + 3.5).abs() < 1e-12, "{:?}", p[0]);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    assert!(matches!(pairs_within(&cell, &[[1.0, f64::NAN]], 4.0), Err(Error::Invalid { .. })));
    assert!(matches!(pairs_within(&cell, &[[1.0, 1.0]], f64::INFINITY), Err(Error::Invalid { .. })));
    assert!(matches!(pairs_within(&cell, &[[1.0, 1.0]], 0.0), Err(Error::Invalid { .. })));
    // Far outside the cell is fine (wrapped).
    assert_eq!(pairs_within(&cell, &[[-1e6, 3.0], [-1e6 + 56.0, 3.0]], 4.0).unwrap().len(), 1);
    assert!(pairs_within(&cell, &[], 4.0).unwrap().is_empty());
}

#[test]
fn closest_pair_uses_the_minimum_image() {
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    let (i, j, d) = closest_pair(&cell, &[[1.0, 1.0], [8.0, 25.0], [17.0, 49.0]]).unwrap();
    assert_eq!((i, j), (0, 2));
    assert!((d - 2.5).abs() < 1e-12, "{d}");
    assert!(closest_pair(&cell, &[[1.0, 1.0]]).is_none());
}

/// The crate's one minimum-image rule, `cell::min_image`, is `d − l·round(d/l)` (the rule the
/// separations, bubbles and the Ewald 3-D block used) bit for bit, except at the exact
/// half-period ties, where it keeps an in-range value; its result lies in [−l/2, l/2].
#[test]
fn min_image_is_the_rounded_rule() {
    let rounded = |d: f64, l: f64| d - l * (d / l).round();
    let mut rng = Rng(41);
    for _ in 0..100_000 {
        let l = 1.0 + 999.0 * rng.next();
        let d = (rng.next() - 0.5) * 10.0 * l;
        let m = min_image(d, l);
        assert!(m.abs() <= 0.5 * l, "d {d} l {l}: {m}");
        assert_eq!(m.to_bits(), rounded(d, l).to_bits(), "d {d} l {l}");
    }
    // A few ulps either side of the branch points ±l/2, ±3l/2 agree too.
    for l in [17.5f64, 2.0, 50.0, 3.0, 0.1, 7.3] {
        let h = 0.5 * l;
        for base in [h, -h, 3.0 * h, -3.0 * h] {
            for k in [-3i64, -2, -1, 1, 2, 3] {
                let d = f64::from_bits((base.to_bits() as i64 + k) as u64);
                assert_eq!(min_image(d, l).to_bits(), rounded(d, l).to_bits(), "d {d} l {l}");
            }
        }
        // At the tie both are minimum images; the rule leaves an in-range value alone.
        assert_eq!((min_image(h, l), min_image(-h, l)), (h, -h));
        assert_eq!(rounded(h, l), -h);
    }
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    assert_eq!(cell.separation([1.0, 2.0], [17.0, 49.0]), [rounded(16.0, 17.5), rounded(47.0, 50.0)]);
    assert_eq!(cell.min_image_3d([9.0, -1.5, -30.0]), [rounded(9.0, 17.5), rounded(-1.5, 2.0), rounded(-30.0, 50.0)]);
}
