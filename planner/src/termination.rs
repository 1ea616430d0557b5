//! When a planner must give up: an iteration limit, a wall-clock deadline, a cancellation from
//! outside, or any of them.
//!
//! Under an **iteration limit** alone, a planner with a fixed seed does exactly the same work on
//! every run and returns identical results. Under a **time limit** or a **cancellation**, the
//! amount of work done depends on machine speed and load, so results (and even the status) can
//! differ between runs.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::status::PlannerStatus;

/// A flag that stops planning attempts from outside (OMPL's `terminate()`): another thread,
/// or the caller between steps, sets it; every [`Termination`] holding a clone of it sees it.
/// Clones share the flag.
#[derive(Debug, Clone, Default)]
pub struct CancelFlag(Arc<AtomicBool>);

impl CancelFlag {
    /// A flag not yet set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the flag: attempts watching it stop (after their minimum budget).
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Release);
    }

    /// Clears the flag, for the next attempt.
    pub fn reset(&self) {
        self.0.store(false, Ordering::Release);
    }

    /// Whether the flag is set.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Acquire)
    }
}

impl PartialEq for CancelFlag {
    /// The same flag (clones of one another), not merely the same state.
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl Eq for CancelFlag {}

/// A cancellation flag with the instant before which it is not honoured.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Cancel {
    flag: CancelFlag,
    not_before: Instant,
}

/// A planner's budget: stop after `max_iterations` iterations, at `deadline`, and/or once a
/// [`CancelFlag`] is set (but not before the attempt's minimum budget has passed).
///
/// What one iteration is depends on the planner (one sample for RRT-Connect, PRM and Lazy PRM).
/// A termination with no limit never stops on its own; planners then run until they find a
/// path (or, for PRM, until the roadmap node limit is reached).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Termination {
    max_iterations: Option<u64>,
    deadline: Option<Instant>,
    cancel: Option<Cancel>,
}

impl Termination {
    /// No limit at all (use with care: RRT-Connect never returns if no path exists).
    pub fn unbounded() -> Self {
        Self::default()
    }

    /// Stop after `n` iterations. Results are reproducible for a given seed.
    pub fn iterations(n: u64) -> Self {
        Self {
            max_iterations: Some(n),
            ..Self::default()
        }
    }

    /// Stop once `budget` of wall time has passed from now. Results depend on machine speed.
    pub fn time(budget: Duration) -> Self {
        Self::deadline(
            Instant::now()
                .checked_add(budget)
                .unwrap_or_else(far_future),
        )
    }

    /// Stop at the instant `deadline`. Results depend on machine speed.
    pub fn deadline(deadline: Instant) -> Self {
        Self {
            deadline: Some(deadline),
            ..Self::default()
        }
    }

    /// Adds (or replaces) an iteration limit.
    pub fn with_iterations(mut self, n: u64) -> Self {
        self.max_iterations = Some(n);
        self
    }

    /// Adds (or replaces) a wall-time budget counted from now.
    pub fn with_time(mut self, budget: Duration) -> Self {
        self.deadline = Some(
            Instant::now()
                .checked_add(budget)
                .unwrap_or_else(far_future),
        );
        self
    }

    /// Also stops once `flag` is set, but never before `minimum` of wall time has passed from
    /// now: an attempt keeps a minimum budget, so flags set faster than plans can be made
    /// (frame sets arriving faster than planning takes) do not starve planning.
    pub fn with_cancel(mut self, flag: CancelFlag, minimum: Duration) -> Self {
        let now = Instant::now();
        self.cancel = Some(Cancel {
            flag,
            not_before: now.checked_add(minimum).unwrap_or_else(far_future),
        });
        self
    }

    /// Whether the cancellation flag is set and honoured now (its minimum budget has passed).
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.flag.is_cancelled() && Instant::now() >= c.not_before)
    }

    /// The iteration limit, if any.
    pub fn max_iterations(&self) -> Option<u64> {
        self.max_iterations
    }

    /// The deadline, if any.
    pub fn deadline_instant(&self) -> Option<Instant> {
        self.deadline
    }

    /// `true` once `iterations` reaches the iteration limit, the deadline has passed, or the
    /// attempt is [`cancelled`](Self::cancelled).
    pub fn should_stop(&self, iterations: u64) -> bool {
        self.max_iterations.is_some_and(|m| iterations >= m)
            || self.deadline_passed()
            || self.cancelled()
    }

    /// `true` if a deadline is set and has passed (ignores the iteration limit).
    pub fn deadline_passed(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// `true` once the deadline has passed or the attempt is cancelled: the stops that do not
    /// come from the iteration count.
    pub fn interrupted(&self) -> bool {
        self.deadline_passed() || self.cancelled()
    }

    /// How a query ends that was [`interrupted`](Self::interrupted) without a path:
    /// [`PlannerStatus::Cancelled`] when the cancellation is honoured, else
    /// [`PlannerStatus::Timeout`].
    pub fn interrupted_status(&self) -> PlannerStatus {
        if self.cancelled() {
            PlannerStatus::Cancelled
        } else {
            PlannerStatus::Timeout
        }
    }

    /// How many more iterations are allowed after `iterations` (`u64::MAX` if unlimited).
    pub fn remaining_iterations(&self, iterations: u64) -> u64 {
        self.max_iterations
            .map_or(u64::MAX, |m| m.saturating_sub(iterations))
    }
}

/// An instant so far ahead it is never reached in practice (used when `now + budget` overflows).
fn far_future() -> Instant {
    let now = Instant::now();
    let mut step = Duration::from_secs(u32::MAX as u64);
    loop {
        if let Some(t) = now.checked_add(step) {
            return t;
        }
        step /= 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iteration_and_time_limits() {
        let t = Termination::iterations(3);
        assert!(!t.should_stop(2));
        assert!(t.should_stop(3));
        assert_eq!(t.remaining_iterations(1), 2);
        let t = Termination::time(Duration::ZERO);
        assert!(t.should_stop(0));
        let t = Termination::time(Duration::MAX).with_iterations(5);
        assert!(!t.should_stop(4));
        assert!(t.should_stop(5));
        assert!(!Termination::unbounded().should_stop(u64::MAX));
    }

    #[test]
    fn a_cancellation_stops_after_the_minimum_budget_only() {
        let flag = CancelFlag::new();
        let t = Termination::iterations(1000).with_cancel(flag.clone(), Duration::ZERO);
        assert!(!t.should_stop(10) && !t.cancelled());
        flag.cancel();
        assert!(t.should_stop(10) && t.cancelled());
        flag.reset();
        assert!(!t.should_stop(10));
        // Within its minimum budget a cancelled attempt goes on.
        let t = Termination::unbounded().with_cancel(flag.clone(), Duration::from_secs(3600));
        flag.cancel();
        assert!(!t.should_stop(u64::MAX - 1));
        let t = Termination::unbounded().with_cancel(flag.clone(), Duration::from_millis(20));
        assert!(!t.should_stop(0));
        std::thread::sleep(Duration::from_millis(30));
        assert!(t.should_stop(0));
        // Flags compare by identity.
        assert_eq!(flag, flag.clone());
        assert_ne!(flag, CancelFlag::new());
    }
}
