//! `sinew draw`: a picture of a model at one configuration (PNG).
//!
//! Two orthographic views side by side at the same scale (equal axis scales,
//! metres): a **front view** looking along −x (world y to the right, z up) and a
//! **side view** looking along +y, from the right (world x to the right, z up).
//! World axes are the model's (the URDF root frame; the shipped models use x
//! forward, y left, z up).
//!
//! What is drawn, all placed by the dynamics' own forward kinematics
//! ([`sinew_dynamics::Dynamics::fwd_kinematics`]):
//!
//! * bones: a thick line from each body frame origin to the frame origins of its
//!   children (grey); a flexible link as its deformed neutral axis sampled along
//!   the beam (blue), then to each child's attachment;
//! * joints: dots with names (moving joints filled, fixed joints hollow;
//!   joints at the same point share one label); tip bodies as orange squares;
//! * collision shapes: outlines of their orthographic projection (box,
//!   cylinder, capsule, sphere; meshes are listed, not drawn);
//! * muscles on geometric paths: red polylines through their path points;
//!   muscles given by moment-arm polynomials have no geometry and are listed in
//!   the legend only.
//!
//! The configuration is all coordinates 0 (flex undeformed) unless set with
//! `JOINT=VALUE` assignments: a moving joint's coordinate [rad, or m for a
//! prismatic joint], or a flex coordinate by its output name
//! (`forearm.flex1` [m], `…flex2` [rad], see docs/model-format.md).
//!
//! The output is deterministic (same model and configuration ⇒ same bytes): the
//! font is the embedded DejaVu Sans (as in [`crate::plots`]) and nothing depends
//! on time, environment or hash order.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Once;

use nalgebra::{Matrix3, Vector3};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use sinew_dynamics::{Dynamics, section_pose};
use sinew_model::{JointKind, Model, Shape};

/// Size of the PNG, px.
pub const SIZE: (u32, u32) = (1600, 900);

const FONT: &str = "sans-serif";
static FONT_DATA: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static FONT_INIT: Once = Once::new();

fn ensure_font() {
    FONT_INIT.call_once(|| {
        // Same family and bytes as `plots`: registering twice is harmless.
        let _ = register_font(FONT, FontStyle::Normal, FONT_DATA);
    });
}

const RIGID: RGBColor = RGBColor(90, 90, 90);
const FLEX: RGBColor = RGBColor(31, 119, 180);
const MUSCLE: RGBColor = RGBColor(214, 39, 40);
const OUTLINE: RGBColor = RGBColor(150, 150, 150);
const TIP: RGBColor = RGBColor(255, 127, 14);

