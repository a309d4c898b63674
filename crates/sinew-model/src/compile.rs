//! Compiling a parsed [`ModelSpec`] and its URDF into a [`Model`].

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Unit, Vector3};
use sinew_beam::{HermiteBeam, Section, SectionTorsion};
use sinew_muscle::{
    Activation, ActiveForceLength, DEFAULT_SPECIFIC_TENSION, ForceVelocity, MUSCLE_DENSITY, MomentArmPolynomial,
    MuscleError, Musculotendon, NaturalCubicSpline, PassiveForceLength, PassiveJointMoment, Tendon,
    ThelenActiveForceLength, ThelenForceVelocity, ThelenPassiveForceLength, mass_from_pcsa,
};

use crate::error::ModelError;
use crate::limits::*;
use crate::locate::FieldPath;
use crate::model::*;
use crate::spec::*;
use crate::urdf::{UCtx, inertia_matrix, inertia_problem, read_urdf, urdf_line_of_joint};
use crate::section::{LinkContext, compile_section};
use crate::{Ctx, content_hash, custom};

type R<T> = Result<T, ModelError>;

fn fmt3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", crate::num(v[0]), crate::num(v[1]), crate::num(v[2]))
}

/// `v` as a unit vector, normalized safely: scaled by its largest component
/// first, so no component overflows or underflows when squared. `None` for a
/// non-finite or zero vector.
pub(crate) fn safe_unit(v: &[f64; 3]) -> Option<Unit<Vector3<f64>>> {
    if !v.iter().all(|c| c.is_finite()) {
        return None;
    }
    let big = v.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    if big == 0.0 {
        return None;
    }
    let x = Vector3::from(*v);
    // Directly when the norm is safe (the result is then bit for bit the plain
    // normalization), scaled first when squaring would overflow or underflow.
    if (1e-150..1e150).contains(&big) { Some(Unit::new_normalize(x)) } else { Some(Unit::new_normalize(x / big)) }
}

impl Ctx<'_> {
    /// A finite number of magnitude at most [`MAX_MAGNITUDE`].
    pub(crate) fn finite(&self, p: &FieldPath, v: f64, unit: &str) -> R<f64> {
        if v.is_finite() && v.abs() <= MAX_MAGNITUDE {
            Ok(v)
        } else {
            Err(self.invalid(p, format!("a finite number [{unit}], at most {MAX_MAGNITUDE:e} in magnitude"), crate::num(v)))
        }
    }
    /// A number in [[`MIN_POSITIVE`], [`MAX_MAGNITUDE`]].
    pub(crate) fn positive(&self, p: &FieldPath, v: f64, unit: &str) -> R<f64> {
        self.positive_max(p, v, MAX_MAGNITUDE, unit)
    }
    /// A number in [[`MIN_POSITIVE`], `max`].
    pub(crate) fn positive_max(&self, p: &FieldPath, v: f64, max: f64, unit: &str) -> R<f64> {
        self.positive_in(p, v, MIN_POSITIVE, max, unit)
    }
    /// A number in [`min`, `max`], `min > 0`.
    pub(crate) fn positive_in(&self, p: &FieldPath, v: f64, min: f64, max: f64, unit: &str) -> R<f64> {
        if v.is_finite() && (min..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(p, format!("a finite number > 0 [{unit}], in [{min:e}, {max:e}]"), crate::num(v)))
        }
    }
    /// A number in [0, [`MAX_MAGNITUDE`]].
    pub(crate) fn non_negative(&self, p: &FieldPath, v: f64, unit: &str) -> R<f64> {
        self.non_negative_max(p, v, MAX_MAGNITUDE, unit)
    }
    /// A number in [0, `max`].
    pub(crate) fn non_negative_max(&self, p: &FieldPath, v: f64, max: f64, unit: &str) -> R<f64> {
        if v.is_finite() && (0.0..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(p, format!("a finite number >= 0 [{unit}], at most {max:e}"), crate::num(v)))
        }
    }
    /// Three finite numbers, each at most [`MAX_MAGNITUDE`] in magnitude.
    pub(crate) fn vec3(&self, p: &FieldPath, v: &[f64; 3], unit: &str) -> R<Vector3<f64>> {
        self.vec3_max(p, v, MAX_MAGNITUDE, unit)
    }
    /// Three finite numbers, each at most `max` in magnitude.
    pub(crate) fn vec3_max(&self, p: &FieldPath, v: &[f64; 3], max: f64, unit: &str) -> R<Vector3<f64>> {
        if v.iter().all(|x| x.is_finite() && x.abs() <= max) {
            Ok(Vector3::from(*v))
        } else {
            Err(self.invalid(p, format!("three finite numbers [{unit}], each at most {max:e} in magnitude"), fmt3(v)))
        }
    }
    fn direction(&self, p: &FieldPath, v: &[f64; 3]) -> R<Unit<Vector3<f64>>> {
        safe_unit(v).ok_or_else(|| self.invalid(p, "a finite, non-zero direction vector (it is normalized on load)", fmt3(v)))
    }
    pub(crate) fn muscle_err(&self, p: &FieldPath, source: MuscleError) -> ModelError {
        ModelError::Muscle { at: self.at(p), field: p.to_string(), source }
    }
}

