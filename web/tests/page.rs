//! Page-side tests: the controls' range checks, share links, physical units and the plotters
//! chart, run in the browser page (wasm) and natively where no DOM is needed. The protocol and
//! the worker's engine are tested in engine.rs.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use stokesbed::Scene;
use stokesbed_web::page::controls::{self, Change, Control};
use stokesbed_web::page::ids::Choice;
use stokesbed_web::page::share::{base64url_decode, base64url_encode, ShareState};
use stokesbed_web::page::units::Physical;

#[test]
fn share_links_round_trip() {
    for data in [&b""[..], b"a", b"ab", b"abc", b"abcd", "χ ≥ 1".as_bytes()] {
        assert_eq!(base64url_decode(&base64url_encode(data)).unwrap(), data);
    }
    for (name, _) in stokesbed::scene::PRESETS {
        let mut scene = Scene::preset(name).unwrap();
        scene.st = 0.123456789012345;
        scene.seed = 987654321;
        let state = ShareState::new(scene, true, 37);
        let fragment = state.to_fragment();
        assert!(fragment.starts_with("#z="));
        assert_eq!(ShareState::from_fragment(&fragment).unwrap(), Some(state), "{name}");
    }
    assert_eq!(ShareState::from_fragment("").unwrap(), None);
    assert_eq!(ShareState::from_fragment("#").unwrap(), None);
}

#[test]
fn bad_or_old_share_links_are_errors_with_a_message() {
    let good = ShareState::new(Scene::preset("sedimentation").unwrap(), false, 10);
    let mut old = serde_json::to_value(&good).unwrap();
    old["version"] = 1.into();
    let old = format!("#s={}", base64url_encode(old.to_string().as_bytes()));
    let mut bad_scene = serde_json::to_value(&good).unwrap();
    bad_scene["scene"]["st"] = (-1.0).into();
    let bad_scene = format!("#s={}", base64url_encode(bad_scene.to_string().as_bytes()));
    for (fragment, words) in [
        ("#s=%%%", "damaged"),
        ("#s=bm90IGpzb24", "damaged"),
        ("#x=1", "not one of ours"),
        ("#z=%%%", "damaged"),
        ("#z=bm90IGpzb24", "deflate"),
        (old.as_str(), "format 1"),
        (bad_scene.as_str(), "invalid"),
    ] {
        let e = ShareState::from_fragment(fragment).unwrap_err();
        assert!(e.contains(words) && e.contains("defaults"), "{fragment}: {e}");
    }
}

