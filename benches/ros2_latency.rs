//! Frame set received → trajectory published, over DDS on this machine: the node (in this
//! process, its own DDS participant on domain 89) and a cell publisher (another participant)
//! streaming 4 cameras at 640x480, 30 Hz — raw `sensor_msgs/Image` (rgb8) or PNG
//! `CompressedImage` — with joint states at 100 Hz of an arm that plays the trajectories.
//! The latency of a frame set is the time from its newest capture stamp (the publisher's clock
//! when it published the set) to the arrival of the node's `/diagnostics` for it, which the
//! node publishes right after the trajectory: DDS both ways, decoding, the scene, the decision.
//!
//! `cargo bench --bench ros2_latency` (about a minute); prints median and 95th percentile.

#[path = "../ros2/tests/common/mod.rs"]
mod node_common;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration as StdDuration;

use argus_ros2::image_msg::{compressed_png, image_from_rgb};
use argus_ros2::joint_state::{joint_state, stamp};
use argus_ros2::msgs::*;
use argus_ros2::node::{CameraTopics, DdsConfig, NodeCore, run, wall_seconds};
use argus_scenarios::run::FrameRenderer;
use ros2_client::{Name, Publisher};

const DOMAIN: u16 = 89;
const SETS: usize = 240;

use node_common::cell::{qos, spinning_node, writer};

