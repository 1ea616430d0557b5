//! `argus plan` end to end on the default cell: the path is free against the exact 3-D truth
//! (obstacles and static objects), the trajectory keeps the limits, and bad input is refused.

mod common;

use argus_scenarios::truth;
use common::*;

fn default_cell() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library");
    std::fs::create_dir_all(dir.path().join("default_cell")).unwrap();
    std::fs::create_dir_all(dir.path().join("robots")).unwrap();
    std::fs::copy(
        root.join("default_cell/scenario.toml"),
        dir.path().join("default_cell/scenario.toml"),
    )
    .unwrap();
    std::fs::copy(
        root.join("robots/ur5.urdf"),
        dir.path().join("robots/ur5.urdf"),
    )
    .unwrap();
    let p = dir.path().join("default_cell/scenario.toml");
    (dir, p)
}

/// The scenario's obstacles as exact solids.
fn obstacle_solids(loaded: &argus_scenarios::LoadedScenario) -> Vec<truth::Solid> {
    loaded
        .scenario
        .obstacle
        .iter()
        .map(|o| {
            let p = argus_scenarios::load::placed(o);
            truth::solid(&p.shape, &p.origin).unwrap()
        })
        .collect()
}

#[test]
fn the_default_cell_plan_is_free_against_the_truth_and_keeps_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("traj.csv");
    // No scenario argument: the embedded default cell.
    let out = plan_seed3(dir.path(), &["--out", csv.to_str().unwrap()]);
    assert_eq!(out["status"], "found");
    let path: Vec<Vec<f64>> = serde_json::from_value(out["path"].clone()).unwrap();
    let (_d, scenario) = default_cell();
    let loaded = argus_scenarios::load(&scenario).unwrap();
    let plan = loaded.scenario.plan.clone().unwrap();
    assert_eq!(path.first().unwrap(), &plan.start);
    assert_eq!(path.last().unwrap(), &plan.goal);
    // Dense re-validation against the exact geometry: obstacles and static objects (the base
    // stands on its pedestal, which is the one contact allowed).
    let robot = loaded.checker.robot();
    let obstacles = obstacle_solids(&loaded);
    let table = {
        let t = loaded
            .scenario
            .static_objects
            .iter()
            .find(|s| s.name.as_deref() == Some("table"))
            .unwrap();
        let p = argus_scenarios::load::placed(t);
        truth::solid(&p.shape, &p.origin).unwrap()
    };
    let mut samples = 0;
    for w in path.windows(2) {
        for k in 0..=400 {
            let t = k as f64 / 400.0;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + t * (b - a))
                .collect();
            let solids = truth::robot_solids(robot, argus_checker::GeometrySource::Visual, &q);
            assert!(
                !truth::intersects(&solids, &obstacles),
                "path hits an obstacle at {q:?}"
            );
            assert!(
                !truth::intersects(&solids, std::slice::from_ref(&table)),
                "path hits the table at {q:?}"
            );
            samples += 1;
        }
    }
    assert!(samples > 400);
    // The trajectory: limits at every sample, starts and ends at rest on the path's ends.
    let traj = &out["trajectory"];
    assert_eq!(traj["rate_hz"], 125.0);
    let qd: Vec<Vec<f64>> = serde_json::from_value(traj["qd"].clone()).unwrap();
    let q: Vec<Vec<f64>> = serde_json::from_value(traj["q"].clone()).unwrap();
    for v in &qd {
        for (k, x) in v.iter().enumerate() {
            assert!(
                x.abs() <= robot.active_joint(k).limits.velocity * (1.0 + 1e-9),
                "joint {k} speed {x}"
            );
        }
    }
    for (a, b) in q.first().unwrap().iter().zip(&plan.start) {
        assert!((a - b).abs() < 1e-9);
    }
    for (a, b) in q.last().unwrap().iter().zip(&plan.goal) {
        assert!((a - b).abs() < 1e-9);
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().count(),
        q.len() + 1,
        "CSV: header and one line per sample"
    );
    // Outputs name the configuration's joints: a `joints` array, `q_<name>` CSV columns.
    let names = robot.joint_names();
    assert_eq!(out["joints"], serde_json::json!(names));
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("t,q_shoulder_pan_joint,") && header.ends_with(",qd_wrist_3_joint"),
        "{header}"
    );
}

