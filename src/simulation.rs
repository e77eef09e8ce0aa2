//! A running simulation: state, one time step (forces → terminal velocities → stepper →
//! collisions), parameter changes mid-run. Only what the scene needs is computed: no cohesion
//! without cohesion, no gas terms without gas, no hydrodynamic algebra when free-draining.
use crate::cell::Cell;
use crate::cohesion::{self, Cohesion, CohesionParams};
use crate::collisions;
use crate::error::{Error, Result};
use crate::hydro::resistance::{Hydro, HydroConfig, Inertia, SolveInfo, SolverState};
use crate::integrate;
use crate::neighbors;
use crate::parameters;
use crate::scene::{Cohesive, Fidelity, Gas, Hydrodynamics, Mobile, Scene, Stepper};
use crate::stats::Sample;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::sync::Arc;

/// Scene keys whose change needs a new initial configuration.
pub const RESTART_KEYS: &[&str] = &["cell", "mobile", "fixed", "seed", "time", "name", "description"];

/// Speed above which a state counts as blown up (isolated terminal speed is 1).
const BLOW_UP_SPEED: f64 = 1e4;

/// The clock origin of a run at time `t` after `step` steps with time step `dt`. On the grid of
/// an unchanged dt from t = 0 (t = k·dt exactly, as a run from 0 computes it), the origin is t = 0
/// at step `step − k`, so that a run resumed from a saved state (a final.json, a share link, a
/// replay) counts t = (k + j)·dt as the uninterrupted run does, bit for bit; t + j·dt would differ
/// from it in the last bit at some steps. Off that grid (a start time of one's own, a change of
/// dt at a time off the new dt's grid), the origin is (t, step).
fn clock_origin(t: f64, step: u64, dt: f64) -> (f64, i64) {
    let k = (t / dt).round();
    if (0.0..9e15).contains(&k) && k * dt == t {
        (0.0, step as i64 - k as i64)
    } else {
        (t, step as i64)
    }
}

/// The one place a scene's fidelity becomes the hydrodynamics' own configuration (the stepper
/// is the simulation's, not the hydrodynamics').
impl From<&Fidelity> for HydroConfig {
    fn from(f: &Fidelity) -> Self {
        HydroConfig {
            tier: f.hydrodynamics,
            far_field: f.far_field,
            cutoff: f.lubrication_cutoff,
            xi_min: f.xi_min,
            self_image_lubrication: f.self_image_lubrication,
            solver: f.solver,
            solver_tolerance: f.solver_tolerance,
            recycled_vectors: f.recycled_vectors,
        }
    }
}

/// Cohesion law and which mobile spheres carry it.
#[derive(Clone, Debug)]
struct CohesionState {
    law: Cohesion,
    cohesive: Vec<bool>,
    /// Attract the others' y-images too (`CohesionSpec::y_images`).
    y_images: bool,
}

/// The state of a run and the scene it came from.
#[derive(Clone, Debug)]
pub struct Simulation {
    scene: Scene,
    cell: Cell,
    t: f64,
    step: u64,
    /// Clock origin (t0, step0), so that t = t0 + (step − step0) dt: see [`clock_origin`].
    origin: (f64, i64),
    pos: Vec<[f64; 2]>,
    vel: Vec<[f64; 2]>,
    u0: Vec<[f64; 2]>,
    /// Angular velocities ω_y of the mobile spheres and their terminal values (zero unless
    /// `fidelity.rotation`).
    omega: Vec<f64>,
    omega0: Vec<f64>,
    /// Each mobile sphere's turn about +y since the start, θ = ∫ω dt (rad, in [0, 2π)).
    angle: Vec<f64>,
    /// Per-cell hydrodynamic precomputation, shared by clones (the worker keeps a last good copy).
    hydro: Option<Arc<Hydro>>,
    /// The iterative solver's warm start and its last report.
    solver: SolverState,
    cohesion: Option<CohesionState>,
    /// The vertical forces on the bed over the last step ([`BedForces`]).
    forces: BedForces,
}

/// The far field and solver a run's hydrodynamics uses (summary.json `solver`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HydroChoice {
    /// `FarField::label`: "table 0.25", "spectral 1e-6", …
    pub far_field: String,
    /// "direct" or "iterative".
    pub solver: &'static str,
}

