//! `argus ros2` in a cell over real DDS (domain 88, loopback): this test is the cell. It
//! streams rendered frames of `ros2/tests/cells/walk_in.toml` (two cameras at 160x120, one raw
//! `sensor_msgs/Image` with its `camera_info`, one PNG `CompressedImage`), publishes joint
//! states of a simulated arm under `joint_trajectory_controller` (newest trajectory from its
//! stamp, quintic interpolation, 5 ms lag) and plays the trajectories argus publishes. It
//! checks: argus drives the arm to a goal given as the person walks into the sweep; the
//! ground truth is never touched; bad messages are one log line each and argus keeps going; a
//! camera that stops publishing stops the arm; killing argus mid-motion leaves the arm at rest
//! on its last trajectory. The node's copy of the cell leaves camera 1's pose out: argus reads
//! it from `/tf_static`, which this test broadcasts (through a mount frame) before argus
//! starts.

#[path = "../ros2/tests/common/mod.rs"]
mod node_common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration as StdDuration, Instant};

use argus_ros2::image_msg::{compressed_png, image_from_rgb};
use argus_ros2::joint_state::{joint_state, stamp};
use argus_ros2::msgs::*;
use argus_ros2::node::wall_seconds;
use argus_scenarios::run::{FrameRenderer, clearance_at, joint_limits, run_section};
use argus_scenarios::{LoadedScenario, load};
use node_common::sim_arm::SimArm;
use ros2_client::{Context, ContextOptions, NodeName, NodeOptions, Publisher, Subscription};

const DOMAIN: u16 = 88;
const LAG: f64 = 0.005;

fn cell_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ros2/tests/cells/walk_in.toml")
}

use node_common::cell::{reader, tf_static_writer, writer};
use node_common::messages::static_transforms;

/// The calibration of `cam` as its driver publishes it (no distortion; `fx_scale` = 1 agrees
/// with the cell).
fn camera_info(cam: &argus_checker::Camera, t: f64, fx_scale: f64) -> CameraInfo {
    let i = cam.intrinsics();
    let fx = i.fx * fx_scale;
    CameraInfo {
        header: Header::new(stamp(t), "cam0_optical"),
        height: i.height,
        width: i.width,
        distortion_model: "plumb_bob".into(),
        d: vec![0.0; 5],
        k: [fx, 0.0, i.cx, 0.0, i.fy, i.cy, 0.0, 0.0, 1.0],
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [fx, 0.0, i.cx, 0.0, 0.0, i.fy, i.cy, 0.0, 0.0, 0.0, 1.0, 0.0],
        binning_x: 0,
        binning_y: 0,
        roi: RegionOfInterest {
            x_offset: 0,
            y_offset: 0,
            height: 0,
            width: 0,
            do_rectify: false,
        },
    }
}

/// The argus node as a child process, its stderr lines collected.
struct Argus {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

/// The node's cell: the test cell with camera 1's pose left out and taken from `/tf_static`
/// frame `cam1_optical` instead, written into `dir`.
fn node_cell(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(cell_path()).unwrap();
    let pose = "position = [-1.75, 1.75, 2.6]\nlook_at = [0.0, 0.0, 0.75]\n";
    let ros2 = "image = \"/cam1/image_raw/compressed\"\n";
    let urdf = "../../../scenarios/library/robots/ur5.urdf";
    assert!(text.contains(pose) && text.contains(ros2) && text.contains(urdf));
    let absolute = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library/robots/ur5.urdf");
    let text = text
        .replace(pose, "")
        .replace(ros2, &format!("{ros2}tf_frame = \"cam1_optical\"\n"))
        .replace(urdf, absolute.to_str().unwrap());
    let path = dir.join("walk_in_tf.toml");
    std::fs::write(&path, text).unwrap();
    path
}

impl Argus {
    fn start(cell: &Path) -> Argus {
        let mut child = Command::new(env!("CARGO_BIN_EXE_argus"))
            .args(["ros2", cell.to_str().unwrap(), "--domain"])
            .arg(DOMAIN.to_string())
            .args(["--duration", "90"])
            .stderr(Stdio::piped())
            .stdout(Stdio::null())
            .spawn()
            .unwrap();
        let lines = Arc::new(Mutex::new(Vec::new()));
        let sink = lines.clone();
        let err = child.stderr.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(err).lines().map_while(Result::ok) {
                sink.lock().unwrap().push(line);
            }
        });
        Argus { child, lines }
    }

    fn log(&self) -> Vec<String> {
        self.lines.lock().unwrap().clone()
    }
}

impl Drop for Argus {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The simulated cell: publishers, readers, the arm and the scenario.
struct Cell<'a> {
    loaded: &'a LoadedScenario,
    renderer: FrameRenderer<'a>,
    arm: SimArm,
    image0: Publisher<Image>,
    image1: Publisher<CompressedImage>,
    info0: Publisher<CameraInfo>,
    joints: Publisher<JointState>,
    goal: Publisher<JointState>,
    trajectories: Subscription<JointTrajectory>,
    diagnostics: Subscription<DiagnosticArray>,
    /// Wall time of scenario time 0.
    t0: f64,
    frame: usize,
    next_frame: f64,
    next_joint: f64,
    next_info: f64,
    next_truth: f64,
    /// Publish camera 1's frames.
    cam1_on: bool,
    /// Scale of the published fx of camera 0 (1: agrees).
    fx_scale: f64,
    received: usize,
    decisions: Vec<(f64, String)>,
    camera_notes: Vec<String>,
    min_clearance: f64,
}

