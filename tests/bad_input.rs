//! What bad input gets from `argus render`, `argus scenarios` and `argus check`: one `error:`
//! line naming the file (and field, or output folder), exit 1, never a panic, and nothing
//! half-written.

mod common;

use std::path::Path;

use common::*;

/// The one error line of a failed run (exit 1, no panic).
fn one_error_line(o: &std::process::Output) -> String {
    assert_eq!(o.status.code(), Some(1), "{}\n{}", stdout(o), stderr(o));
    let err = stderr(o);
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

/// `argus render` of the scenario `path` into the folder `out`, run in `dir`.
fn render(path: &Path, out: &Path, dir: &Path) -> std::process::Output {
    argus(
        &[
            "render",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        dir,
    )
}

/// Entries of `dir` whose names start with `.` (temporary leftovers).
fn hidden_entries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn render_into_a_folder_under_a_regular_file_says_so() {
    let (dir, path) = write_scenario(FIGURE5);
    let file = dir.path().join("not_a_folder");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("frames");
    let o = render(&path, &out, dir.path());
    let line = one_error_line(&o);
    assert!(
        line.contains(&format!("output folder {}", out.display())),
        "{line}"
    );
    assert_mentions(
        &line,
        &[
            "cannot be created",
            &format!("{} is a file", file.display()),
        ],
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    assert!(hidden_entries(dir.path()).is_empty());
}

#[test]
fn render_onto_a_regular_file_says_so() {
    let (dir, path) = write_scenario(FIGURE5);
    let file = dir.path().join("frames");
    std::fs::write(&file, "x").unwrap();
    let o = render(&path, &file, dir.path());
    let line = one_error_line(&o);
    assert_mentions(
        &line,
        &[&format!("output folder {}", file.display()), "not a folder"],
    );
    assert!(hidden_entries(dir.path()).is_empty());
}

#[test]
fn render_leaves_only_the_finished_frames() {
    let (dir, path) = write_scenario(FIGURE5);
    let out = dir.path().join("a/b/frames");
    let o = render(&path, &out, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        entries(&out),
        [
            "cam0_current.png",
            "cam0_reference.png",
            "cam1_current.png",
            "cam1_reference.png"
        ]
    );
    assert!(hidden_entries(&dir.path().join("a/b")).is_empty());
    // Rendering again into the existing folder replaces the frames.
    let o = render(&path, &out, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 4);
    assert!(hidden_entries(&dir.path().join("a/b")).is_empty());
}

/// `argus scenarios` over a library holding one scenario made from FIGURE5 by `edit`.
fn suite_error(edit: impl Fn(&str) -> String) -> String {
    let (dir, _) = write_scenario(FIGURE5);
    let lib = dir.path().join("lib");
    std::fs::create_dir_all(lib.join("bad")).unwrap();
    let text = edit(FIGURE5).replace("urdf = \"planar.urdf\"", "urdf = \"../../planar.urdf\"");
    std::fs::write(lib.join("bad/scenario.toml"), text).unwrap();
    let o = argus(&["scenarios", lib.to_str().unwrap()], dir.path());
    one_error_line(&o)
}

#[test]
fn an_obstacle_inside_the_robot_is_a_scenario_error() {
    // The robot's body spans |x|, |y| <= 0.15 at the current configuration.
    let line = suite_error(|s| {
        s.replace(
            "position = [0.6, 0.0, 0.076]",
            "position = [0.1, 0.0, 0.076]",
        )
    });
    assert_mentions(
        &line,
        &[
            "bad/scenario.toml",
            "obstacle[0]",
            "hidden_from_cam0",
            "intersects the robot at its current configuration",
        ],
    );
}

#[test]
fn a_negative_size_is_named() {
    let line =
        suite_error(|s| s.replacen("size = [0.15, 0.15, 0.15]", "size = [0.15, -0.15, 0.15]", 1));
    assert_mentions(&line, &["bad/scenario.toml", "obstacle[0].size"]);
    assert!(line.contains("-0.15"), "{line}");
}

#[test]
fn unknown_keys_of_the_new_sections_are_named_with_the_file() {
    let line = suite_error(|s| {
        format!("{s}[plan]\nstart = [0, 0, 0]\ngoal = [0.5, 0.5, 0]\nexpected = \"no_path\"\n")
    });
    assert_mentions(&line, &["bad/scenario.toml", "expected"]);
    let line = suite_error(|s| format!("{s}[[masked]]\nobstacle = \"visible\"\ncamera = []\n"));
    assert_mentions(&line, &["bad/scenario.toml", "camera"]);
    let line = suite_error(|s| format!("{s}[[masked]]\nobstacle = \"ghost\"\ncameras = []\n"));
    assert_mentions(&line, &["masked[0].obstacle", "ghost"]);
    let line = suite_error(|s| {
        format!("{s}[plan]\nstart = [0, 0, 0]\ngoal = [0.5, 0.5, 0]\nmax_iterations = 0\n")
    });
    assert!(line.contains("plan.max_iterations"), "{line}");
}

/// `argus check` of FIGURE5 with the planar URDF rewritten by `edit` and the scenario by
/// `scenario`: its one error line.
fn check_error(edit: impl Fn(&str) -> String, scenario: impl Fn(&str) -> String) -> String {
    let (dir, path) = write_scenario(&scenario(FIGURE5));
    std::fs::write(dir.path().join("planar.urdf"), edit(PLANAR_URDF)).unwrap();
    one_error_line(&check_figure5_case_d(&path, dir.path()))
}

/// [`check_error`] of the planar URDF without `removed`.
fn error_without(removed: &str) -> String {
    check_error(|u| u.replace(removed, ""), |s| s.to_string())
}

/// [`check_error`] of FIGURE5 as `scenario` edits it, beside the library's planar URDF.
fn scenario_error(scenario: impl Fn(&str) -> String) -> String {
    check_error(|u| u.to_string(), scenario)
}

/// `argus check` of the scenario `path` at Figure 5's case d (`--config -0.7,0.7,0`).
fn check_figure5_case_d(path: &Path, dir: &Path) -> std::process::Output {
    argus(
        &["check", path.to_str().unwrap(), "--config", "-0.7,0.7,0"],
        dir,
    )
}

#[test]
fn a_link_without_geometry_of_the_selected_kind_is_named() {
    // Visual geometry only, checked with collision geometry: the body would be missing from
    // every silhouette and a configuration through a visible obstacle answered free.
    let visual_only = |u: &str| {
        u.replace(
            r#"<collision><origin xyz="0 0 0.5"/><geometry><box size="0.3 0.3 1.0"/></geometry></collision>"#,
            "",
        )
    };
    let collision = |s: &str| {
        s.replacen(
            "current = [0.0, 0.0, 0.0]",
            "current = [0.0, 0.0, 0.0]\ngeometry = \"collision\"",
            1,
        )
    };
    let line = check_error(visual_only, collision);
    assert_mentions(
        &line,
        &[
            "scenario.toml",
            "planar.urdf",
            "link 'body'",
            "no <collision> geometry",
        ],
    );
    // And the other way round.
    let line = error_without(
        r#"<visual><origin xyz="0 0 0.5"/><geometry><box size="0.3 0.3 1.0"/></geometry></visual>"#,
    );
    assert_mentions(&line, &["link 'body'", "no <visual> geometry"]);
}

#[test]
fn a_robot_without_any_geometry_is_an_error() {
    let bare = |u: &str| {
        let start = u.find("  <link name=\"body\">").unwrap();
        let end = u.find("</link>\n  <joint").unwrap() + "</link>\n".len();
        format!("{}  <link name=\"body\"/>\n{}", &u[..start], &u[end..])
    };
    let line = check_error(bare, |s| s.to_string());
    assert_mentions(
        &line,
        &["planar.urdf", "robot 'planar' has no <visual> geometry"],
    );
}

#[test]
fn a_joint_without_limit_is_named() {
    let line = error_without(r#"<limit lower="-3.2" upper="3.2" velocity="1" effort="1"/>"#);
    assert_mentions(
        &line,
        &["planar.urdf", "joint 'yaw' (revolute) has no <limit>"],
    );
}

#[test]
fn an_obstacle_inside_a_static_object_is_named() {
    let with_table = |s: &str| {
        format!(
            "{s}[[static]]\nname = \"table\"\nshape = \"box\"\nsize = [0.4, 0.4, 0.3]\nposition = [0.6, 0.0, 0.15]\n"
        )
    };
    let line = scenario_error(with_table);
    assert_mentions(
        &line,
        &[
            "scenario.toml",
            "obstacle 'hidden_from_cam0'",
            "into static object 'table'",
        ],
    );
}

/// A camera inside a static solid sees nothing: `check` and `coverage` refuse it (coverage
/// called the solid's voxels "guaranteed, 100 %"); a static box filling the workspace with the
/// cameras outside is no error, and coverage says nothing there can be watched.
#[test]
fn a_camera_inside_a_static_object_is_named() {
    let around_cam1 = |s: &str| {
        format!(
            "{s}[[static]]\nname = \"housing\"\nshape = \"sphere\"\nradius = 0.3\nposition = [0.0, -4.1, 2.0]\n"
        )
    };
    let line = scenario_error(around_cam1);
    assert_mentions(
        &line,
        &[
            "scenario.toml",
            "camera 'cam1' is inside static object 'housing'",
        ],
    );
    let (dir, path) = write_scenario(&around_cam1(FIGURE5));
    let o = argus(&["coverage", path.to_str().unwrap()], dir.path());
    let line = one_error_line(&o);
    assert!(
        line.contains("camera 'cam1' is inside static object 'housing'"),
        "{line}"
    );
    // A solid filling the whole workspace box (the cameras outside it) leaves nothing to watch.
    let filled = |s: &str| {
        format!(
            "{s}[[static]]\nname = \"block\"\nshape = \"box\"\nsize = [20.0, 20.0, 20.0]\nposition = [0.0, 0.0, -8.5]\n"
        )
    };
    let text = filled(FIGURE5);
    let (dir, path) = write_scenario(&text);
    let o = argus(&["coverage", path.to_str().unwrap()], dir.path());
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(0), "{}{out}", stderr(&o));
    assert!(
        out.contains("nothing in the workspace can be watched"),
        "{out}"
    );
    assert!(!out.contains("guarantee holds in"), "{out}");
}

/// A lens model that leaves (almost) no rectified pixel with a raw source: the camera vouches
/// for nothing, and argus says so instead of checking with it (it neither warned nor refused);
/// a milder one that loses the image's corners warns with the fraction it sees.
#[test]
fn a_camera_whose_rectified_image_is_empty_is_refused() {
    let with = |d: &'static str| {
        move |s: &str| {
            s.replacen(
                "cy = 119.5\n",
                &format!("cy = 119.5\ndistortion = {d}\n"),
                1,
            )
        }
    };
    let line = scenario_error(with("[1e12, 0.0, 0.0, 0.0, 0.0]"));
    assert_mentions(
        &line,
        &[
            "scenario.toml",
            "camera 'cam0' sees none of the workspace box",
        ],
    );
    let (dir, path) = write_scenario(&with("[0.8, 0.0, 0.0, 0.0, 0.0]")(FIGURE5));
    let o = check_figure5_case_d(&path, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("warning") && stderr(&o).contains("camera 'cam0' sees only"),
        "{}",
        stderr(&o)
    );
    // Without the lens the camera sees the whole box: no warning.
    let (dir, path) = write_scenario(FIGURE5);
    let o = check_figure5_case_d(&path, dir.path());
    assert!(!stderr(&o).contains("sees only"), "{}", stderr(&o));
}

/// Walls between the cameras and the cell hide the workspace box: argus warns for each camera
/// how little it sees past the static objects (check said nothing and went on).
#[test]
fn static_objects_hiding_a_cameras_view_are_warned_about() {
    let lid = |s: &str| {
        format!(
            "{s}[[static]]\nname = \"wall0\"\nshape = \"box\"\nsize = [0.05, 8.0, 6.0]\nposition = [-2.5, 0.0, 1.0]\n\
             [[static]]\nname = \"wall1\"\nshape = \"box\"\nsize = [8.0, 0.05, 6.0]\nposition = [0.0, -2.5, 1.0]\n"
        )
    };
    let (dir, path) = write_scenario(&lid(FIGURE5));
    let o = check_figure5_case_d(&path, dir.path());
    let err = stderr(&o);
    for cam in ["cam0", "cam1"] {
        assert!(
            err.contains(&format!(
                "camera '{cam}' sees only 0.0 % of the workspace box past the static objects"
            )),
            "{err}"
        );
    }
    // Without the lid: no such warning.
    let (dir, path) = write_scenario(FIGURE5);
    let o = check_figure5_case_d(&path, dir.path());
    assert!(
        !stderr(&o).contains("past the static objects"),
        "{}",
        stderr(&o)
    );
}

/// Cameras that are each within the caps but together would need more memory than argus may
/// use are refused before anything is allocated (eight 64 MP cameras aborted the process).
#[test]
fn cameras_needing_too_much_memory_are_one_error() {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    let text = std::fs::read_to_string(lib.join("eight_cameras/scenario.toml")).unwrap();
    let text = text
        .replace("width = 320", "width = 8000")
        .replace("height = 240", "height = 8000")
        .replace("[checker]", "[checker]\nmethod = \"paper\"")
        .replace(
            "\"../robots/",
            &format!("\"{}/", lib.join("robots").display()),
        );
    let (dir, path) = write_scenario(&text);
    let started = std::time::Instant::now();
    let o = argus(&["check", path.to_str().unwrap()], dir.path());
    let line = one_error_line(&o);
    assert_mentions(
        &line,
        &[
            "8 cameras of 512.0 MP in all need about",
            "GiB under the paper method, more than the",
            "or the theta-hull",
        ],
    );
    assert!(started.elapsed().as_secs() < 10, "refused only after work");
}

/// `argus check` on a copy of `ros_camera_models` whose `file` camera_info is edited.
fn camera_info_error(file: &str, edit: impl Fn(&str) -> String) -> String {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    let src = lib.join("ros_camera_models");
    let dir = tempfile::tempdir().unwrap();
    for name in ["cam0.yaml", "cam1.yaml", "cam2.yaml", "cam3.yaml"] {
        let text = std::fs::read_to_string(src.join(name)).unwrap();
        let text = if name == file { edit(&text) } else { text };
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let urdf = lib.join("robots/ur5.urdf");
    let scenario = std::fs::read_to_string(src.join("scenario.toml"))
        .unwrap()
        .replace(
            "\"../robots/ur5.urdf\"",
            &format!("{:?}", urdf.display().to_string()),
        );
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    one_error_line(&argus(&["check", path.to_str().unwrap()], dir.path()))
}

#[test]
fn camera_info_combinations_argus_cannot_use_are_one_error_naming_file_and_field() {
    let line = camera_info_error("cam1.yaml", |t| t.replace("equidistant", "kannala_brandt"));
    assert_mentions(
        &line,
        &[
            "scenario.toml",
            "camera[1].camera_info",
            "cam1.yaml",
            "'kannala_brandt' is not supported",
        ],
    );
    let line = camera_info_error("cam0.yaml", |t| t.replace("d: [0.42, -0.9,", "d: [0.42,"));
    assert_mentions(
        &line,
        &["camera[0].camera_info", "rational_polynomial needs 8"],
    );
    // The second camera of a stereo pair as a rectified stream.
    let line = camera_info_error("cam2.yaml", |t| {
        t.replace("[185.0, 0.0, 157.0, 0.0,", "[185.0, 0.0, 157.0, -22.2,")
    });
    assert_mentions(&line, &["camera[2].camera_info", "Tx = -22.2"]);
    let line = camera_info_error("cam3.yaml", |t| t.replace("x_offset: 80", "x_offset: 400"));
    assert_mentions(
        &line,
        &["camera[3].camera_info", "leaves the calibrated 800x600"],
    );
}

#[test]
fn out_files_are_checked_before_the_work_and_never_clobber_a_neighbour() {
    let dir = tempfile::tempdir().unwrap();
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    // A folder that does not exist: one error before any work (nothing on stdout: neither
    // the plan summary nor the run's event log was printed).
    let missing = dir.path().join("missing/p.json");
    for args in [
        vec!["plan", "--out", missing.to_str().unwrap()],
        vec![
            "run",
            lib.join("person_walks_in/scenario.toml").to_str().unwrap(),
            "--quiet",
            "--out",
            missing.to_str().unwrap(),
        ],
    ] {
        let o = argus(&args, dir.path());
        let line = one_error_line(&o);
        assert!(
            line.contains(&format!("cannot write {}", missing.display())),
            "{args:?}: {line}"
        );
        assert!(stdout(&o).is_empty(), "{args:?}: {}", stdout(&o));
    }
    // Files named like the old temporary names survive, and JSON and CSV written side by
    // side hold what they should.
    for old in ["p.partial", "r.partial"] {
        std::fs::write(dir.path().join(old), "keep").unwrap();
    }
    let o = argus(&["plan", "--quiet", "--out", "p.json"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = argus(&["plan", "--quiet", "--out", "p.csv"], dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("p.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "found");
    let csv = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    assert!(csv.starts_with("t,"), "{csv}");
    for old in ["p.partial", "r.partial"] {
        assert_eq!(
            std::fs::read_to_string(dir.path().join(old)).unwrap(),
            "keep"
        );
    }
    assert!(hidden_entries(dir.path()).is_empty());
    // The file has an ordinary file's mode (a temporary file's is private to its owner).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = |f: &str| {
            std::fs::metadata(dir.path().join(f))
                .unwrap()
                .permissions()
                .mode()
                & 0o777
        };
        // p.partial was written by std::fs::write: the umask's mode for a new file.
        assert_eq!(mode("p.json"), mode("p.partial"));
    }
    // An existing folder as --out: one error before the work.
    std::fs::create_dir(dir.path().join("adir")).unwrap();
    let o = argus(
        &[
            "run",
            lib.join("person_walks_in/scenario.toml").to_str().unwrap(),
            "--quiet",
            "--out",
            "adir",
        ],
        dir.path(),
    );
    let line = one_error_line(&o);
    assert!(line.contains("cannot write adir: it is a folder"), "{line}");
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
}

#[cfg(unix)]
#[test]
fn ctrl_c_leaves_no_staging_folder_or_temporary_file() {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    let scenario = lib.join("person_walks_in/scenario.toml");
    // SIGINT (Ctrl-C) and SIGTERM (`kill`, `timeout`), on a library scenario and on the
    // embedded cell (whose temporary folder must go too).
    for (signal, scenario) in [
        ("-INT", Some(scenario.to_str().unwrap())),
        ("-TERM", Some(scenario.to_str().unwrap())),
        ("-TERM", None),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let mut args = vec!["run"];
        args.extend(scenario);
        args.extend(["--quiet", "--report", "rep", "--out", "r.json"]);
        if scenario.is_none() {
            args.extend(["--duration", "100"]);
        }
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_argus"))
            .args(&args)
            .current_dir(dir.path())
            .env("TMPDIR", tmp.path())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Wait until both outputs are staged (the run takes seconds), then interrupt it.
        let started = std::time::Instant::now();
        while hidden_entries(dir.path()).len() < 2 {
            assert!(
                started.elapsed().as_secs() < 30,
                "{:?}",
                hidden_entries(dir.path())
            );
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let kill = std::process::Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "{signal} {args:?}: {status:?}");
        assert!(
            hidden_entries(dir.path()).is_empty(),
            "{signal} {args:?}: {:?}",
            hidden_entries(dir.path())
        );
        assert!(!dir.path().join("rep").exists() && !dir.path().join("r.json").exists());
        let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
        assert!(left.is_empty(), "{signal} {args:?}: {left:?}");
    }
}

/// The longest run of digits in `s`.
fn longest_digit_run(s: &str) -> usize {
    s.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

#[test]
fn huge_and_tiny_numbers_are_printed_short_in_messages() {
    let (dir, path) = write_scenario(FIGURE5);
    let path = path.to_str().unwrap();
    let at = |args: &[&str], shown: &str| {
        let o = argus(args, dir.path());
        let line = one_error_line(&o);
        assert!(line.contains(shown), "{args:?}: {line}");
        assert!(longest_digit_run(&line) <= 17, "{args:?}: {line}");
    };
    at(&["check", path, "--config", "1e300,0,0"], "1e300");
    at(&["plan", "--time-limit", "-1e300"], "-1e300");
    at(&["run", "--duration", "-1e300"], "-1e300");
    let edited = |from: &str, to: &str, shown: &str| {
        let text = FIGURE5.replacen(from, to, 1);
        assert_ne!(text, FIGURE5, "{from}");
        let (d, p) = write_scenario(&text);
        let o = argus(&["check", p.to_str().unwrap()], d.path());
        let line = one_error_line(&o);
        assert!(line.contains(shown), "{line}");
        assert!(longest_digit_run(&line) <= 17, "{line}");
    };
    edited(
        "size = [0.15, 0.15, 0.15]",
        "size = [0.15, -1e300, 0.15]",
        "-1e300",
    );
    edited("fx = 260.0", "fx = -1e300", "-1e300");
    edited("theta = 1", "theta = 1\nhull_voxel_m = 1e-300", "1e-300");
    edited("theta = 1", "theta = 1\nhull_tolerance_px = 1e300", "1e300");
}

#[test]
fn argus_ros2_refuses_bad_cells_and_arguments_in_one_line() {
    let (dir, path) = write_scenario(FIGURE5);
    let p = path.to_str().unwrap();
    let line = one_error_line(&argus(&["ros2", p], dir.path()));
    assert!(line.contains("no [ros2] table"), "{line}");
    let line = one_error_line(&argus(&["ros2", p, "--duration", "-1"], dir.path()));
    assert!(line.contains("--duration"), "{line}");
    let line = one_error_line(&argus(&["ros2", p, "--duration", "1e20"], dir.path()));
    assert!(
        line.contains("--duration") && line.contains("too long"),
        "{line}"
    );
    let line = one_error_line(&argus(&["ros2", "missing.toml"], dir.path()));
    assert!(line.contains("missing.toml"), "{line}");
    let line = one_error_line(&argus(&["ros2", p, "--domain", "300"], dir.path()));
    assert!(line.contains("300"), "{line}");
    let line = one_error_line(&argus(&["ros2"], dir.path()));
    assert!(line.contains("CELL"), "{line}");
    // Camera 1's pose from /tf_static, which nobody publishes on this domain.
    let pose = "position = [0.0, -4.0, 2.0]\nlook_at = [0.0, 0.0, 0.4]\n";
    assert!(FIGURE5.contains(pose));
    let tf_cell = format!(
        "{}\n[ros2]\ndomain = 83\ntf_timeout = 0.3\n\
         [[ros2.camera]]\nname = \"cam0\"\nimage = \"/cam0/image_raw\"\n\
         [[ros2.camera]]\nname = \"cam1\"\nimage = \"/cam1/image_raw\"\ntf_frame = \"cam1_optical\"\n",
        FIGURE5.replace(pose, "")
    );
    let (dir, path) = write_scenario(&tf_cell);
    let p = path.to_str().unwrap();
    let line = one_error_line(&argus(&["ros2", p, "--quiet"], dir.path()));
    assert!(
        line.contains("/tf_static") && line.contains("cam1_optical") && line.contains("world"),
        "{line}"
    );
    // Elsewhere the pose-less camera is one line too.
    let line = one_error_line(&argus(&["check", p], dir.path()));
    assert!(
        line.contains("camera[1].position") && line.contains("no pose"),
        "{line}"
    );
}
