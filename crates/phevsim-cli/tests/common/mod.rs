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

/// Whether EPA's SC03 and NYCC files are in `../shared/cycles/epa/`, where
/// the thesis scenarios read them. Without them a test that needs them is
/// skipped with a note, unless `PHEVSIM_REQUIRE_EPA_CYCLES` is set (as CI
/// sets it), when their absence fails the test.
#[allow(clippy::print_stderr)] // the skip note is meant for whoever runs the tests
pub fn epa_cycles_present(test: &str) -> bool {
    let folder = workspace_root().join("../shared/cycles/epa");
    let present = ["sc03.csv", "nycc.txt"].iter().all(|file| folder.join(file).is_file());
    if !present {
        assert!(
            std::env::var_os("PHEVSIM_REQUIRE_EPA_CYCLES").is_none(),
            "{test}: PHEVSIM_REQUIRE_EPA_CYCLES is set but {} lacks sc03.csv or nycc.txt",
            folder.display()
        );
        eprintln!("note: {test} skipped: EPA's SC03 and NYCC files are not in {}", folder.display());
    }
    present
}
