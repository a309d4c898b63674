//! `sinew import` (crate `sinew-import`) against OpenSim's own numbers: each
//! of the five published models in `tests/fixtures/opensim/models/` is
//! imported, written out, loaded back with `sinew_model::load`, and its body
//! poses, path lengths and moment arms are compared with OpenSim 4.6's at the
//! 100 fixture poses of `tests/fixtures/opensim/<model>/poses.json`
//! (`tools/opensim_reference.py`; see `tests/fixtures/opensim/README.md`).
//! Bad input is refused naming file, line and element, never with a panic.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use sinew_dynamics::Dynamics;
use sinew_model::{CoordinateRole, Model};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn osim(stem: &str) -> PathBuf {
    root().join(format!("tests/fixtures/opensim/models/{stem}.osim"))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Imports `stem` through the library and writes it to `dir`; returns the YAML path.
fn import_to(stem: &str, dir: &Path, allow_partial: bool) -> (PathBuf, sinew_import::Import) {
    let mut options = sinew_import::Options::new(stem, &format!("{stem}.osim"));
    options.allow_partial = allow_partial;
    let out = sinew_import::import_file(&osim(stem), &options).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(dir.join(format!("{stem}.urdf")), &out.urdf).unwrap();
    let yaml = dir.join(format!("{stem}.yaml"));
    std::fs::write(&yaml, &out.yaml).unwrap();
    (yaml, out)
}

/// The imported model, loaded back.
fn imported(stem: &str, allow_partial: bool) -> (Model, sinew_import::Import) {
    let dir = tempfile::tempdir().unwrap();
    let (yaml, out) = import_to(stem, dir.path(), allow_partial);
    let model = sinew_model::load(&yaml).unwrap_or_else(|e| panic!("{e}"));
    (model, out)
}

/// The model's generalized coordinates `q` at a fixture pose (by name).
fn q_of(model: &Model, names: &[String], qo: &[f64]) -> Vec<f64> {
    let mut q = vec![0.0; model.n_coords];
    for c in &model.coordinates {
        if let CoordinateRole::Independent(i) = c.role {
            q[i] = qo[names.iter().position(|n| *n == c.name).unwrap_or_else(|| panic!("{} not in the fixture", c.name))];
        }
    }
    q
}

fn names_of(fx: &serde_json::Value) -> Vec<String> {
    fx["coordinates"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap().to_string()).collect()
}

/// Every body origin and rotation of the imported model at OpenSim's 100
/// poses, to 1e-9 m and 1e-9: the imported model evaluates the same
/// closed-form chain (offset frames, SpatialTransforms, SimmSplines) in
/// double precision, so both differ by round-off (~1e-15 per operation over
/// at most ~10 joints of |p| ~ 1 m; sinew-osim's own kinematics meets
/// OpenSim's to 2.7e-15 m). A coupled coordinate is computed by sinew from
/// its independent one, OpenSim's assembled value (accuracy 1e-9) is not used.
fn poses_match(stem: &str, allow_partial: bool) {
    let (model, _) = imported(stem, allow_partial);
    let fx = json(&root().join(format!("tests/fixtures/opensim/{stem}/poses.json")));
    let names = names_of(&fx);
    let mut d = Dynamics::new(&model);
    let u = vec![0.0; model.n_coords];
    let (mut ep, mut er, mut n) = (0.0f64, 0.0f64, 0);
    let bodies = fx["bodies"].as_array().unwrap().len();
    for pose in fx["poses"].as_array().unwrap() {
        let q = q_of(&model, &names, &floats(&pose["q"]));
        d.fwd_kinematics(&q, &u);
        for (k, body) in model.bodies.iter().enumerate().skip(1) {
            let o = &pose["bodies"][&body.name];
            let p = floats(&o["p"]);
            let r: Vec<Vec<f64>> = o["R"].as_array().unwrap().iter().map(floats).collect();
            let r = Matrix3::new(r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]);
            ep = ep.max((d.ws.frames[k].pos - Vector3::new(p[0], p[1], p[2])).amax());
            er = er.max((d.ws.frames[k].rot - r).amax());
            n += 1;
        }
    }
    println!("{stem}: {n} body poses, max |dp| = {ep:.3e} m, max |dR| = {er:.3e}");
    assert_eq!(n, 100 * bodies, "every OpenSim body at every pose");
    assert!(ep <= 1e-9 && er <= 1e-9, "{stem}: pose error {ep:.3e} m, rotation error {er:.3e}");
}

#[test]
fn arm26_body_poses_match_opensim() {
    poses_match("arm26", false);
}

