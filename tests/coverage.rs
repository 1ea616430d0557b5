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
    let (scenario, sdir) = argus_scenarios::load_scenario_file(&path).unwrap();
    let cams: Vec<_> = scenario
        .camera
        .iter()
        .enumerate()
        .map(|(k, c)| argus_scenarios::load::load_camera(&scenario, k, c, &path, &sdir).unwrap())
        .collect();
    let w = &scenario.workspace;
    let ws = WorkspaceBox::new(w.min.into(), w.max.into(), w.tolerance).unwrap();
    let cov = Coverage::compute(&cams, &ws, 0, 0.1, &[]).unwrap();
    for (file, view, size) in [
        ("coverage_top.png", View::Top, (568, 34 + 30 * 16 + 60)),
        ("coverage_side.png", View::Side, (580, 34 + 12 * 16 + 60)),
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
    let (dir, path) = write_scenario(FIGURE5);
    let file = dir.path().join("taken");
    std::fs::write(&file, "").unwrap();
    for target in [file.join("cov"), file.clone()] {
        let o = argus(
            &[
                "coverage",
                path.to_str().unwrap(),
                "--viz",
                target.to_str().unwrap(),
            ],
            dir.path(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(lines[0].contains(target.to_str().unwrap()), "{err}");
        let mut left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, ["planar.urdf", "scenario.toml", "taken"]);
    }
    // A bad voxel size is one line too.
    let o = argus(
        &["coverage", path.to_str().unwrap(), "--voxel", "0"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--voxel"), "{}", stderr(&o));
}
