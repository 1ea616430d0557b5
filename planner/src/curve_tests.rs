//! Tests of the corner blend against finite differences and dense sampling.

use super::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random corner: three points in [-2, 2]^dof and a cut up to the shorter segment.
fn random_blend(rng: &mut ChaCha8Rng, dof: usize) -> Blend {
    loop {
        let mut p = || {
            (0..dof)
                .map(|_| rng.random_range(-2.0..2.0))
                .collect::<Vec<f64>>()
        };
        let (a, w, b) = (p(), p(), p());
        let max = euclidean(&w, &a).min(euclidean(&b, &w));
        let d = max * rng.random_range(0.05..1.0);
        if let Some(blend) = Blend::corner(&a, &w, &b, d) {
            return blend;
        }
    }
}

fn at(blend: &Blend, u: f64) -> Vec<f64> {
    let mut q = vec![0.0; blend.dof()];
    blend.point(u, &mut q);
    q
}

#[test]
fn ends_lie_on_the_segments_and_tangents_match_them() {
    let (a, w, b) = ([0.0, 0.0], [1.0, 0.0], [1.0, 2.0]);
    let blend = Blend::corner(&a, &w, &b, 0.5).unwrap();
    assert_eq!(blend.start(), &[0.5, 0.0]);
    assert_eq!(blend.end(), &[1.0, 0.5]);
    assert_eq!(at(&blend, 0.0), vec![0.5, 0.0]);
    assert_eq!(at(&blend, 1.0), vec![1.0, 0.5]);
    let mut t = [0.0; 2];
    blend.tangent(0.0, &mut t);
    assert_eq!(t, [1.0, 0.0]);
    blend.tangent(1.0, &mut t);
    assert_eq!(t, [0.0, 1.0]);
    assert_eq!(blend.length(), 1.0);
    // The curve passes (d/2)·sin(θ/2) from the corner: θ = 90°.
    let expected = 0.25 * std::f64::consts::FRAC_PI_4.sin();
    assert!((blend.deviation() - expected).abs() < 1e-15);
    let mid = at(&blend, 0.5);
    assert!((euclidean(&mid, &w) - expected).abs() < 1e-15);
}

#[test]
fn tangent_and_curvature_are_the_derivatives_in_sigma() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..200 {
        let blend = random_blend(&mut rng, 4);
        let h = 1e-6;
        let mut t = vec![0.0; 4];
        let mut c = vec![0.0; 4];
        blend.curvature(&mut c);
        for &u in &[0.1, 0.37, 0.5, 0.9] {
            blend.tangent(u, &mut t);
            let du = h / blend.length();
            let (qa, qb) = (at(&blend, u - du), at(&blend, u + du));
            let mut ta = vec![0.0; 4];
            let mut tb = vec![0.0; 4];
            blend.tangent(u - du, &mut ta);
            blend.tangent(u + du, &mut tb);
            for k in 0..4 {
                let fd = (qb[k] - qa[k]) / (2.0 * h);
                assert!((fd - t[k]).abs() < 1e-6, "tangent {} vs {fd}", t[k]);
                let fd2 = (tb[k] - ta[k]) / (2.0 * h);
                assert!((fd2 - c[k]).abs() < 1e-5 * (1.0 + c[k].abs()));
            }
        }
    }
}

#[test]
fn variation_bounds_dense_sampling_tightly() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let n = 20_000;
    for _ in 0..100 {
        let blend = random_blend(&mut rng, 3);
        let u0: f64 = rng.random_range(0.0..1.0);
        let u1: f64 = rng.random_range(u0..=1.0);
        let mut tv = vec![0.0; 3];
        blend.variation(u0, u1, &mut tv);
        let mut sampled = [0.0; 3];
        let mut prev = at(&blend, u0);
        for i in 1..=n {
            let q = at(&blend, u0 + (u1 - u0) * i as f64 / n as f64);
            for k in 0..3 {
                sampled[k] += (q[k] - prev[k]).abs();
            }
            prev = q;
        }
        // Sampling misses at most |d²q/du²|·Δu² around a turn.
        let du = (u1 - u0) / n as f64;
        for k in 0..3 {
            let second = 2.0 * (blend.start()[k] - 2.0 * blend.corner_point()[k] + blend.end()[k]);
            let resolution = second.abs() * du * du + 1e-9;
            assert!(
                sampled[k] <= tv[k],
                "sampled {} > bound {}",
                sampled[k],
                tv[k]
            );
            assert!(tv[k] <= sampled[k] + resolution, "bound {} loose", tv[k]);
        }
    }
}

#[test]
fn a_joint_that_goes_out_and_back_has_variation_not_net_change() {
    // Joint 1 goes 0 → 1 → 0: no net change over the blend, yet it travels.
    let (a, w, b) = ([0.0, 0.0], [1.0, 1.0], [2.0, 0.0]);
    let blend = Blend::corner(&a, &w, &b, 2f64.sqrt()).unwrap();
    let mut tv = [0.0; 2];
    blend.variation(0.0, 1.0, &mut tv);
    let (q0, q1) = (at(&blend, 0.0), at(&blend, 1.0));
    assert!((q1[1] - q0[1]).abs() < 1e-15);
    // q_1(u) = 2u(1 − u): peaks at 1/2 at u = 1/2.
    assert!((tv[1] - 1.0).abs() < 1e-10, "{}", tv[1]);
    assert!((tv[0] - 2.0).abs() < 1e-10);
}

#[test]
fn straight_or_degenerate_corners_are_refused() {
    let (a, w) = ([0.0, 0.0], [1.0, 0.0]);
    assert!(
        Blend::corner(&a, &w, &[2.0, 0.0], 0.5).is_none(),
        "collinear"
    );
    assert!(Blend::corner(&a, &w, &[1.0, 1.0], 0.0).is_none(), "no cut");
    assert!(
        Blend::corner(&a, &w, &[1.0, 1.0], 1e-300).is_none(),
        "a cut whose curvature overflows"
    );
    assert!(Blend::corner(&a, &w, &[1.0, 1.0], 1e-100).is_some());
    assert!(
        Blend::corner(&a, &w, &[1.0, 1.0], 1.5).is_none(),
        "longer than a segment"
    );
    assert!(
        Blend::corner(&a, &w, &[1.0, f64::NAN], 0.5).is_none(),
        "not finite"
    );
    assert!(Blend::corner(&a, &w, &[1.0], 0.5).is_none(), "lengths");
    assert!(
        Blend::corner(&a, &w, &[1.0, 1.0], 1.0).is_some(),
        "the whole segment"
    );
}

#[test]
fn the_curve_stays_in_the_control_box() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let blend = random_blend(&mut rng, 3);
        for i in 0..=100 {
            let q = at(&blend, i as f64 / 100.0);
            for (k, x) in q.iter().enumerate() {
                let pts = [blend.start()[k], blend.corner_point()[k], blend.end()[k]];
                let lo = pts.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = pts.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                assert!(lo - 1e-12 <= *x && *x <= hi + 1e-12);
            }
        }
    }
}
