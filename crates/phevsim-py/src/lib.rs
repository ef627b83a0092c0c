//! `phevsim._native`: the Python binding of the phevsim library. It is thin
//! on purpose: specs cross as JSON text, arrays as little-endian f64 bytes
//! (numpy reads them without a copy per element), and every run releases
//! the GIL. The Pythonic layer (numpy, pandas, polars, Dask) is
//! `python/phevsim/__init__.py`.
//!
//! Errors: the library's input errors raise `InputError` (a `ValueError`),
//! a solver failure `SolverError`, anything else `RuntimeError`; a Rust
//! panic becomes pyo3's `PanicException`, never an abort.

// pyo3 0.22's exception macro tests a `gil-refs` feature this crate lacks.
#![allow(unexpected_cfgs)]
// Its #[pymethods] expansion converts each PyResult into itself.
#![allow(clippy::useless_conversion)]

use std::path::PathBuf;

use phevsim::chassis::VehicleModel;
use phevsim::config::scenario::Scenario;
use phevsim::config::sweep::Design;
use phevsim::config::vehicle::VehicleSpec;
use phevsim::cycle::DriveCycle;
use phevsim::study::{run_designs, DriveOutcome, DriveRun, FailureKind, RunMode, SweepRuns};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

create_exception!(_native, InputError, PyValueError, "Bad input: a file, a spec, a name, a key or a value.");
create_exception!(_native, SolverError, PyRuntimeError, "The integrator failed; the message gives its time and state.");

fn python_error(error: phevsim::Error) -> PyErr {
    match FailureKind::of(&error) {
        FailureKind::Input => InputError::new_err(error.to_string()),
        FailureKind::Solver => SolverError::new_err(error.to_string()),
        FailureKind::Other => PyRuntimeError::new_err(error.to_string()),
    }
}

/// The exception a run's failure of `kind` raises, by name.
fn exception_name(kind: FailureKind) -> &'static str {
    match kind {
        FailureKind::Input => "InputError",
        FailureKind::Solver => "SolverError",
        FailureKind::Other => "RuntimeError",
    }
}

/// A run's metrics as a dict, in the order the run produced them.
fn metrics_dict<'py>(py: Python<'py>, metrics: &phevsim::results::Metrics) -> PyResult<Bound<'py, PyDict>> {
    let summary = PyDict::new_bound(py);
    for (name, value) in metrics {
        summary.set_item(name, value)?;
    }
    Ok(summary)
}

fn input_error(message: String) -> PyErr {
    InputError::new_err(message)
}

/// A validated vehicle spec.
#[pyclass(frozen, module = "phevsim._native")]
#[derive(Clone)]
struct Vehicle {
    spec: VehicleSpec,
}

#[pymethods]
impl Vehicle {
    /// A built-in vehicle by name (`pacifica-stock`, `pacifica-phev`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let spec = VehicleSpec::builtin(name).ok_or_else(|| {
            let known: Vec<&str> = phevsim::config::vehicle::builtin_names().collect();
            input_error(format!("unknown vehicle `{name}`: the built-ins are {}", known.join(", ")))
        })?;
        Ok(Vehicle { spec: spec.map_err(python_error)? })
    }

    /// A vehicle spec file (TOML).
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        Ok(Vehicle { spec: VehicleSpec::load(&path).map_err(python_error)? })
    }

    /// A spec from JSON text (as `to_json` writes it), validated.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let spec: VehicleSpec =
            serde_json::from_str(text).map_err(|error| input_error(format!("vehicle JSON: {error}")))?;
        spec.validate().map_err(python_error)?;
        Ok(Vehicle { spec })
    }

    /// The spec as JSON text.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.spec).map_err(|error| PyRuntimeError::new_err(error.to_string()))
    }

    /// A validated copy with `{"section.key": value}` set; `values` is JSON.
    fn with_values_json(&self, values: &str) -> PyResult<Self> {
        let values: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(values).map_err(|error| input_error(format!("values: {error}")))?;
        let spec = self.spec.with_values(values.iter().map(|(path, value)| (path.as_str(), value.clone())));
        Ok(Vehicle { spec: spec.map_err(python_error)? })
    }

    #[getter]
    fn name(&self) -> &str {
        &self.spec.name
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({:?})", self.spec.name)
    }
}

/// A validated drive cycle.
#[pyclass(frozen, module = "phevsim._native")]
#[derive(Clone)]
struct Cycle {
    cycle: DriveCycle,
}