/// YAML field (relative to the muscle) of a `sinew-muscle` parameter name.
fn muscle_field(parameter: &str) -> &'static str {
    match parameter {
        "max_isometric_force" | "tendon.f_o" => "max_isometric_force",
        "optimal_fiber_length" => "optimal_fiber_length",
        "pennation_at_optimal" => "pennation_at_optimal",
        "max_contraction_velocity" => "max_contraction_velocity",
        "mass" => "mass",
        "damping" => "damping",
        "tendon.slack_length" => "tendon_slack_length",
        "tendon.strain_at_f0" => "tendon.strain_at_max_force",
        "tendon.k_te" => "tendon.k_te",
        "tendon.k_tl" => "tendon.k_tl",
        "tendon.f_tc" => "tendon.f_tc",
        "activation.tau_act" => "activation.tau_act",
        p if p.starts_with("activation") => "activation.tau_deact",
        "active_force_length.gamma" => "active_force_length.gamma",
        "passive_force_length.k_pe" => "passive_force_length.k_pe",
        "passive_force_length.e0" => "passive_force_length.e0",
        "force_velocity.af" => "force_velocity.af",
        "force_velocity.flen" => "force_velocity.flen",
        "path.length_at_zero" => "path.length_at_zero",
        "moment_arm.coefficients" => "path.moment_arms",
        _ => "",
    }
}

fn error_parameter(e: &MuscleError) -> &'static str {
    match e {
        MuscleError::NonFinite { parameter, .. } | MuscleError::OutOfRange { parameter, .. } => parameter,
        MuscleError::InconsistentTendonStiffness { .. } => "tendon.k_te",
        _ => "",
    }
}

/// Path of a muscle-crate error relative to muscle path `m`.
fn muscle_path(m: &FieldPath, e: &MuscleError) -> FieldPath {
    let mut p = m.clone();
    let f = muscle_field(error_parameter(e));
    for k in f.split('.').filter(|k| !k.is_empty()) {
        p = p.key(k);
    }
    p
}

fn spline(y: &Ctx<'_>, p: &FieldPath, xs: &[f64], ys: &[f64]) -> R<NaturalCubicSpline> {
    NaturalCubicSpline::new(xs.to_vec(), ys.to_vec()).map_err(|e| {
        let sub = match &e {
            MuscleError::NonFinite { parameter, .. } if parameter.contains('y') => p.key("y"),
            MuscleError::SplineLengthMismatch { .. } => p.key("y"),
            _ => p.key("x"),
        };
        y.muscle_err(&sub, e)
    })
}

struct Flex {
    link: usize,
    axis: Unit<Vector3<f64>>,
    bending: Unit<Vector3<f64>>,
    beam: HermiteBeam,
    rho: f64,
    spec_index: usize,
    tip: Option<(f64, Vector3<f64>, Matrix3<f64>)>,
    planes: usize,
    i1: f64,
    i2: f64,
    ip: f64,
    torsion: Option<Torsion>,
    axial: Option<Axial>,
    section: Section,
    surface: f64,
    table: Option<SectionTable>,
}

/// Default Poisson's ratio of cortical bone (see `docs/model-format.md`).
pub const DEFAULT_POISSONS_RATIO: f64 = 0.3;

/// The section of a flexible link for stress recovery: EA from `axial`, else
/// the link's `area` (E · area), else none (bending only); the outer semi-axes
/// `surface_distance` and `surface_distance_2` (default the first); ν.
fn section_of(y: &Ctx<'_>, p: &FieldPath, f: &FlexibleLinkSpec, surface: f64, i1: f64, i2: f64, torsion: Option<Torsion>, axial: Option<Axial>) -> R<Section> {
    let b = match f.surface_distance_2 {
        Some(v) => y.positive(&p.key("surface_distance_2"), v, "m")?,
        None => surface,
    };
    let nu = match f.poissons_ratio {
        Some(v) if (0.0..=0.5).contains(&v) => v,
        Some(v) => return Err(y.invalid(&p.key("poissons_ratio"), "a Poisson's ratio in [0, 0.5] (dimensionless)", crate::num(v))),
        None => DEFAULT_POISSONS_RATIO,
    };
    let e = f.youngs_modulus;
    Ok(Section {
        youngs_modulus: e,
        poissons_ratio: nu,
        axial_stiffness: axial.map(|a| a.ea).or(f.area.map(|a| e * a)),
        bending_stiffness: [e * i1, e * i2],
        torsion: torsion.map(|t| SectionTorsion { gj: t.gj, shear_modulus: t.shear_modulus }),
        semi_axes: [surface, b],
    })
}

