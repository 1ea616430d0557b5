//! The `[plan]` query of a scenario, planned and graded: the planner runs with the scenario's
//! seed under an iteration limit (so the result depends on the seed only) against the same
//! validity `argus plan` uses (known geometry ∧ image predicate), the path is shortcut and
//! smoothed like `argus plan` does, and every segment of the result is validated against the
//! exact 3-D truth.
//!
//! Validation is a certificate, not only sampling: each segment is cut into pieces of at most
//! [`MAX_JOINT_STEP`] per joint; a piece from `a` to `b` is free when the robot's clearances
//! at its ends add up to at least the piece's travel bound `Σ_k |Δq_k| r_k`
//! ([`argus_checker::RobotModel::motion_bounds`]): no robot point moves further than that, so
//! at every instant the robot is clear either from `a` or from `b`. A piece that fails the
//! bound is bisected; a piece shorter than [`MIN_TRAVEL`] that still fails it is counted as a
//! collision (a contact closer than that is one).

use argus_cell::{ImageValidity, joint_space};
use argus_planner::{And, PlanSettings, PlanSetup, PlannerStatus, Termination};
use serde::Serialize;

use crate::error::{Result, ScenarioError};
use crate::load::{LoadedScenario, placed, world_source};
use crate::schema::{PlanExpect, PlanSection};
use crate::truth::{self, Solid};

/// Largest joint-space step between validated configurations, rad (0.5°).
pub const MAX_JOINT_STEP: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// A piece whose travel bound is below this (m) and still cannot be certified is a collision.
pub const MIN_TRAVEL: f64 = 1e-4;
/// Iteration budget when `[plan]` gives no `max_iterations`.
pub const DEFAULT_ITERATIONS: u64 = 2000;
/// Collision configurations kept in a report.
const KEEP: usize = 10;

/// The planned path of a scenario and its validation against the truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanOutcome {
    /// Planner used.
    pub planner: String,
    /// Planner seed.
    pub seed: u64,
    /// Iteration budget.
    pub max_iterations: u64,
    /// What the scenario expects: `"found"` or `"no_path"`.
    pub expected: String,
    /// The planner's status (`found`, `no_path`, `timeout`, `start_in_collision`, ...).
    pub status: String,
    /// Iterations the planner used.
    pub iterations: u64,
    /// Waypoints of the (simplified) path; 0 without a path.
    pub waypoints: usize,
    /// Configurations along the path at which the truth was evaluated.
    pub validated_samples: usize,
    /// Pieces of the path that intersect (or come within [`MIN_TRAVEL`] of) an obstacle
    /// masked in at most θ cameras or a static object.
    pub collisions: usize,
    /// Some of those configurations.
    pub collision_configs: Vec<Vec<f64>>,
    /// Samples touching an obstacle masked in more than θ cameras (outside the θ assumption:
    /// reported, not failed).
    pub excluded_hits: usize,
    /// Smallest clearance along the path to the validated geometry, m (none without a path).
    pub min_clearance: Option<f64>,
    /// Whether the outcome meets the expectation (for `found`: a path with no collision).
    pub ok: bool,
}

/// The truth a path is validated against.
pub(crate) struct PathTruth<'a> {
    /// Obstacles masked in at most θ cameras.
    pub covered: &'a [Solid],
    /// Obstacles masked in more than θ cameras.
    pub excluded: &'a [Solid],
}

