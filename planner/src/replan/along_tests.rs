//! Tests of [`TimedMotion::along`]: limits by finite differences, continuity through blends,
//! safe stops along several pieces within the stopping time, the path ahead piece by piece.

use super::super::motion::tests::usage;
use super::*;
use crate::blend::blend_path;
use crate::replan::Stretch;
use crate::{DiscreteMotion, FnValidity, JointSpace};

/// Non-uniform ratios `vmax/amax` (0.5 and 0.67 s): lines mostly have room below the
/// stopping time.
fn limits() -> TimingLimits {
    TimingLimits::new(vec![1.0, 2.0], vec![2.0, 3.0]).unwrap()
}

fn zigzag() -> Vec<Vec<f64>> {
    vec![
        vec![0.0, 0.0],
        vec![1.0, 0.5],
        vec![1.6, -0.4],
        vec![2.6, 0.3],
        vec![1.5, 1.2],
    ]
}

/// Gentle turns (16–55°), as shortcut paths mostly have.
fn gentle() -> Vec<Vec<f64>> {
    vec![
        vec![0.0, 0.0],
        vec![1.0, 0.3],
        vec![2.0, 0.2],
        vec![2.8, 0.9],
        vec![3.5, 1.0],
    ]
}

fn blended(path: &[Vec<f64>], tolerance: f64) -> BlendedPath {
    let space = JointSpace::uniform(2, -10.0, 10.0).unwrap();
    let free = DiscreteMotion::new(space, FnValidity(|_: &[f64]| true), 0.01).unwrap();
    blend_path(path, tolerance, &free).unwrap()
}

fn along(path: &BlendedPath, l: &TimingLimits) -> TimedMotion {
    TimedMotion::along(path, l, 1.0, l.stopping_time())
        .unwrap()
        .expect("the budget can be kept")
}

#[test]
fn without_blends_it_is_the_rest_to_rest_motion() {
    let l = limits();
    let m = along(&blended(&zigzag(), 0.0), &l);
    let r = TimedMotion::rest_to_rest(&zigzag(), &l, 1.0).unwrap();
    assert!(
        (m.t_end() - r.t_end()).abs() < 1e-9,
        "{} {}",
        m.t_end(),
        r.t_end()
    );
    let mut t = 1.0;
    while t < r.t_end() {
        let (a, b) = (m.state(t), r.state(t));
        assert!(
            a.0.iter().zip(&b.0).all(|(x, y)| (x - y).abs() < 1e-9),
            "{t}"
        );
        t += 0.0137;
    }
}

#[test]
fn through_blends_it_is_faster_within_the_limits_and_never_rests_at_a_corner() {
    let l = limits();
    let path = blended(&gentle(), 0.2);
    assert_eq!(path.blends(), 3);
    let m = along(&path, &l);
    let r = TimedMotion::rest_to_rest(&gentle(), &l, 1.0).unwrap();
    let ratio = (m.t_end() - 1.0) / (r.t_end() - 1.0);
    // 0.773 here; the zig-zag's right-angled turns gain 7 % at most (0.93 at 0.2 rad).
    assert!(ratio < 0.8, "blended / rest-to-rest = {ratio}");
    let (v, a) = usage(&m, &l, 0.9, m.t_end() + 0.1);
    assert!(v <= 1.0 + 1e-9, "velocity use {v}");
    assert!(a <= 1.0 + 1e-6, "acceleration use {a}");
    // Moving at every instant between start and end, velocity continuous.
    let dt = 1e-4;
    let mut prev = m.state(1.0 + dt).1;
    let mut t = 1.0 + 2.0 * dt;
    while t < m.t_end() - dt {
        let qd = m.state(t).1;
        let speed: f64 = qd.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(speed > 0.0, "at rest at {t}");
        let jump: f64 = qd
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            jump <= 3.0 * dt * (1.0 + 1e-6),
            "velocity jumps by {jump} at {t}"
        );
        prev = qd;
        t += dt;
    }
    assert_eq!(m.state(0.5).0, gentle()[0]);
    let end = m.end();
    assert!(
        end.iter()
            .zip(&gentle()[4])
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
}

