//! The image checker as the planners' validity: a configuration is valid when the multi-camera
//! predicate says free (joint limits and the outside-the-workspace rule included), a motion
//! when the checker's conservative image-space motion check does.

use std::cell::RefCell;

use argus_checker::{Checker, QueryScratch, Scene};

use crate::validity::{MotionValidity, StateValidity};

thread_local! {
    /// One query scratch per thread, reused across checks (no allocation per query).
    static SCRATCH: RefCell<Option<QueryScratch>> = const { RefCell::new(None) };
}

/// The image predicate over one scene.
#[derive(Clone, Copy, Debug)]
pub struct ImageValidity<'a> {
    checker: &'a Checker,
    scene: &'a Scene,
}

impl<'a> ImageValidity<'a> {
    /// Validity of configurations against `scene`.
    pub fn new(checker: &'a Checker, scene: &'a Scene) -> Self {
        ImageValidity { checker, scene }
    }

    /// The checker.
    pub fn checker(&self) -> &'a Checker {
        self.checker
    }

    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    fn with_scratch<R>(&self, f: impl FnOnce(&mut QueryScratch) -> R) -> R {
        SCRATCH.with(|cell| {
            let mut slot = cell.borrow_mut();
            if !slot.as_ref().is_some_and(|s| self.checker.scratch_fits(s)) {
                *slot = Some(self.checker.scratch());
            }
            match slot.as_mut() {
                Some(s) => f(s),
                None => f(&mut self.checker.scratch()),
            }
        })
    }
}

impl StateValidity for ImageValidity<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        // Invalid input (wrong length, NaN, outside limits) is not a valid state.
        self.with_scratch(|s| self.checker.is_free(self.scene, q, s).unwrap_or(false))
    }
}

impl MotionValidity for ImageValidity<'_> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.with_scratch(|s| {
            self.checker
                .check_motion(self.scene, a, b, s)
                .map(|m| m.free)
                .unwrap_or(false)
        })
    }
}
