//! Stage 1 and 2: position and velocity kinematics of the link tree.
//!
//! For every body frame we compute its pose, its *partial velocities*
//! (Kane: `ω = Σ_r Ω_r u_r`, `v = Σ_r V_r u_r`, the columns `Ω_r`, `V_r` depend
//! on `q` only) and the *remainder* accelerations `α̃`, `ã` (the accelerations
//! when `u̇ = 0`), so that `α = Ω u̇ + α̃` and `a = V u̇ + ã`.
//!
//! A child of a flexible link is attached at a station `x_s` along the beam; it
//! translates with the deflections (and the axial shortening and stretch) at
//! `x_s` and rotates with the slopes and the twist there (paper §2: the tip
//! body "rotates by q1 + q3"); see [`sinew_model::FlexibleLink`].

use nalgebra::{DMatrix, Matrix3, Matrix3xX, Rotation3, Unit, Vector3};
use sinew_beam::{LinearRow, ShapeRow};
use sinew_model::{JointKind, Model};

/// Column `c` of a 3 × n matrix (column-major storage, one bounds check).
#[inline]
pub(crate) fn col(m: &Matrix3xX<f64>, c: usize) -> Vector3<f64> {
    let s = &m.as_slice()[3 * c..3 * c + 3];
    Vector3::new(s[0], s[1], s[2])
}

/// Add `v` to column `c` of a 3 × n matrix.
#[inline]
pub(crate) fn add_col(m: &mut Matrix3xX<f64>, c: usize, v: &Vector3<f64>) {
    let s = &mut m.as_mut_slice()[3 * c..3 * c + 3];
    s[0] += v.x;
    s[1] += v.y;
    s[2] += v.z;
}

/// Set column `c` of a 3 × n matrix to `v`.
#[inline]
pub(crate) fn set_col(m: &mut Matrix3xX<f64>, c: usize, v: &Vector3<f64>) {
    let s = &mut m.as_mut_slice()[3 * c..3 * c + 3];
    s[0] = v.x;
    s[1] = v.y;
    s[2] = v.z;
}

/// Kinematic quantities of one body frame (world components).
#[derive(Debug, Clone)]
pub struct FrameKin {
    /// Rotation body → world.
    pub rot: Matrix3<f64>,
    /// Origin position [m].
    pub pos: Vector3<f64>,
    /// Partial angular velocities, 3 × n [rad/s per unit speed].
    pub omega_partial: Matrix3xX<f64>,
    /// Partial velocities of the origin, 3 × n.
    pub vel_partial: Matrix3xX<f64>,
    /// Angular velocity [rad/s].
    pub omega: Vector3<f64>,
    /// Origin velocity [m/s].
    pub vel: Vector3<f64>,
    /// Remainder angular acceleration (u̇ = 0) [rad/s²].
    pub alpha_rem: Vector3<f64>,
    /// Remainder origin acceleration (u̇ = 0) [m/s²].
    pub acc_rem: Vector3<f64>,
}

impl FrameKin {
    /// A frame at rest at the world origin with `n` speeds.
    pub fn world(n: usize) -> Self {
        FrameKin {
            rot: Matrix3::identity(),
            pos: Vector3::zeros(),
            omega_partial: Matrix3xX::zeros(n),
            vel_partial: Matrix3xX::zeros(n),
            omega: Vector3::zeros(),
            vel: Vector3::zeros(),
            alpha_rem: Vector3::zeros(),
            acc_rem: Vector3::zeros(),
        }
    }

    /// Overwrite with `other` without reallocating.
    pub fn copy_from(&mut self, other: &FrameKin) {
        self.rot = other.rot;
        self.pos = other.pos;
        self.omega_partial.copy_from(&other.omega_partial);
        self.vel_partial.copy_from(&other.vel_partial);
        self.omega = other.omega;
        self.vel = other.vel;
        self.alpha_rem = other.alpha_rem;
        self.acc_rem = other.acc_rem;
    }

    /// Remainder acceleration (u̇ = 0) of a point at world offset `r` from this
    /// frame's origin that moves relative to the frame with world velocity
    /// `v_rel`: `ã + α̃ × r + ω × (ω × r) + 2 ω × v_rel` (Coriolis included).
    pub fn point_remainder(&self, r: &Vector3<f64>, v_rel: &Vector3<f64>) -> Vector3<f64> {
        self.acc_rem + self.alpha_rem.cross(r) + self.omega.cross(&self.omega.cross(r)) + 2.0 * self.omega.cross(v_rel)
    }