impl Cell<'_> {
    /// Runs the cell until scenario time `until`, with argus alive or not.
    fn run_until(&mut self, until: f64) {
        let robot = self.loaded.checker.robot();
        let period = 1.0 / run_section(self.loaded).frame_rate;
        loop {
            let now = wall_seconds();
            let t = now - self.t0;
            if t >= until {
                return;
            }
            while let Ok(Some((msg, _))) = self.trajectories.take() {
                self.received += 1;
                self.arm.receive(msg, now);
            }
            while let Ok(Some((d, _))) = self.diagnostics.take() {
                for s in &d.status {
                    if s.name.ends_with("decision") {
                        self.decisions.push((t, s.message.clone()));
                    } else if s.level != DiagnosticStatus::OK {
                        self.camera_notes.push(format!("{}: {}", s.name, s.message));
                    }
                }
            }
            let (q, _) = self.arm.state(now);
            if now >= self.next_truth {
                self.next_truth = now + 0.002;
                let d = clearance_at(self.loaded, &q, t.max(0.0));
                self.min_clearance = self.min_clearance.min(d);
            }
            if now >= self.next_joint {
                self.next_joint += 0.01;
                self.joints.publish(joint_state(robot, now, &q)).unwrap();
            }
            if now >= self.next_info {
                self.next_info += 0.5;
                let cam = &self.loaded.checker.cameras()[0];
                self.info0
                    .publish(camera_info(cam, now, self.fx_scale))
                    .unwrap();
            }
            if now >= self.next_frame {
                self.next_frame += period;
                let (images, _) = self
                    .renderer
                    .frame_set(self.loaded, self.frame, t.max(0.0), &q);
                self.frame += 1;
                let header = Header::new(stamp(now), "");
                if let Some(img) = &images[0] {
                    self.image0
                        .publish(image_from_rgb(img, header.clone()))
                        .unwrap();
                }
                if let (true, Some(img)) = (self.cam1_on, &images[1]) {
                    self.image1
                        .publish(compressed_png(img, header).unwrap())
                        .unwrap();
                }
            }
            std::thread::sleep(StdDuration::from_micros(300));
        }
    }

    fn send_goal(&mut self, q: &[f64]) {
        let robot = self.loaded.checker.robot();
        self.goal
            .publish(joint_state(robot, wall_seconds(), q))
            .unwrap();
    }

    fn speed(&self) -> f64 {
        let (_, v) = self.arm.state(wall_seconds());
        v.iter().map(|x| x.abs()).fold(0.0, f64::max)
    }

    fn at(&self, q: &[f64]) -> bool {
        let (p, v) = self.arm.state(wall_seconds());
        let off = argus_planner::space::euclidean(&p, q);
        off < 1e-3 && v.iter().all(|x| x.abs() < 1e-9)
    }
}

