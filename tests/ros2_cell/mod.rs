//! The simulated cell of the `argus ros2` process tests: the node as a child process, and a
//! cell that streams rendered frames of `ros2/tests/cells/walk_in.toml` (two cameras at
//! 160x120, one raw `sensor_msgs/Image` with its `camera_info`, one PNG `CompressedImage`),
//! publishes joint states of a simulated arm under `joint_trajectory_controller` (newest
//! trajectory from its stamp, quintic interpolation, 5 ms lag) and plays the trajectories
//! argus publishes, measuring the ground-truth clearance as it goes.
//!
//! The cell's topics may carry a prefix ([`Topics::prefixed`]), for a relay between the cell
//! and argus that republishes them under their plain names.

#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration as StdDuration, Instant};

use argus_ros2::image_msg::{compressed_png, image_from_rgb};
use argus_ros2::joint_state::{joint_state, stamp};
use argus_ros2::msgs::*;
use argus_ros2::node::wall_seconds;
use argus_scenarios::LoadedScenario;
use argus_scenarios::run::{FrameRenderer, clearance_at, run_section};
use ros2_client::{Node, Publisher, Subscription};

use crate::node_common::cell::{reader, writer};
use crate::node_common::sim_arm::SimArm;

/// The controller's lag behind a trajectory's arrival, seconds.
pub const LAG: f64 = 0.005;

/// The test cell.
pub fn cell_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("ros2/tests/cells/walk_in.toml")
}

