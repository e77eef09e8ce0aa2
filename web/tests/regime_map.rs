//! The map panel: shipped maps, the operating point, the grids of a local sweep, the
//! fluidization curve's u_mf, map files, and the page's sweep run against real engines standing
//! in for its workers; natively and in a browser page.
use stokesbed_web::page::ShellEffect;
use stokesbed_web::page::ViewEffect;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed::scene::PRESETS;
use stokesbed::Scene;
use stokesbed_web::page::controls::Control;
use stokesbed_web::page::explore::{JobState, SweepKind, SweepRequest};
use stokesbed_web::page::ids::Export;
use stokesbed_web::page::regime_map::{
    family_of, fluidization_curve, local_axis, minimum_fluidization, RegimeMap, Source, FAMILIES, MAP_LAYOUT,
};
use stokesbed_web::page::share::ShareState;
use stokesbed_web::page::{Download, Effect, Event, Page};
use stokesbed_web::shared::protocol::{FromWorker, ToWorker};
use stokesbed_web::worker::engine::{Engine, Outgoing};

mod common;
use common::now;

fn shipped(name: &str) -> RegimeMap {
    RegimeMap::shipped(FAMILIES.iter().find(|f| f.name == name).unwrap()).unwrap()
}

#[test]
fn every_shipped_map_parses_and_every_preset_has_one() {
    let stepped =
        |name: &str, stepper: &str| Scene::preset(name).unwrap().with_set("fidelity.stepper", stepper).unwrap();
    for f in &FAMILIES {
        let map = RegimeMap::shipped(f).unwrap();
        assert_eq!(map.size(), (8, 8), "{}", f.name);
        assert!(map.points.iter().all(|p| p.label.is_some()), "{}", f.name);
        let base = f.base().unwrap();
        assert!(f.presets.contains(&base.name.as_str()), "{}: its sweep ran a preset that opens it", f.name);
        for preset in f.presets {
            let scene = stepped(preset, base.fidelity.stepper.name());
            assert_eq!(family_of(&scene).name, f.name, "{preset} under {}", base.fidelity.stepper.name());
        }
    }
    for (name, _) in PRESETS {
        let scene = Scene::preset(name).unwrap();
        assert!(FAMILIES.iter().any(|f| f.name == family_of(&scene).name), "{name}");
    }
    let bubbling = Scene::preset("bubbling").unwrap();
    assert_eq!(family_of(&bubbling).name, "bubbling", "the preset's own stepper");
    assert_eq!(family_of(&stepped("bubbling", "thesis-exponential")).name, "bubbling-thesis");
    assert_eq!(family_of(&stepped("bubbling", "rk4")).name, "bubbling", "no map of that stepper: the first");
    assert_eq!(family_of(&Scene::preset("spouted-bed").unwrap()).name, "spout", "the preset's own stepper");
    assert_eq!(family_of(&stepped("spouted-bed", "thesis-exponential")).name, "spout-thesis");
    assert_eq!(family_of(&Scene::preset("fcc-riser").unwrap()).name, "bubbling", "the fallback");
}

#[test]
fn the_operating_point_sits_between_the_axis_values_in_log_for_st() {
    let map = shipped("bubbling-thesis");
    let scene = Scene::preset("bubbling").unwrap(); // St 10, u* 0.2
    let ([x, y], inside) = map.operating_point(&scene).unwrap();
    // u* 0.2 is the fifth value (cell 4, centre 4.5); St 10 is the geometric mean of 5.179 and
    // 19.31, the fourth and fifth values: halfway between the centres 3.5 and 4.5.
    assert!((x - 4.5).abs() < 1e-9 && (y - 4.0).abs() < 1e-3 && inside, "{x} {y}");
    let far = scene.with_set("st", "5000").unwrap();
    let ([_, y], inside) = map.operating_point(&far).unwrap();
    assert!(!inside && y <= 8.0, "off the axes: clamped to the edge, flagged");
    let still = Scene::preset("sedimentation").unwrap();
    assert_eq!(map.operating_point(&still).unwrap().0[0], 0.5, "no gas is u* 0");
}

