//! Re-planning over time on the scenario library's dynamic scenarios: a person walking into
//! the UR5's sweep and out again, a camera going dark mid-run, a recorded sequence with a
//! camera whose frames stop, and `argus run` on the command line.

mod common;

use common::{actions, library};

use std::path::{Path, PathBuf};

use argus_planner::replan::Action;
use argus_scenarios::load::{BACKGROUND, robot_object, static_objects};
use argus_scenarios::render::render_view;
use argus_scenarios::run::{RunLog, RunOptions, obstacles_at};

fn run(name: &str) -> RunLog {
    let loaded = argus_scenarios::load(&library(name)).unwrap();
    argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap()
}

/// A library scenario run with `[checker] method` set to `method`.
fn run_with_method(name: &str, method: &str) -> RunLog {
    let tmp = tempfile::tempdir().unwrap();
    let path = common::library_edited(name, tmp.path(), |text| {
        text.replace("method = \"paper\"\n", "").replacen(
            "[checker]\n",
            &format!("[checker]\nmethod = \"{method}\"\n"),
            1,
        )
    });
    let loaded = argus_scenarios::load(&path).unwrap();
    assert_eq!(loaded.checker.config().method.as_str(), method);
    argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap()
}

#[test]
fn under_the_theta_hull_the_person_walking_in_costs_no_stop() {
    // The θ-hull, dilated in 3-D by the reach, finds the sweep free of the person at every
    // frame set (nearest approach 0.36 m, with the person walking): no stop, arrival before
    // the person even reaches the table (1.7 s), far earlier than under the paper's
    // predicate (whose pixel growth spreads over the robot's own image).
    let hull = run("person_walks_in");
    assert!(hull.truth_collision_at.is_none());
    let d = hull.truth_min_distance.expect("distances are known");
    println!(
        "θ-hull: nearest approach {d:.3} m, arrival {:?}",
        hull.arrived_at
    );
    assert!(d > 0.0);
    let arrived = hull.arrived_at.expect("reaches the goal");
    let paper = run_with_method("person_walks_in", "paper");
    let paper_arrived = paper.arrived_at.expect("reaches the goal");
    assert!(
        arrived < 1.7 && arrived < paper_arrived,
        "{arrived} vs {paper_arrived}"
    );
    assert!(
        actions(&hull)
            .iter()
            .all(|(_, a)| !matches!(a, Action::Stopped | Action::Waiting)),
        "{:?}",
        actions(&hull)
    );
}

#[test]
fn a_person_walking_into_the_sweep_is_avoided_and_the_goal_reached_after_they_leave() {
    // The paper's predicate: the re-planner must react to the person.
    let log = run_with_method("person_walks_in", "paper");
    let acts = actions(&log);
    assert!(
        log.truth_collision_at.is_none(),
        "collision at {:?}",
        log.truth_collision_at
    );
    assert!(log.truth_min_distance.is_some_and(|d| d > 0.0));
    // The person reaches the table at 1.7 s: the robot must have re-planned or stopped.
    let changed = acts
        .iter()
        .filter(|(t, a)| *t < 3.2 && matches!(a, Action::Replanned | Action::Stopped))
        .count();
    assert!(changed > 0, "{acts:?}");
    // It arrives, after the person has started to leave (3.2 s).
    let arrived = log.arrived_at.expect("reaches the goal");
    assert!(arrived > 3.2, "arrived at {arrived}");
    // The executed trajectory starts at the start and ends at the goal within the limits.
    let loaded = argus_scenarios::load(&library("person_walks_in")).unwrap();
    assert_eq!(loaded.checker.config().method, argus_checker::Method::Hull);
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let last = log.executed.q.last().unwrap();
    assert!(
        last.iter()
            .zip(&plan.goal)
            .all(|(a, b)| (a - b).abs() < 1e-6)
    );
    assert_eq!(log.executed.q[0], plan.start);
    let limits = argus_scenarios::run::joint_limits(&loaded).unwrap();
    for qd in &log.executed.qd {
        for (v, max) in qd.iter().zip(&limits.velocity) {
            assert!(v.abs() <= max * (1.0 + 1e-9), "{v} > {max}");
        }
    }
}

