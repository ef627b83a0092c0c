//! Directional stability with one axle locked (thesis section 6.2.1,
//! Fig. 6.9): from `initial_speed_mps` on the 8-DOF model, the brakes
//! lock one axle with `lock_torque_nm` at each of its wheels and leave the
//! other free, while a steer pulse of `steer_pulse_rad` for
//! `steer_pulse_s` disturbs the car. Run once with the front locked and
//! once with the rear. With the rear locked first the yaw rate diverges
//! and the car turns round; with the front locked it stays straight. The
//! road's adhesion is the spec's `tires.road_friction_scale`.

use std::path::Path;

use super::common::{options, plant, write_figure, FigureKind, Outcome};
use crate::chassis::{VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::results::Metrics;
use crate::sim::run_dynamic;

pub(super) const METRICS: [&str; 8] = [
    "front_lock_max_yaw_rate_degps",
    "front_lock_final_yaw_rate_degps",
    "front_lock_final_heading_deg",
    "rear_lock_max_yaw_rate_degps",
    "rear_lock_final_yaw_rate_degps",
    "rear_lock_final_heading_deg",
    "rear_lock_turns_round_flag",
    "front_lock_stays_straight_flag",
];

/// The maneuver.
pub(super) struct Lock {
    pub initial_speed_mps: f64,
    pub lock_torque_nm: f64,
    pub steer_pulse_rad: f64,
    pub steer_pulse_s: f64,
    pub duration_s: f64,
}

pub(super) fn run(scenario: &Scenario, spec: &VehicleSpec, lock: &Lock, out_dir: &Path) -> Result<Outcome> {
    let mut metrics: Metrics = Vec::new();
    let mut traces = Vec::new();
    for (axle, torques) in [
        ("front", [lock.lock_torque_nm, lock.lock_torque_nm, 0.0, 0.0]),
        ("rear", [0.0, 0.0, lock.lock_torque_nm, lock.lock_torque_nm]),
    ] {
        let mut plant = plant(spec, VehicleModel::Ers)?;
        let initial = plant.initial_state(lock.initial_speed_mps);
        let (pulse, pulse_s) = (lock.steer_pulse_rad, lock.steer_pulse_s);
        let run =
            run_dynamic(&mut plant, initial, &options(scenario, spec, lock.duration_s), |time, _, _| WheelCommand {
                steer_angle_rad: if time < pulse_s { pulse } else { 0.0 },
                brake_torque_nm: torques,
                ..WheelCommand::default()
            })?;
        let history = &run.history;
        let yaw: Vec<f64> = history.series(|row| row.yaw_rate_radps.to_degrees());
        let heading: Vec<f64> = history.series(|row| row.heading_rad.to_degrees());
        let last = |series: &[f64]| series.last().copied().unwrap_or(0.0).abs();
        metrics.extend([
            (format!("{axle}_lock_max_yaw_rate_degps"), yaw.iter().fold(0.0, |worst: f64, r| worst.max(r.abs()))),
            (format!("{axle}_lock_final_yaw_rate_degps"), last(&yaw)),
            (format!("{axle}_lock_final_heading_deg"), last(&heading)),
        ]);
        traces.push((history.time_s().to_vec(), yaw, heading));
    }
    let value = |name: &str| metrics.iter().find(|(made, _)| made == name).map_or(f64::NAN, |(_, v)| *v);
    let turns_round = value("rear_lock_final_heading_deg") > 90.0;
    // Straight: under 5 deg of heading and the pulse's yaw died away.
    let straight = value("front_lock_final_heading_deg") < 5.0 && value("front_lock_final_yaw_rate_degps") < 1.0;
    metrics.push(("rear_lock_turns_round_flag".into(), f64::from(u8::from(turns_round))));
    metrics.push(("front_lock_stays_straight_flag".into(), f64::from(u8::from(straight))));
    let mut figures = Vec::new();
    if let (true, [(front_time, front_yaw, front_heading), (rear_time, rear_yaw, rear_heading)]) =
        (scenario.spec.outputs.figures, &traces[..])
    {
        let panels = [
            Panel {
                y_label: "yaw rate (deg/s)",
                series: vec![
                    Series { label: "front wheels locked", x: front_time, y: front_yaw },
                    Series { label: "rear wheels locked", x: rear_time, y: rear_yaw },
                ],
            },
            Panel {
                y_label: "heading (deg)",
                series: vec![
                    Series { label: "front wheels locked", x: front_time, y: front_heading },
                    Series { label: "rear wheels locked", x: rear_time, y: rear_heading },
                ],
            },
        ];
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, None, figures))
}
