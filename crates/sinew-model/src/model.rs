//! The compiled, immutable [`Model`]: what was read from the URDF + YAML files,
//! resolved into indices and SI quantities. Nothing here changes during a run
//! (MuJoCo's `mjModel`); the integrator advances a separate state vector.
//!
//! Frames: the world frame is the URDF root link's frame. Every body frame is
//! the URDF link frame. A joint's `origin` maps its child's frame, at zero
//! joint coordinate, into the parent's frame (URDF `<origin>`); the joint
//! `axis` is expressed in the child frame (URDF convention).
//!
//! Generalized coordinates `q` are ordered: first the joint coordinates, in
//! body tree order (one per revolute, continuous or prismatic joint, named
//! after the joint; a custom joint's independent coordinates in the order
//! its YAML lists them, see [`CustomJoint`]), then the flex coordinates of
//! each flexible link (in [`Model::flexible`] order, each block
//! `[w_1, θ_1, …, w_n, θ_n]`, see `sinew_beam`). Generalized speeds are `u = q̇`.
//! Every joint coordinate is described in [`Model::coordinates`].

use std::path::PathBuf;

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};
use sinew_beam::{HermiteBeam, Profile, Section};
use sinew_function::Function;
use sinew_muscle::opensim::{OpenSimMuscle, SecondState};
use sinew_muscle::{MomentArmPolynomial, Musculotendon, PassiveJointMoment};

/// Index of a body in [`Model::bodies`].
pub type BodyId = usize;
/// Index of a joint in [`Model::joints`].
pub type JointId = usize;

/// A compiled musculoskeletal model.
#[derive(Debug, Clone)]
pub struct Model {
    /// Model name (YAML `name`).
    pub name: String,
    /// Where the model came from, with a content hash of both files.
    pub source: ModelSource,
    /// Gravitational acceleration in the world frame [m/s²].
    pub gravity: Vector3<f64>,
    /// Bodies in tree order: a parent always precedes its children.
    /// `bodies[0]` is the root, fixed to the world.
    pub bodies: Vec<Body>,
    /// Joints; `joints[j].child` has `parent_joint == Some(j)`.
    pub joints: Vec<Joint>,
    /// Flexible links (Euler–Bernoulli beams overlaid on bodies).
    pub flexible: Vec<FlexibleLink>,
    /// Musculotendon actuators.
    pub muscles: Vec<Muscle>,
    /// Passive joint moments, paper eq. 2.14.
    pub passive_moments: Vec<PassiveMoment>,
    /// Compliant stops at the joints' `limits`, or `None` if not enforced.
    pub joint_limits: Option<LimitLaw>,
    /// Every named joint coordinate, in body tree order (a custom joint's in
    /// YAML order): those in `q` ([`CoordinateRole::Independent`]) are in `q`
    /// order; coupled and locked ones are eliminated from `q`.
    pub coordinates: Vec<Coordinate>,
    /// Coupled coordinates (OpenSim's CoordinateCouplerConstraint),
    /// `q_dependent = scale · f(q_independent)`.
    pub couplers: Vec<Coupler>,
    /// Number of joint coordinates (in `q`).
    pub n_joint_coords: usize,
    /// Total number of generalized coordinates (joint + flex).
    pub n_coords: usize,
    /// Wrap surfaces of the muscle paths.
    pub wrap_surfaces: Vec<WrapSurface>,
}

/// Provenance of a model.
#[derive(Debug, Clone)]
pub struct ModelSource {
    /// The YAML file.
    pub yaml: PathBuf,
    /// The URDF file it names.
    pub urdf: PathBuf,
    /// Hex SHA-256 of the YAML bytes followed by the URDF bytes.
    pub content_hash: String,
}

/// A rigid body (URDF link), or the rigid carrier of a flexible link.
#[derive(Debug, Clone)]
pub struct Body {
    /// URDF link name (tip bodies are named `<link>.tip`).
    pub name: String,
    /// Mass [kg]. For a flexible link this is 0: its mass is the beam's.
    pub mass: f64,
    /// Centre of mass in the body frame [m].
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, body frame [kg m²].
    pub inertia: Matrix3<f64>,
    /// The joint connecting this body to its parent (`None` for the root).
    pub parent_joint: Option<JointId>,
    /// `Some(i)` if this body is `Model::flexible[i]`'s carrier.
    pub flexible: Option<usize>,
    /// Collision geometry from the URDF (not used by the forearm dynamics).
    pub collisions: Vec<Collision>,
}

/// Collision geometry, in the body frame.
#[derive(Debug, Clone)]
pub struct Collision {
    /// Pose of the geometry in the body frame.
    pub origin: Isometry3<f64>,
    /// Shape.
    pub shape: Shape,
}

