//! The replanner in a 2-D world with a moving disc: kept, re-planned, stopped, resumed,
//! arrived; the executed motion never touches the disc; same seed, same decisions.

use argus_planner::replan::{Action, ReplanConfig, Replanner, Stretch, TimedMotion};
use argus_planner::{
    DiscreteMotion, FnValidity, JointSpace, MotionValidity, PlannerKind, StateValidity,
    TimingLimits,
};

const PERIOD: f64 = 1.0 / 30.0;
const LATENCY: f64 = 0.05;
const BODY: f64 = 0.05;

/// A disc obstacle moving along `track` (time → centre), radius `r`.
#[derive(Clone)]
struct Disc {
    r: f64,
    track: fn(f64) -> [f64; 2],
}

/// The world seen at time `t`: the disc grown by the distance it can cover before the robot
/// can have reacted to the next frame and stopped.
fn world(
    disc: &Disc,
    t: f64,
    reach: f64,
) -> DiscreteMotion<FnValidity<impl Fn(&[f64]) -> bool + Sync + use<>>> {
    let c = (disc.track)(t);
    let r = disc.r + BODY + reach;
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    DiscreteMotion::new(
        space,
        FnValidity(move |q: &[f64]| (q[0] - c[0]).hypot(q[1] - c[1]) > r),
        0.002,
    )
    .unwrap()
}

fn limits() -> TimingLimits {
    TimingLimits::new(vec![0.5, 0.5], vec![2.0, 2.0]).unwrap()
}

/// Joint 1 faster for its acceleration (`vmax/amax` 0.25 s and 0.4 s): a stop along joint 0
/// leaves room within the stopping time for a corner's gentler braking. With equal ratios a
/// line's stop takes the whole stopping time, and blending never arrives sooner.
fn mixed_limits() -> TimingLimits {
    TimingLimits::new(vec![0.5, 0.8], vec![2.0, 2.0]).unwrap()
}

struct Run {
    decisions: Vec<Action>,
    motion: TimedMotion,
    min_clearance: f64,
    arrived_at: Option<f64>,
}

fn run(disc: &Disc, speed: f64, kind: PlannerKind, seed: u64, frames: usize) -> Run {
    run_blended(disc, speed, kind, seed, frames, 0.0)
}

fn run_blended(
    disc: &Disc,
    speed: f64,
    kind: PlannerKind,
    seed: u64,
    frames: usize,
    blend_tolerance: f64,
) -> Run {
    let limits = if blend_tolerance > 0.0 {
        mixed_limits()
    } else {
        limits()
    };
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let config = ReplanConfig {
        latency: LATENCY,
        planner: kind,
        seed,
        iterations: 3_000,
        blend_tolerance,
        ..ReplanConfig::default()
    };
    let (start, goal) = ([0.1, 0.5], [0.9, 0.5]);
    // Stops take at most the limits' stopping time (0.25 s, or 0.4 s with mixed limits).
    let stop = limits.stopping_time();
    let mut rp = Replanner::new(space, limits, &start, &goal, 0.0, config).unwrap();
    let reach = speed * (PERIOD + LATENCY + stop);
    let mut decisions = Vec::new();
    let mut min_clearance = f64::INFINITY;
    let mut arrived_at = None;
    for k in 0..frames {
        let t = k as f64 * PERIOD;
        let d = rp.step(t, world(disc, t, reach)).unwrap();
        decisions.push(d.action);
        // Execute until the next frame, checking against the true disc.
        for i in 0..=20 {
            let tau = t + PERIOD * i as f64 / 20.0;
            let (q, _) = rp.motion().state(tau);
            let c = (disc.track)(tau);
            min_clearance = min_clearance.min((q[0] - c[0]).hypot(q[1] - c[1]) - disc.r - BODY);
        }
        if d.action == Action::Arrived && arrived_at.is_none() {
            arrived_at = Some(t);
        }
    }
    Run {
        decisions,
        motion: rp.motion().clone(),
        min_clearance,
        arrived_at,
    }
}

fn count(r: &Run, a: Action) -> usize {
    r.decisions.iter().filter(|&&x| x == a).count()
}

#[test]
fn free_world_plans_once_keeps_and_arrives() {
    let away = Disc {
        r: 0.05,
        track: |_| [5.0, 5.0],
    };
    let r = run(&away, 0.0, PlannerKind::RrtConnect, 3, 150);
    assert_eq!(r.decisions[0], Action::Resumed);
    assert_eq!(count(&r, Action::Replanned) + count(&r, Action::Stopped), 0);
    assert!(r.arrived_at.is_some(), "{:?}", r.decisions);
    assert!(
        r.motion
            .end()
            .iter()
            .zip([0.9, 0.5])
            .all(|(a, b)| (a - b).abs() < 1e-9)
    );
}

