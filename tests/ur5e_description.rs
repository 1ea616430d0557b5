//! Universal Robots' own UR5e description (scenarios/library/robots/ur5e): it loads from its
//! COLLADA visual meshes and from its STL collision meshes, each without opening the other
//! kind; the two silhouettes agree in every default-cell camera over several poses; `argus
//! plan` plans its cell.

// The vendor's SRDF and the scenarios write π/2 rounded (-1.5707, -1.5708): the tests compare
// those exact numbers.
#![allow(clippy::approx_constant)]

use std::path::{Path, PathBuf};
use std::process::Command;

use argus_checker::robot::LoadOptions;
use argus_checker::{GeometrySource, RobotModel};
use argus_scenarios::load::{BACKGROUND, robot_object};
use argus_scenarios::render::render_view;

fn library() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library")
}

fn ur5e(source: GeometrySource, base: nalgebra::Isometry3<f64>) -> RobotModel {
    let dir = library().join("robots/ur5e");
    let mut opts = LoadOptions {
        geometry: Some(source),
        base,
        ..Default::default()
    };
    opts.package_dirs
        .insert("ur_description".into(), dir.clone());
    RobotModel::from_urdf_file(&dir.join("ur5e.urdf"), &opts).unwrap()
}

/// Per pixel of `a`'s silhouette: whether some pixel of `b`'s lies within `r` pixels.
fn covered_fraction(a: &[bool], b: &[bool], w: usize, h: usize, r: i64) -> f64 {
    let (mut inside, mut total) = (0usize, 0usize);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !a[y as usize * w + x as usize] {
                continue;
            }
            total += 1;
            let near = (-r..=r).any(|dy| {
                (-r..=r).any(|dx| {
                    let (u, v) = (x + dx, y + dy);
                    u >= 0
                        && v >= 0
                        && (u as usize) < w
                        && (v as usize) < h
                        && b[v as usize * w + u as usize]
                })
            });
            inside += usize::from(near);
        }
    }
    inside as f64 / total.max(1) as f64
}

/// The tolerance, at 640×480 (fx 400) and about 2.5 m, where a pixel is about 6 mm: the
/// collision meshes contain the visual ones (every visual silhouette pixel lies within 1 px
/// of the collision silhouette), and reach at most 6 px (about 4 cm) beyond them (every
/// collision pixel within 6 px of the visual silhouette). Measured: 100 % and 100 %; at
/// 3 px the collision silhouette's share within reach of the visual one falls to 95 %.
#[test]
fn visual_and_collision_silhouettes_agree_in_every_camera_and_pose() {
    let cell = argus_scenarios::load(&library().join("ur5e_collision/scenario.toml")).unwrap();
    let base = *cell.world.base();
    let visual = ur5e(GeometrySource::Visual, base);
    let collision = ur5e(GeometrySource::Collision, base);
    assert!(visual.shapes(GeometrySource::Collision).is_empty());
    assert!(collision.shapes(GeometrySource::Visual).is_empty());
    assert_eq!(visual.shapes(GeometrySource::Visual).len(), 7);
    assert_eq!(collision.shapes(GeometrySource::Collision).len(), 7);
    let poses = [
        vec![0.0, -1.2, 1.4, -1.8, -1.5708, 0.0],
        vec![-0.9, -1.2, 1.4, -1.8, -1.5708, 0.0],
        vec![1.2, -1.6, 1.0, -1.8, -1.5708, 0.0],
        vec![0.4, -2.2, 2.0, 0.6, 1.0, 2.0],
    ];
    let (mut inner, mut outer): (f64, f64) = (1.0, 1.0);
    for q in &poses {
        let objects = [robot_object(&visual, q), robot_object(&collision, q)];
        for cam in cell.checker.cameras() {
            let (w, h) = (cam.width() as usize, cam.height() as usize);
            let mask = |o: &argus_scenarios::render::RenderObject| -> Vec<bool> {
                render_view(cam, std::slice::from_ref(o), BACKGROUND)
                    .pixels()
                    .map(|p| p.0 != BACKGROUND)
                    .collect()
            };
            let (v, c) = (mask(&objects[0]), mask(&objects[1]));
            assert!(
                v.iter().filter(|&&b| b).count() > 1000,
                "{} sees the arm",
                cam.name()
            );
            let (vc, cv) = (
                covered_fraction(&v, &c, w, h, 1),
                covered_fraction(&c, &v, w, h, 6),
            );
            inner = inner.min(vc);
            outer = outer.min(cv);
            assert!(
                vc >= 0.999 && cv >= 0.999,
                "{} at {q:?}: {vc} {cv}",
                cam.name()
            );
        }
    }
    eprintln!(
        "visual within 1 px of collision: {inner:.4}; collision within 6 px of visual: {outer:.4}"
    );
}

#[test]
fn argus_plan_plans_the_ur5e_cell_by_either_geometry() {
    for kind in ["ur5e_visual", "ur5e_collision"] {
        let out = Command::new(env!("CARGO_BIN_EXE_argus"))
            .args(["plan", "--json", "-q"])
            .arg(library().join(kind).join("scenario.toml"))
            .output()
            .unwrap();
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json["status"], "found", "{kind}: {json}");
    }
}

