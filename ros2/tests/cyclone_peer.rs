//! Interoperability with a second DDS implementation: Eclipse Cyclone DDS, through its Python
//! binding (`ros2/tests/peer/install.sh` installs it, pinned, under `target/cyclone-venv`). The
//! peer (`ros2/tests/peer/echo_peer.py`) reads each message type argus exchanges with a cell
//! (types in `ros2_types.py`) on
//! `echo_in/<kind>` and writes it back on `echo_out/<kind>`; what comes back over Cyclone is
//! what argus sent over RustDDS. Without the peer installed the test is skipped, except under
//! `CI=true`, where it fails.

use std::time::{Duration as StdDuration, Instant};

mod common;

use argus_ros2::msgs::*;
use common::messages;
use common::peer::{Peer, python_or_skip};
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{Name, Node, QosProfile};

/// A domain no other test of this workspace uses.
const DOMAIN: u16 = 86;

fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 8 })
}

/// Sends `msg` on `echo_in/<kind>` until it comes back on `echo_out/<kind>`.
fn echo<M: RosMessage + PartialEq + std::fmt::Debug>(node: &mut Node, kind: &str, msg: M) -> M {
    let topic = |dir: &str| {
        node.create_topic(
            &Name::parse(&format!("/echo_{dir}/{kind}")).unwrap(),
            M::type_name(),
            &qos(),
        )
        .unwrap()
    };
    let (t_in, t_out) = (topic("in"), topic("out"));
    let writer = node.create_publisher::<M>(&t_in, None).unwrap();
    let reader = node.create_subscription::<M>(&t_out, None).unwrap();
    let deadline = Instant::now() + StdDuration::from_secs(40);
    while Instant::now() < deadline {
        writer.publish(msg.clone()).unwrap();
        for _ in 0..10 {
            if let Ok(Some((got, _))) = reader.take() {
                return got;
            }
            std::thread::sleep(StdDuration::from_millis(10));
        }
    }
    panic!("{kind}: no echo from the Cyclone DDS peer in 40 s");
}

#[test]
fn every_message_type_crosses_to_cyclone_dds_and_back_unchanged() {
    let Some(python) = python_or_skip() else {
        return;
    };
    let _peer = Peer::start(&python, "echo_peer.py", &[DOMAIN.to_string(), "120".into()]);
    let mut node = common::cell::spinning_node(DOMAIN, "argus_interop");
    let header = messages::header();
    let joints = messages::joint_state(header.clone());
    assert_eq!(echo(&mut node, "joint_states", joints.clone()), joints);
    let trajectory = messages::trajectory(header.clone());
    assert_eq!(
        echo(&mut node, "joint_trajectory", trajectory.clone()),
        trajectory
    );
    // A 160x120 rgb8 frame: several DDS fragments each way.
    let image = Image {
        header: header.clone(),
        height: 120,
        width: 160,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 480,
        data: (0..480 * 120).map(|i| (i % 251) as u8).collect(),
    };
    assert_eq!(echo(&mut node, "image", image.clone()), image);
    let info = messages::camera_info(header.clone());
    assert_eq!(echo(&mut node, "camera_info", info.clone()), info);
    let png = CompressedImage {
        header: header.clone(),
        format: "png".into(),
        data: (0..3000).map(|i| (i % 253) as u8).collect(),
    };
    assert_eq!(echo(&mut node, "compressed_image", png.clone()), png);
    let diagnostics = messages::diagnostics(header);
    assert_eq!(
        echo(&mut node, "diagnostics", diagnostics.clone()),
        diagnostics
    );
    let named = StringMsg {
        data: "home".into(),
    };
    assert_eq!(echo(&mut node, "string", named.clone()), named);
    let pose = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(1.75, 1.75, 2.6),
        nalgebra::Vector3::new(2.2, -0.3, 0.9),
    );
    let tf = TfMessage {
        transforms: messages::static_transforms("world", "cam0_optical", pose),
    };
    assert_eq!(echo(&mut node, "tf", tf.clone()), tf);
}