#[test]
fn controls_check_ranges_and_classify_changes() {
    let scene = Scene::preset("sedimentation").unwrap();
    let values = controls::values_of(&scene, &Default::default(), 10);
    assert_eq!(values[&Control::St], 10.0);
    // The page refuses with the core's message (the CLI's and the scene file's).
    let e = controls::apply(Control::St, 5e4, &scene, &values).unwrap_err();
    assert_eq!(e, stokesbed::parameters::ST.check(5e4).unwrap_err().to_string());
    assert!(e.starts_with("st: must be between 0.001 and 10000; got 50000"), "{e}");
    assert!(controls::apply(Control::Count, 2.5, &scene, &values).unwrap_err().contains("whole"));
    assert!(controls::apply(Control::U, f64::NAN, &scene, &values).is_err());
    match controls::apply(Control::St, 2.5, &scene, &values).unwrap() {
        Change::Live { key, value, scene } => assert_eq!((key.as_str(), value.as_str(), scene.st), ("st", "2.5", 2.5)),
        other => panic!("{other:?}"),
    }
    match controls::apply(Control::U, 0.4, &scene, &values).unwrap() {
        Change::Live { key, scene, .. } => {
            assert_eq!(key, "gas");
            assert_eq!(scene.gas, stokesbed::scene::Gas::Uniform { u: 0.4 });
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(controls::apply(Control::Seed, 7.0, &scene, &values).unwrap(), Change::Restart { .. }));
    assert!(matches!(controls::apply(Control::Count, 50.0, &scene, &values).unwrap(), Change::Restart { .. }));
    // Too dense to place in this cell: the cell grows (stokesbed::packing), and past the dense
    // limit the far field turns spectral.
    match controls::apply(Control::Count, 1000.0, &scene, &values).unwrap() {
        Change::Restart { scene: next, what } => {
            assert!(next.cell[0] > scene.cell[0] && what.contains("the cell grows to"), "{what}");
        }
        other => panic!("{other:?}"),
    }
    match controls::apply(Control::Count, 5000.0, &scene, &values).unwrap() {
        Change::Restart { what, .. } => assert!(what.ends_with(", spectral 1e-6 far field"), "{what}"),
        other => panic!("{other:?}"),
    }
    assert!(controls::apply(Control::Count, 20_000.0, &scene, &values).is_err());
    assert!(controls::apply(Control::Speed, 1001.0, &scene, &values).is_err());
    match controls::apply(Control::Fmax, 20.0, &scene, &values).unwrap() {
        Change::Live { key, scene, .. } => assert!(key == "cohesion" && scene.cohesion.is_some()),
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice(Choice::Tier, "magic", &scene).is_err());
    assert!(matches!(controls::apply_choice(Choice::Stepper, "rk4", &scene).unwrap(), Change::Live { .. }));
    match controls::apply_choice(Choice::FarField, "direct 1e-8", &scene).unwrap() {
        Change::Live { key, scene, .. } => {
            assert_eq!(key, "fidelity.far_field");
            assert_eq!(scene.fidelity.far_field, stokesbed::scene::FarField::Direct { tolerance: 1e-8 });
        }
        other => panic!("{other:?}"),
    }
    match controls::apply_choice(Choice::Cutoff, "8", &scene).unwrap() {
        Change::Live { scene, .. } => assert_eq!(scene.fidelity.lubrication_cutoff, 8.0),
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice(Choice::Cutoff, "100", &scene).is_err());
    match controls::apply_choice(Choice::Solver, "iterative", &scene).unwrap() {
        Change::Live { key, value, scene } => {
            assert_eq!((key.as_str(), value.as_str()), ("fidelity.solver", "\"iterative\""));
            assert_eq!(scene.fidelity.solver, stokesbed::scene::Solver::Iterative);
        }
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice(Choice::Solver, "magic", &scene).is_err());
    assert!(controls::apply_y_images(true, &scene).unwrap_err().contains("cohesion is off"));
    let cohesive = Scene::preset("mixed-cohesive").unwrap();
    match controls::apply_y_images(true, &cohesive).unwrap() {
        Change::Live { key, scene, .. } => {
            assert_eq!(key, "cohesion.y_images");
            assert!(scene.cohesion.unwrap().y_images);
        }
        other => panic!("{other:?}"),
    }
    assert!(controls::apply_choice(Choice::FarField, "table -1", &scene).is_err());
    // The log slider maps its ends and round-trips a value.
    let st = controls::slider(Control::St).unwrap();
    assert_eq!((st.from_position(0.0), st.from_position(1000.0)), (0.01, 1000.0));
    assert_eq!(st.from_position(st.to_position(10.0)), 10.0);
}

#[test]
fn units_match_model_md() {
    // docs/MODEL.md §Dimensional numbers: ρ_p 1670 in air (ρ_f 1.2, μ 1.825e-5, g 9.81).
    for (a_um, u_t, st) in [(5.0, 4.98e-3, 0.507), (10.0, 1.99e-2, 4.05), (30.0, 0.179, 109.0)] {
        let d = Physical { radius: a_um * 1e-6, ..Physical::default() }.derived().unwrap();
        assert!((d.u_t / u_t - 1.0).abs() < 3e-3, "a = {a_um} µm: u_t {}", d.u_t);
        assert!((d.st / st - 1.0).abs() < 5e-3, "a = {a_um} µm: St {}", d.st);
        assert!((d.t_p - a_um * 1e-6 / d.u_t).abs() < 1e-15);
        assert!(!d.outside_stokes);
    }
    let big = Physical { radius: 100e-6, ..Physical::default() }.derived().unwrap();
    assert!(big.re_p > 1.0 && big.outside_stokes);
    assert!(Physical { mu: 0.0, ..Physical::default() }.derived().is_err());
}

#[cfg(target_arch = "wasm32")]
#[test]
fn chart_draws_on_a_page_canvas() {
    use wasm_bindgen::JsCast;
    let doc = web_sys::window().unwrap().document().unwrap();
    let canvas: web_sys::HtmlCanvasElement = doc.create_element("canvas").unwrap().dyn_into().unwrap();
    canvas.set_id("test-chart");
    canvas.set_width(300);
    canvas.set_height(200);
    doc.body().unwrap().append_child(&canvas).unwrap();
    let points: Vec<(f64, f64)> = (0..100).map(|i| (i as f64 * 0.1, 25.0 - 0.1 * i as f64)).collect();
    stokesbed_web::shell::chart::draw_series("test-chart", "h", "h (a)", &points).unwrap();
    let ctx: web_sys::CanvasRenderingContext2d = canvas.get_context("2d").unwrap().unwrap().dyn_into().unwrap();
    let pixels = ctx.get_image_data(0.0, 0.0, 300.0, 200.0).unwrap().data();
    let ink = pixels.chunks(4).filter(|p| p[0] < 200 || p[1] < 200 || p[2] < 200).count();
    assert!(ink > 300, "the chart drew almost nothing ({ink} dark pixels)");
    assert!(stokesbed_web::shell::chart::draw_series("no-such-canvas", "h", "h", &points).is_err());
}

#[test]
fn the_cell_is_filled_one_path_per_colour_however_many_spheres() {
    use stokesbed_web::page::cell_colours::{colour_batches, View, COHESIVE, FIXED, MOBILE, SPEED_LEVELS};
    let n = 10_000;
    let positions: Vec<f32> = (0..n + 10).flat_map(|k| [(k % 100) as f32 * 2.1, (k / 100) as f32 * 2.1]).collect();
    let velocities: Vec<f32> = (0..n).flat_map(|k| [0.0, k as f32 / n as f32 * 2.0]).collect();
    let cohesive: Vec<bool> = (0..n).map(|k| k % 7 == 0).collect();
    let mut view = View {
        cell: [210.0, 2.0, 220.0],
        shown_height: 220.0,
        positions: &positions,
        velocities: &velocities,
        n_mobile: n,
        cohesive: &cohesive,
        gas: stokesbed::scene::Gas::None,
        by_speed: false,
        ghosts: false,
        arrows: false,
        projector: false,
        trails: &[],
        spin: None,
    };
    let disks = || (0..n + 10).map(|i| (i, positions[2 * i] as f64, positions[2 * i + 1] as f64));
    let roles = colour_batches(&view, disks());
    let colours: Vec<&str> = roles.iter().map(|(c, _)| c.as_str()).collect();
    assert_eq!(colours, [FIXED, COHESIVE, MOBILE]);
    assert_eq!(roles.iter().map(|(_, d)| d.len()).collect::<Vec<_>>(), [10, 1429, 8571]);
    view.by_speed = true;
    let speeds = colour_batches(&view, disks());
    assert!(speeds.len() <= 1 + SPEED_LEVELS, "{} fills", speeds.len());
    assert_eq!(speeds.iter().map(|(_, d)| d.len()).sum::<usize>(), n + 10, "every disk once");
    assert_eq!(
        speeds.last().unwrap().0,
        stokesbed_web::page::cell_colours::speed_colour(1.0),
        "the fastest at the ramp's end"
    );
}

#[test]
fn the_spin_mark_points_up_and_turns_clockwise_on_screen_with_positive_omega() {
    use stokesbed_web::page::cell_colours::{spin_mark, SPIN_MARK};
    let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
    let [c, up] = spin_mark([5.0, 7.0], 0.0);
    assert!(close(c, [5.0, 7.0]) && close(up, [5.0, 7.0 + SPIN_MARK]), "{up:?}");
    // A quarter turn with ω > 0 brings +z to +x (docs/MODEL.md §Rotation): right of the centre.
    let [_, right] = spin_mark([5.0, 7.0], std::f64::consts::FRAC_PI_2);
    assert!(close(right, [5.0 + SPIN_MARK, 7.0]), "{right:?}");
    let [_, down] = spin_mark([5.0, 7.0], std::f64::consts::PI);
    assert!(close(down, [5.0, 7.0 - SPIN_MARK]), "{down:?}");
}