/// The UR5e cell written to a temporary folder with absolute robot paths, `edit` applied to
/// its text.
fn variant(edit: impl Fn(String) -> String) -> (tempfile::TempDir, PathBuf) {
    let text = std::fs::read_to_string(library().join("ur5e_visual/scenario.toml")).unwrap();
    let robots = library().join("robots");
    let text = text.replace("\"../robots/", &format!("\"{}/", robots.display()));
    // Plans here are timed generously: these tests check loading, not planning speed, and
    // a 1 s limit fails on a loaded machine.
    let text = text.replace("time_limit = 1.0", "time_limit = 30.0");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, edit(text)).unwrap();
    (dir, file)
}

fn link_pair(robot: &RobotModel, a: &str, b: &str) -> (usize, usize) {
    let (i, j) = (robot.link_index(a).unwrap(), robot.link_index(b).unwrap());
    (i.min(j), i.max(j))
}

#[test]
fn the_srdf_disables_its_pairs_and_names_its_states() {
    let with = argus_scenarios::load(&library().join("ur5e_visual/scenario.toml")).unwrap();
    let robot = with.checker.robot();
    // The SRDF says wrist_1 and wrist_3 never collide ("Never"): not checked with it, checked
    // without it.
    let pair = link_pair(robot, "wrist_1_link", "wrist_3_link");
    let known = with.known_geometry().unwrap();
    assert!(
        !known
            .self_collision()
            .unwrap()
            .checked_pairs()
            .contains(&pair)
    );
    let (_d, file) = variant(|t| {
        t.replace("srdf = ", "# srdf = ")
            .replace("q = \"up\"", "q = [0.0, -1.5707, 0.0, -1.5707, 0.0, 0.0]")
    });
    let without = argus_scenarios::load(&file).unwrap();
    let known = without.known_geometry().unwrap();
    assert!(
        known
            .self_collision()
            .unwrap()
            .checked_pairs()
            .contains(&pair)
    );
    // The "up" state as a [[check]] configuration, in joint order.
    let up = &with.scenario.check.last().unwrap().q;
    assert_eq!(up.to_vec(), vec![0.0, -1.5707, 0.0, -1.5707, 0.0, 0.0]);
    assert_eq!(
        with.scenario.check.last().unwrap().q.to_vec(),
        without.scenario.check.last().unwrap().q.to_vec()
    );
}

fn argus(args: &[&str], file: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_argus"))
        .args(args)
        .arg(file)
        .output()
        .unwrap()
}

fn one_error_line(o: &std::process::Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: "), "{err}");
    err
}

#[test]
fn configurations_by_name_reordered_extra_missing_and_unknown_states() {
    let by_name = "current = { wrist_3_joint = 0.0, elbow_joint = 1.4, shoulder_pan_joint = 0.0, wrist_2_joint = -1.5708, shoulder_lift_joint = -1.2, wrist_1_joint = -1.8 EXTRA}";
    let named = |extra: &str| {
        let line = by_name.replace("EXTRA", extra);
        move |t: String| t.replace("current = [0.0, -1.2, 1.4, -1.8, -1.5708, 0.0]", &line)
    };
    // Reordered names: the same configuration as the list.
    let (_d, file) = variant(named(""));
    let l = argus_scenarios::load(&file).unwrap();
    assert_eq!(
        l.scenario.robot.current.to_vec(),
        vec![0.0, -1.2, 1.4, -1.8, -1.5708, 0.0]
    );
    assert!(l.ignored_joints.is_empty());
    // An extra name (a gripper's): ignored with one warning.
    let (_d, file) = variant(named(", gripper_joint = 0.04"));
    let l = argus_scenarios::load(&file).unwrap();
    assert_eq!(
        l.ignored_joints,
        vec![(
            "robot.current".to_string(),
            vec!["gripper_joint".to_string()]
        )]
    );
    let o = argus(&["plan", "--json", "-q"], &file);
    assert_eq!(o.status.code(), Some(0));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("robot.current") && err.contains("gripper_joint"),
        "{err}"
    );
    // A missing joint: one line naming the file, the field and the joint.
    let (_d, file) = variant(|t| named("")(t).replace("wrist_3_joint = 0.0, ", ""));
    let err = one_error_line(&argus(&["plan"], &file));
    assert!(
        err.contains("robot.current") && err.contains("'wrist_3_joint'"),
        "{err}"
    );
    assert!(err.contains("scenario.toml"), "{err}");
    // An unknown state, and a state without an SRDF.
    let (_d, file) = variant(|t| t.replace("q = \"up\"", "q = \"folded\""));
    let err = one_error_line(&argus(&["plan"], &file));
    assert!(
        err.contains("check[6].q") && err.contains("'folded'") && err.contains("home, up"),
        "{err}"
    );
    let (_d, file) = variant(|t| t.replace("srdf = ", "# srdf = "));
    let err = one_error_line(&argus(&["plan"], &file));
    assert!(
        err.contains("check[6].q") && err.contains("[robot] srdf"),
        "{err}"
    );
    // On the command line: a state, names, and a missing joint.
    let file = library().join("ur5e_visual/scenario.toml");
    let o = argus(
        &["plan", "--json", "-q", "--start", "up", "--goal", "home"],
        &file,
    );
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["status"], "found", "{json}");
    assert_eq!(json["path"][0][3], -1.5707);
    let err = one_error_line(&argus(&["plan", "--start", "shoulder_pan_joint=0"], &file));
    assert!(
        err.contains("--start") && err.contains("'shoulder_lift_joint'"),
        "{err}"
    );
    let err = one_error_line(&argus(&["plan", "--start", "shoulder_pan_joint=x"], &file));
    assert!(err.contains("--start") && err.contains("'x'"), "{err}");
}
