//! Muscles: the three OpenSim classes with every property under its OpenSim
//! name (`model: opensim_*`, docs/model-format.md), their GeometryPaths
//! (path points, ConditionalPathPoints as `active_when`, MovingPathPoints as
//! `moving`, PathWraps as `wraps`) and the wrap objects as `wrap_surfaces`.

use sinew_osim::{FrameRef, Muscle, MuscleClass, PathPoint, PathPointKind, WrapObject, WrapShape};

use crate::error::ImportError;
use crate::frames::place;
use crate::text::{self, function, num, vec3};
use crate::Tx;

/// OpenSim's `Muscle` defaults of the three required properties
/// (`Muscle::constructProperties`): F_o 1000 N, l_o 0.1 m, l_ts 0.2 m.
const DEFAULT_FMAX: f64 = 1000.0;
const DEFAULT_LOPT: f64 = 0.1;
const DEFAULT_LTS: f64 = 0.2;

/// How sinew's wrapping differs from OpenSim's, for every wrap surface.
pub(crate) const WRAP_NOTE: &str = "wrapped by sinew's own algorithm (shortest path over the surface, continuous in q), not OpenSim's hybrid/midpoint/axial methods, which jump where OpenSim's wrap switches on or off";

/// The `wrap_surfaces` section: every active wrap object of ground and the bodies.
pub(crate) fn wrap_surfaces(tx: &mut Tx<'_>) -> String {
    let m = tx.m;
    let mut s = String::new();
    let owners = std::iter::once((None, &m.ground_wrap_objects)).chain(m.bodies.iter().enumerate().map(|(b, body)| (Some(b), &body.wrap_objects)));
    for (body, objects) in owners {
        for w in objects {
            if let Some(line) = wrap_surface(tx, body, w) {
                s += &line;
            }
        }
    }
    if s.is_empty() { s } else { format!("\n# OpenSim's wrap objects (translation [m] and body-fixed XYZ orientation [rad] in the link frame).\nwrap_surfaces:\n{s}") }
}

fn wrap_surface(tx: &mut Tx<'_>, body: Option<usize>, w: &WrapObject) -> Option<String> {
    let (kind, size) = match &w.shape {
        WrapShape::Cylinder { radius, length } => ("WrapCylinder", format!("shape: cylinder, radius: {}, length: {}", num(radius.unwrap_or(1.0)), num(length.unwrap_or(1.0)))),
        WrapShape::Sphere { radius } => ("WrapSphere", format!("shape: sphere, radius: {}", num(radius.unwrap_or(1.0)))),
        WrapShape::Ellipsoid { dimensions } => {
            let d = dimensions.map_or([1.0; 3], |d| [d.x, d.y, d.z]);
            ("WrapEllipsoid", format!("shape: ellipsoid, semi_axes: {}", vec3(&d)))
        }
        WrapShape::Torus { .. } => {
            let path = format!("{}/WrapObjectSet/objects/WrapTorus[@name={}]", body_path(tx, body), w.name);
            tx.left_out("WrapTorus", &w.name, w.line, &path, "sinew wraps over cylinders, spheres and ellipsoids only; the paths over it are imported without it");
            return None;
        }
    };
    let path = format!("{}/WrapObjectSet/objects/{kind}[@name={}]", body_path(tx, body), w.name);
    if w.active == Some(false) {
        tx.ok(kind, &w.name, w.line, &path, Some("inactive in the file: OpenSim does not wrap over it, so it is not included".into()));
        return None;
    }
    let (owner, t) = tx.attach(body, w.translation.map_or([0.0; 3], |v| [v.x, v.y, v.z]));
    let o = w.xyz_body_rotation.map_or([0.0; 3], |v| [v.x, v.y, v.z]);
    let quadrant = match w.quadrant.as_deref() {
        None | Some("all") => String::new(),
        Some(q) => format!(", quadrant: {}", text::quote(q)),
    };
    tx.approx(kind, &w.name, w.line, &path, WRAP_NOTE);
    Some(format!("  - {{ name: {}, body: {}, {size}, translation: {}, orientation: {}{quadrant} }}\n", text::name(&w.name), text::name(&owner), vec3(&t), vec3(&o)))
}

fn body_path(tx: &Tx<'_>, body: Option<usize>) -> String {
    match body {
        Some(b) => tx.elem("BodySet", "Body", &tx.m.bodies[b].name),
        None => format!("/OpenSimDocument/Model[@name={}]/Ground[@name={}]", tx.m.name, tx.m.ground_name),
    }
}