/// A collision shape [m].
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Box with full side lengths.
    Box {
        /// Side lengths [m].
        size: Vector3<f64>,
    },
    /// Cylinder along local z.
    Cylinder {
        /// Radius [m].
        radius: f64,
        /// Length [m].
        length: f64,
    },
    /// Capsule along local z.
    Capsule {
        /// Radius [m].
        radius: f64,
        /// Length of the cylindrical part [m].
        length: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius [m].
        radius: f64,
    },
    /// Mesh file (kept as a path).
    Mesh {
        /// File name as written in the URDF.
        filename: String,
    },
}

/// Joint type (URDF `type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about `axis` [rad], limited.
    Revolute,
    /// Rotation about `axis` [rad], unlimited.
    Continuous,
    /// Translation along `axis` [m].
    Prismatic,
    /// No relative motion.
    Fixed,
    /// OpenSim's CustomJoint: three rotations and three translations, each a
    /// function of one coordinate ([`Joint::custom`]).
    Custom,
}

/// A joint between a parent and a child body.
#[derive(Debug, Clone)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// Type.
    pub kind: JointKind,
    /// Parent body.
    pub parent: BodyId,
    /// Child body.
    pub child: BodyId,
    /// Child frame at zero coordinate, expressed in the parent frame. If the
    /// parent is flexible, the origin's component along the beam axis is the
    /// attachment station `x` along the beam: the child moves with the
    /// deflection and slope there.
    pub origin: Isometry3<f64>,
    /// Unit axis in the child (joint) frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position limits (URDF `<limit lower upper>`) [rad or m].
    pub limits: Option<(f64, f64)>,
    /// Index of this joint's coordinate in `q` (`None` for fixed and custom
    /// joints: a custom joint's coordinates are in [`Joint::custom`]).
    pub coord: Option<usize>,
    /// The spatial transform of a [`JointKind::Custom`] joint (else `None`).
    /// Its `origin` is then OpenSim's parent offset frame `X_PF` and `axis`
    /// is unused.
    pub custom: Option<Box<CustomJoint>>,
}

impl Joint {
    /// Whether the joint moves (not [`JointKind::Fixed`]).
    pub fn is_moving(&self) -> bool {
        self.kind != JointKind::Fixed
    }
}

/// The motion of an OpenSim CustomJoint (`CustomJoint.cpp`, Simbody's
/// `MobilizedBody::FunctionBased`): the child body B is placed from the
/// joint's parent frame F (the joint `origin`) through its child frame M,
/// `X_PB = X_PF · X_FM(q) · X_BM⁻¹`, with
/// `R_FM = R(s₀, a₀) R(s₁, a₁) R(s₂, a₂)` (body-fixed: each axis fixed in
/// the frame after the previous rotations) and `p_FM = s₃ a₃ + s₄ a₄ + s₅ a₅`
/// (axes of F), `s_k = f_k(q)` [rad for k < 3, m for k ≥ 3].
#[derive(Debug, Clone, PartialEq)]
pub struct CustomJoint {
    /// This joint's coordinates (indices into [`Model::coordinates`]), in YAML order.
    pub coordinates: Vec<usize>,
    /// `rotation1..3` then `translation1..3`.
    pub axes: [TransformAxis; 6],
    /// `X_BM`: the joint's child frame M in the child body frame.
    pub child_frame: Isometry3<f64>,
}

/// One of the six axes of a [`CustomJoint`]: `s = function(x)`, `x` from `source`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformAxis {
    /// Unit axis: for a rotation, fixed in the frame after the previous
    /// rotations; for a translation, fixed in the parent frame F.
    pub axis: Unit<Vector3<f64>>,
    /// `s = f(x)` [rad or m].
    pub function: Function,
    /// What `x` is.
    pub source: AxisSource,
}

/// The argument of a [`TransformAxis`] function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxisSource {
    /// A fixed value: 0 for an axis with no coordinate (OpenSim evaluates it
    /// at 0), a locked coordinate's default.
    Fixed(f64),
    /// The coordinate `q[c]`.
    Coordinate(usize),
    /// A coupled coordinate, [`Model::couplers`]`[k]`'s dependent.
    Coupled(usize),
}

/// OpenSim's motion type of a coordinate, which fixes its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// An angle [rad].
    Rotational,
    /// A length [m].
    Translational,
    /// Neither purely: its unit is that of its functions' argument.
    Coupled,
}

/// What a coordinate is in the equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateRole {
    /// A generalized coordinate, `q[c]`.
    Independent(usize),
    /// Eliminated: [`Model::couplers`]`[k]`'s dependent.
    Coupled(usize),
    /// Eliminated: fixed at its default.
    Locked,
}