pub(crate) fn compile(spec: &ModelSpec, y: &Ctx<'_>, urdf_text: &str, urdf_file: &Path) -> R<Model> {
    let root = FieldPath::root();
    let gravity = y.vec3_max(&root.key("gravity"), &spec.gravity, MAX_GRAVITY, "m/s²")?;

    let u = UCtx { text: urdf_text, file: urdf_file };
    let is_flexible = |name: &str| spec.flexible_links.iter().any(|f| f.link == name);
    let tree = read_urdf(&u, &|name| !is_flexible(name))?;
    let link_names = || tree.links.iter().map(|l| l.name.as_str()).collect::<Vec<_>>().join(", ");
    let joint_names = || {
        tree.joints.iter().filter(|j| j.kind != JointKind::Fixed).map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ")
    };

    // Flexible links.
    let mut flex: Vec<Flex> = Vec::new();
    for (i, f) in spec.flexible_links.iter().enumerate() {
        let p = root.key("flexible_links").index(i);
        let Some(link) = tree.link_id(&f.link) else {
            return Err(y.invalid(&p.key("link"), format!("the name of a URDF link (one of: {})", link_names()), format!("{:?}", f.link)));
        };
        if spec.flexible_links[..i].iter().any(|g| g.link == f.link) {
            return Err(y.invalid(&p.key("link"), "a link not already listed in flexible_links", format!("{:?} a second time", f.link)));
        }
        let length = y.positive_max(&p.key("length"), f.length, MAX_LENGTH, "m")?;
        let axis = y.direction(&p.key("axis"), &f.axis)?;
        let bp = p.key("bending_direction");
        let bending = y.direction(&bp, &f.bending_direction)?;
        let dot = axis.dot(&bending);
        if dot.abs() > 1e-6 {
            return Err(y.invalid(
                &bp,
                format!("a direction perpendicular to axis {} (|axis·bending| <= 1e-6 after normalizing)", fmt3(&f.axis)),
                format!("{} (axis·bending = {dot:.6})", fmt3(&f.bending_direction)),
            ));
        }
        y.positive(&p.key("youngs_modulus"), f.youngs_modulus, "Pa")?;
        let table = match &f.section {
            None => None,
            Some(sec) => {
                let ctx = LinkContext {
                    length,
                    youngs_modulus: f.youngs_modulus,
                    planes: if f.bending_planes == 2 { 2 } else { 1 },
                    shear_modulus: f.torsion.as_ref().map(|t| t.shear_modulus),
                    axial: f.axial.is_some(),
                };
                Some(compile_section(y, &p, sec, &ctx)?)
            }
        };
        // A quantity's uniform field, or its table column (its length average), exactly one of them.
        let one_of = |name: &str, key: &FieldPath, uniform: Option<f64>, column: Option<&sinew_beam::Profile>, scale: f64, unit: &str| -> R<f64> {
            match (uniform, column) {
                (Some(v), None) => y.positive(key, v, unit),
                (None, Some(c)) => Ok(c.mean(length) / scale),
                (Some(_), Some(_)) => Err(y.invalid(key, format!("{name} either here or as a column of `section`, not both"), "both")),
                (None, None) => Err(y.invalid(key, format!("a value for {name} [{unit}] (or a `section` table column)"), "none")),
            }
        };
        let i1 = one_of("second_moment_of_area", &p.key("second_moment_of_area"), f.second_moment_of_area, table.as_ref().and_then(|t| t.ei[0].as_ref()), f.youngs_modulus, "m^4")?;
        let surface = one_of("surface_distance", &p.key("surface_distance"), f.surface_distance, table.as_ref().and_then(|t| t.surface_distance.as_ref()), 1.0, "m")?;
        let rho_column = table.as_ref().and_then(|t| t.mass_per_length.as_ref());
        let rho = match (f.mass_per_length, f.density, f.area) {
            (None, None, _) if let Some(c) = rho_column => c.mean(length),
            _ if rho_column.is_some() => {
                return Err(y.invalid(&p.key("mass_per_length"), "no uniform mass_per_length or density when `section` gives mass_per_length", "both"));
            }
            (Some(r), None, None) => y.positive(&p.key("mass_per_length"), r, "kg/m")?,
            (None, Some(d), Some(a)) => {
                y.positive(&p.key("density"), d, "kg/m³")? * y.positive(&p.key("area"), a, "m²")?
            }
            (None, None, None) => {
                let m = tree.links[link].mass;
                if m.is_nan() || m <= 0.0 {
                    return Err(u_invalid_mass(&u, &f.link, m));
                }
                m / length
            }
            (Some(_), _, _) => {
                return Err(y.invalid(&p.key("mass_per_length"), "either mass_per_length or density + area, not both", "mass_per_length together with density/area"));
            }
            (None, Some(_), None) => {
                return Err(y.invalid(&p.key("density"), "density together with area [m²]", "density without area"));
            }
            (None, None, Some(_)) => {
                return Err(y.invalid(&p.key("area"), "area together with density [kg/m³]", "area without density"));
            }
        };
        let ep = p.key("elements");
        if !(1..=MAX_ELEMENTS).contains(&f.elements) {
            return Err(y.invalid(&ep, format!("an integer >= 1 (number of Hermite elements), at most {MAX_ELEMENTS}"), f.elements.to_string()));
        }
        let n = usize::try_from(f.elements).unwrap_or(usize::MAX);
        let beam = HermiteBeam::new(length, n).map_err(|source| ModelError::Beam { at: y.at(&ep), field: ep.to_string(), source })?;
        y.non_negative(&p.key("damping"), f.damping, "N s/m²")?;
        y.non_negative(&p.key("stiffness_damping"), f.stiffness_damping, "s")?;
        if let Some(ys) = f.yield_strain {
            y.positive_max(&p.key("yield_strain"), ys, 1.0, "-")?;
        }
        let tip = match &f.tip_body {
            None => None,
            Some(t) => {
                let tp = p.key("tip_body");
                let m = y.positive_max(&tp.key("mass"), t.mass, MAX_MASS, "kg")?;
                let ip = tp.key("inertia");
                let i_tip = match t.inertia {
                    InertiaSpec::Isotropic(j) => Matrix3::identity() * y.non_negative_max(&ip, j, MAX_INERTIA, "kg m²")?,
                    InertiaSpec::Components(c) => {
                        for (k, v) in [("ixx", c.ixx), ("iyy", c.iyy), ("izz", c.izz), ("ixy", c.ixy), ("ixz", c.ixz), ("iyz", c.iyz)] {
                            if !(v.is_finite() && v.abs() <= MAX_INERTIA) {
                                return Err(y.invalid(&ip.key(k), format!("a finite number [kg m²], at most {MAX_INERTIA:e} in magnitude"), crate::num(v)));
                            }
                        }
                        let m3 = inertia_matrix(c.ixx, c.iyy, c.izz, c.ixy, c.ixz, c.iyz);
                        if let Some(prob) = inertia_problem(&m3, false) {
                            return Err(y.invalid(&ip, "a positive semidefinite inertia tensor about the tip point [kg m²]", prob));
                        }
                        m3
                    }
                };
                let d = y.vec3_max(&tp.key("com_offset"), &t.com_offset, MAX_LENGTH, "m")?;
                // Parallel-axis theorem: inertia about the centre of mass.
                let i_com = i_tip - m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
                if let Some(prob) = inertia_problem(&i_com, false) {
                    return Err(y.invalid(
                        &ip,
                        "an inertia about the tip point at least the point-mass inertia m(|d|² 1 − d dᵀ) of the offset centre of mass",
                        format!("inertia about the centre of mass with {prob}"),
                    ));
                }
                Some((m, d, i_com))
            }
        };
        let pl = p.key("bending_planes");
        let planes = match f.bending_planes {
            1 => 1,
            2 => 2,
            k => return Err(y.invalid(&pl, "1 or 2 (bending planes)", k.to_string())),
        };
        let i2 = match f.second_moment_of_area_2 {
            Some(v) => {
                let v = y.positive(&p.key("second_moment_of_area_2"), v, "m^4")?;
                if planes == 1 {
                    return Err(y.invalid(&p.key("second_moment_of_area_2"), "bending_planes: 2 (a second-plane I is used only then)", "bending_planes: 1"));
                }
                v
            }
            None => match &table {
                Some(t) => t.ei[1].as_ref().map_or(i1, |c| c.mean(length) / f.youngs_modulus),
                None => i1,
            },
        };
        if f.second_moment_of_area_2.is_some() && table.is_some() {
            return Err(y.invalid(&p.key("second_moment_of_area_2"), "no uniform second_moment_of_area_2 with a `section` table (its column, or its second_moment_of_area column, is used)", "both"));
        }
        let ip_field = |tp: Option<&TorsionSpec>| -> R<f64> {
            match (f.rotary_inertia_per_length, tp.and_then(|t| t.rotary_inertia_per_length)) {
                (Some(_), Some(_)) => Err(y.invalid(
                    &p.key("torsion").key("rotary_inertia_per_length"),
                    "rotary_inertia_per_length given once (on the link or in torsion)",
                    "both",
                )),
                (Some(v), None) => y.non_negative_max(&p.key("rotary_inertia_per_length"), v, MAX_ROTARY_INERTIA, "kg m"),
                (None, Some(v)) => y.positive_max(&p.key("torsion").key("rotary_inertia_per_length"), v, MAX_ROTARY_INERTIA, "kg m"),
                (None, None) => Ok(0.0),
            }
        };
        let ip = ip_field(f.torsion.as_ref())?;
        let torsion = match &f.torsion {
            None => None,
            Some(t) => {
                let tp = p.key("torsion");
                let g = y.positive(&tp.key("shear_modulus"), t.shear_modulus, "Pa")?;
                let j = one_of("torsion_constant", &tp.key("torsion_constant"), t.torsion_constant, table.as_ref().and_then(|t| t.gj.as_ref()), g, "m^4")?;
                let damping = y.non_negative(&tp.key("damping"), t.damping, "s")?;
                if ip <= 0.0 {
                    return Err(y.invalid(
                        &p.key("rotary_inertia_per_length"),
                        "a number > 0 [kg m] (a twisting link needs its section inertia about the axis)",
                        "0 or absent",
                    ));
                }
                Some(Torsion { gj: g * j, shear_modulus: g, damping })
            }
        };
        let axial = match &f.axial {
            None => None,
            Some(a) => {
                let ap = p.key("axial");
                let ea_column = table.as_ref().and_then(|t| t.ea.as_ref());
                if let (Some(_), Some(_)) = (a.area, ea_column) {
                    return Err(y.invalid(&ap.key("area"), "the axial area either here or as the `area` column of `section`, not both", "both"));
                }
                let area = match (a.area, f.area) {
                    _ if let Some(c) = ea_column => c.mean(length) / f.youngs_modulus,
                    (Some(v), _) => y.positive(&ap.key("area"), v, "m²")?,
                    (None, Some(v)) => v,
                    (None, None) => return Err(y.invalid(&ap.key("area"), "a cross-section area [m²] (here or as the link's area)", "none")),
                };
                let damping = y.non_negative(&ap.key("damping"), a.damping, "s")?;
                Some(Axial { ea: f.youngs_modulus * area, damping })
            }
        };
        let section = section_of(y, &p, f, surface, i1, i2, torsion, axial)?;
        flex.push(Flex { link, axis, bending, beam, rho, spec_index: i, tip, planes, i1, i2, ip, torsion, axial, surface, table, section });
    }

    // Bodies and joints in tree order.
    let mut bodies: Vec<Body> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    let mut body_of_link = vec![usize::MAX; tree.links.len()];
    let mut flex_body = vec![usize::MAX; flex.len()];
    let mut n_joint_coords = 0usize;
    let mut coordinates: Vec<Coordinate> = Vec::new();
    let urdf_joints: Vec<(String, JointKind)> = tree.joints.iter().map(|j| (j.name.clone(), j.kind)).collect();
    let custom_of = custom::custom_entries(y, spec, &urdf_joints)?;
    for &l in &tree.order {
        let link = &tree.links[l];
        let fi = flex.iter().position(|f| f.link == l);
        let id = bodies.len();
        body_of_link[l] = id;
        let parent_joint = match tree.parent_joint[l] {
            None => None,
            Some(uj) => {
                let j = &tree.joints[uj];
                let parent = body_of_link[j.parent];
                // Attachment station on a flexible parent.
                if let Some(pf) = flex.iter().find(|f| f.link == j.parent) {
                    let s = j.origin.translation.vector.dot(&pf.axis);
                    let len = pf.beam.length();
                    if !(s >= -1e-9 && s <= len + 1e-9 * len.max(1.0)) {
                        return Err(ModelError::Invalid {
                            at: crate::error::Location { file: urdf_file.to_path_buf(), line: urdf_line_of_joint(urdf_text, &j.name) },
                            field: format!("joint[{}].origin", j.name),
                            expected: format!(
                                "an origin whose component along the beam axis of flexible link {:?} is a station in [0, {len}] m",
                                tree.links[j.parent].name
                            ),
                            found: format!("{s} m"),
                        });
                    }
                }
                let jid = joints.len();
                let (kind, coord, custom) = match custom_of[uj] {
                    Some(ci) => {
                        let cj = custom::compile_joint(y, spec, ci, jid, &mut coordinates, &mut n_joint_coords)?;
                        (JointKind::Custom, None, Some(Box::new(cj)))
                    }
                    None if j.kind == JointKind::Fixed => (JointKind::Fixed, None, None),
                    None => {
                        n_joint_coords += 1;
                        let c = n_joint_coords - 1;
                        let motion = if j.kind == JointKind::Prismatic { Motion::Translational } else { Motion::Rotational };
                        let role = CoordinateRole::Independent(c);
                        coordinates.push(Coordinate { name: j.name.clone(), joint: jid, motion, default: 0.0, range: j.limits, clamped: false, role });
                        (j.kind, Some(c), None)
                    }
                };
                joints.push(Joint {
                    name: j.name.clone(),
                    kind,
                    parent,
                    child: id,
                    origin: j.origin,
                    axis: j.axis,
                    limits: if custom.is_some() { None } else { j.limits },
                    coord,
                    custom,
                });
                Some(joints.len() - 1)
            }
        };
        let (mass, com, inertia) = match fi {
            Some(_) => (0.0, Vector3::zeros(), Matrix3::zeros()),
            None => (link.mass, link.com, link.inertia),
        };
        bodies.push(Body {
            name: link.name.clone(),
            mass,
            com,
            inertia,
            parent_joint,
            flexible: fi.map(|k| flex[k].spec_index),
            collisions: link.collisions.clone(),
        });
        if let Some(k) = fi {
            flex_body[k] = id;
            if let Some((m, d, i_com)) = flex[k].tip {
                let tip_id = bodies.len();
                let name = format!("{}.tip", link.name);
                joints.push(Joint {
                    name: name.clone(),
                    kind: JointKind::Fixed,
                    parent: id,
                    child: tip_id,
                    origin: Isometry3::from_parts(nalgebra::Translation3::from(flex[k].axis.into_inner() * flex[k].beam.length()), nalgebra::UnitQuaternion::identity()),
                    axis: Vector3::x_axis(),
                    limits: None,
                    coord: None,
                    custom: None,
                });
                bodies.push(Body {
                    name,
                    mass: m,
                    com: d,
                    inertia: i_com,
                    parent_joint: Some(joints.len() - 1),
                    flexible: None,
                    collisions: Vec::new(),
                });
            }
        }
    }

    custom::check_unique_names(y, spec, &coordinates, &joints)?;
    let couplers = custom::compile_couplers(y, spec, &coordinates)?;

    // Flexible links, in YAML order, coordinates after the joint coordinates.
    let mut flexible = Vec::with_capacity(flex.len());
    let mut offset = n_joint_coords;
    for (k, f) in flex.iter().enumerate() {
        let s = &spec.flexible_links[f.spec_index];
        flexible.push(FlexibleLink {
            body: flex_body[k],
            beam: f.beam,
            axis: f.axis,
            bending: f.bending,
            youngs_modulus: s.youngs_modulus,
            second_moment: f.i1,
            mass_per_length: f.rho,
            surface_distance: f.surface,
            damping: s.damping,
            stiffness_damping: s.stiffness_damping,
            yield_strain: s.yield_strain,
            coord_offset: offset,
            bending_planes: f.planes,
            second_moment_2: f.i2,
            rotary_inertia_per_length: f.ip,
            torsion: f.torsion,
            axial: f.axial,
            geometric_stiffening: s.geometric_stiffening,
            section: f.section,
            section_table: f.table.clone(),
        });
        offset += flexible.last().map_or(0, FlexibleLink::n_dof);
    }
    let n_coords = offset;

    // A moving joint by name, for passive moments and moment arms.
    let moving_joint = |p: &FieldPath, name: &str| -> R<JointId> {
        match joints.iter().position(|j| j.name == name) {
            Some(j) if joints[j].kind == JointKind::Custom => Err(y.invalid(
                p,
                format!("a single-coordinate (revolute, continuous or prismatic) URDF joint (one of: {})", joint_names()),
                format!("{name:?}, a custom joint (passive moments and moment-arm polynomials on its coordinates are not supported; use a geometric path)"),
            )),
            Some(j) if joints[j].kind != JointKind::Fixed => Ok(j),
            Some(_) => Err(y.invalid(p, format!("a moving (non-fixed) URDF joint (one of: {})", joint_names()), format!("{name:?}, a fixed joint"))),
            None => Err(y.invalid(p, format!("the name of a moving URDF joint (one of: {})", joint_names()), format!("{name:?}"))),
        }
    };

    // Passive joint moments.
    let mut passive_moments = Vec::with_capacity(spec.passive_joint_moments.len());
    for (i, pm) in spec.passive_joint_moments.iter().enumerate() {
        let p = root.key("passive_joint_moments").index(i);
        let joint = moving_joint(&p.key("joint"), &pm.joint)?;
        if spec.passive_joint_moments[..i].iter().any(|o| o.joint == pm.joint) {
            return Err(y.invalid(&p.key("joint"), "a joint with no other passive moment entry", format!("{:?} a second time", pm.joint)));
        }
        y.non_negative(&p.key("k1"), pm.k1, "N m")?;
        y.positive_max(&p.key("k2"), pm.k2, MAX_EXPONENT_RATE, "1/rad")?;
        y.non_negative(&p.key("k3"), pm.k3, "N m")?;
        y.positive_max(&p.key("k4"), pm.k4, MAX_EXPONENT_RATE, "1/rad")?;
        y.non_negative(&p.key("c"), pm.c, "N m s/rad")?;
        let lo = y.finite(&p.key("theta_min"), pm.theta_min, "rad")?;
        let hi = y.finite(&p.key("theta_max"), pm.theta_max, "rad")?;
        if hi <= lo {
            return Err(y.invalid(&p.key("theta_max"), format!("a number > theta_min = {lo} [rad]"), crate::num(hi)));
        }
        let law = PassiveJointMoment { k1: pm.k1, k2: pm.k2, k3: pm.k3, k4: pm.k4, c: pm.c, theta_min: lo, theta_max: hi };
        law.validate().map_err(|e| {
            let f = error_parameter(&e).trim_start_matches("passive.");
            y.muscle_err(&if f.is_empty() { p.clone() } else { p.key(f) }, e)
        })?;
        passive_moments.push(PassiveMoment { joint, law });
    }

    // Wrap surfaces, then muscles.
    let mut cx = crate::paths::PathContext { bodies: &bodies, flexible: &flexible, coordinates: &coordinates, couplers: &couplers, surfaces: &[] };
    let wrap_surfaces = crate::paths::compile_surfaces(y, spec, &cx)?;
    cx.surfaces = &wrap_surfaces;
    let mut muscles = Vec::with_capacity(spec.muscles.len());
    for (i, ms) in spec.muscles.iter().enumerate() {
        let p = root.key("muscles").index(i);
        if ms.name.trim().is_empty() {
            return Err(y.invalid(&p.key("name"), "a non-empty muscle name", format!("{:?}", ms.name)));
        }
        if spec.muscles[..i].iter().any(|o| o.name == ms.name) {
            return Err(y.invalid(&p.key("name"), "a unique muscle name", format!("{:?} a second time", ms.name)));
        }
        muscles.push(compile_muscle(y, &p, ms, &moving_joint, &cx)?);
    }

    check_state_count(y, n_coords, muscles.len())?;

    let lp = root.key("joint_limits");
    let jl = &spec.joint_limits;
    let joint_limits = if jl.enforce {
        Some(LimitLaw {
            stiffness: y.positive(&lp.key("stiffness"), jl.stiffness, "N m/radⁿ")?,
            exponent: {
                let n = y.positive_max(&lp.key("exponent"), jl.exponent, 10.0, "-")?;
                if n < 1.0 {
                    return Err(y.invalid(&lp.key("exponent"), "a number >= 1 (a stop force with continuous stiffness)", crate::num(n)));
                }
                n
            },
            dissipation: y.non_negative(&lp.key("dissipation"), jl.dissipation, "s/rad")?,
        })
    } else {
        None
    };

    Ok(Model {
        name: spec.name.clone(),
        source: ModelSource {
            yaml: y.file.to_path_buf(),
            urdf: urdf_file.to_path_buf(),
            content_hash: content_hash(y.text, urdf_text),
        },
        gravity,
        bodies,
        joints,
        flexible,
        muscles,
        passive_moments,
        joint_limits,
        coordinates,
        couplers,
        n_joint_coords,
        n_coords,
        wrap_surfaces,
    })
}

