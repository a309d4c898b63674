//! The contact force is the gradient of the reported energy, for every shape
//! pair in its worst configurations, checked by finite differences (which
//! owe nothing to the code's normals and points); it is continuous along
//! sliding and tilting paths where the deepest feature changes; and flat
//! contacts on a plane carry the closed-form total weight of their material
//! points.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_contact::{ContactWorld, Shape, ROUNDING};

use crate::pairs::{bodies, detect, objects, orientations, params, pose_at_depth, wrench, world};

fn energy(w: &mut ContactWorld, pose: &Isometry3<f64>) -> f64 {
    let c = detect(w, pose);
    w.energy(&c)
}

/// Central differences of the energy along the 6 rigid motions (translation
/// along world x, y, z; rotation about world x, y, z through the body origin).
fn gradient(w: &mut ContactWorld, pose: &Isometry3<f64>, h: f64) -> (Vector3<f64>, Vector3<f64>) {
    let mut df = Vector3::zeros();
    let mut dm = Vector3::zeros();
    for i in 0..3 {
        let e = Vector3::ith(i, 1.0);
        let t = |s: f64| Isometry3::from_parts(Translation3::from(pose.translation.vector + s * e), pose.rotation);
        let r = |s: f64| Isometry3::from_parts(pose.translation, UnitQuaternion::from_scaled_axis(s * e) * pose.rotation);
        df[i] = (energy(w, &t(h)) - energy(w, &t(-h))) / (2.0 * h);
        dm[i] = (energy(w, &r(h)) - energy(w, &r(-h))) / (2.0 * h);
    }
    (df, dm)
}

/// Every pair, four worst orientations each, 0.5 and 2 mm deep: the net force
/// and moment of the points equal minus the energy's gradient.
///
/// Tolerance: central differences at h = 1e-7 (m, rad) err by
/// `h² V'''/6` ≈ 1e-8 of the force at millimetre depths (V''' ~ F/δ²) plus
/// round-off `1e-16 V/h` ≈ 1e-11 N; a point entering within ±h adds
/// `k w h^{1.5}` ≈ 1e-5 N at most. 2e-6 of the largest force + 1e-4 N
/// leaves room for both; a force that is not the gradient (the old fallback
/// point with a vertex in contact) missed by 10–100 %.
#[test]
fn force_is_the_gradient_of_the_energy_for_every_pair() {
    let mut checked = 0;
    for (bname, body) in bodies() {
        for object in objects(params(2e5, 0.0, 0.0)) {
            let mut w = world(&body, &object);
            for (rpy, x) in orientations() {
                for depth in [5e-4, 2e-3] {
                    let pose = pose_at_depth(&mut w, rpy, x, depth);
                    let c = detect(&mut w, &pose);
                    if c.is_empty() {
                        continue;
                    }
                    let (f, m) = wrench(&w, &c, &pose.translation.vector);
                    let (df, dm) = gradient(&mut w, &pose, 1e-7);
                    let tol = 2e-6 * f.norm().max(m.norm() / 0.05) + 1e-4;
                    let err_f = (f + df).amax();
                    let err_m = (m + dm).amax();
                    assert!(
                        err_f < tol && err_m < tol * 0.05,
                        "{bname} on {}: rpy {rpy:?} depth {depth}: force {f:?} vs −∇ {:?}, moment {m:?} vs −∇ {:?} ({} points)",
                        object.name,
                        -df,
                        -dm,
                        c.len()
                    );
                    checked += 1;
                }
            }
        }
    }
    println!("{checked} configurations: force = −∇ energy");
    // Every pair is reached at least at its deeper configurations (the body
    // mesh against the roof through the roof's vertex at the origin).
    assert!(checked >= 5 * 6 * 4, "{checked}");
}

/// The largest change of the net force and moment between neighbouring poses
/// of a path sampled at `n` steps.
fn largest_step(w: &mut ContactWorld, path: &dyn Fn(f64) -> Isometry3<f64>, n: usize) -> f64 {
    let mut prev: Option<(Vector3<f64>, Vector3<f64>)> = None;
    let mut largest: f64 = 0.0;
    for i in 0..=n {
        let pose = path(i as f64 / n as f64);
        let c = detect(w, &pose);
        let (f, m) = wrench(w, &c, &pose.translation.vector);
        if let Some((f0, m0)) = prev {
            largest = largest.max((f - f0).norm() + (m - m0).norm() / 0.05);
        }
        prev = Some((f, m));
    }
    largest
}

