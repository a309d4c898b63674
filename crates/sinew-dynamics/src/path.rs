//! Geometric muscle paths in the current configuration (stage 2): the active
//! points (OpenSim's `GeometryPath::computePath`), moving points, the
//! segments that wrap over surfaces ([`CurrentPath`]); the path's length,
//! lengthening speed and the loads of its tension.
//!
//! Length `l = Σ_k L_k` over the segments between consecutive active points,
//! `L_k = |p_{k+1} − p_k|` or, wrapped, the shortest length over the surface
//! `L(P, S)` (crate `sinew-wrap`). One Jacobian gives both the speed and the
//! forces: `dl/dt = Σ_k ∂L_k/∂P·v_P + ∂L_k/∂S·v_S + ∂L_k/∂o·v_o + ∂L_k/∂θ·ω_W`,
//! and the tension `F_t` loads P, S and the surface's body with `−F_t` times
//! the same gradients, so `Q_r = −F_t ∂l/∂q_r` exactly.
//!
//! Which segment a wrap takes, as OpenSim's `GeometryPath::applyWrapObjects`
//! for one pass over the PathWrapSet: for each wrap in order, the first
//! segment between the active points of its range that wraps. Each segment
//! carries one surface: when a later wrap's segment is already wrapped, the
//! longer of the two is kept (a lower bound of the path over both; OpenSim
//! instead wraps the later surface between the earlier one's tangent points
//! and iterates). The maximum of continuous lengths is continuous, so the
//! length stays continuous when the surface that takes a segment changes; the
//! moment arm then jumps.
//!
//! The ellipsoid's geodesic is warm-started from the previous evaluation
//! (`Workspace::wrap_states`): a run is reproducible bit for bit, but an
//! evaluation at the same state in a fresh [`Dynamics`] may differ in the
//! last bits (the geodesic is converged to a residual of 1e-13 m either way).

use nalgebra::Vector3;
use sinew_model::{Model, PathPoint};
use sinew_wrap::{GroundWrap, Pose, WrapError, WrapState};

use crate::anchor::apply_point_force;
use crate::kinematics::col;
use crate::{Dynamics, DynamicsError};

/// A point of a muscle's current path, in the world frame.
#[derive(Debug, Clone, Copy)]
pub struct PathNode {
    /// Index into the muscle's `path_points`.
    pub point: usize,
    /// Its anchor.
    pub anchor: usize,
    /// Position [m].
    pub pos: Vector3<f64>,
    /// Velocity [m/s] (a moving point's includes `R ∂r/∂q q̇`).
    pub vel: Vector3<f64>,
    /// A moving point's `R ∂r/∂q_c` per body-frame component, with the index
    /// `c` in `q` (`None`: the component does not move) [m per unit of q].
    pub moving: [(Option<usize>, Vector3<f64>); 3],
}

/// A segment of the current path that wraps over a surface.
#[derive(Debug, Clone, Copy)]
pub struct SegmentWrap {
    /// Index into the muscle's `wraps`.
    pub wrap: usize,
    /// Index into `Model::wrap_surfaces`.
    pub surface: usize,
    /// The wrapped segment in the world frame (length, tangent points, gradients).
    pub ground: GroundWrap,
}

/// A muscle's path at the last evaluation: its active points and, per
/// segment between consecutive ones, its wrap (`None`: straight).
#[derive(Debug, Clone, Default)]
pub struct CurrentPath {
    /// Active points in order.
    pub nodes: Vec<PathNode>,
    /// `nodes.len() − 1` segments.
    pub segments: Vec<Option<SegmentWrap>>,
    /// Length [m].
    pub length: f64,
    /// Lengthening speed [m/s].
    pub speed: f64,
    /// Wraps (indices into the muscle's `wraps`) not applied to a segment
    /// because one of its ends is inside the surface or in a cylinder
    /// quadrant's shadow: that segment stays straight.
    pub skipped: Vec<usize>,
}

