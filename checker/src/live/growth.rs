//! Growth of obstacle and pseudo-obstacle pixels for motion between frames, pixel by pixel.
//!
//! A point X of the grown workspace box seen at pixel p lies at optical depth `z(X) ≥ z0(p)`,
//! the nearest depth of the box in p's cone ([`DepthMap`]). Moving at most `d` metres inside the
//! box, its depth stays at least `max(z0(p) − d, z_min)` (z_min: the box's nearest depth), so its
//! image moves at most `r(p) = d · max(fx, fy) · √(1 + x̄² + ȳ²) / max(z0(p) − d, z_min)` pixels
//! (x̄, ȳ: the largest normalised image coordinates, at the image corners). Each pixel is
//! dilated by its own `r(p)`, rounded up to one of a few radius levels (so a handful of square
//! dilations do it). A pixel whose cone misses the box takes the global bound (z0 = z_min).
//! The single global radius of [`Checker::growth_px`](crate::Checker::growth_px) is the largest
//! `r(p)`; far pixels grow much less, which keeps a person across the cell from blocking it.

use crate::mask::Mask;
use crate::reconstruct::DepthMap;

/// Radius levels: every radius is rounded up to the next level (≈ ×1.25 apart).
fn level(r: u32) -> u32 {
    if r <= 4 {
        return r;
    }
    let mut l = 4u32;
    while l < r {
        l = (l * 5).div_ceil(4);
    }
    l
}

/// The motion-growth parameters of one camera for one frame set.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Growth {
    /// `d · max(fx, fy) · √(1 + x̄² + ȳ²)`, pixel·metres.
    pub scale: f64,
    /// Distance covered, metres.
    pub reach: f64,
    /// Nearest depth of the grown box.
    pub z_min: f64,
    /// Image diagonal: radii past it reach every pixel.
    pub diagonal: f64,
}

impl Growth {
    /// The radius for a pixel whose cone meets the box nearest at `z0` (`None`: unbounded).
    pub(super) fn radius(&self, z0: Option<f64>) -> Option<u32> {
        let z = (z0.unwrap_or(self.z_min) - self.reach).max(self.z_min);
        let r = self.scale / z;
        (r.is_finite() && r < self.diagonal).then(|| r.ceil() as u32)
    }

    /// `m` with every set pixel dilated by its own radius; also the largest radius used
    /// (`None`: unbounded, and the result is the whole image).
    pub(super) fn apply(&self, m: &Mask, depth: &DepthMap) -> (Mask, Option<u32>) {
        if self.reach <= 0.0 || m.bbox().is_none() {
            return (m.clone(), Some(0));
        }
        let mut by_level: Vec<(u32, Mask)> = Vec::new();
        let mut largest = 0;
        for (x, y) in m.iter_ones() {
            let Some(r) = self.radius(depth.get(x, y).map(|z| z.0)) else {
                return (Mask::full(m.width(), m.height()), None);
            };
            let l = level(r);
            largest = largest.max(l);
            match by_level.iter_mut().find(|(k, _)| *k == l) {
                Some((_, part)) => part.set(x, y, true),
                None => {
                    let mut part = Mask::new(m.width(), m.height());
                    part.set(x, y, true);
                    by_level.push((l, part));
                }
            }
        }
        let mut out = Mask::new(m.width(), m.height());
        for (l, mut part) in by_level {
            part.update_bbox();
            out.or_assign(&part.dilate_square(l));
        }
        out.update_bbox();
        (out, Some(largest))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Camera, Intrinsics};
    use crate::geometry::WorkspaceBox;
    use nalgebra::{Point3, Vector3};
    use rand::{RngExt, SeedableRng};

    #[test]
    fn every_point_moving_in_the_box_stays_inside_its_grown_pixel() {
        let k = Intrinsics::centred(200.0, 320, 240);
        let pose =
            Camera::pose_look_at([1.75, 1.75, 2.6], [0.0, 0.0, 0.75], [0.0, 0.0, 1.0]).unwrap();
        let cam = Camera::new("cam", k, None, pose).unwrap();
        let ws = WorkspaceBox::new(
            Point3::new(-1.0, -1.0, 0.0),
            Point3::new(1.0, 1.0, 2.0),
            0.02,
        )
        .unwrap();
        let depth = DepthMap::new(&cam, &ws);
        let view = cam.workspace_view(&ws);
        let factor = 200.0 * (1.0 + (160.0f64 / 200.0).powi(2) + (120.0f64 / 200.0).powi(2)).sqrt();
        let (lo, hi) = (ws.grown_min(), ws.grown_max());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let mut tested = 0;
        for reach in [0.05, 0.26, 0.6] {
            let g = Growth {
                scale: reach * factor,
                reach,
                z_min: view.z_min,
                diagonal: 400.0,
            };
            for _ in 0..1500 {
                let a = Point3::new(
                    rng.random_range(lo.x..hi.x),
                    rng.random_range(lo.y..hi.y),
                    rng.random_range(lo.z..hi.z),
                );
                let dir = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
                .normalize();
                let b = a + dir * reach * rng.random_range(0.0..=1.0);
                if !(0..3).all(|j| b[j] >= lo[j] && b[j] <= hi[j]) {
                    continue;
                }
                let (Some(pa), Some(pb)) = (cam.project(&a), cam.project(&b)) else {
                    continue;
                };
                let pix = |p: nalgebra::Point2<f64>| {
                    let (x, y) = (p.x.round(), p.y.round());
                    (x >= 0.0 && y >= 0.0 && x < 320.0 && y < 240.0).then_some((x as u32, y as u32))
                };
                let (Some(ia), Some(ib)) = (pix(pa), pix(pb)) else {
                    continue;
                };
                let mut m = Mask::new(320, 240);
                m.set(ia.0, ia.1, true);
                m.update_bbox();
                let (grown, r) = g.apply(&m, &depth);
                assert!(
                    grown.get(ib.0, ib.1),
                    "reach {reach}: {ia:?} -> {ib:?} not covered (radius {r:?})"
                );
                tested += 1;
            }
        }
        assert!(tested > 2000, "{tested}");
    }

    #[test]
    fn levels_round_up_and_are_few() {
        let mut distinct = std::collections::BTreeSet::new();
        for r in 0..2000 {
            let l = level(r);
            assert!(
                l >= r && (r <= 4 || l as f64 <= r as f64 * 1.25 + 2.0),
                "{r} -> {l}"
            );
            distinct.insert(l);
        }
        assert!(distinct.len() < 40, "{}", distinct.len());
    }
}