/// camera_fails with cam1's fault of `kind` instead of `dark`.
fn camera_fails_with(kind: &str) -> RunLog {
    let text = std::fs::read_to_string(library("camera_fails")).unwrap();
    let urdf = library("robots").parent().unwrap().join("ur5.urdf");
    let text = text
        .replace("urdf = \"../robots/ur5.urdf\"", &format!("urdf = {urdf:?}"))
        .replace("kind = \"dark\"", &format!("kind = \"{kind}\""));
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    let loaded = argus_scenarios::load(&path).unwrap();
    argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap()
}

#[test]
fn a_camera_going_dark_stops_the_robot_until_it_is_back() {
    // camera_fails runs the paper's predicate, which needs cam1 for this path.
    check_stop_and_resume(&run("camera_fails"));
    // The θ-hull keeps the path valid without cam1 (it counts as seeing an obstacle
    // everywhere; the person outside the box stays far from the sweep): the robot goes on.
    let log = run_with_method("camera_fails", "hull");
    assert!(log.truth_collision_at.is_none());
    assert!(log.arrived_at.is_some());
    let dark: Vec<Action> = log
        .events
        .iter()
        .filter(|e| !e.report.health[1].is_ok())
        .map(|e| e.report.decision.action)
        .collect();
    assert!(
        !dark.is_empty() && !dark.contains(&Action::Stopped),
        "{dark:?}"
    );
}

#[test]
fn a_frozen_camera_stops_the_robot_until_it_is_back() {
    let log = camera_fails_with("freeze");
    assert!(
        log.events
            .iter()
            .any(|e| e.report.health[1].as_str() == "frozen")
    );
    check_stop_and_resume(&log);
}

fn check_stop_and_resume(log: &RunLog) {
    assert!(log.truth_collision_at.is_none());
    let cam1_bad = |e: &argus_scenarios::run::RunEvent| !e.report.health[1].is_ok();
    // Every frame set in the fault window reports cam1, none outside it.
    for e in &log.events {
        let t = e.report.decision.t;
        assert_eq!(
            cam1_bad(e),
            (0.3..2.0).contains(&t),
            "t = {t}: {:?}",
            e.report.health
        );
    }
    // While cam1 is dark the robot comes to a stop and stays there; it resumes after.
    let during: Vec<Action> = log
        .events
        .iter()
        .filter(|e| cam1_bad(e))
        .map(|e| e.report.decision.action)
        .collect();
    assert!(during.contains(&Action::Stopped), "{during:?}");
    assert!(!during.contains(&Action::Resumed) && !during.contains(&Action::Replanned));
    let stop_t = log
        .events
        .iter()
        .find(|e| e.report.decision.action == Action::Stopped)
        .map(|e| e.report.decision.t)
        .unwrap();
    // At rest from shortly after the stop (a safe stop takes at most 0.2 s here) until 2.0 s.
    let at = |t: f64| {
        let k = log.executed.t.iter().position(|&s| s >= t).unwrap();
        log.executed.qd[k]
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
    };
    let mut t = stop_t + 0.3;
    while t < 2.0 {
        assert_eq!(at(t), 0.0, "moving at {t}");
        t += 0.05;
    }
    assert!(log.arrived_at.is_some_and(|a| a > 2.0));
}

