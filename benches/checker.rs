//! Checker speed on the default cell (UR5, 4 cameras, 640x480, a person and a box), paper and
//! θ-hull methods:
//! per-configuration predicate, per-frame scene update (1 thread and all threads), motion
//! check, and rendering a frame set.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};

fn setup() -> argus_scenarios::LoadedScenario {
    load("default_cell")
}

fn load(name: &str) -> argus_scenarios::LoadedScenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("scenarios/library/{name}/scenario.toml"));
    argus_scenarios::load(&path).expect("library scenario loads")
}

fn random_configs(l: &argus_scenarios::LoadedScenario, n: usize) -> Vec<Vec<f64>> {
    let robot = l.checker.robot();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    (0..n)
        .map(|_| {
            (0..robot.dof())
                .map(|k| {
                    let j = robot.active_joint(k);
                    rng.random_range(j.limits.lower.max(-3.2)..j.limits.upper.min(3.2))
                })
                .collect()
        })
        .collect()
}

/// The paper's predicate (`[checker] method = "paper"`).
fn predicate(c: &mut Criterion) {
    let mut l = setup();
    l.checker = l.checker.with_method(argus_checker::Method::Paper);
    let scene = l.scene().unwrap();
    let configs = random_configs(&l, 1024);
    let mut s = l.checker.scratch();
    let mut k = 0;
    c.bench_function("predicate/is_free (default cell, random q)", |b| {
        b.iter(|| {
            k = (k + 1) % configs.len();
            black_box(l.checker.is_free(&scene, &configs[k], &mut s).unwrap())
        })
    });
    c.bench_function("predicate/check detailed (default cell, random q)", |b| {
        b.iter(|| {
            k = (k + 1) % configs.len();
            black_box(l.checker.check(&scene, &configs[k], &mut s).unwrap())
        })
    });
    // A mesh robot: its pieces' vertex counts bounded whatever the meshes' triangle counts.
    let mut m = load("ur5_mesh");
    m.checker = m.checker.with_method(argus_checker::Method::Paper);
    let mesh_scene = m.scene().unwrap();
    let mesh_configs = random_configs(&m, 1024);
    let mut ms = m.checker.scratch();
    c.bench_function("predicate/is_free (ur5_mesh, random q)", |b| {
        b.iter(|| {
            k = (k + 1) % mesh_configs.len();
            black_box(
                m.checker
                    .is_free(&mesh_scene, &mesh_configs[k], &mut ms)
                    .unwrap(),
            )
        })
    });
    let plan = l.scenario.plan.clone().unwrap();
    c.bench_function("motion/check_motion start->goal (default cell)", |b| {
        b.iter(|| {
            black_box(
                l.checker
                    .check_motion(&scene, &plan.start, &plan.goal, &mut s)
                    .unwrap(),
            )
        })
    });
}

/// Scene updates under the θ-hull (the default: difference images, robot images, the hull)
/// and under the paper's predicate (reconstruction instead of the hull).
fn scene_update(c: &mut Criterion) {
    let l = setup();
    let mut paper = setup();
    paper.checker = paper.checker.with_method(argus_checker::Method::Paper);
    let q = l.scenario.robot.current.clone();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut g = c.benchmark_group("scene");
    g.sample_size(20);
    g.bench_function("update 4 cameras, 1 thread", |b| {
        b.iter(|| one.install(|| black_box(l.checker.scene(&l.current_frames, &q).unwrap())))
    });
    g.bench_function("update 4 cameras, all threads", |b| {
        b.iter(|| black_box(l.checker.scene(&l.current_frames, &q).unwrap()))
    });
    g.bench_function("paper update 4 cameras, 1 thread", |b| {
        b.iter(|| {
            one.install(|| black_box(paper.checker.scene(&paper.current_frames, &q).unwrap()))
        })
    });
    g.bench_function("foreground 1 camera", |b| {
        b.iter(|| black_box(l.checker.foreground(0, &l.current_frames[0]).unwrap()))
    });
    g.bench_function("render 4 cameras 640x480", |b| {
        b.iter(|| {
            for k in 0..4 {
                black_box(argus_scenarios::load::render_frames(
                    &l.scenario,
                    &l.world,
                    &l.checker,
                    k,
                ));
            }
        })
    });
    g.finish();
}

