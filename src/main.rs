//! The `cojump` command-line tool.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use cojump::cli;

#[derive(Parser)]
#[command(
    name = "cojump",
    version,
    about = "Two quadrupeds learning to jump together"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Describe a robot model; with --states, evaluate its dynamics at each state (JSON).
    Dynamics {
        /// URDF file of the robot (floating base).
        #[arg(long)]
        urdf: PathBuf,
        /// JSON file {"states": [{"q": [...], "v": [...], "tau": [...]}]}.
        #[arg(long)]
        states: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let args = Cli::parse();
    let result = match args.command {
        Command::Dynamics { urdf, states } => cli::dynamics::run(&urdf, states.as_deref()),
    };
    match result {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
