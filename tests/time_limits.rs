//! Time limits reach inside the work: a motion check still undecided at its deadline is "not
//! certified" (not free), shortcutting stops at the deadline with a valid path, and `argus
//! plan` under a limit answers `timeout` on time even when one motion check alone would take
//! seconds.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use argus_planner::Termination;
use argus_planner::simplify::simplify_until;
use common::*;

fn default_cell() -> argus_scenarios::LoadedScenario {
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    argus_scenarios::load(&lib.join("default_cell/scenario.toml")).unwrap()
}

#[test]
fn a_motion_check_past_its_deadline_is_not_certified() {
    let l = default_cell();
    let scene = l.scene().unwrap();
    let plan = l.scenario.plan.as_ref().unwrap();
    let a = plan.start.to_vec();
    let mut b = a.clone();
    b[0] += 0.05;
    let mut s = l.checker.scratch();
    let free = l.checker.check_motion(&scene, &a, &b, &mut s).unwrap();
    assert!(free.free && !s.cut_short(), "a short free motion");
    s.set_deadline(Some(Instant::now() - Duration::from_millis(1)));
    let late = l.checker.check_motion(&scene, &a, &b, &mut s).unwrap();
    assert!(
        !late.free && s.cut_short(),
        "past the deadline: not certified"
    );
    s.set_deadline(None);
    let again = l.checker.check_motion(&scene, &a, &b, &mut s).unwrap();
    assert!(again.free && !s.cut_short());
}

#[test]
fn shortcutting_stops_at_the_deadline_with_the_path_it_has() {
    let l = default_cell();
    let scene = l.scene().unwrap();
    let space = argus_cell::joint_space(l.checker.robot()).unwrap();
    let validity = argus_cell::ImageValidity::new(&l.checker, &scene);
    let plan = l.scenario.plan.as_ref().unwrap();
    // A detour through the current configuration: shortcutting would straighten it.
    let path = vec![
        plan.start.to_vec(),
        l.scenario.robot.current.to_vec(),
        plan.start.to_vec(),
    ];
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
    let expired = Termination::deadline(Instant::now() - Duration::from_millis(1));
    let same = simplify_until(&space, &validity, &path, 1000, 2, &mut rng, &expired);
    assert_eq!(same, path);
    let open = Termination::unbounded();
    let short = simplify_until(&space, &validity, &path, 1000, 2, &mut rng, &open);
    assert!(short.len() < path.len(), "{short:?}");
}

#[test]
fn argus_plan_times_out_on_time_inside_one_long_motion_check() {
    // The paper's predicate with a 1e-4 px motion step: one check alone takes seconds.
    let (dir, path) = {
        let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
        let text = std::fs::read_to_string(lib.join("default_cell/scenario.toml")).unwrap();
        let text = text[..text.find("[[check]]").unwrap()]
            .replace(
                "\"../robots/ur5.urdf\"",
                &format!("{:?}", lib.join("robots/ur5.urdf").display().to_string()),
            )
            .replace(
                "robot_margin_px = 2",
                "robot_margin_px = 2\nmethod = \"paper\"\nmotion_step_px = 1e-4",
            );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scenario.toml");
        std::fs::write(&path, text).unwrap();
        (dir, path)
    };
    let o = argus(
        &[
            "plan",
            path.to_str().unwrap(),
            "--time-limit",
            "0.3",
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["status"], "timeout", "{v}");
    let t = &v["timing_ms"];
    let after_scene = ["setup", "plan", "shortcut"]
        .iter()
        .map(|k| t[k].as_f64().unwrap())
        .sum::<f64>();
    assert!(after_scene < 300.0 + 700.0, "{t}");
}
