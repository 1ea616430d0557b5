//! [`NodeCore`]: frames, joint states, goals and requests in; trajectories, diagnostics and
//! log lines out (the rules are in the module docs of [`crate::node`]).

use std::sync::Arc;

use argus_cell::{
    CellError, FrameCollector, FrameReport, FrameSetError, ImageReplanner, JointHistory,
    JointHistoryError, KnownGeometry, ReplanTask, SafetyConfig,
};
use argus_checker::Checker;
use argus_planner::replan::{ReplanConfig, TimedMotion};
use argus_planner::timing::TimingLimits;
use image::RgbImage;
use thiserror::Error;

use super::outputs::{Output, diagnostics, hold_trajectory, status};
use crate::MessageError;
use crate::joint_state::configuration;
use crate::msgs::{DiagnosticStatus, JointState};
use crate::trajectory::{Commanded, joint_trajectory};

/// What the node decides with: the cell's checker and known geometry, the arm's limits and
/// the re-planning and safety parameters.
#[derive(Clone)]
pub struct CellParts {
    /// The image checker (cameras, references, robot).
    pub checker: Arc<Checker>,
    /// Static geometry and self-collision.
    pub known: Arc<KnownGeometry>,
    /// Joint velocity and acceleration limits.
    pub limits: TimingLimits,
    /// Re-planning parameters (planner, latency, blending).
    pub config: ReplanConfig,
    /// Person speed, frame period, frame health, tracking tolerance.
    pub safety: SafetyConfig,
}

/// The node's own settings (from the cell file's `[ros2]` table).
#[derive(Clone, Debug, PartialEq)]
pub struct NodeSettings {
    /// Name in diagnostics.
    pub name: String,
    /// Frames captured within this many seconds of a set's newest one belong to it.
    pub window: f64,
    /// Largest gap between the joint states a camera's joint state is interpolated between.
    pub joint_gap: f64,
    /// How much later than the safety's frame period a frame set may come, seconds: the node
    /// runs with frame period + jitter as the longest time between sets (the certified
    /// horizon and the reach both cover it).
    pub frame_jitter: f64,
    /// Largest time between the points of a published trajectory, seconds.
    pub trajectory_period: f64,
    /// `frame_id` of the published trajectories.
    pub frame_id: String,
    /// Publish each camera's overlay after every frame set.
    pub overlays: bool,
    /// Frame sets a reference capture takes (`~/capture_reference`), at least 1.
    pub reference_sets: usize,
    /// How far (joint-space norm) a measured state may be from the published motion, beyond
    /// the controller's interpolation bound, before the arm is held where it is.
    pub tracking_tolerance: f64,
}

