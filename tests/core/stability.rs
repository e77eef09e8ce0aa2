//! Stability at the extremes (docs/MODEL.md §Time integration): every run ends with no NaN,
//! bounded speeds and no overlap left after a step, or with a clean RK4 refusal (the reason, state kept).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use stokesbed::scene::{
    CohesionSpec, Cohesive, FarField, Fidelity, Gas, Hydrodynamics, Mobile, Scene, Stepper, ST_RANGE,
};
use stokesbed::{Error, Simulation};

const STEPPERS: [Stepper; 4] = [Stepper::ThesisExponential, Stepper::BackwardEuler, Stepper::Exponential, Stepper::Rk4];
const ST_GRID: [f64; 7] = [0.01, 0.1, 0.5, 1.0, 10.0, 100.0, 1000.0];
const DT_GRID: [f64; 3] = [0.01, 0.1, 0.5];
/// Centre distance every pair (mobile–mobile and mobile–fixed) keeps after a step.
const MIN_DISTANCE: f64 = 2.0 - 1e-12;

/// `STOKESBED_LONG=1` runs the longer sweep (more spheres, more steps); unset on wasm32.
fn long() -> bool {
    std::env::var("STOKESBED_LONG").is_ok_and(|v| v == "1")
}

fn scene(cell: [f64; 3], mobile: Mobile, fixed: Vec<[f64; 2]>, gas: Gas, stepper: Stepper) -> Scene {
    Scene {
        name: "stability".into(),
        description: String::new(),
        cell,
        st: 10.0,
        dt: 0.1,
        mobile,
        fixed,
        gas,
        cohesion: None,
        fidelity: Fidelity { stepper, ..Fidelity::default() },
        seed: 7,
        time: 0.0,
    }
}

/// A bubbling-like bed: `count` random spheres above a distributor of four fixed ones 3 apart (no
/// sphere fits between them; at exactly 4 apart a sphere jams in the slot, see the jammed packings)
/// in a 12 × 2 × 12 cell.
fn bed(count: usize, u: f64, stepper: Stepper) -> Scene {
    let fixed = vec![[1.5, 1.0], [4.5, 1.0], [7.5, 1.0], [10.5, 1.0]];
    let mobile = Mobile::Random { count, z_range: Some([3.0, 12.0]) };
    scene([12.0, 2.0, 12.0], mobile, fixed, Gas::Uniform { u }, stepper)
}

/// How a run ended.
#[derive(Debug, PartialEq)]
enum Outcome {
    Completed,
    /// RK4 refused a step (docs/MODEL.md §Time integration: h λ_max(R)/St > 2.785) and kept the state.
    Refused,
}

/// Checks the invariants after every step; `speed_bound` is the largest physical speed allowed.
fn check_state(sim: &Simulation, speed_bound: f64, min_distance: f64, label: &str) {
    let cell = *sim.cell();
    let pos = sim.positions();
    for (i, (p, v)) in pos.iter().zip(sim.velocities()).enumerate() {
        assert!(p.iter().chain(v).all(|x| x.is_finite()), "{label}: sphere {i} not finite: {p:?} {v:?}");
        assert!(cell.contains(*p), "{label}: sphere {i} left the cell: {p:?}");
        let speed = v[0].hypot(v[1]);
        assert!(speed <= speed_bound, "{label}: sphere {i} speed {speed} > {speed_bound}");
    }
    let ke = sim.sample().kinetic_energy;
    assert!(ke.is_finite() && ke <= 0.5 * speed_bound * speed_bound, "{label}: kinetic energy {ke}");
    for a in 0..pos.len() {
        for q in pos[a + 1..].iter().chain(sim.fixed()) {
            let d = cell.separation(pos[a], *q);
            let r = d[0].hypot(d[1]);
            assert!(r >= min_distance, "{label}: sphere {a} at distance {r} from {q:?}");
        }
    }
}

/// Runs `steps` steps checking every one; an RK4 refusal must carry the reason and keep the state.
fn run(sim: &mut Simulation, steps: usize, speed_bound: f64, label: &str) -> Outcome {
    run_with(sim, steps, speed_bound, MIN_DISTANCE, label)
}

