//! Contact shapes and their conversion to parry (f64) geometry.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::parry::math::Pose;
use rapier3d_f64::parry::shape::SharedShape;

use crate::error::{finite, non_negative, positive, ContactError};

/// A contact shape (SI, metres), in its own local frame.
///
/// Local frame conventions:
/// * `Plane`: through the local origin, outward normal local +z; the
///   half-space `z < 0` is solid. Environment only.
/// * `Box`: centred, `half_extents` along local x, y, z.
/// * `Sphere`: centred.
/// * `Capsule`: axis along local z, centred; `length` is the cylindrical part
///   (the end caps add `radius` at each end).
/// * `Cylinder`: axis along local z, centred, total `length`.
/// * `Mesh`: `vertices` in the local frame, `triangles` index triples
///   (counter-clockwise seen from outside). As an *environment* object it is
///   a triangle surface: depth is measured to the nearest triangle, so it is
///   meaningful only while the penetration is small compared with the body's
///   size (a body pushed through the surface past its centre is pushed out
///   the far side). As a *body* shape it is replaced by the convex hull of its
///   vertices (split a non-convex bone into several body shapes).
///
/// For contact a body `Box` or `Cylinder` is rounded by a quarter of its
/// smallest half dimension ([`crate::points::ROUNDING`]); see
/// [`crate::points`] for the material points of each shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Half-space below local z = 0.
    Plane,
    /// Box with the given half extents [m].
    Box {
        /// Half extents along local x, y, z [m].
        half_extents: Vector3<f64>,
    },
    /// Sphere.
    Sphere {
        /// Radius [m].
        radius: f64,
    },
    /// Capsule along local z.
    Capsule {
        /// Radius [m].
        radius: f64,
        /// Length of the cylindrical part [m] (≥ 0).
        length: f64,
    },
    /// Cylinder along local z.
    Cylinder {
        /// Radius [m].
        radius: f64,
        /// Total length [m].
        length: f64,
    },
    /// Triangle mesh surface.
    Mesh {
        /// Vertices in the local frame [m].
        vertices: Vec<Vector3<f64>>,
        /// Vertex index triples.
        triangles: Vec<[u32; 3]>,
    },
}

impl Shape {
    /// Short kind name used in messages (`plane`, `box`, …).
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Plane => "plane",
            Shape::Box { .. } => "box",
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Mesh { .. } => "mesh",
        }
    }

    /// Validates dimensions: positive finite radii, lengths and half
    /// extents (capsule length ≥ 0); meshes non-empty with finite vertices,
    /// indices in range, no repeated index within a triangle and no
    /// zero-area triangle. Fields are reported as `shape.<name>`.
    pub fn validate(&self, context: &str) -> Result<(), ContactError> {
        match self {
            Shape::Plane => Ok(()),
            Shape::Box { half_extents } => {
                for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                    positive(context, &format!("shape.half_extents.{axis}"), half_extents[i])?;
                }
                Ok(())
            }
            Shape::Sphere { radius } => positive(context, "shape.radius", *radius),
            Shape::Capsule { radius, length } => {
                positive(context, "shape.radius", *radius)?;
                non_negative(context, "shape.length", *length)
            }
            Shape::Cylinder { radius, length } => {
                positive(context, "shape.radius", *radius)?;
                positive(context, "shape.length", *length)
            }
            Shape::Mesh { vertices, triangles } => validate_mesh(context, vertices, triangles),
        }
    }

    /// parry shape plus the fixed pose of the parry shape in this shape's
    /// local frame (parry cylinders are along y; ours along z).
    ///
    /// A body `Mesh` becomes the convex hull of its vertices (`hull = true`):
    /// see the crate docs for why.
    pub(crate) fn to_parry(&self, hull: bool) -> Result<(SharedShape, Pose), ContactError> {
        let id = Pose::IDENTITY;
        Ok(match self {
            Shape::Plane => (SharedShape::halfspace(DVec3::Z), id),
            Shape::Box { half_extents: h } => (SharedShape::cuboid(h.x, h.y, h.z), id),
            Shape::Sphere { radius } => (SharedShape::ball(*radius), id),
            Shape::Capsule { radius, length } => (SharedShape::capsule_z(0.5 * length, *radius), id),
            Shape::Cylinder { radius, length } => (
                SharedShape::cylinder(0.5 * length, *radius),
                // Rotation about x by +90° maps parry's y axis onto our z axis.
                Pose::from_rotation(DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2)),
            ),
            Shape::Mesh { vertices, .. } if hull => {
                let v: Vec<DVec3> = vertices.iter().map(|p| DVec3::new(p.x, p.y, p.z)).collect();
                let h = SharedShape::convex_hull(&v).ok_or_else(|| {
                    ContactError::invalid("mesh", "shape.vertices", "vertices spanning a volume (body meshes use their convex hull)", "a flat or degenerate point set")
                })?;
                (h, id)
            }
            Shape::Mesh { vertices, triangles } => {
                let v = vertices.iter().map(|p| DVec3::new(p.x, p.y, p.z)).collect();
                let mesh = SharedShape::trimesh(v, triangles.clone())
                    .map_err(|e| ContactError::invalid("mesh", "shape.triangles", "a valid triangle mesh", format!("{e:?}")))?;
                (mesh, id)
            }
        })
    }
}