/// A person-like disc walks across the straight line from start to goal and away again.
fn crossing() -> Disc {
    Disc {
        r: 0.08,
        track: |t| {
            // Enters at t = 0.3 from below, stands on the line 0.9–1.6 s, leaves upward.
            let y = if t < 0.9 {
                -0.4 + (t * 1.0)
            } else if t < 1.6 {
                0.5
            } else {
                0.5 + (t - 1.6) * 1.0
            };
            [0.5, y]
        },
    }
}

#[test]
fn a_disc_walking_into_the_path_is_avoided_and_the_goal_reached() {
    for (kind, blend) in [
        (PlannerKind::RrtConnect, 0.0),
        (PlannerKind::LazyPrm, 0.0),
        (PlannerKind::Prm, 0.0),
        (PlannerKind::RrtConnect, 0.05),
        (PlannerKind::LazyPrm, 0.05),
    ] {
        let r = run_blended(&crossing(), 1.0, kind, 11, 240, blend);
        assert!(
            r.min_clearance > 0.0,
            "{kind} blending {blend}: touched the disc ({})",
            r.min_clearance
        );
        assert!(
            count(&r, Action::Replanned) + count(&r, Action::Stopped) > 0,
            "{kind}: the disc must force a change: {:?}",
            r.decisions
        );
        assert!(
            r.arrived_at.is_some(),
            "{kind}: never arrived: {:?}",
            r.decisions
        );
    }
}

#[test]
fn a_blocked_goal_stops_the_robot_until_it_clears() {
    // The disc sits on the goal from 0.2 s to 2.0 s, then leaves.
    let on_goal = Disc {
        r: 0.08,
        track: |t| {
            if (0.2..2.0).contains(&t) {
                [0.9, 0.5]
            } else {
                [5.0, 5.0]
            }
        },
    };
    let r = run(&on_goal, 0.5, PlannerKind::LazyPrm, 5, 200);
    assert!(r.min_clearance > 0.0);
    let stopped = r.decisions.iter().position(|&a| a == Action::Stopped);
    let resumed = r.decisions.iter().rposition(|&a| a == Action::Resumed);
    assert!(stopped.is_some() && resumed > stopped, "{:?}", r.decisions);
    assert!(
        count(&r, Action::Waiting) > 10,
        "waits while the goal is blocked"
    );
    let arrived = r.arrived_at.expect("arrives after the goal clears");
    assert!(arrived > 2.0);
}

#[test]
fn the_same_seed_gives_the_same_run() {
    for kind in [PlannerKind::RrtConnect, PlannerKind::LazyPrm] {
        let a = run(&crossing(), 1.0, kind, 7, 120);
        let b = run(&crossing(), 1.0, kind, 7, 120);
        assert_eq!(a.decisions, b.decisions);
        assert_eq!(a.motion, b.motion);
    }
}

#[test]
fn lazy_prm_keeps_its_roadmap_across_frames() {
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let config = ReplanConfig {
        planner: PlannerKind::LazyPrm,
        ..ReplanConfig::default()
    };
    let mut rp = Replanner::new(space, limits(), &[0.1, 0.5], &[0.9, 0.5], 0.0, config).unwrap();
    let disc = crossing();
    rp.step(0.0, world(&disc, 0.0, 0.1)).unwrap();
    let (n0, _) = rp.roadmap_size().unwrap();
    assert!(n0 > 0);
    for k in 1..40 {
        let t = k as f64 * PERIOD;
        rp.step(t, world(&disc, t, 0.1)).unwrap();
        let (n, _) = rp.roadmap_size().unwrap();
        assert!(n >= n0, "roadmap shrank: {n} < {n0}");
    }
}

