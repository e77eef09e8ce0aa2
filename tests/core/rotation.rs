//! Rotating spheres (FT level): the Jeffrey–Onishi rotational scalars against an independent
//! table, their limits, the far-field two-body part, the rotational Ewald sums and the solve.
use std::sync::OnceLock;
use stokesbed::cell::Cell;
use stokesbed::hydro::case::Case;
use stokesbed::hydro::ewald::Ewald;
use stokesbed::hydro::lubrication::Lubrication;
use stokesbed::hydro::resistance::{Hydro, HydroConfig};
use stokesbed::hydro::rotation::*;
use stokesbed::hydro::{FarField, Gas, Hydrodynamics};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn lub() -> &'static Lubrication {
    static L: OnceLock<Lubrication> = OnceLock::new();
    L.get_or_init(Lubrication::new)
}
fn rot() -> &'static RotationLubrication {
    static R: OnceLock<RotationLubrication> = OnceLock::new();
    R.get_or_init(RotationLubrication::new)
}

/// Townsend's tabulated resistance scalars at λ = 1 (Pecnut/stokesian-dynamics,
/// resistance_scalars/scalars_general_resistance.txt, 2023): s, then X11A, Y11A, Y11B, X11C,
/// Y11C, X12A, Y12A, Y12B, X12C, Y12C, Kim & Karrila's scaling. s < 2.025 from the corrected
/// near-contact forms (Townsend 2023), s ≥ 2.025 by Wilson's (2013) Lamb's-method solution: an
/// independent computation, printed to 9 digits.
fn townsend() -> Vec<(f64, [f64; 10])> {
    include_str!("data/rotation/townsend-lambda1.txt")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (v[0], std::array::from_fn(|k| v[k + 1]))
        })
        .collect()
}

const ZETA3: f64 = 1.202_056_903_159_594_3;

#[test]
fn rotational_scalars_match_townsend_table() {
    let table = townsend();
    assert_eq!(table.len(), 38);
    for (s, t) in table {
        let r = rot().exact(s);
        let got = [r.yb11, r.xc11, r.yc11, r.yb12, r.xc12, r.yc12];
        let want = [t[2], t[3], t[4], t[7], t[8], t[9]];
        for k in 0..6 {
            let d = (got[k] - want[k]).abs();
            if s >= 2.025 {
                // Lamb's method, 9 digits; at s = 2.025 its own X11A is 6.8e-6 off the exact
                // bispherical value, so 1e-5 there (measured 1.1e-6) and 1e-6 beyond (3.5e-7)
                let tol = if s < 2.05 { 1e-5 } else { 1e-6 };
                assert!(d <= tol * want[k].abs().max(1e-2), "s {s} scalar {k}: {} against {}", got[k], want[k]);
            } else if s - 2.0 <= 1e-4 {
                // the table's near-contact forms drop O(ξ) and sum their constants to m = 100,
                // whose truncation is 1e-5…1e-4 (ours at 100 terms: up to 9e-5)
                assert!(d <= 1e-4, "s {s} scalar {k}: {} against {}", got[k], want[k]);
            }
        }
    }
}

#[test]
fn series_converge_at_contact() {
    let big = RotationLubrication::with_terms(1600);
    for xi in [1e-8, 1e-6, 1e-4, 1e-2] {
        let (a, b) = (rot().exact(2.0 + xi), big.exact(2.0 + xi));
        for (x, y) in [(a.yb11, b.yb11), (a.yb12, b.yb12), (a.yc11, b.yc11), (a.yc12, b.yc12)] {
            assert!((x - y).abs() < 1e-6, "ξ {xi}: {x} against {y} (1600 terms)");
        }
    }
}

#[test]
fn near_contact_singular_terms() {
    // Y11B − g2 ln(1/ξ), −Y12B − g2 ln(1/ξ), Y11C − g2 ln(1/ξ), Y12C − g4 ln(1/ξ) tend to constants:
    // their change from ξ = 1e-8 to 1e-7 is O(ξ ln ξ), below 1e-5.
    let [b2, _] = YB_G;
    let [c2, _, c4, _] = YC_G;
    let reg = |xi: f64| {
        let r = rot().exact(2.0 + xi);
        let l = (1.0 / xi).ln();
        [r.yb11 - b2 * l, -r.yb12 - b2 * l, r.yc11 - c2 * l, r.yc12 - c4 * l]
    };
    let (a, b) = (reg(1e-8), reg(1e-7));
    for k in 0..4 {
        assert!((a[k] - b[k]).abs() < 1e-5, "{k}: {} {}", a[k], b[k]);
    }
}