/// Why a node cannot be set up.
#[derive(Debug, Error)]
pub enum NodeError {
    /// The frame-set window was refused.
    #[error("frame sets: {0}")]
    FrameSet(#[from] FrameSetError),
    /// The joint gap was refused.
    #[error("joint history: {0}")]
    Joints(#[from] JointHistoryError),
    /// The re-planning loop refused its parameters.
    #[error(transparent)]
    Cell(#[from] CellError),
    /// A trajectory period that is not a positive number of seconds.
    #[error("trajectory period {0} s must be a positive number of seconds")]
    TrajectoryPeriod(f64),
    /// A frame jitter that is negative or not a number.
    #[error("frame jitter {0} s must be a number of seconds >= 0")]
    FrameJitter(f64),
}

/// The last trajectory published: what the arm executes until the next one.
#[derive(Clone, Debug)]
struct Published {
    /// Time of the frame set it was decided on.
    set_t: f64,
    /// The motion, ending at rest.
    motion: TimedMotion,
    /// How far the controller's interpolation may leave it, per joint.
    deviation: Vec<f64>,
}

/// The node without DDS (see [`crate::node`]).
pub struct NodeCore {
    parts: CellParts,
    settings: NodeSettings,
    names: Vec<String>,
    frames: FrameCollector,
    history: JointHistory,
    replanner: Option<ImageReplanner>,
    goal: Option<Vec<f64>>,
    held: bool,
    last_set: Option<f64>,
    waiting_since: Option<f64>,
    published: Option<Published>,
    notes: Vec<Option<String>>,
    recorder: Option<super::record::Recorder>,
    named: Option<argus_checker::robot::Srdf>,
    capture: Option<Capture>,
    overlay_due: Option<f64>,
}

/// A reference capture in progress: per camera, frames with the joint state at their capture.
struct Capture {
    frames: Vec<Vec<(RgbImage, Vec<f64>)>>,
    sets: usize,
}

impl NodeCore {
    /// A node for the cell `parts` that has received nothing yet.
    ///
    /// # Errors
    ///
    /// A window, joint gap or trajectory period that is not a positive number of seconds, a
    /// negative frame jitter.
    pub fn new(mut parts: CellParts, settings: NodeSettings) -> Result<Self, NodeError> {
        let p = settings.trajectory_period;
        if !(p.is_finite() && p > 0.0) {
            return Err(NodeError::TrajectoryPeriod(p));
        }
        let j = settings.frame_jitter;
        if !(j.is_finite() && j >= 0.0) {
            return Err(NodeError::FrameJitter(j));
        }
        // A creep must be at rest before the next set's decision acts: sets come at least
        // `period − jitter` apart, so a creep that long is never braked by the next one
        // (its certificate is its own, so any window up to the grown period is safe).
        if parts.config.creep.is_none() {
            let shortest = parts.safety.frame_period - j;
            parts.config.creep = Some(if shortest > 0.0 {
                shortest
            } else {
                parts.safety.frame_period + j
            });
        }
        parts.safety.frame_period += j;
        let cameras = parts.checker.cameras().len();
        let dof = parts.checker.robot().dof();
        let frames = FrameCollector::new(cameras, settings.window)?;
        // Keep what the oldest frame of a set can need, and more.
        let keep = 4.0 * (settings.window + parts.safety.health.max_frame_age + settings.joint_gap);
        let history = JointHistory::new(dof, settings.joint_gap, keep)?;
        let names = parts
            .checker
            .robot()
            .joint_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        Ok(NodeCore {
            parts,
            settings,
            names,
            frames,
            history,
            replanner: None,
            goal: None,
            held: false,
            last_set: None,
            waiting_since: None,
            published: None,
            notes: vec![None; cameras],
            recorder: None,
            named: None,
            capture: None,
            overlay_due: None,
        })
    }

    /// The longest time between frame sets the node certifies for: the safety's frame period
    /// plus the jitter, seconds.
    pub fn frame_period(&self) -> f64 {
        self.parts.safety.frame_period
    }

    /// How long a creep out of the growth may take, seconds ([`ReplanConfig::creep`]): the
    /// shortest time between frame sets, the frame period less the jitter (the grown period
    /// when the jitter is not shorter than the period).
    pub fn creep_window(&self) -> Option<f64> {
        self.parts.config.creep
    }

    /// The robot's named states (SRDF `<group_state>`s) for [`on_named_goal`](Self::on_named_goal).
    pub fn named_states(&mut self, srdf: argus_checker::robot::Srdf) {
        self.named = Some(srdf);
    }

    /// A goal by name (an SRDF group state naming every configuration joint), received at `now`.
    pub fn on_named_goal(&mut self, name: &str, now: f64) -> Vec<Output> {
        let Some(state) = self.named.as_ref().and_then(|s| s.state(name)) else {
            return vec![Output::Log(format!(
                "named goal '{name}': no such group state in the robot's SRDF"
            ))];
        };
        let msg = JointState {
            header: crate::msgs::Header::new(crate::joint_state::stamp(now), ""),
            name: state.joints.keys().cloned().collect(),
            position: state.joints.values().copied().collect(),
            velocity: Vec::new(),
            effort: Vec::new(),
        };
        self.on_goal(&msg, now)
    }

    /// Starts a reference capture (`~/capture_reference`): the next
    /// [`NodeSettings::reference_sets`] frame sets are taken as robot-free references, the
    /// robot masked out at each frame's joint state, and installed (pixels the robot hid in
    /// every frame count as unseen: [`Checker::set_built_reference`](argus_checker::Checker::set_built_reference)). The request says the cell
    /// holds no person and nothing that is not part of it: frames are never taken as
    /// references otherwise.
    pub fn on_capture_reference(&mut self) -> Vec<Output> {
        let cameras = self.parts.checker.cameras().len();
        self.capture = Some(Capture {
            frames: vec![Vec::new(); cameras],
            sets: 0,
        });
        vec![Output::Log(format!(
            "capturing a reference from the next {} frame sets",
            self.settings.reference_sets.max(1)
        ))]
    }
}

/// The parts of a node a reference capture changes.
struct CaptureTarget<'a> {
    capture: &'a mut Option<Capture>,
    parts: &'a mut CellParts,
    replanner: &'a mut Option<ImageReplanner>,
    sets: usize,
}

impl CaptureTarget<'_> {
    /// Installs the references of a capture that has all its frame sets.
    fn finish(self) -> Vec<Output> {
        if self
            .capture
            .as_ref()
            .is_none_or(|c| c.sets < self.sets.max(1))
        {
            return Vec::new();
        }
        let Some(c) = self.capture.take() else {
            return Vec::new();
        };
        let mut checker = (*self.parts.checker).clone();
        let mut out = Vec::new();
        for (k, frames) in c.frames.iter().enumerate() {
            let name = checker.cameras()[k].name().to_string();
            let built = checker.build_reference(k, frames);
            match built.and_then(|b| {
                let hidden = b.never_free.count();
                checker.set_built_reference(k, &b).map(|_| hidden)
            }) {
                Ok(hidden) => out.push(Output::Log(format!(
                    "camera '{name}': reference captured from {} frames ({hidden} pixels never seen free of the robot: unseen until the next capture)",
                    frames.len()
                ))),
                Err(e) => {
                    out.push(Output::Log(format!(
                        "camera '{name}': no reference captured, the old one is kept: {e}"
                    )));
                    return out;
                }
            }
        }
        let checker = Arc::new(checker);
        if let Some(rp) = self.replanner.as_mut()
            && let Err(e) = rp.set_checker(checker.clone())
        {
            out.push(Output::Log(format!("reference not installed: {e}")));
            return out;
        }
        self.parts.checker = checker;
        out
    }
}

impl NodeCore {
    /// Records every frame set decided on, and the goals, with `recorder` (`--record`).
    pub fn record(&mut self, recorder: super::record::Recorder) {
        self.recorder = Some(recorder);
    }

