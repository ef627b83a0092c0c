//! The dynamic analyses of chapter 3: tire curves (Fig. 3.2) and the
//! model checks on the ERS and longitudinal models: coast-down, steady
//! cornering, energy balance, brake lock, stop-and-hold, the ISO 3888-1
//! double lane change and prescribed-torque maneuvers.

use std::path::Path;

use super::lane_change::{double_lane_change, PathChoice};
use super::{write_figure, Figure, FigureKind};
use crate::chassis::{StateIndex as S, VehicleModel, VehiclePlant, WheelCommand};
use crate::config::scenario::{load_label, AnalysisSpec, ReferencePathSpec, Scenario};
use crate::config::vehicle::VehicleSpec;
use crate::control::path::PathFollower;
use crate::control::speed_hold::SpeedHold;
use crate::control::steer::{SteerInput, SteerShape};
use crate::error::{Error, Result};
use crate::plot::{Panel, Series};
use crate::results::Recorder;
use crate::results::{History, Metrics};
use crate::sim::{run_dynamic, ChassisRecord, DynamicOptions, DynamicRun};
use crate::tire::{first_peak, longitudinal_set};
use crate::units::GRAVITY_MPS2;
use crate::vehicle::build;
use crate::vehicle::DrivenWheels;

pub(super) type Outcome = (Metrics, Option<History>, Vec<Figure>);

/// The plant of a scenario's vehicle.
pub(super) fn plant(vehicle: &VehicleSpec, model: VehicleModel) -> Result<VehiclePlant> {
    Ok(VehiclePlant::new(build::chassis(vehicle), build::tire(vehicle)?, model))
}

pub(super) fn options(scenario: &Scenario, vehicle: &VehicleSpec, duration_s: f64) -> DynamicOptions {
    DynamicOptions {
        method: scenario.spec.solver.method(),
        duration_s,
        control_period_s: vehicle.control.control_period_s,
        output_interval_s: scenario.spec.outputs.output_interval_s,
    }
}

pub(super) fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |max, value| max.max(value.abs()))
}

/// Metrics every dynamic run reports (`DYNAMIC_METRICS`).
pub(super) fn common_metrics(run: &DynamicRun) -> Metrics {
    let history = &run.history;
    let speed_x = &history.series(|row| row.speed_x_mps);
    let speed_y = &history.series(|row| row.speed_y_mps);
    let sideslip = speed_x
        .iter()
        .zip(speed_y)
        .filter(|(vx, _)| vx.abs() > 1.0)
        .map(|(vx, vy)| (vy / vx).atan().to_degrees())
        .fold(0.0, |max: f64, value| max.max(value.abs()));
    let min_slip = history.rows().iter().flat_map(ChassisRecord::slip_ratios).fold(f64::INFINITY, f64::min);
    vec![
        ("final_speed_mps".into(), run.final_state[S::SPEED_X]),
        ("max_yaw_rate_degps".into(), max_abs(&history.series(|row| row.yaw_rate_radps)).to_degrees()),
        ("max_lateral_acceleration_mps2".into(), max_abs(&history.series(|row| row.acceleration_y_mps2))),
        ("max_roll_angle_deg".into(), max_abs(&history.series(|row| row.roll_rad)).to_degrees()),
        ("max_sideslip_deg".into(), sideslip),
        ("min_slip_ratio".into(), min_slip),
        ("solver_steps_count".into(), run.statistics.accepted_steps as f64),
    ]
}

/// The front-left and rear-left slip ratios, for braking figures.
pub(super) struct SlipSeries {
    front_left: Vec<f64>,
    rear_left: Vec<f64>,
}

impl SlipSeries {
    pub(super) fn of(history: &Recorder<ChassisRecord>) -> Self {
        SlipSeries {
            front_left: history.series(|row| row.front_left_slip_ratio),
            rear_left: history.series(|row| row.rear_left_slip_ratio),
        }
    }

    /// Their panel against `time`.
    pub(super) fn panel<'a>(&'a self, time: &'a [f64]) -> Panel<'a> {
        Panel {
            y_label: "slip ratio (-)",
            series: vec![
                Series { label: "front left", x: time, y: &self.front_left },
                Series { label: "rear left", x: time, y: &self.rear_left },
            ],
        }
    }
}

