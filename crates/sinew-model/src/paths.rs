//! Compiling geometric muscle paths: fixed, conditional and moving path
//! points (OpenSim's PathPoint, ConditionalPathPoint, MovingPathPoint), the
//! model's `wrap_surfaces` (WrapCylinder, WrapSphere, WrapEllipsoid) and each
//! path's `wraps` (PathWrap).

use nalgebra::{Isometry3, Translation3, Vector3};
use sinew_wrap::{Quadrant, Surface, WrapError};

use crate::Ctx;
use crate::custom::{body_fixed_xyz, build_function};
use crate::error::ModelError;
use crate::limits::MAX_LENGTH;
use crate::locate::FieldPath;
use crate::model::*;
use crate::spec::*;

type R<T> = Result<T, ModelError>;

/// What path compilation needs of the model compiled so far.
pub(crate) struct PathContext<'a> {
    pub bodies: &'a [Body],
    pub flexible: &'a [FlexibleLink],
    pub coordinates: &'a [Coordinate],
    pub couplers: &'a [Coupler],
    pub surfaces: &'a [WrapSurface],
}

impl PathContext<'_> {
    fn body(&self, y: &Ctx<'_>, p: &FieldPath, name: &str) -> R<BodyId> {
        self.bodies.iter().position(|b| b.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.bodies.iter().map(|b| b.name.as_str()).collect();
            y.invalid(p, format!("the name of a URDF link (one of: {})", names.join(", ")), format!("{name:?}"))
        })
    }

    /// A coordinate by name: its source and range.
    fn coordinate(&self, y: &Ctx<'_>, p: &FieldPath, name: &str) -> R<(AxisSource, Option<(f64, f64)>)> {
        let Some(c) = self.coordinates.iter().find(|c| c.name == name) else {
            let names: Vec<&str> = self.coordinates.iter().map(|c| c.name.as_str()).collect();
            return Err(y.invalid(p, format!("the name of a joint coordinate (one of: {})", names.join(", ")), format!("{name:?}")));
        };
        let source = match c.role {
            CoordinateRole::Independent(q) => AxisSource::Coordinate(q),
            CoordinateRole::Coupled(k) => AxisSource::Coupled(k),
            CoordinateRole::Locked => AxisSource::Fixed(c.default),
        };
        Ok((source, c.range))
    }

    /// The value of every coordinate at its default, in `q` order (for the
    /// summary position of a moving point).
    fn default_q(&self) -> Vec<f64> {
        let n = self.coordinates.iter().filter(|c| matches!(c.role, CoordinateRole::Independent(_))).count();
        let mut q = vec![0.0; n];
        for c in self.coordinates {
            if let CoordinateRole::Independent(i) = c.role {
                q[i] = c.default;
            }
        }
        q
    }
}

fn fmt3(v: &[f64; 3]) -> String {
    format!("[{}, {}, {}]", crate::num(v[0]), crate::num(v[1]), crate::num(v[2]))
}

/// The wrap-crate error at surface field `p` (`radius`, `length`, `semi_axes`, `quadrant`).
fn wrap_error(y: &Ctx<'_>, p: &FieldPath, e: WrapError) -> ModelError {
    y.invalid(p, "a valid wrap surface", e.to_string())
}

/// A size [m] that a shape requires: present, finite, > 0 and at most [`MAX_LENGTH`].
fn size(y: &Ctx<'_>, p: &FieldPath, v: Option<f64>, shape: &str) -> R<f64> {
    match v {
        None => Err(y.invalid(p, format!("a value [m] (required for shape {shape})"), "none")),
        Some(v) => y.positive_max(p, v, MAX_LENGTH, "m"),
    }
}

/// A field a shape does not use must be absent.
fn unused<T>(y: &Ctx<'_>, p: &FieldPath, v: &Option<T>, shape: &str) -> R<()> {
    match v {
        Some(_) => Err(y.invalid(p, format!("no such field for shape {shape}"), "a value")),
        None => Ok(()),
    }
}