    /// The cell's cameras, in order.
    pub fn cameras(&self) -> Vec<argus_checker::Camera> {
        self.parts.checker.cameras().to_vec()
    }

    /// Sets (or, with `None`, clears) the note camera `cam`'s diagnostics carry (a calibration
    /// that disagrees, a stream refused).
    pub fn note(&mut self, cam: usize, note: Option<String>) {
        if let Some(n) = self.notes.get_mut(cam) {
            *n = note;
        }
    }

    /// The robot's joint names, in the order of the published trajectories.
    pub fn joint_names(&self) -> &[String] {
        &self.names
    }

    /// The re-planning loop, once the first joint state has arrived.
    pub fn replanner(&self) -> Option<&ImageReplanner> {
        self.replanner.as_ref()
    }

    /// Whether a stop request holds the arm.
    pub fn held(&self) -> bool {
        self.held
    }

    /// Camera `cam`'s frame captured at `stamp`, received at `now`. A frame of the wrong size
    /// is refused with a log line (the camera keeps its previous frame, which ages).
    pub fn on_frame(&mut self, cam: usize, stamp: f64, frame: RgbImage, now: f64) -> Vec<Output> {
        let Some(camera) = self.parts.checker.cameras().get(cam) else {
            return vec![Output::Log(format!(
                "frame for camera {cam}: no such camera"
            ))];
        };
        if frame.dimensions() != (camera.width(), camera.height()) {
            let line = format!(
                "camera '{}': image is {}x{}, the camera is {}x{}",
                camera.name(),
                frame.width(),
                frame.height(),
                camera.width(),
                camera.height()
            );
            self.notes[cam] = Some(line.clone());
            return vec![Output::Log(line)];
        }
        match self.frames.offer(cam, stamp, frame) {
            Ok(true) => {
                self.notes[cam] = None;
                if self.last_set.is_none_or(|l| stamp > l) && self.waiting_since.is_none() {
                    self.waiting_since = Some(now);
                }
                Vec::new()
            }
            Ok(false) => Vec::new(),
            Err(e) => {
                let line = format!("camera '{}': {e}", camera.name());
                self.notes[cam] = Some(line.clone());
                vec![Output::Log(line)]
            }
        }
    }

