//! The `phevsim` command: argument parsing and printing only. All work is
//! done by the `phevsim` library.
//!
//! Exit codes: 0 success; 2 bad input (usage, file or validation error);
//! 1 internal failure.

// This binary is where phevsim prints.
#![allow(clippy::print_stdout, clippy::print_stderr)]

mod commands;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = commands::Cli::parse();
    match commands::run(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {error:#}");
            let is_input = error
                .chain()
                .find_map(|cause| cause.downcast_ref::<phevsim::Error>())
                .is_some_and(phevsim::Error::is_input_error)
                || error.chain().any(|cause| cause.is::<commands::UsageError>());
            if is_input {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
