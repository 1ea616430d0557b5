//! `argus plan --viz DIR` on the default cell: a picture per camera with the path's start and
//! goal silhouettes outlined where the checker's robot images are, the montage, and the
//! trajectory plot; an unwritable folder is one clear error with nothing left behind.

mod common;

use argus_checker::mask::Mask;
use argus_viz::draw::{self, outline};
use argus_viz::overlay::{PATH_SAMPLES, path_color, samples_along};
use common::*;

#[test]
fn the_path_is_drawn_into_every_camera_and_the_trajectory_plotted() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan-viz");
    let result = plan_seed3(dir.path(), &["--viz", out.to_str().unwrap()]);
    let path: Vec<Vec<f64>> = serde_json::from_value(result["path"].clone()).unwrap();
    assert_eq!(
        entries(&out),
        [
            "cam0.png",
            "cam1.png",
            "cam2.png",
            "cam3.png",
            "montage.png",
            "trajectory.svg"
        ]
    );

    let cell = argus_scenarios::embedded::DefaultCell::write().unwrap();
    let loaded = argus_scenarios::load(cell.path()).unwrap();
    let checker = &loaded.checker;
    let scene = loaded.scene().unwrap();
    let samples = samples_along(&path, PATH_SAMPLES);
    assert_eq!(samples.first(), path.first());
    assert_eq!(samples.last(), path.last());
    let mut checked = 0;
    for (k, cam) in checker.cameras().iter().enumerate() {
        let img = png(&out.join(format!("{}.png", cam.name())));
        assert_eq!(img.dimensions(), (cam.width(), cam.height()));
        let t: Vec<Mask> = samples
            .iter()
            .map(|q| checker.robot_image(k, q).unwrap())
            .collect();
        let mut hits = Mask::new(cam.width(), cam.height());
        for m in &t {
            hits.or_assign(&overlay_hits(checker, &scene, k, m));
        }
        // The goal's outline (drawn last of the outlines) in the goal colour, the start's
        // outline where the goal's is not in the start colour; intersections on top.
        let n = t.len();
        let mut goal = outline(&t[n - 1]);
        goal.and_not_assign(&hits);
        let mut start = outline(&t[0]);
        start.and_not_assign(&hits);
        start.and_not_assign(&outline(&t[n - 1]));
        for (m, color) in [(&goal, path_color(n - 1, n)), (&start, path_color(0, n))] {
            for (x, y) in m.iter_ones() {
                assert_eq!(img.get_pixel(x, y).0, color, "{} ({x}, {y})", cam.name());
                checked += 1;
            }
        }
        for (x, y) in hits.iter_ones() {
            assert_eq!(img.get_pixel(x, y).0, draw::INTERSECTION);
        }
        // A sample in between is faded: blended, not solid, away from the others.
        let mid = &t[n / 2];
        let mut only = mid.erode_square(1);
        for (j, other) in t.iter().enumerate() {
            if j != n / 2 {
                only.and_not_assign(other);
            }
        }
        only.and_not_assign(scene.cameras()[k].occupied());
        only.and_not_assign(&scene.cameras()[k].robot().dilate_square(1));
        if let Some((x, y)) = only.iter_ones().next() {
            let p = img.get_pixel(x, y).0;
            assert_ne!(p, path_color(n / 2, n));
            let raw = loaded.current_frames[k].get_pixel(x, y).0;
            let dimmed = raw.map(|c| (c as f32 * draw::DIM).round() as u8);
            assert_ne!(p, dimmed, "the silhouette shows");
        }
        // The θ-hull's image shows, teal-tinted, where nothing else is drawn.
        let mut hull = checker
            .hull_image(&scene, k)
            .expect("the default cell uses the θ-hull");
        for m in &t {
            hull.and_not_assign(&m.dilate_square(1));
        }
        hull.and_not_assign(scene.cameras()[k].obstacle());
        hull.and_not_assign(&scene.cameras()[k].robot().dilate_square(1));
        let mut tinted = 0;
        for (x, y) in hull.iter_ones().step_by(7) {
            let raw = loaded.current_frames[k].get_pixel(x, y).0;
            let dimmed = raw.map(|c| (c as f32 * draw::DIM).round() as u8);
            assert_ne!(img.get_pixel(x, y).0, dimmed, "{} ({x}, {y})", cam.name());
            tinted += 1;
        }
        assert!(tinted > 0, "{}: no hull pixel to check", cam.name());
    }
    assert!(checked > 1000, "{checked}");
    let m = png(&out.join("montage.png"));
    // 2x2 tiles of 640x480 under six header lines (title, two legend lines, status, start,
    // goal).
    let line = argus_viz::montage::LINE;
    assert_eq!(m.height(), 2 * 8 + 6 * line + 2 * (line + 480 + 8));
    assert_eq!(m.width(), 8 + 2 * (640 + 8));
    let svg = std::fs::read_to_string(out.join("trajectory.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    for name in checker.robot().joint_names() {
        assert_eq!(
            svg.matches(&format!("\n{name}\n</text>")).count(),
            2,
            "{name} in both legends"
        );
    }
}

#[test]
fn an_unwritable_plan_viz_folder_is_one_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "").unwrap();
    let target = file.join("viz");
    let o = argus(&["plan", "--viz", target.to_str().unwrap()], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].contains(target.to_str().unwrap()), "{err}");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "only the file that was there");
}
