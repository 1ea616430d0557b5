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

/// The window of a frame set: until the robot can have reacted to the next one and stopped.
fn window() -> f64 {
    PERIOD + LATENCY + limits().stopping_time()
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
    /// The longest age asked for, as f64 bits.
    oldest: AtomicU64,
}

impl Still {
    fn new(by_age: bool) -> Self {
        Still {
            by_age,
            oldest: AtomicU64::new(0f64.to_bits()),
        }
    }
}

impl StateValidity for Still {
    fn is_valid(&self, q: &[f64]) -> bool {
        (q[0] - CENTRE[0]).hypot(q[1] - CENTRE[1]) > RADIUS + SPEED * window()
    }
}

impl MotionValidity for Still {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        segment_distance(a, b, CENTRE) > RADIUS + SPEED * window()
    }

    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        if !self.by_age {
            return self.is_motion_valid(a, b);
        }
        let old = f64::from_bits(self.oldest.load(Ordering::Relaxed));
        self.oldest.store(old.max(age).to_bits(), Ordering::Relaxed);
        age >= 0.0 && age <= window() && segment_distance(a, b, CENTRE) > RADIUS + SPEED * age
    }
}

/// 0.14 from the disc's centre: within the window's growth (0.05 + 0.183), just outside the
/// growth until the next decision acts (0.05 + 0.083).
const START: [f64; 2] = [0.36, 0.5];
/// Beyond the disc: the straight way runs through it.
const GOAL: [f64; 2] = [0.9, 0.56];

fn replanner<V: Validity + Sync>(creep: Option<f64>) -> Replanner<V> {
    let config = ReplanConfig {
        latency: LATENCY,
        planner: PlannerKind::RrtConnect,
        iterations: 2_000,
        creep,
        ..ReplanConfig::default()
    };
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    Replanner::new(space, limits(), &START, &GOAL, 0.0, config).unwrap()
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

#[test]
fn creeps_are_over_before_the_next_decision_keep_their_clearance_and_arrive() {
    let mut rp = replanner::<Still>(Some(PERIOD));
    let (mut creeps, mut arrived) = (0, None);
    for k in 0..600 {
        let t = k as f64 * PERIOD;
        let world = Still::new(true);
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
        let end = t + LATENCY + PERIOD;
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
            let tau = t + LATENCY + PERIOD * f64::from(i) / 400.0;
            let (q, v) = m.state(tau);
            if v.iter().any(|x| *x != 0.0) {
                let clear = (q[0] - CENTRE[0]).hypot(q[1] - CENTRE[1]);
                let needed = RADIUS + SPEED * (LATENCY + PERIOD);
                assert!(clear > needed, "frame {k} at {tau}: {clear} <= {needed}");
            }
        }
    }
    println!("{creeps} creeps, arrived at {arrived:?}");
    assert!(creeps >= 3, "{creeps}");
    assert!(arrived.is_some_and(|t| t < 15.0), "{arrived:?}");
    let (q, v) = rp.motion().state(1e3);
    assert!(q == GOAL.to_vec() && v.iter().all(|x| *x == 0.0));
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
