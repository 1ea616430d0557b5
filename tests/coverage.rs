//! `argus coverage`: a camera turned partly or wholly away shows up as the region it does not
//! see and, where fewer than C − θ cameras are left, as voxels where the guarantee fails; the
//! views paint what the coverage says; an unwritable folder is one clear error.

mod common;

use argus_checker::Coverage;
use argus_checker::geometry::WorkspaceBox;
use argus_viz::coverage_view::{FAIL_HATCH, View, covered_color, fail_color};
use common::*;

fn coverage_json(scenario: &str, extra: &[&str]) -> (tempfile::TempDir, serde_json::Value) {
    let (dir, path) = write_scenario(scenario);
    let mut args = vec!["coverage", path.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let o = argus(&args, dir.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = serde_json::from_str(&stdout(&o)).unwrap();
    (dir, v)
}

/// Figure 5 with θ = 0 (both cameras must see a point) and cam0 aimed past the box's +y side.
fn turned() -> String {
    FIGURE5.replacen("theta = 1", "theta = 0", 1).replacen(
        "look_at = [0.0, 0.0, 0.4]",
        "look_at = [0.0, 2.2, 0.4]",
        1,
    )
}

#[test]
fn a_camera_turned_away_leaves_an_uncovered_region() {
    let (_d, full) = coverage_json(FIGURE5, &["--voxel", "0.1"]);
    assert_eq!(full["dims"], serde_json::json!([30, 30, 12]));
    for c in full["cameras"].as_array().unwrap() {
        assert_eq!(c["fraction"], 1.0, "{c}");
    }
    assert_eq!(full["guaranteed_fraction"], 1.0);
    assert!(full["failing_bounds"].is_null());

    let (_d, v) = coverage_json(&turned(), &["--voxel", "0.1"]);
    let cam0 = v["cameras"][0]["fraction"].as_f64().unwrap();
    assert!(cam0 > 0.1 && cam0 < 0.9, "{v}");
    assert_eq!(v["cameras"][1]["fraction"], 1.0);
    assert_eq!(v["needed"], 2);
    // Where cam0 does not look, only cam1 is left: the guarantee fails exactly there.
    let g = v["guaranteed_fraction"].as_f64().unwrap();
    assert!((g - cam0).abs() < 1e-9, "{g} vs {cam0}");
    let failing = v["failing_voxels"].as_u64().unwrap();
    assert_eq!(failing, ((1.0 - cam0) * 30.0 * 30.0 * 12.0).round() as u64);
    // cam0 stands at x = -4 looking towards +y: it misses the box's -y part.
    let b = &v["failing_bounds"];
    assert_eq!(b["min"][1], -1.5, "{b}");
    assert!(b["max"][1].as_f64().unwrap() < 1.5, "{b}");
    let hist: Vec<u64> = serde_json::from_value(v["histogram"].clone()).unwrap();
    assert_eq!(hist[0], 0);
    assert_eq!(hist[1], failing);

    // With θ = 1 one camera is enough: the guarantee holds, but not everywhere with the
    // whole θ left for the robot.
    let (_d, v1) = coverage_json(
        &turned().replacen("theta = 0", "theta = 1", 1),
        &["--voxel", "0.1"],
    );
    assert_eq!(v1["guaranteed_fraction"], 1.0);
    assert!((v1["all_cameras_fraction"].as_f64().unwrap() - cam0).abs() < 1e-9);

    // A camera turned away entirely (which `argus check` refuses) is reported, not an error.
    let away = FIGURE5.replacen("look_at = [0.0, 0.0, 0.4]", "look_at = [-8.0, 0.0, 2.0]", 1);
    let (_d, v) = coverage_json(&away, &["--voxel", "0.1"]);
    assert_eq!(v["cameras"][0]["fraction"], 0.0);
    assert_eq!(v["guaranteed_fraction"], 1.0, "θ = 1: cam1 alone suffices");
    let (_d, v) = coverage_json(
        &away.replacen("theta = 1", "theta = 0", 1),
        &["--voxel", "0.1"],
    );
    assert_eq!(v["guaranteed_fraction"], 0.0);
}

#[test]
fn the_summary_names_every_camera_and_the_failing_region() {
    let (dir, path) = write_scenario(&turned());
    let o = argus(
        &["coverage", path.to_str().unwrap(), "--voxel", "0.1"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.lines()
            .any(|l| l.starts_with("cam0 ") && l.contains('%')),
        "{out}"
    );
    assert!(
        out.lines()
            .any(|l| l.starts_with("cam1 ") && l.contains("100.0 %")),
        "{out}"
    );
    assert!(out.contains("guarantee fails in"), "{out}");
    assert!(out.contains("smallest object sure to be seen"), "{out}");
}

/// The scenario file's cameras and workspace box, loaded as `argus coverage` loads them.
fn cameras_and_box(path: &std::path::Path) -> (Vec<argus_checker::Camera>, WorkspaceBox) {
    let (scenario, sdir) = argus_scenarios::load_scenario_file(path).unwrap();
    let cams = scenario
        .camera
        .iter()
        .enumerate()
        .map(|(k, c)| argus_scenarios::load::load_camera(&scenario, k, c, path, &sdir).unwrap())
        .collect();
    let w = &scenario.workspace;
    let ws = WorkspaceBox::new(w.min.into(), w.max.into(), w.tolerance).unwrap();
    (cams, ws)
}

#[test]
fn views_paint_what_the_coverage_says() {
    let (dir, path) = write_scenario(&turned());
    let out = dir.path().join("cov");
    let o = argus(
        &[
            "coverage",
            path.to_str().unwrap(),
            "--voxel",
            "0.1",
            "--viz",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // The same coverage from the library.
    let (cams, ws) = cameras_and_box(&path);
    let cov = Coverage::compute(&cams, &ws, 0, 0.1, &[]).unwrap();
    for (file, view, size) in [
        ("coverage_top.png", View::Top, (568, 34 + 30 * 16 + 72)),
        ("coverage_side.png", View::Side, (580, 34 + 12 * 16 + 72)),
    ] {
        let img = image::open(out.join(file)).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), size, "{file}");
        let (_, layout) = argus_viz::coverage_view::coverage_view(&cov, view);
        assert_eq!(layout.cell, 16);
        let (mut fail, mut ok) = (0, 0);
        for a in 0..layout.na {
            for b in 0..layout.nb {
                let min = argus_viz::coverage_view::column_minimum(&cov, view, a, b).unwrap();
                let (x, y) = layout.cell_origin(a, b);
                // The diagonal is hatched, the pixel beside it is the base colour.
                let (diag, base) = (img.get_pixel(x, y).0, img.get_pixel(x + 1, y).0);
                if min < 2 {
                    assert_eq!(
                        (diag, base),
                        (FAIL_HATCH, fail_color(min, 2)),
                        "{file} cell ({a}, {b})"
                    );
                    fail += 1;
                } else {
                    assert_eq!(base, covered_color(min, 2, 2), "{file} cell ({a}, {b})");
                    ok += 1;
                }
            }
        }
        assert!(fail > 0, "{file}: {fail} failing, {ok} covered");
        // From the top, columns cam0 sees are covered; from the side every column reaches
        // into the part cam0 misses.
        assert_eq!(
            ok > 0,
            view == View::Top,
            "{file}: {fail} failing, {ok} covered"
        );
    }
}

#[test]
fn an_unwritable_coverage_folder_is_one_error_and_leaves_nothing() {
    let (dir, path) = unwritable_viz_folder("coverage", "cov", |_| {});
    // A bad voxel size is one line too.
    let o = argus(
        &["coverage", path.to_str().unwrap(), "--voxel", "0"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--voxel"), "{}", stderr(&o));
}

/// The columns that meet a static box are outlined where they border columns that do not;
/// the columns that meet it are exactly those whose voxels overlap the box (to a voxel).
#[test]
fn views_outline_static_objects() {
    use argus_checker::geometry::{PlacedShape, Shape};
    use argus_viz::coverage_view::{STATIC_EDGE, column_meets_static, coverage_view};
    use nalgebra::{Isometry3, Vector3};
    let (_dir, path) = write_scenario(&turned());
    let (cams, ws) = cameras_and_box(&path);
    // A 0.3 × 0.2 × 0.2 m box near the middle of the box's floor.
    let centre = (ws.min.coords + ws.max.coords) / 2.0;
    let boxed = PlacedShape {
        shape: Shape::Box {
            size: Vector3::new(0.3, 0.2, 0.2),
        },
        origin: Isometry3::translation(centre.x, centre.y, ws.min.z + 0.1),
    };
    let cov = Coverage::compute(&cams, &ws, 0, 0.1, std::slice::from_ref(&boxed)).unwrap();
    let (img, layout) = coverage_view(&cov, View::Top);
    let (mut inside, mut edges) = (0, 0);
    for a in 0..layout.na {
        for b in 0..layout.nb {
            // Voxel columns overlapping the box's footprint meet it; those a voxel away do not.
            let lo = cov.origin.x + a as f64 * cov.cell.x;
            let ylo = cov.origin.y + b as f64 * cov.cell.y;
            let overlaps = lo < centre.x + 0.15 - 1e-9
                && lo + cov.cell.x > centre.x - 0.15 + 1e-9
                && ylo < centre.y + 0.1 - 1e-9
                && ylo + cov.cell.y > centre.y - 0.1 + 1e-9;
            let far = lo > centre.x + 0.15 + 1e-9
                || lo + cov.cell.x < centre.x - 0.15 - 1e-9
                || ylo > centre.y + 0.1 + 1e-9
                || ylo + cov.cell.y < centre.y - 0.1 - 1e-9;
            let meets = column_meets_static(&cov, View::Top, a, b);
            if overlaps {
                assert!(meets, "cell ({a}, {b}) overlaps the box");
            }
            if far {
                assert!(!meets, "cell ({a}, {b}) is away from the box");
            }
            let (x, y) = layout.cell_origin(a, b);
            let mid = y + layout.cell / 2;
            if meets {
                inside += 1;
                // The left edge is outlined where the left neighbour does not meet the box.
                let left = a > 0 && column_meets_static(&cov, View::Top, a - 1, b);
                if !left {
                    assert_eq!(img.get_pixel(x, mid).0, STATIC_EDGE, "cell ({a}, {b})");
                    edges += 1;
                }
            } else {
                // A cell that does not meet the box carries no outline.
                for dy in 0..layout.cell {
                    for dx in 0..layout.cell {
                        assert_ne!(img.get_pixel(x + dx, y + dy).0, STATIC_EDGE);
                    }
                }
            }
        }
    }
    assert!(
        inside >= 6 && edges >= 2,
        "{inside} cells, {edges} left edges"
    );
}
