//! Time-optimal trajectory generation: limits at every sample, path following, optimality
//! against solver-free references, degenerate inputs, structured errors and CSV output.

use argus_planner::timing::closed_form;
use argus_planner::{
    PlannerError, TimingLimits, TimingOptions, Trajectory, time_optimal, time_optimal_with_stats,
};

/// A named test path with its limits.
struct Case {
    name: &'static str,
    path: Vec<Vec<f64>>,
    limits: TimingLimits,
}

fn limits(v: &[f64], a: &[f64]) -> TimingLimits {
    TimingLimits::new(v.to_vec(), a.to_vec()).expect("test limits are valid")
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "2-D short segments (never reach vmax)",
            path: vec![
                vec![0.0, 0.0],
                vec![0.1, 0.0],
                vec![0.1, 0.1],
                vec![0.05, 0.15],
            ],
            limits: limits(&[2.0, 2.0], &[1.0, 1.0]),
        },
        Case {
            name: "2-D long segments (reach vmax)",
            path: vec![
                vec![0.0, 0.0],
                vec![3.0, 0.0],
                vec![3.0, -2.0],
                vec![0.0, 0.0],
            ],
            limits: limits(&[0.5, 0.8], &[2.0, 1.5]),
        },
        Case {
            name: "2-D joint-dominated diagonal",
            path: vec![vec![0.0, 0.0], vec![1.0, 1.0]],
            limits: limits(&[1.0, 0.2], &[3.0, 0.5]),
        },
        Case {
            name: "6-D mixed with a duplicate waypoint",
            path: vec![
                vec![0.0; 6],
                vec![0.5, -0.3, 0.8, 0.0, 0.2, -1.0],
                vec![1.2, 0.4, 0.1, -0.6, 0.2, 0.5],
                vec![1.2, 0.4, 0.1, -0.6, 0.2, 0.5],
                vec![-0.4, 1.0, 0.3, 0.9, -0.8, 0.0],
            ],
            limits: limits(
                &[2.0, 1.5, 2.5, 3.0, 3.0, 3.5],
                &[5.0, 4.0, 6.0, 8.0, 8.0, 10.0],
            ),
        },
        Case {
            name: "6-D tiny and long segments",
            path: vec![
                vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                vec![0.1005, 0.2, 0.3, 0.4, 0.5, 0.601],
                vec![-2.5, 1.8, -1.0, 2.0, -3.0, 3.1],
            ],
            limits: limits(
                &[1.0, 1.0, 1.2, 2.0, 2.0, 2.5],
                &[2.0, 2.0, 2.5, 4.0, 4.0, 5.0],
            ),
        },
    ]
}

