//! Coupled equations of motion of rigid and flexible links driven by Hill
//! musculotendon actuators, by the projection method (Kane's equations on the
//! generalized speeds; paper §2, eq. 2.4 and its weak-form field equations
//! 2.6–2.9). One set of first-order ODEs in
//!
//! `y = [q (n), u = q̇ (n), muscle states (3 per muscle: a, x = l_m cos α, ẋ)]`.
//!
//! Every evaluation runs the same stages in a fixed order, each a function
//! with a stated contract (after MuJoCo's `mj_fwdPosition … mj_fwdAcceleration`):
//!
//! 1. [`kinematics::fwd_kinematics`] `(q, u) ⇒ frames` — poses, partial velocities, remainder accelerations;
//! 2. [`Dynamics::fwd_actuation`] `(q, u, muscle states, excitation) ⇒ joint torques, muscle state rates`;
//! 3. contact — compliant stops at the joint limits (in stage 2) and, with an
//!    environment, contact forces (see `fwd_contact`);
//! 4. [`Dynamics::fwd_assemble`] `frames ⇒ (M, f)`: `M u̇ = f`, Kane's `F_r + F_r* = 0`;
//! 5. [`Dynamics::fwd_acceleration`] `(M, f) ⇒ u̇` by Cholesky.
//!
//! The [`Model`] is immutable; [`Dynamics`] holds only model-derived constants
//! (beam stiffness and damping matrices) and a scratch [`Workspace`].
//!
//! [`Dynamics::derivatives`] skips the stages whose inputs are bitwise the same
//! as in its previous call: at the same `(q, u)` only stage 2 and two triangular
//! solves run (a finite-difference Jacobian column in a muscle state or in a
//! driven coordinate), at the same `q` the mass matrix's factor is reused (a
//! column in a speed). `tests/evaluation_cache.rs` checks that the results are
//! bitwise those of a fresh evaluation.

#![warn(missing_docs)]

pub mod contact;
mod jacobian;
pub mod kinematics;
pub mod linearize;
mod shape_integrals;

use nalgebra::{DMatrix, DVector, DVectorView, Dim, Dyn, Matrix, Matrix3xX, VecStorage, Vector3};
use sinew_model::Model;
use sinew_muscle::MuscleOutputs;

pub use kinematics::{FrameKin, KinConsts, StationConsts, section_pose};
use kinematics::{col, copy_small, zero_small};
use nalgebra::Matrix3;
use sinew_model::BodyId;

/// Errors of one evaluation of the equations of motion.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    /// The state vector has the wrong length.
    #[error("state vector has length {found}, expected {expected}")]
    StateLength {
        /// Expected length.
        expected: usize,
        /// Found length.
        found: usize,
    },
    /// The assembled mass matrix is not positive definite (a massless chain?).
    #[error("mass matrix is not positive definite")]
    SingularMassMatrix,
    /// Contact detection failed (a non-finite pose).
    #[error("contact detection: {0}")]
    Contact(String),
    /// A muscle's state left its domain.
    #[error("muscle `{name}`: {source}")]
    Muscle {
        /// Muscle name.
        name: String,
        /// What went wrong.
        source: sinew_muscle::MuscleError,
    },
}

/// External inputs at one instant (`Inputs::default()`: none).
#[derive(Debug, Clone, Copy, Default)]
pub struct Inputs<'a> {
    /// Neural excitation per muscle, in [0, 1] (model muscle order).
    pub excitations: &'a [f64],
    /// Extra generalized forces on the joint coordinates [N m or N]
    /// (empty = none), e.g. the paper's loading torque `T(t)`.
    pub joint_torques: &'a [f64],
    /// Joint coordinates driven by a prescribed motion (kinematic driving):
    /// their `q`, `u` in the state are replaced by these and their
    /// acceleration is imposed; the other speeds follow from Kane's equations
    /// of the free speeds, `M_ff u̇_f = f_f − M_fd u̇_d`.
    pub prescribed: &'a [Prescribed],
}

/// A joint coordinate's prescribed motion at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prescribed {
    /// Coordinate index in `q`.
    pub coord: usize,
    /// θ [rad or m].
    pub q: f64,
    /// θ̇.
    pub u: f64,
    /// θ̈.
    pub udot: f64,
}

/// Scratch and the results of the last evaluation, grouped by stage.
#[derive(Debug, Clone)]
pub struct Workspace {
    // ---- computed by fwd_kinematics
    /// Per-body kinematics.
    pub frames: Vec<FrameKin>,
    // ---- computed by fwd_actuation
    /// Generalized active force on each joint coordinate from muscles,
    /// passive moments and inputs [N m] (length `n_joint_coords`).
    pub joint_torque: Vec<f64>,
    /// Muscle outputs (forces, lengths).
    pub muscles: Vec<MuscleOutputs>,
    /// Musculotendon lengths [m].
    pub muscle_length: Vec<f64>,
    /// Muscle state rates `[ȧ, ẋ, ẍ]` per muscle.
    pub muscle_rates: Vec<[f64; 3]>,
    /// Frames of the anchors that sit on flexible links (section frames);
    /// anchors on rigid bodies use their body's frame.
    pub anchor_frames: Vec<FrameKin>,
    /// Generalized forces of geometric muscle paths and contacts, every speed [N or N m].
    pub gen_force: DVector<f64>,
    /// Generalized force the prescribed motion needs, per driven coordinate
    /// (same order as `Inputs::prescribed`) [N m or N].
    pub drive_force: Vec<f64>,
    // ---- computed by fwd_contact
    /// Active contacts.
    pub contacts: Vec<contact::ContactRecord>,
    // ---- computed by fwd_assemble
    /// Mass matrix `M(q)`.
    pub mass: DMatrix<f64>,
    /// Forcing `f(q, u, t)` with `M u̇ = f`.
    pub forcing: DVector<f64>,
    // ---- computed by fwd_acceleration
    /// Generalized accelerations.
    pub udot: DVector<f64>,
    /// Cholesky factor of `M` (or of `M_ff` with prescribed coordinates, for `cache.driven`).
    chol: Option<CholFactor>,
    /// `f` before the joint torques and the path/contact forces are added (stage 4's own terms).
    forcing_body: DVector<f64>,
    /// Scratch of stage 5 with prescribed coordinates.
    ud: DVector<f64>,
    free: Vec<usize>,
    bf: DVector<f64>,
    /// Which stage results still hold for the last evaluated `(q, u)`.
    cache: EvalCache,
    parts: Vec<(usize, Vector3<f64>)>,
    /// Stage 4, per own coordinate `g` of a flexible link: its carrier
    /// coupling `[Σ m R v_g; Σ (m r × R v_g + I W_g)]`.
    agg: Vec<Six>,
    ybuf: Vec<f64>,
    /// Stage 1: node sums of the shortening at the last `(q, u)`.
    shortening: kinematics::Shortening,
    /// Stage 4, per dependency of a body: `[V; Ω]` and its image `K [V; Ω]`
    /// under the body's spatial inertia.
    six_b: Vec<Six>,
    six_c: Vec<Six>,
    /// Stage 4, per partial of a beam point: `√m ∂ṗ/∂u_g` (body frame) and
    /// of its section `√i e·W_g`, with their coordinates.
    point_v: Vec<[f64; 3]>,
    point_w: Vec<[f64; 1]>,
    point_idx: Vec<usize>,
    /// `stiff_jacobian` scratch: the base rates, `∂f/∂y` (n × n_states), a muscle's `ρ`.
    jac_dydt: Vec<f64>,
    jac_force: DMatrix<f64>,
    jac_rho: Vec<f64>,
    jac_y: Vec<f64>,
    jac_f: Vec<f64>,
}

/// What the last successful [`Dynamics::derivatives`] left valid.
///
/// Stages depend on fewer inputs than the whole state: frames, contacts and
/// the body forcing on `(q, u)`, the mass matrix and its factor on `q` only;
/// the muscles' state (and the excitation) enter through stage 2 alone. A
/// finite-difference Jacobian column in a muscle state or a driven coordinate
/// (whose perturbation the prescribed motion overrides) therefore needs stage
/// 2 and two triangular solves, a column in a speed needs no new factor. The
/// reuse is exact: every skipped result is bitwise what recomputing it gives.
#[derive(Debug, Clone, Default)]
struct EvalCache {
    /// Frames, contacts and `forcing_body` are those of `(q, u)`.
    qu_valid: bool,
    /// `mass` and `chol` are those of `q` (and `chol` of the driven set `driven`).
    q_valid: bool,
    q: Vec<f64>,
    u: Vec<f64>,
    /// Coordinates that were prescribed when `chol` was made (empty: `chol` factors all of `M`).
    driven: Vec<usize>,
}

impl EvalCache {
    fn invalidate(&mut self) {
        self.qu_valid = false;
        self.q_valid = false;
    }
}

/// Whether `cache` is bitwise `x` (the cache must not reuse results across a
/// change of even one ulp); either way `cache` holds `x` afterwards (compared
/// and copied in one pass).
fn same_bits_take(cache: &mut Vec<f64>, x: &[f64]) -> bool {
    if cache.len() != x.len() {
        cache.clear();
        cache.extend_from_slice(x);
        return false;
    }
    let mut same = true;
    for (c, &v) in cache.iter_mut().zip(x) {
        same &= c.to_bits() == v.to_bits();
        *c = v;
    }
    same
}

/// Cholesky factor `A = L Lᵀ` of a symmetric positive definite matrix (the
/// mass matrix or its free block), `L` column-major in `l` (upper part unused).
/// Left-looking, column by column (Golub & Van Loan, *Matrix Computations*,
/// alg. 4.2.1, gaxpy form), in place of nalgebra's generic factor: no
/// reallocation or resizing per factorization, and on the small mass matrices
/// of a few links plain scalar loops.
#[derive(Debug, Clone, Default)]
pub(crate) struct CholFactor {
    n: usize,
    l: Vec<f64>,
}

/// Size up to which [`CholFactor::factor`] updates entry by entry.
const SMALL_CHOLESKY: usize = 12;