/// Plans `plan` on `loaded` against `scene` and validates the result against `truth`.
pub(crate) fn run_plan(
    loaded: &LoadedScenario,
    scene: &argus_checker::Scene,
    plan: &PlanSection,
    truth: &PathTruth<'_>,
) -> Result<PlanOutcome> {
    let planner_err = |e: argus_cell::CellError| ScenarioError::Planner {
        path: loaded.path.clone(),
        field: "plan".into(),
        message: e.to_string(),
    };
    let checker = &loaded.checker;
    let robot = checker.robot();
    let known = loaded.known_geometry()?;
    let space = joint_space(robot).map_err(planner_err)?;
    let defaults = PlanSettings::default();
    let settings = PlanSettings {
        planner: plan.planner.map_or(defaults.planner, Into::into),
        seed: plan.seed.unwrap_or(defaults.seed),
        ..defaults
    };
    let (kind, seed) = (settings.planner, settings.seed);
    let setup = PlanSetup::new(
        space,
        And(ImageValidity::new(checker, scene), &known),
        settings,
    );
    let max_iterations = plan.max_iterations.unwrap_or(DEFAULT_ITERATIONS);
    let term = Termination::iterations(max_iterations);
    let report = setup
        .solve(&plan.start, &plan.goal, &term)
        .map_err(|e| planner_err(e.into()))?;
    let solution = &report.solution;
    let mut out = PlanOutcome {
        planner: kind.as_str().into(),
        seed,
        max_iterations,
        expected: plan.expect.as_str().into(),
        status: solution.status.as_str().into(),
        iterations: solution.iterations,
        waypoints: 0,
        validated_samples: 0,
        collisions: 0,
        collision_configs: Vec::new(),
        excluded_hits: 0,
        min_clearance: None,
        ok: false,
    };
    if solution.is_found() {
        out.waypoints = report.path.len();
        validate_path(loaded, &report.path, truth, &mut out);
    }
    out.ok = match plan.expect {
        PlanExpect::Found => solution.is_found() && out.collisions == 0,
        PlanExpect::NoPath => matches!(
            solution.status,
            PlannerStatus::NoPath | PlannerStatus::Timeout
        ),
    };
    Ok(out)
}

/// Gap (metres) below which a robot solid counts as touching a static object: a mesh base
/// standing on its pedestal is a rounding error away from it.
const TOUCHING: f64 = 1e-6;

/// Static objects as solids, with the (robot solid, static) pairs touching at `start` left
/// out (a base standing on its pedestal, closer than [`TOUCHING`] or intersecting): the known
/// geometry excludes contacts present everywhere, and a valid start has no other.
fn statics(loaded: &LoadedScenario, start: &[f64]) -> (Vec<Solid>, Vec<(usize, usize)>) {
    let solids: Vec<Solid> = loaded
        .scenario
        .static_objects
        .iter()
        .filter_map(|o| {
            let p = placed(o);
            truth::solid(&p.shape, &p.origin)
        })
        .collect();
    let body = loaded.world_solids(start);
    let mut touching = Vec::new();
    for (i, b) in body.iter().enumerate() {
        for (s, st) in solids.iter().enumerate() {
            if truth::distance(std::slice::from_ref(b), std::slice::from_ref(st)) <= TOUCHING {
                touching.push((i, s));
            }
        }
    }
    (solids, touching)
}

/// Clearance of the robot at `q` to `covered` and the statics (pairs in `skip` left out).
fn clearance(
    loaded: &LoadedScenario,
    q: &[f64],
    covered: &[Solid],
    statics: &[Solid],
    skip: &[(usize, usize)],
) -> (f64, Vec<Solid>) {
    let body = loaded.world_solids(q);
    let mut d = truth::distance(&body, covered);
    for (i, b) in body.iter().enumerate() {
        for (s, st) in statics.iter().enumerate() {
            if !skip.contains(&(i, s)) {
                d = d.min(truth::distance(
                    std::slice::from_ref(b),
                    std::slice::from_ref(st),
                ));
            }
        }
    }
    (d, body)
}