/// Writes a recording of the person_walks_in cell with the robot standing at its start:
/// `frames` frame sets at 30 Hz; cam2's frames stop after `cam2_frames`.
fn write_recording(dir: &Path, frames: usize, cam2_frames: usize) {
    let loaded = argus_scenarios::load(&library("person_walks_in")).unwrap();
    let start = loaded.scenario.plan.as_ref().unwrap().start.clone();
    let mut csv = format!("t,{}\n", loaded.checker.robot().joint_names().join(","));
    for k in 0..frames {
        let t = k as f64 / 30.0;
        let ms = (t * 1000.0).round() as u64;
        let mut objects = static_objects(&loaded.scenario);
        objects.push(robot_object(&loaded.world, &start));
        let obstacles = obstacles_at(&loaded, t);
        objects.extend(argus_scenarios::load::obstacle_objects(&obstacles));
        for (c, cam) in loaded.checker.cameras().iter().enumerate() {
            if c == 2 && k >= cam2_frames {
                continue;
            }
            let mut img = render_view(cam, &objects, BACKGROUND);
            argus_scenarios::render::add_noise(&mut img, 1.5, (k * 8 + c) as u64);
            let folder = dir.join(cam.name());
            std::fs::create_dir_all(&folder).unwrap();
            img.save(folder.join(format!("{ms:06}.png"))).unwrap();
        }
        let q: Vec<String> = start.iter().map(|v| v.to_string()).collect();
        csv.push_str(&format!("{},{}\n", ms as f64 / 1000.0, q.join(",")));
    }
    std::fs::write(dir.join("joints.csv"), csv).unwrap();
}

fn recorded_scenario(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(library("person_walks_in")).unwrap();
    let text = text
        .replace(
            "urdf = \"../robots/ur5.urdf\"",
            &format!(
                "urdf = {:?}",
                library("robots").parent().unwrap().join("ur5.urdf")
            ),
        )
        .replace(
            "iterations = 1500",
            "iterations = 1500\nrecording = \"rec\"",
        );
    let path = dir.join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_recorded_sequence_is_played_back_and_a_camera_whose_frames_stop_is_stale() {
    let tmp = tempfile::tempdir().unwrap();
    write_recording(&tmp.path().join("rec"), 12, 6);
    let path = recorded_scenario(tmp.path());
    let loaded = argus_scenarios::load(&path).unwrap();
    let log = argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap();
    assert_eq!(log.events.len(), 12);
    assert_eq!(log.events[0].report.decision.action, Action::Resumed);
    for e in &log.events {
        let stale = e.report.health[2].as_str() == "stale";
        // cam2's last frame is 5/30 s old at frame 8 (> max_frame_age 0.1 s).
        assert_eq!(
            stale,
            e.frame >= 9,
            "frame {}: {:?}",
            e.frame,
            e.report.health
        );
        assert!(
            e.report
                .health
                .iter()
                .enumerate()
                .all(|(k, h)| k == 2 || h.is_ok())
        );
    }
    // The recorded robot stood still: the executed trajectory is the recorded one.
    assert!(log.executed.qd.iter().flatten().all(|v| *v == 0.0));
    assert_eq!(log.executed.q.len(), 12);
}

/// Plays a recording of `frames` frame sets after `edit` changed its folder.
fn play_edited(
    frames: usize,
    edit: impl FnOnce(&Path),
) -> Result<RunLog, argus_scenarios::ScenarioError> {
    let tmp = tempfile::tempdir().unwrap();
    let rec = tmp.path().join("rec");
    write_recording(&rec, frames, frames);
    edit(&rec);
    let path = recorded_scenario(tmp.path());
    let loaded = argus_scenarios::load(&path).unwrap();
    argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {})
}

/// Every frame set of `log` found camera `k`'s frame.
fn camera_always_healthy(log: &RunLog, k: usize) {
    for e in &log.events {
        assert!(
            e.report.health[k].is_ok(),
            "frame {}: {:?}",
            e.frame,
            e.report.health
        );
    }
}

/// Calls `f` on every file in `folder`.
fn each_file(folder: &Path, f: impl Fn(&Path)) {
    for entry in std::fs::read_dir(folder).unwrap() {
        f(&entry.unwrap().path());
    }
}

#[test]
fn recorded_frames_named_in_upper_case_are_read() {
    let log = play_edited(6, |rec| {
        each_file(&rec.join("cam0"), |p| {
            std::fs::rename(p, p.with_extension("PNG")).unwrap()
        })
    })
    .unwrap();
    assert_eq!(log.events.len(), 6);
    camera_always_healthy(&log, 0);
}