impl CholFactor {
    /// Factor the lower triangle of the `n × n` column-major `a`, or of its
    /// submatrix on the rows and columns `sub` (ascending). `false` if it is
    /// not positive definite (then the factor is unusable).
    fn factor(&mut self, n: usize, a: &[f64], sub: Option<&[usize]>) -> bool {
        let m = sub.map_or(n, <[usize]>::len);
        self.n = m;
        self.l.resize(m * m, 0.0);
        // The smallest whole matrices with the size a constant: the same
        // operations, unrolled and without bounds checks.
        match (sub, m) {
            (None, 2) => factor_in(&mut self.l[..4], 2, 2, &a[..4], None),
            (None, 3) => factor_in(&mut self.l[..9], 3, 3, &a[..9], None),
            (None, 4) => factor_in(&mut self.l[..16], 4, 4, &a[..16], None),
            _ => factor_in(&mut self.l, m, n, a, sub),
        }
    }

    /// `x = A⁻¹ b` in place, for one right-hand side of length `n`:
    /// `L y = b` forward, then `Lᵀ x = y` backward.
    #[inline]
    fn solve_slice(&self, b: &mut [f64]) {
        let m = self.n;
        assert_eq!(b.len(), m);
        match m {
            2 => solve_in(&self.l[..4], 2, b),
            3 => solve_in(&self.l[..9], 3, b),
            4 => solve_in(&self.l[..16], 4, b),
            _ => solve_in(&self.l, m, b),
        }
    }

    /// `X = A⁻¹ B` in place, column by column (`B` with `n` rows).
    pub(crate) fn solve_mut<C: Dim>(&self, b: &mut Matrix<f64, Dyn, C, VecStorage<f64, Dyn, C>>) {
        if self.n == 0 {
            return;
        }
        for col in b.as_mut_slice().chunks_exact_mut(self.n) {
            self.solve_slice(col);
        }
    }
}

/// [`CholFactor::factor`] into `l` (`m × m`) of `a` (`n × n`, or its submatrix `sub`).
#[inline(always)]
fn factor_in(l: &mut [f64], m: usize, n: usize, a: &[f64], sub: Option<&[usize]>) -> bool {
    for j in 0..m {
        let (done, rest) = l.split_at_mut(j * m);
        let cj = &mut rest[j..m];
        let src = &a[sub.map_or(j, |s| s[j]) * n..][..n];
        // l_j = a_j − Σ_{k<j} L_jk l_k (rows j..m), each entry summed in
        // ascending k either way: by whole columns (vectorizable) or, on a
        // small matrix, where setting up vector loops (and copying the
        // column first) costs more than they save, entry by entry.
        if m > SMALL_CHOLESKY {
            match sub {
                None => cj.copy_from_slice(&src[j..]),
                Some(s) => cj.iter_mut().zip(&s[j..]).for_each(|(d, &r)| *d = src[r]),
            }
            for ck in done.chunks_exact(m) {
                let ljk = ck[j];
                if ljk != 0.0 {
                    cj.iter_mut().zip(&ck[j..]).for_each(|(d, &lk)| *d -= ljk * lk);
                }
            }
        } else {
            for (i, d) in (j..m).zip(cj.iter_mut()) {
                let mut x = src[sub.map_or(i, |s| s[i])];
                for k in 0..j {
                    let ljk = done[k * m + j];
                    if ljk != 0.0 {
                        x -= ljk * done[k * m + i];
                    }
                }
                *d = x;
            }
        }
        let d = cj[0];
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let s = d.sqrt();
        cj[0] = s;
        cj[1..].iter_mut().for_each(|v| *v /= s);
    }
    true
}

/// [`CholFactor::solve_slice`] with the factor `l` (`m × m`).
#[inline(always)]
fn solve_in(l: &[f64], m: usize, b: &mut [f64]) {
    for j in 0..m {
        let yj = b[j] / l[j * m + j];
        b[j] = yj;
        for i in j + 1..m {
            b[i] -= l[j * m + i] * yj;
        }
    }
    for j in (0..m).rev() {
        let mut x = b[j];
        for i in j + 1..m {
            x -= l[j * m + i] * b[i];
        }
        b[j] = x / l[j * m + j];
    }
}

/// Constants of one flexible link derived from the model once.
#[derive(Debug, Clone)]
struct BeamConsts {
    /// Block-diagonal over the link's fields: `∫ EI N'' N''ᵀ` per bending
    /// plane (eq. 2.5), `∫ GJ L' L'ᵀ` (twist), `∫ EA L' L'ᵀ` (stretch).
    stiffness: DMatrix<f64>,
    /// `∫ γ N Nᵀ` per bending plane (distributed viscous damping), `β K` for twist and stretch.
    damping: DMatrix<f64>,
    /// The nonzero entries of `stiffness` and `damping` as `(row, column, K, C)`
    /// (local indices): stage 4 needs only these.
    elastic: Vec<(usize, usize, f64, f64)>,
    /// Gauss points: station constants and weight [m].
    points: Vec<(StationConsts, f64)>,
    /// Per Gauss point: `(√m_p, √i_p)`, the square roots of its mass
    /// `ρ w_p` and of its section's inertia `i_p w_p` about the axis.
    sqrt_mass: Vec<(f64, f64)>,
    /// The inertia shape integrals, if the link's kinematics are linear in `q`
    /// (no shortening): stage 4 sums its particles in closed form.
    shape: Option<shape_integrals::ShapeIntegrals>,
}

impl BeamConsts {
    fn new(model: &Model, f: usize) -> Self {
        let l = &model.flexible[f];
        let nd = l.n_dof();
        let nb = l.beam.n_dof();
        let mut stiffness = DMatrix::zeros(nd, nd);
        let mut damping = DMatrix::zeros(nd, nd);
        let (k0, m0) = (l.beam.unit_stiffness_matrix(), l.beam.unit_mass_matrix());
        for p in 0..l.bending_planes {
            let o = l.bending_offset(p);
            stiffness.view_mut((o, o), (nb, nb)).copy_from(&(&k0 * l.ei_plane(p)));
            damping.view_mut((o, o), (nb, nb)).copy_from(&(&m0 * l.damping + &k0 * (l.stiffness_damping * l.ei_plane(p))));
        }
        let kl = l.beam.linear_unit_stiffness();
        let n = l.beam.n_linear_dof();
        if let (Some(t), Some(o)) = (l.torsion, l.torsion_offset()) {
            stiffness.view_mut((o, o), (n, n)).copy_from(&(&kl * t.gj));
            damping.view_mut((o, o), (n, n)).copy_from(&(&kl * (t.gj * t.damping)));
        }
        if let (Some(a), Some(o)) = (l.axial, l.axial_offset()) {
            stiffness.view_mut((o, o), (n, n)).copy_from(&(&kl * a.ea));
            damping.view_mut((o, o), (n, n)).copy_from(&(&kl * (a.ea * a.damping)));
        }
        let points: Vec<(StationConsts, f64)> = l.beam.quadrature().into_iter().map(|(x, w)| (StationConsts::new(model, f, x), w)).collect();
        let sqrt_mass = points.iter().map(|(_, w)| ((l.mass_per_length * w).sqrt(), (l.rotary_inertia_per_length * w).sqrt())).collect();
        let shape = shape_integrals::ShapeIntegrals::new(model, f, &points);
        let elastic = (0..nd)
            .flat_map(|r| (0..nd).map(move |c| (r, c)))
            .map(|(r, c)| (r, c, stiffness[(r, c)], damping[(r, c)]))
            .filter(|&(_, _, k, d)| k != 0.0 || d != 0.0)
            .collect();
        BeamConsts { stiffness, damping, elastic, points, sqrt_mass, shape }
    }
}

/// A point or frame fixed in a body: on a flexible link, in the section at
/// its station (it moves with the bent, twisted bone there).
#[derive(Debug, Clone)]
pub struct Anchor {
    /// Body.
    pub body: BodyId,
    /// The section, if the body is a flexible link.
    pub station: Option<StationConsts>,
    /// Offset from the anchor frame's origin (section or body frame), in that frame [m].
    pub offset: Vector3<f64>,
}

/// The equations of motion of one model.
#[derive(Debug, Clone)]
pub struct Dynamics<'m> {
    model: &'m Model,
    /// Joint attachment stations.
    kc: KinConsts,
    /// Per flexible link: model-derived constants.
    beams: Vec<BeamConsts>,
    /// Per body: the coordinates its motion depends on.
    deps: Vec<Vec<usize>>,
    /// Anchors (muscle path points first, then others added by later stages).
    anchors: Vec<Anchor>,
    /// Per anchor: the coordinates its frame depends on.
    anchor_deps: Vec<Vec<usize>>,
    /// Per muscle: the anchors of its path points (empty for polynomial paths).
    muscle_anchors: Vec<Vec<usize>>,
    /// Per muscle: its polynomial moment arms on joint coordinates.
    muscle_arms: Vec<Vec<ArmTerm>>,
    /// Per muscle: its derived constants ([`sinew_muscle::Musculotendon::constants`];
    /// the model is borrowed immutably, so they cannot go stale).
    muscle_consts: Vec<sinew_muscle::MuscleConstants>,
    /// Per body: `Some(i)` if its central inertia is isotropic, `I = i 1` (then
    /// `R I Rᵀ = I` and `ω × I ω = 0` in stage 4).
    isotropic_inertia: Vec<Option<f64>>,
    /// Contact shapes and environment, if any.
    contact: Option<contact::ContactSet>,
    /// Stage 4 sums every beam particle by particle, also on links with
    /// shape integrals ([`Dynamics::set_point_assembly`]).
    point_assembly: bool,
    /// Scratch and last results.
    pub ws: Workspace,
}