#[test]
fn axial_rotation_exact_limits() {
    // contact: X11C − X12C = ζ(3) (no-slip midplane), X11C + X12C = 3ζ(3)/4 (free-slip)
    for xi in [1e-12, 1e-9, 1e-6, 1e-4] {
        let (x11, x12) = axial_rotation(xi);
        let near = xi * (1.0 / xi).ln() / 8.0;
        // O(ξ) left by the near form, plus the round-off of up to 1.4e6 summed terms
        assert!((x11 - (7.0 * ZETA3 / 8.0 - near)).abs() < xi + 1e-10, "ξ {xi}: X11C {x11}");
        assert!((x12 - (-ZETA3 / 8.0 + near)).abs() < xi + 1e-10, "ξ {xi}: X12C {x12}");
    }
    // far: X11C → 1 + O(s⁻⁶), X12C → −1/s³ (the two-sphere RPY)
    let s: f64 = 20.0;
    let (x11, x12) = axial_rotation(s - 2.0);
    assert!((x11 - 1.0).abs() < 2.0 / s.powi(6) && (x12 + 1.0 / s.powi(3)).abs() < 2.0 / s.powi(6), "{x11} {x12}");
    // the term-by-term and the Euler–Maclaurin branches meet (α = 0.05 at ξ ≈ 2.5e-3)
    let xi0 = 2.0 * (0.05f64.cosh() - 1.0);
    let (a, b) = (axial_rotation(xi0 * (1.0 - 1e-9)), axial_rotation(xi0 * (1.0 + 1e-9)));
    assert!((a.0 - b.0).abs() < 1e-11 && (a.1 - b.1).abs() < 1e-11, "{a:?} {b:?}");
}

#[test]
fn far_field_two_body_is_the_exact_pairs_far_limit() {
    // R2B − R2B∞ falls off faster than s⁻³ (the two-sphere RPY holds the orders up to s⁻³): a
    // flipped sign or a missing coupling would leave the s⁻² of Y^B∞
    let scalars = |s: f64| {
        let c = exact(lub(), rot(), s) - far_field_two_body(s);
        let r = c.rot;
        [c.xa11, c.xa12, c.ya11, c.ya12, r.yb11, r.yb12, r.xc11, r.xc12, r.yc11, r.yc12]
    };
    let (near, far) = (scalars(6.0), scalars(12.0));
    for k in 0..10 {
        assert!(far[k].abs() < near[k].abs() / 8.0, "scalar {k}: {} at s 6, {} at s 12", near[k], far[k]);
    }
    // leading orders of the inverse FT RPY: Y12B∞ ≈ 3/(2s²), Y11B∞ ≈ −9/(8s³)
    let f = far_field_two_body(100.0).rot;
    assert!((f.yb12 * 1e4 / 1.5 - 1.0).abs() < 1e-3 && (f.yb11 * 1e6 / -1.125 - 1.0).abs() < 1e-2, "{f:?}");
}

fn thesis_cell() -> Cell {
    Cell::new([17.5, 2.0, 50.0]).unwrap()
}

#[test]
fn rotational_ewald_is_independent_of_the_splitting() {
    let e: Vec<RotationEwald> = [0.6, 1.0, 2.5].map(|f| RotationEwald::with_xi_factor(thesis_cell(), 1e-12, f)).into();
    for w in e.windows(2) {
        assert!((w[0].self_rotation() - w[1].self_rotation()).abs() < 1e-12);
        for (dx, dz) in [(2.3, 0.4), (5.0, -3.0), (8.0, 20.0), (0.0, 2.05)] {
            let (a, b) = (w[0].pair_image_by_image(dx, dz), w[1].pair_image_by_image(dx, dz));
            assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-12), "({dx}, {dz}): {a:?} {b:?}");
        }
    }
}

