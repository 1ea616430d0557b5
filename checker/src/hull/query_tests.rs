//! Queries and motions against hand-made hulls, by brute force: the robot's pieces sampled
//! point by point (surface and interior) at the configuration, or at dense configurations
//! along the motion.

use nalgebra::Point3;

use super::ThetaHull;
use super::build::BuildStats;
use super::grid::Node;
use super::motion::PARALLEL_AFTER;
use super::tests::samples;
use crate::camera::{Camera, Intrinsics};
use crate::geometry::WorkspaceBox;
use crate::lcg::Lcg;
use crate::robot::LoadOptions;
use crate::robot::fixtures::{TWO_LINK_ARM, load_str};
use crate::{Checker, CheckerConfig, Method};

fn checker() -> Checker {
    let robot = load_str(TWO_LINK_ARM, &LoadOptions::default());
    let k = Intrinsics::centred(200.0, 320, 240);
    let cam = |name: &str, p: [f64; 3]| {
        Camera::new(
            name,
            k,
            None,
            Camera::pose_look_at(p, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap(),
        )
        .unwrap()
    };
    let ws = WorkspaceBox::new(
        Point3::new(-1.7, -1.7, -0.3),
        Point3::new(1.7, 1.7, 0.5),
        0.02,
    )
    .unwrap();
    let config = CheckerConfig {
        method: Method::Hull,
        hull_voxel_m: 0.04,
        ..CheckerConfig::default()
    };
    Checker::new(
        robot,
        vec![cam("a", [0.5, -4.0, 5.0]), cam("b", [-4.0, 0.5, 5.0])],
        ws,
        config,
    )
    .unwrap()
    .0
}

/// A hull of random voxel clusters.
fn random_hull(ch: &Checker, rng: &mut Lcg, clusters: usize) -> ThetaHull {
    let mut grid = ch.empty_hull_grid(0.0).unwrap();
    let d = grid.dims();
    for _ in 0..clusters {
        let level = (rng.next() * 2.0) as u8;
        let index = [0, 1, 2].map(|a| (rng.next() * f64::from(d[a] >> level)) as u32);
        grid.fill(Node { level, index }, false);
    }
    grid.finish();
    ThetaHull {
        grid: std::sync::Arc::new(grid),
        tolerance_px: 0.0,
        stats: BuildStats::default(),
        reach: 0.0,
        refiner: None,
    }
}

/// Per piece, points of the piece in its link frame.
fn robot_points(ch: &Checker, rng: &mut Lcg) -> Vec<(usize, Vec<Point3<f64>>)> {
    ch.geometry()
        .pieces()
        .iter()
        .map(|lp| {
            let all = samples(&lp.piece, rng, 60);
            // Interior points come first; faces and vertices thinned to about 100 in all.
            let step = (all.len() / 100).max(1);
            (lp.link, all.into_iter().step_by(step).collect())
        })
        .collect()
}

/// Whether some sampled robot point at `q` lies in an occupied voxel.
fn points_meet(
    ch: &Checker,
    pts: &[(usize, Vec<Point3<f64>>)],
    hull: &ThetaHull,
    q: &[f64],
) -> bool {
    let mut poses = Vec::new();
    ch.robot().link_poses(q, &mut poses);
    pts.iter()
        .any(|(l, ps)| ps.iter().any(|p| hull.contains(&(poses[*l] * p))))
}

fn random_q(rng: &mut Lcg) -> [f64; 2] {
    [rng.range(-3.0, 3.0), rng.range(-2.0, 2.0)]
}

#[test]
fn a_configuration_whose_points_meet_the_hull_is_never_free() {
    let ch = checker();
    let mut rng = Lcg(21);
    let pts = robot_points(&ch, &mut rng);
    let mut s = ch.scratch();
    let (mut met, mut free) = (0, 0);
    for h in 0..20 {
        let hull = random_hull(&ch, &mut rng, 10 + h * 5);
        for _ in 0..100 {
            let q = random_q(&mut rng);
            ch.robot().link_poses(&q, &mut s.poses);
            let answer = ch.hull_free_at_poses(&hull, false, 0.0, &mut s);
            if points_meet(&ch, &pts, &hull, &q) {
                met += 1;
                assert!(!answer, "q {q:?} meets the hull but is reported free");
            } else {
                free += usize::from(answer);
            }
        }
    }
    assert!(met > 100 && free > 100, "met {met}, free {free}");
}

/// Dense configurations along `a → b`, each tested by the cover and by points.
fn dense_meets(
    ch: &Checker,
    pts: &[(usize, Vec<Point3<f64>>)],
    hull: &ThetaHull,
    a: &[f64; 2],
    b: &[f64; 2],
) -> bool {
    let mut s = ch.scratch();
    (0..=400).any(|k| {
        let t = f64::from(k) / 400.0;
        let q = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        ch.robot().link_poses(&q, &mut s.poses);
        !ch.hull_free_at_poses(hull, false, 0.0, &mut s) || points_meet(ch, pts, hull, &q)
    })
}

#[test]
fn motions_reported_free_have_no_dense_sample_in_the_hull_and_a_broken_bound_is_caught() {
    let ch = checker();
    let mut rng = Lcg(22);
    let pts = robot_points(&ch, &mut rng);
    let mut s = ch.scratch();
    let (mut free, mut blocked, mut caught) = (0, 0, 0);
    for h in 0..30 {
        let hull = random_hull(&ch, &mut rng, 4 + h % 8);
        for _ in 0..20 {
            let (a, b) = (random_q(&mut rng), random_q(&mut rng));
            let m = ch.hull_motion(&hull, &a, &b, &mut s);
            let brute = dense_meets(&ch, &pts, &hull, &a, &b);
            if m.free {
                free += 1;
                assert!(
                    !brute,
                    "motion {a:?} -> {b:?} reported free but a dense sample meets the hull"
                );
            } else {
                blocked += 1;
            }
            // The same check with the speed bound cut to a twentieth must let some motion
            // through that the dense samples refute (the test can fail).
            let broken = ch.hull_motion_scaled(&hull, &a, &b, 0.05, PARALLEL_AFTER, &mut s);
            caught += usize::from(broken.free && brute);
        }
    }
    assert!(free > 50 && blocked > 50, "free {free}, blocked {blocked}");
    assert!(caught > 0, "a bound too small by 20x went unnoticed");
}

#[test]
fn motion_halves_side_by_side_give_the_serial_verdict_and_the_same_answer_every_time() {
    let ch = checker();
    let mut rng = Lcg(23);
    let (mut s, mut t) = (ch.scratch(), ch.scratch());
    let (mut split, mut free, mut blocked) = (0, 0, 0);
    for h in 0..20 {
        let hull = random_hull(&ch, &mut rng, 4 + h % 8);
        for _ in 0..20 {
            let (a, b) = (random_q(&mut rng), random_q(&mut rng));
            let serial = ch.hull_motion_scaled(&hull, &a, &b, 1.0, usize::MAX, &mut s);
            for after in [0, 3] {
                let halves = ch.hull_motion_scaled(&hull, &a, &b, 1.0, after, &mut s);
                assert_eq!(halves.free, serial.free, "{a:?} -> {b:?}");
                // Another scratch (and its spare) gives the same outcome, blocked parameter
                // and count: nothing depends on which half finishes first.
                let again = ch.hull_motion_scaled(&hull, &a, &b, 1.0, after, &mut t);
                assert_eq!(again, halves, "{a:?} -> {b:?}");
                split += usize::from(halves.samples_checked != serial.samples_checked);
            }
            let halves = ch.hull_motion_scaled(&hull, &a, &b, 1.0, 0, &mut s);
            free += usize::from(halves.free);
            blocked += usize::from(!halves.free);
        }
    }
    assert!(free > 50 && blocked > 50, "free {free}, blocked {blocked}");
    // Blocked motions stop at a different interval when halved: the halves really ran.
    assert!(split > 10, "{split}");
}

/// `a → m → b` at constant speed in the parameter: a corner, each joint's variation the sum
/// over the two legs.
struct Corner {
    a: [f64; 2],
    m: [f64; 2],
    b: [f64; 2],
}

impl Corner {
    fn at(&self, t: f64, k: usize) -> f64 {
        if t <= 0.5 {
            self.a[k] + 2.0 * t * (self.m[k] - self.a[k])
        } else {
            self.m[k] + (2.0 * t - 1.0) * (self.b[k] - self.m[k])
        }
    }
}

impl crate::MotionPath for Corner {
    fn pose(&self, t: f64, q: &mut [f64]) {
        for (k, x) in q.iter_mut().enumerate() {
            *x = self.at(t, k);
        }
    }

    fn variation(&self, t0: f64, t1: f64, out: &mut [f64]) {
        let c = 0.5f64.clamp(t0, t1);
        for (k, o) in out.iter_mut().enumerate() {
            *o = (self.at(c, k) - self.at(t0, k)).abs() + (self.at(t1, k) - self.at(c, k)).abs();
        }
    }

    fn control_points(&self) -> [&[f64]; 3] {
        [&self.a, &self.m, &self.b]
    }
}

#[test]
fn path_halves_side_by_side_give_the_serial_verdict() {
    let ch = checker();
    let mut rng = Lcg(24);
    let (mut s, mut t) = (ch.scratch(), ch.scratch());
    let (mut free, mut blocked) = (0, 0);
    for h in 0..15 {
        let hull = random_hull(&ch, &mut rng, 4 + h % 8);
        for _ in 0..15 {
            let path = Corner {
                a: random_q(&mut rng),
                m: random_q(&mut rng),
                b: random_q(&mut rng),
            };
            let serial = ch.hull_path_scaled(&hull, &path, 1.0, usize::MAX, &mut s);
            let halves = ch.hull_path_scaled(&hull, &path, 1.0, 0, &mut s);
            assert_eq!(halves.free, serial.free);
            assert_eq!(ch.hull_path_scaled(&hull, &path, 1.0, 0, &mut t), halves);
            free += usize::from(halves.free);
            blocked += usize::from(!halves.free);
        }
    }
    assert!(free > 20 && blocked > 20, "free {free}, blocked {blocked}");
}

#[test]
fn an_empty_hull_frees_everything_inside_the_box() {
    let ch = checker();
    let mut rng = Lcg(23);
    let hull = random_hull(&ch, &mut rng, 0);
    let mut s = ch.scratch();
    let m = ch.hull_motion(&hull, &[-2.5, -1.5], &[2.5, 1.5], &mut s);
    assert!(m.free, "{m:?}");
    // A short motion: a few intervals (the box rule uses the global travel bound).
    let m = ch.hull_motion(&hull, &[0.0, -1.5], &[0.3, -1.2], &mut s);
    assert!(m.free && m.samples_checked <= 8, "{m:?}");
}

#[test]
fn the_reach_dilates_the_hull_also_outside_the_box() {
    let ch = checker();
    // One occupied leaf just outside the grown box, beyond the arm's tip at q = (0, 0)
    // (which reaches x = 1.55 m; the box ends at 1.72 m).
    let reach = 0.3;
    let mut grid = ch.empty_hull_grid(reach).unwrap();
    let p = Point3::new(1.8, 0.0, 0.1);
    let leaf = grid
        .leaf_of(&p)
        .expect("inside the grid grown by the reach");
    grid.fill(
        Node {
            level: 0,
            index: leaf,
        },
        false,
    );
    grid.finish();
    let mut hull = ThetaHull {
        grid: std::sync::Arc::new(grid),
        tolerance_px: 0.0,
        stats: BuildStats::default(),
        reach,
        refiner: None,
    };
    let mut s = ch.scratch();
    let q = [0.0, 0.0];
    ch.robot().link_poses(&q, &mut s.poses);
    assert!(
        !ch.hull_free_at_poses(&hull, false, 0.0, &mut s),
        "within the reach"
    );
    let m = ch.hull_motion(&hull, &[0.4, 0.0], &q, &mut s);
    assert!(!m.free, "{m:?}");
    // Without the reach the same voxel is too far.
    hull.reach = 0.0;
    ch.robot().link_poses(&q, &mut s.poses);
    assert!(ch.hull_free_at_poses(&hull, false, 0.0, &mut s));
}

/// The exact descent (every inner sphere that meets H opened down to the leaves): the
/// reference the grown query's shortcut is compared with.
fn exact_grown_hit(
    ch: &Checker,
    hull: &ThetaHull,
    poses: &[nalgebra::Isometry3<f64>],
    grow: &[f64],
) -> bool {
    let mut states = vec![0u8; ThetaHull::scratch_len(hull.refiner_cameras())];
    ch.cover.pieces().iter().any(|pc| {
        let g = grow[pc.link] + hull.reach();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let s = &pc.nodes[i];
            let c = poses[pc.link] * s.centre;
            if hull.sphere_hit(&c, s.radius + g, &mut states).is_none() {
                continue;
            }
            if s.is_leaf() {
                return true;
            }
            stack.extend(s.children());
        }
        false
    })
}

