//! The scenario file schema: every key of a scenario TOML file, parsed with
//! `deny_unknown_fields` everywhere and validated after parsing.
//!
//! [`parse_scenario`] parses and validates text, [`load_scenario_file`] reads a file first.
//! Structural problems (unknown keys, wrong types, missing keys, keys that exclude each
//! other) are [`ScenarioError::Toml`] with the parser's line and column; out-of-range or
//! inconsistent values are [`ScenarioError::Invalid`] naming the field (`camera[1].fx`).
//!
//! Not checked here (the loader does it with the URDF, camera model and frames at hand): that
//! the number of joint values matches the URDF's movable joints, that named links and joints
//! exist, that files exist, and that every camera sees the workspace box. What is checked:
//! ranges, unique camera (and obstacle) names, that `[[masked]]` entries name existing
//! obstacles and cameras, θ < number of cameras, and that all joint
//! vectors of the file (`robot.current`, `plan.start`, `plan.goal`, `check[i].q`) have the
//! same length.
//!
//! The keys and their defaults are documented in the repository's `docs/scenario-format.md`.

mod camera;
mod cell;
mod config;
mod dynamic;
mod params;
mod ros2;
mod rules;
mod shape;
mod tasks;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use camera::{
    CameraFrames, CameraOrientation, CameraPose, CameraSection, Intrinsics, PinholeIntrinsics,
    Stream,
};
pub use cell::{GeometryKind, RobotSection, WorkspaceSection};
pub use config::{Config, ConfigError, ConfigSpec};
pub use dynamic::{
    FaultKind, FaultSection, GoalSection, KeyframeSection, LimitsSection, RunSection,
};
pub use params::{CheckerSection, MethodKind, RUN_NOISE_SIGMA, RenderSection, SafetySection};
pub use ros2::{Reliability, Ros2Camera, Ros2Section};
pub use shape::{Attached, ObjectSection, ShapeSpec};
pub use tasks::{CheckCase, CheckSection, MaskedSection, PlanExpect, PlanSection, PlannerKind};

use crate::error::{Result, ScenarioError};
use rules::Rules;

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Scenario name (`name`).
    pub name: String,
    /// Free text (`description`, optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// `[robot]`.
    pub robot: RobotSection,
    /// `[[attached]]`: tools and workpieces fixed to robot links (default: none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attached: Vec<Attached>,
    /// `[workspace]`.
    pub workspace: WorkspaceSection,
    /// `[checker]` (defaults when missing).
    #[serde(default)]
    pub checker: CheckerSection,
    /// `[[camera]]` entries, in file order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub camera: Vec<CameraSection>,
    /// `[[static]]`: known fixed geometry, present in the reference frames.
    #[serde(rename = "static", default, skip_serializing_if = "Vec::is_empty")]
    pub static_objects: Vec<ObjectSection>,
    /// `[[obstacle]]`: synthetic obstacles rendered into current frames; the ground truth.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacle: Vec<ObjectSection>,
    /// `[render]` (optional; synthetic scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub render: Option<RenderSection>,
    /// `[safety]` (optional; re-planning).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety: Option<SafetySection>,
    /// `[plan]` (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan: Option<PlanSection>,
    /// `[[check]]`: expected verdicts for the regression suite.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub check: Vec<CheckSection>,
    /// `[limits]`: joint velocity and acceleration limits (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsSection>,
    /// `[run]`: a run over time for `argus run` (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<RunSection>,
    /// `[[keyframe]]`: timed obstacle poses of a synthetic run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub keyframe: Vec<KeyframeSection>,
    /// `[[goal]]`: the run's later goals, each from its time on.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goal: Vec<GoalSection>,
    /// `[[fault]]`: camera failures injected into a synthetic run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fault: Vec<FaultSection>,
    /// `[[masked]]`: cameras in which named obstacles are expected to be masked at the
    /// current configuration (regression suite).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub masked: Vec<MaskedSection>,
    /// How the cell's node sits in a ROS 2 graph (`[ros2]`; `argus ros2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ros2: Option<Ros2Section>,
}

