//! Observables (thesis ch. 3, appendix 2) against analytic cases: lattices, quantile grids, tones.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use crate::rng::Rng;

use std::f64::consts::PI;
use stokesbed::stats::profile::{self, band_fraction, slab_fraction, SPHERE_VOLUME};
use stokesbed::stats::*;

const CELL: [f64; 3] = [17.5, 2.0, 50.0];

/// A rectangular lattice: `nx` columns over L1 (offset half a spacing), rows z0 + k·dz.
fn lattice(nx: usize, rows: usize, z0: f64, dz: f64) -> Vec<[f64; 2]> {
    let sx = CELL[0] / nx as f64;
    (0..rows).flat_map(|k| (0..nx).map(move |i| [(i as f64 + 0.5) * sx, z0 + k as f64 * dz])).collect()
}

#[test]
fn uniform_lattice_gives_a_flat_exact_volume_fraction() {
    // 7 × 20 spheres, row spacing 2.5 = L3/20, rows straddling bin edges and the periodic boundary.
    let pos = lattice(7, 20, 0.3, 2.5);
    let expected = pos.len() as f64 * SPHERE_VOLUME / (CELL[0] * CELL[1] * CELL[2]);
    for (dh, mode) in [(2.5, ProfileMode::Slab), (5.0, ProfileMode::Slab), (2.5, ProfileMode::Centres)] {
        let mut p = VolumeFractionProfile::new(CELL, dh, mode);
        p.record(&pos);
        p.record(&pos);
        assert_eq!(p.mean().len(), (CELL[2] / dh) as usize);
        for v in p.mean().iter().chain(p.last()) {
            assert!((v - expected).abs() < 1e-12, "{mode:?} dh {dh}: {v} vs {expected}");
        }
    }
    // Centre counting is the thesis's 4π n_p / (6 Δh W) with W = L1 when L2 = 2.
    let n_p = 14.0;
    assert!((n_p * SPHERE_VOLUME / (CELL[0] * CELL[1] * 5.0) - 4.0 * PI * n_p / (6.0 * 5.0 * CELL[0])).abs() < 1e-15);
}

#[test]
fn slab_volumes_conserve_each_sphere_and_wrap_periodically() {
    let mut rng = Rng(7);
    let pos: Vec<[f64; 2]> = (0..50).map(|_| [rng.next() * 17.5, rng.next() * 150.0 - 50.0]).collect();
    let prof = profile::profile(&pos, CELL, 37, ProfileMode::Slab);
    let total: f64 = prof.iter().sum::<f64>() * CELL[0] * CELL[1] * CELL[2] / 37.0;
    assert!((total - 50.0 * SPHERE_VOLUME).abs() < 1e-10);
    // A sphere at z = 0.5 puts 1/2 + 3/4·0.5 − 1/4·0.5³ of itself above z = 0, the rest below L3.
    let s = [[3.0, 0.5]];
    let up = slab_fraction(&s, CELL, 0.0, 2.0) * CELL[0] * CELL[1] * 2.0;
    let down = slab_fraction(&s, CELL, 48.0, 50.0) * CELL[0] * CELL[1] * 2.0;
    let f = 0.5 + 0.75 * 0.5 - 0.25 * 0.125;
    assert!((up - f * SPHERE_VOLUME).abs() < 1e-12 && (down - (1.0 - f) * SPHERE_VOLUME).abs() < 1e-12);
    // Probe band: slab and centre forms.
    assert!((band_fraction(&s, CELL, 49.5, 51.5, ProfileMode::Centres) - SPHERE_VOLUME / 70.0).abs() < 1e-12);
    assert!((band_fraction(&s, CELL, -0.5, 1.5, ProfileMode::Slab) - SPHERE_VOLUME / 70.0).abs() < 1e-12);
}

/// Φ(x) through erf (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7).
fn normal_cdf(x: f64) -> f64 {
    let z = x.abs() / 2f64.sqrt();
    let t = 1.0 / (1.0 + 0.3275911 * z);
    let poly = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let erf = 1.0 - poly * (-z * z).exp();
    0.5 * (1.0 + erf.copysign(x))
}

