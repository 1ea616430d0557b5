//! Fixtures for the command-line tests: small scenario folders written into temporary dirs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The planar mobile robot of the paper's figures (x, y, yaw; a tall box body): the
/// scenario library's own copy.
pub const PLANAR_URDF: &str = include_str!("../../scenarios/library/robots/planar.urdf");

/// Figure 5's scene: two cameras 90° apart, objects hidden behind the robot from each camera,
/// one visible in both; [[check]] entries for cases a–d.
pub const FIGURE5: &str = r#"
name = "figure5"
description = "Paper Figure 5: one configuration per case"
[robot]
urdf = "planar.urdf"
current = [0.0, 0.0, 0.0]
[workspace]
min = [-1.5, -1.5, 0.0]
max = [1.5, 1.5, 1.2]
[checker]
theta = 1
[[camera]]
name = "cam0"
width = 320
height = 240
fx = 260.0
fy = 260.0
cx = 159.5
cy = 119.5
position = [-4.0, 0.0, 2.0]
look_at = [0.0, 0.0, 0.4]
[[camera]]
name = "cam1"
width = 320
height = 240
fx = 260.0
fy = 260.0
cx = 159.5
cy = 119.5
position = [0.0, -4.0, 2.0]
look_at = [0.0, 0.0, 0.4]
[[obstacle]]
name = "hidden_from_cam0"
shape = "box"
size = [0.15, 0.15, 0.15]
position = [0.6, 0.0, 0.076]
[[obstacle]]
name = "hidden_from_cam1"
shape = "box"
size = [0.15, 0.15, 0.15]
position = [0.0, 0.6, 0.076]
[[obstacle]]
name = "visible"
shape = "box"
size = [0.15, 0.15, 0.15]
position = [-0.7, 0.7, 0.076]
[[check]]
q = [0.7, -0.8, 0.0]
collision = false
case = "a"
[[check]]
q = [0.0, 0.0, 0.0]
collision = false
case = "b"
[[check]]
q = [0.6, 0.0, 0.0]
collision = true
case = "c"
[[check]]
q = [-0.7, 0.7, 0.0]
collision = true
case = "d"
"#;

/// Writes `scenario` (and the planar URDF) into a fresh temporary folder.
pub fn write_scenario(scenario: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("planar.urdf"), PLANAR_URDF).unwrap();
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, scenario).unwrap();
    (dir, path)
}

/// Runs the `argus` binary.
pub fn argus(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_argus"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("argus runs")
}

/// stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts that `text` contains every one of `parts` (the whole text shown when one is missing).
pub fn assert_mentions(text: &str, parts: &[&str]) {
    for part in parts {
        assert!(text.contains(part), "'{part}' not in: {text}");
    }
}

/// The names in `dir`, sorted.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A PNG file as an RGB image (the path named when it cannot be read).
pub fn png(path: &Path) -> image::RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

/// `argus <command> <FIGURE5> --viz <target>` for a folder under the regular file `taken`
/// and for that file itself: each is exit 1 with exactly one `error:` line, naming the target,
/// and leaves the scenario's folder as it was; `also` makes a test's further checks of each
/// run. Returns the scenario's folder and file.
pub fn unwritable_viz_folder(
    command: &str,
    folder: &str,
    also: impl Fn(&Output),
) -> (tempfile::TempDir, PathBuf) {
    let (dir, path) = write_scenario(FIGURE5);
    let file = dir.path().join("taken");
    std::fs::write(&file, "").unwrap();
    for target in [file.join(folder), file.clone()] {
        let o = argus(
            &[
                command,
                path.to_str().unwrap(),
                "--viz",
                target.to_str().unwrap(),
            ],
            dir.path(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(lines[0].contains(target.to_str().unwrap()), "{err}");
        also(&o);
        assert_eq!(
            entries(dir.path()),
            ["planar.urdf", "scenario.toml", "taken"]
        );
    }
    (dir, path)
}

/// `argus plan --json --seed 3 --time-limit 60` on the embedded default cell with `extra`
/// arguments, run in `dir`: asserts exit 0 and returns the printed result. The time limit is
/// generous: the result must depend on the seed only, not on machine speed.
pub fn plan_seed3(dir: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["plan", "--json", "--seed", "3", "--time-limit", "60"];
    args.extend_from_slice(extra);
    let o = argus(&args, dir);
    assert_eq!(o.status.code(), Some(0), "{}\n{}", stdout(&o), stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

/// Figure 5 under the paper's predicate (its cases and pseudo-obstacles).
pub fn figure5_paper() -> String {
    let s = FIGURE5.replacen("[checker]\n", "[checker]\nmethod = \"paper\"\n", 1);
    assert!(s.contains("method = \"paper\""));
    s
}

/// What an overlay paints red for a generated robot image `t` in camera `k`: its pixels on
/// O ∪ P ∪ unseen (paper), or on O ∪ the θ-hull's image (hull).
pub fn overlay_hits(
    checker: &argus_checker::Checker,
    scene: &argus_checker::Scene,
    k: usize,
    t: &argus_checker::mask::Mask,
) -> argus_checker::mask::Mask {
    let sc = &scene.cameras()[k];
    let avoid = match checker.hull_image(scene, k) {
        Some(mut h) => {
            h.or_assign(sc.obstacle());
            h
        }
        None => sc.occupied().clone(),
    };
    let mut hits = t.clone();
    hits.and_assign(&avoid);
    hits
}

/// The `scenario.toml` of library scenario `name`.
pub fn library(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/library")
        .join(name)
        .join("scenario.toml")
}

/// Time and action of every decision of a run's image loop.
pub fn actions(log: &argus_scenarios::run::RunLog) -> Vec<(f64, argus_planner::replan::Action)> {
    log.events
        .iter()
        .map(|e| (e.report.decision.t, e.report.decision.action))
        .collect()
}

/// A library scenario's text with its URDF path made absolute and `edit` applied, written
/// into `dir` (as `scenario.toml`); returns the file.
pub fn library_edited(name: &str, dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(library(name)).unwrap();
    let urdf = library("robots").parent().unwrap().join("ur5.urdf");
    let text = edit(text.replace("urdf = \"../robots/ur5.urdf\"", &format!("urdf = {urdf:?}")));
    let path = dir.join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The robot's joint limits as a box: lower and upper bounds per configuration index.
#[allow(dead_code)]
pub fn joint_box(robot: &argus_checker::RobotModel) -> (Vec<f64>, Vec<f64>) {
    (0..robot.dof())
        .map(|k| {
            let j = robot.active_joint(k).limits;
            (j.lower, j.upper)
        })
        .unzip()
}
