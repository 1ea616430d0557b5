//! A checker error is an error, never a collision and never "keep going": planning against a
//! validity whose checks fail reports the checker's error, and a live frame set the checker
//! refuses leaves the robot commanded to stop.

mod common;

use common::library;

use argus_cell::ImageValidity;
use argus_checker::{CheckerError, LiveFrame};
use argus_planner::{
    JointSpace, PlanSettings, PlanSetup, PlannerError, StateValidity, Termination,
};
use argus_scenarios::load::{BACKGROUND, robot_object, static_objects};
use argus_scenarios::render::render_view;
use argus_scenarios::run::RunOptions;

#[test]
fn planning_over_checks_the_checker_refuses_is_the_checkers_error() {
    let l = argus_scenarios::load(&library("default_cell")).unwrap();
    let scene = l.scene().unwrap();
    // A space of three joints for a six-joint robot: every check is refused.
    let space = JointSpace::uniform(3, -1.0, 1.0).unwrap();
    let image = ImageValidity::new(&l.checker, &scene);
    let setup = PlanSetup::new(space, image, PlanSettings::default());
    let (start, goal) = ([0.0, 0.0, 0.0], [0.5, 0.5, 0.5]);
    match setup.solve(&start, &goal, &Termination::iterations(100)) {
        Err(PlannerError::Validity(e)) => {
            let checker = e.get().downcast_ref::<CheckerError>();
            assert!(
                matches!(checker, Some(CheckerError::DofMismatch { .. })),
                "{e}"
            );
        }
        other => panic!("expected the checker's error, got {other:?}"),
    }
    // The validity itself answers "not valid" and keeps the error.
    let image = ImageValidity::new(&l.checker, &scene);
    assert!(!image.is_valid(&start));
    assert!(image.failure().is_some());
    let fine = ImageValidity::new(&l.checker, &scene);
    assert!(fine.is_valid(&l.scenario.robot.current));
    assert!(fine.failure().is_none());
}

#[test]
fn a_frame_set_the_checker_refuses_stops_the_robot() {
    let loaded = argus_scenarios::load(&library("person_walks_in")).unwrap();
    let plan = loaded.scenario.plan.as_ref().unwrap();
    let mut rp = argus_scenarios::run::replanner(&loaded, &RunOptions::default()).unwrap();
    let mut objects = static_objects(&loaded.scenario);
    objects.push(robot_object(&loaded.world, &plan.start));
    let images: Vec<_> = loaded
        .checker
        .cameras()
        .iter()
        .map(|cam| render_view(cam, &objects, BACKGROUND))
        .collect();
    let frames = |t: f64| -> Vec<LiveFrame<'_>> {
        images
            .iter()
            .map(|img| LiveFrame {
                image: Some(img),
                stamp: t,
                joints: None,
            })
            .collect()
    };
    let first = rp.on_frames(0.0, &frames(0.0), None).unwrap();
    assert!(rp.replanner().heads_for_goal(), "{:?}", first.decision);
    let t = 1.0 / 30.0;
    let mut short = frames(t);
    short.pop();
    let err = rp.on_frames(t, &short, None).unwrap_err();
    assert!(err.to_string().contains("camera"), "{err}");
    // Commanded: a stop from t + latency, no longer the way to the goal.
    let core = rp.replanner();
    assert!(!core.heads_for_goal());
    let m = core.motion();
    let latency = core.config().latency;
    assert!(m.t_end() <= t + latency + rp.stopping_time() + 1e-9);
    let (_, qd) = m.state(m.t_end());
    assert!(qd.iter().all(|v| *v == 0.0));
}