/// A named joint coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    /// Name (a single-coordinate URDF joint's is the joint's name).
    pub name: String,
    /// The joint it belongs to.
    pub joint: JointId,
    /// Motion type (unit).
    pub motion: Motion,
    /// Default value [rad or m]: the initial value unless a scenario sets one.
    pub default: f64,
    /// Range `[lo, hi]` [rad or m], if given.
    pub range: Option<(f64, f64)>,
    /// OpenSim's `clamped` flag (the default must lie in `range`; not enforced during a run).
    pub clamped: bool,
    /// Role in the equations.
    pub role: CoordinateRole,
}

/// A coupled coordinate (OpenSim's CoordinateCouplerConstraint):
/// `q_dependent = scale · f(q_independent)`, eliminated from `q`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupler {
    /// The dependent coordinate (index into [`Model::coordinates`]).
    pub dependent: usize,
    /// The independent coordinate's index in `q`.
    pub independent: usize,
    /// `f`.
    pub function: Function,
    /// `scale` (dimensionless).
    pub scale: f64,
}

impl Coupler {
    /// `(q_d, dq_d/dq_i, d²q_d/dq_i²)` at `q_i`: `scale · (f, f', f'')`.
    pub fn eval(&self, q_independent: f64) -> (f64, f64, f64) {
        let e = self.function.eval(q_independent);
        (self.scale * e.value, self.scale * e.d1, self.scale * e.d2)
    }
}

impl TransformAxis {
    /// Index in `q` of the coordinate this axis moves with (`None`: fixed).
    pub fn coordinate(&self, couplers: &[Coupler]) -> Option<usize> {
        match self.source {
            AxisSource::Fixed(_) => None,
            AxisSource::Coordinate(c) => Some(c),
            AxisSource::Coupled(k) => Some(couplers[k].independent),
        }
    }
    /// `(s, ds/dq_c, d²s/dq_c²)` and the index `c` in `q` of the coordinate it
    /// depends on (`None`: fixed). Through a coupler by the chain rule,
    /// `ds/dq_i = f'(q_d) q_d'`, `d²s/dq_i² = f''(q_d) q_d'² + f'(q_d) q_d''`.
    pub fn eval(&self, q: &[f64], couplers: &[Coupler]) -> (f64, f64, f64, Option<usize>) {
        match self.source {
            AxisSource::Fixed(x) => (self.function.value(x), 0.0, 0.0, None),
            AxisSource::Coordinate(c) => {
                let e = self.function.eval(q[c]);
                (e.value, e.d1, e.d2, Some(c))
            }
            AxisSource::Coupled(k) => {
                let cp = &couplers[k];
                let (x, dx, ddx) = cp.eval(q[cp.independent]);
                let e = self.function.eval(x);
                (e.value, e.d1 * dx, e.d2 * dx * dx + e.d1 * ddx, Some(cp.independent))
            }
        }
    }
}

/// A compliant joint stop, `Q = −k δⁿ (1 + 3/2 c δ̇)`, `Q ≤ 0` toward the
/// range (Hunt & Crossley 1975 form), `δ` the penetration beyond a limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitLaw {
    /// k [N m/radⁿ or N/mⁿ].
    pub stiffness: f64,
    /// n (dimensionless).
    pub exponent: f64,
    /// c [s/rad or s/m].
    pub dissipation: f64,
}

/// Torsion properties of a flexible link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torsion {
    /// Torsional stiffness GJ [N m²].
    pub gj: f64,
    /// Shear modulus G [Pa].
    pub shear_modulus: f64,
    /// Stiffness-proportional damping β [s].
    pub damping: f64,
}

/// Axial properties of a flexible link.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axial {
    /// Axial stiffness EA [N].
    pub ea: f64,
    /// Stiffness-proportional damping β [s].
    pub damping: f64,
}

/// Which field a flex coordinate belongs to (see [`FlexibleLink::field_of`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlexField {
    /// Bending toward `bending` (plane 0) or toward `axis × bending` (plane 1):
    /// Hermite dofs `[w_1, θ_1, …]`.
    Bending(usize),
    /// Twist φ about the axis (linear dofs).
    Torsion,
    /// Axial stretch u_a (linear dofs).
    Axial,
}

