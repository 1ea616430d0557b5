//! The image checker as the planners' validity: a configuration is valid when the multi-camera
//! predicate says free (joint limits and the outside-the-workspace rule included), a motion
//! or a corner blend when the checker's conservative image-space motion check does. [`ImageValidity`] borrows
//! checker and scene; [`SharedImageValidity`] shares them, for holders that outlive one frame
//! (the replanner's roadmap).
//!
//! A check the checker refuses (a configuration of the wrong length, a scene from another
//! checker) answers "not valid" and keeps the first such error: [`StateValidity::failure`]
//! gives it to the planner, which reports it as an error instead of a collision.

use std::cell::RefCell;
use std::sync::{Arc, OnceLock};
use std::time::Instant;

use argus_checker::{Checker, MotionCheck, QueryScratch, Scene};

use argus_planner::{Blend, MotionValidity, StateValidity, ValidityError};

use crate::blend_piece::BlendPiece;

thread_local! {
    /// One query scratch per thread, reused across checks (no allocation per query).
    static SCRATCH: RefCell<Option<QueryScratch>> = const { RefCell::new(None) };
}

/// The first error a validity's checks met; clones share it.
type FirstError = Arc<OnceLock<ValidityError>>;

/// The image predicate over one scene.
#[derive(Clone, Debug)]
pub struct ImageValidity<'a> {
    checker: &'a Checker,
    scene: &'a Scene,
    deadline: Option<Instant>,
    failure: FirstError,
}

impl<'a> ImageValidity<'a> {
    /// Validity of configurations against `scene`.
    pub fn new(checker: &'a Checker, scene: &'a Scene) -> Self {
        ImageValidity {
            checker,
            scene,
            deadline: None,
            failure: FirstError::default(),
        }
    }

    /// Motion checks stop at `deadline`: one still undecided then is not valid (not
    /// certified), so no single check outlasts a planning time limit.
    pub fn with_deadline(mut self, deadline: Instant) -> Self {
        self.deadline = Some(deadline);
        self
    }

    /// The checker.
    pub fn checker(&self) -> &'a Checker {
        self.checker
    }

    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }
}

/// Runs `f` with this thread's query scratch, (re)built to fit `checker`; with fresh buffers
/// when this thread's are in use: a long motion check waits for its other half, and rayon may
/// run another check on the waiting thread meanwhile.
fn with_scratch<R>(checker: &Checker, f: impl FnOnce(&mut QueryScratch) -> R) -> R {
    SCRATCH.with(|cell| {
        let Ok(mut slot) = cell.try_borrow_mut() else {
            return f(&mut checker.scratch());
        };
        if !slot.as_ref().is_some_and(|s| checker.scratch_fits(s)) {
            *slot = Some(checker.scratch());
        }
        match slot.as_mut() {
            Some(s) => f(s),
            None => f(&mut checker.scratch()),
        }
    })
}

/// `verdict`'s answer; an error is "not free", kept in `failure` unless one is kept already.
fn free_or_record(verdict: argus_checker::Result<bool>, failure: &FirstError) -> bool {
    verdict.unwrap_or_else(|e| {
        // Only the first error is kept: a later one is the same fault seen again.
        let _ = failure.set(ValidityError::new(e));
        false
    })
}

/// Invalid input (wrong length, NaN, a scene of another checker) is not a valid state.
fn state_free(checker: &Checker, scene: &Scene, q: &[f64], failure: &FirstError) -> bool {
    with_scratch(checker, |s| {
        free_or_record(checker.is_free(scene, q, s), failure)
    })
}

/// `check`'s motion verdict with this thread's scratch, stopping at `deadline`; an error is
/// "not free", kept in `failure`.
fn swept_free(
    checker: &Checker,
    deadline: Option<Instant>,
    failure: &FirstError,
    check: impl FnOnce(&mut QueryScratch) -> argus_checker::Result<MotionCheck>,
) -> bool {
    with_scratch(checker, |s| {
        s.set_deadline(deadline);
        let free = free_or_record(check(s).map(|m| m.free), failure);
        s.set_deadline(None);
        free
    })
}

