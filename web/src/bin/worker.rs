//! The module web worker: owns the `Engine`, answers the page, survives panics.
#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::{Array, Float32Array, Object, Reflect};
    use std::cell::RefCell;
    use stokesbed::Simulation;
    use stokesbed_web::engine::{Engine, Outgoing};
    use stokesbed_web::protocol::{FromWorker, ToWorker, PROTOCOL_VERSION};
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

    /// Window over which steps per second are counted.
    const SPS_WINDOW_MS: f64 = 500.0;

    thread_local! {
        /// Taken out while a message is handled: a trap inside leaves it empty, never borrowed.
        static ENGINE: RefCell<Option<Engine>> = const { RefCell::new(None) };
        /// The state after the last message that completed, to resume from after a crash.
        static LAST_GOOD: RefCell<Option<Simulation>> = const { RefCell::new(None) };
        /// Window start, steps in the window, and ms spent stepping in it.
        static CLOCK: RefCell<(f64, u64, f64)> = const { RefCell::new((0.0, 0, 0.0)) };
    }

    fn scope() -> DedicatedWorkerGlobalScope {
        js_sys::global().unchecked_into()
    }

    /// performance.now() (sub-millisecond), or Date.now() where it is missing.
    fn now() -> f64 {
        Reflect::get(&js_sys::global(), &"performance".into())
            .ok()
            .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
            .map_or_else(js_sys::Date::now, |p| p.now())
    }

    fn post(out: Outgoing) {
        let scope = scope();
        let msg = Object::new();
        let result = match out {
            Outgoing::Message(m) => {
                let _ = Reflect::set(&msg, &"header".into(), &m.to_json().into());
                scope.post_message(&msg)
            }
            Outgoing::Frame(header, positions, velocities) => {
                let p = Float32Array::from(positions.as_slice());
                let v = Float32Array::from(velocities.as_slice());
                let _ = Reflect::set(&msg, &"header".into(), &FromWorker::Frame(header).to_json().into());
                let _ = Reflect::set(&msg, &"positions".into(), &p);
                let _ = Reflect::set(&msg, &"velocities".into(), &v);
                scope.post_message_with_transfer(&msg, &Array::of2(&p.buffer(), &v.buffer()))
            }
        };
        if let Err(e) = result {
            web_sys::console::error_2(&"stokesbed worker: postMessage failed".into(), &e);
        }
    }

    /// Runs `stokesbed::bench` with this worker's clock and formats the table.
    fn bench(repeats: u32) -> Outgoing {
        let mut text =
            String::from("  N+Nf  direct_ms  table_ms  lub_ms  fact_ms  solve_ms  total_ms  naive_ms  Mflop  GF/s\n");
        let result = stokesbed::bench::run(repeats.clamp(1, 50) as usize, 1, &now, &mut |r| {
            text.push_str(&format!(
                "{:>4}+{:<2} {:>9.2} {:>9.3} {:>7.3} {:>8.3} {:>9.3} {:>9.3} {:>9.2} {:>6.1} {:>5.1}\n",
                r.mobile,
                r.fixed,
                r.far_field_direct_ms,
                r.far_field_table_ms,
                r.lubrication_ms,
                r.factorisation_ms,
                r.solve_ms,
                r.total_ms,
                r.naive_total_ms,
                r.dense_mflop,
                r.dense_gflops
            ));
        });
        match result {
            Ok(report) => {
                text.push_str(&format!("peak (single-thread faer matmul, wasm): {:.1} GFLOP/s\n", report.peak_gflops));
                Outgoing::Message(FromWorker::Bench { text })
            }
            Err(e) => Outgoing::Message(FromWorker::Error { code: e.code().into(), message: e.to_string() }),
        }
    }

    /// Runs `stokesbed::study::cost` with this worker's clock, posting each finished setting.
    fn cost(steps: u32) -> Outgoing {
        let scene = match stokesbed::Scene::preset(stokesbed::study::COST_SCENE) {
            Ok(s) => s,
            Err(e) => return Outgoing::Message(FromWorker::Error { code: e.code().into(), message: e.to_string() }),
        };
        let settings = stokesbed::study::settings();
        let mut rows = Vec::new();
        let steps = steps.clamp(1, 1000) as usize;
        let all = stokesbed::study::cost(&scene, &settings, stokesbed::study::COST_WARMUP, steps, &now, &mut |c| {
            rows.push(c.clone());
            if rows.len() < settings.len() {
                post(Outgoing::Message(FromWorker::Cost { rows: rows.clone(), done: false }));
            }
        });
        Outgoing::Message(FromWorker::Cost { rows: all, done: true })
    }

    fn handle(text: &str) {
        match ToWorker::parse(text) {
            Ok(ToWorker::Bench { repeats }) => post(bench(repeats)),
            Ok(ToWorker::Cost { steps }) => post(cost(steps)),
            _ => {}
        }
        let mut engine = match ENGINE.with(|e| e.borrow_mut().take()) {
            Some(engine) => engine,
            None => match LAST_GOOD.with(|g| g.borrow().clone()) {
                Some(sim) => {
                    post(Outgoing::Message(FromWorker::Error {
                        code: "recovered".into(),
                        message: "the worker recovered from a crash; paused at the last good state".into(),
                    }));
                    Engine::recovered(sim)
                }
                None => Engine::default(),
            },
        };
        let steps_before = engine.simulation().map_or(0, |s| s.steps());
        let started = now();
        let outgoing = engine.handle_text(text);
        let busy = now() - started;
        let steps_after = engine.simulation().map_or(0, |s| s.steps());
        CLOCK.with(|c| {
            let mut c = c.borrow_mut();
            let t = now();
            let steps = steps_after.saturating_sub(steps_before);
            c.1 += steps;
            if steps > 0 {
                c.2 += busy;
            }
            if !engine.running() {
                engine.steps_per_second = 0.0;
                if c.1 > 0 {
                    engine.ms_per_step = c.2 / c.1 as f64;
                }
                *c = (t, 0, 0.0);
            } else if t - c.0 >= SPS_WINDOW_MS {
                engine.steps_per_second = c.1 as f64 * 1000.0 / (t - c.0);
                if c.1 > 0 {
                    engine.ms_per_step = c.2 / c.1 as f64;
                }
                *c = (t, 0, 0.0);
            }
        });
        LAST_GOOD.with(|g| *g.borrow_mut() = engine.simulation().cloned());
        ENGINE.with(|e| *e.borrow_mut() = Some(engine));
        for out in outgoing {
            post(out);
        }
    }

    pub fn start() {
        std::panic::set_hook(Box::new(|info| {
            let message = format!("panic in the worker: {info}");
            web_sys::console::error_1(&message.clone().into());
            post(Outgoing::Message(FromWorker::Error { code: "panic".into(), message }));
        }));
        let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(|event: MessageEvent| match event.data().as_string() {
            Some(text) => handle(&text),
            None => post(Outgoing::Message(FromWorker::Error {
                code: "bad-message".into(),
                message: "malformed message: expected a JSON string".into(),
            })),
        });
        scope().set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        onmessage.forget();
        post(Outgoing::Message(FromWorker::Ready { version: PROTOCOL_VERSION }));
    }
}

fn main() {
    #[cfg(target_arch = "wasm32")]
    imp::start();
}
