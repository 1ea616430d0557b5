//! Every dynamic scenario of the library (keyframes or camera faults) run with its
//! truth-knowing baseline: neither loop ever touches an obstacle, and the price of seeing is
//! printed (`cargo test --release --test run_dynamic_library -- --nocapture`; seeds 1–5 with
//! medians: `-- --ignored --nocapture`).

mod common;

use argus_scenarios::run::RunOptions;

/// The library's dynamic scenarios: a synthetic `[run]` with obstacles that move or cameras
/// that fail.
fn dynamic_scenarios() -> Vec<String> {
    let dir = common::library("robots")
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .to_path_buf();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            let file = dir.join(&name).join("scenario.toml");
            let (s, _) = argus_scenarios::schema::load_scenario_file(&file).ok()?;
            let synthetic = s.run.as_ref().is_some_and(|r| r.recording.is_none());
            (synthetic && (!s.keyframe.is_empty() || !s.fault.is_empty())).then_some(name)
        })
        .collect();
    names.sort();
    names
}

#[test]
fn no_dynamic_scenario_touches_an_obstacle_with_or_without_seeing() {
    let names = dynamic_scenarios();
    for required in [
        "person_walks_in",
        "two_people_crossing",
        "arm_reaches_in",
        "walker_at_v_max",
        "box_put_down",
        "camera_blinded",
        "camera_fails",
        "hidden_walker",
    ] {
        assert!(
            names.iter().any(|n| n == required),
            "{required} in {names:?}"
        );
    }
    for name in &names {
        let loaded = argus_scenarios::load(&common::library(name)).unwrap();
        let log =
            argus_scenarios::run::run(&loaded, &RunOptions::default(), &mut |_, _| {}).unwrap();
        let b = log
            .baseline
            .as_ref()
            .expect("a synthetic run has a baseline");
        println!(
            "{name}: seeing {:?} s, knowing {:?} s, ratio {:?}, at rest {:.3} / {:.3} s, closest {:?} / {:?} m",
            log.arrived_at,
            b.arrived_at,
            log.price_of_seeing(),
            log.rest_s.unwrap_or(f64::NAN),
            b.rest_s,
            log.truth_min_distance,
            b.truth_min_distance
        );
        assert!(
            log.truth_collision_at.is_none(),
            "{name}: {:?}",
            log.truth_collision_at
        );
        assert!(
            b.truth_collision_at.is_none(),
            "{name} baseline: {:?}",
            b.truth_collision_at
        );
        assert!(log.truth_min_distance.is_some_and(|d| d > 0.0), "{name}");
        assert!(
            b.arrived_at.is_none() || log.arrived_at.is_some(),
            "{name}: the baseline arrives, so must the image loop"
        );
    }
}

/// The median of `v` (the mean of the middle two for an even count); `None` when empty.
fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

#[test]
#[ignore = "seeds 1-5 of every dynamic scenario (minutes): cargo test --release --test run_dynamic_library -- --ignored --nocapture"]
fn seeds_one_to_five_touch_nothing_and_price_seeing() {
    for name in dynamic_scenarios() {
        let loaded = argus_scenarios::load(&common::library(&name)).unwrap();
        for blend in [None, Some(0.1)] {
            let (mut seeing, mut knowing) = (Vec::new(), Vec::new());
            for seed in 1..=5 {
                let opts = RunOptions {
                    seed: Some(seed),
                    blend_tolerance: blend,
                    ..RunOptions::default()
                };
                let log = argus_scenarios::run::run(&loaded, &opts, &mut |_, _| {}).unwrap();
                let b = log.baseline.as_ref().unwrap();
                assert!(
                    log.truth_collision_at.is_none(),
                    "{name} seed {seed} {blend:?}"
                );
                assert!(
                    b.truth_collision_at.is_none(),
                    "{name} seed {seed} {blend:?} baseline"
                );
                seeing.extend(log.arrived_at);
                knowing.extend(b.arrived_at);
            }
            let (s, k) = (median(seeing.clone()), median(knowing.clone()));
            println!(
                "{name} (blend {blend:?}): seeing arrived {}/5 (median {s:?} s), knowing {}/5 (median {k:?} s), ratio {:?}",
                seeing.len(),
                knowing.len(),
                s.zip(k).map(|(s, k)| s / k)
            );
        }
    }
}

/// The way past `box_put_down`'s box is wide enough for the image loop: with the box on the
/// table from the start (no keyframes), it arrives in seeds 1–5 without creeping, so what
/// held it before creeping was its own rest within the growth of the box, not the corridor
/// (docs/replanning.md, "Creeping out of the growth").
#[test]
#[ignore = "five runs of box_put_down (a minute): cargo test --release --test run_dynamic_library -- --ignored --nocapture"]
fn box_put_down_has_a_way_past_the_box_wider_than_the_reach_plus_the_tolerance_shell() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::library_edited("box_put_down", dir.path(), |t| {
        let still = t.split("[[keyframe]]").next().unwrap_or(&t);
        still.replace("position = [0.6, 1.1, 1.0]", "position = [0.6, 0.3, 0.776]")
    });
    let loaded = argus_scenarios::load(&path).unwrap();
    assert!(loaded.scenario.keyframe.is_empty());
    for seed in 1..=5 {
        let opts = RunOptions {
            seed: Some(seed),
            ..RunOptions::default()
        };
        let log = argus_scenarios::run::run(&loaded, &opts, &mut |_, _| {}).unwrap();
        let crept = log
            .events
            .iter()
            .any(|e| e.report.decision.action == argus_planner::replan::Action::Creeping);
        println!(
            "seed {seed}: arrived {:?}, closest {:?}",
            log.arrived_at, log.truth_min_distance
        );
        assert!(log.arrived_at.is_some() && !crept, "seed {seed}");
        assert!(
            log.truth_min_distance.is_some_and(|d| d > 0.291),
            "seed {seed}"
        );
        assert!(log.truth_collision_at.is_none());
    }
}