/// Errors of `sinew draw` (all reported, none panics).
#[derive(Debug, thiserror::Error)]
pub enum DrawError {
    /// An assignment without `=`.
    #[error("--q {arg:?}: expected JOINT=VALUE, e.g. elbow=1.2")]
    Syntax {
        /// The argument.
        arg: String,
    },
    /// A name that is neither a moving joint nor a flex coordinate.
    #[error("--q {arg:?}: unknown joint `{name}`; valid names: {valid}")]
    UnknownJoint {
        /// The argument.
        arg: String,
        /// The name given.
        name: String,
        /// What the model has.
        valid: String,
    },
    /// A fixed joint has no coordinate.
    #[error("--q {arg:?}: joint `{name}` is fixed and has no coordinate; valid names: {valid}")]
    FixedJoint {
        /// The argument.
        arg: String,
        /// The joint.
        name: String,
        /// What the model has.
        valid: String,
    },
    /// A custom joint, or a coupled or locked coordinate: set the joint's coordinates instead.
    #[error("--q {arg:?}: `{name}` {why}; valid names: {valid}")]
    NotACoordinate {
        /// The argument.
        arg: String,
        /// The name given.
        name: String,
        /// What it is instead.
        why: String,
        /// What the model has.
        valid: String,
    },
    /// The value is not a finite number.
    #[error("--q {arg:?}: expected a finite number [{unit}] after `=`, found {value:?}")]
    BadValue {
        /// The argument.
        arg: String,
        /// The text after `=`.
        value: String,
        /// Unit expected.
        unit: &'static str,
    },
    /// The same coordinate set twice.
    #[error("--q {arg:?}: `{name}` is already set")]
    Repeated {
        /// The argument.
        arg: String,
        /// The name.
        name: String,
    },
    /// Drawing or writing the PNG failed.
    #[error("{file}: {message}")]
    Png {
        /// The file.
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// One coordinate set on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// Name as given (joint name or `<link>.flex<k>` etc.).
    pub name: String,
    /// Index in `q`.
    pub coord: usize,
    /// Value [rad or m].
    pub value: f64,
    /// Unit of the value.
    pub unit: &'static str,
}

/// The valid names, for error messages: every joint coordinate (a
/// single-coordinate joint's is the joint's name), then each flexible link's
/// coordinate families (`humerus.flex1…flex8`, …).
pub fn valid_names(model: &Model) -> String {
    let mut parts: Vec<String> = model.coordinate_names().map(String::from).collect();
    for l in &model.flexible {
        let body = &model.bodies[l.body].name;
        // Families in coordinate order, each with its first and last index.
        let mut fams: Vec<(String, usize, usize)> = Vec::new();
        for i in 0..l.n_dof() {
            let s = l.coord_name(i);
            let stem = s.trim_end_matches(|c: char| c.is_ascii_digit()).to_string();
            let k: usize = s[stem.len()..].parse().unwrap_or(0);
            match fams.last_mut() {
                Some(f) if f.0 == stem => f.2 = k,
                _ => fams.push((stem, k, k)),
            }
        }
        for (stem, a, b) in fams {
            parts.push(if a == b { format!("{body}.{stem}{a}") } else { format!("{body}.{stem}{a}…{stem}{b}") });
        }
    }
    if parts.is_empty() { "(none: the model has no coordinates)".to_string() } else { parts.join(", ") }
}

/// Parse `JOINT=VALUE` assignments against `model`.
pub fn parse_assignments(model: &Model, args: &[String]) -> Result<Vec<Assignment>, DrawError> {
    let mut out: Vec<Assignment> = Vec::new();
    for arg in args {
        let Some((name, value)) = arg.split_once('=') else {
            return Err(DrawError::Syntax { arg: arg.clone() });
        };
        let (name, value) = (name.trim(), value.trim());
        let found = if let Some(c) = model.coord_index(name) {
            let unit = match model.coordinate(name).map(|c| c.motion) {
                Some(sinew_model::Motion::Translational) => "m",
                _ => "rad",
            };
            Some((c, unit))
        } else if let Some(co) = model.coordinate(name) {
            let why = match co.role {
                sinew_model::CoordinateRole::Coupled(k) => {
                    format!("is coupled to `{}` (set that instead)", model.coordinate_names().nth(model.couplers[k].independent).unwrap_or("?"))
                }
                _ => format!("is locked at {}", co.default),
            };
            return Err(DrawError::NotACoordinate { arg: arg.clone(), name: name.to_string(), why, valid: valid_names(model) });
        } else if let Some(cj) = model.joints.iter().find(|j| j.name == name).and_then(|j| j.custom.as_deref()) {
            let names: Vec<&str> = cj.coordinates.iter().map(|&c| model.coordinates[c].name.as_str()).collect();
            let why = format!("is a custom joint: set its coordinates ({})", names.join(", "));
            return Err(DrawError::NotACoordinate { arg: arg.clone(), name: name.to_string(), why, valid: valid_names(model) });
        } else if let Some(j) = model.joints.iter().find(|j| j.name == name) {
            match j.coord {
                Some(c) => Some((c, if j.kind == JointKind::Prismatic { "m" } else { "rad" })),
                None => return Err(DrawError::FixedJoint { arg: arg.clone(), name: name.to_string(), valid: valid_names(model) }),
            }
        } else {
            model.flexible.iter().find_map(|l| {
                let body = &model.bodies[l.body].name;
                let local = name.strip_prefix(body.as_str())?.strip_prefix('.')?;
                (0..l.n_dof()).find(|&i| l.coord_name(i) == local).map(|i| {
                    let unit = match l.field_of(i) {
                        (sinew_model::FlexField::Bending(_), k) if k % 2 == 1 => "rad",
                        (sinew_model::FlexField::Torsion, _) => "rad",
                        _ => "m",
                    };
                    (l.coord_offset + i, unit)
                })
            })
        };
        let Some((coord, unit)) = found else {
            return Err(DrawError::UnknownJoint { arg: arg.clone(), name: name.to_string(), valid: valid_names(model) });
        };
        let v = match value.parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => return Err(DrawError::BadValue { arg: arg.clone(), value: value.to_string(), unit }),
        };
        if out.iter().any(|a| a.coord == coord) {
            return Err(DrawError::Repeated { arg: arg.clone(), name: name.to_string() });
        }
        out.push(Assignment { name: name.to_string(), coord, value: v, unit });
    }
    Ok(out)
}

/// Default output file: `<model file stem>.png` in the current directory.
pub fn default_out(model_path: &Path) -> PathBuf {
    let stem = model_path.file_stem().map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from(format!("{stem}.png"))
}

/// A joint mark.
#[derive(Debug, Clone)]
pub struct JointMark {
    /// Joint name.
    pub name: String,
    /// World position [m] (the child frame origin).
    pub pos: Vector3<f64>,
    /// Whether it has a coordinate.
    pub moving: bool,
}

/// A collision outline: a convex set whose projection is drawn.
#[derive(Debug, Clone)]
pub enum Solid {
    /// Convex hull of these world points (box corners, cylinder rims).
    Points(Vec<Vector3<f64>>),
    /// Convex hull of spheres (centre, radius) — a sphere or a capsule.
    Spheres(Vec<(Vector3<f64>, f64)>),
}

