//! The run's regime as it goes: the core's classifier (`stokesbed::stats::regime`, the CLI's
//! labels) fed once per `SAMPLE_INTERVAL` time units, the only records it samples. Restarted on
//! every change to the run, so a window never mixes two settings.
use stokesbed::stats::regime::{RegimeClassifier, WindowLabel, SAMPLE_INTERVAL};
use stokesbed::stats::{Observer, ObserverConfig};
use stokesbed::Simulation;

#[derive(Clone, Debug)]
pub struct LiveRegime {
    observer: Observer,
    classifier: RegimeClassifier,
    next: f64,
}

impl LiveRegime {
    /// Classifies `sim` from its current time on, with its current settings.
    pub fn new(sim: &Simulation) -> Self {
        let scene = sim.state_scene();
        LiveRegime {
            observer: Observer::new(ObserverConfig::default(), scene.cell, &scene.fixed),
            classifier: RegimeClassifier::new(&scene),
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
}
