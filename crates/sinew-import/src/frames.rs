//! Frames: OpenSim's offset frames composed into the body frame they are
//! fixed in, and the two Euler conventions of the outputs.
//!
//! An OpenSim offset frame's `orientation` is body-fixed X-Y-Z,
//! `R = Rx(θ₁)·Ry(θ₂)·Rz(θ₃)` (`OffsetFrame.h`, `setRotationToBodyFixedXYZ`);
//! a URDF `<origin rpy>` is fixed-axis roll-pitch-yaw, `R = Rz(y)·Ry(p)·Rx(r)`.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use sinew_osim::{FrameRef, Model, OffsetFrame};

/// A frame fixed in a body: the body (`None` = ground) and the frame's pose
/// in it, with the offset as written when the frame is one offset frame on
/// the body itself (so that it can be copied exactly).
#[derive(Debug, Clone)]
pub(crate) struct Placed {
    /// Body index, `None` for ground.
    pub body: Option<usize>,
    /// `X_body,frame`.
    pub iso: Isometry3<f64>,
    /// `(translation, orientation)` as written, when exact.
    pub written: Option<([f64; 3], [f64; 3])>,
}

/// `Rx(a)·Ry(b)·Rz(c)`.
pub(crate) fn body_fixed_xyz(o: &[f64; 3]) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), o[0])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), o[1])
        * Rotation3::from_axis_angle(&Vector3::z_axis(), o[2])
}

fn arr(v: Option<Vector3<f64>>) -> [f64; 3] {
    v.map_or([0.0; 3], |v| [v.x, v.y, v.z])
}

/// The pose of an offset frame in its parent.
fn offset_iso(t: &[f64; 3], o: &[f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), UnitQuaternion::from_rotation_matrix(&body_fixed_xyz(o)))
}

/// Composes the frame `fr` down to the body it is fixed in. Errors (a chain
/// of more than 64 offset frames, which only a cycle makes) as text.
pub(crate) fn place(model: &Model, fr: FrameRef) -> Result<Placed, String> {
    let mut chain: Vec<&OffsetFrame> = Vec::new();
    let mut at = fr;
    let body = loop {
        let of = match at {
            FrameRef::Ground => break None,
            FrameRef::Body(b) => break Some(b),
            FrameRef::JointFrame { joint, frame } => &model.joints[joint].frames[frame],
            FrameRef::ForceFrame { force, frame } => match &model.forces[force] {
                sinew_osim::Force::Bushing(b) => &b.frames[frame],
                _ => return Err("an offset frame of a force other than a BushingForce".into()),
            },
        };
        if chain.len() >= 64 {
            return Err(format!("offset frames ending in a body, found a chain of more than 64 through `{}`", of.name));
        }
        chain.push(of);
        at = of.parent.frame;
    };
    let mut iso = Isometry3::identity();
    for of in chain.iter().rev() {
        iso *= offset_iso(&arr(of.translation), &arr(of.orientation));
    }
    let written = match chain.as_slice() {
        [] => Some(([0.0; 3], [0.0; 3])),
        [of] => Some((arr(of.translation), arr(of.orientation))),
        _ => None,
    };
    Ok(Placed { body, iso, written })
}

/// URDF `rpy` of a rotation: `R = Rz(y)·Ry(p)·Rx(r)`.
pub(crate) fn rpy(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let s = -m[(2, 0)];
    if s.abs() < 1.0 - 1e-12 {
        [m[(2, 1)].atan2(m[(2, 2)]), s.asin(), m[(1, 0)].atan2(m[(0, 0)])]
    } else {
        // Gimbal lock: roll folded into yaw.
        let p = std::f64::consts::FRAC_PI_2.copysign(s);
        [0.0, p, (-m[(0, 1)]).atan2(m[(1, 1)])]
    }
}

/// Body-fixed X-Y-Z angles of a rotation: `R = Rx(a)·Ry(b)·Rz(c)`.
pub(crate) fn xyz_angles(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let s = m[(0, 2)];
    if s.abs() < 1.0 - 1e-12 {
        [(-m[(1, 2)]).atan2(m[(2, 2)]), s.asin(), (-m[(0, 1)]).atan2(m[(0, 0)])]
    } else {
        let b = std::f64::consts::FRAC_PI_2.copysign(s);
        [m[(2, 1)].atan2(m[(1, 1)]), b, 0.0]
    }
}

/// A URDF `<origin>` (`xyz`, `rpy`) for a pose: the written offset copied
/// when its orientation is a single rotation about one axis (then the two
/// conventions coincide), converted otherwise.
pub(crate) fn urdf_origin(iso: &Isometry3<f64>, written: Option<([f64; 3], [f64; 3])>) -> ([f64; 3], [f64; 3]) {
    if let Some((t, o)) = written
        && o.iter().filter(|a| **a != 0.0).count() <= 1
    {
        return (t, o);
    }
    let t = iso.translation.vector;
    ([t.x, t.y, t.z], rpy(&iso.rotation.to_rotation_matrix()))
}

/// `(translation, body-fixed XYZ orientation)` of a pose, as written when exact.
pub(crate) fn offset_of(iso: &Isometry3<f64>, written: Option<([f64; 3], [f64; 3])>) -> ([f64; 3], [f64; 3]) {
    if let Some(w) = written {
        return w;
    }
    let t = iso.translation.vector;
    ([t.x, t.y, t.z], xyz_angles(&iso.rotation.to_rotation_matrix()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rz_ry_rx(a: &[f64; 3]) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), a[2])
            * Rotation3::from_axis_angle(&Vector3::y_axis(), a[1])
            * Rotation3::from_axis_angle(&Vector3::x_axis(), a[0])
    }

    /// Both angle conversions reproduce the rotation they came from (to
    /// round-off, 1e-14 on entries of magnitude ≤ 1), including at gimbal lock.
    #[test]
    fn euler_conversions_invert() {
        for o in [[0.3, -1.1, 2.0], [0.0, std::f64::consts::FRAC_PI_2, 0.4], [-2.9, 0.2, -0.1], [1.0, -std::f64::consts::FRAC_PI_2, 0.5]] {
            let r = body_fixed_xyz(&o);
            assert!((rz_ry_rx(&rpy(&r)).matrix() - r.matrix()).amax() < 1e-14, "rpy of {o:?}");
            assert!((body_fixed_xyz(&xyz_angles(&r)).matrix() - r.matrix()).amax() < 1e-14, "xyz of {o:?}");
        }
    }
}
