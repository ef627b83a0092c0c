//! A full-pedal stop (thesis section 3.5.2, Table 3.4, Fig. 3.5): the
//! driver asks for the brakes' full line pressure at t = 0; the pressure
//! follows through its lag (brakes), the ABS modulates it per wheel
//! (control::abs), and the plant brakes to rest. The driveline is declutched.

use std::path::Path;

use super::dynamics::{common_metrics, options, plant, slip_panel, Outcome};
use super::{column, write_figure, FigureKind};
use crate::chassis::{StateIndex as S, VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::plot::{Panel, Series};
use crate::sim::{run_dynamic, BrakeSystem};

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
    let mut plant = plant(vehicle, model)?;
    let initial = plant.initial_state(initial_speed_mps);
    let mut brakes = BrakeSystem::new(vehicle);
    if let Some(enabled) = abs_override {
        brakes.abs.enabled = enabled;
    }
    let period = vehicle.control.control_period_s;
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), |_, state, _| {
        let slip = [0, 1, 2, 3].map(|wheel| state[S::SLIP_RATIO + wheel]);
        WheelCommand { brake_torque_nm: brakes.tick(period, 1.0, &slip, state[S::SPEED_X]), ..WheelCommand::default() }
    })?;
    let history = &run.history;
    let (time, speed, position) =
        (column(history, "time_s"), column(history, "speed_x_mps"), column(history, "position_x_m"));
    let stop = speed.iter().position(|v| *v < AT_REST_MPS);
    let (stopping_time, stopping_distance) =
        stop.map_or((f64::NAN, f64::NAN), |index| (time[index] - time[0], position[index] - position[0]));
    let mut metrics = common_metrics(&run);
    metrics.extend([
        ("stopping_distance_m".into(), stopping_distance),
        ("stopping_time_s".into(), stopping_time),
        ("mean_deceleration_mps2".into(), initial_speed_mps * initial_speed_mps / (2.0 * stopping_distance)),
        ("abs_releases_count".into(), f64::from(brakes.releases_count)),
    ]);
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let panels = [
            Panel { y_label: "distance (m)", series: vec![Series { label: "position", x: time, y: position }] },
            Panel {
                y_label: "acceleration (m/s²)",
                series: vec![Series { label: "longitudinal", x: time, y: column(history, "acceleration_x_mps2") }],
            },
            slip_panel(history),
        ];
        figures.push(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(run.history), figures))
}