/// The model's ODE state (`2 n_coords + 3 muscles`) fits [`MAX_STATES`]; the
/// error names the part that makes it too big.
fn check_state_count(y: &Ctx<'_>, n_coords: usize, n_muscles: usize) -> R<()> {
    let states = 2 * n_coords + 3 * n_muscles;
    if states <= MAX_STATES {
        return Ok(());
    }
    let field = if 2 * n_coords > MAX_STATES / 2 { "flexible_links" } else { "muscles" };
    Err(y.invalid(
        &FieldPath::root().key(field),
        format!("a model of at most {MAX_STATES} state components (2 per generalized coordinate, 3 per muscle)"),
        format!("{states} ({n_coords} coordinates, {n_muscles} muscles)"),
    ))
}

fn u_invalid_mass(u: &UCtx<'_>, link: &str, m: f64) -> ModelError {
    ModelError::Invalid {
        at: crate::error::Location { file: u.file.to_path_buf(), line: crate::locate::urdf_line(u.text, "link", link, Some("mass")) },
        field: format!("link[{link}].inertial.mass"),
        expected: "a finite number > 0 [kg] (the default mass_per_length of flexible link is URDF mass / length)".into(),
        found: crate::num(m),
    }
}

/// A field sinew's own muscle model requires: `Invalid` naming it when absent.
fn required<'s, T>(y: &Ctx<'_>, p: &FieldPath, key: &str, v: Option<&'s T>) -> R<&'s T> {
    v.ok_or_else(|| y.invalid(&p.key(key), format!("a value for required field `{key}` (muscle model `sinew`)"), "none"))
}