    /// Move this frame's point by the body-fixed offset `d` (world components),
    /// in place: `v += ω × d`, `ã += α̃ × d + ω × (ω × d)`.
    pub(crate) fn shift_origin(&mut self, d: &Vector3<f64>) {
        self.pos += d;
        for r in 0..self.vel_partial.ncols() {
            let c = col(&self.omega_partial, r).cross(d);
            add_col(&mut self.vel_partial, r, &c);
        }
        self.vel += self.omega.cross(d);
        self.acc_rem += self.alpha_rem.cross(d) + self.omega.cross(&self.omega.cross(d));
    }
}

/// Constants of one station `x` on a flexible link, evaluated once per model
/// (stations of joints, via points, collision shapes and Gauss points are fixed).
#[derive(Debug, Clone)]
pub struct StationConsts {
    /// Flexible link index.
    pub flex: usize,
    /// Station along the axis [m].
    pub x: f64,
    /// Hermite shape row at `x` (both bending planes share it).
    pub bend: ShapeRow,
    /// Hat-function row at `x` (twist and stretch).
    pub lin: LinearRow,
    /// `G(x) = ∫₀ˣ N'N'ᵀ` if the link keeps the shortening of its bent axis.
    pub gram: Option<DMatrix<f64>>,
    /// `G(x)` vanishes outside its leading `gram_dim × gram_dim` block (the
    /// dofs of the elements up to `x`).
    pub gram_dim: usize,
}

impl StationConsts {
    /// Constants of station `x` (clamped to `[0, L]`) of flexible link `flex`.
    pub fn new(model: &Model, flex: usize, x: f64) -> Self {
        let link = &model.flexible[flex];
        let x = x.clamp(0.0, link.beam.length());
        StationConsts {
            flex,
            x,
            bend: link.beam.shape(x),
            lin: link.beam.linear_shape(x),
            gram: link.geometric_stiffening.then(|| link.beam.slope_gram(x)),
            gram_dim: (2 * (link.beam.shape(x).element() + 1)).min(link.beam.n_dof()),
        }
    }
}

/// The axis point of a section, in the carrier body's frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SectionPoint {
    /// Position `(x + u_a − s) e_a + w e_b + v e_n` [m].
    pub pos: Vector3<f64>,
    /// Velocity relative to the body frame [m/s].
    pub vel: Vector3<f64>,
    /// Relative acceleration at `u̇ = 0`: `−(u_wᵀ G u_w + u_vᵀ G u_v) e_a` [m/s²].
    pub acc: Vector3<f64>,
}

/// `(q, u) ⇒` the axis point at a station: position, relative velocity and
/// remainder acceleration (body-frame components), and in `parts` the partial
/// velocity `∂ṗ/∂u_g` (body frame) of every flex coordinate `g` it depends
/// on: `N_i e_b − (G q_w)_i e_a`, `N_i e_n − (G q_v)_i e_a`, `L_k e_a`.
pub(crate) fn section_point(model: &Model, sc: &StationConsts, q: &[f64], u: &[f64], parts: &mut Vec<(usize, Vector3<f64>)>) -> SectionPoint {
    let link = &model.flexible[sc.flex];
    let (ea, eb, en) = (link.axis.into_inner(), link.bending.into_inner(), link.normal());
    let o = link.coord_offset;
    parts.clear();
    let mut pos = sc.x * ea;
    let mut vel = Vector3::zeros();
    let mut acc = Vector3::zeros();
    let nb = link.beam.n_dof();
    for p in 0..link.bending_planes {
        let dir = if p == 0 { eb } else { en };
        let b = o + link.bending_offset(p);
        let (mut w, mut wd) = (0.0, 0.0);
        for e in sc.bend.entries() {
            w += e.n * q[b + e.dof];
            wd += e.n * u[b + e.dof];
        }
        pos += w * dir;
        vel += wd * dir;
        match &sc.gram {
            None => {
                for e in sc.bend.entries() {
                    parts.push((b + e.dof, dir * e.n));
                }
            }
            Some(g) => {
                // Shortening s = ½ qᵀ G q, ṡ = (G q)·u, s̈|_{u̇=0} = uᵀ G u.
                let (qs, us) = (&q[b..b + nb], &u[b..b + nb]);
                let gs = g.as_slice();
                let mut n_of = [0.0; 64];
                let big = nb > 64;
                let mut n_vec = if big { vec![0.0; nb] } else { Vec::new() };
                for e in sc.bend.entries() {
                    if big { n_vec[e.dof] = e.n } else { n_of[e.dof] = e.n }
                }
                let (mut s, mut sd, mut sdd) = (0.0, 0.0, 0.0);
                let gd = sc.gram_dim;
                for i in 0..gd {
                    let col = &gs[i * nb..i * nb + gd];
                    let (mut gq, mut gu) = (0.0, 0.0);
                    for k in 0..gd {
                        gq += col[k] * qs[k];
                        gu += col[k] * us[k];
                    }
                    s += 0.5 * gq * qs[i];
                    sd += gq * us[i];
                    sdd += gu * us[i];
                    let ni = if big { n_vec[i] } else { n_of[i] };
                    if ni != 0.0 || gq != 0.0 {
                        parts.push((b + i, dir * ni - ea * gq));
                    }
                }
                pos -= s * ea;
                vel -= sd * ea;
                acc -= sdd * ea;
            }
        }
    }
    if let Some(a) = link.axial_offset() {
        for e in sc.lin.entries() {
            let g = o + a + e.dof;
            pos += e.n * q[g] * ea;
            vel += e.n * u[g] * ea;
            parts.push((g, ea * e.n));
        }
    }
    SectionPoint { pos, vel, acc }
}

