//! Triangle meshes of shapes for rendering: fine tessellations *inscribed* in the true surface
//! (vertices on it), so the rendered object never exceeds the solid the checker bounds.

use nalgebra::{Isometry3, Point3};

use argus_checker::geometry::{Shape, box_triangles};

/// Segments around cylinders, capsules and spheres.
const SEGMENTS: usize = 48;

/// Appends the triangles of `shape` at `pose` (world) to `out`.
pub fn tessellate(shape: &Shape, pose: &Isometry3<f64>, out: &mut Vec<[Point3<f64>; 3]>) {
    let mut local = Vec::new();
    match shape {
        Shape::Box { size } => {
            let h = *size / 2.0;
            local.extend(box_triangles(Point3::from(-h), Point3::from(h)));
        }
        Shape::Sphere { radius } => capsule_tris(*radius, 0.0, &mut local),
        Shape::Capsule { radius, length } => capsule_tris(*radius, *length / 2.0, &mut local),
        Shape::Cylinder { radius, length } => cylinder_tris(*radius, *length / 2.0, &mut local),
        Shape::Mesh(m) => {
            for t in &m.triangles {
                local.push([
                    m.vertices[t[0] as usize],
                    m.vertices[t[1] as usize],
                    m.vertices[t[2] as usize],
                ]);
            }
        }
    }
    out.extend(local.into_iter().map(|t| t.map(|p| pose * p)));
}

fn cylinder_tris(r: f64, hz: f64, out: &mut Vec<[Point3<f64>; 3]>) {
    let ring = |z: f64| -> Vec<Point3<f64>> {
        (0..SEGMENTS)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
                Point3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    let (lo, hi) = (ring(-hz), ring(hz));
    let (cl, ch) = (Point3::new(0.0, 0.0, -hz), Point3::new(0.0, 0.0, hz));
    for k in 0..SEGMENTS {
        let k1 = (k + 1) % SEGMENTS;
        out.push([lo[k], lo[k1], hi[k1]]);
        out.push([lo[k], hi[k1], hi[k]]);
        out.push([cl, lo[k1], lo[k]]);
        out.push([ch, hi[k], hi[k1]]);
    }
}

/// A capsule of half-length `hz` (a sphere when 0) as latitude rings on two hemispheres.
fn capsule_tris(r: f64, hz: f64, out: &mut Vec<[Point3<f64>; 3]>) {
    let lat = SEGMENTS / 4;
    // Rings from the south pole to the north pole; each hemisphere is offset by ±hz.
    let mut rings: Vec<Vec<Point3<f64>>> = Vec::new();
    for i in 0..=2 * lat {
        let phi = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / (2 * lat) as f64;
        let z = r * phi.sin()
            + if i < lat {
                -hz
            } else if i > lat {
                hz
            } else {
                0.0
            };
        let rr = r * phi.cos();
        let ring: Vec<Point3<f64>> = (0..SEGMENTS)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
                Point3::new(rr * a.cos(), rr * a.sin(), z)
            })
            .collect();
        if i == lat && hz > 0.0 {
            let mut lower = ring.clone();
            lower.iter_mut().for_each(|p| p.z = -hz);
            rings.push(lower);
            let mut upper = ring;
            upper.iter_mut().for_each(|p| p.z = hz);
            rings.push(upper);
        } else {
            rings.push(ring);
        }
    }
    for w in rings.windows(2) {
        for k in 0..SEGMENTS {
            let k1 = (k + 1) % SEGMENTS;
            out.push([w[0][k], w[0][k1], w[1][k1]]);
            out.push([w[0][k], w[1][k1], w[1][k]]);
        }
    }
}