/// Everything drawn, in world coordinates [m].
#[derive(Debug, Clone, Default)]
pub struct Scene {
    /// Rigid bone segments.
    pub rigid_bones: Vec<Vec<Vector3<f64>>>,
    /// Flexible links' deformed neutral axes (and their attachment offsets).
    pub flex_bones: Vec<Vec<Vector3<f64>>>,
    /// Joints.
    pub joints: Vec<JointMark>,
    /// Tip bodies (name, world position).
    pub tips: Vec<(String, Vector3<f64>)>,
    /// Collision shapes (body name, solid).
    pub solids: Vec<(String, Solid)>,
    /// Mesh collision shapes not drawn (body, file).
    pub meshes: Vec<(String, String)>,
    /// Geometric muscle paths (name, path points).
    pub muscles: Vec<(String, Vec<Vector3<f64>>)>,
    /// Muscles given by moment-arm polynomials (no geometry).
    pub polynomial_muscles: Vec<String>,
}

/// World pose of a point's carrier frame: rigid body frame, or the section at
/// the point's station on a flexible link; returns (origin, rotation, local offset).
fn carrier(model: &Model, d: &Dynamics<'_>, q: &[f64], body: usize, p: &Vector3<f64>) -> (Vector3<f64>, Matrix3<f64>, Vector3<f64>) {
    let fr = &d.ws.frames[body];
    match model.bodies[body].flexible {
        None => (fr.pos, fr.rot, *p),
        Some(f) => {
            let link = &model.flexible[f];
            let x = p.dot(&link.axis).clamp(0.0, link.beam.length());
            let (sp, rs) = section_pose(model, f, x, q);
            (fr.pos + fr.rot * sp, fr.rot * rs, p - x * link.axis.into_inner())
        }
    }
}

/// World position of a point fixed in `body` at `p` (body frame): `pos + rot·p`
/// on a rigid body; on a flexible link, in the section at its station.
pub fn point_world(model: &Model, d: &Dynamics<'_>, q: &[f64], body: usize, p: &Vector3<f64>) -> Vector3<f64> {
    let (o, r, off) = carrier(model, d, q, body, p);
    o + r * off
}

/// The world geometry of `model` at coordinates `q`.
pub fn scene(model: &Model, q: &[f64]) -> Scene {
    let mut d = Dynamics::new(model);
    let u = vec![0.0; model.n_coords];
    d.fwd_kinematics(q, &u);
    let mut s = Scene::default();
    let fr = |b: usize| &d.ws.frames[b];

    for (b, body) in model.bodies.iter().enumerate() {
        let children: Vec<usize> = model.joints.iter().filter(|j| j.parent == b).map(|j| j.child).collect();
        match body.flexible {
            None => {
                for &c in &children {
                    s.rigid_bones.push(vec![fr(b).pos, fr(c).pos]);
                }
            }
            Some(f) => {
                let link = &model.flexible[f];
                let l = link.beam.length();
                let n = 16 * link.beam.n_elements();
                let axis: Vec<Vector3<f64>> = (0..=n)
                    .map(|i| {
                        let x = l * i as f64 / n as f64;
                        fr(b).pos + fr(b).rot * section_pose(model, f, x, q).0
                    })
                    .collect();
                s.flex_bones.push(axis);
                for j in model.joints.iter().filter(|j| j.parent == b) {
                    let x = j.origin.translation.vector.dot(&link.axis).clamp(0.0, l);
                    let a = fr(b).pos + fr(b).rot * section_pose(model, f, x, q).0;
                    let c = fr(j.child).pos;
                    if (c - a).norm() > 1e-9 {
                        s.flex_bones.push(vec![a, c]);
                    }
                }
            }
        }
        if is_tip(model, b) {
            s.tips.push((body.name.clone(), fr(b).pos));
        }
        for col in &body.collisions {
            let t = col.origin.translation.vector;
            let (o, r, off) = carrier(model, &d, q, b, &t);
            let rot = r * col.origin.rotation.to_rotation_matrix().into_inner();
            let centre = o + r * off;
            let at = |v: Vector3<f64>| centre + rot * v;
            let solid = match &col.shape {
                Shape::Box { size } => {
                    let h = size / 2.0;
                    let mut pts = Vec::with_capacity(8);
                    for sx in [-1.0, 1.0] {
                        for sy in [-1.0, 1.0] {
                            for sz in [-1.0, 1.0] {
                                pts.push(at(Vector3::new(sx * h.x, sy * h.y, sz * h.z)));
                            }
                        }
                    }
                    Solid::Points(pts)
                }
                Shape::Cylinder { radius, length } => {
                    let mut pts = Vec::with_capacity(128);
                    for z in [-0.5 * length, 0.5 * length] {
                        for k in 0..64 {
                            let a = std::f64::consts::TAU * k as f64 / 64.0;
                            pts.push(at(Vector3::new(radius * a.cos(), radius * a.sin(), z)));
                        }
                    }
                    Solid::Points(pts)
                }
                Shape::Capsule { radius, length } => {
                    Solid::Spheres(vec![(at(Vector3::new(0.0, 0.0, -0.5 * length)), *radius), (at(Vector3::new(0.0, 0.0, 0.5 * length)), *radius)])
                }
                Shape::Sphere { radius } => Solid::Spheres(vec![(centre, *radius)]),
                Shape::Mesh { filename } => {
                    s.meshes.push((body.name.clone(), filename.clone()));
                    continue;
                }
            };
            s.solids.push((body.name.clone(), solid));
        }
    }
    for j in &model.joints {
        if is_tip(model, j.child) {
            continue;
        }
        s.joints.push(JointMark { name: j.name.clone(), pos: fr(j.child).pos, moving: j.is_moving() });
    }

    // Muscle paths from the dynamics' anchors: `Dynamics::new` creates one
    // anchor per path point, muscle by muscle, before any other anchor, so
    // muscle i's points are anchors `first_i ..`. No public accessor maps a
    // muscle to its anchors, so that order is relied on here and checked:
    // if the anchor polyline's length differs from the dynamics' own
    // `muscle_lengths`, the points are computed here instead (same
    // placement rule, `point_world`).
    let lengths = sinew_dynamics::muscle_lengths(model, q);
    // Paths with conditional or moving points or wraps: the dynamics' current
    // path (active points, tangent points and the arc on each surface).
    let paths_ok = d.fwd_paths(q, &u).is_ok();
    let poses = d.surface_poses();
    let mut first = 0;
    for (i, mu) in model.muscles.iter().enumerate() {
        if mu.path_points.is_empty() {
            s.polynomial_muscles.push(mu.name.clone());
            continue;
        }
        let k = mu.path_points.len();
        let special = !mu.wraps.is_empty() || mu.path_points.iter().any(|p| p.moving.is_some() || p.active_when.is_some());
        if special && paths_ok {
            first += k;
            s.muscles.push((mu.name.clone(), d.current_path(i).polyline(model, &poses, 12)));
            continue;
        }
        let mut pts: Vec<Vector3<f64>> = (first..first + k).map(|a| d.anchor_position(a)).collect();
        first += k;
        if (polyline_length(&pts) - lengths[i]).abs() > 1e-9 * lengths[i].max(1.0) {
            pts = mu.path_points.iter().map(|p| point_world(model, &d, q, p.body, &p.position)).collect();
        }
        s.muscles.push((mu.name.clone(), pts));
    }
    s
}