/// Move frame `a` (a copy of flexible link `sc.flex`'s carrier frame) to the
/// section at station `sc`: origin on the deformed axis (deflection,
/// shortening, stretch) and orientation rotated by the slopes and the twist,
/// `R_s = Rot(e_n, w') Rot(−e_b, v') Rot(e_a, φ)`, each rotation about an axis
/// fixed in the previous frame, so `ω += a_k θ̇_k` and `α̃ += ω × a_k θ̇_k` in
/// turn (the chain rule of successive rotations; paper §2: the tip body
/// "rotates by q1 + q3").
pub(crate) fn apply_section(model: &Model, sc: &StationConsts, q: &[f64], u: &[f64], a: &mut FrameKin, parts: &mut Vec<(usize, Vector3<f64>)>) {
    let sp = section_point(model, sc, q, u, parts);
    let r = a.rot;
    let c = r * sp.pos;
    let omega_p = a.omega;
    a.shift_origin(&c);
    for (g, v) in parts.iter() {
        add_col(&mut a.vel_partial, *g, &(r * v));
    }
    let v_rel = r * sp.vel;
    a.vel += v_rel;
    a.acc_rem += 2.0 * omega_p.cross(&v_rel) + r * sp.acc;
    let mut rot = SectionRotation { rot: a.rot, omega: a.omega, alpha_rem: a.alpha_rem };
    section_rotation(model, sc, q, u, &mut rot, parts);
    for (g, w) in parts.iter() {
        add_col(&mut a.omega_partial, *g, w);
    }
    a.rot = rot.rot;
    a.omega = rot.omega;
    a.alpha_rem = rot.alpha_rem;
}

/// Orientation, angular velocity and remainder angular acceleration of a frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SectionRotation {
    pub rot: Matrix3<f64>,
    pub omega: Vector3<f64>,
    pub alpha_rem: Vector3<f64>,
}

/// Rotate `r` (the carrier's orientation and rates) into the section at `sc`:
/// `R_s = R Rot(e_n, w') Rot(−e_b, v') Rot(e_a, φ)`, each rotation about an
/// axis fixed in the previous frame, so `ω += a_k θ̇_k` and `α̃ += ω × a_k θ̇_k`
/// in turn. `parts` receives the partial angular velocity (world) of every
/// flex coordinate involved; the carrier's own partials are unchanged.
pub(crate) fn section_rotation(model: &Model, sc: &StationConsts, q: &[f64], u: &[f64], r: &mut SectionRotation, parts: &mut Vec<(usize, Vector3<f64>)>) {
    let link = &model.flexible[sc.flex];
    parts.clear();
    let (ea, eb, en) = (link.axis.into_inner(), link.bending.into_inner(), link.normal());
    let o = link.coord_offset;
    let mut rotate = |r: &mut SectionRotation, axis_local: Vector3<f64>, base: usize, entries: &mut dyn Iterator<Item = (usize, f64)>| {
        let axis_n = r.rot * axis_local;
        let (mut angle, mut rate) = (0.0, 0.0);
        for (dof, dn) in entries {
            let g = base + dof;
            parts.push((g, axis_n * dn));
            angle += dn * q[g];
            rate += dn * u[g];
        }
        let w_rel = axis_n * rate;
        r.alpha_rem += r.omega.cross(&w_rel);
        r.omega += w_rel;
        r.rot *= Rotation3::from_axis_angle(&Unit::new_unchecked(axis_local), angle).into_inner();
    };
    rotate(r, en, o + link.bending_offset(0), &mut sc.bend.entries().iter().map(|e| (e.dof, e.dn)));
    if link.bending_planes == 2 {
        rotate(r, -eb, o + link.bending_offset(1), &mut sc.bend.entries().iter().map(|e| (e.dof, e.dn)));
    }
    if let Some(t) = link.torsion_offset() {
        rotate(r, ea, o + t, &mut sc.lin.entries().iter().map(|e| (e.dof, e.n)));
    }
}

