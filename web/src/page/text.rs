//! The page's sentences: the status line, the applied parameters, the performance line, the
//! fidelity panel and the cost table, all from the `Page` (so they are tested natively).
use super::Page;
use crate::page::controls::fmt;
use crate::page::fidelity;
use crate::shared::protocol::{BenchScope, Params};
use stokesbed::hydro::resistance::SolveInfo;
use stokesbed::scene::{FarField, Gas};
use stokesbed::study::{Cost, COST_SCENE, COST_STEPS, COST_WARMUP};

impl Page {
    /// `t = … · N steps/s · running`, then the last error or notice.
    pub fn status_text(&self) -> String {
        let mut text = match &self.frame {
            Some(f) => format!(
                "t = {:.2} · {:.0} steps/s · {}",
                f.header.t,
                f.header.steps_per_second,
                if self.running { "running" } else { "paused" }
            ),
            None => "loading the worker…".to_string(),
        };
        if let Some(e) = &self.error {
            text.push_str(&format!(" · error: {e}"));
        } else if let Some(n) = &self.notice {
            text.push_str(&format!(" · {n}"));
        }
        text
    }

    /// The label of the play button.
    pub fn play_label(&self) -> &'static str {
        if self.running {
            "Pause"
        } else {
            "Play"
        }
    }

    /// What the worker runs with (its echo in the last frame).
    pub fn params_text(&self) -> String {
        let Some(f) = &self.frame else { return String::new() };
        params_text(&f.header.params)
    }

    /// Speed and fidelity of the last frame.
    pub fn perf_text(&self) -> String {
        let Some(f) = &self.frame else { return String::new() };
        let (h, p) = (&f.header, &f.header.params);
        let mut far = match p.far_field {
            FarField::Table { spacing } => format!("tabulated far field (spacing {spacing})"),
            FarField::Direct { tolerance } => format!("direct Ewald (tolerance {tolerance:e})"),
            FarField::Spectral { tolerance } => format!("spectral Ewald (tolerance {tolerance:e})"),
        };
        if let Some(used) = h.far_field_used.as_ref().filter(|u| **u != p.far_field.label()) {
            far = format!("far field {used} (chosen by the auto solver for {} spheres)", h.n_mobile + h.n_fixed);
        }
        let solver = match h.solver {
            Some(SolveInfo::Direct) => ", direct solve".to_string(),
            Some(SolveInfo::Iterative { iterations, residual }) => {
                format!(", iterative solve ({iterations} iterations, residual {residual:.1e})")
            }
            None => String::new(),
        };
        let memory = match (h.memory, crate::shared::memory::wasm_bytes()) {
            (Some(worker), Some(page)) => {
                format!(
                    " · memory: worker {}, page {}",
                    crate::shared::memory::megabytes(worker),
                    crate::shared::memory::megabytes(page)
                )
            }
            _ => String::new(),
        };
        format!(
            "{:.0} steps/s · {:.3} ms/step (worker) · page stats {:.1} ms/frame · fidelity: {}, {far}, {}, dt {}{solver}{memory}",
            h.steps_per_second,
            h.ms_per_step,
            self.observe_ms,
            p.hydrodynamics.name(),
            p.stepper.name(),
            fmt(p.dt)
        )
    }

    /// The fidelity panel: the study's measured error and cost of the selected setting and this
    /// browser's cost if measured; and a warning when the stepper will be refused.
    pub fn fidelity_text(&self) -> (String, Option<String>) {
        let f = &self.scene.fidelity;
        let text = match fidelity::study() {
            Ok(study) => fidelity::summary(study, f, self.scene.dt, &self.costs),
            Err(e) => e,
        };
        (text, fidelity::stepper_warning(f, self.scene.dt, self.scene.st))
    }

    /// The wasm cost table ("Measure cost here").
    pub fn costs_text(&self) -> String {
        let mut text = format!("{}\n", Cost::HEADER);
        for c in &self.costs {
            text += &format!("{}\n", c.line());
        }
        text += &match self.costs_done {
            Some(true) => format!(
                "{COST_SCENE} preset, {COST_WARMUP} warm-up + {COST_STEPS} timed steps per setting, wasm in this browser"
            ),
            Some(false) => "measuring every studied setting in the worker…".to_string(),
            None => "wasm cost of every studied setting in this browser: not measured yet".to_string(),
        };
        text
    }

    /// The benchmark box.
    pub fn bench_text(&self) -> String {
        match &self.bench {
            Some(t) => t.clone(),
            None => match self.bench_scope {
                BenchScope::Stages => "running the benchmark in the worker (N = 25 … 400 + 5)…".to_string(),
                BenchScope::Large => {
                    "running the benchmark in the worker (N = 25 … 400 + 5, then 1000 and 4000)…".to_string()
                }
                BenchScope::Curves => format!(
                    "timing the cost-against-N curves in the worker ({} points, about a minute)…",
                    stokesbed::bench::large::curve_plan().len()
                ),
            },
        }
    }
}

/// The applied parameters in one line.
pub fn params_text(p: &Params) -> String {
    let gas = match p.gas {
        Gas::None => "no gas".to_string(),
        Gas::Uniform { u } => format!("u* {}", fmt(u)),
        Gas::Spout { u, width } => format!("u* {} · spout {}", fmt(u), fmt(width)),
    };
    let cohesion = match &p.cohesion {
        None => "cohesion off".to_string(),
        Some(c) => format!(
            "cohesion m {} n {} S_F0 {} F_max {}{}",
            fmt(c.m),
            fmt(c.n),
            fmt(c.s_f0),
            fmt(c.f_max),
            if c.y_images { " with y-images" } else { "" }
        ),
    };
    format!(
        "{} · St {} · dt {} · {gas} · {cohesion} · {} · {} · {} · cutoff {} · seed {} · {} steps/frame",
        p.name,
        fmt(p.st),
        fmt(p.dt),
        p.hydrodynamics.name(),
        p.stepper.name(),
        p.far_field.label(),
        fmt(p.lubrication_cutoff),
        p.seed,
        p.steps_per_frame
    )
}
