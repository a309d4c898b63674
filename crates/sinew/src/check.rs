//! `sinew check`: load and validate a model, describe it.

use std::fmt::Write;
use std::path::Path;

use sinew_model::JointKind;

/// Load `path` and return a human-readable description, or the first error.
pub fn check_model(path: &Path) -> anyhow::Result<String> {
    let model = sinew_model::load(path)?;
    let mut s = String::new();
    let _ = writeln!(s, "model `{}` OK ({})", model.name, path.display());
    let _ = writeln!(s, "  urdf: {}", model.source.urdf.display());
    let _ = writeln!(s, "  content hash: {}", model.source.content_hash);
    let g = model.gravity;
    let _ = writeln!(s, "  gravity: [{}, {}, {}] m/s^2", g.x, g.y, g.z);
    let _ = writeln!(
        s,
        "  {} bodies, {} joints, {} generalized coordinates ({} joint, {} flex), {} muscles",
        model.bodies.len(),
        model.joints.len(),
        model.n_coords,
        model.n_joint_coords,
        model.n_coords - model.n_joint_coords,
        model.muscles.len()
    );
    for j in &model.joints {
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
            JointKind::Custom => "custom",
        };
        let mut lim = j.limits.map(|(a, b)| format!(", limits [{a}, {b}]")).unwrap_or_default();
        if let Some(cj) = &j.custom {
            let names: Vec<String> = cj.coordinates.iter().map(|&c| {
                let co = &model.coordinates[c];
                match co.role {
                    sinew_model::CoordinateRole::Independent(_) => co.name.clone(),
                    sinew_model::CoordinateRole::Coupled(k) => format!("{} (coupled to {})", co.name, model.coordinates.iter().find(|o| o.role == sinew_model::CoordinateRole::Independent(model.couplers[k].independent)).map_or("?", |o| o.name.as_str())),
                    sinew_model::CoordinateRole::Locked => format!("{} (locked at {})", co.name, co.default),
                }
            }).collect();
            lim = format!(", coordinates {}", names.join(", "));
        }
        let _ = writeln!(
            s,
            "  joint {} ({kind}): {} -> {}{lim}",
            j.name, model.bodies[j.parent].name, model.bodies[j.child].name
        );
    }
    for l in &model.flexible {
        let _ = writeln!(
            s,
            "  flexible link {}: L = {} m, {} Hermite element(s), EI = {:.4} N m^2, rho = {} kg/m, c = {} m, gamma = {} N s/m^2",
            model.bodies[l.body].name,
            l.beam.length(),
            l.beam.n_elements(),
            l.ei(),
            l.mass_per_length,
            l.surface_distance,
            l.damping
        );
        let mut extra = vec![format!("{} bending plane(s)", l.bending_planes)];
        if l.bending_planes == 2 {
            extra.push(format!("EI_2 = {:.4} N m^2", l.ei_plane(1)));
        }
        if let Some(t) = l.torsion {
            extra.push(format!("twist GJ = {:.4} N m^2, i_p = {} kg m", t.gj, l.rotary_inertia_per_length));
        } else if l.rotary_inertia_per_length > 0.0 {
            extra.push(format!("section inertia i_p = {} kg m", l.rotary_inertia_per_length));
        }
        if let Some(a) = l.axial {
            extra.push(format!("stretch EA = {:.4e} N", a.ea));
        }
        if l.stiffness_damping > 0.0 {
            extra.push(format!("Rayleigh beta = {} s", l.stiffness_damping));
        }
        extra.push(format!("geometric stiffening {}", if l.geometric_stiffening { "on" } else { "off" }));
        extra.push(format!("{} coordinates", l.n_dof()));
        let _ = writeln!(s, "    {}", extra.join(", "));
    }
    match &model.joint_limits {
        Some(law) => {
            let _ = writeln!(
                s,
                "  joint limits enforced: k = {}, n = {}, c = {} (URDF <limit> of {} joint(s))",
                law.stiffness,
                law.exponent,
                law.dissipation,
                model.joints.iter().filter(|j| j.coord.is_some() && j.limits.is_some()).count()
            );
        }
        None => {
            let _ = writeln!(s, "  joint limits not enforced (joint_limits.enforce: false)");
        }
    }
    for m in &model.muscles {
        let path = if m.path_points.is_empty() {
            let joints: Vec<&str> = m.moment_arms.iter().map(|(j, _)| model.joints[*j].name.as_str()).collect();
            format!("crosses {}", joints.join(", "))
        } else {
            let bodies: Vec<String> = m
                .path_points
                .iter()
                .map(|p| {
                    let name = &model.bodies[p.body].name;
                    match (&p.active_when, &p.moving) {
                        (Some(c), _) => format!("{name} (conditional, [{}, {}])", c.range.0, c.range.1),
                        (None, Some(_)) => format!("{name} (moving)"),
                        (None, None) => name.clone(),
                    }
                })
                .collect();
            let wraps: Vec<String> = m
                .wraps
                .iter()
                .map(|w| format!("{} (points {}-{})", model.wrap_surfaces[w.surface].name, w.range.0 + 1, w.range.1 + 1))
                .collect();
            let over = if wraps.is_empty() { String::new() } else { format!(", wrapping over {}", wraps.join(", ")) };
            format!("geometric path through {} ({} points){over}", bodies.join(" > "), bodies.len())
        };
        let class = m.mtu.opensim().map(|o| format!(" (OpenSim {})", o.class_name())).unwrap_or_default();
        let _ = writeln!(
            s,
            "  muscle {}{class}: F_o = {} N, l_o = {} m, l_ts = {} m, {path}",
            m.name,
            m.mtu.max_isometric_force(),
            m.mtu.optimal_fiber_length(),
            m.mtu.tendon_slack_length(),
        );
    }
    for w in &model.wrap_surfaces {
        let shape = match *w.surface.shape() {
            sinew_wrap::Shape::Cylinder { radius, length } => format!("cylinder r = {radius} m, length {length} m"),
            sinew_wrap::Shape::Sphere { radius } => format!("sphere r = {radius} m"),
            sinew_wrap::Shape::Ellipsoid { semi_axes } => format!("ellipsoid semi-axes [{}, {}, {}] m", semi_axes.x, semi_axes.y, semi_axes.z),
        };
        let t = w.origin.translation.vector;
        let _ = writeln!(s, "  wrap surface {} on {}: {shape}, quadrant {}, at [{}, {}, {}] m", w.name, model.bodies[w.body].name, w.surface.quadrant(), t.x, t.y, t.z);
    }
    for p in &model.passive_moments {
        let _ = writeln!(s, "  passive moment (eq. 2.14) on {}", model.joints[p.joint].name);
    }
    import_lists(path, &mut s);
    Ok(s)
}

/// An imported model's `import:` lists (what `sinew import` left out or approximated).
fn import_lists(path: &Path, s: &mut String) {
    let Ok(text) = std::fs::read_to_string(path) else { return };
    let Ok(spec) = sinew_model::parse_spec(&text, path) else { return };
    let Some(imp) = spec.import else { return };
    let _ = writeln!(
        s,
        "  imported from {}: {} element(s) left out, {} approximated (README.md beside the model says how)",
        imp.source,
        imp.left_out.len(),
        imp.approximated.len()
    );
    for e in &imp.left_out {
        let _ = writeln!(s, "    left out: {} `{}` (line {}): {}", e.element, e.name, e.line, e.reason);
    }
}
