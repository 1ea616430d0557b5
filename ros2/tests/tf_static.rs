//! Camera poses from `/tf_static` over DDS (domain 84): transforms broadcast before argus
//! listens arrive (transient-local), chains through a mount frame compose to the published
//! pose, and a frame nobody publishes is a timeout naming it.

mod common;

use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use argus_ros2::msgs::TfMessage;
use argus_ros2::node::{TfWait, TfWaitError, wait_for_static_transforms};
use common::cell::tf_static_writer;
use common::messages::static_transforms;
use nalgebra::{Isometry3, Vector3};
use ros2_client::{Context, ContextOptions, NodeName, NodeOptions};

const DOMAIN: u16 = 84;

#[test]
fn camera_poses_come_from_static_transforms_published_before_argus_listens() {
    let ctx = Context::with_options(ContextOptions::new().domain_id(DOMAIN)).unwrap();
    let mut node = ctx
        .new_node(
            NodeName::new("/", "broadcaster").unwrap(),
            NodeOptions::new(),
        )
        .unwrap();
    let spinner = node.spinner().unwrap();
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    let cam0 = Isometry3::new(Vector3::new(1.75, 1.75, 2.6), Vector3::new(2.2, -0.3, 0.9));
    let cam1 = Isometry3::new(
        Vector3::new(-1.75, 1.75, 2.6),
        Vector3::new(-2.0, 0.5, -0.7),
    );
    // Two broadcasters' worth, each message with the whole chain of its camera.
    let writer = tf_static_writer(&mut node);
    let mut transforms = static_transforms("world", "cam0_optical", cam0);
    transforms.extend(static_transforms("/world", "/cam1_optical", cam1));
    writer.publish(TfMessage { transforms }).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let wait = TfWait {
        domain: DOMAIN,
        world: "world".into(),
        frames: vec!["cam1_optical".into(), "cam0_optical".into()],
        timeout: Duration::from_secs(20),
    };
    let mut lines = Vec::new();
    let stop = AtomicBool::new(false);
    let poses = wait_for_static_transforms(&wait, &stop, &mut |l| lines.push(l.to_string()))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(lines.is_empty(), "{lines:?}");
    for (found, want) in poses.iter().zip([cam1, cam0]) {
        let d = want.inverse() * found.pose;
        assert!(d.translation.vector.norm() < 1e-9, "{d}");
        assert!(d.rotation.angle() < 1e-9, "{d}");
    }
    assert_eq!(
        poses[1].chain,
        ["cam0_optical", "cam0_optical_mount", "world"]
    );
    // A frame nobody publishes: a timeout naming it and where its chain ends.
    let lost = TfWait {
        frames: vec!["cam0_optical".into(), "cam2_optical".into()],
        timeout: Duration::from_millis(600),
        ..wait
    };
    let started = Instant::now();
    let e = wait_for_static_transforms(&lost, &stop, &mut |_| {}).unwrap_err();
    assert!(started.elapsed() < Duration::from_secs(5));
    assert!(
        matches!(e, TfWaitError::Timeout { ref missing, .. } if missing.len() == 1),
        "{e}"
    );
    let line = e.to_string();
    assert!(
        line.contains("cam2_optical") && !line.contains("cam0_optical:"),
        "{line}"
    );
}
