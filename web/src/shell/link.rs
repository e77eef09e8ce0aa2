//! The page's end of a worker (wasm only): starts the module worker, holds messages until it is
//! Ready (`mailbox::Outbox`), and turns what it posts into page events: the main run's worker,
//! and the sweep workers (the same worker script, each its own wasm instance, numbered). A worker
//! that goes away unasked is reported as `WorkerLost` (`crate::shell::lifeline`).
use crate::page::mailbox::Outbox;
use crate::page::{Event, Frame};
use crate::shared::protocol::FromWorker;
use crate::shell::lifeline;
use js_sys::{Float32Array, Reflect};
use std::cell::Cell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

/// trunk's loader shim of the worker binary.
const WORKER_SCRIPT: &str = "./worker_loader.js";

/// Which worker a link is to: the main run's, a numbered sweep worker, or run B of a comparison.
#[derive(Clone, Copy)]
enum Role {
    Main,
    Sweep(usize),
    Compare,
}

pub struct Link {
    worker: Worker,
    outbox: Outbox,
    /// The worker's name, which is also the name of its lifeline lock.
    name: String,
    /// Called once the worker is gone, unless the page stopped it (`closing`).
    on_lost: Option<Box<dyn FnOnce()>>,
    closing: Rc<Cell<bool>>,
}

impl Link {
    /// Starts the main worker; everything it posts reaches `dispatch` as an [`Event`].
    pub fn start(dispatch: fn(Event)) -> Result<Link, JsValue> {
        Link::start_as(dispatch, Role::Main)
    }

    /// Starts sweep worker `worker`: its messages reach `dispatch` as `SweepWorker` events.
    pub fn start_sweep(dispatch: fn(Event), worker: usize) -> Result<Link, JsValue> {
        Link::start_as(dispatch, Role::Sweep(worker))
    }

    /// Starts the worker of a comparison's run B: its posts reach `dispatch` as `Compare…` events.
    pub fn start_compare(dispatch: fn(Event)) -> Result<Link, JsValue> {
        Link::start_as(dispatch, Role::Compare)
    }

    fn start_as(dispatch: fn(Event), role: Role) -> Result<Link, JsValue> {
        let options = WorkerOptions::new();
        options.set_type(WorkerType::Module);
        let name = lifeline::unique_name(match role {
            Role::Main => "main",
            Role::Sweep(_) => "sweep",
            Role::Compare => "compare",
        });
        options.set_name(&name);
        let worker = Worker::new_with_options(WORKER_SCRIPT, &options)?;
        let tag = move |e: Event| match (role, e) {
            (Role::Main, e) => e,
            (Role::Sweep(worker), Event::Worker(message)) => Event::SweepWorker { worker, message },
            (Role::Sweep(worker), Event::WorkerGarbled(message) | Event::WorkerFailed(message)) => {
                Event::SweepWorkerFailed { worker, message }
            }
            (Role::Sweep(worker), Event::WorkerLost) => {
                Event::SweepWorkerFailed { worker, message: "the worker stopped".into() }
            }
            (Role::Sweep(worker), _) => {
                Event::SweepWorkerFailed { worker, message: "a frame from a sweep worker".into() }
            }
            (Role::Compare, Event::Frame(frame)) => Event::CompareFrame(frame),
            (Role::Compare, Event::Worker(message)) => Event::CompareWorker(message),
            (Role::Compare, Event::WorkerGarbled(message) | Event::WorkerFailed(message)) => {
                Event::CompareFailed(message)
            }
            (Role::Compare, Event::WorkerLost) => Event::CompareFailed("the worker stopped".into()),
            (Role::Compare, other) => other,
        };
        let onmessage =
            Closure::<dyn FnMut(MessageEvent)>::new(move |e: MessageEvent| dispatch(tag(event_of(&e.data()))));
        worker.set_onmessage(Some(onmessage.as_ref().unchecked_ref()));
        onmessage.forget();
        let onerror = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new(move |e: web_sys::ErrorEvent| {
            e.prevent_default();
            dispatch(tag(Event::WorkerFailed(e.message())));
        });
        worker.set_onerror(Some(onerror.as_ref().unchecked_ref()));
        onerror.forget();
        let closing = Rc::new(Cell::new(false));
        let stopped = closing.clone();
        let on_lost: Box<dyn FnOnce()> = Box::new(move || {
            if !stopped.get() {
                dispatch(tag(Event::WorkerLost));
            }
        });
        Ok(Link { worker, outbox: Outbox::default(), name, on_lost: Some(on_lost), closing })
    }

    /// Posts `text`, or holds it until the worker is Ready.
    pub fn post(&mut self, text: String) {
        if let Some(text) = self.outbox.send(text) {
            self.post_now(&text);
        }
    }

    /// The worker said Ready (it holds its lifeline now): posts what was held, and watches it.
    pub fn ready(&mut self) {
        for text in self.outbox.ready() {
            self.post_now(&text);
        }
        if let Some(lost) = self.on_lost.take() {
            lifeline::watch(&self.name, lost);
        }
    }

    /// Stops the worker at once (a sweep's Cancel, the end of a comparison).
    pub fn terminate(&self) {
        self.closing.set(true);
        self.worker.terminate();
    }

    /// Fault injection for the tests (`window.stokesbedKillWorker`): the worker ends as a crash
    /// would end it, without the page being told; the lifeline reports it lost.
    pub fn kill(&self) {
        self.worker.terminate();
    }

    fn post_now(&self, text: &str) {
        if let Err(e) = self.worker.post_message(&text.into()) {
            web_sys::console::error_2(&"stokesbed: postMessage to the worker failed".into(), &e);
        }
    }
}

/// A worker message as a page event: the JSON header, and for frames the transferred arrays.
fn event_of(data: &JsValue) -> Event {
    let header = Reflect::get(data, &"header".into()).ok().and_then(|h| h.as_string()).unwrap_or_default();
    let array = |name: &str| {
        Reflect::get(data, &name.into())
            .ok()
            .and_then(|p| p.dyn_into::<Float32Array>().ok())
            .map(|a| a.to_vec())
            .unwrap_or_default()
    };
    match FromWorker::parse(&header) {
        Ok(FromWorker::Frame(header)) => Event::Frame(Box::new(Frame {
            header: *header,
            positions: array("positions"),
            velocities: array("velocities"),
        })),
        Ok(msg) => Event::Worker(msg),
        Err(e) => Event::WorkerGarbled(e),
    }
}
