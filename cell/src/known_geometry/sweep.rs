//! The motions the known-geometry check certifies: a straight segment or a piece of a corner
//! blend, each posed at a parameter `t ∈ [0, 1]` and bounded per link and per pair over any
//! parameter interval.
//!
//! The bound is the one of docs/motion-bounds.md integrated along the motion: wherever the
//! robot is, `|∂p/∂q_k| ≤ r_{L,k}` for every point p of link L (and likewise for a pair's
//! distance), so over a parameter interval p moves at most `Σ_k r_{L,k}·TV_k`, `TV_k` the total
//! variation of joint k there. On a segment `TV_k = |Δq_k|·w`; on a blend it is
//! `Blend::variation` — a joint that moves out and back counts both ways, which the chord
//! between the interval's ends would miss.

use argus_checker::MotionPath;

use crate::blend_piece::BlendPiece;

/// A motion parameterised over `[0, 1]` (see the module docs).
pub(super) trait Sweep {
    /// The configuration at `t`, into `q` (cleared first).
    fn pose(&self, t: f64, q: &mut Vec<f64>);

    /// Per travel bound `bounds[i]` (per joint, metres per radian or metre), how far the
    /// motion moves it over the whole parameter range, into `out` (cleared first). A joint
    /// that does not move adds nothing, even where its bound is infinite.
    /// `tv`: scratch for per-joint variations (every method below takes it).
    fn total(&self, bounds: &[Vec<f64>], tv: &mut Variations, out: &mut Vec<f64>);

    /// Per travel bound, the margin that certifies `interval` by its midpoint: the larger of
    /// the travels over its two halves, into `out` (cleared first). `total` holds
    /// [`Sweep::total`]'s answer.
    fn half_margins(
        &self,
        bounds: &[Vec<f64>],
        total: &[f64],
        interval: (f64, f64),
        tv: &mut Variations,
        out: &mut Vec<f64>,
    );

    /// The largest travel of any bound over `interval` (below the step the check gives up);
    /// `largest` is the largest of [`Sweep::total`]'s answer.
    fn interval_travel(
        &self,
        bounds: &[Vec<f64>],
        largest: f64,
        interval: (f64, f64),
        tv: &mut Variations,
    ) -> f64;
}

/// Per-joint variations of two parameter intervals (the halves of one), reused across checks.
pub(crate) type Variations = [Vec<f64>; 2];

/// The straight segment `a → b`.
pub(super) struct Line<'a> {
    pub a: &'a [f64],
    pub b: &'a [f64],
}

impl Sweep for Line<'_> {
    fn pose(&self, t: f64, q: &mut Vec<f64>) {
        q.clear();
        q.extend(self.a.iter().zip(self.b).map(|(x, y)| x + t * (y - x)));
    }

    fn total(&self, bounds: &[Vec<f64>], _: &mut Variations, out: &mut Vec<f64>) {
        out.clear();
        out.extend(bounds.iter().map(|r| {
            r.iter()
                .zip(self.a.iter().zip(self.b))
                .filter(|(_, (x, y))| x != y)
                .map(|(r, (x, y))| r * (y - x).abs())
                .sum::<f64>()
        }));
    }

    /// Half the interval's width times the whole travel (both halves are equal).
    fn half_margins(
        &self,
        _: &[Vec<f64>],
        total: &[f64],
        (t0, t1): (f64, f64),
        _: &mut Variations,
        out: &mut Vec<f64>,
    ) {
        let grow = 0.5 * (t1 - t0);
        out.clear();
        out.extend(total.iter().map(|t| grow * t));
    }

    fn interval_travel(
        &self,
        _: &[Vec<f64>],
        largest: f64,
        (t0, t1): (f64, f64),
        _: &mut Variations,
    ) -> f64 {
        largest * (t1 - t0)
    }
}

/// `Σ_k r_k·tv_k` over the joints that move (a zero variation adds nothing, even times an
/// infinite bound).
fn weighted(r: &[f64], tv: &[f64]) -> f64 {
    r.iter()
        .zip(tv)
        .filter(|(_, v)| **v != 0.0)
        .map(|(r, v)| r * v)
        .sum()
}

/// Sizes `v` for `dof` joints (no allocation once it has them).
fn fit(v: &mut Vec<f64>, dof: usize) -> &mut [f64] {
    v.resize(dof, 0.0);
    &mut v[..]
}

/// A piece of a blend.
impl Sweep for BlendPiece<'_> {
    fn pose(&self, t: f64, q: &mut Vec<f64>) {
        let dof = self.blend().dof();
        MotionPath::pose(self, t, fit(q, dof));
    }

    fn total(&self, bounds: &[Vec<f64>], tv: &mut Variations, out: &mut Vec<f64>) {
        let whole = fit(&mut tv[0], self.blend().dof());
        self.variation(0.0, 1.0, whole);
        out.clear();
        out.extend(bounds.iter().map(|r| weighted(r, whole)));
    }

    fn half_margins(
        &self,
        bounds: &[Vec<f64>],
        _: &[f64],
        (t0, t1): (f64, f64),
        tv: &mut Variations,
        out: &mut Vec<f64>,
    ) {
        let dof = self.blend().dof();
        let [first, second] = tv;
        let (first, second) = (fit(first, dof), fit(second, dof));
        let mid = 0.5 * (t0 + t1);
        self.variation(t0, mid, first);
        self.variation(mid, t1, second);
        out.clear();
        out.extend(
            bounds
                .iter()
                .map(|r| weighted(r, first).max(weighted(r, second))),
        );
    }

    fn interval_travel(
        &self,
        bounds: &[Vec<f64>],
        _: f64,
        (t0, t1): (f64, f64),
        tv: &mut Variations,
    ) -> f64 {
        let whole = fit(&mut tv[0], self.blend().dof());
        self.variation(t0, t1, whole);
        bounds
            .iter()
            .map(|r| weighted(r, whole))
            .fold(0.0, f64::max)
    }
}