fn is_tip(model: &Model, b: usize) -> bool {
    // A tip body `<link>.tip` hangs from its flexible link by a fixed joint of the same name.
    model.bodies[b].parent_joint.is_some_and(|j| {
        let jt = &model.joints[j];
        jt.kind == JointKind::Fixed && model.bodies[jt.parent].flexible.is_some() && model.bodies[b].name == format!("{}.tip", model.bodies[jt.parent].name)
    })
}

/// Length of a polyline [m].
pub fn polyline_length(p: &[Vector3<f64>]) -> f64 {
    p.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// A view: which world components go right and up.
#[derive(Clone, Copy)]
struct View {
    title: &'static str,
    h: usize,
    h_desc: &'static str,
}

const FRONT: View = View { title: "front view (looking along −x)", h: 1, h_desc: "y (m)" };
const SIDE: View = View { title: "side view (looking along +y, from the right)", h: 0, h_desc: "x (m)" };

fn proj(v: View, p: &Vector3<f64>) -> (f64, f64) {
    (p[v.h], p.z)
}

/// Convex hull (Andrew's monotone chain), counter-clockwise, deterministic.
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The closed projected outline of a solid in view `v`.
fn outline(v: View, s: &Solid) -> Vec<(f64, f64)> {
    let pts = match s {
        Solid::Points(p) => p.iter().map(|p| proj(v, p)).collect(),
        Solid::Spheres(sp) => {
            let mut pts = Vec::new();
            for (c, r) in sp {
                let (x, y) = proj(v, c);
                for k in 0..96 {
                    let a = std::f64::consts::TAU * k as f64 / 96.0;
                    pts.push((x + r * a.cos(), y + r * a.sin()));
                }
            }
            pts
        }
    };
    let mut h = hull(pts);
    if let Some(&f) = h.first() {
        h.push(f);
    }
    h
}

/// Every 2D point the view draws (for its extent).
fn view_points(v: View, s: &Scene) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for b in s.rigid_bones.iter().chain(&s.flex_bones).chain(s.muscles.iter().map(|m| &m.1)) {
        pts.extend(b.iter().map(|p| proj(v, p)));
    }
    pts.extend(s.joints.iter().map(|j| proj(v, &j.pos)));
    pts.extend(s.tips.iter().map(|t| proj(v, &t.1)));
    for (_, so) in &s.solids {
        pts.extend(outline(v, so));
    }
    if pts.is_empty() {
        pts.push((0.0, 0.0));
    }
    pts
}