#[test]
fn rotational_ewald_is_the_curl_of_the_translational_sum() {
    // ω = ½ ∇ × (M F) and ω = ¼ ∇ × ∇ × (M T) = −¼ ∇² M_yy T (M divergence-free), by 4th-order
    // differences (h = 1e-3) of the translational Ewald sum (checked on its own against
    // checks.json): an independent route to the rotlet and the ω–T coupling, the −3π/(2V) included.
    let rot = RotationEwald::new(thesis_cell(), 1e-12);
    let tr = Ewald::new(thesis_cell(), 1e-13).unwrap();
    let h = 1e-3;
    for (dx, dz) in [(2.3, 0.4), (5.0, -3.0), (8.0, 20.0), (0.0, 2.05)] {
        let at = |j: usize, t: f64| {
            let mut d = [dx, 0.0, dz];
            d[j] += t;
            tr.pair_block_3d(d)
        };
        let der = |j: usize, k: usize, l: usize| {
            (8.0 * (at(j, h)[k][l] - at(j, -h)[k][l]) - (at(j, 2.0 * h)[k][l] - at(j, -2.0 * h)[k][l])) / (12.0 * h)
        };
        let lap_yy: f64 = (0..3)
            .map(|j| {
                (16.0 * (at(j, h)[1][1] + at(j, -h)[1][1])
                    - (at(j, 2.0 * h)[1][1] + at(j, -2.0 * h)[1][1])
                    - 30.0 * at(j, 0.0)[1][1])
                    / (12.0 * h * h)
            })
            .sum();
        let curl = [0.5 * (der(2, 0, 0) - der(0, 2, 0)), 0.5 * (der(2, 0, 2) - der(0, 2, 2)), -0.25 * lap_yy];
        let got = rot.pair(dx, dz);
        for k in 0..2 {
            assert!((got[k] - curl[k]).abs() < 1e-10, "({dx}, {dz}) rotlet {k}: {} against {}", got[k], curl[k]);
        }
        // the second difference carries ~1e-9 of truncation and round-off
        assert!((got[2] - curl[2]).abs() < 1e-8, "({dx}, {dz}) ω–T: {} against {}", got[2], curl[2]);
    }
}

#[test]
fn rotational_overlap_form_is_continuous_at_contact() {
    let e = RotationEwald::new(thesis_cell(), 1e-12);
    let (a, b) = (e.pair(0.0, 2.0 - 1e-9), e.pair(0.0, 2.0 + 1e-9));
    assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-8), "{a:?} {b:?}");
}

fn hydro(tier: Hydrodynamics, cell: [f64; 3]) -> Hydro {
    let config = HydroConfig { tier, far_field: FarField::Direct { tolerance: 1e-12 }, ..HydroConfig::default() };
    Hydro::new(Cell::new(cell).unwrap(), config).unwrap()
}

#[test]
fn ft_mobility_is_symmetric_positive_definite() {
    let h = hydro(Hydrodynamics::FarField, [17.5, 2.0, 50.0]);
    let pos = [[2.0, 5.0], [4.1, 5.3], [9.0, 12.0], [3.0, 7.2]];
    let m = h.ft_mobility_matrix(&pos, &[[8.75, 1.0]]).unwrap();
    let n = 15;
    for i in 0..n {
        for j in 0..n {
            assert!((m[i * n + j] - m[j * n + i]).abs() < 1e-14, "({i}, {j})");
        }
    }
    let mut c = m.clone();
    assert!(stokesbed::hydro::dense::cholesky(&mut c, n));
}

#[test]
fn without_close_pairs_or_fixed_spheres_rotation_changes_nothing() {
    // torque-free spheres with no lubrication pair: U = M_UF F exactly, as at the F level
    let pos = [[2.0, 10.0], [8.0, 15.0], [14.0, 30.0]];
    let forces = [[0.0, -1.0]; 3];
    for tier in [Hydrodynamics::FarField, Hydrodynamics::Full] {
        let h = hydro(tier, [17.5, 2.0, 50.0]);
        let ft = h.solve_rotating(&pos, &[], &forces, &Gas::None).unwrap();
        let f = h.solve(&pos, &[], &forces, &Gas::None).unwrap();
        for (a, b) in ft.velocities.iter().zip(&f) {
            assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12, "{tier:?}: {a:?} {b:?}");
        }
        assert!(ft.omega.iter().all(|w| w.is_finite() && w.abs() < 0.05), "{:?}", ft.omega);
    }
    // free-draining: no coupling, no spin
    let h = hydro(Hydrodynamics::FreeDraining, [17.5, 2.0, 50.0]);
    let ft = h.solve_rotating(&pos, &[], &forces, &Gas::None).unwrap();
    assert!(ft.omega.iter().all(|w| *w == 0.0) && ft.velocities.iter().all(|u| u[1] == -1.0));
}

