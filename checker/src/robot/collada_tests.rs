//! Crafted COLLADA documents: units, up axes, node transforms, instancing (twice, through
//! `<instance_node>`, never), and the refusals.

use nalgebra::Point3;

use super::read;

/// A unit right triangle (0,0,0), (1,0,0), (0,1,0) as geometry `tri`.
const GEOMETRY: &str = r##"<library_geometries><geometry id="tri"><mesh>
  <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
    <technique_common><accessor source="#pa" count="3" stride="3">
      <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
    </accessor></technique_common></source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries>"##;

/// A document with `asset` inside `<asset>`, the geometry, `extra` before the scene, and a
/// visual scene whose root nodes are `nodes`.
fn doc(asset: &str, extra: &str, nodes: &str) -> String {
    format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset>{asset}</asset>
{GEOMETRY}
{extra}
<library_visual_scenes><visual_scene id="s">{nodes}</visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##
    )
}

fn placed(d: &str) -> Vec<Point3<f64>> {
    let m = read(d.as_bytes()).unwrap();
    m.triangles
        .iter()
        .flat_map(|t| t.map(|i| m.vertices[i as usize]))
        .collect()
}

fn close(a: &[Point3<f64>], b: &[[f64; 3]]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(p, q)| (p - Point3::from(*q)).norm() < 1e-6)
}

const ONCE: &str = r##"<node id="n"><instance_geometry url="#tri"/></node>"##;

#[test]
fn z_up_metres_place_the_geometry_as_written() {
    let p = placed(&doc(
        r#"<unit meter="1"/><up_axis>Z_UP</up_axis>"#,
        "",
        ONCE,
    ));
    assert!(close(
        &p,
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    ));
}

#[test]
fn units_scale_and_up_axes_turn_to_z_up() {
    let mm = placed(&doc(
        r#"<unit meter="0.001"/><up_axis>Z_UP</up_axis>"#,
        "",
        ONCE,
    ));
    assert!(close(
        &mm,
        &[[0.0; 3], [0.001, 0.0, 0.0], [0.0, 0.001, 0.0]]
    ));
    // Y up (also the default): the document's y is up, so (0, 1, 0) lands on +z.
    for asset in [r#"<up_axis>Y_UP</up_axis>"#, ""] {
        let y = placed(&doc(asset, "", ONCE));
        assert!(
            close(&y, &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            "{asset}"
        );
    }
    // X up: x is up, right is −y.
    let x = placed(&doc(r#"<up_axis>X_UP</up_axis>"#, "", ONCE));
    assert!(close(&x, &[[0.0; 3], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]));
    assert!(read(doc(r#"<up_axis>W_UP</up_axis>"#, "", ONCE).as_bytes()).is_err());
    assert!(read(doc(r#"<unit meter="-1"/>"#, "", ONCE).as_bytes()).is_err());
}

#[test]
fn node_transforms_compose_in_document_order_down_the_tree() {
    // Outer: translate x by 2, then rotate 90° about z; inner: scale by 3.
    let nodes = r##"<node id="a"><translate>2 0 0</translate><rotate>0 0 1 90</rotate>
        <node id="b"><scale>3 3 3</scale><instance_geometry url="#tri"/></node></node>"##;
    let p = placed(&doc("<up_axis>Z_UP</up_axis>", "", nodes));
    assert!(close(
        &p,
        &[[2.0, 0.0, 0.0], [2.0, 3.0, 0.0], [-1.0, 0.0, 0.0]]
    ));
    // The same as one row-major matrix.
    let m = r##"<node id="m"><matrix>0 -3 0 2  3 0 0 0  0 0 3 0  0 0 0 1</matrix>
        <instance_geometry url="#tri"/></node>"##;
    let q = placed(&doc("<up_axis>Z_UP</up_axis>", "", m));
    assert!(close(
        &q,
        &[[2.0, 0.0, 0.0], [2.0, 3.0, 0.0], [-1.0, 0.0, 0.0]]
    ));
}

#[test]
fn every_instance_is_placed_including_instanced_nodes() {
    // Twice by instance_geometry, once more through a library node.
    let extra = r##"<library_nodes><node id="lib"><translate>0 0 5</translate>
        <instance_geometry url="#tri"/></node></library_nodes>"##;
    let nodes = r##"<node id="one"><instance_geometry url="#tri"/></node>
        <node id="two"><translate>10 0 0</translate><instance_geometry url="#tri"/></node>
        <node id="three"><translate>0 10 0</translate><instance_node url="#lib"/></node>"##;
    let p = placed(&doc("<up_axis>Z_UP</up_axis>", extra, nodes));
    assert_eq!(p.len(), 9, "three triangles");
    assert!(close(
        &p[3..6],
        &[[10.0, 0.0, 0.0], [11.0, 0.0, 0.0], [10.0, 1.0, 0.0]]
    ));
    assert!(close(
        &p[6..9],
        &[[0.0, 10.0, 5.0], [1.0, 10.0, 5.0], [0.0, 11.0, 5.0]]
    ));
    // A geometry no node instances is not placed at all.
    let none = placed(&doc("<up_axis>Z_UP</up_axis>", "", r#"<node id="empty"/>"#));
    assert!(none.is_empty());
}

#[test]
fn unsupported_documents_are_refused_with_a_reason() {
    let err = |d: String| read(d.as_bytes()).unwrap_err();
    let no_scene =
        doc("", "", ONCE).replace(r##"<scene><instance_visual_scene url="#s"/></scene>"##, "");
    assert!(err(no_scene).contains("no <scene>"));
    let lookat = r##"<node id="l"><lookat>0 0 1 0 0 0 0 1 0</lookat><instance_geometry url="#tri"/></node>"##;
    assert!(err(doc("", "", lookat)).contains("<lookat>"));
    let skin = r##"<node id="k"><instance_controller url="#c"/></node>"##;
    assert!(err(doc("", "", skin)).contains("instance_controller"));
    let projective = r##"<node id="p"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1</matrix><instance_geometry url="#tri"/></node>"##;
    assert!(err(doc("", "", projective)).contains("projective"));
    let missing = r##"<node id="m"><instance_geometry url="#nothing"/></node>"##;
    assert!(err(doc("", "", missing)).contains("#nothing"));
    let external = r##"<node id="e"><instance_geometry url="other.dae#tri"/></node>"##;
    assert!(err(doc("", "", external)).contains("inside the document"));
    let cycle = r##"<node id="c"><instance_node url="#c"/></node>"##;
    assert!(err(doc("", "", cycle)).contains("deeper"));
    let short =
        r##"<node id="short"><translate>1 2</translate><instance_geometry url="#tri"/></node>"##;
    let e = err(doc("", "", short));
    assert!(e.contains("expected 3"), "{e}");
    let twice = doc("", "", ONCE).replace(
        "</library_geometries>",
        &format!(
            "{}</library_geometries>",
            &GEOMETRY[GEOMETRY.find("<geometry").unwrap()
                ..GEOMETRY.find("</library_geometries>").unwrap()]
        ),
    );
    assert!(err(twice).contains("two <geometry>"));
    assert!(read(b"<robot/>").unwrap_err().contains("<COLLADA>"));
    assert!(read(b"<COLLADA").unwrap_err().contains("invalid XML"));
}