/// sinew's own musculotendon (paper §1) from a muscle with `model: sinew`; `sizes` are the
/// checked `[F_o, l_o, l_ts, v_max]`.
fn sinew_muscle_model(y: &Ctx<'_>, p: &FieldPath, ms: &MuscleSpec, sizes: [f64; 4]) -> R<Musculotendon> {
    let [f_o, l_o, l_ts, v_max] = sizes;
    let alpha = y.finite(&p.key("pennation_at_optimal"), ms.pennation_at_optimal.unwrap_or(0.0), "rad")?;
    if !(0.0..std::f64::consts::FRAC_PI_2).contains(&alpha) {
        return Err(y.invalid(&p.key("pennation_at_optimal"), "a number in [0, π/2) [rad]", crate::num(alpha)));
    }
    let mass = match ms.mass {
        Some(m) => y.positive_max(&p.key("mass"), m, MAX_MASS, "kg")?,
        None => mass_from_pcsa(f_o, l_o, DEFAULT_SPECIFIC_TENSION, MUSCLE_DENSITY).map_err(|e| y.muscle_err(&muscle_path(p, &e), e))?,
    };
    let damping = match ms.damping {
        Some(b) => y.non_negative(&p.key("damping"), b, "N s/m")?,
        None => 0.1 * f_o / (v_max * l_o),
    };
    let act = required(y, p, "activation", ms.activation.as_ref())?;
    let ap = p.key("activation");
    let (tau_min, tau_max) = TIME_CONSTANT;
    for (k, tau) in [("tau_act", act.tau_act), ("tau_deact", act.tau_deact)] {
        if !(tau.is_finite() && (tau_min..=tau_max).contains(&tau)) {
            return Err(y.invalid(&ap.key(k), format!("a finite number > 0 [s], in [{tau_min:e}, {tau_max:e}]"), crate::num(tau)));
        }
    }
    let activation = Activation::new(act.tau_act, act.tau_deact).map_err(|e| y.muscle_err(&muscle_path(p, &e), e))?;

    let tp = p.key("tendon");
    let tendon = match *required(y, p, "tendon", ms.tendon.as_ref())? {
        TendonSpec::Thelen2003 { strain_at_max_force } => {
            y.positive_in(&tp.key("strain_at_max_force"), strain_at_max_force, MIN_TENDON_STRAIN, 1.0, "-")?;
            Tendon::thelen(f_o, l_ts, strain_at_max_force)
        }
        TendonSpec::Eq12 { k_te, k_tl, f_tc } => {
            y.positive(&tp.key("k_te"), k_te, "1/m")?;
            y.positive(&tp.key("k_tl"), k_tl, "N/m")?;
            y.positive(&tp.key("f_tc"), f_tc, "N")?;
            Tendon::new(l_ts, k_te, k_tl, f_tc)
        }
    }
    .map_err(|e| y.muscle_err(&muscle_path(p, &e), e))?;

    let cp = p.key("active_force_length");
    let active_fl = match required(y, p, "active_force_length", ms.active_force_length.as_ref())? {
        ActiveForceLengthSpec::Thelen2003 { gamma } => {
            y.positive(&cp.key("gamma"), *gamma, "-")?;
            ActiveForceLength::Thelen(ThelenActiveForceLength { gamma: *gamma })
        }
        ActiveForceLengthSpec::Spline { x, y: ys } => ActiveForceLength::Spline(spline(y, &cp, x, ys)?),
    };
    let cp = p.key("passive_force_length");
    let passive_fl = match required(y, p, "passive_force_length", ms.passive_force_length.as_ref())? {
        PassiveForceLengthSpec::Thelen2003 { k_pe, e0 } => {
            y.positive_max(&cp.key("k_pe"), *k_pe, MAX_EXPONENT_RATE, "-")?;
            y.positive(&cp.key("e0"), *e0, "-")?;
            PassiveForceLength::Thelen(ThelenPassiveForceLength { k_pe: *k_pe, e0: *e0 })
        }
        PassiveForceLengthSpec::Spline { x, y: ys } => PassiveForceLength::Spline(spline(y, &cp, x, ys)?),
    };
    let cp = p.key("force_velocity");
    let fv = match required(y, p, "force_velocity", ms.force_velocity.as_ref())? {
        ForceVelocitySpec::Thelen2003 { af, flen } => {
            y.positive_in(&cp.key("af"), *af, MIN_FV_SHAPE, 1.0e2, "-")?;
            y.finite(&cp.key("flen"), *flen, "-")?;
            ForceVelocity::Thelen(ThelenForceVelocity { af: *af, flen: *flen })
        }
        ForceVelocitySpec::Spline { x, y: ys } => ForceVelocity::Spline(spline(y, &cp, x, ys)?),
    };

    let mtu = Musculotendon {
        max_isometric_force: f_o,
        optimal_fiber_length: l_o,
        pennation_at_optimal: alpha,
        max_contraction_velocity: v_max,
        mass,
        damping,
        tendon,
        activation,
        active_fl,
        passive_fl,
        fv,
    };
    mtu.validate().map_err(|e| y.muscle_err(&muscle_path(p, &e), e))?;
    Ok(mtu)
}

