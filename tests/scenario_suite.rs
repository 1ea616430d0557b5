//! The scenario regression suite end to end: the whole library passes, `argus scenarios`
//! reports JSON and exit codes, and a deliberately wrong checker makes the suite fail.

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

#[test]
fn the_whole_library_passes_without_false_negatives() {
    let files = scenario_files();
    assert!(files.len() >= 8, "library has {} scenarios", files.len());
    for f in files {
        let loaded = argus_scenarios::load(&f).unwrap();
        let r = run_scenario(&loaded, 100, 100).unwrap();
        assert_eq!(r.samples, 100);
        assert_eq!(
            r.false_negatives, 0,
            "{}: false negatives at {:?}",
            r.name, r.false_negative_configs
        );
        let failed: Vec<_> = r.checks.iter().filter(|c| !c.ok).collect();
        assert!(
            failed.is_empty(),
            "{}: failed expectations {failed:?}",
            r.name
        );
        assert!(r.passed());
        assert!((0.0..=1.0).contains(&r.false_positive_rate));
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
fn a_checker_without_pseudo_obstacles_fails_the_suite() {
    for name in ["figure3", "figure5"] {
        let loaded = argus_scenarios::load(&library().join(name).join("scenario.toml")).unwrap();
        let checker = &loaded.checker;
        let hook = |scene: &mut argus_checker::Scene| {
            for (k, cam) in scene.cameras.iter_mut().enumerate() {
                let (w, h) = (cam.foreground.width(), cam.foreground.height());
                *cam = SceneCamera::new(
                    cam.foreground.clone(),
                    cam.robot.clone(),
                    Mask::new(w, h),
                    checker.unseen(k),
                );
            }
        };
        let r = run_scenario_with(&loaded, 100, 100, &hook).unwrap();
        assert!(r.false_negatives > 0, "{name}: {r:?}");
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