impl Scenario {
    /// The cameras' names, in file order.
    pub fn camera_names(&self) -> Vec<&str> {
        self.camera.iter().map(|c| c.name.as_str()).collect()
    }

    /// Checks every value that can be checked without the URDF, camera files or frames;
    /// errors name `path` and the field. [`parse_scenario`] calls this.
    pub fn validate(&self, path: &Path) -> Result<()> {
        let r = Rules::new(path);
        r.non_empty("name", &self.name)?;
        self.robot.validate(&r)?;
        for (i, a) in self.attached.iter().enumerate() {
            a.validate(&format!("attached[{i}]"), &r)?;
        }
        self.workspace.validate(&r)?;
        self.checker.validate(self.camera.len(), &r)?;
        for (i, c) in self.camera.iter().enumerate() {
            c.validate(&format!("camera[{i}]"), &r)?;
        }
        r.unique(
            self.camera.iter().map(|c| c.name.as_str()).enumerate(),
            |i| format!("camera[{i}].name"),
        )?;
        for (i, o) in self.static_objects.iter().enumerate() {
            o.validate(&format!("static[{i}]"), &r)?;
        }
        for (i, o) in self.obstacle.iter().enumerate() {
            o.validate(&format!("obstacle[{i}]"), &r)?;
        }
        let named = self.obstacle.iter().enumerate();
        r.unique(
            named.filter_map(|(i, o)| Some((i, o.name.as_deref()?))),
            |i| format!("obstacle[{i}].name"),
        )?;
        if let Some(render) = &self.render {
            render.validate(&r)?;
        }
        if let Some(safety) = &self.safety {
            safety.validate(&r)?;
        }
        if let Some(plan) = &self.plan {
            plan.validate(&r)?;
        }
        for (i, c) in self.check.iter().enumerate() {
            let paper = self.checker.method == params::MethodKind::Paper;
            c.validate(&format!("check[{i}]"), &r, paper)?;
        }
        self.validate_dynamic(&r)?;
        let obstacles: Vec<Option<&str>> =
            self.obstacle.iter().map(|o| o.name.as_deref()).collect();
        let cameras = self.camera_names();
        for (i, m) in self.masked.iter().enumerate() {
            m.validate(&format!("masked[{i}]"), &obstacles, &cameras, &r)?;
        }
        if let Some(ros2) = &self.ros2 {
            ros2.validate(&self.camera, &r)?;
        }
        for (i, c) in self.camera.iter().enumerate() {
            let from_tf = self.ros2.as_ref().is_some_and(|ros2| {
                ros2.camera
                    .iter()
                    .any(|rc| rc.name == c.name && rc.tf_frame.is_some())
            });
            r.ensure(
                c.pose.is_some() || from_tf,
                &format!("camera[{i}].position"),
                || {
                    "needs `position` and `orientation` or `look_at` (or a `tf_frame` in its \
                 [[ros2.camera]], for a pose from /tf_static)"
                        .into()
                },
            )?;
        }
        self.validate_joint_vectors(&r)
    }

