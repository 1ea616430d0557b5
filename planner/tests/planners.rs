//! End-to-end behaviour of all three planners on toy worlds (fixed seeds).

mod common;

use std::time::{Duration, Instant};

use argus_planner::{
    AnyPlanner, Connection, LazyPrm, Planner, PlannerError, PlannerKind, PlannerStatus, Prm,
    RoadmapConfig, RrtConnect, Termination,
};
use common::*;

fn config() -> RoadmapConfig {
    RoadmapConfig {
        connection: Connection::KNearest(10),
        batch: 50,
        max_nodes: 20_000,
    }
}

fn make<'a>(
    kind: PlannerKind,
    space: &argus_planner::JointSpace,
    checker: &'a Checker,
    seed: u64,
) -> AnyPlanner<&'a Checker> {
    make_with(kind, space, checker, seed, config())
}

fn make_with<'a>(
    kind: PlannerKind,
    space: &argus_planner::JointSpace,
    checker: &'a Checker,
    seed: u64,
    config: RoadmapConfig,
) -> AnyPlanner<&'a Checker> {
    let space = space.clone();
    match kind {
        PlannerKind::RrtConnect => {
            AnyPlanner::RrtConnect(RrtConnect::new(space, checker, 0.2, seed).unwrap())
        }
        PlannerKind::Prm => AnyPlanner::Prm(Prm::new(space, checker, config, seed).unwrap()),
        PlannerKind::LazyPrm => {
            AnyPlanner::LazyPrm(LazyPrm::new(space, checker, config, seed).unwrap())
        }
    }
}

type WorldFn = fn() -> (argus_planner::JointSpace, World, Vec<f64>, Vec<f64>);

#[test]
fn finds_valid_paths_in_2d_and_6d() {
    let worlds: [(&str, WorldFn); 3] = [
        ("discs_2d", discs_2d),
        ("gap_2d", gap_2d),
        ("boxes_6d", boxes_6d),
    ];
    for (name, world_fn) in worlds {
        let (space, world, start, goal) = world_fn();
        for kind in PlannerKind::ALL {
            for seed in [1, 2, 3] {
                let checker = checker(&space, &world);
                let mut p = make(kind, &space, &checker, seed);
                let sol = p
                    .solve(&start, &goal, &Termination::iterations(20_000))
                    .unwrap();
                assert_eq!(
                    sol.status,
                    PlannerStatus::Found,
                    "{kind} on {name}, seed {seed}"
                );
                assert_path_valid(&space, &world, &sol.path, &start, &goal);
                assert!(sol.nodes >= 2);
                assert!(checker.motion_checks() > 0);
            }
        }
    }
}

#[test]
fn separated_start_and_goal_terminate() {
    for (world_fn, iters) in [(wall_2d as WorldFn, 3_000), (wall_6d as WorldFn, 3_000)] {
        let (space, world, start, goal) = world_fn();
        for kind in PlannerKind::ALL {
            let checker = checker(&space, &world);
            let mut p = make(kind, &space, &checker, 5);
            let sol = p
                .solve(&start, &goal, &Termination::iterations(iters))
                .unwrap();
            let want = match kind {
                PlannerKind::RrtConnect => PlannerStatus::Timeout,
                _ => PlannerStatus::NoPath,
            };
            assert_eq!(sol.status, want, "{kind}");
            assert!(sol.path.is_empty());
            assert_eq!(sol.iterations, iters);
        }
    }
}

#[test]
fn time_limit_terminates() {
    let (space, world, start, goal) = wall_2d();
    // A node cap no machine reaches in the budget: a fast machine filled the usual 20 000
    // nodes before the deadline, and PRM then rightly said "no path" (the cap is spent).
    let uncapped = RoadmapConfig {
        max_nodes: usize::MAX,
        ..config()
    };
    for kind in PlannerKind::ALL {
        let checker = checker(&space, &world);
        let mut p = make_with(kind, &space, &checker, 5, uncapped);
        let t0 = Instant::now();
        let sol = p
            .solve(
                &start,
                &goal,
                &Termination::time(Duration::from_millis(150)),
            )
            .unwrap();
        assert!(
            t0.elapsed() < Duration::from_secs(5),
            "{kind} overran its deadline"
        );
        // Out of time is a timeout for every planner (PRM said "no path").
        assert_eq!(sol.status, PlannerStatus::Timeout, "{kind}");
    }
}

