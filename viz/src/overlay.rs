//! Per-camera pictures in the style of the paper's Figure 3: the current (rectified) frame
//! dimmed, obstacle pixels O blue, pseudo-obstacle pixels P orange, pixels the camera cannot
//! vouch for dark purple, the current robot image R outlined white, and generated robot images
//! T of queried configurations outlined (green when free, magenta in collision) and numbered
//! (`#1`, `#2`, … as in the header), with their
//! intersections T ∩ (O ∪ P ∪ unseen) red, drawn last. Under the θ-hull, the hull's image
//! (teal) takes the place of P, and intersections are those of T with it (the verdict itself
//! is decided in 3-D).

use argus_checker::mask::{Mask, PixelRect};
use argus_checker::{Checker, Scene, Verdict};
use image::RgbImage;

use crate::draw::{
    COLLISION, CURRENT_ROBOT, FREE, HULL, INTERSECTION, OBSTACLE, PSEUDO, UNSEEN, blend, dim, fill,
    outline,
};
use crate::error::{Result, VizError};
use crate::font::{draw_text, text_height};

/// The colour a configuration's outline gets.
pub fn verdict_color(v: &Verdict) -> [u8; 3] {
    if v.collision { COLLISION } else { FREE }
}

/// Camera `cam`'s scene images, checked against the checker (index, sizes).
fn scene_camera<'s>(
    checker: &Checker,
    scene: &'s Scene,
    cam: usize,
) -> Result<&'s argus_checker::SceneCamera> {
    let cameras = checker.cameras().len();
    let (Some(_), Some(sc)) = (checker.cameras().get(cam), scene.cameras().get(cam)) else {
        return Err(VizError::CameraIndex {
            index: cam,
            cameras: cameras.min(scene.cameras().len()),
        });
    };
    checker.validate_scene(scene)?;
    Ok(sc)
}

/// The scene layers shared by every overlay: dimmed rectified frame, unseen, O, P, R outline.
fn scene_layers(checker: &Checker, scene: &Scene, cam: usize, raw: &RgbImage) -> Result<RgbImage> {
    let sc = scene_camera(checker, scene, cam)?;
    let mut img = dim(&checker.rectify(cam, raw)?);
    let mut unseen = sc.pseudo_or_unseen().clone();
    unseen.and_not_assign(sc.pseudo());
    fill(&mut img, &unseen, UNSEEN);
    match checker.hull_image(scene, cam) {
        Some(h) => {
            blend(&mut img, &h, HULL, 0.6);
            fill(&mut img, sc.obstacle(), OBSTACLE);
        }
        None => {
            fill(&mut img, sc.obstacle(), OBSTACLE);
            fill(&mut img, sc.pseudo(), PSEUDO);
        }
    }
    fill(&mut img, &outline(sc.robot()), CURRENT_ROBOT);
    Ok(img)
}

/// The generated robot image of `q` in camera `cam` and its intersections with what it must
/// avoid there (O ∪ P ∪ unseen).
pub fn robot_image_and_hits(
    checker: &Checker,
    scene: &Scene,
    cam: usize,
    q: &[f64],
) -> Result<(Mask, Mask)> {
    let sc = scene_camera(checker, scene, cam)?;
    let t = checker.robot_image(cam, q)?;
    let mut hits = t.clone();
    match checker.hull_image(scene, cam) {
        Some(mut h) => {
            h.or_assign(sc.obstacle());
            hits.and_assign(&h);
        }
        None => hits.and_assign(sc.occupied()),
    }
    Ok((t, hits))
}