/// Compiles `wrap_surfaces`.
pub(crate) fn compile_surfaces(y: &Ctx<'_>, spec: &ModelSpec, cx: &PathContext<'_>) -> R<Vec<WrapSurface>> {
    let mut out = Vec::with_capacity(spec.wrap_surfaces.len());
    for (i, ws) in spec.wrap_surfaces.iter().enumerate() {
        let p = FieldPath::root().key("wrap_surfaces").index(i);
        if ws.name.trim().is_empty() {
            return Err(y.invalid(&p.key("name"), "a non-empty wrap surface name", format!("{:?}", ws.name)));
        }
        if spec.wrap_surfaces[..i].iter().any(|o| o.name == ws.name) {
            return Err(y.invalid(&p.key("name"), "a unique wrap surface name", format!("{:?} a second time", ws.name)));
        }
        let body = cx.body(y, &p.key("body"), &ws.body)?;
        let qp = p.key("quadrant");
        let quadrant = match &ws.quadrant {
            None => Quadrant::All,
            Some(t) => Quadrant::parse(t).map_err(|_| {
                y.invalid(&qp, "one of all, All, ALL, Unassigned, x, +x, -x, y, +y, -y, z, +z, -z (or X, +X, …)", format!("{t:?}"))
            })?,
        };
        let surface = match ws.shape {
            WrapShapeName::Cylinder => {
                unused(y, &p.key("semi_axes"), &ws.semi_axes, "cylinder")?;
                let r = size(y, &p.key("radius"), ws.radius, "cylinder")?;
                let l = size(y, &p.key("length"), ws.length, "cylinder")?;
                Surface::cylinder(r, l, quadrant).map_err(|e| wrap_error(y, &qp, e))?
            }
            WrapShapeName::Sphere => {
                unused(y, &p.key("semi_axes"), &ws.semi_axes, "sphere")?;
                unused(y, &p.key("length"), &ws.length, "sphere")?;
                Surface::sphere(size(y, &p.key("radius"), ws.radius, "sphere")?, quadrant).map_err(|e| wrap_error(y, &qp, e))?
            }
            WrapShapeName::Ellipsoid => {
                unused(y, &p.key("radius"), &ws.radius, "ellipsoid")?;
                unused(y, &p.key("length"), &ws.length, "ellipsoid")?;
                let ap = p.key("semi_axes");
                let Some(a) = ws.semi_axes else {
                    return Err(y.invalid(&ap, "three semi-axes [m] (required for shape ellipsoid)", "none"));
                };
                for (k, v) in a.iter().enumerate() {
                    y.positive_max(&ap.index(k), *v, MAX_LENGTH, "m")?;
                }
                Surface::ellipsoid(Vector3::from(a), quadrant).map_err(|e| wrap_error(y, &ap, e))?
            }
        };
        let t = y.vec3_max(&p.key("translation"), &ws.translation, MAX_LENGTH, "m")?;
        y.vec3(&p.key("orientation"), &ws.orientation, "rad")?;
        if let Some(fl) = cx.flexible.iter().find(|f| f.body == body) {
            check_station(y, &p.key("translation"), &ws.body, fl, t.dot(&fl.axis))?;
        }
        let origin = Isometry3::from_parts(Translation3::from(t), body_fixed_xyz(&ws.orientation));
        out.push(WrapSurface { name: ws.name.clone(), body, surface, origin });
    }
    Ok(out)
}

/// A station `s` along flexible link `fl` lies in `[0, L]`.
fn check_station(y: &Ctx<'_>, p: &FieldPath, link: &str, fl: &FlexibleLink, s: f64) -> R<()> {
    if (-1e-9..=fl.beam.length() + 1e-9).contains(&s) {
        Ok(())
    } else {
        Err(y.invalid(p, format!("a point whose component along the beam axis of flexible link {link:?} is in [0, {}] m", fl.beam.length()), format!("{s} m")))
    }
}

/// Compiles the points of a geometric path (`lp` the `points` field).
pub(crate) fn compile_points(y: &Ctx<'_>, lp: &FieldPath, points: &[PathPointSpec], cx: &PathContext<'_>) -> R<Vec<PathPoint>> {
    let q0 = cx.default_q();
    let mut out = Vec::with_capacity(points.len());
    for (k, pt) in points.iter().enumerate() {
        let ep = lp.index(k);
        let body = cx.body(y, &ep.key("body"), &pt.body)?;
        let flex = cx.flexible.iter().find(|f| f.body == body);
        let active_when = match &pt.active_when {
            None => None,
            Some(c) => {
                let cp = ep.key("active_when");
                let (source, _) = cx.coordinate(y, &cp.key("coordinate"), &c.coordinate)?;
                let rp = cp.key("range");
                let lo = y.finite(&rp.index(0), c.range[0], "rad or m")?;
                let hi = y.finite(&rp.index(1), c.range[1], "rad or m")?;
                if hi < lo {
                    return Err(y.invalid(&rp, "a range [lo, hi] with lo <= hi", format!("[{}, {}]", crate::num(lo), crate::num(hi))));
                }
                Some(PointCondition { source, range: (lo, hi) })
            }
        };
        let (position, moving) = match (&pt.position, &pt.moving) {
            (Some(_), Some(_)) => return Err(y.invalid(&ep.key("moving"), "either position (a fixed point) or moving, not both", "both")),
            (None, None) => return Err(y.invalid(&ep.key("position"), "a position [m] in the link frame (or `moving`)", "none")),
            (Some(pos), None) => {
                let position = y.vec3_max(&ep.key("position"), pos, MAX_LENGTH, "m")?;
                if let Some(fl) = flex {
                    check_station(y, &ep.key("position"), &pt.body, fl, position.dot(&fl.axis))?;
                }
                (position, None)
            }
            (None, Some(m)) => {
                let mp = ep.key("moving");
                if active_when.is_some() {
                    return Err(y.invalid(&ep.key("active_when"), "a fixed point (OpenSim's ConditionalPathPoint has a fixed position; a moving point is always active)", "active_when with moving"));
                }
                let comps = compile_moving(y, &mp, m, cx)?;
                if let Some(fl) = flex {
                    check_moving_station(y, &mp, &pt.body, fl, &comps, &q0, cx.couplers)?;
                }
                let position = Vector3::from_fn(|i, _| comps[i].eval(&q0, cx.couplers).0);
                (position, Some(Box::new(comps)))
            }
        };
        out.push(PathPoint { body, position, active_when, moving });
    }
    Ok(out)
}

