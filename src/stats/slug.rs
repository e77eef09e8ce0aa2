//! Slug velocity from the volume-fraction peaks (thesis §3.3, Fig. 3.3.5: slug velocity 0.26 at
//! u* = 0.3, there from counting peaks of VF at one level).
//!
//! Here the peak is tracked directly: each record's instantaneous profile (item 1) is smoothed with
//! a periodic Gaussian of width σ, its maximum located (parabolic refinement between bins), unwrapped
//! across the periodic boundary by minimum image (so it must move less than L3/2 per record), and
//! the velocity is the least-squares slope of height against time, from online (Welford-type) sums.
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SlugConfig {
    /// Gaussian smoothing σ of the profile, in radii (0: none).
    pub smooth: f64,
}

impl Default for SlugConfig {
    fn default() -> Self {
        SlugConfig { smooth: 2.0 }
    }
}

#[derive(Clone, Debug)]
pub struct SlugTracker {
    l3: f64,
    smooth: f64,
    kernel: Vec<f64>,
    smoothed: Vec<f64>,
    wrapped: f64,
    unwrapped: f64,
    /// Online regression sums: n, mean t, mean z, Σ(t − t̄)², Σ(t − t̄)(z − z̄).
    fit: [f64; 5],
}

impl SlugTracker {
    pub fn new(config: SlugConfig, l3: f64) -> Self {
        SlugTracker {
            l3,
            smooth: config.smooth,
            kernel: Vec::new(),
            smoothed: Vec::new(),
            wrapped: f64::NAN,
            unwrapped: f64::NAN,
            fit: [0.0; 5],
        }
    }

    fn build_kernel(&mut self, n: usize) {
        let dh = self.l3 / n as f64;
        let half = if self.smooth > 0.0 { ((3.0 * self.smooth / dh).ceil() as usize).min(n / 2) } else { 0 };
        let k: Vec<f64> = (0..=2 * half)
            .map(|i| {
                let u = (i as f64 - half as f64) * dh;
                if self.smooth > 0.0 {
                    (-0.5 * (u / self.smooth).powi(2)).exp()
                } else {
                    1.0
                }
            })
            .collect();
        let s: f64 = k.iter().sum();
        self.kernel = k.into_iter().map(|v| v / s).collect();
        self.smoothed = vec![0.0; n];
    }

    /// Records a profile (equal bins over [0, L3)) at time t; returns the peak height in [0, L3).
    pub fn record(&mut self, t: f64, profile: &[f64]) -> f64 {
        let n = profile.len();
        if n == 0 {
            return f64::NAN;
        }
        if self.smoothed.len() != n {
            self.build_kernel(n);
        }
        let half = (self.kernel.len() / 2) as i64;
        for (j, out) in self.smoothed.iter_mut().enumerate() {
            *out = self
                .kernel
                .iter()
                .enumerate()
                .map(|(i, w)| w * profile[(j as i64 + i as i64 - half).rem_euclid(n as i64) as usize])
                .sum();
        }
        let y = &self.smoothed;
        let j = (0..n).fold(0, |b, j| if y[j] > y[b] { j } else { b });
        let (ym, y0, yp) = (y[(j + n - 1) % n], y[j], y[(j + 1) % n]);
        let curv = ym - 2.0 * y0 + yp;
        let delta = if curv < 0.0 { (0.5 * (ym - yp) / curv).clamp(-0.5, 0.5) } else { 0.0 };
        let z = ((j as f64 + 0.5 + delta) * self.l3 / n as f64).rem_euclid(self.l3);
        if self.fit[0] == 0.0 {
            self.unwrapped = z;
        } else {
            let mut dz = z - self.wrapped;
            dz -= self.l3 * (dz / self.l3).round();
            self.unwrapped += dz;
        }
        self.wrapped = z;
        let [n, mt, mz, stt, stz] = &mut self.fit;
        *n += 1.0;
        let dt = t - *mt;
        *mt += dt / *n;
        *mz += (self.unwrapped - *mz) / *n;
        *stt += dt * (t - *mt);
        *stz += dt * (self.unwrapped - *mz);
        z
    }

    /// Last peak height, wrapped into [0, L3).
    pub fn height(&self) -> f64 {
        self.wrapped
    }

    /// Last peak height, unwrapped (continuous across the periodic boundary).
    pub fn unwrapped(&self) -> f64 {
        self.unwrapped
    }

    /// Least-squares velocity of the peak (NaN before two distinct times).
    pub fn velocity(&self) -> f64 {
        let [n, _, _, stt, stz] = self.fit;
        if n < 2.0 || stt <= 0.0 {
            return f64::NAN;
        }
        stz / stt
    }
}
