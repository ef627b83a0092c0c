//! Helpers shared by the CLI's integration tests. Each test binary uses
//! only some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root, where the README's commands run.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the built `phevsim` binary from the workspace root.
pub fn phevsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phevsim"))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .expect("the phevsim binary runs")
}
