//! The hidden-depth bound's fast path: pixels whose square lies inside a face's image.
//!
//! Let a face polygon `F` lie wholly in front of the camera (every vertex at `z > 0`) in the
//! plane `n · p = offset`, `offset ≠ 0`, and let a pixel's square `Q` lie inside the image of
//! `F`. Every ray through `Q` meets `F` (its image covers `Q`), and meets the plane only once,
//! so the part of `F` in the pyramid of rays through `Q` — the slow path's clipped cell — is
//! the part of the plane in that pyramid: the quadrilateral whose corners are the plane's hits
//! by the four corner rays. It is computed here directly, instead of by four clips.
//!
//! The bound's safety does not rest on the inside test: whenever the four corner rays hit the
//! plane in front of the camera, the quadrilateral contains the cell, so its distance is never
//! larger than the cell's. The test keeps the bound tight: a pixel whose pyramid misses `F`
//! must not be lowered by it. Distances are lowered by twice the slow path's slack, so that
//! their different rounding leaves this path's bound at or below the slow one's (the tests
//! compare the two on random scenes).

use nalgebra::{Point3, Vector3};

use crate::camera::Intrinsics;

/// Corners nearer the camera plane than this make the face take the slow path.
const MIN_Z: f64 = 1e-6;

/// How far inside the face's image (pixels) a square's corners must lie to be counted inside:
/// far above the rounding of projected coordinates.
const MARGIN: f64 = 1e-6;

/// A face's image, for finding the pixel squares inside it.
pub(super) struct Interior {
    /// The projected vertices `(u, v)`, in order.
    image: Vec<(f64, f64)>,
    /// The smallest and largest `u` of `image`.
    u_range: (f64, f64),
    /// The image of the plane's nearest point to the camera, when it lies in front.
    foot: Option<(f64, f64)>,
}

