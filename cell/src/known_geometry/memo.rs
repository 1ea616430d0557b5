//! A bounded memo of motion verdicts keyed by the exact bits of the end points.
//!
//! The known-geometry side of a motion check depends only on the motion's end points and on
//! the (immutable) geometry, never on camera frames. The replanner re-validates the same
//! remaining segments on every frame set and Lazy PRM re-checks its roadmap edges in every
//! frame generation, so remembering the verdict of `(a, b)` turns those repeats into a lookup.
//!
//! The table is direct-mapped with a fixed number of slots allocated once: a motion hashes to
//! one slot, and a slot holds one motion, the most recent one stored there. A lookup answers
//! only when the stored end points are bit for bit those asked about (`a` and `b` in that
//! order), so a memoised verdict is always the verdict the check itself gives for that exact
//! query; anything else is a miss and the check runs. No allocation per query.

use std::sync::Mutex;

/// Default number of slots (each holds one motion's end points and verdict).
pub(crate) const DEFAULT_SLOTS: usize = 4096;

struct Table {
    /// End point length the table was laid out for (0 until the first store).
    dof: usize,
    /// `slots × 2·dof` key bits: `a` then `b` per slot.
    keys: Vec<u64>,
    /// Per slot: the verdict, if the slot holds a motion.
    slots: Vec<Option<bool>>,
}

/// The memo (see the module docs). `Sync`; cloning gives an empty memo of the same size.
pub(crate) struct MotionMemo {
    capacity: usize,
    table: Mutex<Table>,
}

impl std::fmt::Debug for MotionMemo {
    /// The size only (the table holds thousands of keys).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MotionMemo")
            .field("capacity", &self.capacity)
            .finish_non_exhaustive()
    }
}

impl Clone for MotionMemo {
    fn clone(&self) -> Self {
        self.emptied()
    }
}

impl Default for MotionMemo {
    fn default() -> Self {
        Self::new(DEFAULT_SLOTS)
    }
}

/// FNV-1a style mix of the end points' bits (the slot index; equality is checked in full).
fn hash(a: &[f64], b: &[f64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for x in a.iter().chain(b) {
        h ^= x.to_bits();
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        h ^= h >> 29;
    }
    h
}

impl MotionMemo {
    /// An empty memo with `capacity` slots (at least 1); the key store is allocated at the
    /// first store, once the number of joints is known.
    pub(crate) fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        MotionMemo {
            capacity,
            table: Mutex::new(Table {
                dof: 0,
                keys: Vec::new(),
                slots: Vec::new(),
            }),
        }
    }

    /// An empty memo of the same size.
    pub(crate) fn emptied(&self) -> Self {
        Self::new(self.capacity)
    }

    fn slot_of(&self, a: &[f64], b: &[f64]) -> usize {
        (hash(a, b) % self.capacity as u64) as usize
    }

    /// The stored verdict of exactly `a → b`, if it is in the table.
    pub(crate) fn get(&self, a: &[f64], b: &[f64]) -> Option<bool> {
        if a.len() != b.len() {
            return None;
        }
        let i = self.slot_of(a, b);
        let t = self.table.lock().ok()?;
        if t.dof != a.len() || t.dof == 0 {
            return None;
        }
        let verdict = t.slots.get(i).copied().flatten()?;
        let key = t.keys.get(i * 2 * t.dof..(i + 1) * 2 * t.dof)?;
        let same = key
            .iter()
            .zip(a.iter().chain(b))
            .all(|(k, x)| *k == x.to_bits());
        same.then_some(verdict)
    }

    /// Stores the verdict of `a → b`, replacing whatever its slot held. End points of a
    /// different length than the table's are not stored.
    pub(crate) fn put(&self, a: &[f64], b: &[f64], verdict: bool) {
        if a.len() != b.len() || a.is_empty() {
            return;
        }
        let i = self.slot_of(a, b);
        let Ok(mut t) = self.table.lock() else {
            return;
        };
        if t.dof == 0 {
            t.dof = a.len();
            t.keys = vec![0; self.capacity * 2 * a.len()];
            t.slots = vec![None; self.capacity];
        }
        if t.dof != a.len() {
            return;
        }
        let dof = t.dof;
        for (k, x) in t.keys[i * 2 * dof..(i + 1) * 2 * dof]
            .iter_mut()
            .zip(a.iter().chain(b))
        {
            *k = x.to_bits();
        }
        t.slots[i] = Some(verdict);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_only_the_exact_query() {
        let m = MotionMemo::new(1);
        let (a, b) = ([0.0, 1.0], [0.5, -1.0]);
        assert_eq!(m.get(&a, &b), None);
        m.put(&a, &b, false);
        assert_eq!(m.get(&a, &b), Some(false));
        // Reversed, or one bit away: a miss, not the stored verdict.
        assert_eq!(m.get(&b, &a), None);
        let nudged = [f64::from_bits(0.5f64.to_bits() + 1), -1.0];
        assert_eq!(m.get(&a, &nudged), None);
        assert_eq!(m.get(&[0.0], &[0.5]), None);
        // One slot: a new motion evicts the old one.
        m.put(&b, &a, true);
        assert_eq!(m.get(&b, &a), Some(true));
        assert_eq!(m.get(&a, &b), None);
        // -0.0 and 0.0 are different keys (the check may treat them alike; the memo need not).
        assert_eq!(m.get(&[-0.0, 1.0], &[0.5, -1.0]), None);
        // A clone starts empty.
        assert_eq!(m.clone().get(&b, &a), None);
    }
}