fn run_with(sim: &mut Simulation, steps: usize, speed_bound: f64, min_distance: f64, label: &str) -> Outcome {
    for k in 0..steps {
        let before = (sim.positions().to_vec(), sim.velocities().to_vec(), sim.steps());
        match sim.step() {
            Ok(()) => check_state(sim, speed_bound, min_distance, &format!("{label} step {k}")),
            Err(Error::BlowUp { message, .. })
                if sim.scene().fidelity.stepper == Stepper::Rk4 && message.contains("RK4 is unstable") =>
            {
                let ratio: f64 = message
                    .split("= ")
                    .nth(1)
                    .and_then(|s| s.split_whitespace().next())
                    .and_then(|s| s.parse().ok())
                    .unwrap_or_else(|| panic!("{label}: no ratio in {message:?}"));
                assert!(ratio > 2.785, "{label}: refused at h·λ_max/St = {ratio}");
                assert!(message.contains("backward-euler"), "{label}: the refusal names no remedy: {message}");
                let after = (sim.positions().to_vec(), sim.velocities().to_vec(), sim.steps());
                assert_eq!(before, after, "{label}: a refused step changed the state");
                return Outcome::Refused;
            }
            Err(e) => panic!("{label} step {k}: {e}"),
        }
    }
    Outcome::Completed
}

#[test]
fn st_dt_stepper_grid_is_stable_or_refused() {
    let (count, steps) = if long() { (14, 200) } else { (14, 6) };
    let mut refused = Vec::new();
    for stepper in STEPPERS {
        let base = Simulation::new(&bed(count, 0.3, stepper)).unwrap();
        for st in ST_GRID {
            for dt in DT_GRID {
                let label = format!("{stepper:?} St {st} dt {dt}");
                let mut sim = base.clone();
                sim.set_st(st).unwrap();
                sim.set("dt", &dt.to_string()).unwrap();
                let outcome = run(&mut sim, steps, 20.0, &label);
                if outcome == Outcome::Refused {
                    refused.push(format!("St {st} dt {dt}"));
                }
                if stepper != Stepper::Rk4 {
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                } else if dt / st >= 5.0 {
                    // λ_max(R) of a dense bed exceeds 0.56: h λ_max/St > 2.785, refused by nature.
                    assert_eq!(outcome, Outcome::Refused, "{label}");
                } else if dt / st * 6.0 * 0.5 / sim.scene().fidelity.xi_min * 1.02 < 2.785 {
                    // Even six contacts at the gap clamp, λ ≈ 6/(2 ξ_min), are within the limit.
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                }
            }
        }
    }
    println!("RK4 refused (h λ_max/St > 2.785): {}", refused.join(", "));
}

#[test]
fn strong_gas_up_to_three_terminal_velocities() {
    let steps = if long() { 200 } else { 10 };
    for stepper in STEPPERS {
        let base = Simulation::new(&bed(14, 0.0, stepper)).unwrap();
        for u in [0.5, 1.0, 2.0, 3.0] {
            for st in [1.0, 10.0, 100.0] {
                let mut sim = base.clone();
                sim.set("gas.u", &u.to_string()).unwrap();
                sim.set_st(st).unwrap();
                let label = format!("{stepper:?} u* {u} St {st}");
                let outcome = run(&mut sim, steps, 20.0 * (1.0 + u), &label);
                if stepper != Stepper::Rk4 {
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                }
            }
        }
    }
}

#[test]
fn strong_and_long_ranged_cohesion() {
    let steps = if long() { 200 } else { 8 };
    // The lowest exponents the scene accepts (0.1, 0.05; refused: range > 100 radii), the thesis's
    // long-ranged (1, 0.5) and its default (4, 2); (0.5, 0.25), ~6 s of pair search, in the long sweep.
    let bases: Vec<Simulation> = STEPPERS.iter().map(|&st| Simulation::new(&bed(14, 0.3, st)).unwrap()).collect();
    let mut exponents = vec![(0.1, 0.05), (1.0, 0.5), (4.0, 2.0)];
    if long() {
        exponents.push((0.5, 0.25));
    }
    for (m, n) in exponents {
        for f_max in [5.0, 100.0] {
            for base in &bases {
                let stepper = base.scene().fidelity.stepper;
                let spec = CohesionSpec { m, n, s_f0: 0.05, f_max, cohesive: Cohesive::All, y_images: true };
                let label = format!("{stepper:?} cohesion ({m}, {n}) F_max {f_max}");
                let mut sim = base.clone();
                match sim.set("cohesion", &serde_json::to_string(&spec).unwrap()) {
                    // Below (1, 0.5) the force reaches beyond 100 radii: refused with the reason.
                    Err(Error::Invalid { message, .. }) if m < 1.0 => {
                        assert!(message.contains("interaction range"), "{label}: {message}");
                        continue;
                    }
                    other => other.unwrap(),
                }
                let outcome = run(&mut sim, steps, 20.0 * (1.0 + f_max), &label);
                if stepper != Stepper::Rk4 {
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                }
            }
        }
    }
}

