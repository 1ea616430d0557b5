//! The naive reconstruction, pixel by pixel and region by region: the test oracle.

use super::{DepthMap, RegionScratch, RegionSource, region_hits};
use crate::camera::Camera;
use crate::mask::Mask;

/// Pseudo-obstacle pixels of every camera: robot pixels whose epipolar region touches object
/// pixels in at least `needed` other cameras (`needed` = C − θ).
pub fn pseudo_obstacles_naive(
    cameras: &[Camera],
    depth: &[DepthMap],
    robot: &[Mask],
    objects: &[Mask],
    needed: usize,
    tolerance_px: f64,
) -> Vec<Mask> {
    let half = 0.5 + tolerance_px;
    (0..cameras.len())
        .map(|i| {
            let mut out = Mask::new(cameras[i].width(), cameras[i].height());
            let mut scratch: Vec<RegionScratch> = cameras
                .iter()
                .map(|c| RegionScratch::new(c.width(), c.height()))
                .collect();
            for (x, y) in robot[i].iter_ones() {
                let Some(z) = depth[i].get(x, y) else {
                    continue;
                };
                let mut count = 0;
                for j in 0..cameras.len() {
                    if j != i
                        && region_hits(
                            &RegionSource {
                                camera: &cameras[i],
                                x,
                                y,
                                depth: z,
                            },
                            &cameras[j],
                            &objects[j],
                            half,
                            &mut scratch[j],
                        )
                    {
                        count += 1;
                    }
                }
                if count >= needed {
                    out.set(x, y, true);
                }
            }
            out.update_bbox();
            out
        })
        .collect()
}
