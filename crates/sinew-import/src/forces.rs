//! Forces other than muscles, contact geometry, and the elements
//! `sinew-osim` did not read: what maps onto a sinew model and what is left out.

use sinew_osim::{ContactShape, Force};

use crate::error::ImportError;
use crate::frames::place;
use crate::text::{num, xml};
use crate::Tx;

/// Contact spheres on bodies as URDF `<collision>` spheres, per body.
pub(crate) fn contact_geometry(tx: &mut Tx<'_>) -> Result<Vec<Vec<String>>, ImportError> {
    let mut out = vec![Vec::new(); tx.m.bodies.len()];
    for g in &tx.m.contact_geometry {
        let kind = match g.shape {
            ContactShape::Sphere { .. } => "ContactSphere",
            ContactShape::HalfSpace => "ContactHalfSpace",
        };
        let path = tx.elem("ContactGeometrySet", kind, &g.name);
        let placed = place(tx.m, g.frame.frame).map_err(|e| tx.hard(g.frame.line, &format!("{path}/socket_frame"), "a frame fixed in a body", e))?;
        match (g.shape.clone(), placed.body) {
            (ContactShape::Sphere { radius }, Some(b)) => {
                let loc = g.location.map_or(nalgebra::Point3::origin(), nalgebra::Point3::from);
                let c = placed.iso * loc;
                out[b].push(format!(
                    "    <collision name=\"{}\"><origin xyz=\"{} {} {}\"/><geometry><sphere radius=\"{}\"/></geometry></collision>\n",
                    xml(&g.name), num(c.x), num(c.y), num(c.z), num(radius.unwrap_or(1.0))
                ));
                tx.approx(kind, &g.name, g.line, &path, "a URDF collision sphere of its link: it strikes a scenario's `environment` with sinew's contact law (docs/contact.md), not the HuntCrossleyForce's parameters");
            }
            (ContactShape::Sphere { .. }, None) => tx.left_out(kind, &g.name, g.line, &path, "a contact sphere fixed in ground: in sinew, ground contact is a scenario's `environment` (a `sphere` there)"),
            (ContactShape::HalfSpace, _) => tx.left_out(kind, &g.name, g.line, &path, "a half space: in sinew, the ground is a scenario's `environment` plane (docs/scenario-format.md); the model's README gives its pose"),
        }
    }
    Ok(out)
}

/// Every force that is not a muscle: listed as left out, with what sinew has instead.
pub(crate) fn other_forces(tx: &mut Tx<'_>) {
    for f in &tx.m.forces {
        let (kind, line, disabled, why) = match f {
            Force::Muscle(_) => continue,
            Force::CoordinateLimit(n) => ("CoordinateLimitForce", n.line, n.props.applies_force == Some(false), format!(
                "OpenSim's smoothed linear stop on `{}`: sinew's joint stops (`joint_limits`) act at URDF <limit>s of revolute and prismatic joints with one Hunt-Crossley law, and an imported joint is a custom joint",
                n.props.coordinate.as_deref().unwrap_or("?"))),
            Force::HuntCrossley(h) => ("HuntCrossleyForce", h.line, h.applies_force == Some(false), format!(
                "contact law parameters (stiffness {} N/m^2, dissipation {} s/m, friction {}/{}): in sinew they belong to a scenario's `environment` (docs/contact.md); its spheres are the links' collision spheres",
                h.contact_parameters.first().and_then(|p| p.stiffness).map_or("?".into(), num),
                h.contact_parameters.first().and_then(|p| p.dissipation).map_or("?".into(), num),
                h.contact_parameters.first().and_then(|p| p.static_friction).map_or("?".into(), num),
                h.contact_parameters.first().and_then(|p| p.dynamic_friction).map_or("?".into(), num))),
            Force::Bushing(b) => ("BushingForce", b.line, b.props.applies_force == Some(false), "a six-axis spring-damper between two frames: sinew has no bushing element".to_string()),
            Force::ExpressionBasedCoordinate(n) => ("ExpressionBasedCoordinateForce", n.line, n.props.applies_force == Some(false), format!(
                "a generalized force given by an expression (`{}`): sinew evaluates no expressions; a scenario's `extra_joint_torques` give a force as a function of time",
                n.props.expression.as_deref().unwrap_or(""))),
            Force::CoordinateActuator(n) => ("CoordinateActuator", n.line, n.props.applies_force == Some(false), "an ideal actuator: sinew's actuators are its muscles; a scenario's `extra_joint_torques` or `drives` act on a coordinate".to_string()),
            Force::PointActuator(n) => ("PointActuator", n.line, n.props.applies_force == Some(false), "an ideal point force actuator: sinew has none".to_string()),
            Force::TorqueActuator(n) => ("TorqueActuator", n.line, n.props.applies_force == Some(false), "an ideal torque actuator between bodies: sinew has none".to_string()),
        };
        let path = tx.elem("ForceSet", kind, f.name());
        if disabled {
            tx.ok(kind, f.name(), line, &path, Some("appliesForce false: OpenSim applies no force, so it is not included".into()));
        } else {
            tx.left_out(kind, f.name(), line, &path, why);
        }
    }
}

