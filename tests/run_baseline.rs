//! The truth-knowing baseline of synthetic runs: the same re-planning loop fed the obstacles'
//! true geometry, which prices what seeing only through cameras costs.

mod common;

use common::{actions, library};

use argus_planner::replan::Action;
use argus_scenarios::run::{RunLog, RunOptions};

/// A library scenario's text with its URDF path made absolute and `edit` applied, loaded and
/// run with `opts`.
fn run_edited(name: &str, edit: impl Fn(String) -> String, opts: &RunOptions) -> RunLog {
    let tmp = tempfile::tempdir().unwrap();
    let path = common::library_edited(name, tmp.path(), edit);
    let loaded = argus_scenarios::load(&path).unwrap();
    argus_scenarios::run::run(&loaded, opts, &mut |_, _| {}).unwrap()
}

#[test]
fn the_baseline_of_the_person_walking_in_arrives_and_prices_seeing() {
    let log = run_edited("person_walks_in", |t| t, &RunOptions::default());
    let b = log
        .baseline
        .as_ref()
        .expect("a synthetic run has a baseline");
    assert!(b.truth_collision_at.is_none() && log.truth_collision_at.is_none());
    let (seeing, knowing) = (log.arrived_at.unwrap(), b.arrived_at.unwrap());
    let ratio = log.price_of_seeing().unwrap();
    assert!((ratio - seeing / knowing).abs() < 1e-12);
    // The floor: at most 1.5x the truth-knowing baseline.
    assert!(ratio <= 1.5, "{seeing} s vs {knowing} s");
    // Same reach as the image loop, one decision per frame set until it is done.
    assert!((b.reach_m - log.events[0].report.reach_m).abs() < 1e-12);
    assert_eq!(b.actions[0], (0.0, Action::Resumed));
    assert!(b.actions.windows(2).all(|w| w[1].0 > w[0].0));
    assert!(b.rest_s >= 0.0 && b.rest_s < knowing);
    // Without the baseline the image loop decides exactly the same.
    let alone = run_edited(
        "person_walks_in",
        |t| t,
        &RunOptions {
            no_baseline: true,
            ..RunOptions::default()
        },
    );
    assert!(alone.baseline.is_none() && alone.price_of_seeing().is_none());
    assert_eq!(actions(&alone), actions(&log));
    assert_eq!(alone.arrived_at, log.arrived_at);
}

#[test]
fn the_baseline_keeps_the_reach_from_a_still_obstacle() {
    // The default cell with a walking person's safety and a fast arm (reach 0.261 m), its box
    // taken off the table: the baseline passes the standing person no closer than the reach
    // (its motion check is conservative). Fed the obstacles without the reach it passes at
    // 0.16 m, so this fails if the reach is not applied.
    let edit = |t: String| {
        let box_at = t.find("[[obstacle]]\nname = \"box\"").unwrap();
        let plan_at = t.find("[plan]").unwrap();
        let mut t = format!("{}{}", &t[..box_at], &t[plan_at..]);
        t.push_str(
            "\n[safety]\nv_max = 1.6\nlatency = 0.03\n\n[limits]\n\
             velocity = [1.5, 1.5, 1.5, 2.0, 2.0, 2.0]\n\
             acceleration = [15.0, 15.0, 15.0, 20.0, 20.0, 20.0]\n\n[run]\nduration = 4.0\n",
        );
        t
    };
    let log = run_edited("default_cell", edit, &RunOptions::default());
    let b = log.baseline.as_ref().unwrap();
    assert!(b.arrived_at.is_some(), "{:?}", b.actions);
    let d = b.truth_min_distance.unwrap();
    assert!((b.reach_m - 0.2613).abs() < 1e-3, "{}", b.reach_m);
    assert!(d >= b.reach_m - 1e-6, "closest {d} < reach {}", b.reach_m);
    assert!(b.truth_collision_at.is_none());
}

#[test]
fn argus_run_reports_the_baseline_unless_told_not_to() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = library("person_walks_in");
    let s = scenario.to_str().unwrap();
    let o = common::argus(&["run", s, "--quiet", "--duration", "2"], tmp.path());
    let text = common::stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{text}{}", common::stderr(&o));
    let line = text
        .lines()
        .find(|l| l.starts_with("baseline knowing the obstacles"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(
        line.contains("0.261 m reach") && line.contains("x the baseline's"),
        "{line}"
    );
    assert!(text.contains("at rest (stopped or waiting)"), "{text}");
    let o = common::argus(&["run", s, "--json", "--duration", "2"], tmp.path());
    let v: serde_json::Value = serde_json::from_str(&common::stdout(&o)).unwrap();
    let b = &v["baseline"];
    for key in [
        "arrived_at_s",
        "rest_s",
        "truth_min_distance_m",
        "reach_m",
        "actions",
    ] {
        assert!(b.get(key).is_some(), "{key}: {b}");
    }
    assert_eq!(b["actions"][0]["action"], "resumed");
    let ratio = v["price_of_seeing"].as_f64().unwrap();
    let expect = v["arrived_at_s"].as_f64().unwrap() / b["arrived_at_s"].as_f64().unwrap();
    assert!((ratio - expect).abs() < 1e-12);
    let o = common::argus(
        &["run", s, "--json", "--duration", "2", "--no-baseline"],
        tmp.path(),
    );
    let v: serde_json::Value = serde_json::from_str(&common::stdout(&o)).unwrap();
    assert!(
        v["baseline"].is_null() && v["price_of_seeing"].is_null(),
        "{}",
        v["baseline"]
    );
    let o = common::argus(
        &["run", s, "--quiet", "--duration", "2", "--no-baseline"],
        tmp.path(),
    );
    assert!(!common::stdout(&o).contains("baseline"));
}