/// Centres of a hexagonal packing at centre distance `spacing` filling a `cols` × `rows` cell.
fn hexagonal(cols: usize, rows: usize, spacing: f64) -> ([f64; 3], Vec<[f64; 2]>) {
    let dz = spacing * 3f64.sqrt() / 2.0;
    let cell = [cols as f64 * spacing, 2.0, rows as f64 * dz];
    let pos = (0..rows)
        .flat_map(|r| {
            (0..cols).map(move |c| [(c as f64 + 0.5 * (r % 2) as f64 + 0.25) * spacing, (r as f64 + 0.5) * dz])
        })
        .collect();
    (cell, pos)
}

#[test]
fn dense_packings_touching_everywhere() {
    // Hexagonal packings at contact (area fraction 0.907) and a hair apart, and a 2 × 2 square
    // packing at contact in the smallest cell allowed (4 × 2 × 4), each pair touching across the
    // periodic boundaries.
    let steps = if long() { 100 } else { 5 };
    let square = ([4.0, 2.0, 4.0], vec![[1.0, 1.0], [3.0, 1.0], [1.0, 3.0], [3.0, 3.0]]);
    // Packings at contact are jammed: no relative motion fits, so pairwise pushes alone cannot
    // clear every overlap; collisions.rs then cuts the step back, and no overlap may remain.
    let cases = [hexagonal(6, 6, 2.001), square, hexagonal(6, 6, 2.0)];
    for (cell, positions) in cases {
        for stepper in STEPPERS {
            for (st, gas) in [(0.1, Gas::None), (10.0, Gas::Uniform { u: 1.0 }), (1000.0, Gas::Uniform { u: 3.0 })] {
                let mobile = Mobile::Positions { positions: positions.clone(), velocities: None, omega: None };
                let mut s = scene(cell, mobile, vec![], gas, stepper);
                s.st = st;
                let label = format!("{stepper:?} packing in {cell:?} St {st}");
                let mut sim = Simulation::new(&s).unwrap();
                let outcome = run_with(&mut sim, steps, 60.0, MIN_DISTANCE, &label);
                if stepper != Stepper::Rk4 {
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                }
            }
        }
    }
}

#[test]
fn overlapping_and_touching_starts_are_separated() {
    // Pairs at centre distance 0.5, 1.0, 1.9 and 2.0 (touching), one sphere overlapping a fixed
    // one, with velocities that drive them together; the first step must leave no overlap.
    let positions =
        vec![[2.0, 4.0], [2.5, 4.0], [6.0, 4.0], [7.0, 4.0], [2.0, 8.0], [3.9, 8.0], [7.0, 8.0], [9.0, 8.0]];
    let mut positions = positions;
    positions.push([6.5, 1.8]);
    let velocities: Vec<[f64; 2]> = (0..positions.len()).map(|i| [if i % 2 == 0 { 2.0 } else { -2.0 }, -1.0]).collect();
    let fixed = vec![[6.0, 1.0]];
    for stepper in STEPPERS {
        for st in [0.01, 1.0, 1000.0] {
            for hydrodynamics in [Hydrodynamics::FreeDraining, Hydrodynamics::FarField, Hydrodynamics::Full] {
                let mobile = Mobile::Positions {
                    positions: positions.clone(),
                    velocities: Some(velocities.clone()),
                    omega: None,
                };
                let mut s = scene([12.0, 2.0, 12.0], mobile, fixed.clone(), Gas::None, stepper);
                s.st = st;
                s.fidelity.hydrodynamics = hydrodynamics;
                let label = format!("{stepper:?} {hydrodynamics:?} overlapping start St {st}");
                let mut sim = Simulation::new(&s).unwrap();
                let outcome = run(&mut sim, 3, 20.0, &label);
                if stepper != Stepper::Rk4 {
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                }
            }
        }
    }
}

#[test]
fn one_sphere_in_the_smallest_cell_at_every_extreme() {
    for stepper in STEPPERS {
        let mobile =
            Mobile::Positions { positions: vec![[2.0, 2.0]], velocities: Some(vec![[3.0, -3.0]]), omega: None };
        let base = Simulation::new(&scene([4.0, 2.0, 4.0], mobile, vec![], Gas::Uniform { u: 3.0 }, stepper)).unwrap();
        for st in [ST_RANGE[0], 0.01, 1.0, 1000.0, ST_RANGE[1]] {
            for dt in [1e-4, 0.1, 1.0] {
                let label = format!("{stepper:?} N = 1 St {st} dt {dt}");
                let mut sim = base.clone();
                sim.set_st(st).unwrap();
                sim.set("dt", &dt.to_string()).unwrap();
                let outcome = run(&mut sim, 5, 10.0, &label);
                if stepper != Stepper::Rk4 {
                    assert_eq!(outcome, Outcome::Completed, "{label}");
                }
            }
        }
    }
}