pub(super) fn motion_figure(
    scenario: &Scenario,
    out_dir: &Path,
    history: &Recorder<ChassisRecord>,
    title: &str,
) -> Result<Figure> {
    let time = history.time_s();
    let yaw_degps = history.series(|row| row.yaw_rate_radps.to_degrees());
    let steer_deg = history.series(|row| row.steer_angle_rad.to_degrees());
    let roll_deg = history.series(|row| row.roll_rad.to_degrees());
    let speed = history.series(|row| row.speed_x_mps);
    let (longitudinal, lateral) =
        (history.series(|row| row.acceleration_x_mps2), history.series(|row| row.acceleration_y_mps2));
    write_figure(
        scenario,
        out_dir,
        "motion",
        title,
        FigureKind::TimeSeries(&[
            Panel { y_label: "speed (m/s)", series: vec![Series { label: "forward speed", x: time, y: &speed }] },
            Panel {
                y_label: "angle (deg), rate (deg/s)",
                series: vec![
                    Series { label: "road-wheel steer (deg)", x: time, y: &steer_deg },
                    Series { label: "yaw rate (deg/s)", x: time, y: &yaw_degps },
                    Series { label: "roll (deg)", x: time, y: &roll_deg },
                ],
            },
            Panel {
                y_label: "acceleration (m/s²)",
                series: vec![
                    Series { label: "longitudinal", x: time, y: &longitudinal },
                    Series { label: "lateral", x: time, y: &lateral },
                ],
            },
        ]),
    )
}

/// Wheels driven by the engine, for the speed-holding controller.
/// Road load to feed forward at `speed_mps`, N.
fn road_load_n(plant: &VehiclePlant, speed_mps: f64) -> f64 {
    let chassis = &plant.chassis;
    0.5 * chassis.air_density_kgpm3 * chassis.drag_area_m2 * speed_mps * speed_mps
        + plant.tire.rolling_resistance_coefficient * chassis.mass_kg * GRAVITY_MPS2
}

/// A driver that holds a speed and steers by `steer(time, state, plant)`.
pub(super) fn speed_holding_driver(
    vehicle: &VehicleSpec,
    target_speed_mps: f64,
    mut steer: impl FnMut(f64, &[f64], &VehiclePlant) -> f64,
) -> impl FnMut(f64, &[f64], &mut VehiclePlant) -> WheelCommand {
    let mut hold = SpeedHold::new(target_speed_mps);
    let driven = DrivenWheels::of_engine(vehicle);
    let period = vehicle.control.control_period_s;
    move |time, state, plant| {
        let speed = state[S::SPEED_X];
        let torque = hold.update(
            period,
            speed,
            road_load_n(plant, speed),
            plant.chassis.mass_kg,
            plant.chassis.rolling_radius_m,
        );
        WheelCommand {
            steer_angle_rad: steer(time, state, plant),
            drive_torque_nm: driven.split(torque),
            brake_torque_nm: [0.0; 4],
            driveline_inertia_kgm2: [0.0; 4],
        }
    }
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

/// Runs one of the dynamic analyses.
pub(super) fn run(scenario: &Scenario, vehicle: &VehicleSpec, out_dir: &Path) -> Result<Outcome> {
    match &scenario.spec.analysis {
        AnalysisSpec::TireCurves { loads_n, longitudinal_coefficients } => {
            tire_curves(scenario, vehicle, loads_n, longitudinal_coefficients.as_deref(), out_dir)
        }
        AnalysisSpec::CoastDown { model, initial_speed_mps, duration_s } => {
            coast_down(scenario, vehicle, (*model).into(), *initial_speed_mps, *duration_s, out_dir)
        }
        AnalysisSpec::SteadyCornering { speed_mps, steer_rate_radps, duration_s, fit_limit_mps2 } => {
            steady_cornering(scenario, vehicle, *speed_mps, *steer_rate_radps, *duration_s, *fit_limit_mps2, out_dir)
        }
        AnalysisSpec::EnergyBalance { initial_speed_mps, duration_s, steer } => {
            energy_balance(scenario, vehicle, *initial_speed_mps, *duration_s, steer, out_dir)
        }
        AnalysisSpec::BrakeLock { initial_speed_mps, brake_torque_nm, duration_s } => {
            braking(scenario, vehicle, *initial_speed_mps, *brake_torque_nm, *duration_s, false, out_dir)
        }
        AnalysisSpec::StopAndHold { initial_speed_mps, brake_torque_nm, duration_s } => {
            braking(scenario, vehicle, *initial_speed_mps, *brake_torque_nm, *duration_s, true, out_dir)
        }
        AnalysisSpec::DoubleLaneChange {
            speed_mps,
            min_lookahead_m,
            lookahead_time_s,
            feed_forward_preview_s,
            reference_path,
            path_margin_m,
        } => {
            let follower = PathFollower {
                min_lookahead_m: *min_lookahead_m,
                lookahead_time_s: *lookahead_time_s,
                max_steer_rad: 0.6,
                understeer_gradient_rad_per_mps2: 0.0,
                feed_forward_preview_s: *feed_forward_preview_s,
            };
            let path = match reference_path {
                ReferencePathSpec::Planned => PathChoice::Planned { margin_m: *path_margin_m },
                ReferencePathSpec::LaneCentres => PathChoice::LaneCentres,
            };
            double_lane_change(scenario, vehicle, *speed_mps, follower, path, out_dir)
        }
        AnalysisSpec::CycleForward { model } => super::forward_cycle::run(scenario, vehicle, (*model).into(), out_dir),
        AnalysisSpec::EvCycle { model } => super::ev_cycle::run(scenario, vehicle, (*model).into(), out_dir),
        AnalysisSpec::StoppingDistance { model, initial_speed_mps, duration_s, abs } => {
            super::stopping::run(scenario, vehicle, (*model).into(), *initial_speed_mps, *duration_s, *abs, out_dir)
        }
        AnalysisSpec::Acceleration { model, duration_s, speeds_mph } => {
            super::acceleration::run(scenario, vehicle, (*model).into(), *duration_s, speeds_mph, out_dir)
        }
        AnalysisSpec::VehicleDynamics { model, initial_speed_mps, duration_s, steer, torque } => {
            let mut plant = plant(vehicle, (*model).into())?;
            let initial = plant.initial_state(*initial_speed_mps);
            let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, *duration_s), |time, _, _| {
                let (drive_torque_nm, brake_torque_nm) =
                    torque.as_ref().map_or(([0.0; 4], [0.0; 4]), |schedule| schedule.at(time));
                WheelCommand {
                    steer_angle_rad: steer.angle_rad(time),
                    drive_torque_nm,
                    brake_torque_nm,
                    driveline_inertia_kgm2: [0.0; 4],
                }
            })?;
            let mut figures = Vec::new();
            if scenario.spec.outputs.figures {
                figures.push(motion_figure(scenario, out_dir, &run.history, &scenario.spec.title)?);
            }
            Ok((common_metrics(&run), Some(run.history.to_history()?), figures))
        }
        AnalysisSpec::CycleStatistics { .. }
        | AnalysisSpec::CycleKinematics { .. }
        | AnalysisSpec::EngineMap {}
        | AnalysisSpec::CycleFuel {}
        | AnalysisSpec::ElectricRange { .. } => Err(Error::Scenario {
            scenario: scenario.spec.experiment.clone(),
            message: format!("a {} analysis is not a dynamic analysis", scenario.spec.analysis.kind()),
        }),
    }
}

