//! The module web worker: hands each message to the `Engine` with this worker's clock, posts what
//! it answers (frames with transferred Float32Arrays), survives panics, holds its lifeline.
#[cfg(target_arch = "wasm32")]
mod imp {
    use js_sys::{Array, Float32Array, Object, Reflect};
    use std::cell::RefCell;
    use stokesbed::Simulation;
    use stokesbed_web::shared::protocol::{ErrorCode, FromWorker, PROTOCOL_VERSION};
    use stokesbed_web::worker::engine::{Engine, Outgoing};
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{DedicatedWorkerGlobalScope, MessageEvent};

    thread_local! {
        /// Taken out while a message is handled: a trap inside leaves it empty, never borrowed.
        static ENGINE: RefCell<Option<Engine>> = const { RefCell::new(None) };
        /// The state after the last message that completed, to resume from after a crash.
        static LAST_GOOD: RefCell<Option<Simulation>> = const { RefCell::new(None) };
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

    fn error(code: ErrorCode, message: impl Into<String>) {
        post(Outgoing::Message(FromWorker::error(code, message)));
    }

    /// The engine out of its slot; after a crash, one rebuilt paused from the last good state.
    fn take_engine() -> Engine {
        if let Some(engine) = ENGINE.with(|e| e.borrow_mut().take()) {
            return engine;
        }
        match LAST_GOOD.with(|g| g.borrow().clone()) {
            Some(sim) => {
                error(ErrorCode::Recovered, "the worker recovered from a crash; paused at the last good state");
                Engine::recovered(sim)
            }
            None => Engine::default(),
        }
    }

    fn handle(text: &str) {
        let mut engine = take_engine();
        engine.handle_text(text, &now, &mut post);
        LAST_GOOD.with(|g| *g.borrow_mut() = engine.simulation().cloned());
        ENGINE.with(|e| *e.borrow_mut() = Some(engine));
    }

    pub fn start() {
        std::panic::set_hook(Box::new(|info| {
            let message = format!("panic in the worker: {info}");
            web_sys::console::error_1(&message.clone().into());
            error(ErrorCode::Panic, message);
        }));
        let onmessage = Closure::<dyn FnMut(MessageEvent)>::new(|event: MessageEvent| match event.data().as_string() {
            Some(text) => handle(&text),
            None => error(ErrorCode::BadMessage, "malformed message: expected a JSON string"),
        });
        scope().set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        onmessage.forget();
        // Ready once the lifeline is held, so the page's watch of it cannot come first.
        let ready = || post(Outgoing::Message(FromWorker::Ready { version: PROTOCOL_VERSION }));
        if !stokesbed_web::shell::lifeline::hold(&scope().name(), ready) {
            ready();
        }
    }
}

fn main() {
    #[cfg(target_arch = "wasm32")]
    imp::start();
}
