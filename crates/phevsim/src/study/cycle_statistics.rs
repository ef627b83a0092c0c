//! A drive cycle's statistics under the vehicle's road load (Tables 4.1,
//! 4.3, 4.5, 4.7, 4.9), with the road-load power trace as figure.

use std::path::Path;

use super::common::{write_figure, Figure, FigureKind};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::cycle::{self, CycleReport, DriveCycle, ReportConvention};
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::results::{History, Metrics, Recorder};
use crate::units;
use crate::vehicle::build;

/// The metrics: every row of the thesis's cycle tables.
pub(super) fn metrics() -> Vec<String> {
    CycleReport::KEYS.iter().map(|key| key.to_string()).collect()
}

crate::record! {
    /// The cycle's kinematics and road-load power at one sample.
    pub struct TraceRecord {
        pub speed_mps: f64,
        pub distance_m: f64,
        pub acceleration_mps2: f64,
        /// Positive propelling, negative braking.
        pub wheel_power_w: f64,
    }
}

/// Records the cycle's kinematics and road-load power at its own samples,
/// decimated to the output interval.
pub(super) fn trace(
    drive_cycle: &DriveCycle,
    vehicle: &VehicleSpec,
    output_interval_s: f64,
) -> Result<Recorder<TraceRecord>> {
    let road_load = build::road_load(vehicle);
    let mut history = Recorder::new(drive_cycle.duration_s(), output_interval_s, "outputs.output_interval_s")?;
    let mut distance_m = 0.0;
    for interval in cycle::intervals(drive_cycle, &road_load) {
        history.record(
            interval.start_time_s,
            TraceRecord {
                speed_mps: interval.start_speed_mps,
                distance_m,
                acceleration_mps2: interval.acceleration_mps2,
                wheel_power_w: interval.wheel_power_w,
            },
        );
        distance_m += interval.mean_speed_mps * interval.step_s;
    }
    let last = drive_cycle.len() - 1;
    let end = TraceRecord { speed_mps: drive_cycle.speed_mps()[last], distance_m, ..TraceRecord::default() };
    history.record(drive_cycle.time_s()[last], end);
    Ok(history)
}

/// Table 4.x: the statistics, with the road-load power trace as figure.
pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    convention: ReportConvention,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let report = CycleReport::new(&cycle::statistics(&drive_cycle, &build::road_load(vehicle)), convention);
    let metrics = report.rows().into_iter().map(|(key, _, value)| (key.to_string(), value)).collect();
    let history = trace(&drive_cycle, vehicle, scenario.spec.outputs.output_interval_s)?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = history.time_s();
        let speed_kmph = history.series(|row| units::kmph_from_mps(row.speed_mps));
        let power_kw = history.series(|row| row.wheel_power_w / 1000.0);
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
        figures.extend(write_figure(scenario, out_dir, "speed-and-power", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(history.to_history()?), figures))
}
