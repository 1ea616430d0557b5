//! When a planner must give up: an iteration limit, a wall-clock deadline, or both.
//!
//! Under an **iteration limit** alone, a planner with a fixed seed does exactly the same work on
//! every run and returns identical results. Under a **time limit**, the amount of work done
//! depends on machine speed and load, so results (and even the status) can differ between runs.

use std::time::{Duration, Instant};

/// A planner's budget: stop after `max_iterations` iterations and/or at `deadline`.
///
/// What one iteration is depends on the planner (one sample for RRT-Connect, PRM and Lazy PRM).
/// A termination with neither limit never stops on its own; planners then run until they find a
/// path (or, for PRM, until the roadmap node limit is reached).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Termination {
    max_iterations: Option<u64>,
    deadline: Option<Instant>,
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
            deadline: None,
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
            max_iterations: None,
            deadline: Some(deadline),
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

    /// The iteration limit, if any.
    pub fn max_iterations(&self) -> Option<u64> {
        self.max_iterations
    }

    /// The deadline, if any.
    pub fn deadline_instant(&self) -> Option<Instant> {
        self.deadline
    }

    /// `true` once `iterations` reaches the iteration limit or the deadline has passed.
    pub fn should_stop(&self, iterations: u64) -> bool {
        self.max_iterations.is_some_and(|m| iterations >= m) || self.deadline_passed()
    }

    /// `true` if a deadline is set and has passed (ignores the iteration limit).
    pub fn deadline_passed(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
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
}
