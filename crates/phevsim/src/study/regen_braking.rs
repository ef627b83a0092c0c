//! Braking with and without regeneration (thesis section 6.2.3, Figs.
//! 6.12–6.15), and the emergency maneuvers the abstract promises: from
//! `initial_speed_mps` the driver holds a brake pedal that would decelerate
//! the car at `deceleration_g` through the friction brakes alone, after
//! `brake_delay_s` (with the steer input's turn, braking in a turn). Three
//! runs, one per regenerative-braking strategy (control::regen): friction
//! only, the hybrid brake of Fig. 6.11 and motor only (Fig. 6.15).
//!
//! The stored energy starts at `[initial]`'s SOCs (both full by default,
//! where neither source can take a charge).
//!
//! Reported per strategy: the stopping distance (from the brake's onset),
//! the share of the braking work at the wheels the motor took, the energy
//! put into storage over the kinetic energy at the onset, the peak yaw rate
//! and sideslip, and whether a rear wheel locked (slip below −0.15) before
//! any front one.

use std::path::Path;

use super::common::{options, write_figure, FigureKind, Outcome};
use super::ev_cycle::stored_energy_out_j;
use crate::chassis::VehicleModel;
use crate::config::scenario::Scenario;
use crate::config::vehicle::{RegenStrategy, VehicleSpec};
use crate::control::steer::SteerInput;
use crate::error::{Error, Result};
use crate::plot::{Panel, Series};
use crate::results::Metrics;
use crate::sim::{run_forward, Driver, DriverCommand, ForwardRun, Observation};
use crate::units::GRAVITY_MPS2;
use crate::vehicle::Vehicle;

/// The strategies compared, with the suffix of their metrics.
const STRATEGIES: [(RegenStrategy, &str); 3] = [
    (RegenStrategy::Off, "friction_only"),
    (RegenStrategy::Hybrid, "hybrid"),
    (RegenStrategy::MotorOnly, "motor_only"),
];

const PER_STRATEGY: [&str; 6] = [
    "stopping_distance_{}_m",
    "regenerated_braking_fraction_{}",
    "stored_energy_fraction_{}",
    "peak_yaw_rate_{}_radps",
    "peak_sideslip_{}_rad",
    "rear_locked_first_{}_flag",
];

/// A wheel slipping below this counts as locked.
const LOCKED_SLIP: f64 = -0.15;
/// Speed below which the car counts as stopped, m/s.
const AT_REST_MPS: f64 = 0.05;

/// The metrics of the regen-braking analysis.
pub(super) fn metrics() -> Vec<String> {
    STRATEGIES
        .iter()
        .flat_map(|(_, suffix)| PER_STRATEGY.iter().map(move |pattern| pattern.replace("{}", suffix)))
        .chain(["stopping_distance_hybrid_to_friction_ratio".to_string()])
        .collect()
}

/// A held brake pedal after a delay, with an open-loop steer.
struct BrakingDriver {
    pedal_fraction: f64,
    brake_delay_s: f64,
    steer: SteerInput,
}

impl Driver for BrakingDriver {
    fn tick(&mut self, _period_s: f64, observation: &Observation<'_>) -> DriverCommand {
        let braking = observation.time_s >= self.brake_delay_s;
        DriverCommand {
            pedal_fraction: if braking { -self.pedal_fraction } else { 0.0 },
            steer_angle_rad: self.steer.angle_rad(observation.time_s),
            neutral: false,
        }
    }
}

/// The maneuver.
pub(super) struct Maneuver<'a> {
    pub model: VehicleModel,
    pub initial_speed_mps: f64,
    pub deceleration_g: f64,
    pub duration_s: f64,
    pub brake_delay_s: f64,
    pub steer: &'a SteerInput,
}