/// f64 values from little-endian bytes.
fn floats(bytes: &[u8], what: &str) -> PyResult<Vec<f64>> {
    if !bytes.len().is_multiple_of(8) {
        return Err(input_error(format!("{what}: {} bytes are not whole f64 values", bytes.len())));
    }
    Ok(bytes.chunks_exact(8).map(|chunk| f64::from_le_bytes(chunk.try_into().unwrap_or([0; 8]))).collect())
}

#[pymethods]
impl Cycle {
    /// A built-in cycle by name (`udds`, `hwfet`, `us06`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let cycle = phevsim::cycle::builtin(name)
            .ok_or_else(|| input_error(format!("unknown cycle `{name}`: the built-ins are udds, hwfet, us06")))?;
        Ok(Cycle { cycle: cycle.map_err(python_error)? })
    }

    /// A cycle file in any of the three formats.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Cycle { cycle: phevsim::cycle::load_path(&path).map_err(python_error)? })
    }

    /// A cycle from little-endian f64 bytes of time (s), speed (m/s) and
    /// optionally grade (fraction).
    #[staticmethod]
    #[pyo3(signature = (name, time_s, speed_mps, grade_fraction=None))]
    fn from_bytes(name: &str, time_s: &[u8], speed_mps: &[u8], grade_fraction: Option<&[u8]>) -> PyResult<Self> {
        let grade = grade_fraction.map(|bytes| floats(bytes, "grade")).transpose()?;
        let cycle = DriveCycle::new(name, floats(time_s, "time_s")?, floats(speed_mps, "speed_mps")?, grade)
            .map_err(python_error)?;
        Ok(Cycle { cycle })
    }

    /// (name, time, speed, grade or None) as little-endian f64 bytes.
    #[allow(clippy::type_complexity)]
    fn to_bytes<'py>(
        &self,
        py: Python<'py>,
    ) -> (String, Bound<'py, PyBytes>, Bound<'py, PyBytes>, Option<Bound<'py, PyBytes>>) {
        let grade = self.cycle.has_grade().then(|| column_bytes(py, self.cycle.grade_fraction()));
        (
            self.cycle.name().to_string(),
            column_bytes(py, self.cycle.time_s()),
            column_bytes(py, self.cycle.speed_mps()),
            grade,
        )
    }

    #[getter]
    fn name(&self) -> &str {
        self.cycle.name()
    }

    #[getter]
    fn duration_s(&self) -> f64 {
        self.cycle.duration_s()
    }

    fn __len__(&self) -> usize {
        self.cycle.len()
    }

    fn __repr__(&self) -> String {
        format!("Cycle({:?}, {} samples, {} s)", self.cycle.name(), self.cycle.len(), self.cycle.duration_s())
    }
}

/// One run's results, kept on the Rust side until asked for.
#[pyclass(frozen, module = "phevsim._native")]
struct RunOutcome {
    outcome: DriveOutcome,
}

fn column_bytes<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyBytes> {
    let mut bytes = Vec::with_capacity(values.len() * 8);
    for value in values {
        bytes.extend_from_slice(&value.to_le_bytes());
    }
    PyBytes::new_bound(py, &bytes)
}

#[pymethods]
impl RunOutcome {
    /// The unit-suffixed metrics, in the order the run produced them.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.outcome.metrics)
    }

    /// The recorded series as (name, little-endian f64 bytes) pairs, time
    /// first; a forward run adds its powertrain's columns.
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty_bound(py);
        let add = |history: &phevsim::results::History, skip_time: bool| -> PyResult<()> {
            for name in history.names() {
                if skip_time && name == "time_s" {
                    continue;
                }
                if let Some(values) = history.column(name) {
                    list.append((name.as_str(), column_bytes(py, values)))?;
                }
            }
            Ok(())
        };
        match &self.outcome.run {
            DriveRun::Backward(run) => add(&run.records.to_history().map_err(python_error)?, false)?,
            DriveRun::Forward(run) => {
                let chassis = run.run.history.to_history().map_err(python_error)?;
                add(&chassis, false)?;
                let powertrain = run.powertrain.to_history().map_err(python_error)?;
                if powertrain.len() == chassis.len() {
                    add(&powertrain, true)?;
                }
            }
        }
        Ok(list)
    }
}

fn run_mode(mode: &str, model: &str) -> PyResult<RunMode> {
    let model = match model {
        "ers" => VehicleModel::Ers,
        "longitudinal" => VehicleModel::Longitudinal,
        other => return Err(input_error(format!("model = {other:?}: must be \"ers\" or \"longitudinal\""))),
    };
    match mode {
        "backward" => Ok(RunMode::Backward),
        "forward" => Ok(RunMode::Forward(model)),
        other => Err(input_error(format!("mode = {other:?}: must be \"backward\" or \"forward\""))),
    }
}

