//! Downloads: text files through a Blob URL, canvases as PNG data URLs; the plots are stacked
//! into one PNG. Each download is also recorded in `window.stokesbedLastExport` for tests.
use crate::shell::dom::{by_id, document};
use js_sys::{Array, Object, Reflect};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{Blob, BlobPropertyBag, CanvasRenderingContext2d, HtmlAnchorElement, HtmlCanvasElement, Url};

fn record(name: &str, size: usize, head: &str) {
    let Some(w) = web_sys::window() else { return };
    let o = Object::new();
    let _ = Reflect::set(&o, &"name".into(), &name.into());
    let _ = Reflect::set(&o, &"size".into(), &(size as f64).into());
    let _ = Reflect::set(&o, &"head".into(), &head.into());
    let _ = Reflect::set(&w, &"stokesbedLastExport".into(), &o);
}

fn click_link(name: &str, href: &str) -> Result<(), JsValue> {
    let a: HtmlAnchorElement = document().ok_or("no document")?.create_element("a")?.dyn_into()?;
    a.set_href(href);
    a.set_download(name);
    a.click();
    Ok(())
}

/// Saves `text` as a file named `name`.
pub fn download_text(name: &str, mime: &str, text: &str) -> Result<(), String> {
    let parts = Array::of1(&text.into());
    let options = BlobPropertyBag::new();
    options.set_type(mime);
    let blob = Blob::new_with_str_sequence_and_options(&parts, &options).map_err(js_error)?;
    let url = Url::create_object_url_with_blob(&blob).map_err(js_error)?;
    click_link(name, &url).map_err(js_error)?;
    record(name, text.len(), &text.chars().take(200).collect::<String>());
    // Revoke later: the download reads the Blob asynchronously.
    let revoke = Closure::once_into_js(move || {
        let _ = Url::revoke_object_url(&url);
    });
    if let Some(w) = web_sys::window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 10_000);
    }
    Ok(())
}

fn canvas(id: &str) -> Option<HtmlCanvasElement> {
    by_id(id)?.dyn_into().ok()
}

/// Saves a canvas as PNG.
pub fn download_canvas(name: &str, id: &str) -> Result<(), String> {
    let c = canvas(id).ok_or_else(|| format!("no canvas #{id}"))?;
    save_png(name, &c)
}

fn save_png(name: &str, c: &HtmlCanvasElement) -> Result<(), String> {
    let url = c.to_data_url_with_type("image/png").map_err(js_error)?;
    click_link(name, &url).map_err(js_error)?;
    record(name, url.len(), &url.chars().take(40).collect::<String>());
    Ok(())
}

/// Stacks the given canvases (the visible plots) into one PNG.
pub fn download_stacked(name: &str, ids: &[&str]) -> Result<(), String> {
    let parts: Vec<HtmlCanvasElement> = ids.iter().filter_map(|id| canvas(id)).collect();
    if parts.is_empty() {
        return Err("no plot is shown".into());
    }
    let width = parts.iter().map(|c| c.width()).max().unwrap_or(1);
    let height: u32 = parts.iter().map(|c| c.height()).sum();
    let out: HtmlCanvasElement = document()
        .ok_or("no document")?
        .create_element("canvas")
        .map_err(js_error)?
        .dyn_into()
        .map_err(|_| "not a canvas")?;
    out.set_width(width);
    out.set_height(height);
    let ctx: CanvasRenderingContext2d = out
        .get_context("2d")
        .map_err(js_error)?
        .ok_or("no 2-D context")?
        .dyn_into()
        .map_err(|_| "not a 2-D context")?;
    ctx.set_fill_style_str("#ffffff");
    ctx.fill_rect(0.0, 0.0, width as f64, height as f64);
    let mut y = 0.0;
    for c in &parts {
        ctx.draw_image_with_html_canvas_element(c, 0.0, y).map_err(js_error)?;
        y += c.height() as f64;
    }
    save_png(name, &out)
}

