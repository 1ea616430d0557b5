//! Universal Robots' own UR5e description (scenarios/library/robots/ur5e): it loads from its
//! COLLADA visual meshes and from its STL collision meshes, each without opening the other
//! kind; the two silhouettes agree in every default-cell camera over several poses; `argus
//! plan` plans its cell.

use std::path::{Path, PathBuf};
use std::process::Command;

use argus_checker::robot::LoadOptions;
use argus_checker::{GeometrySource, RobotModel};
use argus_scenarios::load::{BACKGROUND, robot_object};
use argus_scenarios::render::render_view;

fn library() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library")
}

fn ur5e(source: GeometrySource, base: nalgebra::Isometry3<f64>) -> RobotModel {
    let dir = library().join("robots/ur5e");
    let mut opts = LoadOptions {
        geometry: Some(source),
        base,
        ..Default::default()
    };
    opts.package_dirs
        .insert("ur_description".into(), dir.clone());
    RobotModel::from_urdf_file(&dir.join("ur5e.urdf"), &opts).unwrap()
}

/// Per pixel of `a`'s silhouette: whether some pixel of `b`'s lies within `r` pixels.
fn covered_fraction(a: &[bool], b: &[bool], w: usize, h: usize, r: i64) -> f64 {
    let (mut inside, mut total) = (0usize, 0usize);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !a[y as usize * w + x as usize] {
                continue;
            }
            total += 1;
            let near = (-r..=r).any(|dy| {
                (-r..=r).any(|dx| {
                    let (u, v) = (x + dx, y + dy);
                    u >= 0
                        && v >= 0
                        && (u as usize) < w
                        && (v as usize) < h
                        && b[v as usize * w + u as usize]
                })
            });
            inside += usize::from(near);
        }
    }
    inside as f64 / total.max(1) as f64
}

/// The tolerance, at 640×480 (fx 400) and about 2.5 m, where a pixel is about 6 mm: the
/// collision meshes contain the visual ones (every visual silhouette pixel lies within 1 px
/// of the collision silhouette), and reach at most 6 px (about 4 cm) beyond them (every
/// collision pixel within 6 px of the visual silhouette). Measured: 100 % and 100 %; at
/// 3 px the collision silhouette's share within reach of the visual one falls to 95 %.
#[test]
fn visual_and_collision_silhouettes_agree_in_every_camera_and_pose() {
    let cell = argus_scenarios::load(&library().join("ur5e_collision/scenario.toml")).unwrap();
    let base = *cell.world.base();
    let visual = ur5e(GeometrySource::Visual, base);
    let collision = ur5e(GeometrySource::Collision, base);
    assert!(visual.shapes(GeometrySource::Collision).is_empty());
    assert!(collision.shapes(GeometrySource::Visual).is_empty());
    assert_eq!(visual.shapes(GeometrySource::Visual).len(), 7);
    assert_eq!(collision.shapes(GeometrySource::Collision).len(), 7);
    let poses = [
        vec![0.0, -1.2, 1.4, -1.8, -std::f64::consts::FRAC_PI_2, 0.0],
        vec![-0.9, -1.2, 1.4, -1.8, -std::f64::consts::FRAC_PI_2, 0.0],
        vec![1.2, -1.6, 1.0, -1.8, -std::f64::consts::FRAC_PI_2, 0.0],
        vec![0.4, -2.2, 2.0, 0.6, 1.0, 2.0],
    ];
    let (mut inner, mut outer): (f64, f64) = (1.0, 1.0);
    for q in &poses {
        let objects = [robot_object(&visual, q), robot_object(&collision, q)];
        for cam in cell.checker.cameras() {
            let (w, h) = (cam.width() as usize, cam.height() as usize);
            let mask = |o: &argus_scenarios::render::RenderObject| -> Vec<bool> {
                render_view(cam, std::slice::from_ref(o), BACKGROUND)
                    .pixels()
                    .map(|p| p.0 != BACKGROUND)
                    .collect()
            };
            let (v, c) = (mask(&objects[0]), mask(&objects[1]));
            assert!(
                v.iter().filter(|&&b| b).count() > 1000,
                "{} sees the arm",
                cam.name()
            );
            let (vc, cv) = (
                covered_fraction(&v, &c, w, h, 1),
                covered_fraction(&c, &v, w, h, 6),
            );
            inner = inner.min(vc);
            outer = outer.min(cv);
            assert!(
                vc >= 0.999 && cv >= 0.999,
                "{} at {q:?}: {vc} {cv}",
                cam.name()
            );
        }
    }
    eprintln!(
        "visual within 1 px of collision: {inner:.4}; collision within 6 px of visual: {outer:.4}"
    );
}

#[test]
fn argus_plan_plans_the_ur5e_cell_by_either_geometry() {
    for kind in ["ur5e_visual", "ur5e_collision"] {
        let out = Command::new(env!("CARGO_BIN_EXE_argus"))
            .args(["plan", "--json", "-q"])
            .arg(library().join(kind).join("scenario.toml"))
            .output()
            .unwrap();
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json["status"], "found", "{kind}: {json}");
    }
}
