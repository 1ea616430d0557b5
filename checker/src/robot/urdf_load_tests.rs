//! Tests of URDF loading: structure errors, configuration choice, geometry and meshes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::CheckerError;
use crate::geometry::Shape;
use crate::robot::fixtures::{TWO_LINK_ARM, load_err, load_str};
use crate::robot::mesh_load::test_files::{write_ascii_stl, write_binary_stl, write_obj};
use crate::robot::{GeometrySource, LoadOptions, RobotModel};

fn structure_what(e: CheckerError) -> String {
    match e {
        CheckerError::UrdfStructure { path, what } => {
            assert_eq!(path, PathBuf::from("<string>"));
            what
        }
        other => panic!("expected a structure error, got {other:?}"),
    }
}

fn chain(joints: &str) -> String {
    format!(r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>{joints}</robot>"#)
}

fn fixed(name: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/></joint>"#
    )
}

#[test]
fn structure_errors_name_the_element() {
    let opts = LoadOptions::default();
    let two_roots = structure_what(load_err(&chain(&fixed("j", "a", "b")), &opts));
    assert!(
        two_roots.contains("2 root links") && two_roots.contains("'c'"),
        "{two_roots}"
    );
    let xml = chain(&(fixed("j1", "a", "b") + &fixed("j2", "nowhere", "c")));
    let unknown = structure_what(load_err(&xml, &opts));
    assert!(
        unknown.contains("'j2'") && unknown.contains("'nowhere'"),
        "{unknown}"
    );
    let xml = chain(&(fixed("j1", "a", "b") + &fixed("j2", "b", "c") + &fixed("j3", "c", "b")));
    let two_parents = structure_what(load_err(&xml, &opts));
    assert!(two_parents.contains("two parent joints"), "{two_parents}");
    let xml = chain(&(fixed("j1", "a", "b") + &fixed("j2", "b", "c") + &fixed("j3", "c", "a")));
    assert!(structure_what(load_err(&xml, &opts)).contains("cycle"));
    // A cycle detached from the root.
    let xml = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
        <joint name="j1" type="fixed"><parent link="b"/><child link="c"/></joint>
        <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint></robot>"#;
    let cut = structure_what(load_err(xml, &opts));
    assert!(cut.contains("cycle") && cut.contains("'b'"), "{cut}");
}

#[test]
fn unparsable_xml_is_a_parse_error() {
    match RobotModel::from_urdf_str("<robot name='x'><link", Path::new("."), &Default::default()) {
        Err(CheckerError::UrdfParse { path, .. }) => assert_eq!(path, PathBuf::from("<string>")),
        other => panic!("{other:?}"),
    }
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("bad.urdf");
    std::fs::write(&file, "not xml at all <<<").unwrap();
    match RobotModel::from_urdf_file(&file, &Default::default()) {
        Err(CheckerError::UrdfParse { path, .. }) => assert_eq!(path, file),
        other => panic!("{other:?}"),
    }
    let missing = tmp.path().join("missing.urdf");
    assert!(matches!(
        RobotModel::from_urdf_file(&missing, &Default::default()),
        Err(CheckerError::Io { .. })
    ));
}

fn one_joint(kind: &str, extra: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="{kind}"><parent link="a"/><child link="b"/>{extra}</joint></robot>"#
    )
}

