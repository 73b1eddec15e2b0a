//! `evolver_node`: run single trials and steady-state GA experiments (MODEL.md §6–§10).
//!
//! `main` is the one place that turns an outcome into an exit code.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("evolver_node: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
