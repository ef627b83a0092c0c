//! Full-pedal acceleration from rest: the stock car at wide-open throttle
//! through its conventional driveline (thesis section 3.5.1, Table 3.3,
//! Fig. 3.4), or the hybrid in EV mode on its rear motor (section 5.5.1,
//! Table 5.1, Fig. 5.8), with the time to reach each speed and the
//! up-shift times.

use std::path::Path;

use super::common::{common_metrics, options, Outcome};
use super::common::{write_figure, FigureKind};
use crate::chassis::VehicleModel;
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::plot::{Panel, Series};
use crate::sim::{run_forward, HeldPedal};
use crate::units::{mph_from_mps, mps_from_mph};
use crate::vehicle::Vehicle;

/// The metric for the time to reach `speed_mph`.
pub(super) fn time_to_speed_metric(speed_mph: f64) -> String {
    format!("time_to_{speed_mph}_mph_s")
}

/// The analysis's metrics: the dynamic ones, a time per speed, the
/// up-shifts and the fuel.
pub(super) fn metrics(speeds_mph: &[f64]) -> Vec<String> {
    let times = speeds_mph.iter().map(|mph| time_to_speed_metric(*mph));
    let rest = ["first_upshift_time_s", "second_upshift_time_s", "fuel_used_kg"].map(String::from);
    super::common::dynamic_metrics_and(&[]).into_iter().chain(times).chain(rest).collect()
}

pub(super) fn run(
    scenario: &Scenario,
    spec: &VehicleSpec,
    model: VehicleModel,
    duration_s: f64,
    speeds_mph: &[f64],
    out_dir: &Path,
) -> crate::error::Result<Outcome> {
    let vehicle = Vehicle::from_spec(spec)?;
    let mut driver = HeldPedal { pedal_fraction: 1.0, neutral: false };
    let forward = run_forward(&vehicle, &mut driver, model, &options(scenario, spec, duration_s), 0.0, None)?;
    let run = forward.run;
    let time = run.history.time_s();
    let speed = &run.history.series(|row| row.speed_x_mps);
    let mut metrics = common_metrics(&run);
    metrics.extend(speeds_mph.iter().map(|mph| {
        let target = mps_from_mph(*mph);
        let reached = speed.iter().position(|v| *v >= target).map_or(f64::NAN, |index| {
            // Between output rows, linearly.
            if index == 0 {
                time[0]
            } else {
                let (v0, v1) = (speed[index - 1], speed[index]);
                time[index - 1] + (time[index] - time[index - 1]) * (target - v0) / (v1 - v0)
            }
        });
        (time_to_speed_metric(*mph), reached)
    }));
    let upshifts = &forward.upshift_times_s;
    metrics.push(("first_upshift_time_s".into(), upshifts.first().copied().unwrap_or(f64::NAN)));
    metrics.push(("second_upshift_time_s".into(), upshifts.get(1).copied().unwrap_or(f64::NAN)));
    metrics.push(("fuel_used_kg".into(), forward.fuel_kg));
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let speed_mph: Vec<f64> = speed.iter().map(|v| mph_from_mps(*v)).collect();
        let acceleration = run.history.series(|row| row.acceleration_x_mps2);
        let panels = [
            Panel { y_label: "speed (mph)", series: vec![Series { label: "vehicle speed", x: time, y: &speed_mph }] },
            Panel {
                y_label: "acceleration (m/s²)",
                series: vec![Series { label: "longitudinal acceleration", x: time, y: &acceleration }],
            },
        ];
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(run.history.to_history()?), figures))
}
