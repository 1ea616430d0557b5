//! Path post-processing: random shortcutting and a smoothing pass.
//!
//! Both only ever replace segments whose replacement passed [`MotionValidity`], so a valid
//! input path yields a valid output path; neither lengthens the path.

use std::collections::HashSet;

use rand::{Rng, RngExt};

use crate::space::JointSpace;
use crate::termination::Termination;
use crate::validity::MotionValidity;

/// Total joint-space length of a path (0 for fewer than two waypoints).
pub fn path_length(space: &JointSpace, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// `true` if every segment of `path` passes `validity` (a single waypoint is checked as a
/// zero-length motion; an empty path is invalid).
pub fn path_is_valid<M: MotionValidity>(validity: &M, path: &[Vec<f64>]) -> bool {
    match path {
        [] => false,
        [q] => validity.is_motion_valid(q, q),
        _ => path
            .windows(2)
            .all(|w| validity.is_motion_valid(&w[0], &w[1])),
    }
}

/// Random shortcutting: `attempts` times, pick two non-adjacent waypoints `i < j` at random and,
/// if the straight motion between them is valid, drop the waypoints in between.
///
/// A pair of waypoints refused once is not checked again (the validity is a function of the two
/// configurations, so a second check would only repeat the first); when every pair of the
/// current path has been refused, shortcutting stops early.
///
/// By the triangle inequality the result is never longer than the input. The input is assumed
/// valid; only the new straight segments are checked.
pub fn shortcut<M: MotionValidity, R: Rng + ?Sized>(
    validity: &M,
    path: &[Vec<f64>],
    attempts: usize,
    rng: &mut R,
) -> Vec<Vec<f64>> {
    shortcut_until(validity, path, attempts, rng, &Termination::unbounded())
}

/// [`shortcut`] that stops when `term`'s deadline passes (the path so far is valid: every
/// segment it replaced was checked).
pub fn shortcut_until<M: MotionValidity, R: Rng + ?Sized>(
    validity: &M,
    path: &[Vec<f64>],
    attempts: usize,
    rng: &mut R,
    term: &Termination,
) -> Vec<Vec<f64>> {
    let mut walk = Shortcuts::new(path);
    walk.run(validity, attempts, rng, term);
    walk.path
}

/// A path being shortcut: each waypoint's identity, and the pairs of identities refused so
/// far, kept across passes so that no pair of unchanged waypoints is checked twice.
struct Shortcuts {
    path: Vec<Vec<f64>>,
    /// Each waypoint's identity: equal identities are equal configurations.
    ids: Vec<usize>,
    /// The next unused identity.
    next: usize,
    refused: HashSet<(usize, usize)>,
}

impl Shortcuts {
    fn new(path: &[Vec<f64>]) -> Self {
        Self {
            path: path.to_vec(),
            ids: (0..path.len()).collect(),
            next: path.len(),
            refused: HashSet::new(),
        }
    }

    /// Takes `moved`, the path with some waypoints moved (same length): a moved waypoint is a
    /// new one, so the pairs refused with it before say nothing about it now.
    fn replace(&mut self, moved: Vec<Vec<f64>>) {
        debug_assert_eq!(moved.len(), self.path.len());
        for ((old, new), id) in self.path.iter().zip(&moved).zip(&mut self.ids) {
            if old != new {
                *id = self.next;
                self.next += 1;
            }
        }
        self.path = moved;
    }

    /// `attempts` random shortcuts (see [`shortcut`]).
    fn run<M: MotionValidity, R: Rng + ?Sized>(
        &mut self,
        validity: &M,
        attempts: usize,
        rng: &mut R,
        term: &Termination,
    ) {
        let Self {
            path: out,
            ids,
            refused,
            ..
        } = self;
        for _ in 0..attempts {
            let n = out.len();
            if n < 3 || term.interrupted() {
                break;
            }
            let draw = |rng: &mut R| {
                let i = rng.random_range(0..n - 2);
                (i, rng.random_range(i + 2..n))
            };
            // A few redraws past refused pairs; an attempt that keeps drawing them is spent,
            // and shortcutting ends when every pair of the path has been refused.
            let fresh = |&(i, j): &(usize, usize)| !refused.contains(&(ids[i], ids[j]));
            let Some((i, j)) = (0..8).map(|_| draw(rng)).find(fresh) else {
                if (0..n - 2).all(|i| (i + 2..n).all(|j| !fresh(&(i, j)))) {
                    break;
                }
                continue;
            };
            if validity.is_motion_valid(&out[i], &out[j]) {
                out.drain(i + 1..j);
                ids.drain(i + 1..j);
            } else {
                refused.insert((ids[i], ids[j]));
            }
        }
    }
}

/// Smoothing: for `passes` sweeps over the interior waypoints, move each waypoint `q_i` toward
/// the midpoint of its neighbours by `factor` (in `(0, 1]`) when both new segments are valid and
/// the local length does not grow. Waypoints that become redundant are not removed (run
/// [`shortcut`] afterwards for that).
pub fn smooth<M: MotionValidity>(
    space: &JointSpace,
    validity: &M,
    path: &[Vec<f64>],
    passes: usize,
    factor: f64,
) -> Vec<Vec<f64>> {
    smooth_until(
        space,
        validity,
        path,
        passes,
        factor,
        &Termination::unbounded(),
    )
}

/// [`smooth`] that stops when `term`'s deadline passes.
pub fn smooth_until<M: MotionValidity>(
    space: &JointSpace,
    validity: &M,
    path: &[Vec<f64>],
    passes: usize,
    factor: f64,
    term: &Termination,
) -> Vec<Vec<f64>> {
    let mut out = path.to_vec();
    if out.len() < 3 || !(factor > 0.0 && factor <= 1.0) {
        return out;
    }
    let dof = space.dof();
    let mut mid = vec![0.0; dof];
    let mut cand = vec![0.0; dof];
    for _ in 0..passes {
        let mut changed = false;
        for i in 1..out.len() - 1 {
            if term.interrupted() {
                return out;
            }
            space.interpolate(&out[i - 1], &out[i + 1], 0.5, &mut mid);
            space.interpolate(&out[i], &mid, factor, &mut cand);
            let old = space.distance(&out[i - 1], &out[i]) + space.distance(&out[i], &out[i + 1]);
            let new = space.distance(&out[i - 1], &cand) + space.distance(&cand, &out[i + 1]);
            if new < old
                && validity.is_motion_valid(&out[i - 1], &cand)
                && validity.is_motion_valid(&cand, &out[i + 1])
            {
                out[i].copy_from_slice(&cand);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    out
}

/// Shortcutting followed by smoothing and a final shortcut sweep, with the given budgets. A
/// pair of waypoints refused by the first sweep is not checked again by the last unless
/// smoothing moved one of them.
///
/// Never returns a path longer than the input; every modified segment was checked.
pub fn simplify<M: MotionValidity, R: Rng + ?Sized>(
    space: &JointSpace,
    validity: &M,
    path: &[Vec<f64>],
    shortcut_attempts: usize,
    smooth_passes: usize,
    rng: &mut R,
) -> Vec<Vec<f64>> {
    let unbounded = Termination::unbounded();
    simplify_until(
        space,
        validity,
        path,
        shortcut_attempts,
        smooth_passes,
        rng,
        &unbounded,
    )
}

/// [`simplify`] that stops when `term`'s deadline passes, with the valid path reached so far.
pub fn simplify_until<M: MotionValidity, R: Rng + ?Sized>(
    space: &JointSpace,
    validity: &M,
    path: &[Vec<f64>],
    shortcut_attempts: usize,
    smooth_passes: usize,
    rng: &mut R,
    term: &Termination,
) -> Vec<Vec<f64>> {
    let mut walk = Shortcuts::new(path);
    walk.run(validity, shortcut_attempts, rng, term);
    walk.replace(smooth_until(
        space,
        validity,
        &walk.path,
        smooth_passes,
        0.5,
        term,
    ));
    // Pairs refused before smoothing whose waypoints it left in place are not asked again.
    walk.run(validity, shortcut_attempts / 4 + 1, rng, term);
    walk.path
}

#[cfg(test)]
mod tests {
    use super::Shortcuts;

    #[test]
    fn a_moved_waypoint_is_a_new_one() {
        let path: Vec<Vec<f64>> = (0..4).map(|k| vec![k as f64]).collect();
        let mut walk = Shortcuts::new(&path);
        walk.refused.insert((0, 2));
        walk.refused.insert((1, 3));
        let mut moved = path.clone();
        moved[2][0] = 2.5;
        walk.replace(moved.clone());
        assert_eq!(walk.path, moved);
        assert_eq!(walk.ids, vec![0, 1, 4, 3]);
        // (1, 3) still stands for the same two configurations; (0, 2) no longer names one.
        assert!(walk.refused.contains(&(walk.ids[1], walk.ids[3])));
        assert!(!walk.refused.contains(&(walk.ids[0], walk.ids[2])));
    }
}