/// A flexible link: Euler–Bernoulli beam clamped at its body frame origin in
/// the body (rotating) frame, paper §2.
///
/// Its coordinates, from `coord_offset`, are in blocks: bending toward
/// `bending` (`2n`), bending toward `axis × bending` if `bending_planes == 2`
/// (`2n`), twist if `torsion` (`n`), stretch if `axial` (`n`).
///
/// A material point at station `x` (offset `d` ⟂ axis in the section) is at
/// `(x + u_a − s) e_a + w e_b + v e_n + R_s d` in the body frame, where
/// `s = ½ ∫₀ˣ (w'² + v'²)` is the shortening of the bent axis (kept only with
/// `geometric_stiffening`), and the section rotates by
/// `R_s = Rot(e_n, w') Rot(−e_b, v') Rot(e_a, φ)`.
#[derive(Debug, Clone)]
pub struct FlexibleLink {
    /// Carrier body.
    pub body: BodyId,
    /// Discretization (length, Hermite elements).
    pub beam: HermiteBeam,
    /// Unit undeformed neutral axis in the body frame (`b1` in the paper).
    pub axis: Unit<Vector3<f64>>,
    /// Unit bending direction in the body frame, ⟂ axis (`b2` in the paper).
    pub bending: Unit<Vector3<f64>>,
    /// Young's modulus E [Pa].
    pub youngs_modulus: f64,
    /// Second moment of area I about the bending neutral axis [m⁴].
    pub second_moment: f64,
    /// Mass per unit length ρ [kg/m] (the whole segment's, soft tissue included).
    pub mass_per_length: f64,
    /// Distance from the neutral axis to the surface where strain is reported, c [m].
    pub surface_distance: f64,
    /// Distributed viscous damping γ [N s/m²]: force per length −γ ∂u/∂t.
    pub damping: f64,
    /// Stiffness-proportional bending damping β [s]: `C += β K` per bending plane.
    pub stiffness_damping: f64,
    /// Yield strain of the bone, if given (dimensionless).
    pub yield_strain: Option<f64>,
    /// Index of this link's first flex coordinate in `q`.
    pub coord_offset: usize,
    /// 1 or 2 bending planes.
    pub bending_planes: usize,
    /// Second moment of area for bending toward `axis × bending` [m⁴].
    pub second_moment_2: f64,
    /// Section mass moment of inertia about the axis per length i_p [kg m].
    pub rotary_inertia_per_length: f64,
    /// Twist, if modelled.
    pub torsion: Option<Torsion>,
    /// Stretch, if modelled.
    pub axial: Option<Axial>,
    /// Axial shortening of the bent axis kept in the kinematics (geometric stiffening).
    pub geometric_stiffening: bool,
    /// The cross-section for stress recovery from internal loads: E, ν, EA
    /// (from `axial`, else the link's `area`, else none), E I of both planes,
    /// G J and G (with `torsion`), outer semi-axes `[c, c₂]`.
    pub section: Section,
    /// The section along the link, if it varies (YAML `section`); `None`:
    /// uniform, the fields above. With a table, the uniform fields it
    /// replaces hold its length averages (for summaries and estimates; the
    /// element matrices and the point masses use the table).
    pub section_table: Option<SectionTable>,
}

/// A flexible link's section properties along its length, piecewise linear
/// between the table's stations (`sinew_beam::Profile`). A `None` entry is
/// uniform (the link's field).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionTable {
    /// Where the table came from (the CSV file, or the YAML for inline rows).
    pub source: std::path::PathBuf,
    /// The stations x [m] (every profile's breakpoints).
    pub stations: Vec<f64>,
    /// Bending stiffness `E I(x)` of each bending plane [N m²] (plane 1 only with 2 planes).
    pub ei: [Option<Profile>; 2],
    /// Torsional stiffness `G J(x)` [N m²].
    pub gj: Option<Profile>,
    /// Axial stiffness `E A(x)` [N].
    pub ea: Option<Profile>,
    /// Mass per length ρ(x) [kg/m].
    pub mass_per_length: Option<Profile>,
    /// Surface distance c(x) [m].
    pub surface_distance: Option<Profile>,
}