    /// `[limits]`, `[run]`, keyframes (named obstacles, increasing times, speeds no faster
    /// than `safety.v_max`: the guarantee assumes it) and faults (named cameras).
    fn validate_dynamic(&self, r: &Rules<'_>) -> Result<()> {
        if let Some(l) = &self.limits {
            l.validate(self.robot.current.len(), r)?;
        }
        if let Some(run) = &self.run {
            run.validate(r)?;
        }
        let v_max = self.safety.unwrap_or_default().v_max;
        for (i, k) in self.keyframe.iter().enumerate() {
            let field = format!("keyframe[{i}]");
            k.validate(&field, r)?;
            let Some(o) = self
                .obstacle
                .iter()
                .find(|o| o.name.as_deref() == Some(k.obstacle.as_str()))
            else {
                return Err(r.fail(
                    format!("{field}.obstacle"),
                    format!("no [[obstacle]] is named '{}'", k.obstacle),
                ));
            };
            // The previous keyframe of the same obstacle, or its [[obstacle]] pose at t = 0.
            let prev = self.keyframe[..i]
                .iter()
                .rev()
                .find(|p| p.obstacle == k.obstacle)
                .map_or((0.0, o.position), |p| (p.t, p.position));
            r.ensure(k.t >= prev.0, &format!("{field}.t"), || {
                format!(
                    "must not be before the previous keyframe of '{}' ({} s)",
                    k.obstacle, prev.0
                )
            })?;
            let dist = (0..3)
                .map(|j| (k.position[j] - prev.1[j]).powi(2))
                .sum::<f64>()
                .sqrt();
            let dt = k.t - prev.0;
            r.ensure(dist <= v_max * dt + 1e-9, &format!("{field}.position"), || {
                format!(
                    "'{}' would move {dist:.3} m in {dt:.3} s, faster than safety.v_max = {v_max} m/s",
                    k.obstacle
                )
            })?;
        }
        if !self.goal.is_empty() && self.plan.is_none() {
            return Err(r.fail(
                "goal",
                "a goal schedule needs [plan] (its start and first goal)",
            ));
        }
        for (i, g) in self.goal.iter().enumerate() {
            let field = format!("goal[{i}].t");
            r.non_negative(&field, g.t)?;
            let prev = i.checked_sub(1).map_or(0.0, |p| self.goal[p].t);
            r.ensure(g.t >= prev, &field, || {
                format!("must not be before the previous goal's ({prev} s)")
            })?;
        }
        for (i, f) in self.fault.iter().enumerate() {
            let field = format!("fault[{i}]");
            f.validate(&field, r)?;
            r.ensure(
                self.camera.iter().any(|c| c.name == f.camera),
                &format!("{field}.camera"),
                || format!("no [[camera]] is named '{}'", f.camera),
            )?;
        }
        Ok(())
    }

    /// All joint lists of the file have as many entries as a `robot.current` list (forms by
    /// name are checked against the robot when it is loaded).
    fn validate_joint_vectors(&self, r: &Rules<'_>) -> Result<()> {
        let list = |c: &Config| matches!(c.spec(), ConfigSpec::List(_)).then(|| c.len());
        let Some(dof) = list(&self.robot.current) else {
            return Ok(());
        };
        let mut vectors: Vec<(String, Option<usize>)> = Vec::new();
        if let Some(plan) = &self.plan {
            vectors.push(("plan.start".into(), list(&plan.start)));
            vectors.push(("plan.goal".into(), list(&plan.goal)));
        }
        for (i, c) in self.check.iter().enumerate() {
            vectors.push((format!("check[{i}].q"), list(&c.q)));
        }
        for (i, g) in self.goal.iter().enumerate() {
            vectors.push((format!("goal[{i}].q"), list(&g.q)));
        }
        for (field, len) in vectors.into_iter().filter_map(|(f, l)| Some((f, l?))) {
            r.ensure(len == dof, &field, || {
                format!("has {len} joint values but `robot.current` has {dof}")
            })?;
        }
        Ok(())
    }

    /// Resolves a path written in the scenario file: relative paths are taken relative to
    /// `dir` (the folder of the scenario file, as returned by [`load_scenario_file`]);
    /// absolute paths are kept.
    pub fn resolve(&self, dir: &Path, rel: &str) -> PathBuf {
        let p = Path::new(rel);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            dir.join(p)
        }
    }
}

/// Parses and validates scenario text; `path` is used only in error messages.
pub fn parse_scenario(text: &str, path: &Path) -> Result<Scenario> {
    let scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Toml {
        path: path.to_path_buf(),
        message: one_line(text, &e),
    })?;
    scenario.validate(path)?;
    Ok(scenario)
}

/// The parser's message on one line, with the line and column it points at.
fn one_line(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before
                .rfind('\n')
                .map_or(before.len(), |i| before.len() - i - 1)
                + 1;
            let src = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line}, column {col} (`{src}`): {msg}")
        }
        None => msg,
    }
}

/// Reads, parses and validates a scenario file; returns it with the folder that relative
/// paths in it are relative to (the file's parent, `.` for a bare file name).
pub fn load_scenario_file(path: &Path) -> Result<(Scenario, PathBuf)> {
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let scenario = parse_scenario(&text, path)?;
    Ok((scenario, folder_of(path)))
}

/// The folder of a file: its parent, or `.` for a bare file name.
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}