/// Whether the piece `[u0, u1]` of `blend` is certified free ([`Checker::check_path`]); a
/// range outside `[0, 1]` or reversed is not.
fn curve_free(
    checker: &Checker,
    scene: &Scene,
    (blend, u0, u1): (&Blend, f64, f64),
    deadline: Option<Instant>,
    failure: &FirstError,
) -> bool {
    let Some(piece) = BlendPiece::new(blend, u0, u1) else {
        return false;
    };
    swept_free(checker, deadline, failure, |s| {
        checker.check_path(scene, &piece, s)
    })
}

fn motion_free(
    checker: &Checker,
    scene: &Scene,
    (a, b): (&[f64], &[f64]),
    deadline: Option<Instant>,
    failure: &FirstError,
) -> bool {
    swept_free(checker, deadline, failure, |s| {
        checker.check_motion(scene, a, b, s)
    })
}

impl StateValidity for ImageValidity<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        state_free(self.checker, self.scene, q, &self.failure)
    }

    fn failure(&self) -> Option<ValidityError> {
        self.failure.get().cloned()
    }
}

impl MotionValidity for ImageValidity<'_> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        motion_free(
            self.checker,
            self.scene,
            (a, b),
            self.deadline,
            &self.failure,
        )
    }

    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        curve_free(
            self.checker,
            self.scene,
            (blend, u0, u1),
            self.deadline,
            &self.failure,
        )
    }
}

/// The image predicate over one scene, with checker and scene shared by reference counting.
#[derive(Clone, Debug)]
pub struct SharedImageValidity {
    checker: Arc<Checker>,
    scene: Arc<Scene>,
    failure: FirstError,
    /// Fastest speed of people, m/s, when the scene's reach is their walk over its window:
    /// [`MotionValidity::is_motion_valid_by`] then answers with the reach for its age.
    people_speed: Option<f64>,
}

impl SharedImageValidity {
    /// Validity of configurations against `scene`.
    pub fn new(checker: Arc<Checker>, scene: Arc<Scene>) -> Self {
        SharedImageValidity {
            checker,
            scene,
            failure: FirstError::default(),
            people_speed: None,
        }
    }

    /// The same, for a live scene whose reach is what people walking at `speed` (m/s) cover
    /// over its window from the scene's instant: under the θ-hull a motion over by `age`
    /// seconds after that instant is checked against the hull dilated by `speed · age` only,
    /// and an `age` whose walk exceeds the scene's reach is refused
    /// ([`MotionValidity::is_motion_valid_by`]). Under the paper's predicate, whose growth is
    /// in the pixels, such a motion is checked with the whole growth.
    pub fn with_people_speed(mut self, speed: f64) -> Self {
        self.people_speed = Some(speed);
        self
    }

    /// The checker.
    pub fn checker(&self) -> &Arc<Checker> {
        &self.checker
    }

    /// The scene.
    pub fn scene(&self) -> &Arc<Scene> {
        &self.scene
    }
}

impl StateValidity for SharedImageValidity {
    fn is_valid(&self, q: &[f64]) -> bool {
        state_free(&self.checker, &self.scene, q, &self.failure)
    }

    fn failure(&self) -> Option<ValidityError> {
        self.failure.get().cloned()
    }
}

impl MotionValidity for SharedImageValidity {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        motion_free(&self.checker, &self.scene, (a, b), None, &self.failure)
    }

    /// With a people speed ([`SharedImageValidity::with_people_speed`]) and a θ-hull: against
    /// the hull dilated by `speed · age` ([`Checker::check_motion_within`]); an age that is
    /// negative, not finite or longer than the scene's window is not valid. Without either
    /// (the paper's predicate grows its pixels, not a hull), as
    /// [`is_motion_valid`](MotionValidity::is_motion_valid), with the whole growth.
    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        let Some(speed) = self.people_speed.filter(|_| self.scene.hull().is_some()) else {
            return self.is_motion_valid(a, b);
        };
        let reach = speed * age;
        if !(age >= 0.0 && reach.is_finite() && reach <= self.scene.reach()) {
            return false;
        }
        swept_free(&self.checker, None, &self.failure, |s| {
            self.checker
                .check_motion_within(&self.scene, a, b, reach, s)
        })
    }

    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        curve_free(
            &self.checker,
            &self.scene,
            (blend, u0, u1),
            None,
            &self.failure,
        )
    }
}