impl FlexibleLink {
    /// Bending stiffness EI [N m²] toward `bending`.
    pub fn ei(&self) -> f64 {
        self.youngs_modulus * self.second_moment
    }
    /// Bending stiffness EI [N m²] of plane `p` (0: toward `bending`, 1: toward `axis × bending`).
    pub fn ei_plane(&self, p: usize) -> f64 {
        if p == 0 { self.ei() } else { self.youngs_modulus * self.second_moment_2 }
    }
    /// Mass per length at station `x` [kg/m]: the table's, or the uniform `mass_per_length`.
    pub fn mass_per_length_at(&self, x: f64) -> f64 {
        match self.section_table.as_ref().and_then(|s| s.mass_per_length.as_ref()) {
            Some(p) => p.value(x),
            None => self.mass_per_length,
        }
    }
    /// Surface distance c at station `x` [m]: the table's, or the uniform `surface_distance`.
    pub fn surface_distance_at(&self, x: f64) -> f64 {
        match self.section_table.as_ref().and_then(|s| s.surface_distance.as_ref()) {
            Some(p) => p.value(x),
            None => self.surface_distance,
        }
    }
    /// Gauss points `(x, weight)` over the beam: `HermiteBeam::quadrature`
    /// for a uniform section; with a table, 4 per piece of each element
    /// between its stations (exact for the table's piecewise-linear properties).
    pub fn quadrature(&self) -> Vec<(f64, f64)> {
        match &self.section_table {
            None => self.beam.quadrature(),
            Some(s) => self.beam.quadrature_split(0.0, &s.stations),
        }
    }
    /// Gauss points over `[a, L]`, as [`FlexibleLink::quadrature`] (`HermiteBeam::quadrature_from` when uniform).
    pub fn quadrature_from(&self, a: f64) -> Vec<(f64, f64)> {
        match &self.section_table {
            None => self.beam.quadrature_from(a),
            Some(s) => self.beam.quadrature_split(a, &s.stations),
        }
    }
    /// Unit normal `e_n = axis × bending` (body frame), the second bending direction.
    pub fn normal(&self) -> Vector3<f64> {
        self.axis.cross(&self.bending)
    }
    /// Number of flex coordinates of this link.
    pub fn n_dof(&self) -> usize {
        let n = self.beam.n_elements();
        self.bending_planes * 2 * n + usize::from(self.torsion.is_some()) * n + usize::from(self.axial.is_some()) * n
    }
    /// Offset (within this link's block) of bending plane `p`'s coordinates.
    pub fn bending_offset(&self, p: usize) -> usize {
        p * self.beam.n_dof()
    }
    /// Offset (within this link's block) of the twist coordinates.
    pub fn torsion_offset(&self) -> Option<usize> {
        self.torsion.map(|_| self.bending_planes * self.beam.n_dof())
    }
    /// Offset (within this link's block) of the stretch coordinates.
    pub fn axial_offset(&self) -> Option<usize> {
        self.axial.map(|_| self.bending_planes * self.beam.n_dof() + usize::from(self.torsion.is_some()) * self.beam.n_elements())
    }
    /// Field and index within the field of local coordinate `i`.
    pub fn field_of(&self, i: usize) -> (FlexField, usize) {
        let nb = self.beam.n_dof();
        if i < self.bending_planes * nb {
            return (FlexField::Bending(i / nb), i % nb);
        }
        let r = i - self.bending_planes * nb;
        let n = self.beam.n_elements();
        if self.torsion.is_some() && r < n { (FlexField::Torsion, r) } else { (FlexField::Axial, r % n) }
    }
    /// Name suffix of local coordinate `i`: `flex<k>` (1-based) for the first
    /// bending plane, as in the single-plane model, `flexn<k>` for the second,
    /// `twist<k>` and `stretch<k>` for the node values of the linear fields.
    pub fn coord_name(&self, i: usize) -> String {
        match self.field_of(i) {
            (FlexField::Bending(0), k) => format!("flex{}", k + 1),
            (FlexField::Bending(_), k) => format!("flexn{}", k + 1),
            (FlexField::Torsion, k) => format!("twist{}", k + 1),
            (FlexField::Axial, k) => format!("stretch{}", k + 1),
        }
    }
    /// Whether this is the paper's field set: one bending plane, no twist, no stretch.
    pub fn is_planar(&self) -> bool {
        self.bending_planes == 1 && self.torsion.is_none() && self.axial.is_none()
    }
    /// Surface strain at station `x` from this link's coordinates `qf`:
    /// planar links report `ε = −c w''` at the `+bending` surface (sign as in
    /// the paper); otherwise the extreme fibre strain of a section of radius
    /// `c`, `ε_a ± c √(w''² + v''²)`, whichever is larger in magnitude
    /// (`ε_a = u_a'` the axial strain).
    pub fn surface_strain(&self, qf: &[f64], x: f64) -> f64 {
        let nb = self.beam.n_dof();
        let c = self.surface_distance_at(x);
        let w2 = self.beam.curvature(&qf[..nb], x);
        if self.is_planar() {
            return -c * w2;
        }
        let v2 = if self.bending_planes == 2 { self.beam.curvature(&qf[nb..2 * nb], x) } else { 0.0 };
        let ea = match self.axial_offset() {
            Some(o) => self.beam.linear_shape(x).entries().iter().map(|e| e.dn * qf[o + e.dof]).sum(),
            None => 0.0,
        };
        let k = c * (w2 * w2 + v2 * v2).sqrt();
        if (ea + k).abs() >= (ea - k).abs() { ea + k } else { ea - k }
    }
    /// The surface strain of largest magnitude along the link (signed, as
    /// [`FlexibleLink::surface_strain`]) and its station [m]. Curvatures are
    /// linear and the axial strain constant in each element, so the extreme
    /// lies at an element end; both sides of every node are checked. With a
    /// surface distance `c(x)` from a section table, the table's stations
    /// inside elements are checked too (`c κ` is quadratic between them, and an
    /// interior extreme of the product is not searched for: at most the
    /// change of `c` over one piece off).
    pub fn max_abs_surface_strain(&self, qf: &[f64]) -> (f64, f64) {
        let uniform_c = self.section_table.as_ref().is_none_or(|s| s.surface_distance.is_none());
        if self.is_planar() && uniform_c {
            return self.beam.max_abs_strain(&qf[..self.beam.n_dof()], self.surface_distance);
        }
        let h = self.beam.element_length();
        let mut best = (0.0f64, 0.0);
        for e in 0..self.beam.n_elements() {
            let (a, b) = (e as f64 * h, (e + 1) as f64 * h);
            // Just inside the element so its own curvature is used at both ends.
            let inner = self.section_table.iter().flat_map(|t| t.stations.iter().copied()).filter(|&x| x > a + 1e-7 * h && x < b - 1e-7 * h);
            for x in [a + 1e-7 * h, b - 1e-7 * h].into_iter().chain(inner) {
                let s = self.surface_strain(qf, x);
                if s.abs() > best.0.abs() {
                    best = (s, x.clamp(0.0, self.beam.length()));
                }
            }
        }
        best
    }
}

