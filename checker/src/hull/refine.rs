//! Queries refined inside partial leaves: each partial leaf's 4 × 4 × 4 sub-boxes, decided
//! by the build's own tests on first use and remembered.
//!
//! A leaf the build kept without deciding it (some of its points may lie outside H) is split
//! twice more on first query: its octants, then theirs, each tested as the build tests a node
//! (footprints against the same tables, per-camera states passed down). A sub-box is dropped
//! only by one of the build's two proofs, and the sub-boxes cover the leaf, so a sphere that
//! meets H inside the leaf meets a kept sub-box: a query that finds none has proved the sphere
//! misses H there. The 64 answers of a leaf fill one word, computed once per leaf and shared
//! by every query on the hull (racing threads compute the same word).

use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::Point3;

use super::build::{CameraSets, Decision, decide};

/// Sub-boxes per leaf edge.
pub(crate) const SUB: u32 = 4;

/// The build's tables and the remembered sub-box words of the partial leaves.
pub(crate) struct Refiner {
    cams: Vec<CameraSets>,
    needed: usize,
    /// The build's tolerance (with its rounding allowance).
    tol: f64,
    /// Per partial leaf (by ordinal): bit `x + 4y + 16z` set when that sub-box is kept.
    words: Vec<AtomicU64>,
    /// Per 64 partial leaves: which words are computed.
    done: Vec<AtomicU64>,
}

impl Clone for Refiner {
    fn clone(&self) -> Self {
        let copy = |v: &[AtomicU64]| {
            v.iter()
                .map(|w| AtomicU64::new(w.load(Ordering::Acquire)))
                .collect()
        };
        // Flags first, then words (do not swap): a flag loaded set (Acquire) guarantees that
        // its word, loaded after it, is the stored one.
        let done = copy(&self.done);
        Refiner {
            cams: self.cams.clone(),
            needed: self.needed,
            tol: self.tol,
            words: copy(&self.words),
            done,
        }
    }
}

impl PartialEq for Refiner {
    /// The same tables (the remembered words follow from them).
    fn eq(&self, o: &Self) -> bool {
        self.cams == o.cams
            && self.needed == o.needed
            && self.tol == o.tol
            && self.words.len() == o.words.len()
    }
}

impl std::fmt::Debug for Refiner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Refiner")
            .field("cameras", &self.cams.len())
            .field("needed", &self.needed)
            .field("tol", &self.tol)
            .field("partial_leaves", &self.words.len())
            .finish_non_exhaustive()
    }
}

/// Squared distance from `c` to the box `[lo, hi]`.
#[inline]
pub(crate) fn box_distance2(lo: &Point3<f64>, hi: &Point3<f64>, c: &Point3<f64>) -> f64 {
    let mut d2 = 0.0;
    for a in 0..3 {
        let e = if c[a] < lo[a] {
            lo[a] - c[a]
        } else if c[a] > hi[a] {
            c[a] - hi[a]
        } else {
            0.0
        };
        d2 += e * e;
    }
    d2
}

/// Sub-box `(i, j, k)` of `n` per edge of `[lo, hi]` (`n` a power of two: the corners of a
/// coarser sub-box are those of its finer ones exactly).
#[inline]
pub(crate) fn sub_box(
    lo: &Point3<f64>,
    hi: &Point3<f64>,
    idx: [u32; 3],
    n: u32,
) -> (Point3<f64>, Point3<f64>) {
    let f = 1.0 / f64::from(n);
    let at = |a: usize, i: u32| {
        if i == n {
            hi[a]
        } else {
            lo[a] + (hi[a] - lo[a]) * (f * f64::from(i))
        }
    };
    (
        Point3::new(at(0, idx[0]), at(1, idx[1]), at(2, idx[2])),
        Point3::new(at(0, idx[0] + 1), at(1, idx[1] + 1), at(2, idx[2] + 1)),
    )
}

impl Refiner {
    /// The refiner of a build over `cams` (`needed`, `tol` as given to the build) for
    /// `partial` partial leaves.
    pub(crate) fn new(cams: Vec<CameraSets>, needed: usize, tol: f64, partial: usize) -> Self {
        Refiner {
            cams,
            needed,
            tol: tol + 1e-6,
            words: (0..partial).map(|_| AtomicU64::new(0)).collect(),
            done: (0..partial.div_ceil(64))
                .map(|_| AtomicU64::new(0))
                .collect(),
        }
    }

    /// Number of cameras.
    pub(crate) fn cameras(&self) -> usize {
        self.cams.len()
    }

    /// The sub-box word of partial leaf `ordinal` with box `[lo, hi]`, computed on first use
    /// (`states`: at least 4 bytes per camera).
    #[inline]
    pub(crate) fn word(
        &self,
        ordinal: usize,
        lo: &Point3<f64>,
        hi: &Point3<f64>,
        states: &mut [u8],
    ) -> u64 {
        let (flag, bit) = (&self.done[ordinal / 64], 1u64 << (ordinal % 64));
        if flag.load(Ordering::Acquire) & bit != 0 {
            return self.words[ordinal].load(Ordering::Relaxed);
        }
        let w = self.compute(lo, hi, states);
        self.words[ordinal].store(w, Ordering::Relaxed);
        flag.fetch_or(bit, Ordering::Release);
        w
    }

    /// The 64 sub-box answers of the leaf `[lo, hi]`.
    fn compute(&self, lo: &Point3<f64>, hi: &Point3<f64>, states: &mut [u8]) -> u64 {
        let n = self.cams.len();
        let (root, rest) = states.split_at_mut(n);
        let (leaf, rest) = rest.split_at_mut(n);
        let (octant, rest) = rest.split_at_mut(n);
        let sub = &mut rest[..n];
        root.fill(0);
        let bit = |i: [u32; 3]| 1u64 << (i[0] + SUB * i[1] + SUB * SUB * i[2]);
        let child = |o: [u32; 3], s: u32| [0, 1, 2].map(|a| 2 * o[a] + (s >> a & 1));
        let tol = self.tol;
        match decide(&self.cams, self.needed, lo, hi, tol, root, leaf) {
            Decision::Drop => return 0,
            Decision::Keep => return u64::MAX,
            Decision::Split => {}
        }
        let mut word = 0u64;
        for o in 0..8u32 {
            let oi = [0, 1, 2].map(|a| o >> a & 1);
            let (olo, ohi) = sub_box(lo, hi, oi, 2);
            match decide(&self.cams, self.needed, &olo, &ohi, tol, leaf, octant) {
                Decision::Drop => {}
                Decision::Keep => {
                    for s in 0..8 {
                        word |= bit(child(oi, s));
                    }
                }
                Decision::Split => {
                    for s in 0..8 {
                        let si = child(oi, s);
                        let (slo, shi) = sub_box(lo, hi, si, SUB);
                        // The finest level: kept unless dropped by a proof.
                        if !matches!(
                            decide(&self.cams, self.needed, &slo, &shi, tol, octant, sub),
                            Decision::Drop
                        ) {
                            word |= bit(si);
                        }
                    }
                }
            }
        }
        word
    }
}