#[test]
fn bad_start_and_goal_are_refused() {
    let (dir, p) = default_cell();
    let p = p.to_str().unwrap();
    let cases: [(&[&str], &[&str]); 4] = [
        (&["--start", "0,0,0"], &["3 values", "6 joints"]),
        (
            &["--goal", "0,NaN,0,0,0,0"],
            &["not finite", "shoulder_lift_joint"],
        ),
        (&["--start", "0,0,9,0,0,0"], &["elbow_joint", "limits"]),
        (&["--planner", "astar"], &["astar"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["plan", p];
        args.extend_from_slice(extra);
        let o = argus(&args, dir.path());
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert_eq!(e.lines().count(), 1, "one line: {e}");
        for n in needles {
            assert!(e.contains(n), "{extra:?}: '{n}' not in: {e}");
        }
    }
}

#[test]
fn a_start_in_collision_names_camera_and_link() {
    let (dir, p) = default_cell();
    // The arm stretched into the person standing at the table.
    let o = argus(
        &[
            "plan",
            p.to_str().unwrap(),
            "--start",
            "0.8,-1.0,1.4,-1.8,-1.5708,0",
            "--json",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let out: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(out["status"], "start_in_collision");
    assert!(
        out["camera"].is_string() && out["link"].is_string(),
        "{out}"
    );
}

#[test]
fn a_scenario_without_a_plan_section_says_what_to_add() {
    let (dir, path) = write_scenario(FIGURE5);
    let o = argus(&["plan", path.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("[plan]") && e.contains("--start"), "{e}");
}

#[test]
fn disabled_collision_pairs_are_read_and_checked() {
    let (dir, p) = default_cell();
    let text = std::fs::read_to_string(&p).unwrap();
    let bad = text.replacen(
        "[robot]\n",
        "[robot]\ndisabled_collisions = [[\"base_link\", \"no_such_link\"]]\n",
        1,
    );
    std::fs::write(&p, bad).unwrap();
    let o = argus(&["plan", p.to_str().unwrap()], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no_such_link"), "{}", stderr(&o));
    let good = text.replacen(
        "[robot]\n",
        "[robot]\ndisabled_collisions = [[\"upper_arm_link\", \"wrist_3_link\"]]\n",
        1,
    );
    std::fs::write(&p, good).unwrap();
    let loaded = argus_scenarios::load(&p).unwrap();
    let known = loaded.known_geometry().unwrap();
    let pairs = known.self_collision().unwrap().disabled_pairs();
    assert!(
        pairs
            .iter()
            .any(|d| d.a_name == "upper_arm_link" && d.b_name == "wrist_3_link"),
        "{pairs:?}"
    );
}

/// `--blend`: the default cell's corner is passed without stopping, the trajectory is
/// sooner, free against the exact geometry at every sample, and within the velocity and
/// acceleration limits (finite differences of the sampled velocities: no jump at the corner);
/// `--timing optimal` is no slower; a negative or non-finite tolerance, or an unknown timing,
/// is one line and exit 1.
#[test]
fn a_blended_plan_is_sooner_free_and_within_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let plan_timed =
        |blend: &str, timing: &str| plan_seed3(dir.path(), &["--blend", blend, "--timing", timing]);
    let plan = |blend: &str| plan_timed(blend, "closed-form");
    let (rest, blended) = (plan("0"), plan("0.05"));
    assert_eq!(rest["corners_blended"], 0);
    assert!(
        blended["corners_blended"].as_u64().unwrap() >= 1,
        "{}",
        blended["corners_blended"]
    );
    let duration = |v: &serde_json::Value| v["trajectory"]["duration_s"].as_f64().unwrap();
    assert!(
        duration(&blended) < 0.9 * duration(&rest),
        "{} vs {}",
        duration(&blended),
        duration(&rest)
    );
    let (_d, scenario) = default_cell();
    let loaded = argus_scenarios::load(&scenario).unwrap();
    let robot = loaded.checker.robot();
    let obstacles = obstacle_solids(&loaded);
    let traj = &blended["trajectory"];
    let q: Vec<Vec<f64>> = serde_json::from_value(traj["q"].clone()).unwrap();
    let qd: Vec<Vec<f64>> = serde_json::from_value(traj["qd"].clone()).unwrap();
    let t: Vec<f64> = serde_json::from_value(traj["t"].clone()).unwrap();
    for q in &q {
        let solids = truth::robot_solids(robot, argus_checker::GeometrySource::Visual, q);
        assert!(
            !truth::intersects(&solids, &obstacles),
            "hits an obstacle at {q:?}"
        );
    }
    for k in 1..qd.len() {
        let dt = t[k] - t[k - 1];
        for (j, (v, v0)) in qd[k].iter().zip(&qd[k - 1]).enumerate() {
            let l = robot.active_joint(j).limits.velocity;
            assert!(v.abs() <= l * (1.0 + 1e-9), "joint {j} speed {v}");
            // `[limits]` absent: accelerations twice the velocity limit per second.
            let a = (v - v0).abs() / dt;
            assert!(
                a <= 2.0 * l * (1.0 + 1e-6),
                "joint {j} acceleration {a} at {}",
                t[k]
            );
        }
    }
    // The cone program along the same blended path: no slower than the closed form (up to its
    // grid), the same corner rounded, within the velocity limits.
    let optimal = plan_timed("0.05", "optimal");
    assert_eq!(optimal["timing"], "optimal");
    assert_eq!(optimal["corners_blended"], blended["corners_blended"]);
    assert!(
        duration(&optimal) <= 1.02 * duration(&blended),
        "{}",
        duration(&optimal)
    );
    let qd: Vec<Vec<f64>> = serde_json::from_value(optimal["trajectory"]["qd"].clone()).unwrap();
    for v in &qd {
        for (j, x) in v.iter().enumerate() {
            let l = robot.active_joint(j).limits.velocity;
            assert!(x.abs() <= l * (1.0 + 1e-9), "optimal: joint {j} speed {x}");
        }
    }
    let o = argus(&["plan", "--timing", "fast"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    for bad in ["-0.1", "nan", "inf"] {
        let o = argus(&["plan", "--blend", bad], dir.path());
        assert_eq!(o.status.code(), Some(1), "{bad}");
        assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
        let o = argus(&["run", "--blend", bad], dir.path());
        assert_eq!(o.status.code(), Some(1), "run {bad}");
    }
}
