//! Regime classifier (docs/REGIMES.md) on synthetic configurations of known structure:
//! a packed bed, one circular void, a void spanning the width, a vertical channel, a central jet;
//! and (natively) short runs of presets.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;

use stokesbed::hydro::config::Gas;
use stokesbed::stats::regime::{self, Regime, RegimeClassifier, WindowLabel};
use stokesbed::stats::{Observer, ObserverConfig};
use stokesbed::Scene;

const L1: f64 = 17.5;
/// Bed rows: 8 spheres per row (x spacing L1/8 = 2.1875), staggered, row spacing 1.75: area
/// fraction π/(2.1875·1.75) = 0.82, no overlaps (neighbours across rows 2.05 apart).
const DX: f64 = L1 / 8.0;
const DZ: f64 = 1.75;

/// The bubbling preset's cell and distributor (8 fixed spheres at z = 1) with this gas.
fn scene(gas: Gas) -> Scene {
    let mut s = Scene::preset("bubbling").expect("preset");
    s.gas = gas;
    s
}

/// A staggered bed from z = 3 to `top`, without the spheres whose centre `hole` rejects.
fn bed(top: f64, hole: impl Fn(f64, f64) -> bool) -> Vec<[f64; 2]> {
    spaced_bed(top, DZ, hole)
}

/// The same with row spacing `dz` (area fraction 0.82·DZ/dz).
fn spaced_bed(top: f64, dz: f64, hole: impl Fn(f64, f64) -> bool) -> Vec<[f64; 2]> {
    let mut pos = Vec::new();
    let mut k = 0;
    while 3.0 + k as f64 * dz <= top {
        let z = 3.0 + k as f64 * dz;
        for i in 0..8 {
            let x = (i as f64 + 0.5 + 0.5 * (k % 2) as f64) * DX;
            if !hole(x, z) {
                pos.push([x % L1, z]);
            }
        }
        k += 1;
    }
    pos
}

/// Velocities of random sign and size `u` per component (zero mean to 1/√N), so E ≈ 2u².
fn jiggle(n: usize, u: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = Rng(seed);
    (0..n).map(|_| [u * (2.0 * rng.next() - 1.0), u * (2.0 * rng.next() - 1.0)]).collect()
}

/// Records the same configuration at t = 0, 1, …, 20 into windows of 20; the one window.
fn classify(scene: &Scene, pos: &[[f64; 2]], vel: &[[f64; 2]]) -> WindowLabel {
    let mut obs = Observer::new(ObserverConfig::default(), scene.cell, &scene.fixed);
    let mut c = RegimeClassifier::with_window(scene.bed(), scene.time, 21.0);
    for k in 0..=20 {
        obs.record(k as f64, pos, vel);
        assert!(c.record(&obs, pos, vel).is_none(), "one window only");
    }
    let w = c.finish().expect("a window");
    assert_eq!(w.evidence.samples, 21);
    w
}

#[test]
fn labels_are_kebab_case_and_distinct() {
    let names: Vec<String> = Regime::ALL.iter().map(|r| serde_json::to_string(r).unwrap()).collect();
    assert_eq!(
        names.join(","),
        "\"packed\",\"settling\",\"homogeneous\",\"bubbling\",\"slugging\",\"channeling\",\"spouting\",\
         \"transport\",\"agglomerated\""
    );
    for r in Regime::ALL {
        assert_eq!(serde_json::to_string(&r).unwrap(), format!("\"{}\"", r.name()));
    }
}

#[test]
fn a_packed_bed_at_rest_is_packed_with_expansion_one() {
    let s = scene(Gas::Uniform { u: 0.05 });
    let pos = bed(25.0, |_, _| false);
    let w = classify(&s, &pos, &vec![[0.0, 0.0]; pos.len()]);
    assert_eq!(w.label, Regime::Packed, "{w:?}");
    let e = &w.evidence;
    // Packed height N·π/(L1·0.82) of this bed is its built height (rows × 1.75; φ = 0.8207).
    let rows = (pos.len() / 8) as f64;
    assert!((e.packed_height / (rows * DZ) - 1.0).abs() < 0.005, "{}", e.packed_height);
    let expansion = e.expansion.expect("floor");
    assert!((0.9..1.35).contains(&expansion), "expansion {expansion}");
    assert_eq!(e.surface, 1.0);
    assert_eq!(e.spanning, 0.0);
    assert!(e.channel < regime::CHANNEL_CONTRAST, "uniform columns: contrast {}", e.channel);
    assert!(w.sentence().starts_with("packed: at rest (E 0.0e0), bed height "), "{}", w.sentence());
}