/// A point of a geometric muscle path: fixed in its body, conditional
/// (OpenSim's ConditionalPathPoint: in the path only while a coordinate is in
/// a range) or moving (OpenSim's MovingPathPoint: its body-frame position a
/// function of coordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// Body it is in.
    pub body: BodyId,
    /// Position in the body frame [m]; for a moving point, its position at
    /// the coordinates' defaults (for summaries; the dynamics use [`PathPoint::moving`]).
    pub position: Vector3<f64>,
    /// When the point is active (`None`: always).
    pub active_when: Option<PointCondition>,
    /// The body-frame position as functions of coordinates (`None`: fixed at `position`).
    pub moving: Option<Box<[MovingComponent; 3]>>,
}

/// OpenSim's tolerance on a conditional path point's range (`ConditionalPathPoint::isActive`).
pub const CONDITION_TOLERANCE: f64 = 1e-5;

/// A conditional path point's condition: active while `lo − 1e-5 ≤ x ≤ hi + 1e-5`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointCondition {
    /// The coordinate `x`.
    pub source: AxisSource,
    /// `[lo, hi]` [rad or m].
    pub range: (f64, f64),
}

impl PointCondition {
    /// Whether the point is active at `q` (OpenSim's tolerance [`CONDITION_TOLERANCE`]).
    pub fn is_active(&self, q: &[f64], couplers: &[Coupler]) -> bool {
        let x = source_value(self.source, q, couplers).0;
        x >= self.range.0 - CONDITION_TOLERANCE && x <= self.range.1 + CONDITION_TOLERANCE
    }
}

/// One body-frame component of a moving path point, `r = f(clamp(x, lo, hi))`
/// [m] (OpenSim's `MovingPathPoint::getLocation` clamps to the coordinate's range).
#[derive(Debug, Clone, PartialEq)]
pub struct MovingComponent {
    /// `f` [m].
    pub function: Function,
    /// The coordinate `x` (`Fixed(0)` without one: OpenSim evaluates at 0).
    pub source: AxisSource,
    /// The coordinate's range `[lo, hi]`, if it has one.
    pub clamp: Option<(f64, f64)>,
}

impl MovingComponent {
    /// `(r, ∂r/∂q_c, c)` at `q`: `f(x)` and `f'(x) dx/dq_c` with `x` clamped
    /// (zero slope outside the range), `c` the index in `q` it moves with.
    pub fn eval(&self, q: &[f64], couplers: &[Coupler]) -> (f64, f64, Option<usize>) {
        let (x, dx, c) = source_value(self.source, q, couplers);
        match self.clamp {
            Some((lo, hi)) if x < lo || x > hi => (self.function.value(x.clamp(lo, hi)), 0.0, c),
            _ => {
                let e = self.function.eval(x);
                (e.value, e.d1 * dx, c)
            }
        }
    }
}