#[test]
fn spheres_falling_side_by_side_roll_apart() {
    // A sphere falls in its neighbour's downflow, faster on the side facing it: the right sphere
    // turns counter-clockwise (ω_y < 0 with x right, z up), the left one clockwise; equal and opposite.
    let h = hydro(Hydrodynamics::Full, [40.0, 2.0, 40.0]);
    let r = h.solve_rotating(&[[19.0, 20.0], [21.01, 20.0]], &[], &[[0.0, -1.0]; 2], &Gas::None).unwrap();
    assert!(r.omega[0] > 0.0 && r.omega[1] < 0.0, "{:?}", r.omega);
    assert!((r.omega[0] + r.omega[1]).abs() < 1e-10 * r.omega[0].abs(), "{:?}", r.omega);
}

#[test]
fn solve_case_reports_omega_with_rotation() {
    let json = r#"{"cell": [17.5, 2, 50], "particles": [[5, 3.05], [7.1, 3.2]], "fixed": [[5.25, 1]],
        "hydrodynamics": "full", "gas": {"kind": "uniform", "u": 0.2}, "rotation": true}"#;
    let out = Case::from_json(json).unwrap().solve(true, true).unwrap();
    let omega = out.omega.expect("omega with rotation");
    assert_eq!(omega.len(), 2);
    assert_eq!(out.mobility.unwrap().len(), 9);
    assert_eq!(out.resistance.unwrap().len(), 9);
    let plain = Case::from_json(&json.replace("\"rotation\": true", "\"rotation\": false")).unwrap();
    assert!(plain.solve(false, false).unwrap().omega.is_none());
}

/// The reference cases (scripts/rotation_cases.py) and their velocities from RYUON's libstokes
/// (scripts/reference/README.md): an independent Ewald sum and two-sphere resistance, the same
/// geometry. libstokes sums its Jeffrey–Onishi series to 130–150 terms (these 400 and 800), so
/// near contact the reference itself moves by up to 1.2e-4 of max |U| with its term count; with
/// no pair closer than 2.25 (cell-12-gas) the two agree to round-off.
const REFERENCES: [(&str, &str, &str, f64); 5] = [
    (
        "distributor-30",
        include_str!("data/rotation/distributor-30.case.json"),
        include_str!("data/rotation/distributor-30.reference.json"),
        1e-4,
    ),
    (
        "distributor-30-gas",
        include_str!("data/rotation/distributor-30-gas.case.json"),
        include_str!("data/rotation/distributor-30-gas.reference.json"),
        1e-4,
    ),
    (
        "distributor-30-spout",
        include_str!("data/rotation/distributor-30-spout.case.json"),
        include_str!("data/rotation/distributor-30-spout.reference.json"),
        1e-4,
    ),
    (
        "cell-12-gas",
        include_str!("data/rotation/cell-12-gas.case.json"),
        include_str!("data/rotation/cell-12-gas.reference.json"),
        1e-9,
    ),
    (
        "bed-105-gaps",
        include_str!("data/rotation/bed-105-gaps.case.json"),
        include_str!("data/rotation/bed-105-gaps.reference.json"),
        1e-4,
    ),
];

fn worst(got: &[[f64; 2]], want: &serde_json::Value) -> (f64, f64) {
    let want: Vec<[f64; 2]> = serde_json::from_value(want.clone()).unwrap();
    let scale = want.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
    let d = got.iter().zip(&want).flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()]).fold(0.0, f64::max);
    (d / scale, scale)
}

#[test]
fn rotating_spheres_match_libstokes() {
    for (name, case, reference, tol) in REFERENCES {
        let r: serde_json::Value = serde_json::from_str(reference).unwrap();
        let ft = Case::from_json(case).unwrap().solve(false, false).unwrap();
        let (du, scale) = worst(&ft.velocities, &r["ft"]["velocities"]);
        assert!(du < tol, "{name}: U off by {du:.2e} of max |U| {scale}");
        let want: Vec<f64> = serde_json::from_value(r["ft"]["omega"].clone()).unwrap();
        let got = ft.omega.unwrap();
        let dw = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(dw < tol * scale, "{name}: ω off by {dw:.2e}");
        // the F level of the same case against libstokes's: the geometry is the same
        let f = Case::from_json(&case.replace("\"rotation\": true", "\"rotation\": false")).unwrap();
        let (df, _) = worst(&f.solve(false, false).unwrap().velocities, &r["f"]["velocities"]);
        assert!(df < tol, "{name}: F-level U off by {df:.2e}");
    }
}

