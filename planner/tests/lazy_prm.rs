//! Lazy PRM: roadmap reuse across queries and lazy re-checking after a world change.

mod common;

use argus_planner::{
    CheckState, Connection, LazyPrm, Planner, PlannerStatus, RoadmapConfig, Termination,
};
use common::*;

fn config() -> RoadmapConfig {
    RoadmapConfig {
        connection: Connection::KNearest(10),
        batch: 100,
        max_nodes: 20_000,
    }
}

#[test]
fn roadmap_is_reused_across_queries() {
    let (space, world, start, goal) = boxes_6d();
    let checker = checker(&space, &world);
    let mut p = LazyPrm::new(space.clone(), &checker, config(), 3).unwrap();
    let term = Termination::iterations(20_000);
    let a = p.solve(&start, &goal, &term).unwrap();
    assert_eq!(a.status, PlannerStatus::Found);
    assert_path_valid(&space, &world, &a.path, &start, &goal);
    let nodes = p.roadmap_nodes();

    // A second query between new configurations keeps and extends the same roadmap.
    let (s2, g2) = (
        vec![-0.8, 0.5, 0.0, 0.0, 0.3, 0.0],
        vec![0.8, 0.5, 0.0, 0.0, -0.3, 0.0],
    );
    let b = p.solve(&s2, &g2, &term).unwrap();
    assert_eq!(b.status, PlannerStatus::Found);
    assert_path_valid(&space, &world, &b.path, &s2, &g2);
    assert!(p.roadmap_nodes() >= nodes + 2);
    assert!(
        b.iterations <= a.iterations,
        "{} > {}",
        b.iterations,
        a.iterations
    );
    let known = (0..p.roadmap_edges())
        .filter(|&i| p.edge_state(i) == Some(CheckState::Valid(0)))
        .count();
    assert!(known >= a.path.len() - 1);

    // Repeating the first query reuses its end-point nodes and needs no new check at all.
    let before = (p.roadmap_nodes(), checker.motion_checks());
    let c = p.solve(&start, &goal, &term).unwrap();
    assert_eq!(c.path, a.path);
    assert_eq!((p.roadmap_nodes(), checker.motion_checks()), before);
}

#[test]
fn generation_bump_rechecks_fewer_edges_than_fresh_build() {
    for (world_fn, seed) in [(discs_2d as fn() -> _, 4u64), (boxes_6d, 4), (gap_2d, 9)] {
        let (space, world, start, goal) = world_fn();
        let term = Termination::iterations(20_000);

        let fresh_checker = checker(&space, &world);
        let mut fresh = LazyPrm::new(space.clone(), &fresh_checker, config(), seed).unwrap();
        let first = fresh.solve(&start, &goal, &term).unwrap();
        assert_eq!(first.status, PlannerStatus::Found);
        let fresh_checks = fresh_checker.motion_checks();

        // New camera frames (here: the same world) -> bump the generation and re-plan.
        let g = fresh.bump_generation();
        assert_eq!(g, 1);
        fresh.reset_stats();
        let again = fresh.solve(&start, &goal, &term).unwrap();
        assert_eq!(again.status, PlannerStatus::Found);
        assert_path_valid(&space, &world, &again.path, &start, &goal);
        let rechecks = fresh_checker.motion_checks() - fresh_checks;
        assert_eq!(rechecks, fresh.stats().edge_checks);
        // Only the previously valid path was re-checked.
        assert_eq!(rechecks as usize, again.path.len() - 1);
        assert!(rechecks < fresh_checks, "{rechecks} >= {fresh_checks}");
        eprintln!("re-checks after bump {rechecks}, fresh build {fresh_checks}");
        assert_eq!(again.iterations, 0);
    }
}

#[test]
fn world_change_is_seen_after_bump() {
    let (space, world, start, goal) = discs_2d();
    let term = Termination::iterations(20_000);
    let before = checker(&space, &world);
    let mut p = LazyPrm::new(space.clone(), &before, config(), 2).unwrap();
    let a = p.solve(&start, &goal, &term).unwrap();
    assert_eq!(a.status, PlannerStatus::Found);

    // An obstacle appears on a waypoint of the old path; the new checker replaces the old one.
    let mut changed = world.clone();
    let mid = a.path[a.path.len() / 2].clone();
    changed.balls.push((mid.clone(), 0.06));
    let after = checker(&space, &changed);
    assert!(after.is_valid_state(&start) && after.is_valid_state(&goal));
    p.set_validity(&after);
    assert_eq!(p.generation(), 1);
    let b = p.solve(&start, &goal, &term).unwrap();
    assert_eq!(b.status, PlannerStatus::Found);
    assert_path_valid(&space, &changed, &b.path, &start, &goal);
    assert_ne!(a.path, b.path);
}

#[test]
fn wall_reports_no_path_and_keeps_invalid_verdicts() {
    let (space, world, start, goal) = wall_2d();
    let checker = checker(&space, &world);
    let mut p = LazyPrm::new(space, &checker, config(), 1).unwrap();
    let sol = p
        .solve(&start, &goal, &Termination::iterations(1_000))
        .unwrap();
    assert_eq!(sol.status, PlannerStatus::NoPath);
    assert_eq!(sol.iterations, 1_000);
    let invalid = (0..p.roadmap_edges())
        .filter(|&i| p.edge_state(i) == Some(CheckState::Invalid(0)))
        .count();
    assert!(invalid > 0);
    assert!(p.stats().rejected_paths > 0);
}

trait StateCheck {
    fn is_valid_state(&self, q: &[f64]) -> bool;
}

impl StateCheck for Checker {
    fn is_valid_state(&self, q: &[f64]) -> bool {
        argus_planner::StateValidity::is_valid(self, q)
    }
}
