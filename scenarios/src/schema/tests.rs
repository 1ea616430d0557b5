//! Whole-file tests: the complete example with every key, defaults, and error messages that
//! name the key, the field and the file.

use std::path::{Path, PathBuf};

use super::*;

/// A scenario with every key, made consistent: two cameras (θ = 1 needs C >= 2), the second one
/// posed with `look_at` + `up` and rendered frames, a list of reference frames on the first.
const FULL: &str = r#"
name = "full"
description = "every key"
[robot]
urdf = "robots/arm.urdf"
package_dirs = { mypkg = "dir" }
base_position = [0.0, 0.0, 0.1]
base_rpy = [0.0, 0.0, 0.5]
joints = ["j1", "j2"]
current = [0.0, 0.25]
geometry = "collision"
[[attached]]
link = "tool0"
shape = "box"
size = [0.1, 0.1, 0.2]
position = [0.0, 0.0, 0.1]
rpy = [0.0, 0.0, 0.0]
[workspace]
min = [-1.0, -1.0, 0.0]
max = [1.0, 1.0, 2.0]
tolerance = 0.03
[checker]
theta = 1
threshold = 30
robot_margin_px = 3
epipolar_tolerance_px = 1
motion_step_px = 0.5
opening_px = 1
min_blob_px = 4
[[camera]]
name = "cam0"
width = 640
height = 480
fx = 500.0
fy = 501.0
cx = 319.5
cy = 239.5
distortion = [0.1, 0.0, 0.0, 0.0, 0.0]
position = [2.0, 0.0, 1.5]
orientation = [0.0, 0.0, 0.0, 1.0]
reference = ["frames/cam0_reference.png", "frames/cam0_reference2.png"]
current = "frames/cam0_current.png"
[[camera]]
name = "cam1"
camera_info = "cam1.yaml"
position = [0.0, 2.0, 1.5]
look_at = [0.0, 0.0, 0.5]
up = [0.0, 0.0, 1.0]
[[static]]
shape = "box"
size = [1.0, 0.6, 0.05]
position = [0.6, 0.0, 0.7]
rpy = [0.0, 0.0, 0.0]
[[obstacle]]
name = "person"
shape = "capsule"
radius = 0.2
length = 1.4
position = [0.5, 0.0, 0.9]
rpy = [0.0, 0.0, 0.0]
[[obstacle]]
shape = "sphere"
radius = 0.1
position = [0.0, 0.5, 0.5]
[render]
noise_sigma = 1.5
seed = 7
[safety]
v_max = 1.6
latency = 0.04
max_frame_age = 0.2
[plan]
start = [0.0, 0.0]
goal = [1.0, 0.5]
planner = "rrt-connect"
time_limit = 1.0
seed = 3
[[check]]
q = [0.3, 0.1]
collision = true
case = "c"
[[check]]
q = [0.0, 0.0]
collision = false
"#;

/// The smallest valid file: only required keys.
const MINIMAL: &str = r#"
name = "min"
[robot]
urdf = "arm.urdf"
current = [0.0]
[workspace]
min = [0, 0, 0]
max = [1, 1, 1]
"#;

fn path() -> &'static Path {
    Path::new("cells/test_scenario.toml")
}

