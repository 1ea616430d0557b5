//! Which obstacles the θ assumption covers: an obstacle is *masked* in a camera when any of
//! its pixels is not seen as an object pixel there (hidden behind the robot or a static
//! object, inside the dilated robot image, removed by noise suppression), or when it leaves
//! the image.
//!
//! In a distorted camera the checker works on the bilinearly rectified frame, where a rim
//! pixel of an object blends its colour with what lies behind it. Such a pixel belongs to the
//! object only in part; whether it clears the difference threshold depends on the colours
//! involved, not on visibility. The obstacle's pixels are therefore the rectified pixels
//! whose whole interpolation footprint shows the obstacle (its exact flat colour in the
//! obstacle-alone rendering); counting the rim would call every obstacle masked in every
//! distorted camera, leave it out of the false-negative truth, and so test nothing. In an
//! undistorted camera nothing changes: the frame is not resampled and every obstacle pixel
//! has the flat colour.

use argus_checker::{Checker, Scene};

use crate::error::{Result, ScenarioError};
use crate::load::{BACKGROUND, obstacle_color, obstacle_objects, placed};
use crate::render::{render_view, tessellate};
use crate::schema::ObjectSection;

/// Whether obstacle `o` (index `index`) is masked in camera `cam` of `scene`.
///
/// The obstacle is rendered alone (rectified like the frames); it is masked when some pixel
/// it covers (inside the camera's valid area; in a distorted camera, a pixel whose whole
/// interpolation footprint it covers) is not an obstacle pixel of the scene, or when a
/// vertex of its tessellation projects behind the near plane, outside the image or into the
/// area the camera cannot vouch for.
pub fn is_masked(
    checker: &Checker,
    scene: &Scene,
    cam: usize,
    index: usize,
    o: &ObjectSection,
    path: &std::path::Path,
) -> Result<bool> {
    let camera = &checker.cameras()[cam];
    let (w, h) = (camera.width() as f64, camera.height() as f64);
    let p = placed(o);
    let mut triangles = Vec::new();
    tessellate(&p.shape, &p.origin, &mut triangles);
    let unseen = checker.unseen(cam);
    let leaves = triangles.iter().flatten().any(|v| match camera.project(v) {
        Some(px) => {
            !(px.x >= 0.0 && px.x < w && px.y >= 0.0 && px.y < h)
                || unseen.get(px.x as u32, px.y as u32)
        }
        None => true,
    });
    if leaves {
        return Ok(true);
    }
    let alone = obstacle_objects(std::slice::from_ref(o));
    let raw = render_view(camera, &alone, BACKGROUND);
    let img = checker
        .rectify(cam, &raw)
        .map_err(|e| ScenarioError::Checker {
            path: path.to_path_buf(),
            field: format!("obstacle[{index}]"),
            source: Box::new(e),
        })?;
    let obstacle = &scene.cameras()[cam].obstacle();
    // The flat colour `obstacle_objects` gives its first (here: only) object.
    let color = obstacle_color(0);
    for (x, y, px) in img.enumerate_pixels() {
        // Pixels outside the valid area read black after rectification and say nothing;
        // blended rim pixels of a rectified frame are only partly the obstacle's.
        if px.0 != color || unseen.get(x, y) {
            continue;
        }
        if !obstacle.get(x, y) {
            return Ok(true);
        }
    }
    Ok(false)
}
