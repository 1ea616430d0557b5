//! `use_sim_time`: the node takes its clock from `/clock` (domain 85). A cell publisher runs a
//! simulated clock from 1000 s at the wall's rate; frames and joint states carry sim stamps;
//! every trajectory argus publishes is stamped on the simulated clock, and with no `/clock`
//! yet it publishes nothing.

mod common;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration as StdDuration, Instant};

use argus_ros2::image_msg::{compressed_png, image_from_rgb};
use argus_ros2::joint_state::{joint_state, seconds, stamp};
use argus_ros2::msgs::*;
use argus_ros2::node::{CameraTopics, DdsConfig, NodeCore, run};
use argus_scenarios::run::FrameRenderer;

const DOMAIN: u16 = 85;
const SIM0: f64 = 1000.0;

#[test]
fn with_use_sim_time_the_node_runs_on_the_clock_topic() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cells/walk_in.toml");
    let loaded = argus_scenarios::load(&path).unwrap();
    let plan = loaded.scenario.plan.clone().unwrap();
    let core = NodeCore::new(common::cell::parts(&loaded), common::cell::settings()).unwrap();
    let dds = DdsConfig {
        domain: DOMAIN,
        node: "argus".into(),
        namespace: "/".into(),
        joint_states: "/joint_states".into(),
        trajectory: "/trajectory".into(),
        cameras: vec![
            CameraTopics {
                image: "/cam0/image_raw".into(),
                compressed: false,
                camera_info: None,
                stream: argus_checker::camera::ImageStream::Raw,
            },
            CameraTopics {
                image: "/cam1/image_raw/compressed".into(),
                compressed: true,
                camera_info: None,
                stream: argus_checker::camera::ImageStream::Raw,
            },
        ],
        use_sim_time: true,
        overlays: false,
        // Reliable sensor readers here (the publisher's writers are reliable); the process
        // test uses the default best-effort ones.
        sensor_reliable: true,
        history_depth: 4,
        camera_names: vec!["cam0".into(), "cam1".into()],
    };
    let shutdown = Arc::new(AtomicBool::new(false));
    let flag = shutdown.clone();
    let node_thread = std::thread::spawn(move || run(core, &dds, &flag, &mut |_| {}));
    let mut node = common::cell::spinning_node(DOMAIN, "sim_cell");
    let image0 = common::cell::writer::<Image>(&mut node, "/cam0/image_raw");
    let image1 = common::cell::writer::<CompressedImage>(&mut node, "/cam1/image_raw/compressed");
    let joints = common::cell::writer::<JointState>(&mut node, "/joint_states");
    let clock = common::cell::writer::<Clock>(&mut node, "/clock");
    let trajectories = common::cell::reader::<JointTrajectory>(&mut node, "/trajectory");
    let robot = loaded.checker.robot();
    let start = plan.start.to_vec();
    let mut renderer = FrameRenderer::new(&loaded);
    let wall0 = Instant::now();
    let sim = |w: &Instant| SIM0 + w.elapsed().as_secs_f64();
    let (mut next_frame, mut next_joint, mut frame) = (0.0, 0.0, 0usize);
    let mut stamps = Vec::new();
    // Frames and joint states without a /clock for a second: nothing is decided.
    while wall0.elapsed() < StdDuration::from_secs(8) && stamps.len() < 20 {
        let el = wall0.elapsed().as_secs_f64();
        let now = sim(&wall0);
        let clock_on = el > 1.0;
        if clock_on {
            clock.publish(Clock { clock: stamp(now) }).unwrap();
        }
        if el >= next_joint {
            next_joint += 0.01;
            joints.publish(joint_state(robot, now, &start)).unwrap();
        }
        if el >= next_frame {
            next_frame += 1.0 / 30.0;
            let (images, _) = renderer.frame_set(&loaded, frame, 0.0, &start);
            frame += 1;
            let header = Header::new(stamp(now), "");
            image0
                .publish(image_from_rgb(images[0].as_ref().unwrap(), header.clone()))
                .unwrap();
            image1
                .publish(compressed_png(images[1].as_ref().unwrap(), header).unwrap())
                .unwrap();
        }
        while let Ok(Some((m, _))) = trajectories.take() {
            assert!(clock_on, "a trajectory before any /clock");
            stamps.push(seconds(&m.header.stamp));
        }
        std::thread::sleep(StdDuration::from_millis(1));
    }
    shutdown.store(true, Ordering::Release);
    node_thread.join().unwrap().unwrap();
    assert!(stamps.len() >= 20, "{} trajectories", stamps.len());
    for s in &stamps {
        assert!(
            (SIM0..SIM0 + 60.0).contains(s),
            "stamp {s} is not on the simulated clock"
        );
    }
}