/// The test cell, rewritten by `edit` into `dir` with its URDF path made absolute.
pub fn edited_cell(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(cell_path()).unwrap();
    let urdf = "../../../scenarios/library/robots/ur5.urdf";
    assert!(text.contains(urdf));
    let absolute = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library/robots/ur5.urdf");
    let text = edit(text.replace(urdf, absolute.to_str().unwrap()));
    let path = dir.join("cell.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// The test cell with camera 1's pose left out and taken from `/tf_static` frame
/// `cam1_optical` instead, written into `dir`.
pub fn cell_with_camera1_on_tf(dir: &Path) -> PathBuf {
    edited_cell(dir, |text| {
        let pose = "position = [-1.75, 1.75, 2.6]\nlook_at = [0.0, 0.0, 0.75]\n";
        let ros2 = "image = \"/cam1/image_raw/compressed\"\n";
        assert!(text.contains(pose) && text.contains(ros2));
        text.replace(pose, "")
            .replace(ros2, &format!("{ros2}tf_frame = \"cam1_optical\"\n"))
    })
}

/// The calibration of `cam` as its driver publishes it (no distortion; `fx_scale` = 1 agrees
/// with the cell).
pub fn camera_info(cam: &argus_checker::Camera, t: f64, fx_scale: f64) -> CameraInfo {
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
pub struct Argus {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

impl Argus {
    /// `argus ros2 CELL --domain DOMAIN --duration 90`.
    pub fn start(cell: &Path, domain: u16) -> Argus {
        let mut child = Command::new(env!("CARGO_BIN_EXE_argus"))
            .args(["ros2", cell.to_str().unwrap(), "--domain"])
            .arg(domain.to_string())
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

    /// Its log so far.
    pub fn log(&self) -> Vec<String> {
        self.lines.lock().unwrap().clone()
    }
}

impl Drop for Argus {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The cell side's topic names.
pub struct Topics {
    prefix: String,
}

impl Topics {
    /// The topics argus reads and writes, as the cell file names them.
    pub fn plain() -> Self {
        Topics {
            prefix: String::new(),
        }
    }

    /// Each topic under `/<prefix>_in` (what the cell writes) or `/<prefix>_out` (what it
    /// reads).
    pub fn prefixed(prefix: &str) -> Self {
        Topics {
            prefix: prefix.into(),
        }
    }

    fn input(&self, topic: &str) -> String {
        match self.prefix.as_str() {
            "" => topic.into(),
            p => format!("/{p}_in{topic}"),
        }
    }

    fn output(&self, topic: &str) -> String {
        match self.prefix.as_str() {
            "" => topic.into(),
            p => format!("/{p}_out{topic}"),
        }
    }
}

/// The simulated cell: publishers, readers, the arm and the scenario.
pub struct Cell<'a> {
    pub loaded: &'a LoadedScenario,
    renderer: FrameRenderer<'a>,
    pub arm: SimArm,
    pub image0: Publisher<Image>,
    image1: Publisher<CompressedImage>,
    info0: Publisher<CameraInfo>,
    pub joints: Publisher<JointState>,
    goal: Publisher<JointState>,
    trajectories: Subscription<JointTrajectory>,
    diagnostics: Subscription<DiagnosticArray>,
    /// Wall time of scenario time 0.
    pub t0: f64,
    frame: usize,
    next_frame: f64,
    pub next_joint: f64,
    pub next_info: f64,
    next_truth: f64,
    /// Publish camera 1's frames.
    pub cam1_on: bool,
    /// Scale of the published fx of camera 0 (1: agrees).
    pub fx_scale: f64,
    /// Trajectories received from argus.
    pub received: usize,
    /// (scenario time, decision) from `/diagnostics`.
    pub decisions: Vec<(f64, String)>,
    /// Camera statuses that were not OK, as `name: message`.
    pub camera_notes: Vec<String>,
    /// The least ground-truth clearance of the arm so far, metres.
    pub min_clearance: f64,
}

impl<'a> Cell<'a> {
    /// The cell on `node`, its arm at `start`, scenario time 0 now.
    pub fn new(
        loaded: &'a LoadedScenario,
        node: &mut Node,
        topics: &Topics,
        start: &[f64],
    ) -> Self {
        let now = wall_seconds();
        Cell {
            loaded,
            renderer: FrameRenderer::new(loaded),
            arm: SimArm::new(start, LAG),
            image0: writer(node, &topics.input("/cam0/image_raw")),
            image1: writer(node, &topics.input("/cam1/image_raw/compressed")),
            info0: writer(node, &topics.input("/cam0/camera_info")),
            joints: writer(node, &topics.input("/joint_states")),
            goal: writer(node, &topics.input("/argus/goal")),
            trajectories: reader(
                node,
                &topics.output("/joint_trajectory_controller/joint_trajectory"),
            ),
            diagnostics: reader(node, &topics.output("/diagnostics")),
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
        }
    }

    /// Runs the cell until scenario time `until`, with argus alive or not.
    pub fn run_until(&mut self, until: f64) {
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

    /// Holds the scenario at time 0 until argus publishes its first trajectory (loaded,
    /// discovered, deciding), at most `limit` seconds; then scenario time 0 is now.
    pub fn wait_for_argus(&mut self, argus: &Argus, limit: f64) {
        let started = Instant::now();
        while self.received == 0 {
            assert!(
                started.elapsed() < StdDuration::from_secs_f64(limit),
                "no trajectory from argus in {limit} s: {:?}",
                argus.log()
            );
            self.t0 = wall_seconds();
            self.run_until(0.05);
        }
        self.t0 = wall_seconds();
    }

    /// Sends `q` as the goal on `~/goal`.
    pub fn send_goal(&mut self, q: &[f64]) {
        let robot = self.loaded.checker.robot();
        self.goal
            .publish(joint_state(robot, wall_seconds(), q))
            .unwrap();
    }

    /// Sends `goal` every 0.1 s until the arm rests there; the scenario time of arrival. Fails
    /// past scenario time `deadline`.
    pub fn drive_to(&mut self, goal: &[f64], deadline: f64) -> f64 {
        self.send_goal(goal);
        while !self.at(goal) {
            let t = wall_seconds() - self.t0;
            assert!(
                t < deadline,
                "not at the goal by {deadline} s: {:?}",
                self.decisions
            );
            self.run_until(t + 0.1);
            self.send_goal(goal);
        }
        wall_seconds() - self.t0
    }

    /// The arm's fastest joint speed now.
    pub fn speed(&self) -> f64 {
        let (_, v) = self.arm.state(wall_seconds());
        v.iter().map(|x| x.abs()).fold(0.0, f64::max)
    }

    /// Whether the arm rests at `q`.
    pub fn at(&self, q: &[f64]) -> bool {
        let (p, v) = self.arm.state(wall_seconds());
        let off = argus_planner::space::euclidean(&p, q);
        off < 1e-3 && v.iter().all(|x| x.abs() < 1e-9)
    }
}
