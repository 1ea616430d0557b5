//! The whole node loop against a second DDS implementation (domain 82): `argus ros2` talks
//! only to Eclipse Cyclone DDS, whose relay (`ros2/tests/peer/relay_peer.py`) writes every
//! topic argus reads (two cameras' frames, a camera_info, joint states, the goal) and reads
//! every topic it writes (trajectories, diagnostics), passing them to and from the simulated
//! cell under `/cyclone_in` and `/cyclone_out`; camera 1's pose comes only from
//! `/tf_static`, which the relay's transient-local writer holds for argus. argus must drive the arm to the goal as the
//! person walks into the sweep, stopping or re-planning for them, and never touch them.
//! Without the peer installed the test is skipped, except under `CI=true`, where it fails.

#[path = "../ros2/tests/common/mod.rs"]
mod node_common;
mod ros2_cell;

use argus_ros2::msgs::TfMessage;
use argus_scenarios::load;
use node_common::cell::{spinning_node, tf_static_writer};
use node_common::messages::static_transforms;
use node_common::peer::{Peer, python_or_skip};
use ros2_cell::{Argus, Cell, Topics, cell_path, cell_with_camera1_on_tf};

const DOMAIN: u16 = 82;

#[test]
fn argus_drives_the_arm_through_cyclone_dds() {
    let Some(python) = python_or_skip() else {
        return;
    };
    let _relay = Peer::start(
        &python,
        "relay_peer.py",
        &[DOMAIN.to_string(), "120".into(), "cyclone".into()],
    );
    let loaded = load(&cell_path()).unwrap();
    let plan = loaded.scenario.plan.clone().unwrap();
    let (start, goal) = (plan.start.to_vec(), plan.goal.to_vec());
    let mut node = spinning_node(DOMAIN, "cell_sim");
    let cam1 = *loaded.checker.cameras()[1].world_from_optical();
    let tf = tf_static_writer(&mut node, "/cyclone_in/tf_static");
    tf.publish(TfMessage {
        transforms: static_transforms("world", "cam1_optical", cam1),
    })
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let argus = Argus::start(&cell_with_camera1_on_tf(dir.path()), DOMAIN);
    let mut cell = Cell::new(&loaded, &mut node, &Topics::prefixed("cyclone"), &start);
    cell.wait_for_argus(&argus, 60.0);
    cell.run_until(1.2);
    // The goal as the person walks into the sweep (it stands there from 1.7 s to 3.2 s).
    let arrived = cell.drive_to(&goal, 15.0);
    let actions: std::collections::BTreeSet<&str> =
        cell.decisions.iter().map(|(_, a)| a.as_str()).collect();
    println!(
        "through Cyclone DDS: arrived at {arrived:.2} s; {} trajectories; decisions {actions:?}",
        cell.received
    );
    assert!(
        actions.contains("stopped") || actions.contains("replanned") || actions.contains("waiting"),
        "{actions:?}"
    );
    assert!(cell.min_clearance > 0.0, "the arm touched the person");
    let log = argus.log();
    assert!(
        log.iter()
            .any(|l| l.contains("camera 'cam1': pose from /tf_static (cam1_optical")),
        "{log:?}"
    );
    assert!(
        !log.iter()
            .any(|l| l.contains("refused") || l.contains("cannot")),
        "{log:?}"
    );
}
