//! The footprint test against a plain reference: each corner projected by [`Camera`], the
//! rectangle's pixels counted one by one in the masks.

use nalgebra::Point3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::camera::Intrinsics;
use crate::mask::Mask;

/// A random mask of `w × h` with about a `p` share of a random rectangle set.
fn random_mask(rng: &mut ChaCha8Rng, w: u32, h: u32, p: f64) -> Mask {
    let mut m = Mask::new(w, h);
    let (x0, x1) = (rng.random_range(0..w), rng.random_range(0..w));
    let (y0, y1) = (rng.random_range(0..h), rng.random_range(0..h));
    for y in y0.min(y1)..=y0.max(y1) {
        for x in x0.min(x1)..=x0.max(x1) {
            if rng.random_bool(p) {
                m.set(x, y, true);
            }
        }
    }
    m.update_bbox();
    m
}

/// Static geometry's hidden-depth bound per pixel (row-major) and the lag, as the reference
/// sees them.
struct Extra<'a> {
    hidden: Option<&'a [f32]>,
    lag: Lag,
}

/// What the footprint of `[lo, hi]` grown by `tol` meets, by the rules in the module docs,
/// computed plainly (`slack` widens the footprint and the reach of the hidden-depth test);
/// `None` when a corner lies within a hair of the near plane (the two computations may round
/// it to either side).
fn reference(
    cam: &Camera,
    (o, a): (&Mask, &Mask),
    extra: &Extra<'_>,
    (lo, hi): (&Point3<f64>, &Point3<f64>),
    tol: f64,
    slack: f64,
) -> Option<Touch> {
    let tol = tol + extra.lag.px + slack;
    let near = NEAR_PLANE * (1.0 + 1e-9);
    let corners: Vec<Point3<f64>> = (0..8)
        .map(|s| {
            let pick = |a: usize| if s >> a & 1 == 1 { hi[a] } else { lo[a] };
            cam.optical_from_world() * Point3::new(pick(0), pick(1), pick(2))
        })
        .collect();
    if corners.iter().any(|p| (p.z - near).abs() < 1e-7) {
        return None;
    }
    let behind = corners.iter().filter(|p| p.z < near).count();
    let everything = Touch {
        obstacle: true,
        masked: true,
        all_obstacle: false,
        all_masked: false,
    };
    let unseen = Touch {
        obstacle: false,
        masked: true,
        all_obstacle: false,
        all_masked: true,
    };
    if behind == 8 {
        return Some(unseen);
    }
    if behind > 0 {
        return Some(everything);
    }
    let px: Vec<_> = corners.iter().map(|p| cam.project_optical(p)).collect();
    let lo_u = px.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
    let hi_u = px.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
    let lo_v = px.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    let hi_v = px.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let (x0, x1) = ((lo_u - tol + 0.5).floor(), (hi_u + tol + 0.5).floor());
    let (y0, y1) = ((lo_v - tol + 0.5).floor(), (hi_v + tol + 0.5).floor());
    let (w, h) = (f64::from(cam.width()), f64::from(cam.height()));
    let outside = x0 < 0.0 || y0 < 0.0 || x1 > w - 1.0 || y1 > h - 1.0;
    let (cx0, cx1, cy0, cy1) = (x0.max(0.0), x1.min(w - 1.0), y0.max(0.0), y1.min(h - 1.0));
    if cx0 > cx1 || cy0 > cy1 {
        return Some(unseen);
    }
    let far = corners.iter().map(|p| p.coords.norm()).fold(0.0, f64::max) + extra.lag.m + slack;
    let (mut n_o, mut n_a, mut area, mut hidden) = (0, 0, 0, false);
    for y in cy0 as u32..=cy1 as u32 {
        for x in cx0 as u32..=cx1 as u32 {
            area += 1;
            n_o += o.get(x, y) as u32;
            n_a += (o.get(x, y) || a.get(x, y)) as u32;
            if let Some(d) = extra.hidden {
                hidden |= f64::from(d[(y * cam.width() + x) as usize]) <= far;
            }
        }
    }
    Some(Touch {
        obstacle: n_o > 0,
        masked: outside || n_a > 0 || hidden,
        all_obstacle: !outside && n_o == area,
        all_masked: n_a == area,
    })
}

