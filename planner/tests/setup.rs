//! [`PlanSetup`]: its stages give what the planner, the simplifier and the timing give when
//! assembled by hand with the same settings, and its report says how the query ended.

mod common;

use argus_planner::replan::TimedMotion;
use argus_planner::timing::TimingLimits;
use argus_planner::{
    AnyPlanner, PlanSettings, PlanSetup, Planner, PlannerKind, PlannerStatus, RrtConnect,
    Termination,
};
use common::*;
use rand::SeedableRng;

type WorldFn = fn() -> (argus_planner::JointSpace, World, Vec<f64>, Vec<f64>);

#[test]
fn solve_equals_the_stages_assembled_by_hand() {
    for (name, world_fn) in [("discs_2d", discs_2d as WorldFn), ("boxes_6d", boxes_6d)] {
        let (space, world, start, goal) = world_fn();
        for kind in PlannerKind::ALL {
            for seed in [1, 7] {
                let settings = PlanSettings {
                    planner: kind,
                    seed,
                    ..PlanSettings::default()
                };
                let limits = TimingLimits::uniform(space.dof(), 1.0, 2.0).unwrap();
                let term = Termination::iterations(5_000);
                let setup = PlanSetup::new(space.clone(), checker(&space, &world), settings)
                    .with_limits(limits.clone());
                let report = setup.solve(&start, &goal, &term).unwrap();
                assert_eq!(report.status, PlannerStatus::Found, "{name} {kind} {seed}");
                // By hand, the way the CLI and the suite used to.
                let v = checker(&space, &world);
                let mut planner = match kind {
                    PlannerKind::RrtConnect => AnyPlanner::RrtConnect(
                        RrtConnect::new(space.clone(), &v, 0.5, seed).unwrap(),
                    ),
                    _ => AnyPlanner::new(kind, space.clone(), &v, seed).unwrap(),
                };
                let solution = planner.solve(&start, &goal, &term).unwrap();
                assert_eq!(solution.path, report.solution.path, "{name} {kind} {seed}");
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                let path =
                    argus_planner::simplify::simplify(&space, &v, &solution.path, 30, 2, &mut rng);
                assert_eq!(path, report.path, "{name} {kind} {seed}");
                assert_path_valid(&space, &world, &report.path, &start, &goal);
                let motion = TimedMotion::rest_to_rest(&path, &limits, 0.0).unwrap();
                let timed = report
                    .motion
                    .as_ref()
                    .expect("limits given: a timed motion");
                assert_eq!(timed.t_end(), motion.t_end());
                assert!(report.state_checks + report.motion_checks > 0);
                let t = report.times;
                assert!(t.plan_ms >= 0.0 && t.shortcut_ms >= 0.0 && t.time_parametrize_ms >= 0.0);
            }
        }
    }
}

#[test]
fn the_report_says_how_the_query_ended() {
    let (space, world, start, goal) = wall_2d();
    for kind in PlannerKind::ALL {
        let settings = PlanSettings {
            planner: kind,
            ..PlanSettings::default()
        };
        let setup = PlanSetup::new(space.clone(), checker(&space, &world), settings);
        let report = setup
            .solve(&start, &goal, &Termination::iterations(500))
            .unwrap();
        assert_ne!(report.status, PlannerStatus::Found, "{kind}");
        assert!(report.path.is_empty() && report.motion.is_none());
        // Without limits nothing is timed, and a start inside an obstacle says so.
        let (space, world, _, goal) = discs_2d();
        let setup = PlanSetup::new(space.clone(), checker(&space, &world), settings);
        let report = setup
            .solve(&[0.5, 0.5], &goal, &Termination::iterations(100))
            .unwrap();
        assert_eq!(report.status, PlannerStatus::StartInCollision, "{kind}");
    }
}
