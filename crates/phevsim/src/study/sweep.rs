//! Running a sweep (config::sweep): every design over every cycle, in
//! parallel on a rayon pool, one summary row per run. A run that fails
//! keeps its row, with its error, and the sweep goes on. Each run is
//! independent and deterministic, and the rows come back in the sweep's
//! own order (design by design, each over the cycles in turn), so the table
//! is the same whatever the thread count.

use std::io::Write;
use std::path::Path;

use rayon::prelude::*;

use super::drive::{drive_built, solver_for, RunMode};
use crate::config::sweep::{Design, Sweep, SweepMode};
use crate::config::vehicle::{SpecEditor, VehicleSpec};
use crate::cycle::DriveCycle;
use crate::error::{Error, Result};
use crate::results::{write_atomic, Metrics};
use crate::sim::Recording;
use crate::vehicle::Vehicle;

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    pub design_index: usize,
    pub cycle: String,
    pub design: Design,
    /// The run's summary metrics, or why it failed.
    pub outcome: std::result::Result<Metrics, RunFailure>,
}

/// Why a run of a sweep failed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFailure {
    pub kind: FailureKind,
    /// The error's message, with its key path and value.
    pub message: String,
}

/// What kind of error failed a run, as the Python package names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureKind {
    /// The design, or an option, was refused (`Error::is_input_error`).
    Input,
    /// The integrator failed (`Error::Solver`).
    Solver,
    /// Anything else.
    Other,
}

impl std::fmt::Display for RunFailure {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(&self.message)
    }
}

impl FailureKind {
    /// The kind of `error`.
    pub fn of(error: &Error) -> Self {
        if error.is_input_error() {
            FailureKind::Input
        } else if matches!(error, Error::Solver { .. }) {
            FailureKind::Solver
        } else {
            FailureKind::Other
        }
    }
}

impl RunFailure {
    fn of(error: &Error) -> Self {
        RunFailure { kind: FailureKind::of(error), message: error.to_string() }
    }
}

/// Runs every design of `sweep` over each of its cycles on `threads`
/// threads (rayon's default, one per core, without), calling `done` after
/// each run.
pub fn run_sweep(sweep: &Sweep, threads: Option<usize>, done: &(dyn Fn() + Sync)) -> Result<Vec<SweepRow>> {
    let mode = match sweep.mode {
        SweepMode::Backward => RunMode::Backward,
        SweepMode::Forward => RunMode::Forward(sweep.model.into()),
    };
    let runs = SweepRuns { vehicle: &sweep.vehicle, designs: &sweep.designs, cycles: &sweep.cycles, mode };
    run_designs(&runs, sweep.fixed_step_s, threads, done)
}

/// What a sweep runs: `vehicle` changed by each of `designs`, over each of
/// `cycles`, in `mode`.
#[derive(Debug, Clone, Copy)]
pub struct SweepRuns<'a> {
    pub vehicle: &'a VehicleSpec,
    pub designs: &'a [Design],
    pub cycles: &'a [DriveCycle],
    pub mode: RunMode,
}

