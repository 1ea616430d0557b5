//! SRDF (MoveIt's semantic robot description): the link pairs never checked for
//! self-collision (`<disable_collisions>`) and the named joint states (`<group_state>`).
//! Groups, end effectors and virtual joints are read past.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use roxmltree::Document;

use crate::{CheckerError, Result};

/// A pair of links never checked for self-collision, with the SRDF's reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DisabledCollision {
    /// First link.
    pub link1: String,
    /// Second link.
    pub link2: String,
    /// The `reason` attribute (`Adjacent`, `Never`, …; empty when absent).
    pub reason: String,
}

/// A named joint state of a planning group.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupState {
    /// The state's name (`home`).
    pub name: String,
    /// The group it belongs to.
    pub group: String,
    /// Joint values by joint name.
    pub joints: BTreeMap<String, f64>,
}

/// What argus uses of an SRDF.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Srdf {
    /// `<disable_collisions>` entries, in document order.
    pub disabled_collisions: Vec<DisabledCollision>,
    /// `<group_state>` entries, in document order.
    pub group_states: Vec<GroupState>,
}

impl Srdf {
    /// Reads the SRDF file at `path`.
    pub fn from_file(path: &Path) -> Result<Srdf> {
        let text = std::fs::read_to_string(path).map_err(|e| CheckerError::Srdf {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Srdf::parse(&text, path)
    }

    /// Parses SRDF `text`; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Srdf> {
        let err = |reason: String| CheckerError::Srdf {
            path: PathBuf::from(path),
            reason,
        };
        let doc = Document::parse(text).map_err(|e| err(format!("invalid XML: {e}")))?;
        let root = doc.root_element();
        if !root.has_tag_name("robot") {
            return Err(err("the root element is not <robot>".into()));
        }
        let attr = |n: roxmltree::Node, a: &str| -> Result<String> {
            n.attribute(a).map(str::to_string).ok_or_else(|| {
                err(format!(
                    "<{}> at line {} without `{a}`",
                    n.tag_name().name(),
                    doc.text_pos_at(n.range().start).row
                ))
            })
        };
        let mut out = Srdf::default();
        for n in root.children().filter(|n| n.is_element()) {
            match n.tag_name().name() {
                "disable_collisions" => out.disabled_collisions.push(DisabledCollision {
                    link1: attr(n, "link1")?,
                    link2: attr(n, "link2")?,
                    reason: n.attribute("reason").unwrap_or("").to_string(),
                }),
                "group_state" => {
                    let name = attr(n, "name")?;
                    let mut joints = BTreeMap::new();
                    for j in n.children().filter(|c| c.has_tag_name("joint")) {
                        let joint = attr(j, "name")?;
                        let text = attr(j, "value")?;
                        // A multi-DOF joint lists several values: not a joint argus models.
                        let value = text
                            .trim()
                            .parse::<f64>()
                            .ok()
                            .filter(|v| v.is_finite())
                            .ok_or_else(|| {
                                err(format!(
                                    "group state '{name}', joint '{joint}': value '{text}' is not one number"
                                ))
                            })?;
                        if joints.insert(joint.clone(), value).is_some() {
                            return Err(err(format!(
                                "group state '{name}' gives joint '{joint}' twice"
                            )));
                        }
                    }
                    out.group_states.push(GroupState {
                        name,
                        group: attr(n, "group")?,
                        joints,
                    });
                }
                _ => {}
            }
        }
        Ok(out)
    }

    /// The group state called `name` (the first, if several groups use the name).
    pub fn state(&self, name: &str) -> Option<&GroupState> {
        self.group_states.iter().find(|s| s.name == name)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::Srdf;

    #[test]
    fn disabled_pairs_and_group_states_are_read_and_malformed_files_refused() {
        let text = r#"<?xml version="1.0"?>
        <robot name="r">
          <group name="arm"><chain base_link="a" tip_link="c"/></group>
          <group_state group="arm" name="home"><joint name="j1" value="0"/><joint name="j2" value="-1.5"/></group_state>
          <disable_collisions link1="a" link2="b" reason="Adjacent"/>
          <disable_collisions link1="a" link2="c"/>
          <virtual_joint name="v" type="fixed" parent_frame="world" child_link="a"/>
        </robot>"#;
        let s = Srdf::parse(text, Path::new("r.srdf")).unwrap();
        assert_eq!(s.disabled_collisions.len(), 2);
        assert_eq!(s.disabled_collisions[0].reason, "Adjacent");
        assert_eq!(s.disabled_collisions[1].reason, "");
        let home = s.state("home").unwrap();
        assert_eq!((home.group.as_str(), home.joints["j2"]), ("arm", -1.5));
        assert!(s.state("away").is_none());
        let bad = |t: &str| Srdf::parse(t, Path::new("r.srdf")).unwrap_err().to_string();
        assert!(bad("<robot").contains("r.srdf: invalid XML"));
        assert!(bad("<urdf/>").contains("<robot>"));
        assert!(bad(r#"<robot><disable_collisions link1="a"/></robot>"#).contains("link2"));
        let two = r#"<robot><group_state group="g" name="s"><joint name="j" value="0 1"/></group_state></robot>"#;
        assert!(bad(two).contains("not one number"));
        let twice = r#"<robot><group_state group="g" name="s"><joint name="j" value="0"/><joint name="j" value="1"/></group_state></robot>"#;
        assert!(bad(twice).contains("twice"));
        let missing = Srdf::from_file(Path::new("/nonexistent/r.srdf")).unwrap_err();
        assert!(missing.to_string().contains("/nonexistent/r.srdf"));
    }
}
