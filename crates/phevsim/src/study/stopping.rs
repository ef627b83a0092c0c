//! A full-pedal stop (thesis section 3.5.2, Table 3.4, Fig. 3.5): the
//! driver asks for the brakes' full line pressure at t = 0; the pressure
//! follows through its lag (brakes), the ABS modulates it per wheel
//! (control::abs), and the plant brakes to rest. The driveline is declutched.

use std::path::Path;

use super::common::{common_metrics, options, Outcome, SlipSeries};
use super::common::{write_figure, FigureKind};
use crate::chassis::VehicleModel;
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::plot::{Panel, Series};
use crate::sim::{run_forward, HeldPedal};
use crate::vehicle::Vehicle;

/// The analysis's own metrics, after the dynamic ones.
pub(super) const METRICS: [&str; 4] =
    ["stopping_distance_m", "stopping_time_s", "mean_deceleration_mps2", "abs_releases_count"];

/// Speed below which the car counts as stopped, m/s.
const AT_REST_MPS: f64 = 0.05;

pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    model: VehicleModel,
    initial_speed_mps: f64,
    duration_s: f64,
    abs_override: Option<bool>,
    out_dir: &Path,
) -> crate::error::Result<Outcome> {
    let mut built = Vehicle::from_spec(vehicle)?;
    if let Some(enabled) = abs_override {
        built.abs.enabled = enabled;
    }
    // The selector in neutral: the driveline is declutched.
    let mut driver = HeldPedal { pedal_fraction: -1.0, neutral: true };
    let options = options(scenario, vehicle, duration_s);
    let forward = run_forward(&built, &mut driver, model, &options, initial_speed_mps, None)?;
    let run = forward.run;
    let history = &run.history;
    let (time, speed, position) =
        (history.time_s(), &history.series(|row| row.speed_x_mps), &history.series(|row| row.position_x_m));
    let stop = speed.iter().position(|v| *v < AT_REST_MPS);
    let (stopping_time, stopping_distance) =
        stop.map_or((f64::NAN, f64::NAN), |index| (time[index] - time[0], position[index] - position[0]));
    let mut metrics = common_metrics(&run);
    metrics.extend([
        ("stopping_distance_m".into(), stopping_distance),
        ("stopping_time_s".into(), stopping_time),
        ("mean_deceleration_mps2".into(), initial_speed_mps * initial_speed_mps / (2.0 * stopping_distance)),
        ("abs_releases_count".into(), f64::from(forward.abs_releases_count)),
    ]);
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let slips = SlipSeries::of(history);
        let acceleration = history.series(|row| row.acceleration_x_mps2);
        let panels = [
            Panel { y_label: "distance (m)", series: vec![Series { label: "position", x: time, y: position }] },
            Panel {
                y_label: "acceleration (m/s²)",
                series: vec![Series { label: "longitudinal", x: time, y: &acceleration }],
            },
            slips.panel(time),
        ];
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(run.history.to_history()?), figures))
}