    /// A message for camera `cam` that could not be read (encoding, size, calibration): one
    /// log line, and the camera's diagnostics say it until a good frame arrives.
    pub fn on_bad_message(&mut self, cam: usize, error: &MessageError) -> Vec<Output> {
        let name = self.parts.checker.cameras().get(cam).map_or_else(
            || format!("camera {cam}"),
            |c| format!("camera '{}'", c.name()),
        );
        let line = format!("{name}: {error}");
        if let Some(n) = self.notes.get_mut(cam) {
            *n = Some(line.clone());
        }
        vec![Output::Log(line)]
    }

    /// A joint state of the arm, received at `now`. A state off the published motion by more
    /// than the tolerance plus the controller's interpolation bound stops the arm where it is.
    pub fn on_joint_state(&mut self, msg: &JointState, now: f64) -> Vec<Output> {
        let (t, q) = match configuration(self.parts.checker.robot(), msg) {
            Ok(v) => v,
            Err(e) => return vec![Output::Log(format!("joint state: {e}"))],
        };
        if let Err(e) = self.history.push(t, &q) {
            return vec![Output::Log(format!("joint state: {e}"))];
        }
        if self.replanner.is_none() {
            return self.start(t, &q);
        }
        self.track(t, &q, now)
    }

    /// A new goal by joint names, received at `now` (taken from the next frame set on).
    pub fn on_goal(&mut self, msg: &JointState, now: f64) -> Vec<Output> {
        let q = match configuration(self.parts.checker.robot(), msg) {
            Ok((_, q)) => q,
            Err(e) => return vec![Output::Log(format!("goal: {e}"))],
        };
        if let Some(rp) = self.replanner.as_mut()
            && let Err(e) = rp.set_goal(&q)
        {
            return vec![Output::Log(format!("goal: {e}"))];
        }
        if self.goal.as_ref() == Some(&q) {
            return Vec::new();
        }
        let line = format!("goal accepted: {q:?}");
        if let Some(r) = self.recorder.as_mut() {
            r.goal(now, &q);
        }
        self.goal = Some(q);
        vec![Output::Log(line)]
    }

    /// A stop request at `now`: the arm brakes along its published motion at once and stays
    /// at rest until [`on_resume`](Self::on_resume).
    pub fn on_stop(&mut self, now: f64) -> Vec<Output> {
        self.held = true;
        let mut out = vec![Output::Log("stop requested: holding".into())];
        out.extend(self.brake_now(now));
        out
    }

    /// A resume request: the next frame set plans again.
    pub fn on_resume(&mut self) -> Vec<Output> {
        self.held = false;
        vec![Output::Log("resume requested".into())]
    }

    /// On shutdown at `now`: the arm brakes along its published motion. Publish this before
    /// [`NodeCore::finish_recording`], which may wait for the writer.
    pub fn shutdown(&mut self, now: f64) -> Vec<Output> {
        let mut out = vec![Output::Log("shutting down: stopping the arm".into())];
        out.extend(self.brake_now(now));
        out
    }

    /// Writes what the recorder still holds and stops it (waiting for its writer); a line
    /// for each file it could not write.
    pub fn finish_recording(&mut self) -> Vec<Output> {
        self.recorder.take().map_or_else(Vec::new, |r| {
            r.finish()
                .into_iter()
                .map(|e| Output::Log(format!("recording: cannot write {e}")))
                .collect()
        })
    }

    /// Decides on a frame set when one is due at `now` (see the module docs). `clock` is read
    /// again once the decision is made: a decision that would reach the controller after
    /// `t + latency` is not published.
    pub fn poll(&mut self, now: f64, clock: &dyn Fn() -> f64) -> Vec<Output> {
        let Some(t) = self.due(now) else {
            return Vec::new();
        };
        self.decide(t, clock)
    }

