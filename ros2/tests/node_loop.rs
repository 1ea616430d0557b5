//! The node's loop without DDS, on the library's `person_walks_in` cell: rendered frames and
//! joint states of a simulated arm under `joint_trajectory_controller` go in, the arm plays
//! the trajectories the node publishes (5 ms late). Given its goal as the person walks into
//! the sweep, the arm reaches it after the person has left, never touches the ground truth, every trajectory comes to rest within the
//! horizon its frame set certifies, and an arm whose node dies stops on its last trajectory.

mod common;

use std::path::Path;

use argus_ros2::joint_state::joint_state;
use argus_ros2::node::{NodeCore, NodeSettings, Output, Recorder};
use argus_scenarios::run::{
    FrameRenderer, RunOptions, clearance_at, joint_limits, replan_parameters,
};
use argus_scenarios::{LoadedScenario, load};
use common::sim_arm::SimArm;

const LAG: f64 = 0.005;
const JOINT_RATE: f64 = 100.0;
const TICK: f64 = 0.001;

fn cell() -> LoadedScenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios/library/person_walks_in/scenario.toml");
    load(&path).unwrap()
}

fn node(loaded: &LoadedScenario) -> NodeCore {
    node_with(loaded, false)
}

fn node_with(loaded: &LoadedScenario, overlays: bool) -> NodeCore {
    let settings = NodeSettings {
        overlays,
        ..common::cell::settings()
    };
    NodeCore::new(common::cell::parts(loaded), settings).unwrap()
}

/// What one run saw.
#[derive(Default)]
struct Seen {
    trajectories: usize,
    actions: Vec<String>,
    min_clearance: f64,
    logs: Vec<String>,
    /// Per trajectory: (sent at, comes to rest at, ends at rest).
    rests: Vec<(f64, f64, bool)>,
    /// Per overlay: camera and picture size.
    overlays: Vec<(usize, (u32, u32))>,
}

/// Runs the loop from 0 to `until` (the node alive until `kill`), returning the arm.
fn run(
    loaded: &LoadedScenario,
    until: f64,
    kill: f64,
    goal_at: f64,
    record: Option<&Path>,
    capture_at: Option<f64>,
) -> (SimArm, Seen) {
    run_with(loaded, until, kill, goal_at, record, capture_at, false)
}