#[test]
fn every_kept_motion_is_valid_in_the_world_that_kept_it() {
    // Differential check of the decision rule: whenever a frame keeps the motion, the whole
    // remaining path passes the validity of that frame, stretch by stretch (curves as curves),
    // with corners rested at or blended, round a walking and a standing disc.
    let standing = Disc {
        r: 0.12,
        track: |_| [0.5, 0.5],
    };
    for blend_tolerance in [0.0, 0.1] {
        let mut curves = 0;
        for disc in [crossing(), standing.clone()] {
            let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
            let config = ReplanConfig {
                blend_tolerance,
                seed: 2,
                ..ReplanConfig::default()
            };
            let limits = if blend_tolerance > 0.0 {
                mixed_limits()
            } else {
                limits()
            };
            let mut rp =
                Replanner::new(space, limits, &[0.1, 0.5], &[0.9, 0.5], 0.0, config).unwrap();
            for k in 0..120 {
                let t = k as f64 * PERIOD;
                let d = rp.step(t, world(&disc, t, 0.2)).unwrap();
                let v = world(&disc, t, 0.2);
                if matches!(d.action, Action::Kept | Action::Replanned | Action::Resumed) {
                    let ahead = rp.motion().ahead(t + LATENCY);
                    for a in &ahead {
                        curves += usize::from(matches!(a.stretch, Stretch::Curve { .. }));
                        assert!(
                            a.stretch.is_valid(&v),
                            "frame {k}: {:?} kept invalid {:?}",
                            d.action,
                            a.stretch
                        );
                    }
                    assert!(v.is_valid(&rp.motion().state(t + LATENCY).0));
                }
            }
        }
        assert_eq!(
            curves > 0,
            blend_tolerance > 0.0,
            "{blend_tolerance}: {curves}"
        );
    }
}

/// Detours round a disc that stands still (seeds 1–6): with blends the robot never touches
/// the disc and never arrives later than resting at every corner, and sooner in most runs,
/// without resting on the way.
#[test]
fn blended_detours_round_their_corners_and_arrive_sooner() {
    let standing = Disc {
        r: 0.12,
        track: |_| [0.5, 0.5],
    };
    let mut sooner = 0;
    for seed in 1..=6 {
        let rest = run_blended(&standing, 0.0, PlannerKind::RrtConnect, seed, 150, 1e-300);
        let blended = run_blended(&standing, 0.0, PlannerKind::RrtConnect, seed, 150, 0.1);
        for r in [&rest, &blended] {
            assert!(r.min_clearance > 0.0, "seed {seed}: {}", r.min_clearance);
            assert!(r.arrived_at.is_some(), "seed {seed}: {:?}", r.decisions);
        }
        let (tr, tb) = (rest.motion.t_end(), blended.motion.t_end());
        assert!(
            tb <= tr + 1e-9,
            "seed {seed}: blended {tb} s, resting {tr} s"
        );
        if tb < tr - 0.05 {
            sooner += 1;
            let curve = blended
                .motion
                .ahead(0.0)
                .iter()
                .any(|a| matches!(a.stretch, Stretch::Curve { .. }));
            assert!(curve, "seed {seed}: sooner without a blend");
            let at_rest = blended.motion.time_at_rest(LATENCY, tb);
            assert!(at_rest < 1e-9, "seed {seed}: at rest for {at_rest} s");
        }
    }
    assert!(sooner >= 4, "blends arrived sooner in {sooner} of 6 runs");
}

/// A world that is free until `broken_from`, then every check fails with an error.
struct Breaking {
    broken: bool,
    error: argus_planner::ValidityError,
}

#[derive(Debug)]
struct CheckerGone;

impl std::fmt::Display for CheckerGone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the checker is gone")
    }
}

impl std::error::Error for CheckerGone {}

impl StateValidity for Breaking {
    fn is_valid(&self, _: &[f64]) -> bool {
        !self.broken
    }

    fn failure(&self) -> Option<argus_planner::ValidityError> {
        self.broken.then(|| self.error.clone())
    }
}

impl MotionValidity for Breaking {
    fn is_motion_valid(&self, _: &[f64], _: &[f64]) -> bool {
        !self.broken
    }
}

#[test]
fn a_validity_error_is_an_error_and_the_robot_stops() {
    for kind in [
        PlannerKind::RrtConnect,
        PlannerKind::LazyPrm,
        PlannerKind::Prm,
    ] {
        let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
        let config = ReplanConfig {
            latency: LATENCY,
            planner: kind,
            iterations: 3_000,
            ..ReplanConfig::default()
        };
        let (start, goal) = ([0.1, 0.5], [0.9, 0.5]);
        let mut rp = Replanner::new(space, limits(), &start, &goal, 0.0, config).unwrap();
        let error = argus_planner::ValidityError::new(CheckerGone);
        let world = |broken| Breaking {
            broken,
            error: error.clone(),
        };
        assert_eq!(rp.step(0.0, world(false)).unwrap().action, Action::Resumed);
        assert!(rp.heads_for_goal());
        let t = 0.3;
        match rp.step(t, world(true)) {
            Err(argus_planner::PlannerError::Validity(e)) => {
                assert_eq!(e, error, "{kind}");
                assert!(e.get().downcast_ref::<CheckerGone>().is_some());
            }
            other => panic!("{kind}: {other:?}"),
        }
        // The commanded motion is a stop from t + latency, no longer the way to the goal.
        let m = rp.motion();
        assert!(!rp.heads_for_goal(), "{kind}");
        let (q_react, _) = m.state(t + LATENCY);
        let (q_end, qd_end) = m.state(m.t_end());
        assert!(qd_end.iter().all(|v| *v == 0.0));
        let ahead = q_end[0] - q_react[0];
        assert!((0.0..0.2).contains(&ahead), "{kind}: braked over {ahead}");
        let stop = 0.5_f64.hypot(0.5) / 2.0;
        assert!(m.t_end() <= t + LATENCY + stop + 1e-9, "{kind}");
    }
}

