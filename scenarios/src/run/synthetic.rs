//! Synthetic runs: obstacles move along their `[[keyframe]]`s, every frame set is rendered
//! with the robot where its commanded motion has it, camera `[[fault]]`s are applied, and the
//! executed motion is graded against the moving obstacles with parry3d.

use argus_checker::LiveFrame;
use argus_planner::replan::{Action, TimedMotion};
use image::{Rgb, RgbImage};

use super::baseline::BaselineRun;
use super::keep::Keeper;
use super::{RunEvent, RunLog, RunOptions, run_section};
use crate::error::{Result, ScenarioError};
use crate::load::{
    BACKGROUND, LoadedScenario, obstacle_objects, placed, robot_object, static_objects,
    world_source,
};
use crate::render::{add_noise, render_view};
use crate::schema::{FaultKind, ObjectSection};
use crate::truth;

/// Ground-truth samples per frame period (then bisected where the clearances do not certify).
const TRUTH_STEPS: usize = 8;

/// Halvings of a ground-truth interval before an uncertified one counts as a contact.
const TRUTH_DEPTH: u32 = 10;

/// The obstacles at time `t`: each named one moved along its keyframes (linear interpolation
/// of position and, per component, of roll-pitch-yaw).
pub fn obstacles_at(loaded: &LoadedScenario, t: f64) -> Vec<ObjectSection> {
    let s = &loaded.scenario;
    s.obstacle
        .iter()
        .map(|o| {
            let Some(name) = &o.name else {
                return o.clone();
            };
            let mut prev = (0.0, o.position, o.rpy);
            let mut out = o.clone();
            for k in s.keyframe.iter().filter(|k| &k.obstacle == name) {
                let next = (k.t, k.position, k.rpy.unwrap_or(prev.2));
                if t <= next.0 {
                    let span = next.0 - prev.0;
                    let f = if span > 0.0 {
                        ((t - prev.0) / span).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    for j in 0..3 {
                        out.position[j] = prev.1[j] + f * (next.1[j] - prev.1[j]);
                        out.rpy[j] = prev.2[j] + f * (next.2[j] - prev.2[j]);
                    }
                    return out;
                }
                prev = next;
            }
            out.position = prev.1;
            out.rpy = prev.2;
            out
        })
        .collect()
}

/// The obstacles as solids (every one representable: [`check_obstacle_solids`] ran first).
fn obstacle_solids(obstacles: &[ObjectSection]) -> Vec<truth::Solid> {
    obstacles
        .iter()
        .filter_map(|o| {
            let p = placed(o);
            truth::solid(&p.shape, &p.origin)
        })
        .collect()
}

/// An obstacle the ground truth cannot represent is an error, not an obstacle left out of the
/// grade (keyframes move obstacles, they never change their shapes, so once suffices).
fn check_obstacle_solids(loaded: &LoadedScenario) -> Result<()> {
    for (k, o) in loaded.scenario.obstacle.iter().enumerate() {
        let p = placed(o);
        if truth::solid(&p.shape, &p.origin).is_none() {
            return Err(ScenarioError::Invalid {
                path: loaded.path.clone(),
                field: format!("obstacle[{k}]"),
                reason: "the ground truth cannot represent this shape".into(),
            });
        }
    }
    Ok(())
}

/// The fastest any obstacle point moves between keyframes, m/s. A keyframe that turns an
/// obstacle makes it infinite (the ground truth then certifies nothing near it and reports
/// every close approach as a contact: conservative).
fn keyframe_speed(loaded: &LoadedScenario) -> f64 {
    let s = &loaded.scenario;
    let mut v: f64 = 0.0;
    for o in s.obstacle.iter() {
        let Some(name) = &o.name else { continue };
        let mut prev = (0.0, o.position, o.rpy);
        for k in s.keyframe.iter().filter(|k| &k.obstacle == name) {
            let rpy = k.rpy.unwrap_or(prev.2);
            let d = (0..3)
                .map(|j| (k.position[j] - prev.1[j]).powi(2))
                .sum::<f64>()
                .sqrt();
            if rpy != prev.2 || (k.t <= prev.0 && d > 0.0) {
                v = f64::INFINITY;
            } else if k.t > prev.0 {
                v = v.max(d / (k.t - prev.0));
            }
            prev = (k.t, k.position, rpy);
        }
    }
    v
}

/// Robot–obstacle clearance at time `tau` (0 when touching; infinite without obstacles).
fn clearance(loaded: &LoadedScenario, motion: &TimedMotion, tau: f64) -> f64 {
    clearance_at(loaded, &motion.state(tau).0, tau)
}

/// The ground-truth distance between the robot at `q` and the scenario's obstacles where they
/// are at `t`, metres (0: in contact; infinite without obstacles).
pub fn clearance_at(loaded: &LoadedScenario, q: &[f64], tau: f64) -> f64 {
    let robot_now = loaded.world_solids(q);
    let obstacles = obstacle_solids(&obstacles_at(loaded, tau));
    if obstacles.is_empty() {
        return f64::INFINITY;
    }
    if truth::intersects(&robot_now, &obstacles) {
        return 0.0;
    }
    truth::distance(&robot_now, &obstacles).max(0.0)
}

/// The smallest sampled clearance over `[t0, t1]` and the first time a contact cannot be ruled
/// out: an interval is clear when the clearances at its ends add up to at least how far robot
/// and obstacles can move in it (the robot's link-travel bound `Σ_k TV_k r_k`, `TV_k` joint
/// k's total variation along the commanded pieces through waypoints and blends — plus the
/// obstacles' top speed times its length; the pieces join exactly up to rounding, far below
/// the certificate's resolution); otherwise it is halved, [`TRUTH_DEPTH`] times at most, and an interval
/// still uncertified then counts as a contact.
pub(super) fn truth_between(
    loaded: &LoadedScenario,
    motion: &TimedMotion,
    bounds: &[f64],
    v_obstacles: f64,
    t0: f64,
    t1: f64,
) -> (f64, Option<f64>) {
    let travel = |a: f64, b: f64| {
        // Every joint's total variation over (a, b), through waypoints and along blends.
        let robot: f64 = motion
            .joint_variation(a, b)
            .iter()
            .zip(bounds)
            .filter(|(v, _)| **v != 0.0)
            .map(|(v, r)| v * r)
            .sum();
        robot + v_obstacles * (b - a)
    };
    let mut min = f64::INFINITY;
    let mut hit = None;
    let mut stack: Vec<(f64, f64, f64, f64, u32)> = Vec::new();
    let steps: Vec<f64> = (0..=TRUTH_STEPS)
        .map(|i| t0 + (t1 - t0) * i as f64 / TRUTH_STEPS as f64)
        .collect();
    let ds: Vec<f64> = steps
        .iter()
        .map(|&t| clearance(loaded, motion, t))
        .collect();
    for (i, w) in steps.windows(2).enumerate() {
        stack.push((w[0], ds[i], w[1], ds[i + 1], 0));
    }
    stack.reverse();
    while let Some((a, da, b, db, depth)) = stack.pop() {
        min = min.min(da).min(db);
        if da == 0.0 {
            hit = Some(hit.map_or(a, |h: f64| h.min(a)));
            continue;
        }
        if da.is_infinite() || db.is_infinite() || da + db >= travel(a, b) {
            continue;
        }
        if depth >= TRUTH_DEPTH {
            hit = Some(hit.map_or(a, |h: f64| h.min(a)));
            continue;
        }
        let m = 0.5 * (a + b);
        let dm = clearance(loaded, motion, m);
        stack.push((m, dm, b, db, depth + 1));
        stack.push((a, da, m, dm, depth + 1));
    }
    (min, hit)
}

/// Renders a run's frame sets: the scene with the robot where it is commanded to be, camera
/// faults applied, sensor noise added; remembers each camera's last frame for `freeze`.
pub struct FrameRenderer<'a> {
    names: Vec<&'a str>,
    statics: Vec<crate::render::RenderObject>,
    render: crate::schema::RenderSection,
    previous: Vec<Option<RgbImage>>,
}

