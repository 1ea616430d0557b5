//! Tests of [`TimedMotion`]: exact states, limits, safe stops, splicing.

use super::*;
use crate::timing::closed_form::closed_form_duration;

fn limits() -> TimingLimits {
    TimingLimits::new(vec![1.0, 2.0], vec![2.0, 3.0]).unwrap()
}

fn path() -> Vec<Vec<f64>> {
    vec![
        vec![0.0, 0.0],
        vec![1.0, 0.5],
        vec![1.2, -0.4],
        vec![1.2, -0.4],
        vec![-0.5, 0.0],
    ]
}

/// Largest |q̇_j| / vmax_j and |q̈_j| / amax_j over a fine sampling (finite differences for q̈).
pub(crate) fn usage(m: &TimedMotion, l: &TimingLimits, t0: f64, t1: f64) -> (f64, f64) {
    let dt = 1e-4;
    let (mut v, mut a) = (0.0_f64, 0.0_f64);
    let mut t = t0;
    let mut prev = m.state(t).1;
    while t < t1 {
        t += dt;
        let (_, qd) = m.state(t);
        for j in 0..qd.len() {
            v = v.max(qd[j].abs() / l.velocity[j]);
            a = a.max(((qd[j] - prev[j]) / dt).abs() / l.acceleration[j]);
        }
        prev = qd;
    }
    (v, a)
}

#[test]
fn rest_to_rest_is_the_closed_form_optimum_and_stays_within_limits() {
    let l = limits();
    let m = TimedMotion::rest_to_rest(&path(), &l, 2.0).unwrap();
    let want = closed_form_duration(&path(), &l).unwrap();
    assert!(
        (m.t_end() - 2.0 - want).abs() < 1e-6,
        "{} vs {want}",
        m.t_end() - 2.0
    );
    let (v, a) = usage(&m, &l, 1.9, m.t_end() + 0.1);
    assert!(v <= 1.0 + 1e-9, "velocity use {v}");
    // Finite differences straddle the switch instants: allow the one-step smear only.
    assert!(a <= 1.0 + 1e-6, "acceleration use {a}");
    assert!(v > 0.99, "the profile reaches the speed limit somewhere");
    // Exact at the ends and at rest at every waypoint.
    assert_eq!(m.state(0.0).0, path()[0]);
    let end = m.end();
    assert!(
        end.iter()
            .zip(&path()[4])
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
    for (t, q) in m.rests_from(2.0).into_iter().skip(1) {
        let (at, qd) = m.state(t);
        assert!(qd.iter().all(|v| v.abs() < 1e-6), "{qd:?} at {t}");
        assert!(at.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-6));
    }
}

#[test]
fn every_state_lies_on_the_path() {
    let l = limits();
    let m = TimedMotion::rest_to_rest(&path(), &l, 0.0).unwrap();
    let p = path();
    let mut t = 0.0;
    while t < m.t_end() {
        let (q, _) = m.state(t);
        let on = p.windows(2).any(|w| {
            let d: Vec<f64> = (0..2).map(|j| w[1][j] - w[0][j]).collect();
            let len2: f64 = d.iter().map(|x| x * x).sum();
            if len2 == 0.0 {
                return false;
            }
            let s = ((0..2).map(|j| (q[j] - w[0][j]) * d[j]).sum::<f64>() / len2).clamp(0.0, 1.0);
            (0..2)
                .map(|j| (w[0][j] + s * d[j] - q[j]).powi(2))
                .sum::<f64>()
                < 1e-18
        });
        assert!(on, "{q:?} at {t} is off the path");
        t += 0.0137;
    }
}

#[test]
fn a_safe_stop_stays_on_the_segment_within_the_limits() {
    let l = limits();
    let m = TimedMotion::rest_to_rest(&path(), &l, 0.0).unwrap();
    let mut t = 0.05;
    while t < m.t_end() {
        let stop = m.brake_at(t);
        let (q_at, _) = m.state(t);
        assert_eq!(stop.state(t).0, q_at);
        // Before t the motion is unchanged.
        assert_eq!(stop.state(t * 0.5), m.state(t * 0.5));
        let (v, a) = usage(&stop, &l, t - 0.01, stop.t_end() + 0.01);
        assert!(v <= 1.0 + 1e-9 && a <= 1.0 + 1e-6, "t={t}: {v} {a}");
        // It ends at rest on the segment running at t, no later than the next waypoint.
        let next = m.rests_from(t)[1].clone();
        assert!(stop.t_end() <= next.0 + 1e-9, "t={t}");
        let (_, qd) = stop.state(stop.t_end() + 1.0);
        assert!(qd.iter().all(|v| *v == 0.0));
        assert!(m.stopping_time_within(t, t) >= stop.t_end() - t - 1e-9);
        t += 0.071;
    }
}