#[test]
fn joint_errors() {
    let opts = LoadOptions::default();
    match load_err(&one_joint("floating", ""), &opts) {
        CheckerError::UnsupportedJoint { joint, kind, .. } => {
            assert_eq!((joint.as_str(), kind.as_str()), ("j", "floating"));
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        load_err(&one_joint("planar", ""), &opts),
        CheckerError::UnsupportedJoint { .. }
    ));
    let zero = one_joint("continuous", r#"<axis xyz="0 0 0"/>"#);
    assert!(structure_what(load_err(&zero, &opts)).contains("'j'"));
    let inverted = one_joint("revolute", r#"<limit lower="1" upper="0" velocity="1"/>"#);
    assert!(structure_what(load_err(&inverted, &opts)).contains("lower limit"));
    // A URDF 1.2 prismatic joint without position limits is unbounded: rejected.
    let unbounded = r#"<robot name="r" version="1.2"><link name="a"/><link name="b"/>
        <joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
        <limit velocity="1" effort="1"/></joint></robot>"#;
    assert!(structure_what(load_err(unbounded, &opts)).contains("finite limits"));
    // A revolute or prismatic joint without <limit> is refused (URDF requires it; urdf-rs
    // would fill in [0, 0] and freeze the joint).
    for kind in ["revolute", "prismatic"] {
        let what = structure_what(load_err(&one_joint(kind, ""), &opts));
        assert!(
            what.contains("'j'") && what.contains("no <limit>"),
            "{what}"
        );
    }
    // A continuous joint needs no limit.
    let robot = load_str(&one_joint("continuous", ""), &opts);
    assert!(robot.joints()[0].limits.upper.is_infinite());
}

#[test]
fn configuration_subset_reordering_and_errors() {
    let opts = LoadOptions {
        joints: Some(vec!["elbow".into(), "shoulder".into()]),
        ..Default::default()
    };
    let robot = load_str(TWO_LINK_ARM, &opts);
    assert_eq!(robot.joint_names(), ["elbow", "shoulder"]);
    assert_eq!(robot.active_joint_indices(), [1, 0]);
    assert_eq!(robot.active_joint(0).name, "elbow");
    let mut p = Vec::new();
    robot.link_poses(&[0.0, 0.5], &mut p);
    let l2 = p[robot.link_index("link2").unwrap()].translation.vector;
    assert!((l2 - nalgebra::Vector3::new(0.5f64.cos(), 0.5f64.sin(), 0.1)).norm() < 1e-12);

    let subset = LoadOptions {
        joints: Some(vec!["elbow".into()]),
        ..Default::default()
    };
    let robot = load_str(TWO_LINK_ARM, &subset);
    assert_eq!(robot.dof(), 1);
    robot.link_poses(&[0.0], &mut p);
    assert!((p[robot.link_index("link2").unwrap()].translation.vector.x - 1.0).abs() < 1e-12);

    let unknown = LoadOptions {
        joints: Some(vec!["wrist".into()]),
        ..Default::default()
    };
    let e = load_err(TWO_LINK_ARM, &unknown);
    assert!(e.to_string().contains("wrist"), "{e}");
    match e {
        CheckerError::UnknownJoint { name, known } => {
            assert_eq!(
                (name.as_str(), known.as_str()),
                ("wrist", "shoulder, elbow")
            );
        }
        other => panic!("{other:?}"),
    }
    // Fixed joints are not configurable.
    let fixed = LoadOptions {
        joints: Some(vec!["tool_joint".into()]),
        ..Default::default()
    };
    assert!(matches!(
        load_err(TWO_LINK_ARM, &fixed),
        CheckerError::UnknownJoint { .. }
    ));
    let dup = LoadOptions {
        joints: Some(vec!["elbow".into(), "elbow".into()]),
        ..Default::default()
    };
    match load_err(TWO_LINK_ARM, &dup) {
        CheckerError::InvalidParameter { value, .. } => assert_eq!(value, "elbow"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn held_joints_are_clamped_into_their_limits() {
    let xml = one_joint(
        "prismatic",
        r#"<limit lower="0.2" upper="0.5" velocity="1"/>"#,
    );
    let opts = LoadOptions {
        joints: Some(vec![]),
        ..Default::default()
    };
    let robot = load_str(&xml, &opts);
    let mut p = Vec::new();
    robot.link_poses(&[], &mut p);
    assert!((p[1].translation.vector.x - 0.2).abs() < 1e-15);
}

#[test]
fn primitive_geometry_and_several_elements() {
    let robot = load_str(TWO_LINK_ARM, &LoadOptions::default());
    let l2 = &robot.links()[robot.link_index("link2").unwrap()];
    assert_eq!(l2.visual.len(), 2);
    assert_eq!(l2.visual[1].shape, Shape::Sphere { radius: 0.05 });
    assert_eq!(l2.visual[1].origin.translation.vector.x, 0.5);
    let l1 = &robot.links()[robot.link_index("link1").unwrap()];
    assert_eq!(
        l1.collision[0].shape,
        Shape::Cylinder {
            radius: 0.05,
            length: 1.0
        }
    );
    assert_eq!(robot.shapes(GeometrySource::Collision).len(), 1);
    assert_eq!(robot.shapes(GeometrySource::Visual).len(), 4);
    let bad = TWO_LINK_ARM.replace(r#"sphere radius="0.05""#, r#"sphere radius="-1""#);
    match load_err(&bad, &LoadOptions::default()) {
        CheckerError::InvalidParameter { what, .. } => {
            assert!(what.contains("link 'link2' visual[1]"))
        }
        other => panic!("{other:?}"),
    }
}

fn mesh_robot(visuals: &[&str]) -> String {
    let v: String = visuals
        .iter()
        .map(|g| format!("<visual><geometry>{g}</geometry></visual>"))
        .collect();
    format!(r#"<robot name="m"><link name="base">{v}</link></robot>"#)
}

fn extent(s: &Shape) -> [f64; 3] {
    let Shape::Mesh(m) = s else {
        panic!("not a mesh: {s:?}")
    };
    std::array::from_fn(|k| {
        let hi = m.vertices.iter().map(|p| p[k]).fold(f64::MIN, f64::max);
        let lo = m.vertices.iter().map(|p| p[k]).fold(f64::MAX, f64::min);
        hi - lo
    })
}

#[test]
fn meshes_by_relative_path_package_dirs_and_upward_search() {
    let tmp = tempfile::tempdir().unwrap();
    let pkg = tmp.path().join("ws/src/cell_description");
    let urdf_dir = pkg.join("urdf");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::create_dir_all(&urdf_dir).unwrap();
    let tools = tmp.path().join("vendor/tools");
    std::fs::create_dir_all(&tools).unwrap();
    write_binary_stl(&urdf_dir.join("cube_bin.stl"));
    write_ascii_stl(&pkg.join("meshes/cube_ascii.STL"));
    write_obj(&tools.join("cube.obj"));
    let xml = mesh_robot(&[
        r#"<mesh filename="cube_bin.stl"/>"#,
        r#"<mesh filename="package://cell_description/meshes/cube_ascii.STL" scale="2 3 4"/>"#,
        r#"<mesh filename="package://tools/cube.obj" scale="0.5 0.5 0.5"/>"#,
        r#"<mesh filename="cube_bin.stl"/>"#,
    ]);
    let file = urdf_dir.join("cell.urdf");
    std::fs::write(&file, &xml).unwrap();
    let opts = LoadOptions {
        package_dirs: BTreeMap::from([("tools".to_string(), tools.clone())]),
        ..Default::default()
    };
    let robot = RobotModel::from_urdf_file(&file, &opts).unwrap();
    let v = &robot.links()[0].visual;
    assert_eq!(extent(&v[0].shape), [1.0; 3]);
    assert_eq!(extent(&v[1].shape), [2.0, 3.0, 4.0]);
    assert_eq!(extent(&v[2].shape), [0.5; 3]);
    let (Shape::Mesh(a), Shape::Mesh(b)) = (&v[0].shape, &v[3].shape) else {
        panic!()
    };
    assert!(Arc::ptr_eq(a, b), "a mesh used twice is read once");
    // The same document from a string, with the URDF folder as base.
    let again = RobotModel::from_urdf_str(&xml, &urdf_dir, &opts).unwrap();
    assert_eq!(again.links()[0].visual.len(), 4);
    // Without the package folder, `tools` is not found.
    match RobotModel::from_urdf_file(&file, &LoadOptions::default()) {
        Err(CheckerError::Mesh { link, path, .. }) => {
            assert_eq!(link, "base");
            assert_eq!(path, PathBuf::from("package://tools/cube.obj"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn missing_and_unsupported_meshes_are_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let xml = mesh_robot(&[
        r#"<box size="1 1 1"/>"#,
        r#"<mesh filename="meshes/gone.stl"/>"#,
    ]);
    match RobotModel::from_urdf_str(&xml, tmp.path(), &Default::default()) {
        Err(CheckerError::Mesh { link, path, .. }) => {
            assert_eq!(
                (link.as_str(), path),
                ("base", tmp.path().join("meshes/gone.stl"))
            );
        }
        other => panic!("{other:?}"),
    }
    std::fs::write(tmp.path().join("arm.ply"), "ply").unwrap();
    let xml = mesh_robot(&[r#"<box size="1 1 1"/>"#, r#"<mesh filename="arm.ply"/>"#]);
    match RobotModel::from_urdf_str(&xml, tmp.path(), &Default::default()) {
        Err(CheckerError::UnsupportedGeometry {
            link,
            element,
            reason,
        }) => {
            assert_eq!((link.as_str(), element.as_str()), ("base", "visual[1]"));
            assert!(
                reason.contains("arm.ply") && reason.contains(".dae"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
    // A COLLADA file that places nothing: an error naming the link and the file.
    std::fs::write(tmp.path().join("arm.dae"), r#"<COLLADA version="1.4.1"/>"#).unwrap();
    let xml = mesh_robot(&[r#"<box size="1 1 1"/>"#, r#"<mesh filename="arm.dae"/>"#]);
    match RobotModel::from_urdf_str(&xml, tmp.path(), &Default::default()) {
        Err(e @ CheckerError::Mesh { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains("'base', visual[1]")
                    && text.contains("arm.dae")
                    && text.contains("<scene>"),
                "{text}"
            );
        }
        other => panic!("{other:?}"),
    }
    let xml = mesh_robot(&[r#"<mesh filename="a.stl" scale="1 0 1"/>"#]);
    assert!(matches!(
        RobotModel::from_urdf_str(&xml, tmp.path(), &Default::default()),
        Err(CheckerError::UnsupportedGeometry { .. })
    ));
}

/// Only the selected kind of geometry is loaded: the other kind's mesh files are never
/// opened (a missing file there is no error), yet a link described by the other kind alone
/// is still refused, and asking for the kind not loaded is an error.
#[test]
fn only_the_selected_geometry_is_loaded() {
    let tmp = tempfile::tempdir().unwrap();
    write_binary_stl(&tmp.path().join("cube.stl"));
    let xml = r#"<robot name="two">
      <link name="base">
        <visual><geometry><mesh filename="gone.dae"/></geometry></visual>
        <collision><geometry><mesh filename="cube.stl"/></geometry></collision>
      </link>
      <link name="tool"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
      <joint name="j" type="fixed"><parent link="base"/><child link="tool"/></joint>
    </robot>"#;
    let with = |g: Option<GeometrySource>| {
        let opts = LoadOptions {
            geometry: g,
            ..Default::default()
        };
        RobotModel::from_urdf_str(xml, tmp.path(), &opts)
    };
    // Both kinds (the default), or visual only: the missing visual mesh is an error.
    for g in [None, Some(GeometrySource::Visual)] {
        match with(g) {
            Err(CheckerError::Mesh { element, .. }) => assert_eq!(element, "visual[0]"),
            other => panic!("{other:?}"),
        }
    }
    let robot = with(Some(GeometrySource::Collision)).unwrap();
    assert!(robot.has_loaded(GeometrySource::Collision));
    assert!(!robot.has_loaded(GeometrySource::Visual));
    assert!(robot.shapes(GeometrySource::Visual).is_empty());
    assert_eq!(robot.shapes(GeometrySource::Collision).len(), 1);
    assert_eq!(robot.body_source(), GeometrySource::Collision);
    // `tool` has visual geometry only: counted from the URDF, refused.
    match robot.check_geometry(GeometrySource::Collision) {
        Err(CheckerError::MissingGeometry { link, .. }) => assert_eq!(link, "tool"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        robot.check_geometry(GeometrySource::Visual),
        Err(CheckerError::NoGeometry { .. })
    ));
    // Attached shapes go to the loaded kind only.
    let mut robot = robot;
    let tool = crate::geometry::PlacedShape {
        shape: Shape::Sphere { radius: 0.05 },
        origin: nalgebra::Isometry3::identity(),
    };
    robot.attach("tool", tool).unwrap();
    assert!(robot.shapes(GeometrySource::Visual).is_empty());
    assert_eq!(robot.shapes(GeometrySource::Collision).len(), 2);
    robot.check_geometry(GeometrySource::Collision).unwrap();
}