#[test]
fn the_pointer_finds_the_cell_through_the_layout() {
    let map = shipped("bubbling-thesis");
    let (w, h) = (440.0, 300.0);
    let [x0, y0, pw, ph] = MAP_LAYOUT.plot(w, h);
    // The centre of cell (2, 5): column 2 from the left, row 5 from the bottom.
    let (px, py) = (x0 + 2.5 * pw / 8.0, y0 + ph - 5.5 * ph / 8.0);
    let (fx, fy) = MAP_LAYOUT.fraction(px, py, w, h).unwrap();
    assert_eq!(map.cell_at(fx, fy), Some((2, 5)));
    assert_eq!(MAP_LAYOUT.fraction(2.0, 2.0, w, h), None, "the margin is not the plot");
    let p = map.point(2, 5).unwrap();
    assert_eq!(p.params["gas.u"], serde_json::json!(0.08));
    assert_eq!(p.params["st"], serde_json::json!(71.97));
}

#[test]
fn a_local_grid_spans_a_factor_of_three_in_st_and_half_the_value_in_u() {
    let map = shipped("bubbling-thesis");
    let st = local_axis(&map.axes[1], 10.0, 4);
    assert_eq!(st.values, ["3.333", "6.934", "14.42", "30"]);
    let u = local_axis(&map.axes[0], 0.2, 4);
    assert_eq!(u.values, ["0.1", "0.1667", "0.2333", "0.3"]);
    let u0 = local_axis(&map.axes[0], 0.0, 3);
    assert_eq!(u0.values, ["0", "0.04", "0.08"], "at 0 the map's spacing, from 0 up");
}

#[test]
fn u_mf_is_where_the_packed_line_reaches_the_weight() {
    // Drag over weight of the bubbling preset at St 10 (docs/MODEL.md §Fluidization curve).
    let u = [0.0, 0.04, 0.08, 0.2, 0.45];
    let drag = [Some(0.0), Some(0.39), Some(0.76), Some(1.31), Some(2.9)];
    // Least squares through the origin over u* 0.04 and 0.08: slope (0.04·0.39 + 0.08·0.76)/(0.04² + 0.08²).
    let slope = (0.04 * 0.39 + 0.08 * 0.76) / (0.04f64.powi(2) + 0.08f64.powi(2));
    assert!((minimum_fluidization(&u, &drag).unwrap() - 1.0 / slope).abs() < 1e-12);
    // No packed point: where the drag crosses 1, interpolated.
    let steep = [Some(0.0), Some(0.9), Some(1.1), None, None];
    assert!((minimum_fluidization(&u, &steep).unwrap() - 0.06).abs() < 1e-12);
    let never = [Some(0.0), Some(0.2), Some(0.4), Some(0.6), Some(0.8)];
    assert_eq!(minimum_fluidization(&u, &never), None, "the sweep did not reach u_mf");
}

#[test]
fn u_mf_of_the_pressure_drop_is_where_its_packed_line_reaches_the_weight() {
    // The moving bed's pressure drop of the bubbling preset under backward Euler (docs/MODEL.md
    // §Fluidization curve): its packed branch does not pass through the origin.
    let u = [0.0, 0.02, 0.05, 0.08, 0.1, 0.2];
    let p = [Some(0.39), Some(0.541), Some(0.654), Some(0.884), Some(0.99), Some(0.989)];
    // Least squares over the points below 0.8 (u* 0, 0.02, 0.05), by hand: b = 5.1605, ū = 0.023333,
    // p̄ = 0.528333, so u_mf = ū + (1 − p̄)/b = 0.11473.
    let u_mf = stokesbed_web::page::regime_map::minimum_fluidization_of_pressure(&u, &p).unwrap();
    assert!((u_mf - 0.11473).abs() < 1e-4, "{u_mf}");
    let never = [Some(0.39), Some(0.5), Some(0.6), Some(0.7), Some(0.8), Some(0.9)];
    assert_eq!(stokesbed_web::page::regime_map::minimum_fluidization_of_pressure(&u, &never), None);
}

