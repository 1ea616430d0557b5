use argus_planner::{MotionValidity, StateValidity};
fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("library/default_cell/scenario.toml");
    let l = argus_scenarios::load(&path).unwrap();
    let known = l.known_geometry().unwrap();
    let plan = l.scenario.plan.clone().unwrap();
    println!("disabled self pairs: {:?}", known.self_collision().unwrap().disabled_pairs().iter().map(|d| (d.a_name.clone(), d.b_name.clone(), d.reason)).collect::<Vec<_>>());
    println!("checked pairs: {}", known.self_collision().unwrap().checked_pairs().len());
    println!("ignored statics: {:?}", known.statics().unwrap().ignored());
    let s = &plan.start; let g = &plan.goal;
    println!("start valid {} goal valid {}", known.is_valid(s), known.is_valid(g));
    let mid: Vec<f64> = s.iter().zip(g).map(|(a, b)| 0.5 * (a + b)).collect();
    println!("mid valid {} explain {:?}", known.is_valid(&mid), known.explain(&mid));
    let near: Vec<f64> = s.iter().zip(g).map(|(a, b)| a + 0.05 * (b - a)).collect();
    println!("start->near motion {}", known.is_motion_valid(s, &near));
    let mut poses = Vec::new();
    l.checker.robot().link_poses(s, &mut poses);
    for m in [0.0005, 0.001, 0.0025, 0.005, 0.01] {
        let sc = known.self_collision().unwrap().colliding_pair_within(&poses, m);
        let st = known.statics().unwrap().colliding_within(&poses, known.self_collision().unwrap().bodies(), m);
        println!("margin {m}: self {:?} static {:?}", sc, st);
    }
    let up = vec![0.0, -1.5708, 0.0, -1.5708, 0.0, 0.0];
    println!("up valid {} {:?}", known.is_valid(&up), known.explain(&up));
}
#[allow(dead_code)]
fn unused() {}
