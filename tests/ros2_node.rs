//! `argus ros2` in a cell over real DDS (domain 88, loopback): this test is the cell. It
//! streams rendered frames of `ros2/tests/cells/walk_in.toml` (two cameras at 160x120, one raw
//! `sensor_msgs/Image` with its `camera_info`, one PNG `CompressedImage`), publishes joint
//! states of a simulated arm under `joint_trajectory_controller` (newest trajectory from its
//! stamp, quintic interpolation, 5 ms lag) and plays the trajectories argus publishes. It
//! checks: argus drives the arm to a goal given as the person walks into the sweep; the
//! ground truth is never touched; bad messages are one log line each and argus keeps going; a
//! camera that stops publishing stops the arm; killing argus mid-motion leaves the arm at rest
//! on its last trajectory. The node's copy of the cell leaves camera 1's pose out: argus reads
//! it from `/tf_static`, which this test broadcasts (through a mount frame) before argus
//! starts, along with the robot's base, which argus checks against the cell.

#[path = "../ros2/tests/common/mod.rs"]
mod node_common;
mod ros2_cell;

use argus_ros2::joint_state::{joint_state, stamp};
use argus_ros2::msgs::*;
use argus_ros2::node::wall_seconds;
use argus_scenarios::load;
use argus_scenarios::run::{joint_limits, run_section};
use node_common::cell::{spinning_node, tf_static_writer};
use node_common::messages::{static_transforms, transform};
use ros2_cell::{Argus, Cell, LAG, Topics, cell_path, cell_with_camera1_on_tf};

const DOMAIN: u16 = 88;

