//! Shared by the integration tests: the five EPA cycles. SC03 and NYCC are
//! read in EPA's own format from `../shared/cycles/epa/` (they are not
//! shipped; see data/cycles/README.md). Without them they are skipped with
//! a note, unless `PHEVSIM_REQUIRE_EPA_CYCLES` is set (CI sets it), when
//! their absence fails.

use std::path::{Path, PathBuf};

use phevsim::cycle;

fn shared_epa(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/cycles/epa").join(file)
}

/// An EPA file from `../shared/cycles/epa/`, or `None` with a note when it
/// is absent (a failure when `PHEVSIM_REQUIRE_EPA_CYCLES` is set).
#[allow(clippy::print_stderr)] // the skip note is meant for whoever runs the tests
pub fn epa_file(file: &str) -> Option<cycle::DriveCycle> {
    let path = shared_epa(file);
    if !path.is_file() {
        assert!(
            std::env::var_os("PHEVSIM_REQUIRE_EPA_CYCLES").is_none(),
            "PHEVSIM_REQUIRE_EPA_CYCLES is set but {} is absent",
            path.display()
        );
        eprintln!("note: skipped {file}: {} is absent", path.display());
        return None;
    }
    Some(cycle::load_path(&path).unwrap_or_else(|error| panic!("{}: {error}", path.display())))
}

/// One of the five EPA cycles by name; `None` for SC03 and NYCC when their
/// files are absent.
pub fn load(name: &str) -> Option<cycle::DriveCycle> {
    match name {
        "sc03" => epa_file("sc03.csv"),
        "nycc" => epa_file("nycc.txt"),
        builtin => Some(cycle::builtin(builtin).expect("built-in").expect("valid")),
    }
}
