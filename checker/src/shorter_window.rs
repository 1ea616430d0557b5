//! Queries for a shorter window than a live scene's: its θ-hull dilated by a smaller reach.
//!
//! A live scene's hull is dilated by the reach of its whole window, from the frame set's
//! instant until the robot can have reacted to the next frame set and stopped. A motion that
//! is over, the robot at rest again, by an earlier instant only has to avoid what the
//! obstacles can occupy until then: the same voxels dilated by the distance a person covers
//! until that instant ([`ThetaHull::with_reach`]). [`Checker::is_free_within`] and
//! [`Checker::check_motion_within`] answer for such a reach. Under the paper's predicate the
//! growth is in the scene's pixels, and they answer as the plain queries do, with the scene's
//! whole growth (more conservative, never less).

use crate::checker::{Checker, QueryScratch};
use crate::hull::ThetaHull;
use crate::motion::MotionCheck;
use crate::scene::Scene;
use crate::{CheckerError, Result};

impl Checker {
    /// The scene's hull dilated by `reach` (under the hull method), `None` under the paper's.
    fn hull_within(&self, scene: &Scene, reach: f64) -> Result<Option<ThetaHull>> {
        let Some(hull) = self.scene_hull(scene)? else {
            return Ok(None);
        };
        hull.with_reach(reach)
            .map(Some)
            .ok_or_else(|| CheckerError::InvalidParameter {
                what: "reach of a shorter window".into(),
                value: format!("{reach:?}"),
                reason: format!("must lie in [0, {}], the scene's reach", hull.reach()),
            })
    }

    /// [`Checker::is_free`] against the scene's hull dilated by `reach` instead of the scene's
    /// reach (see the module docs).
    ///
    /// # Errors
    /// As [`Checker::is_free`], and a `reach` outside `[0, scene reach]` under the hull.
    pub fn is_free_within(
        &self,
        scene: &Scene,
        q: &[f64],
        reach: f64,
        scratch: &mut QueryScratch,
    ) -> Result<bool> {
        let Some(hull) = self.hull_within(scene, reach)? else {
            return self.is_free(scene, q, scratch);
        };
        self.prepare_state(scene, q, scratch)?;
        Ok(self.hull_free_at_poses(&hull, false, 0.0, scratch))
    }

    /// [`Checker::check_motion`] against the scene's hull dilated by `reach` instead of the
    /// scene's reach (see the module docs).
    ///
    /// # Errors
    /// As [`Checker::check_motion`], and a `reach` outside `[0, scene reach]` under the hull.
    pub fn check_motion_within(
        &self,
        scene: &Scene,
        a: &[f64],
        b: &[f64],
        reach: f64,
        scratch: &mut QueryScratch,
    ) -> Result<MotionCheck> {
        let Some(hull) = self.hull_within(scene, reach)? else {
            return self.check_motion(scene, a, b, scratch);
        };
        self.prepare_motion(scene, a, b, scratch)?;
        Ok(self.hull_motion(&hull, a, b, scratch))
    }
}