#[test]
fn start_or_goal_in_collision() {
    let (space, world, start, goal) = discs_2d();
    let inside = vec![0.5, 0.5];
    for kind in PlannerKind::ALL {
        let checker = checker(&space, &world);
        let mut p = make(kind, &space, &checker, 1);
        let term = Termination::iterations(100);
        assert_eq!(
            p.solve(&inside, &goal, &term).unwrap().status,
            PlannerStatus::StartInCollision
        );
        assert_eq!(
            p.solve(&start, &inside, &term).unwrap().status,
            PlannerStatus::GoalInCollision
        );
        assert_eq!(
            PlannerStatus::StartInCollision.as_str(),
            "start_in_collision"
        );
    }
}

#[test]
fn same_seed_same_result_under_iteration_limit() {
    for world_fn in [discs_2d as WorldFn, boxes_6d as WorldFn] {
        let (space, world, start, goal) = world_fn();
        for kind in PlannerKind::ALL {
            let run = |seed| {
                let checker = checker(&space, &world);
                let mut p = make(kind, &space, &checker, seed);
                let sol = p
                    .solve(&start, &goal, &Termination::iterations(20_000))
                    .unwrap();
                (sol, checker.motion_checks())
            };
            let (a, ca) = run(11);
            let (b, cb) = run(11);
            assert_eq!(a, b, "{kind}");
            assert_eq!(ca, cb, "{kind}");
            assert_eq!(a.status, PlannerStatus::Found);
        }
    }
}

#[test]
fn malformed_queries_are_errors() {
    let (space, world, start, _) = discs_2d();
    for kind in PlannerKind::ALL {
        let checker = checker(&space, &world);
        let mut p = make(kind, &space, &checker, 1);
        let term = Termination::iterations(10);
        assert_eq!(
            p.solve(&start, &[0.5], &term),
            Err(PlannerError::DofMismatch {
                input: 1,
                required: 2
            })
        );
        assert!(matches!(
            p.solve(&[f64::NAN, 0.5], &start, &term),
            Err(PlannerError::NotFinite { joint: 0, .. })
        ));
        assert!(matches!(
            p.solve(&start, &[0.5, 1.5], &term),
            Err(PlannerError::OutOfBounds { joint: 1, .. })
        ));
        assert_eq!(p.name(), kind.as_str());
    }
    assert!(RrtConnect::new(space.clone(), checker(&space, &world), 0.0, 1).is_err());
}

#[test]
fn prm_radius_connection_and_roadmap_reuse() {
    let (space, world, start, goal) = discs_2d();
    let checker = checker(&space, &world);
    let cfg = RoadmapConfig {
        connection: Connection::Radius(0.15),
        ..config()
    };
    let mut p = Prm::new(space.clone(), &checker, cfg, 8).unwrap();
    let a = p
        .solve(&start, &goal, &Termination::iterations(20_000))
        .unwrap();
    assert_eq!(a.status, PlannerStatus::Found);
    assert_path_valid(&space, &world, &a.path, &start, &goal);
    let nodes = p.roadmap_nodes();
    // The reverse query is answered from the same roadmap without new samples.
    let b = p
        .solve(&goal, &start, &Termination::iterations(20_000))
        .unwrap();
    assert_eq!(b.status, PlannerStatus::Found);
    assert_eq!(b.iterations, 0);
    assert_eq!(p.roadmap_nodes(), nodes + 2);
    assert_path_valid(&space, &world, &b.path, &goal, &start);
    assert!(
        Prm::new(
            space,
            &checker,
            RoadmapConfig {
                connection: Connection::Radius(-1.0),
                ..config()
            },
            1
        )
        .is_err()
    );
}
