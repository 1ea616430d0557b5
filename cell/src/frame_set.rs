//! Frame sets from cameras that stream on their own: each camera's newest frame is kept as
//! it arrives ([`FrameCollector::offer`]), and a frame set is the newest frame of every camera
//! captured within a window of the newest capture ([`FrameCollector::frame_set`]). A camera
//! whose newest frame is older than that, or that has sent none, is in the set without a
//! frame: the live scene then treats it as a camera that cannot vouch for anything, like a
//! dropped frame in a run.

use image::RgbImage;
use thiserror::Error;

use argus_checker::LiveFrame;

/// A frame the collector refuses, or a parameter out of range.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum FrameSetError {
    /// A camera index past the cameras.
    #[error("frame of camera {camera}, but there are {cameras} cameras")]
    Camera {
        /// The index given.
        camera: usize,
        /// How many cameras there are.
        cameras: usize,
    },
    /// A capture time that is not finite.
    #[error("frame of camera {camera} stamped {stamp}, not a finite time")]
    Stamp {
        /// The camera.
        camera: usize,
        /// The stamp given.
        stamp: f64,
    },
    /// A window that is not positive and finite.
    #[error("frame-set window {0} s must be positive and finite")]
    Window(f64),
}

/// Each camera's newest frame (see the module docs).
#[derive(Clone, Debug)]
pub struct FrameCollector {
    window: f64,
    latest: Vec<Option<(f64, RgbImage)>>,
}

/// One frame set: the reference time and, per camera, its frame and capture time if it was
/// captured within the window.
#[derive(Clone, Debug)]
pub struct FrameSet<'a> {
    /// The newest capture time of the set, seconds.
    pub t: f64,
    /// Per camera, `(capture time, frame)`, or `None`.
    pub frames: Vec<Option<(f64, &'a RgbImage)>>,
}

impl FrameCollector {
    /// A collector for `cameras` cameras whose frame sets span at most `window` seconds.
    ///
    /// # Errors
    ///
    /// A window that is not positive and finite.
    pub fn new(cameras: usize, window: f64) -> Result<Self, FrameSetError> {
        if !(window > 0.0 && window.is_finite()) {
            return Err(FrameSetError::Window(window));
        }
        Ok(FrameCollector {
            window,
            latest: vec![None; cameras],
        })
    }

    /// Takes camera `camera`'s frame captured at `stamp`; a frame older than the one kept is
    /// dropped (`false`): frames that arrive out of order never replace a newer one.
    ///
    /// # Errors
    ///
    /// An unknown camera or a stamp that is not finite.
    pub fn offer(
        &mut self,
        camera: usize,
        stamp: f64,
        frame: RgbImage,
    ) -> Result<bool, FrameSetError> {
        let cameras = self.latest.len();
        let slot = self
            .latest
            .get_mut(camera)
            .ok_or(FrameSetError::Camera { camera, cameras })?;
        if !stamp.is_finite() {
            return Err(FrameSetError::Stamp { camera, stamp });
        }
        if slot.as_ref().is_some_and(|(t, _)| *t > stamp) {
            return Ok(false);
        }
        *slot = Some((stamp, frame));
        Ok(true)
    }

    /// Drops camera `cam`'s frame (its stream was refused); later frames are taken again.
    pub fn forget(&mut self, cam: usize) {
        if let Some(slot) = self.latest.get_mut(cam) {
            *slot = None;
        }
    }

    /// The frame set of the newest frames (`None` before any frame): its time is the newest
    /// capture, and a camera whose newest frame was captured more than the window before it
    /// has no frame in the set.
    pub fn frame_set(&self) -> Option<FrameSet<'_>> {
        let t = self
            .latest
            .iter()
            .flatten()
            .map(|(s, _)| *s)
            .fold(f64::NEG_INFINITY, f64::max);
        if t == f64::NEG_INFINITY {
            return None;
        }
        let frames = self
            .latest
            .iter()
            .map(|slot| {
                slot.as_ref()
                    .filter(|(s, _)| t - s <= self.window)
                    .map(|(s, f)| (*s, f))
            })
            .collect();
        Some(FrameSet { t, frames })
    }
}

