//! [`NodeCore`] over DDS: subscriptions feed it, its outputs are published, until asked to
//! stop; then a stop trajectory is published.
//!
//! Readers are best-effort (they match best-effort and reliable writers alike: camera drivers
//! often publish best-effort, `joint_state_broadcaster` reliable); requests (`~/goal`,
//! `~/stop`, `~/resume`) and writers are reliable. A camera whose `camera_info` disagrees with
//! the cell has its frames dropped until it agrees (it then vouches for nothing); a message
//! that cannot be read is one log line and one diagnostics note. Besides `~/goal`, a goal may
//! come by name on `~/named_goal` (`std_msgs/String`, an SRDF group state), and
//! `~/capture_reference` (`std_msgs/Empty`) takes the next frame sets as the references.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration as StdDuration, SystemTime, UNIX_EPOCH};

use argus_checker::camera::ImageStream;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{
    Context, ContextOptions, Name, Node, NodeName, NodeOptions, Publisher, QosProfile, Subscription,
};
use thiserror::Error;

use super::core::NodeCore;
use super::outputs::Output;
use crate::camera_info::{camera as published_camera, disagreement};
use crate::image_msg::{rgb_from_compressed, rgb_from_image};
use crate::joint_state::seconds;
use crate::msgs::{
    CameraInfo, Clock, CompressedImage, DiagnosticArray, Empty, Image, JointState, JointTrajectory,
    RosMessage, StringMsg,
};

/// One camera's topics.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraTopics {
    /// `sensor_msgs/Image`, or `sensor_msgs/CompressedImage` when `compressed`.
    pub image: String,
    /// Whether the image topic carries compressed images.
    pub compressed: bool,
    /// `sensor_msgs/CameraInfo`, checked against the cell's camera, if any.
    pub camera_info: Option<String>,
    /// Raw or rectified images (how a published calibration is read).
    pub stream: ImageStream,
}

/// Where the node sits in the ROS graph.
#[derive(Clone, Debug, PartialEq)]
pub struct DdsConfig {
    /// DDS domain.
    pub domain: u16,
    /// Node name.
    pub node: String,
    /// Node namespace (`/` or `/a/b`).
    pub namespace: String,
    /// `sensor_msgs/JointState` of the arm.
    pub joint_states: String,
    /// The controller's `trajectory_msgs/JointTrajectory` topic.
    pub trajectory: String,
    /// Per camera, in the cell's camera order.
    pub cameras: Vec<CameraTopics>,
    /// Time from `/clock` instead of the system clock.
    pub use_sim_time: bool,
    /// Publish each camera's overlay on `~/overlay/<camera>` (`sensor_msgs/Image`).
    pub overlays: bool,
    /// Sensor readers (images, calibrations, joint states) reliable instead of best-effort.
    pub sensor_reliable: bool,
    /// History depth of every reader and writer, at least 1.
    pub history_depth: u32,
    /// The cell's camera names, in order (for the overlay topics).
    pub camera_names: Vec<String>,
}

/// Why the node could not join the ROS graph.
#[derive(Debug, Error)]
pub enum DdsError {
    /// A topic or node name ROS refuses.
    #[error("name '{name}': {reason}")]
    Name {
        /// The name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// DDS refused to create an entity.
    #[error("cannot create the {what}: {source}")]
    Create {
        /// The participant, node, topic, reader or writer (with its topic).
        what: String,
        /// DDS's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

pub(crate) fn create<T, E: std::error::Error + Send + Sync + 'static>(
    what: impl Into<String>,
    r: Result<T, E>,
) -> Result<T, DdsError> {
    r.map_err(|e| DdsError::Create {
        what: what.into(),
        source: Box::new(e),
    })
}

/// What a run of the node did, for the caller's summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunCounts {
    /// Frames received (all cameras).
    pub frames: usize,
    /// Joint states received.
    pub joint_states: usize,
    /// Trajectories published.
    pub trajectories: usize,
    /// Messages that could not be used.
    pub bad_messages: usize,
}

fn depth(c: &DdsConfig) -> History {
    History::KeepLast {
        depth: c.history_depth.clamp(1, 1000) as usize,
    }
}

fn reader_qos(c: &DdsConfig) -> QosProfile {
    let q = QosProfile::subscription_default()
        .durability(Durability::Volatile)
        .history(depth(c));
    if c.sensor_reliable {
        q.reliability_reliable(WhenFull::DEFAULT)
    } else {
        q.reliability(Reliability::BestEffort)
    }
}

fn request_qos(c: &DdsConfig) -> QosProfile {
    QosProfile::subscription_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(depth(c))
}

fn writer_qos(c: &DdsConfig) -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(depth(c))
}

