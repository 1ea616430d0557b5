//! The production reconstruction: an exact, conservative angular pre-filter around each camera
//! pair's baseline, then the exact region test only where the filter lets a pixel through.
//!
//! Every 3-D point X off the baseline of cameras i and j lies in one half-plane bounded by the
//! baseline; its angle φ(X) about the baseline is the same seen from either centre. All points
//! of the epipolar region of pixel p of camera i come from rays through p's square, so their φ
//! lies in the angular interval of p's four corner rays; an object pixel q of camera j touched
//! by the region (q's square grown by ½ + tolerance) has its φ in the interval of the grown
//! square's corner rays. If the two intervals share no angle, q cannot be hit. Intervals are
//! binned (a pixel marks every bin its interval touches), so the filter only ever lets more
//! through; what passes is decided by the same exact test as the oracle
//! ([`super::region_hits`]), which makes the result identical to the oracle's. The per-pixel
//! bins depend only on the calibration and are computed once; a frame costs one pass over the
//! object pixels (marking bins, prefix sums) and one table look-up per robot pixel and camera.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::region::{coarse_mask, region_hits_with};
use super::{DepthMap, RegionScratch, RegionSource};
use crate::camera::Camera;
use crate::mask::Mask;

/// Interval spans at least this close to π are treated as surrounding the baseline.
const NEAR_PI: f64 = std::f64::consts::PI - 1e-6;
/// Angular slack added to every interval.
const SLACK: f64 = 1e-9;

/// A bin range; `k0 > k1` wraps around (`k0..bins` then `0..=k1`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct BinRange {
    k0: u16,
    k1: u16,
}

const EMPTY: BinRange = BinRange {
    k0: u16::MAX,
    k1: u16::MAX,
};

/// The angular filter of one ordered camera pair (robot pixels in `i`, objects in `j`).
#[derive(Clone, Debug)]
struct PairFilter {
    bins: usize,
    robot: Vec<BinRange>,
    object: Vec<BinRange>,
}

/// Angles about a baseline, measured from a reference direction.
struct Pencil {
    u1: Vector3<f64>,
    u2: Vector3<f64>,
    reference: f64,
}

impl Pencil {
    fn new(b: Vector3<f64>, reference_dir: Vector3<f64>) -> Option<Pencil> {
        let b = b.try_normalize(1e-12)?;
        let seed = if b.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u1 = b.cross(&seed).normalize();
        let u2 = b.cross(&u1);
        let mut p = Pencil {
            u1,
            u2,
            reference: 0.0,
        };
        p.reference = p.angle(&reference_dir);
        Some(p)
    }

    fn angle(&self, d: &Vector3<f64>) -> f64 {
        d.dot(&self.u2).atan2(d.dot(&self.u1)) - self.reference
    }
}

/// Wraps an angle to (−π, π].
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a - t * ((a + std::f64::consts::PI) / t).floor();
    if r <= -std::f64::consts::PI { r + t } else { r }
}

/// The interval [lo, hi] (unwrapped, hi − lo < π) of four corner angles; `None` when the
/// corners surround the baseline.
fn corner_interval(a: [f64; 4]) -> Option<(f64, f64)> {
    let a0 = wrap(a[0]);
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for &x in &a[1..] {
        let d = wrap(x - a0);
        lo = lo.min(d);
        hi = hi.max(d);
    }
    (hi - lo < NEAR_PI).then_some((a0 + lo - SLACK, a0 + hi + SLACK))
}

/// Binning of the angle range one camera's image covers.
struct Bins {
    lo: f64,
    width: f64,
    count: usize,
    full: bool,
}

impl Bins {
    /// The bins an interval touches (after wrapping into the covered range).
    fn range(&self, iv: Option<(f64, f64)>) -> BinRange {
        let Some((lo, hi)) = iv else {
            return BinRange {
                k0: 0,
                k1: (self.count - 1) as u16,
            };
        };
        let n = self.count as f64;
        let top = self.lo + self.width * n;
        let mut pieces = [None, None];
        let mut np = 0;
        for shift in [-std::f64::consts::TAU, 0.0, std::f64::consts::TAU] {
            let (a, b) = ((lo + shift).max(self.lo), (hi + shift).min(top));
            if a <= b && np < 2 {
                let k0 = (((a - self.lo) / self.width).floor().clamp(0.0, n - 1.0)) as u16;
                let k1 = (((b - self.lo) / self.width).floor().clamp(0.0, n - 1.0)) as u16;
                pieces[np] = Some((k0, k1));
                np += 1;
            }
        }
        match (pieces[0], pieces[1]) {
            (None, _) => EMPTY,
            (Some((k0, k1)), None) => BinRange { k0, k1 },
            // Two pieces only arise across the seam of a full circle: [a..end] and [0..b].
            (Some((a0, a1)), Some((b0, b1))) => {
                let (first, second) = if a0 <= b0 {
                    ((a0, a1), (b0, b1))
                } else {
                    ((b0, b1), (a0, a1))
                };
                if self.full && first.0 == 0 && second.1 as usize == self.count - 1 {
                    BinRange {
                        k0: second.0,
                        k1: first.1,
                    }
                } else {
                    BinRange {
                        k0: 0,
                        k1: (self.count - 1) as u16,
                    }
                }
            }
        }
    }
}

