//! The subcommands.

pub mod check;
pub mod configs;
pub mod plan;
pub mod reference;
pub mod render;
pub mod run;
pub mod scenarios;
