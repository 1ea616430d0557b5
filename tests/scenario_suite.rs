//! The scenario regression suite end to end: the library passes (a fast subset in every
//! `cargo test`, the whole library with more samples and seeds behind `--ignored`), `argus
//! scenarios` reports JSON and exit codes, planned paths are validated against the truth, and
//! a deliberately wrong checker makes the suite fail.
//!
//! `cargo test --release --test scenario_suite -- --ignored` runs the full suite.

mod common;

use std::path::{Path, PathBuf};

use argus_checker::SceneCamera;
use argus_checker::mask::Mask;
use argus_scenarios::{run_scenario, run_scenario_with};
use common::*;

fn library() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library")
}

fn scenario_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(library())
        .unwrap()
        .map(|e| e.unwrap().path().join("scenario.toml"))
        .filter(|f| f.is_file())
        .collect();
    files.sort();
    files
}

/// The scenarios `cargo test` runs (every feature of the library once; each well under a
/// second, the vendor UR5e's about two).
const FAST: [&str; 13] = [
    "border_obstacle",
    "distorted_cameras",
    "figure3",
    "figure5",
    "no_path",
    "outside_workspace",
    "ros_camera_models",
    "static_hides_box_theta2",
    "three_cameras",
    "ur5_mesh",
    "ur5_theta2_hidden_two",
    "ur5e_collision",
    "ur5e_visual",
];

/// Runs `file` and asserts it passes: no false negative, every expectation met, the plan as
/// expected with a path free against the truth.
fn assert_passes(file: &Path, samples: usize, seed: u64) -> argus_scenarios::ScenarioReport {
    let loaded = argus_scenarios::load(file).unwrap();
    let r = run_scenario(&loaded, samples, seed).unwrap();
    assert_eq!(r.samples, samples);
    assert_eq!(
        r.false_negatives, 0,
        "{} (seed {seed}): false negatives at {:?}",
        r.name, r.false_negative_configs
    );
    let failed: Vec<_> = r.checks.iter().filter(|c| !c.ok).collect();
    assert!(
        failed.is_empty(),
        "{}: failed expectations {failed:?}",
        r.name
    );
    let masked: Vec<_> = r.masked_checks.iter().filter(|c| !c.ok).collect();
    assert!(masked.is_empty(), "{}: masking {masked:?}", r.name);
    if let Some(p) = &r.plan {
        assert!(p.ok, "{}: plan {p:?}", r.name);
        assert_eq!(
            p.collisions, 0,
            "{}: path collides at {:?}",
            r.name, p.collision_configs
        );
        if p.status == "found" {
            assert!(p.validated_samples > 2 * p.waypoints, "{p:?}");
        }
    }
    assert!(r.passed());
    assert!((0.0..=1.0).contains(&r.false_positive_rate));
    r
}

#[test]
fn the_fast_subset_passes_without_false_negatives() {
    for name in FAST {
        assert_passes(&library().join(name).join("scenario.toml"), 100, 100);
    }
}

#[test]
#[ignore = "the full suite: cargo test --release --test scenario_suite -- --ignored"]
fn the_whole_library_passes_with_many_samples_and_seeds() {
    let files = scenario_files();
    assert!(files.len() >= 14, "library has {} scenarios", files.len());
    use rayon::prelude::*;
    files.par_iter().for_each(|f| {
        for seed in 1..=3 {
            assert_passes(f, 1000, seed);
        }
    });
}

#[test]
fn the_library_has_fourteen_documented_scenarios() {
    let files = scenario_files();
    assert!(files.len() >= 14, "library has {} scenarios", files.len());
    let readme = std::fs::read_to_string(library().join("../README.md")).unwrap();
    for f in &files {
        let name = f.parent().unwrap().file_name().unwrap().to_str().unwrap();
        assert!(
            readme.contains(&format!("- `{name}` — ")),
            "scenarios/README.md does not describe {name}"
        );
        // Every library scenario loads with the frames the checker expects.
        argus_scenarios::load(f).unwrap();
    }
    for name in FAST {
        assert!(
            library().join(name).join("scenario.toml").is_file(),
            "{name}"
        );
    }
}

#[test]
fn argus_scenarios_filter_json_exits_zero() {
    let o = argus(
        &[
            "scenarios",
            library().to_str().unwrap(),
            "--filter",
            "figure5",
            "--json",
        ],
        Path::new(env!("CARGO_MANIFEST_DIR")),
    );
    assert_eq!(o.status.code(), Some(0), "{}\n{}", stdout(&o), stderr(&o));
    let lines: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0]["name"], "figure5");
    assert_eq!(lines[0]["false_negatives"], 0);
    assert_eq!(lines[0]["checks"].as_array().unwrap().len(), 4);
}

