//! Bad conditional and moving path points, wrap surfaces and path wraps: each
//! error names the file, the line, the field, what was expected and what was found.

use std::path::Path;

use sinew_model::load_from_strs;

const URDF: &str = r#"<robot name="t">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0 0 -0.15"/><mass value="1.5"/><inertia ixx="0.02" iyy="0.02" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lower">
    <inertial><origin xyz="0 0 -0.1"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0"/><parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <origin xyz="0 0 -0.3"/><parent link="upper"/><child link="lower"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="2.2" effort="1" velocity="1"/>
  </joint>
</robot>
"#;

const YAML: &str = r#"name: t
urdf: t.urdf
flexible_links:
  - link: upper
    length: 0.3
    axis: [0, 0, -1]
    youngs_modulus: 17.0e9
    second_moment_of_area: 2.6e-9
    surface_distance: 0.007
wrap_surfaces:
  - name: elbow_cyl
    body: upper
    shape: cylinder
    radius: 0.015
    length: 0.05
    translation: [0.0, 0.0, -0.29]
    orientation: [0, 1.5707963267948966, 0]
    quadrant: "-y"
  - { name: ball, body: lower, shape: sphere, radius: 0.01, translation: [0, 0, -0.02] }
  - { name: egg, body: base, shape: ellipsoid, semi_axes: [0.03, 0.02, 0.025] }
muscles:
  - name: m
    max_isometric_force: 400.0
    optimal_fiber_length: 0.05
    tendon_slack_length: 0.05
    activation: { tau_act: 0.01, tau_deact: 0.04 }
    tendon: { model: thelen2003, strain_at_max_force: 0.033 }
    active_force_length: { model: thelen2003, gamma: 0.5 }
    passive_force_length: { model: thelen2003, k_pe: 4.0, e0: 0.6 }
    force_velocity: { model: thelen2003, af: 0.3, flen: 1.8 }
    path:
      points:
        - { body: base, position: [0.0, 0.0, 0.05] }
        - { body: upper, position: [0.03, -0.02, -0.1], active_when: { coordinate: elbow, range: [0.0, 0.8] } }
        - { body: upper, moving: { x: { coordinate: shoulder, function: { linear: { slope: 0.01, intercept: 0.02 } } }, z: { function: { constant: -0.2 } } } }
        - { body: lower, moving: { y: { coordinate: elbow, function: { simm_spline: { x: [0, 1, 2], y: [0.0, 0.01, 0.015] } } }, z: { function: { constant: -0.06 } } } }
      wraps:
        - { surface: egg, range: [1, 2] }
        - { surface: elbow_cyl }
"#;

const YN: &str = "dir/t.yaml";

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("{needle:?} not in text")) + 1
}

/// Replaces exactly one occurrence.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
    text.replacen(from, to, 1)
}

/// The model with `from` replaced by `to` is refused with an error at the
/// line holding `to` (or `at`), naming `field` and containing `parts`.
fn refused(from: &str, to: &str, at: &str, field: &str, parts: &[&str]) {
    let y = edit(YAML, from, to);
    let msg = match load_from_strs(&y, Path::new(YN), URDF, Path::new("dir/t.urdf")) {
        Ok(_) => panic!("{to:?}: expected an error"),
        Err(e) => e.to_string(),
    };
    let line = line_of(&y, if at.is_empty() { to.trim_end_matches('\n') } else { at });
    assert!(msg.starts_with(&format!("{YN}:{line}: {field}: ")), "message {msg:?} should start with {YN}:{line}: {field}: ");
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} lacks {p:?}");
    }
}

#[test]
fn the_path_model_loads() {
    let m = load_from_strs(YAML, Path::new(YN), URDF, Path::new("dir/t.urdf")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.wrap_surfaces.len(), 3);
    let mu = &m.muscles[0];
    assert!(mu.path_points[1].active_when.is_some() && mu.path_points[2].moving.is_some());
    assert_eq!(mu.wraps[0].range, (0, 1));
    assert_eq!(mu.wraps[1].range, (0, 3));
    // A moving point's summary position is its location at the default coordinates (0).
    assert!((mu.path_points[2].position - nalgebra::Vector3::new(0.02, 0.0, -0.2)).norm() < 1e-15);
}

