//! Tests of [`JointHistory`]: exact at samples, linear between them, never extrapolated,
//! bounded gaps, the interpolation bound against a motion at the acceleration limit.

use super::*;

fn history() -> JointHistory {
    let mut h = JointHistory::new(2, 0.02, 1.0).unwrap();
    for (t, q) in [(10.0, [0.0, 1.0]), (10.01, [0.1, 1.0]), (10.02, [0.3, 0.5])] {
        h.push(t, &q).unwrap();
    }
    h
}

#[test]
fn states_are_exact_at_samples_and_linear_between() {
    let h = history();
    assert_eq!(h.at(10.01).unwrap(), vec![0.1, 1.0]);
    let mid = h.at(10.015).unwrap();
    assert!(
        (mid[0] - 0.2).abs() < 1e-12 && (mid[1] - 0.75).abs() < 1e-12,
        "{mid:?}"
    );
    assert_eq!(h.latest(), Some((10.02, &[0.3, 0.5][..])));
}

#[test]
fn nothing_is_extrapolated_and_wide_gaps_give_no_state() {
    let mut h = history();
    assert_eq!(
        h.at(10.03),
        Err(JointHistoryError::After {
            t: 10.03,
            last: 10.02
        })
    );
    assert_eq!(
        h.at(9.99),
        Err(JointHistoryError::Before {
            t: 9.99,
            first: 10.0
        })
    );
    assert!(matches!(
        h.at(f64::NAN),
        Err(JointHistoryError::Before { .. })
    ));
    h.push(10.1, &[0.4, 0.4]).unwrap();
    assert!(matches!(h.at(10.05), Err(JointHistoryError::Gap { .. })));
    assert_eq!(h.at(10.1).unwrap(), vec![0.4, 0.4]);
    assert_eq!(
        JointHistory::new(2, 0.02, 1.0).unwrap().at(0.0),
        Err(JointHistoryError::Empty)
    );
}

#[test]
fn bad_samples_are_refused_and_old_ones_forgotten() {
    let mut h = history();
    assert!(matches!(
        h.push(10.015, &[0.0, 0.0]),
        Err(JointHistoryError::RunsBack { .. })
    ));
    assert!(matches!(
        h.push(10.5, &[0.0]),
        Err(JointHistoryError::Length { got: 1, dof: 2 })
    ));
    assert!(matches!(
        h.push(10.5, &[f64::NAN, 0.0]),
        Err(JointHistoryError::NotFinite { .. })
    ));
    assert!(matches!(
        h.push(f64::INFINITY, &[0.0, 0.0]),
        Err(JointHistoryError::NotFinite { .. })
    ));
    // The same instant again replaces the sample.
    h.push(10.02, &[0.25, 0.5]).unwrap();
    assert_eq!(h.at(10.02).unwrap(), vec![0.25, 0.5]);
    // Far later: the old samples go, the two newest stay.
    h.push(12.0, &[1.0, 1.0]).unwrap();
    assert!(matches!(h.at(10.0), Err(JointHistoryError::Before { .. })));
    assert!(matches!(h.at(11.0), Err(JointHistoryError::Gap { .. })));
    assert!(
        JointHistory::new(2, 0.0, 1.0).is_err() && JointHistory::new(2, 0.1, f64::NAN).is_err()
    );
}

#[test]
fn interpolation_stays_within_its_bound_for_motions_at_the_acceleration_limit() {
    // q(t) = a·sin-like bang-bang profiles: the worst case of linear interpolation is a
    // parabola of curvature a over a full gap, off by a·g²/8 at the middle.
    let a = [4.0, 20.0];
    let gap = 0.02;
    // Samples every `gap` (times rounded to the float nearest k·gap: allow that rounding).
    let mut h = JointHistory::new(2, gap * (1.0 + 1e-9), 5.0).unwrap();
    let q = |t: f64| {
        // Alternating ±a every 0.05 s (continuous velocity), per joint.
        let mut out = [0.0; 2];
        for (j, o) in out.iter_mut().enumerate() {
            let mut v = 0.0;
            let mut x = 0.0;
            let mut s = 0.0;
            while s < t {
                let dt = (t - s).min(1e-4);
                let sign = if ((s / 0.05) as u64).is_multiple_of(2) {
                    1.0
                } else {
                    -1.0
                };
                x += v * dt + 0.5 * sign * a[j] * dt * dt;
                v += sign * a[j] * dt;
                s += dt;
            }
            *o = x;
        }
        out
    };
    for k in 0..=15 {
        let t = f64::from(k) * gap;
        h.push(t, &q(t)).unwrap();
    }
    let bound = h.interpolation_bound(&a);
    let mut worst = [0.0_f64; 2];
    let mut s = 0.0;
    while s <= 0.3 {
        let (exact, interpolated) = (q(s), h.at(s).unwrap());
        for j in 0..2 {
            worst[j] = worst[j].max((exact[j] - interpolated[j]).abs());
        }
        s += 0.0013;
    }
    for j in 0..2 {
        assert!(
            worst[j] <= bound[j] * (1.0 + 1e-3),
            "joint {j}: {} > {}",
            worst[j],
            bound[j]
        );
        assert!(
            worst[j] > 0.3 * bound[j],
            "the bound is not vacuous: {} vs {}",
            worst[j],
            bound[j]
        );
    }
}
