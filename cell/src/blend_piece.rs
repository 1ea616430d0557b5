//! A piece `u ∈ [u0, u1]` of a planner's corner blend as a motion the image checker
//! certifies ([`MotionPath`]), its parameter `t ∈ [0, 1]` mapped linearly onto `u`.

use argus_checker::MotionPath;
use argus_planner::Blend;

/// The part `u ∈ [u0, u1]` of `blend` (`0 ≤ u0 ≤ u1 ≤ 1`, checked by [`BlendPiece::new`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlendPiece<'a> {
    blend: &'a Blend,
    u0: f64,
    u1: f64,
}

impl<'a> BlendPiece<'a> {
    /// `None` unless `0 ≤ u0 ≤ u1 ≤ 1`.
    pub(crate) fn new(blend: &'a Blend, u0: f64, u1: f64) -> Option<Self> {
        (0.0 <= u0 && u0 <= u1 && u1 <= 1.0).then_some(Self { blend, u0, u1 })
    }

    /// The blend.
    pub(crate) fn blend(&self) -> &'a Blend {
        self.blend
    }

    /// The blend's parameter at `t` (`u0` and `u1` exactly at 0 and 1).
    pub(crate) fn u(&self, t: f64) -> f64 {
        if t == 1.0 {
            self.u1
        } else {
            self.u0 + t * (self.u1 - self.u0)
        }
    }
}

impl MotionPath for BlendPiece<'_> {
    fn pose(&self, t: f64, q: &mut [f64]) {
        self.blend.point(self.u(t), q);
    }

    fn variation(&self, t0: f64, t1: f64, out: &mut [f64]) {
        self.blend.variation(self.u(t0), self.u(t1), out);
    }

    fn control_points(&self) -> [&[f64]; 3] {
        [
            self.blend.start(),
            self.blend.corner_point(),
            self.blend.end(),
        ]
    }
}
