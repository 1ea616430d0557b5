//! Validity checking seen by the planners: a state predicate, a motion predicate, the discrete
//! (bisection) motion validator built on a state predicate, and a call-counting wrapper.
//!
//! The traits are used through generics, never `dyn`, so the hot path is monomorphised.
//! Checks take `&self`; planners that parallelise (PRM, Lazy PRM roadmap construction) also
//! require the checker to be [`Sync`].

use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::curve::Blend;
use crate::error::{PlannerError, Result, ValidityError, require_positive as positive};
use crate::space::JointSpace;

/// Whether a single configuration is free (collision-free and otherwise admissible).
pub trait StateValidity {
    /// `true` if configuration `q` is valid. `q` has the joint space's length.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// The first error this validity met in any of its checks, state or motion (a checker
    /// that refused its input answers "not valid" and keeps the error here). Planners and
    /// [`PlanSetup`](crate::PlanSetup) report it as [`PlannerError::Validity`], so a broken
    /// check is never taken for a collision. None by default.
    fn failure(&self) -> Option<ValidityError> {
        None
    }
}

/// Whether the straight joint-space motion between two configurations is free.
pub trait MotionValidity {
    /// `true` if every configuration on the segment from `a` to `b`, end points included, is
    /// valid (up to the implementation's resolution).
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool;

    /// `true` if every configuration of `blend` for `u ∈ [u0, u1]` (`0 ≤ u0 ≤ u1 ≤ 1`) is
    /// valid (up to the implementation's resolution). A conservative check bounds each piece
    /// of the curve by every joint's total variation along it ([`Blend::variation`]), never by
    /// the chord between its ends.
    ///
    /// The default refuses every curve, so a validity that does not implement it keeps
    /// trajectories that rest at every waypoint.
    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        let _ = (blend, u0, u1);
        false
    }

    /// `true` if the straight motion from `a` to `b` is free of the world as it can be at
    /// every instant up to `age` seconds after the instant the world describes, for a robot
    /// that is at rest again by then. A world grown for motion between frames over a longer
    /// window may answer with the growth for `age` only, and must refuse an `age` longer than
    /// its window. The default answers with the whole growth, [`is_motion_valid`]: never less
    /// conservative for an `age` within the window, and for a longer one it still refuses
    /// every motion from a configuration the world refuses, the only motions the replanner
    /// asks about (a creep starts where the robot's rest is refused).
    ///
    /// [`is_motion_valid`]: MotionValidity::is_motion_valid
    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        let _ = age;
        self.is_motion_valid(a, b)
    }
}

/// Everything a planner needs: state and motion validity together (blanket-implemented).
pub trait Validity: StateValidity + MotionValidity {}

impl<T: StateValidity + MotionValidity + ?Sized> Validity for T {}

impl<T: StateValidity + ?Sized> StateValidity for &T {
    fn is_valid(&self, q: &[f64]) -> bool {
        (**self).is_valid(q)
    }

    fn failure(&self) -> Option<ValidityError> {
        (**self).failure()
    }
}

impl<T: MotionValidity + ?Sized> MotionValidity for &T {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        (**self).is_motion_valid(a, b)
    }

    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        (**self).is_curve_valid(blend, u0, u1)
    }

    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        (**self).is_motion_valid_by(a, b, age)
    }
}

impl<T: StateValidity + ?Sized> StateValidity for std::sync::Arc<T> {
    fn is_valid(&self, q: &[f64]) -> bool {
        (**self).is_valid(q)
    }

    fn failure(&self) -> Option<ValidityError> {
        (**self).failure()
    }
}

impl<T: MotionValidity + ?Sized> MotionValidity for std::sync::Arc<T> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        (**self).is_motion_valid(a, b)
    }

    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        (**self).is_curve_valid(blend, u0, u1)
    }

    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        (**self).is_motion_valid_by(a, b, age)
    }
}

