//! Toy worlds for planner tests: disc (ball) and box obstacles directly in joint space.
#![allow(dead_code)]

use argus_planner::{Counted, DiscreteMotion, JointSpace, StateValidity};

/// Resolution of the planners' motion checks in these tests.
pub const RES: f64 = 0.01;

/// Obstacles in joint space: balls `(centre, radius)` and axis-aligned boxes `(lo, hi)`.
#[derive(Debug, Clone, Default)]
pub struct World {
    pub balls: Vec<(Vec<f64>, f64)>,
    pub boxes: Vec<(Vec<f64>, Vec<f64>)>,
}

impl World {
    /// Every obstacle grown by `m` (balls by radius, boxes on every side).
    pub fn inflated(&self, m: f64) -> World {
        World {
            balls: self.balls.iter().map(|(c, r)| (c.clone(), r + m)).collect(),
            boxes: self
                .boxes
                .iter()
                .map(|(lo, hi)| {
                    (
                        lo.iter().map(|x| x - m).collect(),
                        hi.iter().map(|x| x + m).collect(),
                    )
                })
                .collect(),
        }
    }
}

impl StateValidity for World {
    fn is_valid(&self, q: &[f64]) -> bool {
        let in_ball = self
            .balls
            .iter()
            .any(|(c, r)| c.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() <= r * r);
        let in_box = self.boxes.iter().any(|(lo, hi)| {
            q.iter()
                .zip(lo.iter().zip(hi))
                .all(|(x, (l, h))| *x >= *l && *x <= *h)
        });
        !(in_ball || in_box)
    }
}

/// The planners' checker: the world inflated by `RES` (so dense re-checks of the true world
/// cannot find a collision between two checked states), counted per state and per motion.
pub type Checker = Counted<DiscreteMotion<Counted<World>>>;

pub fn checker(space: &JointSpace, world: &World) -> Checker {
    let inner = Counted::new(world.inflated(RES));
    Counted::new(DiscreteMotion::new(space.clone(), inner, RES).unwrap())
}

/// Dense re-check of a path against the true (uninflated) world at a tenth of `RES`.
pub fn assert_path_valid(
    space: &JointSpace,
    world: &World,
    path: &[Vec<f64>],
    start: &[f64],
    goal: &[f64],
) {
    assert!(path.len() >= 2, "path has {} waypoints", path.len());
    assert_eq!(path[0], start);
    assert_eq!(path[path.len() - 1], goal);
    let mut q = vec![0.0; space.dof()];
    for w in path.windows(2) {
        assert!(space.validate(&w[0]).is_ok());
        let n = (space.distance(&w[0], &w[1]) / (RES / 10.0))
            .ceil()
            .max(1.0) as usize;
        for i in 0..=n {
            space.interpolate(&w[0], &w[1], i as f64 / n as f64, &mut q);
            assert!(world.is_valid(&q), "path state {q:?} is in collision");
        }
    }
}

/// The unit square with three discs; start left, goal right.
pub fn discs_2d() -> (JointSpace, World, Vec<f64>, Vec<f64>) {
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let world = World {
        balls: vec![
            (vec![0.5, 0.5], 0.2),
            (vec![0.25, 0.2], 0.12),
            (vec![0.75, 0.8], 0.12),
        ],
        boxes: vec![],
    };
    (space, world, vec![0.05, 0.5], vec![0.95, 0.5])
}

/// A narrow-gap 2-D world: a wall at x in [0.45, 0.55] with a gap at y in [0.45, 0.55].
pub fn gap_2d() -> (JointSpace, World, Vec<f64>, Vec<f64>) {
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let world = World {
        balls: vec![],
        boxes: vec![
            (vec![0.45, 0.0], vec![0.55, 0.42]),
            (vec![0.45, 0.58], vec![0.55, 1.0]),
        ],
    };
    (space, world, vec![0.1, 0.8], vec![0.9, 0.8])
}

/// A wall spanning the whole square: start and goal are separated.
pub fn wall_2d() -> (JointSpace, World, Vec<f64>, Vec<f64>) {
    let space = JointSpace::uniform(2, 0.0, 1.0).unwrap();
    let world = World {
        balls: vec![],
        boxes: vec![(vec![0.45, -1.0], vec![0.55, 2.0])],
    };
    (space, world, vec![0.1, 0.5], vec![0.9, 0.5])
}

/// A 6-D cube [-1, 1]^6 with a central ball and two boxes.
pub fn boxes_6d() -> (JointSpace, World, Vec<f64>, Vec<f64>) {
    let space = JointSpace::uniform(6, -1.0, 1.0).unwrap();
    let world = World {
        balls: vec![(vec![0.0; 6], 0.5)],
        boxes: vec![
            (
                vec![0.3, -1.0, -1.0, -1.0, -0.2, -1.0],
                vec![0.5, 0.2, 1.0, 1.0, 0.2, 1.0],
            ),
            (
                vec![-0.6, -0.2, -1.0, -1.0, -1.0, -1.0],
                vec![-0.4, 1.0, 1.0, 1.0, 1.0, 1.0],
            ),
        ],
    };
    (
        space,
        world,
        vec![-0.8, 0.0, 0.0, 0.0, 0.0, 0.0],
        vec![0.8, 0.0, 0.0, 0.0, 0.0, 0.0],
    )
}

/// A 6-D slab on joint 0 that separates start and goal.
pub fn wall_6d() -> (JointSpace, World, Vec<f64>, Vec<f64>) {
    let space = JointSpace::uniform(6, -1.0, 1.0).unwrap();
    let world = World {
        balls: vec![],
        boxes: vec![(
            vec![-0.1, -2.0, -2.0, -2.0, -2.0, -2.0],
            vec![0.1, 2.0, 2.0, 2.0, 2.0, 2.0],
        )],
    };
    (
        space,
        world,
        vec![-0.8, 0.0, 0.0, 0.0, 0.0, 0.0],
        vec![0.8, 0.0, 0.0, 0.0, 0.0, 0.0],
    )
}