/// Elements `sinew-osim` did not read: unknown ones are left out; display
/// data, markers, groups and `<defaults>` are not part of a sinew model.
pub(crate) fn unread(tx: &mut Tx<'_>) {
    for u in tx.doc.unsupported.clone() {
        tx.left_out(&u.kind, "", u.line, &u.path, format!("`{}`: an element or property sinew's reader does not know", u.kind));
    }
    for i in tx.doc.ignored.clone() {
        let name = i.name.clone().unwrap_or_default();
        let path = format!("/OpenSimDocument/Model[@name={}]/…/{}[@name={name}]", tx.m.name, i.kind);
        let display = matches!(
            i.kind.as_str(),
            "FrameGeometry" | "attached_geometry" | "Appearance" | "display_preference" | "color" | "VisibleObject" | "Marker" | "ObjectGroup" | "defaults"
        ) || i.kind.ends_with("Geometry")
            || i.kind == "Mesh";
        if display {
            tx.report.push(&i.kind, &name, i.line, &path, crate::Outcome::NotModelled("display data, markers or groups: not part of a simulation model".into()));
        } else {
            tx.left_out(&i.kind, &name, i.line, &path, format!("a {}: sinew's controls come from a scenario (`excitations`, `feedback`), not from the model", i.kind));
        }
    }
}

/// README notes for a scenario's `environment`: each half space as a sinew
/// plane at the model's default pose, and the Hunt–Crossley parameters.
pub(crate) fn contact_notes(tx: &Tx<'_>) -> String {
    let m = tx.m;
    let halves: Vec<&sinew_osim::ContactGeometry> = m.contact_geometry.iter().filter(|g| g.shape == ContactShape::HalfSpace).collect();
    if halves.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "\n## Contact, for a scenario's `environment`\n\n\
         An OpenSim ContactHalfSpace is solid on the +x side of its frame; a sinew `plane` is solid below its local z. \
         At the model's default coordinates each half space is this plane in ground (the world frame):\n\n",
    );
    let state = sinew_osim::Kinematics::new(m).ok().and_then(|k| k.evaluate(&k.default_q_coupled()).ok());
    for g in halves {
        let Ok(placed) = place(m, g.frame.frame) else { continue };
        let base = state.as_ref().map_or_else(sinew_osim::Transform::identity, |st| st.base_pose(placed.body));
        let loc = g.location.unwrap_or_else(nalgebra::Vector3::zeros);
        let r_local = crate::frames::body_fixed_xyz(&g.orientation.map_or([0.0; 3], |o| [o.x, o.y, o.z]));
        let r_body = placed.iso.rotation.to_rotation_matrix() * r_local;
        let p_body = placed.iso * nalgebra::Point3::from(loc);
        let p = base.apply(&p_body.coords);
        let normal = base.r * (r_body * -nalgebra::Vector3::x());
        let rot = nalgebra::Rotation3::rotation_between(&nalgebra::Vector3::z(), &normal).unwrap_or_else(|| nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), std::f64::consts::PI));
        let rpy = crate::frames::rpy(&rot);
        s += &format!(
            "- `{}` on `{}`: `{{ name: {}, shape: {{ type: plane }}, position: [{:.6}, {:.6}, {:.6}], rpy: [{:.6}, {:.6}, {:.6}] }}` (outward normal [{:.4}, {:.4}, {:.4}]{})\n",
            g.name, tx.link(placed.body), g.name, p.x, p.y, p.z, rpy[0], rpy[1], rpy[2], normal.x, normal.y, normal.z,
            if placed.body.is_some() { "; its body moves in OpenSim, the plane is static in sinew" } else { "" }
        );
    }
    for f in &m.forces {
        if let Force::HuntCrossley(h) = f {
            for cp in &h.contact_parameters {
                s += &format!(
                    "- HuntCrossleyForce `{}` ({}): OpenSim's stiffness E = {} N/m^2 per geometry, dissipation {} s/m, friction {}/{}/{} (static/dynamic/viscous), transition velocity {} m/s. \
                     With the same E on both geometries Simbody (`HuntCrossleyForce.h`) combines them to E/2^(3/2) and applies f = (4/3) E_eff sqrt(R) x^(3/2) (1 + 3/2 c v), \
                     so sinew's `contact: {{ stiffness: (4/3) (E/2^1.5) sqrt(R), exponent: 1.5, dissipation: {} }}` for a sphere of radius R.\n",
                    h.name,
                    cp.geometry.as_deref().unwrap_or(&[]).join(", "),
                    cp.stiffness.map_or("?".into(), num),
                    cp.dissipation.map_or("?".into(), num),
                    cp.static_friction.map_or("?".into(), num),
                    cp.dynamic_friction.map_or("?".into(), num),
                    cp.viscous_friction.map_or("?".into(), num),
                    h.transition_velocity.map_or("?".into(), num),
                    cp.dissipation.map_or("?".into(), num),
                );
            }
        }
    }
    s
}
