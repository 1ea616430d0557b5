//! Outer polytopes of large convex hulls with a bounded number of vertices, so that a mesh's
//! silhouette costs the same whatever its triangle count.
//!
//! A hull with more than [`MAX_VERTICES`] vertices is replaced by the intersection of its
//! support half-spaces in a fixed number of directions: one per cell of an icosphere (42
//! cells, else 162), along the area-weighted mean normal of the hull's faces in that cell (the
//! cell's own direction where it has none). A support half-space contains the hull, so their
//! intersection does; one direction inside each cell of a partition into cells narrower than a
//! hemisphere leaves it bounded. The finer set of directions is taken when the coarser one
//! adds more than [`MAX_AREA_EXCESS`] surface area: for convex bodies the surface area is four
//! times the mean silhouette area over all directions (Cauchy), so this bounds the excess of
//! the average silhouette. An intersection of `n` half-spaces has at most `2n − 4` vertices.

use nalgebra::{Point3, Vector3};

use super::{ConvexPiece, hull_piece, icosphere, raw_hull};
use crate::Result;

/// Hulls with at most this many vertices are kept exact.
pub(crate) const MAX_VERTICES: usize = 80;

/// Most surface area the 42-direction polytope may add before the 162-direction one is taken.
pub(crate) const MAX_AREA_EXCESS: f64 = 0.03;

/// The icosahedron's vertices refined `levels` (at least 1) times by edge midpoints, on the
/// unit sphere (42, 162, ... points): the pieces' icosphere, refined further.
fn sphere_directions(levels: usize) -> Vec<Vector3<f64>> {
    let mut pts: Vec<Vector3<f64>> = icosphere().0.iter().map(|p| p.coords).collect();
    for _ in 1..levels {
        let ps: Vec<Point3<f64>> = pts.iter().map(|v| Point3::from(*v)).collect();
        // Fixed input; should the hull routine ever fail, fewer directions still bound.
        let Ok((_, tris)) = parry3d_f64::transformation::try_convex_hull(&ps) else {
            break;
        };
        let mut edges: Vec<(u32, u32)> = tris
            .iter()
            .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let mids: Vec<Vector3<f64>> = edges
            .iter()
            .map(|&(a, b)| (pts[a as usize] + pts[b as usize]).normalize())
            .collect();
        pts.extend(mids);
    }
    pts
}

/// Surface area of the convex hull of `points` (`None` when the hull routine fails).
pub(crate) fn hull_area(points: &[Point3<f64>]) -> Option<f64> {
    let (v, t) = parry3d_f64::transformation::try_convex_hull(points).ok()?;
    let area = t
        .iter()
        .map(|t| {
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            0.5 * (b - a).cross(&(c - a)).norm()
        })
        .sum();
    Some(area)
}

/// The intersection of `exact`'s support half-spaces along one mean face normal per cell of
/// `cells` (unit directions), containing `points`.
fn support_polytope(
    exact: &ConvexPiece,
    cells: &[Vector3<f64>],
    points: &[Point3<f64>],
) -> Result<ConvexPiece> {
    let n = exact.vertices.len() as f64;
    let c = Point3::from(
        exact
            .vertices
            .iter()
            .fold(Vector3::zeros(), |a, p| a + p.coords)
            / n,
    );
    // Area-weighted normals of the hull's triangles, summed per nearest cell.
    let (hv, ht) = parry3d_f64::transformation::try_convex_hull(&exact.vertices).map_err(|e| {
        crate::CheckerError::InvalidParameter {
            what: "convex hull".into(),
            value: format!("{} points", exact.vertices.len()),
            reason: format!("{e:?}"),
        }
    })?;
    let mut sum = vec![Vector3::zeros(); cells.len()];
    for t in &ht {
        let (a, b, d) = (hv[t[0] as usize], hv[t[1] as usize], hv[t[2] as usize]);
        let mut w = (b - a).cross(&(d - a));
        if w.dot(&(a - c)) < 0.0 {
            w = -w;
        }
        let Some(u) = w.try_normalize(0.0) else {
            continue;
        };
        let k = (0..cells.len())
            .max_by(|&i, &j| cells[i].dot(&u).total_cmp(&cells[j].dot(&u)))
            .unwrap_or(0);
        sum[k] += w;
    }
    // Support offsets about the interior point `c`, and the dual points `d / h`.
    let mut dual = Vec::with_capacity(cells.len());
    for (cell, s) in cells.iter().zip(&sum) {
        let d = s.try_normalize(1e-300).unwrap_or(*cell);
        let h = exact
            .vertices
            .iter()
            .map(|v| d.dot(&(v - c)))
            .fold(f64::NEG_INFINITY, f64::max);
        if h.is_finite() && h > 0.0 {
            dual.push(Point3::from(d / h));
        }
    }
    // Each facet `m · p <= o` of the dual hull is a vertex `c + m / o` of the intersection;
    // a polygonal facet comes as several triangles giving (nearly) the same vertex, merged.
    let hull = raw_hull(&dual)?;
    let scale = exact.bounding_sphere.1.max(1e-9);
    let mut vertices: Vec<Point3<f64>> = Vec::with_capacity(hull.faces.len());
    for f in hull.faces.iter().filter(|f| f.offset > 0.0) {
        let v = c + f.normal / f.offset;
        if !vertices.iter().any(|w| (w - v).norm() <= 1e-9 * scale) {
            vertices.push(v);
        }
    }
    let mut piece = hull_piece(&vertices)?;
    piece.inflate_to_contain(points);
    Ok(piece)
}