fn err(text: &str) -> String {
    match parse_scenario(text, path()) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn full_example_parses_every_value() {
    let s = parse_scenario(FULL, path()).unwrap();
    assert_eq!(s.name, "full");
    assert_eq!(s.description.as_deref(), Some("every key"));
    assert_eq!(
        s.robot.package_dirs.get("mypkg").map(String::as_str),
        Some("dir")
    );
    assert_eq!(s.robot.base_position, [0.0, 0.0, 0.1]);
    assert_eq!(s.robot.base_rpy, [0.0, 0.0, 0.5]);
    assert_eq!(
        s.robot.joints,
        Some(vec!["j1".to_string(), "j2".to_string()])
    );
    assert_eq!(s.robot.current, vec![0.0, 0.25]);
    assert_eq!(s.robot.geometry, GeometryKind::Collision);
    assert_eq!(s.attached[0].link, "tool0");
    assert_eq!(
        s.attached[0].shape,
        ShapeSpec::Box {
            size: [0.1, 0.1, 0.2]
        }
    );
    assert_eq!(s.attached[0].position, [0.0, 0.0, 0.1]);
    assert_eq!(s.workspace.tolerance, 0.03);
    let want = CheckerSection {
        theta: 1,
        threshold: 30,
        robot_margin_px: 3,
        epipolar_tolerance_px: 1.0,
        motion_step_px: 0.5,
        opening_px: 1,
        min_blob_px: 4,
        ..CheckerSection::default()
    };
    assert_eq!(s.checker, want);
    let k = PinholeIntrinsics {
        width: 640,
        height: 480,
        fx: 500.0,
        fy: 501.0,
        cx: 319.5,
        cy: 239.5,
        distortion: Some([0.1, 0.0, 0.0, 0.0, 0.0]),
    };
    assert_eq!(s.camera[0].intrinsics, Intrinsics::Inline(k));
    assert_eq!(
        s.camera[0].pose.unwrap().orientation,
        CameraOrientation::Quaternion([0.0, 0.0, 0.0, 1.0])
    );
    let refs = vec![
        "frames/cam0_reference.png".to_string(),
        "frames/cam0_reference2.png".into(),
    ];
    let frames = CameraFrames::Files {
        reference: refs,
        current: "frames/cam0_current.png".into(),
    };
    assert_eq!(s.camera[0].frames, frames);
    assert_eq!(
        s.camera[1].intrinsics,
        Intrinsics::CameraInfo {
            file: "cam1.yaml".into(),
            stream: Stream::Raw
        }
    );
    let look = CameraOrientation::LookAt {
        target: [0.0, 0.0, 0.5],
        up: [0.0, 0.0, 1.0],
    };
    assert_eq!(s.camera[1].pose.unwrap().orientation, look);
    assert_eq!(s.camera[1].frames, CameraFrames::Rendered);
    assert_eq!(
        s.static_objects[0].shape,
        ShapeSpec::Box {
            size: [1.0, 0.6, 0.05]
        }
    );
    assert_eq!(s.static_objects[0].position, [0.6, 0.0, 0.7]);
    assert_eq!(s.obstacle[0].name.as_deref(), Some("person"));
    assert_eq!(
        s.obstacle[0].shape,
        ShapeSpec::Capsule {
            radius: 0.2,
            length: 1.4
        }
    );
    assert_eq!(s.obstacle[1].name, None);
    assert_eq!(s.obstacle[1].shape, ShapeSpec::Sphere { radius: 0.1 });
    assert_eq!(
        s.render,
        Some(RenderSection {
            noise_sigma: Some(1.5),
            seed: 7
        })
    );
    assert_eq!(
        s.safety,
        Some(SafetySection {
            v_max: 1.6,
            latency: 0.04,
            max_frame_age: 0.2,
            ..SafetySection::default()
        })
    );
    let plan = s.plan.as_ref().unwrap();
    assert_eq!(
        (plan.start.clone(), plan.goal.clone()),
        (vec![0.0, 0.0].into(), vec![1.0, 0.5].into())
    );
    assert_eq!(
        (plan.planner, plan.time_limit, plan.seed),
        (Some(PlannerKind::RrtConnect), Some(1.0), Some(3))
    );
    assert_eq!(
        s.check[0],
        CheckSection {
            q: vec![0.3, 0.1].into(),
            collision: true,
            case: Some(CheckCase::C)
        }
    );
    assert_eq!(s.check[1].case, None);
}

#[test]
fn full_example_round_trips_through_toml() {
    let s = parse_scenario(FULL, path()).unwrap();
    let text = toml::to_string(&s).unwrap();
    assert_eq!(parse_scenario(&text, path()).unwrap(), s, "{text}");
    let m = parse_scenario(MINIMAL, path()).unwrap();
    assert_eq!(
        parse_scenario(&toml::to_string(&m).unwrap(), path()).unwrap(),
        m
    );
}

#[test]
fn defaults_apply_when_sections_and_keys_are_missing() {
    let s = parse_scenario(MINIMAL, path()).unwrap();
    assert_eq!(s.description, None);
    assert_eq!(s.checker, CheckerSection::default());
    assert_eq!(s.checker.theta, 1);
    assert_eq!(s.checker.threshold, 25);
    assert_eq!(s.checker.robot_margin_px, 2);
    assert_eq!(s.workspace.tolerance, 0.02);
    assert_eq!(s.robot.geometry, GeometryKind::Visual);
    assert!(s.attached.is_empty() && s.camera.is_empty() && s.static_objects.is_empty());
    assert!(s.obstacle.is_empty() && s.check.is_empty());
    assert!(s.render.is_none() && s.safety.is_none() && s.plan.is_none());
    let s = parse_scenario(
        &format!("{MINIMAL}[safety]\n[render]\n[checker]\nthreshold = 9"),
        path(),
    )
    .unwrap();
    assert_eq!(
        s.safety,
        Some(SafetySection {
            v_max: 2.0,
            latency: 0.05,
            max_frame_age: 0.1,
            ..SafetySection::default()
        })
    );
    assert_eq!(
        s.render,
        Some(RenderSection {
            noise_sigma: None,
            seed: 1
        })
    );
    assert_eq!(s.checker.theta, 1);
    assert_eq!(s.checker.threshold, 9);
}

#[test]
fn unknown_keys_and_wrong_types_name_key_and_file() {
    let e = err(&format!("colour = \"red\"\n{MINIMAL}"));
    assert!(
        e.contains("colour") && e.contains("test_scenario.toml"),
        "{e}"
    );
    let cam_typo = FULL.replace("fy = 501.0", "fy = 501.0\nskew = 0.0");
    let e = err(&cam_typo);
    assert!(
        e.contains("skew") && e.contains("test_scenario.toml"),
        "{e}"
    );
    let e = err(&MINIMAL.replace("urdf = \"arm.urdf\"", "urdf = 3"));
    assert!(
        e.contains("urdf") && e.contains("test_scenario.toml") && e.contains("line"),
        "{e}"
    );
    let e = err(&MINIMAL.replace("max = [1, 1, 1]", "max = [1, 1]"));
    assert!(e.contains("max") && e.contains("test_scenario.toml"), "{e}");
    let e = err(&format!(
        "{MINIMAL}[plan]\nstart = [0]\ngoal = [0]\nplanner = \"astar\""
    ));
    assert!(e.contains("astar"), "{e}");
}

#[test]
fn camera_conflicts_name_the_camera() {
    let both = FULL.replace(
        "camera_info = \"cam1.yaml\"",
        "camera_info = \"cam1.yaml\"\nfx = 400.0",
    );
    let e = err(&both);
    assert!(
        e.contains("cam1") && e.contains("camera_info") && e.contains("fx"),
        "{e}"
    );
    assert!(e.contains("test_scenario.toml"), "{e}");
    let pose = FULL.replace(
        "orientation = [0.0, 0.0, 0.0, 1.0]",
        "orientation = [0, 0, 0, 1]\nlook_at = [0, 0, 0]",
    );
    let e = err(&pose);
    assert!(
        e.contains("cam0") && e.contains("orientation") && e.contains("look_at"),
        "{e}"
    );
    let dup = FULL.replace("name = \"cam1\"", "name = \"cam0\"");
    let e = err(&dup);
    assert!(e.contains("camera[1].name") && e.contains("cam0"), "{e}");
    let e = err(&FULL.replace("fy = 501.0", "fy = 0.0"));
    assert!(e.contains("camera[0].fy"), "{e}");
}

#[test]
fn shape_errors_name_key_or_field() {
    let e = err(&FULL.replace("radius = 0.1\n", "radius = 0.1\nsize = [1.0, 1.0, 1.0]\n"));
    assert!(
        e.contains("`size`") && e.contains("sphere") && e.contains("test_scenario.toml"),
        "{e}"
    );
    let e = err(&FULL.replace("radius = 0.2", "radius = -0.2"));
    assert!(
        e.contains("obstacle[0].radius") && e.contains("test_scenario.toml"),
        "{e}"
    );
    let e = err(&FULL.replace("size = [1.0, 0.6, 0.05]", "size = [1.0, 0.6, inf]"));
    assert!(e.contains("static[0].size"), "{e}");
    let e = err(&FULL.replace(
        "\n[[obstacle]]\nshape",
        "\n[[obstacle]]\nname = \"person\"\nshape",
    ));
    assert!(e.contains("obstacle[1].name"), "{e}");
}

#[test]
fn value_ranges_name_the_field() {
    let e = err(&FULL.replace("threshold = 30", "threshold = 300"));
    assert!(e.contains("checker.threshold"), "{e}");
    let e = err(&FULL.replace("theta = 1", "theta = 2"));
    assert!(e.contains("checker.theta"), "{e}");
    let e = err(&FULL.replace("min = [-1.0, -1.0, 0.0]", "min = [-1.0, -1.0, 3.0]"));
    assert!(e.contains("workspace.max") && e.contains("z:"), "{e}");
    // Under the paper's method a case contradicting `collision` is refused; under the θ-hull
    // `collision` is the hull's verdict, which may differ from the paper's case.
    let paper = FULL.replace("min_blob_px = 4", "min_blob_px = 4\nmethod = \"paper\"");
    let e = err(&paper.replace("case = \"c\"", "case = \"a\""));
    assert!(e.contains("check[0].case"), "{e}");
    assert!(parse_scenario(&FULL.replace("case = \"c\"", "case = \"a\""), path()).is_ok());
    let e = err(&FULL.replace("q = [0.0, 0.0]", "q = [0.0]"));
    assert!(e.contains("check[1].q"), "{e}");
    let e = err(&FULL.replace("v_max = 1.6", "v_max = 0"));
    assert!(e.contains("safety.v_max"), "{e}");
    let e = err(&FULL.replace("noise_sigma = 1.5", "noise_sigma = -1"));
    assert!(e.contains("render.noise_sigma"), "{e}");
}

#[test]
fn reference_single_path_form_parses() {
    let single = FULL.replace(
        "reference = [\"frames/cam0_reference.png\", \"frames/cam0_reference2.png\"]",
        "reference = \"frames/cam0_reference.png\"",
    );
    let s = parse_scenario(&single, path()).unwrap();
    let frames = CameraFrames::Files {
        reference: vec!["frames/cam0_reference.png".into()],
        current: "frames/cam0_current.png".into(),
    };
    assert_eq!(s.camera[0].frames, frames);
}

#[test]
fn load_returns_the_folder_and_resolve_joins_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, FULL).unwrap();
    let (s, folder) = load_scenario_file(&file).unwrap();
    assert_eq!(folder, dir.path());
    assert_eq!(
        s.resolve(&folder, &s.robot.urdf),
        dir.path().join("robots/arm.urdf")
    );
    let abs = if cfg!(windows) {
        "C:\\x\\a.png"
    } else {
        "/x/a.png"
    };
    assert_eq!(s.resolve(&folder, abs), PathBuf::from(abs));
    let missing = dir.path().join("nope.toml");
    let e = load_scenario_file(&missing).unwrap_err();
    assert!(
        matches!(e, ScenarioError::Io { .. }) && e.to_string().contains("nope.toml"),
        "{e}"
    );
    assert_eq!(folder_of(Path::new("s.toml")), PathBuf::from("."));
    assert_eq!(folder_of(Path::new("a/s.toml")), PathBuf::from("a"));
}