/// Paths on which the deepest feature changes: a capsule sliding off a table
/// edge with one end on the top (the old fallback point appeared and jumped),
/// a box edge sliding along the table edge onto the top, a cylinder tilting
/// through standing flat (the old single point jumped rim to rim) and a box
/// tilting through level on the table top.
///
/// A continuous force changes by O(step) between samples: ten times more
/// samples shrink the largest change about tenfold. A jump would not shrink
/// at all; the assertion allows a factor 4 (not 10) for the curvature of the
/// path's force within a step.
#[test]
fn force_is_continuous_where_the_deepest_feature_changes() {
    let table = objects(params(2e5, 0.0, 0.0)).into_iter().find(|o| o.name == "table").unwrap();
    let plane = objects(params(2e5, 0.0, 0.0)).into_iter().find(|o| o.name == "plane").unwrap();
    let rot = |r: f64, p: f64, y: f64| UnitQuaternion::from_euler_angles(r, p, y);
    type Path = Box<dyn Fn(f64) -> Isometry3<f64>>;
    let cases: Vec<(&str, Shape, &sinew_contact::EnvObject, Path)> = vec![
        (
            "capsule end on top, side over the edge",
            Shape::Capsule { radius: 0.03, length: 0.12 },
            &table,
            Box::new(move |s| Isometry3::from_parts(Translation3::new(-0.05 + 0.12 * s, 0.0, 0.026), rot(0.0, std::f64::consts::FRAC_PI_2 + 0.06, 0.0))),
        ),
        (
            "box edge along the table edge onto the top",
            Shape::Box { half_extents: Vector3::new(0.06, 0.04, 0.03) },
            &table,
            Box::new(move |s| Isometry3::from_parts(Translation3::new(0.04 - 0.08 * s, 0.0, 0.046), rot(std::f64::consts::FRAC_PI_4, 0.0, std::f64::consts::FRAC_PI_2))),
        ),
        (
            "cylinder tilting through standing flat",
            Shape::Cylinder { radius: 0.04, length: 0.1 },
            &plane,
            Box::new(move |s| Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.0495), rot(0.04 * (s - 0.5), 0.0, 0.0))),
        ),
        (
            "box tilting through level on the table top",
            Shape::Box { half_extents: Vector3::new(0.06, 0.04, 0.03) },
            &table,
            Box::new(move |s| Isometry3::from_parts(Translation3::new(-0.1, 0.0, 0.0295), rot(0.0, 0.04 * (s - 0.5), 0.0))),
        ),
    ];
    for (name, body, object, path) in cases {
        let mut w = world(&body, object);
        let coarse = largest_step(&mut w, &path, 400);
        let fine = largest_step(&mut w, &path, 4000);
        println!("{name}: largest change per step {coarse:.3e} (400 steps), {fine:.3e} (4000 steps)");
        assert!(coarse > 0.0, "{name}: no contact on the path");
        assert!(fine < coarse / 4.0, "{name}: the force jumps: {coarse:e} → {fine:e}");
    }
}

/// Flat on a plane every bottom material point is equally deep, so the
/// normal force is `W k δⁿ` with the closed-form total weight `W` of the
/// points there: a capsule's two ends and its cylindrical part as balls of
/// its radius side by side (`2 + L/(2r)`), a box's four bottom core corners
/// and four bottom edges (`4 + 2 (a + b)/r`, core half extents `a, b`), a
/// cylinder's bottom rim (`π ρ / r`, core rim radius `ρ`). 0.1 mm deep,
/// less than half a cell (≥ 0.47 mm here), so no point of a box's vertical
/// edges is in. Exact but for round-off (1e-12 relative).
#[test]
fn flat_contacts_carry_the_closed_form_weight() {
    let plane = objects(params(2e5, 0.0, 0.0)).into_iter().find(|o| o.name == "plane").unwrap();
    let depth = 1e-4;
    let (r, len) = (0.03, 0.12);
    let h = Vector3::new(0.06, 0.04, 0.03);
    let rb = ROUNDING * h.min();
    let (rc, lc): (f64, f64) = (0.04, 0.1);
    let rcr = ROUNDING * rc.min(0.5 * lc);
    let cases = [
        (Shape::Capsule { radius: r, length: len }, r, 2.0 + len / (2.0 * r), std::f64::consts::FRAC_PI_2),
        (Shape::Box { half_extents: h }, h.z, 4.0 + 2.0 * ((h.x - rb) + (h.y - rb)) / rb, 0.0),
        (Shape::Cylinder { radius: rc, length: lc }, 0.5 * lc, std::f64::consts::PI * (rc - rcr) / rcr, 0.0),
    ];
    for (shape, half_height, weight, pitch) in cases {
        let mut w = world(&shape, &plane);
        let pose = Isometry3::from_parts(Translation3::new(0.0, 0.0, half_height - depth), UnitQuaternion::from_euler_angles(0.0, pitch, 0.0));
        let c = detect(&mut w, &pose);
        let (f, _) = wrench(&w, &c, &pose.translation.vector);
        let expected = weight * 2e5 * depth.powf(1.5);
        assert!((f.z / expected - 1.0).abs() < 1e-12, "{}: {} vs {expected}", shape.kind(), f.z);
        let e = w.energy(&c);
        assert!((e / (weight * 2e5 * depth.powf(2.5) / 2.5) - 1.0).abs() < 1e-12);
    }
}

/// A capsule far thinner than it is long (radius 1 nm, length 0.13 m) would
/// need 10⁹ cells at the sampling spacing: the chain stops at `MAX_CELLS`
/// cells and keeps its closed-form total weight `2 + L/(2r)` (two ends of
/// weight 1, the side `1/(2r)` per metre), to round-off of the sum (1e-12
/// relative over 4,096 terms).
#[test]
fn a_needle_capsule_keeps_its_weight_with_bounded_points() {
    let (r, l) = (1e-9, 0.13);
    let m = sinew_contact::points::capsule(r, l);
    assert_eq!(m.points.len(), 2 + sinew_contact::MAX_CELLS);
    let total: f64 = m.points.iter().map(|p| p.1).sum();
    let expected = 2.0 + l / (2.0 * r);
    assert!((total - expected).abs() <= 1e-12 * expected, "total weight {total}, expected {expected}");
}