#[test]
fn recorded_jpeg_frames_are_read_and_notes_beside_them_ignored() {
    let log = play_edited(6, |rec| {
        each_file(&rec.join("cam1"), |p| {
            let img = image::open(p).unwrap().to_rgb8();
            let first = p.file_stem().unwrap() == "000000";
            img.save(p.with_extension(if first { "JPG" } else { "jpeg" }))
                .unwrap();
            std::fs::remove_file(p).unwrap();
        });
        std::fs::write(rec.join("cam1/notes.txt"), "lens cleaned").unwrap();
        std::fs::write(rec.join("cam1/.DS_Store"), "").unwrap();
    })
    .unwrap();
    assert_eq!(log.events.len(), 6);
    camera_always_healthy(&log, 1);
}

#[test]
fn a_recorded_frame_in_a_format_argus_does_not_read_is_an_error_naming_it() {
    let err = play_edited(2, |rec| {
        let png = rec.join("cam0/000033.png");
        std::fs::rename(&png, png.with_extension("bmp")).unwrap();
    })
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("cam0/000033.bmp") && msg.contains("frames must be PNG or JPEG"),
        "{msg}"
    );
}

#[test]
fn two_recorded_frames_of_one_capture_time_are_an_error() {
    let err = play_edited(2, |rec| {
        let png = rec.join("cam1/000033.png");
        let img = image::open(&png).unwrap().to_rgb8();
        img.save(rec.join("cam1/33.jpg")).unwrap();
    })
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("same capture time") && msg.contains("000033.png") && msg.contains("33.jpg"),
        "{msg}"
    );
}

#[test]
fn a_recorded_sequence_gets_a_report_without_ground_truth() {
    let tmp = tempfile::tempdir().unwrap();
    write_recording(&tmp.path().join("rec"), 12, 6);
    let path = recorded_scenario(tmp.path());
    let report = tmp.path().join("report");
    let o = common::argus(
        &[
            "run",
            path.to_str().unwrap(),
            "--json",
            "--report",
            report.to_str().unwrap(),
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    // --json keeps stdout one JSON document.
    let v: serde_json::Value = serde_json::from_str(&common::stdout(&o)).unwrap();
    assert_eq!(v["events"].as_array().unwrap().len(), 12);
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("recorded sequence"));
    assert!(!html.contains("distance.svg") && !report.join("distance.svg").exists());
    // Snapshots: the first frame set, the one where cam2 went stale (9), the last (11).
    for k in [0, 9, 11] {
        assert!(
            report.join(format!("frame_{k:04}.png")).is_file(),
            "frame {k}"
        );
        assert!(html.contains(&format!("id=\"frame-{k}\"")), "frame {k}");
    }
    assert!(
        html.contains("cam2: frame stale ("),
        "the stale camera is listed"
    );
}

#[test]
fn a_malformed_recording_is_an_error_naming_the_file() {
    let err = play_edited(2, |rec| {
        std::fs::write(rec.join("joints.csv"), "time,a,b\n0,1,2\n").unwrap();
    })
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("joints.csv") && msg.contains("header: the first column must be t"),
        "{msg}"
    );
}

#[test]
fn a_wrong_size_recorded_frame_is_an_error_naming_the_file() {
    let err = play_edited(2, |rec| {
        let second = rec.join("cam1/000033.png");
        assert!(second.is_file());
        image::RgbImage::new(32, 24).save(&second).unwrap();
    })
    .unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("cam1/000033.png") && msg.contains("image is 32x24, camera 'cam1' is 320x240"),
        "{msg}"
    );
}

