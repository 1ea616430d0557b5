//! The scenario regression suite: a loaded scenario's `[[check]]` expectations, and a seeded
//! sample of configurations graded against exact 3-D ground truth.
//!
//! A **false negative** is a sampled configuration that truly intersects an obstacle masked in
//! at most θ cameras, yet the checker answers free — a breach of the safety property. A
//! **false positive** is a collision answer for a configuration at least
//! [`FP_CLEARANCE`] from every obstacle and inside the workspace box (answered by the
//! images). Obstacles masked in more than θ cameras are outside the θ assumption; they are
//! left out of the false-negative truth and counted per scenario.
//!
//! When the scenario has a `[plan]`, the planner runs on it (see [`plan`]) and the path is
//! certified free against the truth; a collision, or an outcome other than the expected one
//! (`expect`), fails the scenario.

mod masked;
pub mod plan;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use argus_checker::{Case, CheckerError, Method, Reason, Scene};

use crate::error::{Result, ScenarioError};
use crate::load::{LoadedScenario, placed};
use crate::schema::CheckCase;
use crate::truth::{self, Solid};

pub use masked::is_masked;
pub use plan::PlanOutcome;

/// Smallest distance to every obstacle for a configuration to count towards the
/// false-positive rate, m.
pub const FP_CLEARANCE: f64 = 0.05;

/// One `[[check]]` entry: expected and actual verdicts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckOutcome {
    /// The configuration.
    pub q: Vec<f64>,
    /// Expected verdict (true = collision).
    pub expected_collision: bool,
    /// Expected case (`"a"`..`"d"`), if given.
    pub expected_case: Option<String>,
    /// The checker's verdict.
    pub collision: bool,
    /// The checker's case (`"hull"` under the θ-hull).
    pub case: String,
    /// The paper method's case, when the scenario's method is the hull and a case is expected
    /// (cases are checked under the paper's predicate).
    pub paper_case: Option<String>,
    /// What decided: `"images"` or `"outside_workspace"`.
    pub reason: String,
    /// Whether the verdict (and the case, when given) matches.
    pub ok: bool,
}

/// In which cameras one obstacle is masked at the current configuration.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Masking {
    /// The obstacle's name (or `obstacle[k]`).
    pub obstacle: String,
    /// Names of the cameras masking it, in camera order.
    pub masked_in: Vec<String>,
    /// Whether the θ assumption covers it (masked in at most θ cameras).
    pub covered: bool,
}

/// One `[[masked]]` entry: expected and actual cameras.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MaskedOutcome {
    /// The obstacle.
    pub obstacle: String,
    /// Expected camera names.
    pub expected: Vec<String>,
    /// Cameras the truth finds masking it.
    pub actual: Vec<String>,
    /// Whether the two sets agree.
    pub ok: bool,
}

/// The suite's result for one scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioReport {
    /// Scenario name.
    pub name: String,
    /// The `[[check]]` entries, in file order.
    pub checks: Vec<CheckOutcome>,
    /// Per obstacle, the cameras masking it at the current configuration.
    pub masking: Vec<Masking>,
    /// The `[[masked]]` entries, in file order.
    pub masked_checks: Vec<MaskedOutcome>,
    /// Configurations sampled.
    pub samples: usize,
    /// The seed of the sample.
    pub seed: u64,
    /// Sampled configurations truly intersecting an obstacle masked in at most θ cameras.
    pub true_collisions: usize,
    /// Of those, the ones the checker answered free (each a safety breach).
    pub false_negatives: usize,
    /// The false-negative configurations.
    pub false_negative_configs: Vec<Vec<f64>>,
    /// Sampled configurations at least [`FP_CLEARANCE`] from every obstacle, inside the box.
    pub clear_samples: usize,
    /// Of those, the ones the checker answered collision.
    pub false_positives: usize,
    /// `false_positives / clear_samples` (0 when there are none).
    pub false_positive_rate: f64,
    /// Obstacles masked in more than θ cameras (left out of the false-negative truth).
    pub excluded_obstacles: Vec<String>,
    /// The `[plan]` query and its path's validation (none without `[plan]`).
    pub plan: Option<PlanOutcome>,
    /// The scenario's collision method (`"hull"` or `"paper"`).
    pub method: String,
    /// The same samples under the other method.
    pub other: MethodOutcome,
}

