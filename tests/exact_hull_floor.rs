//! The false-positive floor of any silhouette-only method, per library scenario, against
//! argus's own rate on the same samples (noise-free frames). Three columns, each the share of
//! clear samples (every obstacle ≥ 5 cm away) refused:
//!
//! - **exact**: the robot's exact geometry (a 4 mm lattice of points inside its solids) meets
//!   the θ-hull by its definition, point by point: no voxels, no tolerance, no robot margin;
//! - **allowed**: the same with the scenario's calibration allowance: the robot pixels grown
//!   by its margin and each point's pixel by the hull tolerance, still no voxels;
//! - **argus**: the checker as configured (voxels, refinement, robot cover).
//!
//! A point of the first set is consistent with the images as a point of an obstacle masked
//! in at most θ cameras, so a safe method must refuse a configuration whose robot contains it;
//! one of the second is, once the calibration error the scenario allows is granted. The
//! lattice only misses some, so those rates are at most the true floors. Slow: run with
//! `cargo test --release --test exact_hull_floor -- --ignored --nocapture` (set
//! `ARGUS_FLOOR_ONLY=NAME` for the scenarios whose name contains NAME).

use std::path::Path;

use argus_checker::GeometrySource;
use argus_scenarios::load::placed;
use argus_scenarios::suite::FP_CLEARANCE;
use argus_scenarios::truth;
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};

fn library() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library")
}

/// The scenario with exact masks (no noise); without a robot margin unless `keep_margin`.
fn exact(name: &str, keep_margin: bool) -> (tempfile::TempDir, argus_scenarios::LoadedScenario) {
    let text = std::fs::read_to_string(library().join(name).join("scenario.toml")).unwrap();
    let robots = library().join("robots");
    let mut text = text.replace("\"../robots", &format!("\"{}", robots.display()));
    let lines: Vec<String> = text
        .lines()
        .filter(|l| {
            (keep_margin || !l.starts_with("robot_margin_px"))
                && !l.starts_with("noise_sigma")
                && !l.starts_with("method")
                && !l.starts_with("opening_px")
                && !l.starts_with("min_blob_px")
        })
        .map(String::from)
        .collect();
    text = lines.join("\n") + "\n";
    let add = if keep_margin {
        "method = \"hull\"\n"
    } else {
        "robot_margin_px = 0\nmethod = \"hull\"\n"
    };
    text = if text.contains("[checker]\n") {
        text.replacen("[checker]\n", &format!("[checker]\n{add}"), 1)
    } else {
        format!("{text}\n[checker]\n{add}")
    };
    let dir = tempfile::tempdir().unwrap();
    for entry in std::fs::read_dir(library().join(name)).unwrap() {
        let path = entry.unwrap().path();
        if path.is_file() {
            std::fs::copy(&path, dir.path().join(path.file_name().unwrap())).unwrap();
        }
    }
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let loaded = argus_scenarios::load(&file).unwrap();
    (dir, loaded)
}

/// Points of a lattice of spacing `h` (offset `off` in units of `h`) inside `solid`.
fn lattice(solid: &truth::Solid, h: f64, off: f64) -> Vec<Point3<f64>> {
    let aabb = solid.shape.compute_aabb(&solid.pose);
    let (mn, mx) = (aabb.mins, aabb.maxs);
    let n = Vector3::from_fn(|a, _| ((mx[a] - mn[a]) / h).ceil() as usize + 1);
    let mut out = Vec::new();
    for i in 0..n.x {
        for j in 0..n.y {
            for k in 0..n.z {
                let p = Point3::new(
                    mn.x + (i as f64 + off) * h,
                    mn.y + (j as f64 + off) * h,
                    mn.z + (k as f64 + off) * h,
                );
                if solid.shape.contains_point(&solid.pose, &p) {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[test]
#[ignore = "slow: cargo test --release --test exact_hull_floor -- --ignored --nocapture"]
fn the_exact_theta_hull_bounds_what_silhouettes_can_achieve() {
    use rayon::prelude::*;
    // Lattice spacing inside the robot's solids, metres.
    const H: f64 = 0.004;
    println!("scenario                   exact   allowed   argus   (clear samples)");
    for name in [
        "figure4",
        "figure5",
        "noisy",
        "three_cameras",
        "ur5_theta2_hidden_two",
        "default_cell",
        "distorted_cameras",
        "ur5_mesh",
        "ur5_theta1_hidden_one",
        "ur5_theta1_hidden_two",
    ] {
        if std::env::var("ARGUS_FLOOR_ONLY").is_ok_and(|f| !name.contains(&f)) {
            continue;
        }
        let (_dir, loaded) = exact(name, false);
        let (_dir2, allowed) = exact(name, true);
        let ch = &loaded.checker;
        let scene = loaded.scene().unwrap();
        let ach = &allowed.checker;
        let ascene = allowed.scene().unwrap();
        let solids: Vec<_> = loaded
            .scenario
            .obstacle
            .iter()
            .map(|o| {
                let p = placed(o);
                truth::solid(&p.shape, &p.origin).unwrap()
            })
            .collect();
        let robot = ch.robot();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        // Clear samples the method refuses (a config it calls free meets no allowed-hull point:
        // the method is safe, the allowed hull lies inside its hull).
        let mut clear = 0usize;
        let mut refused = Vec::new();
        let mut s = ach.scratch();
        for _ in 0..1000 {
            let q: Vec<f64> = (0..robot.dof())
                .map(|k| {
                    let l = &robot.active_joint(k).limits;
                    let (lo, hi) = (
                        l.lower.max(-std::f64::consts::PI),
                        l.upper.min(std::f64::consts::PI),
                    );
                    if hi > lo {
                        rng.random_range(lo..=hi)
                    } else {
                        lo
                    }
                })
                .collect();
            let v = ach.check(&ascene, &q, &mut s).unwrap();
            if v.reason != argus_checker::Reason::Images {
                continue;
            }
            let body = truth::robot_solids(robot, GeometrySource::Visual, &q);
            if truth::distance(&body, &solids) < FP_CLEARANCE {
                continue;
            }
            clear += 1;
            if v.collision {
                refused.push(body);
            }
        }
        // Each refused sample: does a lattice point inside the robot lie in the exact hull, in
        // the hull with the calibration allowance?
        let hull = ascene.hull().unwrap();
        let found: Vec<(bool, bool)> = refused
            .par_iter()
            .map(|body| {
                // Only points in the method's hull can be in the allowed hull (a point's
                // grown pixel lies in its voxel's footprint), which keeps this fast.
                let grid = hull.grid();
                let points: Vec<_> = body
                    .iter()
                    .flat_map(|b| lattice(b, H, 0.5))
                    .filter(|p| grid.leaf_of(p).is_some_and(|[i, j, k]| grid.leaf(i, j, k)))
                    .collect();
                let allowed = points.iter().any(|p| ach.in_tolerance_hull(&ascene, p));
                let exact = allowed && points.iter().any(|p| ch.in_theta_hull(&scene, p));
                (exact, allowed)
            })
            .collect();
        let pct = |n: usize| 100.0 * n as f64 / clear.max(1) as f64;
        println!(
            "{name:<26} {:>5.1} %  {:>5.1} %  {:>5.1} %  ({clear})",
            pct(found.iter().filter(|f| f.0).count()),
            pct(found.iter().filter(|f| f.1).count()),
            pct(refused.len()),
        );
        assert!(clear > 100, "{name}: {clear} clear samples");
    }
}