/// `topic` as a ROS name: `~/x` is private to the node, `/x` absolute, `x` relative.
fn resolve(topic: &str, namespace: &str, node: &str) -> Result<Name, DdsError> {
    let full = match topic.strip_prefix("~/") {
        Some(rest) => format!("{}/{node}/{rest}", namespace.trim_end_matches('/')),
        None => topic.to_string(),
    };
    Name::parse(&full).map_err(|e| DdsError::Name {
        name: topic.to_string(),
        reason: format!("{e:?}"),
    })
}

/// The subscriptions and publishers of one node.
struct Endpoints {
    images: Vec<CameraReader>,
    infos: Vec<Option<Subscription<CameraInfo>>>,
    joints: Subscription<JointState>,
    goal: Subscription<JointState>,
    named_goal: Subscription<StringMsg>,
    capture: Subscription<Empty>,
    stop: Subscription<Empty>,
    resume: Subscription<Empty>,
    clock: Option<Subscription<Clock>>,
    trajectory: Publisher<JointTrajectory>,
    diagnostics: Publisher<DiagnosticArray>,
    overlays: Vec<Publisher<Image>>,
}

enum CameraReader {
    Raw(Subscription<Image>),
    Compressed(Subscription<CompressedImage>),
}

struct Graph<'a> {
    node: &'a mut Node,
    config: &'a DdsConfig,
}

/// A participant on `domain` with node `namespace`/`name`, spinning on its own thread.
pub(crate) fn join(domain: u16, namespace: &str, name: &str) -> Result<Node, DdsError> {
    let ctx = create(
        format!("DDS participant on domain {domain}"),
        Context::with_options(ContextOptions::new().domain_id(domain)),
    )?;
    let node_name = NodeName::new(namespace, name).map_err(|e| DdsError::Name {
        name: format!("{namespace}/{name}"),
        reason: format!("{e:?}"),
    })?;
    let mut node = create("node", ctx.new_node(node_name, NodeOptions::new()))?;
    let spinner = create("node spinner", node.spinner())?;
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    Ok(node)
}

/// A reader of `M` on the resolved topic `name` (`topic` as written, for errors).
pub(crate) fn subscribe<M: RosMessage>(
    node: &mut Node,
    name: &Name,
    topic: &str,
    qos: QosProfile,
) -> Result<Subscription<M>, DdsError> {
    let t = create(
        format!("topic {topic}"),
        node.create_topic(name, M::type_name(), &qos),
    )?;
    create(
        format!("reader of {topic}"),
        node.create_subscription::<M>(&t, Some(qos)),
    )
}