/// 12 spheres over the bubbling preset's distributor, gaps 0.05–1.4, moving and turning, a spout.
fn rotating_bed(stepper: stokesbed::scene::Stepper) -> stokesbed::Scene {
    let mut s = stokesbed::Scene::preset("bubbling").unwrap();
    let pos: Vec<[f64; 2]> =
        (0..12).map(|k| [0.8 + 2.9 * (k % 6) as f64 + 1.45 * (k / 6) as f64, 3.1 + 2.05 * (k / 6) as f64]).collect();
    let vel: Vec<[f64; 2]> = (0..12).map(|k| [0.1 * (k as f64).sin(), -0.3 + 0.2 * (k as f64).cos()]).collect();
    let omega: Vec<f64> = (0..12).map(|k| 0.05 * (k as f64 * 0.9).cos()).collect();
    s.mobile = stokesbed::scene::Mobile::Positions { positions: pos, velocities: Some(vel), omega: Some(omega) };
    s.gas = Gas::Spout { u: 1.2, width: 5.0 };
    s.st = 2.0;
    s.fidelity.stepper = stepper;
    s.fidelity.rotation = true;
    s
}

#[test]
fn backward_euler_at_the_ft_level_solves_its_implicit_equations() {
    // (c M + R_mm)(U', ω') = c M (U, ω) + (F, 0) + R_mm (u∞, 0)_m + R_mf (u∞, 0)_f, M = diag(1, 1, 2/5),
    // checked with the explicit FT resistance
    let scene = rotating_bed(stokesbed::scene::Stepper::BackwardEuler);
    let stokesbed::scene::Mobile::Positions { positions: pos, velocities: Some(vel), omega: Some(omega) } =
        &scene.mobile
    else {
        unreachable!()
    };
    let h = Hydro::new(Cell::new(scene.cell).unwrap(), HydroConfig::from(&scene.fidelity)).unwrap();
    let c = scene.st / scene.dt;
    let forces = vec![[0.0, -1.0]; pos.len()];
    let inertia = stokesbed::hydro::resistance::Inertia { coefficient: c, velocities: vel };
    let out = h.solve_rotating_implicit(pos, &scene.fixed, &forces, &scene.gas, inertia, omega).unwrap();
    let r = h.ft_resistance_matrix(pos, &scene.fixed).unwrap();
    let (nm, n) = (3 * pos.len(), 3 * (pos.len() + scene.fixed.len()));
    let all: Vec<[f64; 2]> = pos.iter().chain(&scene.fixed).copied().collect();
    let cell = Cell::new(scene.cell).unwrap();
    let gas: Vec<f64> = all.iter().flat_map(|p| [0.0, scene.gas.velocity(cell.wrap(*p)[0], &cell), 0.0]).collect();
    let x: Vec<f64> = (0..pos.len()).flat_map(|k| [out.velocities[k][0], out.velocities[k][1], out.omega[k]]).collect();
    let x0: Vec<f64> = (0..pos.len()).flat_map(|k| [vel[k][0], vel[k][1], omega[k]]).collect();
    for row in 0..nm {
        let m = if row % 3 == 2 { 0.4 } else { 1.0 };
        let lhs = c * m * x[row] + (0..nm).map(|k| r[row * n + k] * x[k]).sum::<f64>();
        let f = if row % 3 == 1 { -1.0 } else { 0.0 };
        let rhs = c * m * x0[row] + f + (0..n).map(|k| r[row * n + k] * gas[k]).sum::<f64>();
        assert!((lhs - rhs).abs() < 1e-9 * rhs.abs().max(1.0), "row {row}: {lhs} against {rhs}");
    }
}

#[test]
fn rotating_run_resumes_bit_for_bit_and_keeps_its_spin() {
    for stepper in [stokesbed::scene::Stepper::BackwardEuler, stokesbed::scene::Stepper::ThesisExponential] {
        let mut a = stokesbed::Simulation::new(&rotating_bed(stepper)).unwrap();
        for _ in 0..3 {
            a.step().unwrap();
        }
        assert!(a.omega().iter().any(|w| w.abs() > 1e-3), "{stepper:?}: the spheres turn: {:?}", a.omega());
        let mut b = stokesbed::Simulation::new(&a.state_scene()).unwrap();
        for _ in 0..3 {
            a.step().unwrap();
            b.step().unwrap();
        }
        assert_eq!(a.positions(), b.positions(), "{stepper:?}");
        assert_eq!(a.omega(), b.omega(), "{stepper:?}");
    }
}