impl CurrentPath {
    /// World points to draw the path through: the nodes and, for a wrapped
    /// segment, `n` points on the surface from T1 to T2 (exact on the
    /// cylinder's helix and the sphere's great circle; on an ellipsoid the
    /// chord's points projected radially onto it, for display).
    pub fn polyline(&self, model: &Model, poses: &[Pose], n: usize) -> Vec<Vector3<f64>> {
        let mut out = Vec::with_capacity(self.nodes.len() + (n + 2) * self.segments.len());
        for (k, node) in self.nodes.iter().enumerate() {
            out.push(node.pos);
            if let Some(Some(w)) = self.segments.get(k) {
                let surface = &model.wrap_surfaces[w.surface].surface;
                let pose = &poses[w.surface];
                let (a, b) = (w.ground.local.t1, w.ground.local.t2);
                for j in 0..=n.max(1) {
                    let t = j as f64 / n.max(1) as f64;
                    out.push(pose.to_ground(&arc_point(surface.shape(), &a, &b, t)));
                }
            }
        }
        out
    }
}

/// The point a fraction `t` of the way from `a` to `b` on the surface (surface frame).
fn arc_point(shape: &sinew_wrap::Shape, a: &Vector3<f64>, b: &Vector3<f64>, t: f64) -> Vector3<f64> {
    use sinew_wrap::Shape;
    match *shape {
        Shape::Cylinder { radius, .. } => {
            let (pa, pb) = (a.y.atan2(a.x), b.y.atan2(b.x));
            let mut d = pb - pa;
            if d > std::f64::consts::PI {
                d -= std::f64::consts::TAU;
            } else if d < -std::f64::consts::PI {
                d += std::f64::consts::TAU;
            }
            let phi = pa + t * d;
            Vector3::new(radius * phi.cos(), radius * phi.sin(), a.z + t * (b.z - a.z))
        }
        Shape::Sphere { radius } => (a + t * (b - a)).try_normalize(0.0).map_or(*a, |e| radius * e),
        Shape::Ellipsoid { semi_axes } => {
            let x = a + t * (b - a);
            let s = x.component_div(&semi_axes).norm();
            if s > 0.0 { x / s } else { *a }
        }
    }
}

/// The body-frame offset of a path point from its anchor frame and, for a
/// moving point, `∂offset/∂q_c` per component with its coordinate.
fn point_offset(model: &Model, pp: &PathPoint, station: f64, fixed: &Vector3<f64>, q: &[f64]) -> (Vector3<f64>, [(Option<usize>, Vector3<f64>); 3]) {
    let none = [(None, Vector3::zeros()); 3];
    let Some(comps) = &pp.moving else { return (*fixed, none) };
    let axis = model.bodies[pp.body].flexible.map_or(Vector3::zeros(), |f| model.flexible[f].axis.into_inner());
    let mut r = Vector3::zeros();
    let mut d = none;
    for (k, c) in comps.iter().enumerate() {
        let (v, dv, coord) = c.eval(q, &model.couplers);
        r[k] = v;
        let mut e = Vector3::zeros();
        e[k] = dv;
        d[k] = (coord, e);
    }
    (r - station * axis, d)
}