impl Graph<'_> {
    fn reader<M: RosMessage>(
        &mut self,
        topic: &str,
        qos: QosProfile,
    ) -> Result<Subscription<M>, DdsError> {
        let name = resolve(topic, &self.config.namespace, &self.config.node)?;
        subscribe(self.node, &name, topic, qos)
    }

    fn writer<M: RosMessage>(&mut self, topic: &str) -> Result<Publisher<M>, DdsError> {
        let name = resolve(topic, &self.config.namespace, &self.config.node)?;
        let qos = writer_qos(self.config);
        let t = create(
            format!("topic {topic}"),
            self.node.create_topic(&name, M::type_name(), &qos),
        )?;
        create(
            format!("writer of {topic}"),
            self.node.create_publisher::<M>(&t, Some(qos)),
        )
    }

    fn endpoints(&mut self) -> Result<Endpoints, DdsError> {
        let c = self.config;
        let mut images = Vec::new();
        let mut infos = Vec::new();
        for cam in &c.cameras {
            images.push(if cam.compressed {
                CameraReader::Compressed(self.reader(&cam.image, reader_qos(c))?)
            } else {
                CameraReader::Raw(self.reader(&cam.image, reader_qos(c))?)
            });
            infos.push(match &cam.camera_info {
                Some(t) => Some(self.reader(t, reader_qos(c))?),
                None => None,
            });
        }
        Ok(Endpoints {
            images,
            infos,
            joints: self.reader(&c.joint_states, reader_qos(c))?,
            goal: self.reader("~/goal", request_qos(c))?,
            named_goal: self.reader("~/named_goal", request_qos(c))?,
            capture: self.reader("~/capture_reference", request_qos(c))?,
            stop: self.reader("~/stop", request_qos(c))?,
            resume: self.reader("~/resume", request_qos(c))?,
            clock: if c.use_sim_time {
                Some(self.reader("/clock", reader_qos(c))?)
            } else {
                None
            },
            trajectory: self.writer(&c.trajectory)?,
            diagnostics: self.writer("/diagnostics")?,
            overlays: if c.overlays {
                c.camera_names
                    .iter()
                    .map(|n| self.writer(&format!("~/overlay/{n}")))
                    .collect::<Result<_, _>>()?
            } else {
                Vec::new()
            },
        })
    }
}

