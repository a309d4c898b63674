//! Joints and coordinates: OpenSim's joints as URDF fixed joints at their
//! parent frames plus `custom_joints` entries (the presets for OpenSim's
//! built-in joints, the SpatialTransform for a CustomJoint); WeldJoints (and
//! CustomJoints without coordinates) as URDF fixed joints at the composed
//! transform; CoordinateCouplerConstraints as `coupled_coordinates`.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use sinew_osim::{Constraint, Coordinate, Joint, JointKind, SpatialTransform};

use crate::bodies::Tree;
use crate::error::ImportError;
use crate::frames::{offset_of, urdf_origin};
use crate::text::{self, function, num, vec3, xml};
use crate::Tx;

/// The joints' URDF elements and the YAML `custom_joints` section.
pub(crate) struct Joints {
    pub urdf: String,
    pub yaml: String,
}

/// The `custom_joints` preset of a built-in OpenSim joint.
fn preset(kind: &JointKind) -> Option<&'static str> {
    Some(match kind {
        JointKind::Pin => "pin",
        JointKind::Slider => "slider",
        JointKind::Universal => "universal",
        JointKind::Ball => "ball",
        JointKind::Gimbal => "gimbal",
        JointKind::Free => "free",
        JointKind::Planar => "planar",
        JointKind::Weld | JointKind::Custom(_) => return None,
    })
}

/// Translates every joint.
pub(crate) fn translate(tx: &mut Tx<'_>, tree: &Tree) -> Result<Joints, ImportError> {
    let mut urdf = String::new();
    let mut yaml = String::new();
    for (j, joint) in tx.m.joints.iter().enumerate() {
        let path = tx.elem("JointSet", joint.kind.class(), &joint.name);
        let (p, c) = (&tree.parent[j], &tree.child[j]);
        let fixed_fm = match &joint.kind {
            JointKind::Weld => Some(Isometry3::identity()),
            JointKind::Custom(st) if joint.coordinates.is_empty() => Some(constant_transform(st)),
            _ => None,
        };
        let (xyz, rpy) = match fixed_fm {
            Some(fm) => {
                let iso = p.iso * fm * c.iso.inverse();
                let exact = fm == Isometry3::identity() && c.iso == Isometry3::identity();
                let note = (!joint.coordinates.is_empty() || matches!(joint.kind, JointKind::Custom(_)))
                    .then(|| "no coordinates: a URDF fixed joint at its constant transform".to_string());
                tx.ok(joint.kind.class(), &joint.name, joint.line, &path, note);
                urdf_origin(&iso, if exact { p.written } else { None })
            }
            None => {
                let (pf, shift) = beam_station(tx, joint, p);
                yaml += &custom_entry(tx, joint, &path, c.iso, c.written, shift)?;
                tx.ok(joint.kind.class(), &joint.name, joint.line, &path, None);
                pf
            }
        };
        let (parent, xyz) = tx.attach(p.body, xyz);
        urdf += &format!(
            "  <joint name=\"{}\" type=\"fixed\">\n    <parent link=\"{}\"/><child link=\"{}\"/>\n    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>\n  </joint>\n",
            xml(&joint.name), xml(&parent), xml(tx.link(c.body)),
            num(xyz[0]), num(xyz[1]), num(xyz[2]), num(rpy[0]), num(rpy[1]), num(rpy[2])
        );
    }
    if !yaml.is_empty() {
        yaml = format!("\n# OpenSim's joints: X_PB = X_PF X_FM(q) X_BM^-1 (F = the URDF joint origin, M = child_frame).\ncustom_joints:\n{yaml}");
    }
    Ok(Joints { urdf, yaml })
}

/// `X_FM` of a SpatialTransform whose functions are all evaluated at 0
/// (a CustomJoint without coordinates): `R = Π R(sᵢ, aᵢ)`, `p = Σ sᵢ aᵢ`.
fn constant_transform(st: &SpatialTransform) -> Isometry3<f64> {
    let mut rot = UnitQuaternion::identity();
    let mut p = Vector3::zeros();
    for (k, ax) in st.axes.iter().enumerate() {
        let a = Unit::new_normalize(ax.axis.unwrap_or_else(Vector3::x));
        let s = ax.function.as_ref().map_or(0.0, |f| f.value(0.0));
        if k < 3 {
            rot *= UnitQuaternion::from_axis_angle(&a, s);
        } else {
            p += a.into_inner() * s;
        }
    }
    Isometry3::from_parts(Translation3::from(p), rot)
}