#[test]
fn a_filter_matching_no_folder_says_so_in_one_line() {
    let o = argus(
        &[
            "scenarios",
            library().to_str().unwrap(),
            "--filter",
            "nomatch",
        ],
        Path::new(env!("CARGO_MANIFEST_DIR")),
    );
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("error:") && e.contains("no scenario folder's name contains \"nomatch\""),
        "{e}"
    );
    assert!(
        e.contains(&format!(
            "({} scenario folders there)",
            scenario_files().len()
        )),
        "{e}"
    );
}

#[test]
fn argus_scenarios_prints_a_table_and_summary() {
    let o = argus(&["scenarios"], Path::new(env!("CARGO_MANIFEST_DIR")));
    assert_eq!(o.status.code(), Some(0), "{}\n{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    for name in [
        "figure3",
        "figure4",
        "figure5",
        "noisy",
        "outside_workspace",
    ] {
        assert!(out.contains(name), "{out}");
    }
    assert!(out.contains("0 false negatives"), "{out}");
}

#[test]
fn a_checker_blind_to_what_the_robot_hides_fails_the_suite() {
    for name in ["figure3", "figure5"] {
        let loaded = argus_scenarios::load(&library().join(name).join("scenario.toml")).unwrap();
        let hook = without_pseudo_obstacles(&loaded.checker);
        let r = run_scenario_with(&loaded, 100, 100, &hook).unwrap();
        // Both methods: the scenario's (the θ-hull) and the paper's.
        assert!(r.false_negatives > 0, "{name}: {r:?}");
        assert!(r.other.false_negatives > 0, "{name}: {:?}", r.other);
        // The hidden object's own [[check]] entry (case c) is answered free, too.
        assert!(r.checks_failed() > 0, "{name}: {:?}", r.checks);
        assert!(!r.passed());
    }
}

#[test]
fn a_failing_scenario_exits_one() {
    let wrong = FIGURE5.replace(
        "collision = true\ncase = \"d\"",
        "collision = false\ncase = \"a\"",
    );
    let (dir, _) = write_scenario(&wrong);
    let lib = dir.path().join("lib");
    std::fs::create_dir_all(lib.join("wrong")).unwrap();
    let text = wrong.replace("urdf = \"planar.urdf\"", "urdf = \"../../planar.urdf\"");
    std::fs::write(lib.join("wrong/scenario.toml"), text).unwrap();
    let o = argus(&["scenarios", lib.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}\n{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("FAIL"), "{}", stdout(&o));
}

/// A library scenario's text with `edit` applied, written into a temporary folder (the robot
/// path made absolute), and loaded.
fn edited(
    name: &str,
    edit: impl Fn(&str) -> String,
) -> (tempfile::TempDir, argus_scenarios::LoadedScenario) {
    let text = std::fs::read_to_string(library().join(name).join("scenario.toml")).unwrap();
    let robots = library().join("robots");
    let text = edit(&text).replace("\"../robots", &format!("\"{}", robots.display()));
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let loaded = argus_scenarios::load(&file).unwrap();
    (dir, loaded)
}

/// The scene blind to what the robot hides (the wrong checker of the suite's own tests):
/// no pseudo-obstacles (the paper's predicate), and robot pixels no longer masked (the
/// θ-hull; obstacle pixels stay the foreground outside the robot). The suite rebuilds the
/// hull after the hook.
fn without_pseudo_obstacles(
    checker: &argus_checker::Checker,
) -> impl Fn(&mut argus_checker::Scene) + '_ {
    move |scene: &mut argus_checker::Scene| {
        for k in 0..scene.cameras().len() {
            let Some(cam) = scene.camera_mut(k) else {
                continue;
            };
            let (w, h) = (cam.foreground().width(), cam.foreground().height());
            // O = F ∖ R as before, but no pseudo-obstacles and no robot pixels.
            *cam = SceneCamera::new(
                cam.obstacle().clone(),
                Mask::new(w, h),
                Mask::new(w, h),
                checker.unseen(k),
            );
        }
    }
}

#[test]
fn a_path_through_a_hidden_object_fails_the_suite() {
    // Figure 3 with a plan from the robot's place to beyond the object hidden from cam0.
    let plan = "[plan]\nstart = [0.0, 0.0, 0.0]\ngoal = [0.8, 0.0, 0.0]\nseed = 1\nmax_iterations = 3000\n";
    let (_dir, loaded) = edited("figure3", |t| {
        t.replace("[[check]]\nq = [0.4", &format!("{plan}[[check]]\nq = [0.4"))
    });
    // The real checker: a path round the object, certified free.
    let r = run_scenario(&loaded, 0, 1).unwrap();
    let p = r.plan.as_ref().unwrap();
    assert!(p.ok && p.status == "found" && p.collisions == 0, "{p:?}");
    assert!(p.min_clearance.unwrap() > 0.0);
    // Without pseudo-obstacles the object vanishes from cam0, the planner goes straight
    // through it, and the validation catches it.
    let hook = without_pseudo_obstacles(&loaded.checker);
    let r = run_scenario_with(&loaded, 0, 1, &hook).unwrap();
    let p = r.plan.as_ref().unwrap();
    assert_eq!(p.status, "found");
    assert!(p.collisions > 0, "{p:?}");
    assert!(!p.collision_configs.is_empty());
    assert!(!p.ok && !r.passed());
}