#[test]
fn argus_drives_a_simulated_arm_over_dds_and_stops_it_when_it_must() {
    let loaded = load(&cell_path()).unwrap();
    let plan = loaded.scenario.plan.clone().unwrap();
    let (start, goal) = (plan.start.to_vec(), plan.goal.to_vec());
    let stop = joint_limits(&loaded).unwrap().stopping_time();
    let safety = loaded.scenario.safety.unwrap();
    let period = 1.0 / run_section(&loaded).frame_rate;
    let ctx = Context::with_options(ContextOptions::new().domain_id(DOMAIN)).unwrap();
    let mut node = ctx
        .new_node(NodeName::new("/", "cell_sim").unwrap(), NodeOptions::new())
        .unwrap();
    let spinner = node.spinner().unwrap();
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    let cam1 = *loaded.checker.cameras()[1].world_from_optical();
    let tf = tf_static_writer(&mut node);
    tf.publish(TfMessage {
        transforms: static_transforms("world", "cam1_optical", cam1),
    })
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let argus = Argus::start(&node_cell(dir.path()));
    let now = wall_seconds();
    let mut cell = Cell {
        loaded: &loaded,
        renderer: FrameRenderer::new(&loaded),
        arm: SimArm::new(&start, LAG),
        image0: writer(&mut node, "/cam0/image_raw"),
        image1: writer(&mut node, "/cam1/image_raw/compressed"),
        info0: writer(&mut node, "/cam0/camera_info"),
        joints: writer(&mut node, "/joint_states"),
        goal: writer(&mut node, "/argus/goal"),
        trajectories: reader(&mut node, "/joint_trajectory_controller/joint_trajectory"),
        diagnostics: reader(&mut node, "/diagnostics"),
        t0: now,
        frame: 0,
        next_frame: now,
        next_joint: now,
        next_info: now,
        next_truth: now,
        cam1_on: true,
        fx_scale: 1.0,
        received: 0,
        decisions: Vec::new(),
        camera_notes: Vec::new(),
        min_clearance: f64::INFINITY,
    };
    // Until argus is up (loaded, discovered, deciding): the scenario holds at time 0.
    let started = Instant::now();
    while cell.received == 0 {
        assert!(
            started.elapsed() < StdDuration::from_secs(60),
            "no trajectory from argus in 60 s: {:?}",
            argus.log()
        );
        cell.t0 = wall_seconds();
        cell.run_until(0.05);
    }
    cell.t0 = wall_seconds();
    // A calibration that disagrees, then agrees again; a frame argus cannot read.
    cell.fx_scale = 1.1;
    cell.next_info = wall_seconds();
    cell.run_until(0.3);
    cell.fx_scale = 1.0;
    cell.next_info = wall_seconds();
    cell.run_until(0.8);
    let bad = Image {
        header: Header::new(stamp(wall_seconds()), ""),
        height: 120,
        width: 160,
        encoding: "yuv422".into(),
        is_bigendian: 0,
        step: 320,
        data: vec![0; 320 * 120],
    };
    cell.image0.publish(bad).unwrap();
    let mut nan = joint_state(loaded.checker.robot(), wall_seconds(), &start);
    nan.position[2] = f64::NAN;
    cell.joints.publish(nan).unwrap();
    cell.run_until(1.2);
    // The goal as the person walks into the sweep (it stands there from 1.7 s to 3.2 s).
    cell.send_goal(&goal);
    let deadline = 12.0;
    while !cell.at(&goal) {
        let t = wall_seconds() - cell.t0;
        assert!(
            t < deadline,
            "not at the goal by {deadline} s: {:?}",
            cell.decisions
        );
        cell.run_until(t + 0.1);
        cell.send_goal(&goal);
    }
    let arrived = wall_seconds() - cell.t0;
    let actions: std::collections::BTreeSet<&str> =
        cell.decisions.iter().map(|(_, a)| a.as_str()).collect();
    println!("arrived at {arrived:.2} s; decisions {actions:?}");
    assert!(
        actions.contains("stopped") || actions.contains("replanned") || actions.contains("waiting"),
        "{actions:?}"
    );
    assert!(cell.min_clearance > 0.0, "the arm touched the person");
    // Back to the start; camera 1 stops publishing while the arm moves.
    let t = wall_seconds() - cell.t0;
    cell.send_goal(&start);
    cell.run_until(t + 0.4);
    assert!(cell.speed() > 0.05, "the arm must be moving back");
    cell.cam1_on = false;
    let lost = wall_seconds() - cell.t0;
    // The decision within a frame period plus max_frame_age, then the stop itself.
    let rest_by = lost + period + safety.max_frame_age + safety.latency + 1.25 * stop + LAG + 0.05;
    cell.run_until(rest_by);
    assert!(
        cell.speed() < 1e-9,
        "camera 1 lost at {lost:.2} s, the arm still moves at {rest_by:.2} s"
    );
    assert!(!cell.at(&start), "it stopped on the way");
    // Camera 1 back: the arm goes on; argus is killed mid-motion.
    cell.cam1_on = true;
    let t = wall_seconds() - cell.t0;
    let mut moving = false;
    while !moving {
        assert!(
            wall_seconds() - cell.t0 < t + 5.0,
            "the arm never moved again"
        );
        let t = wall_seconds() - cell.t0;
        cell.run_until(t + 0.05);
        moving = cell.speed() > 0.05;
    }
    let log = argus.log();
    drop(argus);
    let killed = wall_seconds() - cell.t0;
    let rest_by = killed + safety.latency + period + 0.01 + 1.25 * stop + LAG;
    cell.run_until(rest_by + 0.1);
    assert!(cell.speed() < 1e-9, "the arm still moves after argus died");
    assert!(cell.min_clearance > 0.0);
    let late = log.iter().filter(|l| l.contains("late")).count();
    let gaps = log
        .iter()
        .filter(|l| l.contains("after the previous one"))
        .count();
    println!(
        "{} trajectories received, {} decisions, {late} late decisions, {gaps} late frame sets",
        cell.received,
        cell.decisions.len()
    );
    // Bad messages: one line each, and argus went on.
    let has = |s: &str| log.iter().any(|l| l.contains(s));
    assert!(
        has("camera 'cam1': pose from /tf_static (cam1_optical → cam1_optical_mount → world)"),
        "{log:?}"
    );
    assert!(has("camera_info disagrees with the cell: fx"), "{log:?}");
    assert!(has("agrees with the cell again"), "{log:?}");
    assert!(has("image encoding 'yuv422' is not read"), "{log:?}");
    assert!(has("joint state"), "{log:?}");
    assert!(
        cell.camera_notes.iter().any(|n| n.contains("cam1")),
        "camera 1's loss in /diagnostics: {:?}",
        cell.camera_notes
    );
}