/// `FULL` with a `[ros2]` section feeding both cameras (`extra` goes into the table).
fn with_ros2(extra: &str, cameras: &str) -> String {
    format!("{FULL}\n[ros2]\n{extra}\n{cameras}")
}

const ROS2_CAMERAS: &str = r#"
[[ros2.camera]]
name = "cam0"
image = "/cam0/image_raw"
camera_info = "/cam0/camera_info"
[[ros2.camera]]
name = "cam1"
image = "/cam1/image_rect/compressed"
compressed = true
stream = "raw"
"#;

#[test]
fn a_ros2_section_parses_with_its_defaults_and_round_trips() {
    let s = parse_scenario(&with_ros2("", ROS2_CAMERAS), path()).unwrap();
    let r = s.ros2.as_ref().unwrap();
    assert_eq!(r.domain, None);
    assert_eq!((r.node.as_str(), r.namespace.as_str()), ("argus", "/"));
    assert_eq!(r.joint_states, "/joint_states");
    assert_eq!(
        r.trajectory,
        "/joint_trajectory_controller/joint_trajectory"
    );
    assert_eq!(
        (r.window, r.max_joint_gap, r.trajectory_period),
        (0.05, 0.02, 0.02)
    );
    assert!(!r.overlays && !r.use_sim_time);
    assert_eq!(
        (r.frame_jitter, r.tracking_tolerance, r.history_depth),
        (0.01, 0.005, 4)
    );
    assert_eq!(r.sensor_reliability, super::Reliability::BestEffort);
    assert_eq!(r.camera.len(), 2);
    assert_eq!(
        r.camera[0].camera_info.as_deref(),
        Some("/cam0/camera_info")
    );
    assert!(!r.camera[0].compressed && r.camera[1].compressed);
    assert_eq!(r.camera[0].stream_of(&s.camera[0]), Stream::Raw);
    assert_eq!(r.camera[1].stream_of(&s.camera[1]), Stream::Raw);
    let text = toml::to_string(&s).unwrap();
    assert_eq!(parse_scenario(&text, path()).unwrap(), s);
    let set = with_ros2(
        "domain = 42\nnode = \"watch\"\nnamespace = \"/cell_a\"\nwindow = 0.03\noverlays = true",
        ROS2_CAMERAS,
    );
    let r = parse_scenario(&set, path()).unwrap().ros2.unwrap();
    assert_eq!(
        (r.domain, r.node.as_str(), r.window, r.overlays),
        (Some(42), "watch", 0.03, true)
    );
    // Without a [ros2] table there is none.
    assert!(parse_scenario(FULL, path()).unwrap().ros2.is_none());
}