/// The summary page: each `data-canvas="ID"` image gets that canvas's PNG, the link slot the
/// page's address; saved as HTML.
pub fn download_summary(name: &str, html: &str, canvases: &[String]) -> Result<(), String> {
    let mut html = html.to_string();
    for id in canvases {
        let c = canvas(id).ok_or_else(|| format!("no canvas #{id}"))?;
        let url = c.to_data_url_with_type("image/png").map_err(js_error)?;
        html = html.replace(&format!("data-canvas=\"{id}\""), &format!("src=\"{url}\""));
    }
    let href = web_sys::window().and_then(|w| w.location().href().ok()).unwrap_or_default();
    let html = html.replace(crate::page::LINK_SLOT, &href.replace('"', "%22"));
    download_text(name, "text/html", &html)
}

/// The pieces of a clip the recorder has handed over.
type Pieces = std::rc::Rc<std::cell::RefCell<Vec<Blob>>>;

thread_local! {
    /// The clip being recorded: the recorder and its pieces.
    static CLIP: std::cell::RefCell<Option<(web_sys::MediaRecorder, Pieces)>> = const { std::cell::RefCell::new(None) };
}

/// Frames per second of a clip.
const CLIP_FPS: f64 = 30.0;

/// Starts recording the cell canvas (WebM); `name` is the file the clip is saved as on stop.
pub fn start_clip(name: &str, on_error: impl Fn(String) + 'static) -> Result<(), String> {
    let c = canvas(crate::page::ids::CELL).ok_or("no cell canvas")?;
    let stream = c.capture_stream_with_frame_request_rate(CLIP_FPS).map_err(js_error)?;
    let options = web_sys::MediaRecorderOptions::new();
    options.set_mime_type("video/webm");
    let recorder = web_sys::MediaRecorder::new_with_media_stream_and_media_recorder_options(&stream, &options)
        .map_err(js_error)?;
    let pieces = std::rc::Rc::new(std::cell::RefCell::new(Vec::<Blob>::new()));
    let keep = pieces.clone();
    let ondata = Closure::<dyn FnMut(web_sys::BlobEvent)>::new(move |e: web_sys::BlobEvent| {
        if let Some(b) = e.data() {
            keep.borrow_mut().push(b);
        }
    });
    recorder.set_ondataavailable(Some(ondata.as_ref().unchecked_ref()));
    ondata.forget();
    let (saved, name) = (pieces.clone(), name.to_string());
    let onstop = Closure::<dyn FnMut()>::new(move || {
        if let Err(e) = save_clip(&name, &saved.borrow()) {
            on_error(e);
        }
    });
    recorder.set_onstop(Some(onstop.as_ref().unchecked_ref()));
    onstop.forget();
    recorder.start().map_err(js_error)?;
    CLIP.with(|c| *c.borrow_mut() = Some((recorder, pieces)));
    Ok(())
}

/// Stops the recorder; its `stop` event saves the clip.
pub fn stop_clip() -> Result<(), String> {
    let clip = CLIP.with(|c| c.borrow_mut().take()).ok_or("no clip is being recorded")?;
    clip.0.stop().map_err(js_error)
}

fn save_clip(name: &str, pieces: &[Blob]) -> Result<(), String> {
    let parts = Array::new();
    pieces.iter().for_each(|b| {
        parts.push(b);
    });
    let options = BlobPropertyBag::new();
    options.set_type("video/webm");
    let blob = Blob::new_with_blob_sequence_and_options(&parts, &options).map_err(js_error)?;
    let size = blob.size() as usize;
    if size == 0 {
        return Err("the recorder gave an empty clip".into());
    }
    let url = Url::create_object_url_with_blob(&blob).map_err(js_error)?;
    click_link(name, &url).map_err(js_error)?;
    record(name, size, "video/webm");
    Ok(())
}

pub fn js_error(e: JsValue) -> String {
    e.as_string()
        .or_else(|| Reflect::get(&e, &"message".into()).ok().and_then(|m| m.as_string()))
        .unwrap_or_else(|| format!("{e:?}"))
}