    /// Drops camera `cam`'s frames (its stream was refused): until a new frame arrives it has
    /// none in a set and vouches for nothing.
    pub fn forget_frames(&mut self, cam: usize) {
        self.frames.forget(cam);
    }

    /// The first joint state: the replanner starts with the arm at rest there.
    fn start(&mut self, t: f64, q: &[f64]) -> Vec<Output> {
        let task = ReplanTask {
            limits: self.parts.limits.clone(),
            start: q.to_vec(),
            goal: self.goal.clone().unwrap_or_else(|| q.to_vec()),
            t0: t,
        };
        match ImageReplanner::new(
            self.parts.checker.clone(),
            self.parts.known.clone(),
            task,
            self.parts.config.clone(),
            self.parts.safety,
        ) {
            Ok(rp) => {
                self.replanner = Some(rp);
                Vec::new()
            }
            Err(e) => vec![Output::Log(format!(
                "cannot start from the joint state: {e}"
            ))],
        }
    }

    /// Compares a measured state with the published motion.
    fn track(&mut self, t: f64, q: &[f64], now: f64) -> Vec<Output> {
        let Some(p) = &self.published else {
            return Vec::new();
        };
        if t < p.motion.t_start() {
            return Vec::new();
        }
        let (qc, _) = p.motion.state(t);
        let off = norm(q.iter().zip(&qc).map(|(a, b)| a - b));
        let bound = self.settings.tracking_tolerance + norm(p.deviation.iter().copied());
        if off <= bound {
            return Vec::new();
        }
        let line = format!(
            "arm is {off:.4} from its published motion at t = {t:.3} s (bound {bound:.4}): holding it where it is"
        );
        let settle = self.replanner.as_ref().map_or(0.5, |rp| rp.stopping_time());
        let hold = hold_trajectory(q, now, settle, &self.names, &self.settings.frame_id);
        let mut out = vec![Output::Log(line)];
        // The replanner plans from where the hold brings the arm to rest (the way there is
        // the controller's: the one step nothing certified, taken only when the arm is off
        // its certified motion anyway).
        let rest = TimedMotion::stationary(q, now + settle);
        if let Some(rp) = self.replanner.as_mut() {
            rp.command(rest.clone());
        }
        self.published = Some(Published {
            set_t: t,
            motion: rest,
            deviation: vec![0.0; q.len()],
        });
        out.push(Output::Trajectory(hold));
        out
    }

    /// The published motion braked from `now` (certified: it stops earlier on the same
    /// path), published and commanded.
    fn brake_now(&mut self, now: f64) -> Vec<Output> {
        let motion = match (&self.published, &self.replanner) {
            (Some(p), _) => p.motion.brake_at(now),
            (None, Some(rp)) => rp.replanner().motion().brake_at(now),
            (None, None) => return Vec::new(),
        };
        if let Some(rp) = self.replanner.as_mut() {
            rp.command(motion.clone());
        }
        let set_t = self.published.as_ref().map_or(now, |p| p.set_t);
        vec![Output::Trajectory(self.publish(set_t, motion, now))]
    }

    /// Records and returns the trajectory of `motion` from `now`.
    fn publish(&mut self, set_t: f64, motion: TimedMotion, now: f64) -> Commanded {
        let c = joint_trajectory(
            &motion,
            now,
            self.settings.trajectory_period,
            &self.names,
            &self.settings.frame_id,
        );
        self.published = Some(Published {
            set_t,
            motion,
            deviation: c.deviation.clone(),
        });
        c
    }

    /// The time of the frame set due at `now`, if one is.
    fn due(&self, now: f64) -> Option<f64> {
        self.replanner.as_ref()?;
        let set = self.frames.frame_set()?;
        if self.last_set.is_some_and(|l| set.t <= l) {
            return None;
        }
        let waited = self.waiting_since.map_or(0.0, |w| now - w);
        let all_new = set
            .frames
            .iter()
            .all(|f| f.is_some_and(|(s, _)| self.last_set.is_none_or(|l| s > l)));
        if !all_new && waited < self.settings.window {
            return None;
        }
        let covered = self.history.latest().is_some_and(|(tj, _)| tj >= set.t);
        if !covered && waited < self.settings.window + self.settings.joint_gap {
            return None;
        }
        Some(set.t)
    }

