//! The `phevsim` command: argument parsing and printing only. All work is
//! done by the `phevsim` library.
//!
//! Exit codes: 0 success; 2 bad input (usage, file or validation error);
//! 1 internal failure.

// This binary is where phevsim prints.
#![allow(clippy::print_stdout, clippy::print_stderr)]

mod bench;
mod commands;
mod sweep;

use std::process::ExitCode;

use clap::Parser;

/// The error and its causes, each said once: the library's errors already
/// carry their source in their text, which `{:#}` would print again.
fn message(error: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in error.chain() {
        let part = cause.to_string();
        if !text.contains(&part) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&part);
        }
    }
    text
}

fn main() -> ExitCode {
    let cli = commands::Cli::parse();
    match commands::run(cli) {
        Ok(code) => code,
        Err(error) => {
            eprintln!("error: {}", message(&error));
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