#[test]
fn a_frame_time_that_is_not_finite_or_runs_back_is_an_error_and_the_robot_stops() {
    for bad in [f64::NAN, f64::INFINITY, 0.1] {
        let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
        let config = ReplanConfig {
            latency: LATENCY,
            planner: PlannerKind::RrtConnect,
            ..ReplanConfig::default()
        };
        let (start, goal) = ([0.1, 0.5], [0.9, 0.5]);
        let mut rp = Replanner::new(space, limits(), &start, &goal, 0.0, config).unwrap();
        let free = || FnValidity(|_: &[f64]| true);
        let world = || {
            DiscreteMotion::new(JointSpace::uniform(2, 0.0, 1.0).unwrap(), free(), 0.01).unwrap()
        };
        assert_eq!(rp.step(0.0, world()).unwrap().action, Action::Resumed);
        let t = 0.3;
        assert_eq!(rp.step(t, world()).unwrap().action, Action::Kept);
        let before = rp.motion().state(t + LATENCY).0;
        let err = rp.step(bad, world()).unwrap_err();
        assert!(err.to_string().contains("frame times"), "{bad}: {err}");
        // Stopped from the latest good frame time: where the robot is then, not back at the
        // start and not put off.
        let m = rp.motion();
        assert!(!rp.heads_for_goal(), "{bad}");
        assert_eq!(m.state(t + LATENCY).0, before, "{bad}");
        let stop = 0.5_f64.hypot(0.5) / 2.0;
        assert!(m.t_end() <= t + LATENCY + stop + 1e-9, "{bad}");
    }
}

/// The unit square, free, or with a wall across it (`walled`: start and goal are free, no path
/// joins them).
fn square(walled: bool) -> DiscreteMotion<FnValidity<impl Fn(&[f64]) -> bool + Sync + use<>>> {
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    DiscreteMotion::new(
        space,
        FnValidity(move |q: &[f64]| !walled || (q[0] - 0.5).abs() > 0.05),
        0.002,
    )
    .unwrap()
}

fn free_world() -> DiscreteMotion<FnValidity<impl Fn(&[f64]) -> bool + Sync + use<>>> {
    square(false)
}

#[test]
fn a_new_goal_is_taken_at_the_next_frame_set() {
    let config = ReplanConfig {
        planner: PlannerKind::RrtConnect,
        latency: LATENCY,
        ..ReplanConfig::default()
    };
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let mut rp = Replanner::new(space, limits(), &[0.1, 0.5], &[0.9, 0.5], 0.0, config).unwrap();
    assert_eq!(rp.step(0.0, free_world()).unwrap().action, Action::Resumed);
    let t_switch = 10.0 * PERIOD;
    assert_eq!(
        rp.step(t_switch, free_world()).unwrap().action,
        Action::Kept
    );
    let before = rp.motion().clone();
    // A goal outside the space is refused and the old one stays.
    assert!(rp.set_goal(&[1.5, 0.5]).is_err());
    assert_eq!(rp.goal(), &[0.9, 0.5]);
    rp.set_goal(&[0.5, 0.9]).unwrap();
    assert!(!rp.heads_for_goal());
    let t = t_switch + PERIOD;
    let d = rp.step(t, free_world()).unwrap();
    assert_eq!(d.action, Action::Replanned, "{d:?}");
    // The old motion is followed for the latency, then braked along: the new plan starts
    // where that stop ends, short of the old goal.
    let (t_start, q_start) = d.plan_start.clone().unwrap();
    let braked = before.brake_at(t + LATENCY);
    assert_eq!((t_start, q_start.clone()), (braked.t_end(), braked.end()));
    assert!(q_start[0] < 0.9 - 1e-3, "{q_start:?}");
    for i in 0..=50 {
        let tau = t + (t_start - t) * i as f64 / 50.0;
        assert_eq!(rp.motion().state(tau), braked.state(tau), "at {tau}");
    }
    let mut arrived = None;
    for k in 12..300 {
        let t = k as f64 * PERIOD;
        if rp.step(t, free_world()).unwrap().action == Action::Arrived {
            arrived = Some(t);
            break;
        }
    }
    assert!(arrived.is_some());
    assert!(
        rp.motion()
            .end()
            .iter()
            .zip([0.5, 0.9])
            .all(|(a, b)| (a - b).abs() < 1e-9)
    );
}

