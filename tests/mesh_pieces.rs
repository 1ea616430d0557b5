//! A mesh robot's pieces: queries use bounded outer polytopes of the meshes' hulls (a cost
//! independent of the triangle count), while the robot image a scene masks obstacle pixels
//! with is drawn from the exact hulls, so it does not grow.

use std::path::Path;

use argus_checker::silhouette::RobotGeometry;

#[test]
fn scene_robot_images_use_exact_hulls_and_queries_bounded_ones() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library/ur5_mesh/scenario.toml");
    let l = argus_scenarios::load(&path).unwrap();
    let ch = &l.checker;
    let source = ch.config().geometry;
    let exact = RobotGeometry::exact(ch.robot(), source).unwrap();
    let bounded = ch.geometry();
    // The generated meshes have hulls above the bound: the query pieces are smaller.
    let n = |g: &RobotGeometry| {
        g.pieces()
            .iter()
            .map(|p| p.piece.vertices.len())
            .sum::<usize>()
    };
    assert!(n(bounded) < n(&exact), "{} vs {}", n(bounded), n(&exact));
    let q = &l.scenario.robot.current;
    let mut poses = Vec::new();
    ch.robot().link_poses(q, &mut poses);
    let half = ch.config().robot_half_px();
    let mut larger = 0;
    for (k, cam) in ch.cameras().iter().enumerate() {
        let image = ch.robot_image(k, q).unwrap();
        let (want, _) = exact.mask(cam, &poses, half, &mut exact.scratch());
        assert_eq!(
            image,
            want,
            "{}: the scene's robot image is the exact hulls'",
            cam.name()
        );
        let (query, _) = bounded.mask(cam, &poses, half, &mut bounded.scratch());
        let mut outside = image.clone();
        outside.and_not_assign(&query);
        assert_eq!(
            outside.count(),
            0,
            "{}: a query silhouette contains the image",
            cam.name()
        );
        larger += query.count() - image.count();
    }
    assert!(larger > 0, "the bounded polytopes are larger somewhere");
}
