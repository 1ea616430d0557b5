//! Re-planning speed on the default cell (UR5, 4 × 640×480 cameras): re-validating the rest of
//! the trajectory after a new frame set, a whole frame set whose trajectory stays valid (scene
//! update + re-validation), and a frame set that needs a re-plan (scene update, validation,
//! planning, shortcutting, timing) — a box appears on the planned path.
//!
//! The cell is a fast one: 60 Hz frames, 20 ms reaction latency, joints at 1.5 rad/s and
//! 30 rad/s² (a 50 ms stop), people at 1.6 m/s, so obstacles grow by the 14 cm a person covers
//! until the robot is at rest. With the slower defaults (30 Hz, 0.5 s stops) every obstacle near
//! the sweep also blocks its start or goal in this 2 m cell, and the frame ends in a stop, not
//! a re-plan.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use argus_cell::{ImageReplanner, ReplanTask, SafetyConfig};
use argus_checker::{HealthConfig, LiveFrame};
use argus_planner::replan::{Action, ReplanConfig};
use argus_planner::{PlannerKind, TimingLimits};
use argus_scenarios::LoadedScenario;
use argus_scenarios::load::{BACKGROUND, obstacle_objects, robot_object, static_objects};
use argus_scenarios::render::{add_noise, render_view};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use image::RgbImage;

/// Frames of the cell with the robot at `q` and, when `person` is given, one of the scenario's
/// obstacles there (the others left out), with sensor noise.
fn frames(l: &LoadedScenario, q: &[f64], person: Option<[f64; 3]>) -> Vec<RgbImage> {
    let mut objects = static_objects(&l.scenario);
    objects.push(robot_object(&l.world, q));
    let obstacles: Vec<_> = l
        .scenario
        .obstacle
        .iter()
        .filter(|o| o.name.as_deref() == Some(obstacle_name().as_str()))
        .filter_map(|o| {
            let mut o = o.clone();
            o.position = person?;
            Some(o)
        })
        .collect();
    objects.extend(obstacle_objects(&obstacles));
    l.checker
        .cameras()
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let mut img = render_view(c, &objects, BACKGROUND);
            add_noise(&mut img, 1.5, 11 + k as u64);
            img
        })
        .collect()
}

/// Which obstacle appears: `ARGUS_BENCH_OBSTACLE` or the box.
fn obstacle_name() -> String {
    std::env::var("ARGUS_BENCH_OBSTACLE").unwrap_or_else(|_| "box".into())
}

/// Where the obstacle appears: `ARGUS_BENCH_AT=x,y` (at z 0.9) or over the table's far corner.
fn spot() -> [f64; 3] {
    std::env::var("ARGUS_BENCH_AT")
        .ok()
        .and_then(|v| {
            let xy: Vec<f64> = v.split(',').filter_map(|s| s.parse().ok()).collect();
            (xy.len() == 2).then(|| [xy[0], xy[1], 0.9])
        })
        .unwrap_or([0.6, 0.3, 0.9])
}

/// Frame period of the fast cell.
const PERIOD: f64 = 1.0 / 60.0;

fn live(images: &[RgbImage], t: f64) -> Vec<LiveFrame<'_>> {
    images
        .iter()
        .map(|i| LiveFrame {
            image: Some(i),
            stamp: t,
            joints: None,
        })
        .collect()
}

fn replanner(l: &LoadedScenario, known: &Arc<argus_cell::KnownGeometry>) -> ImageReplanner {
    let plan = l.scenario.plan.clone().unwrap();
    let dof = plan.start.len();
    let limits = TimingLimits::new(vec![1.5; dof], vec![30.0; dof]).unwrap();
    ImageReplanner::new(
        Arc::new(l.checker.clone()),
        known.clone(),
        ReplanTask {
            limits,
            start: plan.start.to_vec(),
            goal: plan.goal.to_vec(),
            t0: 0.0,
        },
        ReplanConfig {
            planner: PlannerKind::LazyPrm,
            latency: 0.02,
            iterations: 1500,
            ..ReplanConfig::default()
        },
        SafetyConfig {
            v_max: 1.6,
            frame_period: PERIOD,
            health: HealthConfig {
                // The benchmark re-sends the same frames.
                frozen_tolerance: None,
                ..HealthConfig::default()
            },
            ..SafetyConfig::default()
        },
    )
    .unwrap()
}

fn replanning(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/library/default_cell/scenario.toml");
    let l = argus_scenarios::load(&path).expect("default cell loads");
    let known = Arc::new(l.known_geometry().unwrap());
    let start = l.scenario.plan.clone().unwrap().start;
    let clear = frames(&l, &start, None);
    let person = frames(&l, &start, Some(spot()));

    let mut rp = replanner(&l, &known);
    let first = rp.on_frames(0.0, &live(&clear, 0.0), None).unwrap();
    assert_eq!(first.decision.action, Action::Resumed, "{first:?}");
    let motion = rp.replanner().motion().clone();
    let validity = rp.last_validity().unwrap().clone();
    // A different instant of the motion per iteration: its first segment, from where the robot
    // is then, is a new query each time (as on every new frame set).
    let mut instant = 0u64;

    let mut g = c.benchmark_group("replan");
    g.sample_size(20).measurement_time(Duration::from_secs(10));
    g.bench_function("re-validate the remaining trajectory", |b| {
        b.iter(|| {
            instant += 1;
            let t = (instant as f64 * 0.001_37) % motion.t_end().max(1e-3);
            let ahead = motion.ahead(t);
            black_box(ahead.iter().all(|a| a.stretch.is_valid(&validity)))
        })
    });
    g.bench_function(
        "frame set, trajectory kept (scene update + re-validation)",
        |b| {
            b.iter(|| {
                let r = rp.on_frames(0.0, &live(&clear, 0.0), None).unwrap();
                assert_eq!(r.decision.action, Action::Kept);
                black_box(r)
            })
        },
    );
    // How often the person forces a re-plan that succeeds (printed once).
    let mut probe = replanner(&l, &known);
    probe.on_frames(0.0, &live(&clear, 0.0), None).unwrap();
    let r = probe
        .on_frames(PERIOD, &live(&person, PERIOD), None)
        .unwrap();
    eprintln!(
        "obstacle frame: {} (plan {:?}), latency {:.1} ms",
        r.decision.action.as_str(),
        r.decision.plan_status,
        r.latency_s() * 1e3
    );
    g.sample_size(10);
    g.bench_function(
        "frame set, re-planned (scene, validation, planning, timing)",
        |b| {
            b.iter_batched(
                || {
                    // A fresh known-geometry memo per iteration: only this run's first frame warms
                    // it, as in a real run (not the previous iterations' identical queries).
                    let mut rp = replanner(&l, &Arc::new((*known).clone()));
                    rp.on_frames(0.0, &live(&clear, 0.0), None).unwrap();
                    rp
                },
                |mut rp| {
                    let r = rp.on_frames(PERIOD, &live(&person, PERIOD), None).unwrap();
                    black_box(r)
                },
                BatchSize::PerIteration,
            )
        },
    );
    g.finish();
}

criterion_group!(benches, replanning);
criterion_main!(benches);