    /// Decides on the frame set at `t`.
    fn decide(&mut self, t: f64, clock: &dyn Fn() -> f64) -> Vec<Output> {
        let mut out = Vec::new();
        let period = self.parts.safety.frame_period;
        let latency = self.parts.config.latency;
        let Some(set) = self.frames.frame_set() else {
            return out;
        };
        let joints = set.joints_at(&self.history);
        let live = set.live_frames_at(&joints);
        if let Some(r) = self.recorder.as_mut() {
            r.frame_set(t, &set.frames, self.history.at(t).ok().as_deref());
        }
        let Some(rp) = self.replanner.as_mut() else {
            return out;
        };
        if t < rp.replanner().motion().t_start() {
            // Captured before the arm's first joint state: nothing to decide on.
            self.last_set = Some(t);
            self.waiting_since = None;
            return out;
        }
        if let Some(p) = &self.published
            && t > p.set_t + period + 1e-9
        {
            // The arm has begun the stop of the last trajectory by t + latency.
            rp.command(p.motion.clone());
            out.push(Output::Log(format!(
                "frame set {:.3} s after the previous one (frame period {period} s): the arm is stopping on its last trajectory",
                t - p.set_t
            )));
        }
        // The node tracks the arm itself (`track`): the measured state is not handed on, so
        // the replanner never re-anchors a moving arm as if at rest.
        let result = rp.on_frames(t, &live, None);
        self.last_set = Some(t);
        self.waiting_since = None;
        let report = match result {
            Ok(r) => Some(r),
            Err(e) => {
                // The replanner commanded a safe stop itself.
                out.push(Output::Log(format!("frame set at {t:.3} s: {e}")));
                None
            }
        };
        // A reference capture takes the frames that passed the frame checks (built after the
        // trajectory is out, in `after_publish`). "Blinded" is judged against the reference
        // being replaced, so it does not count here; missing, stale, frozen and dark do.
        if let (Some(c), Some(r)) = (self.capture.as_mut(), report.as_ref()) {
            for (k, (f, q)) in set.frames.iter().zip(&joints).enumerate() {
                let usable = matches!(
                    r.health[k],
                    argus_checker::CameraHealth::Ok | argus_checker::CameraHealth::Blinded { .. }
                );
                if let (Some((_, img)), Some(Ok(q)), true) = (f, q, usable) {
                    c.frames[k].push(((*img).clone(), q.clone()));
                }
            }
            c.sets += 1;
        }
        if self.held {
            rp.stop(t);
        }
        let motion = rp.replanner().motion().brake_at(t + latency + period);
        // The decision took time: judge lateness, and start the trajectory, at its end.
        let now = clock();
        let statuses = self.statuses(t, now, &joints, report.as_ref());
        if now > t + latency {
            // Too late to act as decided: the arm follows its last trajectory (a certified
            // stop), and the replanner is told so.
            if let Some(rp) = self.replanner.as_mut() {
                // Nothing published yet: the arm stands where it was at `t`.
                let executed = match &self.published {
                    Some(p) => p.motion.clone(),
                    None => TimedMotion::stationary(&rp.replanner().motion().state(t).0, t),
                };
                rp.command(executed);
            }
            out.push(Output::Log(format!(
                "decision on the frame set at {t:.3} s is {:.1} ms late (latency {:.1} ms): not published",
                1e3 * (now - t - latency),
                1e3 * latency
            )));
        } else {
            let c = self.publish(t, motion, now);
            out.push(Output::Trajectory(c));
        }
        out.push(Output::Diagnostics(diagnostics(now, statuses)));
        self.overlay_due = self.settings.overlays.then_some(t);
        out
    }