/// Runs a vehicle over a cycle with the GIL released.
#[pyfunction]
#[pyo3(signature = (vehicle, cycle, mode="backward", model="ers", fixed_step_s=None))]
fn run(
    py: Python<'_>,
    vehicle: &Vehicle,
    cycle: &Cycle,
    mode: &str,
    model: &str,
    fixed_step_s: Option<f64>,
) -> PyResult<RunOutcome> {
    let mode = run_mode(mode, model)?;
    let (spec, cycle) = (&vehicle.spec, &cycle.cycle);
    let outcome = py
        .allow_threads(|| phevsim::study::drive_with_fixed_step(spec, cycle, mode, fixed_step_s, None))
        .map_err(python_error)?;
    Ok(RunOutcome { outcome })
}

/// Runs `vehicle` changed by each design of `designs_json` (a JSON list of
/// {"key.path": value} objects) over each of `cycles`, with the GIL
/// released, on `threads` threads (one per core without): the library's
/// sweep, each design's vehicle built once for all of its cycles. One
/// (summary, error) pair per run, design by design and each over the
/// cycles in turn, the other None; an error reads "InputError: …" as
/// `run`'s exception would.
#[pyfunction]
#[pyo3(signature = (vehicle, designs_json, cycles, mode="backward", model="ers", fixed_step_s=None, threads=None))]
#[allow(clippy::too_many_arguments)] // the Python signature's keywords
fn sweep_rows<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    designs_json: &str,
    cycles: Vec<PyRef<'py, Cycle>>,
    mode: &str,
    model: &str,
    fixed_step_s: Option<f64>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    let mode = run_mode(mode, model)?;
    let designs: Vec<serde_json::Map<String, serde_json::Value>> =
        serde_json::from_str(designs_json).map_err(|error| input_error(format!("designs: {error}")))?;
    // A design's values in the order `with_values_json` sets them.
    let designs: Vec<Design> = designs.into_iter().map(|design| design.into_iter().collect()).collect();
    let cycles: Vec<DriveCycle> = cycles.iter().map(|cycle| cycle.cycle.clone()).collect();
    let runs = SweepRuns { vehicle: &vehicle.spec, designs: &designs, cycles: &cycles, mode };
    let rows = py.allow_threads(|| run_designs(&runs, fixed_step_s, threads, &|| {})).map_err(python_error)?;
    let list = PyList::empty_bound(py);
    for row in rows {
        match row.outcome {
            Ok(metrics) => list.append((metrics_dict(py, &metrics)?, py.None()))?,
            Err(failure) => {
                list.append((py.None(), format!("{}: {}", exception_name(failure.kind), failure.message)))?
            }
        }
    }
    Ok(list)
}

/// Runs a scenario file into `out_dir` (which must exist); returns its
/// validation rows as JSON text.
#[pyfunction]
fn run_scenario_json(py: Python<'_>, path: PathBuf, out_dir: PathBuf) -> PyResult<String> {
    let scenario = Scenario::load(&path).map_err(python_error)?;
    let outcome = py.allow_threads(|| phevsim::study::run_scenario(&scenario, &out_dir)).map_err(python_error)?;
    serde_json::to_string(&outcome.rows).map_err(|error| PyRuntimeError::new_err(error.to_string()))
}

/// Panics on purpose, with the GIL released as in a run: the tests check
/// that a panic crosses the boundary as `PanicException`, not as an abort
/// (which a `panic = "abort"` profile would make it). Not part of the API.
#[pyfunction]
fn _panic_for_tests(py: Python<'_>) {
    #[allow(clippy::panic)] // the point of the function
    py.allow_threads(|| panic!("a deliberate panic, to test the boundary"));
}

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Vehicle>()?;
    module.add_class::<Cycle>()?;
    module.add_class::<RunOutcome>()?;
    module.add_function(wrap_pyfunction!(run, module)?)?;
    module.add_function(wrap_pyfunction!(sweep_rows, module)?)?;
    module.add_function(wrap_pyfunction!(run_scenario_json, module)?)?;
    module.add_function(wrap_pyfunction!(_panic_for_tests, module)?)?;
    module.add("InputError", module.py().get_type_bound::<InputError>())?;
    module.add("SolverError", module.py().get_type_bound::<SolverError>())?;
    Ok(())
}