/// Certifies every segment of `path` (see the module documentation) and fills the counts.
fn validate_path(
    loaded: &LoadedScenario,
    path: &[Vec<f64>],
    truth: &PathTruth<'_>,
    out: &mut PlanOutcome,
) {
    let robot = &loaded.world;
    let bounds = robot.motion_bounds(world_source(robot));
    let Some(first) = path.first() else {
        return;
    };
    let (statics, skip) = statics(loaded, first);
    let mut min = f64::INFINITY;
    let mut eval = |q: &[f64], out: &mut PlanOutcome| {
        let (d, body) = clearance(loaded, q, truth.covered, &statics, &skip);
        out.validated_samples += 1;
        if truth::intersects(&body, truth.excluded) {
            out.excluded_hits += 1;
        }
        min = min.min(d);
        d
    };
    let travel = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .zip(&bounds)
            .map(|((x, y), r)| (y - x).abs() * r)
            .sum()
    };
    let lerp = |a: &[f64], b: &[f64], t: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
    };
    for w in path.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let widest = a
            .iter()
            .zip(b)
            .map(|(x, y)| (y - x).abs())
            .fold(0.0, f64::max);
        let n = ((widest / MAX_JOINT_STEP).ceil() as usize).max(1);
        let mut prev = a.clone();
        let mut c_prev = eval(&prev, out);
        for i in 1..=n {
            let next = lerp(a, b, i as f64 / n as f64);
            let c_next = eval(&next, out);
            // Bisect the piece until its ends' clearances cover its travel.
            let mut stack = vec![(prev.clone(), c_prev, next.clone(), c_next)];
            while let Some((p, cp, q, cq)) = stack.pop() {
                let t = travel(&p, &q);
                if cp + cq >= t && cp > 0.0 && cq > 0.0 {
                    continue;
                }
                if t < MIN_TRAVEL || cp <= 0.0 || cq <= 0.0 {
                    out.collisions += 1;
                    if out.collision_configs.len() < KEEP {
                        out.collision_configs
                            .push(if cp <= cq { p.clone() } else { q.clone() });
                    }
                    continue;
                }
                let m = lerp(&p, &q, 0.5);
                let cm = eval(&m, out);
                stack.push((m.clone(), cm, q, cq));
                stack.push((p, cp, m, cm));
            }
            prev = next;
            c_prev = c_next;
        }
    }
    out.min_clearance = Some(min);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure3() -> LoadedScenario {
        let f =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("library/figure3/scenario.toml");
        crate::load(&f).unwrap()
    }

    fn outcome() -> PlanOutcome {
        PlanOutcome {
            planner: "rrt-connect".into(),
            seed: 1,
            max_iterations: 1,
            expected: "found".into(),
            status: "found".into(),
            iterations: 0,
            waypoints: 2,
            validated_samples: 0,
            collisions: 0,
            collision_configs: Vec::new(),
            excluded_hits: 0,
            min_clearance: None,
            ok: false,
        }
    }

    fn obstacles(loaded: &LoadedScenario) -> Vec<Solid> {
        let o = placed(&loaded.scenario.obstacle[0]);
        vec![truth::solid(&o.shape, &o.origin).unwrap()]
    }

    /// Every obstacle of `covered` within the θ assumption, none outside it.
    fn covering(covered: &[Solid]) -> PathTruth<'_> {
        PathTruth {
            covered,
            excluded: &[],
        }
    }

    /// The outcome of validating the straight motion `from → to` against `truth`.
    fn validated(
        loaded: &LoadedScenario,
        truth: &PathTruth<'_>,
        from: [f64; 3],
        to: [f64; 3],
    ) -> PlanOutcome {
        let mut out = outcome();
        validate_path(loaded, &[from.to_vec(), to.to_vec()], truth, &mut out);
        out
    }

    #[test]
    fn a_path_through_an_obstacle_is_caught_between_samples() {
        let loaded = figure3();
        let covered = obstacles(&loaded);
        let t = covering(&covered);
        // Straight through the 8 cm box at x = 0.4: both ends are clear, the middle is not.
        let out = validated(&loaded, &t, [-0.8, 0.0, 0.0], [1.2, 0.0, 0.0]);
        assert!(out.collisions > 0, "{out:?}");
        assert_eq!(out.min_clearance, Some(0.0));
        // The same motion 0.5 m to the side is certified free.
        let out = validated(&loaded, &t, [-0.8, 0.6, 0.0], [1.2, 0.6, 0.0]);
        assert_eq!(out.collisions, 0, "{out:?}");
        let c = out.min_clearance.unwrap();
        assert!((c - (0.6 - 0.15 - 0.04)).abs() < 1e-6, "{c}");
        // Hitting an obstacle outside the θ assumption is counted apart.
        let t = PathTruth {
            covered: &[],
            excluded: &covered,
        };
        let out = validated(&loaded, &t, [-0.8, 0.0, 0.0], [1.2, 0.0, 0.0]);
        assert_eq!(out.collisions, 0);
        assert!(out.excluded_hits > 0);
    }

    #[test]
    fn a_grazing_piece_is_refined_not_passed() {
        // A motion whose ends are clear by 2 mm each but whose travel is 2 m: only bisection
        // can certify it, and it must not skip the box in between.
        let loaded = figure3();
        let covered = obstacles(&loaded);
        let t = covering(&covered);
        // y = 0.191: the body's side (0.15) is 1 mm past the box's far face (0.04): no contact.
        let out = validated(&loaded, &t, [-0.8, 0.191, 0.0], [1.2, 0.191, 0.0]);
        assert_eq!(out.collisions, 0, "{out:?}");
        let out = validated(&loaded, &t, [-0.8, 0.189, 0.0], [1.2, 0.189, 0.0]);
        assert!(out.collisions > 0, "{out:?}");
    }
}