#[test]
fn leg6dof9musc_body_poses_match_opensim() {
    poses_match("leg6dof9musc", false);
}

#[test]
fn gait10dof18musc_body_poses_match_opensim() {
    poses_match("gait10dof18musc", false);
}

#[test]
fn toy_landing_body_poses_match_opensim() {
    poses_match("ToyLandingModel", true);
}

#[test]
fn rajagopal_body_poses_match_opensim() {
    poses_match("Rajagopal2016", true);
}

/// Path lengths and moment arms of the imported muscles against OpenSim's at
/// every fixture pose the fixture does not exclude (a path change or length
/// jump within ±1e-3, or OpenSim's moment arm departing from −dL/dq), with
/// sinew's moment arms `path_moment_arms` (exact, from the partial velocities).
///
/// - Straight paths (no wrap active in OpenSim nor in sinew): lengths and
///   moment arms to 1e-9 m. The same points in the same frames (conditional
///   points dropped outside their range, moving points at their functions of
///   the clamped coordinate) in double precision: round-off only
///   (sinew-osim's own lengths meet OpenSim's to 1.8e-15 m).
/// - Paths over the same wrap surfaces: sinew's wrap is the shortest path over
///   the surface, OpenSim's is not always taut. The bounds are the ones
///   `tests/suite/arm26_paths.rs` measures and explains for arm26 (sinew
///   longer by at most OpenSim's ellipsoid chord deficit, 3e-6 m; shorter by
///   OpenSim's non-taut cylinder and plane-section ellipsoid paths, up to
///   1.9e-4 m in sinew-wrap's scans, so 2e-4 m). Their moment arms differ by
///   the slope of that length difference, whose scale there is 4.8e-5 m over
///   ~1 rad of motion: 5e-5 m (measured: arm26 2.7e-6 m, Rajagopal2016 1.4e-5 m).
/// - Paths over other surfaces than OpenSim's only for the reasons explained
///   there: a cylinder contact past its ends (sinew's cylinder is infinite),
///   a path point inside a surface, two surfaces competing for one segment.
///
/// Coordinates sinew eliminates (locked, coupled) have no moment arm of their
/// own; along a coupler OpenSim's moment arm is the total derivative, which is
/// what sinew's independent coordinate gives.
fn paths_match(stem: &str, allow_partial: bool) {
    let (model, _) = imported(stem, allow_partial);
    let fx = json(&root().join(format!("tests/fixtures/opensim/{stem}/poses.json")));
    let names = names_of(&fx);
    let mut d = Dynamics::new(&model);
    let u = vec![0.0; model.n_coords];
    let (mut el, mut er, mut nl, mut nr) = (0.0f64, 0.0f64, 0, 0);
    let (mut longer, mut shorter, mut erw, mut nw, mut other) = (0.0f64, 0.0f64, 0.0f64, 0, 0);
    for pose in fx["poses"].as_array().unwrap() {
        let q = q_of(&model, &names, &floats(&pose["q"]));
        d.fwd_kinematics(&q, &u);
        d.fwd_paths(&q, &u).unwrap();
        for (i, mu) in model.muscles.iter().enumerate() {
            let o = &pose["muscles"][&mu.name];
            if o["excluded"].as_bool().unwrap() {
                continue;
            }
            let os: Vec<&str> = o["wrap_active"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
            let path = d.current_path(i);
            let mine: Vec<&str> = path.segments.iter().flatten().map(|w| model.wrap_surfaces[w.surface].name.as_str()).collect();
            let dl = path.length - o["length"].as_f64().unwrap();
            if mine != os {
                let past_ends = path.segments.iter().flatten().any(|w| !w.ground.local.within_length && !os.contains(&model.wrap_surfaces[w.surface].name.as_str()));
                let explained = past_ends || !path.skipped.is_empty() || os.len() > 1;
                assert!(explained, "{stem} {}: sinew wraps {mine:?}, OpenSim {os:?}", mu.name);
                other += 1;
                continue;
            }
            let arms = d.path_moment_arms(i);
            let mut arm_error = 0.0f64;
            for (c, r) in o["moment_arms"].as_object().unwrap() {
                if let Some(CoordinateRole::Independent(k)) = model.coordinates.iter().find(|x| x.name == *c).map(|x| x.role) {
                    arm_error = arm_error.max((arms[k] - r.as_f64().unwrap()).abs());
                    if os.is_empty() { nr += 1 }
                }
            }
            if os.is_empty() {
                el = el.max(dl.abs());
                er = er.max(arm_error);
                nl += 1;
            } else {
                longer = longer.max(dl);
                shorter = shorter.max(-dl);
                erw = erw.max(arm_error);
                nw += 1;
            }
        }
    }
    println!(
        "{stem}: {nl} straight paths, max |dL| {el:.3e} m, {nr} moment arms, max |dr| {er:.3e} m; \
         {nw} over the same surfaces as OpenSim, sinew longer by {longer:.2e} m, shorter by {shorter:.2e} m, max |dr| {erw:.2e} m; {other} over other surfaces"
    );
    assert!(nl > 0 && nr > 0, "nothing compared");
    assert!(el <= 1e-9 && er <= 1e-9, "{stem}: straight paths: length error {el:.3e} m, moment arm error {er:.3e} m");
    assert!(longer <= 3e-6 && shorter <= 2e-4 && erw <= 5e-5, "{stem}: wrapped paths: longer {longer:.3e}, shorter {shorter:.3e}, moment arms {erw:.3e} m");
}

#[test]
fn arm26_paths_match_opensim() {
    paths_match("arm26", false);
}

#[test]
fn leg6dof9musc_paths_match_opensim() {
    paths_match("leg6dof9musc", false);
}

#[test]
fn gait10dof18musc_paths_match_opensim() {
    paths_match("gait10dof18musc", false);
}

#[test]
fn toy_landing_paths_match_opensim() {
    paths_match("ToyLandingModel", true);
}

#[test]
fn rajagopal_paths_match_opensim() {
    paths_match("Rajagopal2016", true);
}

/// `sinew import` (what the command runs) of a mutated copy of a fixture
/// model: the error, which must name the file with a line.
fn import_error(stem: &str, from: &str, to: &str, allow_partial: bool) -> String {
    let text = std::fs::read_to_string(osim(stem)).unwrap();
    assert!(text.contains(from), "{from:?} not in {stem}.osim");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.osim");
    std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
    let args = sinew::import::ImportArgs { model: bad, out: dir.path().join("out"), allow_partial, overlay: None };
    let e = format!("{:#}", sinew::import::import_command(&args).expect_err("refused"));
    let at = e.find("bad.osim:").unwrap_or_else(|| panic!("no file in: {e}"));
    assert!(e[at + 9..].starts_with(|c: char| c.is_ascii_digit()), "no line in: {e}");
    e
}

#[test]
fn broken_xml_is_refused_with_its_line() {
    let e = import_error("arm26", "</BodySet>", "</BodySe>", false);
    assert!(e.contains("expected well-formed XML"), "{e}");
}

#[test]
fn missing_socket_is_refused_naming_the_joint() {
    let e = import_error("arm26", "<socket_child_frame>base_offset</socket_child_frame>", "", false);
    assert!(e.contains("WeldJoint[@name=offset]") && e.contains("socket_child_frame"), "{e}");
}

#[test]
fn joint_with_a_missing_parent_is_refused() {
    let e = import_error("arm26", "<socket_parent>/bodyset/base</socket_parent>", "<socket_parent>/bodyset/nobody</socket_parent>", false);
    assert!(e.contains("/bodyset/nobody"), "{e}");
}

#[test]
fn spline_with_mismatched_knots_is_refused() {
    let e = import_error("leg6dof9musc", "<x> -2.0944 -1.74533 ", "<x> -2.0944 ", false);
    assert!(e.contains("SimmSpline") && e.contains("TransformAxis[@name=translation1]"), "{e}");
}

#[test]
fn negative_optimal_fiber_length_is_refused() {
    let e = import_error("arm26", "<optimal_fiber_length>0.13400000000000001</optimal_fiber_length>", "<optimal_fiber_length>-0.134</optimal_fiber_length>", false);
    assert!(e.contains("Thelen2003Muscle[@name=TRIlong]") && e.contains("optimal_fiber_length") && e.contains("-0.134"), "{e}");
}

#[test]
fn unknown_function_type_is_refused() {
    let text = std::fs::read_to_string(osim("leg6dof9musc")).unwrap();
    let first = text.find("<SimmSpline>").unwrap();
    let close = first + text[first..].find("</SimmSpline>").unwrap();
    let block = &text[first..close + "</SimmSpline>".len()];
    let e = import_error("leg6dof9musc", block, &block.replace("SimmSpline", "WobblySpline"), false);
    assert!(e.contains("WobblySpline"), "{e}");
}

#[test]
fn reversed_joint_is_refused() {
    let e = import_error("arm26", "<socket_child_frame>base_offset</socket_child_frame>", "<socket_child_frame>ground_offset</socket_child_frame>", false);
    assert!(e.contains("WeldJoint[@name=offset]") && e.contains("reversed joints are not supported"), "{e}");
}

/// Without `allow_partial` every element sinew does not model is listed,
/// each with its line and path; with it, they are left out and listed in
/// the README and `import.left_out` (which `sinew check` prints).
#[test]
fn untranslatable_elements_are_listed_or_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let args = |allow_partial| sinew::import::ImportArgs { model: osim("ToyLandingModel"), out: dir.path().to_path_buf(), allow_partial, overlay: None };
    let e = format!("{:#}", sinew::import::import_command(&args(false)).expect_err("refused"));
    assert!(e.starts_with("12 elements of"), "{e}");
    assert!(e.contains("ToyLandingModel.osim:8109: /OpenSimDocument/Model[@name=ToyLandingModel]/ForceSet/objects/BushingForce[@name=BackBushing]: "), "{e}");
    let summary = sinew::import::import_command(&args(true)).unwrap();
    assert!(summary.contains("12 left out"), "{summary}");
    let readme = std::fs::read_to_string(dir.path().join("README.md")).unwrap();
    assert!(readme.contains("- BushingForce `BackBushing` (line 8109)"), "{readme}");
    let check = sinew::check::check_model(&dir.path().join("ToyLandingModel.yaml")).unwrap();
    assert!(check.contains("12 element(s) left out") && check.contains("left out: BushingForce `BackBushing` (line 8109)"), "{check}");
}

