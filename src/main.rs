//! `argus`: camera-supervised robot work cells from the command line.

use std::process::ExitCode;

use clap::error::ErrorKind;
use clap::{Parser, Subcommand};

mod cli;

/// mimalloc keeps the memory it gets from the system and reuses it: the frames, masks and
/// tables of a frame set are fresh megabytes, and under glibc's allocator every one of them
/// was first touched page by page (about 6 000 page faults, a third of `argus plan`'s load
/// stage on this project's machine; 290 with mimalloc).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Multi-camera image-space collision checking and planning for robot work cells.
#[derive(Parser, Debug)]
#[command(name = "argus", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check configurations against a scenario's camera frames.
    Check(cli::check::CheckArgs),
    /// How many cameras see each part of the workspace, and where the guarantee holds.
    Coverage(cli::coverage::CoverageArgs),
    /// Plan a transfer motion (default: the embedded default cell).
    Plan(cli::plan::PlanArgs),
    /// Render a scenario's reference and current frames as PNG files.
    Render(cli::render::RenderArgs),
    /// Build a robot-free reference frame from frames taken at known joint states.
    Reference(cli::reference::ReferenceArgs),
    /// The ROS 2 node of a cell: camera streams and joint states in, trajectories out.
    Ros2(cli::ros2::Ros2Args),
    /// Re-plan over time: a synthetic timed scenario or a recorded sequence.
    Run(cli::run::RunArgs),
    /// Run the scenario regression suite over a library folder.
    Scenarios(cli::scenarios::ScenariosArgs),
}

fn main() -> ExitCode {
    quiet_on_closed_pipe();
    cli::interrupt::install();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    let result = match cli.command {
        Command::Check(a) => cli::check::run(a),
        Command::Coverage(a) => cli::coverage::run(a),
        Command::Plan(a) => cli::plan::run(a),
        Command::Render(a) => cli::render::run(a),
        Command::Reference(a) => cli::reference::run(a),
        Command::Ros2(a) => cli::ros2::run(a),
        Command::Run(a) => cli::run::run(a),
        Command::Scenarios(a) => cli::scenarios::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(1)
        }
    }
}

/// A closed pipe (`argus plan --json | head -c 10`) ends the program quietly, as it does any
/// Unix filter, instead of a panic on the next write: the default action of SIGPIPE, which
/// the Rust runtime sets to "ignore" before `main`.
fn quiet_on_closed_pipe() {
    #[cfg(unix)]
    #[allow(unsafe_code)]
    // SAFETY: called once at the start of `main`, before any thread is spawned; `signal`
    // with `SIG_DFL` only restores the default disposition of one signal.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// `--help` and `--version` print and succeed; every other command-line error is one
/// `error:` line and exit 1, like any other bad input (exit 2 means "expectation disagrees" or
/// "no path").
fn usage_error(e: &clap::Error) -> ExitCode {
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand => {
            eprintln!("error: a command is required; `argus --help` lists them");
            ExitCode::from(1)
        }
        _ => {
            // clap's first paragraph (the message, and any list it introduces) on one line.
            let text = e.to_string();
            let first: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            let first = first.join(" ");
            let first = first.strip_prefix("error: ").unwrap_or(&first);
            eprintln!("error: {first} (`argus --help` for usage)");
            ExitCode::from(1)
        }
    }
}

/// The error and its causes on one line, skipping causes the message already quotes.
fn one_line(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    msg.replace('\n', " ")
}
