//! Interoperability with a second DDS implementation: Eclipse Cyclone DDS, through its Python
//! binding (`ros2/tests/peer/install.sh` installs it, pinned, under `target/cyclone-venv`). The
//! peer (`ros2/tests/peer/echo_peer.py`) reads each message type argus exchanges with a cell on
//! `echo_in/<kind>` and writes it back on `echo_out/<kind>`; what comes back over Cyclone is
//! what argus sent over RustDDS. Without the peer installed the test is skipped, except under
//! `CI=true`, where it fails.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration as StdDuration, Instant};

use argus_ros2::msgs::*;
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{Context, ContextOptions, Name, Node, NodeName, NodeOptions, QosProfile};

/// A domain no other test of this workspace uses.
const DOMAIN: u16 = 86;

fn python() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("ARGUS_CYCLONE_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/cyclone-venv/bin/python");
    p.exists().then_some(p)
}

struct Peer(Child);

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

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
    let Some(python) = python() else {
        assert!(
            std::env::var("CI").is_err(),
            "the Cyclone DDS peer is not installed: run ros2/tests/peer/install.sh"
        );
        eprintln!("skipped: no Cyclone DDS peer (ros2/tests/peer/install.sh installs it)");
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/peer/echo_peer.py");
    let _peer = Peer(
        Command::new(python)
            .arg(script)
            .args([DOMAIN.to_string(), "120".into()])
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let ctx = Context::with_options(ContextOptions::new().domain_id(DOMAIN)).unwrap();
    let mut node = ctx
        .new_node(
            NodeName::new("/", "argus_interop").unwrap(),
            NodeOptions::new(),
        )
        .unwrap();
    let spinner = node.spinner().unwrap();
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    let header = Header::new(Time::from_nanos(1_734_000_000_123_456_789), "cam0_optical");
    let joints = JointState {
        header: header.clone(),
        name: vec!["shoulder_pan_joint".into(), "elbow_joint".into()],
        position: vec![0.5, -1.25],
        velocity: vec![0.1, 0.0],
        effort: Vec::new(),
    };
    assert_eq!(echo(&mut node, "joint_states", joints.clone()), joints);
    let trajectory = JointTrajectory {
        header: header.clone(),
        joint_names: vec!["a".into(), "b".into()],
        points: vec![
            JointTrajectoryPoint {
                positions: vec![1.0, 2.0],
                velocities: vec![0.0, 0.5],
                accelerations: vec![0.25, 0.0],
                effort: Vec::new(),
                time_from_start: Duration::from_nanos(1_500_000_001),
            },
            JointTrajectoryPoint {
                positions: vec![1.5, 2.5],
                velocities: vec![0.0, 0.0],
                accelerations: vec![0.0, 0.0],
                effort: Vec::new(),
                time_from_start: Duration::from_nanos(2_000_000_000),
            },
        ],
    };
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
    let info = CameraInfo {
        header,
        height: 480,
        width: 640,
        distortion_model: "plumb_bob".into(),
        d: vec![-0.1, 0.01, 0.0, 0.0, 0.0],
        k: [400.0, 0.0, 319.5, 0.0, 400.0, 239.5, 0.0, 0.0, 1.0],
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [
            400.0, 0.0, 319.5, 0.0, 0.0, 400.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0,
        ],
        binning_x: 0,
        binning_y: 0,
        roi: RegionOfInterest {
            x_offset: 1,
            y_offset: 2,
            height: 3,
            width: 4,
            do_rectify: true,
        },
    };
    assert_eq!(echo(&mut node, "camera_info", info.clone()), info);
}