impl Dynamics<'_> {
    /// Stage 2a on its own, `(q, u) ⇒ current paths` after stage 1 (`fwd_actuation` runs it).
    pub fn fwd_paths(&mut self, q: &[f64], u: &[f64]) -> Result<(), DynamicsError> {
        self.update_paths(q, u)
    }

    /// Muscle `i`'s geometric path at the last evaluation (empty for a polynomial path).
    pub fn current_path(&self, i: usize) -> &CurrentPath {
        &self.ws.paths[i]
    }

    /// Moment arms of muscle `i`'s geometric path at the last evaluation (or
    /// [`Dynamics::fwd_paths`]), one per generalized coordinate: the path's
    /// generalized force per newton of tension, `r = Q/F_t = −∂l/∂q` [m, or
    /// m/m, or m per unit flex coordinate].
    pub fn path_moment_arms(&self, i: usize) -> Vec<f64> {
        let mut r = vec![0.0; self.model.n_coords];
        self.path_generalized_force(i, 1.0, &mut r);
        r
    }

    /// World pose of every wrap surface (after stage 1).
    pub fn surface_poses(&self) -> Vec<Pose> {
        (0..self.model.wrap_surfaces.len()).map(|s| self.surface_motion(s).0).collect()
    }

    /// World pose `X_GW` of wrap surface `s`, its origin's velocity and its angular velocity (after stage 1).
    pub(crate) fn surface_motion(&self, s: usize) -> (Pose, Vector3<f64>, Vector3<f64>) {
        let a = self.surface_anchors[s];
        let fr = self.anchor_frame(a);
        let rot = fr.rot * self.model.wrap_surfaces[s].origin.rotation.to_rotation_matrix().into_inner();
        (Pose { rotation: rot, origin: self.anchor_position(a) }, self.anchor_velocity(a), fr.omega)
    }

    /// Position and velocity of path point `k` of muscle `i` (after stage 1).
    fn node(&self, i: usize, k: usize, q: &[f64], u: &[f64]) -> PathNode {
        let pp = &self.model.muscles[i].path_points[k];
        let a = self.muscle_anchors[i][k];
        let an = &self.anchors[a];
        let station = an.station.as_ref().map_or(0.0, |s| s.x);
        let (off, d) = point_offset(self.model, pp, station, &an.offset, q);
        let f = self.anchor_frame(a);
        let r = f.rot * off;
        let mut vel = f.vel + f.omega.cross(&r);
        let moving = d.map(|(c, e)| (c, f.rot * e));
        for (c, e) in &moving {
            if let Some(c) = c {
                vel += e * u[*c];
            }
        }
        PathNode { point: k, anchor: a, pos: f.pos + r, vel, moving }
    }

    /// Stage 2a: muscle `i`'s current path at `(q, u)` after stage 1, into the workspace.
    /// A segment with an end inside a surface stays straight ([`CurrentPath::skipped`]).
    /// Errors: a non-finite point or an ellipsoid geodesic that does not converge.
    pub(crate) fn update_path(&mut self, i: usize, q: &[f64], u: &[f64]) -> Result<(), DynamicsError> {
        let m = self.model;
        let mu = &m.muscles[i];
        let mut path = std::mem::take(&mut self.ws.paths[i]);
        let mut states = std::mem::take(&mut self.ws.wrap_states[i]);
        path.nodes.clear();
        path.segments.clear();
        path.skipped.clear();
        for (k, pp) in mu.path_points.iter().enumerate() {
            if pp.active_when.as_ref().is_none_or(|c| c.is_active(q, &m.couplers)) {
                path.nodes.push(self.node(i, k, q, u));
            }
        }
        path.segments.resize(path.nodes.len().saturating_sub(1), None);
        let n_points = mu.path_points.len();
        let mut result = Ok(());
        'wraps: for (w, pw) in mu.wraps.iter().enumerate() {
            let in_range = |n: &PathNode| (pw.range.0..=pw.range.1).contains(&n.point);
            let (Some(s), Some(e)) = (path.nodes.iter().position(in_range), path.nodes.iter().rposition(in_range)) else { continue };
            let surface = &m.wrap_surfaces[pw.surface];
            let (pose, _, _) = self.surface_motion(pw.surface);
            for k in s..e {
                let (p, sp) = (&path.nodes[k], &path.nodes[k + 1]);
                let state: &mut WrapState = &mut states[w * n_points + p.point];
                match surface.surface.wrap_ground(&pose, &p.pos, &sp.pos, state) {
                    Ok(g) if g.local.wrapped => {
                        // A segment an earlier wrap has taken keeps the longer of the two
                        // (continuous as either one touches down, see the module docs).
                        if path.segments[k].is_none_or(|o| g.length() > o.ground.length()) {
                            path.segments[k] = Some(SegmentWrap { wrap: w, surface: pw.surface, ground: g });
                        }
                        break;
                    }
                    Ok(_) => {}
                    // A point inside the solid (or in a cylinder quadrant's shadow): the
                    // segment stays straight, as OpenSim's `insideRadius` (the length jumps there).
                    Err(WrapError::Inside { .. } | WrapError::InShadow { .. }) => {
                        path.skipped.push(w);
                    }
                    Err(source) => {
                        result = Err(DynamicsError::Wrap { muscle: mu.name.clone(), surface: surface.name.clone(), source });
                        break 'wraps;
                    }
                }
            }
        }
        let (mut length, mut speed) = (0.0, 0.0);
        for (k, seg) in path.segments.iter().enumerate() {
            let (p, s) = (&path.nodes[k], &path.nodes[k + 1]);
            match seg {
                None => {
                    let d = s.pos - p.pos;
                    length += d.norm();
                    let e = d.try_normalize(0.0).unwrap_or_else(Vector3::zeros);
                    speed += e.dot(&(s.vel - p.vel));
                }
                Some(w) => {
                    let g = &w.ground;
                    let (_, vo, omega) = self.surface_motion(w.surface);
                    length += g.length();
                    speed += g.dl_dp.dot(&p.vel) + g.dl_ds.dot(&s.vel) + g.dl_dorigin.dot(&vo) + g.dl_drotation.dot(&omega);
                }
            }
        }
        path.length = length;
        path.speed = speed;
        self.ws.paths[i] = path;
        self.ws.wrap_states[i] = states;
        result
    }

    /// The mechanical loads of muscle `i`'s current path at tension `ft`, each
    /// handed to `apply(anchor, point, force, moment)` (world; the moment is
    /// about `point`): at a straight segment's ends `±F_t ê` (each point
    /// pulled toward its neighbour); at a wrapped one `−F_t ∂L/∂P` on P,
    /// `−F_t ∂L/∂S` on S and the reaction `−F_t ∂L/∂o`, `−F_t ∂L/∂θ` on the
    /// surface's body at its frame origin.
    pub(crate) fn path_loads(&self, i: usize, ft: f64, mut apply: impl FnMut(usize, Vector3<f64>, Vector3<f64>, Vector3<f64>)) {
        let path = &self.ws.paths[i];
        let zero = Vector3::zeros();
        for (k, seg) in path.segments.iter().enumerate() {
            let (p, s) = (&path.nodes[k], &path.nodes[k + 1]);
            match seg {
                None => {
                    let e = (s.pos - p.pos).try_normalize(0.0).unwrap_or_else(Vector3::zeros);
                    apply(p.anchor, p.pos, ft * e, zero);
                    apply(s.anchor, s.pos, -ft * e, zero);
                }
                Some(w) => {
                    let [fp, fs, fb, mb] = w.ground.forces(ft);
                    apply(p.anchor, p.pos, fp, zero);
                    apply(s.anchor, s.pos, fs, zero);
                    apply(self.surface_anchors[w.surface], self.surface_motion(w.surface).0.origin, fb, mb);
                }
            }
        }
    }

    /// Adds the generalized forces of muscle `i`'s path at tension `ft` to `out`:
    /// `Q_r = −F_t ∂l/∂q_r`, the loads of [`Dynamics::path_loads`] through
    /// their points' partial velocities, plus for a moving point
    /// `F · R ∂r/∂q_c` on the coordinates its position depends on.
    pub(crate) fn path_generalized_force(&self, i: usize, ft: f64, out: &mut [f64]) {
        self.path_loads(i, ft, |a, p, f, mo| {
            let fr = self.anchor_frame(a);
            apply_point_force(fr, &self.anchor_deps[a], &p, &f, out);
            if mo != Vector3::zeros() {
                for &c in &self.anchor_deps[a] {
                    out[c] += col(&fr.omega_partial, c).dot(&mo);
                }
            }
        });
        let m = self.model;
        let path = &self.ws.paths[i];
        if !m.muscles[i].path_points.iter().any(|p| p.moving.is_some()) {
            return;
        }
        // The force on each node (sum over its two segments), for the moving points' own motion.
        for (k, n) in path.nodes.iter().enumerate() {
            if m.muscles[i].path_points[n.point].moving.is_none() {
                continue;
            }
            let mut f = Vector3::zeros();
            if k > 0 {
                f += segment_force_on_end(&path.nodes[k - 1], n, path.segments[k - 1].as_ref(), ft, false);
            }
            if k + 1 < path.nodes.len() {
                f += segment_force_on_end(n, &path.nodes[k + 1], path.segments[k].as_ref(), ft, true);
            }
            for (c, e) in &n.moving {
                if let Some(c) = c {
                    out[*c] += f.dot(e);
                }
            }
        }
    }
}

/// The force of a segment P → S at tension `ft` on its start P (`start`) or end S.
fn segment_force_on_end(p: &PathNode, s: &PathNode, wrap: Option<&SegmentWrap>, ft: f64, start: bool) -> Vector3<f64> {
    match wrap {
        None => {
            let e = (s.pos - p.pos).try_normalize(0.0).unwrap_or_else(Vector3::zeros);
            if start { ft * e } else { -ft * e }
        }
        Some(w) => {
            let [fp, fs, _, _] = w.ground.forces(ft);
            if start { fp } else { fs }
        }
    }
}