/// Camera `cam`'s picture for `argus check`: the scene layers, then per configuration its
/// generated robot image outlined in [`verdict_color`], then every intersection red. `raw` is
/// the camera's current frame as captured (it is rectified here); the picture has the camera's
/// size.
pub fn check_overlay(
    checker: &Checker,
    scene: &Scene,
    cam: usize,
    raw: &RgbImage,
    configs: &[(Vec<f64>, Verdict)],
) -> Result<RgbImage> {
    let mut img = scene_layers(checker, scene, cam, raw)?;
    let untouched = dim(&checker.rectify(cam, raw)?);
    let mut all_hits = Mask::new(img.width(), img.height());
    let mut labels = Vec::with_capacity(configs.len());
    for (k, (q, v)) in configs.iter().enumerate() {
        let (t, hits) = robot_image_and_hits(checker, scene, cam, q)?;
        fill(&mut img, &outline(&t), verdict_color(v));
        all_hits.or_assign(&hits);
        if let Some(b) = t.bbox() {
            labels.push((k, b, verdict_color(v)));
        }
    }
    fill(&mut img, &all_hits, INTERSECTION);
    // Where an outline runs along the current robot's (a configuration at or near the
    // current one), the current robot's shows through as white dashes.
    let current = outline(scene_camera(checker, scene, cam)?.robot());
    for (x, y) in current.iter_ones() {
        if is_dash(x, y) && !all_hits.get(x, y) && x < img.width() && y < img.height() {
            img.put_pixel(x, y, image::Rgb(CURRENT_ROBOT));
        }
    }
    // Each outline numbered as in the header (#1, #2, …) above its top-left corner, drawn
    // only on the plain frame: a label never covers a mask pixel.
    for (k, b, color) in labels {
        let (x, y) = label_origin(&b);
        let mut text = RgbImage::new(img.width(), img.height());
        draw_text(&mut text, x, y, &label(k), 1, [255, 255, 255]);
        for (px, py, p) in text.enumerate_pixels() {
            if p.0 != [0, 0, 0] && img.get_pixel(px, py) == untouched.get_pixel(px, py) {
                img.put_pixel(px, py, image::Rgb(color));
            }
        }
    }
    Ok(img)
}

/// Whether pixel `(x, y)` of the current robot's outline is redrawn white over the checked
/// configurations' outlines (every other pair of pixels along a diagonal pattern).
pub fn is_dash(x: u32, y: u32) -> bool {
    (x + y) % 4 < 2
}

/// The label of the `k`-th (0-based) checked configuration: `#1`, `#2`, …
pub fn label(k: usize) -> String {
    format!("#{}", k + 1)
}

/// Where (top-left, font scale 1) the label of a configuration whose robot image has the
/// bounding box `b` is drawn: just above the box's top-left corner.
pub fn label_origin(b: &PixelRect) -> (i64, i64) {
    let y = i64::from(b.y0) - i64::from(text_height(1)) - 1;
    (i64::from(b.x0), y.max(0))
}

/// Colour of sample `k` of `n` along a path: green at the start to yellow at the goal.
pub fn path_color(k: usize, n: usize) -> [u8; 3] {
    let t = if n <= 1 {
        0.0
    } else {
        k as f32 / (n - 1) as f32
    };
    let (a, b) = (FREE, [255u8, 220, 40]);
    std::array::from_fn(|c| (a[c] as f32 * (1.0 - t) + b[c] as f32 * t).round() as u8)
}

/// How many configurations along a path `argus plan --viz` draws.
pub const PATH_SAMPLES: usize = 8;

/// Opacity of a path sample's filled silhouette ("faded").
pub const PATH_FILL_ALPHA: f32 = 0.2;

/// Camera `cam`'s picture for `argus plan`: the scene layers, the silhouettes of `samples`
/// (configurations along the path) filled faintly and outlined in [`path_color`], the first
/// and last outlined solid, and their intersections red.
pub fn path_overlay(
    checker: &Checker,
    scene: &Scene,
    cam: usize,
    raw: &RgbImage,
    samples: &[Vec<f64>],
) -> Result<RgbImage> {
    let mut img = scene_layers(checker, scene, cam, raw)?;
    let mut all_hits = Mask::new(img.width(), img.height());
    let n = samples.len();
    let mut ends = Vec::new();
    for (k, q) in samples.iter().enumerate() {
        let (t, hits) = robot_image_and_hits(checker, scene, cam, q)?;
        let c = path_color(k, n);
        blend(&mut img, &t, c, PATH_FILL_ALPHA);
        let o = outline(&t);
        if k == 0 || k + 1 == n {
            ends.push((o, c));
        } else {
            blend(&mut img, &o, c, 0.6);
        }
        all_hits.or_assign(&hits);
    }
    for (o, c) in &ends {
        fill(&mut img, o, *c);
    }
    fill(&mut img, &all_hits, INTERSECTION);
    Ok(img)
}

