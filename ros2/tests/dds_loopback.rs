//! The message types over real DDS: two participants in this process, on a domain of their
//! own, exchange a camera frame, a calibration, a joint state, a trajectory and diagnostics;
//! what arrives is what was sent (the serde layout survives the CDR round trip).

use std::time::{Duration as StdDuration, Instant};

mod common;

use argus_ros2::msgs::*;
use common::messages;
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{Context, ContextOptions, Name, Node, NodeName, NodeOptions, QosProfile};

/// A domain no other test of this workspace uses.
const DOMAIN: u16 = 87;

fn node(ctx: &Context, name: &str) -> Node {
    let mut node = ctx
        .new_node(
            NodeName::new("/argus_test", name).unwrap(),
            NodeOptions::new(),
        )
        .unwrap();
    let spinner = node.spinner().unwrap();
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    node
}

fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 4 })
}

/// Sends `msg` on `topic` from `a` to `b` and returns what `b` received.
fn round_trip<M: RosMessage + std::fmt::Debug>(
    a: &mut Node,
    b: &mut Node,
    topic: &str,
    msg: M,
) -> M {
    let name = Name::new("/", topic).unwrap();
    let t_a = a.create_topic(&name, M::type_name(), &qos()).unwrap();
    let t_b = b.create_topic(&name, M::type_name(), &qos()).unwrap();
    let publisher = a.create_publisher::<M>(&t_a, None).unwrap();
    let subscription = b.create_subscription::<M>(&t_b, None).unwrap();
    let deadline = Instant::now() + StdDuration::from_secs(20);
    // Transient-local: the sample written before discovery still reaches the reader.
    publisher.publish(msg.clone()).unwrap();
    while Instant::now() < deadline {
        if let Ok(Some((got, _info))) = subscription.take() {
            return got;
        }
        std::thread::sleep(StdDuration::from_millis(20));
    }
    panic!("{topic}: nothing arrived in 20 s");
}

#[test]
fn every_message_type_crosses_dds_unchanged() {
    let ctx_a = Context::with_options(ContextOptions::new().domain_id(DOMAIN)).unwrap();
    let ctx_b = Context::with_options(ContextOptions::new().domain_id(DOMAIN)).unwrap();
    let (mut a, mut b) = (node(&ctx_a, "sender"), node(&ctx_b, "receiver"));
    let header = messages::header();
    let image = Image {
        header: header.clone(),
        height: 2,
        width: 3,
        encoding: "bgr8".into(),
        is_bigendian: 0,
        step: 9,
        data: (0..18).collect(),
    };
    assert_eq!(round_trip(&mut a, &mut b, "image", image.clone()), image);
    let compressed = CompressedImage {
        header: header.clone(),
        format: "png".into(),
        data: vec![137, 80, 78, 71],
    };
    assert_eq!(
        round_trip(&mut a, &mut b, "compressed", compressed.clone()),
        compressed
    );
    let info = messages::camera_info(header.clone());
    assert_eq!(
        round_trip(&mut a, &mut b, "camera_info", info.clone()),
        info
    );
    let joints = messages::joint_state(header.clone());
    assert_eq!(
        round_trip(&mut a, &mut b, "joint_states", joints.clone()),
        joints
    );
    let trajectory = messages::trajectory(header.clone());
    assert_eq!(
        round_trip(&mut a, &mut b, "joint_trajectory", trajectory.clone()),
        trajectory
    );
    let diagnostics = DiagnosticArray {
        header,
        status: vec![DiagnosticStatus {
            level: DiagnosticStatus::WARN,
            name: "argus: camera cam0".into(),
            message: "stale".into(),
            hardware_id: "cam0".into(),
            values: vec![KeyValue {
                key: "age_ms".into(),
                value: "140".into(),
            }],
        }],
    };
    assert_eq!(
        round_trip(&mut a, &mut b, "diagnostics", diagnostics.clone()),
        diagnostics
    );
    let text = StringMsg {
        data: "home".into(),
    };
    assert_eq!(round_trip(&mut a, &mut b, "goal_name", text.clone()), text);
    assert_eq!(
        round_trip(&mut a, &mut b, "stop", Empty::default()),
        Empty::default()
    );
}
