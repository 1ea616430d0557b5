//! Configurations as a scenario writes them: a list in the robot's joint order, a table
//! naming joints in any order, or the name of a group state of the robot's SRDF.
//!
//! ```toml
//! current = [0.0, -1.2, 1.4, -1.8, -1.5708, 0.0]
//! current = { shoulder_pan_joint = 0.0, shoulder_lift_joint = -1.2, elbow_joint = 1.4,
//!             wrist_1_joint = -1.8, wrist_2_joint = -1.5708, wrist_3_joint = 0.0 }
//! goal = "home"
//! ```
//!
//! A list is its values; the other forms are resolved against the robot when the scenario is
//! loaded ([`Config::resolve`]). Until then they hold no values.

use std::collections::BTreeMap;
use std::ops::Deref;

use argus_checker::RobotModel;
use argus_checker::robot::Srdf;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// How a configuration was written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ConfigSpec {
    /// One value per configuration joint, in order.
    List(Vec<f64>),
    /// Joint name → value (extra names ignored with a warning, mimic joints checked).
    Named(BTreeMap<String, f64>),
    /// The name of a `<group_state>` of `[robot] srdf`.
    State(String),
}

/// A configuration: what was written and, once resolved, its values in joint order (read
/// through `Deref`).
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    spec: ConfigSpec,
    values: Vec<f64>,
}

/// Why a configuration could not be resolved (the loader names the file and field).
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// A named state without `[robot] srdf`.
    #[error("named state '{0}' needs [robot] srdf (the file with its <group_state>)")]
    NoSrdf(String),
    /// A named state the SRDF does not have; the names it has.
    #[error("no group state '{0}' in the SRDF (states: {states})", states = .1.join(", "))]
    UnknownState(String, Vec<String>),
    /// The robot refused the values.
    #[error(transparent)]
    Robot(argus_checker::CheckerError),
}

impl Config {
    /// A configuration given as values in joint order.
    pub fn list(values: Vec<f64>) -> Self {
        Config {
            spec: ConfigSpec::List(values.clone()),
            values,
        }
    }

    /// A configuration as written in `spec` (a named form holds no values until resolved).
    pub fn from_spec(spec: ConfigSpec) -> Self {
        let values = match &spec {
            ConfigSpec::List(v) => v.clone(),
            _ => Vec::new(),
        };
        Config { spec, values }
    }

    /// How it was written.
    pub fn spec(&self) -> &ConfigSpec {
        &self.spec
    }

    /// The values in joint order (empty for a named form not resolved yet).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Resolves a named form against `robot` (and `srdf` for a state); returns the names
    /// given that are no joint of the robot. A list is left as written (its length and limits
    /// are checked by the loader).
    pub fn resolve(
        &mut self,
        robot: &RobotModel,
        srdf: Option<&Srdf>,
    ) -> Result<Vec<String>, ConfigError> {
        let named = match &self.spec {
            ConfigSpec::List(_) => return Ok(Vec::new()),
            ConfigSpec::Named(m) => m.clone(),
            ConfigSpec::State(s) => {
                let srdf = srdf.ok_or_else(|| ConfigError::NoSrdf(s.clone()))?;
                let state = srdf.state(s).ok_or_else(|| {
                    ConfigError::UnknownState(
                        s.clone(),
                        srdf.group_states.iter().map(|g| g.name.clone()).collect(),
                    )
                })?;
                state.joints.clone()
            }
        };
        let c = robot
            .config_from_names(&named)
            .map_err(ConfigError::Robot)?;
        self.values = c.q;
        Ok(c.ignored)
    }
}

impl Deref for Config {
    type Target = Vec<f64>;

    fn deref(&self) -> &Vec<f64> {
        &self.values
    }
}

impl From<Vec<f64>> for Config {
    fn from(values: Vec<f64>) -> Self {
        Config::list(values)
    }
}

impl<'de> Deserialize<'de> for Config {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let spec = ConfigSpec::deserialize(d).map_err(|_| {
            serde::de::Error::custom(
                "expected a list of joint values, a table of joint names and values, or the name of an SRDF group state",
            )
        })?;
        Ok(Config::from_spec(spec))
    }
}

impl Serialize for Config {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.spec.serialize(s)
    }
}

impl PartialEq<Vec<f64>> for Config {
    fn eq(&self, other: &Vec<f64>) -> bool {
        &self.values == other
    }
}

impl PartialEq<Config> for Vec<f64> {
    fn eq(&self, other: &Config) -> bool {
        self == &other.values
    }
}

impl<'a> IntoIterator for &'a Config {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;

    fn into_iter(self) -> Self::IntoIter {
        self.values.iter()
    }
}