/// `(x, dx/dq_c, c)` of a coordinate source at `q` (a coupled coordinate
/// `scale f(q_i)` by the chain rule).
fn source_value(source: AxisSource, q: &[f64], couplers: &[Coupler]) -> (f64, f64, Option<usize>) {
    match source {
        AxisSource::Fixed(x) => (x, 0.0, None),
        AxisSource::Coordinate(c) => (q[c], 1.0, Some(c)),
        AxisSource::Coupled(k) => {
            let cp = &couplers[k];
            let (x, dx, _) = cp.eval(q[cp.independent]);
            (x, dx, Some(cp.independent))
        }
    }
}

/// A wrap surface fixed in a body (OpenSim's WrapCylinder, WrapSphere,
/// WrapEllipsoid): shape, size and quadrant ([`sinew_wrap::Surface`]) in a
/// frame W at `origin` in the body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct WrapSurface {
    /// Name.
    pub name: String,
    /// Body it is fixed in (on a flexible link, W moves and turns with the
    /// section at the station of its origin).
    pub body: BodyId,
    /// Shape, size and quadrant.
    pub surface: sinew_wrap::Surface,
    /// `X_BW`: the surface frame in the body frame.
    pub origin: Isometry3<f64>,
}

/// A wrap of a muscle path over a surface (OpenSim's PathWrap).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PathWrap {
    /// Index into [`Model::wrap_surfaces`].
    pub surface: usize,
    /// 0-based indices `(first, last)` into the muscle's `path_points`
    /// between which it may wrap (the whole path by default).
    pub range: (usize, usize),
}

/// A musculotendon actuator with a moment-arm path.
#[derive(Debug, Clone)]
pub struct Muscle {
    /// Name.
    pub name: String,
    /// The muscle model and its parameters: sinew's own (paper §1) or an OpenSim class.
    pub mtu: MuscleModel,
    /// Musculotendon length when every crossed joint is at zero [m].
    pub length_at_zero: f64,
    /// Moment arm polynomial per crossed joint (index into `Model::joints`).
    /// `l_mt(q) = length_at_zero − Σ_j ∫_0^{q_j} r_j(φ) dφ`, so `r_j = −∂l_mt/∂q_j`.
    pub moment_arms: Vec<(JointId, MomentArmPolynomial)>,
    /// A geometric path instead (if non-empty): `l_mt = Σ |p_{k+1} − p_k|`
    /// over the active points (segments over a wrap surface measured over it),
    /// and the generalized force on every speed `u_r` is `−F_t ∂l_mt/∂q_r`.
    pub path_points: Vec<PathPoint>,
    /// Wraps of the geometric path over surfaces, in order.
    pub wraps: Vec<PathWrap>,
}

/// The muscle model of a musculotendon actuator, with its parameters.
///
/// Both keep three ODE states per muscle ([`Model::n_muscle_states`]), the activation first:
/// sinew's `[a, x = l_m cos α, ẋ]`; an OpenSim class's `[a, s, 0]` with `s` the fiber length
/// (Thelen, Millard), the normalized tendon force (DeGroote) or unused (rigid tendon), and
/// an unused third slot held at 0 ([`sinew_muscle::opensim::muscle`]).
#[derive(Debug, Clone)]
pub enum MuscleModel {
    /// sinew's own model (paper §1): fiber mass (eq. 1.3), Zajac activation (eq. 1.1).
    Sinew(Musculotendon),
    /// One of OpenSim 4.6's muscle classes with OpenSim's equations (no fiber mass).
    OpenSim(OpenSimMuscle),
}