/// The `muscles` section.
pub(crate) fn translate(tx: &mut Tx<'_>) -> Result<String, ImportError> {
    let mut s = String::new();
    let muscles: Vec<&Muscle> = tx.m.muscles().collect();
    for mu in muscles {
        if let Some(text) = muscle(tx, mu)? {
            s += &text;
        }
    }
    Ok(if s.is_empty() { s } else { format!("\n# OpenSim's muscles: every property under its OpenSim name (absent ones take the class's OpenSim default).\nmuscles:\n{s}") })
}

fn muscle(tx: &mut Tx<'_>, mu: &Muscle) -> Result<Option<String>, ImportError> {
    let class = mu.class.class();
    let path = tx.elem("ForceSet", class, &mu.name);
    let p = &mu.props;
    if p.applies_force == Some(false) {
        tx.ok(class, &mu.name, mu.line, &path, Some("appliesForce false: OpenSim applies no force, so it is not included".into()));
        return Ok(None);
    }
    let model = match mu.class {
        MuscleClass::Thelen2003 => "opensim_thelen2003",
        MuscleClass::Millard2012Equilibrium => "opensim_millard2012",
        MuscleClass::DeGrooteFregly2016 => "opensim_degroote2016",
    };
    let mut notes = Vec::new();
    let mut req = |v: Option<f64>, d: f64, what: &str| {
        if v.is_none() {
            notes.push(format!("{what} absent: OpenSim's default {} written", num(d)));
        }
        v.unwrap_or(d)
    };
    let mut s = format!("  - name: {}\n    model: {model}\n", text::name(&mu.name));
    s += &format!("    max_isometric_force: {}\n", num(req(p.max_isometric_force, DEFAULT_FMAX, "max_isometric_force")));
    s += &format!("    optimal_fiber_length: {}\n", num(req(p.optimal_fiber_length, DEFAULT_LOPT, "optimal_fiber_length")));
    s += &format!("    tendon_slack_length: {}\n", num(req(p.tendon_slack_length, DEFAULT_LTS, "tendon_slack_length")));
    let t = mu.class == MuscleClass::Thelen2003;
    let mi = mu.class == MuscleClass::Millard2012Equilibrium;
    let dg = mu.class == MuscleClass::DeGrooteFregly2016;
    let scalars: [(&str, Option<f64>, bool); 19] = [
        ("pennation_angle_at_optimal", p.pennation_angle_at_optimal, true),
        ("max_contraction_velocity", p.max_contraction_velocity, true),
        ("activation_time_constant", p.activation_time_constant, true),
        ("deactivation_time_constant", p.deactivation_time_constant, true),
        ("minimum_activation", p.minimum_activation, t || mi),
        ("maximum_pennation_angle", p.maximum_pennation_angle, t || mi),
        ("FmaxTendonStrain", p.fmax_tendon_strain, t),
        ("FmaxMuscleStrain", p.fmax_muscle_strain, t),
        ("KshapeActive", p.kshape_active, t),
        ("KshapePassive", p.kshape_passive, t),
        ("Af", p.af, t),
        ("Flen", p.flen, t),
        ("fv_linear_extrap_threshold", p.fv_linear_extrap_threshold, t),
        ("fiber_damping", p.fiber_damping, mi || dg),
        ("active_force_width_scale", p.active_force_width_scale, dg),
        ("passive_fiber_strain_at_one_norm_force", p.passive_fiber_strain_at_one_norm_force, dg),
        ("tendon_strain_at_one_norm_force", p.tendon_strain_at_one_norm_force, dg),
        ("activation_dynamics_smoothing", p.activation_dynamics_smoothing, dg),
        ("__none", None, false),
    ];
    for (key, v, ours) in scalars {
        match (v, ours) {
            (Some(v), true) => s += &format!("    {key}: {}\n", num(v)),
            (Some(v), false) => tx.left_out(key, &mu.name, mu.line, &format!("{path}/{key}"), format!("{} is not a property of {class} in sinew (OpenSim ignores it for this class too)", num(v))),
            _ => {}
        }
    }
    flags(tx, mu, &path, &mut s, mi || dg, dg);
    if mi {
        s += &millard_curves(mu);
    }
    controls(tx, mu, &path);
    s += &path_text(tx, mu, &path)?;
    tx.ok(class, &mu.name, mu.line, &path, (!notes.is_empty()).then(|| notes.join("; ")));
    Ok(Some(s))
}

