//! Energy spectrum of the velocity components (thesis ch. 3 item 5),
//! E(ω) = (1/N) Σ_α Ũ_α(ω) Ũ_α*(ω), estimated by Welch's method with a fixed segment length.
//!
//! Normalisation: for each sphere α and component, a segment x_0 … x_{M−1} sampled every dt (mean
//! removed if `remove_mean`) is windowed (w_n) and transformed, X_k = Σ w_n x_n e^{−2πikn/M}; its
//! one-sided power spectral density is P_k = c_k dt |X_k|² / (M ⟨w²⟩), with c_k = 2 except at
//! k = 0 and the Nyquist bin. E_k is P_k averaged over spheres and segments, at f_k = k/(M dt) in
//! cycles per t_p (ω = 2π f). Parseval: Σ_k E_k Δf = ⟨w² x²⟩/⟨w²⟩, which is the segment mean of
//! U² exactly for the rectangular window, and on average for any window. The thesis's continuous
//! |Ũ(ω)|² grows with the record length T; E is its finite limit |Ũ|²/T (one-sided, per Δf).
//!
//! The estimator (`Spectrum`, rustfft) is behind the `analysis` feature; the configuration is always
//! built, so an `ObserverConfig` reads the same JSON with or without it.
#[cfg(feature = "analysis")]
use super::csv;
#[cfg(feature = "analysis")]
use rustfft::num_complex::Complex;
#[cfg(feature = "analysis")]
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};
#[cfg(feature = "analysis")]
use std::f64::consts::PI;
#[cfg(feature = "analysis")]
use std::sync::Arc;

/// Taper applied to each segment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Window {
    Rectangular,
    /// Periodic Hann, w_n = (1 − cos(2πn/M))/2 (default).
    #[default]
    Hann,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SpectrumConfig {
    /// Segment length M in samples.
    pub segment: usize,
    /// Samples between segment starts (M/2: 50 % overlap).
    pub hop: usize,
    pub window: Window,
    /// Subtract each segment's mean (the spectrum of the fluctuations; default true).
    pub remove_mean: bool,
    /// Sampling interval; `None` takes the spacing of the first two records.
    pub dt: Option<f64>,
}

impl Default for SpectrumConfig {
    fn default() -> Self {
        SpectrumConfig { segment: 512, hop: 256, window: Window::Hann, remove_mean: true, dt: None }
    }
}

/// Streaming Welch estimator over all spheres' u_x and u_z: memory 2 N M, whatever the run length.
/// A record whose spacing differs from dt (relative 1e-6), or a change in N, restarts the current
/// segment (accumulated segments are kept).
#[cfg(feature = "analysis")]
#[derive(Clone)]
pub struct Spectrum {
    config: SpectrumConfig,
    fft: Arc<dyn Fft<f64>>,
    window: Vec<f64>,
    window_power: f64,
    dt: Option<f64>,
    t_last: Option<f64>,
    n: usize,
    /// ring[(c N + α) M + slot]: component c of sphere α.
    ring: Vec<f64>,
    head: usize,
    filled: usize,
    since: usize,
    sum: [Vec<f64>; 2],
    segments: u64,
    scratch: Vec<Complex<f64>>,
}

#[cfg(feature = "analysis")]
impl std::fmt::Debug for Spectrum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Spectrum").field("config", &self.config).field("segments", &self.segments).finish()
    }
}

#[cfg(feature = "analysis")]
impl Spectrum {
    pub fn new(config: SpectrumConfig) -> Spectrum {
        let m = config.segment.max(2);
        let config = SpectrumConfig { segment: m, hop: config.hop.clamp(1, m), ..config };
        let window: Vec<f64> = (0..m)
            .map(|i| match config.window {
                Window::Rectangular => 1.0,
                Window::Hann => 0.5 * (1.0 - (2.0 * PI * i as f64 / m as f64).cos()),
            })
            .collect();
        let window_power = window.iter().map(|w| w * w).sum::<f64>() / m as f64;
        let bins = m / 2 + 1;
        Spectrum {
            config,
            fft: FftPlanner::new().plan_fft_forward(m),
            window,
            window_power,
            dt: config.dt,
            t_last: None,
            n: 0,
            ring: Vec::new(),
            head: 0,
            filled: 0,
            since: 0,
            sum: [vec![0.0; bins], vec![0.0; bins]],
            segments: 0,
            scratch: vec![Complex::default(); m],
        }
    }