#[test]
fn a_stop_follows_the_path_over_pieces_and_ends_within_the_stopping_time() {
    let uniform = TimingLimits::new(vec![1.0, 1.0], vec![2.0, 2.0]).unwrap();
    for (l, p) in [
        (limits(), zigzag()),
        (uniform.clone(), zigzag()),
        (uniform, gentle()),
    ] {
        let path = blended(&p, 0.2);
        let m = along(&path, &l);
        let budget = l.stopping_time();
        let mut crossed = 0;
        let mut t = 1.01;
        while t < m.t_end() {
            let stop = m.brake_at(t);
            assert_eq!(stop.state(t).0, m.state(t).0);
            assert_eq!(stop.state(0.5 * (1.0 + t)), m.state(0.5 * (1.0 + t)));
            let (v, a) = usage(&stop, &l, t - 0.01, stop.t_end() + 0.01);
            assert!(v <= 1.0 + 1e-9 && a <= 1.0 + 1e-6, "t={t}: {v} {a}");
            let took = stop.t_end() - t;
            assert!(
                took <= budget + 1e-9,
                "t={t}: a stop of {took} s > {budget}"
            );
            assert!(m.stopping_time_within(t, t) >= took - 1e-9);
            // Every state of the stop is a state of the path: its joint travel from t is
            // the path's up to the same place.
            let ahead = m.ahead(t);
            let stops_on = stop.ahead(t).len();
            crossed += usize::from(stops_on > 1);
            let rest = ahead.iter().position(|a| a.rest_at_exit).unwrap();
            assert!(
                stop.t_end() <= ahead[rest].t_exit + 1e-9,
                "t={t}: past the next rest"
            );
            for s in stop.ahead(t) {
                let on_path = ahead.iter().any(|a| match (&a.stretch, &s.stretch) {
                    (Stretch::Curve { blend: b1, .. }, Stretch::Curve { blend: b2, .. }) => {
                        b1 == b2
                    }
                    (Stretch::Line { a: a1, b: b1 }, Stretch::Line { a: a2, b: b2 }) => {
                        let d = |x: &[f64], y: &[f64]| {
                            x.iter()
                                .zip(y)
                                .map(|(p, q)| (p - q).powi(2))
                                .sum::<f64>()
                                .sqrt()
                        };
                        let (l1, l2) = (d(a1, b1), d(a1, a2) + d(a2, b2) + d(b2, b1));
                        (l2 - l1).abs() < 1e-9
                    }
                    _ => false,
                });
                assert!(on_path, "t={t}: the stop leaves the path: {s:?}");
            }
            t += 0.0137;
        }
        assert!(crossed > 0, "no stop crossed a junction");
    }
}

#[test]
fn the_path_ahead_joins_up_and_its_variation_is_the_travel() {
    let l = limits();
    let m = along(&blended(&zigzag(), 0.15), &l);
    let ahead = m.ahead(1.3);
    assert_eq!(ahead[0].t_enter, 1.3);
    assert_eq!(ahead[0].stretch.end(), ahead[1].stretch.start());
    for w in ahead.windows(2) {
        let (a, b) = (w[0].stretch.end(), w[1].stretch.start());
        assert!(
            a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12),
            "{a:?} {b:?}"
        );
        assert_eq!(w[0].t_exit, w[1].t_enter);
        assert!(!w[0].rest_at_exit);
    }
    assert!(ahead.last().unwrap().rest_at_exit);
    assert!(m.ahead(m.t_end() + 1.0).is_empty());
    // Joint variation against a fine sampling.
    let (t0, t1) = (1.2, m.t_end() - 0.3);
    let tv = m.joint_variation(t0, t1);
    let n = 200_000;
    let mut sampled = [0.0; 2];
    let mut prev = m.state(t0).0;
    for i in 1..=n {
        let q = m.state(t0 + (t1 - t0) * i as f64 / n as f64).0;
        for j in 0..2 {
            sampled[j] += (q[j] - prev[j]).abs();
        }
        prev = q;
    }
    for j in 0..2 {
        assert!(
            (tv[j] - sampled[j]).abs() < 1e-6,
            "{} vs {}",
            tv[j],
            sampled[j]
        );
    }
}

/// A corner rounded by a cut so small its curvature is barely representable: it is passed at
/// a crawl, not faster than resting there.
#[test]
fn a_tiny_blend_is_no_faster_than_a_rest() {
    let l = TimingLimits::new(vec![0.5, 0.8], vec![2.0, 2.0]).unwrap();
    let p = vec![vec![0.1, 0.5], vec![0.392, 0.094], vec![0.9, 0.5]];
    let rest = TimedMotion::rest_to_rest(&p, &l, 0.0).unwrap().t_end();
    for tol in [1e-300, 1e-120, 1e-6] {
        let path = blended(&p, tol);
        if let Some(m) = TimedMotion::along(&path, &l, 0.0, l.stopping_time()).unwrap() {
            assert!(m.t_end() >= rest - 1e-9, "{tol:e}: {} < {rest}", m.t_end());
            let (v, a) = usage(&m, &l, 0.0, m.t_end());
            assert!(v <= 1.0 + 1e-9 && a <= 1.0 + 1e-6, "{tol:e}: {v} {a}");
        }
    }
}

