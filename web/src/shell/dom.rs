//! Small DOM helpers: every lookup returns an Option and every JS call's Result is handled, so
//! a missing element degrades the page instead of panicking across the wasm boundary.
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, Event, EventTarget, HtmlInputElement, HtmlSelectElement};

pub fn document() -> Option<Document> {
    web_sys::window()?.document()
}

pub fn by_id(id: &str) -> Option<Element> {
    document()?.get_element_by_id(id)
}

pub fn input(id: &str) -> Option<HtmlInputElement> {
    by_id(id)?.dyn_into().ok()
}

pub fn select(id: &str) -> Option<HtmlSelectElement> {
    by_id(id)?.dyn_into().ok()
}

pub fn set_text(id: &str, text: &str) {
    if let Some(el) = by_id(id) {
        if el.text_content().as_deref() != Some(text) {
            el.set_text_content(Some(text));
        }
    }
}

/// Whether a checkbox is ticked (false when missing).
pub fn checked(id: &str) -> bool {
    input(id).is_some_and(|i| i.checked())
}

pub fn set_hidden(id: &str, hidden: bool) {
    if let Some(el) = by_id(id) {
        let _ = if hidden { el.set_attribute("hidden", "") } else { el.remove_attribute("hidden") };
    }
}

pub fn set_disabled(id: &str, disabled: bool) {
    if let Some(el) = by_id(id) {
        let _ = if disabled { el.set_attribute("disabled", "") } else { el.remove_attribute("disabled") };
    }
}

/// Calls `f` on every `event` of `target`, for the page's lifetime.
pub fn listen(target: &EventTarget, event: &str, f: impl FnMut(Event) + 'static) {
    let cb = Closure::<dyn FnMut(Event)>::new(f);
    let _ = target.add_event_listener_with_callback(event, cb.as_ref().unchecked_ref());
    cb.forget();
}

pub fn listen_id(id: &str, event: &str, f: impl FnMut(Event) + 'static) {
    if let Some(el) = by_id(id) {
        listen(&el, event, f);
    }
}

/// A new element with attributes and optional text.
pub fn element(tag: &str, attrs: &[(&str, &str)], text: Option<&str>) -> Option<Element> {
    let el = document()?.create_element(tag).ok()?;
    for (k, v) in attrs {
        el.set_attribute(k, v).ok()?;
    }
    if let Some(t) = text {
        el.set_text_content(Some(t));
    }
    Some(el)
}

/// Appends `child` to `parent`, ignoring failure.
pub fn append(parent: &Element, child: &Element) {
    let _ = parent.append_child(child);
}
