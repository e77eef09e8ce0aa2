//! A run's regime as it goes: the classifier of [`crate::stats::regime`] (the CLI's labels) fed once per
//! [`SAMPLE_INTERVAL`] time units, the only records it samples, so the Observer behind it (G(r),
//! voids, porosity) runs once per interval, not every step. The page's live badge and its sweep
//! points use it.
use crate::stats::regime::{RegimeClassifier, WindowLabel, SAMPLE_INTERVAL};
use crate::stats::{Observer, ObserverConfig};
use crate::Simulation;

#[derive(Clone, Debug)]
pub struct SampledRegime {
    observer: Observer,
    classifier: RegimeClassifier,
    next: f64,
}

impl SampledRegime {
    /// Classifies `sim` from its current time on, with its current settings.
    pub fn new(sim: &Simulation) -> Self {
        let scene = sim.state_scene();
        SampledRegime {
            observer: Observer::new(ObserverConfig::default(), scene.cell, &scene.fixed),
            classifier: RegimeClassifier::new(scene.bed(), scene.time),
            next: f64::NEG_INFINITY,
        }
    }

    /// After a step: records `sim` when a sample is due; returns the window this closed.
    pub fn after_step(&mut self, sim: &Simulation) -> Option<WindowLabel> {
        let t = sim.time();
        if t + 1e-9 < self.next {
            return None;
        }
        self.next = t + SAMPLE_INTERVAL;
        self.observer.record(t, sim.positions(), sim.velocities());
        self.classifier.record(&self.observer, sim.positions(), sim.velocities())
    }

    /// Closes the last window (end of run); returns it.
    pub fn finish(&mut self) -> Option<WindowLabel> {
        self.classifier.finish()
    }

    pub fn classifier(&self) -> &RegimeClassifier {
        &self.classifier
    }
}
