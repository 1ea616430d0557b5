//! RRT-Connect, PRM and Lazy PRM over scenarios of the library with fixed seeds: a path where
//! one exists, certified free against the 3-D ground truth segment by segment (the suite's
//! certificate); no path where none exists.

mod common;

use common::library;

use argus_scenarios::PlannerKind;

fn plan_with(
    name: &str,
    kind: PlannerKind,
    iterations: u64,
) -> argus_scenarios::suite::PlanOutcome {
    let mut loaded = argus_scenarios::load(&library(name)).unwrap();
    let plan = loaded
        .scenario
        .plan
        .as_mut()
        .expect("the scenario has a [plan]");
    plan.planner = Some(kind);
    plan.max_iterations = Some(iterations);
    let report = argus_scenarios::run_scenario(&loaded, 0, 1).unwrap();
    report.plan.expect("planned")
}

#[test]
fn every_planner_finds_a_certified_path_in_the_default_cell_and_the_border_cell() {
    for name in ["default_cell", "border_obstacle"] {
        for (kind, iterations) in [
            (PlannerKind::RrtConnect, 2000),
            (PlannerKind::LazyPrm, 1500),
            (PlannerKind::Prm, 600),
        ] {
            let out = plan_with(name, kind, iterations);
            assert_eq!(out.status, "found", "{name} {kind:?}: {out:?}");
            assert_eq!(
                out.collisions, 0,
                "{name} {kind:?}: {:?}",
                out.collision_configs
            );
            assert!(
                out.validated_samples > 0 && out.ok,
                "{name} {kind:?}: {out:?}"
            );
        }
    }
}

#[test]
fn no_planner_claims_a_path_where_none_exists() {
    for (kind, iterations) in [
        (PlannerKind::RrtConnect, 1000),
        (PlannerKind::LazyPrm, 800),
        (PlannerKind::Prm, 400),
    ] {
        let out = plan_with("no_path", kind, iterations);
        assert!(
            out.status == "no_path" || out.status == "timeout",
            "{kind:?}: {out:?}"
        );
        assert!(out.ok);
    }
}