#[test]
fn ros2_errors_name_the_field() {
    let e = err(&with_ros2("domain = 300", ROS2_CAMERAS));
    assert!(e.contains("ros2.domain"), "{e}");
    let e = err(&with_ros2("node = \"a/b\"", ROS2_CAMERAS));
    assert!(e.contains("ros2.node"), "{e}");
    let e = err(&with_ros2("trajectory = \"/has space\"", ROS2_CAMERAS));
    assert!(e.contains("ros2.trajectory"), "{e}");
    let e = err(&with_ros2("window = 0", ROS2_CAMERAS));
    assert!(e.contains("ros2.window"), "{e}");
    let e = err(&with_ros2("frame_jitter = -0.1", ROS2_CAMERAS));
    assert!(e.contains("ros2.frame_jitter"), "{e}");
    let e = err(&with_ros2("tracking_tolerance = 0", ROS2_CAMERAS));
    assert!(e.contains("ros2.tracking_tolerance"), "{e}");
    let e = err(&with_ros2("history_depth = 0", ROS2_CAMERAS));
    assert!(e.contains("ros2.history_depth"), "{e}");
    let e = err(&with_ros2(
        "sensor_reliability = \"sometimes\"",
        ROS2_CAMERAS,
    ));
    assert!(e.contains("sensor_reliability"), "{e}");
    let r = parse_scenario(
        &with_ros2("sensor_reliability = \"reliable\"", ROS2_CAMERAS),
        path(),
    )
    .unwrap()
    .ros2
    .unwrap();
    assert_eq!(r.sensor_reliability, super::Reliability::Reliable);
    let e = err(&with_ros2("frame_window = 1", ROS2_CAMERAS));
    assert!(e.contains("frame_window"), "{e}");
    // A camera without topics, a topic entry for no camera, a camera fed twice.
    let one = &ROS2_CAMERAS[..ROS2_CAMERAS
        .find("[[ros2.camera]]\nname = \"cam1\"")
        .unwrap()];
    let e = err(&with_ros2("", one));
    assert!(e.contains("ros2.camera") && e.contains("cam1"), "{e}");
    let e = err(&with_ros2(
        "",
        &ROS2_CAMERAS.replace("name = \"cam1\"", "name = \"cam9\""),
    ));
    assert!(
        e.contains("ros2.camera[1].name") && e.contains("cam9"),
        "{e}"
    );
    let e = err(&with_ros2(
        "",
        &ROS2_CAMERAS.replace("name = \"cam1\"", "name = \"cam0\""),
    ));
    assert!(e.contains("ros2.camera[1].name"), "{e}");
    // cam1 reads a camera_info file of raw images: a rectified stream would be rectified twice.
    let e = err(&with_ros2(
        "",
        &ROS2_CAMERAS.replace("stream = \"raw\"", "stream = \"rect\""),
    ));
    assert!(e.contains("ros2.camera[1].stream"), "{e}");
}

