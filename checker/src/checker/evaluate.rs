//! The predicate's evaluation on a scene: the full verdict ([`Checker::check`]), the hot path
//! with early exit ([`Checker::is_free`]) and the per-camera hit tests both are made of.

use std::cell::Cell;

use crate::config::Method;
use crate::hull::ThetaHull;
use crate::mask::PixelRect;
use crate::predicate::{CameraHit, Reason, Verdict, classify};
use crate::scene::Scene;
use crate::silhouette::Roi;
use crate::{CheckerError, Result};

use super::{Checker, QueryScratch};

impl Checker {
    /// Full verdict for configuration `q` under the configured method: every camera evaluated
    /// with the Table 1 case (paper), or where the robot meets the θ-hull (hull).
    pub fn check(&self, scene: &Scene, q: &[f64], scratch: &mut QueryScratch) -> Result<Verdict> {
        self.prepare_state(scene, q, scratch)?;
        let inside = self
            .geometry
            .inside_box(&scratch.poses, self.workspace(), 0.0);
        if let Some(hull) = self.scene_hull(scene)? {
            let witness = crate::hull::query::cover_hit(
                &self.cover,
                hull,
                &scratch.poses,
                None,
                &mut scratch.piece_order,
                &mut scratch.hull,
            );
            let (collision, reason) = if inside {
                (witness.is_some(), Reason::Images)
            } else {
                (true, Reason::OutsideWorkspace)
            };
            return Ok(Verdict {
                collision,
                case: None,
                reason,
                cameras: Vec::new(),
                hull: witness,
            });
        }
        let half = self.config.robot_half_px();
        let cameras: Vec<CameraHit> = (0..self.cameras().len())
            .map(|k| self.camera_hit(scene, k, half, 0.0, false, scratch))
            .collect();
        let case = classify(&cameras, self.config.theta);
        let (collision, reason) = if inside {
            (case.is_collision(), Reason::Images)
        } else {
            (true, Reason::OutsideWorkspace)
        };
        Ok(Verdict {
            collision,
            case: Some(case),
            reason,
            cameras,
            hull: None,
        })
    }