impl MuscleModel {
    /// sinew's own parameters, if this is sinew's model.
    pub fn sinew(&self) -> Option<&Musculotendon> {
        match self {
            MuscleModel::Sinew(m) => Some(m),
            MuscleModel::OpenSim(_) => None,
        }
    }
    /// sinew's own parameters, mutable, if this is sinew's model.
    pub fn sinew_mut(&mut self) -> Option<&mut Musculotendon> {
        match self {
            MuscleModel::Sinew(m) => Some(m),
            MuscleModel::OpenSim(_) => None,
        }
    }
    /// The OpenSim class, if this is one.
    pub fn opensim(&self) -> Option<&OpenSimMuscle> {
        match self {
            MuscleModel::Sinew(_) => None,
            MuscleModel::OpenSim(m) => Some(m),
        }
    }
    /// The model's name in the YAML (`sinew`, `opensim_thelen2003`, …).
    pub fn name(&self) -> &'static str {
        match self {
            MuscleModel::Sinew(_) => "sinew",
            MuscleModel::OpenSim(OpenSimMuscle::Thelen2003(_)) => "opensim_thelen2003",
            MuscleModel::OpenSim(OpenSimMuscle::Millard2012(_)) => "opensim_millard2012",
            MuscleModel::OpenSim(OpenSimMuscle::DeGroote2016(_)) => "opensim_degroote2016",
        }
    }
    /// Maximum isometric force `F_o` [N].
    pub fn max_isometric_force(&self) -> f64 {
        match self {
            MuscleModel::Sinew(m) => m.max_isometric_force,
            MuscleModel::OpenSim(m) => m.sizes().0,
        }
    }
    /// Optimal fiber length `l_o` [m].
    pub fn optimal_fiber_length(&self) -> f64 {
        match self {
            MuscleModel::Sinew(m) => m.optimal_fiber_length,
            MuscleModel::OpenSim(m) => m.sizes().1,
        }
    }
    /// Tendon slack length `l_ts` [m].
    pub fn tendon_slack_length(&self) -> f64 {
        match self {
            MuscleModel::Sinew(m) => m.tendon.slack_length,
            MuscleModel::OpenSim(m) => m.sizes().2,
        }
    }
    /// The activation at which `da/dt = 0` under a constant excitation `u`.
    pub fn steady_state_activation(&self, excitation: f64) -> f64 {
        match self {
            MuscleModel::Sinew(m) => m.activation.steady_state(excitation),
            MuscleModel::OpenSim(m) => m.steady_state_activation(excitation),
        }
    }
    /// `∂(da/dt)/∂u` at excitation `u` and activation `a` [1/s].
    pub fn activation_excitation_derivative(&self, excitation: f64, activation: f64) -> f64 {
        match self {
            MuscleModel::Sinew(m) => m.activation.excitation_derivative(excitation, activation),
            MuscleModel::OpenSim(m) => m.activation_excitation_derivative(excitation, activation),
        }
    }
    /// Names of the three state slots (`activation`, …; `unused` for a slot held at 0).
    pub fn state_names(&self) -> [&'static str; 3] {
        match self {
            MuscleModel::Sinew(_) => ["activation", "fiber_length_along_tendon", "fiber_velocity_along_tendon"],
            MuscleModel::OpenSim(m) => match m.second_state() {
                SecondState::FiberLength => ["activation", "fiber_length", "unused"],
                SecondState::NormalizedTendonForce => ["activation", "normalized_tendon_force", "unused"],
                SecondState::Unused => ["activation", "unused_1", "unused_2"],
            },
        }
    }
}

/// A passive joint moment (paper eq. 2.14) on one joint.
#[derive(Debug, Clone)]
pub struct PassiveMoment {
    /// Joint it acts on.
    pub joint: JointId,
    /// Parameters.
    pub law: PassiveJointMoment,
}

impl Model {
    /// Body index by name.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name)
    }
    /// Joint index by name.
    pub fn joint_id(&self, name: &str) -> Option<JointId> {
        self.joints.iter().position(|j| j.name == name)
    }
    /// A joint coordinate by name (a single-coordinate URDF joint's is named after the joint).
    pub fn coordinate(&self, name: &str) -> Option<&Coordinate> {
        self.coordinates.iter().find(|c| c.name == name)
    }
    /// Index in `q` of the joint coordinate `name`, if it is one of the generalized coordinates.
    pub fn coord_index(&self, name: &str) -> Option<usize> {
        match self.coordinate(name)?.role {
            CoordinateRole::Independent(c) => Some(c),
            _ => None,
        }
    }
    /// Names of the joint coordinates in `q` order (`n_joint_coords` of them).
    pub fn coordinate_names(&self) -> impl Iterator<Item = &str> {
        self.coordinates.iter().filter(|c| matches!(c.role, CoordinateRole::Independent(_))).map(|c| c.name.as_str())
    }
    /// Value of every joint coordinate (as [`Model::coordinates`]) at `q`:
    /// `q[c]`, a coupled one `scale · f(q_i)`, a locked one its default.
    pub fn coordinate_values(&self, q: &[f64]) -> Vec<f64> {
        self.coordinates
            .iter()
            .map(|c| match c.role {
                CoordinateRole::Independent(i) => q[i],
                CoordinateRole::Coupled(k) => self.couplers[k].eval(q[self.couplers[k].independent]).0,
                CoordinateRole::Locked => c.default,
            })
            .collect()
    }
    /// Muscle index by name.
    pub fn muscle_id(&self, name: &str) -> Option<usize> {
        self.muscles.iter().position(|m| m.name == name)
    }
    /// Number of muscle states (3 per muscle, activation first; [`MuscleModel`]).
    pub fn n_muscle_states(&self) -> usize {
        3 * self.muscles.len()
    }
    /// Length of the ODE state vector `[q, u, muscle states]`.
    pub fn n_states(&self) -> usize {
        2 * self.n_coords + self.n_muscle_states()
    }
}
