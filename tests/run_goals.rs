//! Goal schedules of runs (`[[goal]]`): the replanner takes a new goal at a frame set, both
//! the image loop and the truth-knowing baseline end at the last goal, and schedules that make
//! no sense are refused naming the field.

mod common;

use argus_planner::replan::Action;
use argus_scenarios::run::RunOptions;

/// Where the default cell's sweep turns back to: over the table, beside its start.
const BACK: &str = "[-0.4, -1.3, 1.4, -1.8, -1.5708, 0.0]";

#[test]
fn a_goal_given_mid_run_is_reached_by_both_loops() {
    let tmp = tempfile::tempdir().unwrap();
    let path = common::library_edited("person_walks_in", tmp.path(), |mut t| {
        t.push_str(&format!("\n[[goal]]\nt = 0.8\nq = {BACK}\n"));
        t
    });
    let loaded = argus_scenarios::load(&path).unwrap();
    let log = argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap();
    let back: Vec<f64> = loaded.scenario.goal[0].q.to_vec();
    let arrived = log.arrived_at.expect("reaches the last goal");
    assert!(arrived > 0.8, "{arrived}");
    let last = log.executed.q.last().unwrap();
    assert!(
        last.iter().zip(&back).all(|(a, b)| (a - b).abs() < 1e-6),
        "{last:?}"
    );
    // The first goal was being approached when the new one came: a decision at 0.8 s planned
    // anew (the robot does not finish the old sweep first).
    let at = log
        .events
        .iter()
        .find(|e| (e.report.decision.t - 0.8).abs() < 0.02)
        .unwrap();
    assert!(
        matches!(
            at.report.decision.action,
            Action::Replanned | Action::Resumed
        ),
        "{:?}",
        at.report.decision
    );
    assert!(log.truth_collision_at.is_none());
    let b = log.baseline.as_ref().unwrap();
    assert!(b.arrived_at.is_some_and(|t| t > 0.8), "{:?}", b.arrived_at);
    assert!(b.truth_collision_at.is_none());
}

#[test]
fn goal_schedules_that_make_no_sense_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            format!("[[goal]]\nt = 2.0\nq = {BACK}\n[[goal]]\nt = 1.0\nq = {BACK}\n"),
            "goal[1].t",
        ),
        (
            "[[goal]]\nt = -1.0\nq = [0.0, 0.0]\n".to_string(),
            "goal[0].t",
        ),
        (
            "[[goal]]\nt = 1.0\nq = [0.0, 0.0]\n".to_string(),
            "goal[0].q",
        ),
        (
            "[[goal]]\nt = 1.0\nq = [0.0, 0.0, 0.0, 0.0, 0.0, 9.0]\n".to_string(),
            "goal",
        ),
    ];
    for (extra, field) in cases {
        let path = common::library_edited("person_walks_in", tmp.path(), |mut t| {
            t.push('\n');
            t.push_str(&extra);
            t
        });
        let e = match argus_scenarios::load(&path) {
            Err(e) => e.to_string(),
            Ok(loaded) => {
                match argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}) {
                    Err(e) => e.to_string(),
                    Ok(_) => panic!("{extra} was accepted"),
                }
            }
        };
        assert!(e.contains(field), "{extra}: {e}");
    }
    // A schedule needs [plan].
    let path = common::library_edited("figure3", tmp.path(), |mut t| {
        t.push_str("\n[[goal]]\nt = 1.0\nq = [0.0, 0.0, 0.0]\n");
        t
    });
    let e = argus_scenarios::load(&path).unwrap_err().to_string();
    assert!(e.contains("goal") && e.contains("[plan]"), "{e}");
}
