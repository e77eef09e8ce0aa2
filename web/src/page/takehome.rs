//! Take-home: a video clip of the cell (the browser's MediaRecorder on the canvas, started and
//! stopped by one button) and a printable one-page summary of the run (parameters, regime, the
//! cell and the shown plots, the lesson step, the share link), as an HTML file.
use super::{Download, Effect, Page};
use crate::page::ids::{self, Chart};
use crate::page::ShellEffect;
use crate::page::ViewEffect;

/// Where the DOM edge puts each image (`data-canvas="ID"` becomes the canvas's PNG) and the
/// run's link (`{{link}}` becomes the page's address with the share fragment).
pub const LINK_SLOT: &str = "{{link}}";

impl Page {
    /// The clip button: starts recording the cell, or stops and saves the clip.
    pub(super) fn on_clip(&mut self, out: &mut Vec<Effect>) {
        self.recording = !self.recording;
        if self.recording {
            out.push(Effect::Shell(ShellEffect::Record(Some(format!("{}-clip.webm", self.scene.name)))));
            self.notify("recording the cell: press the button again to save the clip", out);
        } else {
            out.push(Effect::Shell(ShellEffect::Record(None)));
            self.notify("saving the clip", out);
        }
        out.push(Effect::View(ViewEffect::ShowRecording));
    }

    /// The recorder could not start or save (unsupported browser, no canvas): why.
    pub(super) fn clip_failed(&mut self, why: String, out: &mut Vec<Effect>) {
        self.recording = false;
        out.push(Effect::View(ViewEffect::ShowRecording));
        self.notify(format!("clip: {why}"), out);
    }

    /// The summary download: the HTML of [`Page::summary_html`] and the canvases it shows.
    pub(super) fn summary(&self) -> Download {
        let charts: Vec<Chart> = self.display.charts.iter().copied().collect();
        let mut canvases = vec![ids::CELL.to_string()];
        canvases.extend(charts.iter().map(|c| c.canvas()));
        Download::Summary {
            name: format!("{}-summary.html", self.scene.name),
            html: self.summary_html(&charts),
            canvases,
        }
    }

    /// A one-page printable summary of the run: what ran, where it stands, what it shows.
    pub fn summary_html(&self, charts: &[Chart]) -> String {
        let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        let mut body = format!("<h1>{}</h1>\n<p>{}</p>\n", esc(&self.scene.name), esc(&self.scene.description));
        if let Some(t) = self.lesson_text() {
            body +=
                &format!("<p><b>Lesson:</b> {} · {}</p>\n<p>{}</p>\n", esc(&t.title), esc(&t.position), esc(&t.text));
        }
        let state = match &self.frame {
            Some(f) => format!("t = {:.2} (a/u_t) after {} steps", f.header.t, f.header.step),
            None => "not started".to_string(),
        };
        body += &format!("<p><b>Run:</b> {state}</p>\n<p><b>Parameters:</b> {}</p>\n", esc(&self.params_text()));
        body += &format!("<p><b>Regime:</b> {}</p>\n", esc(&self.regimes.badge()));
        body += "<div class=\"figs\">\n<img data-canvas=\"cell\" alt=\"the cell\" class=\"cell\">\n";
        for c in charts {
            body += &format!("<img data-canvas=\"{}\" alt=\"{} plot\">\n", c.canvas(), c.name());
        }
        body += "</div>\n";
        body += &format!(
            "<p class=\"small\">Model: one layer of spheres in a thin periodic cell, Stokes flow (no fluid \
             inertia), elastic collisions; lengths in radii a, speeds in the terminal velocity u_t. \
             The run: <a href=\"{LINK_SLOT}\">{LINK_SLOT}</a></p>\n"
        );
        format!(
            "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>stokesbed: {}</title>\n\
             <style>@page {{ size: A4; margin: 12mm; }} body {{ font: 11pt system-ui, sans-serif; }} \
             h1 {{ font-size: 16pt; margin: 0 0 4pt; }} p {{ margin: 3pt 0; }} .figs {{ display: flex; \
             flex-wrap: wrap; gap: 4pt; align-items: flex-start; }} .figs img {{ width: 30%; }} \
             .figs img.cell {{ width: auto; height: 95mm; }} .small {{ font-size: 8pt; color: #444; \
             overflow-wrap: anywhere; }}</style></head>\n<body>\n{body}</body></html>\n",
            esc(&self.scene.name)
        )
    }
}
