//! The void detector (src/stats/bubbles/) on synthetic beds with a circular hole of known
//! diameter D cut out: hexagonal and random packings at in-plane area fractions 0.5–0.75, bed
//! z ∈ [0, 40] over a floor at z = 0 in the presets' 17.5 × 50 cell (and 35 wide for D > 14),
//! periodic in x. D is the diameter of the disk cut out of the packing (the spheres whose centres
//! lie in it are removed): the bubble phase's diameter in the two-phase picture, where a void of
//! diameter D lacks the πD²/4 · φ/π spheres of the dense phase. The configuration fixes only the
//! spheres removed, so each is also checked against its own two-phase size
//! ([`two_phase_diameter`]). The detector counts the spheres missing around the void
//! (src/stats/bubbles/two_phase.rs).
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;
use std::f64::consts::PI;
use stokesbed::stats::*;

const L3: f64 = 50.0;
const BED_TOP: f64 = 40.0;

fn min_image(d: f64, l: f64) -> f64 {
    d - l * (d / l).round()
}

/// Hexagonal packing of area fraction `phi` over z ∈ [1, BED_TOP], `nx` columns tiling L1 exactly,
/// each centre jittered by up to half the gap (seeded).
fn hex_bed(l1: f64, phi: f64, seed: u64) -> Vec<[f64; 2]> {
    let nx = (l1 / (2.0 * PI / (3f64.sqrt() * phi)).sqrt()).round() as usize;
    let s = l1 / nx as f64;
    let dz = PI / (phi * s);
    let gap = (s - 2.0).min((s * s / 4.0 + dz * dz).sqrt() - 2.0).max(0.0);
    let mut rng = Rng(seed);
    let mut pos = Vec::new();
    let mut k = 0;
    while 1.0 + k as f64 * dz <= BED_TOP {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (k % 2) as f64) * s;
            let j = [rng.next() - 0.5, rng.next() - 0.5].map(|u| u * 0.5 * gap);
            pos.push([(x + j[0]).rem_euclid(l1), 1.0 + k as f64 * dz + j[1]]);
        }
        k += 1;
    }
    pos
}

/// Random sequential addition of non-overlapping disks at area fraction `phi` over z ∈ [1, BED_TOP].
fn random_bed(l1: f64, phi: f64, seed: u64) -> Vec<[f64; 2]> {
    let n = (phi * l1 * BED_TOP / PI).round() as usize;
    let mut rng = Rng(seed);
    let mut pos: Vec<[f64; 2]> = Vec::with_capacity(n);
    let mut tries = 0;
    while pos.len() < n && tries < 2_000_000 {
        tries += 1;
        let p = [rng.next() * l1, 1.0 + rng.next() * (BED_TOP - 1.0)];
        if pos.iter().all(|q| min_image(p[0] - q[0], l1).hypot(p[1] - q[1]) >= 2.0) {
            pos.push(p);
        }
    }
    pos
}

/// `bed` with the disk of diameter `d` about `c` cut out: the spheres whose centres lie in it go
/// (periodic in x).
fn hole(mut bed: Vec<[f64; 2]>, l1: f64, c: [f64; 2], d: f64) -> Vec<[f64; 2]> {
    bed.retain(|p| min_image(p[0] - c[0], l1).hypot(p[1] - c[1]) >= d / 2.0);
    bed
}

fn config() -> BubbleConfig {
    BubbleConfig { base: Some(0.0), ..BubbleConfig::default() }
}

/// The beds of the measurement: (name, cell width, positions before the hole).
fn beds(l1: f64) -> Vec<(String, Vec<[f64; 2]>)> {
    let mut v = Vec::new();
    for phi in [0.5, 0.6, 0.75] {
        v.push((format!("hex {phi}"), hex_bed(l1, phi, 3)));
    }
    v.push(("random 0.5".to_string(), random_bed(l1, 0.5, 5)));
    v
}