    /// What waits until the trajectory of a decision is out, so that it never delays it:
    /// the overlays of the last frame set (`[ros2] overlays`), and a reference capture that
    /// has all its frame sets (built and installed now). Call it after publishing what
    /// [`poll`](Self::poll) returned.
    pub fn after_publish(&mut self) -> Vec<Output> {
        let mut out = Vec::new();
        if let Some(t) = self.overlay_due.take() {
            out.extend(self.overlays(t));
        }
        out.extend(
            CaptureTarget {
                capture: &mut self.capture,
                parts: &mut self.parts,
                replanner: &mut self.replanner,
                sets: self.settings.reference_sets,
            }
            .finish(),
        );
        out
    }

    /// Each camera's overlay of the frame set at `t`: the scene as argus sees it and the
    /// silhouettes along the path ahead (as `argus plan --viz` draws them).
    fn overlays(&self, t: f64) -> Vec<Output> {
        let (Some(set), Some(rp)) = (self.frames.frame_set(), self.replanner.as_ref()) else {
            return Vec::new();
        };
        let Some(validity) = rp.last_validity() else {
            return Vec::new();
        };
        let scene = validity.0.scene();
        let checker = rp.checker();
        let path = rp.replanner().motion().path_from(t);
        let samples = argus_viz::overlay::samples_along(&path, argus_viz::overlay::PATH_SAMPLES);
        let mut out = Vec::new();
        for (k, f) in set.frames.iter().enumerate() {
            let Some((_, raw)) = f else { continue };
            match argus_viz::overlay::path_overlay(checker, scene, k, raw, &samples) {
                Ok(image) => out.push(Output::Overlay {
                    camera: k,
                    stamp: t,
                    image,
                }),
                Err(e) => out.push(Output::Log(format!("overlay of camera {k}: {e}"))),
            }
        }
        out
    }

    /// The diagnostics of the frame set at `t`: one status per camera, one for the decision.
    fn statuses(
        &self,
        t: f64,
        now: f64,
        joints: &[Option<Result<Vec<f64>, JointHistoryError>>],
        report: Option<&FrameReport>,
    ) -> Vec<DiagnosticStatus> {
        let node = &self.settings.name;
        let mut out: Vec<DiagnosticStatus> = self
            .parts
            .checker
            .cameras()
            .iter()
            .enumerate()
            .map(|(k, cam)| {
                let name = format!("{node}: camera {}", cam.name());
                let health = report.map(|r| r.health[k]);
                let (level, mut message) = match (&joints[k], health) {
                    (Some(Err(e)), _) => (
                        DiagnosticStatus::ERROR,
                        format!("no joint state at capture: {e}"),
                    ),
                    (_, Some(h)) if h.is_ok() => (DiagnosticStatus::OK, "ok".to_string()),
                    (None, _) => (DiagnosticStatus::STALE, "no frame in the set".to_string()),
                    (_, Some(h)) => (DiagnosticStatus::ERROR, h.to_string()),
                    (_, None) => (DiagnosticStatus::ERROR, "not checked".to_string()),
                };
                let mut level = level;
                if let Some(n) = &self.notes[k] {
                    level = level.max(DiagnosticStatus::WARN);
                    message = format!("{message}; {n}");
                }
                status(level, name, message, Vec::new())
            })
            .collect();
        let (level, message, mut values) = match report {
            Some(r) => (
                DiagnosticStatus::OK,
                r.decision.action.as_str().to_string(),
                vec![
                    ("scene_ms", format!("{:.2}", 1e3 * r.scene_s)),
                    ("decide_ms", format!("{:.2}", 1e3 * r.decide_s)),
                    ("reach_m", format!("{:.3}", r.reach_m)),
                ],
            ),
            None => (
                DiagnosticStatus::ERROR,
                "error: stopping".to_string(),
                Vec::new(),
            ),
        };
        values.push(("frame_set_s", format!("{t:.6}")));
        values.push((
            "frame_set_to_decision_ms",
            format!("{:.2}", 1e3 * (now - t)),
        ));
        values.push(("held", self.held.to_string()));
        out.push(status(level, format!("{node}: decision"), message, values));
        out
    }
}

fn norm(v: impl Iterator<Item = f64>) -> f64 {
    v.map(|x| x * x).sum::<f64>().sqrt()
}