/// False negatives and positives of one method on the suite's samples.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodOutcome {
    /// `"hull"` or `"paper"`.
    pub method: String,
    /// Truly colliding samples answered free (safety breaches).
    pub false_negatives: usize,
    /// Clear samples answered collision.
    pub false_positives: usize,
    /// Clear samples (answered by the images under this method).
    pub clear_samples: usize,
    /// `false_positives / clear_samples` (0 when there are none).
    pub false_positive_rate: f64,
}

impl ScenarioReport {
    /// `[[check]]` and `[[masked]]` entries that matched.
    pub fn checks_ok(&self) -> usize {
        self.checks.iter().filter(|c| c.ok).count()
            + self.masked_checks.iter().filter(|c| c.ok).count()
    }

    /// `[[check]]` and `[[masked]]` entries that did not match.
    pub fn checks_failed(&self) -> usize {
        self.checks.len() + self.masked_checks.len() - self.checks_ok()
    }

    /// No false negative, every expectation met, and the plan (if any) as expected and free.
    pub fn passed(&self) -> bool {
        self.false_negatives == 0
            && self.other.false_negatives == 0
            && self.checks_failed() == 0
            && self.plan.as_ref().is_none_or(|p| p.ok)
    }
}

/// Runs the suite on `loaded`: its `[[check]]` entries and `samples` configurations drawn
/// uniformly in the joint limits with `seed` (infinite limits clamped to ±π).
pub fn run_scenario(loaded: &LoadedScenario, samples: usize, seed: u64) -> Result<ScenarioReport> {
    run_scenario_with(loaded, samples, seed, &|_| {})
}

fn case_str(c: Case) -> &'static str {
    c.as_str()
}

fn check_case(c: CheckCase) -> Case {
    match c {
        CheckCase::A => Case::A,
        CheckCase::B => Case::B,
        CheckCase::C => Case::C,
        CheckCase::D => Case::D,
    }
}