#[test]
fn the_acceleration_is_the_derivative_of_the_velocity_on_lines_and_blends() {
    let l = limits();
    for m in [
        TimedMotion::rest_to_rest(&zigzag(), &l, 0.5).unwrap(),
        along(&blended(&zigzag(), 0.2), &l),
    ] {
        let (mut checked, mut curved) = (0, 0);
        let h = 1e-6;
        let mut t = m.t_start() - 0.05;
        while t < m.t_end() + 0.05 {
            let a = m.acceleration(t);
            // Central differences of the exact velocity, away from the switches (where the
            // two one-sided accelerations differ).
            let (ahead, behind) = (m.acceleration(t + h), m.acceleration(t - h));
            if ahead.iter().zip(&behind).all(|(x, y)| (x - y).abs() < 1e-3) {
                let (vp, vm) = (m.state(t + h).1, m.state(t - h).1);
                for j in 0..a.len() {
                    let fd = (vp[j] - vm[j]) / (2.0 * h);
                    assert!(
                        (fd - a[j]).abs() < 1e-4,
                        "t {t} joint {j}: {} vs {fd}",
                        a[j]
                    );
                    assert!(
                        a[j].abs() <= l.acceleration[j] * (1.0 + 1e-9),
                        "t {t} {a:?}"
                    );
                }
                checked += 1;
                let k = m.piece_at(t);
                curved += usize::from(k.is_some_and(|k| {
                    matches!(
                        m.pieces[k].geometry,
                        super::super::piece::Geometry::Curve { .. }
                    )
                }));
            }
            t += 1e-3;
        }
        assert!(checked > 500, "{checked}");
        if m.pieces
            .iter()
            .any(|p| matches!(p.geometry, super::super::piece::Geometry::Curve { .. }))
        {
            assert!(curved > 20, "{curved} samples on blends");
        }
        assert!(m.acceleration(m.t_end() + 1.0).iter().all(|&a| a == 0.0));
    }
}

/// The cubic Hermite interpolant through the knots' exact positions and velocities at `t`
/// (what a controller's spline does between two trajectory points).
fn hermite(m: &TimedMotion, knots: &[f64], t: f64) -> Vec<f64> {
    let i = knots.partition_point(|&k| k <= t).clamp(1, knots.len() - 1);
    let (a, b) = (knots[i - 1], knots[i]);
    let h = b - a;
    let s = ((t - a) / h).clamp(0.0, 1.0);
    let ((qa, va), (qb, vb)) = (m.state(a), m.state(b));
    let (h00, h10) = (
        2.0 * s.powi(3) - 3.0 * s * s + 1.0,
        s.powi(3) - 2.0 * s * s + s,
    );
    let (h01, h11) = (-2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
    (0..qa.len())
        .map(|j| h00 * qa[j] + h10 * h * va[j] + h01 * qb[j] + h11 * h * vb[j])
        .collect()
}

#[test]
fn a_spline_through_the_knots_stays_within_the_stated_deviation() {
    let l = limits();
    let mut tight = false;
    for (m, curved) in [
        (
            TimedMotion::rest_to_rest(&zigzag(), &l, 0.5).unwrap(),
            false,
        ),
        (along(&blended(&zigzag(), 0.2), &l), true),
        (along(&blended(&gentle(), 0.3), &l), true),
    ] {
        for period in [0.01, 0.05, 0.2] {
            let knots = m.knots(m.t_start() + 0.013, period);
            assert!(knots.windows(2).all(|w| w[1] > w[0]), "{knots:?}");
            assert_eq!(*knots.last().unwrap(), m.t_end());
            assert!(knots.windows(2).all(|w| w[1] - w[0] <= period + 1e-12));
            let bound = m.knot_deviation(&knots);
            let mut worst = vec![0.0_f64; bound.len()];
            let mut t = knots[0];
            while t <= m.t_end() {
                let (exact, spline) = (m.state(t).0, hermite(&m, &knots, t));
                for j in 0..worst.len() {
                    worst[j] = worst[j].max((exact[j] - spline[j]).abs());
                }
                t += 1e-4;
            }
            for j in 0..worst.len() {
                assert!(
                    worst[j] <= bound[j] + 1e-12,
                    "{period}: joint {j} {} > {}",
                    worst[j],
                    bound[j]
                );
            }
            let (b, w) = (
                bound.iter().copied().fold(0.0, f64::max),
                worst.iter().copied().fold(0.0, f64::max),
            );
            if !curved {
                assert_eq!(b, 0.0, "lines are reproduced exactly");
            }
            // On blends that accelerate along the curve the bound is nearly attained.
            tight |= b > 0.0 && w > 0.5 * b;
        }
    }
    assert!(tight, "no case where the bound is nearly attained");
    // A motion that is over has one knot.
    let m = TimedMotion::rest_to_rest(&zigzag(), &l, 0.0).unwrap();
    assert_eq!(m.knots(m.t_end() + 1.0, 0.01), vec![m.t_end() + 1.0]);
}