fn run_with(
    loaded: &LoadedScenario,
    until: f64,
    kill: f64,
    goal_at: f64,
    record: Option<&Path>,
    capture_at: Option<f64>,
    overlays: bool,
) -> (SimArm, Seen) {
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let robot = loaded.checker.robot();
    let mut node = node_with(loaded, overlays);
    if let Some(dir) = record {
        let cameras: Vec<String> = loaded
            .scenario
            .camera_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        let names = node.joint_names().to_vec();
        node.record(Recorder::new(dir, &cameras, &names).unwrap());
    }
    let mut arm = SimArm::new(&plan.start.to_vec(), LAG);
    let mut renderer = FrameRenderer::new(loaded);
    let period = 1.0 / argus_scenarios::run::run_section(loaded).frame_rate;
    let mut seen = Seen {
        min_clearance: f64::INFINITY,
        ..Seen::default()
    };
    let goal = joint_state(robot, goal_at, &plan.goal.to_vec());
    let mut goal_sent = false;
    let (mut next_joint, mut next_frame, mut frame) = (0.0, 0.0, 0usize);
    let steps = (until / TICK).round() as usize;
    for i in 0..=steps {
        let t = i as f64 * TICK;
        let (q, _) = arm.state(t);
        if i % 10 == 0 {
            seen.min_clearance = seen.min_clearance.min(clearance_at(loaded, &q, t));
        }
        let mut out = Vec::new();
        let alive = t < kill;
        if !goal_sent && t >= goal_at {
            goal_sent = true;
            out.extend(node.on_goal(&goal, t));
        }
        if capture_at.is_some_and(|c| (t - c).abs() < TICK / 2.0) {
            out.extend(node.on_capture_reference());
        }
        if t + 1e-9 >= next_joint {
            next_joint += 1.0 / JOINT_RATE;
            if alive {
                out.extend(node.on_joint_state(&joint_state(robot, t, &q), t));
            }
        }
        if t + 1e-9 >= next_frame {
            next_frame += period;
            let (images, stamps) = renderer.frame_set(loaded, frame, t, &q);
            frame += 1;
            if alive {
                for (k, (img, stamp)) in images.into_iter().zip(stamps).enumerate() {
                    if let Some(img) = img {
                        out.extend(node.on_frame(k, stamp, img, t));
                    }
                }
            }
        }
        if alive {
            out.extend(node.poll(t, &|| t));
            out.extend(node.after_publish());
        }
        if i == steps && alive {
            out.extend(node.shutdown(t));
            out.extend(node.finish_recording());
        }
        for o in out {
            match o {
                Output::Overlay { camera, image, .. } => {
                    seen.overlays.push((camera, image.dimensions()))
                }
                Output::Trajectory(c) => {
                    seen.trajectories += 1;
                    let last = c.message.points.last().unwrap();
                    let at_rest = last.velocities.iter().all(|v| *v == 0.0);
                    seen.rests.push((t, c.rest_at, at_rest));
                    arm.receive(c.message, t);
                }
                Output::Diagnostics(d) => {
                    let decision = d.status.last().unwrap();
                    seen.actions.push(decision.message.clone());
                }
                Output::Log(l) => seen.logs.push(l),
            }
        }
    }
    (arm, seen)
}

#[test]
fn the_arm_reaches_the_goal_around_the_person_and_every_trajectory_ends_at_rest_in_its_horizon() {
    let loaded = cell();
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let (config, safety) = replan_parameters(&loaded, &RunOptions::default());
    let stop = joint_limits(&loaded).unwrap().stopping_time();
    let (arm, seen) = run(&loaded, 9.0, f64::INFINITY, 1.2, None, None);
    println!(
        "{} trajectories, min clearance {:.3} m, actions {:?}",
        seen.trajectories,
        seen.min_clearance,
        seen.actions
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
    );
    for l in seen.logs.iter().take(10) {
        println!("log: {l}");
    }
    assert!(seen.trajectories > 100, "one per frame set");
    assert!(seen.min_clearance > 0.0, "the arm touched the truth");
    // Stopped or re-planned while the person stood in the sweep.
    assert!(
        seen.actions
            .iter()
            .any(|a| a == "stopped" || a == "replanned" || a == "waiting"),
        "{:?}",
        seen.actions
    );
    let (q, v) = arm.state(9.0);
    let goal = plan.goal.to_vec();
    let off = argus_planner::space::euclidean(&q, &goal);
    assert!(
        off < 1e-3 && v.iter().all(|x| x.abs() < 1e-9),
        "not at the goal: {off}"
    );
    // Dead-man: every trajectory is at rest at its end, within latency + period + stop of
    // when it was sent (its frame set is older still).
    let horizon = config.latency + safety.frame_period + 0.01 + stop * 1.25 + 1e-6;
    for (sent, rest, at_rest) in &seen.rests {
        assert!(at_rest, "trajectory sent at {sent} does not end at rest");
        assert!(
            rest - sent <= horizon,
            "trajectory sent at {sent} rests at {rest}, past {horizon} s"
        );
    }
}