/// The overlay makes a body flexible; re-importing with `<out>/overlay.yaml`
/// (used by default) gives the same files, byte for byte; an overlay naming
/// no body of the model is refused with its line.
#[test]
fn overlay_is_merged_and_reimport_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    let overlay = dir.path().join("my_overlay.yaml");
    std::fs::write(&overlay, "# test overlay\nflexible_links:\n  - link: r_humerus\n    length: 0.2904\n    axis: [0, -1, 0]\n    bending_direction: [1, 0, 0]\n    youngs_modulus: 17.0e9\n    second_moment_of_area: 7.3e-9\n    surface_distance: 0.01\n    elements: 2\n").unwrap();
    let out = dir.path().join("arm26");
    let args = |overlay| sinew::import::ImportArgs { model: osim("arm26"), out: out.clone(), allow_partial: false, overlay };
    sinew::import::import_command(&args(Some(overlay.clone()))).unwrap();
    let model = sinew_model::load(&out.join("arm26.yaml")).unwrap();
    assert_eq!(model.flexible.len(), 1);
    let files = ["arm26.yaml", "arm26.urdf", "README.md", "overlay.yaml"];
    let first: Vec<String> = files.iter().map(|f| std::fs::read_to_string(out.join(f)).unwrap()).collect();
    sinew::import::import_command(&args(None)).unwrap();
    let second: Vec<String> = files.iter().map(|f| std::fs::read_to_string(out.join(f)).unwrap()).collect();
    assert!(first == second, "re-import changed the files");
    std::fs::write(&overlay, "flexible_links:\n  - link: r_femur\n    length: 0.4\n").unwrap();
    let e = format!("{:#}", sinew::import::import_command(&args(Some(overlay))).unwrap_err());
    assert!(e.contains("my_overlay.yaml:2: flexible_links[0].link: expected a body of") && e.contains("found `r_femur`"), "{e}");
}

/// The shipped imported models are what `sinew import` gives today from their
/// `.osim` and overlay (byte for byte), and they load.
#[test]
fn shipped_models_are_current_imports() {
    for stem in ["arm26", "gait10dof18musc"] {
        let dir = root().join("models").join(stem);
        let mut options = sinew_import::Options::new(stem, &format!("{stem}.osim"));
        options.overlay = Some(sinew_import::Overlay::read(&dir.join("overlay.yaml")).unwrap());
        options.picture = Some(format!("{stem}.png"));
        let out = sinew_import::import_file(&dir.join(format!("{stem}.osim")), &options).unwrap_or_else(|e| panic!("{e}"));
        for (file, text) in [(format!("{stem}.yaml"), &out.yaml), (format!("{stem}.urdf"), &out.urdf), ("README.md".to_string(), &out.readme)] {
            assert!(std::fs::read_to_string(dir.join(&file)).unwrap() == *text, "models/{stem}/{file} differs from a fresh import: re-run `sinew import`");
        }
        let model = sinew_model::load(&dir.join(format!("{stem}.yaml"))).unwrap_or_else(|e| panic!("{e}"));
        assert!(!model.flexible.is_empty());
    }
}