/// The convex hull of `points`, or, when it has more than [`MAX_VERTICES`] vertices, an outer
/// polytope of at most 320 vertices containing it (module docs).
pub(crate) fn bounded_hull(points: &[Point3<f64>]) -> Result<ConvexPiece> {
    let exact = hull_piece(points)?;
    if exact.vertices.len() <= MAX_VERTICES {
        return Ok(exact);
    }
    let Some(area) = hull_area(&exact.vertices) else {
        return Ok(exact);
    };
    let mut best = None;
    for levels in [1, 2] {
        // Any failure keeps the exact hull: only the cost is at stake, never containment.
        let Ok(piece) = support_polytope(&exact, &sphere_directions(levels), points) else {
            break;
        };
        let contains = points.iter().all(|p| piece.contains(p, 0.0));
        if !contains || piece.vertices.len() >= exact.vertices.len() {
            break;
        }
        let Some(a) = hull_area(&piece.vertices) else {
            break;
        };
        best = Some(piece);
        if a / area - 1.0 <= MAX_AREA_EXCESS {
            break;
        }
    }
    Ok(best.unwrap_or(exact))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cylinder's rim points (`segments` per circle), an ellipsoid's random surface points and
    /// a capsule's: link-like meshes with many hull vertices.
    fn shapes() -> Vec<(&'static str, Vec<Point3<f64>>)> {
        let mut rng = crate::lcg::Lcg(11);
        let mut rnd = || rng.next();
        let cyl: Vec<_> = (0..96)
            .flat_map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 96.0;
                [-0.2, 0.2].map(|z| Point3::new(0.06 * a.cos(), 0.06 * a.sin(), z))
            })
            .collect();
        let mut blob = Vec::new();
        for _ in 0..2000 {
            let v = Vector3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
            if let Some(u) = v.try_normalize(1e-9) {
                blob.push(Point3::new(0.05 * u.x, 0.08 * u.y, 0.2 * u.z));
            }
        }
        let mut capsule = Vec::new();
        for i in 0..24 {
            for j in 0..48 {
                let (th, ph) = (
                    i as f64 * std::f64::consts::PI / 23.0,
                    j as f64 * std::f64::consts::TAU / 48.0,
                );
                let z = 0.07 * th.cos() + if th.cos() > 0.0 { 0.15 } else { -0.15 };
                capsule.push(Point3::new(
                    0.07 * th.sin() * ph.cos(),
                    0.07 * th.sin() * ph.sin(),
                    z,
                ));
            }
        }
        vec![("cylinder", cyl), ("ellipsoid", blob), ("capsule", capsule)]
    }

    #[test]
    fn large_hulls_become_small_outer_polytopes_with_little_excess() {
        assert_eq!(sphere_directions(1).len(), 42);
        assert_eq!(sphere_directions(2).len(), 162);
        for (name, pts) in shapes() {
            let exact = hull_piece(&pts).unwrap();
            assert!(
                exact.vertices.len() > MAX_VERTICES,
                "{name}: {}",
                exact.vertices.len()
            );
            let b = bounded_hull(&pts).unwrap();
            assert!(
                b.vertices.len() <= 2 * 162 - 4,
                "{name}: {}",
                b.vertices.len()
            );
            assert!(b.vertices.len() < exact.vertices.len(), "{name}");
            for p in &pts {
                assert!(b.contains(p, 0.0), "{name}: {p:?} outside");
            }
            let excess =
                hull_area(&b.vertices).unwrap() / hull_area(&exact.vertices).unwrap() - 1.0;
            println!(
                "{name}: {} -> {} vertices, area +{:.2} %",
                exact.vertices.len(),
                b.vertices.len(),
                100.0 * excess
            );
            assert!(
                (0.0..=0.05).contains(&excess),
                "{name}: area excess {excess}"
            );
        }
    }

    #[test]
    fn small_hulls_stay_exact() {
        let pts: Vec<_> = (0..40)
            .map(|k| {
                let a = k as f64 * 0.7;
                Point3::new(a.cos(), a.sin(), (k % 5) as f64 * 0.1)
            })
            .collect();
        assert_eq!(bounded_hull(&pts).unwrap(), hull_piece(&pts).unwrap());
    }
}
