//! `argus check --viz DIR`: the pictures exist with the cameras' sizes, their colours sit where
//! the checker's masks say, the montage shows every camera, and a folder that cannot be
//! written is one clear error with nothing left behind.

mod common;

use argus_checker::mask::Mask;
use argus_viz::draw::{self, outline};
use argus_viz::overlay;
use common::*;

/// Pixels of `m` as a list.
fn ones(m: &Mask) -> Vec<(u32, u32)> {
    m.iter_ones().collect()
}

#[test]
fn overlays_put_each_label_where_the_masks_say() {
    // The paper's overlay (pseudo-obstacles); the θ-hull's is checked in viz_plan.rs.
    let (dir, path) = write_scenario(&figure5_paper());
    let out = dir.path().join("viz");
    // One free configuration (case a) and one in collision (case d).
    let configs = [vec![0.7, -0.8, 0.0], vec![-0.7, 0.7, 0.0]];
    let o = argus(
        &[
            "check",
            path.to_str().unwrap(),
            "--config",
            "0.7,-0.8,0",
            "--config",
            "-0.7,0.7,0",
            "--viz",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(entries(&out), ["cam0.png", "cam1.png", "montage.png"]);
    assert_eq!(entries(dir.path()), ["planar.urdf", "scenario.toml", "viz"]);

    let loaded = argus_scenarios::load(&path).unwrap();
    let checker = &loaded.checker;
    let scene = loaded.scene().unwrap();
    let (mut blue, mut orange, mut red, mut outlined, mut background) = (0, 0, 0, 0, 0);
    for (k, cam) in checker.cameras().iter().enumerate() {
        let img = png(&out.join(format!("{}.png", cam.name())));
        assert_eq!(img.dimensions(), (cam.width(), cam.height()));
        let sc = &scene.cameras()[k];
        let t: Vec<Mask> = configs
            .iter()
            .map(|q| checker.robot_image(k, q).unwrap())
            .collect();
        let mut any_t = Mask::new(cam.width(), cam.height());
        let mut hits = any_t.clone();
        for m in &t {
            any_t.or_assign(m);
            let mut h = m.clone();
            h.and_assign(sc.occupied());
            hits.or_assign(&h);
        }
        // Intersections are red.
        for (x, y) in ones(&hits) {
            assert_eq!(
                img.get_pixel(x, y).0,
                draw::INTERSECTION,
                "{} ({x}, {y})",
                cam.name()
            );
            red += 1;
        }
        // Obstacle pixels away from every generated robot image are blue.
        let mut o_only = sc.obstacle().clone();
        o_only.and_not_assign(&any_t);
        for (x, y) in ones(&o_only) {
            assert_eq!(
                img.get_pixel(x, y).0,
                draw::OBSTACLE,
                "{} ({x}, {y})",
                cam.name()
            );
            blue += 1;
        }
        // Pseudo-obstacle pixels off the outlines and generated images are orange.
        let mut p_only = sc.pseudo().clone();
        p_only.and_not_assign(&any_t);
        p_only.and_not_assign(&outline(sc.robot()));
        for (x, y) in ones(&p_only) {
            assert_eq!(
                img.get_pixel(x, y).0,
                draw::PSEUDO,
                "{} ({x}, {y})",
                cam.name()
            );
            orange += 1;
        }
        // Outlines: green for the free configuration, magenta for the collision (off the red).
        // (The current robot's outline shows through as white dashes where they meet.)
        let mut dashes = outline(sc.robot());
        for (x, y) in ones(&dashes.clone()) {
            if !overlay::is_dash(x, y) {
                dashes.set(x, y, false);
            }
        }
        for (m, color) in t.iter().zip([draw::FREE, draw::COLLISION]) {
            let mut o = outline(m);
            o.and_not_assign(&hits);
            o.and_not_assign(&dashes);
            for other in t.iter().filter(|x| *x != m) {
                o.and_not_assign(&outline(other));
            }
            for (x, y) in ones(&o) {
                assert_eq!(img.get_pixel(x, y).0, color, "{} ({x}, {y})", cam.name());
                outlined += 1;
            }
        }
        // Everywhere else: the frame, dimmed — but for the configurations' numbers (#1, #2),
        // each drawn in its outline's colour above the outline.
        let mut rest = Mask::full(cam.width(), cam.height());
        for m in [&any_t, sc.occupied(), sc.robot()] {
            rest.and_not_assign(m);
        }
        let mut labels = image::RgbImage::new(cam.width(), cam.height());
        let mut numbered = 0;
        for (k, m) in t.iter().enumerate() {
            if let Some(b) = m.bbox() {
                let (x, y) = overlay::label_origin(&b);
                argus_viz::font::draw_text(&mut labels, x, y, &overlay::label(k), 1, [1, 1, 1]);
                let color = [draw::FREE, draw::COLLISION][k];
                numbered += labels
                    .enumerate_pixels()
                    .filter(|(x, y, p)| {
                        p.0 == [1, 1, 1] && rest.get(*x, *y) && img.get_pixel(*x, *y).0 == color
                    })
                    .count();
                for p in labels.pixels_mut() {
                    if p.0 == [1, 1, 1] {
                        p.0 = [2, 2, 2];
                    }
                }
            }
        }
        assert!(
            numbered > 10,
            "{}: the outlines are numbered ({numbered})",
            cam.name()
        );
        for (x, y, p) in labels.enumerate_pixels() {
            if p.0 != [0, 0, 0] {
                rest.set(x, y, false);
            }
        }
        let frame = &loaded.current_frames[k];
        for (x, y) in ones(&rest) {
            let want = frame
                .get_pixel(x, y)
                .0
                .map(|c| (c as f32 * draw::DIM).round() as u8);
            assert_eq!(img.get_pixel(x, y).0, want, "{} ({x}, {y})", cam.name());
            background += 1;
        }
    }
    for (what, n) in [
        ("blue", blue),
        ("orange", orange),
        ("red", red),
        ("outline", outlined),
    ] {
        assert!(n > 0, "no {what} pixel was checked");
    }
    assert!(background > 100_000, "{background}");

    // The montage: two 320x240 tiles side by side under at least 5 header lines (title, two
    // legend lines, two verdicts; long ones wrapped to the grid's width), each tile exactly
    // the camera's picture.
    let m = png(&out.join("montage.png"));
    let line = argus_viz::montage::LINE;
    let header = m.height() - 2 * 8 - (line + 240 + 8);
    assert_eq!(header % line, 0, "{}", m.height());
    let lines = header / line;
    assert!(lines >= 5, "{lines} header lines");
    assert!(m.width() >= 8 + 2 * (320 + 8), "{}", m.width());
    for (k, name) in ["cam0", "cam1"].iter().enumerate() {
        let tile = png(&out.join(format!("{name}.png")));
        let (x0, y0) = (8 + k as u32 * (320 + 8), 2 * 8 + lines * line + line);
        for (x, y, p) in tile.enumerate_pixels() {
            assert_eq!(m.get_pixel(x0 + x, y0 + y), p, "{name} tile at ({x}, {y})");
        }
    }
    // The verdict lines are written in the verdicts' colours (some text pixels of each).
    let count = |row: u32, color: [u8; 3]| {
        (row..row + line)
            .flat_map(|y| (0..m.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| m.get_pixel(x, y).0 == color)
            .count()
    };
    // A verdict line is in one colour: some line is free only, some collision only (the
    // legend's line names both colours).
    let rows = |a: [u8; 3], b: [u8; 3]| {
        (0..lines)
            .filter(|&n| count(8 + n * line, a) > 100 && count(8 + n * line, b) == 0)
            .count()
    };
    assert!(rows(draw::FREE, draw::COLLISION) >= 1);
    assert!(rows(draw::COLLISION, draw::FREE) >= 1);
}

#[test]
fn viz_into_an_existing_folder_keeps_its_files() {
    let (dir, path) = write_scenario(FIGURE5);
    let out = dir.path().join("viz");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = argus(
        &[
            "check",
            path.to_str().unwrap(),
            "--viz",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        entries(&out),
        ["cam0.png", "cam1.png", "montage.png", "notes.txt"]
    );
    // [[check]] entries: title, two legend lines and four verdict lines (long lines wrapped
    // to the grid's width).
    let line = argus_viz::montage::LINE;
    let h = png(&out.join("montage.png")).height();
    let header = h - 2 * 8 - (line + 240 + 8);
    assert_eq!(header % line, 0, "{h}");
    assert!(header / line >= 7, "{h}");
}

#[test]
fn an_unwritable_viz_folder_is_one_error_and_leaves_nothing() {
    unwritable_viz_folder("check", "viz", |o| {
        let err = stderr(o);
        assert!(!err.contains("panicked"), "{err}");
        assert!(stdout(o).is_empty(), "nothing checked before the error");
    });
}

#[test]
fn a_checked_configuration_at_the_current_one_leaves_the_current_outline_visible() {
    let (dir, path) = write_scenario(FIGURE5);
    let out = dir.path().join("viz");
    let o = argus(
        &[
            "check",
            path.to_str().unwrap(),
            "--config",
            "0,0,0",
            "--viz",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let loaded = argus_scenarios::load(&path).unwrap();
    let scene = loaded.scene().unwrap();
    for (k, cam) in loaded.checker.cameras().iter().enumerate() {
        let img = png(&out.join(format!("{}.png", cam.name())));
        let t = outline(&loaded.checker.robot_image(k, &[0.0, 0.0, 0.0]).unwrap());
        let r = outline(scene.cameras()[k].robot());
        let (mut white, mut green) = (0, 0);
        for (x, y) in ones(&r) {
            if !t.get(x, y) {
                continue;
            }
            let p = img.get_pixel(x, y).0;
            if overlay::is_dash(x, y) {
                white += usize::from(p == draw::CURRENT_ROBOT);
            } else {
                green += usize::from(p == draw::FREE);
            }
        }
        // Where the two outlines run together, both show: white dashes between green.
        assert!(white > 20 && green > 20, "{}: {white} {green}", cam.name());
    }
}
