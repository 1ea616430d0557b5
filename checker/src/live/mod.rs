//! Scenes from live frames: frame health and growth for motion between frames.
//!
//! [`Checker::live_scene`] is [`Checker::scene`] for a robot that keeps moving among people:
//!
//! 1. every camera's frame passes the health check ([`health`]); a camera that fails it cannot
//!    vouch for anything: its foreground counts as everywhere in the reconstruction (every
//!    epipolar region hits it) and all its pixels as obstacle and pseudo-obstacle, so every
//!    generated robot image collides there and the predicate rests on the other cameras;
//! 2. after the reconstruction, obstacle and pseudo-obstacle pixels of the healthy cameras are
//!    grown by the image motion of a point moving `reach` metres ([`Checker::growth_px`]), the
//!    distance a person covers until the robot can have reacted to the next frame and stopped.

pub mod health;

use rayon::prelude::*;

use crate::geometry::WorkspaceBox;
use crate::mask::Mask;
use crate::scene::Scene;
use crate::{Checker, CheckerError, Result};
use health::{CameraHealth, HealthConfig, HealthMonitor, LiveFrame};

/// A scene built from live frames, with what was found on the way.
#[derive(Clone, Debug)]
pub struct LiveScene {
    /// The scene images (grown, untrusted cameras filled).
    pub scene: Scene,
    /// Health of each camera's frame.
    pub health: Vec<CameraHealth>,
    /// Growth applied per camera in pixels (`None`: unbounded; 0 for untrusted cameras).
    pub growth_px: Vec<Option<u32>>,
}

impl LiveScene {
    /// Indices of the cameras that failed the health check.
    pub fn untrusted(&self) -> impl Iterator<Item = usize> + '_ {
        self.health
            .iter()
            .enumerate()
            .filter(|(_, h)| !h.is_ok())
            .map(|(k, _)| k)
    }
}

impl Checker {
    /// Per camera, an upper bound in pixels on the image motion of any point that moves at most
    /// `reach` metres and ends inside the grown workspace box:
    /// `reach · max(fx, fy) · √(1 + x̄² + ȳ²) / z_min`, rounded up, with z_min, x̄, ȳ taken over
    /// the box grown by `reach` as well (the point may start outside the box, nearer the
    /// camera). `None` when that larger box reaches the camera's near plane (no finite bound).
    pub fn growth_px(&self, reach: f64) -> Vec<Option<u32>> {
        if reach.is_nan() || reach <= 0.0 {
            return vec![Some(0); self.cameras.len()];
        }
        let ws = &self.workspace;
        let grown = WorkspaceBox::new(ws.min, ws.max, ws.tolerance + reach);
        self.cameras
            .iter()
            .map(|c| {
                let grown = grown.as_ref().ok()?;
                let v = c.workspace_view(grown);
                if !v.all_in_front {
                    return None;
                }
                let k = c.intrinsics();
                let px = reach * k.fx.max(k.fy) * (1.0 + v.max_abs_x.powi(2) + v.max_abs_y.powi(2)).sqrt()
                    / v.z_min;
                let diagonal = f64::from(c.width()).hypot(f64::from(c.height()));
                // Past the image diagonal every pixel is reached anyway.
                (px.is_finite() && px < diagonal).then(|| px.ceil() as u32)
            })
            .collect()
    }

    /// Builds the scene from one live frame set: `frames` (one per camera, camera order)
    /// captured around time `now`, the robot at joint state `current`; frames are health-checked
    /// against `monitor` (which remembers them for the frozen check), and obstacle and
    /// pseudo-obstacle pixels are grown by [`growth_px`](Self::growth_px)`(reach)`.
    ///
    /// # Errors
    ///
    /// Wrong number of frames, a frame of the wrong size, a camera without reference, or an
    /// invalid joint state.
    pub fn live_scene(
        &self,
        frames: &[LiveFrame<'_>],
        now: f64,
        current: &[f64],
        reach: f64,
        health: &HealthConfig,
        monitor: &mut HealthMonitor,
    ) -> Result<LiveScene> {
        if frames.len() != self.cameras.len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "live frames".into(),
                given: frames.len(),
                cameras: self.cameras.len(),
            });
        }
        health.validate()?;
        for (k, f) in frames.iter().enumerate() {
            if let Some(img) = f.image {
                self.check_image(k, "frame", img)?;
            }
        }
        let mut status: Vec<CameraHealth> = frames
            .iter()
            .enumerate()
            .map(|(k, f)| monitor.check_raw(k, f, now, health))
            .collect();
        let parts: Vec<Option<(Mask, Mask)>> = (0..frames.len())
            .into_par_iter()
            .map(|k| match (status[k].is_ok(), frames[k].image) {
                (true, Some(img)) => self.foreground_and_removed(k, img).map(Some),
                _ => Ok(None),
            })
            .collect::<Result<_>>()?;
        let mut foreground = Vec::with_capacity(parts.len());
        let mut removed = Vec::with_capacity(parts.len());
        for (k, part) in parts.into_iter().enumerate() {
            let c = &self.cameras[k];
            match part {
                Some((fg, gone)) => {
                    let valid = (c.width() as usize * c.height() as usize)
                        .saturating_sub(self.unseen[k].count())
                        .max(1);
                    let fraction = (fg.count() + gone.count()) as f64 / valid as f64;
                    if fraction > health.blinded_fraction {
                        status[k] = CameraHealth::Blinded { fraction };
                    }
                    foreground.push(fg);
                    removed.push(gone);
                }
                None => {
                    foreground.push(Mask::new(c.width(), c.height()));
                    removed.push(Mask::new(c.width(), c.height()));
                }
            }
        }
        let untrusted: Vec<bool> = status.iter().map(|h| !h.is_ok()).collect();
        let mut scene = self.scene_from_parts(foreground, Some(removed), current, &untrusted)?;
        let mut growth = self.growth_px(reach);
        for (k, cam) in scene.cameras.iter_mut().enumerate() {
            if untrusted[k] {
                growth[k] = Some(0);
            } else {
                cam.grow(growth[k]);
            }
        }
        Ok(LiveScene {
            scene,
            health: status,
            growth_px: growth,
        })
    }
}