/// The three components of a moving point.
fn compile_moving(y: &Ctx<'_>, mp: &FieldPath, m: &MovingPointSpec, cx: &PathContext<'_>) -> R<[MovingComponent; 3]> {
    let comp = |key: &str, c: &Option<MovingComponentSpec>| -> R<MovingComponent> {
        let Some(c) = c else {
            return Ok(MovingComponent { function: sinew_function::Function::Constant(0.0), source: AxisSource::Fixed(0.0), clamp: None });
        };
        let cp = mp.key(key);
        let (source, clamp) = match &c.coordinate {
            None => (AxisSource::Fixed(0.0), None),
            Some(name) => cx.coordinate(y, &cp.key("coordinate"), name)?,
        };
        let function = build_function(y, &cp.key("function"), &c.function)?;
        Ok(MovingComponent { function, source, clamp })
    };
    Ok([comp("x", &m.x)?, comp("y", &m.y)?, comp("z", &m.z)?])
}

/// A moving point on a flexible link keeps its station: the beam axis is a
/// link-frame axis and that component is constant, in `[0, L]`.
fn check_moving_station(y: &Ctx<'_>, mp: &FieldPath, link: &str, fl: &FlexibleLink, comps: &[MovingComponent; 3], q0: &[f64], couplers: &[Coupler]) -> R<()> {
    let axis = fl.axis.into_inner();
    let Some(k) = (0..3).find(|&k| (axis[k].abs() - 1.0).abs() < 1e-12) else {
        return Err(y.invalid(
            mp,
            format!("a point on a rigid link, or a flexible link whose beam axis is a link-frame axis (flexible link {link:?} has axis {})", fmt3(&[axis.x, axis.y, axis.z])),
            "a moving point on a flexible link with an oblique axis",
        ));
    };
    let name = ["x", "y", "z"][k];
    let c = &comps[k];
    if !matches!(c.source, AxisSource::Fixed(_)) && !matches!(c.function, sinew_function::Function::Constant(_)) {
        return Err(y.invalid(
            &mp.key(name),
            format!("a constant component along the beam axis of flexible link {link:?} (a moving point keeps its station along the bone)"),
            "a function of a coordinate",
        ));
    }
    let s = c.eval(q0, couplers).0 * axis[k];
    check_station(y, &mp.key(name), link, fl, s)
}

/// Compiles a path's `wraps` (`wp` the field) for a path of `n_points` points.
pub(crate) fn compile_wraps(y: &Ctx<'_>, wp: &FieldPath, wraps: &[PathWrapSpec], n_points: usize, cx: &PathContext<'_>) -> R<Vec<PathWrap>> {
    let mut out = Vec::with_capacity(wraps.len());
    for (k, w) in wraps.iter().enumerate() {
        let ep = wp.index(k);
        let Some(surface) = cx.surfaces.iter().position(|s| s.name == w.surface) else {
            let names: Vec<&str> = cx.surfaces.iter().map(|s| s.name.as_str()).collect();
            let list = if names.is_empty() { "none defined in wrap_surfaces".to_string() } else { names.join(", ") };
            return Err(y.invalid(&ep.key("surface"), format!("the name of a wrap surface (one of: {list})"), format!("{:?}", w.surface)));
        };
        if wraps[..k].iter().any(|o| o.surface == w.surface) {
            return Err(y.invalid(&ep.key("surface"), "a surface not already listed in this path's wraps", format!("{:?} a second time", w.surface)));
        }
        let range = match w.range {
            None => (0, n_points - 1),
            // OpenSim: an index below 1 means the first (start) or last (end) point.
            Some([a, b]) => {
                let rp = ep.key("range");
                let n = n_points as i64;
                let start = if a < 1 { 1 } else { a };
                let end = if b < 1 { n } else { b };
                if start > n || end > n {
                    return Err(y.invalid(&rp, format!("1-based point indices in [1, {n}] (or -1 for the first/last point)"), format!("[{a}, {b}]")));
                }
                if end <= start {
                    return Err(y.invalid(&rp, "a range [first, last] with first < last (at least one segment)", format!("[{a}, {b}]")));
                }
                ((start - 1) as usize, (end - 1) as usize)
            }
        };
        out.push(PathWrap { surface, range });
    }
    Ok(out)
}