    /// The scene's θ-hull when the method is the hull (an error if the scene has none), `None`
    /// under the paper's method.
    pub(crate) fn scene_hull<'s>(&self, scene: &'s Scene) -> Result<Option<&'s ThetaHull>> {
        match self.config.method {
            Method::Paper if scene.hull().is_some() => Err(CheckerError::SceneForHull),
            Method::Paper => Ok(None),
            Method::Hull => scene.hull().map(Some).ok_or(CheckerError::SceneWithoutHull),
        }
    }

    /// Whether configuration `q` is free; stops at the first camera (paper) or the first
    /// piece (hull) that decides.
    pub fn is_free(&self, scene: &Scene, q: &[f64], scratch: &mut QueryScratch) -> Result<bool> {
        self.prepare_state(scene, q, scratch)?;
        if let Some(hull) = self.scene_hull(scene)? {
            return Ok(self.hull_free_at_poses(hull, false, 0.0, scratch));
        }
        scratch.forced.iter_mut().for_each(|f| *f = false);
        let half = self.config.robot_half_px();
        Ok(self.free_at_poses(scene, half, 0.0, scratch))
    }

    /// What every query of configuration `q` in `scene` does first: checks a scene of this
    /// checker and a valid `q`, and puts the robot's link poses at `q` into `scratch.poses`.
    pub(crate) fn prepare_state(
        &self,
        scene: &Scene,
        q: &[f64],
        scratch: &mut QueryScratch,
    ) -> Result<()> {
        self.prepare(scene, scratch)?;
        self.robot.validate_config(q)?;
        self.robot.link_poses(q, &mut scratch.poses);
        Ok(())
    }

    /// The hot path on poses already in `scratch.poses`: box rule, then cameras in order with
    /// early exit. Cameras flagged in `scratch.forced` count as hit by obstacles. A negative
    /// `box_extra` (a motion interval's 3-D travel half) is also how much farther from each
    /// camera the robot may reach than at these poses.
    pub(crate) fn free_at_poses(
        &self,
        scene: &Scene,
        half: f64,
        box_extra: f64,
        scratch: &mut QueryScratch,
    ) -> bool {
        if !self
            .geometry
            .inside_box(&scratch.poses, self.workspace(), box_extra)
        {
            return false;
        }
        // Cameras in the order of `scratch.order`; a camera that showed no obstacle moves to
        // the front, since neighbouring queries (motion samples) tend to be free by the same
        // cameras. The verdict is decided as soon as it cannot change: free once a camera
        // shows nothing (case a) or once too few cameras are left to reach C − θ with
        // obstacles (case b). Static occlusion only adds unseen hits, never obstacle hits, so
        // it cannot change a case-b verdict: a camera whose images show nothing but whose view
        // static geometry may cut is set aside, and asked whether static geometry hides part of
        // the robot only if the obstacle cameras reach C − θ. The order changes only the
        // work, not the verdict.
        let c = self.cameras().len();
        let needed = self.config.min_obstacle_cameras(c);
        let mut with_obstacle = 0;
        scratch.clean.clear();
        for n in 0..c {
            let k = scratch.order[n];
            if scratch.forced[k] {
                with_obstacle += 1;
                continue;
            }
            let h = self.image_hit(scene, k, half, true, scratch);
            if !h.any() {
                scratch.order[..=n].rotate_right(1);
                if self.pixel_occlusion(k).depth.is_none() {
                    return true;
                }
                scratch.clean.push(k);
            } else if h.obstacle {
                with_obstacle += 1;
            } else {
                scratch.order[..=n].rotate_right(1);
            }
            if with_obstacle + (c - n - 1) < needed {
                return true;
            }
        }
        if with_obstacle < needed {
            return true;
        }
        let slack = (-box_extra).max(0.0);
        for i in 0..scratch.clean.len() {
            let k = scratch.clean[i];
            if !self.static_hit(k, half, slack, scratch) {
                return true;
            }
        }
        false
    }

    /// What the robot image at `scratch.poses` (pixel half-size `half`) meets in camera `k`;
    /// `slack`: metres the robot may reach beyond these poses (static occlusion).
    /// `fast`: stop at the first obstacle pixel (then `pseudo` may be incomplete).
    pub(crate) fn camera_hit(
        &self,
        scene: &Scene,
        k: usize,
        half: f64,
        slack: f64,
        fast: bool,
        scratch: &mut QueryScratch,
    ) -> CameraHit {
        let mut hit = self.image_hit(scene, k, half, fast, scratch);
        // Static occlusion matters only while nothing else made the camera's answer.
        if !(hit.pseudo || fast && hit.obstacle) && self.static_hit(k, half, slack, scratch) {
            hit.pseudo = true;
            hit.unseen = true;
        }
        hit
    }

    /// [`Checker::camera_hit`] from the scene images alone (no static occlusion).
    fn image_hit(
        &self,
        scene: &Scene,
        k: usize,
        half: f64,
        fast: bool,
        scratch: &mut QueryScratch,
    ) -> CameraHit {
        let sc = &scene.cameras()[k];
        let nothing = PixelRect {
            x0: 0,
            y0: 0,
            x1: 0,
            y1: 0,
        };
        // With nothing to hit, only the out-of-view flags matter: a one-pixel region of
        // interest lets pieces wholly inside the image be skipped.
        let roi = Roi {
            rect: sc.occupied().bbox().unwrap_or(nothing),
            blocks: Some(sc.occupied_blocks()),
        };
        // Once pseudo-obstacle pixels are known to be hit, only obstacle pixels can change the
        // answer: the remaining pieces are looked at only where obstacle pixels are.
        let obstacle_roi = Roi {
            rect: sc.obstacle().bbox().unwrap_or(nothing),
            blocks: Some(sc.obstacle_blocks()),
        };
        let pseudo_known = Cell::new(false);
        // Block level first, piece by piece: a piece is rasterized in pixels only in the rows
        // of the block rows where it met an occupied block (its other pixels cannot meet an
        // occupied pixel); if no piece met one, the robot image meets nothing.
        let mut obstacle = false;
        let (any_block, rep) = self.geometry.two_level_spans(
            &self.cameras()[k],
            &scratch.poses,
            half,
            Some(roi),
            Some((&pseudo_known, obstacle_roi)),
            &mut scratch.silhouette,
            |y, a, b| {
                if pseudo_known.get() {
                    sc.obstacle_blocks().any_in_span(y, a, b)
                } else {
                    sc.occupied_blocks().any_in_span(y, a, b)
                }
            },
            |y, a, b| {
                if pseudo_known.get() {
                    // Only obstacle pixels are left to find (the stream stops at the first).
                    obstacle = obstacle || sc.obstacle().any_in_span(y, a, b);
                    return obstacle;
                }
                if !sc.occupied().any_in_span(y, a, b) {
                    return false;
                }
                obstacle = obstacle || sc.obstacle().any_in_span(y, a, b);
                if sc.pseudo_or_unseen().any_in_span(y, a, b) {
                    pseudo_known.set(true);
                }
                obstacle && (fast || pseudo_known.get())
            },
        );
        let unseen = rep.unseen();
        if !any_block {
            return CameraHit {
                obstacle: false,
                pseudo: unseen,
                unseen,
            };
        }
        CameraHit {
            obstacle,
            pseudo: pseudo_known.get() || unseen,
            unseen,
        }
    }
}