/// The mean vertical forces per mobile sphere over one step, in the dynamics integrated
/// (docs/MODEL.md §Fluidization curve), in units of one sphere's weight: `St ΔU/h` of the
/// stepper is `hydrodynamic + applied`, and the collision pass's `St ΔU/h` is `contact`. So, per
/// step, hydrodynamic + applied + contact = St ΔU_z/h of the bed's mean velocity: the momentum
/// balance whose window means give the pressure drop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BedForces {
    /// The gas's force on the moving spheres: St ΔU/h − F of the stepper, less the distributor's
    /// films (`contact`).
    pub hydrodynamic: f64,
    /// The direct forces F: gravity (−1 a sphere) and cohesion (which sums to 0).
    pub applied: f64,
    /// What the fixed spheres and the collisions exert: St ΔU/h of the collision pass plus the
    /// lubrication films between the mobile spheres and the fixed ones (the distributor's
    /// support; under the full-R steppers, `Hydro::fixed_film_force`).
    pub contact: f64,
}

impl Simulation {
    pub fn new(scene: &Scene) -> Result<Simulation> {
        scene.validate()?;
        let cell = Cell::new(scene.cell)?;
        let (pos, vel) = scene.initial_state()?;
        let n = pos.len();
        let mut sim = Simulation {
            scene: scene.clone(),
            cell,
            t: scene.time,
            step: 0,
            origin: clock_origin(scene.time, 0, scene.dt),
            pos,
            vel,
            u0: vec![[0.0; 2]; n],
            omega: scene.initial_omega()?,
            omega0: vec![0.0; n],
            angle: vec![0.0; n],
            solver: SolverState::default(),
            hydro: None,
            cohesion: None,
            forces: BedForces::default(),
        };
        sim.rebuild_hydro()?;
        sim.rebuild_cohesion()?;
        Ok(sim)
    }

    fn rebuild_hydro(&mut self) -> Result<()> {
        self.hydro = match self.scene.fidelity.hydrodynamics {
            Hydrodynamics::FreeDraining => None,
            _ => {
                let spheres = self.pos.len() + self.scene.fixed.len();
                let config = HydroConfig::from(&self.scene.fidelity).for_size(spheres);
                Some(Arc::new(Hydro::new(self.cell, config)?))
            }
        };
        Ok(())
    }