impl<'a> FrameRenderer<'a> {
    /// A renderer for `loaded`'s run that has drawn nothing yet.
    pub fn new(loaded: &'a LoadedScenario) -> Self {
        let names = loaded.scenario.camera_names();
        FrameRenderer {
            previous: vec![None; names.len()],
            names,
            statics: static_objects(&loaded.scenario),
            render: loaded.scenario.render.unwrap_or_default(),
        }
    }

    /// Frame set number `frame`, captured at `t` with the robot at `q`: one image per camera
    /// (`None`: dropped) and its capture time.
    pub fn frame_set(
        &mut self,
        loaded: &LoadedScenario,
        frame: usize,
        t: f64,
        q: &[f64],
    ) -> (Vec<Option<RgbImage>>, Vec<f64>) {
        let mut objects = self.statics.clone();
        objects.push(robot_object(&loaded.world, q));
        objects.extend(obstacle_objects(&obstacles_at(loaded, t)));
        let mut images: Vec<Option<RgbImage>> = Vec::with_capacity(self.names.len());
        let mut stamps = vec![t; self.names.len()];
        for (k, cam) in loaded.checker.cameras().iter().enumerate() {
            let fault = loaded
                .scenario
                .fault
                .iter()
                .find(|f| f.camera == self.names[k] && f.active(t));
            let (w, h) = (cam.width(), cam.height());
            let image = match fault.map(|f| f.kind) {
                Some(FaultKind::Drop) => None,
                Some(FaultKind::Freeze) if self.previous[k].is_some() => self.previous[k].clone(),
                Some(FaultKind::Dark) => Some(RgbImage::new(w, h)),
                Some(FaultKind::Blind) => Some(RgbImage::from_pixel(w, h, Rgb([255; 3]))),
                other => {
                    if let (Some(FaultKind::Delay), Some(f)) = (other, fault) {
                        stamps[k] = t - f.delay_s();
                    }
                    let mut img = render_view(cam, &objects, BACKGROUND);
                    let seed = self
                        .render
                        .seed
                        .wrapping_mul(1_000_003)
                        .wrapping_add((frame as u64) * 64 + k as u64 + 7);
                    add_noise(&mut img, self.render.run_noise(), seed);
                    Some(img)
                }
            };
            if let Some(img) = &image {
                self.previous[k] = Some(img.clone());
            }
            images.push(image);
        }
        (images, stamps)
    }
}

