//! Bodies: the joint tree, the URDF links (mass, mass centre, inertia about
//! it) and the URDF document.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::ImportError;
use crate::frames::{Placed, place};
use crate::text::{num, xml};
use crate::{Options, Tx};

/// The joint tree: every joint's parent and child frames placed in their bodies.
pub(crate) struct Tree {
    /// Per joint, its parent frame F in the parent body.
    pub parent: Vec<Placed>,
    /// Per joint, its child frame M in the child body (`body` is always `Some`).
    pub child: Vec<Placed>,
}

/// Places every joint's frames and checks that the joints form a tree rooted at ground.
pub(crate) fn tree(tx: &Tx<'_>) -> Result<Tree, ImportError> {
    let m = tx.m;
    let (mut parent, mut child) = (Vec::new(), Vec::new());
    let mut parent_joint: Vec<Option<usize>> = vec![None; m.bodies.len()];
    for (j, joint) in m.joints.iter().enumerate() {
        let path = tx.elem("JointSet", joint.kind.class(), &joint.name);
        let p = place(m, joint.parent.frame).map_err(|e| tx.hard(joint.parent.line, &format!("{path}/socket_parent_frame"), "a frame fixed in a body", e))?;
        let c = place(m, joint.child.frame).map_err(|e| tx.hard(joint.child.line, &format!("{path}/socket_child_frame"), "a frame fixed in a body", e))?;
        let Some(cb) = c.body else {
            return Err(tx.hard(joint.child.line, &format!("{path}/socket_child_frame"), "a child frame on a body (sinew's model is a tree rooted at ground; reversed joints are not supported)", format!("`{}`, a frame of ground", joint.child.path)));
        };
        if p.body == Some(cb) {
            return Err(tx.hard(joint.line, &path, "a joint between two different bodies", format!("parent and child frames both on `{}`", m.bodies[cb].name)));
        }
        if let Some(other) = parent_joint[cb] {
            return Err(tx.hard(joint.line, &path, "one joint per child body (sinew's model is a tree: closed loops are not supported)", format!("`{}` is already the child of joint `{}`", m.bodies[cb].name, m.joints[other].name)));
        }
        parent_joint[cb] = Some(j);
        parent.push(p);
        child.push(c);
    }
    for (b, body) in m.bodies.iter().enumerate() {
        if parent_joint[b].is_none() {
            return Err(tx.hard(body.line, &tx.elem("BodySet", "Body", &body.name), "a joint whose child is this body", "none (every body needs one joint connecting it toward ground)"));
        }
    }
    // Every body reaches ground through its parents (no cycle among bodies).
    for (b, body) in m.bodies.iter().enumerate() {
        let mut at = Some(b);
        let mut steps = 0;
        while let Some(k) = at {
            steps += 1;
            if steps > m.bodies.len() {
                return Err(tx.hard(body.line, &tx.elem("BodySet", "Body", &body.name), "a chain of joints down to ground", "a closed chain of joints that never reaches ground"));
            }
            at = parent[parent_joint[k].unwrap_or(0)].body;
        }
    }
    Ok(Tree { parent, child })
}

/// Smallest mass given to a massless body [kg] (sinew needs mass > 0 on every moving link).
const MIN_MASS: f64 = 1e-6;

/// `(mass, mass centre, inertia)` as sinew takes them, regularized where
/// sinew needs a positive definite inertia obeying the triangle inequality
/// (with a note on what changed).
fn inertial(mass: f64, inertia: Matrix3<f64>) -> (f64, Matrix3<f64>, Option<String>) {
    let mut notes = Vec::new();
    let mass_out = if mass < MIN_MASS {
        notes.push(format!("mass {} kg raised to {} kg (sinew needs mass > 0 on a moving link)", num(mass), num(MIN_MASS)));
        MIN_MASS
    } else {
        mass
    };
    let eig = SymmetricEigen::new(inertia);
    let p = eig.eigenvalues;
    let (pmin, pmax) = (p.min(), p.max());
    let sorted = {
        let mut v = [p[0], p[1], p[2]];
        v.sort_by(f64::total_cmp);
        v
    };
    let triangle = sorted[0] + sorted[1] >= sorted[2] * (1.0 - 1e-9);
    if pmin > 1e-12 * pmax && triangle && pmax > 0.0 {
        return (mass_out, inertia, (!notes.is_empty()).then(|| notes.join("; ")));
    }
    let floor = if pmax > 0.0 { pmax / 2.0 } else { mass_out * 1e-4 };
    let q = Vector3::new(p[0].max(floor), p[1].max(floor), p[2].max(floor));
    let fixed = eig.eigenvectors * Matrix3::from_diagonal(&q) * eig.eigenvectors.transpose();
    let fixed = (fixed + fixed.transpose()) * 0.5;
    let rule = if pmax > 0.0 { "half the largest" } else { "mass x 1e-4 m^2, for a zero inertia" };
    notes.push(format!(
        "principal moments [{}, {}, {}] kg m^2 raised to at least {} ({rule}; sinew needs a positive definite inertia obeying the triangle inequality)",
        num(p[0]), num(p[1]), num(p[2]), num(floor)
    ));
    (mass_out, fixed, Some(notes.join("; ")))
}

