//! `argus reference` (a robot-free reference from frames with the robot in them) and the
//! calibration self-check (foreground hugging the robot image when the joint state is off).

mod common;

use argus_scenarios::load::{BACKGROUND, robot_object};
use argus_scenarios::render::render_view;
use common::*;

/// Figure 5's cell without its obstacles and expectations.
fn empty_cell() -> String {
    let cut = FIGURE5.find("[[obstacle]]").expect("FIGURE5 has obstacles");
    FIGURE5[..cut].replace("name = \"figure5\"", "name = \"empty\"")
}

/// `argus reference <path> --camera C --frames F --out O` for `[C, F, O]`, then `extra`, run
/// in `dir`.
fn reference(
    dir: &std::path::Path,
    path: &std::path::Path,
    [camera, frames, out]: [&str; 3],
    extra: &[&str],
) -> std::process::Output {
    let mut args = vec![
        "reference",
        path.to_str().unwrap(),
        "--camera",
        camera,
        "--frames",
        frames,
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    argus(&args, dir)
}

#[test]
fn reference_from_frames_with_the_robot_in_them() {
    let (dir, path) = write_scenario(&empty_cell());
    let loaded = argus_scenarios::load(&path).unwrap();
    let cam = &loaded.checker.cameras()[0];
    let states = [[-0.8, 0.0, 0.0], [0.0, 0.9, 0.3], [0.9, -0.6, 1.0]];
    let mut csv = String::from("# frame, x, y, yaw\n");
    for (k, q) in states.iter().enumerate() {
        let img = render_view(cam, &[robot_object(&loaded.world, q)], BACKGROUND);
        let name = format!("f{k}.png");
        img.save(dir.path().join(&name)).unwrap();
        csv.push_str(&format!("{name},{},{},{}\n", q[0], q[1], q[2]));
    }
    std::fs::write(dir.path().join("frames.csv"), csv).unwrap();
    let out = dir.path().join("ref.png");
    let mask = dir.path().join("never.png");
    let o = reference(
        dir.path(),
        &path,
        ["cam0", "frames.csv", "ref.png"],
        &["--never-free", "never.png"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let built = image::open(&out).unwrap().to_rgb8();
    let never = image::open(&mask).unwrap().to_luma8();
    let mut robot_free = 0;
    for (x, y, p) in built.enumerate_pixels() {
        if never.get_pixel(x, y).0[0] == 0 {
            assert_eq!(
                p.0, BACKGROUND,
                "pixel ({x},{y}) seen free somewhere must be background"
            );
            robot_free += 1;
        }
    }
    assert_eq!(
        robot_free,
        320 * 240,
        "three spread-out states leave no pixel unseen"
    );
    // Two frames at the same place leave the robot's pixels unseen, and say so.
    let csv = "f0.png,-0.8,0,0\nf0.png,-0.8,0,0\n";
    std::fs::write(dir.path().join("same.csv"), csv).unwrap();
    let o = reference(dir.path(), &path, ["cam0", "same.csv", "ref2.png"], &[]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        stderr(&o).contains("hidden by the robot in every frame"),
        "{}",
        stderr(&o)
    );
    // An unknown camera is named.
    let o = reference(dir.path(), &path, ["camX", "same.csv", "r.png"], &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("camX") && stderr(&o).contains("cam0"));
}

#[test]
fn calibration_self_check_warns_about_a_joint_state_offset() {
    let (_dir, path) = write_scenario(&empty_cell());
    let loaded = argus_scenarios::load(&path).unwrap();
    let ch = &loaded.checker;
    let render = |q: &[f64]| -> Vec<image::RgbImage> {
        ch.cameras()
            .iter()
            .map(|c| render_view(c, &[robot_object(ch.robot(), q)], BACKGROUND))
            .collect()
    };
    // Frames taken where the joint state says: no warning.
    let good = ch
        .scene(&render(&[0.0, 0.0, 0.0]), &[0.0, 0.0, 0.0])
        .unwrap();
    assert!(
        ch.calibration_check(&good).is_empty(),
        "{:?}",
        ch.calibration_check(&good)
    );
    // 2.5 cm (about 1.6 px here) stays inside the 2-px robot margin: nothing to report.
    let small = ch
        .scene(&render(&[0.0, 0.025, 0.0]), &[0.0, 0.0, 0.0])
        .unwrap();
    assert!(ch.calibration_check(&small).is_empty());
    // The robot really stands 6 cm further along y than its joint state says.
    let off = ch
        .scene(&render(&[0.0, 0.06, 0.0]), &[0.0, 0.0, 0.0])
        .unwrap();
    let w = ch.calibration_check(&off);
    assert!(!w.is_empty(), "an offset robot must be reported");
    assert!(w[0].to_string().contains("foreground pixels"), "{}", w[0]);
}