#[test]
fn footprints_meet_what_the_plain_projection_meets() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let (w, h) = (64, 48);
    let (mut compared, mut shapes, mut hidden_tested) = (0, [0usize; 4], 0);
    for _ in 0..40 {
        let f = rng.random_range(20.0..90.0);
        let intr = Intrinsics {
            fx: f,
            fy: f * rng.random_range(0.8..1.2),
            cx: rng.random_range(20.0..44.0),
            cy: rng.random_range(15.0..33.0),
            width: w,
            height: h,
        };
        let position = [0, 1, 2].map(|_| rng.random_range(-1.5..1.5));
        let target = [0, 1, 2].map(|_| rng.random_range(-0.3..0.3));
        let pose = Camera::pose_look_at(position, target, [0.0, 0.0, 1.0]).unwrap();
        let cam = Camera::new("c", intr, None, pose).unwrap();
        // Solid masks half the time, so that footprints lie wholly inside them.
        let (po, pr) = if rng.random_bool(0.5) {
            (0.3, 0.5)
        } else {
            (1.0, 1.0)
        };
        let o = random_mask(&mut rng, w, h, po);
        let r = random_mask(&mut rng, w, h, pr);
        // Static geometry hiding a random rectangle at random depths, and a lag, for half
        // the cameras.
        let depth: Option<Vec<f32>> = rng.random_bool(0.5).then(|| {
            let (x0, x1) = (rng.random_range(0..w), rng.random_range(0..w));
            let (y0, y1) = (rng.random_range(0..h), rng.random_range(0..h));
            // Nearly one depth over the rectangle, so that the footprint's least bound is
            // often between the node's distance and that distance plus the lag.
            let base: f32 = rng.random_range(0.3..4.0);
            let mut d = vec![f32::INFINITY; (w * h) as usize];
            for y in y0.min(y1)..=y0.max(y1) {
                for x in x0.min(x1)..=x0.max(x1) {
                    d[(y * w + x) as usize] = base + rng.random_range(0.0..0.05);
                }
            }
            d
        });
        let lag = if depth.is_some() {
            Lag {
                px: rng.random_range(0.0..2.0),
                m: rng.random_range(0.0..0.3),
            }
        } else {
            Lag::default()
        };
        let extra = Extra {
            hidden: depth.as_deref(),
            lag,
        };
        let bound = depth
            .clone()
            .and_then(|d| crate::occlusion::HiddenDepth::from_depth(w, h, d))
            .map(|d| d.block_bounds().clone())
            .map(std::sync::Arc::new);
        let sets = CameraSets::new(&cam, AreaTable::new(&o, &[&r]), false, bound, lag);
        for _ in 0..500 {
            let c = Point3::from([0, 1, 2].map(|_| rng.random_range(-1.0..1.0)));
            let e = nalgebra::Vector3::from(
                [0, 1, 2].map(|_| 10f64.powf(rng.random_range(-3.0..-0.3))),
            );
            let (lo, hi) = (c - e, c + e);
            let tol = rng.random_range(0.0..3.0);
            let t = touch(&sets, &lo, &hi, tol);
            let (Some(less), Some(more)) = (
                reference(&cam, (&o, &r), &extra, (&lo, &hi), tol, -1e-6),
                reference(&cam, (&o, &r), &extra, (&lo, &hi), tol, 1e-6),
            ) else {
                continue;
            };
            compared += 1;
            let shape = match (more.masked, more.all_masked, more.obstacle) {
                (true, true, false) => 0,
                (true, false, true) if !more.all_obstacle => 1,
                _ if more.all_masked => 2,
                _ => 3,
            };
            shapes[shape] += 1;
            // Growing the footprint only adds pixels: what the narrower one meets, the
            // footprint meets; what it wholly lies in, the wider one lies in. The hidden-depth
            // test reads blocks of pixels, so it may find more than the pixels do (never less).
            let at = format!("box {lo:?}..{hi:?} tol {tol}: {t:?} vs {less:?} / {more:?}");
            assert!(!less.obstacle || t.obstacle, "{at}");
            assert!(!t.obstacle || more.obstacle, "{at}");
            assert!(!less.masked || t.masked, "{at}");
            if depth.is_none() {
                assert!(!t.masked || more.masked, "{at}");
            } else {
                let plain = Extra { hidden: None, lag };
                let masks_only = reference(&cam, (&o, &r), &plain, (&lo, &hi), tol, -1e-6);
                hidden_tested += masks_only.is_some_and(|m| less.masked && !m.masked) as usize;
            }
            assert!(!more.all_obstacle || t.all_obstacle, "{at}");
            assert!(!t.all_obstacle || less.all_obstacle, "{at}");
            assert!(!more.all_masked || t.all_masked, "{at}");
            assert!(!t.all_masked || less.all_masked, "{at}");
        }
        // Boxes with a coordinate that is not a number, or infinite: everything assumed.
        for k in 0..60 {
            let mut lo = Point3::from([0, 1, 2].map(|_| rng.random_range(-1.0..1.0)));
            let mut hi = lo + nalgebra::Vector3::repeat(0.1);
            let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][k % 3];
            if k % 2 == 0 {
                lo[k % 3] = bad;
            } else {
                hi[(k / 2) % 3] = bad;
            }
            let t = touch(&sets, &lo, &hi, 1.0);
            let everything = Touch {
                obstacle: true,
                masked: true,
                all_obstacle: false,
                all_masked: false,
            };
            assert_eq!(t, everything, "box {lo:?}..{hi:?}");
        }
        // A camera that sees an obstacle everywhere sees one in every footprint.
        let everywhere = CameraSets::new(&cam, AreaTable::new(&o, &[&r]), true, None, lag);
        let t = touch(
            &everywhere,
            &Point3::origin(),
            &Point3::new(0.1, 0.1, 0.1),
            1.0,
        );
        assert!(
            t.obstacle && t.masked && t.all_obstacle && t.all_masked,
            "{t:?}"
        );
    }
    assert!(compared > 15_000, "{compared}");
    // Every kind of answer occurs: unseen, across the near plane or partly O, wholly masked,
    // partly masked.
    assert!(shapes.iter().all(|&n| n > 100), "{shapes:?}");
    // Static geometry decided some footprints the masks alone leave empty.
    assert!(hidden_tested > 100, "{hidden_tested}");
}