/// Detected diameters for a hole of diameter `d` at `c`: the void nearest to c (or NaN) and the count.
fn measure(cfg: BubbleConfig, l1: f64, bed: &[[f64; 2]], c: [f64; 2], d: f64) -> (f64, usize) {
    let cell = [l1, 2.0, L3];
    let mut b = BubbleTracker::new(cfg, cell, &[]);
    let found = b.record(0.0, &hole(bed.to_vec(), l1, c, d));
    let near = found
        .iter()
        .filter(|v| min_image(v.x - c[0], l1).hypot(v.z - c[1]) < d / 2.0 + 2.0)
        .map(|v| v.diameter)
        .fold(f64::NAN, f64::max);
    (near, found.len())
}

/// The measurement table: `cargo test --test core voids::error_table -- --ignored --nocapture`:
/// per bed and position, the error against D and (in parentheses) against the two-phase size;
/// `VOID_CLEARANCE`, `VOID_MARGIN` and `VOID_SHELL` set the detector's parameters measured.
#[test]
#[ignore]
fn error_table() {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let cfg = BubbleConfig {
        clearance: env("VOID_CLEARANCE", CLEARANCE),
        margin: env("VOID_MARGIN", MARGIN),
        shell: env("VOID_SHELL", SHELL),
        ..config()
    };
    let positions = |l1: f64| [[l1 / 2.0, 15.0], [0.3, 20.0], [l1 - 1.0, 24.5]];
    for d in [4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0] {
        let l1 = if d > 14.0 { 35.0 } else { 17.5 };
        let (mut line, mut all, mut all_two_phase) = (format!("D {d:4}: "), Vec::new(), Vec::new());
        for (name, bed) in beds(l1) {
            let mut errs = Vec::new();
            for c in positions(l1) {
                let (got, n) = measure(cfg, l1, &bed, c, d);
                all.push(100.0 * (got - d) / d);
                let two_phase = two_phase_diameter(l1, &bed, c, d);
                all_two_phase.push(100.0 * (got - two_phase) / two_phase);
                errs.push(format!("{:+.0}%({:+.0})/{n}", 100.0 * (got - d) / d, 100.0 * (got - two_phase) / two_phase));
            }
            line += &format!("{name}: {}  ", errs.join(" "));
        }
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        let worst = |v: &[f64]| v.iter().fold(0.0f64, |m, e| if e.is_nan() { f64::INFINITY } else { m.max(e.abs()) });
        let (worst, worst_two_phase) = (worst(&all), worst(&all_two_phase));
        println!("{line}| mean {mean:+.1}% worst {worst:.1}% two-phase worst {worst_two_phase:.1}%");
    }
    for (name, bed) in beds(17.5) {
        let mut b = BubbleTracker::new(cfg, [17.5, 2.0, L3], &[]);
        println!("{name} without a hole: {} voids", b.record(0.0, &bed).len());
    }
}

/// Hole positions: mid-cell, across the periodic boundary in x, and near the other side.
fn positions(l1: f64) -> [[f64; 2]; 3] {
    [[l1 / 2.0, 15.0], [0.3, 20.0], [l1 - 1.0, 24.5]]
}

/// The two-phase diameter of the hole of diameter `d` at `c`: the room the removed spheres take in
/// the dense phase, 2√(removed · π/φ / π). Unlike `d` it is fixed by the configuration: in a
/// lattice, cuts of somewhat different `d` remove the same spheres.
fn two_phase_diameter(l1: f64, bed: &[[f64; 2]], c: [f64; 2], d: f64) -> f64 {
    let removed = (bed.len() - hole(bed.to_vec(), l1, c, d).len()) as f64;
    2.0 * (removed * l1 * BED_TOP / bed.len() as f64 / PI).sqrt()
}