#[test]
fn no_path_is_expected_and_a_found_path_fails_that_expectation() {
    let (_dir, loaded) = edited("no_path", |t| t.to_string());
    let r = run_scenario(&loaded, 0, 1).unwrap();
    let p = r.plan.as_ref().unwrap();
    assert_eq!(
        (p.status.as_str(), p.expected.as_str()),
        ("no_path", "no_path")
    );
    assert_eq!(
        p.iterations, p.max_iterations,
        "the planner used its whole budget"
    );
    assert!(r.passed());
    // A wall that leaves a 1 m gap at either end: the planner finds a way round.
    let gap = |t: &str| t.replace("size = [0.1, 3.0, 0.6]", "size = [0.1, 1.0, 0.6]");
    let (_d, loaded) = edited("no_path", gap);
    let r = run_scenario(&loaded, 0, 1).unwrap();
    let p = r.plan.as_ref().unwrap();
    assert_eq!(p.status, "found");
    assert_eq!(p.collisions, 0, "{p:?}");
    assert!(!p.ok && !r.passed(), "found where no_path was expected");
    // The same without `expect`: a pass.
    let (_d, loaded) = edited("no_path", |t| gap(t).replace("expect = \"no_path\"\n", ""));
    let r = run_scenario(&loaded, 0, 1).unwrap();
    let p = r.plan.as_ref().unwrap();
    assert!(p.ok && p.expected == "found", "{p:?}");
}

#[test]
fn a_wrong_masking_expectation_fails() {
    // ur5_theta1_hidden_one: the person is behind the arm in cam1 only.
    let (_dir, loaded) = edited("ur5_theta1_hidden_one", |t| {
        t.replace("cameras = [\"cam1\"]", "cameras = [\"cam1\", \"cam2\"]")
    });
    let r = run_scenario(&loaded, 0, 1).unwrap();
    let m = &r.masked_checks[0];
    assert_eq!(
        (m.obstacle.as_str(), m.actual.as_slice()),
        ("person", &["cam1".to_string()][..])
    );
    assert!(!m.ok && !r.passed());
    // Moving the arm away unmasks the person: the named hiding is the arm's doing.
    let (_dir, loaded) = edited("ur5_theta1_hidden_one", |t| {
        t.replacen(
            "current = [0.2, -1.87, -0.92, -1.9, -1.94, 0.0]",
            "current = [1.5708, -1.5708, 0.0, -1.5708, 0.0, 0.0]",
            1,
        )
    });
    let r = run_scenario(&loaded, 0, 1).unwrap();
    assert!(r.masking[0].masked_in.is_empty(), "{:?}", r.masking);
}

#[test]
fn the_hidden_person_needs_the_pseudo_obstacles() {
    // θ = 2, the person hidden in two cameras: the case-c entry moving into the part hidden
    // from cam0 is answered free without reconstruction.
    let file = library().join("ur5_theta2_hidden_two/scenario.toml");
    let loaded = argus_scenarios::load(&file).unwrap();
    let hook = without_pseudo_obstacles(&loaded.checker);
    let r = run_scenario_with(&loaded, 0, 1, &hook).unwrap();
    let c = r
        .checks
        .iter()
        .find(|c| c.expected_case.as_deref() == Some("c"))
        .unwrap();
    assert!(!c.ok && !c.collision, "{c:?}");
}

#[test]
fn an_obstacle_masked_in_more_than_theta_cameras_is_excluded() {
    // The same scene under θ = 2 and θ = 1: the person hidden in two cameras is covered by
    // the θ assumption only in the first.
    for (name, excluded) in [
        ("ur5_theta2_hidden_two", &[][..]),
        ("ur5_theta1_hidden_two", &["person".to_string()][..]),
    ] {
        let file = library().join(name).join("scenario.toml");
        let r = run_scenario(&argus_scenarios::load(&file).unwrap(), 0, 1).unwrap();
        assert_eq!(r.excluded_obstacles, excluded, "{name}");
        assert_eq!(r.masking[0].masked_in, ["cam0", "cam1"], "{name}");
    }
}

