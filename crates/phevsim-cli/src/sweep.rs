//! `phevsim sweep`: a sweep file's runs in parallel, with a progress bar,
//! into one CSV (and, asked, the same table as Parquet).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use phevsim::config::sweep::Sweep;
use phevsim::results::StagedOutput;
use phevsim::study::{run_sweep, write_sweep_csv, write_sweep_parquet};

/// How `phevsim sweep` runs and writes.
#[derive(Debug, Clone, Copy)]
pub struct SweepOptions {
    /// Threads (one per core without).
    pub threads: Option<usize>,
    /// Also write sweep.parquet.
    pub parquet: bool,
    /// Write into a non-empty output folder.
    pub force: bool,
}

/// Runs the sweep at `path` into `out` (default `out/<file stem>`), the
/// folder whole or absent; returns what to print.
pub fn sweep(path: &Path, out: Option<PathBuf>, options: SweepOptions) -> Result<String> {
    let SweepOptions { threads, parquet, force } = options;
    let sweep = Sweep::load(path)?;
    let stem = path.file_stem().map_or_else(|| "sweep".into(), |stem| stem.to_string_lossy().into_owned());
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(stem));
    let staged = StagedOutput::begin(&out, force)?;
    let runs = (sweep.designs.len() * sweep.cycles.len()) as u64;
    // indicatif draws nothing when stderr is not a terminal.
    let bar = indicatif::ProgressBar::new(runs);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs ({elapsed}, {eta} left)")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = std::time::Instant::now();
    let rows = run_sweep(&sweep, threads, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let elapsed_s = started.elapsed().as_secs_f64();
    write_sweep_csv(&staged.path().join("sweep.csv"), &sweep.keys, &rows)?;
    if parquet {
        write_sweep_parquet(&staged.path().join("sweep.parquet"), &sweep.keys, &rows)?;
    }
    staged.commit()?;
    let failed = rows.iter().filter(|row| row.outcome.is_err()).count();
    let mut text = format!(
        "{}: {} × {} = {} in {elapsed_s:.2} s ({:.1} runs/s), {failed} failed\n",
        path.display(),
        counted(sweep.designs.len(), "design"),
        counted(sweep.cycles.len(), "cycle"),
        counted(rows.len(), "run"),
        rows.len() as f64 / elapsed_s.max(1e-9),
    );
    const SHOWN_FAILURES: usize = 5;
    for row in rows.iter().filter(|row| row.outcome.is_err()).take(SHOWN_FAILURES) {
        if let Err(error) = &row.outcome {
            let _ = writeln!(text, "  design {} on {}: {error}", row.design_index, row.cycle);
        }
    }
    if failed > SHOWN_FAILURES {
        let _ = writeln!(text, "  and {} more (each row's error column says why)", failed - SHOWN_FAILURES);
    }
    let _ = writeln!(text, "wrote {}", out.join("sweep.csv").display());
    if parquet {
        let _ = writeln!(text, "wrote {}", out.join("sweep.parquet").display());
    }
    Ok(text)
}

/// "1 cycle", "2 cycles".
fn counted(count: usize, noun: &str) -> String {
    if count == 1 {
        format!("1 {noun}")
    } else {
        format!("{count} {noun}s")
    }
}
