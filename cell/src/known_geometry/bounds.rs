//! Tight, cheap bounding volumes of the parts: a capsule around every shape and, for boxes,
//! the box itself, used to prove two parts farther apart than a margin before parry's GJK
//! runs.
//!
//! Every shape lies inside its capsule (a cylinder or capsule inside the capsule on its axis
//! with its radius; a box inside the capsule on its longest axis with the radius of its cross
//! section's half-diagonal; a sphere or mesh inside its bounding sphere). Two parts are at
//! least as far apart as their bounding volumes, and two volumes at least as far apart as
//! (a) their capsules' axis segments less both radii and (b) the gap between their extents
//! along any unit direction — here each box's own axes. So [`far_apart`] saying `true` proves
//! the parts' distance exceeds the margin: skipping the exact query then never drops a real
//! hit. Lengths carry a slack of [`SLACK`] for rounding.

use argus_checker::geometry::Shape;
use nalgebra::{Isometry3, Point3, Vector3};

/// Metres added to every radius for rounding in these few flops.
pub(crate) const SLACK: f64 = 1e-9;

/// A part's bounding volumes in its owner's frame.
#[derive(Clone, Debug)]
pub(crate) struct Bound {
    /// Capsule axis end points.
    p0: Point3<f64>,
    p1: Point3<f64>,
    /// Capsule radius.
    radius: f64,
    /// For boxes: owner-from-box pose and half extents.
    cuboid: Option<(Isometry3<f64>, Vector3<f64>)>,
}

impl Bound {
    /// The bounds of `shape` at owner-from-shape `origin`; `center`/`radius` bound it as a
    /// sphere (used for meshes).
    pub(crate) fn new(
        shape: &Shape,
        origin: &Isometry3<f64>,
        center: Point3<f64>,
        radius: f64,
    ) -> Self {
        let axis = |h: f64, r: f64| Bound {
            p0: origin * Point3::new(0.0, 0.0, -h),
            p1: origin * Point3::new(0.0, 0.0, h),
            radius: r,
            cuboid: None,
        };
        match shape {
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                axis(0.5 * length, *radius)
            }
            Shape::Box { size } => {
                let h = size / 2.0;
                let long = h.imax();
                let mut dir = Vector3::zeros();
                dir[long] = h[long];
                let cross = (h.norm_squared() - h[long] * h[long]).max(0.0).sqrt();
                Bound {
                    p0: origin * Point3::from(-dir),
                    p1: origin * Point3::from(dir),
                    radius: cross,
                    cuboid: Some((*origin, h)),
                }
            }
            Shape::Sphere { .. } | Shape::Mesh(_) => Bound {
                p0: center,
                p1: center,
                radius,
                cuboid: None,
            },
        }
    }
}

/// Squared distance between segments `[p0, p1]` and `[q0, q1]` (Ericson, Real-Time Collision
/// Detection, 5.1.9).
fn segment_distance_sq(p0: Point3<f64>, p1: Point3<f64>, q0: Point3<f64>, q1: Point3<f64>) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    const TINY: f64 = 1e-18;
    let (s, t) = if a <= TINY && e <= TINY {
        (0.0, 0.0)
    } else if a <= TINY {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= TINY {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > TINY * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm_squared()
}

/// Whether the gap between `cap` (world segment and radius) and the box at world pose `bw`
/// with half extents `h`, along one of the box's axes, exceeds `reach`.
fn box_axis_gap(
    (p0, p1, r): (Point3<f64>, Point3<f64>, f64),
    bw: &Isometry3<f64>,
    h: &Vector3<f64>,
    reach: f64,
) -> bool {
    let (l0, l1) = (
        bw.inverse_transform_point(&p0),
        bw.inverse_transform_point(&p1),
    );
    (0..3).any(|k| {
        let (lo, hi) = (l0[k].min(l1[k]) - r, l0[k].max(l1[k]) + r);
        lo - h[k] > reach || -h[k] - hi > reach
    })
}

/// `true` when parts bounded by `a` (owner pose `pa`) and `b` (owner pose `pb`) are proven to
/// be farther apart than `margin` (see the module docs); `false` says nothing.
#[inline]
pub(crate) fn far_apart(
    a: &Bound,
    pa: &Isometry3<f64>,
    b: &Bound,
    pb: &Isometry3<f64>,
    margin: f64,
) -> bool {
    let (a0, a1, b0, b1) = (pa * a.p0, pa * a.p1, pb * b.p0, pb * b.p1);
    let reach = a.radius + b.radius + margin + SLACK;
    if segment_distance_sq(a0, a1, b0, b1) > reach * reach {
        return true;
    }
    // A capsule against a box, along the box's axes (both ways round for two boxes).
    let against = |cap: (Point3<f64>, Point3<f64>, f64), other: &Bound, po: &Isometry3<f64>| {
        other
            .cuboid
            .as_ref()
            .is_some_and(|(o, h)| box_axis_gap(cap, &(po * o), h, margin + SLACK))
    };
    against((a0, a1, a.radius), b, pb) || against((b0, b1, b.radius), a, pa)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distances() {
        let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        let d = |a, b, c, e| segment_distance_sq(a, b, c, e).sqrt();
        // Crossing, parallel, end to end, point to segment, point to point.
        assert!(
            (d(p(-1., 0., 0.), p(1., 0., 0.), p(0., -1., 1.), p(0., 1., 1.)) - 1.0).abs() < 1e-12
        );
        assert!(
            (d(p(0., 0., 0.), p(1., 0., 0.), p(0.5, 2., 0.), p(3., 2., 0.)) - 2.0).abs() < 1e-12
        );
        assert!(
            (d(p(0., 0., 0.), p(1., 0., 0.), p(2., 0., 0.), p(3., 0., 0.)) - 1.0).abs() < 1e-12
        );
        assert!(
            (d(p(0., 0., 0.), p(0., 0., 0.), p(-1., 1., 0.), p(1., 1., 0.)) - 1.0).abs() < 1e-12
        );
        assert!(
            (d(p(1., 2., 2.), p(1., 2., 2.), p(1., 2., 0.), p(1., 2., 0.)) - 2.0).abs() < 1e-12
        );
    }
}