fn extent(pts: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    let mut e = ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
    for &(x, y) in pts {
        e.0 = (e.0.0.min(x), e.0.1.max(x));
        e.1 = (e.1.0.min(y), e.1.1.max(y));
    }
    e
}

/// The title line of configuration `set`.
pub fn title(model: &Model, set: &[Assignment]) -> String {
    if set.is_empty() {
        return format!("{}: all coordinates 0 (bones undeformed)", model.name);
    }
    let parts: Vec<String> = set.iter().map(|a| format!("{} = {} {}", a.name, a.value, a.unit)).collect();
    let flex_set = set.iter().any(|a| a.coord >= model.n_joint_coords);
    format!("{}: {}; others 0{}", model.name, parts.join(", "), if flex_set { "" } else { " (bones undeformed)" })
}

/// `sinew draw`: load `model_path`, set the coordinates `assignments`
/// (`JOINT=VALUE`), write the picture to `out`; returns a one-line report.
pub fn draw_model(model_path: &Path, assignments: &[String], out: &Path) -> anyhow::Result<String> {
    let model = sinew_model::load(model_path)?;
    let set = parse_assignments(&model, assignments)?;
    let mut q = vec![0.0; model.n_coords];
    for co in &model.coordinates {
        if let sinew_model::CoordinateRole::Independent(c) = co.role {
            q[c] = co.default;
        }
    }
    for a in &set {
        q[a.coord] = a.value;
    }
    let mut notes = String::new();
    for j in &model.joints {
        if let (Some(c), Some((lo, hi))) = (j.coord, j.limits)
            && (q[c] < lo || q[c] > hi)
        {
            let _ = write!(notes, "; note: {} = {} is outside its limits [{lo}, {hi}]", j.name, q[c]);
        }
    }
    let sc = scene(&model, &q);
    let t = title(&model, &set);
    render(&sc, &t, out).map_err(|message| DrawError::Png { file: out.to_path_buf(), message })?;
    Ok(format!(
        "wrote {} ({}x{} px): {} — {} bodies, {} joints, {} geometric muscle paths, {} polynomial muscles{notes}\n",
        out.display(),
        SIZE.0,
        SIZE.1,
        t,
        model.bodies.len(),
        model.joints.len(),
        sc.muscles.len(),
        sc.polynomial_muscles.len()
    ))
}