fn compile_muscle(
    y: &Ctx<'_>,
    p: &FieldPath,
    ms: &MuscleSpec,
    moving_joint: &dyn Fn(&FieldPath, &str) -> R<JointId>,
    cx: &crate::paths::PathContext<'_>,
) -> R<Muscle> {
    crate::opensim_muscle::check_model_fields(y, p, ms)?;
    let f_o = y.positive(&p.key("max_isometric_force"), ms.max_isometric_force, "N")?;
    let l_o = y.positive_in(&p.key("optimal_fiber_length"), ms.optimal_fiber_length, MIN_MUSCLE_LENGTH, MAX_LENGTH, "m")?;
    let l_ts = y.positive_in(&p.key("tendon_slack_length"), ms.tendon_slack_length, MIN_MUSCLE_LENGTH, MAX_LENGTH, "m")?;
    let v_max = y.positive(&p.key("max_contraction_velocity"), ms.max_contraction_velocity, "optimal fiber lengths/s")?;
    let mtu = match ms.model {
        MuscleModelName::Sinew => MuscleModel::Sinew(sinew_muscle_model(y, p, ms, [f_o, l_o, l_ts, v_max])?),
        _ => MuscleModel::OpenSim(crate::opensim_muscle::opensim_muscle(y, p, ms)?),
    };

    // Path.
    let pp = p.key("path");
    if let Some(points) = &ms.path.points {
        if ms.path.length_at_zero.is_some() || ms.path.moment_arms.is_some() {
            return Err(y.invalid(&pp, "either points (a geometric path) or length_at_zero + moment_arms", "both"));
        }
        let lp = pp.key("points");
        if points.len() < 2 {
            return Err(y.invalid(&lp, "at least 2 points (origin and insertion)", format!("{} point(s)", points.len())));
        }
        let path_points = crate::paths::compile_points(y, &lp, points, cx)?;
        if path_points.windows(2).all(|w| w[0].body == w[1].body) && path_points.iter().all(|p| p.moving.is_none() && p.active_when.is_none()) {
            return Err(y.invalid(&lp, "points on at least two different links (a muscle must cross a joint)", format!("every point on {:?}", points[0].body)));
        }
        let wraps = crate::paths::compile_wraps(y, &pp.key("wraps"), ms.path.wraps.as_deref().unwrap_or(&[]), points.len(), cx)?;
        return Ok(Muscle { name: ms.name.clone(), mtu, length_at_zero: 0.0, moment_arms: Vec::new(), path_points, wraps });
    }
    let Some(length_at_zero) = ms.path.length_at_zero else {
        return Err(y.invalid(&pp, "a path with points, or with length_at_zero [m] and moment_arms", "no length_at_zero and no points"));
    };
    let length_at_zero = y.positive_max(&pp.key("length_at_zero"), length_at_zero, MAX_LENGTH, "m")?;
    let map = pp.key("moment_arms");
    let arms = ms.path.moment_arms.as_deref().unwrap_or(&[]);
    if arms.is_empty() {
        return Err(y.invalid(&map, "at least one moment arm (a muscle must cross a joint)", "an empty list"));
    }
    let mut moment_arms = Vec::with_capacity(arms.len());
    for (k, ma) in arms.iter().enumerate() {
        let ep = map.index(k);
        let joint = moving_joint(&ep.key("joint"), &ma.joint)?;
        if arms[..k].iter().any(|o| o.joint == ma.joint) {
            return Err(y.invalid(&ep.key("joint"), "a joint not already listed in this muscle's moment_arms", format!("{:?} a second time", ma.joint)));
        }
        let poly = match (&ma.polynomial, &ma.pigeon_mm_deg) {
            (Some(c), None) => {
                for (n, v) in c.iter().enumerate() {
                    y.finite(&ep.key("polynomial").index(n), *v, "m/radⁿ")?;
                }
                MomentArmPolynomial::new(c.clone())
            }
            (None, Some(c)) => {
                for (n, v) in c.iter().enumerate() {
                    y.finite(&ep.key("pigeon_mm_deg").index(n), *v, "mm/degⁿ")?;
                }
                MomentArmPolynomial::from_pigeon(c)
            }
            (Some(_), Some(_)) => {
                return Err(y.invalid(&ep, "exactly one of polynomial [m, rad] or pigeon_mm_deg [mm, deg]", "both"));
            }
            (None, None) => {
                return Err(y.invalid(&ep, "exactly one of polynomial [m, rad] or pigeon_mm_deg [mm, deg]", "neither"));
            }
        }
        .map_err(|e| y.muscle_err(&ep, e))?;
        moment_arms.push((joint, poly));
    }
    if ms.path.wraps.is_some() {
        return Err(y.invalid(&pp.key("wraps"), "wraps only on a geometric path (with points)", "wraps with length_at_zero + moment_arms"));
    }
    Ok(Muscle { name: ms.name.clone(), mtu, length_at_zero, moment_arms, path_points: Vec::new(), wraps: Vec::new() })
}