fn tire_curves(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    loads_n: &[f64],
    coefficients: Option<&str>,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut tire = build::tire(vehicle)?;
    if let Some(name) = coefficients {
        tire.longitudinal = longitudinal_set(name)
            .ok_or_else(|| Error::invalid("analysis.longitudinal_coefficients", name, "unknown coefficient set"))?;
    }
    let slips: Vec<f64> = (0..=200).map(|i| f64::from(i) * 0.5).collect();
    let angles: Vec<f64> = (0..=150).map(|i| f64::from(i) * 0.1).collect();
    let mut metrics = Metrics::new();
    let mut longitudinal_curves = Vec::new();
    let mut lateral_curves = Vec::new();
    for &load in loads_n {
        let label = load_label(load);
        let (slip_at_peak, peak) = first_peak(|slip| tire.pure_longitudinal_force_n(load, slip), 1.0);
        let (_, lateral_peak) = first_peak(|angle| -tire.pure_lateral_force_n(load, angle), 0.5);
        metrics.push((format!("peak_longitudinal_force_{label}_n"), peak));
        metrics.push((format!("slip_at_peak_{label}_percent"), slip_at_peak * 100.0));
        metrics.push((format!("peak_lateral_force_{label}_n"), lateral_peak));
        metrics.push((
            format!("cornering_stiffness_{label}_n_per_deg"),
            tire.cornering_stiffness_n_per_rad(load).to_radians(),
        ));
        longitudinal_curves.push((
            format!("Fz = {} kN", load / 1000.0),
            slips.iter().map(|s| tire.pure_longitudinal_force_n(load, s / 100.0)).collect::<Vec<f64>>(),
        ));
        lateral_curves.push((
            format!("Fz = {} kN", load / 1000.0),
            angles.iter().map(|a| -tire.pure_lateral_force_n(load, a.to_radians())).collect::<Vec<f64>>(),
        ));
    }
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let series: Vec<Series> = longitudinal_curves.iter().map(|(label, y)| Series { label, x: &slips, y }).collect();
        let title = "Longitudinal force against slip ratio (Magic Formula, Table A.2)";
        figures.push(write_figure(
            scenario,
            out_dir,
            "",
            title,
            FigureKind::Curves { x_label: "slip ratio (%)", y_label: "longitudinal force Fx (N)", curves: &series },
        )?);
        let series: Vec<Series> = lateral_curves.iter().map(|(label, y)| Series { label, x: &angles, y }).collect();
        let title = "Lateral force against slip angle (Bakker, Nyborg & Pacejka 1987)";
        figures.push(write_figure(
            scenario,
            out_dir,
            "lateral",
            title,
            FigureKind::Curves { x_label: "slip angle (deg)", y_label: "lateral force -Fy (N)", curves: &series },
        )?);
    }
    Ok((metrics, None, figures))
}