    fn restart(&mut self) {
        self.head = 0;
        self.filled = 0;
        self.since = 0;
    }

    pub fn record(&mut self, t: f64, vel: &[[f64; 2]]) {
        let m = self.config.segment;
        if vel.len() != self.n {
            self.n = vel.len();
            self.ring = vec![0.0; 2 * self.n * m];
            self.restart();
        }
        if let Some(tl) = self.t_last {
            let step = t - tl;
            match self.dt {
                None if step > 0.0 => self.dt = Some(step),
                Some(dt) if (step - dt).abs() <= 1e-6 * dt => {}
                _ => self.restart(),
            }
        }
        self.t_last = Some(t);
        if self.n == 0 {
            return;
        }
        for (a, v) in vel.iter().enumerate() {
            for (c, &x) in v.iter().enumerate() {
                self.ring[(c * self.n + a) * m + self.head] = x;
            }
        }
        self.head = (self.head + 1) % m;
        self.filled = (self.filled + 1).min(m);
        self.since += 1;
        if self.filled == m && self.since >= self.config.hop {
            self.segment();
            self.since = 0;
        }
    }

    fn segment(&mut self) {
        let m = self.config.segment;
        let dt = self.dt.unwrap_or(1.0);
        let norm = dt / (m as f64 * self.window_power * self.n as f64);
        for c in 0..2 {
            for a in 0..self.n {
                let series = &self.ring[(c * self.n + a) * m..(c * self.n + a + 1) * m];
                let mean = if self.config.remove_mean { series.iter().sum::<f64>() / m as f64 } else { 0.0 };
                for (i, z) in self.scratch.iter_mut().enumerate() {
                    let x = series[(self.head + i) % m] - mean;
                    *z = Complex::new(self.window[i] * x, 0.0);
                }
                self.fft.process(&mut self.scratch);
                for (k, s) in self.sum[c].iter_mut().enumerate() {
                    let one_sided = if k == 0 || 2 * k == m { 1.0 } else { 2.0 };
                    *s += one_sided * norm * self.scratch[k].norm_sqr();
                }
            }
        }
        self.segments += 1;
    }

    /// Segments averaged so far.
    pub fn segments(&self) -> u64 {
        self.segments
    }

    /// The sampling interval in use (configured or inferred).
    pub fn dt(&self) -> Option<f64> {
        self.dt
    }

    /// Frequency resolution Δf = 1/(M dt).
    pub fn df(&self) -> f64 {
        1.0 / (self.config.segment as f64 * self.dt.unwrap_or(1.0))
    }

    /// f_k = k Δf, k = 0 … M/2, in 1/t_p.
    pub fn frequencies(&self) -> Vec<f64> {
        let df = self.df();
        (0..self.sum[0].len()).map(|k| k as f64 * df).collect()
    }

    fn averaged(&self, c: usize) -> Vec<f64> {
        let n = self.segments.max(1) as f64;
        self.sum[c].iter().map(|s| s / n).collect()
    }

    /// E(f) of u_x.
    pub fn ux(&self) -> Vec<f64> {
        self.averaged(0)
    }

    /// E(f) of u_z.
    pub fn uz(&self) -> Vec<f64> {
        self.averaged(1)
    }

    /// Buffered samples (2 N M values): bounded by construction.
    pub fn buffer_len(&self) -> usize {
        self.ring.len()
    }

    /// `f,E_ux,E_uz,E_total`.
    pub fn to_csv(&self) -> String {
        let (ux, uz) = (self.ux(), self.uz());
        let total: Vec<f64> = ux.iter().zip(&uz).map(|(a, b)| a + b).collect();
        csv::table(&["f", "E_ux", "E_uz", "E_total"], &[&self.frequencies(), &ux, &uz, &total])
    }
}