/// Breakdown of the mechanical energy [J].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energy {
    /// Kinetic energy of the links, `½ uᵀ M u`.
    pub kinetic: f64,
    /// Gravitational potential, `−Σ m g·r`.
    pub gravity: f64,
    /// Bone strain energy, `½ q_fᵀ K q_f` (paper eq. 2.5 integrated).
    pub bone_strain: f64,
    /// Potential of the passive joint moments (their elastic part).
    pub passive_joint: f64,
    /// Tendon strain energy.
    pub tendon: f64,
    /// Passive fiber elastic energy.
    pub fiber: f64,
    /// Elastic energy stored in the joint-limit stops.
    pub joint_limits: f64,
    /// Elastic energy stored in the contacts, `Σ k δ^{n+1}/(n+1)`.
    pub contact: f64,
    /// Kinetic energy of the muscle masses, `½ M_m ẋ²`.
    pub muscle_kinetic: f64,
}

impl Energy {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.kinetic
            + self.gravity
            + self.bone_strain
            + self.passive_joint
            + self.tendon
            + self.fiber
            + self.joint_limits
            + self.contact
            + self.muscle_kinetic
    }
}

impl<'m> Dynamics<'m> {
    /// Prepare the equations of `model`.
    pub fn new(model: &'m Model) -> Self {
        let n = model.n_coords;
        let beams: Vec<BeamConsts> = (0..model.flexible.len()).map(|f| BeamConsts::new(model, f)).collect();
        let max_nf = model.flexible.iter().map(|l| l.n_dof()).max().unwrap_or(0);
        let deps = dependencies(model);
        let mut anchors = Vec::new();
        let mut muscle_anchors = Vec::with_capacity(model.muscles.len());
        for mu in &model.muscles {
            let ids = mu
                .path_points
                .iter()
                .map(|p| {
                    anchors.push(anchor_of(model, p.body, &p.position));
                    anchors.len() - 1
                })
                .collect();
            muscle_anchors.push(ids);
        }
        let anchor_deps = anchors.iter().map(|a| anchor_dependencies(model, &deps, a)).collect();
        let nm = model.muscles.len();
        let ws = Workspace {
            frames: vec![FrameKin::world(n); model.bodies.len()],
            joint_torque: vec![0.0; model.n_joint_coords],
            muscles: vec![MuscleOutputs::default(); nm],
            muscle_length: vec![0.0; nm],
            muscle_rates: vec![[0.0; 3]; nm],
            anchor_frames: vec![FrameKin::world(n); anchors.len()],
            gen_force: DVector::zeros(n),
            drive_force: Vec::new(),
            contacts: Vec::new(),
            mass: DMatrix::zeros(n, n),
            forcing: DVector::zeros(n),
            udot: DVector::zeros(n),
            chol: None,
            forcing_body: DVector::zeros(n),
            ud: DVector::zeros(n),
            free: Vec::with_capacity(n),
            bf: DVector::zeros(0),
            cache: EvalCache::default(),
            parts: Vec::with_capacity(n),
            agg: Vec::with_capacity(max_nf),
            ybuf: vec![0.0; model.n_states()],
            shortening: kinematics::Shortening::new(model),
            six_b: Vec::with_capacity(n),
            six_c: Vec::with_capacity(n),
            point_v: Vec::with_capacity(n),
            point_w: Vec::with_capacity(n),
            point_idx: Vec::with_capacity(n),
            jac_dydt: Vec::new(),
            jac_force: DMatrix::zeros(0, 0),
            jac_rho: Vec::new(),
            jac_y: Vec::new(),
            jac_f: Vec::new(),
        };
        let muscle_consts = model.muscles.iter().map(|mu| mu.mtu.constants()).collect();
        let isotropic_inertia = model
            .bodies
            .iter()
            .map(|b| {
                let i = &b.inertia;
                (i.m12 == 0.0 && i.m13 == 0.0 && i.m21 == 0.0 && i.m23 == 0.0 && i.m31 == 0.0 && i.m32 == 0.0 && i.m11 == i.m22 && i.m11 == i.m33).then_some(i.m11)
            })
            .collect();
        let muscle_arms = (0..nm).map(|i| ArmTerm::of_muscle(model, i)).collect();
        Dynamics { model, kc: KinConsts::new(model), beams, deps, anchors, anchor_deps, muscle_anchors, muscle_arms, muscle_consts, isotropic_inertia, contact: None, point_assembly: false, ws }
    }

    /// Stage 4 by Gauss points on every flexible link (`true`), or, the
    /// default (`false`), by inertia shape integrals on the links whose
    /// kinematics are linear in `q` (no geometric stiffening). Both give the
    /// same `(M, f)` up to round-off; for tests and measurements.
    #[doc(hidden)]
    pub fn set_point_assembly(&mut self, on: bool) {
        self.point_assembly = on;
        self.ws.cache.invalidate();
    }

    /// [`Dynamics::new`] with a static environment the links' collision shapes
    /// touch (stage 3, [`contact`]).
    pub fn with_environment(model: &'m Model, env: Vec<sinew_contact::EnvObject>) -> Result<Self, contact::ContactSetupError> {
        let mut d = Dynamics::new(model);
        let set = contact::build(model, &d.deps, &mut d.anchors, env)?;
        d.anchor_deps = d.anchors.iter().map(|a| anchor_dependencies(model, &d.deps, a)).collect();
        d.ws.anchor_frames = vec![FrameKin::world(model.n_coords); d.anchors.len()];
        d.contact = Some(set);
        Ok(d)
    }

    /// The contact shapes and environment, if any.
    pub fn contact_set(&self) -> Option<&contact::ContactSet> {
        self.contact.as_ref()
    }

    /// Stage 3, `frames ⇒ contact forces`: pose every collision shape, find
    /// the penetrating pairs and their contact manifolds (several points per
    /// pair), and add each point's contact force `F` (normal and friction
    /// from that point's depth and velocity) at its point `p` to the
    /// generalized forces, `Q_r += V_p,r · F`.
    pub fn fwd_contact(&mut self) -> Result<(), DynamicsError> {
        let Some(mut set) = self.contact.take() else {
            self.ws.contacts.clear();
            return Ok(());
        };
        for (i, &a) in set.anchor.iter().enumerate() {
            let f = self.anchor_frame(a);
            set.poses[i] = contact::pose(&f.pos, &f.rot, &self.anchors[a].offset, &set.rot[i]);
        }
        let mut points = std::mem::take(&mut set.points);
        let found = set.world.detect(&set.poses, &mut points).map_err(|e| DynamicsError::Contact(e.to_string()));
        let mut gf = std::mem::replace(&mut self.ws.gen_force, DVector::zeros(0));
        self.ws.contacts.clear();
        if found.is_ok() {
            for c in &points {
                let a = set.anchor[c.shape];
                let fr = self.anchor_frame(a);
                let v = fr.vel + fr.omega.cross(&(c.point - fr.pos));
                let Some(params) = set.world.params(c.object) else { continue };
                let cf = sinew_contact::contact_force(params, c.depth, &v, &c.normal);
                apply_point_force(fr, &self.anchor_deps[a], &c.point, &cf.total, gf.as_mut_slice());
                self.ws.contacts.push(contact::ContactRecord {
                    shape: c.shape,
                    object: c.object,
                    point: c.point,
                    normal: c.normal,
                    depth: c.depth,
                    normal_force: cf.normal,
                    force: cf.total,
                });
            }
        }
        self.ws.gen_force = gf;
        set.points = points;
        self.contact = Some(set);
        found
    }

    /// Stage 3 at an unchanged `(q, u)`: the contacts found last time apply
    /// their forces again (same order, so bitwise the same generalized forces).
    fn reapply_contacts(&mut self) {
        let Some(set) = &self.contact else { return };
        let mut gf = std::mem::replace(&mut self.ws.gen_force, DVector::zeros(0));
        for c in &self.ws.contacts {
            let a = set.anchor[c.shape];
            apply_point_force(self.anchor_frame(a), &self.anchor_deps[a], &c.point, &c.force, gf.as_mut_slice());
        }
        self.ws.gen_force = gf;
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Split `y` into `(q, u, muscle states)`.
    pub fn split<'y>(&self, y: &'y [f64]) -> (&'y [f64], &'y [f64], &'y [f64]) {
        let n = self.model.n_coords;
        (&y[..n], &y[n..2 * n], &y[2 * n..])
    }

