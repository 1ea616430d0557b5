//! The task sections: `[plan]` (a planning query), `[[check]]` (expected verdicts for the
//! regression suite) and `[[masked]]` (in which cameras an obstacle is expected to be masked
//! at the current configuration).

use serde::{Deserialize, Serialize};

use super::config::Config;
use super::rules::Rules;
use crate::error::Result;

/// `[plan]`: a planning query from `start` to `goal`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanSection {
    /// Start configuration (`start`; see [`Config`]).
    pub start: Config,
    /// Goal configuration (`goal`).
    pub goal: Config,
    /// Planner (`planner`, optional; the command chooses when missing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerKind>,
    /// Time budget in seconds (`time_limit`, optional, > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit: Option<f64>,
    /// Planner random seed (`seed`, optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Iteration budget (`max_iterations`, optional, > 0): samples the planner may draw. The
    /// scenario suite plans under this limit alone, so its result depends on the seed only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<u64>,
    /// What the scenario suite expects of the query (`expect`, optional, default `"found"`).
    #[serde(default, skip_serializing_if = "PlanExpect::is_found")]
    pub expect: PlanExpect,
}

/// The `expect` key of `[plan]`: `"found"` (default) or `"no_path"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanExpect {
    /// `"found"`: the planner must find a path, and the path must be free against the truth.
    #[default]
    Found,
    /// `"no_path"`: no free path exists; the planner must end its budget without one (status
    /// `no_path`, or `timeout` for RRT-Connect, which cannot tell the two apart), with start and
    /// goal themselves valid.
    NoPath,
}

impl PlanExpect {
    /// `true` for [`PlanExpect::Found`] (the default, left out when serializing).
    pub fn is_found(&self) -> bool {
        *self == Self::Found
    }

    /// The key's value: `"found"` or `"no_path"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Found => "found",
            Self::NoPath => "no_path",
        }
    }
}

impl From<PlannerKind> for argus_planner::PlannerKind {
    fn from(k: PlannerKind) -> Self {
        match k {
            PlannerKind::RrtConnect => argus_planner::PlannerKind::RrtConnect,
            PlannerKind::Prm => argus_planner::PlannerKind::Prm,
            PlannerKind::LazyPrm => argus_planner::PlannerKind::LazyPrm,
        }
    }
}

/// The `planner` key: `"rrt-connect"`, `"prm"` or `"lazy-prm"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerKind {
    /// `"rrt-connect"`: bidirectional RRT.
    RrtConnect,
    /// `"prm"`: probabilistic roadmap.
    Prm,
    /// `"lazy-prm"`: lazy PRM (keeps its roadmap, re-checks edges on new frames).
    LazyPrm,
}

impl PlanSection {
    /// Checks finiteness and the time limit.
    pub(crate) fn validate(&self, r: &Rules<'_>) -> Result<()> {
        r.all_finite("plan.start", &self.start)?;
        r.all_finite("plan.goal", &self.goal)?;
        if let Some(t) = self.time_limit {
            r.positive("plan.time_limit", t)?;
        }
        if let Some(n) = self.max_iterations {
            r.ensure(n > 0, "plan.max_iterations", || "must be > 0, got 0".into())?;
        }
        Ok(())
    }
}

/// A `[[check]]` entry: the expected verdict of the image predicate at configuration `q`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSection {
    /// The configuration (`q`).
    pub q: Config,
    /// Expected verdict (`collision`): true = collision, false = free.
    pub collision: bool,
    /// Expected case of the predicate (`case`, optional): `"a"`..`"d"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<CheckCase>,
}

/// The cases of the predicate (the paper's Table 1, generalised to C cameras).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CheckCase {
    /// Some camera has no intersection: free.
    A,
    /// Every camera intersects, fewer than C − θ of them with obstacle pixels: free.
    B,
    /// Every camera intersects, at least C − θ but not all with obstacle pixels: collision.
    C,
    /// Every camera intersects obstacle pixels: collision.
    D,
}

impl CheckCase {
    /// The verdict this case implies: `true` (collision) for c and d.
    pub fn is_collision(self) -> bool {
        matches!(self, Self::C | Self::D)
    }
}

impl CheckSection {
    /// Checks `q` and, under the paper's method (`paper`), that `case` agrees with
    /// `collision`; `prefix` is e.g. `check[3]`. Under the θ-hull `collision` is the hull's
    /// verdict and `case` the paper's, which may differ either way.
    pub(crate) fn validate(&self, prefix: &str, r: &Rules<'_>, paper: bool) -> Result<()> {
        r.all_finite(&format!("{prefix}.q"), &self.q)?;
        if let Some(case) = self.case.filter(|_| paper) {
            r.ensure(
                case.is_collision() == self.collision,
                &format!("{prefix}.case"),
                || {
                    format!(
                        "case {case:?} means {} but `collision = {}`",
                        if case.is_collision() {
                            "collision"
                        } else {
                            "free"
                        },
                        self.collision
                    )
                },
            )?;
        }
        Ok(())
    }
}

