//! Scenes from live frames: frame health and growth for motion between frames.
//!
//! [`Checker::live_scene`] is [`Checker::scene`] for a robot that keeps moving among people:
//!
//! 1. every camera's frame passes the health check ([`health`]); a camera that fails it cannot
//!    vouch for anything: its foreground counts as everywhere in the reconstruction (every
//!    epipolar region hits it) and all its pixels as obstacle and pseudo-obstacle, so every
//!    generated robot image collides there and the predicate rests on the other cameras;
//! 2. after the reconstruction, obstacle and pseudo-obstacle pixels of the healthy cameras are
//!    grown by the image motion of a point moving `reach` metres inside the workspace box, the
//!    distance a person covers until the robot can have reacted to the next frame and stopped;
//!    each pixel by its own bound from the box's nearest depth in its cone (module `growth`),
//!    never more than the global bound [`Checker::growth_px`] — under the paper's predicate.
//!    Under the θ-hull nothing is grown in the images: the hull of the frames is dilated by
//!    `reach` in 3-D and built over the workspace box grown by `reach`
//!    ([`Checker::theta_hull_with_reach`]), so a person just outside the box who may walk in
//!    within the reach is kept. (Static occlusion and the image border are not grown either
//!    way: an object that comes out from behind a static object, or into a camera's view,
//!    during the window is not covered.)

mod growth;
pub mod health;

use rayon::prelude::*;

use crate::mask::Mask;
use crate::scene::Scene;
use crate::{Checker, CheckerError, Result};
use health::{CameraHealth, HealthConfig, HealthMonitor, LiveFrame};

/// How far people may move, for a live scene: the frames show them at their cameras' capture
/// instants, the robot must avoid where they may be until it can have stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeopleMotion {
    /// Distance a person may cover from the frame-set time until the robot has reacted and
    /// stopped, metres (the dilation of the scene).
    pub reach: f64,
    /// Fastest speed of a person, m/s: a camera that captured `Δt` away from the frame-set
    /// time saw a person up to `speed · |Δt|` from where they are at that time.
    pub speed: f64,
}

impl PeopleMotion {
    /// `reach` metres, every camera captured at the frame-set time (no speed needed; a
    /// healthy camera captured at another instant is then an error).
    pub fn reach(reach: f64) -> Self {
        PeopleMotion { reach, speed: 0.0 }
    }
}

/// A scene built from live frames, with what was found on the way.
#[derive(Clone, Debug)]
pub struct LiveScene {
    /// The scene images (grown, untrusted cameras filled).
    pub scene: Scene,
    /// Health of each camera's frame.
    pub health: Vec<CameraHealth>,
    /// Largest growth applied per camera in pixels (`None`: unbounded; 0 for untrusted
    /// cameras). Pixels grow by their own radius (see the `growth` module), at most
    /// [`Checker::growth_px`].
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
    /// Per camera, the growth in pixels for a point moving at most `reach` metres inside the
    /// grown workspace box (docs/motion-bounds.md): `reach · max(fx, fy) · √(1 + x̄² + ȳ²) / z_min`,
    /// rounded up, with z_min the nearest depth of the grown box and x̄, ȳ the largest
    /// normalised image coordinates of the image corners. It bounds the image motion of any
    /// such point that stays in view. `None` (no finite bound) when the box reaches the
    /// camera's near plane or the growth exceeds the image diagonal.
    ///
    /// Not covered, by design: an object entering a camera's view from outside the image or
    /// from behind a static object during the window, and an object passing between a camera
    /// and the box. (Like the area outside the image, what static geometry hides is not grown:
    /// an object that stays hidden is covered wherever it is, one that comes out from behind a
    /// static object during the window is not.) The cell must be laid out so that people reach the robot only through the
    /// watched box (see docs/replanning.md).
    pub fn growth_px(&self, reach: f64) -> Vec<Option<u32>> {
        self.cameras()
            .iter()
            .zip(self.views())
            .map(|(c, v)| {
                if reach.is_nan() || reach <= 0.0 {
                    return Some(0);
                }
                if !v.all_in_front {
                    return None;
                }
                let (x_bar, y_bar) = c.image_corner_extent();
                let px = reach * c.image_speed(x_bar, y_bar) / v.z_min;
                let diagonal = f64::from(c.width()).hypot(f64::from(c.height()));
                // Past the image diagonal every pixel is reached anyway.
                (px.is_finite() && px < diagonal).then(|| px.ceil() as u32)
            })
            .collect()
    }