#[test]
fn the_thesis_stepper_map_has_no_packed_branch() {
    let map = shipped("bubbling-thesis");
    // St 15 reads the nearest row, St 19.31.
    let c = fluidization_curve(&map, &Scene::preset("bubbling").unwrap().with_set("st", "15").unwrap()).unwrap();
    assert_eq!(c.row, Some(("st".to_string(), "19.31".to_string())));
    assert_eq!(c.u.len(), 8);
    assert_eq!(c.expansion[0], Some(1.0));
    assert!(c.expansion[7].unwrap() > 1.3, "the bed expands at u* 0.6: {:?}", c.expansion);
    // R replaced by I in the relaxation: the gas carries the packed bed's whole weight at u* 0.04,
    // where the frozen bed's drag is under half of it (docs/MODEL.md §Fluidization curve).
    let (pressure, drag) = (c.pressure[1].unwrap(), c.drag[1].unwrap());
    assert!(pressure > 0.9 && drag < 0.5, "u* 0.04: pressure drop {pressure}, frozen drag {drag}");
}

#[test]
fn a_map_made_before_the_drag_was_measured_gives_no_drag() {
    let map = shipped("slugging-thesis");
    let c = fluidization_curve(&map, &Scene::preset("slugging").unwrap()).unwrap();
    assert_eq!(c.u.len(), 8);
    assert!(c.drag.iter().all(Option::is_none) && c.u_mf.is_none(), "made before the drag was measured");
    assert!(c.pressure.iter().all(Option::is_none) && !c.held.iter().any(|&h| h), "and before the pressure drop");
}

/// The backward-Euler bubbling map carries the moving bed's pressure drop. Its St 5.179 row is
/// held to the momentum balance (gas force + contact force = weight, up to the bed's momentum
/// change over the window), to a packed branch that is the gas's Stokes drag on the bed as it stands
/// (over the resting bed's reading at u* 0, the frozen-bed drag within 10 %: linear in u* for each
/// packing) and to the plateau at the weight from u_mf up, free of the distributor's periodic
/// image in the 80-tall cell until u* 0.6 (docs/MODEL.md §Fluidization curve).
#[test]
fn the_backward_euler_map_gives_the_pressure_drop_of_the_moving_bed() {
    let map = shipped("bubbling");
    assert_eq!(map.base.fidelity.stepper.name(), "backward-euler");
    let c = fluidization_curve(&map, &Scene::preset("bubbling").unwrap().with_set("st", "5").unwrap()).unwrap();
    assert_eq!(c.row, Some(("st".to_string(), "5.179".to_string())));
    let pressure: Vec<f64> = c.pressure.iter().map(|p| p.unwrap()).collect();
    for (i, u) in c.u.iter().enumerate() {
        let p = map.points.iter().find(|p| p.params["gas.u"] == *u && p.params["st"] == 5.179).unwrap();
        let balance = p.pressure_drop.unwrap() + p.contact.unwrap();
        // Over the second half (T = 250 of the map's t ≤ 500) the balance is off by St × the
        // change of the bed's mean velocity / T, which is at most twice its rms speed √(2E).
        let momentum = p.params["st"].as_f64().unwrap() * 2.0 * (2.0 * p.kinetic_energy.unwrap()).sqrt() / 250.0;
        assert!(
            (balance - 1.0).abs() < 2e-3_f64.max(momentum),
            "u* {u}: gas {} + contact {} = {balance}",
            pressure[i],
            p.contact.unwrap()
        );
    }
    for i in [1, 2] {
        let drag = c.drag[i].unwrap();
        let gas = pressure[i] - pressure[0];
        assert!((gas - drag).abs() < 0.1 * drag, "u* {}: packed {gas} against the frozen drag {drag}", c.u[i]);
    }
    let u_mf = c.u_mf.unwrap();
    assert!((0.08..0.2).contains(&u_mf), "u_mf {u_mf} between the last packed point and bubbling");
    assert!(pressure[3..7].iter().all(|p| (p - 1.0).abs() <= 0.05), "the plateau from u* 0.12: {pressure:?}");
    assert!(!c.held[..7].iter().any(|&h| h) && c.held[7], "held from above at u* 0.6 only: {:?}", c.held);
}

