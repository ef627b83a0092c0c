//! The drive-cycle analyses: statistics (Tables 4.1–4.9) and kinematic
//! traces (Appendix B, Figs. B.2–B.16).

use std::path::Path;

use super::{column, write_figure, Figure, FigureKind};
use crate::config::scenario::{KinematicSignal, Scenario};
use crate::config::vehicle::VehicleSpec;
use crate::cycle::{self, CycleReport, DriveCycle, ReportConvention};
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::results::{History, Metrics};
use crate::units;

const TRACE_SIGNALS: [&str; 5] = ["time_s", "speed_mps", "distance_m", "acceleration_mps2", "wheel_power_w"];

/// Records the cycle's kinematics and road-load power at its own samples,
/// decimated to the output interval.
fn trace(drive_cycle: &DriveCycle, vehicle: &VehicleSpec, output_interval_s: f64) -> Result<History> {
    let road_load = vehicle.road_load();
    let mut history = History::new(&TRACE_SIGNALS, drive_cycle.duration_s(), output_interval_s)?;
    let mut distance_m = 0.0;
    for interval in cycle::intervals(drive_cycle, &road_load) {
        history.record(
            interval.start_time_s,
            &[interval.start_speed_mps, distance_m, interval.acceleration_mps2, interval.wheel_power_w],
        );
        distance_m += interval.mean_speed_mps * interval.step_s;
    }
    let last = drive_cycle.len() - 1;
    history.record(drive_cycle.time_s()[last], &[drive_cycle.speed_mps()[last], distance_m, 0.0, 0.0]);
    Ok(history)
}

/// Table 4.x: the statistics, with the road-load power trace as figure.
pub(super) fn statistics(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    convention: ReportConvention,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let report = CycleReport::new(&cycle::statistics(&drive_cycle, &vehicle.road_load()), convention);
    let metrics = report.rows().into_iter().map(|(key, _, value)| (key.to_string(), value)).collect();
    let history = trace(&drive_cycle, vehicle, scenario.spec.outputs.output_interval_s)?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = column(&history, "time_s");
        let speed_kmph: Vec<f64> = column(&history, "speed_mps").iter().map(|v| units::kmph_from_mps(*v)).collect();
        let power_kw: Vec<f64> = column(&history, "wheel_power_w").iter().map(|p| p / 1000.0).collect();
        let title = format!(
            "{}: speed and road-load power at the wheels ({})",
            drive_cycle.name().to_uppercase(),
            vehicle.name
        );
        let panels = [
            Panel { y_label: "speed (km/h)", series: vec![Series { label: "target speed", x: time, y: &speed_kmph }] },
            Panel {
                y_label: "power (kW)",
                series: vec![Series { label: "road-load power (+ propulsion, - braking)", x: time, y: &power_kw }],
            },
        ];
        figures.push(write_figure(scenario, out_dir, "speed-and-power", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(history), figures))
}

/// Appendix B: one of displacement, velocity or acceleration against time.
pub(super) fn kinematics(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    signal: KinematicSignal,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let stats = cycle::statistics(&drive_cycle, &vehicle.road_load());
    let report = CycleReport::new(&stats, ReportConvention::Standard);
    let metrics: Metrics = report
        .rows()
        .into_iter()
        .filter(|(key, _, _)| signal.metric_names().contains(key))
        .map(|(key, _, value)| (key.to_string(), value))
        .collect();
    let history = trace(&drive_cycle, vehicle, scenario.spec.outputs.output_interval_s)?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = column(&history, "time_s");
        let (what, y_label, values): (&str, &str, Vec<f64>) = match signal {
            KinematicSignal::Displacement => (
                "displacement",
                "displacement (km)",
                column(&history, "distance_m").iter().map(|d| units::km_from_m(*d)).collect(),
            ),
            KinematicSignal::Velocity => (
                "velocity",
                "velocity (km/h)",
                column(&history, "speed_mps").iter().map(|v| units::kmph_from_mps(*v)).collect(),
            ),
            KinematicSignal::Acceleration => {
                ("acceleration", "acceleration (m/s²)", column(&history, "acceleration_mps2").to_vec())
            }
        };
        let title = format!("{}: {} {what}", scenario.spec.experiment, drive_cycle.name().to_uppercase());
        let panels = [Panel { y_label, series: vec![Series { label: what, x: time, y: &values }] }];
        figures.push(write_figure(scenario, out_dir, "", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(history), figures))
}