pub(super) fn run(scenario: &Scenario, spec: &VehicleSpec, maneuver: &Maneuver<'_>, out_dir: &Path) -> Result<Outcome> {
    if spec.motor.is_none() || spec.control.regen.is_none() {
        return Err(Error::invalid(
            "analysis.kind",
            "\"regen-braking\"",
            format!("vehicle {}: regen-braking needs a motor and [control.regen]", spec.name),
        ));
    }
    let options = options(scenario, spec, maneuver.duration_s);
    let mut metrics: Metrics = Vec::new();
    let mut runs = Vec::new();
    let mut distances_m = Vec::with_capacity(STRATEGIES.len());
    for (strategy, suffix) in STRATEGIES {
        let mut variant = spec.clone();
        if let Some(regen) = variant.control.regen.as_mut() {
            regen.strategy = strategy;
        }
        let vehicle = Vehicle::from_spec(&variant)?;
        let full_brake_nm = vehicle.brakes.full_torque_nm();
        let asked_n = maneuver.deceleration_g * vehicle.chassis.mass_kg * GRAVITY_MPS2;
        let pedal = (asked_n * vehicle.chassis.rolling_radius_m / full_brake_nm).clamp(0.0, 1.0);
        let mut driver =
            BrakingDriver { pedal_fraction: pedal, brake_delay_s: maneuver.brake_delay_s, steer: *maneuver.steer };
        let bus = vehicle.powertrain.bus().ok_or_else(|| {
            Error::invalid("analysis.kind", "\"regen-braking\"", format!("vehicle {}: no battery", spec.name))
        })?;
        let charge = super::common::initial_charge(scenario, bus);
        let run =
            run_forward(&vehicle, &mut driver, maneuver.model, &options, maneuver.initial_speed_mps, Some(charge))?;
        let (strategy, distance_m) = strategy_metrics(&vehicle, &run, maneuver.brake_delay_s, suffix);
        metrics.extend(strategy);
        distances_m.push(distance_m);
        runs.push((suffix, run));
    }
    // STRATEGIES: friction only first, the hybrid brake second.
    metrics.push(("stopping_distance_hybrid_to_friction_ratio".into(), distances_m[1] / distances_m[0]));
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let speeds: Vec<(&str, &[f64], Vec<f64>)> = runs
            .iter()
            .map(|(suffix, run)| (*suffix, run.run.history.time_s(), run.run.history.series(|row| row.speed_x_mps)))
            .collect();
        let socs: Vec<(&str, &[f64], Vec<f64>)> = runs
            .iter()
            .map(|(suffix, run)| (*suffix, run.powertrain.time_s(), run.powertrain.series(|row| row.battery_soc)))
            .collect();
        let yaw: Vec<(&str, &[f64], Vec<f64>)> = runs
            .iter()
            .map(|(suffix, run)| (*suffix, run.run.history.time_s(), run.run.history.series(|row| row.yaw_rate_radps)))
            .collect();
        let panels = [
            Panel { y_label: "speed (m/s)", series: as_series(&speeds) },
            Panel { y_label: "battery SOC (-)", series: as_series(&socs) },
            Panel { y_label: "yaw rate (rad/s)", series: as_series(&yaw) },
        ];
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    let history = runs.into_iter().find(|(suffix, _)| *suffix == "hybrid").map(|(_, run)| run.run.history);
    Ok((metrics, history.map(|history| history.to_history()).transpose()?, figures))
}

/// One labelled series per strategy.
fn as_series<'a>(data: &'a [(&'a str, &'a [f64], Vec<f64>)]) -> Vec<Series<'a>> {
    data.iter().map(|(label, x, y)| Series { label, x, y }).collect()
}

/// One strategy's metrics, and its stopping distance, m.
fn strategy_metrics(vehicle: &Vehicle, run: &ForwardRun, brake_delay_s: f64, suffix: &str) -> (Metrics, f64) {
    let history = &run.run.history;
    let (time, rows) = (history.time_s(), history.rows());
    let onset = time.iter().position(|t| *t >= brake_delay_s).unwrap_or(0);
    let stop = (onset..rows.len()).find(|index| rows[*index].speed_x_mps < AT_REST_MPS);
    let distance = stop.map_or(f64::NAN, |index| {
        let (start, end) = (&rows[onset], &rows[index]);
        ((end.position_x_m - start.position_x_m).powi(2) + (end.position_y_m - start.position_y_m).powi(2)).sqrt()
    });
    let braking_j = run.regenerative_brake_energy_j + run.friction_brake_energy_j;
    let speed = rows[onset].speed_x_mps;
    let kinetic_j = 0.5 * vehicle.chassis.mass_kg * speed * speed;
    let stored_j = run.electrical.as_ref().map_or(0.0, |electrical| -stored_energy_out_j(vehicle, electrical));
    let first_lock = |wheels: [fn(&crate::sim::ChassisRecord) -> f64; 2]| {
        rows.iter().position(|row| wheels.iter().any(|slip| slip(row) < LOCKED_SLIP))
    };
    let front = first_lock([|row| row.front_left_slip_ratio, |row| row.front_right_slip_ratio]);
    let rear = first_lock([|row| row.rear_left_slip_ratio, |row| row.rear_right_slip_ratio]);
    let rear_first = match (front, rear) {
        (_, None) => false,
        (None, Some(_)) => true,
        (Some(front), Some(rear)) => rear < front,
    };
    let peak =
        |value: fn(&crate::sim::ChassisRecord) -> f64| rows.iter().fold(0.0_f64, |top, row| top.max(value(row).abs()));
    let metrics = vec![
        (format!("stopping_distance_{suffix}_m"), distance),
        (
            format!("regenerated_braking_fraction_{suffix}"),
            if braking_j > 0.0 { run.regenerative_brake_energy_j / braking_j } else { 0.0 },
        ),
        (format!("stored_energy_fraction_{suffix}"), stored_j / kinetic_j),
        (format!("peak_yaw_rate_{suffix}_radps"), peak(|row| row.yaw_rate_radps)),
        (format!("peak_sideslip_{suffix}_rad"), peak(|row| row.speed_y_mps.atan2(row.speed_x_mps.abs().max(0.5)))),
        (format!("rear_locked_first_{suffix}_flag"), f64::from(u8::from(rear_first))),
    ];
    (metrics, distance)
}