#[test]
fn a_grown_cover_reported_clear_keeps_every_piece_point_its_growth_from_the_hull() {
    // Grown queries take small inner spheres for their leaves. A clear answer must still
    // mean that no point of any piece, grown by its link's growth, reaches an occupied leaf
    // (sampled points, surface and interior), and must be clear under the exact descent too.
    let ch = checker();
    let mut rng = Lcg(23);
    let pts = robot_points(&ch, &mut rng);
    let mut s = ch.scratch();
    let (mut clear, mut met, mut shortcut_only) = (0, 0, 0);
    for h in 0..40 {
        let hull = random_hull(&ch, &mut rng, 6 + h % 20);
        assert_eq!(hull.reach(), 0.0);
        let grid = hull.grid();
        let boxes: Vec<_> = grid.leaves().map(|l| grid.leaf_box(l)).collect();
        for _ in 0..50 {
            let q = random_q(&mut rng);
            ch.robot().link_poses(&q, &mut s.poses);
            let grow: Vec<f64> = (0..s.poses.len()).map(|_| rng.range(0.0, 0.3)).collect();
            let mut order: Vec<usize> = (0..ch.cover.pieces().len()).collect();
            let answer = super::query::cover_hit(
                &ch.cover,
                &hull,
                &s.poses,
                Some(&grow),
                &mut order,
                &mut s.hull,
            );
            let exact = exact_grown_hit(&ch, &hull, &s.poses, &grow);
            let Some(_) = answer else {
                clear += 1;
                assert!(!exact, "q {q:?}: clear, but the exact descent meets H");
                let near = pts.iter().any(|(l, ps)| {
                    let g2 = grow[*l] * grow[*l];
                    ps.iter().any(|p| {
                        let w = s.poses[*l] * p;
                        boxes
                            .iter()
                            .any(|(lo, hi)| super::refine::box_distance2(lo, hi, &w) <= g2)
                    })
                });
                assert!(
                    !near,
                    "q {q:?}, growth {grow:?}: a grown piece point meets H"
                );
                continue;
            };
            met += 1;
            shortcut_only += usize::from(!exact);
        }
    }
    // Both answers occur, and the shortcut does report hits the exact descent clears (it is
    // looser, never tighter).
    assert!(clear > 100 && met > 100, "clear {clear}, met {met}");
    assert!(shortcut_only > 0, "the inner-sphere shortcut never fired");
}