#[test]
fn bad_wrap_surfaces() {
    refused("    radius: 0.015\n", "    radius: -0.015\n", "", "wrap_surfaces[0].radius", &["expected a finite number > 0 [m]", "found -0.015"]);
    refused("    length: 0.05\n", "", "- name: elbow_cyl", "wrap_surfaces[0].length", &["required for shape cylinder", "found none"]);
    refused("    quadrant: \"-y\"\n", "    quadrant: \"+w\"\n", "", "wrap_surfaces[0].quadrant", &["one of all", "+x", "found \"+w\""]);
    refused("    quadrant: \"-y\"\n", "    quadrant: \"z\"\n", "", "wrap_surfaces[0].quadrant", &["cylinder", "found"]);
    refused("    body: upper\n", "    body: humerus\n", "", "wrap_surfaces[0].body", &["the name of a URDF link", "found \"humerus\""]);
    refused("translation: [0.0, 0.0, -0.29]", "translation: [0.0, 0.0, -0.31]", "", "wrap_surfaces[0].translation", &["along the beam axis", "[0, 0.3] m", "found 0.31"]);
    refused("shape: sphere, radius: 0.01,", "shape: sphere, radius: 0.01, semi_axes: [1, 1, 1],", "", "wrap_surfaces[1].semi_axes", &["no such field for shape sphere"]);
    refused("semi_axes: [0.03, 0.02, 0.025]", "semi_axes: [0.03, 0.0, 0.025]", "", "wrap_surfaces[2].semi_axes[1]", &["expected a finite number > 0 [m]", "found 0"]);
    refused("name: ball,", "name: egg,", "name: egg, body: base", "wrap_surfaces[2].name", &["a unique wrap surface name", "\"egg\" a second time"]);
    refused("shape: sphere,", "shape: cone,", "", "wrap_surfaces[1].shape", &["unknown variant `cone`", "cylinder"]);
    refused("orientation: [0, 1.5707963267948966, 0]", "orientation: [0, .nan, 0]", "", "wrap_surfaces[0].orientation", &["three finite numbers [rad]", "NaN"]);
}

#[test]
fn bad_path_points() {
    refused("active_when: { coordinate: elbow,", "active_when: { coordinate: wrist,", "", "muscles[0].path.points[1].active_when.coordinate", &["the name of a joint coordinate", "shoulder, elbow", "found \"wrist\""]);
    refused("range: [0.0, 0.8]", "range: [0.8, 0.0]", "", "muscles[0].path.points[1].active_when.range", &["lo <= hi", "found [0.8, 0]"]);
    refused("range: [0.0, 0.8]", "range: [.inf, 0.8]", "", "muscles[0].path.points[1].active_when.range[0]", &["a finite number", "found inf"]);
    refused("{ body: upper, moving: { x:", "{ body: upper, position: [0, 0, -0.1], moving: { x:", "", "muscles[0].path.points[2].moving", &["either position", "or moving, not both"]);
    refused("{ body: base, position: [0.0, 0.0, 0.05] }", "{ body: base }", "", "muscles[0].path.points[0].position", &["a position [m]", "found none"]);
    refused("x: { coordinate: shoulder,", "x: { coordinate: hip,", "", "muscles[0].path.points[2].moving.x.coordinate", &["the name of a joint coordinate", "found \"hip\""]);
    refused("x: [0, 1, 2], y: [0.0, 0.01, 0.015]", "x: [0, 2, 1], y: [0.0, 0.01, 0.015]", "", "muscles[0].path.points[3].moving.y.function.simm_spline.x", &["increasing"]);
    // A moving point on the flexible link must keep its station (axis −z: z constant).
    refused("z: { function: { constant: -0.2 } }", "z: { coordinate: elbow, function: { linear: { slope: 0.01, intercept: -0.2 } } }", "", "muscles[0].path.points[2].moving.z", &["a constant component along the beam axis", "found a function of a coordinate"]);
    refused("z: { function: { constant: -0.2 } }", "z: { function: { constant: -0.4 } }", "", "muscles[0].path.points[2].moving.z", &["along the beam axis", "found 0.4 m"]);
    refused("z: { function: { constant: -0.2 } }", "z: { coordinate: elbow, function: { constant: -0.4 } }", "", "muscles[0].path.points[2].moving.z", &["along the beam axis", "found 0.4 m"]);
    refused("active_when: { coordinate: elbow, range: [0.0, 0.8] } }", "active_when: { coordinate: elbow, range: [0.0, 0.8] }, moving: { x: { function: { constant: 0.1 } } } }", "", "muscles[0].path.points[1].moving", &["not both"]);
}

#[test]
fn bad_path_wraps() {
    refused("- { surface: elbow_cyl }", "- { surface: knee }", "", "muscles[0].path.wraps[1].surface", &["the name of a wrap surface", "elbow_cyl, ball, egg", "found \"knee\""]);
    refused("{ surface: egg, range: [1, 2] }", "{ surface: egg, range: [3, 2] }", "", "muscles[0].path.wraps[0].range", &["first < last", "found [3, 2]"]);
    refused("{ surface: egg, range: [1, 2] }", "{ surface: egg, range: [1, 9] }", "", "muscles[0].path.wraps[0].range", &["in [1, 4]", "found [1, 9]"]);
    refused("- { surface: elbow_cyl }", "- { surface: egg }", "", "muscles[0].path.wraps[1].surface", &["not already listed", "\"egg\" a second time"]);
    refused("{ surface: egg, range: [1, 2] }", "{ surface: egg, range: [1, 2], method: hybrid }", "", "muscles[0].path.wraps[0].method", &["unknown field `method`", "expected `surface` or `range`"]);
}