#[test]
fn one_circular_void_of_eight_radii_in_a_moving_bed_is_bubbling() {
    let s = scene(Gas::Uniform { u: 0.2 });
    let (xc, zc, d) = (8.75, 14.0, 8.0);
    // Expanded to area fraction 0.55, as the bubbling preset's bed (0.49–0.58, docs/REGIMES.md).
    let pos = spaced_bed(34.0, DZ * 0.82 / 0.55, |x, z| (x - xc).hypot(z - zc) < 0.5 * d + 1.0);
    let w = classify(&s, &pos, &jiggle(pos.len(), 0.2, 3));
    assert_eq!(w.label, Regime::Bubbling, "{w:?}");
    let e = &w.evidence;
    assert!((e.voids - 1.0).abs() < 1e-12, "one void per sample: {}", e.voids);
    // The spheres within 5 radii of the centre are gone: 8 radii between the sphere surfaces,
    // 10 in the two-phase picture.
    assert!((8.0..11.0).contains(&e.void_diameter_max), "{}", e.void_diameter_max);
    // In words, as the page's badge shows it.
    let words = w.sentence();
    assert!(words.starts_with("bubbling: 1.0 voids per sample, up to "), "{words}");
    assert!(words.contains(&format!("up to {:.0} radii", e.void_diameter_max)), "{words}");
    assert!(e.void_diameter_over_width < 0.65);
    assert_eq!(e.spanning, 0.0);
    assert!(e.bed_fraction.expect("floor") < regime::CHANNEL_BED_FRACTION, "{:?}", e.bed_fraction);
}

#[test]
fn a_void_spanning_the_width_is_slugging() {
    let s = scene(Gas::Uniform { u: 0.3 });
    let pos = bed(32.0, |_, z| (12.0..19.0).contains(&z));
    let w = classify(&s, &pos, &jiggle(pos.len(), 0.2, 4));
    assert_eq!(w.label, Regime::Slugging, "{w:?}");
    assert_eq!(w.evidence.spanning, 1.0);
    assert!(w.evidence.channel < regime::CHANNEL_CONTRAST, "a gap across the width: {}", w.evidence.channel);
    assert!(w.sentence().starts_with("slugging: voids across the width in 100 % of samples"), "{}", w.sentence());
}

#[test]
fn a_vertical_channel_from_distributor_to_surface_is_channeling() {
    let s = scene(Gas::Uniform { u: 0.15 });
    let pos = bed(28.0, |x, _| (x - 8.75).abs() < 3.0);
    let w = classify(&s, &pos, &jiggle(pos.len(), 0.1, 5));
    assert_eq!(w.label, Regime::Channeling, "{w:?}");
    assert_eq!(w.evidence.channel, 1.0);
    assert_eq!(w.evidence.spanning, 0.0);
}

#[test]
fn a_central_jet_carrying_spheres_up_is_spouting() {
    let s = scene(Gas::Spout { u: 1.0, width: 3.5 });
    let mut pos = bed(28.0, |x, _| (x - 8.75).abs() < 3.0);
    let n_annulus = pos.len();
    pos.extend((0..4).map(|k| [8.75, 6.0 + 6.0 * k as f64]));
    let mut vel = vec![[0.0, 0.0]; n_annulus];
    vel.extend(vec![[0.0, 1.0]; 4]);
    let w = classify(&s, &pos, &vel);
    assert_eq!(w.label, Regime::Spouting, "{w:?}");
    let e = &w.evidence;
    assert!((e.jet_uz.unwrap() - 1.0).abs() < 1e-12 && e.annulus_uz.unwrap().abs() < 1e-12, "{e:?}");
    assert!(e.jet_porosity.unwrap() - e.annulus_porosity.unwrap() >= regime::SPOUT_POROSITY_CONTRAST);
}

