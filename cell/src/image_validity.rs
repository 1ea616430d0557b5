//! The image checker as the planners' validity: a configuration is valid when the multi-camera
//! predicate says free (joint limits and the outside-the-workspace rule included), a motion
//! when the checker's conservative image-space motion check does. [`ImageValidity`] borrows
//! checker and scene; [`SharedImageValidity`] shares them, for holders that outlive one frame
//! (the replanner's roadmap).

use std::cell::RefCell;
use std::sync::Arc;
use std::time::Instant;

use argus_checker::{Checker, QueryScratch, Scene};

use argus_planner::{MotionValidity, StateValidity};

thread_local! {
    /// One query scratch per thread, reused across checks (no allocation per query).
    static SCRATCH: RefCell<Option<QueryScratch>> = const { RefCell::new(None) };
}

/// The image predicate over one scene.
#[derive(Clone, Copy, Debug)]
pub struct ImageValidity<'a> {
    checker: &'a Checker,
    scene: &'a Scene,
    deadline: Option<Instant>,
}

impl<'a> ImageValidity<'a> {
    /// Validity of configurations against `scene`.
    pub fn new(checker: &'a Checker, scene: &'a Scene) -> Self {
        ImageValidity {
            checker,
            scene,
            deadline: None,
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

/// Runs `f` with this thread's query scratch, (re)built to fit `checker`.
fn with_scratch<R>(checker: &Checker, f: impl FnOnce(&mut QueryScratch) -> R) -> R {
    SCRATCH.with(|cell| {
        let mut slot = cell.borrow_mut();
        if !slot.as_ref().is_some_and(|s| checker.scratch_fits(s)) {
            *slot = Some(checker.scratch());
        }
        match slot.as_mut() {
            Some(s) => f(s),
            None => f(&mut checker.scratch()),
        }
    })
}

/// Invalid input (wrong length, NaN, outside limits) is not a valid state.
fn state_free(checker: &Checker, scene: &Scene, q: &[f64]) -> bool {
    with_scratch(checker, |s| checker.is_free(scene, q, s).unwrap_or(false))
}

fn motion_free(
    checker: &Checker,
    scene: &Scene,
    a: &[f64],
    b: &[f64],
    deadline: Option<Instant>,
) -> bool {
    with_scratch(checker, |s| {
        s.set_deadline(deadline);
        let free = checker
            .check_motion(scene, a, b, s)
            .map(|m| m.free)
            .unwrap_or(false);
        s.set_deadline(None);
        free
    })
}

impl StateValidity for ImageValidity<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        state_free(self.checker, self.scene, q)
    }
}

impl MotionValidity for ImageValidity<'_> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        motion_free(self.checker, self.scene, a, b, self.deadline)
    }
}

/// The image predicate over one scene, with checker and scene shared by reference counting.
#[derive(Clone, Debug)]
pub struct SharedImageValidity {
    checker: Arc<Checker>,
    scene: Arc<Scene>,
}

impl SharedImageValidity {
    /// Validity of configurations against `scene`.
    pub fn new(checker: Arc<Checker>, scene: Arc<Scene>) -> Self {
        SharedImageValidity { checker, scene }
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
        state_free(&self.checker, &self.scene, q)
    }
}

impl MotionValidity for SharedImageValidity {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        motion_free(&self.checker, &self.scene, a, b, None)
    }
}