impl<'a> FrameSet<'a> {
    /// The frames as the live scene takes them: a camera without a frame in the set has
    /// none, stamped with the set's time.
    pub fn live_frames(&self) -> Vec<LiveFrame<'a>> {
        self.frames
            .iter()
            .map(|f| match f {
                Some((stamp, image)) => LiveFrame::new(image, *stamp),
                None => LiveFrame::missing(self.t),
            })
            .collect()
    }

    /// Per camera, the robot's joint state at its frame's capture from `history` (`None`
    /// without a frame), or why there is none (the camera then vouches for nothing).
    pub fn joints_at(
        &self,
        history: &crate::JointHistory,
    ) -> Vec<Option<Result<Vec<f64>, crate::JointHistoryError>>> {
        self.frames
            .iter()
            .map(|f| f.as_ref().map(|(stamp, _)| history.at(*stamp)))
            .collect()
    }

    /// [`live_frames`](Self::live_frames) with each frame's joint state at its capture from
    /// [`joints_at`](Self::joints_at): a frame whose joint state is unknown is left out (the
    /// camera then has no frame in the set, so it vouches for nothing).
    pub fn live_frames_at<'b>(
        &self,
        joints: &'b [Option<Result<Vec<f64>, crate::JointHistoryError>>],
    ) -> Vec<LiveFrame<'b>>
    where
        'a: 'b,
    {
        self.frames
            .iter()
            .zip(joints)
            .map(|(f, q)| match (f, q) {
                (Some((stamp, image)), Some(Ok(q))) => LiveFrame::new(image, *stamp).with_joints(q),
                _ => LiveFrame::missing(self.t),
            })
            .collect()
    }

    /// The oldest capture time in the set (the set's time when no camera has a frame but
    /// the newest).
    pub fn oldest(&self) -> f64 {
        self.frames
            .iter()
            .flatten()
            .map(|(s, _)| *s)
            .fold(self.t, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(v: u8) -> RgbImage {
        RgbImage::from_pixel(2, 2, image::Rgb([v; 3]))
    }

    #[test]
    fn a_set_is_every_camera_s_newest_frame_within_the_window() {
        let mut c = FrameCollector::new(3, 0.05).unwrap();
        assert!(c.frame_set().is_none());
        assert!(c.offer(0, 10.00, frame(1)).unwrap());
        assert!(c.offer(1, 10.03, frame(2)).unwrap());
        assert!(c.offer(2, 9.90, frame(3)).unwrap());
        let set = c.frame_set().unwrap();
        assert_eq!(set.t, 10.03);
        assert_eq!(
            set.frames[0].map(|(s, f)| (s, f[(0, 0)].0[0])),
            Some((10.0, 1))
        );
        assert!(set.frames[1].is_some());
        // Camera 2's frame is 0.13 s older than the newest: not in the set.
        assert!(set.frames[2].is_none());
        assert_eq!(set.oldest(), 10.0);
        let live = set.live_frames();
        assert_eq!(live[0].stamp, 10.0);
        assert!(live[2].image.is_none() && live[2].stamp == 10.03);
    }

    #[test]
    fn late_frames_never_replace_newer_ones_and_bad_input_is_refused() {
        let mut c = FrameCollector::new(2, 0.05).unwrap();
        assert!(c.offer(0, 5.0, frame(1)).unwrap());
        assert!(!c.offer(0, 4.9, frame(2)).unwrap());
        assert_eq!(c.frame_set().unwrap().frames[0].unwrap().1[(0, 0)].0[0], 1);
        assert!(c.offer(0, 5.0, frame(3)).unwrap());
        assert_eq!(
            c.offer(2, 5.0, frame(1)),
            Err(FrameSetError::Camera {
                camera: 2,
                cameras: 2
            })
        );
        assert!(matches!(
            c.offer(1, f64::NAN, frame(1)),
            Err(FrameSetError::Stamp { .. })
        ));
        assert!(
            FrameCollector::new(2, 0.0).is_err() && FrameCollector::new(2, f64::INFINITY).is_err()
        );
        // A camera that never sent a frame has none in the set.
        assert!(c.frame_set().unwrap().frames[1].is_none());
    }

    #[test]
    fn each_frame_carries_the_joint_state_at_its_capture_or_is_left_out() {
        let mut c = FrameCollector::new(3, 0.1).unwrap();
        c.offer(0, 10.00, frame(1)).unwrap();
        c.offer(1, 10.05, frame(2)).unwrap();
        c.offer(2, 10.08, frame(3)).unwrap();
        let mut h = crate::JointHistory::new(1, 0.05, 1.0).unwrap();
        h.push(9.99, &[0.0]).unwrap();
        h.push(10.03, &[0.4]).unwrap();
        h.push(10.06, &[1.0]).unwrap();
        let set = c.frame_set().unwrap();
        let joints = set.joints_at(&h);
        let live = set.live_frames_at(&joints);
        // Interpolated at each camera's own stamp.
        assert!((live[0].joints.unwrap()[0] - 0.1).abs() < 1e-12);
        assert!((live[1].joints.unwrap()[0] - 0.8).abs() < 1e-12);
        assert_eq!(live[1].stamp, 10.05);
        // Camera 2 captured after the newest joint sample: never extrapolated, left out.
        assert!(matches!(
            joints[2],
            Some(Err(crate::JointHistoryError::After { .. }))
        ));
        assert!(live[2].image.is_none() && live[2].joints.is_none() && live[2].stamp == 10.08);
    }
}
