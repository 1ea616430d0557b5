//! Unit tests of corner rounding: the turn angle, merging, refusals and exact joins.

use super::*;
use crate::curve::turn;
use std::cell::Cell;

#[test]
fn small_turns_are_measured_accurately() {
    for theta in [1e-12_f64, 1e-10, 1e-8, 1e-4, 0.5, 2.0, 3.0] {
        let (prev, w) = ([0.0, 0.0], [1.0, 0.0]);
        let next = [1.0 + 2.0 * theta.cos(), 2.0 * theta.sin()];
        let got = turn(&prev, &w, &next, 1.0, 2.0);
        assert!((got - theta).abs() <= 1e-9 * theta, "{theta}: {got}");
    }
}

#[test]
fn merging_stops_where_dropped_waypoints_leave_the_tolerance() {
    // Waypoint 1 is 3e-10 off the line: a turn of 6e-10 rad, straight enough to merge.
    let path = vec![
        vec![0.0, 0.0],
        vec![1.0, 3e-10],
        vec![2.0, 0.0],
        vec![3.0, 0.0],
    ];
    let always = |_: &Blend| true;
    let loose = build(&path, 1e-3, always, |_, _| true).unwrap();
    assert_eq!(loose.corners(), &[Corner::Merged, Corner::Merged]);
    assert_eq!(loose.pieces().len(), 1);
    assert_eq!(loose.pieces()[0].start(), &path[0][..]);
    assert_eq!(loose.pieces()[0].end(), &path[3][..]);
    // Within 2e-10 waypoint 1 cannot be dropped, and no blend can round a turn that small;
    // waypoint 2 is then 1.5e-10 off the line from waypoint 1 to 3, and merged.
    let tight = build(&path, 2e-10, always, |_, _| true).unwrap();
    assert_eq!(
        tight.corners(),
        &[Corner::Rest(RestReason::Degenerate), Corner::Merged]
    );
    assert_eq!(tight.pieces().len(), 2);
    assert!(tight.rests_at(1));
    // A merged line the validity refuses is not taken: its waypoints stay, as rests.
    let refused = build(&path, 1e-3, always, |_, _| false).unwrap();
    assert_eq!(
        refused.corners(),
        &[
            Corner::Rest(RestReason::Degenerate),
            Corner::Rest(RestReason::Degenerate)
        ]
    );
    assert_eq!(refused.pieces().len(), 3);
    assert!(refused.rests_at(1) && refused.rests_at(2));
    // Tolerance 0 merges nothing: today's polyline.
    let zero = build(&path, 0.0, always, |_, _| true).unwrap();
    assert_eq!(zero.pieces().len(), 3);
}

#[test]
fn blends_meeting_half_way_join_exactly_and_refusals_halve_the_cut() {
    // A staircase of unit steps with a tolerance large enough for every blend to take half of
    // each segment: neighbouring blends meet with no line between them.
    let path: Vec<Vec<f64>> = (0..6_usize)
        .map(|i| vec![i.div_ceil(2) as f64, (i / 2) as f64])
        .collect();
    let p = build(&path, 10.0, |_| true, |_, _| true).unwrap();
    assert_eq!(p.blends(), 4);
    assert_eq!(p.pieces().len(), 6, "line, 4 blends, line");
    for pair in p.pieces().windows(2) {
        assert_eq!(pair[0].end(), pair[1].start());
    }
    // Refuse the two largest tries at each corner: the third, a quarter of the first, is kept.
    let calls = Cell::new(0);
    let p = build(
        &path,
        10.0,
        |_| {
            calls.set(calls.get() + 1);
            calls.get() % 3 == 0
        },
        |_, _| true,
    )
    .unwrap();
    for c in p.corners() {
        assert_eq!(
            *c,
            Corner::Blended {
                cut: 0.125,
                attempt: 2
            }
        );
    }
    assert_eq!(calls.get(), 12);
    // Refuse every try: rest everywhere, exactly the polyline.
    let p = build(&path, 10.0, |_| false, |_, _| true).unwrap();
    assert!(
        p.corners()
            .iter()
            .all(|c| *c == Corner::Rest(RestReason::Refused))
    );
    let mut plain = BlendedPath::polyline(&path).unwrap();
    assert!(
        plain
            .corners()
            .iter()
            .all(|c| *c == Corner::Rest(RestReason::NoTolerance))
    );
    plain.corners = p.corners.clone();
    plain.tolerance = 10.0;
    assert_eq!(p, plain);
}

#[test]
fn distance_to_a_segment() {
    let (a, b) = ([0.0, 0.0], [2.0, 0.0]);
    assert_eq!(off_segment(&[1.0, 0.5], &a, &b), 0.5);
    assert_eq!(off_segment(&[3.0, 0.0], &a, &b), 1.0);
    assert_eq!(off_segment(&[-3.0, 4.0], &a, &b), 5.0);
}