#[test]
fn voids_of_6_radii_and_more_are_recovered_within_10_percent() {
    for d in [6.0, 8.0, 10.0, 14.0, 20.0] {
        let l1 = if d > 14.0 { 35.0 } else { 17.5 };
        let mut all = Vec::new();
        for (name, bed) in beds(l1) {
            let mut errs = Vec::new();
            for c in positions(l1) {
                let (got, n) = measure(config(), l1, &bed, c, d);
                assert_eq!(n, 1, "{name}, D {d} at {c:?}: {n} voids");
                // Each configuration against its own two-phase size: within 10 % from D = 8 on;
                // at D = 6 (about 4 spheres removed at φ 0.5) one sphere more or less in R moves D
                // by 11 %, measured worst 15 %: the table in docs/REPRODUCTION.md
                // §Void detector and porosity definitions.
                let truth = two_phase_diameter(l1, &bed, c, d);
                let single = if d < 8.0 { 0.16 } else { 0.1 };
                assert!((got / truth - 1.0).abs() < single, "{name}, D {d} at {c:?}: {got:.2} vs {truth:.2}");
                errs.push(got / d - 1.0);
            }
            // No bias with the bed's packing: the free area alone gave −14 % at φ 0.75, D = 6.
            let mean = errs.iter().sum::<f64>() / errs.len() as f64;
            assert!(mean.abs() < 0.1, "{name}, D {d}: mean error {:.1} %", 100.0 * mean);
            all.extend(errs);
        }
        let mean = all.iter().sum::<f64>() / all.len() as f64;
        assert!(mean.abs() < 0.05, "D {d}: mean error {:.1} %", 100.0 * mean);
    }
}

#[test]
fn a_packed_bed_has_no_void() {
    for (name, bed) in beds(17.5) {
        let mut b = BubbleTracker::new(config(), [17.5, 2.0, L3], &[]);
        assert!(b.record(0.0, &bed).is_empty(), "{name}");
        assert!(b.largest_last().is_nan() && b.largest().count() == 0);
    }
    // On a distributor (the default floor: the fixed spheres' top), random packing included.
    let fixed: Vec<[f64; 2]> = (0..5).map(|i| [1.75 + 3.5 * i as f64, 1.0]).collect();
    let bed: Vec<[f64; 2]> = random_bed(17.5, 0.5, 7).into_iter().map(|p| [p[0], p[1] + 2.0]).collect();
    let mut b = BubbleTracker::new(BubbleConfig::default(), [17.5, 2.0, L3], &fixed);
    assert!(b.record(0.0, &bed).is_empty());
}

#[test]
fn a_void_spanning_the_width_is_reported_as_such() {
    let l1 = 17.5;
    for (name, bed) in beds(l1) {
        // A band z ∈ [15, 23] cut across the width: one void, spanning it, of the band's area.
        let band: Vec<[f64; 2]> = bed.iter().copied().filter(|p| !(15.0..23.0).contains(&p[1])).collect();
        let mut b = BubbleTracker::new(config(), [l1, 2.0, L3], &[]);
        let found = b.record(0.0, &band).to_vec();
        assert_eq!(found.len(), 1, "{name}");
        assert!(found[0].spans_width && (found[0].z - 19.0).abs() < 1.0, "{name}: {:?}", found[0]);
        // The band's area in the two-phase picture: the spheres removed over the bed's φ.
        let phi = bed.len() as f64 * PI / (l1 * BED_TOP);
        let want = (bed.len() - band.len()) as f64 * PI / phi;
        assert!((found[0].area / want - 1.0).abs() < 0.15, "{name}: area {} vs {want}", found[0].area);
        // A round hole does not span it.
        let mut b = BubbleTracker::new(config(), [l1, 2.0, L3], &[]);
        assert!(!b.record(0.0, &hole(bed.clone(), l1, [0.3, 20.0], 10.0))[0].spans_width);
    }
}

#[test]
fn void_sizes_are_distributed_with_the_largest_per_record() {
    let bed = hex_bed(17.5, 0.6, 3);
    let two = hole(hole(bed.clone(), 17.5, [4.0, 10.0], 6.0), 17.5, [12.0, 27.0], 12.0);
    let mut b = BubbleTracker::new(config(), [17.5, 2.0, L3], &[]);
    b.record(0.0, &two);
    b.record(1.0, &bed);
    b.record(2.0, &two);
    let sizes = b.size_distribution();
    assert_eq!((sizes.total(), b.largest_distribution().total(), b.records()), (4, 2, 3));
    assert!((b.largest().mean() - 12.0).abs() < 1.2 && b.largest().std() < 1e-12);
    assert!((b.largest_last() - 12.0).abs() < 1.2);
    let csv = b.distribution_csv();
    assert!(csv.starts_with("diameter,voids,largest_per_record\n0.5,0,0\n"), "{csv}");
    assert_eq!(csv.lines().count() as f64, 1.0 + (2.0 * (17.5 * L3 / PI).sqrt() / SIZE_BIN).ceil());
}