/// The URDF `<link>` elements, ground first; `collisions[b]` are extra
/// `<collision>` elements of body `b` (contact spheres).
pub(crate) fn links(tx: &mut Tx<'_>, collisions: &[Vec<String>]) -> String {
    let m = tx.m;
    let mut s = format!(
        "  <link name=\"{}\">\n    <inertial><origin xyz=\"0 0 0\"/><mass value=\"0\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\n  </link>\n",
        xml(&m.ground_name)
    );
    for (b, body) in m.bodies.iter().enumerate() {
        let path = tx.elem("BodySet", "Body", &body.name);
        let mass = body.mass.unwrap_or(0.0);
        let c = body.mass_center.unwrap_or_else(Vector3::zeros);
        let i = body.inertia.map_or_else(Matrix3::zeros, |i| i.matrix());
        let (mass, i, note) = inertial(mass, i);
        match note {
            Some(n) => tx.approx("Body", &body.name, body.line, &path, n),
            None => tx.ok("Body", &body.name, body.line, &path, None),
        }
        s += &format!(
            "  <link name=\"{}\">\n    <inertial><origin xyz=\"{} {} {}\"/><mass value=\"{}\"/>\n      <inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" ixy=\"{}\" ixz=\"{}\" iyz=\"{}\"/></inertial>\n",
            xml(&body.name), num(c.x), num(c.y), num(c.z), num(mass),
            num(i[(0, 0)]), num(i[(1, 1)]), num(i[(2, 2)]), num(i[(0, 1)]), num(i[(0, 2)]), num(i[(1, 2)])
        );
        for col in collisions.get(b).into_iter().flatten() {
            s += col;
        }
        s += "  </link>\n";
    }
    s
}

/// The URDF document.
pub(crate) fn urdf(tx: &Tx<'_>, options: &Options, links: &str, joints: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<!-- {}: imported from {} by `sinew import`. Links are OpenSim's bodies (mass,\n     mass centre, inertia about it) and ground; every joint is a URDF fixed joint at the\n     OpenSim joint's parent frame, moving as the custom joint of the same name in {}.yaml. -->\n<robot name=\"{}\">\n{links}{joints}</robot>\n",
        xml(&tx.m.name).replace("--", "- -"),
        xml(&options.source_name).replace("--", "- -"),
        xml(&options.stem).replace("--", "- -"),
        xml(&tx.m.name)
    )
}

/// Mass [kg] and inertia [kg m²] of a rigid end link (sinew needs both > 0 on
/// a moving link; 1 mg and 1e-9 kg m² add nothing measurable to a bone).
const END_MASS: f64 = 1e-6;
const END_INERTIA: f64 = 1e-9;

/// The rigid end links of flexible bodies (`Tx::attach`), with their fixed
/// joints: `<body>_proximal` at the beam's clamp (the link origin, where the
/// beam neither deflects nor turns), `<body>_distal` at its tip (moving with
/// the tip's deflection and slope).
pub(crate) fn beam_ends(tx: &mut Tx<'_>) -> String {
    let mut s = String::new();
    for (b, distal) in tx.ends.clone() {
        let body = &tx.m.bodies[b];
        let beam = tx.beams.iter().find(|x| x.body == b).map(|x| (x.axis, x.length)).unwrap_or(([1.0, 0.0, 0.0], 0.0));
        let shift = if distal { beam.1 } else { 0.0 };
        let name = crate::end_name(&body.name, distal);
        s += &format!(
            "  <link name=\"{n}\">\n    <inertial><origin xyz=\"0 0 0\"/><mass value=\"{m}\"/><inertia ixx=\"{i}\" iyy=\"{i}\" izz=\"{i}\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\n  </link>\n  <joint name=\"{n}\" type=\"fixed\">\n    <parent link=\"{p}\"/><child link=\"{n}\"/>\n    <origin xyz=\"{x} {y} {z}\" rpy=\"0 0 0\"/>\n  </joint>\n",
            n = xml(&name), p = xml(&body.name), m = num(END_MASS), i = num(END_INERTIA),
            x = num(shift * beam.0[0]), y = num(shift * beam.0[1]), z = num(shift * beam.0[2])
        );
        let how = if distal {
            "what the .osim fixes in this body beyond the flexible beam's tip is on a rigid end link fixed to the tip (it moves with the tip's deflection and slope)"
        } else {
            "what the .osim fixes in this body before the flexible beam's origin, and its MovingPathPoints, are on a rigid end link at the clamp (the clamped section neither deflects nor turns)"
        };
        tx.approx("flexible body end", &name, body.line, &tx.elem("BodySet", "Body", &body.name), how);
    }
    s
}
