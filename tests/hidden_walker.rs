//! θ at work in a run: in `hidden_walker` the arm hides the walking person wholly from the
//! low back camera for about a third of a second. The frame set of that moment is the run's
//! own (its frames, its live scene): every sampled point of the person is masked in the back
//! camera and seen by the three ceiling cameras, so the person is masked in exactly one
//! camera, and every such point is in the θ = 1 hull (the safety property at that instant).
//! The whole run's ground truth (no contact, arrival against the baseline) is graded with the
//! other dynamic scenarios in `run_dynamic_library.rs`.

mod common;

use argus_checker::hull::PixelSet;
use argus_scenarios::load::placed;
use argus_scenarios::run::{KeepFrames, RunOptions, obstacles_at};
use argus_scenarios::truth;
use nalgebra::Point3;

/// Points of a solid at least `inset` inside its surface, on a `step` grid.
fn interior_points(solid: &truth::Solid, step: f64, inset: f64) -> Vec<Point3<f64>> {
    let bb = solid.shape.compute_aabb(&solid.pose);
    let n = |a: usize| ((bb.maxs[a] - bb.mins[a]) / step).ceil() as usize + 1;
    let mut out = Vec::new();
    for i in 0..n(0) {
        for j in 0..n(1) {
            for k in 0..n(2) {
                let p = Point3::new(
                    bb.mins.x + i as f64 * step,
                    bb.mins.y + j as f64 * step,
                    bb.mins.z + k as f64 * step,
                );
                let proj = solid.shape.project_point(&solid.pose, &p, false);
                if proj.is_inside && (proj.point - p).norm() >= inset {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[test]
fn the_person_hidden_by_the_arm_from_one_camera_stays_in_the_theta_hull() {
    let loaded = argus_scenarios::load(&common::library("hidden_walker")).unwrap();
    assert_eq!(loaded.checker.config().theta, 1);
    let names = loaded.scenario.camera_names();
    let back = names.iter().position(|n| *n == "back").unwrap();
    // The run up to 1.3 s keeps its last frame set (t = 1.3 s, the arm in front of the
    // person as the back camera sees it).
    let opts = RunOptions {
        duration: Some(1.3),
        keep_frames: KeepFrames::Changes { max: 0 },
        no_baseline: true,
        ..RunOptions::default()
    };
    let log = argus_scenarios::run::run(&loaded, &opts, &mut |_, _| {}).unwrap();
    let kept = log.kept.last().unwrap();
    assert!((kept.t - 1.3).abs() < 1e-9, "{}", kept.t);
    let person = obstacles_at(&loaded, kept.t)
        .iter()
        .find(|o| o.name.as_deref() == Some("walker"))
        .map(|o| {
            let p = placed(o);
            truth::solid(&p.shape, &p.origin).unwrap()
        })
        .unwrap();
    let points = interior_points(&person, 0.05, 0.03);
    assert!(points.len() > 200, "{}", points.len());
    let theta = loaded.checker.config().theta;
    let (mut seen_by_back, mut only_back_masks) = (0, 0);
    for x in &points {
        let sets = loaded.checker.pixel_sets(&kept.scene, x);
        let masked: Vec<usize> = (0..sets.len())
            .filter(|&k| sets[k] != PixelSet::Obstacle)
            .collect();
        seen_by_back += usize::from(sets[back] == PixelSet::Obstacle);
        only_back_masks += usize::from(masked == [back] && sets[back] == PixelSet::Robot);
        // The safety property at this instant: masked in at most θ cameras, in the hull.
        if masked.len() <= theta {
            assert!(
                loaded.checker.in_theta_hull(&kept.scene, x),
                "{x:?} of the person is not in the θ-hull: {sets:?}"
            );
        }
    }
    println!(
        "{} points: {only_back_masks} masked by the arm in the back camera only, {seen_by_back} seen by it",
        points.len()
    );
    // The back camera sees none of the person: the arm hides every point in its view.
    assert_eq!(seen_by_back, 0);
    // Most of the person is masked in that camera alone and in the hull only because θ = 1.
    assert!(
        2 * only_back_masks > points.len(),
        "{only_back_masks} of {}",
        points.len()
    );
}
