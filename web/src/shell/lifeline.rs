//! A worker's lifeline (wasm only): the worker holds a Web Lock named after itself for as long as
//! it lives and says Ready only once it holds it; the page then asks for the same lock, which the
//! browser grants only when the worker is gone (terminated, crashed, killed for memory). So the
//! page learns of a lost worker at once, without timeouts that a long step would trip. Where
//! `navigator.locks` is missing, a worker is only known lost by its `error` event.
use js_sys::{Function, Promise, Reflect};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// `navigator.locks.request(name, callback)`; false where Web Locks are missing.
fn request(name: &str, callback: &JsValue) -> bool {
    let locks = Reflect::get(&js_sys::global(), &"navigator".into())
        .and_then(|n| Reflect::get(&n, &"locks".into()))
        .ok()
        .filter(|l| l.is_object());
    let Some(locks) = locks else { return false };
    let Ok(request) = Reflect::get(&locks, &"request".into()).and_then(|r| r.dyn_into::<Function>()) else {
        return false;
    };
    request.call2(&locks, &name.into(), callback).is_ok()
}

/// In the worker: holds lock `name` until the worker ends, calling `held` once it does. Returns
/// false (and never calls `held`) where there are no Web Locks or no name.
pub fn hold(name: &str, held: impl FnOnce() + 'static) -> bool {
    if name.is_empty() {
        return false;
    }
    let callback = Closure::once_into_js(move |_lock: JsValue| -> Promise {
        held();
        Promise::new(&mut |_, _| {}) // never settles: the lock goes with the worker
    });
    request(name, &callback)
}

/// On the page: calls `lost` once the worker holding lock `name` is gone.
pub fn watch(name: &str, lost: impl FnOnce() + 'static) {
    let callback = Closure::once_into_js(move |_lock: JsValue| lost());
    request(name, &callback);
}

/// A name no other worker of this origin has (locks are shared by the origin's tabs).
pub fn unique_name(role: &str) -> String {
    format!("stokesbed-{role}-{}-{}", js_sys::Date::now(), (js_sys::Math::random() * 1e12) as u64)
}