#[test]
fn thesis_stepper_relaxes_the_spin_at_its_lone_sphere_rate() {
    // ω ← ω0 + e^(−10h/(3St)) (ω − ω0)
    let mut omega = vec![1.0, -2.0];
    stokesbed::integrate::thesis_rotation(&mut omega, &[0.5, 0.5], 0.3, 2.0);
    let decay = (-10.0f64 * 0.3 / 6.0).exp();
    assert!((omega[0] - (0.5 + 0.5 * decay)).abs() < 1e-15 && (omega[1] - (0.5 - 2.5 * decay)).abs() < 1e-15);
}

#[test]
fn a_lone_spinning_sphere_relaxes_at_its_exact_rate_under_the_exponential_and_rk4() {
    // Free-draining, no gas: (2/5) St dω/dt = −(4/3) ω, so ω(t) = ω(0) e^(−10t/(3St)); the
    // exponential step is exact for it, and RK4 multiplies ω by its stability polynomial
    // 1 − z + z²/2 − z³/6 + z⁴/24 at z = 10h/(3St) each step
    use stokesbed::scene::{Hydrodynamics, Stepper};
    let z: f64 = 10.0 * 0.05 / (3.0 * 2.0);
    let rk4_factor = 1.0 - z + z * z / 2.0 - z.powi(3) / 6.0 + z.powi(4) / 24.0;
    for stepper in [Stepper::Exponential, Stepper::Rk4] {
        let mut s = stokesbed::Scene::preset("sedimentation").unwrap();
        s.fixed.clear();
        s.gas = Gas::None;
        s.mobile = stokesbed::scene::Mobile::Positions {
            positions: vec![[5.0, 25.0]],
            velocities: None,
            omega: Some(vec![1.0]),
        };
        (s.st, s.dt) = (2.0, 0.05);
        s.fidelity.hydrodynamics = Hydrodynamics::FreeDraining;
        (s.fidelity.stepper, s.fidelity.rotation) = (stepper, true);
        let mut sim = stokesbed::Simulation::new(&s).unwrap();
        for _ in 0..20 {
            sim.step().unwrap();
        }
        let want = match stepper {
            Stepper::Rk4 => rk4_factor.powi(20),
            _ => (-10.0 * sim.time() / (3.0 * s.st)).exp(),
        };
        assert!((sim.omega()[0] - want).abs() < 1e-13, "{stepper:?}: ω = {} against {want}", sim.omega()[0]);
    }
}

#[test]
fn every_full_r_stepper_integrates_rotation_and_they_converge_together() {
    // The 12 turning spheres over the distributor to t = 0.4: RK4 and the exponential freeze R and
    // (U0, ω0) over a step alike, so they agree closely; backward Euler differs by O(h), halving
    // with the step
    use stokesbed::scene::Stepper;
    let run = |stepper, dt: f64| {
        let mut scene = rotating_bed(stepper);
        scene.dt = dt;
        let mut sim = stokesbed::Simulation::new(&scene).unwrap();
        sim.run_until(0.4, u64::MAX).unwrap();
        let x: Vec<f64> = sim.positions().iter().flatten().copied().collect();
        (x, sim.omega().to_vec())
    };
    let gap = |a: &(Vec<f64>, Vec<f64>), b: &(Vec<f64>, Vec<f64>)| {
        let d = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        (d(&a.0, &b.0), d(&a.1, &b.1))
    };
    let exact = run(Stepper::Exponential, 0.01);
    assert!(exact.1.iter().any(|w| w.abs() > 1e-3), "the spheres turn: {:?}", exact.1);
    let (dx, dw) = gap(&run(Stepper::Rk4, 0.01), &exact);
    assert!(dx < 1e-6 && dw < 1e-5, "RK4 against the exponential: {dx:.1e} in X, {dw:.1e} in ω");
    let coarse = gap(&run(Stepper::BackwardEuler, 0.02), &run(Stepper::Exponential, 0.02));
    let fine = gap(&run(Stepper::BackwardEuler, 0.01), &exact);
    for (what, c, f) in [("X", coarse.0, fine.0), ("ω", coarse.1, fine.1)] {
        assert!(
            f < 0.7 * c && f > 0.3 * c,
            "backward Euler's O(h) gap in {what}: {c:.2e} at h = 0.02, {f:.2e} at 0.01"
        );
    }
}