/// Render `scene` into the PNG `out` (1600×900).
pub fn render(scene: &Scene, title: &str, out: &Path) -> Result<(), String> {
    ensure_font();
    let root = BitMapBackend::new(out, SIZE).into_drawing_area();
    draw_all(&root, scene, title).map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type DrawResult<T> = Result<T, DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

const MARGIN: u32 = 12;
const X_LABEL: u32 = 50;
const Y_LABEL: u32 = 70;
const PANEL_TITLE: u32 = 30;
const LEGEND_H: u32 = 120;

fn draw_all(root: &Area<'_>, scene: &Scene, title: &str) -> DrawResult<()> {
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(50);
    let tfont = (FONT, 26).into_font().color(&BLACK);
    let (tw, _) = top.estimate_text_size(title, &tfont)?;
    top.draw(&Text::new(title.to_string(), ((SIZE.0 as i32 - tw as i32).max(0) / 2, 12), tfont))?;
    let (_, bh) = body.dim_in_pixel();
    let (views, legend) = body.split_vertically(bh - LEGEND_H);
    let (vw, _) = views.dim_in_pixel();
    // Panel widths in proportion to the views' horizontal extents (same scale in both).
    let span = |v: View| {
        let e = extent(&view_points(v, scene)).0;
        (e.1 - e.0).max(0.05)
    };
    let frac = (span(FRONT) / (span(FRONT) + span(SIDE))).clamp(0.3, 0.7);
    let (left, right) = views.split_horizontally((vw as f64 * frac).round() as u32);
    let panels = [(FRONT, left), (SIDE, right)];

    // Common scale [px/m]: the largest at which both views fit, equal in h and z.
    let z_ext = {
        let all: Vec<(f64, f64)> = [FRONT, SIDE].iter().flat_map(|v| view_points(*v, scene)).collect();
        extent(&all).1
    };
    let mut fits = Vec::new();
    for (v, area) in &panels {
        let (w, h) = area.dim_in_pixel();
        let (pw, ph) = ((w - 2 * MARGIN - Y_LABEL) as f64, (h - PANEL_TITLE - 2 * MARGIN - X_LABEL) as f64);
        let hx = extent(&view_points(*v, scene)).0;
        fits.push((pw, ph, hx));
    }
    let pad = |e: (f64, f64)| {
        let m = 0.05 * (e.1 - e.0).max(0.05) + 0.01;
        (e.0 - m, e.1 + m)
    };
    let z = pad(z_ext);
    let scale = fits
        .iter()
        .map(|(pw, ph, hx)| {
            let hx = pad(*hx);
            (pw / (hx.1 - hx.0)).min(ph / (z.1 - z.0))
        })
        .fold(f64::INFINITY, f64::min);

    for ((v, area), (_, _, hx)) in panels.iter().zip(&fits) {
        let (sub, plot_area) = area.split_vertically(PANEL_TITLE);
        sub.draw(&Text::new(v.title, (MARGIN as i32 + Y_LABEL as i32, 6), (FONT, 18).into_font().color(&BLACK)))?;
        // The plotting rectangle's size in px, then ranges of exactly that size / scale.
        let (pw, ph) = {
            let probe = ChartBuilder::on(&plot_area)
                .margin(MARGIN)
                .x_label_area_size(X_LABEL)
                .y_label_area_size(Y_LABEL)
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)?;
            let d = probe.plotting_area().dim_in_pixel();
            (d.0 as f64, d.1 as f64)
        };
        let hx = pad(*hx);
        let (hc, zc) = (0.5 * (hx.0 + hx.1), 0.5 * (z.0 + z.1));
        let (hw, zw) = (0.5 * pw / scale, 0.5 * ph / scale);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL)
            .y_label_area_size(Y_LABEL)
            .build_cartesian_2d(hc - hw..hc + hw, zc - zw..zc + zw)?;
        chart
            .configure_mesh()
            .x_labels(9)
            .y_labels(9)
            .x_label_formatter(&|v: &f64| tick(*v))
            .y_label_formatter(&|v: &f64| tick(*v))
            .x_desc(v.h_desc)
            .y_desc("z (m)")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .bold_line_style(RGBColor(215, 215, 215).stroke_width(1))
            .light_line_style(RGBColor(242, 242, 242).stroke_width(1))
            .draw()?;
        let p = |x: &Vector3<f64>| proj(*v, x);
        for (_, so) in &scene.solids {
            chart.draw_series(std::iter::once(PathElement::new(outline(*v, so), OUTLINE.stroke_width(2))))?;
        }
        // Thick polylines, with a dot at every vertex so the joins stay solid.
        for (bones, color) in [(&scene.rigid_bones, RIGID), (&scene.flex_bones, FLEX)] {
            for b in bones {
                let pts: Vec<(f64, f64)> = b.iter().map(p).collect();
                chart.draw_series(std::iter::once(PathElement::new(pts.clone(), color.stroke_width(7))))?;
                chart.draw_series(pts.iter().map(|&q| Circle::new(q, 3, color.filled())))?;
            }
        }
        for (_, m) in &scene.muscles {
            let pts: Vec<(f64, f64)> = m.iter().map(p).collect();
            chart.draw_series(std::iter::once(PathElement::new(pts.clone(), MUSCLE.stroke_width(2))))?;
            chart.draw_series(pts.iter().map(|&q| Circle::new(q, 3, MUSCLE.filled())))?;
        }
        for (_, t) in &scene.tips {
            let c = chart.backend_coord(&p(t));
            root.draw(&Rectangle::new([(c.0 - 8, c.1 - 8), (c.0 + 8, c.1 + 8)], TIP.filled()))?;
        }
        // Joints, then their labels (coincident joints share one label; labels
        // that would overlap an earlier one move down a line).
        let mut groups: Vec<(Vector3<f64>, Vec<&str>)> = Vec::new();
        for j in &scene.joints {
            let c = chart.backend_coord(&p(&j.pos));
            if j.moving {
                root.draw(&Circle::new(c, 6, BLACK.filled()))?;
            } else {
                root.draw(&Circle::new(c, 6, WHITE.filled()))?;
                root.draw(&Circle::new(c, 6, BLACK.stroke_width(2)))?;
            }
            match groups.iter_mut().find(|g| (g.0 - j.pos).norm() < 1e-4) {
                Some(g) => g.1.push(&j.name),
                None => groups.push((j.pos, vec![&j.name])),
            }
        }
        for (_, t) in &scene.tips {
            groups.push((*t, Vec::new()));
        }
        let font = (FONT, 15).into_font().color(&BLACK);
        let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
        let tip_names: Vec<&str> = scene.tips.iter().map(|t| t.0.as_str()).collect();
        let mut tip_i = 0;
        for (pos, names) in &groups {
            let text = if names.is_empty() {
                tip_i += 1;
                format!("{} (tip body)", tip_names[tip_i - 1])
            } else {
                names.join(", ")
            };
            let c = chart.backend_coord(&p(pos));
            let (tw, th) = root.estimate_text_size(&text, &font)?;
            let (tw, th) = (tw as i32, th as i32);
            let (x, mut y) = (c.0 + 10, c.1 - th - 2);
            for _ in 0..12 {
                if !placed.iter().any(|r| x < r.2 && x + tw > r.0 && y < r.3 && y + th > r.1) {
                    break;
                }
                y += th + 2;
            }
            placed.push((x, y, x + tw, y + th));
            root.draw(&Rectangle::new([(x - 2, y - 1), (x + tw + 2, y + th + 1)], WHITE.mix(0.75).filled()))?;
            root.draw(&Text::new(text, (x, y), font.clone()))?;
        }
    }
    draw_legend(&legend, scene)
}