#[test]
fn falling_spheres_settle_and_a_dilute_suspension_is_transport() {
    let s = scene(Gas::None);
    let pos = bed(25.0, |_, _| false);
    let w = classify(&s, &pos, &vec![[0.0, -0.5]; pos.len()]);
    assert_eq!(w.label, Regime::Settling, "{w:?}");
    // 40 spheres spread over the whole cell: no row reaches half the packed fraction.
    let mut rng = Rng(9);
    let spread: Vec<[f64; 2]> = (0..40).map(|k| [L1 * rng.next(), 3.0 + 1.15 * k as f64]).collect();
    let w = classify(&scene(Gas::Uniform { u: 1.5 }), &spread, &vec![[0.0, 0.5]; 40]);
    assert_eq!(w.label, Regime::Transport, "{w:?}");
    assert_eq!(w.evidence.surface, 0.0);
}

#[test]
fn a_fall_is_settling_only_while_it_goes_on_from_the_start() {
    // Windows of 21: a falling bed, falling again, then a bubbling bed, then the same fall: the
    // first two are the start's settling, the last is a phase of a steady bed's cycle.
    let s = scene(Gas::Uniform { u: 0.2 });
    let dense = bed(25.0, |_, _| false);
    let holed = spaced_bed(28.0, 2.6, |x, z| (x - 8.75).powi(2) + (z - 14.0).powi(2) < 16.0);
    let falling = vec![[0.0, -0.5]; dense.len()];
    let mut obs = Observer::new(ObserverConfig::default(), s.cell, &s.fixed);
    let mut c = RegimeClassifier::with_window(s.bed(), s.time, 21.0);
    let mut t = 0.0;
    let mut feed = |pos: &[[f64; 2]], vel: &[[f64; 2]]| {
        for _ in 0..21 {
            obs.record(t, pos, vel);
            c.record(&obs, pos, vel);
            t += 1.0;
        }
    };
    feed(&dense, &falling);
    feed(&dense, &falling);
    feed(&holed, &jiggle(holed.len(), 0.2, 4));
    feed(&dense, &falling);
    c.finish();
    let labels: Vec<Regime> = c.windows().iter().map(|w| w.label).collect();
    assert_eq!(labels.len(), 4, "{labels:?}");
    assert_eq!(&labels[..2], &[Regime::Settling, Regime::Settling], "{labels:?}");
    assert_ne!(labels[2], Regime::Settling, "{labels:?}");
    assert_ne!(labels[3], Regime::Settling, "a fall after a steady window is not settling: {labels:?}");
}

#[test]
fn the_run_label_is_the_second_half_majority() {
    let w = |index: usize, label: Regime| WindowLabel {
        index,
        t_start: 50.0 * index as f64,
        t_end: 50.0 * index as f64 + 49.9,
        label,
        evidence: Default::default(),
    };
    use Regime::*;
    let windows = [w(0, Settling), w(1, Settling), w(2, Bubbling), w(3, Bubbling), w(4, Slugging), w(5, Bubbling)];
    let s = regime::summarize(&windows, 50.0).unwrap();
    assert_eq!((s.label, s.evidence.windows, s.evidence.t_from), (Bubbling, 3, 150.0));
    assert!((s.agreement - 2.0 / 3.0).abs() < 1e-12);
    // A last window shorter than half a window labels its rows but does not vote.
    let mut short = windows.to_vec();
    short.push(WindowLabel { t_end: 310.0, ..w(6, Packed) });
    assert_eq!(regime::summarize(&short, 50.0).unwrap().label, Bubbling);
    assert!(regime::summarize(&[], 50.0).is_none());
}

#[test]
fn a_periodic_height_has_its_period() {
    let h: Vec<f64> = (0..50).map(|k| (2.0 * std::f64::consts::PI * k as f64 / 12.5).sin()).collect();
    let p = regime::period(&h, 1.0).expect("periodic");
    assert!((p - 12.5).abs() <= 1.0, "{p}");
    assert!(regime::period(&[1.0; 50], 1.0).is_none());
}

