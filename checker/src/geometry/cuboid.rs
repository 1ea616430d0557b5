//! The axis-aligned box's corners and its tessellation, written once for every consumer:
//! convex pieces, the workspace box, coverage, the renderer and the mesh test fixtures.

use nalgebra::Point3;

/// The box's six faces as corners of [`box_corners`], each split into the triangles
/// `[q0, q1, q2]` and `[q0, q2, q3]` by [`box_triangles`]; every face winds the same way.
pub const BOX_FACES: [[usize; 4]; 6] = [
    [0, 1, 3, 2],
    [4, 6, 7, 5],
    [0, 4, 5, 1],
    [2, 3, 7, 6],
    [0, 2, 6, 4],
    [1, 5, 7, 3],
];

/// The 8 corners of the box `[min, max]`: bit 0 of corner `k` picks `max.x` over `min.x`,
/// bit 1 `max.y`, bit 2 `max.z`.
#[inline]
pub fn box_corners(min: Point3<f64>, max: Point3<f64>) -> [Point3<f64>; 8] {
    std::array::from_fn(|k| {
        Point3::new(
            if k & 1 == 0 { min.x } else { max.x },
            if k & 2 == 0 { min.y } else { max.y },
            if k & 4 == 0 { min.z } else { max.z },
        )
    })
}

/// The 12 triangles of the box `[min, max]`, two per face of [`BOX_FACES`], in its order.
pub fn box_triangles(min: Point3<f64>, max: Point3<f64>) -> [[Point3<f64>; 3]; 12] {
    let c = box_corners(min, max);
    std::array::from_fn(|t| {
        let q = BOX_FACES[t / 2];
        if t % 2 == 0 {
            [c[q[0]], c[q[1]], c[q[2]]]
        } else {
            [c[q[0]], c[q[2]], c[q[3]]]
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_triangles_close_the_box_and_wind_alike() {
        let (lo, hi) = (Point3::new(-1.0, -2.0, 0.0), Point3::new(1.0, 2.0, 3.0));
        let tris = box_triangles(lo, hi);
        let centre = nalgebra::center(&lo, &hi);
        // Every edge is used once in each direction (a closed, consistently wound surface).
        let mut edges = std::collections::BTreeMap::new();
        let key = |p: &Point3<f64>| [p.x, p.y, p.z].map(f64::to_bits);
        let side = |t: &[Point3<f64>; 3]| {
            let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
            n.dot(&(t[0] - centre)).signum()
        };
        for t in &tris {
            for k in 0..3 {
                *edges.entry((key(&t[k]), key(&t[(k + 1) % 3]))).or_insert(0) += 1;
            }
            // Every normal points the same way relative to the centre.
            assert_eq!(side(t), side(&tris[0]));
        }
        assert_eq!(edges.len(), 36);
        assert!(
            edges
                .iter()
                .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
        );
    }
}
