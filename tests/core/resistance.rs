//! The resistance problem R = M∞⁻¹ + Σ(R2B − R2B∞) and the mixed mobile/fixed terminal
//! velocities (thesis eqs 26–52, docs/MODEL.md §Near field, §Fixed particles).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;
use std::sync::OnceLock;
use stokesbed::cell::Cell;
use stokesbed::hydro::case::Case;
use stokesbed::hydro::dense;
use stokesbed::hydro::lubrication::Lubrication;
use stokesbed::hydro::resistance::{Hydro, HydroConfig};
use stokesbed::hydro::{FarField, Gas, Hydrodynamics};
use stokesbed::scene::{self, Fidelity};
use stokesbed::Error;

const THESIS: [f64; 3] = [17.5, 2.0, 50.0];
const DISTRIBUTOR: [[f64; 2]; 5] = [[1.75, 1.0], [5.25, 1.0], [8.75, 1.0], [12.25, 1.0], [15.75, 1.0]];

fn config(tier: Hydrodynamics, far_field: FarField) -> HydroConfig {
    HydroConfig { tier, far_field, ..HydroConfig::default() }
}

/// Thesis cell, full tier, pair table (the product default).
fn thesis() -> &'static Hydro {
    static H: OnceLock<Hydro> = OnceLock::new();
    H.get_or_init(|| Hydro::new(Cell::new(THESIS).unwrap(), HydroConfig::default()).unwrap())
}

/// Thesis cell, full tier, direct Ewald sum at 1e-12.
fn thesis_direct() -> &'static Hydro {
    static H: OnceLock<Hydro> = OnceLock::new();
    H.get_or_init(|| {
        let c = config(Hydrodynamics::Full, FarField::Direct { tolerance: 1e-12 });
        Hydro::new(Cell::new(THESIS).unwrap(), c).unwrap()
    })
}

/// `n` random centres at mutual distance ≥ `min_dist`, z ≥ 3 (clear of the distributor).
fn random_pos(rng: &mut Rng, n: usize, min_dist: f64) -> Vec<[f64; 2]> {
    let cell = Cell::new(THESIS).unwrap();
    let mut pos: Vec<[f64; 2]> = Vec::new();
    while pos.len() < n {
        let p = [rng.next() * THESIS[0], 3.0 + rng.next() * (THESIS[2] - 3.0)];
        if pos.iter().chain(&DISTRIBUTOR).all(|q| {
            let d = cell.separation(p, *q);
            d[0].hypot(d[1]) >= min_dist
        }) {
            pos.push(p);
        }
    }
    pos
}

fn gravity(n: usize) -> Vec<[f64; 2]> {
    vec![[0.0, -1.0]; n]
}