fn coast_down(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    model: VehicleModel,
    initial_speed_mps: f64,
    duration_s: f64,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut plant = plant(vehicle, model)?;
    let initial = plant.initial_state(initial_speed_mps);
    let run =
        run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), |_, _, _| WheelCommand::default())?;
    // m_e·dv/dt = −F₀ − c·v², with m_e = m + 4·I_w/r²:
    // v(t) = √(F₀/c)·tan(atan(v₀·√(c/F₀)) − t·√(F₀·c)/m_e).
    let chassis = &plant.chassis;
    let effective_mass = chassis.mass_kg + 4.0 * chassis.wheel_inertia_kgm2 / chassis.rolling_radius_m.powi(2);
    let rolling = plant.tire.rolling_resistance_coefficient * chassis.mass_kg * GRAVITY_MPS2;
    let drag = 0.5 * chassis.air_density_kgpm3 * chassis.drag_area_m2;
    let analytic = |time: f64| {
        (rolling / drag).sqrt()
            * ((initial_speed_mps * (drag / rolling).sqrt()).atan() - time * (rolling * drag).sqrt() / effective_mass)
                .tan()
    };
    let time = run.history.time_s();
    let speed = &run.history.series(|row| row.speed_x_mps);
    let expected: Vec<f64> = time.iter().map(|t| analytic(*t)).collect();
    let error = speed.iter().zip(&expected).map(|(v, e)| (v - e).abs() / e).fold(0.0, f64::max);
    let mut metrics = common_metrics(&run);
    metrics.push(("analytic_final_speed_mps".into(), analytic(duration_s)));
    metrics.push(("max_speed_error_fraction".into(), error));
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        figures.push(write_figure(
            scenario,
            out_dir,
            "",
            &scenario.spec.title,
            FigureKind::TimeSeries(&[Panel {
                y_label: "speed (m/s)",
                series: vec![
                    Series { label: "phevsim", x: time, y: speed },
                    Series { label: "analytic", x: time, y: &expected },
                ],
            }]),
        )?);
    }
    Ok((metrics, Some(run.history.to_history()?), figures))
}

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

fn steady_cornering(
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
        figures.push(write_figure(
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

fn energy_balance(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    initial_speed_mps: f64,
    duration_s: f64,
    steer: &SteerInput,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut plant = plant(vehicle, VehicleModel::Ers)?;
    // No drive, no aero, no rolling resistance: only the tires and the roll
    // dampers take energy out.
    plant.chassis.drag_area_m2 = 0.0;
    plant.tire.rolling_resistance_coefficient = 0.0;
    let initial = plant.initial_state(initial_speed_mps);
    let start = plant.mechanical_energy_j(&initial);
    let steer = *steer;
    let run = run_dynamic(&mut plant, initial, &options(scenario, vehicle, duration_s), |time, _, _| WheelCommand {
        steer_angle_rad: steer.angle_rad(time),
        ..WheelCommand::default()
    })?;
    let history = &run.history;
    let energy = &history.series(|row| row.mechanical_energy_j);
    let dissipated = &history.series(|row| row.dissipated_energy_j);
    let drift = energy.iter().zip(dissipated).map(|(e, d)| (e + d - start).abs() / start).fold(0.0, f64::max);
    let end = plant.mechanical_energy_j(&run.final_state);
    let lost = start - end;
    let removed = plant.dissipated_energy_j(&run.final_state);
    let mut metrics = common_metrics(&run);
    metrics.extend([
        ("mechanical_energy_lost_j".into(), lost),
        ("dissipated_energy_j".into(), removed),
        ("max_energy_drift_fraction".into(), drift),
        (
            "energy_balance_error_fraction".into(),
            if lost.abs() > 0.0 { (lost - removed).abs() / lost.abs() } else { removed.abs() },
        ),
    ]);
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = history.time_s();
        let lost_kj: Vec<f64> = energy.iter().map(|e| (start - e) / 1000.0).collect();
        let removed_kj: Vec<f64> = dissipated.iter().map(|d| d / 1000.0).collect();
        figures.push(write_figure(
            scenario,
            out_dir,
            "",
            &scenario.spec.title,
            FigureKind::TimeSeries(&[Panel {
                y_label: "energy (kJ)",
                series: vec![
                    Series { label: "kinetic + roll potential energy lost", x: time, y: &lost_kj },
                    Series { label: "tire slip + roll damper dissipation", x: time, y: &removed_kj },
                ],
            }]),
        )?);
    }
    Ok((metrics, Some(run.history.to_history()?), figures))
}

fn braking(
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
        figures.push(write_figure(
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
