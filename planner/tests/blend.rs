//! Blended paths and their time-optimal trajectories: limits at every sample, samples on the
//! blended path, no stop at blended corners, the tolerance, equality with the polyline timing
//! at tolerance 0, the time saved, and the fallbacks (refused curves, collinear corners,
//! reversals, bad input).

use argus_planner::blend::{Corner, RestReason};
use argus_planner::{
    Blend, BlendedPath, DiscreteMotion, FnValidity, JointSpace, PathPiece, PlannerError,
    StateValidity, TimingLimits, TimingOptions, Trajectory, blend_path, time_optimal,
    time_optimal_blended, time_optimal_blended_with_stats, time_optimal_with_stats,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn limits(v: &[f64], a: &[f64]) -> TimingLimits {
    TimingLimits::new(v.to_vec(), a.to_vec()).expect("test limits are valid")
}

/// A motion validity in which everything is free.
fn free(dof: usize) -> DiscreteMotion<impl StateValidity> {
    let space = JointSpace::uniform(dof, -100.0, 100.0).unwrap();
    DiscreteMotion::new(space, FnValidity(|_: &[f64]| true), 0.01).unwrap()
}

use argus_planner::space::euclidean as dist;

fn segment_distance(q: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let d: Vec<f64> = a.iter().zip(b).map(|(a, b)| b - a).collect();
    let dd: f64 = d.iter().map(|x| x * x).sum();
    let dot: f64 = q.iter().zip(a).zip(&d).map(|((q, a), d)| (q - a) * d).sum();
    let t = if dd > 0.0 {
        (dot / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let p: Vec<f64> = a.iter().zip(&d).map(|(a, d)| a + t * d).collect();
    dist(q, &p)
}

fn blend_at(blend: &Blend, u: f64) -> Vec<f64> {
    let mut q = vec![0.0; blend.dof()];
    blend.point(u, &mut q);
    q
}

/// Distance from `q` to the curve of `blend`: the best of 257 samples, refined by golden
/// section between its neighbours (the squared distance is a smooth quartic in `u`).
fn blend_distance(q: &[f64], blend: &Blend) -> f64 {
    let n: usize = 256;
    let f = |u: f64| dist(q, &blend_at(blend, u));
    let best = (0..=n)
        .min_by(|&i, &j| f(i as f64 / n as f64).total_cmp(&f(j as f64 / n as f64)))
        .unwrap();
    let (mut lo, mut hi) = (
        (best.saturating_sub(1)) as f64 / n as f64,
        ((best + 1).min(n)) as f64 / n as f64,
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(x1) < f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    f(0.5 * (lo + hi)).min(f(best as f64 / n as f64))
}

/// Distance from `q` to the blended path.
fn path_distance(q: &[f64], path: &BlendedPath) -> f64 {
    if path.pieces().is_empty() {
        return dist(q, path.start());
    }
    path.pieces()
        .iter()
        .map(|piece| match piece {
            PathPiece::Line(line) => segment_distance(q, line.start(), line.end()),
            PathPiece::Blend(blend) => blend_distance(q, blend),
        })
        .fold(f64::INFINITY, f64::min)
}

fn polyline_distance(q: &[f64], path: &[Vec<f64>]) -> f64 {
    path.windows(2)
        .map(|w| segment_distance(q, &w[0], &w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Checks every sample of `traj` against `limits` and `path`, mirroring `tests/timing.rs` and
/// the re-planner's `usage`: sampled velocities within `vmax·(1 + 1e-9)`, finite-difference
/// accelerations within `amax·(1 + 1e-6)` (the true `q̇` is Lipschitz with constant `amax`,
/// so every difference quotient obeys the bound), positions integrating the velocities (the
/// trapezoid rule errs by at most `amax Δt² / 4`), and positions on the blended path. Returns
/// the largest velocity and acceleration use (fractions of the limits).
fn check(name: &str, traj: &Trajectory, path: &BlendedPath, limits: &TimingLimits) -> (f64, f64) {
    let (vmax, amax) = (&limits.velocity, &limits.acceleration);
    let n = traj.len();
    assert!(n >= 2, "{name}: too few samples");
    assert_eq!(traj.q[0], path.start(), "{name}: start");
    assert_eq!(traj.q[n - 1], path.end(), "{name}: end");
    assert!(traj.qd[0].iter().chain(&traj.qd[n - 1]).all(|v| *v == 0.0));
    let (mut v_use, mut a_use) = (0.0_f64, 0.0_f64);
    for i in 0..n {
        let (q, qd) = (&traj.q[i], &traj.qd[i]);
        let off = path_distance(q, path);
        assert!(off <= 1e-9, "{name}: sample {i} is {off} off the path");
        for j in 0..q.len() {
            v_use = v_use.max(qd[j].abs() / vmax[j]);
        }
        if i + 1 == n {
            break;
        }
        let dt = traj.t[i + 1] - traj.t[i];
        assert!(dt > 0.0, "{name}: gap {dt}");
        for j in 0..q.len() {
            let fd = (traj.qd[i + 1][j] - qd[j]) / dt;
            a_use = a_use.max(fd.abs() / amax[j]);
            let dq = traj.q[i + 1][j] - q[j];
            let trapezoid = 0.5 * (qd[j] + traj.qd[i + 1][j]) * dt;
            assert!(
                (dq - trapezoid).abs() <= amax[j] * dt * dt / 4.0 + 1e-12,
                "{name}: gap {i} joint {j} moved {dq}, velocities integrate to {trapezoid}"
            );
        }
    }
    assert!(v_use <= 1.0 + 1e-9, "{name}: velocity use {v_use}");
    assert!(a_use <= 1.0 + 1e-6, "{name}: acceleration use {a_use}");
    (v_use, a_use)
}

/// A staircase: unit steps alternating between the joints (every corner 90°, no joint
/// reverses).
fn staircase(steps: usize, step: f64) -> Vec<Vec<f64>> {
    (0..=steps)
        .map(|i| vec![i.div_ceil(2) as f64 * step, (i / 2) as f64 * step])
        .collect()
}

/// A zig-zag in which joint 1 reverses at every corner (90° corners).
fn reversing_zigzag(steps: usize, step: f64) -> Vec<Vec<f64>> {
    (0..=steps)
        .map(|i| vec![i as f64 * step, if i % 2 == 0 { 0.0 } else { step }])
        .collect()
}

/// A random walk in `dof` joints with steps in `[-1, 1]` per joint.
fn random_walk(seed: u64, dof: usize, points: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut q = vec![0.0; dof];
    let mut path = vec![q.clone()];
    for _ in 1..points {
        q.iter_mut().for_each(|x| *x += rng.random_range(-1.0..1.0));
        path.push(q.clone());
    }
    path
}

fn six_dof_limits() -> TimingLimits {
    limits(
        &[2.0, 1.5, 2.5, 3.0, 3.0, 3.5],
        &[5.0, 4.0, 6.0, 8.0, 8.0, 10.0],
    )
}

#[test]
fn blended_trajectories_stay_within_the_limits_and_on_the_path() {
    let cases = [
        (
            "staircase",
            staircase(7, 0.5),
            limits(&[1.0, 1.0], &[2.0, 2.0]),
        ),
        (
            "reversing zig-zag",
            reversing_zigzag(6, 0.5),
            limits(&[1.0, 0.5], &[2.0, 3.0]),
        ),
        ("6-D walk", random_walk(1, 6, 8), six_dof_limits()),
        (
            "6-D walk, slow joints",
            random_walk(2, 6, 6),
            limits(&[0.3; 6], &[0.5; 6]),
        ),
        (
            "3-D steps of a millirad",
            random_walk(3, 3, 7)
                .into_iter()
                .map(|q| q.iter().map(|x| 1e-3 * x).collect())
                .collect(),
            limits(&[0.05; 3], &[0.5; 3]),
        ),
    ];
    for (name, path, lim) in &cases {
        let dof = path[0].len();
        let scale = path
            .windows(2)
            .map(|w| dist(&w[0], &w[1]))
            .fold(0.0, f64::max);
        for (tol, rate_hz) in [(0.02, 125.0), (0.1, 1000.0), (1.0, 250.0)] {
            let blended = blend_path(path, tol * scale, &free(dof)).unwrap();
            assert!(blended.blends() > 0, "{name}");
            let opts = TimingOptions {
                rate_hz,
                ..TimingOptions::default()
            };
            let (traj, stats) = time_optimal_blended_with_stats(&blended, lim, &opts).unwrap();
            let (v, a) = check(name, &traj, &blended, lim);
            eprintln!(
                "{name}, tolerance {tol}·step: {} blends, T = {:.4} s, {} grid points, {} \
                 iterations{}, solve {:.1} ms, velocity use {v:.9}, acceleration use {a:.9}",
                blended.blends(),
                traj.duration_s,
                stats.grid_points,
                stats.iterations,
                // Within the limits all the same: the repair does not trust the solver.
                if stats.reduced_accuracy {
                    " (reduced accuracy)"
                } else {
                    ""
                },
                1e3 * stats.solve_time_s
            );
            // The profile is time-optimal, so some limit is met somewhere (seen where the
            // samples are dense enough).
            if traj.len() >= 500 {
                assert!(v > 0.98 || a > 0.98, "{name}: uses {v}, {a}");
            }
        }
    }
}

#[test]
fn velocity_is_continuous_and_never_vanishes_at_blended_corners() {
    let lim = limits(&[1.0, 1.0], &[2.0, 2.0]);
    let opts = TimingOptions {
        rate_hz: 2000.0,
        ..TimingOptions::default()
    };
    for (path, tol) in [(staircase(6, 0.5), 0.05), (random_walk(4, 2, 6), 0.1)] {
        let blended = blend_path(&path, tol, &free(2)).unwrap();
        assert_eq!(blended.blends(), path.len() - 2, "every corner is blended");
        let traj = time_optimal_blended(&blended, &lim, &opts).unwrap();
        let speed = |i: usize| traj.qd[i].iter().map(|v| v * v).sum::<f64>().sqrt();
        // The robot never stops between the ends.
        let slowest = (1..traj.len() - 1).map(speed).fold(f64::INFINITY, f64::min);
        assert!(slowest > 0.0, "stops at {slowest}");
        // Nor near a former waypoint: the sample closest to each corner moves.
        for w in &path[1..path.len() - 1] {
            let i = (0..traj.len())
                .min_by(|&i, &j| dist(&traj.q[i], w).total_cmp(&dist(&traj.q[j], w)))
                .unwrap();
            assert!(speed(i) > 0.05, "{w:?}: speed {}", speed(i));
        }
        // Continuous: from one sample to the next, q̇ changes by at most amax·Δt.
        for i in 0..traj.len() - 1 {
            let dt = traj.t[i + 1] - traj.t[i];
            for j in 0..2 {
                let jump = (traj.qd[i + 1][j] - traj.qd[i][j]).abs();
                assert!(jump <= lim.acceleration[j] * dt * (1.0 + 1e-6), "{jump}");
            }
        }
        // The path's tangent is continuous where pieces meet, and the pieces join exactly.
        for pair in blended.pieces().windows(2) {
            assert_eq!(pair[0].end(), pair[1].start());
            let (mut out, mut inn) = ([0.0; 2], [0.0; 2]);
            pair[0].tangent(pair[0].length(), &mut out);
            pair[1].tangent(0.0, &mut inn);
            assert!(dist(&out, &inn) < 1e-12, "{out:?} vs {inn:?}");
        }
    }
}

#[test]
fn blended_paths_stay_within_the_tolerance_of_the_polyline() {
    for (seed, dof, tol) in [(5, 2, 0.05), (6, 3, 0.2), (7, 6, 0.5), (8, 6, 0.01)] {
        let path = random_walk(seed, dof, 7);
        let blended = blend_path(&path, tol, &free(dof)).unwrap();
        assert!(blended.blends() > 0);
        let mut worst = 0.0_f64;
        // Blended path → polyline: dense samples of every piece.
        for piece in blended.pieces() {
            let mut q = vec![0.0; dof];
            for i in 0..=400 {
                piece.point(piece.length() * i as f64 / 400.0, &mut q);
                worst = worst.max(polyline_distance(&q, &path));
            }
        }
        // Polyline → blended path: dense samples of every segment, corners included.
        for w in path.windows(2) {
            for i in 0..=400 {
                let f = i as f64 / 400.0;
                let q: Vec<f64> = w[0]
                    .iter()
                    .zip(&w[1])
                    .map(|(a, b)| a + f * (b - a))
                    .collect();
                worst = worst.max(path_distance(&q, &blended));
            }
        }
        eprintln!("{dof}-D walk, tolerance {tol}: Hausdorff distance {worst:.6}");
        assert!(worst <= tol * (1.0 + 1e-9), "{worst} > {tol}");
        // The bound is met where the cut is set by the tolerance.
        if blended
            .corners()
            .iter()
            .any(|c| matches!(c, Corner::Blended { .. }))
        {
            assert!(worst > 0.0);
        }
    }
}

#[test]
fn tolerance_zero_is_the_polyline_timing() {
    let cases = [
        (staircase(5, 0.5), limits(&[1.0, 1.0], &[2.0, 2.0])),
        (random_walk(9, 6, 6), six_dof_limits()),
        (
            vec![
                vec![0.0, 0.0],
                vec![3.0, 0.0],
                vec![3.0, -2.0],
                vec![0.0, 0.0],
            ],
            limits(&[0.5, 0.8], &[2.0, 1.5]),
        ),
    ];
    for (path, lim) in &cases {
        let dof = path[0].len();
        let blended = blend_path(path, 0.0, &free(dof)).unwrap();
        assert_eq!(blended, BlendedPath::polyline(path).unwrap());
        assert_eq!(blended.blends(), 0);
        assert!((0..=blended.pieces().len()).all(|j| blended.rests_at(j)));
        for grid_per_segment in [2, 100] {
            let opts = TimingOptions {
                grid_per_segment,
                ..TimingOptions::default()
            };
            let (poly, poly_stats) = time_optimal_with_stats(path, lim, &opts).unwrap();
            let (same, stats) = time_optimal_blended_with_stats(&blended, lim, &opts).unwrap();
            let rel = (same.duration_s - poly.duration_s).abs() / poly.duration_s;
            assert!(rel <= 1e-9, "{} vs {}", same.duration_s, poly.duration_s);
            // In fact the same program and the same samples.
            assert_eq!(same, poly);
            assert_eq!(stats.grid_points, poly_stats.grid_points);
        }
    }
}

#[test]
fn blending_is_faster_than_resting_at_every_waypoint() {
    let lim = limits(&[1.0, 1.0], &[2.0, 2.0]);
    let opts = TimingOptions::default();
    // On the staircase no joint reverses, so blends save a lot; on the reversing zig-zag
    // joint 1 must stop at every corner anyway, and blends save little.
    for (name, path, most) in [
        ("staircase of 0.5 steps", staircase(7, 0.5), 0.9),
        (
            "reversing zig-zag of 0.5 steps",
            reversing_zigzag(7, 0.5),
            1.0,
        ),
    ] {
        let rest = time_optimal(&path, &lim, &opts).unwrap().duration_s;
        let mut previous = rest;
        for tol in [0.01, 0.05, 0.1, 0.2] {
            let blended = blend_path(&path, tol, &free(2)).unwrap();
            let (traj, stats) = time_optimal_blended_with_stats(&blended, &lim, &opts).unwrap();
            let ratio = traj.duration_s / rest;
            eprintln!(
                "{name}, tolerance {tol}: blended {:.4} s / rest-to-rest {rest:.4} s = \
                 {ratio:.4} ({} grid points, solve {:.1} ms)",
                traj.duration_s,
                stats.grid_points,
                1e3 * stats.solve_time_s
            );
            assert!(ratio < 1.0, "{name}: {ratio}");
            // A larger tolerance allows larger blends: never slower (up to the grid).
            assert!(traj.duration_s <= previous * (1.0 + 1e-3), "{name}");
            previous = traj.duration_s;
        }
        assert!(previous / rest < most, "{name}: {}", previous / rest);
    }
}

#[test]
fn refused_blends_fall_back_to_rest() {
    use argus_planner::MotionValidity;
    // Corner (1, 1) between (0, 0) and (2, 0), tolerance 0.1: blend_path tries the cuts d,
    // d/2 and d/4. A small disc on each of those curves (at u = 0.3) blocks the curve's
    // interior, but none of the chords between the curves' ends, nor the polyline.
    let path = vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 0.0]];
    let d = 2.0 * 0.1 / 45f64.to_radians().sin();
    let tries: Vec<Blend> = (0..3)
        .map(|i| Blend::corner(&path[0], &path[1], &path[2], d / f64::from(1 << i)).unwrap())
        .collect();
    let discs: Vec<(Vec<f64>, f64)> = tries
        .iter()
        .map(|b| (blend_at(b, 0.3), 0.03 * b.cut() / 2f64.sqrt()))
        .collect();
    let blocked = move |q: &[f64]| discs.iter().any(|(c, r)| dist(q, c) < *r);
    let space = JointSpace::uniform(2, -10.0, 10.0).unwrap();
    let validity =
        DiscreteMotion::new(space.clone(), FnValidity(|q: &[f64]| !blocked(q)), 5e-4).unwrap();
    assert!(validity.is_motion_valid(&path[0], &path[1]));
    assert!(validity.is_motion_valid(&path[1], &path[2]));
    for blend in &tries {
        assert!(
            validity.is_motion_valid(blend.start(), blend.end()),
            "chord"
        );
        assert!(!validity.is_curve_valid(blend, 0.0, 1.0), "curve");
    }
    let blended = blend_path(&path, 0.1, &validity).unwrap();
    assert_eq!(blended.corners(), &[Corner::Rest(RestReason::Refused)]);
    assert_eq!(blended.blends(), 0);
    assert!(blended.rests_at(1));
    let lim = limits(&[1.0, 1.0], &[2.0, 2.0]);
    let opts = TimingOptions::default();
    assert_eq!(
        time_optimal_blended(&blended, &lim, &opts).unwrap(),
        time_optimal(&path, &lim, &opts).unwrap()
    );

    // A disc around the first blend's midpoint only: the half-size blend passes it.
    let first =
        Blend::corner(&path[0], &path[1], &path[2], 0.2 / 45f64.to_radians().sin()).unwrap();
    let mid = blend_at(&first, 0.5);
    let radius = 0.25 * first.deviation();
    let disc = move |q: &[f64]| dist(q, &mid) > radius;
    let validity = DiscreteMotion::new(space, FnValidity(disc.clone()), 0.001).unwrap();
    assert!(validity.is_motion_valid(&path[0], &path[1]));
    assert!(validity.is_motion_valid(&path[1], &path[2]));
    let blended = blend_path(&path, 0.1, &validity).unwrap();
    match blended.corners() {
        [Corner::Blended { cut, attempt: 1 }] => {
            assert!((cut - 0.5 * first.cut()).abs() < 1e-12, "{cut}");
        }
        other => panic!("{other:?}"),
    }
    let traj = time_optimal_blended(&blended, &lim, &opts).unwrap();
    check("half-size blend", &traj, &blended, &lim);
    assert!(
        traj.q.iter().all(|q| disc(q)),
        "the trajectory avoids the disc"
    );
}

#[test]
fn collinear_corners_are_merged_and_reversals_rest() {
    let path = vec![
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![2.0, 0.0],
        vec![2.0, 1.0],
        vec![2.05, 0.0],
    ];
    let blended = blend_path(&path, 0.05, &free(2)).unwrap();
    assert_eq!(blended.corners()[0], Corner::Merged);
    assert!(matches!(
        blended.corners()[1],
        Corner::Blended { attempt: 0, .. }
    ));
    // (2, 1) turns by about 177°: a reversal.
    assert_eq!(blended.corners()[2], Corner::Rest(RestReason::Reversal));
    let kinds: Vec<bool> = blended
        .pieces()
        .iter()
        .map(|p| matches!(p, PathPiece::Line(_)))
        .collect();
    assert_eq!(kinds, [true, false, true, true]);
    // One line from (0, 0) through the merged waypoint to the blend.
    assert_eq!(blended.pieces()[0].start(), &[0.0, 0.0]);
    let cut = 2.0 * 0.05 / 45f64.to_radians().sin();
    assert!((blended.pieces()[0].length() - (2.0 - cut)).abs() < 1e-12);
    assert!(blended.rests_at(3) && !blended.rests_at(1) && !blended.rests_at(2));
    let lim = limits(&[1.0, 1.0], &[2.0, 2.0]);
    let traj = time_optimal_blended(&blended, &lim, &TimingOptions::default()).unwrap();
    check("merged", &traj, &blended, &lim);
    // It passes the merged waypoint without slowing down to rest.
    let i = (0..traj.len())
        .min_by(|&i, &j| dist(&traj.q[i], &path[1]).total_cmp(&dist(&traj.q[j], &path[1])))
        .unwrap();
    assert!(traj.qd[i][0] > 0.5, "{:?}", traj.qd[i]);
}

#[test]
fn bad_input_is_a_structured_error() {
    let v = free(2);
    assert_eq!(blend_path(&[], 0.1, &v), Err(PlannerError::EmptyPath));
    assert_eq!(
        blend_path(&[vec![]], 0.1, &v),
        Err(PlannerError::EmptySpace)
    );
    assert_eq!(
        blend_path(&[vec![0.0, 0.0], vec![1.0]], 0.1, &v),
        Err(PlannerError::WaypointDofMismatch {
            waypoint: 1,
            input: 1,
            required: 2
        })
    );
    assert!(matches!(
        blend_path(&[vec![0.0, 0.0], vec![1.0, f64::NAN]], 0.1, &v),
        Err(PlannerError::NonFiniteWaypoint {
            waypoint: 1,
            joint: 1,
            ..
        })
    ));
    for tol in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            blend_path(&[vec![0.0, 0.0]], tol, &v),
            Err(PlannerError::InvalidParameter {
                name: "tolerance",
                ..
            })
        ));
    }
    let path = blend_path(&staircase(3, 1.0), 0.1, &v).unwrap();
    let opts = TimingOptions::default();
    assert_eq!(
        time_optimal_blended(&path, &limits(&[1.0; 3], &[1.0; 3]), &opts),
        Err(PlannerError::DofMismatch {
            input: 2,
            required: 3
        })
    );
    assert!(matches!(
        time_optimal_blended(
            &path,
            &limits(&[1.0; 2], &[1.0; 2]),
            &TimingOptions {
                grid_per_segment: 1,
                ..opts.clone()
            }
        ),
        Err(PlannerError::InvalidParameter {
            name: "grid_per_segment",
            ..
        })
    ));
    // A single point (after removing duplicates) is a zero-duration trajectory.
    let point = blend_path(&[vec![0.5, 0.5], vec![0.5, 0.5]], 0.1, &v).unwrap();
    assert!(point.pieces().is_empty() && point.rests_at(0));
    let traj = time_optimal_blended(&point, &limits(&[1.0; 2], &[1.0; 2]), &opts).unwrap();
    assert_eq!(traj.duration_s, 0.0);
    assert_eq!(traj.q, vec![vec![0.5, 0.5]]);
}