/// Per-pixel corner intervals of a camera's pixel squares grown to half-size `half`.
fn pixel_intervals(cam: &Camera, pencil: &Pencil, half: f64) -> Vec<Option<(f64, f64)>> {
    let (w, h) = (cam.width() as usize, cam.height() as usize);
    if (half - 0.5).abs() < 1e-12 {
        // Shared corner grid.
        let gw = w + 1;
        let grid: Vec<f64> = (0..(h + 1) * gw)
            .map(|k| pencil.angle(&cam.pixel_ray((k % gw) as f64 - 0.5, (k / gw) as f64 - 0.5)))
            .collect();
        (0..w * h)
            .map(|k| {
                let (x, y) = (k % w, k / w);
                corner_interval([
                    grid[y * gw + x],
                    grid[y * gw + x + 1],
                    grid[(y + 1) * gw + x + 1],
                    grid[(y + 1) * gw + x],
                ])
            })
            .collect()
    } else {
        (0..w * h)
            .map(|k| {
                let (u, v) = ((k % w) as f64, (k / w) as f64);
                let a = [(-half, -half), (half, -half), (half, half), (-half, half)]
                    .map(|(du, dv)| pencil.angle(&cam.pixel_ray(u + du, v + dv)));
                corner_interval(a)
            })
            .collect()
    }
}

impl PairFilter {
    fn new(cam_i: &Camera, cam_j: &Camera, tolerance_px: f64) -> Option<PairFilter> {
        let (wi, hi) = (cam_i.width() as f64, cam_i.height() as f64);
        let centre_ray = cam_i.pixel_ray(0.5 * (wi - 1.0), 0.5 * (hi - 1.0));
        let pencil = Pencil::new(cam_j.center() - cam_i.center(), centre_ray)?;
        let corners = [
            (-0.5, -0.5),
            (wi - 0.5, -0.5),
            (wi - 0.5, hi - 0.5),
            (-0.5, hi - 0.5),
        ]
        .map(|(u, v)| pencil.angle(&cam_i.pixel_ray(u, v)));
        // The image is a convex cone of directions: its angular range is its corners' unless
        // it surrounds the baseline (the other camera or its antipode is in view).
        let bins_target = 4 * cam_i.width().max(cam_i.height()) as usize;
        let bins = match corner_interval(corners) {
            Some((lo, hi)) => {
                let count = bins_target.clamp(16, 8192);
                Bins {
                    lo,
                    width: (hi - lo) / count as f64,
                    count,
                    full: false,
                }
            }
            None => {
                let count = (2 * bins_target).clamp(16, 16384);
                Bins {
                    lo: -std::f64::consts::PI,
                    width: std::f64::consts::TAU / count as f64,
                    count,
                    full: true,
                }
            }
        };
        let robot = pixel_intervals(cam_i, &pencil, 0.5)
            .into_iter()
            .map(|iv| bins.range(iv))
            .collect();
        let object = pixel_intervals(cam_j, &pencil, 0.5 + tolerance_px)
            .into_iter()
            .map(|iv| bins.range(iv))
            .collect();
        Some(PairFilter {
            bins: bins.count,
            robot,
            object,
        })
    }

    /// Prefix counts of marked bins for the object pixels of `objects` (camera j).
    fn marks(&self, objects: &Mask, width: u32) -> Vec<u32> {
        let mut diff = vec![0i32; self.bins + 1];
        for (x, y) in objects.iter_ones() {
            let r = self.object[(y * width + x) as usize];
            if r == EMPTY {
                continue;
            }
            let (k0, k1) = (r.k0 as usize, r.k1 as usize);
            if k0 <= k1 {
                diff[k0] += 1;
                diff[k1 + 1] -= 1;
            } else {
                diff[k0] += 1;
                diff[self.bins] -= 1;
                diff[0] += 1;
                diff[k1 + 1] -= 1;
            }
        }
        let mut prefix = vec![0u32; self.bins + 1];
        let mut cover = 0i32;
        for k in 0..self.bins {
            cover += diff[k];
            prefix[k + 1] = prefix[k] + u32::from(cover > 0);
        }
        prefix
    }

