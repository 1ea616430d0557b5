//! The subcommands.

pub mod check;
pub mod configs;
pub mod coverage;
pub mod interrupt;
pub mod out_file;
pub mod plan;
pub mod progress;
pub mod reference;
pub mod render;
pub mod report;
pub mod ros2;
pub mod run;
pub mod scenarios;
pub mod viz;

/// The scenario file a command works on: `given`, else the embedded default cell written to a
/// temporary folder (returned too: it is removed when dropped, and on Ctrl-C).
pub fn scenario_or_default(
    given: Option<&std::path::Path>,
) -> anyhow::Result<(
    std::path::PathBuf,
    Option<argus_scenarios::embedded::DefaultCell>,
)> {
    match given {
        Some(p) => Ok((p.to_path_buf(), None)),
        None => {
            let cell = argus_scenarios::embedded::DefaultCell::write()?;
            interrupt::register(cell.dir());
            Ok((cell.path().to_path_buf(), Some(cell)))
        }
    }
}

/// The load's warnings, one line each (cameras that see only part of the box, links whose
/// other kind of geometry reaches outside the selected one), and one line per scenario field
/// whose joint names include some that are no joint of the robot (they were ignored).
pub fn warn_loaded(loaded: &argus_scenarios::LoadedScenario) {
    for w in &loaded.warnings {
        eprintln!("warning: {}: {w}", loaded.path.display());
    }
    for (field, names) in &loaded.ignored_joints {
        eprintln!(
            "warning: {}: {field}: not joints of the robot, ignored: {}",
            loaded.path.display(),
            names.join(", ")
        );
    }
}