/// The URDF origin of a custom joint, and the constant to subtract from its
/// translation functions (along F's x, y, z). On a flexible parent, a joint
/// whose parent frame sits at one station but whose translations carry the
/// child far along the beam (OpenSim's knees: F at the hip centre, the tibia
/// moved 0.4 m down by splines) is moved to the station of the child's origin
/// at the default coordinates, so that the child hangs from the bent bone
/// there; the translations are reduced by the same offset (in F), so the pose
/// is unchanged. Only for translation axes along F's x, y, z.
fn beam_station(tx: &mut Tx<'_>, joint: &Joint, p: &crate::frames::Placed) -> (([f64; 3], [f64; 3]), [f64; 3]) {
    let plain = (urdf_origin(&p.iso, p.written), [0.0; 3]);
    let (Some(b), JointKind::Custom(st)) = (p.body, &joint.kind) else { return plain };
    let Some(beam) = tx.beams.iter().find(|x| x.body == b) else { return plain };
    let unit = [Vector3::x(), Vector3::y(), Vector3::z()];
    let axes_ok = st.axes[3..].iter().zip(unit).all(|(ax, u)| ax.axis.is_none_or(|a| (a.normalize() - u).amax() < 1e-15));
    if !axes_ok || st.axes.len() != 6 {
        return plain;
    }
    let default = |name: &str| joint.coordinates.iter().find(|c| c.name == name).map_or(0.0, |c| c.default_value_or_default());
    let p_fm: Vector3<f64> = st.axes[3..]
        .iter()
        .zip(unit)
        .map(|(ax, u)| u * ax.function.as_ref().map_or(0.0, |f| f.value(ax.coordinates.first().map_or(0.0, |c| default(c)))))
        .sum();
    let axis = Vector3::from(beam.axis);
    let origin = p.iso.translation.vector;
    let child = origin + p.iso.rotation * p_fm;
    let s_f = origin.dot(&axis);
    let s_c = child.dot(&axis).clamp(0.0, beam.length);
    if (s_c - s_f).abs() < 1e-9 {
        return plain;
    }
    let d = axis * (s_c - s_f);
    let in_f = p.iso.rotation.inverse() * d;
    let ((xyz, rpy), _) = plain;
    let name = tx.link(Some(b)).to_string();
    tx.approx(joint.kind.class(), &joint.name, joint.line, &tx.elem("JointSet", joint.kind.class(), &joint.name), format!(
        "parent frame moved {} m along the flexible `{name}` to station {} (where its child sits at the default coordinates), translations reduced by the same offset: the same pose, but the child hangs from the bent bone there",
        num(s_c - s_f), num(s_c)));
    (([xyz[0] + d.x, xyz[1] + d.y, xyz[2] + d.z], rpy), [in_f.x, in_f.y, in_f.z])
}

/// `f − c`.
fn shifted(f: &sinew_osim::Function, c: f64) -> sinew_osim::Function {
    use sinew_osim::Function as F;
    use sinew_osim::function::{PiecewiseConstant, PiecewiseLinear, SimmSpline};
    let down = |y: &[f64]| y.iter().map(|v| v - c).collect::<Vec<f64>>();
    match f {
        F::Constant(v) => F::Constant(v - c),
        F::Linear { slope, intercept } => F::Linear { slope: *slope, intercept: intercept - c },
        F::Polynomial(k) => {
            let mut k = k.clone();
            if let Some(last) = k.last_mut() {
                *last -= c;
            }
            F::Polynomial(k)
        }
        F::Multiplier { scale, function: g } if *scale != 0.0 => F::Multiplier { scale: *scale, function: Box::new(shifted(g, c / scale)) },
        F::Multiplier { .. } => F::Constant(-c),
        F::SimmSpline(sp) => SimmSpline::new(sp.x().to_vec(), down(sp.y())).map_or_else(|| f.clone(), F::SimmSpline),
        F::PiecewiseLinear(sp) => PiecewiseLinear::new(sp.x().to_vec(), down(sp.y())).map_or_else(|| f.clone(), F::PiecewiseLinear),
        F::PiecewiseConstant(sp) => PiecewiseConstant::new(sp.x().to_vec(), down(sp.y())).map_or_else(|| f.clone(), F::PiecewiseConstant),
    }
}