    /// Full evaluation: `dy/dt = F(t, y)` (all stages in order). Stages whose
    /// inputs are bitwise unchanged since the last successful call are reused
    /// (see `EvalCache`): the result is exactly that of a fresh evaluation.
    pub fn derivatives(&mut self, y: &[f64], inputs: Inputs<'_>, dydt: &mut [f64]) -> Result<(), DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() || dydt.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len().min(dydt.len()) });
        }
        let n = m.n_coords;
        let mut ybuf = std::mem::take(&mut self.ws.ybuf);
        let y = if inputs.prescribed.is_empty() {
            y
        } else {
            ybuf.clear();
            ybuf.extend_from_slice(y);
            for p in inputs.prescribed {
                ybuf[p.coord] = p.q;
                ybuf[n + p.coord] = p.u;
            }
            &ybuf[..]
        };
        let result = self.evaluate(y, inputs);
        if result.is_ok() {
            let (_, u, _) = self.split(y);
            copy_small(&mut dydt[..n], u);
            copy_small(&mut dydt[n..2 * n], self.ws.udot.as_slice());
            for (i, r) in self.ws.muscle_rates.iter().enumerate() {
                dydt[2 * n + 3 * i..2 * n + 3 * i + 3].copy_from_slice(r);
            }
        }
        self.ws.ybuf = ybuf;
        result
    }

    fn evaluate(&mut self, y: &[f64], inputs: Inputs<'_>) -> Result<(), DynamicsError> {
        let (q, u, ms) = self.split(y);
        let c = &mut self.ws.cache;
        // `c.q`, `c.u` take the new state now; they count only where the flags say so.
        let same_q = same_bits_take(&mut c.q, q) && c.q_valid;
        let same_qu = same_bits_take(&mut c.u, u) && same_q && c.qu_valid;
        // Whatever is recomputed below is invalid until the evaluation succeeds.
        c.qu_valid &= same_qu;
        c.q_valid &= same_q;
        if !same_qu {
            self.kinematics(q, u);
        }
        self.fwd_actuation(q, u, ms, inputs)?;
        if same_qu {
            self.reapply_contacts();
        } else {
            self.fwd_contact()?;
            self.assemble_body(q, u, !same_q);
        }
        self.add_applied(same_qu);
        self.acceleration(inputs.prescribed, same_q)?;
        let c = &mut self.ws.cache;
        c.q_valid = true;
        c.qu_valid = true;
        Ok(())
    }

    /// Stage 1, `(q, u) ⇒ frames`: every body frame, then every anchor's
    /// section frame on a flexible link ([`kinematics::fwd_kinematics`]).
    pub fn fwd_kinematics(&mut self, q: &[f64], u: &[f64]) {
        self.ws.cache.invalidate();
        self.kinematics(q, u);
    }

    fn kinematics(&mut self, q: &[f64], u: &[f64]) {
        let m = self.model;
        let ws = &mut self.ws;
        kinematics::fwd_kinematics(m, &self.kc, q, u, &mut ws.frames, &mut ws.parts, &mut ws.shortening);
        for (a, fr) in self.anchors.iter().zip(ws.anchor_frames.iter_mut()) {
            if let Some(sc) = &a.station {
                fr.copy_from(&ws.frames[a.body]);
                kinematics::apply_section(m, sc, q, u, &ws.shortening, fr, &self.deps[a.body], &mut ws.parts);
            }
        }
    }

    /// The frame anchor `i` is fixed in (after stage 1).
    fn anchor_frame(&self, i: usize) -> &FrameKin {
        let a = &self.anchors[i];
        if a.station.is_some() { &self.ws.anchor_frames[i] } else { &self.ws.frames[a.body] }
    }

    /// Musculotendon length of muscle `i` at `q`, after stage 1 for a
    /// geometric path: `l_mt(0) − Σ_j ∫_0^{q_j} r_j` or `Σ_k |p_{k+1} − p_k|` [m].
    fn path_length(&self, i: usize, q: &[f64]) -> f64 {
        let ids = &self.muscle_anchors[i];
        if ids.is_empty() {
            polynomial_length(self.model, i, q)
        } else {
            ids.windows(2).map(|w| (self.anchor_position(w[1]) - self.anchor_position(w[0])).norm()).sum()
        }
    }

    /// The point forces of muscle `i`'s geometric path at tension `ft`, each
    /// handed to `apply(anchor, force)`: at every via point `F_t (ê_k − ê_{k−1})`,
    /// with `ê_k` the unit vector to the next point (each point pulled toward
    /// its neighbours).
    fn path_forces(&self, i: usize, ft: f64, mut apply: impl FnMut(usize, Vector3<f64>)) {
        let ids = &self.muscle_anchors[i];
        let mut prev = Vector3::zeros();
        for (k, &a) in ids.iter().enumerate() {
            let next = match ids.get(k + 1) {
                Some(&b) => (self.anchor_position(b) - self.anchor_position(a)).try_normalize(0.0).unwrap_or_else(Vector3::zeros),
                None => Vector3::zeros(),
            };
            apply(a, ft * (next - prev));
            prev = next;
        }
    }

    /// World position of anchor `i` (after stage 1) [m].
    pub fn anchor_position(&self, i: usize) -> Vector3<f64> {
        let f = self.anchor_frame(i);
        f.pos + f.rot * self.anchors[i].offset
    }

    /// Stage 2, `(q, u, muscle states, excitation) ⇒ (joint_torque, gen_force, muscle outputs, muscle rates)`.
    ///
    /// Musculotendon length from the moment-arm polynomials,
    /// `l_mt = l_mt(0) − Σ_j ∫_0^{q_j} r_j` (Pigeon et al. 1996 form), with
    /// joint torque `Σ_i r_i F_t,i`; or from a geometric path,
    /// `l_mt = Σ_k |p_{k+1} − p_k|`, whose tension acts on every speed as
    /// `Q_r = −F_t ∂l_mt/∂q_r = Σ_k V_{k,r} · F_t (ê_k − ê_{k−1})` (each via
    /// point pulled toward its neighbours). Hill dynamics eqs. 1.1–1.3, the
    /// passive moments `M_p(θ, θ̇)` (eq. 2.14), the joint-limit stops and any
    /// input torques.
    pub fn fwd_actuation(&mut self, q: &[f64], u: &[f64], ms: &[f64], inputs: Inputs<'_>) -> Result<(), DynamicsError> {
        let m = self.model;
        let mut tau = std::mem::take(&mut self.ws.joint_torque);
        let mut gf = std::mem::replace(&mut self.ws.gen_force, DVector::zeros(0));
        zero_small(&mut tau);
        zero_small(gf.as_mut_slice());
        for (t, x) in tau.iter_mut().zip(inputs.joint_torques) {
            *t += x;
        }
        let mut result = Ok(());
        // The per-muscle outputs, out of the workspace while the paths read the frames.
        let mut lengths = std::mem::take(&mut self.ws.muscle_length);
        let mut rates_out = std::mem::take(&mut self.ws.muscle_rates);
        let mut outputs = std::mem::take(&mut self.ws.muscles);
        let per_muscle = m.muscles.iter().zip(&self.muscle_anchors).zip(&self.muscle_consts).zip(ms.chunks_exact(3));
        let slots = lengths.iter_mut().zip(rates_out.iter_mut()).zip(outputs.iter_mut());
        for (i, ((((mu, anchors), consts), st), ((len_slot, rate_slot), out_slot))) in per_muscle.zip(slots).enumerate() {
            let geometric = !anchors.is_empty();
            let mut arms = [0.0; KEPT_ARMS];
            let terms = &self.muscle_arms[i][..];
            let l_mt = if geometric { self.path_length(i, q) } else { polynomial_length_and_arms(mu.length_at_zero, terms, q, &mut arms) };
            let exc = inputs.excitations.get(i).copied().unwrap_or(0.0);
            let state = [st[0], st[1], st[2]];
            let ft = match mu.mtu.derivatives_with(consts, exc, state, l_mt) {
                Ok((rates, out)) => {
                    *len_slot = l_mt;
                    *rate_slot = rates;
                    *out_slot = out;
                    out.tendon_force
                }
                Err(source) => {
                    result = Err(DynamicsError::Muscle { name: mu.name.clone(), source });
                    break;
                }
            };
            if !geometric {
                for (k, t) in terms.iter().enumerate() {
                    let r = arms.get(k).copied().unwrap_or_else(|| t.integral_and_arm(q).1);
                    tau[t.coord] += r * ft;
                }
            } else if ft != 0.0 {
                self.path_forces(i, ft, |a, f| {
                    apply_point_force(self.anchor_frame(a), &self.anchor_deps[a], &self.anchor_position(a), &f, gf.as_mut_slice());
                });
            }
        }
        for p in &m.passive_moments {
            if let Some(c) = m.joints[p.joint].coord {
                tau[c] += p.law.moment(q[c], u[c]);
            }
        }
        if let Some(law) = &m.joint_limits {
            for j in &m.joints {
                if let (Some(c), Some((lo, hi))) = (j.coord, j.limits) {
                    tau[c] += limit_force(law, q[c], u[c], lo, hi);
                }
            }
        }
        self.ws.muscle_length = lengths;
        self.ws.muscle_rates = rates_out;
        self.ws.muscles = outputs;
        self.ws.joint_torque = tau;
        self.ws.gen_force = gf;
        result
    }

    /// Stage 4, `frames ⇒ (M, f)`: Kane's equations `F_r + F_r* = 0` for every
    /// generalized speed, summed over the rigid bodies (mass, inertia) and over
    /// the Gauss points of each beam (exact for the Hermite mass terms; each
    /// point a particle on the deformed axis, plus its section's inertia
    /// `i_p w` about the axis when given; on a link without geometric
    /// stiffening the particles' sums in closed form by the inertia shape
    /// integrals of the same quadrature, `shape_integrals`), plus the beam's elastic and damping
    /// generalized forces `−K q_f − C u_f` (weak form of eqs. 2.6–2.9), the
    /// joint torques of stage 2 and the path and contact forces.
    ///
    /// With `mass == false` only `f` is assembled and `M` is left untouched
    /// (for a new `u` at an unchanged `q`); `f` is then bitwise the same as
    /// with `mass == true` (the same operations in the same order).
    pub fn fwd_assemble(&mut self, q: &[f64], u: &[f64], mass: bool) {
        self.ws.cache.invalidate();
        self.assemble_body(q, u, mass);
        self.add_applied(false);
    }

    /// Stage 4's own terms: `M` (if `mass`) and the inertia, gravity, elastic
    /// and damping forcing, into `mass` and `forcing_body`.
    fn assemble_body(&mut self, q: &[f64], u: &[f64], mass: bool) {
        let m = self.model;
        let ws = &mut self.ws;
        if mass {
            zero_small(ws.mass.as_mut_slice());
        }
        zero_small(ws.forcing.as_mut_slice());
        let g = m.gravity;
        let n = m.n_coords;
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &ws.frames[k];
            let deps = &self.deps[k];
            if deps.is_empty() && body.flexible.is_none() {
                continue; // fixed to the world: no partial velocities
            }
            if body.mass > 0.0 && !deps.is_empty() {
                // Centre of mass: V_c = V + Ω × ρ, ã_c = ã + α̃ × ρ + ω × (ω × ρ);
                // f_r += V_c,r·m(g − ã_c) − Ω_r·(I α̃ + ω × I ω),
                // M_rc += [V_c; Ω]_r · [m V_c; I Ω]_c.
                // A body whose frame origin is its centre of mass (ρ = 0) or whose
                // central inertia is isotropic (I = i 1, R I Rᵀ = I, ω × I ω = 0)
                // skips those terms.
                let at_com = body.com == Vector3::zeros();
                let rho = if at_com { Vector3::zeros() } else { fr.rot * body.com };
                let acc = if at_com { fr.acc_rem } else { fr.acc_rem + fr.alpha_rem.cross(&rho) + fr.omega.cross(&fr.omega.cross(&rho)) };
                let force = body.mass * (g - acc);
                let iso = self.isotropic_inertia[k];
                let inertia = if iso.is_some() { Matrix3::zeros() } else { fr.rot * body.inertia * fr.rot.transpose() };
                let times_inertia = |w: &Vector3<f64>| iso.map_or_else(|| inertia * w, |i| i * w);
                let torque = match iso {
                    Some(i) => -(i * fr.alpha_rem),
                    None => -(inertia * fr.alpha_rem + fr.omega.cross(&(inertia * fr.omega))),
                };
                ws.six_b.clear();
                ws.six_c.clear();
                for &c in deps {
                    let w = col(&fr.omega_partial, c);
                    let v = if at_com { col(&fr.vel_partial, c) } else { col(&fr.vel_partial, c) + w.cross(&rho) };
                    ws.forcing[c] += v.dot(&force);
                    ws.forcing[c] += w.dot(&torque);
                    if mass {
                        ws.six_b.push(six(&v, &w));
                        ws.six_c.push(six(&(body.mass * v), &times_inertia(&w)));
                    }
                }
                if mass {
                    add_sym_pairs(&mut ws.mass, deps, &ws.six_b, &ws.six_c);
                }
            }
            if let Some(f) = body.flexible {
                let link = &m.flexible[f];
                let bc = &self.beams[f];
                let o = link.coord_offset;
                let nf = link.n_dof();
                let rt = fr.rot.transpose();
                // The carrier's speeds see the Gauss points as one deformed rigid
                // cloud: Σ m = m, Σ m r = S, Σ m (|r|²1 − r rᵀ) = J, Σ F, Σ r × F
                // (+ the sections' inertia). The link's own speeds are summed point
                // by point over the partials each point has, or, with kinematics
                // linear in q, all particles at once by the shape integrals (the
                // sections' inertia still point by point: their rotation is not
                // linear). All in the body frame (the products are rotation
                // invariant): ω_b = Rᵀ ω, α_b = Rᵀ α̃, a_b = Rᵀ (g − ã), and the
                // carrier's partials Rᵀ V_r, Rᵀ Ω_r.
                let shape = if self.point_assembly { None } else { bc.shape.as_ref() };
                let (omega, alpha, a) = (rt * fr.omega, rt * fr.alpha_rem, rt * (g - fr.acc_rem));
                let mut mtot = 0.0;
                let mut s1 = Vector3::zeros();
                let mut jm = Matrix3::zeros();
                let mut ftot = Vector3::zeros();
                let mut mom = Vector3::zeros();
                ws.agg.clear();
                ws.agg.resize(nf, [0.0; 6]);
                if let Some(sh) = shape {
                    let cloud = sh.evaluate(q, u, &omega, &alpha, &a, ws.forcing.as_mut_slice(), mass.then_some(&mut ws.agg[..]));
                    ftot = cloud.force;
                    mom = cloud.moment;
                    if mass {
                        mtot = sh.mass();
                        s1 = cloud.s;
                        jm = cloud.j;
                        sh.add_own_mass(&mut ws.mass);
                    }
                }
                let points = if shape.is_none() || link.rotary_inertia_per_length > 0.0 { &bc.points[..] } else { &[] };
                for ((sc, wq), &(sm, si)) in points.iter().zip(&bc.sqrt_mass) {
                    if shape.is_none() {
                        let sp = kinematics::section_point(m, sc, q, u, &ws.shortening, &mut ws.parts);
                        let pm = link.mass_per_length * wq;
                        // Beam particle at p (body frame), V_i = R (Rᵀ V + Rᵀ Ω × p + ∂ṗ/∂u_i),
                        // F = m (a_b − α_b × p − ω_b × (ω_b × p) − 2 ω_b × ṗ − p̈).
                        let r = sp.pos;
                        let acc = alpha.cross(&r) + omega.cross(&omega.cross(&r)) + 2.0 * omega.cross(&sp.vel) + sp.acc;
                        let force: Vector3<f64> = pm * (a - acc);
                        ftot += force;
                        mom += r.cross(&force);
                        // Own forcing: f_g += v_g·F.
                        for (gi, v) in &ws.parts {
                            ws.forcing[*gi] += v.dot(&force);
                        }
                        if mass {
                            mtot += pm;
                            s1 += pm * r;
                            jm += pm * (Matrix3::identity() * r.norm_squared() - r * r.transpose());
                            // Own × own: m v_g·v_h; carrier coupling Σ m v_g, Σ m p × v_g.
                            ws.point_v.clear();
                            ws.point_idx.clear();
                            for (gi, v) in &ws.parts {
                                ws.point_v.push((sm * v).into());
                                ws.point_idx.push(*gi);
                                let a = &mut ws.agg[gi - o];
                                let (mv, pv) = (pm * v, pm * r.cross(v));
                                for k in 0..3 {
                                    a[k] += mv[k];
                                    a[3 + k] += pv[k];
                                }
                            }
                            add_sym_pairs(&mut ws.mass, &ws.point_idx, &ws.point_v, &ws.point_v);
                        }
                    }
                    if link.rotary_inertia_per_length > 0.0 {
                        // The section as a thin rigid slice with inertia i_p w about its
                        // axis e: rank one, I = i e eᵀ; W_g its partial angular velocities
                        // (e = R_s e_a needs no twist rotation). World frame, e_b = Rᵀ e.
                        let mut sr = kinematics::SectionRotation { rot: fr.rot, omega: fr.omega, alpha_rem: fr.alpha_rem };
                        kinematics::section_rotation(m, sc, q, u, &mut sr, &mut ws.parts, false);
                        let e = sr.rot * link.axis.into_inner();
                        let ip = link.rotary_inertia_per_length * wq;
                        let inertia = ip * e * e.transpose();
                        let torque = -(inertia * sr.alpha_rem + sr.omega.cross(&(inertia * sr.omega)));
                        mom += rt * torque;
                        for (gr, wr) in &ws.parts {
                            ws.forcing[*gr] += wr.dot(&torque);
                        }
                        if mass {
                            let eb = rt * e;
                            jm += ip * eb * eb.transpose();
                            // Own × own: i (e·W_g)(e·W_h); carrier coupling Rᵀ I W_g = i (e·W_g) e_b.
                            ws.point_w.clear();
                            ws.point_idx.clear();
                            for (gr, wr) in &ws.parts {
                                let ew = e.dot(wr);
                                ws.point_w.push([si * ew]);
                                ws.point_idx.push(*gr);
                                let a = &mut ws.agg[gr - o];
                                for k in 0..3 {
                                    a[3 + k] += ip * ew * eb[k];
                                }
                            }
                            add_sym_pairs(&mut ws.mass, &ws.point_idx, &ws.point_w, &ws.point_w);
                        }
                    }
                }
                // Carrier forcing: V_r·Σ F + Ω_r·Σ (r × F + torques), body frame.
                ws.six_b.clear();
                for &rr in deps {
                    let (v, w) = (rt * col(&fr.vel_partial, rr), rt * col(&fr.omega_partial, rr));
                    ws.forcing[rr] += v.dot(&ftot) + w.dot(&mom);
                    if mass {
                        ws.six_b.push(six(&v, &w));
                    }
                }
                if mass {
                    // Carrier × carrier: [V; Ω]_r · [m V + Ω × S; S × V + J Ω]_c, that is
                    // Σ m (V_r + Ω_r × r)·(V_c + Ω_c × r) + Ω_rᵀ Σ I Ω_c.
                    ws.six_c.clear();
                    for b in &ws.six_b {
                        let (v, w) = (Vector3::new(b[0], b[1], b[2]), Vector3::new(b[3], b[4], b[5]));
                        ws.six_c.push(six(&(mtot * v + w.cross(&s1)), &(s1.cross(&v) + jm * w)));
                    }
                    add_sym_pairs(&mut ws.mass, deps, &ws.six_b, &ws.six_c);
                    // Carrier × own: [V; Ω]_r · [Σ m v_g; Σ (m p × v_g) + I W_g] (body frame).
                    add_cross_pairs(&mut ws.mass, deps, &ws.six_b, o, &ws.agg);
                }
                // Elastic and damping forces −K q_f − C u_f (their nonzero entries).
                let fs = ws.forcing.as_mut_slice();
                for &(r, c, k, d) in &bc.elastic {
                    fs[o + r] -= k * q[o + c] + d * u[o + c];
                }
            }
        }
        if mass {
            // Only the upper triangle was accumulated: mirror it.
            let ms = ws.mass.as_mut_slice();
            match n {
                2 => mirror_upper(&mut ms[..4], 2),
                3 => mirror_upper(&mut ms[..9], 3),
                _ => mirror_upper(ms, n),
            }
        }
        copy_small(ws.forcing_body.as_mut_slice(), ws.forcing.as_slice());
    }

    /// `f = f_body + τ + Q`: the joint torques of stage 2, the path and contact forces.
    /// `restore`: `f` no longer holds `f_body` (it does right after stage 4).
    fn add_applied(&mut self, restore: bool) {
        let ws = &mut self.ws;
        let f = ws.forcing.as_mut_slice();
        if restore {
            copy_small(f, ws.forcing_body.as_slice());
        }
        for (f, t) in f.iter_mut().zip(&ws.joint_torque) {
            *f += t;
        }
        for (f, q) in f.iter_mut().zip(ws.gen_force.as_slice()) {
            *f += q;
        }
    }

    /// Stage 5, `(M, f) ⇒ u̇ = M⁻¹ f` (Cholesky; `M` is symmetric positive
    /// definite). With prescribed coordinates `d`, the free speeds solve
    /// `M_ff u̇_f = f_f − M_fd u̇_d` and the generalized force the drive must
    /// supply is `M_d· u̇ − f_d` (stored in `drive_force`).
    pub fn fwd_acceleration(&mut self, prescribed: &[Prescribed]) -> Result<(), DynamicsError> {
        self.ws.cache.invalidate();
        self.acceleration(prescribed, false)
    }

    /// Stage 5; `reuse`: `M` is unchanged since the factor in `chol` was made
    /// (it is reused if it was made for the same driven set).
    fn acceleration(&mut self, prescribed: &[Prescribed], reuse: bool) -> Result<(), DynamicsError> {
        let n = self.model.n_coords;
        let ws = &mut self.ws;
        let same_set = ws.cache.driven.len() == prescribed.len() && ws.cache.driven.iter().zip(prescribed).all(|(&c, p)| c == p.coord);
        let reuse = reuse && same_set && ws.chol.is_some();
        if !reuse {
            ws.cache.driven.clear();
            ws.cache.driven.extend(prescribed.iter().map(|p| p.coord));
            // Factor into the storage held in the workspace (no allocation).
            let mut chol = ws.chol.take().unwrap_or_default();
            let ok = if prescribed.is_empty() {
                chol.factor(n, ws.mass.as_slice(), None)
            } else {
                ws.free.clear();
                ws.free.extend((0..n).filter(|&c| !prescribed.iter().any(|p| p.coord == c)));
                chol.factor(n, ws.mass.as_slice(), Some(&ws.free))
            };
            if !ok {
                return Err(DynamicsError::SingularMassMatrix);
            }
            ws.chol = Some(chol);
        }
        let chol = ws.chol.as_ref().expect("factored above");
        if prescribed.is_empty() {
            ws.drive_force.clear();
            copy_small(ws.udot.as_mut_slice(), ws.forcing.as_slice());
            chol.solve_mut(&mut ws.udot);
            return Ok(());
        }
        // M_ff u̇_f = f_f − M_fd u̇_d (only the driven columns of M), then the
        // drive forces M_d· u̇ − f_d (only the driven rows).
        let ms = ws.mass.as_slice();
        ws.bf.resize_vertically_mut(ws.free.len(), 0.0);
        for (b, &r) in ws.bf.iter_mut().zip(&ws.free) {
            *b = ws.forcing[r];
        }
        for p in prescribed {
            let col = &ms[p.coord * n..(p.coord + 1) * n];
            for (b, &r) in ws.bf.iter_mut().zip(&ws.free) {
                *b -= col[r] * p.udot;
            }
        }
        chol.solve_mut(&mut ws.bf);
        ws.ud.fill(0.0);
        for p in prescribed {
            ws.ud[p.coord] = p.udot;
        }
        for (&b, &r) in ws.bf.iter().zip(&ws.free) {
            ws.ud[r] = b;
        }
        ws.drive_force.clear();
        for p in prescribed {
            // M is symmetric: row d is column d.
            let col = &ms[p.coord * n..(p.coord + 1) * n];
            let md_ud: f64 = col.iter().zip(ws.ud.iter()).map(|(m, v)| m * v).sum();
            ws.drive_force.push(md_ud - ws.forcing[p.coord]);
        }
        ws.udot.copy_from(&ws.ud);
        Ok(())
    }

    /// Assemble `M(q)` and `f(q, u)` at a state without solving (for tests and
    /// linearization).
    pub fn mass_and_forcing(&mut self, y: &[f64], inputs: Inputs<'_>) -> Result<(DMatrix<f64>, DVector<f64>), DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len() });
        }
        let (q, u, ms) = self.split(y);
        self.fwd_kinematics(q, u);
        self.fwd_actuation(q, u, ms, inputs)?;
        self.fwd_contact()?;
        self.fwd_assemble(q, u, true);
        Ok((self.ws.mass.clone(), self.ws.forcing.clone()))
    }

    /// Mechanical energy breakdown at `y` (runs the kinematics, actuation and assembly first).
    pub fn energy(&mut self, y: &[f64]) -> Result<Energy, DynamicsError> {
        self.mass_and_forcing(y, Inputs::default())?;
        self.energy_after_evaluation(y)
    }

    /// Joint reaction loads, after [`Dynamics::derivatives`] at the same `y`:
    /// for every joint, the force `F` and the moment `M` about the joint origin
    /// that the parent exerts on the child's subtree, world frame [N, N m],
    /// by d'Alembert over the subtree: `F = Σ m (a − g)`,
    /// `M = Σ (r − p_j) × m (a − g) + Σ (I α + ω × I ω)` over every mass
    /// element (rigid bodies and beam Gauss points) below the joint, with
    /// `a = V u̇ + ã`, `α = Ω u̇ + α̃`, minus the path and contact forces
    /// acting on the subtree. The moment includes the actuation about
    /// the joint axis (polynomial-path muscles and passive moments act as
    /// joint torques here); the constraint moment proper is `M − τ_j a_j`.
    pub fn joint_reactions(&self, y: &[f64]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
        let m = self.model;
        let (q, u, _) = self.split(y);
        let udot = &self.ws.udot;
        let g = m.gravity;
        let mut out = vec![(Vector3::zeros(), Vector3::zeros()); m.joints.len()];
        let mut parts = Vec::new();
        let mut scratch = self.ws.frames[0].clone();
        let all: Vec<usize> = (0..m.n_coords).collect();
        // Ancestor joints of every body (each mass element loads all of them).
        let ancestors = |mut b: usize| {
            let mut v = Vec::new();
            while let Some(j) = m.bodies[b].parent_joint {
                v.push(j);
                b = m.joints[j].parent;
            }
            v
        };
        let times = |mat: &Matrix3xX<f64>| -> Vector3<f64> { (0..mat.ncols()).fold(Vector3::zeros(), |acc, c| acc + col(mat, c) * udot[c]) };
        let load = |out: &mut Vec<(Vector3<f64>, Vector3<f64>)>, joints: &[usize], r: Vector3<f64>, f: Vector3<f64>, spin: Vector3<f64>| {
            for &j in joints {
                let p = self.ws.frames[m.joints[j].child].pos;
                out[j].0 += f;
                out[j].1 += (r - p).cross(&f) + spin;
            }
        };
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &self.ws.frames[k];
            let joints = ancestors(k);
            if joints.is_empty() {
                continue;
            }
            let (v_udot, w_udot) = (times(&fr.vel_partial), times(&fr.omega_partial));
            let alpha = w_udot + fr.alpha_rem;
            if body.mass > 0.0 {
                let rho = fr.rot * body.com;
                let acc = v_udot + w_udot.cross(&rho) + fr.point_remainder(&rho, &Vector3::zeros());
                let f = body.mass * (acc - g);
                let inertia = fr.rot * body.inertia * fr.rot.transpose();
                let spin = inertia * alpha + fr.omega.cross(&(inertia * fr.omega));
                load(&mut out, &joints, fr.pos + rho, f, spin);
            }
            if let Some(fl) = body.flexible {
                let link = &m.flexible[fl];
                for (sc, wq) in &self.beams[fl].points {
                    let sp = kinematics::section_point(m, sc, q, u, &self.ws.shortening, &mut parts);
                    let rr = fr.rot * sp.pos;
                    let rel: Vector3<f64> = parts.iter().fold(Vector3::zeros(), |acc, (gi, v)| acc + fr.rot * v * udot[*gi]);
                    let acc = v_udot + w_udot.cross(&rr) + fr.point_remainder(&rr, &(fr.rot * sp.vel)) + fr.rot * sp.acc + rel;
                    let f = link.mass_per_length * wq * (acc - g);
                    let mut spin = Vector3::zeros();
                    if link.rotary_inertia_per_length > 0.0 {
                        scratch.copy_from(fr);
                        kinematics::apply_section(m, sc, q, u, &self.ws.shortening, &mut scratch, &all, &mut parts);
                        let e = scratch.rot * link.axis.into_inner();
                        let inertia = link.rotary_inertia_per_length * wq * e * e.transpose();
                        let alpha_s = times(&scratch.omega_partial) + scratch.alpha_rem;
                        spin = inertia * alpha_s + scratch.omega.cross(&(inertia * scratch.omega));
                    }
                    load(&mut out, &joints, fr.pos + rr, f, spin);
                }
            }
        }
        // External point loads (muscle paths) on anchors: subtract, they are not the parent's.
        for i in 0..m.muscles.len() {
            if self.muscle_anchors[i].is_empty() {
                continue;
            }
            self.path_forces(i, self.ws.muscles[i].tendon_force, |a, f| {
                load(&mut out, &ancestors(self.anchors[a].body), self.anchor_position(a), -f, Vector3::zeros());
            });
        }
        if let Some(set) = &self.contact {
            for c in &self.ws.contacts {
                let body = self.anchors[set.anchor[c.shape]].body;
                load(&mut out, &ancestors(body), c.point, -c.force, Vector3::zeros());
            }
        }
        out
    }

    /// Mechanical energy breakdown at `y`, reusing the workspace of the last
    /// evaluation at this same `y` ([`Dynamics::derivatives`] or
    /// [`Dynamics::mass_and_forcing`]): `½ uᵀ M u`, `−Σ m g·r`, `½ q_fᵀ K q_f`,
    /// the passive-moment and joint-stop potentials and the muscles' elastic
    /// and kinetic energies.
    pub fn energy_after_evaluation(&self, y: &[f64]) -> Result<Energy, DynamicsError> {
        let m = self.model;
        if y.len() != m.n_states() {
            return Err(DynamicsError::StateLength { expected: m.n_states(), found: y.len() });
        }
        let (q, u, ms) = self.split(y);
        let ud = DVectorView::from_slice(u, u.len());
        let mut e = Energy { kinetic: 0.5 * ud.dot(&(&self.ws.mass * ud)), ..Energy::default() };
        let g = m.gravity;
        let mut parts = Vec::new();
        for (k, body) in m.bodies.iter().enumerate() {
            let fr = &self.ws.frames[k];
            if body.mass > 0.0 {
                e.gravity -= body.mass * g.dot(&(fr.pos + fr.rot * body.com));
            }
            if let Some(f) = body.flexible {
                let link = &m.flexible[f];
                for (sc, wq) in &self.beams[f].points {
                    let sp = kinematics::section_point(m, sc, q, u, &self.ws.shortening, &mut parts);
                    let r = fr.pos + fr.rot * sp.pos;
                    e.gravity -= link.mass_per_length * wq * g.dot(&r);
                }
                let o = link.coord_offset;
                let nf = link.n_dof();
                let qv = DVectorView::from_slice(&q[o..o + nf], nf);
                e.bone_strain += 0.5 * qv.dot(&(&self.beams[f].stiffness * qv));
            }
        }
        for p in &m.passive_moments {
            if let Some(c) = m.joints[p.joint].coord {
                e.passive_joint += p.law.potential(q[c]);
            }
        }
        if let Some(law) = &m.joint_limits {
            for j in &m.joints {
                if let (Some(c), Some((lo, hi))) = (j.coord, j.limits) {
                    let d = (lo - q[c]).max(q[c] - hi).max(0.0);
                    e.joint_limits += law.stiffness * d.powf(law.exponent + 1.0) / (law.exponent + 1.0);
                }
            }
        }
        if let Some(set) = &self.contact {
            e.contact = self.ws.contacts.iter().map(|c| set.potential(c)).sum();
        }
        for (i, mu) in m.muscles.iter().enumerate() {
            let state = [ms[3 * i], ms[3 * i + 1], ms[3 * i + 2]];
            let (t, f) = mu
                .mtu
                .elastic_energy(state, self.ws.muscle_length[i])
                .map_err(|source| DynamicsError::Muscle { name: mu.name.clone(), source })?;
            e.tendon += t;
            e.fiber += f;
            e.muscle_kinetic += mu.mtu.kinetic_energy(state);
        }
        Ok(e)
    }
}