#[test]
fn folded_rotational_sums_match_the_image_by_image_ones() {
    for cell in [[17.5, 2.0, 50.0], [20.0, 3.0, 40.0]] {
        let e = RotationEwald::new(Cell::new(cell).unwrap(), 1e-10);
        for (dx, dz) in [(2.3, 0.4), (5.0, -3.0), (8.0, 20.0), (0.0, 2.05), (1.2, 0.9), (0.004, 1.5)] {
            let (a, b) = (e.pair(dx, dz), e.pair_image_by_image(dx, dz));
            assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-10), "{cell:?} ({dx}, {dz}): {a:?} {b:?}");
        }
    }
}

#[test]
fn own_images_turn_with_their_sphere() {
    // L2 = 2: the images at ±2 along y share the sphere's axis, so its rotation adds
    // 2 (4/3) [(X11C + X12C)(2) − (X11C∞ + X12C∞)(2)] = (8/3) [3ζ(3)/4 − (7/8)/(63/64)] on the ω
    // diagonal at contact (the sum is free of ξ ln ξ; evaluated at ξ_min = 1e-8, it is O(ξ) off),
    // and no U–ω coupling
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    let cfg = |own| HydroConfig { self_image_lubrication: own, xi_min: 1e-8, ..HydroConfig::default() };
    let pos = [[5.0, 10.0]];
    let with = Hydro::new(cell, cfg(true)).unwrap().ft_resistance_matrix(&pos, &[]).unwrap();
    let without = Hydro::new(cell, cfg(false)).unwrap().ft_resistance_matrix(&pos, &[]).unwrap();
    let d: Vec<f64> = with.iter().zip(&without).map(|(a, b)| a - b).collect();
    let want = 8.0 / 3.0 * (0.75 * ZETA3 - (7.0 / 8.0) / (63.0 / 64.0));
    assert!((d[8] - want).abs() < 1e-6 * want, "ω diagonal {} against {want}", d[8]);
    assert!(d[2].abs() < 1e-15 && d[5].abs() < 1e-15 && d[6].abs() < 1e-15 && d[7].abs() < 1e-15, "{d:?}");
}

#[test]
fn ft_films_with_the_fixed_spheres_are_their_lubrication_force() {
    // Mobile spheres only near fixed ones (no mobile pair within the cutoff): the films' vertical
    // force is the lubrication part L = R_full − R_far-field of the FT resistance, −L_mm (V − u∞, ω)
    // + L_mf (u∞, 0), summed over the mobile rows
    let cell = Cell::new([17.5, 2.0, 50.0]).unwrap();
    let fixed = [[1.75, 1.0], [8.75, 1.0], [15.75, 1.0]];
    let mobile = [[2.05, 3.1], [8.45, 3.2], [15.45, 3.05]];
    let (v, omega) = ([[0.1, -0.3], [-0.2, 0.1], [0.0, -0.5]], [0.2, -0.1, 0.05]);
    let gas = Gas::Uniform { u: 0.4 };
    let cfg = |tier| HydroConfig { tier, ..HydroConfig::default() };
    let full = Hydro::new(cell, cfg(Hydrodynamics::Full)).unwrap();
    let far = Hydro::new(cell, cfg(Hydrodynamics::FarField)).unwrap();
    let (rf, rs) =
        (full.ft_resistance_matrix(&mobile, &fixed).unwrap(), far.ft_resistance_matrix(&mobile, &fixed).unwrap());
    let n = 18;
    let x: Vec<f64> =
        (0..6).flat_map(|k| if k < 3 { [v[k][0], v[k][1] - 0.4, omega[k]] } else { [0.0, -0.4, 0.0] }).collect(); // (V − u∞, ω) of the mobile spheres, (0 − u∞, 0) of the fixed ones
    let want: f64 =
        (0..3).map(|i| -(0..n).map(|k| (rf[(3 * i + 1) * n + k] - rs[(3 * i + 1) * n + k]) * x[k]).sum::<f64>()).sum();
    let got = full.ft_fixed_film_force(&mobile, &fixed, &v, &omega, &gas).unwrap();
    assert!((got - want).abs() < 1e-9 * want.abs(), "{got} against {want}");
}
