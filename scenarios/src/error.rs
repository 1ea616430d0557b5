//! The scenario crate's one error type: structured values naming the file and the field at fault.

use std::path::PathBuf;

/// Everything that can go wrong while reading, parsing or validating a scenario file.
///
/// Every variant carries the scenario file's path, so the `Display` string alone tells the user
/// which file to open; [`ScenarioError::Invalid`] also names the field, e.g. `camera[1].fx`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The scenario file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The file is not valid TOML, or does not match the schema: an unknown key, a wrong type,
    /// a missing key, or keys that exclude each other (the message names them and the line).
    #[error("{}: {message}", path.display())]
    Toml {
        /// The file.
        path: PathBuf,
        /// The TOML parser's message, with line, column and the offending key.
        message: String,
    },
    /// The file parsed, but a value is out of range or inconsistent with another one.
    #[error("{}: {field}: {reason}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The field at fault, as a path into the file: `camera[1].fx`, `obstacle[0].radius`,
        /// `checker.theta`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The checker refused what the scenario describes (robot, cameras, frames, parameters).
    #[error("{}: {field}: {source}", path.display())]
    Checker {
        /// The scenario file.
        path: PathBuf,
        /// The part of the scenario it concerns, e.g. `robot.urdf` or `camera[0]`.
        field: String,
        /// The checker's error.
        source: Box<argus_checker::CheckerError>,
    },
    /// A frame file could not be read or decoded, or written.
    #[error("{}: {field}: image {}: {message}", path.display(), image.display())]
    Image {
        /// The scenario file.
        path: PathBuf,
        /// The key naming the image, e.g. `camera[1].reference[0]`.
        field: String,
        /// The image file.
        image: PathBuf,
        /// The codec's or the file system's message.
        message: String,
    },
    /// An obstacle intersects the robot at its current configuration (frames cannot show that).
    #[error("{}: obstacle[{index}] ('{name}') intersects the robot at its current configuration", path.display())]
    ObstacleTouchesRobot {
        /// The scenario file.
        path: PathBuf,
        /// Index in the `[[obstacle]]` list.
        index: usize,
        /// The obstacle's name (or `obstacle[index]`).
        name: String,
    },
    /// An obstacle reaches into a static object: real obstacles are solid and cannot, and the
    /// checker's static-occlusion bound relies on it.
    #[error("{}: obstacle '{name}' reaches {depth_mm:.1} mm into static object '{static_name}'", path.display())]
    ObstacleInsideStatic {
        /// The scenario file.
        path: PathBuf,
        /// The obstacle's name (or `obstacle[index]`).
        name: String,
        /// The static object's name (or `static[index]`).
        static_name: String,
        /// How deep, millimetres.
        depth_mm: f64,
    },
    /// A camera's centre lies inside a static object's solid: it could see nothing, and a
    /// coverage of it would call the solid's voxels guaranteed.
    #[error("{}: camera '{camera}' is inside static object '{static_name}'", path.display())]
    CameraInsideStatic {
        /// The scenario file.
        path: PathBuf,
        /// The camera's name.
        camera: String,
        /// The static object's name (or `static[index]`).
        static_name: String,
    },
    /// A configuration in the scenario has the wrong number of joint values for the robot.
    #[error("{}: {field} has {given} values, the robot has {required} joints", path.display())]
    JointCount {
        /// The scenario file.
        path: PathBuf,
        /// The field, e.g. `plan.start` or `check[2].q`.
        field: String,
        /// Values given.
        given: usize,
        /// Values required.
        required: usize,
    },
    /// The planner refused what the scenario describes (geometry it cannot check, ...).
    #[error("{}: {field}: {message}", path.display())]
    Planner {
        /// The scenario file.
        path: PathBuf,
        /// The part of the scenario it concerns.
        field: String,
        /// The planner's message.
        message: String,
    },
    /// A recorded sequence (`run.recording`) is malformed.
    #[error("{}: recording {}: {reason}", path.display(), file.display())]
    Recording {
        /// The scenario file.
        path: PathBuf,
        /// The file or folder of the recording at fault.
        file: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// Shorthand for results whose error is a [`ScenarioError`].
pub type Result<T, E = ScenarioError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_path_and_field() {
        let e = ScenarioError::Invalid {
            path: PathBuf::from("cells/a.toml"),
            field: "camera[1].fx".into(),
            reason: "must be > 0, got -1".into(),
        };
        assert_eq!(
            e.to_string(),
            "cells/a.toml: camera[1].fx: must be > 0, got -1"
        );
    }
}
