//! What a valid scene makes `Simulation::new` allocate, against `parameters::MEMORY_BUDGET`:
//! small beds in extreme cells at extreme fidelities (few cases: a pair table or a spectral
//! grid at the largest cells takes a second to build).
use super::bounded::bounded;
use super::config;
use proptest::prelude::*;
use stokesbed::parameters::{self as par, MEMORY_BUDGET};
use stokesbed::scene::{FarField, Hydrodynamics, Mobile};
use stokesbed::{Error, Scene, Simulation};

fn scene(cell: [f64; 3], far: FarField, tier: Hydrodynamics) -> Scene {
    let mut s = Scene::preset("sedimentation").unwrap();
    s.cell = cell;
    s.mobile = Mobile::Random { count: 4, z_range: None };
    s.fixed.clear();
    s.fidelity.far_field = far;
    s.fidelity.hydrodynamics = tier;
    s
}

/// `Simulation::new` on a bounded thread: its result and peak heap.
fn build(s: Scene) -> (Result<(), Error>, usize) {
    bounded("Simulation::new", move || Simulation::new(&s).map(|_| ()))
}

/// A cell side: the ends of its range, a typical value, or anything between.
fn side(p: par::Parameter) -> impl Strategy<Value = f64> {
    prop_oneof![Just(p.min), Just(p.max), Just(17.5f64.max(p.min)), p.min..=p.max]
}

proptest! {
    #![proptest_config(config(16))]

    /// Any valid small bed: refused up front by validation, or built within the budget. The
    /// thin side stays small: a spectral set-up grows with L2 (to `MAX_WAVE_TERMS`, seconds).
    #[test]
    fn builds_within_budget(
        l1 in side(par::CELL[0]), l2 in 2.0..8.0f64, l3 in side(par::CELL[2]),
        far in prop_oneof![
            (par::SPACING.min..=par::SPACING.max).prop_map(|spacing| FarField::Table { spacing }),
            Just(FarField::Direct { tolerance: par::TOLERANCE.min }),
            Just(FarField::Spectral { tolerance: par::SPECTRAL_TOLERANCE.min }),
        ],
        tier in prop::sample::select(Hydrodynamics::ALL.to_vec()),
    ) {
        let s = scene([l1, l2, l3], far, tier);
        if s.validate().is_ok() {
            let (r, peak) = build(s);
            assert_eq!(r, Ok(()), "a valid scene builds");
            assert!(peak <= MEMORY_BUDGET, "Simulation::new took {peak} B");
        }
    }
}

/// The largest pair table accepted (the coarsest spacing, 990 × 990: 249 001 nodes) builds
/// within the budget; the next larger cell is refused by validation, naming the field.
#[test]
fn largest_pair_table() {
    let far = FarField::Table { spacing: par::SPACING.max };
    let (r, peak) = build(scene([990.0, 2.0, 990.0], far, Hydrodynamics::Full));
    assert_eq!(r, Ok(()));
    assert!(peak <= MEMORY_BUDGET, "{peak} B");
    eprintln!("largest pair table: {:.0} MB", peak as f64 / 1e6);
    let refused = scene([1e3, 2.0, 1e3], far, Hydrodynamics::Full);
    let Err(Error::Invalid { field, message }) = refused.validate() else { panic!("accepted") };
    assert_eq!(field, "fidelity.far_field.spacing", "{message}");
    // Free-draining builds no table: the same spacing is fine.
    assert_eq!(scene([1e3, 2.0, 1e3], far, Hydrodynamics::FreeDraining).validate(), Ok(()));
}

/// The finest spectral grid of the widest thin cell builds within the budget.
#[test]
fn largest_spectral_grid() {
    let far = FarField::Spectral { tolerance: par::SPECTRAL_TOLERANCE.min };
    let (r, peak) = build(scene([1e3, 2.0, 1e3], far, Hydrodynamics::Full));
    assert_eq!(r, Ok(()));
    assert!(peak <= MEMORY_BUDGET, "{peak} B");
    eprintln!("largest spectral grid: {:.0} MB", peak as f64 / 1e6);
}

/// A cell hundreds of radii thick in y would make the spectral set-up sum for minutes: refused
/// before it starts, saying why.
#[test]
fn a_thick_cell_is_refused_by_the_spectral_set_up() {
    let far = FarField::Spectral { tolerance: 1e-6 };
    let (r, _) = build(scene([1e3, 1e3, 1e3], far, Hydrodynamics::Full));
    let Err(Error::Invalid { message, .. }) = r else { panic!("accepted: {r:?}") };
    assert!(message.contains("too thick"), "{message}");
}

/// The most spheres, free-draining (no hydrodynamic set-up): the state alone.
#[test]
fn most_spheres() {
    let mut s = scene([1e3, 2.0, 1e3], FarField::default(), Hydrodynamics::FreeDraining);
    s.mobile = Mobile::Positions {
        positions: (0..par::MAX_SPHERES)
            .map(|i| [(i % 300) as f64 * 3.0 + 1.0, (i / 300) as f64 * 3.0 + 1.0])
            .collect(),
        velocities: None,
        omega: None,
    };
    let (r, peak) = build(s);
    assert_eq!(r, Ok(()));
    assert!(peak <= 64 << 20, "{peak} B");
}
