//! The dynamic sections for `argus run`: `[run]` (simulated time, frame rate, re-planning
//! budget, or a recorded sequence), `[[keyframe]]` (timed obstacle poses), `[[fault]]`
//! (camera failures injected into synthetic runs) and `[limits]` (joint limit overrides, used
//! by `argus plan` too).

use serde::{Deserialize, Serialize};

use super::config::Config;
use super::rules::Rules;
use super::tasks::PlannerKind;
use crate::error::Result;

/// `[run]`: a run over time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    /// Simulated duration of a synthetic run, seconds (`duration`, default 8, > 0).
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Frame sets per second (`frame_rate`, default 30, > 0).
    #[serde(default = "default_frame_rate")]
    pub frame_rate: f64,
    /// Planner of the re-plans (`planner`, default `lazy-prm`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerKind>,
    /// Iteration budget per planning attempt (`iterations`, default 2000, > 0).
    #[serde(default = "default_iterations")]
    pub iterations: u64,
    /// Wall-time budget per planning attempt, seconds (`time_limit`, optional; results then
    /// depend on the machine's speed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit: Option<f64>,
    /// Shortcut attempts on every new path (`shortcut`, default 10).
    #[serde(default = "default_shortcut")]
    pub shortcut: usize,
    /// Corners of every new path are rounded within this joint-space distance where the frame
    /// set certifies the curve, and passed without stopping (`blend_tolerance`, radians,
    /// optional, ≥ 0; default the replanner's, 0: rest at every waypoint).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend_tolerance: Option<f64>,
    /// A recorded sequence instead of a synthetic one (`recording`, optional): a folder with
    /// one sub-folder per camera (named like the camera) of PNG frames whose file stems are
    /// their capture times in milliseconds, and `joints.csv` with header `t,<joint names>`
    /// (joints in any order, extra names ignored) and one row per frame set (time in seconds,
    /// the joint state at capture).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recording: Option<String>,
}

fn default_duration() -> f64 {
    8.0
}
fn default_frame_rate() -> f64 {
    30.0
}
fn default_iterations() -> u64 {
    2000
}
fn default_shortcut() -> usize {
    10
}

impl Default for RunSection {
    fn default() -> Self {
        RunSection {
            duration: default_duration(),
            frame_rate: default_frame_rate(),
            planner: None,
            iterations: default_iterations(),
            time_limit: None,
            shortcut: default_shortcut(),
            blend_tolerance: None,
            recording: None,
        }
    }
}

impl RunSection {
    /// Checks ranges.
    pub(crate) fn validate(&self, r: &Rules<'_>) -> Result<()> {
        r.positive("run.duration", self.duration)?;
        r.positive("run.frame_rate", self.frame_rate)?;
        r.ensure(self.iterations > 0, "run.iterations", || {
            "must be at least 1".into()
        })?;
        if let Some(t) = self.time_limit {
            r.positive("run.time_limit", t)?;
        }
        if let Some(b) = self.blend_tolerance {
            r.non_negative("run.blend_tolerance", b)?;
        }
        if let Some(rec) = &self.recording {
            r.non_empty("run.recording", rec)?;
        }
        Ok(())
    }
}

/// A `[[keyframe]]`: where a named obstacle is at time `t`; between keyframes it moves in a
/// straight line at constant speed (before the first it stands at its `[[obstacle]]` pose,
/// after the last at the last keyframe's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyframeSection {
    /// Name of the `[[obstacle]]` (`obstacle`).
    pub obstacle: String,
    /// Time, seconds (`t`, ≥ 0).
    pub t: f64,
    /// Position of the obstacle's origin (`position`).
    pub position: [f64; 3],
    /// Orientation, fixed-axis roll-pitch-yaw (`rpy`, optional: the obstacle's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpy: Option<[f64; 3]>,
}

impl KeyframeSection {
    /// Checks finiteness.
    pub(crate) fn validate(&self, field: &str, r: &Rules<'_>) -> Result<()> {
        r.non_negative(&format!("{field}.t"), self.t)?;
        r.coordinates(&format!("{field}.position"), &self.position)?;
        if let Some(rpy) = &self.rpy {
            r.all_finite(&format!("{field}.rpy"), rpy)?;
        }
        Ok(())
    }
}