/// Adapts a closure `Fn(&[f64]) -> bool` into a [`StateValidity`].
#[derive(Debug, Clone, Copy)]
pub struct FnValidity<F>(pub F);

impl<F: Fn(&[f64]) -> bool> StateValidity for FnValidity<F> {
    fn is_valid(&self, q: &[f64]) -> bool {
        (self.0)(q)
    }
}

/// A motion validator that samples the segment at a fixed joint-space resolution.
///
/// Order of checks follows OMPL's `DiscreteMotionValidator`: the end point `b` first (the most
/// likely to fail when extending a tree), then the start `a`, then the interior points in
/// bisection order (midpoint first, then the quarter points, ...), so that a collision in the
/// middle of a segment is found after few checks. A segment of length `d` is split into
/// `ceil(d / resolution)` pieces, so consecutive checked states are at most `resolution` apart.
#[derive(Debug, Clone)]
pub struct DiscreteMotion<S> {
    space: JointSpace,
    state: S,
    resolution: f64,
}

impl<S: StateValidity> DiscreteMotion<S> {
    /// Wraps state validity `state`; `resolution` is the largest joint-space distance between
    /// two consecutive checked states (finite, positive).
    pub fn new(space: JointSpace, state: S, resolution: f64) -> Result<Self> {
        let resolution = positive("resolution", resolution)?;
        Ok(Self {
            space,
            state,
            resolution,
        })
    }

    /// The wrapped state validity.
    pub fn state(&self) -> &S {
        &self.state
    }

    /// Mutable access to the wrapped state validity (e.g. to load new camera frames).
    pub fn state_mut(&mut self) -> &mut S {
        &mut self.state
    }

    /// The checking resolution in joint-space distance.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The joint space used for distances and interpolation.
    pub fn space(&self) -> &JointSpace {
        &self.space
    }
}

impl<S: StateValidity> StateValidity for DiscreteMotion<S> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.state.is_valid(q)
    }

    fn failure(&self) -> Option<ValidityError> {
        self.state.failure()
    }
}

impl<S: StateValidity> MotionValidity for DiscreteMotion<S> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        if !self.state.is_valid(b) || !self.state.is_valid(a) {
            return false;
        }
        let d = self.space.distance(a, b);
        // Number of pieces; at least 1. Guard against absurd counts from huge distances.
        let pieces = (d / self.resolution).ceil();
        if !(pieces.is_finite() && pieces > 1.0) {
            return pieces.is_finite();
        }
        let mut q = vec![0.0; a.len()];
        bisection(pieces, |f| {
            self.space.interpolate(a, b, f, &mut q);
            self.state.is_valid(&q)
        })
    }

    /// Samples `u` so that consecutive checked states are at most `resolution` apart along
    /// the curve (`|dq/du| ≤ 2·max(|w − p0|, |p2 − w|)` in the space's metric, and a chord is
    /// never longer than its arc): the ends first, then bisection order. Like the segments,
    /// not conservative between samples.
    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        if !(0.0 <= u0 && u0 <= u1 && u1 <= 1.0) || blend.dof() != self.space.dof() {
            return false;
        }
        let mut q = vec![0.0; blend.dof()];
        for u in [u1, u0] {
            blend.point(u, &mut q);
            if !self.state.is_valid(&q) {
                return false;
            }
        }
        let speed = 2.0
            * self
                .space
                .distance(blend.start(), blend.corner_point())
                .max(self.space.distance(blend.corner_point(), blend.end()));
        let pieces = (speed * (u1 - u0) / self.resolution).ceil();
        if !(pieces.is_finite() && pieces > 1.0) {
            return pieces.is_finite();
        }
        bisection(pieces, |f| {
            blend.point(u0 + (u1 - u0) * f, &mut q);
            self.state.is_valid(&q)
        })
    }
}

