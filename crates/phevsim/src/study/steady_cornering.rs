//! A slow ramp steer at constant speed: the understeer and roll gradients
//! against the linear bicycle model and the roll statics (model check).

use std::path::Path;

use super::common::{common_metrics, options, plant, speed_holding_driver, write_figure, FigureKind, Outcome};
use crate::chassis::{VehicleModel, VehiclePlant};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::control::steer::{SteerInput, SteerShape};
use crate::error::{Error, Result};
use crate::plot::Series;
use crate::sim::run_dynamic;
use crate::units::GRAVITY_MPS2;

/// The analysis's own metrics, after the dynamic ones.
pub(super) const METRICS: [&str; 6] = [
    "understeer_gradient_deg_per_g",
    "bicycle_understeer_gradient_deg_per_g",
    "understeer_gradient_ratio",
    "roll_gradient_deg_per_g",
    "roll_statics_gradient_deg_per_g",
    "roll_gradient_ratio",
];

/// The linear bicycle model's understeer gradient, rad per m/s²:
/// K = m/L·(b/C_f − a/C_r), with the axle cornering stiffnesses of the tire
/// at the static loads.
pub(super) fn bicycle_understeer_gradient(plant: &VehiclePlant) -> f64 {
    let chassis = &plant.chassis;
    let wheelbase = chassis.wheelbase_m();
    let weight = chassis.mass_kg * GRAVITY_MPS2;
    let front_tire_load = 0.5 * weight * chassis.cg_to_rear_axle_m / wheelbase;
    let rear_tire_load = 0.5 * weight * chassis.cg_to_front_axle_m / wheelbase;
    let front = 2.0 * plant.tire.cornering_stiffness_n_per_rad(front_tire_load);
    let rear = 2.0 * plant.tire.cornering_stiffness_n_per_rad(rear_tire_load);
    chassis.mass_kg / wheelbase * (chassis.cg_to_rear_axle_m / front - chassis.cg_to_front_axle_m / rear)
}

pub(super) fn steady_cornering(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    speed_mps: f64,
    steer_rate_radps: f64,
    duration_s: f64,
    fit_limit_mps2: f64,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut plant = plant(vehicle, VehicleModel::Ers)?;
    let ramp = SteerInput {
        shape: SteerShape::Ramp { rate_radps: steer_rate_radps },
        initial_delay_s: 2.0,
        active_s: duration_s,
        final_delay_s: 0.0,
    };
    let driver = speed_holding_driver(vehicle, speed_mps, move |time, _, _| ramp.angle_rad(time));
    let initial = plant.initial_state(speed_mps);
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), driver)?;
    let chassis = &plant.chassis;
    let wheelbase = chassis.wheelbase_m();
    let history = &run.history;
    let lateral = &history.series(|row| row.acceleration_y_mps2);
    let low = 0.1 * fit_limit_mps2;
    let in_fit = |ay: f64| (low..=fit_limit_mps2).contains(&ay);
    // δ − L·r/v_x against a_y: the slope is the understeer gradient.
    let understeer_points: Vec<(f64, f64)> = lateral
        .iter()
        .zip(&history.series(|row| row.steer_angle_rad))
        .zip(history.series(|row| row.yaw_rate_radps).iter().zip(&history.series(|row| row.speed_x_mps)))
        .filter(|((ay, _), _)| in_fit(**ay))
        .map(|((ay, steer), (yaw, vx))| (*ay, steer - wheelbase * yaw / vx))
        .collect();
    let roll_points: Vec<(f64, f64)> = lateral
        .iter()
        .zip(&history.series(|row| row.roll_rad))
        .filter(|(ay, _)| in_fit(**ay))
        .map(|(ay, roll)| (*ay, *roll))
        .collect();
    if understeer_points.len() < 10 {
        return Err(Error::Scenario {
            scenario: scenario.spec.experiment.clone(),
            message: format!(
                "only {} samples between {low} and {fit_limit_mps2} m/s²: steer longer or faster",
                understeer_points.len()
            ),
        });
    }
    let bicycle = bicycle_understeer_gradient(&plant);
    let understeer = slope(&understeer_points);
    let roll = slope(&roll_points);
    let statics = chassis.roll_gradient_rad_per_mps2();
    let per_g = |gradient: f64| gradient.to_degrees() * GRAVITY_MPS2;
    let mut metrics = common_metrics(&run);
    metrics.extend([
        ("understeer_gradient_deg_per_g".into(), per_g(understeer)),
        ("bicycle_understeer_gradient_deg_per_g".into(), per_g(bicycle)),
        ("understeer_gradient_ratio".into(), understeer / bicycle),
        ("roll_gradient_deg_per_g".into(), per_g(roll)),
        ("roll_statics_gradient_deg_per_g".into(), per_g(statics)),
        ("roll_gradient_ratio".into(), roll / statics),
    ]);
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let ay_g: Vec<f64> = lateral.iter().map(|ay| ay / GRAVITY_MPS2).collect();
        let steer_deg: Vec<f64> = history.series(|row| row.steer_angle_rad).iter().map(|d| d.to_degrees()).collect();
        let roll_deg: Vec<f64> = history.series(|row| row.roll_rad).iter().map(|d| d.to_degrees()).collect();
        let kinematic_deg = history.series(|row| (wheelbase * row.yaw_rate_radps / row.speed_x_mps).to_degrees());
        figures.extend(write_figure(
            scenario,
            out_dir,
            "",
            &scenario.spec.title,
            FigureKind::Curves {
                x_label: "lateral acceleration (g)",
                y_label: "angle (deg)",
                curves: &[
                    Series { label: "road-wheel steer", x: &ay_g, y: &steer_deg },
                    Series { label: "kinematic steer L/R", x: &ay_g, y: &kinematic_deg },
                    Series { label: "roll angle", x: &ay_g, y: &roll_deg },
                ],
            },
        )?);
    }
    Ok((metrics, Some(run.history.to_history()?), figures))
}

/// Least-squares slope of y against x.
fn slope(points: &[(f64, f64)]) -> f64 {
    let count = points.len() as f64;
    let (mean_x, mean_y) = points.iter().fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x / count, sy + y / count));
    let (covariance, variance) = points
        .iter()
        .fold((0.0, 0.0), |(c, v), (x, y)| (c + (x - mean_x) * (y - mean_y), v + (x - mean_x) * (x - mean_x)));
    covariance / variance
}