#[test]
fn a_creep_is_over_before_the_soonest_next_frame_set() {
    let loaded = cell();
    let period = common::cell::parts(&loaded).safety.frame_period;
    for jitter in [0.0, 0.01] {
        let settings = NodeSettings {
            frame_jitter: jitter,
            ..common::cell::settings()
        };
        let core = NodeCore::new(common::cell::parts(&loaded), settings).unwrap();
        assert!((core.frame_period() - (period + jitter)).abs() < 1e-12);
        let creep = core.creep_window().unwrap();
        assert!((creep - (period - jitter)).abs() < 1e-12, "{creep}");
    }
    // A jitter as long as the period leaves the grown period (braked by the next set).
    let settings = NodeSettings {
        frame_jitter: period,
        ..common::cell::settings()
    };
    let core = NodeCore::new(common::cell::parts(&loaded), settings).unwrap();
    assert_eq!(core.creep_window(), Some(core.frame_period()));
}

#[test]
fn an_arm_whose_node_dies_stops_on_its_last_trajectory() {
    let loaded = cell();
    let (config, safety) = replan_parameters(&loaded, &RunOptions::default());
    let stop = joint_limits(&loaded).unwrap().stopping_time();
    let kill = 0.6;
    let (arm, seen) = run(&loaded, 2.0, kill, 0.0, None, None);
    let (_, v_kill) = arm.state(kill);
    assert!(
        v_kill.iter().any(|v| v.abs() > 0.05),
        "the arm must be moving when the node dies"
    );
    let rest_by = kill + config.latency + safety.frame_period + 0.01 + 1.25 * stop + LAG;
    let (q_rest, v_rest) = arm.state(rest_by);
    assert!(v_rest.iter().all(|v| v.abs() < 1e-9), "{v_rest:?}");
    let (q_end, _) = arm.state(2.0);
    assert_eq!(q_rest, q_end, "the arm stays where it stopped");
    assert!(seen.min_clearance > 0.0);
}

#[test]
fn what_the_node_decided_on_plays_back_with_argus_run() {
    let mut loaded = cell();
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("shift");
    let (_, seen) = run(&loaded, 1.5, f64::INFINITY, 0.1, Some(&rec), None);
    let decided = seen.actions.len();
    assert!(decided > 30, "{decided}");
    let goals = std::fs::read_to_string(rec.join("goals.toml")).unwrap();
    assert!(goals.starts_with("[[goal]]\nt = "), "{goals}");
    // The recording as a scenario's [run] recording: one frame set per decision.
    let mut section = argus_scenarios::run::run_section(&loaded);
    section.recording = Some(rec.to_str().unwrap().to_string());
    loaded.scenario.run = Some(section);
    let recording = argus_scenarios::run::read_recording(&loaded, &rec).unwrap();
    assert_eq!(recording.sets.len(), decided);
    assert!(
        recording
            .sets
            .iter()
            .all(|s| s.frames.iter().all(|f| f.is_some())),
        "every camera's frame is in every recorded set"
    );
    let log = argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap();
    assert_eq!(log.events.len(), decided);
}

#[test]
fn a_reference_captured_from_the_streams_replaces_a_wrong_one() {
    let mut loaded = cell();
    // A capture is asked for only while no person is in the cell.
    loaded.scenario.obstacle.clear();
    loaded.scenario.keyframe.clear();
    // References of another cell: every pixel differs, nothing is vouched free.
    for k in 0..loaded.checker.cameras().len() {
        let c = &loaded.checker.cameras()[k];
        let grey = image::RgbImage::from_pixel(c.width(), c.height(), image::Rgb([7, 7, 7]));
        loaded.checker.set_reference(k, &[grey]).unwrap();
    }
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let goal = plan.goal.to_vec();
    let (arm, seen) = run(&loaded, 1.0, f64::INFINITY, 0.0, None, None);
    assert!(!seen.actions.iter().any(|a| a == "kept" || a == "arrived"));
    let (q, _) = arm.state(1.0);
    assert_eq!(
        q,
        plan.start.to_vec(),
        "the arm must not move on wrong references"
    );
    // Captured (the arm at rest: its own pixels keep the arm, conservative), then it goes.
    let (arm, seen) = run(&loaded, 6.0, f64::INFINITY, 0.0, None, Some(0.05));
    assert!(
        seen.logs
            .iter()
            .any(|l| l.contains("reference captured from")),
        "{:?}",
        seen.logs
    );
    assert!(seen.min_clearance > 0.0);
    let (q, _) = arm.state(6.0);
    let off = argus_planner::space::euclidean(&q, &goal);
    assert!(
        off < 1e-3,
        "not at the goal after the capture: {off}; {:?} {:?}",
        seen.logs,
        seen.actions
            .iter()
            .collect::<std::collections::BTreeSet<_>>()
    );
}