/// Compliant joint stop (Hunt & Crossley 1975 form on the coordinate):
/// `Q = −k δⁿ (1 + 3/2 c δ̇)` past the upper limit, `+k δⁿ (1 + 3/2 c δ̇)` below
/// the lower one, `δ ≥ 0` the penetration, never pulling toward the stop.
pub fn limit_force(law: &sinew_model::LimitLaw, q: f64, qd: f64, lower: f64, upper: f64) -> f64 {
    let hc = |d: f64, dd: f64| (law.stiffness * d.powf(law.exponent) * (1.0 + 1.5 * law.dissipation * dd)).max(0.0);
    if q > upper {
        -hc(q - upper, qd)
    } else if q < lower {
        hc(lower - q, -qd)
    } else {
        0.0
    }
}

/// A force `force` (world) at world point `p` of frame `fr`: its generalized
/// force on every speed `r` in `deps` is `V_p,r · F = V_r · F + Ω_r · ((p − o) × F)`.
#[inline]
pub(crate) fn apply_point_force(fr: &FrameKin, deps: &[usize], p: &Vector3<f64>, force: &Vector3<f64>, out: &mut [f64]) {
    let m = (p - fr.pos).cross(force);
    for &c in deps {
        out[c] += col(&fr.vel_partial, c).dot(force) + col(&fr.omega_partial, c).dot(&m);
    }
}