#[test]
fn a_camera_pose_may_come_from_tf_static_only_with_a_tf_frame() {
    let posed = "position = [2.0, 0.0, 1.5]\norientation = [0.0, 0.0, 0.0, 1.0]\n";
    assert!(FULL.contains(posed));
    let bare = FULL.replace(posed, "");
    // No pose and no tf_frame: the camera is nowhere.
    let e = err(&bare);
    assert!(
        e.contains("camera[0].position") && e.contains("tf_frame"),
        "{e}"
    );
    let e = err(&with_ros2("", ROS2_CAMERAS).replace(posed, ""));
    assert!(e.contains("camera[0].position"), "{e}");
    // With a tf_frame the pose may be left out; the frame and the keys round-trip.
    let tf = ROS2_CAMERAS.replace(
        "camera_info = \"/cam0/camera_info\"",
        "camera_info = \"/cam0/camera_info\"\ntf_frame = \"cam0_optical_frame\"",
    );
    let text = with_ros2("world_frame = \"cell\"\ntf_timeout = 2.5", &tf).replace(posed, "");
    let s = parse_scenario(&text, path()).unwrap();
    assert_eq!(s.camera[0].pose, None);
    assert!(s.camera[1].pose.is_some());
    let r = s.ros2.as_ref().unwrap();
    assert_eq!(r.camera[0].tf_frame.as_deref(), Some("cam0_optical_frame"));
    assert_eq!((r.world_frame.as_str(), r.tf_timeout), ("cell", 2.5));
    let again = toml::to_string(&s).unwrap();
    assert_eq!(parse_scenario(&again, path()).unwrap(), s);
    // Defaults.
    let r = parse_scenario(&with_ros2("", ROS2_CAMERAS), path())
        .unwrap()
        .ros2
        .unwrap();
    assert_eq!((r.world_frame.as_str(), r.tf_timeout), ("world", 10.0));
    assert_eq!(r.camera[0].tf_frame, None);
    // Half a pose, bad frame names, a bad timeout.
    let e = err(&FULL.replace("position = [2.0, 0.0, 1.5]\n", ""));
    assert!(e.contains("without `position`"), "{e}");
    let e = err(&with_ros2("world_frame = \"\"", ROS2_CAMERAS));
    assert!(e.contains("ros2.world_frame"), "{e}");
    let e = err(&with_ros2("tf_timeout = 0", ROS2_CAMERAS));
    assert!(e.contains("ros2.tf_timeout"), "{e}");
    let e = err(&with_ros2("tf_timeout = 1e20", ROS2_CAMERAS));
    assert!(e.contains("ros2.tf_timeout") && e.contains("hour"), "{e}");
    let e = err(&with_ros2("", &tf.replace("cam0_optical_frame", "cam 0")));
    assert!(e.contains("ros2.camera[0].tf_frame"), "{e}");
}
