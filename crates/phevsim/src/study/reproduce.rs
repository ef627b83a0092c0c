//! `phevsim reproduce`: every scenario in `scenarios/thesis/` and
//! `scenarios/checks/`, their
//! figures, `validation.json`, `docs/VALIDATION.md` and `report/index.html`.

use std::path::{Path, PathBuf};

use super::report::{self, Entry};
use super::{run_scenario, ValidationRow};
use crate::config::scenario::Scenario;
use crate::error::{Error, Result};
use crate::results::{prepare_output_dir, write_atomic, write_json};

/// The default output folder; `docs/VALIDATION.md` links its figures there.
pub const DEFAULT_OUT_DIR: &str = "out/reproduce";

/// What to reproduce and where to write it.
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// Folders of scenario files, read in order.
    pub scenario_dirs: Vec<PathBuf>,
    /// Must exist and be prepared (see [`prepare_output_dir`]).
    pub out_dir: PathBuf,
    /// Runs only scenarios whose file stem or experiment contains this.
    pub only: Option<String>,
    pub validation_doc: PathBuf,
    /// Compare `validation_doc` with what this run would write, instead of
    /// writing it.
    pub check: bool,
}

/// A scenario that failed to run.
#[derive(Debug, Clone)]
pub struct ScenarioFailure {
    pub scenario: String,
    pub message: String,
    /// Whether the user's input caused it (a file, a spec, a name), rather
    /// than an internal failure.
    pub input: bool,
}

impl ScenarioFailure {
    fn new(path: &Path, error: &Error) -> Self {
        ScenarioFailure {
            scenario: path.display().to_string(),
            message: error.to_string(),
            input: error.is_input_error(),
        }
    }
}

/// What a reproduction found.
#[derive(Debug, Clone)]
pub struct ReproduceOutcome {
    pub scenarios_run: usize,
    pub rows: Vec<ValidationRow>,
    pub failures: Vec<ScenarioFailure>,
    pub figures_written: usize,
    /// With `check`: whether the committed validation document differs.
    pub validation_doc_stale: bool,
    /// Whether the validation document was written.
    pub validation_doc_written: bool,
    /// A full run with failed scenarios neither writes nor checks the
    /// document: it would drop their rows.
    pub validation_doc_withheld: bool,
}

impl ReproduceOutcome {
    /// Rows with a tolerance that they miss.
    pub fn out_of_tolerance(&self) -> impl Iterator<Item = &ValidationRow> {
        self.rows.iter().filter(|row| row.pass == Some(false))
    }
}

fn scenario_files(directory: &Path) -> Result<Vec<PathBuf>> {
    let entries =
        std::fs::read_dir(directory).map_err(|source| Error::io(directory, "cannot read scenarios", source))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry.map_err(|source| Error::io(directory, "cannot read scenarios", source))?.path();
        if path.extension().is_some_and(|extension| extension == "toml") {
            files.push(path);
        }
    }
    if files.is_empty() {
        return Err(Error::Format {
            path: directory.display().to_string(),
            message: "holds no scenario (*.toml) files".to_string(),
        });
    }
    files.sort();
    Ok(files)
}

/// Runs the scenarios. `progress(done, total, name)` is called before each.
pub fn reproduce(options: &ReproduceOptions, progress: &mut dyn FnMut(usize, usize, &str)) -> Result<ReproduceOutcome> {
    let mut scenarios = Vec::new();
    let mut failures = Vec::new();
    let mut paths = Vec::new();
    for directory in &options.scenario_dirs {
        paths.extend(scenario_files(directory)?);
    }
    let selected = |stem: &str, experiment: &str| {
        options.only.as_deref().is_none_or(|pattern| stem.contains(pattern) || experiment.contains(pattern))
    };
    for path in paths {
        match Scenario::load(&path) {
            Ok(scenario) => {
                if selected(&scenario.stem(), &scenario.spec.experiment) {
                    scenarios.push(scenario);
                }
            }
            // Under --only, a file that does not parse counts only if its
            // name is selected: an unrelated broken file must not fail the run.
            Err(error) => {
                let stem = path.file_stem().map(|stem| stem.to_string_lossy().into_owned()).unwrap_or_default();
                if selected(&stem, "") {
                    failures.push(ScenarioFailure::new(&path, &error));
                }
            }
        }
    }
    if let (Some(pattern), true) = (&options.only, scenarios.is_empty() && failures.is_empty()) {
        return Err(Error::invalid(
            "--only",
            format!("\"{pattern}\""),
            "matches no scenario's file name or experiment",
        ));
    }
    let mut stems = std::collections::HashMap::new();
    for scenario in &scenarios {
        if let Some(other) = stems.insert(scenario.stem(), &scenario.path) {
            return Err(Error::invalid(
                "--scenarios",
                scenario.path.display(),
                format!(
                    "shares its file name with {}: each scenario's output folder is named after it",
                    other.display()
                ),
            ));
        }
    }
    scenarios.sort_by_key(|scenario| report::natural_key(&scenario.spec.experiment));
    let total = scenarios.len();
    let mut entries = Vec::new();
    for (done, scenario) in scenarios.iter().enumerate() {
        progress(done, total, &scenario.spec.experiment);
        let run_dir = options.out_dir.join(scenario.stem());
        let outcome = prepare_output_dir(&run_dir, true).and_then(|()| run_scenario(scenario, &run_dir));
        match outcome {
            Ok(outcome) => entries.push(Entry { scenario: scenario.spec.clone(), folder: scenario.stem(), outcome }),
            Err(error) => failures.push(ScenarioFailure::new(&scenario.path, &error)),
        }
    }
    progress(total, total, "");
    let rows: Vec<ValidationRow> = entries.iter().flat_map(|entry| entry.outcome.rows.iter().cloned()).collect();
    write_json(&options.out_dir.join("validation.json"), &rows)?;
    let report_dir = options.out_dir.join("report");
    prepare_output_dir(&report_dir, true)?;
    let html = report::html(&entries, &options.out_dir);
    write_atomic(&report_dir.join("index.html"), |writer| writer.write_all(html.as_bytes()))?;
    let markdown = report::markdown(&entries, &failures);
    let mut validation_doc_stale = false;
    let mut validation_doc_written = false;
    // A partial run, or one with failures, must not overwrite the document
    // of the full one.
    let full = options.only.is_none();
    let validation_doc_withheld = full && !failures.is_empty();
    if full && failures.is_empty() {
        if options.check {
            let committed = std::fs::read_to_string(&options.validation_doc)
                .map_err(|source| Error::io(&options.validation_doc, "cannot read the validation document", source))?;
            validation_doc_stale = committed != markdown;
        } else {
            write_atomic(&options.validation_doc, |writer| writer.write_all(markdown.as_bytes()))?;
            validation_doc_written = true;
        }
    }
    Ok(ReproduceOutcome {
        scenarios_run: entries.len(),
        figures_written: entries.iter().map(|entry| entry.outcome.figures.len()).sum(),
        rows,
        failures,
        validation_doc_stale,
        validation_doc_written,
        validation_doc_withheld,
    })
}