/// `stokesbed run --out DIR` writes summary.json's "regime" and series.csv's last column, and
/// `stokesbed classify DIR` prints the same summary from DIR/regime.json.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn run_writes_the_regime_and_classify_prints_the_same() {
    use std::process::Command;
    let dir = std::env::temp_dir().join(format!("stokesbed-regime-{}", std::process::id()));
    let out = dir.to_string_lossy().into_owned();
    let bin = env!("CARGO_BIN_EXE_stokesbed");
    let sets = ["--set", "mobile.random.count=12", "--set", "mobile.random.z_range=[3,20]"];
    let args = [&["run", "sedimentation", "--until", "60", "--out", &out][..], &sets[..]].concat();
    let run = Command::new(bin).args(&args).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let regime = &summary["regime"];
    let label = regime["label"].as_str().expect("label");
    assert!(Regime::ALL.iter().any(|r| r.name() == label), "{regime}");
    assert!(regime["agreement"].as_f64().unwrap() > 0.0 && regime["evidence"]["windows"].as_u64().unwrap() >= 1);
    let csv = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().ends_with(",bubbles,omega_rms,regime"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 601, "t = 0 … 60 at dt 0.1");
    // Rows of t < 50 carry window 0's label, the rest window 1's (10 rows of which vote nothing).
    let labels: Vec<&str> = rows.iter().map(|r| r.rsplit(',').next().unwrap()).collect();
    assert!(labels[..500].iter().all(|l| *l == labels[0]) && labels[500..].iter().all(|l| *l == labels[500]));
    let classify = Command::new(bin).args(["classify", &out]).output().unwrap();
    assert!(classify.status.success(), "{}", String::from_utf8_lossy(&classify.stderr));
    let printed: serde_json::Value = serde_json::from_slice(&classify.stdout).unwrap();
    assert_eq!(&printed, regime);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_a_cohesive_force_no_bed_is_agglomerated() {
    // A dense bed forms large contact clusters with or without cohesion: with F_max = 0 the
    // cohesion block exerts no force, so clusters are not counted as agglomerates.
    let mut s = Scene::preset("mixed-cohesive").expect("preset");
    s.cohesion.as_mut().expect("cohesion").f_max = 0.0;
    let pos = bed(28.0, |_, _| false);
    let w = classify(&s, &pos, &jiggle(pos.len(), 0.2, 6));
    assert_eq!(w.evidence.cluster_size, None, "{w:?}");
    assert_ne!(w.label, Regime::Agglomerated);
    // The same bed with the preset's force is one agglomerate.
    let s = Scene::preset("mixed-cohesive").expect("preset");
    let w = classify(&s, &pos, &jiggle(pos.len(), 0.2, 6));
    assert_eq!(w.label, Regime::Agglomerated, "{w:?}");
}

#[test]
fn a_still_cohesive_network_held_high_is_agglomerated_and_resting_is_packed() {
    // The mixed-cohesive bed frozen on the full R: one cluster at rest, its centre of mass far
    // above a packed bed's. Resting on the distributor, the same still network is packed.
    let s = Scene::preset("mixed-cohesive").expect("preset");
    let resting = bed(25.0, |_, _| false);
    let still = vec![[0.0, 0.0]; resting.len()];
    let w = classify(&s, &resting, &still);
    assert_eq!(w.label, Regime::Packed, "{w:?}");
    assert!(w.evidence.expansion.expect("floor") < regime::AGGLOMERATE_EXPANSION);
    let high: Vec<[f64; 2]> = resting.iter().map(|p| [p[0], p[1] + 18.0]).collect();
    let w = classify(&s, &high, &still);
    assert!(w.evidence.kinetic_energy < regime::PACKED_KINETIC_ENERGY);
    assert!(w.evidence.expansion.expect("floor") >= regime::AGGLOMERATE_EXPANSION, "{w:?}");
    assert_eq!(w.label, Regime::Agglomerated, "{w:?}");
    // Without cohesion the same held plug is not an agglomerate.
    let w = classify(&scene(Gas::Uniform { u: 0.25 }), &high, &still);
    assert_eq!(w.label, Regime::Packed, "{w:?}");
}
