//! Time-optimal trajectory generation along joint-space paths.
//!
//! [`time_optimal`] turns a piecewise-linear path (the waypoints a planner returns) into the
//! fastest trajectory that tracks it exactly under per-joint velocity and acceleration limits
//! ([`TimingLimits`]), sampled at a fixed rate ([`Trajectory`]).
//!
//! The path is parameterised by joint-space arc length `s`, and the optimal `ṡ(s)` is found with
//! the second-order-cone program of Verscheure et al. (2009), solved by Clarabel. The direction
//! of a polyline changes abruptly at interior waypoints, so tracking it exactly requires
//! **ṡ = 0 at every interior waypoint: the robot comes to rest at each waypoint** (and at both
//! ends).
//!
//! To pass waypoints without stopping, round the corners first with
//! [`blend_path`](crate::blend::blend_path) (quadratic Bézier blends within a tolerance of the
//! polyline, each accepted by the validity) and time the resulting
//! [`BlendedPath`] with [`time_optimal_blended`]: the robot then rests only at the path ends and
//! at the corners left unblended, and moves through the blends with a continuous joint velocity.
//! With tolerance 0 the blended path is the polyline and the result is [`time_optimal`]'s. The
//! joint acceleration may jump where a blend meets a line (its `q''` goes from 0 to a constant):
//! it stays within the limits, but the jerk is unbounded, as at the switches of a bang–bang
//! profile.
//!
//! The output never exceeds the limits, on straight segments and blends alike: the solver's
//! answer is made conservative (relative margin `1e-9`) and checked interval by interval before
//! sampling, and those checks cover the continuous trajectory; see the `profile` module.
//! The [`closed_form`](mod@closed_form) module gives solver-free time-optimal durations to
//! compare against.
//!
//! ```
//! use argus_planner::{time_optimal, TimingLimits, TimingOptions};
//!
//! let limits = TimingLimits::new(vec![1.0, 1.0], vec![2.0, 2.0])?;
//! let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
//! let traj = time_optimal(&path, &limits, &TimingOptions::default())?;
//! assert_eq!(traj.q.first(), path.first());
//! assert_eq!(traj.q.last(), path.last());
//! // Each 1 rad segment: 0.5 s up to 1 rad/s, 0.5 s coasting, 0.5 s braking.
//! assert!((traj.duration_s - 3.0).abs() < 0.03);
//! # Ok::<(), argus_planner::PlannerError>(())
//! ```

pub mod closed_form;
mod limits;
pub(crate) mod path;
mod profile;
mod sample;
mod socp;

pub use limits::{TimingLimits, TimingOptions};
pub use sample::Trajectory;

use crate::blend::BlendedPath;
use crate::error::{PlannerError, Result};

/// The fastest trajectory tracking the polyline `path` within `limits`, sampled at
/// `opts.rate_hz`.
///
/// Consecutive duplicate waypoints (closer than `1e-12`) are removed. The trajectory starts at
/// `path[0]`, ends at the last waypoint, and is at rest at both ends and at every interior
/// waypoint (see the module docs). A single-point path gives a zero-duration trajectory with one
/// sample.
///
/// # Errors
///
/// [`EmptyPath`](crate::PlannerError::EmptyPath), waypoint errors
/// ([`WaypointDofMismatch`](crate::PlannerError::WaypointDofMismatch),
/// [`NonFiniteWaypoint`](crate::PlannerError::NonFiniteWaypoint)), limit errors
/// ([`DofMismatch`](crate::PlannerError::DofMismatch),
/// [`InvalidLimit`](crate::PlannerError::InvalidLimit)), option errors
/// ([`InvalidParameter`](crate::PlannerError::InvalidParameter)), and
/// [`TimingSolverFailed`](crate::PlannerError::TimingSolverFailed) if the cone program is not
/// solved.
pub fn time_optimal(
    path: &[Vec<f64>],
    limits: &TimingLimits,
    opts: &TimingOptions,
) -> Result<Trajectory> {
    time_optimal_with_stats(path, limits, opts).map(|(trajectory, _)| trajectory)
}

