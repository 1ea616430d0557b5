//! Creeping (`ReplanConfig::creep`) in a 2-D world with a disc that has come to rest within
//! the growth of a resting robot: without creeping the robot waits for ever; with it every
//! creep is over, at rest, before the next decision acts, keeps the clearance its shorter
//! window needs at every instant it moves, heads toward the goal, and the robot arrives.

use std::sync::atomic::{AtomicU64, Ordering};

use argus_planner::replan::{Action, ReplanConfig, Replanner};
use argus_planner::{
    JointSpace, MotionValidity, PlannerKind, StateValidity, TimingLimits, Validity,
};

const PERIOD: f64 = 1.0 / 30.0;
const LATENCY: f64 = 0.05;
/// How fast the disc may move, units per second.
const SPEED: f64 = 1.0;
const CENTRE: [f64; 2] = [0.5, 0.5];
const RADIUS: f64 = 0.05;

fn limits() -> TimingLimits {
    TimingLimits::new(vec![0.5, 0.5], vec![5.0, 5.0]).unwrap()
}

/// The window of a frame set whose next one comes within `period`: until the robot can have
/// reacted to it and stopped.
fn window(period: f64) -> f64 {
    period + LATENCY + limits().stopping_time()
}

/// Distance from `c` to the segment `a → b`.
fn segment_distance(a: &[f64], b: &[f64], c: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let s = if len2 > 0.0 {
        (((c[0] - a[0]) * d[0] + (c[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + s * d[0] - c[0]).hypot(a[1] + s * d[1] - c[1])
}

/// The disc, still, grown by what it can cover over the whole window; with `by_age`, motions
/// over by an earlier age are checked with the growth for that age (exactly).
struct Still {
    by_age: bool,
    /// The longest time to the next frame set the growth covers.
    period: f64,
    /// The longest age asked for, as f64 bits.
    oldest: AtomicU64,
}

impl Still {
    fn new(by_age: bool) -> Self {
        Self::for_period(by_age, PERIOD)
    }

    fn for_period(by_age: bool, period: f64) -> Self {
        Still {
            by_age,
            period,
            oldest: AtomicU64::new(0f64.to_bits()),
        }
    }
}

impl StateValidity for Still {
    fn is_valid(&self, q: &[f64]) -> bool {
        (q[0] - CENTRE[0]).hypot(q[1] - CENTRE[1]) > RADIUS + SPEED * window(self.period)
    }
}

impl MotionValidity for Still {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        segment_distance(a, b, CENTRE) > RADIUS + SPEED * window(self.period)
    }

    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        if !self.by_age {
            return self.is_motion_valid(a, b);
        }
        let old = f64::from_bits(self.oldest.load(Ordering::Relaxed));
        self.oldest.store(old.max(age).to_bits(), Ordering::Relaxed);
        age >= 0.0
            && age <= window(self.period)
            && segment_distance(a, b, CENTRE) > RADIUS + SPEED * age
    }
}

/// 0.14 from the disc's centre: within the window's growth (0.05 + 0.183), just outside the
/// growth until the next decision acts (0.05 + 0.083).
const START: [f64; 2] = [0.36, 0.5];
/// Beyond the disc: the straight way runs through it.
const GOAL: [f64; 2] = [0.9, 0.56];

fn replanner<V: Validity + Sync>(creep: Option<f64>) -> Replanner<V> {
    replanner_from(creep, &START)
}

fn replanner_from<V: Validity + Sync>(creep: Option<f64>, start: &[f64]) -> Replanner<V> {
    let config = ReplanConfig {
        latency: LATENCY,
        planner: PlannerKind::RrtConnect,
        iterations: 2_000,
        creep,
        ..ReplanConfig::default()
    };
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    Replanner::new(space, limits(), start, &GOAL, 0.0, config).unwrap()
}

#[test]
fn a_robot_at_rest_within_the_growth_waits_for_ever_without_creeping() {
    assert!(!Still::new(true).is_valid(&START));
    for (creep, by_age) in [(None, true), (Some(PERIOD), false)] {
        let mut rp = replanner::<Still>(creep);
        for k in 0..60 {
            let d = rp.step(k as f64 * PERIOD, Still::new(by_age)).unwrap();
            assert_eq!(d.action, Action::Waiting, "frame {k}, {creep:?}, {by_age}");
        }
        assert_eq!(rp.motion().end(), START.to_vec());
    }
}

/// Runs the replanner from `start` with creep window `window` on frame sets at `times` (the
/// world grown for that window), checking every creep; the creeps made and when the robot
/// arrived.
fn creeping_run(
    start: &[f64],
    window: f64,
    times: impl Iterator<Item = f64>,
) -> (usize, Option<f64>) {
    let mut rp = replanner_from::<Still>(Some(window), start);
    let (mut creeps, mut arrived) = (0, None);
    for (k, t) in times.enumerate() {
        let world = Still::for_period(true, window);
        let prev = rp.motion().clone();
        let before = prev.state(t + LATENCY).0;
        let d = rp.step(t, world).unwrap();
        if d.action == Action::Arrived {
            arrived = Some(t);
            break;
        }
        if d.action != Action::Creeping {
            continue;
        }
        creeps += 1;
        let m = rp.motion().clone();
        let end = t + LATENCY + window;
        assert!(
            m.t_end() <= end + 1e-9,
            "frame {k}: at rest by {end}, not {}",
            m.t_end()
        );
        let rest = m.end();
        let to_goal = |q: &[f64]| (q[0] - GOAL[0]).hypot(q[1] - GOAL[1]);
        assert!(
            to_goal(&rest) < to_goal(&before),
            "frame {k}: toward the goal"
        );
        // Until the reaction instant the robot does what it was doing; from then on, every
        // instant it moves it is farther from the disc than the disc can come by the time
        // the creep is over.
        for i in 0..=400 {
            let tau = t + LATENCY * f64::from(i) / 400.0;
            assert_eq!(m.state(tau), prev.state(tau), "frame {k} at {tau}");
        }
        for i in 0..=400 {
            let tau = t + LATENCY + window * f64::from(i) / 400.0;
            let (q, v) = m.state(tau);
            if v.iter().any(|x| *x != 0.0) {
                let clear = (q[0] - CENTRE[0]).hypot(q[1] - CENTRE[1]);
                let needed = RADIUS + SPEED * (LATENCY + window);
                assert!(clear > needed, "frame {k} at {tau}: {clear} <= {needed}");
            }
        }
    }
    if arrived.is_some() {
        let (q, v) = rp.motion().state(1e3);
        assert!(q == GOAL.to_vec() && v.iter().all(|x| *x == 0.0));
    }
    (creeps, arrived)
}

#[test]
fn creeps_are_over_before_the_next_decision_keep_their_clearance_and_arrive() {
    let (creeps, arrived) = creeping_run(&START, PERIOD, (0..600).map(|k| k as f64 * PERIOD));
    println!("{creeps} creeps, arrived at {arrived:?}");
    assert!(creeps >= 3, "{creeps}");
    assert!(arrived.is_some_and(|t| t < 15.0), "{arrived:?}");
}

#[test]
fn with_frame_sets_early_and_late_every_creep_still_keeps_its_window() {
    // As in the ROS 2 node: the window is the period plus the jitter, and frame sets come
    // anywhere from 0.85 to 1.15 periods apart.
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let gaps: Vec<f64> = (0..900)
        .map(|_| PERIOD * rng.random_range(0.85..1.15))
        .collect();
    let times = gaps.iter().scan(0.0, |t, g| {
        let now = *t;
        *t += g;
        Some(now)
    });
    // 0.15 from the disc's centre: within the window's growth, outside what a creep needs.
    let (creeps, arrived) = creeping_run(&[0.35, 0.5], 1.15 * PERIOD, times);
    println!("{creeps} creeps, arrived at {arrived:?}");
    assert!(creeps >= 3, "{creeps}");
    assert!(arrived.is_some(), "{arrived:?}");
}

#[test]
fn creeping_asks_for_the_growth_until_the_next_decision_acts_and_no_more() {
    let world = Still::new(true);
    let mut rp = replanner::<&Still>(Some(PERIOD));
    let d = rp.step(0.0, &world).unwrap();
    assert_eq!(d.action, Action::Creeping);
    let oldest = f64::from_bits(world.oldest.load(Ordering::Relaxed));
    assert!((oldest - (LATENCY + PERIOD)).abs() < 1e-12, "{oldest}");
}
