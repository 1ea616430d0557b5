//! A cell's node parts and settings, and DDS endpoints, as the node's tests and benchmark set
//! them up.

use std::sync::Arc;

use argus_ros2::msgs::RosMessage;
use argus_ros2::node::{CellParts, NodeSettings};
use argus_scenarios::LoadedScenario;
use argus_scenarios::run::{RunOptions, joint_limits, replan_parameters};
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{Name, Node, Publisher, QosProfile, Subscription};

/// What the node decides with, from a loaded cell.
pub fn parts(loaded: &LoadedScenario) -> CellParts {
    let (config, safety) = replan_parameters(loaded, &RunOptions::default());
    CellParts {
        checker: Arc::new(loaded.checker.clone()),
        known: Arc::new(loaded.known_geometry().unwrap()),
        limits: joint_limits(loaded).unwrap(),
        config,
        safety,
    }
}

/// The node settings of the tests: 20 ms window, 50 ms joint gap, 10 ms jitter, points every
/// 20 ms, no overlays, 30 sets per reference capture, 5 mrad tracking tolerance.
pub fn settings() -> NodeSettings {
    NodeSettings {
        name: "argus".into(),
        window: 0.02,
        joint_gap: 0.05,
        frame_jitter: 0.01,
        trajectory_period: 0.02,
        frame_id: String::new(),
        overlays: false,
        reference_sets: 30,
        tracking_tolerance: 0.005,
    }
}

/// Reliable, volatile, the last 8: what the test cells publish and read with.
pub fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 8 })
}

/// A writer of `M` on `topic`.
pub fn writer<M: RosMessage>(node: &mut Node, topic: &str) -> Publisher<M> {
    let t = node
        .create_topic(&Name::parse(topic).unwrap(), M::type_name(), &qos())
        .unwrap();
    node.create_publisher::<M>(&t, None).unwrap()
}

/// A reader of `M` on `topic`.
pub fn reader<M: RosMessage>(node: &mut Node, topic: &str) -> Subscription<M> {
    let t = node
        .create_topic(&Name::parse(topic).unwrap(), M::type_name(), &qos())
        .unwrap();
    node.create_subscription::<M>(&t, None).unwrap()
}

/// A `/tf_static` writer (on `topic`) as static broadcasters make it: reliable,
/// transient-local, the last one (readers that join later still get it).
pub fn tf_static_writer(node: &mut Node, topic: &str) -> Publisher<argus_ros2::msgs::TfMessage> {
    let qos = QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 });
    let t = node
        .create_topic(
            &Name::parse(topic).unwrap(),
            argus_ros2::msgs::TfMessage::type_name(),
            &qos,
        )
        .unwrap();
    node.create_publisher(&t, Some(qos)).unwrap()
}

/// A node named `name` on its own participant in `domain`, spinning on its own thread.
pub fn spinning_node(domain: u16, name: &str) -> Node {
    let ctx =
        ros2_client::Context::with_options(ros2_client::ContextOptions::new().domain_id(domain))
            .unwrap();
    let mut node = ctx
        .new_node(
            ros2_client::NodeName::new("/", name).unwrap(),
            ros2_client::NodeOptions::new(),
        )
        .unwrap();
    let spinner = node.spinner().unwrap();
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    node
}