/// Model-derived constants of the kinematics: the station of every joint
/// whose parent is a flexible link (`None` otherwise), by joint index.
#[derive(Debug, Clone)]
pub struct KinConsts {
    /// Per joint: its attachment station on a flexible parent.
    pub joint_stations: Vec<Option<StationConsts>>,
}

impl KinConsts {
    /// Evaluate the attachment stations of `model`'s joints.
    pub fn new(model: &Model) -> Self {
        let joint_stations = model
            .joints
            .iter()
            .map(|j| {
                model.bodies[j.parent].flexible.map(|f| {
                    let link = &model.flexible[f];
                    StationConsts::new(model, f, j.origin.translation.vector.dot(&link.axis))
                })
            })
            .collect();
        KinConsts { joint_stations }
    }
}

/// `(q, u) ⇒ frames`: pose, partial velocities and remainder accelerations of
/// every body, in tree order (paper eq. 2.4 needs `∂ω/∂s`, `∂v/∂s`).
pub fn fwd_kinematics(model: &Model, kc: &KinConsts, q: &[f64], u: &[f64], frames: &mut [FrameKin], parts: &mut Vec<(usize, Vector3<f64>)>) {
    for k in 0..model.bodies.len() {
        let Some(j) = model.bodies[k].parent_joint else {
            let f = &mut frames[k];
            f.rot = Matrix3::identity();
            f.pos = Vector3::zeros();
            f.omega_partial.fill(0.0);
            f.vel_partial.fill(0.0);
            f.omega = Vector3::zeros();
            f.vel = Vector3::zeros();
            f.alpha_rem = Vector3::zeros();
            f.acc_rem = Vector3::zeros();
            continue;
        };
        let joint = &model.joints[j];
        // Attachment frame A on the parent, starting from the parent frame
        // (copied into the child's slot: no allocation; parents precede children).
        let (done, rest) = frames.split_at_mut(k);
        let a = &mut rest[0];
        a.copy_from(&done[joint.parent]);
        let t_off = joint.origin.translation.vector;
        let r_off = joint.origin.rotation.to_rotation_matrix().into_inner();
        match &kc.joint_stations[j] {
            None => {
                let d = a.rot * t_off;
                a.shift_origin(&d);
                a.rot *= r_off;
            }
            Some(sc) => {
                let link = &model.flexible[sc.flex];
                let t_perp = t_off - sc.x * link.axis.into_inner();
                apply_section(model, sc, q, u, a, parts);
                let d = a.rot * t_perp;
                a.shift_origin(&d);
                a.rot *= r_off;
            }
        }
        // Joint motion A → body frame.
        let axis_n = a.rot * joint.axis.into_inner();
        match (joint.kind, joint.coord) {
            (JointKind::Revolute | JointKind::Continuous, Some(c)) => {
                let (qj, uj) = (q[c], u[c]);
                add_col(&mut a.omega_partial, c, &axis_n);
                let w_rel = axis_n * uj;
                a.alpha_rem += a.omega.cross(&w_rel);
                a.omega += w_rel;
                a.rot *= Rotation3::from_axis_angle(&joint.axis, qj).into_inner();
            }
            (JointKind::Prismatic, Some(c)) => {
                let (qj, uj) = (q[c], u[c]);
                let d = axis_n * qj;
                let omega_a = a.omega;
                a.shift_origin(&d);
                add_col(&mut a.vel_partial, c, &axis_n);
                a.vel += axis_n * uj;
                a.acc_rem += 2.0 * omega_a.cross(&(axis_n * uj));
            }
            _ => {}
        }
    }
}