#[test]
fn a_cancelled_attempt_stops_after_its_minimum_budget() {
    use std::time::{Duration, Instant};
    // RRT-Connect cannot tell "no path": with an endless budget only the flag stops it.
    let config = ReplanConfig {
        planner: PlannerKind::RrtConnect,
        iterations: u64::MAX,
        min_plan_budget: Duration::from_millis(150),
        ..ReplanConfig::default()
    };
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let mut rp = Replanner::new(space, limits(), &[0.1, 0.5], &[0.9, 0.5], 0.0, config).unwrap();
    let flag = rp.cancel_flag();
    let canceller = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(10));
        flag.cancel();
    });
    let started = Instant::now();
    let d = rp.step(0.0, square(true)).unwrap();
    let took = started.elapsed();
    canceller.join().unwrap();
    assert_eq!(d.plan_status, Some(argus_planner::PlannerStatus::Cancelled));
    assert_eq!(d.action, Action::Waiting);
    assert!(
        took >= Duration::from_millis(150),
        "{took:?}: the minimum budget was kept"
    );
    assert!(took < Duration::from_secs(20), "{took:?}");
    // The flag is cleared when the next step begins: a free world plans as usual.
    let d = rp.step(PERIOD, square(false)).unwrap();
    assert_eq!(
        (d.action, d.plan_status),
        (Action::Resumed, Some(argus_planner::PlannerStatus::Found))
    );
}

/// A disc on the straight line from start to goal until `t_gone`, then far away.
fn blocker_until(t_gone: f64) -> impl Fn(f64) -> [f64; 2] {
    move |t| if t < t_gone { [0.5, 0.5] } else { [5.0, 5.0] }
}

/// Arrival time and the decisions of a run past a 0.2 m blocker that leaves at 0.2 s, with or
/// without shortening kept motions; every motion checked against the world that decided it.
fn past_a_leaving_blocker(shorten: bool) -> (f64, Vec<Action>) {
    let track = blocker_until(0.2);
    let config = ReplanConfig {
        planner: PlannerKind::RrtConnect,
        latency: LATENCY,
        seed: 7,
        shorten_kept: shorten,
        ..ReplanConfig::default()
    };
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let mut rp = Replanner::new(space, limits(), &[0.1, 0.5], &[0.9, 0.5], 0.0, config).unwrap();
    let mut actions = Vec::new();
    for k in 0..400 {
        let t = k as f64 * PERIOD;
        let c = track(t);
        let r = if c[0] < 1.0 { 0.2 + BODY } else { BODY };
        let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
        let w = DiscreteMotion::new(
            space,
            FnValidity(move |q: &[f64]| (q[0] - c[0]).hypot(q[1] - c[1]) > r),
            0.002,
        )
        .unwrap();
        let d = rp.step(t, w).unwrap();
        actions.push(d.action);
        // What is commanded from t on is free in the world that decided it.
        let m = rp.motion();
        for i in 0..=2000 {
            let tau = t + (m.t_end() - t).max(0.0) * i as f64 / 2000.0;
            let q = m.state(tau).0;
            assert!(
                (q[0] - c[0]).hypot(q[1] - c[1]) > r - 1e-9,
                "at {tau}: {q:?}"
            );
        }
        if d.action == Action::Arrived {
            return (t, actions);
        }
    }
    panic!("never arrived: {actions:?}");
}

#[test]
fn a_detour_is_shortened_once_the_way_clears() {
    let (long, without) = past_a_leaving_blocker(false);
    let (short, with) = past_a_leaving_blocker(true);
    assert!(!without.contains(&Action::Replanned), "{without:?}");
    // Once the blocker has left, a kept motion is replaced by the straight way to the goal.
    assert!(with.contains(&Action::Replanned), "{with:?}");
    assert!(
        short + argus_planner::replan::SHORTEN_GAIN <= long,
        "{short} vs {long}"
    );
}