/// `n` configurations evenly spaced by joint-space arc length along the polyline `path`
/// (its first and last waypoints included; fewer when the path has fewer distinct points).
pub fn samples_along(path: &[Vec<f64>], n: usize) -> Vec<Vec<f64>> {
    let dist = argus_planner::space::euclidean;
    if path.len() < 2 || n < 2 {
        return path.first().cloned().into_iter().collect();
    }
    let seg: Vec<f64> = path.windows(2).map(|w| dist(&w[0], &w[1])).collect();
    let total: f64 = seg.iter().sum();
    if total <= 0.0 {
        return vec![path[0].clone()];
    }
    (0..n)
        .map(|k| {
            let mut s = total * k as f64 / (n - 1) as f64;
            for (i, &l) in seg.iter().enumerate() {
                if s <= l || i + 1 == seg.len() {
                    let t = if l > 0.0 { (s / l).min(1.0) } else { 0.0 };
                    return path[i]
                        .iter()
                        .zip(&path[i + 1])
                        .map(|(a, b)| a + (b - a) * t)
                        .collect();
                }
                s -= l;
            }
            unreachable!("the loop returns on its last segment")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrong_camera_index_is_an_error() {
        use argus_checker::camera::{Camera, Intrinsics};
        use argus_checker::geometry::WorkspaceBox;
        use argus_checker::robot::LoadOptions;
        use argus_checker::{CheckerConfig, RobotModel};
        let urdf = r#"<robot name="r"><link name="b"><visual><geometry><box size="0.2 0.2 0.2"/></geometry></visual></link></robot>"#;
        let robot =
            RobotModel::from_urdf_str(urdf, std::path::Path::new("."), &LoadOptions::default())
                .unwrap();
        let k = Intrinsics {
            fx: 100.0,
            fy: 100.0,
            cx: 31.5,
            cy: 23.5,
            width: 64,
            height: 48,
        };
        let cam = |name: &str, p: [f64; 3]| {
            Camera::new(
                name,
                k,
                None,
                Camera::pose_look_at(p, [0.0; 3], [0.0, 0.0, 1.0]).unwrap(),
            )
            .unwrap()
        };
        let cams = vec![cam("c", [3.0, 0.0, 1.0]), cam("d", [0.0, 3.0, 1.0])];
        let ws = WorkspaceBox::new([-0.5; 3].into(), [0.5; 3].into(), 0.0).unwrap();
        let (checker, _) = Checker::new(robot, cams, ws, CheckerConfig::default()).unwrap();
        let fg = (0..2).map(|_| Mask::new(64, 48)).collect();
        let scene = checker.scene_from_foreground(fg, &[]).unwrap();
        let raw = RgbImage::new(64, 48);
        assert!(check_overlay(&checker, &scene, 1, &raw, &[]).is_ok());
        let e = check_overlay(&checker, &scene, 2, &raw, &[]).unwrap_err();
        assert!(
            matches!(
                e,
                VizError::CameraIndex {
                    index: 2,
                    cameras: 2
                }
            ),
            "{e}"
        );
        let e = check_overlay(&checker, &scene, 0, &RgbImage::new(10, 10), &[]).unwrap_err();
        assert!(e.to_string().contains("10x10"), "{e}");
    }

    #[test]
    fn samples_are_even_in_arc_length() {
        let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 3.0]];
        let s = samples_along(&path, 5);
        assert_eq!(s.len(), 5);
        assert_eq!(s[0], vec![0.0, 0.0]);
        assert_eq!(s[1], vec![1.0, 0.0]);
        assert_eq!(s[2], vec![1.0, 1.0]);
        assert_eq!(s[4], vec![1.0, 3.0]);
        assert_eq!(samples_along(&path[..1], 5).len(), 1);
        assert_eq!(path_color(0, 3), FREE);
        assert_eq!(path_color(2, 3), [255, 220, 40]);
    }
}