    /// Builds the scene from one live frame set: `frames` (one per camera, camera order)
    /// captured around the frame-set time `now`, the robot at joint state `current` (or at
    /// the frame's own [`LiveFrame::joints`], at its capture); frames are health-checked
    /// against `monitor` (which remembers them for the frozen check).
    ///
    /// Under the θ-hull the hull describes obstacles at `now`, dilated by `people.reach` in
    /// 3-D (a reach that is negative or not finite is an error): a camera that captured at
    /// `stamp ≠ now` saw a person up to `people.speed · |now − stamp|` away, and its footprints
    /// grow by that distance's image motion ([`Scene::lags`]; a camera for which it has no
    /// finite bound vouches for nothing). Under the paper's predicate obstacle and
    /// pseudo-obstacle pixels are grown by [`growth_px`](Self::growth_px)`(reach)`, and
    /// healthy cameras must all have captured at `now`.
    ///
    /// # Errors
    ///
    /// Wrong number of frames, a frame of the wrong size, a camera without reference, an
    /// invalid joint state, a speed that is negative or not finite, or (paper's predicate) a
    /// healthy camera captured at another instant ([`CheckerError::CaptureOffset`]).
    pub fn live_scene(
        &self,
        frames: &[LiveFrame<'_>],
        now: f64,
        current: &[f64],
        people: PeopleMotion,
        health: &HealthConfig,
        monitor: &mut HealthMonitor,
    ) -> Result<LiveScene> {
        let reach = people.reach;
        if !(people.speed.is_finite() && people.speed >= 0.0) {
            return Err(CheckerError::InvalidParameter {
                what: "person speed".into(),
                value: format!("{:?}", people.speed),
                reason: "must be finite and >= 0".into(),
            });
        }
        if frames.len() != self.cameras().len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "live frames".into(),
                given: frames.len(),
                cameras: self.cameras().len(),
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
            let c = &self.cameras()[k];
            match part {
                Some((fg, gone)) => {
                    // Pixels without a valid reference are neither seen nor foreground (a
                    // blind mask reaching into the unseen area only makes this count larger:
                    // `set_built_reference` installs none that does).
                    let blind = self
                        .background()
                        .band(k)
                        .and_then(|r| r.blind())
                        .map_or(0, Mask::count);
                    let valid = (c.width() as usize * c.height() as usize)
                        .saturating_sub(self.rig.unseen(k).count())
                        .saturating_sub(blind)
                        .max(1);
                    let fraction =
                        (fg.count() + gone.count()).saturating_sub(blind) as f64 / valid as f64;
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
        let joints: Vec<&[f64]> = frames.iter().map(|f| f.joints.unwrap_or(current)).collect();
        // How far a person may be from what each healthy camera saw (0 for the others: they
        // vouch for nothing anyway).
        let lags: Vec<f64> = frames
            .iter()
            .zip(&untrusted)
            .map(|(f, &u)| {
                if u {
                    0.0
                } else {
                    people.speed * (now - f.stamp).abs()
                }
            })
            .collect();
        let mut scene =
            self.scene_from_parts(foreground, Some(removed), current, &joints, &untrusted)?;
        let mut growth = vec![Some(0); scene.cameras().len()];
        if self.config.method == crate::Method::Paper
            && let Some(k) = lags.iter().position(|&l| l > 0.0)
        {
            // The pseudo-obstacles combine cameras at one instant; a person seen at different
            // places by different cameras has no sound reconstruction there.
            return Err(CheckerError::CaptureOffset {
                camera: self.cameras()[k].name().to_string(),
                offset_s: now - frames[k].stamp,
            });
        }
        if people.speed == 0.0
            && let Some(k) = (0..frames.len()).find(|&k| !untrusted[k] && frames[k].stamp != now)
        {
            // Without a speed the motion of a person between two captures is unbounded.
            return Err(CheckerError::InvalidParameter {
                what: "person speed".into(),
                value: "0".into(),
                reason: format!(
                    "camera '{}' captured {} s from the frame-set time; a speed is needed to bound how far a person moved",
                    self.cameras()[k].name(),
                    now - frames[k].stamp
                ),
            });
        }
        scene.set_lags(lags)?;
        if self.config.method == crate::Method::Hull {
            // The θ-hull moves in 3-D: the hull of the frames themselves, dilated by the reach
            // (built over the box grown by it), instead of grown pixels.
            // A reach that is negative or not a number is an error, never a smaller dilation.
            let hull = std::sync::Arc::new(self.theta_hull_with_reach(&scene, reach)?);
            scene.set_hull(Some(hull), reach);
            return Ok(LiveScene {
                scene,
                health: status,
                growth_px: growth,
            });
        }
        for (k, cam) in scene.cameras_mut().iter_mut().enumerate() {
            if untrusted[k] || reach <= 0.0 {
                continue;
            }
            let c = &self.cameras()[k];
            let v = &self.views()[k];
            if !v.all_in_front {
                cam.grow(None);
                growth[k] = None;
                continue;
            }
            let g = growth::Growth {
                scale: {
                    let (x_bar, y_bar) = c.image_corner_extent();
                    reach * c.image_speed(x_bar, y_bar)
                },
                reach,
                z_min: v.z_min,
                diagonal: f64::from(c.width()).hypot(f64::from(c.height())),
            };
            let depth = &self.depth_maps()[k];
            let (o, ro) = g.apply(cam.obstacle(), depth);
            // What the camera cannot vouch for grows like what the robot hides: a person in a
            // blind patch of the reference may have walked out of it.
            let (p, rp) = g.apply(cam.pseudo_or_unseen(), depth);
            cam.set_grown(o, p);
            growth[k] = ro.zip(rp).map(|(a, b)| a.max(b));
        }
        Ok(LiveScene {
            scene,
            health: status,
            growth_px: growth,
        })
    }
}