/// Distance from `q` to the closest point of the polyline `path`.
fn distance_to_polyline(q: &[f64], path: &[Vec<f64>]) -> f64 {
    let dist = argus_planner::space::euclidean;
    if path.len() == 1 {
        return dist(q, &path[0]);
    }
    path.windows(2)
        .map(|w| {
            let d: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| b - a).collect();
            let dd: f64 = d.iter().map(|x| x * x).sum();
            let t = if dd > 0.0 {
                let dot: f64 = q
                    .iter()
                    .zip(&w[0])
                    .zip(&d)
                    .map(|((q, a), d)| (q - a) * d)
                    .sum();
                (dot / dd).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p: Vec<f64> = w[0].iter().zip(&d).map(|(a, d)| a + t * d).collect();
            dist(q, &p)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Checks every sample of `traj` against `limits` and the path.
///
/// Velocities are compared exactly. Accelerations are finite differences of the sampled
/// velocities. The true `q̇_j(t)` is continuous and piecewise linear with slopes bounded by
/// `amax_j (1 − 1e-9)`, so its exact difference quotient over any sample gap obeys the bound;
/// the tolerance covers floating-point error only:
/// * each `q̇_j` sample carries an absolute error of at most `c·ε·(vmax_j + amax_j·T)` (a few
///   roundings of `ṡ_k + a_k τ`, with `τ` computed from times up to `T`); `c = 8`;
/// * the gap `t_{i+1} − t_i` carries an absolute error of at most `2ε·t_{i+1}`.
///
/// Hence `|fd_j| ≤ amax_j + (2c·ε(vmax_j + amax_j T) + 2ε t_{i+1} amax_j) / Δt`.
fn check(traj: &Trajectory, case: &Case) {
    let eps = f64::EPSILON;
    let (vmax, amax) = (&case.limits.velocity, &case.limits.acceleration);
    let n = traj.len();
    assert!(n >= 2, "{}: too few samples", case.name);
    assert_eq!(traj.q.len(), n);
    assert_eq!(traj.qd.len(), n);
    assert_eq!(traj.t[0], 0.0);
    assert_eq!(traj.t[n - 1], traj.duration_s);
    assert_eq!(traj.q[0], case.path[0], "{}: start", case.name);
    assert_eq!(
        traj.q[n - 1],
        *case.path.last().unwrap(),
        "{}: end",
        case.name
    );
    assert!(traj.qd[0].iter().chain(&traj.qd[n - 1]).all(|v| *v == 0.0));
    let period = 1.0 / traj.rate_hz;
    let big_t = traj.duration_s;
    for i in 0..n {
        let (q, qd) = (&traj.q[i], &traj.qd[i]);
        for j in 0..q.len() {
            assert!(
                qd[j].abs() <= vmax[j],
                "{}: sample {i} joint {j} speed {} > {}",
                case.name,
                qd[j].abs(),
                vmax[j]
            );
        }
        let off = distance_to_polyline(q, &case.path);
        assert!(
            off <= 1e-6,
            "{}: sample {i} is {off} off the path",
            case.name
        );
        if i + 1 == n {
            break;
        }
        let dt = traj.t[i + 1] - traj.t[i];
        assert!(
            dt > 0.0 && dt <= period * (1.0 + 1e-5),
            "{}: gap {dt}",
            case.name
        );
        if i + 2 < n {
            assert!((dt - period).abs() <= 4.0 * eps * traj.t[i + 1].max(1.0));
        }
        for j in 0..q.len() {
            let fd = (traj.qd[i + 1][j] - qd[j]) / dt;
            let tol = (16.0 * eps * (vmax[j] + amax[j] * big_t)
                + 2.0 * eps * traj.t[i + 1] * amax[j])
                / dt;
            assert!(
                fd.abs() <= amax[j] + tol,
                "{}: gap {i} joint {j} acceleration {} > {} + {tol}",
                case.name,
                fd.abs(),
                amax[j]
            );
            // q̇ is the derivative of q: the trapezoid rule on a function whose slope is
            // bounded by amax_j errs by at most amax_j Δt² / 4.
            let dq = traj.q[i + 1][j] - q[j];
            let trapezoid = 0.5 * (qd[j] + traj.qd[i + 1][j]) * dt;
            assert!(
                (dq - trapezoid).abs() <= amax[j] * dt * dt / 4.0 + 1e-12,
                "{}: gap {i} joint {j} moved {dq}, velocities integrate to {trapezoid}",
                case.name
            );
        }
    }
}

#[test]
fn limits_path_and_optimality_on_fixed_paths() {
    let opts = TimingOptions::default();
    for case in cases() {
        let (traj, stats) =
            time_optimal_with_stats(&case.path, &case.limits, &opts).expect("timing succeeds");
        check(&traj, &case);
        let closed = closed_form::closed_form_duration(&case.path, &case.limits).unwrap();
        let numerical = closed_form::numerical_duration(&case.path, &case.limits, 200_000).unwrap();
        let ref_err = (numerical - closed).abs() / closed;
        let err = (traj.duration_s - numerical) / numerical;
        eprintln!(
            "{}: T = {:.6} s, numerical ref {:.6} s ({:+.4}%), closed form {:.6} s \
             (ref {:.2e} rel), {} grid points, {} iterations{}, solve {:.2} ms, {} samples",
            case.name,
            traj.duration_s,
            numerical,
            100.0 * err,
            closed,
            ref_err,
            stats.grid_points,
            stats.iterations,
            if stats.reduced_accuracy {
                " (reduced accuracy)"
            } else {
                ""
            },
            1e3 * stats.solve_time_s,
            traj.len()
        );
        assert!(ref_err <= 1e-3, "{}: reference off by {ref_err}", case.name);
        assert!(err.abs() <= 0.02, "{}: duration off by {err}", case.name);
        // The optimum under the limits cannot beat the true optimum (up to the margin).
        assert!(traj.duration_s >= closed * (1.0 - 1e-6), "{}", case.name);
    }
}

#[test]
fn finer_grid_and_other_rates() {
    let case = &cases()[1];
    for (rate_hz, grid_per_segment) in [(500.0, 400), (30.0, 10), (125.0, 2)] {
        let opts = TimingOptions {
            rate_hz,
            grid_per_segment,
        };
        let traj = time_optimal(&case.path, &case.limits, &opts).unwrap();
        check(&traj, case);
        let closed = closed_form::closed_form_duration(&case.path, &case.limits).unwrap();
        assert!(traj.duration_s >= closed * (1.0 - 1e-6));
        if grid_per_segment >= 400 {
            assert!((traj.duration_s - closed) / closed <= 0.005);
        }
    }
}

#[test]
fn single_point_and_duplicate_paths() {
    let lim = limits(&[1.0, 1.0], &[1.0, 1.0]);
    for path in [vec![vec![0.3, -0.2]], vec![vec![0.3, -0.2]; 4]] {
        let traj = time_optimal(&path, &lim, &TimingOptions::default()).unwrap();
        assert_eq!(traj.duration_s, 0.0);
        assert_eq!(traj.t, vec![0.0]);
        assert_eq!(traj.q, vec![vec![0.3, -0.2]]);
        assert_eq!(traj.qd, vec![vec![0.0, 0.0]]);
    }
    let dup = vec![
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![1.0, 0.0],
    ];
    let traj = time_optimal(&dup, &lim, &TimingOptions::default()).unwrap();
    let single = time_optimal(&dup[1..3], &lim, &TimingOptions::default()).unwrap();
    assert_eq!(traj, single);
    // 1 rad at 1 rad/s², never reaching 1 rad/s: 2 s.
    assert!((traj.duration_s - 2.0).abs() < 1e-3, "{}", traj.duration_s);
}

#[test]
fn structured_errors() {
    let opts = TimingOptions::default();
    let lim = limits(&[1.0, 1.0], &[1.0, 1.0]);
    let path = vec![vec![0.0, 0.0], vec![1.0, 0.0]];
    assert_eq!(
        TimingLimits::new(vec![1.0, 0.0], vec![1.0, 1.0]),
        Err(PlannerError::InvalidLimit {
            joint: 1,
            kind: "velocity",
            value: 0.0
        })
    );
    let bad = TimingLimits {
        velocity: vec![1.0, 1.0],
        acceleration: vec![f64::NAN, 1.0],
    };
    assert!(matches!(
        time_optimal(&path, &bad, &opts),
        Err(PlannerError::InvalidLimit { joint: 0, kind: "acceleration", value }) if value.is_nan()
    ));
    for value in [-1.0, f64::INFINITY] {
        let bad = TimingLimits {
            velocity: vec![1.0, value],
            acceleration: vec![1.0, 1.0],
        };
        assert_eq!(
            time_optimal(&path, &bad, &opts),
            Err(PlannerError::InvalidLimit {
                joint: 1,
                kind: "velocity",
                value
            })
        );
    }
    assert_eq!(
        TimingLimits::new(vec![1.0, 1.0], vec![1.0]),
        Err(PlannerError::DofMismatch {
            input: 1,
            required: 2
        })
    );
    assert_eq!(
        time_optimal(&[vec![0.0, 0.0], vec![1.0, 0.0, 0.0]], &lim, &opts),
        Err(PlannerError::WaypointDofMismatch {
            waypoint: 1,
            input: 3,
            required: 2
        })
    );
    assert!(matches!(
        time_optimal(&[vec![0.0, 0.0], vec![1.0, f64::NAN]], &lim, &opts),
        Err(PlannerError::NonFiniteWaypoint { waypoint: 1, joint: 1, value }) if value.is_nan()
    ));
    assert_eq!(time_optimal(&[], &lim, &opts), Err(PlannerError::EmptyPath));
    for (rate_hz, grid_per_segment, name) in [
        (0.0, 100, "rate_hz"),
        (f64::NAN, 100, "rate_hz"),
        (125.0, 1, "grid_per_segment"),
    ] {
        let opts = TimingOptions {
            rate_hz,
            grid_per_segment,
        };
        assert!(matches!(
            time_optimal(&path, &lim, &opts),
            Err(PlannerError::InvalidParameter { name: n, .. }) if n == name
        ));
    }
    assert!(matches!(
        closed_form::closed_form_duration(&[vec![f64::INFINITY, 0.0]], &lim),
        Err(PlannerError::NonFiniteWaypoint {
            waypoint: 0,
            joint: 0,
            ..
        })
    ));
}

#[test]
fn csv_has_header_and_one_line_per_sample() {
    let lim = limits(&[1.0, 2.0], &[3.0, 4.0]);
    let path = vec![vec![0.0, 0.0], vec![0.5, 0.25]];
    let traj = time_optimal(&path, &lim, &TimingOptions::default()).unwrap();
    let csv = traj.to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "t,q0,q1,qd0,qd1");
    assert_eq!(lines.len(), traj.len() + 1);
    assert_eq!(lines[1], "0,0,0,0,0");
    for (line, ((t, q), qd)) in lines[1..]
        .iter()
        .zip(traj.t.iter().zip(&traj.q).zip(&traj.qd))
    {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(values.len(), 5);
        assert_eq!(values[0], *t);
        assert_eq!(&values[1..3], q.as_slice());
        assert_eq!(&values[3..], qd.as_slice());
    }
    let named = traj.to_csv_named(&["shoulder", "elbow"]).unwrap();
    assert!(named.starts_with("t,q_shoulder,q_elbow,qd_shoulder,qd_elbow\n"));
    assert_eq!(named.lines().count(), traj.len() + 1);
    assert_eq!(
        traj.to_csv_named(&["only"]),
        Err(PlannerError::DofMismatch {
            input: 1,
            required: 2
        })
    );
}

#[test]
fn badly_scaled_limits_and_segments() {
    let opts = TimingOptions {
        rate_hz: 20.0,
        ..TimingOptions::default()
    };
    for (v, a, scale) in [
        (1e-3, 1e3, 1.0),
        (50.0, 0.01, 1.0),
        (1.0, 1.0, 1e-4),
        (1.0, 1.0, 100.0),
    ] {
        let path: Vec<Vec<f64>> = (0..12)
            .map(|k| {
                let x = k as f64;
                vec![
                    scale * (0.3 * x).sin(),
                    scale * (0.17 * x).cos(),
                    scale * 0.01 * x,
                ]
            })
            .collect();
        let case = Case {
            name: "badly scaled",
            path,
            limits: limits(&[v, v, v], &[a, a, a]),
        };
        let (traj, stats) = time_optimal_with_stats(&case.path, &case.limits, &opts).unwrap();
        check(&traj, &case);
        let closed = closed_form::closed_form_duration(&case.path, &case.limits).unwrap();
        let err = traj.duration_s / closed - 1.0;
        eprintln!(
            "vmax {v}, amax {a}, path scale {scale}: T = {} s, closed form {closed} s ({:+.4}%), \
             {} iterations",
            traj.duration_s,
            100.0 * err,
            stats.iterations
        );
        assert!((-1e-6..=0.02).contains(&err), "{v} {a} {scale}: {err}");
        assert!(!stats.reduced_accuracy);
    }
}