/// Simulates the scenario's run (see the module docs).
pub(super) fn simulate(
    loaded: &LoadedScenario,
    opts: &RunOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<RunLog> {
    let run = run_section(loaded);
    let duration = opts.duration.unwrap_or(run.duration);
    let period = 1.0 / run.frame_rate;
    let Some(frames) = super::frame_count(duration, run.frame_rate) else {
        return Err(ScenarioError::Invalid {
            path: loaded.path.clone(),
            field: if opts.duration.is_some() {
                "the run's duration (given with the run)".into()
            } else {
                "run.duration, run.frame_rate".into()
            },
            reason: format!(
                "{} s at {} Hz is more than {} frame sets",
                super::short_number(duration),
                super::short_number(run.frame_rate),
                super::MAX_RUN_FRAMES
            ),
        });
    };
    check_obstacle_solids(loaded)?;
    let mut rp = super::replanner(loaded, opts)?;
    let mut baseline = if opts.no_baseline {
        None
    } else {
        Some(BaselineRun::new(loaded, opts)?)
    };
    let mut renderer = FrameRenderer::new(loaded);
    let linger = opts.linger.unwrap_or(0.5);
    let mut events = Vec::with_capacity(frames.min(4096));
    let mut arrived_at = None;
    let mut min_distance = f64::INFINITY;
    let mut collision_at = None;
    let mut last_t = 0.0;
    let bounds = loaded.world.motion_bounds(world_source(&loaded.world));
    let v_obstacles = keyframe_speed(loaded);
    let mut keeper = Keeper::new(opts.keep_frames);
    let mut image_active = true;
    let mut goals = super::GoalSchedule::new(loaded);
    for frame in 0..frames {
        let t = frame as f64 * period;
        if let Some(goal) = goals.due(t) {
            let goal = goal.to_vec();
            if let Some(b) = baseline.as_mut() {
                b.set_goal(loaded, &goal)?;
            }
            rp.set_goal(&goal)
                .map_err(|e| super::planner_err(loaded, "goal", e))?;
        }
        if let Some(b) = baseline.as_mut().filter(|b| !b.done()) {
            b.step(
                loaded,
                t,
                period,
                &bounds,
                v_obstacles,
                goals.all_given(),
                linger,
            )?;
        }
        if image_active {
            last_t = t;
            let q = rp.replanner().motion().state(t).0;
            let (images, stamps) = renderer.frame_set(loaded, frame, t, &q);
            let live: Vec<LiveFrame<'_>> = images
                .iter()
                .zip(&stamps)
                .map(|(image, &stamp)| LiveFrame {
                    image: image.as_ref(),
                    stamp,
                    joints: None,
                })
                .collect();
            let report = rp
                .on_frames(t, &live, None)
                .map_err(|e| super::planner_err(loaded, "run", e))?;
            if keeper.active() {
                keeper.offer(
                    frame,
                    &report,
                    || images.clone(),
                    rp.last_validity().map(|v| v.0.scene().clone()),
                    || rp.replanner().motion().path_from(t),
                );
            }
            // Ground truth until the next frame set: the commanded motion against the moving
            // obstacles, certified between samples.
            let motion = rp.replanner().motion();
            let (frame_min, hit) =
                truth_between(loaded, motion, &bounds, v_obstacles, t, t + period);
            if collision_at.is_none() {
                collision_at = hit;
            }
            min_distance = min_distance.min(frame_min);
            let arrived = report.decision.action == Action::Arrived;
            events.push(RunEvent {
                frame,
                report,
                truth_distance: frame_min.is_finite().then_some(frame_min),
            });
            if arrived && arrived_at.is_none() && goals.all_given() {
                arrived_at = Some(t);
            }
            image_active = !arrived_at.is_some_and(|a| t >= a + linger);
        }
        progress(frame + 1, frames);
        if !image_active && baseline.as_ref().is_none_or(|b| b.done()) {
            break;
        }
    }
    if events.is_empty() {
        return Err(ScenarioError::Invalid {
            path: loaded.path.clone(),
            field: "run.duration".into(),
            reason: "gives no frame set".into(),
        });
    }
    let motion = rp.replanner().motion();
    let executed = motion.sample(0.0, last_t, 125.0);
    Ok(RunLog {
        events,
        executed,
        rest_s: Some(motion.time_at_rest(0.0, arrived_at.unwrap_or(last_t))),
        baseline: baseline.map(BaselineRun::finish),
        arrived_at,
        truth_min_distance: min_distance.is_finite().then_some(min_distance),
        truth_collision_at: collision_at,
        kept: keeper.finish(),
        ignored_joints: None,
    })
}
