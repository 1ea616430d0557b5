//! The false-positive floor of any silhouette-only method, per library scenario: the θ-hull
//! by its exact definition (point by point, no voxels, no tolerance, no robot margin,
//! noise-free frames), met by the robot's exact geometry (points sampled inside its solids).
//! A point of that set is consistent with the images as a point of an obstacle masked in at
//! most θ cameras, so a safe method must refuse a configuration whose robot contains it; the
//! sampling only misses some, so the printed rate is at most the true floor. Slow: run with
//! `cargo test --release --test exact_hull_floor -- --ignored --nocapture`.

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

/// The scenario with exact masks: no robot margin, no tolerance, no noise.
fn exact(name: &str) -> (tempfile::TempDir, argus_scenarios::LoadedScenario) {
    let text = std::fs::read_to_string(library().join(name).join("scenario.toml")).unwrap();
    let robots = library().join("robots");
    let mut text = text.replace("\"../robots", &format!("\"{}", robots.display()));
    let lines: Vec<String> = text
        .lines()
        .filter(|l| {
            !l.starts_with("robot_margin_px")
                && !l.starts_with("noise_sigma")
                && !l.starts_with("method")
                && !l.starts_with("opening_px")
                && !l.starts_with("min_blob_px")
        })
        .map(String::from)
        .collect();
    text = lines.join("\n") + "\n";
    let add = "robot_margin_px = 0\nmethod = \"hull\"\n";
    text = if text.contains("[checker]\n") {
        text.replacen("[checker]\n", &format!("[checker]\n{add}"), 1)
    } else {
        format!("{text}\n[checker]\n{add}")
    };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let loaded = argus_scenarios::load(&file).unwrap();
    (dir, loaded)
}

#[test]
#[ignore = "slow: cargo test --release --test exact_hull_floor -- --ignored --nocapture"]
fn the_exact_theta_hull_bounds_what_silhouettes_can_achieve() {
    println!("scenario                   exact-hull FP  (clear samples)");
    for name in [
        "figure4",
        "figure5",
        "noisy",
        "three_cameras",
        "ur5_theta2_hidden_two",
        "default_cell",
    ] {
        let (_dir, loaded) = exact(name);
        let ch = &loaded.checker;
        let scene = loaded.scene().unwrap();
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
        let (mut clear, mut refused) = (0usize, 0usize);
        let mut s = ch.scratch();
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
            let v = ch.check(&scene, &q, &mut s).unwrap();
            if v.reason != argus_checker::Reason::Images {
                continue;
            }
            let body = truth::robot_solids(robot, GeometrySource::Visual, &q);
            if truth::distance(&body, &solids) < FP_CLEARANCE {
                continue;
            }
            clear += 1;
            // Points inside the robot's solids, about 400 per solid.
            let meets = body.iter().any(|b| {
                let aabb = b.shape.compute_aabb(&b.pose);
                let (mn, mx) = (aabb.mins, aabb.maxs);
                let mut n = 0;
                let mut tries = 0;
                while n < 400 && tries < 20000 {
                    tries += 1;
                    let p = Point3::from(Vector3::from_fn(|a, _| rng.random_range(mn[a]..=mx[a])));
                    if !b.shape.contains_point(&b.pose, &p) {
                        continue;
                    }
                    n += 1;
                    if ch.in_theta_hull(&scene, &p) {
                        return true;
                    }
                }
                false
            });
            refused += usize::from(meets);
        }
        println!(
            "{name:<26} {:>6.1} %       ({clear})",
            100.0 * refused as f64 / clear.max(1) as f64
        );
        assert!(clear > 100, "{name}: {clear} clear samples");
    }
}
