//! The whole node loop against a second DDS implementation (domain 82): `argus ros2` talks
//! only to Eclipse Cyclone DDS, whose relay (`ros2/tests/peer/relay_peer.py`) writes every
//! topic argus reads (two cameras' frames, a camera_info, joint states, the goal) and reads
//! every topic it writes (trajectories, diagnostics), passing them to and from the simulated
//! cell under `/cyclone_in` and `/cyclone_out`. argus must drive the arm to the goal as the
//! person walks into the sweep, stopping or re-planning for them, and never touch them.
//! Without the peer installed the test is skipped, except under `CI=true`, where it fails.

#[path = "../ros2/tests/common/mod.rs"]
mod node_common;
mod ros2_cell;

use argus_scenarios::load;
use node_common::peer::{Peer, python_or_skip};
use ros2_cell::{Argus, Cell, Topics, cell_path};
use ros2_client::{Context, ContextOptions, NodeName, NodeOptions};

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
    let ctx = Context::with_options(ContextOptions::new().domain_id(DOMAIN)).unwrap();
    let mut node = ctx
        .new_node(NodeName::new("/", "cell_sim").unwrap(), NodeOptions::new())
        .unwrap();
    let spinner = node.spinner().unwrap();
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    let argus = Argus::start(&cell_path(), DOMAIN);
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
        !log.iter()
            .any(|l| l.contains("refused") || l.contains("cannot")),
        "{log:?}"
    );
}
