//! Camera poses from `/tf_static` over DDS (domain 84): transforms broadcast before argus
//! listens arrive (transient-local), chains through a mount frame compose to the published
//! pose, a frame nobody publishes is a timeout naming it, and a correction that comes just
//! after a frame was first placed is the pose used; a shutdown ends the wait.

mod common;

use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use argus_ros2::msgs::TfMessage;
use argus_ros2::node::{TfWait, TfWaitError, wait_for_static_transforms};
use common::cell::{spinning_node, tf_static_writer};
use common::messages::static_transforms;
use nalgebra::{Isometry3, Vector3};

const DOMAIN: u16 = 84;

#[test]
fn camera_poses_come_from_static_transforms_published_before_argus_listens() {
    let mut node = spinning_node(DOMAIN, "broadcaster");
    let cam0 = Isometry3::new(Vector3::new(1.75, 1.75, 2.6), Vector3::new(2.2, -0.3, 0.9));
    let cam1 = Isometry3::new(
        Vector3::new(-1.75, 1.75, 2.6),
        Vector3::new(-2.0, 0.5, -0.7),
    );
    // Two broadcasters' worth, each message with the whole chain of its camera.
    let writer = tf_static_writer(&mut node, "/tf_static");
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
        .unwrap_or_else(|e| panic!("{e}"))
        .poses;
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
    // A pose, then 120 ms later its correction, both after argus listens: the correction.
    let broadcaster = tf_static_writer(&mut node, "/tf_static");
    let wait = TfWait {
        frames: vec!["cam3_optical".into()],
        ..lost
    };
    let listening = std::thread::spawn(move || {
        let mut lines = Vec::new();
        let stop = AtomicBool::new(false);
        let poses = wait_for_static_transforms(&wait, &stop, &mut |l| lines.push(l.to_string()));
        (poses, lines)
    });
    let started = Instant::now();
    while broadcaster.get_subscription_count(&node) == 0 {
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "argus never listened"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    // Past discovery, so that the first pose is read before the second is sent.
    std::thread::sleep(Duration::from_millis(300));
    let wrong = Isometry3::translation(0.3, 0.0, 0.0) * cam0;
    for pose in [wrong, cam0] {
        broadcaster
            .publish(TfMessage {
                transforms: static_transforms("world", "cam3_optical", pose),
            })
            .unwrap();
        std::thread::sleep(Duration::from_millis(120));
    }
    let (poses, lines) = listening.join().unwrap();
    let found = poses.unwrap_or_else(|e| panic!("{e}")).poses[0].pose;
    let d = cam0.inverse() * found;
    assert!(
        d.translation.vector.norm() < 1e-9,
        "the first word was used: {d}"
    );
    assert!(lines.iter().any(|l| l.contains("replaces")), "{lines:?}");
}

#[test]
fn a_shutdown_while_waiting_ends_the_wait() {
    let wait = TfWait {
        domain: DOMAIN,
        world: "world".into(),
        frames: vec!["nowhere_optical".into()],
        timeout: Duration::from_secs(60),
    };
    let stop = AtomicBool::new(true);
    let started = Instant::now();
    let e = wait_for_static_transforms(&wait, &stop, &mut |_| {}).unwrap_err();
    assert!(matches!(e, TfWaitError::Interrupted), "{e}");
    assert!(started.elapsed() < Duration::from_secs(10));
}