/// Runs `core` on the ROS graph until `shutdown` is set, then publishes a stop. Each log line
/// goes to `log`.
///
/// # Errors
///
/// A name ROS refuses, or DDS refusing to create the participant, node, topics, readers or
/// writers. Once running, nothing stops the node but `shutdown`.
pub fn run(
    mut core: NodeCore,
    config: &DdsConfig,
    shutdown: &AtomicBool,
    log: &mut dyn FnMut(&str),
) -> Result<RunCounts, DdsError> {
    let mut node = join(config.domain, &config.namespace, &config.node)?;
    let ep = Graph {
        node: &mut node,
        config,
    }
    .endpoints()?;
    let mut counts = RunCounts::default();
    let mut refused: Vec<bool> = vec![false; config.cameras.len()];
    let mut sim_now: Option<f64> = None;
    let cameras = core.cameras();
    while !shutdown.load(Ordering::Acquire) {
        if let Some(clock) = &ep.clock {
            while let Ok(Some((c, _))) = clock.take() {
                sim_now = Some(seconds(&c.clock));
            }
        }
        let now = match (config.use_sim_time, sim_now) {
            (false, _) => wall_seconds(),
            (true, Some(t)) => t,
            (true, None) => {
                std::thread::sleep(StdDuration::from_millis(1));
                continue;
            }
        };
        let mut out = Vec::new();
        for (k, info) in ep.infos.iter().enumerate() {
            let Some(info) = info else { continue };
            while let Ok(Some((msg, _))) = info.take() {
                let topic = config.cameras[k].camera_info.as_deref().unwrap_or("");
                let cell = &cameras[k];
                let verdict = published_camera(
                    &msg,
                    topic,
                    config.cameras[k].stream,
                    cell.name(),
                    *cell.world_from_optical(),
                )
                .map(|p| disagreement(cell, &p));
                let bad = match verdict {
                    Ok(None) => None,
                    Ok(Some(line)) => Some(format!("camera_info disagrees with the cell: {line}")),
                    Err(e) => Some(e.to_string()),
                };
                match (bad, refused[k]) {
                    (Some(line), false) => {
                        refused[k] = true;
                        counts.bad_messages += 1;
                        out.push(Output::Log(format!("camera '{}': {line}", cell.name())));
                        core.note(k, Some(line));
                        core.forget_frames(k);
                    }
                    (None, true) => {
                        refused[k] = false;
                        out.push(Output::Log(format!(
                            "camera '{}': camera_info agrees with the cell again",
                            cell.name()
                        )));
                        core.note(k, None);
                    }
                    _ => {}
                }
            }
        }
        for (k, reader) in ep.images.iter().enumerate() {
            loop {
                let decoded = match reader {
                    CameraReader::Raw(s) => match s.take() {
                        Ok(Some((m, _))) => Some((seconds(&m.header.stamp), rgb_from_image(&m))),
                        _ => None,
                    },
                    CameraReader::Compressed(s) => match s.take() {
                        Ok(Some((m, _))) => {
                            Some((seconds(&m.header.stamp), rgb_from_compressed(&m)))
                        }
                        _ => None,
                    },
                };
                let Some((stamp, frame)) = decoded else { break };
                counts.frames += 1;
                match frame {
                    _ if refused[k] => {}
                    Ok(img) => out.extend(core.on_frame(k, stamp, img, now)),
                    Err(e) => {
                        counts.bad_messages += 1;
                        out.extend(core.on_bad_message(k, &e));
                    }
                }
            }
        }
        while let Ok(Some((msg, _))) = ep.joints.take() {
            counts.joint_states += 1;
            out.extend(core.on_joint_state(&msg, now));
        }
        while let Ok(Some((msg, _))) = ep.goal.take() {
            out.extend(core.on_goal(&msg, now));
        }
        while let Ok(Some((msg, _))) = ep.named_goal.take() {
            out.extend(core.on_named_goal(&msg.data, now));
        }
        while let Ok(Some(_)) = ep.capture.take() {
            out.extend(core.on_capture_reference());
        }
        while let Ok(Some(_)) = ep.stop.take() {
            out.extend(core.on_stop(now));
        }
        while let Ok(Some(_)) = ep.resume.take() {
            out.extend(core.on_resume());
        }
        // Read again once the decision is made (simulated time from the newest /clock).
        let latest = std::cell::Cell::new(sim_now);
        let clock = || {
            if !config.use_sim_time {
                return wall_seconds();
            }
            if let Some(c) = &ep.clock {
                while let Ok(Some((m, _))) = c.take() {
                    latest.set(Some(seconds(&m.clock)));
                }
            }
            latest.get().unwrap_or(now)
        };
        out.extend(core.poll(now, &clock));
        sim_now = latest.get();
        if out.is_empty() {
            std::thread::sleep(StdDuration::from_micros(500));
        }
        publish(&ep, out, &mut counts, log);
        let later = core.after_publish();
        publish(&ep, later, &mut counts, log);
    }
    let now = sim_now
        .filter(|_| config.use_sim_time)
        .unwrap_or_else(wall_seconds);
    let out = core.shutdown(now);
    publish(&ep, out, &mut counts, log);
    let out = core.finish_recording();
    publish(&ep, out, &mut counts, log);
    Ok(counts)
}

fn publish(ep: &Endpoints, out: Vec<Output>, counts: &mut RunCounts, log: &mut dyn FnMut(&str)) {
    for o in out {
        match o {
            Output::Trajectory(c) => {
                counts.trajectories += 1;
                if let Err(e) = ep.trajectory.publish(c.message) {
                    log(&format!("cannot publish the trajectory: {e:?}"));
                }
            }
            Output::Diagnostics(d) => {
                if let Err(e) = ep.diagnostics.publish(d) {
                    log(&format!("cannot publish diagnostics: {e:?}"));
                }
            }
            Output::Log(line) => log(&line),
            Output::Overlay {
                camera,
                stamp,
                image,
            } => {
                if let Some(w) = ep.overlays.get(camera) {
                    let header = crate::msgs::Header::new(crate::joint_state::stamp(stamp), "");
                    if let Err(e) = w.publish(crate::image_msg::image_from_rgb(&image, header)) {
                        log(&format!("cannot publish an overlay: {e:?}"));
                    }
                }
            }
        }
    }
}

/// The system clock, seconds since the Unix epoch (ROS time without `use_sim_time`).
pub fn wall_seconds() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}