#[test]
fn a_recording_names_its_joints_in_any_order_with_extra_ones_ignored() {
    let tmp = tempfile::tempdir().unwrap();
    let rec = tmp.path().join("rec");
    write_recording(&rec, 3, 3);
    let path = recorded_scenario(tmp.path());
    let loaded = argus_scenarios::load(&path).unwrap();
    let positional = argus_scenarios::run::read_recording(&loaded, &rec).unwrap();
    assert!(positional.ignored_joints.is_empty());
    // The same joint states, columns reversed, with a gripper joint the robot does not have.
    let text = std::fs::read_to_string(rec.join("joints.csv")).unwrap();
    let reorder = |line: &str, extra: &str| {
        let cols: Vec<&str> = line.split(',').collect();
        let mut out = vec![cols[0]];
        out.extend(cols[1..].iter().rev());
        out.push(extra);
        out.join(",")
    };
    let mut lines = text.lines();
    let mut csv = reorder(lines.next().unwrap(), "finger_joint") + "\n";
    for l in lines {
        csv += &(reorder(l, "0.04") + "\n");
    }
    std::fs::write(rec.join("joints.csv"), &csv).unwrap();
    let named = argus_scenarios::run::read_recording(&loaded, &rec).unwrap();
    assert_eq!(named.ignored_joints, vec!["finger_joint".to_string()]);
    assert_eq!(named.sets.len(), 3);
    for (a, b) in positional.sets.iter().zip(&named.sets) {
        assert_eq!(a.q, b.q);
    }
    let log = argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap();
    assert_eq!(
        log.ignored_joints,
        Some((rec.join("joints.csv"), vec!["finger_joint".to_string()]))
    );
    // argus run says so once.
    let o = common::argus(&["run", path.to_str().unwrap(), "--quiet"], tmp.path());
    let err = common::stderr(&o);
    assert_eq!(
        err.matches("not joints of the robot, ignored: finger_joint")
            .count(),
        1,
        "{err}"
    );
    // A missing joint and a joint named twice are errors naming the joint.
    let names = loaded.checker.robot().joint_names();
    let missing = csv.replacen(&format!(",{}", names[0]), ",elbow_typo", 1);
    std::fs::write(rec.join("joints.csv"), missing).unwrap();
    let msg = argus_scenarios::run::read_recording(&loaded, &rec)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains(&format!("joint '{}' is missing", names[0])),
        "{msg}"
    );
    let twice = csv.replacen(",finger_joint", &format!(",{}", names[1]), 1);
    std::fs::write(rec.join("joints.csv"), twice).unwrap();
    let msg = argus_scenarios::run::read_recording(&loaded, &rec)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains(&format!("joint '{}' named twice", names[1])),
        "{msg}"
    );
}

#[test]
fn argus_run_prints_the_event_log_and_writes_the_executed_trajectory() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("executed.csv");
    let scenario = library("camera_fails");
    let o = common::argus(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        tmp.path(),
    );
    let text = common::stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{text}{}", common::stderr(&o));
    assert!(
        text.contains("stopped") && text.contains("resumed") && text.contains("arrived"),
        "{text}"
    );
    assert!(text.contains("cam1 no contrast"), "{text}");
    assert!(text.contains("never touched an obstacle"), "{text}");
    let csv = std::fs::read_to_string(&out).unwrap();
    // Columns named by the robot's joints.
    assert!(
        csv.starts_with("t,q_shoulder_pan_joint,"),
        "{}",
        &csv[..40.min(csv.len())]
    );
    // JSON has one event per frame set with the fields the report needs.
    let o = common::argus(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--json",
            "--duration",
            "0.5",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2), "not at the goal after 0.5 s");
    let v: serde_json::Value = serde_json::from_str(&common::stdout(&o)).unwrap();
    let events = v["events"].as_array().unwrap();
    assert_eq!(events.len(), 16);
    for key in [
        "frame",
        "t",
        "action",
        "latency_s",
        "unhealthy",
        "truth_distance_m",
    ] {
        assert!(events[10].get(key).is_some(), "{key}");
    }
    assert_eq!(events[10]["unhealthy"][0]["camera"], "cam1");
    // Bad input: one line, exit 1.
    let o = common::argus(
        &["run", scenario.to_str().unwrap(), "--duration", "-1"],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(common::stderr(&o).lines().count(), 1);
    let o = common::argus(&["run", "no/such/file.toml"], tmp.path());
    assert_eq!(o.status.code(), Some(1));
}