#[test]
fn the_suite_is_deterministic() {
    // Plans under an iteration limit, seeded samples: two runs give the same report.
    for name in ["no_path", "ur5_mesh", "border_obstacle"] {
        let file = library().join(name).join("scenario.toml");
        let loaded = argus_scenarios::load(&file).unwrap();
        let a = run_scenario(&loaded, 50, 3).unwrap();
        let b = run_scenario(&loaded, 50, 3).unwrap();
        assert_eq!(a, b, "{name}");
    }
}

#[test]
fn the_distorted_cameras_need_rectification() {
    // Every camera of distorted_cameras moves some pixel by more than 10 px: treating its
    // frames as pinhole images would misplace everything near the image border.
    let file = library().join("distorted_cameras/scenario.toml");
    let loaded = argus_scenarios::load(&file).unwrap();
    for cam in loaded.checker.cameras() {
        assert!(
            cam.distortion().is_some_and(|d| !d.is_zero()),
            "{}",
            cam.name()
        );
        let (w, h) = (cam.width() as f64 - 1.0, cam.height() as f64 - 1.0);
        let shift = [
            (0.0, 0.0),
            (w, 0.0),
            (0.0, h),
            (w, h),
            (w / 2.0, 0.0),
            (0.0, h / 2.0),
        ]
        .iter()
        .map(|&(u, v)| {
            let d = cam.distorted_pixel(u, v);
            ((d.x - u).powi(2) + (d.y - v).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
        assert!(shift > 10.0, "{}: {shift} px", cam.name());
    }
}

#[test]
fn ros_camera_models_has_every_camera_model() {
    let file = library().join("ros_camera_models/scenario.toml");
    let loaded = argus_scenarios::load(&file).unwrap();
    let cams = loaded.checker.cameras();
    let model = |k: usize| cams[k].distortion().map(|d| d.model());
    assert_eq!(model(0), Some("rational_polynomial"));
    assert_eq!(model(1), Some("equidistant"));
    // The rectified stream: P's focal length, no distortion, the optical axis turned by R.
    assert_eq!(model(2), None);
    assert_eq!(cams[2].intrinsics().fx, 185.0);
    let look = |k: usize| cams[k].world_from_optical().rotation * nalgebra::Vector3::z();
    let raw_axis = (nalgebra::Point3::new(0.0, 0.0, 0.75) - cams[2].center()).normalize();
    let turn = look(2).angle(&raw_axis).to_degrees();
    assert!((turn - 3.0).abs() < 1e-6, "{turn}°");
    // The binned window of the 800x600 sensor.
    let k3 = cams[3].intrinsics();
    assert_eq!(
        (k3.width, k3.height, k3.fx, k3.cx, k3.cy),
        (320, 240, 200.0, 160.5, 119.0)
    );
    assert_eq!(model(3), Some("plumb_bob"));
}

#[test]
fn the_border_obstacle_is_seen_by_the_images() {
    let file = library().join("border_obstacle/scenario.toml");
    let r = run_scenario(&argus_scenarios::load(&file).unwrap(), 0, 1).unwrap();
    // The configurations pushed into its inside half are collisions found in the images,
    // not by the outside-the-box rule.
    let hits: Vec<_> = r.checks.iter().filter(|c| c.expected_collision).collect();
    assert!(hits.len() >= 2);
    assert!(
        hits.iter().all(|c| c.ok && c.reason == "images"),
        "{hits:?}"
    );
    assert!(r.masking[0].covered);
}

#[test]
fn no_progress_bar_without_a_terminal() {
    let o = argus(
        &[
            "scenarios",
            library().to_str().unwrap(),
            "--filter",
            "figure",
        ],
        Path::new(env!("CARGO_MANIFEST_DIR")),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "piped stderr stays quiet");
    assert!(
        stdout(&o).contains("3 of 3 scenarios passed"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn argus_scenarios_json_reports_plans_and_masking() {
    let o = argus(
        &[
            "scenarios",
            library().to_str().unwrap(),
            "--filter",
            "border_obstacle",
            "--json",
            "--samples",
            "10",
        ],
        Path::new(env!("CARGO_MANIFEST_DIR")),
    );
    assert_eq!(o.status.code(), Some(0), "{}\n{}", stdout(&o), stderr(&o));
    let r: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    let p = &r["plan"];
    assert_eq!(p["status"], "found");
    assert_eq!(p["collisions"], 0);
    assert!(p["validated_samples"].as_u64().unwrap() > 10, "{p}");
    assert!(p["min_clearance"].as_f64().unwrap() > 0.0, "{p}");
    assert_eq!(r["masking"][0]["obstacle"], "on_the_border");
    assert_eq!(r["masked_checks"][0]["ok"], true);
}