fn validate_mesh(ctx: &str, vertices: &[Vector3<f64>], triangles: &[[u32; 3]]) -> Result<(), ContactError> {
    if vertices.len() < 3 {
        return Err(ContactError::invalid(ctx, "shape.vertices", "at least 3 vertices", vertices.len()));
    }
    if triangles.is_empty() {
        return Err(ContactError::invalid(ctx, "shape.triangles", "at least 1 triangle", 0));
    }
    if vertices.len() > u32::MAX as usize {
        return Err(ContactError::invalid(ctx, "shape.vertices", "at most 2^32 − 1 vertices", vertices.len()));
    }
    let mut scale: f64 = 0.0;
    for (i, v) in vertices.iter().enumerate() {
        for (j, axis) in ["x", "y", "z"].iter().enumerate() {
            finite(ctx, &format!("shape.vertices[{i}].{axis}"), v[j])?;
        }
        scale = scale.max(v.amax());
    }
    for (t, tri) in triangles.iter().enumerate() {
        for (j, &ix) in tri.iter().enumerate() {
            if ix as usize >= vertices.len() {
                return Err(ContactError::invalid(
                    ctx,
                    format!("shape.triangles[{t}][{j}]"),
                    format!("a vertex index < {}", vertices.len()),
                    ix,
                ));
            }
        }
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(ContactError::invalid(
                ctx,
                format!("shape.triangles[{t}]"),
                "three distinct vertex indices",
                format!("{tri:?}"),
            ));
        }
        let [a, b, c] = tri.map(|i| vertices[i as usize]);
        let area2 = (b - a).cross(&(c - a)).norm();
        if area2 <= 1e-12 * scale * scale {
            return Err(ContactError::invalid(
                ctx,
                format!("shape.triangles[{t}]"),
                "a triangle of non-zero area",
                format!("{tri:?} with area {:e} m²", 0.5 * area2),
            ));
        }
    }
    Ok(())
}

/// nalgebra isometry → parry (glam) pose, for callers that query parry directly.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    let t = iso.translation.vector;
    Pose::from_parts(DVec3::new(t.x, t.y, t.z), DQuat::from_xyzw(q.i, q.j, q.k, q.w))
}

/// parry (glam) pose → nalgebra isometry.
pub fn from_pose(p: &Pose) -> Isometry3<f64> {
    let q = p.rotation;
    Isometry3::from_parts(
        nalgebra::Translation3::new(p.translation.x, p.translation.y, p.translation.z),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

/// glam vector → nalgebra vector.
pub(crate) fn to_na(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// Checks that an isometry is finite (translation and quaternion).
pub(crate) fn validate_pose(ctx: &str, field: &str, iso: &Isometry3<f64>) -> Result<(), ContactError> {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    if t.iter().all(|x| x.is_finite()) && q.coords.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ContactError::invalid(ctx, field, "a finite pose", format!("translation {t:?}, rotation {:?}", q.coords)))
    }
}