/// Solver statistics of one [`time_optimal_with_stats`] call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimingStats {
    /// Number of path-parameter grid points in the cone program (0 for a single-point path).
    pub grid_points: usize,
    /// Clarabel's solve time in seconds (0 for a single-point path).
    pub solve_time_s: f64,
    /// Clarabel's interior-point iterations (0 for a single-point path).
    pub iterations: u32,
    /// Whether Clarabel stopped at reduced accuracy; the output still respects the limits.
    pub reduced_accuracy: bool,
}

/// [`time_optimal`], also returning the solver's statistics.
pub fn time_optimal_with_stats(
    path: &[Vec<f64>],
    limits: &TimingLimits,
    opts: &TimingOptions,
) -> Result<(Trajectory, TimingStats)> {
    opts.validate()?;
    limits.validate(limits.dof())?;
    let poly = path::Polyline::new(path, limits.dof())?;
    if poly.segments() == 0 {
        let trajectory = sample::stationary(&poly.waypoints[0], opts.rate_hz);
        return Ok((trajectory, TimingStats::default()));
    }
    let grid = path::Grid::new(&poly, opts.grid_per_segment);
    let (profile, stats) = solve_on(&grid, limits)?;
    Ok((sample::sample(&poly, &grid, &profile, opts.rate_hz), stats))
}

/// The cone program on `grid`, its answer made provably feasible, and its statistics.
fn solve_on(grid: &path::Grid, limits: &TimingLimits) -> Result<(profile::Profile, TimingStats)> {
    let solution = socp::solve(grid, limits)?;
    let profile = profile::repair(grid, limits, &solution.b)?;
    let stats = TimingStats {
        grid_points: grid.points(),
        solve_time_s: solution.solve_time_s,
        iterations: solution.iterations,
        reduced_accuracy: solution.reduced_accuracy,
    };
    Ok((profile, stats))
}

/// The fastest trajectory along the blended path `path` within `limits`, sampled at
/// `opts.rate_hz`: [`time_optimal`] for a path whose corners may be rounded (see the module
/// docs and [`blend_path`](crate::blend::blend_path)).
///
/// The trajectory starts at `path.start()`, ends at `path.end()`, samples positions on the
/// pieces ([`Blend::point`](crate::Blend::point) on blends) and velocities `q'(s) ṡ`, and rests
/// only at the path's rests ([`BlendedPath::rests_at`]). `opts.grid_per_segment` intervals are
/// laid on every line and a quarter as many (at least 2) on every blend. A path without pieces
/// gives a zero-duration trajectory with one sample.
///
/// The time-optimal profile does not bound how long a safe stop from it would take; a live
/// loop that grows the world by a stopping time executes
/// [`TimedMotion::along`](crate::replan::TimedMotion::along) motions, which keep every stop
/// within a budget.
///
/// # Errors
///
/// [`DofMismatch`](crate::PlannerError::DofMismatch) if the path and the limits have different
/// numbers of joints, limit and option errors as [`time_optimal`], and
/// [`TimingSolverFailed`](crate::PlannerError::TimingSolverFailed) if the cone program is not
/// solved.
pub fn time_optimal_blended(
    path: &BlendedPath,
    limits: &TimingLimits,
    opts: &TimingOptions,
) -> Result<Trajectory> {
    time_optimal_blended_with_stats(path, limits, opts).map(|(trajectory, _)| trajectory)
}

/// [`time_optimal_blended`], also returning the solver's statistics.
pub fn time_optimal_blended_with_stats(
    path: &BlendedPath,
    limits: &TimingLimits,
    opts: &TimingOptions,
) -> Result<(Trajectory, TimingStats)> {
    opts.validate()?;
    limits.validate(limits.dof())?;
    if path.dof() != limits.dof() {
        return Err(PlannerError::DofMismatch {
            input: path.dof(),
            required: limits.dof(),
        });
    }
    if path.pieces().is_empty() {
        let trajectory = sample::stationary(path.start(), opts.rate_hz);
        return Ok((trajectory, TimingStats::default()));
    }
    let grid = path::Grid::blended(path, opts.grid_per_segment);
    let (profile, stats) = solve_on(&grid, limits)?;
    Ok((sample::sample(path, &grid, &profile, opts.rate_hz), stats))
}
