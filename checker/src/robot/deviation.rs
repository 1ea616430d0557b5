//! How far one kind of a robot's geometry reaches outside the other kind: where the geometry
//! argus checks with is smaller than what the robot really occupies, a planned motion can
//! bring the real robot into an obstacle the check never saw.

use nalgebra::Point3;
use rayon::prelude::*;

use super::model::{GeometrySource, RobotModel, link_shapes};
use crate::geometry::{ConvexPiece, PlacedShape, Shape, to_parry};

/// Per link, at most this many mesh vertices are measured (evenly strided).
const MAX_POINTS: usize = 4000;

/// One link's one-sided deviation.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkDeviation {
    /// The link.
    pub link: String,
    /// How far (m) the other geometry reaches outside the selected one: the largest distance
    /// from a point of the other geometry to the selected geometry (0 inside it).
    pub deviation: f64,
}

impl RobotModel {
    /// For every link with geometry of both kinds, how far `other`'s `other_source` geometry
    /// reaches outside this model's `source` geometry (links matched by name; `other` is the
    /// same description loaded with the other kind, or this model itself).
    ///
    /// The points measured lie on or inside the other geometry (mesh vertices, and the
    /// vertices of polytopes inscribed in primitives), and the selected geometry is taken as
    /// each shape's convex hull, so the figure never exceeds the true deviation.
    pub fn geometry_deviation(
        &self,
        source: GeometrySource,
        other: &RobotModel,
        other_source: GeometrySource,
    ) -> Vec<LinkDeviation> {
        self.links()
            .par_iter()
            .filter_map(|link| {
                let theirs = other.links().iter().find(|l| l.name == link.name)?;
                let deviation =
                    link_deviation(link_shapes(link, source), link_shapes(theirs, other_source))?;
                Some(LinkDeviation {
                    link: link.name.clone(),
                    deviation,
                })
            })
            .collect()
    }
}

/// How far `theirs` reaches outside `mine` (`None` when either is empty or `mine` has no
/// solid).
fn link_deviation(mine: &[PlacedShape], theirs: &[PlacedShape]) -> Option<f64> {
    if mine.is_empty() || theirs.is_empty() {
        return None;
    }
    // Each selected shape as its hull: planes for the cheap inside test, parry for the
    // distance of the points outside.
    let solids: Vec<_> = mine
        .iter()
        .filter_map(|s| {
            let (shape, fix) = to_parry(&s.shape)?;
            let planes = ConvexPiece::from_placed_exact(s).ok()?;
            Some((planes, shape, s.origin * fix))
        })
        .collect();
    if solids.is_empty() {
        return None;
    }
    let mut deviation: f64 = 0.0;
    for placed in theirs {
        let points: Vec<Point3<f64>> = match &placed.shape {
            Shape::Mesh(m) => {
                let stride = m.vertices.len().div_ceil(MAX_POINTS).max(1);
                m.vertices
                    .iter()
                    .step_by(stride)
                    .map(|v| placed.origin * v)
                    .collect()
            }
            _ => match ConvexPiece::inscribed(placed) {
                Ok(Some(piece)) => piece.vertices,
                _ => Vec::new(),
            },
        };
        for p in points {
            let inside = solids.iter().any(|(pieces, _, _)| {
                pieces.iter().any(|piece| {
                    piece
                        .faces
                        .iter()
                        .all(|f| f.normal.dot(&p.coords) <= f.offset)
                })
            });
            if inside {
                continue;
            }
            let d = solids
                .iter()
                .map(|(_, shape, pose)| shape.distance_to_point(pose, &p, true))
                .fold(f64::INFINITY, f64::min);
            if d.is_finite() {
                deviation = deviation.max(d);
            }
        }
    }
    Some(deviation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::LoadOptions;
    use crate::robot::fixtures::load_str;

    /// `a`'s collision box is 2 cm shorter than its visual box at one end; `b`'s collision
    /// cylinder contains its visual sphere.
    const ARM: &str = r#"<robot name="r">
      <link name="a">
        <visual><geometry><box size="0.1 0.1 0.5"/></geometry></visual>
        <collision><origin xyz="0 0 -0.01"/><geometry><box size="0.1 0.1 0.48"/></geometry></collision>
      </link>
      <link name="b">
        <visual><geometry><sphere radius="0.05"/></geometry></visual>
        <collision><geometry><cylinder radius="0.06" length="0.2"/></geometry></collision>
      </link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"#;

    #[test]
    fn the_deviation_is_how_far_the_other_kind_sticks_out() {
        let robot = load_str(ARM, &LoadOptions::default());
        let d = robot.geometry_deviation(GeometrySource::Collision, &robot, GeometrySource::Visual);
        assert_eq!(d.len(), 2);
        assert_eq!(d[0].link, "a");
        assert!((d[0].deviation - 0.02).abs() < 1e-9, "{d:?}");
        assert_eq!((d[1].link.as_str(), d[1].deviation), ("b", 0.0));
        // The other way round: the collision cylinder reaches 5 cm above the sphere (its
        // inscribed prism's corners are within a hair of the true rim).
        let back =
            robot.geometry_deviation(GeometrySource::Visual, &robot, GeometrySource::Collision);
        assert_eq!(back[0].deviation, 0.0);
        let rim = (0.06f64.powi(2) + 0.1f64.powi(2)).sqrt() - 0.05;
        assert!(
            back[1].deviation <= rim + 1e-12 && back[1].deviation > rim - 0.002,
            "{back:?}"
        );
    }
}