fn max_rel(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let scale = b.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    a.iter().flatten().zip(b.iter().flatten()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

/// checks.json "jeffrey_onishi_lambda1": s, X11A, X12A, Y11A, Y12A.
const JO: [(f64, [f64; 4]); 4] = [
    (2.0001, [2503.0677245702914, -2502.4225773329413, 2.5333910615733704, -1.808721317707808]),
    (2.01, [27.03400786619243, -26.388285787723, 1.7669600257512381, -1.0414382777331033]),
    (2.1, [4.032098875535825, -3.381198731020941, 1.3930062706813138, -0.6598752547160845]),
    (4.0, [1.1694701422825209, -0.4272118572134349, 1.0433030159334888, -0.20447685805511295]),
];

#[test]
fn two_spheres_in_a_growing_cell_reproduce_jeffrey_onishi() {
    // Pair along x in a cubic cell of side L: R = M∞⁻¹ + R2B − R2B∞ → R2B as L → ∞; the
    // periodic part of M∞ is O(1/L) (Hasimoto: self −2.837/L), so |R − R2B| = O(1/L): measured
    // 2.5/L at worst (s = 4, Y12), halving with each doubling of L.
    let mut last = [f64::INFINITY; 4];
    for l in [25.0, 50.0, 100.0] {
        let c = HydroConfig { cutoff: 4.5, ..config(Hydrodynamics::Full, FarField::Direct { tolerance: 1e-12 }) };
        let h = Hydro::new(Cell::new([l, l, l]).unwrap(), c).unwrap();
        let mut worst = [0.0f64; 4];
        for (k, (s, jo)) in JO.iter().enumerate() {
            let (x0, z) = (0.5 * l - 0.5 * s, 0.5 * l);
            let r = h.resistance_matrix(&[[x0, z], [x0 + s, z]], &[]).unwrap();
            // 4 × 4, order x1, z1, x2, z2: X along the line of centres, Y across it.
            let got = [r[0], r[2], r[5], r[7]];
            for i in 0..4 {
                let err = (got[i] - jo[i]).abs();
                assert!(err < 3.0 / l, "L {l} s {s} scalar {i}: {} vs {}", got[i], jo[i]);
                worst[k] = worst[k].max(err);
            }
        }
        for k in 0..4 {
            assert!(worst[k] < 0.6 * last[k], "L {l}: error {} did not fall from {}", worst[k], last[k]);
        }
        last = worst;
    }
}

fn assert_spd(r: &[f64], n: usize) {
    let scale = r.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for i in 0..n {
        for j in 0..i {
            assert!((r[i * n + j] - r[j * n + i]).abs() <= 1e-12 * scale, "R not symmetric at ({i}, {j})");
        }
    }
    let mut c = r.to_vec();
    assert!(dense::cholesky(&mut c, n), "R not positive definite");
}

#[test]
fn resistance_is_symmetric_positive_definite() {
    let h = thesis();
    let mut rng = Rng(11);
    // Random; a vertical chain at gap 1e-3 plus a near-contact pair across the x boundary; an
    // overlapping pair (r = 1.5) and a sphere resting on the distributor.
    let random = random_pos(&mut rng, 40, 2.05);
    let chain: Vec<[f64; 2]> =
        (0..8).map(|k| [8.0, 10.0 + 2.001 * k as f64]).chain([[0.2, 40.0], [17.5 - 1.801, 40.0]]).collect();
    let overlap = vec![[4.0, 20.0], [5.5, 20.0], [8.75, 3.0005], [12.0, 30.0]];
    for (name, mobile) in [("random", random), ("near-contact", chain), ("overlapping", overlap)] {
        let r = h.resistance_matrix(&mobile, &DISTRIBUTOR).unwrap();
        let n = 2 * (mobile.len() + DISTRIBUTOR.len());
        assert_eq!(r.len(), n * n, "{name}");
        assert_spd(&r, n);
        let u = h.solve(&mobile, &DISTRIBUTOR, &gravity(mobile.len()), &Gas::None).unwrap();
        assert!(u.iter().flatten().all(|v| v.is_finite()), "{name}");
    }
}

#[test]
fn fast_path_equals_explicit_block_solve() {
    let mut rng = Rng(5);
    let mobile = random_pos(&mut rng, 30, 2.02);
    let gases = [Gas::None, Gas::Uniform { u: 0.7 }, Gas::Spout { u: 1.5, width: 6.0 }];
    for (hydro, tol) in [(thesis(), 1e-10), (thesis_direct(), 1e-10)] {
        for fixed in [&DISTRIBUTOR[..], &[]] {
            for gas in &gases {
                let fast = hydro.solve(&mobile, fixed, &gravity(30), gas).unwrap();
                let slow = hydro.solve_explicit(&mobile, fixed, &gravity(30), gas).unwrap();
                let e = max_rel(&fast, &slow);
                assert!(e < tol, "fixed {} gas {gas:?}: fast vs explicit {e:e}", fixed.len());
            }
        }
    }
    // Far-field tier: the O(n²) Schur-complement path against the explicit M∞⁻¹.
    let ff = Hydro::new(Cell::new(THESIS).unwrap(), config(Hydrodynamics::FarField, FarField::default())).unwrap();
    for gas in &gases {
        let fast = ff.solve(&mobile, &DISTRIBUTOR, &gravity(30), gas).unwrap();
        let slow = ff.solve_explicit(&mobile, &DISTRIBUTOR, &gravity(30), gas).unwrap();
        assert!(max_rel(&fast, &slow) < 1e-10, "far-field {gas:?}: {:e}", max_rel(&fast, &slow));
    }
}

#[test]
fn free_draining_is_gas_plus_force_exactly() {
    let h = Hydro::new(Cell::new(THESIS).unwrap(), config(Hydrodynamics::FreeDraining, FarField::default())).unwrap();
    let mobile = [[8.0, 10.0], [9.0, 10.5], [1.0, 49.0]];
    let forces = [[0.25, -1.0], [-3.0, 2.0], [0.0, -1.0]];
    let gas = Gas::Spout { u: 2.5, width: 4.0 };
    let u = h.solve(&mobile, &DISTRIBUTOR, &forces, &gas).unwrap();
    let expect = [[0.25, 1.5], [-3.0, 4.5], [0.0, -1.0]];
    assert_eq!(u, expect);
    let r = h.resistance_matrix(&mobile, &DISTRIBUTOR).unwrap();
    assert!(r.iter().enumerate().all(|(k, &v)| v == if k % 17 == 0 { 1.0 } else { 0.0 }));
}

#[test]
fn spout_gas_acts_only_inside_its_band() {
    // |x − L1/2| < width/2 = 2: x = 6.75 and 10.75 are the band's edges.
    let (band, outside) = ([8.75, 20.0], [15.0, 20.0]);
    let gas = Gas::Spout { u: 2.0, width: 4.0 };
    let h = thesis();
    for x in [7.0, 10.5] {
        let u = h.solve(&[[x, 20.0]], &[], &gravity(1), &gas).unwrap()[0];
        let u0 = h.solve(&[[x, 20.0]], &[], &gravity(1), &Gas::None).unwrap()[0];
        assert!((u[1] - u0[1] - 2.0).abs() < 1e-12 && (u[0] - u0[0]).abs() < 1e-12, "x {x}");
    }
    for x in [6.5, 11.0, 15.0] {
        let u = h.solve(&[[x, 20.0]], &[], &gravity(1), &gas).unwrap();
        let u0 = h.solve(&[[x, 20.0]], &[], &gravity(1), &Gas::None).unwrap();
        assert_eq!(u, u0, "x {x}");
    }
    // Two mobile spheres, one in the band: only that one is lifted by u (no fixed spheres, so
    // u∞ enters as u∞_m only).
    let both = [band, outside];
    let u = h.solve(&both, &[], &gravity(2), &gas).unwrap();
    let u0 = h.solve(&both, &[], &gravity(2), &Gas::None).unwrap();
    assert!((u[0][1] - u0[0][1] - 2.0).abs() < 1e-12 && (u[1][1] - u0[1][1]).abs() < 1e-12);
}

#[test]
fn fixed_spheres_hold_back_the_mobile_ones() {
    let h = thesis();
    let alone = h.solve(&[[8.75, 3.2]], &[], &gravity(1), &Gas::None).unwrap()[0];
    let above = h.solve(&[[8.75, 3.2]], &DISTRIBUTOR, &gravity(1), &Gas::None).unwrap()[0];
    assert!(above[1] < 0.0 && above[1].abs() < 0.5 * alone[1].abs(), "above {above:?} alone {alone:?}");
    assert!(above[0].abs() < 1e-12, "symmetric: no sideways drift, {above:?}");
    // Far from the distributor the effect fades.
    let high = h.solve(&[[8.75, 25.0]], &DISTRIBUTOR, &gravity(1), &Gas::None).unwrap()[0];
    let high0 = h.solve(&[[8.75, 25.0]], &[], &gravity(1), &Gas::None).unwrap()[0];
    assert!((high[1] - high0[1]).abs() < 1e-3 * high0[1].abs(), "{high:?} vs {high0:?}");
    // Uniform gas with no fixed spheres only shifts U0 by u (Galilean invariance); with a
    // distributor the gas is slowed through it (R_mf u∞_f) and lifts a low sphere by less.
    let gas = Gas::Uniform { u: 1.0 };
    let g = h.solve(&[[8.75, 25.0]], &[], &gravity(1), &gas).unwrap()[0];
    assert!((g[1] - high0[1] - 1.0).abs() < 1e-12);
    let low_gas = h.solve(&[[8.75, 3.2]], &DISTRIBUTOR, &gravity(1), &gas).unwrap()[0];
    assert!(low_gas[1] - above[1] > 0.0 && low_gas[1] - above[1] < 1.0, "{low_gas:?}");
}

#[test]
fn table_matches_direct_within_its_accuracy() {
    let mut rng = Rng(3);
    let mobile = random_pos(&mut rng, 25, 2.01);
    let (mt, md) = (
        thesis().mobility_matrix(&mobile, &DISTRIBUTOR).unwrap(),
        thesis_direct().mobility_matrix(&mobile, &DISTRIBUTOR).unwrap(),
    );
    let e = mt.iter().zip(&md).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(e < 1e-6, "table vs direct M∞: {e:e} (stated ~3e-7)");
    let ut = thesis().solve(&mobile, &DISTRIBUTOR, &gravity(25), &Gas::None).unwrap();
    let ud = thesis_direct().solve(&mobile, &DISTRIBUTOR, &gravity(25), &Gas::None).unwrap();
    assert!(max_rel(&ut, &ud) < 1e-6, "table vs direct U0: {:e}", max_rel(&ut, &ud));
}

#[test]
fn own_image_lubrication_adds_the_model_diagonal() {
    let c = HydroConfig { self_image_lubrication: true, ..HydroConfig::default() };
    let h = Hydro::new(Cell::new(THESIS).unwrap(), c).unwrap();
    let b = h.own_image_block();
    let expect = Lubrication::new().own_image_diagonal(2.0, 4.0);
    assert!((expect - 0.058018).abs() < 1e-6);
    assert!((b[0][0] - expect).abs() < 1e-12 && (b[1][1] - expect).abs() < 1e-12 && b[0][1] == 0.0, "{b:?}");
    let r_on = h.resistance_matrix(&[[5.0, 5.0]], &[]).unwrap();
    let r_off = thesis().resistance_matrix(&[[5.0, 5.0]], &[]).unwrap();
    assert!((r_on[0] - r_off[0] - expect).abs() < 1e-12);
    let u_on = h.solve(&[[5.0, 5.0]], &[], &gravity(1), &Gas::None).unwrap()[0];
    assert!((u_on[1] * r_on[3] + 1.0).abs() < 1e-12, "lone sphere: U = −1/R_zz");
}

#[test]
fn broken_matrices_name_the_closest_pair() {
    let h = thesis();
    let mobile = [[2.0, 10.0], [9.0, 30.0], [9.0, 32.5]];
    let mut r = h.resistance_matrix(&mobile, &DISTRIBUTOR).unwrap();
    r[2 * 16 + 2] = -1.0; // R[x2, x2] < 0: not positive definite
    match h.solve_with_resistance(&r, &mobile, &DISTRIBUTOR, &gravity(3), &Gas::None) {
        Err(Error::NotPositiveDefinite { closest, distance }) => {
            assert_eq!(closest, (1, 2));
            assert!((distance - 2.5).abs() < 1e-12);
        }
        other => panic!("expected NotPositiveDefinite, got {other:?}"),
    }
    // Coincident spheres make M∞ singular: mobile 0 on top of fixed 2 (index 3 + 2 = 5).
    let on_top = [[8.75, 1.0], [3.0, 20.0], [9.0, 40.0]];
    for hydro in [thesis(), thesis_direct()] {
        match hydro.solve(&on_top, &DISTRIBUTOR, &gravity(3), &Gas::None) {
            Err(Error::NotPositiveDefinite { closest, distance }) => {
                assert_eq!(closest, (0, 5));
                assert!(distance < 1e-12);
            }
            other => panic!("expected NotPositiveDefinite, got {other:?}"),
        }
    }
}

#[test]
fn invalid_inputs_are_errors() {
    let h = thesis();
    let bad = |e: stokesbed::Result<Vec<[f64; 2]>>, field: &str| match e {
        Err(Error::Invalid { field: f, .. }) => assert_eq!(f, field),
        other => panic!("expected Invalid({field}), got {other:?}"),
    };
    bad(h.solve(&[[1.0, f64::NAN]], &[], &gravity(1), &Gas::None), "particles[0]");
    bad(h.solve(&[[1.0, 1.0]], &[[f64::INFINITY, 1.0]], &gravity(1), &Gas::None), "fixed[0]");
    bad(h.solve(&[[1.0, 1.0]], &[], &[[0.0, f64::NAN]], &Gas::None), "forces[0]");
    bad(h.solve(&[[1.0, 1.0]], &[], &[], &Gas::None), "forces");
    bad(h.solve(&[[1.0, 1.0]], &[], &gravity(1), &Gas::Uniform { u: f64::NAN }), "gas.u");
    assert!(h.solve(&[], &DISTRIBUTOR, &[], &Gas::None).unwrap().is_empty());
    let cell = Cell::new(THESIS).unwrap();
    let c = |f: fn(&mut HydroConfig)| {
        let mut c = HydroConfig::default();
        f(&mut c);
        match Hydro::new(cell, c) {
            Err(Error::Invalid { field, .. }) => field,
            other => panic!("expected Invalid, got {other:?}"),
        }
    };
    assert_eq!(c(|c| c.cutoff = f64::NAN), "cutoff");
    assert_eq!(c(|c| c.xi_min = 0.0), "xi_min");
    assert_eq!(c(|c| c.far_field = FarField::Table { spacing: 1e-4 }), "spacing");
    assert_eq!(c(|c| c.far_field = FarField::Direct { tolerance: 0.0 }), "tolerance");
}

/// `stokesbed solve` input: the field named by a parse/validation error.
fn case_error(json: &str) -> String {
    match Case::from_json(json) {
        Err(Error::Invalid { field, .. }) => field,
        other => panic!("expected an error for {json}, got {other:?}"),
    }
}

#[test]
fn solve_case_errors_name_the_field() {
    let ok = r#"{"cell": [17.5, 2, 50], "particles": [[8, 25]], "hydrodynamics": "free-draining"}"#;
    let case = Case::from_json(ok).unwrap();
    assert_eq!(case.solve(true, true).unwrap().velocities, vec![[0.0, -1.0]]);
    let with = |extra: &str| ok.replacen('}', &format!(", {extra}}}"), 1);
    assert_eq!(case_error(&with(r#""colour": 1"#)), "colour");
    assert_eq!(case_error(r#"{"cell": "big", "particles": [], "hydrodynamics": "full"}"#), "cell");
    assert_eq!(case_error(r#"{"cell": [17.5, 2], "particles": [], "hydrodynamics": "full"}"#), "cell");
    assert_eq!(case_error(r#"{"cell": [17.5, 2, 0], "particles": [], "hydrodynamics": "full"}"#), "cell[2]");
    assert_eq!(
        case_error(r#"{"cell": [17.5, 2, 50], "particles": [[1, 2], [3, "x"]], "hydrodynamics": "full"}"#),
        "particles[1][1]"
    );
    assert_eq!(
        case_error(r#"{"cell": [17.5, 2, 50], "particles": [[1, 2], [30, 2]], "hydrodynamics": "full"}"#),
        "particles[1]"
    );
    assert_eq!(case_error(r#"{"cell": [17.5, 2, 50], "particles": [], "hydrodynamics": "exact"}"#), "hydrodynamics");
    assert_eq!(case_error(r#"{"cell": [17.5, 2, 50], "hydrodynamics": "full"}"#), "case");
    assert_eq!(case_error(&with(r#""fixed": [[1, -1]]"#)), "fixed[0]");
    assert_eq!(case_error(&with(r#""gas": {"kind": "uniform", "u": 1e999}"#)), "gas.u");
    assert_eq!(case_error(&with(r#""gas": {"kind": "spout", "u": 1}"#)), "gas");
    assert_eq!(case_error(&with(r#""gas": {"kind": "wind"}"#)), "gas.kind");
    assert_eq!(case_error(&with(r#""self_image_lubrication": "yes""#)), "self_image_lubrication");
    assert_eq!(case_error(&with(r#""cutoff": 1.0"#)), "cutoff");
    assert_eq!(case_error(&with(r#""tolerance": 1e-8"#)), "tolerance");
    assert_eq!(case_error(&with(r#""table": false, "spacing": 0.1"#)), "spacing");
}

#[test]
fn solve_case_outputs_matrices_mobile_first() {
    let json = r#"{"cell": [17.5, 2, 50], "particles": [[3, 20], [5.5, 20]], "fixed": [[8.75, 1]],
        "hydrodynamics": "full", "gas": {"kind": "uniform", "u": 0.5}}"#;
    let s = Case::from_json(json).unwrap().solve(true, true).unwrap();
    assert_eq!(s.velocities.len(), 2);
    let (m, r) = (s.mobility.unwrap(), s.resistance.unwrap());
    assert_eq!((m.len(), m[0].len(), r.len(), r[5].len()), (6, 6, 6, 6));
    // Mobile pair at distance 2.5 along x: lubrication couples x1 and x2 strongly.
    assert!(r[0][2] < -0.5 && r[0][0] > 1.0, "{:?}", r[0]);
    let text = serde_json::to_string(&Case::from_json(json).unwrap().solve(false, false).unwrap()).unwrap();
    assert!(text.starts_with(r#"{"velocities":[["#) && !text.contains("mobility"));
}

/// The hydrodynamics has its own configuration; a scene's fidelity converts into it, its
/// defaults are the scene's, and the scene schema re-exports the same types.
#[test]
fn hydro_config_is_the_scenes_fidelity() {
    assert_eq!(HydroConfig::default(), HydroConfig::from(&Fidelity::default()));
    let f = Fidelity {
        hydrodynamics: Hydrodynamics::FarField,
        far_field: FarField::Direct { tolerance: 1e-9 },
        lubrication_cutoff: 6.0,
        xi_min: 1e-3,
        self_image_lubrication: true,
        ..Fidelity::default()
    };
    let c = HydroConfig::from(&f);
    assert_eq!((c.tier, c.far_field, c.cutoff, c.xi_min), (f.hydrodynamics, f.far_field, 6.0, 1e-3));
    assert!(c.self_image_lubrication);
    let g: scene::Gas = Gas::Spout { u: 1.0, width: 3.5 };
    assert_eq!(g, scene::Gas::Spout { u: 1.0, width: 3.5 });
    assert_eq!(scene::FarField::default(), FarField::default());
}
