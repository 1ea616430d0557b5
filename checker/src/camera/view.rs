//! How much of the grown workspace box a camera sees ([`Camera::workspace_view`]).

use nalgebra::Point3;

use super::pinhole::{Camera, NEAR_PLANE};
use crate::geometry::WorkspaceBox;
use crate::mask::Mask;

/// Samples per axis of the grid used for [`WorkspaceView::fraction_seen`].
const SAMPLES: usize = 16;

/// Whether a sample point, imaged at the given nearest pixel, counts as seen.
pub(super) type SampleFilter<'a> = dyn Fn(&Point3<f64>, (u32, u32)) -> bool + 'a;

/// What a camera sees of the grown workspace box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceView {
    /// Fraction of a regular 16³ grid over the grown box (corners included) that lies at
    /// optical depth `>= NEAR_PLANE` and projects inside the image
    /// (`[-0.5, width - 0.5] x [-0.5, height - 0.5]`).
    pub fraction_seen: f64,
    /// Smallest optical depth of the 8 grown-box corners.
    pub z_min: f64,
    /// Largest optical depth of the 8 grown-box corners.
    pub z_max: f64,
    /// Largest `|X / Z|` over the corners (normalized coordinates); `INFINITY` unless
    /// `all_in_front`.
    pub max_abs_x: f64,
    /// Largest `|Y / Z|` over the corners (normalized coordinates); `INFINITY` unless
    /// `all_in_front`.
    pub max_abs_y: f64,
    /// Whether every corner has optical depth `>= NEAR_PLANE`.
    pub all_in_front: bool,
}

impl Camera {
    /// How fast the image of a point can move, in pixels per metre of 3-D motion at unit
    /// optical depth (divide by the depth, at least the point's): while the point keeps
    /// normalised coordinates `|X/Z| <= x_bar` and `|Y/Z| <= y_bar`, its image moves at most
    /// `max(fx, fy) · √(1 + x̄² + ȳ²) / Z` pixels per metre (the pinhole projection's
    /// derivative, bounded over that region; docs/motion-bounds.md). The one image-speed bound
    /// of the checker: the motion check takes the region from the box corners (the robot stays
    /// in the box), live growth from the image corners (a person stays in view).
    pub fn image_speed(&self, x_bar: f64, y_bar: f64) -> f64 {
        let k = self.intrinsics();
        k.fx.max(k.fy) * (1.0 + x_bar * x_bar + y_bar * y_bar).sqrt()
    }

    /// The largest normalised coordinates `(|X/Z|, |Y/Z|)` of a point imaged inside the image
    /// (`[-0.5, width - 0.5] x [-0.5, height - 0.5]`).
    pub fn image_corner_extent(&self) -> (f64, f64) {
        let i = self.intrinsics();
        let x = (i.cx + 0.5).max(f64::from(self.width()) - 0.5 - i.cx) / i.fx;
        let y = (i.cy + 0.5).max(f64::from(self.height()) - 0.5 - i.cy) / i.fy;
        (x, y)
    }

    /// How much of the box grown by its tolerance this camera sees (rectified pinhole model).
    pub fn workspace_view(&self, ws: &WorkspaceBox) -> WorkspaceView {
        self.workspace_view_within(ws, None)
    }

    /// [`workspace_view`](Self::workspace_view) counting a sample seen only where its nearest
    /// pixel is set in `valid` (the rectified image's pixels with a raw source), when given.
    pub fn workspace_view_within(&self, ws: &WorkspaceBox, valid: Option<&Mask>) -> WorkspaceView {
        self.workspace_view_where(ws, &|_, (u, v)| valid.is_none_or(|m| m.get(u, v)))
    }