/// Short motions (at most 0.3 rad per joint, the planners' range) that the checker accepts.
fn accepted_motions(
    l: &argus_scenarios::LoadedScenario,
    scene: &argus_checker::Scene,
    n: usize,
) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut s = l.checker.scratch();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let robot = l.checker.robot();
    let mut out = Vec::new();
    for a in random_configs(l, 20 * n) {
        let b: Vec<f64> = a
            .iter()
            .enumerate()
            .map(|(k, x)| {
                let j = robot.active_joint(k);
                (x + rng.random_range(-0.3..0.3)).clamp(j.limits.lower, j.limits.upper)
            })
            .collect();
        if l.checker.check_motion(scene, &a, &b, &mut s).unwrap().free {
            out.push((a, b));
            if out.len() == n {
                break;
            }
        }
    }
    out
}

/// The θ-hull: construction per frame set (one thread), queries and accepted motion checks,
/// on the default cell (primitive UR5), the generated mesh UR5, the vendor UR5e by its
/// collision meshes and the eight-camera cell.
fn hull(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for name in [
        "default_cell",
        "ur5_mesh",
        "ur5e_collision",
        "eight_cameras",
    ] {
        let l = load(name);
        assert_eq!(l.checker.config().method, argus_checker::Method::Hull);
        let scene = l.scene().unwrap();
        let mut g = c.benchmark_group(format!("hull/{name}"));
        g.sample_size(20);
        g.bench_function("build H, 1 thread", |b| {
            b.iter(|| one.install(|| black_box(l.checker.theta_hull(&scene))))
        });
        g.finish();
        let configs = random_configs(&l, 1024);
        let mut s = l.checker.scratch();
        let mut k = 0;
        c.bench_function(&format!("hull/{name}/is_free random q"), |b| {
            b.iter(|| {
                k = (k + 1) % configs.len();
                black_box(l.checker.is_free(&scene, &configs[k], &mut s).unwrap())
            })
        });
        let motions = accepted_motions(&l, &scene, 64);
        let mut m = 0;
        c.bench_function(&format!("hull/{name}/accepted motion check"), |b| {
            b.iter(|| {
                m = (m + 1) % motions.len();
                let (a, q) = &motions[m];
                black_box(l.checker.check_motion(&scene, a, q, &mut s).unwrap())
            })
        });
    }
}

/// Loading the default cell, and the static-occlusion bound inside it.
fn load_stages(c: &mut Criterion) {
    let l = setup();
    let statics: Vec<argus_checker::geometry::PlacedShape> = l
        .scenario
        .static_objects
        .iter()
        .map(argus_scenarios::load::placed)
        .collect();
    let geometry = argus_checker::StaticGeometry::new(&statics).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/library/default_cell/scenario.toml");
    let mut g = c.benchmark_group("load");
    g.sample_size(20);
    g.bench_function("static occlusion bound 4 cameras, 1 thread", |b| {
        b.iter(|| {
            for cam in l.checker.cameras() {
                black_box(geometry.hidden_depth(cam));
            }
        })
    });
    g.bench_function("static occlusion block bound 4 cameras, 1 thread", |b| {
        b.iter(|| {
            for cam in l.checker.cameras() {
                black_box(geometry.hidden_blocks(cam));
            }
        })
    });
    g.bench_function("default cell, 1 thread", |b| {
        b.iter(|| one.install(|| black_box(argus_scenarios::load(&path).unwrap())))
    });
    g.finish();
}

criterion_group!(benches, predicate, scene_update, hull, load_stages);
criterion_main!(benches);
