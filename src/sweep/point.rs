//! One map point run in-process, as the page's sweep workers run it: the scene stepped to
//! `until` without frames, its windows labelled as `stokesbed run` labels them, and the
//! [`RunResult`] a finished run contributes to a map (label and agreement of the run's second
//! half, late-time means of E, h, the frozen-bed gas drag and the moving bed's pressure drop over
//! weight).
use super::RunResult;
use crate::error::Result;
use crate::parameters::{Apply, Parameter};
use crate::stats::regime::summarize;
use crate::stats::{PressureDrop, Welford};
use crate::sweep::regime_run::SampledRegime;
use crate::{Scene, Simulation};

/// The gas drag (`Simulation::gas_drag`, one resistance matrix) is sampled this often in the
/// second half of a run: 50 samples in a run to t = 500, a few per cent of its cost.
pub const DRAG_INTERVAL: f64 = 5.0;

/// The run length of one point of a page's sweep (its end time past the scene's start).
pub const RUN_LENGTH: Parameter = Parameter {
    key: "until",
    min: 10.0,
    max: 2000.0,
    default: 300.0,
    unit: "a/u_t",
    apply: Apply::Live,
    integer: false,
    log: false,
    help: "run length of each sweep point (the label is the majority of the second half's windows)",
};

/// Points per axis of the page's local sweep ("Explore around here").
pub const GRID_SIZE: Parameter = Parameter {
    key: "grid",
    min: 2.0,
    max: 6.0,
    default: 4.0,
    unit: "",
    apply: Apply::Live,
    integer: true,
    log: false,
    help: "points per axis of the local sweep",
};

/// The gas drag sampled every [`DRAG_INTERVAL`] from a time on (a run's second half), and its
/// mean: what `stokesbed run` writes as summary.json's `gas_drag` and a point run reports.
#[derive(Clone, Copy, Debug)]
pub struct LateDrag {
    next: f64,
    samples: Welford,
}

impl LateDrag {
    /// Samples from time `t` on.
    pub fn from(t: f64) -> LateDrag {
        LateDrag { next: t, samples: Welford::new() }
    }

    /// After a step: samples `sim`'s gas drag when one is due. Beds beyond the dense limit
    /// (`parameters::MAX_DENSE_SPHERES`) are not sampled: the drag needs their resistance matrix.
    pub fn after_step(&mut self, sim: &Simulation) -> Result<()> {
        let spheres = sim.positions().len() + sim.fixed().len();
        if spheres <= crate::parameters::MAX_DENSE_SPHERES && sim.time() + 1e-9 >= self.next {
            self.next = sim.time() + DRAG_INTERVAL;
            self.samples.push(sim.gas_drag()?);
        }
        Ok(())
    }

    /// The mean of the samples (None before the first).
    pub fn mean(&self) -> Option<f64> {
        (self.samples.count() > 0).then(|| self.samples.mean())
    }

    pub fn samples(&self) -> u64 {
        self.samples.count()
    }
}

/// A point's run, advanced in slices so a caller can report progress.
#[derive(Clone, Debug)]
pub struct PointRun {
    sim: Simulation,
    regime: SampledRegime,
    until: f64,
    /// The second half starts here: E, h and the drag are averaged from it on (`late_means`).
    late_from: f64,
    kinetic_energy: Welford,
    com_height: Welford,
    gas_drag: LateDrag,
    pressure_drop: PressureDrop,
}

impl PointRun {
    /// A run of `scene` (validated) from its start time to `until`.
    pub fn new(scene: &Scene, until: f64) -> Result<PointRun> {
        // The run length past the scene's start time (`Simulation::new` validates the scene).
        RUN_LENGTH.check(until - scene.time)?;
        let sim = Simulation::new(scene)?;
        let late_from = 0.5 * (scene.time + until);
        let mut run = PointRun {
            regime: SampledRegime::new(&sim),
            sim,
            until,
            late_from,
            kinetic_energy: Welford::new(),
            com_height: Welford::new(),
            gas_drag: LateDrag::from(late_from),
            pressure_drop: PressureDrop::from(late_from),
        };
        run.regime.after_step(&run.sim);
        Ok(run)
    }

    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Fraction of the run done.
    pub fn progress(&self) -> f64 {
        let t0 = self.sim.scene().time;
        ((self.sim.time() - t0) / (self.until - t0)).clamp(0.0, 1.0)
    }

    pub fn done(&self) -> bool {
        self.sim.time() >= self.until - 1e-9 * self.until.abs().max(1.0)
    }

    /// Up to `steps` more steps (fewer at the end); a failed step is the run's error.
    pub fn advance(&mut self, steps: u64) -> Result<()> {
        for _ in 0..steps {
            if self.done() {
                break;
            }
            self.sim.step()?;
            self.regime.after_step(&self.sim);
            let forces = self.sim.bed_forces();
            self.pressure_drop.push(self.sim.time(), self.sim.scene().dt, forces.hydrodynamic, forces.contact);
            if self.sim.time() >= self.late_from {
                let s = self.sim.sample();
                self.kinetic_energy.push(s.kinetic_energy);
                self.com_height.push(s.com_height);
                self.gas_drag.after_step(&self.sim)?;
            }
        }
        Ok(())
    }

    /// What the run contributes to a map: its summary label (`None` when no window closed) and
    /// the late-time means.
    pub fn result(&self) -> RunResult {
        let mut regime = self.regime.clone();
        regime.finish();
        let c = regime.classifier();
        let summary = summarize(c.windows(), c.window());
        RunResult {
            label: summary.as_ref().map(|s| s.label),
            agreement: summary.map(|s| s.agreement),
            kinetic_energy: late(&self.kinetic_energy),
            com_height: late(&self.com_height),
            gas_drag: self.gas_drag.mean(),
            pressure_drop: self.pressure_drop.summary().map(|p| p.late_mean),
            contact: self.pressure_drop.summary().map(|p| p.contact),
        }
    }
}

/// A late-time mean, NaN before the second half (as `late_means` leaves a run without rows).
fn late(w: &Welford) -> f64 {
    if w.count() > 0 {
        w.mean()
    } else {
        f64::NAN
    }
}
