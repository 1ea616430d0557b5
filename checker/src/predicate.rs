//! The multi-camera collision predicate and the cases of Table 1, generalised to C cameras.
//!
//! `Coll = |{i : T_i ∩ O_i ≠ ∅}| ≥ C − θ  ∧  |{j : T_j ∩ (O_j ∪ P_j) ≠ ∅}| = C`.

/// What a generated robot image meets in one camera.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CameraHit {
    /// It touches obstacle pixels O.
    pub obstacle: bool,
    /// It touches pseudo-obstacle pixels P, or space this camera cannot vouch for (outside the
    /// image, the invalid area of a rectified image, the near plane, or points static geometry
    /// may hide from it), which counts as P.
    pub pseudo: bool,
    /// The part that counts as P because the camera cannot see it (included in `pseudo`).
    pub unseen: bool,
}

impl CameraHit {
    /// The camera shows some intersection.
    pub fn any(&self) -> bool {
        self.obstacle || self.pseudo
    }
}

/// The cases of Table 1, generalised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Case {
    /// Some camera shows no intersection at all: free.
    A,
    /// Every camera intersects, fewer than C − θ of them with obstacles: free.
    B,
    /// Every camera intersects, at least C − θ but not all with obstacles: collision.
    C,
    /// Every camera intersects obstacles: collision.
    D,
}

impl Case {
    /// Lower-case letter, as in the paper and the JSON output.
    pub fn as_str(&self) -> &'static str {
        match self {
            Case::A => "a",
            Case::B => "b",
            Case::C => "c",
            Case::D => "d",
        }
    }

    /// Whether the case is a collision.
    pub fn is_collision(&self) -> bool {
        matches!(self, Case::C | Case::D)
    }

    /// Parses `"a"` .. `"d"` (either case).
    pub fn parse(s: &str) -> Option<Case> {
        match s.to_ascii_lowercase().as_str() {
            "a" => Some(Case::A),
            "b" => Some(Case::B),
            "c" => Some(Case::C),
            "d" => Some(Case::D),
            _ => None,
        }
    }
}

impl std::fmt::Display for Case {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The case for per-camera hits with occlusion threshold `theta` (`theta < hits.len()`).
pub fn classify(hits: &[CameraHit], theta: usize) -> Case {
    let c = hits.len();
    if hits.iter().any(|h| !h.any()) {
        return Case::A;
    }
    let with_obstacle = hits.iter().filter(|h| h.obstacle).count();
    if with_obstacle == c {
        Case::D
    } else if with_obstacle + theta >= c {
        Case::C
    } else {
        Case::B
    }
}

/// Why a configuration is in collision (or the source of a free verdict).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reason {
    /// The images decided.
    Images,
    /// The robot's geometry leaves the grown workspace box; images were not needed.
    OutsideWorkspace,
}

impl Reason {
    /// `"images"` or `"outside_workspace"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Reason::Images => "images",
            Reason::OutsideWorkspace => "outside_workspace",
        }
    }
}

/// The full answer for one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Collision (not free).
    pub collision: bool,
    /// The Table 1 case of the images under the paper's predicate (computed even when the box
    /// rule decided); `None` under the θ-hull, which has no cases.
    pub case: Option<Case>,
    /// What decided.
    pub reason: Reason,
    /// Per-camera hits of the paper's predicate, in camera order (empty under the θ-hull).
    pub cameras: Vec<CameraHit>,
    /// Under the θ-hull: where the robot meets it, if it does.
    pub hull: Option<crate::hull::HullWitness>,
}

impl Verdict {
    /// `"outside"` when the robot leaves the workspace box (whatever the images say), else
    /// the case letter (`"a"` .. `"d"`), or `"hull"` under the θ-hull.
    pub fn case_str(&self) -> &'static str {
        if self.reason == Reason::OutsideWorkspace {
            return "outside";
        }
        self.case.map_or("hull", |c| c.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(o: bool, p: bool) -> CameraHit {
        CameraHit {
            obstacle: o,
            pseudo: p,
            unseen: false,
        }
    }

    /// All 16 rows of Table 1 (C = 2, θ = 1), straight from the paper.
    #[test]
    fn table_1_rows() {
        let rows = [
            (false, false, false, false, Case::A),
            (false, false, false, true, Case::A),
            (false, false, true, false, Case::A),
            (false, false, true, true, Case::A),
            (false, true, false, false, Case::A),
            (false, true, false, true, Case::B),
            (false, true, true, false, Case::C),
            (false, true, true, true, Case::C),
            (true, false, false, false, Case::A),
            (true, false, false, true, Case::C),
            (true, false, true, false, Case::D),
            (true, false, true, true, Case::D),
            (true, true, false, false, Case::A),
            (true, true, false, true, Case::C),
            (true, true, true, false, Case::D),
            (true, true, true, true, Case::D),
        ];
        for (o0, p0, o1, p1, case) in rows {
            assert_eq!(
                classify(&[hit(o0, p0), hit(o1, p1)], 1),
                case,
                "row {o0} {p0} {o1} {p1}"
            );
        }
    }

    #[test]
    fn generalised_cases() {
        let h = |o| hit(o, !o);
        // C = 4, θ = 2: two obstacle cameras suffice.
        assert_eq!(
            classify(&[h(true), h(true), h(false), h(false)], 2),
            Case::C
        );
        assert_eq!(
            classify(&[h(true), h(false), h(false), h(false)], 2),
            Case::B
        );
        // θ = 0 is the visual hull: only all-obstacle is a collision.
        assert_eq!(classify(&[h(true), h(true), h(false)], 0), Case::B);
        assert_eq!(classify(&[h(true), h(true), h(true)], 0), Case::D);
        assert_eq!(classify(&[h(true), hit(false, false), h(true)], 0), Case::A);
        assert!(!Case::B.is_collision() && Case::C.is_collision());
        assert_eq!(Case::parse("C"), Some(Case::C));
    }
}