#[test]
fn goals_by_name_come_from_the_srdf() {
    let loaded = cell();
    let mut node = node(&loaded);
    let robot = loaded.checker.robot();
    let names = robot.joint_names();
    let state = |name: &str, joints: &[&str]| {
        let mut x = format!("<group_state name=\"{name}\" group=\"arm\">");
        for j in joints {
            x += &format!("<joint name=\"{j}\" value=\"0.1\"/>");
        }
        x + "</group_state>"
    };
    let xml = format!(
        "<robot name=\"ur5\">{}{}</robot>",
        state("up", &names),
        state("half", &names[..3])
    );
    let srdf = argus_checker::robot::Srdf::parse(&xml, Path::new("ur5.srdf")).unwrap();
    node.named_states(srdf);
    let line = |out: Vec<Output>| match out.as_slice() {
        [Output::Log(l)] => l.clone(),
        o => panic!("{o:?}"),
    };
    assert!(line(node.on_named_goal("up", 0.0)).starts_with("goal accepted: [0.1, 0.1"));
    assert!(line(node.on_named_goal("nope", 0.0)).contains("no such group state"));
    let half = line(node.on_named_goal("half", 0.0));
    assert!(half.starts_with("goal: "), "{half}");
}

#[test]
fn each_camera_gets_its_overlay_after_every_frame_set_when_asked() {
    let loaded = cell();
    let (_, seen) = run_with(&loaded, 0.5, f64::INFINITY, 0.0, None, None, true);
    let cams = loaded.checker.cameras();
    let sets = seen.actions.len();
    assert!(sets > 5);
    assert_eq!(seen.overlays.len(), sets * cams.len());
    for (k, size) in &seen.overlays {
        assert_eq!(*size, (cams[*k].width(), cams[*k].height()));
    }
    let (_, plain) = run(&loaded, 0.2, f64::INFINITY, 0.0, None, None);
    assert!(plain.overlays.is_empty());
}