/// The anchor of a point at `position` in `body`'s frame: on a flexible link,
/// its station is the component along the axis and the rest is an offset in
/// the section.
pub fn anchor_of(model: &Model, body: BodyId, position: &Vector3<f64>) -> Anchor {
    match model.bodies[body].flexible {
        None => Anchor { body, station: None, offset: *position },
        Some(f) => {
            let link = &model.flexible[f];
            let sc = StationConsts::new(model, f, position.dot(&link.axis));
            let offset = position - sc.x * link.axis.into_inner();
            Anchor { body, station: Some(sc), offset }
        }
    }
}

fn anchor_dependencies(model: &Model, deps: &[Vec<usize>], a: &Anchor) -> Vec<usize> {
    let mut d = deps[a.body].clone();
    if let Some(sc) = &a.station {
        let link = &model.flexible[sc.flex];
        d.extend(link.coord_offset..link.coord_offset + link.n_dof());
        d.sort_unstable();
        d.dedup();
    }
    d
}

/// A pair of 3-vectors as one 6-vector, e.g. a partial velocity `[V; Ω]`.
type Six = [f64; 6];

/// `[a; b]`.
#[inline]
fn six(a: &Vector3<f64>, b: &Vector3<f64>) -> Six {
    [a.x, a.y, a.z, b.x, b.y, b.z]
}