/// A `[[goal]]` of a run's goal schedule: from time `t` on the robot heads for `q` (the first
/// goal, from t = 0, is `[plan] goal`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSection {
    /// Time the goal is given, seconds (`t`, ≥ 0, not before the previous goal's).
    pub t: f64,
    /// The goal configuration (`q`; see [`Config`]).
    pub q: Config,
}

/// What goes wrong with a camera in a `[[fault]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FaultKind {
    /// `"freeze"`: the camera re-sends its last frame.
    Freeze,
    /// `"dark"`: the frame is black.
    Dark,
    /// `"blind"`: the frame is saturated white (a light shone into the lens).
    Blind,
    /// `"drop"`: no frame arrives.
    Drop,
    /// `"delay"`: frames arrive late (captured `delay` seconds before the frame set).
    Delay,
}

/// A `[[fault]]`: camera `camera` misbehaves from `from` until `until` (synthetic runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSection {
    /// Camera name (`camera`).
    pub camera: String,
    /// What happens (`kind`).
    pub kind: FaultKind,
    /// Start time, seconds (`from`, ≥ 0).
    pub from: f64,
    /// End time, seconds (`until`, optional: to the end of the run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub until: Option<f64>,
    /// How late frames are for `kind = "delay"`, seconds (`delay`, default 0.5; refused for
    /// the other kinds, which it would not affect).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay: Option<f64>,
}

impl FaultSection {
    /// Whether the fault is active at `t`.
    pub fn active(&self, t: f64) -> bool {
        t >= self.from && self.until.is_none_or(|u| t < u)
    }

    /// Checks ranges.
    pub(crate) fn validate(&self, field: &str, r: &Rules<'_>) -> Result<()> {
        r.non_negative(&format!("{field}.from"), self.from)?;
        if let Some(u) = self.until {
            r.ensure(
                u.is_finite() && u > self.from,
                &format!("{field}.until"),
                || format!("must be after `from` ({:?}), got {u:?}", self.from),
            )?;
        }
        match self.delay {
            Some(d) => {
                r.ensure(
                    self.kind == FaultKind::Delay,
                    &format!("{field}.delay"),
                    || {
                        format!(
                            "applies only to kind = \"delay\", not {:?}",
                            format!("{:?}", self.kind).to_lowercase()
                        )
                    },
                )?;
                r.positive(&format!("{field}.delay"), d)
            }
            None => Ok(()),
        }
    }

    /// How late frames are under a `"delay"` fault, seconds.
    pub fn delay_s(&self) -> f64 {
        self.delay.unwrap_or(0.5)
    }
}

/// `[limits]`: joint velocity and acceleration limits for trajectories (default: velocity from
/// the URDF, acceleration twice the velocity limit per second).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Per-joint velocity limits, rad/s or m/s (`velocity`, optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// Per-joint acceleration limits, rad/s² or m/s² (`acceleration`, optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<Vec<f64>>,
}

impl LimitsSection {
    /// Checks that given limits are positive and have one value per joint.
    pub(crate) fn validate(&self, dof: usize, r: &Rules<'_>) -> Result<()> {
        for (field, v) in [
            ("limits.velocity", &self.velocity),
            ("limits.acceleration", &self.acceleration),
        ] {
            if let Some(v) = v {
                r.all_positive(field, v)?;
                r.ensure(v.len() == dof, field, || {
                    format!("has {} values but `robot.current` has {dof}", v.len())
                })?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    #[test]
    fn a_delay_is_refused_for_faults_it_would_not_affect() {
        let r = Rules::new(Path::new("s.toml"));
        let f = |kind: &str, delay: &str| -> FaultSection {
            toml::from_str(&format!(
                "camera = \"cam0\"\nkind = \"{kind}\"\nfrom = 0.1\n{delay}"
            ))
            .unwrap()
        };
        let e = f("dark", "delay = 0.2")
            .validate("fault[0]", &r)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("fault[0].delay") && e.contains("\"dark\""),
            "{e}"
        );
        assert!(f("delay", "delay = 0.2").validate("fault[0]", &r).is_ok());
        assert_eq!(f("delay", "").delay_s(), 0.5);
        assert!(f("freeze", "").validate("fault[0]", &r).is_ok());
        assert!(f("delay", "delay = -1.0").validate("fault[0]", &r).is_err());
    }
}
