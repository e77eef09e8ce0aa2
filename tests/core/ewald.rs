//! Far-field Ewald RPY (thesis eqs 26–31, docs/MODEL.md §Far field) and its pair table.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;

use stokesbed::cell::Cell;
use stokesbed::hydro::ewald::*;
use stokesbed::hydro::table::*;

const THESIS: Cell = Cell { l: [17.5, 2.0, 50.0] };

/// A cell with sides `l`, unchecked (the Ewald sum checks its sides itself).
const fn cell_of(l: [f64; 3]) -> Cell {
    Cell { l }
}

fn random_pos(rng: &mut Rng, cell: Cell, n: usize, min_dist: f64) -> Vec<[f64; 2]> {
    let mut pos: Vec<[f64; 2]> = Vec::new();
    while pos.len() < n {
        let [l1, _, l3] = cell.l;
        let p = [rng.next() * l1, rng.next() * l3];
        let ok = pos.iter().all(|q| {
            let mut dx = (p[0] - q[0]).abs() % l1;
            let mut dz = (p[1] - q[1]).abs() % l3;
            dx = dx.min(l1 - dx);
            dz = dz.min(l3 - dz);
            dx * dx + dz * dz >= min_dist * min_dist
        });
        if ok {
            pos.push(p);
        }
    }
    pos
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Cholesky of a dense symmetric n × n matrix; false if not positive definite.
fn cholesky_ok(m: &[f64], n: usize) -> bool {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s = m[i * n + j] - (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum::<f64>();
            if i == j {
                if s <= 0.0 {
                    return false;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    true
}

#[test]
fn erfc_matches_reference_values() {
    // 30-digit values (mpmath), rounded to f64.
    let cases = [
        (0.0, 1.0),
        (1e-3, 0.9988716212090307),
        (0.3, 0.6713732405408726),
        (0.5, 0.4795001221869535),
        (1.0, 0.15729920705028513),
        (1.7, 0.01620954140922544),
        (2.0, 0.004677734981047266),
        (2.99, 2.3525603080640195e-05),
        (3.0, 2.209049699858544e-05),
        (4.5, 1.9661604415428876e-10),
        (6.0, 2.1519736712498913e-17),
        (10.0, 2.088487583762545e-45),
        (-1.0, 1.8427007929497148),
    ];
    for (x, want) in cases {
        let got = erfc(x);
        assert!(((got - want) / want).abs() < 2e-15, "erfc({x}) = {got:e}, want {want:e}");
    }
    assert!((erf(0.25) - 0.27632639016823696).abs() < 1e-16);
}

#[test]
fn rejects_bad_cells() {
    assert!(Ewald::new(cell_of([0.0, 2.0, 50.0]), 1e-10).is_err());
    assert!(Ewald::new(cell_of([17.5, -2.0, 50.0]), 1e-10).is_err());
    assert!(Ewald::new(cell_of([f64::NAN, 2.0, 50.0]), 1e-10).is_err());
    assert!(Ewald::new(cell_of([17.5, 2.0, f64::INFINITY]), 1e-10).is_err());
    assert!(Ewald::new(THESIS, 0.0).is_err());
    assert!(Ewald::with_xi(THESIS, 1e-10, -1.0).is_err());
}

#[test]
fn rpy_block_overlap_form_is_continuous_at_contact() {
    for (dx, dz) in [(2.0, 0.0), (0.0, 2.0), (2f64.sqrt(), 2f64.sqrt())] {
        let far = rpy_block(dx * 1.000_000_1, 0.0, dz * 1.000_000_1);
        let ov = rpy_block(dx * 0.999_999_9, 0.0, dz * 0.999_999_9);
        for i in 0..2 {
            for j in 0..2 {
                assert!((far[i][j] - ov[i][j]).abs() < 1e-6);
            }
        }
    }
    let b = rpy_block(0.5, 0.0, 0.0);
    assert!((b[0][0] - (1.0 - 9.0 * 0.5 / 32.0 + 3.0 * 0.5 / 32.0)).abs() < 1e-15);
    assert!((b[1][1] - (1.0 - 9.0 * 0.5 / 32.0)).abs() < 1e-15);
    assert_eq!(rpy_block(0.0, 0.0, 0.0), [[1.0, 0.0], [0.0, 1.0]]);
}

#[test]
fn xi_independence() {
    let mut rng = Rng(11);
    for cell in [THESIS, cell_of([9.0; 3])] {
        let xi0 = Ewald::new(cell, 1e-13).unwrap().xi();
        let ew: Vec<Ewald> = [0.5, 1.0, 2.0].iter().map(|f| Ewald::with_xi(cell, 1e-13, f * xi0).unwrap()).collect();
        for config in 0..2 {
            // Second configuration allows overlaps (r < 2 pairs and images).
            let min_dist = if config == 0 { 2.0 } else { 0.0 };
            let mut pos = random_pos(&mut rng, cell, 5, min_dist);
            if config == 1 {
                pos.push([pos[0][0] + 0.5, pos[0][1] + 0.3]);
            }
            let m0 = ew[1].mobility(&pos);
            for e in [&ew[0], &ew[2]] {
                let d = max_diff(&m0, &e.mobility(&pos));
                assert!(d < 1e-10, "cell {cell:?} xi {} differs by {d:e}", e.xi());
            }
        }
    }
}

#[test]
fn hasimoto_simple_cubic() {
    // checks.json "simple_cubic_single_sphere_ewald_rpy": 1 − 2.8372974794806/L + (4π/3)/L³.
    for (l, want) in [(5.0, 0.4660508257421675), (10.0, 0.7204590422567242), (20.0, 0.8586587248015672)] {
        let s = Ewald::new(cell_of([l, l, l]), 1e-13).unwrap().self_block();
        assert!((s[0][0] - want).abs() < 1e-10, "L={l}: {}", s[0][0]);
        assert!((s[1][1] - want).abs() < 1e-10, "L={l}: {}", s[1][1]);
        assert!(s[0][1].abs() < 1e-14 && s[1][0].abs() < 1e-14);
    }
}

#[test]
fn free_space_limit() {
    // M_pair(d) − RPY(d) → −2.8373/L I (the Hasimoto term); after removing the self
    // correction (self − I) the rest is O(|d|²/L³).
    let mut prev = f64::INFINITY;
    for l in [40.0, 80.0, 160.0] {
        let e = Ewald::new(cell_of([l, l, l]), 1e-13).unwrap();
        let (dx, dz) = (3.0, 1.5);
        let (p, s, r) = (e.pair_block(dx, dz), e.self_block(), rpy_block(dx, 0.0, dz));
        let (mut d1, mut d2) = (0.0f64, 0.0f64);
        for i in 0..2 {
            for j in 0..2 {
                let id = if i == j { 1.0 } else { 0.0 };
                d1 = d1.max((p[i][j] - r[i][j]).abs());
                d2 = d2.max((p[i][j] - (s[i][j] - id) - r[i][j]).abs());
            }
        }
        assert!((d1 * l - 2.8373).abs() < 0.02, "L={l}: (pair − rpy)·L = {}", d1 * l);
        assert!(d2 < 50.0 / (l * l * l), "L={l}: residual {d2:e}");
        assert!(d2 < prev / 6.0, "L={l}: residual {d2:e} not falling like 1/L³");
        prev = d2;
    }
}

#[test]
fn y_decouples_exactly_and_3d_block_matches() {
    let e = Ewald::new(THESIS, 1e-12).unwrap();
    let mut rng = Rng(5);
    for _ in 0..6 {
        let (dx, dz) = ((rng.next() - 0.5) * 17.5, (rng.next() - 0.5) * 50.0);
        let m = e.pair_block_3d([dx, 0.0, dz]);
        for (i, j) in [(0, 1), (1, 0), (2, 1), (1, 2)] {
            assert!(m[i][j].abs() < 1e-15, "y-coupling {i}{j} = {:e}", m[i][j]);
        }
        let p = e.pair_block(dx, dz);
        assert!((m[0][0] - p[0][0]).abs() < 1e-13);
        assert!((m[0][2] - p[0][1]).abs() < 1e-13);
        assert!((m[2][2] - p[1][1]).abs() < 1e-13);
        assert!((m[0][2] - m[2][0]).abs() < 1e-15);
    }
}

#[test]
fn coincident_pair_equals_self_block() {
    // The γ = 0 overlap term at r = 0 is 1 − (6ξ − 40ξ³/3)/√π, the eq 26a self constant.
    let e = Ewald::new(THESIS, 1e-12).unwrap();
    let (p, s) = (e.pair_block(0.0, 0.0), e.self_block());
    for i in 0..2 {
        for j in 0..2 {
            assert!((p[i][j] - s[i][j]).abs() < 1e-13);
        }
    }
    // A lone sphere in the thesis cell is a column of touching beads: faster than 1
    // (docs/MODEL.md §Units and geometry).
    assert!(s[1][1] > 1.0 && s[0][0] > 1.0);
    // Continuity through contact r = 2 for the periodic pair as well.
    let (a, b) = (e.pair_block(2.0 + 1e-9, 0.0), e.pair_block(2.0 - 1e-9, 0.0));
    assert!((a[0][0] - b[0][0]).abs() < 1e-8 && (a[1][1] - b[1][1]).abs() < 1e-8);
}

#[test]
fn symmetric_and_positive_definite() {
    let mut rng = Rng(23);
    for cell in [THESIS, cell_of([10.0; 3])] {
        let e = Ewald::new(cell, 1e-10).unwrap();
        for min_dist in [2.0, 0.0] {
            let mut pos = random_pos(&mut rng, cell, 8, min_dist);
            if min_dist == 0.0 {
                pos.push([pos[0][0] + 0.5, pos[0][1]]); // r = 0.5
                pos.push([pos[1][0] + 0.8, pos[1][1] + 0.6]); // r = 1.0
            }
            let n = 2 * pos.len();
            let m = e.mobility(&pos);
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(m[i * n + j], m[j * n + i]);
                }
            }
            assert!(cholesky_ok(&m, n), "not PD: cell {cell:?} min_dist {min_dist}");
        }
    }
}

#[test]
fn table_matches_direct_sum() {
    let e = Ewald::new_fast(THESIS, 1e-12).unwrap();
    let tab = PairTable::new(&e, DEFAULT_SPACING);
    let err = tab.max_error_vs(&e, 1500, 3);
    assert!(err < 1e-6, "table error {err:e}");
    let mut rng = Rng(7);
    let mut pos = random_pos(&mut rng, THESIS, 20, 0.0);
    pos.push([pos[0][0] + 0.5, pos[0][1] - 0.2]);
    pos.push([pos[1][0] + 17.5 * 0.5, pos[1][1] + 25.0]); // on the minimum-image boundary
    let (mt, md) = (tab.mobility(&pos), e.mobility(&pos));
    assert!(max_diff(&mt, &md) < 1e-6);
    assert_eq!(tab.self_block(), e.self_block());
    assert!(cholesky_ok(&mt, 2 * pos.len()));
    // Any image of a separation gives the same block.
    let (a, b) = (tab.pair_block(1.3, -0.7), tab.pair_block(1.3 - 35.0, -0.7 + 50.0));
    for i in 0..2 {
        for j in 0..2 {
            assert!((a[i][j] - b[i][j]).abs() < 1e-12);
        }
    }
}