/// One `custom_joints` entry.
fn custom_entry(tx: &mut Tx<'_>, joint: &Joint, path: &str, child: Isometry3<f64>, written: Option<([f64; 3], [f64; 3])>, shift: [f64; 3]) -> Result<String, ImportError> {
    let mut s = format!("  - joint: {}    # {}\n", text::name(&joint.name), joint.kind.class());
    if let Some(t) = preset(&joint.kind) {
        s += &format!("    type: {t}\n");
    }
    s += "    coordinates:\n";
    for c in &joint.coordinates {
        s += &coordinate(tx, c, &format!("{path}/coordinates/Coordinate[@name={}]", c.name));
    }
    if let JointKind::Custom(st) = &joint.kind {
        const AXES: [&str; 6] = ["rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"];
        for (k, ax) in st.axes.iter().enumerate() {
            let apath = format!("{path}/SpatialTransform/TransformAxis[@name={}]", ax.name);
            if ax.coordinates.len() > 1 {
                return Err(tx.hard(ax.line, &apath, "a TransformAxis of at most one coordinate (sinew's custom joints take single-argument Functions)", format!("{} coordinates ({})", ax.coordinates.len(), ax.coordinates.join(", "))));
            }
            let a = ax.axis.map_or([1.0, 0.0, 0.0], |v| [v.x, v.y, v.z]);
            let coord = ax.coordinates.first().map(|c| format!(", coordinate: {}", text::name(c))).unwrap_or_default();
            let f = match (ax.function.as_ref(), k >= 3 && shift[k - 3] != 0.0) {
                (Some(f), true) => function(&shifted(f, shift[k - 3])),
                (None, true) => format!("{{ constant: {} }}", num(-shift[k - 3])),
                (Some(f), false) => function(f),
                (None, false) => "{ constant: 0.0 }".to_string(),
            };
            s += &format!("    {}: {{ axis: {}{coord}, function: {f} }}\n", AXES[k.min(5)], vec3(&a));
        }
    }
    let (t, o) = offset_of(&child, written);
    if t != [0.0; 3] || o != [0.0; 3] {
        s += &format!("    child_frame: {{ translation: {}, orientation: {} }}\n", vec3(&t), vec3(&o));
    }
    Ok(s)
}

/// One coordinate line, with its report entries.
fn coordinate(tx: &mut Tx<'_>, c: &Coordinate, path: &str) -> String {
    let r = c.range_or_default();
    let mut s = format!("      - {{ name: {}, default: {}, range: [{}, {}]", text::name(&c.name), num(c.default_value_or_default()), num(r[0]), num(r[1]));
    if c.clamped == Some(true) {
        s += ", clamped: true";
    }
    if c.locked == Some(true) {
        s += ", locked: true";
    }
    s += " }\n";
    let mut notes = Vec::new();
    if c.range.is_none() {
        notes.push("no range in the file: OpenSim's default [-10, 10] written".to_string());
    }
    if c.clamped == Some(true) {
        notes.push("clamped: the default is checked against the range; like OpenSim's clamp it applies no force".to_string());
    }
    tx.ok("Coordinate", &c.name, c.line, path, (!notes.is_empty()).then(|| notes.join("; ")));
    if let Some(v) = c.default_speed_value.filter(|v| *v != 0.0) {
        tx.approx("default_speed_value", &c.name, c.line, path, format!("{} (rad/s or m/s): a sinew model has no initial speed; set it in a scenario's `initial_state`", num(v)));
    }
    if c.prescribed == Some(true) {
        tx.left_out("prescribed", &c.name, c.line, path, "prescribed motion: a sinew model has none; a scenario's `drives` prescribe a coordinate");
    }
    s
}

/// The `coupled_coordinates` section.
pub(crate) fn couplers(tx: &mut Tx<'_>) -> Result<String, ImportError> {
    let mut s = String::new();
    for Constraint::CoordinateCoupler(cc) in &tx.m.constraints {
        let path = tx.elem("ConstraintSet", "CoordinateCouplerConstraint", &cc.name);
        if cc.is_enforced == Some(false) {
            tx.ok("CoordinateCouplerConstraint", &cc.name, cc.line, &path, Some("isEnforced false: OpenSim does not apply it, so it is not included".into()));
            continue;
        }
        if cc.independent.len() != 1 {
            tx.left_out("CoordinateCouplerConstraint", &cc.name, cc.line, &path, format!("{} independent coordinates: sinew's coupled_coordinates follow exactly one", cc.independent.len()));
            continue;
        }
        let name_of = |r: sinew_osim::CoordRef| tx.m.coordinate(r).map_or("?", |c| c.name.as_str()).to_string();
        s += &format!(
            "  - {{ dependent: {}, independent: {}, scale: {}, function: {} }}    # {}\n",
            text::name(&name_of(cc.dependent.coordinate)),
            text::name(&name_of(cc.independent[0].coordinate)),
            num(cc.scale_factor.unwrap_or(1.0)),
            function(&cc.function),
            cc.name
        );
        tx.ok("CoordinateCouplerConstraint", &cc.name, cc.line, &path, None);
    }
    Ok(if s.is_empty() { s } else { format!("\n# CoordinateCouplerConstraints: q_dependent = scale f(q_independent).\ncoupled_coordinates:\n{s}") })
}
