//! The evaluation workspace: scratch and the results of the last evaluation,
//! grouped by stage ([`Workspace`]), and what of them is still valid for the
//! next evaluation (`EvalCache`).

use nalgebra::{DMatrix, DVector, Vector3};
use sinew_muscle::MuscleOutputs;

use crate::assemble::Six;
use crate::cholesky::CholFactor;
use crate::{FrameKin, contact, kinematics};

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
    /// Per muscle: its geometric path at the last evaluation (empty for a polynomial path).
    pub paths: Vec<crate::path::CurrentPath>,
    /// Per muscle, per (wrap, segment start point): the wrap warm starts.
    pub(crate) wrap_states: Vec<Vec<sinew_wrap::WrapState>>,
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
    pub(crate) chol: Option<CholFactor>,
    /// `f` before the joint torques and the path/contact forces are added (stage 4's own terms).
    pub(crate) forcing_body: DVector<f64>,
    /// Scratch of stage 5 with prescribed coordinates.
    pub(crate) ud: DVector<f64>,
    pub(crate) free: Vec<usize>,
    pub(crate) bf: DVector<f64>,
    /// Which stage results still hold for the last evaluated `(q, u)`.
    pub(crate) cache: EvalCache,
    pub(crate) parts: Vec<(usize, Vector3<f64>)>,
    /// Stage 4, per own coordinate `g` of a flexible link: its carrier
    /// coupling `[Σ m R v_g; Σ (m r × R v_g + I W_g)]`.
    pub(crate) agg: Vec<Six>,
    pub(crate) ybuf: Vec<f64>,
    /// Stage 1: node sums of the shortening at the last `(q, u)`.
    pub(crate) shortening: kinematics::Shortening,
    /// Stage 4, per dependency of a body: `[V; Ω]` and its image `K [V; Ω]`
    /// under the body's spatial inertia.
    pub(crate) six_b: Vec<Six>,
    pub(crate) six_c: Vec<Six>,
    /// Stage 4, per partial of a beam point: `√m ∂ṗ/∂u_g` (body frame) and
    /// of its section `√i e·W_g`, with their coordinates.
    pub(crate) point_v: Vec<[f64; 3]>,
    pub(crate) point_w: Vec<[f64; 1]>,
    pub(crate) point_idx: Vec<usize>,
    /// `stiff_jacobian` scratch: the base rates, `∂f/∂y` (n × n_states), a muscle's `ρ`.
    pub(crate) jac_dydt: Vec<f64>,
    pub(crate) jac_force: DMatrix<f64>,
    pub(crate) jac_rho: Vec<f64>,
    pub(crate) jac_y: Vec<f64>,
    pub(crate) jac_f: Vec<f64>,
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
pub(crate) struct EvalCache {
    /// Frames, contacts and `forcing_body` are those of `(q, u)`.
    pub(crate) qu_valid: bool,
    /// `mass` and `chol` are those of `q` (and `chol` of the driven set `driven`).
    pub(crate) q_valid: bool,
    pub(crate) q: Vec<f64>,
    pub(crate) u: Vec<f64>,
    /// Coordinates that were prescribed when `chol` was made (empty: `chol` factors all of `M`).
    pub(crate) driven: Vec<usize>,
}

impl EvalCache {
    pub(crate) fn invalidate(&mut self) {
        self.qu_valid = false;
        self.q_valid = false;
    }
}

/// Whether `cache` is bitwise `x` (the cache must not reuse results across a
/// change of even one ulp); either way `cache` holds `x` afterwards (compared
/// and copied in one pass).
pub(crate) fn same_bits_take(cache: &mut Vec<f64>, x: &[f64]) -> bool {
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
