//! Running scenarios: one with [`run_scenario`], or all of the thesis's
//! with [`reproduce`]. A run writes, into its output folder, `summary.json`
//! (the metrics), `timeseries.csv` (the history) and its figures, each file
//! whole.

mod acceleration;
mod cycle_runs;
mod drive;
mod dynamics;
mod engine_map;
mod ev_cycle;
mod forward_cycle;
mod lane_change;
mod report;
mod reproduce;
mod stopping;
mod validation;

use std::path::{Path, PathBuf};

use serde::Serialize;

pub use drive::{drive, write_drive_outputs, DriveOutcome, DriveRun, RunMode};
pub use reproduce::{reproduce, ReproduceOptions, ReproduceOutcome, ScenarioFailure};
pub use validation::{Tolerance, ValidationRow};

use crate::config::scenario::{AnalysisSpec, Scenario};
use crate::error::Result;
use crate::plot::{self, Panel, Series};
use crate::results::{write_json, History, Metrics};

/// A figure a run wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// The thesis's label where the figure reproduces one, else a name.
    pub label: String,
    pub title: String,
    /// The file, relative to the run's output folder.
    pub file: PathBuf,
}

/// What a figure shows.
pub(crate) enum FigureKind<'a> {
    /// Stacked time-series panels.
    TimeSeries(&'a [Panel<'a>]),
    /// Curves on one set of x–y axes.
    Curves { x_label: &'a str, y_label: &'a str, curves: &'a [Series<'a>] },
    /// Contours of z over an x–y grid, with points marked on it.
    Map { labels: plot::MapLabels<'a>, grid: plot::Grid<'a>, levels: &'a [f64], points: &'a [(f64, f64)] },
}

/// Writes one of a run's figures, named after its experiment (plus
/// `-suffix` unless empty), into `out_dir`, and describes it.
pub(crate) fn write_figure(
    scenario: &Scenario,
    out_dir: &Path,
    suffix: &str,
    title: &str,
    kind: FigureKind<'_>,
) -> Result<Figure> {
    let experiment = &scenario.spec.experiment;
    let label = if suffix.is_empty() { experiment.clone() } else { format!("{experiment}-{suffix}") };
    let file = format!("{label}.svg");
    match kind {
        FigureKind::TimeSeries(panels) => plot::time_series(&out_dir.join(&file), title, "time (s)", panels)?,
        FigureKind::Curves { x_label, y_label, curves } => {
            plot::xy_curves(&out_dir.join(&file), title, x_label, y_label, curves)?
        }
        FigureKind::Map { labels, grid, levels, points } => {
            plot::contour_map(&out_dir.join(&file), &plot::MapLabels { title, ..labels }, &grid, levels, points)?
        }
    }
    Ok(Figure { label, title: title.to_string(), file: file.into() })
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub metrics: Metrics,
    pub figures: Vec<Figure>,
    pub history: Option<History>,
    /// One row per metric, with the scenario's references beside it.
    pub rows: Vec<ValidationRow>,
}

/// The JSON summary of one run.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    experiment: &'a str,
    title: &'a str,
    vehicle: &'a str,
    metrics: serde_json::Map<String, serde_json::Value>,
    figures: &'a [Figure],
    validation: &'a [ValidationRow],
}

/// Runs one scenario and writes its outputs into `out_dir`, which must
/// exist (see [`crate::results::prepare_output_dir`]).
pub fn run_scenario(scenario: &Scenario, out_dir: &Path) -> Result<RunOutcome> {
    let vehicle = scenario.vehicle()?;
    let (metrics, history, figures) = match &scenario.spec.analysis {
        AnalysisSpec::CycleStatistics { convention } => {
            cycle_runs::statistics(scenario, &vehicle, (*convention).into(), out_dir)?
        }
        AnalysisSpec::CycleKinematics { signal } => cycle_runs::kinematics(scenario, &vehicle, *signal, out_dir)?,
        AnalysisSpec::EngineMap {} => engine_map::run(scenario, &vehicle, out_dir)?,
        AnalysisSpec::CycleFuel {} => cycle_runs::fuel(scenario, &vehicle, out_dir)?,
        AnalysisSpec::ElectricRange { max_repeats } => {
            cycle_runs::electric_range(scenario, &vehicle, *max_repeats, out_dir)?
        }
        _ => dynamics::run(scenario, &vehicle, out_dir)?,
    };
    if let (Some(history), true) = (&history, scenario.spec.outputs.time_series) {
        history.save_csv(&out_dir.join("timeseries.csv"))?;
    }
    let rows = validation::rows(&scenario.spec, &metrics);
    let summary = Summary {
        experiment: &scenario.spec.experiment,
        title: &scenario.spec.title,
        vehicle: &vehicle.name,
        metrics: metrics.iter().map(|(name, value)| (name.clone(), json_number(*value))).collect(),
        figures: &figures,
        validation: &rows,
    };
    write_json(&out_dir.join("summary.json"), &summary)?;
    Ok(RunOutcome { metrics, figures, history, rows })
}

/// A JSON number, or null for a non-finite value (JSON has no NaN).
fn json_number(value: f64) -> serde_json::Value {
    serde_json::Number::from_f64(value).map_or(serde_json::Value::Null, serde_json::Value::Number)
}