#[test]
fn a_stop_request_holds_the_arm_until_resumed_and_wrong_frames_are_one_line() {
    let loaded = cell();
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let robot = loaded.checker.robot();
    let mut node = node(&loaded);
    let mut arm = SimArm::new(&plan.start.to_vec(), LAG);
    let mut renderer = FrameRenderer::new(&loaded);
    let goal = plan.goal.to_vec();
    node.on_goal(&joint_state(robot, 0.0, &goal), 0.0);
    let period = 1.0 / 30.0;
    let mut frame = 0usize;
    let mut step = |node: &mut NodeCore, arm: &mut SimArm, t: f64| {
        let (q, _) = arm.state(t);
        let mut out = node.on_joint_state(&joint_state(robot, t, &q), t);
        let (images, stamps) = renderer.frame_set(&loaded, frame, t, &q);
        frame += 1;
        for (k, (img, s)) in images.into_iter().zip(stamps).enumerate() {
            out.extend(node.on_frame(k, s, img.unwrap(), t));
        }
        let (q1, _) = arm.state(t + 0.001);
        out.extend(node.on_joint_state(&joint_state(robot, t + 0.001, &q1), t + 0.001));
        out.extend(node.poll(t + 0.002, &|| t + 0.002));
        out.extend(node.after_publish());
        for o in &out {
            if let Output::Trajectory(c) = o {
                arm.receive(c.message.clone(), t + 0.002);
            }
        }
        out
    };
    let mut t = 0.0;
    let mut said = Vec::new();
    while t < 0.4 {
        for o in step(&mut node, &mut arm, t) {
            match o {
                Output::Log(l) => said.push(l),
                Output::Diagnostics(d) => said.push(d.status.last().unwrap().message.clone()),
                _ => {}
            }
        }
        t += period;
    }
    let speed = |arm: &SimArm, t: f64| arm.state(t).1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(speed(&arm, t) > 0.05, "moving before the stop: {said:?}");
    let out = node.on_stop(t);
    assert!(node.held());
    for o in out {
        if let Output::Trajectory(c) = o {
            assert!(
                c.message
                    .points
                    .last()
                    .unwrap()
                    .velocities
                    .iter()
                    .all(|v| *v == 0.0)
            );
            arm.receive(c.message, t);
        }
    }
    let stop = joint_limits(&loaded).unwrap().stopping_time();
    let held_from = t + 1.25 * stop + LAG;
    while t < held_from + 0.5 {
        step(&mut node, &mut arm, t);
        t += period;
    }
    assert!(speed(&arm, t) < 1e-9, "held at rest");
    let (q_held, _) = arm.state(t);
    node.on_resume();
    assert!(!node.held());
    while t < held_from + 1.5 {
        step(&mut node, &mut arm, t);
        t += period;
    }
    assert_ne!(arm.state(t).0, q_held, "moving again after resume");
    // A frame of the wrong size: one line, and the camera keeps its previous frame.
    let out = node.on_frame(0, t, image::RgbImage::new(10, 10), t);
    match out.as_slice() {
        [Output::Log(l)] => assert!(l.contains("image is 10x10"), "{l}"),
        o => panic!("{o:?}"),
    }
}

#[test]
fn an_arm_off_its_published_motion_is_held_where_it_is() {
    let loaded = cell();
    // The loop with an arm that follows exactly, then a joint state 0.05 rad off one joint.
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let robot = loaded.checker.robot();
    let mut node = node(&loaded);
    let mut renderer = FrameRenderer::new(&loaded);
    let start = plan.start.to_vec();
    node.on_goal(&joint_state(robot, 0.0, &plan.goal.to_vec()), 0.0);
    let mut published: Option<argus_ros2::trajectory::Commanded> = None;
    // The arm follows what was published exactly.
    let at = |p: &Option<argus_ros2::trajectory::Commanded>, t: f64| {
        p.as_ref()
            .map_or(start.clone(), |c| common::sim_arm::sample(&c.message, t).0)
    };
    for f in 0..6 {
        let t = f as f64 / 30.0;
        node.on_joint_state(&joint_state(robot, t, &at(&published, t)), t);
        let (images, stamps) = renderer.frame_set(&loaded, f, t, &at(&published, t));
        for (k, (img, s)) in images.into_iter().zip(stamps).enumerate() {
            node.on_frame(k, s, img.unwrap(), t);
        }
        let t1 = t + 0.001;
        node.on_joint_state(&joint_state(robot, t1, &at(&published, t1)), t1);
        for o in node.poll(t + 0.002, &|| t + 0.002) {
            if let Output::Trajectory(c) = o {
                published = Some(c);
            }
        }
    }
    let t = 0.2;
    let mut q = at(&published, t);
    q[0] += 0.05;
    let out = node.on_joint_state(&joint_state(robot, t, &q), t);
    let held = out.iter().find_map(|o| match o {
        Output::Trajectory(c) => Some(c.clone()),
        _ => None,
    });
    assert!(
        out.iter()
            .any(|o| matches!(o, Output::Log(l) if l.contains("holding it where it is"))),
        "{out:?}"
    );
    let held = held.expect("a hold trajectory");
    assert_eq!(held.message.points.len(), 1);
    assert_eq!(held.message.points[0].positions, q);
    assert!(held.message.points[0].velocities.iter().all(|v| *v == 0.0));
}