#[test]
fn map_files_round_trip_and_bad_ones_are_refused_with_the_reason() {
    let map = shipped("spout-thesis");
    let base = Scene::preset("spouted-bed").unwrap();
    let back = RegimeMap::parse(&map.to_json(), Source::Imported("m.json".into()), base.clone()).unwrap();
    assert_eq!((back.axes.clone(), back.points.clone()), (map.axes.clone(), map.points.clone()));
    let err = |text: &str| RegimeMap::parse(text, Source::Imported("x".into()), base.clone()).unwrap_err();
    assert!(err("{").starts_with("not a map.json"));
    assert!(err(r#"{"axes": [], "points": []}"#).contains("one or two axes"));
    assert!(err(r#"{"axes": [{"key": "st", "values": ["fast"]}], "points": []}"#).contains("not a number"));
    assert!(err(r#"{"axes": [{"key": "st", "values": ["-1"]}], "points": []}"#).contains("st"));
    assert!(err(r#"{"axes": [{"key": "warp", "values": ["1"]}], "points": []}"#).contains("warp"));
    let off = r#"{"axes": [{"key": "st", "values": ["1"]}], "points": [{"params": {"st": 2}, "label": "packed",
        "agreement": 1, "seeds": 1, "seed_agreement": 1, "kinetic_energy": 0, "com_height": 1}]}"#;
    assert!(err(off).contains("off the axes"));
}

/// A page on the free-draining sedimentation preset (fast sweep points) with the shipped map.
fn page() -> Page {
    let scene =
        Scene::preset("sedimentation").unwrap().with_set("fidelity.hydrodynamics", "\"free-draining\"").unwrap();
    Page::open(&ShareState::new(scene, true, 10).to_fragment(), now).unwrap().0
}

fn request(kind: SweepKind, workers: usize) -> SweepRequest {
    SweepRequest {
        kind,
        size: "2".into(),
        until: "20".into(),
        tier: "free-draining".into(),
        workers: workers.to_string(),
    }
}

/// Runs every `PostSweep` on that worker's engine and feeds the answers back, until the page
/// posts no more; returns how many points each worker ran.
fn run_sweep(page: &mut Page, first: Vec<Effect>, workers: &mut [Engine]) -> Vec<usize> {
    let mut ran = vec![0; workers.len()];
    let mut queue = first;
    while let Some(effect) = queue.pop() {
        if let Effect::Shell(ShellEffect::PostSweep { worker, message }) = effect {
            ran[worker] += 1;
            for out in workers[worker].collect(message, &now) {
                let Outgoing::Message(m) = out else { panic!("a sweep worker sends no frames") };
                queue.extend(page.update(Event::SweepWorker { worker, message: m }));
            }
        }
    }
    ran
}

#[test]
fn explore_runs_a_grid_around_the_point_on_the_workers_and_fills_the_map() {
    let mut page = page();
    let effects = page.update(Event::Explore(request(SweepKind::Around, 2)));
    assert!(effects.contains(&Effect::Shell(ShellEffect::StartSweepWorkers(2))));
    let first: Vec<u32> = effects
        .iter()
        .filter_map(|e| match e {
            Effect::Shell(ShellEffect::PostSweep { message: ToWorker::Sweep { id, .. }, .. }) => Some(*id),
            _ => None,
        })
        .collect();
    // Ids carry the sweep's serial (1, the page's first) above the point's index.
    assert_eq!(first, [1 << 16, 1 << 16 | 1], "one point per worker to start");
    let sweep = page.panel.sweep.as_ref().unwrap();
    assert_eq!(sweep.axes[0].key, "gas.u");
    assert_eq!(sweep.axes[1].key, "st");
    assert_eq!(sweep.jobs.len(), 4);
    // The sedimentation scene has no gas: u* 0.04 must turn it on.
    assert!(sweep.jobs.iter().any(|j| j.scene.gas == stokesbed::scene::Gas::Uniform { u: 0.08 }), "{:?}", sweep.axes);
    assert!(page.sweep_text().starts_with("0 of 4 points on 2 workers"), "{}", page.sweep_text());
    let mut workers = vec![Engine::default(), Engine::default()];
    let ran = run_sweep(&mut page, effects, &mut workers);
    assert_eq!(ran.iter().sum::<usize>(), 4);
    assert!(ran.iter().all(|&n| n >= 1), "both workers worked: {ran:?}");
    let sweep = page.panel.sweep.as_ref().unwrap();
    assert!(sweep.finished && sweep.jobs.iter().all(|j| matches!(j.state, JobState::Done(_))));
    assert_eq!(page.sweep_text(), "4 of 4 points; done");
    let map = page.panel.map.clone().unwrap();
    assert_eq!(map.source, Source::Sweep);
    assert!(map.points.iter().all(|p| p.label.is_some() && p.gas_drag.is_some()));
    // Export: the CLI's map.json, which imports back.
    let out = page.update(Event::Export(Export::Map));
    let Some(Effect::Shell(ShellEffect::Download(Download::Text { name, text, .. }))) = out.first() else {
        panic!("{out:?}")
    };
    assert_eq!(name, "map.json");
    let back = RegimeMap::parse(text, Source::Imported(name.clone()), page.scene.clone()).unwrap();
    assert_eq!(back.points, map.points);
    page.update(Event::ImportMap { name: "map.json".into(), text: Ok(text.clone()) });
    assert_eq!(page.panel.map.as_ref().unwrap().source, Source::Imported("map.json".into()));
    page.update(Event::ShippedMap);
    assert_eq!(page.panel.map.as_ref().unwrap().source, Source::Shipped("bubbling"));
}

#[test]
fn the_fluidization_sweep_runs_the_maps_u_values_and_marks_u_mf_when_reached() {
    let mut page = page();
    let effects = page.update(Event::Explore(request(SweepKind::Fluidization, 1)));
    assert_eq!(page.panel.sweep.as_ref().unwrap().axes.len(), 1);
    run_sweep(&mut page, effects, &mut [Engine::default()]);
    let map = page.panel.map.as_ref().unwrap();
    let c = fluidization_curve(map, &page.scene).unwrap();
    assert_eq!(c.u, [0.0, 0.04, 0.08, 0.12, 0.2, 0.3, 0.45, 0.6]);
    // Free-draining, the drag over weight is u* itself (docs/MODEL.md): it reaches 1 past 0.6
    // only, so no u_mf; each point's drag is its u*.
    for (u, d) in c.u.iter().zip(&c.drag) {
        assert!((d.unwrap() - u).abs() < 1e-9, "u* {u}: drag {d:?}");
    }
    assert_eq!(c.u_mf, None);
}

#[test]
fn cancel_stops_the_workers_and_keeps_the_points_done() {
    let mut page = page();
    let effects = page.update(Event::Explore(request(SweepKind::Around, 1)));
    let Some(Effect::Shell(ShellEffect::PostSweep { message, .. })) =
        effects.iter().find(|e| matches!(e, Effect::Shell(ShellEffect::PostSweep { .. })))
    else {
        panic!()
    };
    let mut engine = Engine::default();
    let answers = engine.collect(message.clone(), &now);
    for out in answers {
        let Outgoing::Message(m) = out else { panic!() };
        page.update(Event::SweepWorker { worker: 0, message: m });
    }
    let out = page.update(Event::CancelSweep);
    assert!(out.contains(&Effect::Shell(ShellEffect::StopSweepWorkers)));
    assert_eq!(page.sweep_text(), "1 of 4 points; cancelled");
    let late = FromWorker::SweepPoint { id: 1 << 16 | 1, result: None, error: Some("late".into()), seconds: 1.0 };
    assert!(!page
        .update(Event::SweepWorker { worker: 0, message: late })
        .iter()
        .any(|e| matches!(e, Effect::Shell(ShellEffect::PostSweep { .. }))));
}

#[test]
fn a_failed_point_is_marked_and_the_sweep_goes_on() {
    let mut page = page();
    page.update(Event::Explore(request(SweepKind::Around, 1)));
    let out = page.update(Event::SweepWorkerFailed { worker: 0, message: "worker error: unreachable".into() });
    assert!(
        matches!(&page.panel.sweep.as_ref().unwrap().jobs[0].state, JobState::Failed(e) if e.contains("unreachable"))
    );
    assert!(out.iter().any(|e| matches!(
        e,
        Effect::Shell(ShellEffect::PostSweep { worker: 0, message: ToWorker::Sweep { id: 65537, .. } })
    )));
    let blew =
        FromWorker::SweepPoint { id: 65537, result: None, error: Some("blow-up at step 3".into()), seconds: 0.1 };
    page.update(Event::SweepWorker { worker: 0, message: blew });
    assert!(page.sweep_text().starts_with("0 of 4 points, 2 failed"), "{}", page.sweep_text());
    // A new sweep: an answer still queued from the old one (serial 1) is not taken for its point.
    page.update(Event::Explore(request(SweepKind::Around, 1)));
    let stale = FromWorker::SweepPoint { id: 1 << 16 | 2, result: None, error: Some("old".into()), seconds: 0.1 };
    page.update(Event::SweepWorker { worker: 0, message: stale });
    let sweep = page.panel.sweep.as_ref().unwrap();
    assert_eq!(sweep.serial, 2);
    assert!(!sweep.jobs.iter().any(|j| matches!(j.state, JobState::Failed(_))), "the stale answer was dropped");
}

#[test]
fn a_bad_request_is_refused_beside_the_controls() {
    let mut page = page();
    for (size, until, tier, workers, why) in [
        ("9", "20", "full", "1", "grid"),
        ("2", "1e9", "full", "1", "until"),
        ("2", "20", "fast", "1", "hydrodynamics"),
        ("2", "20", "full", "99", "workers"),
        ("2", "20", "full", "two", "workers"),
    ] {
        let req = SweepRequest {
            kind: SweepKind::Around,
            size: size.into(),
            until: until.into(),
            tier: tier.into(),
            workers: workers.into(),
        };
        let out = page.update(Event::Explore(req));
        assert!(
            out.iter().any(
                |e| matches!(e, Effect::View(ViewEffect::Message { slot: "explore", text }) if text.contains(why))
            ),
            "{why}: {out:?}"
        );
        assert!(!out.iter().any(|e| matches!(e, Effect::Shell(ShellEffect::StartSweepWorkers(_)))), "{why}");
    }
}

#[test]
fn the_worker_runs_a_sweep_point_and_reports_progress_or_the_error() {
    let scene =
        Scene::preset("sedimentation").unwrap().with_set("fidelity.hydrodynamics", "\"free-draining\"").unwrap();
    let mut engine = Engine::default();
    let out = engine.collect(ToWorker::Sweep { id: 7, scene: Box::new(scene.clone()), until: 30.0 }, &now);
    let msgs: Vec<FromWorker> =
        out.into_iter().map(|o| if let Outgoing::Message(m) = o { m } else { panic!() }).collect();
    let progress: Vec<f64> = msgs
        .iter()
        .filter_map(|m| if let FromWorker::SweepProgress { fraction, .. } = m { Some(*fraction) } else { None })
        .collect();
    assert!(progress.len() >= 5 && progress.windows(2).all(|w| w[1] > w[0]), "{progress:?}");
    let Some(FromWorker::SweepPoint { id: 7, result: Some(r), error: None, .. }) = msgs.last() else {
        panic!("{msgs:?}")
    };
    assert!(r.label.is_some() && r.com_height.is_finite());
    let out = engine.collect(ToWorker::Sweep { id: 8, scene: Box::new(scene), until: 1.0 }, &now);
    let Some(Outgoing::Message(FromWorker::SweepPoint { id: 8, result: None, error: Some(e), .. })) = out.last() else {
        panic!("{out:?}")
    };
    assert!(e.starts_with("until:"), "{e}");
}

#[test]
fn a_click_on_the_map_asks_then_loads_that_point() {
    let mut page = page();
    assert_eq!(page.panel.map.as_ref().unwrap().source, Source::Shipped("bubbling"));
    // Hover, then click the centre of cell (4, 3): u* 0.2, St 5.179.
    let (fx, fy) = (4.5 / 8.0, 1.0 - 3.5 / 8.0);
    page.update(Event::MapHover(Some((fx, fy))));
    assert!(page.map_info().contains("u* 0.2, St 5.179:"), "{}", page.map_info());
    let out = page.update(Event::MapClick { x: fx, y: fy });
    assert!(out.iter().any(|e| matches!(e, Effect::View(ViewEffect::AskRestart(t)) if t.contains("u* 0.2, St 5.179"))));
    let out = page.update(Event::Confirm(true));
    let init = out.iter().find_map(|e| match e {
        Effect::Shell(ShellEffect::Post(ToWorker::Init { scene: Some(s), .. })) => Some(s),
        _ => None,
    });
    let s = init.expect("the run restarts on the point");
    assert_eq!((s.name.as_str(), s.st, s.gas), ("bubbling", 5.179, stokesbed::scene::Gas::Uniform { u: 0.2 }));
    assert_eq!(s.fidelity.hydrodynamics, stokesbed::scene::Hydrodynamics::Full, "the map's tier");
}

#[test]
fn the_marker_follows_the_u_slider() {
    let mut page = page();
    let before = page.panel.map.as_ref().unwrap().operating_point(&page.scene).unwrap().0;
    let out = page.update(Event::Value { control: Control::U, value: 0.3 });
    assert!(out.contains(&Effect::View(ViewEffect::ShowMap)));
    let after = page.panel.map.as_ref().unwrap().operating_point(&page.scene).unwrap().0;
    assert!((after[0] - 5.5).abs() < 1e-9 && after[1] == before[1], "{before:?} → {after:?}");
}

#[test]
fn the_panel_follows_the_preset_family_and_a_sweep_stays_within_it() {
    let mut page = page();
    page.update(Event::Explore(request(SweepKind::Around, 1)));
    assert_eq!(page.panel.map.as_ref().unwrap().source, Source::Sweep);
    // Same family (bubbling): the sweep stays shown.
    page.update(Event::Preset("bubbling".into()));
    page.update(Event::Confirm(true));
    assert_eq!(page.panel.map.as_ref().unwrap().source, Source::Sweep);
    page.update(Event::Preset("spouted-bed".into()));
    page.update(Event::Confirm(true));
    let map = page.panel.map.as_ref().unwrap();
    assert_eq!(map.source, Source::Shipped("spout"));
    assert_eq!(map.axes[1].key, "gas.width");
    // Its u* axis has no 0: the fluidization sweep adds it (the expansion's reference).
    page.update(Event::Explore(request(SweepKind::Fluidization, 1)));
    assert_eq!(page.panel.sweep.as_ref().unwrap().axes[0].values[..2], ["0".to_string(), "0.2".to_string()]);
}