/// A `[[masked]]` entry: the exact set of cameras in which the named obstacle is masked at the
/// robot's current configuration (hidden behind the robot or inside its dilated image, out of
/// view, removed by noise suppression), as the suite's ground truth finds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaskedSection {
    /// The obstacle's `name` (`obstacle`).
    pub obstacle: String,
    /// Camera names (`cameras`); empty = seen whole in every camera.
    pub cameras: Vec<String>,
}

impl MaskedSection {
    /// Checks that the obstacle and the cameras are named in the file; `prefix` is e.g.
    /// `masked[0]`.
    pub(crate) fn validate(
        &self,
        prefix: &str,
        obstacles: &[Option<&str>],
        cameras: &[&str],
        r: &Rules<'_>,
    ) -> Result<()> {
        r.ensure(
            obstacles.contains(&Some(self.obstacle.as_str())),
            &format!("{prefix}.obstacle"),
            || format!("no [[obstacle]] is named \"{}\"", self.obstacle),
        )?;
        for (i, c) in self.cameras.iter().enumerate() {
            r.ensure(
                cameras.contains(&c.as_str()),
                &format!("{prefix}.cameras[{i}]"),
                || format!("no [[camera]] is named \"{c}\""),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn planner_and_case_names() {
        let p: PlanSection =
            toml::from_str("start = [0]\ngoal = [1]\nplanner = \"lazy-prm\"").unwrap();
        assert_eq!(p.planner, Some(PlannerKind::LazyPrm));
        assert!(p.time_limit.is_none() && p.seed.is_none());
        assert!(p.max_iterations.is_none() && p.expect == PlanExpect::Found);
        let p: PlanSection =
            toml::from_str("start = [0]\ngoal = [1]\nmax_iterations = 500\nexpect = \"no_path\"")
                .unwrap();
        assert_eq!(p.max_iterations, Some(500));
        assert_eq!(p.expect, PlanExpect::NoPath);
        let e = toml::from_str::<PlanSection>("start = [0]\ngoal = [1]\nexpect = \"nopath\"")
            .unwrap_err();
        assert!(e.to_string().contains("nopath"), "{e}");
        let e = toml::from_str::<PlanSection>("start = [0]\ngoal = [1]\nplanner = \"rrt\"")
            .unwrap_err();
        assert!(e.to_string().contains("rrt"), "{e}");
        let c: CheckSection = toml::from_str("q = [0]\ncollision = false\ncase = \"b\"").unwrap();
        assert_eq!(c.case, Some(CheckCase::B));
        assert!(
            toml::from_str::<CheckSection>("q = [0]\ncollision = false\ncase = \"e\"").is_err()
        );
    }

    #[test]
    fn masked_entries_name_obstacles_and_cameras() {
        let r = Rules::new(Path::new("s.toml"));
        let m: MaskedSection =
            toml::from_str("obstacle = \"person\"\ncameras = [\"cam0\"]").unwrap();
        let obstacles = [Some("person"), None];
        assert!(
            m.validate("masked[0]", &obstacles, &["cam0", "cam1"], &r)
                .is_ok()
        );
        let e = m
            .validate("masked[0]", &obstacles, &["cam1"], &r)
            .unwrap_err();
        assert!(e.to_string().contains("masked[0].cameras[0]"), "{e}");
        let e = m.validate("masked[1]", &[None], &["cam0"], &r).unwrap_err();
        assert!(e.to_string().contains("masked[1].obstacle"), "{e}");
        assert!(toml::from_str::<MaskedSection>("obstacle = \"p\"\ncamera = []").is_err());
    }

    #[test]
    fn case_must_agree_with_verdict_under_the_paper() {
        let r = Rules::new(Path::new("s.toml"));
        let c = CheckSection {
            q: vec![0.0].into(),
            collision: true,
            case: Some(CheckCase::A),
        };
        assert!(
            c.validate("check[2]", &r, true)
                .unwrap_err()
                .to_string()
                .contains("check[2].case")
        );
        // Under the θ-hull `collision` is the hull's verdict.
        assert!(c.validate("check[2]", &r, false).is_ok());
        let p = PlanSection {
            start: vec![].into(),
            goal: vec![].into(),
            planner: None,
            time_limit: Some(0.0),
            seed: None,
            max_iterations: None,
            expect: PlanExpect::Found,
        };
        assert!(
            p.validate(&r)
                .unwrap_err()
                .to_string()
                .contains("plan.time_limit")
        );
        let p = PlanSection {
            time_limit: None,
            max_iterations: Some(0),
            ..p
        };
        assert!(
            p.validate(&r)
                .unwrap_err()
                .to_string()
                .contains("plan.max_iterations")
        );
    }
}