impl Interior {
    /// The image of `poly` (optical frame) when the face is wholly in front of the camera and
    /// its plane's `offset` keeps the camera off it; `None` sends the face to the slow path.
    pub(super) fn new(
        poly: &[Point3<f64>],
        k: &Intrinsics,
        n: &Vector3<f64>,
        offset: f64,
    ) -> Option<Self> {
        if poly.len() < 3
            || !offset.is_finite()
            || offset.abs() < 1e-9
            || poly.iter().any(|p| p.z.is_nan() || p.z < MIN_Z)
        {
            return None;
        }
        let image: Vec<(f64, f64)> = poly
            .iter()
            .map(|p| (k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy))
            .collect();
        let u_range = image
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(u, _)| {
                (a.min(u), b.max(u))
            });
        let f = n * offset;
        let foot = (f.z > 0.0).then(|| (k.fx * f.x / f.z + k.cx, k.fy * f.y / f.z + k.cy));
        u_range.0.is_finite().then_some(Interior {
            image,
            u_range,
            foot,
        })
    }

    /// For the rows `rows` of column `x` (rows [`Interior::rows`] returned), in order, a lower
    /// bound of the distance from the camera to the plane's part in each pixel's pyramid:
    /// `|offset|` when the plane's nearest point may image into the pixel's square, else the
    /// distance to the nearest of the quadrilateral's four sides. `None` for a pixel with a
    /// corner ray that does not hit the plane in front of the camera. Corners and sides shared
    /// by the column's neighbouring pixels are computed once.
    pub(super) fn column_distances(
        &self,
        k: &Intrinsics,
        n: &Vector3<f64>,
        offset: f64,
        x: u32,
        rows: (u32, u32),
        out: &mut Vec<Option<f64>>,
    ) {
        out.clear();
        let xf = f64::from(x);
        let (dx0, dx1) = ((xf - 0.5 - k.cx) / k.fx, (xf + 0.5 - k.cx) / k.fx);
        let hit = |dx: f64, dy: f64| {
            let d = Vector3::new(dx, dy, 1.0);
            let t = offset / n.dot(&d);
            (t.is_finite() && t >= MIN_Z).then(|| Point3::from(d * t))
        };
        let corners = |v: f64| {
            let dy = (v - k.cy) / k.fy;
            hit(dx0, dy).zip(hit(dx1, dy))
        };
        let near = 0.5 + MARGIN;
        let foot_u = self.foot.filter(|(u, _)| (u - xf).abs() <= near);
        let mut top = corners(f64::from(rows.0) - 0.5);
        let mut top_side = top.map(|(l, r)| segment_distance2(&l, &r));
        for y in rows.0..=rows.1 {
            let yf = f64::from(y);
            let bottom = corners(yf + 0.5);
            let bottom_side = bottom.map(|(l, r)| segment_distance2(&l, &r));
            out.push(match (top, top_side, bottom, bottom_side) {
                (Some((tl, tr)), Some(ts), Some((bl, br)), Some(bs)) => {
                    if foot_u.is_some_and(|(_, v)| (v - yf).abs() <= near) {
                        // Every point of the plane is at least |offset| away.
                        Some(offset.abs())
                    } else {
                        // The plane's nearest point lies outside the quadrilateral, whose
                        // nearest point is then on its boundary.
                        let sides = segment_distance2(&tl, &bl).min(segment_distance2(&tr, &br));
                        Some(ts.min(bs).min(sides).sqrt())
                    }
                }
                _ => None,
            });
            (top, top_side) = (bottom, bottom_side);
        }
    }

    /// The `v` interval where the vertical line `u = c` crosses the image, if it does.
    fn column(&self, c: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let m = self.image.len();
        for i in 0..m {
            let (a, b) = (self.image[i], self.image[(i + 1) % m]);
            if (a.0 - c) * (b.0 - c) > 0.0 || a.0 == b.0 {
                continue;
            }
            let v = a.1 + (c - a.0) * (b.1 - a.1) / (b.0 - a.0);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// The rows `y` within `span` (the column's rows in the image that may meet the face) of
    /// column `x` whose pixel squares lie inside the face's image (every corner at least
    /// [`MARGIN`] inside along the column), if any.
    pub(super) fn rows(&self, x: u32, span: (u32, u32)) -> Option<(u32, u32)> {
        let (u0, u1) = (f64::from(x) - 0.5, f64::from(x) + 0.5);
        if !(u0 >= self.u_range.0 + MARGIN && u1 <= self.u_range.1 - MARGIN) {
            return None;
        }
        let (a, b) = (self.column(u0)?, self.column(u1)?);
        let (top, bottom) = (a.0.max(b.0) + MARGIN, a.1.min(b.1) - MARGIN);
        if !(top.is_finite() && bottom.is_finite()) {
            return None;
        }
        // Rows with y − ½ >= top and y + ½ <= bottom, within the span.
        let first = (top + 0.5).ceil().max(f64::from(span.0));
        let last = (bottom - 0.5).floor().min(f64::from(span.1));
        (first <= last).then_some((first as u32, last as u32))
    }
}

/// The squared distance from the origin to the segment `[a, b]`.
pub(super) fn segment_distance2(a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let e = b - a;
    let l2 = e.norm_squared();
    let t = if l2 > 0.0 {
        (-a.coords.dot(&e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a.coords + e * t).norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A face whose image reaches far beyond the image (a camera nearly flush with it) gives
    /// only rows within the span asked for, and only rows whose squares are inside it.
    #[test]
    fn rows_stay_within_the_span_and_inside_the_image_of_the_face() {
        let k = Intrinsics {
            fx: 100.0,
            fy: 100.0,
            cx: 47.5,
            cy: 35.5,
            width: 96,
            height: 72,
        };
        // The plane z = 1 − 0.999 y, reaching down to 1e-3 m in front of the camera.
        let n = Vector3::new(0.0, 0.999, 1.0).normalize();
        let offset = n.z;
        let at = |x: f64, y: f64| Point3::new(x, y, 1.0 - 0.999 * y);
        let poly = [at(-5.0, -5.0), at(5.0, -5.0), at(5.0, 1.0), at(-5.0, 1.0)];
        let face = Interior::new(&poly, &k, &n, offset).unwrap();
        let (mut out, mut seen) = (Vec::new(), 0);
        for x in 0..96 {
            if let Some((a, b)) = face.rows(x, (0, 71)) {
                assert!(a <= b && b <= 71, "column {x}: rows {a}..={b}");
                face.column_distances(&k, &n, offset, x, (a, b), &mut out);
                assert_eq!(out.len(), (b - a + 1) as usize);
                seen += out.len();
            }
        }
        assert!(seen > 1000, "{seen} pixels inside");
        // Below the image's bottom row nothing is asked for.
        assert_eq!(face.rows(50, (72, 71)), None);
    }
}