    #[inline]
    fn passes(&self, prefix: &[u32], pixel: usize) -> bool {
        let r = self.robot[pixel];
        if r == EMPTY {
            return false;
        }
        let (k0, k1) = (r.k0 as usize, r.k1 as usize);
        if k0 <= k1 {
            prefix[k1 + 1] > prefix[k0]
        } else {
            prefix[self.bins] > prefix[k0] || prefix[k1 + 1] > 0
        }
    }
}

/// Precomputed angular filters for every ordered camera pair.
#[derive(Clone, Debug)]
pub struct Reconstructor {
    cameras: usize,
    tolerance_px: f64,
    pairs: Vec<Option<PairFilter>>,
}

impl Reconstructor {
    /// Precomputes the filters (cost: a few angle evaluations per pixel and pair).
    pub fn new(cameras: &[Camera], tolerance_px: f64) -> Self {
        let c = cameras.len();
        let pairs = (0..c * c)
            .into_par_iter()
            .map(|k| {
                let (i, j) = (k / c, k % c);
                if i == j {
                    None
                } else {
                    PairFilter::new(&cameras[i], &cameras[j], tolerance_px)
                }
            })
            .collect();
        Reconstructor {
            cameras: c,
            tolerance_px,
            pairs,
        }
    }

    /// Pseudo-obstacle pixels of every camera, identical to
    /// [`crate::testing::pseudo_obstacles_naive`] with the same arguments.
    pub fn pseudo_obstacles(
        &self,
        cameras: &[Camera],
        depth: &[DepthMap],
        robot: &[Mask],
        objects: &[Mask],
        needed: usize,
    ) -> Vec<Mask> {
        let c = self.cameras;
        let half = 0.5 + self.tolerance_px;
        let prefixes: Vec<Option<Vec<u32>>> = (0..c * c)
            .into_par_iter()
            .map(|k| {
                let (i, j) = (k / c, k % c);
                if i == j || objects[j].bbox().is_none() {
                    return None;
                }
                self.pairs[k]
                    .as_ref()
                    .map(|f| f.marks(&objects[j], cameras[j].width()))
            })
            .collect();
        let has_objects: Vec<bool> = objects.iter().map(|o| o.bbox().is_some()).collect();
        let coarse: Vec<Mask> = objects.par_iter().map(coarse_mask).collect();
        (0..c)
            .into_par_iter()
            .map(|i| {
                let mut out = Mask::new(cameras[i].width(), cameras[i].height());
                let others = (0..c).filter(|&j| j != i && has_objects[j]).count();
                if needed == 0 || others >= needed {
                    let mut scratch: Vec<RegionScratch> = cameras
                        .iter()
                        .map(|cam| RegionScratch::new(cam.width(), cam.height()))
                        .collect();
                    let mut candidates = Vec::with_capacity(c);
                    let mut hints: Vec<Option<f64>> = vec![None; c];
                    let w = cameras[i].width();
                    for (x, y) in robot[i].iter_ones() {
                        let Some(z) = depth[i].get(x, y) else {
                            continue;
                        };
                        let pixel = (y * w + x) as usize;
                        candidates.clear();
                        for j in (0..c).filter(|&j| j != i && has_objects[j]) {
                            let pass = match (&self.pairs[i * c + j], &prefixes[i * c + j]) {
                                (Some(f), Some(p)) => f.passes(p, pixel),
                                _ => true,
                            };
                            if pass {
                                candidates.push(j);
                            }
                        }
                        if candidates.len() < needed {
                            continue;
                        }
                        let mut hits = 0;
                        for (n, &j) in candidates.iter().enumerate() {
                            if hits + (candidates.len() - n) < needed {
                                break;
                            }
                            if region_hits_with(
                                &RegionSource {
                                    camera: &cameras[i],
                                    x,
                                    y,
                                    depth: z,
                                },
                                &cameras[j],
                                &objects[j],
                                Some(&coarse[j]),
                                half,
                                &mut scratch[j],
                                &mut hints[j],
                            ) {
                                hits += 1;
                                if hits >= needed {
                                    break;
                                }
                            }
                        }
                        if hits >= needed {
                            out.set(x, y, true);
                        }
                    }
                }
                out.update_bbox();
                out
            })
            .collect()
    }
}