/// Boolean properties and the initial-state properties.
fn flags(tx: &mut Tx<'_>, mu: &Muscle, path: &str, s: &mut String, rigid_ok: bool, dg: bool) {
    let p = &mu.props;
    if let Some(b) = p.ignore_tendon_compliance {
        if rigid_ok {
            *s += &format!("    ignore_tendon_compliance: {b}\n");
        } else if b {
            tx.left_out("ignore_tendon_compliance", &mu.name, mu.line, &format!("{path}/ignore_tendon_compliance"), "true: sinew's Thelen2003Muscle has an elastic tendon only (as OpenSim's)");
        }
    }
    if let Some(b) = p.ignore_passive_fiber_force.filter(|_| dg) {
        *s += &format!("    ignore_passive_fiber_force: {b}\n");
    }
    if p.ignore_activation_dynamics == Some(true) {
        tx.left_out("ignore_activation_dynamics", &mu.name, mu.line, &format!("{path}/ignore_activation_dynamics"), "true: sinew's OpenSim muscles always integrate their activation dynamics");
    }
    if dg && p.tendon_compliance_dynamics_mode.as_deref() == Some("implicit") {
        tx.approx("tendon_compliance_dynamics_mode", &mu.name, mu.line, &format!("{path}/tendon_compliance_dynamics_mode"), "implicit: sinew integrates the explicit form (the same equations, normalized tendon force as the state)");
    }
    let init: [(&str, Option<f64>); 3] = [
        ("default_activation", p.default_activation),
        ("default_fiber_length", p.default_fiber_length),
        ("default_normalized_tendon_force", p.default_normalized_tendon_force),
    ];
    for (key, v) in init {
        if let Some(v) = v {
            tx.approx(key, &mu.name, mu.line, &format!("{path}/{key}"), format!("{}: a scenario sets the initial activation (default: the steady state of the excitation) and the fibre starts in OpenSim's equilibrateMuscles equilibrium", num(v)));
        }
    }
}

/// `min_control`/`max_control` other than [0, 1].
fn controls(tx: &mut Tx<'_>, mu: &Muscle, path: &str) {
    let p = &mu.props;
    let (lo, hi) = (p.min_control.unwrap_or(0.0), p.max_control.unwrap_or(1.0));
    if lo != 0.0 || hi != 1.0 {
        tx.approx("min_control/max_control", &mu.name, mu.line, &format!("{path}/min_control"), format!("[{}, {}]: sinew clamps a muscle's excitation to [0, 1]", num(lo), num(hi)));
    }
}

/// Millard's four curves, each with the parameters the file gives.
fn millard_curves(mu: &Muscle) -> String {
    let mut s = String::new();
    let mut curve = |key: &str, fields: &[(&str, Option<f64>)]| {
        let given: Vec<String> = fields.iter().filter_map(|(k, v)| v.map(|v| format!("{k}: {}", num(v)))).collect();
        if !given.is_empty() {
            s += &format!("    {key}: {{ {} }}\n", given.join(", "));
        }
    };
    if let Some(c) = &mu.active_force_length {
        let p = &c.props;
        curve("active_force_length_curve", &[
            ("min_norm_active_fiber_length", p.min_norm_active_fiber_length),
            ("transition_norm_fiber_length", p.transition_norm_fiber_length),
            ("max_norm_active_fiber_length", p.max_norm_active_fiber_length),
            ("shallow_ascending_slope", p.shallow_ascending_slope),
            ("minimum_value", p.minimum_value),
        ]);
    }
    if let Some(c) = &mu.force_velocity {
        let p = &c.props;
        curve("force_velocity_curve", &[
            ("concentric_slope_at_vmax", p.concentric_slope_at_vmax),
            ("concentric_slope_near_vmax", p.concentric_slope_near_vmax),
            ("isometric_slope", p.isometric_slope),
            ("eccentric_slope_at_vmax", p.eccentric_slope_at_vmax),
            ("eccentric_slope_near_vmax", p.eccentric_slope_near_vmax),
            ("max_eccentric_velocity_force_multiplier", p.max_eccentric_velocity_force_multiplier),
            ("concentric_curviness", p.concentric_curviness),
            ("eccentric_curviness", p.eccentric_curviness),
        ]);
    }
    if let Some(c) = &mu.fiber_force_length {
        let p = &c.props;
        curve("fiber_force_length_curve", &[
            ("strain_at_zero_force", p.strain_at_zero_force),
            ("strain_at_one_norm_force", p.strain_at_one_norm_force),
            ("stiffness_at_low_force", p.stiffness_at_low_force),
            ("stiffness_at_one_norm_force", p.stiffness_at_one_norm_force),
            ("curviness", p.curviness),
        ]);
    }
    if let Some(c) = &mu.tendon_force_length {
        let p = &c.props;
        curve("tendon_force_length_curve", &[
            ("strain_at_one_norm_force", p.strain_at_one_norm_force),
            ("stiffness_at_one_norm_force", p.stiffness_at_one_norm_force),
            ("norm_force_at_toe_end", p.norm_force_at_toe_end),
            ("curviness", p.curviness),
        ]);
    }
    s
}