/// `a · b` of two `D`-vectors (two partial sums, even and odd components).
#[inline]
fn dot_k<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let (mut even, mut odd) = (0.0, 0.0);
    let mut k = 0;
    while k + 1 < D {
        even += a[k] * b[k];
        odd += a[k + 1] * b[k + 1];
        k += 2;
    }
    if k < D {
        even += a[k] * b[k];
    }
    even + odd
}

/// `M[r_a][r_b] += B_a · C_b` for `a ≤ b` (`idx` ascending: the upper
/// triangle), `C = K B` for a symmetric (spatial) inertia `K`, so that `Bᵀ K B`
/// is symmetric: one mass element's share `Σ m V_r·V_c + Ω_r·I Ω_c` of
/// Kane's equations.
#[inline]
fn add_sym_pairs<const D: usize>(mass: &mut DMatrix<f64>, idx: &[usize], b: &[[f64; D]], c: &[[f64; D]]) {
    debug_assert!(idx.windows(2).all(|w| w[0] < w[1]), "ascending, distinct coordinates");
    debug_assert!(b.len() == idx.len() && c.len() == idx.len());
    let n = mass.nrows();
    let ms = mass.as_mut_slice();
    // A few coordinates, the count a constant: the same sums, unrolled.
    match idx.len() {
        1 => add_sym_in(ms, n, &idx[..1], &b[..1], &c[..1]),
        2 => add_sym_in(ms, n, &idx[..2], &b[..2], &c[..2]),
        3 => add_sym_in(ms, n, &idx[..3], &b[..3], &c[..3]),
        _ => add_sym_in(ms, n, idx, b, c),
    }
}

/// [`add_sym_pairs`] on the column-major `n × n` storage `ms`.
#[inline(always)]
fn add_sym_in<const D: usize>(ms: &mut [f64], n: usize, idx: &[usize], b: &[[f64; D]], c: &[[f64; D]]) {
    for (j, (&cc, cj)) in idx.iter().zip(c).enumerate() {
        let dst = &mut ms[cc * n..(cc + 1) * n];
        for (&r, bi) in idx[..=j].iter().zip(b) {
            dst[r] += dot_k(bi, cj);
        }
    }
}

/// Copy the upper triangle of the column-major `n × n` `ms` to its lower one.
#[inline(always)]
fn mirror_upper(ms: &mut [f64], n: usize) {
    for c in 0..n {
        for r in c + 1..n {
            ms[r + c * n] = ms[c + r * n];
        }
    }
}

/// `M[r][o + g] += B_r · A_g` for every `r ∈ idx` and own coordinate `g`
/// (stored in the upper triangle): the carrier × own coupling of a flexible link.
#[inline]
fn add_cross_pairs(mass: &mut DMatrix<f64>, idx: &[usize], b: &[Six], o: usize, a: &[Six]) {
    let n = mass.nrows();
    let ms = mass.as_mut_slice();
    for (gl, ag) in a.iter().enumerate() {
        let gc = o + gl;
        for (&r, br) in idx.iter().zip(b) {
            let (lo, hi) = if r < gc { (r, gc) } else { (gc, r) };
            ms[lo + hi * n] += dot_k(br, ag);
        }
    }
}

/// For every body, the coordinates its frame's motion depends on (ascending):
/// its ancestors' joint coordinates and the flex coordinates of every flexible
/// ancestor it is carried by. Partial velocities vanish outside this set.
fn dependencies(model: &Model) -> Vec<Vec<usize>> {
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); model.bodies.len()];
    for k in 0..model.bodies.len() {
        let Some(j) = model.bodies[k].parent_joint else { continue };
        let joint = &model.joints[j];
        let mut d = deps[joint.parent].clone();
        if let Some(f) = model.bodies[joint.parent].flexible {
            let link = &model.flexible[f];
            d.extend(link.coord_offset..link.coord_offset + link.n_dof());
        }
        d.extend(joint.coord);
        d.sort_unstable();
        d.dedup();
        deps[k] = d;
    }
    deps
}

/// Musculotendon length of muscle `i` at coordinates `q` [m]:
/// `l_mt = l_mt(0) − Σ_j ∫_0^{q_j} r_j(φ) dφ`, or the length of its
/// geometric path `Σ_k |p_{k+1} − p_k|` (then this runs the kinematics; use
/// [`muscle_lengths`] for all muscles at once).
pub fn musculotendon_length(model: &Model, i: usize, q: &[f64]) -> f64 {
    if !model.muscles[i].path_points.is_empty() {
        return muscle_lengths(model, q)[i];
    }
    polynomial_length(model, i, q)
}

/// `l_mt(0) − Σ_j ∫_0^{q_j} r_j(φ) dφ` of a polynomial-path muscle [m].
fn polynomial_length(model: &Model, i: usize, q: &[f64]) -> f64 {
    let mu = &model.muscles[i];
    let mut l = mu.length_at_zero;
    for (j, arm) in &mu.moment_arms {
        if let Some(c) = model.joints[*j].coord {
            l -= arm.integral(q[c]);
        }
    }
    l
}

/// How many moment arms per muscle [`Dynamics::fwd_actuation`] keeps from the length
/// pass (the rest are evaluated again for the torque).
const KEPT_ARMS: usize = 4;

/// One polynomial moment arm `r(θ) = Σ c_n θⁿ` of a muscle on joint coordinate
/// `coord`, with the coefficients of its integral `∫_0^θ r = θ Σ c_n/(n + 1) θⁿ`
/// divided out once (bitwise the quotients that
/// `MomentArmPolynomial::integral_and_moment_arm` forms per call).
#[derive(Debug, Clone)]
struct ArmTerm {
    coord: usize,
    /// `(c_n, c_n/(n + 1))`, highest order first (Horner order).
    coefs: Vec<(f64, f64)>,
}