#[test]
fn four_hundred_spheres() {
    // N = 400 in a 40 × 2 × 80 cell (area fraction 0.39) over five fixed spheres, u* = 0.3; a few
    // steps natively (one on wasm32), the full-R steppers only in the long sweep (800 × 800 algebra).
    let steps = if long() {
        20
    } else if cfg!(target_arch = "wasm32") {
        1
    } else {
        3
    };
    let steppers: &[Stepper] = if long() { &STEPPERS } else { &[Stepper::ThesisExponential] };
    let fixed: Vec<[f64; 2]> = (0..5).map(|i| [4.0 + 8.0 * i as f64, 1.0]).collect();
    for &stepper in steppers {
        let mobile = Mobile::Random { count: 400, z_range: Some([3.0, 80.0]) };
        let mut s = scene([40.0, 2.0, 80.0], mobile, fixed.clone(), Gas::Uniform { u: 0.3 }, stepper);
        s.fidelity.far_field = FarField::Table { spacing: 0.5 };
        let label = format!("{stepper:?} N = 400");
        let mut sim = Simulation::new(&s).unwrap();
        assert_eq!(run(&mut sim, steps, 20.0, &label), Outcome::Completed, "{label}");
    }
}

/// Resident memory in kB (Linux; 0 elsewhere).
fn resident_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmRSS:")).map(|l| l[6..].trim().trim_end_matches(" kB").to_string())
        })
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

/// 10⁵ steps of the bubbling preset with the page's observer: no NaN, no overlap, 100 spheres
/// throughout, no memory growth. About 2 minutes natively, so ignored (docs/ACCURACY.md):
/// `cargo test --release --test core bubbling_for -- --ignored --nocapture` (STOKESBED_STEPS=n to shorten).
#[test]
#[ignore]
fn bubbling_for_1e5_steps() {
    use stokesbed::stats::{Observer, ObserverConfig};
    let steps: u64 = std::env::var("STOKESBED_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let scene = Scene::preset("bubbling").unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let mut observer = Observer::new(ObserverConfig::default(), scene.cell, &scene.fixed);
    let (mut rss_start, mut ke_max) = (0, 0.0f64);
    for k in 1..=steps {
        sim.step().unwrap_or_else(|e| panic!("step {k}: {e}"));
        let row = observer.record(sim.time(), sim.positions(), sim.velocities());
        ke_max = ke_max.max(row.sample.kinetic_energy);
        if k % 1000 == 0 {
            assert_eq!(sim.positions().len(), 100, "step {k}");
            check_state(&sim, 20.0, MIN_DISTANCE, &format!("bubbling step {k}"));
        }
        if k == steps.min(1000) {
            rss_start = resident_kb();
        }
    }
    let rss_end = resident_kb();
    let ke = observer.kinetic_energy();
    println!(
        "{steps} steps to t = {:.0}: RSS {rss_start} kB at step 1000 → {rss_end} kB; E mean {:.4e}, max {ke_max:.4e}; h_cm mean {:.3}",
        sim.time(),
        ke.mean(),
        observer.com_height().mean()
    );
    assert!(rss_end <= rss_start + 4096, "memory grew from {rss_start} kB to {rss_end} kB");
}

/// Native only: 1000 full-R steps take longer than the browser runner's 20 s per test, and the
/// wasm build runs the same code (the stepper and collision paths are covered on wasm32 above).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_bed_settles_onto_the_distributor() {
    // From rest (h_cm ≈ 27) the sedimentation preset settles onto the distributor; a settled bed
    // of 100 spheres in the thesis cell has h_cm ≈ 12–13. Regression: an overlap fallback that
    // held jammed spheres too eagerly froze backward-Euler beds mid-air at h_cm 16–21.
    let steppers: &[Stepper] = if long() { &STEPPERS[..3] } else { &[Stepper::BackwardEuler] };
    for &stepper in steppers {
        let mut s = Scene::preset("sedimentation").unwrap();
        s.fidelity.stepper = stepper;
        let mut sim = Simulation::new(&s).unwrap();
        sim.run_until(100.0, u64::MAX).unwrap();
        let h = sim.sample().com_height;
        assert!(h < 14.0, "{stepper:?}: h_cm {h} at t = 100");
    }
}
