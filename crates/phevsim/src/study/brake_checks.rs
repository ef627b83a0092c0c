//! A brake-torque step beyond the friction limit (brake lock), and braking
//! to rest then holding (stop and hold): model checks.

use std::path::Path;

use super::common::{common_metrics, max_abs, options, plant, write_figure, FigureKind, Outcome, SlipSeries};
use crate::chassis::{VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::sim::run_dynamic;

/// The brake-lock check's own metrics, after the dynamic ones.
pub(super) const LOCK_METRICS: [&str; 2] = ["stopping_time_s", "stopping_distance_m"];
/// The stop-and-hold check's.
pub(super) const HOLD_METRICS: [&str; 3] = ["stopping_time_s", "max_speed_at_rest_mps", "drift_at_rest_m"];

pub(super) fn braking(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    initial_speed_mps: f64,
    brake_torque_nm: f64,
    duration_s: f64,
    hold: bool,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut plant = plant(vehicle, VehicleModel::Ers)?;
    const BRAKE_START_S: f64 = 0.5;
    let initial = plant.initial_state(initial_speed_mps);
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), |time, _, _| WheelCommand {
        brake_torque_nm: [if time >= BRAKE_START_S { brake_torque_nm } else { 0.0 }; 4],
        ..WheelCommand::default()
    })?;
    let history = &run.history;
    let time = history.time_s();
    let speed = &history.series(|row| row.speed_x_mps);
    let position = &history.series(|row| row.position_x_m);
    const AT_REST_MPS: f64 = 0.01;
    let stop = speed.iter().position(|v| v.abs() < AT_REST_MPS);
    let (stopping_time, stopping_distance) = stop.map_or((f64::NAN, f64::NAN), |index| {
        let start = time.iter().position(|t| *t >= BRAKE_START_S).unwrap_or(0);
        (time[index] - BRAKE_START_S, position[index] - position[start])
    });
    let mut metrics = common_metrics(&run);
    metrics.push(("stopping_time_s".into(), stopping_time));
    if hold {
        // After the stop has settled (2 s), the car must stay put.
        let settled = stop.and_then(|index| time.iter().position(|t| *t >= time[index] + 2.0));
        let (max_speed, drift) = settled.map_or((f64::NAN, f64::NAN), |from| {
            (max_abs(&speed[from..]), (position[position.len() - 1] - position[from]).abs())
        });
        metrics.push(("max_speed_at_rest_mps".into(), max_speed));
        metrics.push(("drift_at_rest_m".into(), drift));
    } else {
        metrics.push(("stopping_distance_m".into(), stopping_distance));
    }
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let radius = plant.chassis.rolling_radius_m;
        let wheel_front = history.series(|row| row.front_left_wheel_speed_radps * radius);
        let wheel_rear = history.series(|row| row.rear_left_wheel_speed_radps * radius);
        let slips = SlipSeries::of(history);
        figures.extend(write_figure(
            scenario,
            out_dir,
            "",
            &scenario.spec.title,
            FigureKind::TimeSeries(&[
                Panel {
                    y_label: "speed (m/s)",
                    series: vec![
                        Series { label: "vehicle", x: time, y: speed },
                        Series { label: "front-left wheel ω·r", x: time, y: &wheel_front },
                        Series { label: "rear-left wheel ω·r", x: time, y: &wheel_rear },
                    ],
                },
                slips.panel(time),
            ]),
        )?);
    }
    Ok((metrics, Some(run.history.to_history()?), figures))
}
