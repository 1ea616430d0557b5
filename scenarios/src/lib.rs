//! # argus-scenarios
//!
//! Scenario files for argus: one TOML file describes a camera-supervised work cell (robot,
//! attached tools, workspace box, checker parameters, cameras and their frames, static and
//! synthetic obstacles, rendering, safety and planning parameters, and regression
//! expectations).
//!
//! [`schema`] owns every key of that file (documented in the repository's `docs/scenario-format.md`);
//! [`parse_scenario`] and [`load_scenario_file`] turn text or a file into a validated
//! [`Scenario`], and [`ScenarioError`] says what went wrong, naming the file and the field.
#![warn(unreachable_pub, clippy::unwrap_used)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod embedded;
pub mod error;
pub mod load;
pub mod meshgen;
pub mod render;
pub mod run;
pub mod schema;
pub mod suite;
pub mod truth;
pub mod validity;

pub use error::ScenarioError;
pub use load::{LoadedScenario, load, load_parsed};
pub use schema::{
    Attached, CameraFrames, CameraOrientation, CameraPose, CameraSection, CheckCase, CheckSection,
    CheckerSection, GeometryKind, Intrinsics, MaskedSection, ObjectSection, PinholeIntrinsics,
    PlanExpect, PlanSection, PlannerKind, RenderSection, RobotSection, SafetySection, Scenario,
    ShapeSpec, WorkspaceSection, load_scenario_file, parse_scenario,
};
pub use suite::{ScenarioReport, run_scenario, run_scenario_with};
