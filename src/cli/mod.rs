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
pub mod run;
pub mod scenarios;
pub mod viz;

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
