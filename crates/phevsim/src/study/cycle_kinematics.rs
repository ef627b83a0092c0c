//! One kinematic signal of a cycle against time (Appendix B, Figs.
//! B.2–B.16).

use std::path::Path;

use super::common::{write_figure, Figure, FigureKind};
use crate::config::scenario::{KinematicSignal, Scenario};
use crate::config::vehicle::VehicleSpec;
use crate::cycle::{self, CycleReport, ReportConvention};
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::results::{History, Metrics};
use crate::units;
use crate::vehicle::build;

use super::cycle_statistics::trace;

/// The metrics reported with each signal's figure.
pub(super) fn metric_names(signal: KinematicSignal) -> &'static [&'static str] {
    match signal {
        KinematicSignal::Displacement => &["duration_s", "distance_km"],
        KinematicSignal::Velocity => &["max_speed_kmph", "mean_speed_kmph"],
        KinematicSignal::Acceleration => &["max_acceleration_mps2", "max_deceleration_mps2"],
    }
}

/// Appendix B: one of displacement, velocity or acceleration against time.
pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    signal: KinematicSignal,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let stats = cycle::statistics(&drive_cycle, &build::road_load(vehicle));
    let report = CycleReport::new(&stats, ReportConvention::Standard);
    let metrics: Metrics = report
        .rows()
        .into_iter()
        .filter(|(key, _, _)| metric_names(signal).contains(key))
        .map(|(key, _, value)| (key.to_string(), value))
        .collect();
    let history = trace(&drive_cycle, vehicle, scenario.spec.outputs.output_interval_s)?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = history.time_s();
        let (what, y_label, values): (&str, &str, Vec<f64>) = match signal {
            KinematicSignal::Displacement => {
                ("displacement", "displacement (km)", history.series(|row| units::km_from_m(row.distance_m)))
            }
            KinematicSignal::Velocity => {
                ("velocity", "velocity (km/h)", history.series(|row| units::kmph_from_mps(row.speed_mps)))
            }
            KinematicSignal::Acceleration => {
                ("acceleration", "acceleration (m/s²)", history.series(|row| row.acceleration_mps2))
            }
        };
        let title = format!("{}: {} {what}", scenario.spec.experiment, drive_cycle.name().to_uppercase());
        let panels = [Panel { y_label, series: vec![Series { label: what, x: time, y: &values }] }];
        figures.extend(write_figure(scenario, out_dir, "", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(history.to_history()?), figures))
}
