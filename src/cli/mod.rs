//! The subcommands.

pub mod check;
pub mod configs;
pub mod coverage;
pub mod plan;
pub mod progress;
pub mod reference;
pub mod render;
pub mod report;
pub mod run;
pub mod scenarios;
pub mod viz;