    fn rebuild_cohesion(&mut self) -> Result<()> {
        self.cohesion = match &self.scene.cohesion {
            None => None,
            Some(c) => {
                let law = Cohesion::new(CohesionParams { m: c.m, n: c.n, s_f0: c.s_f0, f_max: c.f_max })?;
                let n = self.pos.len();
                let cohesive = match &c.cohesive {
                    Cohesive::All => vec![true; n],
                    Cohesive::Indices(ix) => {
                        let mut flags = vec![false; n];
                        ix.iter().filter(|&&i| i < n).for_each(|&i| flags[i] = true);
                        flags
                    }
                    Cohesive::Fraction(f) => {
                        let mut order: Vec<usize> = (0..n).collect();
                        order.shuffle(&mut Pcg64::seed_from_u64(self.scene.seed ^ 0xC0E5_10E5));
                        let k = (f * n as f64).round() as usize;
                        let mut flags = vec![false; n];
                        order[..k].iter().for_each(|&i| flags[i] = true);
                        flags
                    }
                };
                (law.params().f_max > 0.0 && cohesive.iter().any(|&c| c)).then_some(CohesionState {
                    law,
                    cohesive,
                    y_images: c.y_images,
                })
            }
        };
        Ok(())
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
    /// Which mobile spheres are cohesive (empty without cohesion).
    pub fn cohesive(&self) -> &[bool] {
        self.cohesion.as_ref().map_or(&[], |c| &c.cohesive)
    }
    /// What the last step's hydrodynamic solve gave: the terminal velocities U0 (thesis eq 52)
    /// that the thesis, exponential and RK4 steppers relax toward; under backward Euler, which
    /// solves for the new velocities in the same solve, those velocities.
    pub fn terminal_velocities(&self) -> &[[f64; 2]] {
        &self.u0
    }

    /// Puts the run back to an earlier state of itself (time, step count, positions,
    /// velocities and angular velocities `omega`, as [`Simulation::omega`] gave them; a replay's
    /// "resume from here"), keeping the current settings. The clock
    /// continues from `t` as the original run's did ([`clock_origin`]). The
    /// iterative solver starts cold, so with it the continuation agrees to its tolerance; the
    /// direct one continues as the original run did from that state.
    pub fn rewind(&mut self, t: f64, step: u64, pos: &[[f64; 2]], vel: &[[f64; 2]], omega: &[f64]) -> Result<()> {
        if pos.len() != self.pos.len() || vel.len() != self.vel.len() || omega.len() != self.omega.len() {
            return Err(Error::invalid(
                "positions",
                format!("{} spheres to rewind to, the run has {}", pos.len(), self.pos.len()),
            ));
        }
        let finite = pos.iter().chain(vel).all(|p| p[0].is_finite() && p[1].is_finite());
        if !t.is_finite() || !finite || !omega.iter().all(|w| w.is_finite()) {
            return Err(Error::invalid("positions", "the state to rewind to is not finite"));
        }
        (self.t, self.step, self.origin) = (t, step, clock_origin(t, step, self.scene.dt));
        self.pos = pos.to_vec();
        self.vel = vel.to_vec();
        self.omega = omega.to_vec();
        self.solver = SolverState::default();
        Ok(())
    }

    /// The scene with the current time, positions and velocities: resumes this state.
    pub fn state_scene(&self) -> Scene {
        let mut scene = self.scene.clone();
        scene.time = self.t;
        let omega = self.scene.fidelity.rotation.then(|| self.omega.clone());
        scene.mobile = Mobile::Positions { positions: self.pos.clone(), velocities: Some(self.vel.clone()), omega };
        scene
    }

    pub fn sample(&self) -> Sample {
        Sample::of(self.t, &self.pos, &self.vel)
    }

    /// Changes St mid-run.
    pub fn set_st(&mut self, st: f64) -> Result<()> {
        parameters::ST.check(st)?;
        self.scene.st = st;
        Ok(())
    }

    /// Whether changing `key` (a dotted scene path) needs a new initial configuration.
    pub fn needs_restart(key: &str) -> bool {
        let head = key.split(['.', '[']).next().unwrap_or(key);
        RESTART_KEYS.contains(&head)
    }

    /// Changes one scene parameter mid-run (`st`, `dt`, `gas.u`, `gas.width`, `cohesion.f_max`,
    /// `fidelity.stepper`, …). Keys that change the configuration (cell, spheres, seed) are
    /// refused with an error saying a reset is needed; on any error nothing changes.
    pub fn set(&mut self, key: &str, value: &str) -> Result<()> {
        if Self::needs_restart(key) {
            return Err(Error::invalid(key, "changes the configuration: reset the run to apply it"));
        }
        let mut next = self.clone();
        next.scene = self.scene.with_set(key, value)?;
        next.solver.forget_trend();
        if next.scene.dt != self.scene.dt {
            next.origin = clock_origin(self.t, self.step, next.scene.dt);
        }
        if next.scene.fidelity != self.scene.fidelity {
            next.rebuild_hydro()?;
        }
        if next.scene.cohesion != self.scene.cohesion {
            next.rebuild_cohesion()?;
        }
        *self = next;
        Ok(())
    }

    /// Angular velocities ω_y of the mobile spheres (docs/MODEL.md §Rotation; all zero unless
    /// `fidelity.rotation`).
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// Each mobile sphere's orientation θ = ∫ω dt about +y since the run started (rad, in
    /// [0, 2π); ω > 0 turns +z toward +x), advanced by h ω each step with the step's ω. The cell
    /// view draws it as a spin mark; nothing in the dynamics depends on it (smooth spheres). A
    /// rewind keeps it, a new run starts it at 0.
    pub fn orientation(&self) -> &[f64] {
        &self.angle
    }

    /// Direct forces on the mobile spheres: gravity (0, −1) plus cohesion (thesis eqs 8, 10).
    fn forces(&self) -> Result<Vec<[f64; 2]>> {
        let mut f = vec![[0.0, -1.0]; self.pos.len()];
        if let Some(c) = &self.cohesion {
            let search = if c.y_images { neighbors::pairs_within } else { neighbors::pairs_in_plane };
            let pairs = search(&self.cell, &self.pos, c.law.cutoff())?;
            cohesion::add_forces(&c.law, &c.cohesive, pairs.iter().map(|p| (p.i, p.j, p.d)), &mut f);
        }
        Ok(f)
    }

    /// Terminal velocities U0 (thesis eq 52) for the scene's tier under the direct forces `forces`.
    fn terminal(&self, forces: &[[f64; 2]], state: &mut SolverState) -> Result<Vec<[f64; 2]>> {
        Ok(match &self.hydro {
            Some(h) => h.solve_with_state(&self.pos, &self.scene.fixed, forces, &self.scene.gas, state)?,
            None => {
                let gas = self.scene.gas;
                let cell = self.cell;
                forces
                    .iter()
                    .zip(&self.pos)
                    .map(|(f, p)| match gas {
                        Gas::None => *f,
                        _ => [f[0], f[1] + gas.velocity(p[0], &cell)],
                    })
                    .collect()
            }
        })
    }

    /// The mean vertical force per sphere of the lubrication films between the mobile spheres and
    /// the fixed ones over the step just taken from `before` (the full-R steppers; their mean
    /// velocity over the step is the displacement over h, exactly U' under backward Euler). The
    /// thesis stepper relaxes with R = I, so its dynamics holds no such term: 0.
    fn distributor_films(&self, before: &[[f64; 2]], h: f64) -> Result<f64> {
        let Some(hydro) = &self.hydro else { return Ok(0.0) };
        if self.scene.fixed.is_empty() || self.scene.fidelity.stepper == Stepper::ThesisExponential {
            return Ok(0.0);
        }
        let mean_velocity: Vec<[f64; 2]> =
            self.pos.iter().zip(before).map(|(x, x0)| [(x[0] - x0[0]) / h, (x[1] - x0[1]) / h]).collect();
        let (fixed, gas) = (&self.scene.fixed, &self.scene.gas);
        let force = match self.scene.fidelity.rotation {
            true => hydro.ft_fixed_film_force(before, fixed, &mean_velocity, &self.omega, gas)?,
            false => hydro.fixed_film_force(before, fixed, &mean_velocity, gas)?,
        };
        Ok(force / self.pos.len().max(1) as f64)
    }

    /// The backward-Euler velocities U' of (St I + h R_mm) U' = St U + h R_mm U0 with c = St/h
    /// (docs/MODEL.md §Time integration): one solve of eq 52 with the drag c added
    /// (`Hydro::solve_implicit`), by the direct or the iterative path, at any size.
    fn backward_euler_velocities(&mut self, c: f64) -> Result<Vec<[f64; 2]>> {
        let forces = self.forces()?;
        self.forces.applied = mean_z(&forces);
        match &self.hydro {
            Some(h) if self.scene.fidelity.rotation => {
                let inertia = Inertia { coefficient: c, velocities: &self.vel };
                let r = h.solve_rotating_implicit(
                    &self.pos,
                    &self.scene.fixed,
                    &forces,
                    &self.scene.gas,
                    inertia,
                    &self.omega,
                )?;
                self.omega = r.omega;
                Ok(r.velocities)
            }
            Some(h) => {
                let inertia = Inertia { coefficient: c, velocities: &self.vel };
                h.solve_implicit(&self.pos, &self.scene.fixed, &forces, &self.scene.gas, inertia, &mut self.solver)
            }
            None => {
                let (gas, cell) = (self.scene.gas, self.cell);
                Ok(forces
                    .iter()
                    .zip(&self.pos)
                    .zip(&self.vel)
                    .map(|((f, p), u)| {
                        let g = gas.velocity(p[0], &cell);
                        [(f[0] + c * u[0]) / (1.0 + c), g + (f[1] + c * (u[1] - g)) / (1.0 + c)]
                    })
                    .collect())
            }
        }
    }

    fn update_terminal_velocities(&mut self) -> Result<()> {
        let mut state = std::mem::take(&mut self.solver);
        let forces = self.forces()?;
        self.forces.applied = mean_z(&forces);
        if let (Some(h), true) = (&self.hydro, self.scene.fidelity.rotation) {
            let r = h.solve_rotating(&self.pos, &self.scene.fixed, &forces, &self.scene.gas)?;
            (self.u0, self.omega0) = (r.velocities, r.omega);
            self.solver = state;
            return Ok(());
        }
        let u0 = self.terminal(&forces, &mut state);
        self.solver = state;
        self.u0 = u0?;
        Ok(())
    }

    /// What the hydrodynamics runs: the far field (`auto` may have chosen it by the bed's size,
    /// `HydroConfig::for_size`) and the solver its size takes; `None` when free-draining.
    pub fn hydro_choice(&self) -> Option<HydroChoice> {
        self.hydro.as_ref().map(|h| HydroChoice {
            far_field: h.config().far_field.label(),
            // rotating spheres are always solved densely (`Hydro::solve_rotating`)
            solver: match !self.scene.fidelity.rotation && h.is_iterative(self.pos.len() + self.scene.fixed.len()) {
                true => "iterative",
                false => "direct",
            },
        })
    }

    /// The mean vertical forces per sphere over the last step (zero before the first).
    pub fn bed_forces(&self) -> BedForces {
        self.forces
    }

    /// Which solver gave the last terminal velocities and, when iterative, its iterations
    /// and residual (`None` before the first step and without hydrodynamics).
    pub fn solve_info(&self) -> Option<SolveInfo> {
        self.solver.last
    }

    /// The gas drag on the bed as it stands over the bed's weight
    /// (docs/MODEL.md §Fluidization curve): the mean over the mobile spheres of the vertical
    /// force R_mm U0 − F the gas exerts on them held at rest in the current configuration
    /// (= R_mm u∞ + R_mf u∞, eq 52), each sphere's weight being 1. One resistance matrix:
    /// callers sample it, not every step.
    pub fn gas_drag(&self) -> Result<f64> {
        let forces = self.forces()?;
        let u0 = self.terminal(&forces, &mut self.solver.clone())?;
        let r = self.mobile_resistance()?;
        let nm = 2 * self.pos.len();
        let u0: Vec<f64> = u0.iter().flat_map(|a| *a).collect();
        let lift: f64 = (0..self.pos.len())
            .map(|i| {
                let row = &r[(2 * i + 1) * nm..(2 * i + 2) * nm];
                row.iter().zip(&u0).map(|(a, b)| a * b).sum::<f64>() - forces[i][1]
            })
            .sum();
        Ok(lift / self.pos.len().max(1) as f64)
    }

    /// R_mm for the exponential and RK4 steppers (identity when free-draining).
    fn mobile_resistance(&self) -> Result<Vec<f64>> {
        crate::hydro::resistance::dense_fits(self.pos.len() + self.scene.fixed.len())?;
        let nm = 2 * self.pos.len();
        match &self.hydro {
            None => Ok((0..nm * nm).map(|k| if k / nm == k % nm { 1.0 } else { 0.0 }).collect()),
            Some(h) => {
                let r = h.resistance_matrix(&self.pos, &self.scene.fixed)?;
                let n = nm + 2 * self.scene.fixed.len();
                Ok((0..nm).flat_map(|i| r[i * n..i * n + nm].to_vec()).collect())
            }
        }
    }

    /// The rotating terminal velocities (U0, ω0) and the FT R_mm they were solved with (3N × 3N
    /// over (U_x, U_z, ω) per mobile sphere; docs/MODEL.md §Rotation), for the exponential and
    /// RK4 steppers; free-draining, R = diag(1, 1, 4/3) and ω0 = 0.
    fn update_rotating_terminal_velocities(&mut self) -> Result<Vec<f64>> {
        let Some(h) = self.hydro.clone() else {
            self.update_terminal_velocities()?;
            let nm = 3 * self.pos.len();
            return Ok((0..nm * nm)
                .map(|k| match (k / nm == k % nm, k % 3) {
                    (true, 2) => 4.0 / 3.0,
                    (true, _) => 1.0,
                    _ => 0.0,
                })
                .collect());
        };
        let forces = self.forces()?;
        self.forces.applied = mean_z(&forces);
        let (r, rmm) = h.solve_rotating_with_resistance(&self.pos, &self.scene.fixed, &forces, &self.scene.gas)?;
        (self.u0, self.omega0) = (r.velocities, r.omega);
        Ok(rmm)
    }

    /// Advances one time step; on any error the state is left as it was before the step.
    pub fn step(&mut self) -> Result<()> {
        let (pos0, vel0, u00, solver0) = (self.pos.clone(), self.vel.clone(), self.u0.clone(), self.solver.clone());
        let (forces0, omega0, omega00) = (self.forces, self.omega.clone(), self.omega0.clone());
        let angle0 = self.angle.clone();
        let result = self.try_step(&pos0);
        if let Err(e) = result {
            (self.pos, self.vel, self.u0, self.solver, self.forces) = (pos0, vel0, u00, solver0, forces0);
            (self.omega, self.omega0, self.angle) = (omega0, omega00, angle0);
            return Err(match e {
                Error::BlowUp { message, .. } => Error::BlowUp { step: self.step, message },
                other => other,
            });
        }
        self.step += 1;
        self.t = self.origin.0 + (self.step as i64 - self.origin.1) as f64 * self.scene.dt;
        Ok(())
    }

    fn try_step(&mut self, before: &[[f64; 2]]) -> Result<()> {
        let (h, st) = (self.scene.dt, self.scene.st);
        let start = mean_z(&self.vel);
        match self.scene.fidelity.stepper {
            Stepper::ThesisExponential => {
                self.update_terminal_velocities()?;
                integrate::thesis_exponential(&mut self.pos, &mut self.vel, &self.u0, h, st);
                if self.scene.fidelity.rotation {
                    integrate::thesis_rotation(&mut self.omega, &self.omega0, h, st);
                }
            }
            Stepper::BackwardEuler => {
                self.u0 = self.backward_euler_velocities(st / h)?;
                self.vel.clone_from(&self.u0);
                for (x, u) in self.pos.iter_mut().zip(&self.vel) {
                    x[0] += h * u[0];
                    x[1] += h * u[1];
                }
            }
            stepper if self.scene.fidelity.rotation => {
                let r = self.update_rotating_terminal_velocities()?;
                let f = match stepper {
                    Stepper::Exponential => integrate::exponential_relaxation,
                    _ => integrate::rk4_relaxation,
                };
                let pack = |u: &[[f64; 2]], w: &[f64]| -> Vec<f64> {
                    u.iter().zip(w).flat_map(|(u, w)| [u[0], u[1], *w]).collect()
                };
                let mut v = pack(&self.vel, &self.omega);
                let mass = integrate::ft_masses(self.pos.len(), st);
                let moved = f(&mut v, &pack(&self.u0, &self.omega0), &r, &mass, h)?;
                for (i, x) in self.pos.iter_mut().enumerate() {
                    self.vel[i] = [v[3 * i], v[3 * i + 1]];
                    self.omega[i] = v[3 * i + 2];
                    x[0] += moved[3 * i];
                    x[1] += moved[3 * i + 1];
                }
            }
            stepper => {
                self.update_terminal_velocities()?;
                let r = self.mobile_resistance()?;
                let f = if stepper == Stepper::Exponential { integrate::exponential } else { integrate::rk4 };
                f(&mut self.pos, &mut self.vel, &self.u0, &r, h, st)?;
            }
        }
        if self.scene.fidelity.rotation {
            for (a, w) in self.angle.iter_mut().zip(&self.omega) {
                *a = (*a + h * w).rem_euclid(std::f64::consts::TAU);
            }
        }
        let stepped = mean_z(&self.vel);
        let films = self.distributor_films(before, h)?;
        collisions::resolve(&self.cell, &mut self.pos, &mut self.vel, &self.scene.fixed, before);
        self.forces.hydrodynamic = st * (stepped - start) / h - self.forces.applied - films;
        self.forces.contact = st * (mean_z(&self.vel) - stepped) / h + films;
        if let Some(i) = self.vel.iter().zip(&self.pos).position(|(v, p)| {
            !(v[0].is_finite() && v[1].is_finite() && p[0].is_finite() && p[1].is_finite())
                || v[0].hypot(v[1]) > BLOW_UP_SPEED
        }) {
            return Err(Error::BlowUp { step: 0, message: format!("sphere {i} reached velocity {:?}", self.vel[i]) });
        }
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

/// The mean vertical component of per-sphere vectors (0 for none).
fn mean_z(v: &[[f64; 2]]) -> f64 {
    v.iter().map(|a| a[1]).sum::<f64>() / v.len().max(1) as f64
}