fn inverse(cdf: impl Fn(f64) -> f64, p: f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if cdf(m) < p {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn quantile_grids_give_their_probability_densities() {
    // u_x: Gaussian σ = 0.6 quantiles; |u|: Rayleigh σ = 0.6 quantiles; directions by golden angle.
    // A quantile grid puts N ΔF ± 1 values in every bin, so the density is within 1/(N ΔU).
    let (sigma, records, n) = (0.6, 40, 100);
    let total = (records * n) as f64;
    let gauss = |x: f64| normal_cdf(x / sigma);
    let rayleigh = |r: f64| 1.0 - (-r * r / (2.0 * sigma * sigma)).exp();
    let cfg = HistogramConfig { lo: -1.5, hi: 1.5, bins: 30 };
    let speed_cfg = HistogramConfig { lo: 0.0, hi: 1.5, bins: 15 };
    let mut gx = VelocityDistributions::new(cfg, cfg, speed_cfg);
    let mut ry = VelocityDistributions::new(cfg, cfg, speed_cfg);
    for rec in 0..records {
        let q = |a: usize| ((rec * n + a) as f64 + 0.5) / total;
        let vx: Vec<[f64; 2]> = (0..n).map(|a| [inverse(gauss, q(a), -10.0, 10.0), 0.0]).collect();
        let vr: Vec<[f64; 2]> = (0..n)
            .map(|a| {
                let (r, th) = (inverse(rayleigh, q(a), 0.0, 10.0), 2.399963 * (rec * n + a) as f64);
                [r * th.cos(), r * th.sin()]
            })
            .collect();
        gx.record(&vx);
        ry.record(&vr);
    }
    let check = |h: &Histogram, cdf: &dyn Fn(f64) -> f64| {
        let w = h.width();
        for (u, d) in h.centres().iter().zip(h.density()) {
            let want = (cdf(u + w / 2.0) - cdf(u - w / 2.0)) / w;
            assert!((d - want).abs() <= 1.0 / (total * w) + 1e-6, "u {u}: {d} vs {want}");
        }
    };
    check(&gx.mean[0], &gauss);
    check(&ry.mean[2], &rayleigh);
    // Out of range counted apart: the Gaussian tails beyond ±1.5 = 2.5 σ.
    let (below, above) = gx.mean[0].out_of_range();
    let tail = total * normal_cdf(-2.5);
    assert!((below as f64 - tail).abs() <= 1.0 && (above as f64 - tail).abs() <= 1.0);
    let integral: f64 = gx.mean[0].density().iter().sum::<f64>() * gx.mean[0].width();
    assert!((integral - (1.0 - (below + above) as f64 / total)).abs() < 1e-12);
    // The instantaneous histogram holds the last record only.
    assert_eq!(gx.last[0].total(), n as u64);
    assert!(gx.to_csv().starts_with("component,u,pdf_mean,pdf_last\nux,"));
}

#[cfg(feature = "analysis")]
fn tone(config: SpectrumConfig, amp: f64, f0: f64, records: usize) -> Spectrum {
    let mut s = Spectrum::new(config);
    for i in 0..records {
        let t = i as f64 * 0.1;
        let u = amp * (2.0 * PI * f0 * t).sin();
        s.record(t, &[[u, 0.5 * u], [u, -u]]);
    }
    s
}

#[cfg(feature = "analysis")]
#[test]
fn pure_tone_spectrum_peaks_at_its_frequency_with_parseval_total() {
    let (amp, m) = (1.3, 512);
    let df = 1.0 / (m as f64 * 0.1);
    for (window, bin, tol) in
        [(Window::Rectangular, 32.0, 1e-10), (Window::Hann, 32.0, 1e-10), (Window::Hann, 32.37, 5e-3)]
    {
        let cfg = SpectrumConfig { segment: m, hop: m / 2, window, remove_mean: true, dt: None };
        let s = tone(cfg, amp, bin * df, 4 * m);
        assert_eq!(s.segments(), 7);
        let e = s.ux();
        let peak = (0..e.len()).fold(0, |b, k| if e[k] > e[b] { k } else { b });
        assert_eq!(peak, bin.round() as usize, "{window:?}");
        assert!((s.frequencies()[peak] - bin * df).abs() <= df / 2.0);
        // Σ E Δf = A²/2: exact for a bin-centred tone (Hann's ⟨w² cos 2ωt⟩ = 0 above bin 1);
        // off-bin, the window and mean removal lose < 0.5 %.
        let total = e.iter().sum::<f64>() * s.df();
        assert!((total / (amp * amp / 2.0) - 1.0).abs() < tol, "{window:?} {bin}: {total}");
        // u_z: mean over spheres of (0.5 A)² /2 and A²/2.
        let tz = s.uz().iter().sum::<f64>() * s.df();
        assert!((tz / (0.625 * amp * amp / 2.0) - 1.0).abs() < tol);
    }
}

#[cfg(feature = "analysis")]
#[test]
fn rectangular_welch_satisfies_parseval_exactly() {
    let mut rng = Rng(3);
    let (m, segs) = (64, 5);
    let cfg = SpectrumConfig { segment: m, hop: m, window: Window::Rectangular, remove_mean: false, dt: Some(0.25) };
    let mut s = Spectrum::new(cfg);
    let mut sq = 0.0;
    for i in 0..m * segs {
        let v = [[rng.next() - 0.3, rng.next()], [2.0 * rng.next(), 0.0]];
        sq += v[0][0] * v[0][0] + v[1][0] * v[1][0];
        s.record(i as f64 * 0.25, &v);
    }
    assert_eq!(s.segments(), segs as u64);
    let total = s.ux().iter().sum::<f64>() * s.df();
    assert!((total - sq / (2 * m * segs) as f64).abs() < 1e-12);
    // A gap in time restarts the segment rather than mixing spacings.
    s.record(1000.0, &[[0.0; 2]; 2]);
    assert_eq!(s.segments(), segs as u64);
    assert!(s.to_csv().starts_with("f,E_ux,E_uz,E_total\n0,"));
}

#[test]
fn welford_matches_two_pass_statistics() {
    let mut rng = Rng(11);
    let xs: Vec<f64> = (0..10_000).map(|_| 1e6 + rng.next()).collect();
    let mut w = Welford::new();
    xs.iter().for_each(|&x| w.push(x));
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    assert!((w.mean() - mean).abs() < 1e-9);
    assert!((w.std() - std_dev(xs.iter().copied())).abs() < 1e-9);
    assert!((w.std() - (1.0f64 / 12.0).sqrt()).abs() < 5e-3);
    // The observer's running E and h statistics equal the direct ones over its rows.
    let mut obs = Observer::new(ObserverConfig::default(), CELL, &[]);
    let rows: Vec<Row> = (0..50)
        .map(|i| {
            let pos: Vec<[f64; 2]> = (0..10).map(|_| [rng.next() * 17.5, rng.next() * 50.0]).collect();
            let vel: Vec<[f64; 2]> = (0..10).map(|_| [rng.next() - 0.5, rng.next() - 0.5]).collect();
            obs.record(i as f64 * 0.1, &pos, &vel)
        })
        .collect();
    let ke = rows.iter().map(|r| r.sample.kinetic_energy);
    let com = rows.iter().map(|r| r.sample.com_height);
    let last = rows.last().unwrap();
    assert!((last.ke_mean - ke.clone().sum::<f64>() / 50.0).abs() < 1e-12);
    assert!((last.ke_std - std_dev(ke)).abs() < 1e-12);
    assert!((last.com_std - std_dev(com)).abs() < 1e-12);
    assert_eq!(Row::HEADER.split(',').count(), last.to_csv_line().split(',').count());
    assert!(Row::HEADER.starts_with("t,kinetic_energy,com_height,std_ux,std_uz,std_speed,"));
}

#[test]
fn pair_distribution_is_one_for_uncorrelated_states_and_peaks_on_a_lattice() {
    let mut rng = Rng(5);
    let mut g = PairDistribution::new(CELL, PairConfig::default());
    for _ in 0..200 {
        let pos: Vec<[f64; 2]> = (0..100).map(|_| [rng.next() * 17.5, rng.next() * 50.0]).collect();
        g.record(&pos);
    }
    for (c, gr) in [g.horizontal(), g.vertical()].into_iter().enumerate() {
        // Each bin holds ~pairs/bins counts: 5σ of Poisson.
        let per_bin = g.pairs()[c] as f64 / gr.len() as f64;
        let tol = 5.0 / per_bin.sqrt();
        assert!(gr.iter().all(|v| (v - 1.0).abs() < tol), "direction {c}: tolerance {tol}, {gr:?}");
        let mean = gr.iter().sum::<f64>() / gr.len() as f64;
        assert!((mean - 1.0).abs() < 1e-12);
    }
    // Square lattice of spacing 2.5: nothing closer, a sharp peak at 2.5 both ways.
    let mut g = PairDistribution::new(CELL, PairConfig::default());
    g.record(&lattice(7, 20, 1.25, 2.5));
    for (r, gr) in [(g.radii_x(), g.horizontal()), (g.radii_z(), g.vertical())] {
        let first = gr.iter().position(|&v| v > 0.0).unwrap();
        assert!((r[first] - 2.5).abs() <= 0.25, "first peak at {}", r[first]);
        assert!(gr[first] > 5.0);
    }
    assert!(g.to_csv().starts_with("direction,r,g\nx,0.125,"));
}

/// Bed of 8 × 19 spheres (spacing 2.1875 × 2.2) with the spheres within R + 1 of `hole` removed,
/// leaving an empty disk of radius R.
fn holed_bed(hole: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    holed_bed_from(1.1, hole, r)
}

fn holed_bed_from(z0: f64, hole: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let mut bed = lattice(8, 19 - (z0 / 2.2) as usize, z0, 2.2);
    bed.retain(|p| {
        let dx = p[0] - hole[0];
        (dx - CELL[0] * (dx / CELL[0]).round()).hypot(p[1] - hole[1]) >= r + 1.0
    });
    bed
}

#[test]
fn a_hole_in_a_bed_is_one_bubble_of_its_size_rising_at_its_speed() {
    let cfg = BubbleConfig { base: Some(0.0), ..BubbleConfig::default() };
    let ([_, _], [hx, _]) = BubbleTracker::new(cfg, CELL, &[]).grid();
    for (r, x) in [(3.0, 8.75), (5.0, 8.75), (5.0, 1.0), (6.0, 16.0)] {
        let mut b = BubbleTracker::new(cfg, CELL, &[]);
        let found = b.record(0.0, &holed_bed([x, 15.0], r));
        assert_eq!(found.len(), 1, "R {r} at x {x}");
        let dx = found[0].x - x;
        // Cleared of material to radius R: a cut of the centres to R + 1 (tests/core/voids.rs).
        assert!((found[0].diameter - 2.0 * (r + 1.0)).abs() <= hx, "R {r}: diameter {}", found[0].diameter);
        assert!((dx - CELL[0] * (dx / CELL[0]).round()).abs() < 1.0 && (found[0].z - 15.0).abs() < 1.5);
    }
    // A hole reaching the bed surface (z ≈ 40) is open to the freeboard: not a bubble.
    let mut b = BubbleTracker::new(cfg, CELL, &[]);
    assert!(b.record(0.0, &holed_bed([8.75, 39.0], 4.0)).is_empty());
    // Rising at v = 0.5: one track, rise velocity v to within the grid's jitter over 20 t_p.
    let mut b = BubbleTracker::new(cfg, CELL, &[]);
    for i in 0..=20 {
        let t = i as f64;
        b.record(t, &holed_bed([8.75, 10.0 + 0.5 * t], 5.0));
    }
    let last = b.bubbles()[0];
    assert_eq!((b.tracks_started(), last.id, last.age), (1, 0, 20));
    assert!((last.track_velocity - 0.5).abs() < 0.03, "{}", last.track_velocity);
    assert!((b.rise_velocity().mean() - 0.5).abs() < 0.03);
    // The distributor's top is the default floor: the same bed on 5 fixed spheres.
    let fixed: Vec<[f64; 2]> = (0..5).map(|i| [1.75 + 3.5 * i as f64, 1.0]).collect();
    let mut b = BubbleTracker::new(BubbleConfig::default(), CELL, &fixed);
    assert_eq!(b.record(0.0, &holed_bed_from(3.1, [8.75, 15.0], 5.0)).len(), 1);
    assert!(b.to_csv().starts_with("z,observations,diameter_mean,rise_velocity_mean\n"));
}

#[test]
fn a_travelling_density_peak_gives_the_slug_velocity() {
    // A dense band (40 spheres within ±3) over a uniform background, moving at v; 2 wraps of L3.
    for v in [0.26f64, -0.4] {
        let mut rng = Rng(9);
        let band: Vec<[f64; 2]> = (0..40).map(|_| [rng.next() * 17.5, 6.0 * rng.next() - 3.0]).collect();
        let background = lattice(5, 10, 2.5, 5.0);
        let mut slug = SlugTracker::new(SlugConfig::default(), CELL[2]);
        let steps = (2.0 * CELL[2] / v.abs() / 0.5) as usize;
        for i in 0..steps {
            let t = i as f64 * 0.5;
            let mut pos = background.clone();
            pos.extend(band.iter().map(|p| [p[0], p[1] + 30.0 + v * t]));
            slug.record(t, &profile::profile(&pos, CELL, 50, ProfileMode::Slab));
        }
        assert!((slug.velocity() - v).abs() < 0.01 * v.abs(), "v {v}: {}", slug.velocity());
    }
}

#[test]
fn porosity_of_a_known_packing() {
    // Rows of 7 spheres, spacing 2.5, above 5 fixed spheres at z = 1: slab [2, 12] holds 4 full rows.
    let fixed: Vec<[f64; 2]> = (0..5).map(|i| [1.75 + 3.5 * i as f64, 1.0]).collect();
    let pos = lattice(7, 4, 3.25, 2.5);
    let mut p = Porosity::new(PorosityConfig { height: 10.0, base: None }, CELL, &fixed);
    assert_eq!(p.slab(), [2.0, 12.0]);
    let want = 1.0 - 28.0 * SPHERE_VOLUME / (17.5 * 2.0 * 10.0);
    assert!((p.record(&pos) - want).abs() < 1e-12);
    // Touching square packing (spacing 2): ε = 1 − (4π/3)/(2·2·2), slab over whole periods.
    let sq: Vec<[f64; 2]> = (0..25).flat_map(|k| (0..8).map(move |i| [i as f64 * 2.0, 2.0 * k as f64])).collect();
    let cell = [16.0, 2.0, 50.0];
    let mut p = Porosity::new(PorosityConfig { height: 8.0, base: Some(5.3) }, cell, &[]);
    p.record(&sq);
    p.record(&sq);
    assert!((p.stats().mean() - (1.0 - PI / 6.0)).abs() < 1e-12 && p.stats().std() < 1e-12);
    // In the plane: disks of radius 1 on a square of side 2 cover π/4.
    assert!((p.area_stats().mean() - (1.0 - PI / 4.0)).abs() < 1e-12);
}

#[test]
fn observer_memory_is_bounded_over_many_records() {
    let fixed: Vec<[f64; 2]> = (0..5).map(|i| [1.75 + 3.5 * i as f64, 1.0]).collect();
    let mut obs = Observer::new(ObserverConfig::default(), CELL, &fixed);
    let mut rng = Rng(1);
    let lens = |o: &Observer| {
        #[allow(unused_mut)] // the spectrum's lengths join with `analysis`
        let mut v = vec![
            o.profile().mean().len(),
            o.velocity_distributions().mean[1].counts().len(),
            o.pair_distribution().horizontal().len(),
            o.pair_distribution().vertical().len(),
            o.bubbles().area_fraction().len(),
        ];
        // The spectrum (rustfft) is recorded only with the `analysis` feature.
        #[cfg(feature = "analysis")]
        v.extend([o.spectrum().buffer_len(), o.spectrum().ux().len()]);
        v
    };
    let mut first = None;
    for i in 0..10_000 {
        let pos: Vec<[f64; 2]> = (0..4).map(|_| [rng.next() * 17.5, 2.0 + rng.next() * 20.0]).collect();
        let vel: Vec<[f64; 2]> = (0..4).map(|_| [rng.next() - 0.5, rng.next() - 0.5]).collect();
        obs.record(i as f64 * 0.1, &pos, &vel);
        if i == 9 {
            first = Some(lens(&obs));
        }
    }
    assert_eq!(first.unwrap(), lens(&obs));
    assert_eq!(lens(&obs)[..5], [50, 120, 35, 100, 7 * 20]);
    #[cfg(feature = "analysis")]
    {
        assert_eq!(lens(&obs)[5..], [2 * 4 * 512, 257]);
        assert_eq!(obs.spectrum().segments(), (10_000 - 512) / 256 + 1);
    }
    assert_eq!(obs.profile().records(), 10_000);
    assert!(obs.profile().to_csv().starts_with("z,vf_mean,vf_last\n0.5,"));
}

#[test]
fn observer_config_reads_partial_json_with_defaults() {
    let c: ObserverConfig = serde_json::from_str(r#"{"dh": 2.0, "spectrum": {"segment": 256}}"#).unwrap();
    assert_eq!((c.dh, c.spectrum.segment, c.spectrum.hop), (2.0, 256, 256));
    assert_eq!(c.bubbles, BubbleConfig::default());
    let back: ObserverConfig = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
    assert_eq!(back, c);
}