    /// [`workspace_view`](Self::workspace_view) counting a sample point `p` in the image, at
    /// nearest pixel `(u, v)`, as seen only when `accept(p, (u, v))`.
    pub fn workspace_view_where(
        &self,
        ws: &WorkspaceBox,
        accept: &SampleFilter<'_>,
    ) -> WorkspaceView {
        let (lo, hi) = (ws.grown_min(), ws.grown_max());
        let step = |k: usize| k as f64 / (SAMPLES - 1) as f64;
        let mut seen = 0usize;
        for i in 0..SAMPLES {
            for j in 0..SAMPLES {
                for k in 0..SAMPLES {
                    let p = Point3::new(
                        lo.x + (hi.x - lo.x) * step(i),
                        lo.y + (hi.y - lo.y) * step(j),
                        lo.z + (hi.z - lo.z) * step(k),
                    );
                    if let Some(px) = self.project(&p)
                        && self.intrinsics.contains(px.x, px.y)
                    {
                        let (w, h) = (self.intrinsics.width, self.intrinsics.height);
                        let u = (px.x.round().max(0.0) as u32).min(w - 1);
                        let v = (px.y.round().max(0.0) as u32).min(h - 1);
                        if accept(&p, (u, v)) {
                            seen += 1;
                        }
                    }
                }
            }
        }
        let corners = ws.grown_corners().map(|c| self.optical_from_world() * c);
        let z_min = corners.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
        let z_max = corners
            .iter()
            .map(|c| c.z)
            .fold(f64::NEG_INFINITY, f64::max);
        let all_in_front = z_min >= NEAR_PLANE;
        let (max_abs_x, max_abs_y) = if all_in_front {
            corners.iter().fold((0.0_f64, 0.0_f64), |(mx, my), c| {
                (mx.max((c.x / c.z).abs()), my.max((c.y / c.z).abs()))
            })
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        WorkspaceView {
            fraction_seen: seen as f64 / (SAMPLES * SAMPLES * SAMPLES) as f64,
            z_min,
            z_max,
            max_abs_x,
            max_abs_y,
            all_in_front,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Intrinsics;
    use crate::geometry::unit_box;

    fn camera(position: [f64; 3], target: [f64; 3]) -> Camera {
        let pose = Camera::pose_look_at(position, target, [0.0, 0.0, 1.0]).unwrap();
        Camera::new("cam", Intrinsics::centred(500.0, 640, 480), None, pose).unwrap()
    }

    #[test]
    fn camera_looking_at_the_box_sees_all_of_it() {
        let v = camera([4.0, -4.0, 3.0], [0.0, 0.0, 0.5]).workspace_view(&unit_box());
        assert_eq!(v.fraction_seen, 1.0);
        assert!(v.all_in_front);
        assert!(v.z_min > 4.0 && v.z_max < 8.0, "{v:?}");
        assert!(v.max_abs_x < 0.64 && v.max_abs_y < 0.48, "{v:?}");
    }

    #[test]
    fn camera_turned_away_sees_nothing() {
        let v = camera([4.0, -4.0, 3.0], [8.0, -8.0, 3.0]).workspace_view(&unit_box());
        assert_eq!(v.fraction_seen, 0.0);
        assert!(!v.all_in_front);
        assert!(v.z_max < 0.0);
        assert_eq!(v.max_abs_x, f64::INFINITY);
    }

    #[test]
    fn camera_aimed_at_the_box_edge_sees_part_of_it() {
        // Standing just in front of the box, aimed past its +x side: the box fills only the
        // left part of the field of view, and only its farther part fits.
        let v = camera([0.52, -1.0, 0.5], [0.52, 0.0, 0.5]).workspace_view(&unit_box());
        assert!(v.all_in_front);
        assert!(v.fraction_seen > 0.05 && v.fraction_seen < 0.95, "{v:?}");
        // Camera inside the box: part of it is behind.
        let v = camera([0.0, 0.0, 0.5], [1.0, 0.0, 0.5]).workspace_view(&unit_box());
        assert!(!v.all_in_front);
        assert!(v.fraction_seen > 0.0 && v.fraction_seen < 0.6, "{v:?}");
    }
}
