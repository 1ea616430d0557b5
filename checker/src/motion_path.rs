//! The joint-space motions the motion checks certify: a straight segment, or any curve that
//! can say where it is at a parameter `t ∈ [0, 1]` and how far each joint travels over a
//! parameter interval.
//!
//! The motion checks bound how far the robot moves over an interval by every joint's **total
//! variation** there (out and back included), never by the chord between the interval's ends:
//! on a segment the two agree (`|Δq_k|·w`), on a curve a joint can turn inside an interval and
//! return with no net change.

/// A joint-space motion parameterised over `[0, 1]` (see the module docs). `Sync`: a long
/// motion's halves are checked on two threads.
pub trait MotionPath: Sync {
    /// The configuration at `t`, into `q` (the robot's length). `pose(0)` and `pose(1)` are
    /// the motion's ends exactly.
    fn pose(&self, t: f64, q: &mut [f64]);

    /// Per joint, an upper bound of its total variation over `[t0, t1]`, into `out`; exactly 0
    /// for a joint that does not move.
    fn variation(&self, t0: f64, t1: f64, out: &mut [f64]);

    /// Three configurations whose convex hull holds the whole motion (joint limits are a box,
    /// so checking them checks every configuration of the motion).
    fn control_points(&self) -> [&[f64]; 3];
}

/// The straight segment `a → b`.
#[derive(Debug, Clone, Copy)]
pub struct Segment<'a> {
    /// Start.
    pub a: &'a [f64],
    /// End.
    pub b: &'a [f64],
}

impl MotionPath for Segment<'_> {
    fn pose(&self, t: f64, q: &mut [f64]) {
        if t == 0.0 {
            q.copy_from_slice(self.a);
            return;
        }
        if t == 1.0 {
            q.copy_from_slice(self.b);
            return;
        }
        for ((q, x), y) in q.iter_mut().zip(self.a).zip(self.b) {
            *q = x + t * (y - x);
        }
    }

    fn variation(&self, t0: f64, t1: f64, out: &mut [f64]) {
        for ((o, x), y) in out.iter_mut().zip(self.a).zip(self.b) {
            *o = if x == y {
                0.0
            } else {
                (y - x).abs() * (t1 - t0)
            };
        }
    }

    fn control_points(&self) -> [&[f64]; 3] {
        [self.a, self.b, self.b]
    }
}
