//! A running simulation: state, one time step, parameter changes mid-run.
use crate::cell::Cell;
use crate::collisions;
use crate::error::{Error, Result};
use crate::integrate;
use crate::scene::{check_range, Gas, Scene, ST_RANGE};
use crate::stats::Sample;

/// Scene keys whose change needs a new initial configuration.
pub const RESTART_KEYS: &[&str] = &["cell", "mobile", "fixed", "seed", "name", "description"];

/// Speed above which a state counts as blown up (isolated terminal speed is 1).
const BLOW_UP_SPEED: f64 = 1e4;

/// The state of a run and the scene it came from.
#[derive(Clone, Debug)]
pub struct Simulation {
    scene: Scene,
    cell: Cell,
    t: f64,
    step: u64,
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
    u0: Vec<[f64; 2]>,
}

impl Simulation {
    pub fn new(scene: &Scene) -> Result<Simulation> {
        scene.validate()?;
        let cell = Cell::new(scene.cell)?;
        let (pos, vel) = scene.initial_state()?;
        let n = pos.len();
        Ok(Simulation { scene: scene.clone(), cell, t: 0.0, step: 0, pos, vel, u0: vec![[0.0; 2]; n] })
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }
    pub fn cell(&self) -> &Cell {
        &self.cell
    }
    pub fn time(&self) -> f64 {
        self.t
    }
    pub fn steps(&self) -> u64 {
        self.step
    }
    pub fn positions(&self) -> &[[f64; 2]] {
        &self.pos
    }
    pub fn velocities(&self) -> &[[f64; 2]] {
        &self.vel
    }
    pub fn fixed(&self) -> &[[f64; 2]] {
        &self.scene.fixed
    }
    pub fn sample(&self) -> Sample {
        Sample::of(self.t, &self.pos, &self.vel)
    }

    /// Changes St mid-run.
    pub fn set_st(&mut self, st: f64) -> Result<()> {
        check_range("st", st, ST_RANGE)?;
        self.scene.st = st;
        Ok(())
    }

    /// Whether changing `key` (a dotted scene path) needs a new initial configuration.
    pub fn needs_restart(key: &str) -> bool {
        RESTART_KEYS.iter().any(|k| key == *k || key.starts_with(&format!("{k}.")))
    }

    /// Changes one scene parameter mid-run (`st`, `dt`, `gas.u`, `gas.width`, `cohesion.f_max`,
    /// `fidelity.stepper`, …). Keys that change the configuration (cell, spheres, seed) are
    /// refused with an error saying a reset is needed; on any error nothing changes.
    pub fn set(&mut self, key: &str, value: &str) -> Result<()> {
        if Self::needs_restart(key) {
            return Err(Error::invalid(key, "changes the configuration: reset the run to apply it"));
        }
        let scene = self.scene.with_set(key, value)?;
        self.scene = scene;
        Ok(())
    }

    /// Terminal velocities U0 = u∞ + M F with free-draining hydrodynamics (M = I, thesis eq 52)
    /// and gravity F = (0, −1).
    fn terminal_velocities(&mut self) {
        let gas = self.scene.gas;
        for (u0, p) in self.u0.iter_mut().zip(&self.pos) {
            let up = if matches!(gas, Gas::None) { 0.0 } else { gas.velocity(p[0], &self.cell) };
            *u0 = [0.0, up - 1.0];
        }
    }

    /// Advances one time step; on a blow-up the state is left as it was before the step.
    pub fn step(&mut self) -> Result<()> {
        let (pos0, vel0) = (self.pos.clone(), self.vel.clone());
        self.terminal_velocities();
        integrate::thesis_exponential(&mut self.pos, &mut self.vel, &self.u0, self.scene.dt, self.scene.st);
        collisions::resolve(&self.cell, &mut self.pos, &mut self.vel, &self.scene.fixed);
        if let Some(i) =
            self.vel.iter().position(|v| v[0].hypot(v[1]).partial_cmp(&BLOW_UP_SPEED) != Some(std::cmp::Ordering::Less))
        {
            let message = format!("sphere {i} reached velocity {:?}", self.vel[i]);
            self.pos = pos0;
            self.vel = vel0;
            return Err(Error::BlowUp { step: self.step, message });
        }
        self.step += 1;
        self.t = self.step as f64 * self.scene.dt;
        Ok(())
    }

    /// Runs until time `t_end` (or at most `max_steps` steps).
    pub fn run_until(&mut self, t_end: f64, max_steps: u64) -> Result<()> {
        let mut n = 0;
        while self.t < t_end - 1e-12 && n < max_steps {
            self.step()?;
            n += 1;
        }
        Ok(())
    }
}