/// The interior points `k / n` of `n = pieces` equal pieces (`pieces > 1`, at most `u32::MAX`
/// taken) in bisection order (midpoint first, then the quarter points, ...), each given to
/// `valid` as its fraction: `false` at the first refused one.
fn bisection(pieces: f64, mut valid: impl FnMut(f64) -> bool) -> bool {
    let n = pieces.min(u32::MAX as f64) as u64;
    let mut queue = VecDeque::new();
    queue.push_back((0u64, n));
    while let Some((lo, hi)) = queue.pop_front() {
        if hi - lo < 2 {
            continue;
        }
        let mid = lo + (hi - lo) / 2;
        if !valid(mid as f64 / n as f64) {
            return false;
        }
        queue.push_back((lo, mid));
        queue.push_back((mid, hi));
    }
    true
}

/// Wraps a checker and counts the state and motion checks made through it (thread-safe).
///
/// Wrap the *state* checker inside a [`DiscreteMotion`] to count individual state checks, or
/// wrap the [`DiscreteMotion`] to count whole motion checks (or both).
#[derive(Debug, Default)]
pub struct Counted<V> {
    inner: V,
    states: AtomicU64,
    motions: AtomicU64,
}

impl<V> Counted<V> {
    /// Wraps `inner` with both counters at zero.
    pub fn new(inner: V) -> Self {
        Self {
            inner,
            states: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        }
    }

    /// Number of [`StateValidity::is_valid`] calls made through this wrapper.
    pub fn state_checks(&self) -> u64 {
        self.states.load(Ordering::Relaxed)
    }

    /// Number of [`MotionValidity::is_motion_valid`] calls made through this wrapper.
    pub fn motion_checks(&self) -> u64 {
        self.motions.load(Ordering::Relaxed)
    }

    /// Sets both counters back to zero.
    pub fn reset(&self) {
        self.states.store(0, Ordering::Relaxed);
        self.motions.store(0, Ordering::Relaxed);
    }

    /// The wrapped checker.
    pub fn inner(&self) -> &V {
        &self.inner
    }

    /// Mutable access to the wrapped checker.
    pub fn inner_mut(&mut self) -> &mut V {
        &mut self.inner
    }

    /// Unwraps the checker, dropping the counters.
    pub fn into_inner(self) -> V {
        self.inner
    }
}

impl<V: StateValidity> StateValidity for Counted<V> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.states.fetch_add(1, Ordering::Relaxed);
        self.inner.is_valid(q)
    }

    fn failure(&self) -> Option<ValidityError> {
        self.inner.failure()
    }
}

