//! Full-throttle acceleration from rest (thesis section 3.5.1, Table 3.3,
//! Fig. 3.4): the vehicle plant driven through the conventional driveline
//! at wide-open throttle, with the time to reach each speed and the
//! up-shift times.

use std::path::Path;

use super::dynamics::{common_metrics, options, plant, Outcome};
use super::{column, write_figure, FigureKind};
use crate::chassis::{StateIndex as S, VehicleModel, WheelCommand};
use crate::config::scenario::{acceleration_metric, Scenario};
use crate::config::vehicle::VehicleSpec;
use crate::plot::{Panel, Series};
use crate::sim::{run_dynamic, ConventionalDriveline, DrivenWheels};
use crate::units::{mph_from_mps, mps_from_mph};

pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    model: VehicleModel,
    duration_s: f64,
    speeds_mph: &[f64],
    out_dir: &Path,
) -> crate::error::Result<Outcome> {
    let mut plant = plant(vehicle, model)?;
    let initial = plant.initial_state(0.0);
    let driven = DrivenWheels::of(vehicle);
    let period = vehicle.control.control_period_s;
    let mut driveline = ConventionalDriveline::new(vehicle);
    // Up-shift times, kept apart from the plant's history.
    let mut upshifts: Vec<f64> = Vec::with_capacity(driveline.transmission.gear_count());
    let mut gear = driveline.state.shift.gear;
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), |time, state, _| {
        let output = driveline.tick(period, 1.0, driven.speed_radps(state), state[S::SPEED_X]);
        if driveline.state.shift.gear > gear && upshifts.len() < upshifts.capacity() {
            upshifts.push(time);
        }
        gear = driveline.state.shift.gear;
        WheelCommand {
            steer_angle_rad: 0.0,
            drive_torque_nm: driven.split(output.wheel_torque_nm),
            brake_torque_nm: [0.0; 4],
            driveline_inertia_kgm2: driven.split(output.reflected_inertia_kgm2),
        }
    })?;
    let time = column(&run.history, "time_s");
    let speed = column(&run.history, "speed_x_mps");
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
        (acceleration_metric(*mph), reached)
    }));
    metrics.push(("first_upshift_time_s".into(), upshifts.first().copied().unwrap_or(f64::NAN)));
    metrics.push(("second_upshift_time_s".into(), upshifts.get(1).copied().unwrap_or(f64::NAN)));
    metrics.push(("fuel_used_kg".into(), driveline.state.fuel_kg));
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let speed_mph: Vec<f64> = speed.iter().map(|v| mph_from_mps(*v)).collect();
        let panels = [
            Panel { y_label: "speed (mph)", series: vec![Series { label: "vehicle speed", x: time, y: &speed_mph }] },
            Panel {
                y_label: "acceleration (m/s²)",
                series: vec![Series {
                    label: "longitudinal acceleration",
                    x: time,
                    y: column(&run.history, "acceleration_x_mps2"),
                }],
            },
        ];
        figures.push(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(run.history), figures))
}