/// person_walks_in at 640x480 (4 cameras) as a cell file in `dir`.
fn cell(dir: &Path, compressed: bool) -> std::path::PathBuf {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    let text = std::fs::read_to_string(lib.join("person_walks_in/scenario.toml"))
        .unwrap()
        .replace(
            "\"../robots/ur5.urdf\"",
            &format!("{:?}", lib.join("robots/ur5.urdf").display().to_string()),
        )
        .replace("width = 320", "width = 640")
        .replace("height = 240", "height = 480")
        .replace("fx = 200.0", "fx = 400.0")
        .replace("fy = 200.0", "fy = 400.0")
        .replace("cx = 159.5", "cx = 319.5")
        .replace("cy = 119.5", "cy = 239.5");
    let mut text = text + "\n[ros2]\nwindow = 0.02\nmax_joint_gap = 0.05\n";
    for k in 0..4 {
        text += &format!(
            "\n[[ros2.camera]]\nname = \"cam{k}\"\nimage = \"/cam{k}/image\"\ncompressed = {compressed}\n"
        );
    }
    let path = dir.join("cell.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn measure(compressed: bool) -> Vec<f64> {
    let dir = tempfile::tempdir().unwrap();
    let loaded = argus_scenarios::load(&cell(dir.path(), compressed)).unwrap();
    let plan = loaded.scenario.plan.clone().unwrap();
    let core = NodeCore::new(
        node_common::cell::parts(&loaded),
        node_common::cell::settings(),
    )
    .unwrap();
    let dds = DdsConfig {
        domain: DOMAIN,
        node: "argus".into(),
        namespace: "/".into(),
        joint_states: "/joint_states".into(),
        trajectory: "/joint_trajectory_controller/joint_trajectory".into(),
        cameras: (0..4)
            .map(|k| CameraTopics {
                image: format!("/cam{k}/image"),
                compressed,
                camera_info: None,
                stream: argus_checker::camera::ImageStream::Raw,
            })
            .collect(),
        use_sim_time: false,
        overlays: false,
        sensor_reliable: false,
        history_depth: 4,
        camera_names: (0..4).map(|k| format!("cam{k}")).collect(),
    };
    let shutdown = Arc::new(AtomicBool::new(false));
    let flag = shutdown.clone();
    let node_thread = std::thread::spawn(move || run(core, &dds, &flag, &mut |_| {}));
    // The cell: frames rendered once (30 sets cycled, each with its own noise).
    let mut node = spinning_node(DOMAIN, "cell");
    // One type per topic: raw writers or compressed ones.
    let cams: Vec<Publisher<Image>> = (0..4)
        .filter(|_| !compressed)
        .map(|k| writer(&mut node, &format!("/cam{k}/image")))
        .collect();
    let packed: Vec<Publisher<CompressedImage>> = (0..4)
        .filter(|_| compressed)
        .map(|k| writer(&mut node, &format!("/cam{k}/image")))
        .collect();
    let joints = writer::<JointState>(&mut node, "/joint_states");
    let tq = node
        .create_topic(
            &Name::parse("/joint_trajectory_controller/joint_trajectory").unwrap(),
            JointTrajectory::type_name(),
            &qos(),
        )
        .unwrap();
    let trajectories = node
        .create_subscription::<JointTrajectory>(&tq, None)
        .unwrap();
    let td = node
        .create_topic(
            &Name::parse("/diagnostics").unwrap(),
            DiagnosticArray::type_name(),
            &qos(),
        )
        .unwrap();
    let diagnostics = node
        .create_subscription::<DiagnosticArray>(&td, None)
        .unwrap();
    let mut renderer = FrameRenderer::new(&loaded);
    let start = plan.start.to_vec();
    let frames: Vec<Vec<image::RgbImage>> = (0..30)
        .map(|f| {
            let (imgs, _) = renderer.frame_set(&loaded, f, 0.0, &start);
            imgs.into_iter().map(|i| i.unwrap()).collect()
        })
        .collect();
    let pngs: Vec<Vec<CompressedImage>> = frames
        .iter()
        .map(|set| {
            set.iter()
                .map(|i| compressed_png(i, Header::new(stamp(0.0), "")).unwrap())
                .collect()
        })
        .collect();
    let raws: Vec<Vec<Image>> = frames
        .iter()
        .map(|set| {
            set.iter()
                .map(|i| image_from_rgb(i, Header::new(stamp(0.0), "")))
                .collect()
        })
        .collect();
    let robot = loaded.checker.robot();
    let mut arm = node_common::sim_arm::SimArm::new(&start, 0.005);
    let period = 1.0 / 30.0;
    let t0 = wall_seconds();
    let (mut next_frame, mut next_joint, mut set) = (t0, t0, 0usize);
    let mut latencies = Vec::new();
    while latencies.len() < SETS && wall_seconds() - t0 < 120.0 {
        let now = wall_seconds();
        while let Ok(Some((m, _))) = trajectories.take() {
            arm.receive(m, now);
        }
        while let Ok(Some((d, _))) = diagnostics.take() {
            let at = d
                .status
                .last()
                .and_then(|s| s.values.iter().find(|v| v.key == "frame_set_s"))
                .and_then(|v| v.value.parse::<f64>().ok());
            if let Some(t) = at {
                latencies.push(now - t);
            }
        }
        if now >= next_joint {
            next_joint += 0.01;
            let (q, _) = arm.state(now);
            joints.publish(joint_state(robot, now, &q)).unwrap();
        }
        if now >= next_frame {
            next_frame += period;
            let header = Header::new(stamp(now), "");
            let k = set % 30;
            set += 1;
            for c in 0..4 {
                if compressed {
                    let mut m = pngs[k][c].clone();
                    m.header = header.clone();
                    packed[c].publish(m).unwrap();
                } else {
                    let mut m = raws[k][c].clone();
                    m.header = header.clone();
                    cams[c].publish(m).unwrap();
                }
            }
        }
        std::thread::sleep(StdDuration::from_micros(200));
    }
    shutdown.store(true, Ordering::Release);
    let _ = node_thread.join();
    println!(
        "{}: {} frame sets published, {} decided",
        if compressed { "png" } else { "raw rgb8" },
        set,
        latencies.len()
    );
    latencies
}

fn main() {
    for compressed in [false, true] {
        let mut l = measure(compressed);
        // The first sets wait for discovery and the first joint state.
        let skip = l.len().min(10);
        l.drain(..skip);
        l.sort_by(f64::total_cmp);
        if l.is_empty() {
            println!("no decisions measured");
            continue;
        }
        println!(
            "ros2 latency ({}): frame set → trajectory published, median {:.1} ms, p95 {:.1} ms over {} sets",
            if compressed {
                "PNG CompressedImage"
            } else {
                "raw rgb8 Image"
            },
            1e3 * percentile(&l, 0.5),
            1e3 * percentile(&l, 0.95),
            l.len()
        );
    }
}