impl<V: MotionValidity> MotionValidity for Counted<V> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        self.inner.is_motion_valid(a, b)
    }

    /// Counted as a motion check.
    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        self.inner.is_curve_valid(blend, u0, u1)
    }
    /// Counted as a motion check.
    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        self.inner.is_motion_valid_by(a, b, age)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> JointSpace {
        JointSpace::uniform(1, -10.0, 10.0).unwrap()
    }

    #[test]
    fn bisection_checks_expected_states() {
        let counted = Counted::new(FnValidity(|q: &[f64]| q[0].abs() > 0.05 || q[0] < -1.0));
        let m = DiscreteMotion::new(space(), &counted, 0.1).unwrap();
        // Free segment from 1 to 2: 10 pieces -> 2 end points + 9 interior states.
        assert!(m.is_motion_valid(&[1.0], &[2.0]));
        assert_eq!(counted.state_checks(), 11);
        counted.reset();
        // Segment -0.5..0.5 passes through the obstacle at 0: the midpoint is checked first.
        assert!(!m.is_motion_valid(&[-0.5], &[0.5]));
        assert_eq!(counted.state_checks(), 3);
    }

    #[test]
    fn end_point_failure_short_circuits() {
        let counted = Counted::new(FnValidity(|q: &[f64]| q[0] < 5.0));
        let m = Counted::new(DiscreteMotion::new(space(), &counted, 0.1).unwrap());
        assert!(!m.is_motion_valid(&[0.0], &[6.0]));
        assert_eq!(counted.state_checks(), 1);
        assert_eq!(m.motion_checks(), 1);
        assert!(DiscreteMotion::new(space(), &counted, 0.0).is_err());
    }

    #[test]
    fn curves_are_sampled_along_the_curve_and_refused_by_default() {
        // Joint 1 goes 0 → 0.5 → 0 over the blend: an obstacle near its peak is on the
        // curve, though not on the chord between its ends.
        let space = JointSpace::uniform(2, -10.0, 10.0).unwrap();
        let blend = Blend::corner(&[0.0, 0.0], &[1.0, 1.0], &[2.0, 0.0], 2f64.sqrt()).unwrap();
        let blocked = FnValidity(|q: &[f64]| q[1] < 0.45);
        let m = DiscreteMotion::new(space.clone(), blocked, 0.01).unwrap();
        assert!(
            m.is_motion_valid(blend.start(), blend.end()),
            "the chord is free"
        );
        assert!(!m.is_curve_valid(&blend, 0.0, 1.0));
        assert!(m.is_curve_valid(&blend, 0.0, 0.2), "the part below 0.45");
        let counted = Counted::new(FnValidity(|q: &[f64]| q[1] < 0.55));
        let m = DiscreteMotion::new(space.clone(), &counted, 0.01).unwrap();
        assert!(m.is_curve_valid(&blend, 0.0, 1.0));
        // The arc is about 2.3 long: at least 230 states, at most 2·√2·2/0.01 + 1.
        let states = counted.state_checks();
        assert!((230..=567).contains(&states), "{states}");
        // A motion validity without a curve check refuses every curve.
        struct LinesOnly;
        impl MotionValidity for LinesOnly {
            fn is_motion_valid(&self, _: &[f64], _: &[f64]) -> bool {
                true
            }
        }
        assert!(!LinesOnly.is_curve_valid(&blend, 0.0, 1.0));
        assert!(!And(LinesOnly, &m).is_curve_valid(&blend, 0.0, 1.0));
        assert!(!m.is_curve_valid(&blend, 0.6, 0.4), "a reversed range");
    }
}

/// Both checkers must accept: `And(a, b)` is valid when `a` and `b` are, checked in that
/// order, so put first the side that rejects most cheaply per call. (In a camera cell the image
/// predicate goes first: on the default cell it rejects about half the motions RRT-Connect
/// tries, at about a millisecond each, while exact known geometry rejects one in twenty and its
/// sweep of a motion that passes costs more than that.) Motions are checked by each side's own
/// [`MotionValidity`], e.g. one side's conservative sweep and a [`DiscreteMotion`] around the
/// other.
#[derive(Debug, Clone, Copy, Default)]
pub struct And<A, B>(pub A, pub B);

impl<A: StateValidity, B: StateValidity> StateValidity for And<A, B> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.0.is_valid(q) && self.1.is_valid(q)
    }

    fn failure(&self) -> Option<ValidityError> {
        self.0.failure().or_else(|| self.1.failure())
    }
}

/// `Err` with `validity`'s first error, if it met one: what a planner returns instead of a
/// status that a broken check would have decided.
///
/// # Errors
///
/// [`PlannerError::Validity`] carrying [`StateValidity::failure`].
pub fn check_failure<V: StateValidity + ?Sized>(validity: &V) -> Result<()> {
    match validity.failure() {
        Some(e) => Err(PlannerError::Validity(e)),
        None => Ok(()),
    }
}

impl<A: MotionValidity, B: MotionValidity> MotionValidity for And<A, B> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.0.is_motion_valid(a, b) && self.1.is_motion_valid(a, b)
    }

    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        self.0.is_curve_valid(blend, u0, u1) && self.1.is_curve_valid(blend, u0, u1)
    }

    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        self.0.is_motion_valid_by(a, b, age) && self.1.is_motion_valid_by(a, b, age)
    }
}
