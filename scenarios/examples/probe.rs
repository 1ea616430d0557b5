fn main() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("library/default_cell/scenario.toml");
    let t = std::time::Instant::now();
    let l = argus_scenarios::load(&path).unwrap();
    println!("load {:?}", t.elapsed());
    for w in &l.warnings {
        println!("warning {w}");
    }
    for v in l.checker.views() {
        println!("{v:?}");
    }
    let t = std::time::Instant::now();
    let scene = l.scene().unwrap();
    println!("scene {:?}", t.elapsed());
    for (k, c) in scene.cameras.iter().enumerate() {
        println!(
            "cam{k}: fg {} robot {} obst {} pseudo {}",
            c.foreground.count(),
            c.robot.count(),
            c.obstacle.count(),
            c.pseudo.count()
        );
    }
    for w in l.checker.calibration_check(&scene) {
        println!("calib {w}");
    }
    let mut poses = Vec::new();
    let plan = l.scenario.plan.clone().unwrap();
    for q in [
        l.scenario.robot.current.clone(),
        plan.start.clone(),
        plan.goal.clone(),
    ] {
        l.checker.robot().link_poses(&q, &mut poses);
        let tool = poses.last().unwrap().translation.vector;
        let r = l.checker.explain(&scene, &q).unwrap();
        println!(
            "q {q:?} tool {:.3?} verdict {:?} case {} cams {:?} links {:?}",
            tool, r.verdict.collision, r.verdict.case, r.cameras, r.links
        );
    }
    let mut s = l.checker.scratch();
    let t = std::time::Instant::now();
    let m = l
        .checker
        .check_motion(&scene, &plan.start, &plan.goal, &mut s)
        .unwrap();
    println!("motion {m:?} {:?}", t.elapsed());
    for (k, cam) in l.checker.cameras().iter().enumerate() {
        l.current_frames[k]
            .save(format!("/tmp/{}_cur.png", cam.name()))
            .unwrap();
    }
}