/// [`run_sweep`] without a sweep file: the rows of `runs`, design by
/// design, each over the cycles in turn, a forward run at `fixed_step_s`
/// where given (checked per design, as `drive` checks it). A backward run
/// keeps no time series: its row's metrics are its totals, the same to
/// the bit.
pub fn run_designs(
    runs: &SweepRuns<'_>,
    fixed_step_s: Option<f64>,
    threads: Option<usize>,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<SweepRow>> {
    let SweepRuns { vehicle, designs, cycles, mode } = *runs;
    // Each design's vehicle is built once, for all of its cycles: the spec's
    // edit and validation (some 90 000 instructions) and the build (some
    // 140 000) are an eighth of a blend-mode backward run over UDDS. A
    // design's cycles run in parallel too, so that a sweep of few designs
    // still fills the pool.
    let editor = vehicle.editor()?;
    let run_design = |editor: &mut SpecEditor, design_index: usize| {
        let design = &designs[design_index];
        let built = editor
            .with_values(design.iter().map(|(key, value)| (key.as_str(), value.clone())))
            .and_then(|spec| {
                let solver = solver_for(&spec, mode, fixed_step_s)?;
                let vehicle = Vehicle::from_spec(&spec)?;
                Ok((spec, vehicle, solver))
            })
            .map_err(|error| RunFailure::of(&error));
        let built = &built;
        let rows: Vec<SweepRow> = cycles
            .par_iter()
            .map(move |cycle| {
                let outcome = built.as_ref().map_err(Clone::clone).and_then(|(spec, vehicle, solver)| {
                    drive_built((spec, vehicle), cycle, mode, (*solver, Recording::TotalsOnly), None)
                        .map(|outcome| outcome.metrics)
                        .map_err(|error| RunFailure::of(&error))
                });
                done();
                SweepRow { design_index, cycle: cycle.name().to_string(), design: design.clone(), outcome }
            })
            .collect();
        rows
    };
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = threads {
        builder = builder.num_threads(threads);
    }
    let pool = builder
        .build()
        .map_err(|error| Error::invalid("threads", format!("{threads:?}"), format!("no thread pool: {error}")))?;
    // Each of the pool's jobs edits a copy of the spec's tree of its own.
    Ok(pool.install(|| (0..designs.len()).into_par_iter().map_init(|| editor.clone(), run_design).flatten().collect()))
}

/// The metric columns: every metric any row has, in the order first seen.
pub(super) fn metric_columns(rows: &[SweepRow]) -> Vec<String> {
    let mut columns: Vec<String> = Vec::new();
    for row in rows {
        if let Ok(metrics) = &row.outcome {
            for (name, _) in metrics {
                if !columns.contains(name) {
                    columns.push(name.clone());
                }
            }
        }
    }
    columns
}

impl SweepRow {
    /// The value this row's design gives `key`, if it sets it.
    pub fn swept_value(&self, key: &str) -> Option<&serde_json::Value> {
        self.design.iter().find(|(name, _)| name == key).map(|(_, value)| value)
    }

    /// The run's metric `name`, if the run succeeded and reports it.
    pub fn metric(&self, name: &str) -> Option<f64> {
        let metrics = self.outcome.as_ref().ok()?;
        metrics.iter().find(|(metric, _)| metric == name).map(|&(_, value)| value)
    }
}

/// A swept value as a CSV field: numbers and strings bare.
pub(super) fn field(value: &serde_json::Value) -> String {
    match value {
        serde_json::Value::String(text) => text.clone(),
        other => other.to_string(),
    }
}

/// Writes the rows to `path` as CSV, whole or not at all: `design`,
/// `cycle`, the swept key paths, the metrics (empty where a run failed or
/// lacks one) and `error`.
pub fn write_sweep_csv(path: &Path, keys: &[String], rows: &[SweepRow]) -> Result<()> {
    let columns = metric_columns(rows);
    write_atomic(path, |out: &mut dyn Write| {
        let mut writer = csv::Writer::from_writer(out);
        let header = ["design", "cycle"].into_iter().map(String::from).chain(keys.iter().cloned());
        writer.write_record(header.chain(columns.iter().cloned()).chain(["error".to_string()]))?;
        for row in rows {
            let mut record = vec![row.design_index.to_string(), row.cycle.clone()];
            record.extend(keys.iter().map(|key| row.swept_value(key).map_or_else(String::new, field)));
            record.extend(columns.iter().map(|column| row.metric(column).map_or_else(String::new, |v| v.to_string())));
            record.push(row.outcome.as_ref().err().map_or_else(String::new, |failure| failure.message.clone()));
            writer.write_record(record)?;
        }
        writer.flush()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::drive_with_fixed_step;

    fn sweep(text: &str) -> Sweep {
        let folder = tempfile::tempdir().expect("temp dir");
        let path = folder.path().join("s.toml");
        std::fs::write(&path, text).expect("writes");
        Sweep::load(&path).expect("valid")
    }

    const GRID: &str = "vehicle = \"pacifica-phev\"\ncycles = [\"udds\", \"hwfet\"]\n[grid]\n\
                        \"chassis.mass_kg\" = [2100.0, 2300.0, -1.0]\n\"battery.capacity_ah\" = [30.0, 40.0]\n";

    #[test]
    fn rows_are_the_same_on_one_thread_and_on_two_and_a_bad_design_keeps_its_row() {
        let sweep = sweep(GRID);
        let serial = run_sweep(&sweep, Some(1), &|| {}).expect("runs");
        let parallel = run_sweep(&sweep, Some(2), &|| {}).expect("runs");
        assert_eq!(serial.len(), 12);
        // To the last bit.
        assert_eq!(serial, parallel);
        let failed: Vec<&SweepRow> = serial.iter().filter(|row| row.outcome.is_err()).collect();
        assert_eq!(failed.len(), 4, "the mass of -1 kg, both capacities, both cycles");
        assert!(failed
            .iter()
            .all(|row| row.design.iter().any(|(key, value)| key == "chassis.mass_kg" && *value == -1.0)));
        let failure = failed[0].outcome.as_ref().unwrap_err();
        assert!(failure.message.contains("chassis.mass_kg = -1"), "{failure:?}");
        assert_eq!(failure.kind, FailureKind::Input);
        // A design's vehicle is built once for all of its cycles: each row is
        // still, to the bit, its design driven alone over its cycle.
        for row in serial.iter().filter(|row| row.outcome.is_ok()) {
            let values = row.design.iter().map(|(key, value)| (key.as_str(), value.clone()));
            let spec = sweep.vehicle.with_values(values).expect("valid");
            let cycle = sweep.cycles.iter().find(|cycle| cycle.name() == row.cycle).expect("its cycle");
            let alone = drive_with_fixed_step(&spec, cycle, RunMode::Backward, None, None).expect("runs");
            assert_eq!(row.outcome.as_ref().expect("runs"), &alone.metrics, "design {}", row.design_index);
        }
        // A heavier car uses more energy, fuel and electricity together, on
        // the same cycle (blend mode may move its split either way).
        let energy_wh_per_km = |index: usize| {
            let metric = |key: &str| serial[index].metric(key).expect("a hybrid reports it");
            // L/100 km × 0.688 kg/L × 44.3 MJ/kg over 100 km, in Wh/km.
            metric("electricity_wh_per_km") + metric("fuel_l_per_100km") * 0.688 * 44.3e6 / 100.0 / 3600.0
        };
        // Rows 0 and 2: designs 0 (30 Ah, 2100 kg) and 1 (30 Ah, 2300 kg) on UDDS.
        assert_eq!((serial[0].cycle.as_str(), serial[2].cycle.as_str()), ("udds", "udds"));
        assert!(energy_wh_per_km(2) > energy_wh_per_km(0), "{} vs {}", energy_wh_per_km(2), energy_wh_per_km(0));
    }

    #[test]
    fn the_csv_has_the_swept_keys_the_metrics_and_the_error_column() {
        let sweep = sweep(GRID);
        let rows = run_sweep(&sweep, Some(2), &|| {}).expect("runs");
        let folder = tempfile::tempdir().expect("temp dir");
        let path = folder.path().join("sweep.csv");
        write_sweep_csv(&path, &sweep.keys, &rows).expect("writes");
        let mut reader = csv::Reader::from_path(&path).expect("reads");
        let header: Vec<String> = reader.headers().expect("header").iter().map(String::from).collect();
        assert_eq!(&header[..4], ["design", "cycle", "battery.capacity_ah", "chassis.mass_kg"]);
        assert_eq!(header.last().map(String::as_str), Some("error"));
        let records: Vec<csv::StringRecord> = reader.records().map(|record| record.expect("a row")).collect();
        assert_eq!(records.len(), 12);
        let bad = records.iter().filter(|record| !record[header.len() - 1].is_empty()).count();
        assert_eq!(bad, 4);
    }

    /// Without a sweep file (the Python package's sweep), an option a run
    /// refuses fails every row as an input error, naming the option.
    #[test]
    fn designs_run_without_a_file_fail_each_row_on_an_option_their_mode_refuses() {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built in").expect("valid");
        let designs = vec![vec![("chassis.mass_kg".to_string(), serde_json::json!(2200.0))]; 2];
        let cycles = [crate::cycle::builtin("hwfet").expect("built in").expect("valid")];
        let runs = SweepRuns { vehicle: &spec, designs: &designs, cycles: &cycles, mode: RunMode::Backward };
        let rows = run_designs(&runs, None, Some(1), &|| {}).expect("runs");
        assert!(rows.iter().all(|row| row.outcome.is_ok()) && rows.len() == 2);
        let refused = run_designs(&runs, Some(0.01), Some(1), &|| {}).expect("runs");
        for row in &refused {
            let failure = row.outcome.as_ref().expect_err("a backward run has no integrator");
            assert_eq!(failure.kind, FailureKind::Input);
            assert!(failure.message.contains("fixed_step_s = 0.01: applies to forward runs"), "{failure:?}");
        }
    }

    /// A forward sweep can take the fixed RK4 step `drive --fixed-step-s`
    /// takes, its rows the same runs to the bit; a backward sweep, or a step
    /// past the control period, is refused on load.
    #[test]
    fn a_forward_sweep_runs_at_its_fixed_step_and_a_step_it_cannot_take_is_refused() {
        let short = "[grid]\n\"chassis.mass_kg\" = [2299.0]\n";
        let file = |head: &str| format!("vehicle = \"pacifica-stock\"\ncycles = [\"udds\"]\n{head}{short}");
        let fixed = sweep(&file("mode = \"forward\"\nfixed_step_s = 0.01\n"));
        assert_eq!(fixed.fixed_step_s, Some(0.01));
        let rows = run_sweep(&fixed, Some(1), &|| {}).expect("runs");
        let spec = fixed.vehicle.with_values([("chassis.mass_kg", serde_json::json!(2299.0))]).expect("valid");
        let forward = RunMode::Forward(crate::chassis::VehicleModel::Ers);
        let alone = drive_with_fixed_step(&spec, &fixed.cycles[0], forward, Some(0.01), None).expect("runs");
        assert_eq!(rows[0].outcome.as_ref().expect("runs"), &alone.metrics);
        let folder = tempfile::tempdir().expect("temp dir");
        for (head, message) in [
            ("fixed_step_s = 0.01\n", "fixed_step_s = 0.01: applies to forward sweeps"),
            (
                "mode = \"forward\"\nfixed_step_s = 0.05\n",
                "fixed_step_s = 0.05: must be at most the vehicle's control period",
            ),
            ("mode = \"forward\"\nfixed_step_s = 0.0\n", "fixed_step_s = 0: must be within"),
        ] {
            let path = folder.path().join("bad.toml");
            std::fs::write(&path, file(head)).expect("writes");
            let error = Sweep::load(&path).expect_err("refused").to_string();
            assert!(error.contains("bad.toml: ") && error.contains(message), "{error}");
        }
    }
}
