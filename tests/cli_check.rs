//! `argus check` end to end: rendered and file frames, JSON and table output, exit codes, and
//! one clear line for every kind of bad input.

mod common;

use common::*;

#[test]
fn figure_5_expectations_hold_on_rendered_frames() {
    let paper = figure5_paper();
    let (dir, path) = write_scenario(&paper);
    let o = argus(&["check", path.to_str().unwrap(), "--json"], dir.path());
    assert_eq!(
        o.status.code(),
        Some(0),
        "stdout {}\nstderr {}",
        stdout(&o),
        stderr(&o)
    );
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    let cases: Vec<&str> = lines.iter().map(|l| l["case"].as_str().unwrap()).collect();
    assert_eq!(cases, ["a", "b", "c", "d"]);
    for l in &lines {
        assert_eq!(l["reason"], "images");
        assert_eq!(l["cameras"].as_array().unwrap().len(), 2);
        assert_eq!(l["cameras"][0]["name"], "cam0");
        assert!(l["cameras"][1]["obstacle"].is_boolean() && l["cameras"][1]["pseudo"].is_boolean());
        assert_eq!(l["ok"], true);
    }
    // The θ-hull (the default): the same verdicts, no cases, and for a collision the link,
    // a witness point and where it lies in each camera.
    let (dir, path) = write_scenario(FIGURE5);
    let o = argus(&["check", path.to_str().unwrap(), "--json"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stdout(&o));
    let hull: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    for (h, p) in hull.iter().zip(&lines) {
        assert_eq!(h["case"], "hull");
        assert_eq!(h["collision"], p["collision"], "{h}");
        if h["collision"] == true {
            assert_eq!(h["hull"]["link"], "body");
            assert_eq!(h["hull"]["witness"].as_array().unwrap().len(), 3);
            let sets: Vec<&str> = h["hull"]["cameras"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c["set"].as_str().unwrap())
                .collect();
            assert_eq!(sets.len(), 2);
            assert!(
                sets.iter().all(|s| ["O", "R", "U", "free"].contains(s)),
                "{sets:?}"
            );
        } else {
            assert!(h.get("hull").is_none(), "{h}");
        }
    }
}

#[test]
fn configs_from_options_and_file_in_input_order() {
    let (dir, path) = write_scenario(&figure5_paper());
    let csv = dir.path().join("q.csv");
    std::fs::write(&csv, "# x, y, yaw\n-0.7,0.7,0\n0.7,-0.8,0 # free\n").unwrap();
    let o = argus(
        &[
            "check",
            path.to_str().unwrap(),
            "--config",
            "0.6,0,0",
            "--configs",
            csv.to_str().unwrap(),
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let got: Vec<(bool, &str)> = lines
        .iter()
        .map(|l| {
            (
                l["collision"].as_bool().unwrap(),
                l["case"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(got, [(true, "c"), (true, "d"), (false, "a")]);
    assert_eq!(lines[0]["q"], serde_json::json!([0.6, 0.0, 0.0]));
    // The readable table has a header and one row per configuration.
    let o = argus(
        &["check", path.to_str().unwrap(), "--config", "0.6,0,0"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(
        out.lines().next().unwrap().contains("verdict") && out.contains("collision"),
        "{out}"
    );
}

#[test]
fn frames_from_png_files_give_the_same_verdicts() {
    let (dir, path) = write_scenario(FIGURE5);
    let frames = dir.path().join("frames");
    let o = argus(
        &[
            "render",
            path.to_str().unwrap(),
            "--out",
            frames.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let with_files = FIGURE5
        .replace("look_at = [0.0, 0.0, 0.4]\n[[camera]]", "look_at = [0.0, 0.0, 0.4]\nreference = \"frames/cam0_reference.png\"\ncurrent = \"frames/cam0_current.png\"\n[[camera]]")
        .replacen(
            "look_at = [0.0, 0.0, 0.4]\n[[obstacle]]",
            "look_at = [0.0, 0.0, 0.4]\nreference = [\"frames/cam1_reference.png\"]\ncurrent = \"frames/cam1_current.png\"\n[[obstacle]]",
            1,
        );
    assert_eq!(
        with_files.matches("current = \"frames").count(),
        2,
        "{with_files}"
    );
    let p2 = dir.path().join("files.toml");
    std::fs::write(&p2, &with_files).unwrap();
    let o = argus(&["check", p2.to_str().unwrap(), "--json"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn a_failed_expectation_exits_2() {
    let wrong = FIGURE5.replacen(
        "collision = false\ncase = \"a\"",
        "collision = true\ncase = \"d\"",
        1,
    );
    let (dir, path) = write_scenario(&wrong);
    let o = argus(&["check", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", stdout(&o));
    assert!(stdout(&o).contains("EXPECTED"), "{}", stdout(&o));
}

/// Runs `check` on a broken variant and returns the one error line.
fn error_of(scenario: &str, extra: &[&str], setup: impl FnOnce(&std::path::Path)) -> String {
    let (dir, path) = write_scenario(scenario);
    setup(dir.path());
    let mut args = vec!["check", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = argus(&args, dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "expected exit 1, stderr: {err}");
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "one error line: {err}");
    assert!(!err.contains("panicked"), "{err}");
    errors[0].to_string()
}

#[test]
fn bad_input_gets_one_clear_line() {
    let none = |_: &std::path::Path| {};
    // Missing scenario file.
    let e = error_of(FIGURE5, &[], |d| {
        std::fs::remove_file(d.join("scenario.toml")).unwrap()
    });
    assert!(e.contains("scenario.toml"), "{e}");
    // URDF that does not parse.
    let e = error_of(FIGURE5, &[], |d| {
        std::fs::write(d.join("planar.urdf"), "<robot><link").unwrap()
    });
    assert!(e.contains("planar.urdf") && e.contains("robot.urdf"), "{e}");
    // Missing mesh.
    let e = error_of(FIGURE5, &[], |d| {
        let urdf = PLANAR_URDF.replacen(
            "<box size=\"0.3 0.3 1.0\"/>",
            "<mesh filename=\"body.stl\"/>",
            1,
        );
        std::fs::write(d.join("planar.urdf"), urdf).unwrap();
    });
    assert!(e.contains("body.stl") && e.contains("'body'"), "{e}");
    // Unknown joint names.
    let e = error_of(
        &FIGURE5.replace(
            "current = [0.0, 0.0, 0.0]",
            "joints = [\"x\", \"y\", \"roll\"]\ncurrent = [0.0, 0.0, 0.0]",
        ),
        &[],
        none,
    );
    assert!(e.contains("'roll'"), "{e}");
    // Configurations of the wrong length, with NaN, outside limits.
    let e = error_of(FIGURE5, &["--config", "0.1,0.2"], none);
    assert!(e.contains("2 values") && e.contains("3 joints"), "{e}");
    let e = error_of(FIGURE5, &["--config", "0.1,NaN,0"], none);
    assert!(e.contains("'y'") && e.contains("not finite"), "{e}");
    let e = error_of(FIGURE5, &["--config", "3.0,0,0"], none);
    assert!(e.contains("'x'") && e.contains("limits"), "{e}");
    // theta >= C.
    let e = error_of(&FIGURE5.replace("theta = 1", "theta = 2"), &[], none);
    assert!(e.contains("theta"), "{e}");
    // Fewer than 2 cameras.
    let one = FIGURE5.replacen("theta = 1", "theta = 0", 1);
    let cut = one.find("[[camera]]\nname = \"cam1\"").unwrap();
    let rest = &one[cut..];
    let end = rest.find("[[obstacle]]").unwrap();
    let one = format!("{}{}", &one[..cut], &rest[end..]);
    let e = error_of(&one, &[], none);
    assert!(e.contains("camera") && e.contains("2"), "{e}");
    // A camera that sees none of the workspace box.
    let e = error_of(
        &FIGURE5.replacen("look_at = [0.0, 0.0, 0.4]", "look_at = [-8.0, 0.0, 2.0]", 1),
        &[],
        none,
    );
    assert!(
        e.contains("cam0") && e.contains("none of the workspace"),
        "{e}"
    );
    // An image whose size differs from its camera.
    let e = error_of(
        &FIGURE5.replacen(
            "look_at = [0.0, 0.0, 0.4]\n",
            "look_at = [0.0, 0.0, 0.4]\nreference = \"r.png\"\ncurrent = \"c.png\"\n",
            1,
        ),
        &[],
        |d| {
            image::RgbImage::new(320, 240)
                .save(d.join("r.png"))
                .unwrap();
            image::RgbImage::new(100, 50).save(d.join("c.png")).unwrap();
        },
    );
    assert!(
        e.contains("cam0") && e.contains("100x50") && e.contains("320x240"),
        "{e}"
    );
    // A missing frame file.
    let e = error_of(
        &FIGURE5.replacen(
            "look_at = [0.0, 0.0, 0.4]\n",
            "look_at = [0.0, 0.0, 0.4]\nreference = \"r.png\"\ncurrent = \"c.png\"\n",
            1,
        ),
        &[],
        none,
    );
    assert!(
        e.contains("r.png") && e.contains("camera[0].reference[0]"),
        "{e}"
    );
    // An unknown key.
    let e = error_of(
        &FIGURE5.replace("theta = 1", "theta = 1\nthetta = 2"),
        &[],
        none,
    );
    assert!(e.contains("thetta") && e.contains("scenario.toml"), "{e}");
}

#[test]
fn a_camera_seeing_part_of_the_box_is_a_warning() {
    let partial = FIGURE5.replacen("look_at = [0.0, 0.0, 0.4]", "look_at = [0.0, 1.2, 0.4]", 1);
    let (dir, path) = write_scenario(&partial);
    let o = argus(
        &["check", path.to_str().unwrap(), "--config", "0,0,0"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "warning: {}: camera 'cam0' sees only",
            path.display()
        )),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_link_whose_visual_geometry_sticks_out_of_its_collision_geometry_is_warned_about() {
    // The body's collision box is 4 cm shorter at the top than its visual box.
    let dir = tempfile::tempdir().unwrap();
    let urdf = PLANAR_URDF.replace(
        r#"<collision><origin xyz="0 0 0.5"/><geometry><box size="0.3 0.3 1.0"/></geometry></collision>"#,
        r#"<collision><origin xyz="0 0 0.48"/><geometry><box size="0.3 0.3 0.96"/></geometry></collision>"#,
    );
    assert_ne!(urdf, PLANAR_URDF);
    std::fs::write(dir.path().join("planar.urdf"), &urdf).unwrap();
    let scenario = FIGURE5.replace(
        "current = [0.0, 0.0, 0.0]",
        "current = [0.0, 0.0, 0.0]\ngeometry = \"collision\"",
    );
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    let want = "link 'body': its visual geometry reaches 4.0 cm outside the collision geometry argus checks with";
    for args in [
        vec!["check", path.to_str().unwrap(), "--config", "0,0,0"],
        vec![
            "plan",
            path.to_str().unwrap(),
            "--start",
            "-0.6,-0.6,0",
            "--goal",
            "-0.6,0.6,0",
        ],
    ] {
        let o = argus(&args, dir.path());
        let err = stderr(&o);
        assert_eq!(err.matches(want).count(), 1, "{args:?}: {err}");
    }
    // The collision geometry contains the visual one the other way round: no warning.
    std::fs::write(dir.path().join("planar.urdf"), PLANAR_URDF).unwrap();
    let o = argus(
        &["check", path.to_str().unwrap(), "--config", "0,0,0"],
        dir.path(),
    );
    assert!(!stderr(&o).contains("reaches"), "{}", stderr(&o));
}

/// A line of a `--configs` file with the wrong number of values is named by file and line
/// number (a long file's error said only "configuration has 5 values").
#[test]
fn a_configs_line_of_the_wrong_length_is_named_by_its_line() {
    let (dir, path) = write_scenario(&figure5_paper());
    let csv = dir.path().join("q.csv");
    let check_csv = || {
        argus(
            &[
                "check",
                path.to_str().unwrap(),
                "--configs",
                csv.to_str().unwrap(),
            ],
            dir.path(),
        )
    };
    let mut text = String::from("# x, y, yaw\n");
    for _ in 0..1000 {
        text.push_str("-0.7,0.7,0\n");
    }
    text.push_str("0.7,-0.8\n");
    std::fs::write(&csv, text).unwrap();
    let o = check_csv();
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("q.csv:1002: configuration has 2 values, the robot has 3 joints"),
        "{err}"
    );
    // A value outside its joint's limits is named by its line too, and on the command line
    // by its option.
    let mut text = String::from("-0.7,0.7,0\n").repeat(500);
    text.push_str("0.7,-0.8,99\n");
    std::fs::write(&csv, text).unwrap();
    let o = check_csv();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_mentions(&err, &["q.csv:501: joint ", "outside its limits"]);
    let o = argus(
        &["check", path.to_str().unwrap(), "--config", "0.7,-0.8,99"],
        dir.path(),
    );
    let err = stderr(&o);
    assert!(
        err.starts_with("error: --config: joint ") && err.contains("outside its limits"),
        "{err}"
    );
}

/// `--configs` with a header of joint names: columns in any order, extra joints ignored with
/// one warning, the same verdicts as the positional file; a missing joint is one error line.
#[test]
fn a_configs_file_with_a_header_of_joint_names() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = library("default_cell");
    let plain = dir.path().join("plain.csv");
    std::fs::write(
        &plain,
        "-0.9,-1.2,1.4,-1.8,-1.5708,0.0\n0.8,-1.0,1.4,-1.8,-1.5708,0.0\n",
    )
    .unwrap();
    let named = dir.path().join("named.csv");
    std::fs::write(
        &named,
        "# joint states as logged\nwrist_3_joint,gripper,elbow_joint,shoulder_pan_joint,wrist_2_joint,shoulder_lift_joint,wrist_1_joint\n\
         0.0,0.04,1.4,-0.9,-1.5708,-1.2,-1.8\n0.0,0.04,1.4,0.8,-1.5708,-1.0,-1.8\n",
    )
    .unwrap();
    let run = |f: &std::path::Path| {
        argus(
            &[
                "check",
                scenario.to_str().unwrap(),
                "--configs",
                f.to_str().unwrap(),
                "--json",
            ],
            dir.path(),
        )
    };
    let (a, b) = (run(&plain), run(&named));
    assert_eq!(a.status.code(), Some(0), "{}", stderr(&a));
    assert_eq!(b.status.code(), Some(0), "{}", stderr(&b));
    let verdicts = |o: &std::process::Output| -> Vec<(serde_json::Value, serde_json::Value)> {
        stdout(o)
            .lines()
            .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap())
            .map(|v| (v["q"].clone(), v["collision"].clone()))
            .collect()
    };
    assert_eq!(verdicts(&a), verdicts(&b));
    assert_eq!(verdicts(&a).len(), 2);
    let warn = stderr(&b);
    assert_eq!(warn.matches("gripper").count(), 1, "{warn}");
    std::fs::write(&named, "elbow_joint,shoulder_pan_joint\n1.4,0.0\n").unwrap();
    let o = run(&named);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert_mentions(&err, &["named.csv:2", "'shoulder_lift_joint'"]);
}

/// A camera far larger than any real one is one error line (it was an aborted allocation),
/// and so is a coverage voxel whose count overflows.
#[test]
fn oversized_cameras_and_voxel_counts_are_one_error_line() {
    let dir = tempfile::tempdir().unwrap();
    let library = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    let text = std::fs::read_to_string(library.join("default_cell/scenario.toml"))
        .unwrap()
        .replacen("width = 640", "width = 1000000000", 1)
        .replace(
            "\"../robots/ur5.urdf\"",
            &format!("\"{}\"", library.join("robots/ur5.urdf").display()),
        );
    let file = dir.path().join("huge.toml");
    std::fs::write(&file, text).unwrap();
    for args in [
        vec!["check", file.to_str().unwrap()],
        vec![
            "coverage",
            library.join("default_cell/scenario.toml").to_str().unwrap(),
            "--voxel",
            "4.76837158203125e-07",
        ],
    ] {
        let o = argus(
            &args.iter().map(|s| s.as_ref()).collect::<Vec<&str>>(),
            dir.path(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("at most 16384") || err.contains("choose a larger voxel"),
            "{err}"
        );
    }
}

/// Leaving the workspace box is a collision with its own case value under both methods (the
/// paper's method used to print the images' case "a", which means free).
#[test]
fn a_configuration_outside_the_box_has_its_own_case() {
    let dir = tempfile::tempdir().unwrap();
    let file = library("outside_workspace");
    let paper = dir.path().join("paper.toml");
    let text = std::fs::read_to_string(&file)
        .unwrap()
        .replace("[checker]", "[checker]\nmethod = \"paper\"");
    let robots = file.parent().unwrap().join("../robots");
    std::fs::write(
        &paper,
        text.replace("\"../robots/", &format!("\"{}/", robots.display())),
    )
    .unwrap();
    for f in [&file, &paper] {
        let o = argus(
            &[
                "check",
                f.to_str().unwrap(),
                "--config",
                "1.3,0,0",
                "--json",
            ],
            dir.path(),
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
        assert_eq!(
            (&v["collision"], &v["case"], &v["reason"]),
            (
                &serde_json::json!(true),
                &serde_json::json!("outside"),
                &serde_json::json!("outside_workspace")
            ),
            "{}",
            f.display()
        );
    }
    // The table keeps its columns: the reason starts where its header does, also after the
    // longest case name ("outside" overflowed a 4-wide column).
    let o = argus(
        &[
            "check",
            file.to_str().unwrap(),
            "--config",
            "1.3,0,0",
            "--config",
            "0,0,0",
        ],
        dir.path(),
    );
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    let col = |l: &str, word: &str| l.find(word).unwrap_or_else(|| panic!("{word} in {l}"));
    let reason = col(lines[0], "reason");
    assert_eq!(col(lines[1], "outside_workspace"), reason, "{out}");
    assert_eq!(col(lines[2], "images"), reason, "{out}");
}