#[test]
fn argus_drives_a_simulated_arm_over_dds_and_stops_it_when_it_must() {
    let loaded = load(&cell_path()).unwrap();
    let plan = loaded.scenario.plan.clone().unwrap();
    let (start, goal) = (plan.start.to_vec(), plan.goal.to_vec());
    let stop = joint_limits(&loaded).unwrap().stopping_time();
    let safety = loaded.scenario.safety.unwrap();
    let period = 1.0 / run_section(&loaded).frame_rate;
    let mut node = spinning_node(DOMAIN, "cell_sim");
    let cam1 = *loaded.checker.cameras()[1].world_from_optical();
    let tf = tf_static_writer(&mut node, "/tf_static");
    // The robot's base on /tf_static too, where the cell puts it: argus checks it.
    let mut transforms = static_transforms("world", "cam1_optical", cam1);
    transforms.push(transform(
        "world",
        "base_link",
        *loaded.checker.robot().base(),
    ));
    tf.publish(TfMessage { transforms }).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let argus = Argus::start(&cell_with_camera1_on_tf(dir.path()), DOMAIN);
    let mut cell = Cell::new(&loaded, &mut node, &Topics::plain(), &start);
    cell.wait_for_argus(&argus, 60.0);
    // A calibration that disagrees, then agrees again; a frame argus cannot read.
    cell.fx_scale = 1.1;
    cell.next_info = wall_seconds();
    cell.run_until(0.3);
    cell.fx_scale = 1.0;
    cell.next_info = wall_seconds();
    cell.run_until(0.8);
    let bad = Image {
        header: Header::new(stamp(wall_seconds()), ""),
        height: 120,
        width: 160,
        encoding: "yuv422".into(),
        is_bigendian: 0,
        step: 320,
        data: vec![0; 320 * 120],
    };
    cell.image0.publish(bad).unwrap();
    let mut nan = joint_state(loaded.checker.robot(), wall_seconds(), &start);
    nan.position[2] = f64::NAN;
    cell.joints.publish(nan).unwrap();
    cell.run_until(1.2);
    // The goal as the person walks into the sweep (it stands there from 1.7 s to 3.2 s).
    let arrived = cell.drive_to(&goal, 12.0);
    let actions: std::collections::BTreeSet<&str> =
        cell.decisions.iter().map(|(_, a)| a.as_str()).collect();
    println!("arrived at {arrived:.2} s; decisions {actions:?}");
    assert!(
        actions.contains("stopped") || actions.contains("replanned") || actions.contains("waiting"),
        "{actions:?}"
    );
    assert!(cell.min_clearance > 0.0, "the arm touched the person");
    // Back to the start; camera 1 stops publishing while the arm moves.
    let t = wall_seconds() - cell.t0;
    cell.send_goal(&start);
    cell.run_until(t + 0.4);
    assert!(cell.speed() > 0.05, "the arm must be moving back");
    cell.cam1_on = false;
    let lost = wall_seconds() - cell.t0;
    // The decision within a frame period plus max_frame_age, then the stop itself.
    let rest_by = lost + period + safety.max_frame_age + safety.latency + 1.25 * stop + LAG + 0.05;
    cell.run_until(rest_by);
    assert!(
        cell.speed() < 1e-9,
        "camera 1 lost at {lost:.2} s, the arm still moves at {rest_by:.2} s"
    );
    assert!(!cell.at(&start), "it stopped on the way");
    // Camera 1 back: the arm goes on; argus is killed mid-motion.
    cell.cam1_on = true;
    let t = wall_seconds() - cell.t0;
    let mut moving = false;
    while !moving {
        assert!(
            wall_seconds() - cell.t0 < t + 5.0,
            "the arm never moved again"
        );
        let t = wall_seconds() - cell.t0;
        cell.run_until(t + 0.05);
        moving = cell.speed() > 0.05;
    }
    let log = argus.log();
    drop(argus);
    let killed = wall_seconds() - cell.t0;
    let rest_by = killed + safety.latency + period + 0.01 + 1.25 * stop + LAG;
    cell.run_until(rest_by + 0.1);
    assert!(cell.speed() < 1e-9, "the arm still moves after argus died");
    assert!(cell.min_clearance > 0.0);
    let late = log.iter().filter(|l| l.contains("late")).count();
    let gaps = log
        .iter()
        .filter(|l| l.contains("after the previous one"))
        .count();
    println!(
        "{} trajectories received, {} decisions, {late} late decisions, {gaps} late frame sets",
        cell.received,
        cell.decisions.len()
    );
    // Bad messages: one line each, and argus went on.
    let has = |s: &str| log.iter().any(|l| l.contains(s));
    assert!(
        has("camera 'cam1': pose from /tf_static (cam1_optical → cam1_optical_mount → world)"),
        "{log:?}"
    );
    assert!(
        has("the robot's base on /tf_static agrees with the cell's: 'base_link' (0.0 mm, 0.00°)"),
        "{log:?}"
    );
    assert!(has("camera_info disagrees with the cell: fx"), "{log:?}");
    assert!(has("agrees with the cell again"), "{log:?}");
    assert!(has("image encoding 'yuv422' is not read"), "{log:?}");
    assert!(has("joint state"), "{log:?}");
    assert!(
        cell.camera_notes.iter().any(|n| n.contains("cam1")),
        "camera 1's loss in /diagnostics: {:?}",
        cell.camera_notes
    );
}

#[test]
fn a_robot_base_on_tf_static_where_the_cell_does_not_put_it_is_refused() {
    const DOMAIN: u16 = 81;
    let loaded = load(&cell_path()).unwrap();
    let mut node = spinning_node(DOMAIN, "broadcaster");
    let tf = tf_static_writer(&mut node, "/tf_static");
    let cam1 = *loaded.checker.cameras()[1].world_from_optical();
    let mut transforms = static_transforms("world", "cam1_optical", cam1);
    let moved = nalgebra::Isometry3::translation(0.0, 0.02, 0.0) * loaded.checker.robot().base();
    transforms.push(transform("world", "base_link", moved));
    tf.publish(TfMessage { transforms }).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_argus"))
        .args([
            "ros2",
            cell_with_camera1_on_tf(dir.path()).to_str().unwrap(),
        ])
        .args([
            "--domain",
            &DOMAIN.to_string(),
            "--duration",
            "30",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("link 'base_link' 20.0 mm and 0.00°") && err.contains("different worlds"),
        "{err}"
    );
}
