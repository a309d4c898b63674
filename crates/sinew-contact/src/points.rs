//! Material points of a shape: the fixed set of points whose penetrations
//! make up the contact potential of a pair.
//!
//! A shape is read as a *core* ⊕ a ball of radius `r`. Its material points
//! are points of the core, fixed in the shape's frame, each with a weight
//! `w` (a multiple of the contact stiffness). A point at signed distance
//! `sd` from the other shape has depth `δ = r − sd` and stores
//! `w k δ^{n+1}/(n+1)` while `δ > 0`. The force of the pair is the exact
//! gradient of that sum, so contact is conservative by construction.
//!
//! Weights: an isolated point (a sphere's centre, a capsule's end, a box's
//! corner) weighs 1, a Hertz contact of stiffness `k`. A rounded edge of
//! radius `r` (a capsule's side, a box's edge, a cylinder's rim) is a chain
//! of such balls: `1/(2r)` per metre, sampled by the midpoint rule at a
//! spacing of at most [`SAMPLE_SPACING`] × r.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// Largest spacing of the points sampled along an edge, as a fraction of the
/// edge's rounding radius `r`. A capsule of radius 25 mm across a table edge
/// at 1 mm depth touches over `2 √(2 r δ)` ≈ 14 mm, so 1/8 of r (3.1 mm)
/// puts four or five points in it.
pub const SAMPLE_SPACING: f64 = 0.125;

/// Rounding radius of boxes and cylinders as a fraction of their smallest
/// half dimension (a box's smallest half extent; a cylinder's radius or half
/// length). The rounding keeps the material points outside the other shape
/// while the depth is below it, where the signed distance is continuously
/// differentiable, so the force is continuous.
pub const ROUNDING: f64 = 0.25;

/// Most cells of one chain (an edge, a capsule's axis, a rim). An edge far
/// longer than its rounding radius (a capsule of radius 1 nm, a box one
/// micrometre thin) would otherwise need more points than memory holds; past
/// this count the cells grow instead, the chain keeps its total weight
/// `length/(2r)` and the potential stays conservative, only less smooth along
/// the edge. No shipped shape comes near it.
pub const MAX_CELLS: usize = 4096;

/// The material points of one shape in its local frame.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialPoints {
    /// Radius `r` of the ball swept over the core [m].
    pub radius: f64,
    /// Points of the core [m] and their weights (multiples of the stiffness).
    pub points: Vec<(Vector3<f64>, f64)>,
}

/// A sphere: its centre, weight 1.
pub fn sphere(radius: f64) -> MaterialPoints {
    MaterialPoints { radius, points: vec![(Vector3::zeros(), 1.0)] }
}

/// A capsule along z: its two ends (weight 1 each, −z first) and the
/// midpoints of the segment's cells, weight `cell/(2r)` each (the
/// cylindrical part of length `L` weighs `L/(2r)` in all).
pub fn capsule(radius: f64, length: f64) -> MaterialPoints {
    let a = 0.5 * length;
    let mut points = vec![(Vector3::new(0.0, 0.0, -a), 1.0), (Vector3::new(0.0, 0.0, a), 1.0)];
    chain(&Vector3::new(0.0, 0.0, -a), &Vector3::new(0.0, 0.0, a), radius, &mut points);
    MaterialPoints { radius, points }
}

/// A box rounded by `r = ROUNDING × min(half extents)`: the 8 corners of its
/// core (half extents `h − r`; corner `k` has local `(±, ±, ±)`, bit 0 of `k`
/// the sign of x, bit 1 of y, bit 2 of z, set = +), weight 1, then its 12
/// edges as chains (x edges, then y, then z).
pub fn rounded_box(half_extents: &Vector3<f64>) -> MaterialPoints {
    let r = ROUNDING * half_extents.min();
    let c = half_extents.add_scalar(-r);
    let corner = |k: usize| {
        let s = |bit: usize| if k & (1 << bit) != 0 { 1.0 } else { -1.0 };
        Vector3::new(s(0) * c.x, s(1) * c.y, s(2) * c.z)
    };
    let mut points: Vec<(Vector3<f64>, f64)> = (0..8).map(|k| (corner(k), 1.0)).collect();
    for axis in 0..3 {
        for k in 0..8 {
            if k & (1 << axis) == 0 {
                chain(&corner(k), &corner(k | (1 << axis)), r, &mut points);
            }
        }
    }
    MaterialPoints { radius: r, points }
}

/// A cylinder along z rounded by `r = ROUNDING × min(radius, length/2)`: its
/// core's two rims (radius `R − r` at `z = ∓(L/2 − r)`, −z first) as chains,
/// one point per arc cell of at most [`SAMPLE_SPACING`] × r (at least 8),
/// weight `cell/(2r)`.
pub fn rounded_cylinder(radius: f64, length: f64) -> MaterialPoints {
    let r = ROUNDING * radius.min(0.5 * length);
    let (rho, c) = (radius - r, 0.5 * length - r);
    let m = cells(2.0 * PI * rho, r).max(8);
    let w = 2.0 * PI * rho / m as f64 / (2.0 * r);
    let mut points = Vec::with_capacity(2 * m);
    for z in [-c, c] {
        for j in 0..m {
            let th = 2.0 * PI * j as f64 / m as f64;
            points.push((Vector3::new(rho * th.cos(), rho * th.sin(), z), w));
        }
    }
    MaterialPoints { radius: r, points }
}

/// Cells of at most `SAMPLE_SPACING × r` along a length `len`, at least 1 and
/// at most [`MAX_CELLS`].
fn cells(len: f64, r: f64) -> usize {
    let n = (len / (SAMPLE_SPACING * r)).ceil();
    if n.is_finite() { (n as usize).clamp(1, MAX_CELLS) } else { MAX_CELLS }
}

/// The midpoints of the cells of segment `a`–`b` (cells at most
/// `SAMPLE_SPACING × r` long, at most [`MAX_CELLS`] of them), weight `cell/(2r)` each; nothing for a
/// zero-length segment.
fn chain(a: &Vector3<f64>, b: &Vector3<f64>, r: f64, out: &mut Vec<(Vector3<f64>, f64)>) {
    let len = (b - a).norm();
    if len <= 0.0 {
        return;
    }
    let n = cells(len, r);
    let cell = len / n as f64;
    for j in 0..n {
        let t = (j as f64 + 0.5) / n as f64;
        out.push((a + t * (b - a), cell / (2.0 * r)));
    }
}