/// `path:` with its points and wraps.
fn path_text(tx: &mut Tx<'_>, mu: &Muscle, path: &str) -> Result<String, ImportError> {
    let gp = &mu.path;
    let mut s = String::from("    path:\n      points:\n");
    for pt in &gp.points {
        s += &point(tx, pt, &format!("{path}/GeometryPath/PathPointSet/objects/PathPoint[@name={}]", pt.name))?;
    }
    let mut wraps = String::new();
    for w in &gp.wraps {
        let wpath = format!("{path}/GeometryPath/PathWrapSet/objects/PathWrap");
        let Some(kind) = wrap_kind(tx, &w.wrap_object) else {
            continue;
        };
        if kind.is_none() {
            // inactive or a torus: recorded with the wrap object
            continue;
        }
        let range = match w.range {
            Some([a, b]) if a != -1 || b != -1 => format!(", range: [{}, {}]", if a == -1 { 1 } else { a }, if b == -1 { gp.points.len() as i64 } else { b }),
            _ => String::new(),
        };
        if w.method.as_deref().is_some_and(|m| m != "hybrid") {
            tx.approx("PathWrap", w.name.as_deref().unwrap_or(""), w.line, &wpath, format!("method `{}`: {WRAP_NOTE}", w.method.as_deref().unwrap_or("")));
        }
        wraps += &format!("        - {{ surface: {}{range} }}\n", text::name(&w.wrap_object));
    }
    if !wraps.is_empty() {
        s += "      wraps:\n";
        s += &wraps;
    }
    Ok(s)
}

/// `Some(Some(kind))` for an active wrap object of a supported shape,
/// `Some(None)` for one not included, `None` if there is none of that name.
fn wrap_kind(tx: &Tx<'_>, name: &str) -> Option<Option<&'static str>> {
    let m = tx.m;
    let w = m.ground_wrap_objects.iter().chain(m.bodies.iter().flat_map(|b| b.wrap_objects.iter())).find(|w| w.name == name)?;
    if w.active == Some(false) || matches!(w.shape, WrapShape::Torus { .. }) {
        return Some(None);
    }
    Some(Some("wrap"))
}

/// One path point: fixed, conditional or moving, its location in the link frame.
fn point(tx: &mut Tx<'_>, pt: &PathPoint, path: &str) -> Result<String, ImportError> {
    let placed = place(tx.m, pt.parent.frame).map_err(|e| tx.hard(pt.parent.line, &format!("{path}/socket_parent_frame"), "a frame fixed in a body", e))?;
    let loc = pt.location.map_or(nalgebra::Point3::origin(), nalgebra::Point3::from);
    let p = placed.iso * loc;
    let (body, p) = match pt.kind {
        PathPointKind::Moving { .. } => (tx.attach_moving(placed.body, &pt.name, pt.line, path), [p.x, p.y, p.z]),
        _ => tx.attach(placed.body, [p.x, p.y, p.z]),
    };
    let body = text::name(&body);
    let pos = vec3(&p);
    let coord = |r: &sinew_osim::CoordSocket| tx.m.coordinate(r.coordinate).map_or("?".to_string(), |c| text::name(&c.name));
    Ok(match &pt.kind {
        PathPointKind::Fixed => format!("        - {{ body: {body}, position: {pos} }}    # {}\n", pt.name),
        PathPointKind::Conditional { coordinate, range } => format!(
            "        - {{ body: {body}, position: {pos}, active_when: {{ coordinate: {}, range: [{}, {}] }} }}    # {}\n",
            coord(coordinate), num(range[0]), num(range[1]), pt.name
        ),
        PathPointKind::Moving { x, y, z, x_coordinate, y_coordinate, z_coordinate } => {
            if !matches!(pt.parent.frame, FrameRef::Body(_) | FrameRef::Ground) {
                return Err(tx.hard(pt.parent.line, &format!("{path}/socket_parent_frame"), "a MovingPathPoint on a body frame (its functions give the location in that frame)", format!("`{}`, an offset frame", pt.parent.path)));
            }
            let comp = |f: &Option<sinew_osim::Function>, c: &Option<sinew_osim::CoordSocket>| {
                let f = f.as_ref().map_or_else(|| "{ constant: 0.0 }".to_string(), function);
                match c {
                    Some(c) => format!("{{ coordinate: {}, function: {f} }}", coord(c)),
                    None => format!("{{ function: {f} }}"),
                }
            };
            format!(
                "        - body: {body}    # {}\n          moving:\n            x: {}\n            y: {}\n            z: {}\n",
                pt.name, comp(x, x_coordinate), comp(y, y_coordinate), comp(z, z_coordinate)
            )
        }
    })
}
