//! Obstacles hidden behind static objects: the library scenarios that put them there fail the
//! suite without static occlusion and pass with it, and random cells with static objects
//! standing between cameras and obstacles have no false negative (rendered frames, the suite's
//! masking rule, exact parry3d truth).

use std::fmt::Write;
use std::path::{Path, PathBuf};

use argus_scenarios::run_scenario;
use rand::{RngExt, SeedableRng};

fn library() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library")
}

/// The scenario with its checker stripped of static geometry (today's checker before static
/// occlusion).
fn without_static_occlusion(name: &str) -> argus_scenarios::LoadedScenario {
    let mut loaded = argus_scenarios::load(&library().join(name).join("scenario.toml")).unwrap();
    loaded.checker = loaded.checker.clone().with_static_geometry(&[]).unwrap();
    loaded
}

#[test]
fn obstacles_behind_the_table_need_static_occlusion() {
    for name in ["static_hides_box", "static_hides_box_theta2"] {
        let with = argus_scenarios::load(&library().join(name).join("scenario.toml")).unwrap();
        let r = run_scenario(&with, 2000, 1).unwrap();
        assert!(r.passed() && r.true_collisions > 0, "{name}: {r:?}");
        assert!(
            r.masking
                .iter()
                .all(|m| m.covered && !m.masked_in.is_empty())
        );
        let r = run_scenario(&without_static_occlusion(name), 2000, 1).unwrap();
        assert!(r.false_negatives > 0, "{name}: {r:?}");
        assert!(r.checks_failed() > 0, "{name}: {:?}", r.checks);
    }
}

/// One random cell: the planar robot, 2–4 cameras around it, 1–3 small obstacles, and for each
/// obstacle a static box or pillar on the line of sight from a random camera, tall enough to
/// hide part of it, written after every obstacle. The draw may not be a valid scenario (an
/// obstacle reaching into a static object or touching the robot): the caller draws again.
fn random_cell(rng: &mut impl RngExt, robots: &Path) -> String {
    let c = rng.random_range(2..=4usize);
    let theta = rng.random_range(0..c).min(2);
    let mut s = String::new();
    let current = [
        rng.random_range(-0.6..0.6),
        rng.random_range(-0.6..0.6),
        rng.random_range(-3.0..3.0),
    ];
    writeln!(
        s,
        "name = \"random\"\n[robot]\nurdf = \"{}\"\ncurrent = [{}, {}, {}]\n[workspace]\nmin = [-1.5, -1.5, 0.0]\nmax = [1.5, 1.5, 1.2]\n[checker]\ntheta = {theta}\nrobot_margin_px = {}",
        robots.join("planar.urdf").display(),
        current[0],
        current[1],
        current[2],
        rng.random_range(0..3)
    )
    .unwrap();
    let base = rng.random_range(0.0..std::f64::consts::TAU);
    let mut cams = Vec::new();
    for k in 0..c {
        let a = base + k as f64 * std::f64::consts::TAU / c as f64 + rng.random_range(-0.3..0.3);
        let r = rng.random_range(3.5..4.5);
        let p = [r * a.cos(), r * a.sin(), rng.random_range(1.2..2.6)];
        cams.push(p);
        writeln!(
            s,
            "[[camera]]\nname = \"cam{k}\"\nwidth = 200\nheight = 150\nfx = 150.0\nfy = 150.0\ncx = 99.5\ncy = 74.5\nposition = [{}, {}, {}]\nlook_at = [0.0, 0.0, 0.4]",
            p[0], p[1], p[2]
        )
        .unwrap();
    }
    let n = rng.random_range(1..=3);
    let mut statics = String::new();
    for i in 0..n {
        let (x, y) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let h = rng.random_range(0.1..0.4);
        let w = rng.random_range(0.08..0.2);
        writeln!(
            s,
            "[[obstacle]]\nname = \"o{i}\"\nshape = \"box\"\nsize = [{w}, {w}, {h}]\nposition = [{x}, {y}, {}]",
            h / 2.0 + 0.001
        )
        .unwrap();
        // A static object part of the way towards a camera, as tall as the line of sight
        // to the obstacle's top there, or a bit less or more.
        let cam = cams[rng.random_range(0..c)];
        let t = rng.random_range(0.15..0.45);
        let (sx, sy) = (x + (cam[0] - x) * t, y + (cam[1] - y) * t);
        let sight = h + (cam[2] - h) * t;
        let sh = (sight * rng.random_range(0.7..1.2)).min(1.5);
        if rng.random_bool(0.5) {
            writeln!(
                statics,
                "[[static]]\nname = \"s{i}\"\nshape = \"box\"\nsize = [{}, {}, {sh}]\nposition = [{sx}, {sy}, {}]\nrpy = [0.0, 0.0, {}]",
                rng.random_range(0.1..0.5),
                rng.random_range(0.1..0.5),
                sh / 2.0,
                rng.random_range(-1.5..1.5)
            )
            .unwrap();
        } else {
            writeln!(
                statics,
                "[[static]]\nname = \"s{i}\"\nshape = \"cylinder\"\nradius = {}\nlength = {sh}\nposition = [{sx}, {sy}, {}]",
                rng.random_range(0.05..0.2),
                sh / 2.0
            )
            .unwrap();
        }
    }
    s + &statics
}

#[test]
fn random_cells_with_static_objects_in_the_line_of_sight_have_no_false_negatives() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
    let robots = library().join("robots");
    let dir = tempfile::tempdir().unwrap();
    let (mut cells, mut collisions, mut hidden_by_static, mut missed_without) = (0, 0, 0, 0);
    let mut draws = 0;
    while cells < 24 {
        draws += 1;
        assert!(draws < 200, "too many invalid draws");
        let text = random_cell(&mut rng, &robots);
        let file = dir.path().join(format!("cell{draws}.toml"));
        std::fs::write(&file, &text).unwrap();
        let Ok(loaded) = argus_scenarios::load(&file) else {
            continue;
        };
        cells += 1;
        let r = run_scenario(&loaded, 1500, draws).unwrap();
        assert_eq!(
            r.false_negatives, 0,
            "cell {draws}: false negatives at {:?}\n{text}",
            r.false_negative_configs
        );
        collisions += r.true_collisions;
        // The same cell judged without static occlusion, to show the draws test something.
        let mut blind = loaded;
        blind.checker = blind.checker.clone().with_static_geometry(&[]).unwrap();
        missed_without += run_scenario(&blind, 1500, draws).unwrap().false_negatives;
        // Obstacles the same cell without its static objects does not mask in some camera
        // where the real cell does: hidden there by static geometry.
        let bare_text: String = text.split("[[static]]").next().unwrap().to_string();
        let bare = dir.path().join(format!("bare{draws}.toml"));
        std::fs::write(&bare, bare_text).unwrap();
        if let Ok(b) = argus_scenarios::load(&bare) {
            let rb = run_scenario(&b, 0, 1).unwrap();
            for (m, mb) in r.masking.iter().zip(&rb.masking) {
                if m.covered && m.masked_in.iter().any(|c| !mb.masked_in.contains(c)) {
                    hidden_by_static += 1;
                }
            }
        }
    }
    println!(
        "{cells} cells ({draws} draws): {collisions} true collisions, {hidden_by_static} covered obstacles hidden by static objects in some camera, no false negative ({missed_without} without static occlusion)"
    );
    assert!(
        collisions > 300 && hidden_by_static >= 8 && missed_without > 0,
        "{collisions} {hidden_by_static} {missed_without}"
    );
}