#[test]
fn holding_at_a_waypoint_and_appending_a_new_plan() {
    let l = limits();
    let m = TimedMotion::rest_to_rest(&path(), &l, 0.0).unwrap();
    let (t1, w1) = m.rests_from(0.0)[1].clone();
    let held = m.hold_at(t1);
    assert_eq!(held.t_end(), t1);
    assert!(
        held.end()
            .iter()
            .zip(&w1)
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
    let next = TimedMotion::rest_to_rest(&[held.end(), vec![0.0, 1.0]], &l, t1 + 0.5).unwrap();
    let joined = held.clone().then(next).unwrap();
    let (q_gap, qd_gap) = joined.state(t1 + 0.25);
    assert!(qd_gap.iter().all(|v| *v == 0.0), "rests in the gap");
    assert!(
        q_gap.iter().zip(&w1).all(|(a, b)| (a - b).abs() < 1e-12),
        "at the waypoint in the gap: {q_gap:?}"
    );
    // Before the first piece: at the start.
    let late = TimedMotion::stationary(&[0.0, 0.0], 0.0)
        .then(TimedMotion::rest_to_rest(&[vec![0.0, 0.0], vec![1.0, 0.0]], &l, 2.0).unwrap())
        .unwrap();
    assert_eq!(late.state(1.0).0, vec![0.0, 0.0]);
    assert_eq!(late.state(100.0).0, vec![1.0, 0.0]);
    assert!((joined.end()[1] - 1.0).abs() < 1e-12);
    // A plan that starts elsewhere or earlier is refused.
    let elsewhere = TimedMotion::rest_to_rest(&[vec![5.0, 5.0], vec![0.0, 0.0]], &l, t1).unwrap();
    assert!(held.clone().then(elsewhere).is_err());
    let early = TimedMotion::rest_to_rest(&[held.end(), vec![0.0, 0.0]], &l, t1 - 1.0).unwrap();
    assert!(held.then(early).is_err());
}

#[test]
fn samples_cover_the_interval_at_the_rate() {
    let l = limits();
    let m = TimedMotion::rest_to_rest(&path(), &l, 1.0).unwrap();
    let tr = m.sample(1.0, m.t_end(), 125.0);
    assert_eq!(tr.t[0], 0.0);
    assert!((tr.t.last().unwrap() - (m.t_end() - 1.0)).abs() < 1e-12);
    assert!(tr.t.windows(2).all(|w| w[1] - w[0] <= 1.0 / 125.0 + 1e-12));
    assert_eq!(tr.q[0], path()[0]);
}

#[test]
fn bad_paths_are_errors() {
    let l = limits();
    assert!(TimedMotion::rest_to_rest(&[], &l, 0.0).is_err());
    assert!(TimedMotion::rest_to_rest(&[vec![0.0]], &l, 0.0).is_err());
    assert!(TimedMotion::rest_to_rest(&[vec![0.0, f64::NAN]], &l, 0.0).is_err());
    let single = TimedMotion::rest_to_rest(&[vec![0.3, 0.3]], &l, 4.0).unwrap();
    assert_eq!((single.t_end(), single.end()), (4.0, vec![0.3, 0.3]));
}

#[test]
fn time_at_rest_counts_the_gaps_and_equals_a_fine_sampling() {
    let l = limits();
    // Moves from 1.0, stops at 1.4, waits, then a second plan starts at 5.0.
    let first = TimedMotion::rest_to_rest(&path()[..2], &l, 1.0).unwrap();
    let stopped = first.brake_at(1.4);
    let end = stopped.end();
    let second = TimedMotion::rest_to_rest(&[end, vec![0.0, 0.0]], &l, 5.0).unwrap();
    let m = stopped.clone().then(second).unwrap();
    let moving = (stopped.t_end() - 1.0) + (m.t_end() - 5.0);
    let total = m.t_end() + 2.0;
    assert!((m.time_at_rest(0.0, total) - (total - moving)).abs() < 1e-9);
    // A fine sampling of zero velocity agrees.
    let dt = 1e-4;
    let sampled = (0..(total / dt) as usize)
        .filter(|&i| m.state((i as f64 + 0.5) * dt).1.iter().all(|v| *v == 0.0))
        .count() as f64
        * dt;
    assert!(
        (sampled - m.time_at_rest(0.0, total)).abs() < 1e-3,
        "{sampled}"
    );
    // Windows: inside a piece nothing, inside the wait all of it, reversed nothing.
    assert_eq!(m.time_at_rest(1.1, 1.2), 0.0);
    assert!((m.time_at_rest(3.0, 4.0) - 1.0).abs() < 1e-12);
    assert_eq!(m.time_at_rest(4.0, 3.0), 0.0);
    assert_eq!(
        TimedMotion::stationary(&[0.0, 0.0], 0.0).time_at_rest(0.0, 2.5),
        2.5
    );
}
