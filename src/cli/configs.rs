//! Joint configurations from the command line and from CSV files.

use std::path::Path;

use anyhow::{Context, Result, bail};

/// A configuration from the command line: `q1,q2,...` in joint order, `name=value,...` by
/// joint name (any order; names that are no joint of the robot are ignored with a warning on
/// stderr), or the name of a group state of the scenario's SRDF (`home`).
pub fn parse_config(
    text: &str,
    what: &str,
    robot: &argus_checker::RobotModel,
    srdf: Option<&argus_checker::robot::Srdf>,
) -> Result<Vec<f64>> {
    use argus_scenarios::schema::{Config, ConfigSpec};
    let t = text.trim();
    let spec = if t.contains('=') {
        let mut named = std::collections::BTreeMap::new();
        for pair in t.split(',') {
            let (name, value) = pair
                .split_once('=')
                .with_context(|| format!("{what}: '{pair}' is not name=value"))?;
            let value = value
                .trim()
                .parse::<f64>()
                .with_context(|| format!("{what}: '{}' is not a number", value.trim()))?;
            if named.insert(name.trim().to_string(), value).is_some() {
                bail!("{what}: joint '{}' given twice", name.trim());
            }
        }
        ConfigSpec::Named(named)
    } else if t.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') && !t.contains(',') {
        ConfigSpec::State(t.to_string())
    } else {
        return checked(parse_q(t, what)?, robot, what);
    };
    let mut config = Config::from_spec(spec);
    let ignored = config
        .resolve(robot, srdf)
        .map_err(|e| anyhow::anyhow!("{what}: {e}"))?;
    if !ignored.is_empty() {
        eprintln!(
            "warning: {what}: not joints of the robot, ignored: {}",
            ignored.join(", ")
        );
    }
    checked(config.to_vec(), robot, what)
}

/// `q` when it is a configuration of `robot` (one value per joint, within the limits); else
/// an error naming `at` (the option, or file and line).
fn checked(q: Vec<f64>, robot: &argus_checker::RobotModel, at: &str) -> Result<Vec<f64>> {
    robot.validate_config(&q).map_err(|e| {
        if q.len() == robot.dof() {
            anyhow::anyhow!("{at}: {e}")
        } else {
            anyhow::anyhow!("{at}: {e} (joints: {})", robot.joint_names().join(", "))
        }
    })?;
    Ok(q)
}

/// Parses `q1,q2,...` (`what` names the option in errors).
pub fn parse_q(text: &str, what: &str) -> Result<Vec<f64>> {
    text.split(',')
        .map(|v| {
            let v = v.trim();
            v.parse::<f64>()
                .with_context(|| format!("{what}: '{v}' is not a number"))
        })
        .collect()
}

/// Reads one configuration per line (comma-separated, `#` starts a comment). The first line
/// may be a header naming joints (any order; names that are no joint of `robot` are ignored
/// with one warning on stderr): each line then gives the values of those joints.
pub fn read_configs(
    path: &Path,
    robot: Option<&argus_checker::RobotModel>,
) -> Result<Vec<Vec<f64>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    let mut header: Option<Vec<String>> = None;
    let mut warned = false;
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let at = format!("{}:{}", path.display(), n + 1);
        let is_header = out.is_empty()
            && header.is_none()
            && line.split(',').any(|v| {
                v.trim()
                    .starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            });
        if is_header {
            let names: Vec<String> = line.split(',').map(|v| v.trim().to_string()).collect();
            let mut seen = std::collections::BTreeSet::new();
            if let Some(dup) = names.iter().find(|n| !seen.insert(n.as_str())) {
                bail!("{at}: joint '{dup}' named twice in the header");
            }
            header = Some(names);
            continue;
        }
        let values = parse_q(line, &at)?;
        let Some(names) = &header else {
            out.push(match robot {
                Some(robot) => checked(values, robot, &at)?,
                None => values,
            });
            continue;
        };
        if values.len() != names.len() {
            bail!(
                "{at}: {} values, the header names {} joints",
                values.len(),
                names.len()
            );
        }
        let Some(robot) = robot else {
            bail!("{at}: a header of joint names needs the robot");
        };
        let named = names.iter().cloned().zip(values).collect();
        let c = robot
            .config_from_names(&named)
            .map_err(|e| anyhow::anyhow!("{at}: {e}"))?;
        if !c.ignored.is_empty() && !warned {
            eprintln!(
                "warning: {}: not joints of the robot, ignored: {}",
                path.display(),
                c.ignored.join(", ")
            );
            warned = true;
        }
        out.push(checked(c.q, robot, &at)?);
    }
    if out.is_empty() {
        bail!("{}: no configurations", path.display());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_lists_and_files() {
        assert_eq!(
            parse_q("0.5, -1,2e-1", "--config").unwrap(),
            vec![0.5, -1.0, 0.2]
        );
        let e = parse_q("0.5,x", "--config").unwrap_err().to_string();
        assert!(e.contains("--config") && e.contains("'x'"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("q.csv");
        std::fs::write(&f, "# header comment\n0,1\n\n2,3 # trailing\n").unwrap();
        assert_eq!(
            read_configs(&f, None).unwrap(),
            vec![vec![0.0, 1.0], vec![2.0, 3.0]]
        );
        std::fs::write(&f, "0,1\n2,zz\n").unwrap();
        let e = read_configs(&f, None).unwrap_err().to_string();
        assert!(e.contains("q.csv:2"), "{e}");
    }
}