/// [`run_scenario`] with `hook` applied to the scene before any check (to test the suite
/// itself with a deliberately wrong checker).
pub fn run_scenario_with(
    loaded: &LoadedScenario,
    samples: usize,
    seed: u64,
    hook: &dyn Fn(&mut Scene),
) -> Result<ScenarioReport> {
    let path = &loaded.path;
    let err = |field: String| {
        move |e: CheckerError| ScenarioError::Checker {
            path: path.clone(),
            field,
            source: Box::new(e),
        }
    };
    let checker = &loaded.checker;
    let scenario = &loaded.scenario;
    let method = checker.config().method;
    let other_method = match method {
        Method::Hull => Method::Paper,
        Method::Paper => Method::Hull,
    };
    let other = checker.with_method(other_method);
    let mut scene = loaded.scene()?;
    let mut other_scene = loaded.scene_with(&other)?;
    // Masking is a property of the real scene, judged before the hook changes anything.
    let theta = checker.config().theta;
    let mut covered: Vec<Solid> = Vec::new();
    let mut all: Vec<Solid> = Vec::new();
    let mut excluded = Vec::new();
    let mut excluded_solids: Vec<Solid> = Vec::new();
    let mut masking = Vec::new();
    for (k, o) in scenario.obstacle.iter().enumerate() {
        let p = placed(o);
        let name = o.name.clone().unwrap_or_else(|| format!("obstacle[{k}]"));
        let solid = truth::solid(&p.shape, &p.origin).ok_or_else(|| ScenarioError::Invalid {
            path: path.clone(),
            field: format!("obstacle[{k}]"),
            reason: "shape has no exact ground-truth geometry".into(),
        })?;
        let mut masked_in = Vec::new();
        for (cam, camera) in checker.cameras().iter().enumerate() {
            if is_masked(checker, &scene, cam, k, o, path)? {
                masked_in.push(camera.name().to_string());
            }
        }
        let masked = masked_in.len();
        masking.push(Masking {
            obstacle: name.clone(),
            masked_in,
            covered: masked <= theta,
        });
        all.push(solid.clone());
        if masked <= theta {
            covered.push(solid);
        } else {
            excluded.push(name);
            excluded_solids.push(solid);
        }
    }
    let masked_checks = scenario
        .masked
        .iter()
        .map(|m| {
            let actual = masking
                .iter()
                .find(|x| x.obstacle == m.obstacle)
                .map(|x| x.masked_in.clone())
                .unwrap_or_default();
            let mut want = m.cameras.clone();
            want.sort();
            let mut got = actual.clone();
            got.sort();
            MaskedOutcome {
                obstacle: m.obstacle.clone(),
                expected: m.cameras.clone(),
                actual,
                ok: want == got,
            }
        })
        .collect();
    hook(&mut scene);
    hook(&mut other_scene);
    checker
        .rebuild_hull(&mut scene)
        .map_err(err("camera frames".into()))?;
    other
        .rebuild_hull(&mut other_scene)
        .map_err(err("camera frames".into()))?;
    let (paper, paper_scene) = if method == Method::Paper {
        (checker, &scene)
    } else {
        (&other, &other_scene)
    };
    let mut scratch = checker.scratch();
    let mut checks = Vec::with_capacity(scenario.check.len());
    for (k, c) in scenario.check.iter().enumerate() {
        let v = checker
            .check(&scene, &c.q, &mut scratch)
            .map_err(err(format!("check[{k}].q")))?;
        // Cases belong to the paper's predicate: checked under it whatever the method.
        let paper_case = match c.case {
            Some(_) if method == Method::Hull => Some(
                paper
                    .check(paper_scene, &c.q, &mut scratch)
                    .map_err(err(format!("check[{k}].q")))?
                    .case,
            ),
            _ => Some(v.case),
        }
        .flatten();
        let ok =
            v.collision == c.collision && c.case.is_none_or(|e| Some(check_case(e)) == paper_case);
        checks.push(CheckOutcome {
            q: c.q.to_vec(),
            expected_collision: c.collision,
            expected_case: c.case.map(|e| case_str(check_case(e)).to_string()),
            collision: v.collision,
            case: v.case_str().into(),
            paper_case: (method == Method::Hull && c.case.is_some())
                .then(|| paper_case.map_or("none", |p| p.as_str()).to_string()),
            reason: v.reason.as_str().into(),
            ok,
        });
    }
    let robot = checker.robot();
    let limits: Vec<(f64, f64)> = (0..robot.dof())
        .map(|k| {
            let l = &robot.active_joint(k).limits;
            let lo = if l.lower.is_finite() {
                l.lower
            } else {
                -std::f64::consts::PI
            };
            let hi = if l.upper.is_finite() {
                l.upper
            } else {
                std::f64::consts::PI
            };
            (lo, hi)
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = ScenarioReport {
        name: scenario.name.clone(),
        checks,
        masking,
        masked_checks,
        samples,
        seed,
        true_collisions: 0,
        false_negatives: 0,
        false_negative_configs: Vec::new(),
        clear_samples: 0,
        false_positives: 0,
        false_positive_rate: 0.0,
        excluded_obstacles: excluded,
        plan: None,
        method: method.as_str().into(),
        other: MethodOutcome {
            method: other_method.as_str().into(),
            false_negatives: 0,
            false_positives: 0,
            clear_samples: 0,
            false_positive_rate: 0.0,
        },
    };
    let mut other_scratch = other.scratch();
    for _ in 0..samples {
        let q: Vec<f64> = limits
            .iter()
            .map(|&(lo, hi)| {
                if hi > lo {
                    rng.random_range(lo..=hi)
                } else {
                    lo
                }
            })
            .collect();
        let v = checker
            .check(&scene, &q, &mut scratch)
            .map_err(err("sampled configuration".into()))?;
        let w = other
            .check(&other_scene, &q, &mut other_scratch)
            .map_err(err("sampled configuration".into()))?;
        let body = loaded.world_solids(&q);
        if truth::intersects(&body, &covered) {
            report.true_collisions += 1;
            if !v.collision {
                report.false_negatives += 1;
                report.false_negative_configs.push(q);
            }
            report.other.false_negatives += usize::from(!w.collision);
        } else if truth::distance(&body, &all) >= FP_CLEARANCE {
            if v.reason == Reason::Images {
                report.clear_samples += 1;
                report.false_positives += usize::from(v.collision);
            }
            if w.reason == Reason::Images {
                report.other.clear_samples += 1;
                report.other.false_positives += usize::from(w.collision);
            }
        }
    }
    if report.clear_samples > 0 {
        report.false_positive_rate = report.false_positives as f64 / report.clear_samples as f64;
    }
    if report.other.clear_samples > 0 {
        report.other.false_positive_rate =
            report.other.false_positives as f64 / report.other.clear_samples as f64;
    }
    if let Some(p) = &scenario.plan {
        let truth = plan::PathTruth {
            covered: &covered,
            excluded: &excluded_solids,
        };
        report.plan = Some(plan::run_plan(loaded, &scene, p, &truth)?);
    }
    Ok(report)
}