impl ArmTerm {
    /// The polynomial moment arms of muscle `i` on joints with a coordinate, in model order.
    fn of_muscle(model: &Model, i: usize) -> Vec<ArmTerm> {
        let mu = &model.muscles[i];
        mu.moment_arms
            .iter()
            .filter_map(|(j, arm)| {
                let coord = model.joints[*j].coord?;
                let coefs = arm.coefficients.iter().enumerate().rev().map(|(n, &c)| (c, c / (n as f64 + 1.0))).collect();
                Some(ArmTerm { coord, coefs })
            })
            .collect()
    }

    /// `(∫_0^θ r dφ, r(θ))` at `θ = q[coord]`, by the recurrences of
    /// `integral_and_moment_arm` (bitwise its values).
    #[inline]
    fn integral_and_arm(&self, q: &[f64]) -> (f64, f64) {
        let theta = q[self.coord];
        let (mut int, mut arm) = (0.0, 0.0);
        for &(c, ci) in &self.coefs {
            int = int * theta + ci;
            arm = arm * theta + c;
        }
        (theta * int, arm)
    }
}

/// [`polynomial_length`] (bitwise) of a muscle with moment arms `terms`, also
/// writing `r_k(q)` of its `k`-th to `arms[k]` where `arms` has room (the length
/// integral and the arm share the powers of `q_j`).
fn polynomial_length_and_arms(length_at_zero: f64, terms: &[ArmTerm], q: &[f64], arms: &mut [f64]) -> f64 {
    let mut l = length_at_zero;
    for (k, t) in terms.iter().enumerate() {
        let (int, r) = t.integral_and_arm(q);
        l -= int;
        if let Some(slot) = arms.get_mut(k) {
            *slot = r;
        }
    }
    l
}

/// Musculotendon lengths of every muscle at generalized coordinates `q` [m].
pub fn muscle_lengths(model: &Model, q: &[f64]) -> Vec<f64> {
    let mut d = Dynamics::new(model);
    let u = vec![0.0; model.n_coords];
    d.fwd_kinematics(q, &u);
    (0..model.muscles.len()).map(|i| d.path_length(i, q)).collect()
}

/// Build the ODE state `[q, u, muscle states]` from coordinates, speeds and
/// initial activations; each muscle fiber starts in static equilibrium
/// (`ẋ = 0`, tendon force = fiber force along the tendon) at its length.
pub fn initial_state(model: &Model, q: &[f64], u: &[f64], activations: &[f64]) -> Result<Vec<f64>, DynamicsError> {
    FiberEquilibria::new(model).state(q, u, activations)
}

/// [`initial_state`] evaluated again and again at nearby configurations (the Newton
/// iterations and finite differences of the initial flex solvers in [`linearize`]): one
/// kinematics workspace for the path lengths, and from the second call on each fiber is
/// warm-started at its previous equilibrium
/// ([`sinew_muscle::Musculotendon::equilibrium_state_near`], ~10 evaluations of the force
/// balance instead of a scan of up to 512). The first call is [`initial_state`] bitwise; later
/// ones agree with it to round-off.
pub(crate) struct FiberEquilibria<'a> {
    model: &'a Model,
    dynamics: Dynamics<'a>,
    zero_u: Vec<f64>,
    /// Each muscle's projected fiber length at the previous call [m].
    hints: Vec<Option<f64>>,
}

impl<'a> FiberEquilibria<'a> {
    pub(crate) fn new(model: &'a Model) -> Self {
        FiberEquilibria {
            model,
            dynamics: Dynamics::new(model),
            zero_u: vec![0.0; model.n_coords],
            hints: vec![None; model.muscles.len()],
        }
    }

    /// The state `[q, u, muscle states]` (see [`initial_state`]).
    pub(crate) fn state(&mut self, q: &[f64], u: &[f64], activations: &[f64]) -> Result<Vec<f64>, DynamicsError> {
        let model = self.model;
        let n = model.n_coords;
        if q.len() != n || u.len() != n || activations.len() != model.muscles.len() {
            return Err(DynamicsError::StateLength { expected: n, found: q.len() });
        }
        let mut y = Vec::with_capacity(model.n_states());
        y.extend_from_slice(q);
        y.extend_from_slice(u);
        // All lengths in one kinematics pass (geometric paths need the frames).
        self.dynamics.fwd_kinematics(q, &self.zero_u);
        for (i, mu) in model.muscles.iter().enumerate() {
            let l_mt = self.dynamics.path_length(i, q);
            let found = match self.hints[i] {
                Some(h) => mu.mtu.equilibrium_state_near(activations[i], l_mt, h),
                None => mu.mtu.equilibrium_state(activations[i], l_mt),
            };
            let s = match found {
                Ok(s) => s,
                // A slack musculotendon has no unique equilibrium: start with the
                // tendon just at slack length and the fiber taking up the rest.
                Err(sinew_muscle::MuscleError::NoEquilibrium { .. }) if l_mt > mu.mtu.tendon.slack_length => {
                    [activations[i], l_mt - mu.mtu.tendon.slack_length, 0.0]
                }
                Err(source) => return Err(DynamicsError::Muscle { name: mu.name.clone(), source }),
            };
            self.hints[i] = Some(s[1]);
            y.extend_from_slice(&s);
        }
        Ok(y)
    }
}

/// Natural frequencies [rad/s] and mode shapes of the flexible links with
/// every joint locked at `q` (flex coordinates taken from `q` too): the flex
/// block of `M(q)` (tip bodies included) against the block-diagonal beam
/// stiffness.
pub fn locked_joint_modes(model: &Model, q: &[f64]) -> Result<sinew_beam::Modes, ModesError> {
    let nj = model.n_joint_coords;
    let n = model.n_coords;
    if n == nj {
        return Err(ModesError::NoFlexibleLinks);
    }
    let mut y = vec![0.0; model.n_states()];
    y[..n].copy_from_slice(q);
    let mut dynamics = Dynamics::new(model);
    let (q0, u0, _) = dynamics.split(&y);
    dynamics.fwd_kinematics(q0, u0);
    dynamics.fwd_assemble(q0, u0, true);
    let mass = dynamics.ws.mass.view((nj, nj), (n - nj, n - nj)).into_owned();
    let mut k = DMatrix::zeros(n - nj, n - nj);
    for (f, link) in model.flexible.iter().enumerate() {
        let o = link.coord_offset - nj;
        let nf = link.n_dof();
        k.view_mut((o, o), (nf, nf)).copy_from(&dynamics.beams[f].stiffness);
    }
    sinew_beam::natural_frequencies(&mass, &k).map_err(ModesError::Eigen)
}

/// A characteristic magnitude of every state component, from the model alone,
/// for scaling absolute error tolerances (`atol_i = atol · scale_i`):
/// joint coordinates 1 (rad or m), joint speeds 10 (rad/s: fast limb motion);
/// a flexible link's nodal deflections `d = g (ρL⁴/8EI + M L³/3EI)` (its static
/// tip deflection under its own weight and everything it carries, M) and
/// slopes `1.5 d / L` (a tip-loaded cantilever's slope/deflection ratio), their
/// speeds times the first locked-joint frequency; activation 1, projected fiber
/// length `l_o`, its rate `l_o` per second (a tenth of `v_max` = 10 `l_o`/s).
pub fn characteristic_scales(model: &Model) -> Vec<f64> {
    let n = model.n_coords;
    let mut s = vec![1.0; model.n_states()];
    for j in &model.joints {
        if let Some(c) = j.coord {
            s[c] = 1.0;
            s[n + c] = 10.0;
        }
    }
    let g = model.gravity.norm().max(1.0);
    let omega = locked_joint_modes(model, &vec![0.0; n]).ok().and_then(|m| m.frequencies.first().copied()).unwrap_or(1.0);
    for link in &model.flexible {
        // Mass carried by the link: every body below it in the tree.
        let carried: f64 = (0..model.bodies.len())
            .filter(|&b| b != link.body && descends_from(model, b, link.body))
            .map(|b| model.bodies[b].mass)
            .sum();
        let (l, ei) = (link.beam.length(), link.ei());
        let d = (g * (link.mass_per_length * l.powi(4) / (8.0 * ei) + carried * l.powi(3) / (3.0 * ei))).max(1e-6 * l);
        let pi2l = std::f64::consts::FRAC_PI_2 / l;
        for i in 0..link.n_dof() {
            let (v, w) = match link.field_of(i) {
                (sinew_model::FlexField::Bending(_), k) => (if k % 2 == 0 { d } else { 1.5 * d / l }, omega.max(1.0)),
                // Twist: 1 mrad, a bone's physiological order; its own first frequency π/2L √(GJ/i_p).
                (sinew_model::FlexField::Torsion, _) => {
                    let gj = link.torsion.map_or(1.0, |t| t.gj);
                    (1e-3, pi2l * (gj / link.rotary_inertia_per_length.max(f64::MIN_POSITIVE)).sqrt())
                }
                // Stretch: the static elongation under the weight carried, g (ρL + M) L / EA.
                (sinew_model::FlexField::Axial, _) => {
                    let ea = link.axial.map_or(1.0, |a| a.ea);
                    ((g * (link.mass_per_length * l + carried) * l / ea).max(1e-9 * l), pi2l * (ea / link.mass_per_length).sqrt())
                }
            };
            s[link.coord_offset + i] = v;
            s[n + link.coord_offset + i] = v * w;
        }
    }
    for (i, m) in model.muscles.iter().enumerate() {
        let o = 2 * n + 3 * i;
        s[o] = 1.0;
        s[o + 1] = m.mtu.optimal_fiber_length;
        s[o + 2] = m.mtu.optimal_fiber_length;
    }
    s
}

fn descends_from(model: &Model, mut b: usize, ancestor: usize) -> bool {
    while let Some(j) = model.bodies[b].parent_joint {
        b = model.joints[j].parent;
        if b == ancestor {
            return true;
        }
    }
    false
}

/// Errors of [`locked_joint_modes`].
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    /// The model has no flexible links.
    #[error("the model has no flexible links: there are no elastic modes")]
    NoFlexibleLinks,
    /// The eigenproblem failed.
    #[error("eigenvalue problem: {0}")]
    Eigen(sinew_beam::BeamError),
}