/// Tick label in m: at most 3 decimals, trailing zeros dropped, no `-0`.
fn tick(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() { "0".to_string() } else { s.to_string() }
}

fn draw_legend(area: &Area<'_>, scene: &Scene) -> DrawResult<()> {
    let font = (FONT, 15).into_font().color(&BLACK);
    let (w, _) = area.dim_in_pixel();
    let x0 = 20;
    // Row 1: the symbols.
    let mut x = x0;
    let y = 10;
    let key = |area: &Area<'_>, x: &mut i32, label: &str, glyph: &dyn Fn(&Area<'_>, i32) -> DrawResult<()>| -> DrawResult<()> {
        glyph(area, *x)?;
        area.draw(&Text::new(label.to_string(), (*x + 34, y), font.clone()))?;
        *x += 34 + area.estimate_text_size(label, &font)?.0 as i32 + 26;
        Ok(())
    };
    key(area, &mut x, "rigid bone", &|a, x| a.draw(&PathElement::new(vec![(x, y + 8), (x + 26, y + 8)], RIGID.stroke_width(7))))?;
    key(area, &mut x, "flexible bone (deformed neutral axis)", &|a, x| a.draw(&PathElement::new(vec![(x, y + 8), (x + 26, y + 8)], FLEX.stroke_width(7))))?;
    key(area, &mut x, "joint", &|a, x| a.draw(&Circle::new((x + 13, y + 8), 6, BLACK.filled())))?;
    key(area, &mut x, "fixed joint", &|a, x| a.draw(&Circle::new((x + 13, y + 8), 6, BLACK.stroke_width(2))))?;
    key(area, &mut x, "tip body", &|a, x| a.draw(&Rectangle::new([(x + 5, y), (x + 21, y + 16)], TIP.filled())))?;
    key(area, &mut x, "collision shape", &|a, x| a.draw(&Rectangle::new([(x + 2, y + 1), (x + 24, y + 15)], OUTLINE.stroke_width(2))))?;
    key(area, &mut x, "muscle path", &|a, x| {
        a.draw(&PathElement::new(vec![(x, y + 8), (x + 26, y + 8)], MUSCLE.stroke_width(2)))?;
        a.draw(&Circle::new((x + 13, y + 8), 3, MUSCLE.filled()))
    })?;
    // Rows 2…: muscle lists, wrapped.
    let mut lines: Vec<String> = Vec::new();
    let names = |v: Vec<&str>| if v.is_empty() { "none".to_string() } else { v.join(", ") };
    lines.push(format!("Muscles on geometric paths (drawn, red): {}", names(scene.muscles.iter().map(|m| m.0.as_str()).collect())));
    lines.push(format!(
        "Muscles with moment-arm polynomials (no geometry, not drawn): {}",
        names(scene.polynomial_muscles.iter().map(String::as_str).collect())
    ));
    if !scene.meshes.is_empty() {
        lines.push(format!("Mesh collision shapes (not drawn): {}", scene.meshes.iter().map(|(b, f)| format!("{b} ({f})")).collect::<Vec<_>>().join(", ")));
    }
    let mut yy = y + 30;
    for line in lines {
        let mut cur = String::new();
        for word in line.split(' ') {
            let trial = if cur.is_empty() { word.to_string() } else { format!("{cur} {word}") };
            if area.estimate_text_size(&trial, &font)?.0 as i32 > w as i32 - 2 * x0 && !cur.is_empty() {
                area.draw(&Text::new(cur.clone(), (x0, yy), font.clone()))?;
                yy += 20;
                cur = format!("    {word}");
            } else {
                cur = trial;
            }
        }
        area.draw(&Text::new(cur, (x0, yy), font.clone()))?;
        yy += 20;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(rel: &str) -> Model {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        sinew_model::load(&root.join(rel)).expect("model loads")
    }

    /// A deterministic pseudo-random configuration with visibly bent links.
    fn bent_q(m: &Model) -> Vec<f64> {
        let mut q = vec![0.0; m.n_coords];
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        for v in q.iter_mut() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            *v = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.2;
        }
        q
    }

    #[test]
    fn section_pose_matches_the_dynamics_tip_frame() {
        // forearm: tip body at station L (one element, geometric stiffening off).
        let m = model("models/forearm/forearm.yaml");
        let q = bent_q(&m);
        let mut d = Dynamics::new(&m);
        d.fwd_kinematics(&q, &vec![0.0; m.n_coords]);
        let f = 0;
        let b = m.flexible[f].body;
        let tip = m.body_id("forearm.tip").expect("tip body");
        let (sp, rs) = section_pose(&m, f, m.flexible[f].beam.length(), &q);
        let fr = &d.ws.frames[b];
        assert!((fr.pos + fr.rot * sp - d.ws.frames[tip].pos).norm() < 1e-12);
        assert!((fr.rot * rs - d.ws.frames[tip].rot).norm() < 1e-12);
    }

    #[test]
    fn points_on_bent_links_match_the_dynamics_anchors() {
        // arm_shoulder: two planes, twist, stretch, stiffening; via points on
        // both flexible links (humerus, forearm) and joints at their tips.
        let m = model("models/arm_shoulder/arm_shoulder.yaml");
        let q = bent_q(&m);
        let mut d = Dynamics::new(&m);
        d.fwd_kinematics(&q, &vec![0.0; m.n_coords]);
        let mut a = 0;
        let mut on_flex = 0;
        for mu in &m.muscles {
            for p in &mu.path_points {
                let mine = point_world(&m, &d, &q, p.body, &p.position);
                assert!((mine - d.anchor_position(a)).norm() < 1e-12, "{} point {a}", mu.name);
                on_flex += usize::from(m.bodies[p.body].flexible.is_some());
                a += 1;
            }
        }
        assert!(on_flex > 5, "the check must exercise flexible links");
        // Children of flexible links (elbow on humerus, wrist on forearm).
        for j in &m.joints {
            if let Some(f) = m.bodies[j.parent].flexible {
                let o = j.origin.translation.vector;
                let _ = f;
                let mine = point_world(&m, &d, &q, j.parent, &o);
                let (_, r, _) = carrier(&m, &d, &q, j.parent, &o);
                if j.coord.is_none() {
                    assert!((r * j.origin.rotation.to_rotation_matrix().into_inner() - d.ws.frames[j.child].rot).norm() < 1e-12);
                }
                assert!((mine - d.ws.frames[j.child].pos).norm() < 1e-12, "joint {}", j.name);
            }
        }
        // And the scene's paths have exactly the dynamics' lengths.
        let s = scene(&m, &q);
        let l = sinew_dynamics::muscle_lengths(&m, &q);
        for (name, pts) in &s.muscles {
            let i = m.muscle_id(name).expect("muscle");
            assert!((polyline_length(pts) - l[i]).abs() < 1e-12, "{name}");
        }
    }

    #[test]
    fn undeformed_points_are_rigid_placements() {
        let m = model("models/arm_shoulder/arm_shoulder.yaml");
        let mut q = vec![0.0; m.n_coords];
        q[0] = 0.6;
        q[3] = 1.2;
        let s = scene(&m, &q);
        let mut d = Dynamics::new(&m);
        d.fwd_kinematics(&q, &vec![0.0; m.n_coords]);
        for (name, pts) in &s.muscles {
            let mu = &m.muscles[m.muscle_id(name).expect("muscle")];
            for (p, w) in mu.path_points.iter().zip(pts) {
                let fr = &d.ws.frames[p.body];
                assert!((fr.pos + fr.rot * p.position - w).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn assignments_parse_and_reject() {
        let m = model("models/arm_shoulder/arm_shoulder.yaml");
        let a = parse_assignments(&m, &["elbow=1.2".into(), "forearm.flex1=0.01".into(), "humerus.twist2=0.1".into()]).expect("valid");
        assert_eq!(a[0].coord, m.joints[m.joint_id("elbow").expect("elbow")].coord.expect("moving"));
        assert_eq!((a[1].coord, a[1].unit), (m.flexible[1].coord_offset, "m"));
        assert_eq!(a[2].unit, "rad");
        let e = parse_assignments(&m, &["elbw=1".into()]).expect_err("unknown").to_string();
        assert!(e.contains("elbw") && e.contains("shoulder_flexion") && e.contains("humerus.flex1…flex8"), "{e}");
        let e = parse_assignments(&m, &["wrist=1".into()]).expect_err("fixed").to_string();
        assert!(e.contains("fixed"), "{e}");
        assert!(matches!(parse_assignments(&m, &["elbow=x".into()]), Err(DrawError::BadValue { .. })));
        assert!(matches!(parse_assignments(&m, &["elbow=inf".into()]), Err(DrawError::BadValue { .. })));
        assert!(matches!(parse_assignments(&m, &["elbow".into()]), Err(DrawError::Syntax { .. })));
        assert!(matches!(parse_assignments(&m, &["elbow=1".into(), "elbow=2".into()]), Err(DrawError::Repeated { .. })));
    }

    #[test]
    fn ticks_are_readable() {
        assert_eq!(tick(-1e-17), "0");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(-0.1), "-0.1");
        assert_eq!(tick(2.0), "2");
    }

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let h = hull(vec![(0.0, 0.0), (1.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.0, 1.0), (0.2, 0.7)]);
        assert_eq!(h, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }
}
