//! Running scenarios: one with [`run_scenario`], or all of the thesis's
//! with [`reproduce`]. A run writes, into its output folder, `summary.json`
//! (the metrics), `timeseries.csv` (the history) and its figures, each file
//! whole.

mod acceleration;
mod battery_tables;
mod brake_checks;
mod brake_distribution;
mod brake_stability;
mod coast_down;
mod common;
mod cycle_fuel;
mod cycle_kinematics;
mod cycle_statistics;
mod drive;
mod electric_range;
mod energy_balance;
mod engine_map;
mod engine_on_off;
mod ev_cycle;
mod forward_cycle;
mod ftp;
mod fuel_sensitivity;
mod hybrid_cycle;
mod hybrid_soc_sweep;
mod lane_change;
mod motor_map;
mod pps_step;
mod regen_braking;
mod report;
mod reproduce;
mod steady_cornering;
mod stopping;
mod sweep;
#[cfg(feature = "parquet")]
mod sweep_parquet;
mod tire_curves;
mod validation;
mod vehicle_dynamics;

use std::path::Path;

use serde::Serialize;

pub use common::Figure;
pub use drive::{drive, drive_with_fixed_step, write_drive_outputs, DriveOutcome, DriveRun, RunMode};
pub use reproduce::{reproduce, ReproduceOptions, ReproduceOutcome, ScenarioFailure};
pub use sweep::{run_designs, run_sweep, write_sweep_csv, FailureKind, RunFailure, SweepRow, SweepRuns};
#[cfg(feature = "parquet")]
pub use sweep_parquet::write_sweep_parquet;
pub use validation::{Tolerance, ValidationRow};

use common::Outcome;

use crate::config::scenario::{AnalysisSpec, Scenario, SolverSpec};
use crate::config::vehicle::{HybridMode, VehicleSpec};
use crate::error::{Error, Result};
use crate::results::{write_json, History, Metrics};

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub metrics: Metrics,
    pub figures: Vec<Figure>,
    pub history: Option<History>,
    /// One row per metric, with the scenario's references beside it.
    pub rows: Vec<ValidationRow>,
}

/// The metrics an analysis declares, from the module that produces them.
pub fn declared_metrics(analysis: &AnalysisSpec) -> Vec<String> {
    let dynamic = common::dynamic_metrics_and;
    match analysis {
        AnalysisSpec::CycleStatistics { .. } => cycle_statistics::metrics(),
        AnalysisSpec::CycleKinematics { signal } => {
            cycle_kinematics::metric_names(*signal).iter().map(|name| name.to_string()).collect()
        }
        AnalysisSpec::EngineMap {} => engine_map::METRICS.map(String::from).to_vec(),
        AnalysisSpec::BatteryTables {} => battery_tables::METRICS.map(String::from).to_vec(),
        AnalysisSpec::MotorMap {} => motor_map::METRICS.map(String::from).to_vec(),
        AnalysisSpec::CycleFuel { ftp_cold_start } => {
            let cold_start: &[&str] = if ftp_cold_start.is_some() { &ftp::METRICS } else { &[] };
            cycle_fuel::METRICS.iter().chain(cold_start).map(|name| name.to_string()).collect()
        }
        AnalysisSpec::ElectricRange { .. } => electric_range::METRICS.map(String::from).to_vec(),
        AnalysisSpec::EvCycle { .. } => ev_cycle::METRICS.map(String::from).to_vec(),
        AnalysisSpec::HybridCycle { model, compare_vehicle, compare_battery_alone } => {
            hybrid_cycle::metrics(model.is_some(), compare_vehicle.is_some(), *compare_battery_alone)
        }
        AnalysisSpec::RegenBraking { .. } => regen_braking::metrics(),
        AnalysisSpec::PpsStep { .. } => pps_step::metrics(),
        AnalysisSpec::BrakeDistribution { .. } => brake_distribution::METRICS.map(String::from).to_vec(),
        AnalysisSpec::BrakeStability { .. } => brake_stability::METRICS.map(String::from).to_vec(),
        AnalysisSpec::FuelSensitivity { .. } => fuel_sensitivity::METRICS.map(String::from).to_vec(),
        AnalysisSpec::HybridSocSweep { battery_socs } => hybrid_soc_sweep::metrics(battery_socs),
        AnalysisSpec::EngineOnOff { .. } => engine_on_off::METRICS.map(String::from).to_vec(),
        AnalysisSpec::TireCurves { loads_n, .. } => tire_curves::metrics(loads_n),
        AnalysisSpec::CoastDown { .. } => dynamic(&coast_down::METRICS),
        AnalysisSpec::SteadyCornering { .. } => dynamic(&steady_cornering::METRICS),
        AnalysisSpec::EnergyBalance { .. } => dynamic(&energy_balance::METRICS),
        AnalysisSpec::BrakeLock { .. } => dynamic(&brake_checks::LOCK_METRICS),
        AnalysisSpec::StopAndHold { .. } => dynamic(&brake_checks::HOLD_METRICS),
        AnalysisSpec::DoubleLaneChange { .. } => dynamic(&lane_change::METRICS),
        AnalysisSpec::CycleForward { label_factor, ftp_cold_start, .. } => {
            forward_cycle::metrics(label_factor.is_some(), ftp_cold_start.is_some())
        }
        AnalysisSpec::StoppingDistance { .. } => dynamic(&stopping::METRICS),
        AnalysisSpec::Acceleration { speeds_mph, .. } => acceleration::metrics(speeds_mph),
        AnalysisSpec::VehicleDynamics { .. } => dynamic(&[]),
    }
}

/// Every `[thesis]`, `[empirical]` and `[analytic]` reference must name a
/// metric the analysis declares.
pub fn check_references(scenario: &Scenario) -> Result<()> {
    let spec = &scenario.spec;
    let known = declared_metrics(&spec.analysis);
    let tables = [
        ("thesis", spec.thesis.iter().map(|(name, reference)| (name, reference.value)).collect::<Vec<_>>()),
        ("empirical", spec.empirical.iter().map(|(name, reference)| (name, reference.value)).collect()),
        ("analytic", spec.analytic.iter().map(|(name, reference)| (name, reference.value)).collect()),
    ];
    for (table, references) in tables {
        if let Some((name, value)) = references.into_iter().find(|(name, _)| !known.contains(name)) {
            let rule = format!("is not a metric of {} (known: {})", spec.analysis.kind(), known.join(", "));
            return Err(Error::invalid(format!("{table}.{name}"), value, rule).in_file(&scenario.path));
        }
    }
    Ok(())
}

/// A produced metric set must be the declared one, name for name.
fn check_produced(scenario: &Scenario, declared: &[String], produced: &Metrics) -> Result<()> {
    let undeclared: Vec<&str> = produced
        .iter()
        .map(|(name, _)| name.as_str())
        .filter(|name| !declared.iter().any(|known| known == name))
        .collect();
    let missing: Vec<&str> =
        declared.iter().map(String::as_str).filter(|name| !produced.iter().any(|(made, _)| made == name)).collect();
    if undeclared.is_empty() && missing.is_empty() {
        return Ok(());
    }
    Err(Error::Scenario {
        scenario: scenario.spec.experiment.clone(),
        message: format!(
            "the {} analysis produced undeclared metrics [{}] and left declared ones unproduced [{}]",
            scenario.spec.analysis.kind(),
            undeclared.join(", "),
            missing.join(", ")
        ),
    })
}

/// The one dispatcher: each analysis kind to the module that runs it.
fn run_analysis(scenario: &Scenario, vehicle: &VehicleSpec, out_dir: &Path) -> Result<Outcome> {
    match &scenario.spec.analysis {
        AnalysisSpec::CycleStatistics { convention } => {
            cycle_statistics::run(scenario, vehicle, (*convention).into(), out_dir)
        }
        AnalysisSpec::CycleKinematics { signal } => cycle_kinematics::run(scenario, vehicle, *signal, out_dir),
        AnalysisSpec::EngineMap {} => engine_map::run(scenario, vehicle, out_dir),
        AnalysisSpec::BatteryTables {} => battery_tables::run(scenario, vehicle, out_dir),
        AnalysisSpec::MotorMap {} => motor_map::run(scenario, vehicle, out_dir),
        AnalysisSpec::CycleFuel { ftp_cold_start } => {
            cycle_fuel::run(scenario, vehicle, ftp_cold_start.as_ref(), out_dir)
        }
        AnalysisSpec::RegenBraking { model, initial_speed_mps, deceleration_g, duration_s, brake_delay_s, steer } => {
            let maneuver = regen_braking::Maneuver {
                model: (*model).into(),
                initial_speed_mps: *initial_speed_mps,
                deceleration_g: *deceleration_g,
                duration_s: *duration_s,
                brake_delay_s: *brake_delay_s,
                steer,
            };
            regen_braking::run(scenario, vehicle, &maneuver, out_dir)
        }
        AnalysisSpec::PpsStep { speed_mps, load_power_w, duration_s } => {
            let step = pps_step::Step { speed_mps: *speed_mps, load_power_w: *load_power_w, duration_s: *duration_s };
            pps_step::run(scenario, vehicle, &step, out_dir)
        }
        AnalysisSpec::BrakeDistribution { adhesions } => brake_distribution::run(scenario, vehicle, adhesions, out_dir),
        AnalysisSpec::BrakeStability {
            initial_speed_mps,
            lock_torque_nm,
            steer_pulse_rad,
            steer_pulse_s,
            duration_s,
        } => {
            let lock = brake_stability::Lock {
                initial_speed_mps: *initial_speed_mps,
                lock_torque_nm: *lock_torque_nm,
                steer_pulse_rad: *steer_pulse_rad,
                steer_pulse_s: *steer_pulse_s,
                duration_s: *duration_s,
            };
            brake_stability::run(scenario, vehicle, &lock, out_dir)
        }
        AnalysisSpec::FuelSensitivity { sweep, throttle_fractions, speeds_mps } => {
            fuel_sensitivity::run(scenario, vehicle, *sweep, (throttle_fractions, speeds_mps), out_dir)
        }
        AnalysisSpec::HybridSocSweep { battery_socs } => {
            hybrid_soc_sweep::run(scenario, vehicle, battery_socs, out_dir)
        }
        AnalysisSpec::EngineOnOff { speed_mps, duration_s } => {
            engine_on_off::run(scenario, vehicle, (*speed_mps, *duration_s), out_dir)
        }
        AnalysisSpec::HybridCycle { model, compare_vehicle, compare_battery_alone } => {
            let comparisons = (compare_vehicle.as_deref(), *compare_battery_alone);
            hybrid_cycle::run(scenario, vehicle, model.map(Into::into), comparisons, out_dir)
        }
        AnalysisSpec::ElectricRange { max_repeats } => {
            // EV mode by definition: sim::run_electric_range drives it so.
            electric_range::run(scenario, vehicle, *max_repeats, out_dir)
        }
        AnalysisSpec::TireCurves { loads_n, longitudinal_coefficients } => {
            tire_curves::tire_curves(scenario, vehicle, loads_n, longitudinal_coefficients.as_deref(), out_dir)
        }
        AnalysisSpec::CoastDown { model, initial_speed_mps, duration_s } => {
            coast_down::coast_down(scenario, vehicle, (*model).into(), *initial_speed_mps, *duration_s, out_dir)
        }
        AnalysisSpec::SteadyCornering { speed_mps, steer_rate_radps, duration_s, fit_limit_mps2 } => {
            let (speed, rate, duration, limit) = (*speed_mps, *steer_rate_radps, *duration_s, *fit_limit_mps2);
            steady_cornering::steady_cornering(scenario, vehicle, speed, rate, duration, limit, out_dir)
        }
        AnalysisSpec::EnergyBalance { initial_speed_mps, duration_s, steer } => {
            energy_balance::energy_balance(scenario, vehicle, *initial_speed_mps, *duration_s, steer, out_dir)
        }
        AnalysisSpec::BrakeLock { initial_speed_mps, brake_torque_nm, duration_s } => {
            brake_checks::braking(scenario, vehicle, *initial_speed_mps, *brake_torque_nm, *duration_s, false, out_dir)
        }
        AnalysisSpec::StopAndHold { initial_speed_mps, brake_torque_nm, duration_s } => {
            brake_checks::braking(scenario, vehicle, *initial_speed_mps, *brake_torque_nm, *duration_s, true, out_dir)
        }
        AnalysisSpec::DoubleLaneChange { .. } => lane_change::run(scenario, vehicle, out_dir),
        AnalysisSpec::CycleForward { model, label_factor, ftp_cold_start } => {
            let reports = forward_cycle::Reports { label_factor: *label_factor, ftp_cold_start: *ftp_cold_start };
            forward_cycle::run(scenario, vehicle, (*model).into(), reports, out_dir)
        }
        AnalysisSpec::EvCycle { model } => {
            ev_cycle::run(scenario, &vehicle.with_hybrid_mode(HybridMode::Ev), (*model).into(), out_dir)
        }
        AnalysisSpec::StoppingDistance { model, initial_speed_mps, duration_s, abs } => {
            stopping::run(scenario, vehicle, (*model).into(), *initial_speed_mps, *duration_s, *abs, out_dir)
        }
        AnalysisSpec::Acceleration { model, duration_s, speeds_mph } => {
            acceleration::run(scenario, vehicle, (*model).into(), *duration_s, speeds_mph, out_dir)
        }
        AnalysisSpec::VehicleDynamics { model, initial_speed_mps, duration_s, steer, torque } => {
            let conditions = (*initial_speed_mps, *duration_s);
            vehicle_dynamics::run(scenario, vehicle, (*model).into(), conditions, steer, torque.as_deref(), out_dir)
        }
    }
}

/// The JSON summary of one run.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    experiment: &'a str,
    title: &'a str,
    vehicle: &'a str,
    metrics: serde_json::Map<String, serde_json::Value>,
    figures: &'a [Figure],
    validation: &'a [ValidationRow],
}

/// Runs one scenario and writes its outputs into `out_dir`, which must
/// exist (see [`crate::results::prepare_output_dir`]).
pub fn run_scenario(scenario: &Scenario, out_dir: &Path) -> Result<RunOutcome> {
    check_references(scenario)?;
    let vehicle = scenario.vehicle()?;
    let vehicle = match scenario.spec.hybrid_mode {
        Some(mode) => vehicle.in_hybrid_mode(mode)?,
        None => vehicle,
    };
    let vehicle = if scenario.spec.vehicle_values.is_empty() {
        vehicle
    } else {
        let values = scenario
            .spec
            .vehicle_values
            .iter()
            .map(|(path, value)| {
                Ok((path.as_str(), crate::config::json_value(&format!("vehicle_values.{path}"), value)?))
            })
            .collect::<Result<Vec<_>>>()?;
        vehicle
            .with_values(values)
            .map_err(|error| Error::invalid("vehicle_values", &scenario.spec.experiment, error.to_string()))?
    };
    if let SolverSpec::RungeKutta4 { step_s, .. } = scenario.spec.solver {
        let section = crate::validate::Section::new("solver");
        crate::config::scenario::check_fixed_step(section, "step_s", step_s, vehicle.control.control_period_s)
            .map_err(|error| error.in_file(&scenario.path))?;
    }
    let (metrics, history, figures) = run_analysis(scenario, &vehicle, out_dir)?;
    check_produced(scenario, &declared_metrics(&scenario.spec.analysis), &metrics)?;
    if let (Some(history), true) = (&history, scenario.spec.outputs.time_series) {
        history.save_csv(&out_dir.join("timeseries.csv"))?;
    }
    let rows = validation::rows(&scenario.spec, &metrics);
    let summary = Summary {
        experiment: &scenario.spec.experiment,
        title: &scenario.spec.title,
        vehicle: &vehicle.name,
        metrics: metrics.iter().map(|(name, value)| (name.clone(), json_number(*value))).collect(),
        figures: &figures,
        validation: &rows,
    };
    write_json(&out_dir.join("summary.json"), &summary)?;
    Ok(RunOutcome { metrics, figures, history, rows })
}

/// A JSON number, or null for a non-finite value (JSON has no NaN).
fn json_number(value: f64) -> serde_json::Value {
    serde_json::Number::from_f64(value).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(text: &str) -> Scenario {
        let spec: crate::config::scenario::ScenarioSpec = crate::config::parse_toml("s.toml", text).expect("parses");
        spec.validate().expect("valid");
        Scenario { spec, path: "s.toml".into(), progress: None }
    }

    const STATISTICS: &str = r#"
experiment = "table-4.1"
title = "UDDS"
chapter = "4"
[input]
kind = "cycle"
cycle = "udds"
[analysis]
kind = "cycle-statistics"
convention = "thesis"
[thesis]
distance_km = { value = 11.99, tolerance = 0.005 }
"#;

    /// Regression (issue "Reliability", item 15): too few repeats printed
    /// a NaN range with no reason.
    #[test]
    fn an_electric_range_that_does_not_end_names_max_repeats() {
        let text = r#"
experiment = "figure-5.3"
title = "range"
chapter = "5"
vehicle = "pacifica-phev"
[input]
kind = "cycle"
cycle = "udds"
[analysis]
kind = "electric-range"
max_repeats = 1
"#;
        let out = tempfile::tempdir().expect("temp dir");
        let error = run_scenario(&scenario(text), out.path()).expect_err("one UDDS does not empty the battery");
        assert!(error.is_input_error());
        let message = error.to_string();
        assert!(message.contains("s.toml: analysis.max_repeats = 1: the range did not end"), "{message}");
    }

    /// Regression: TOML's nan in `[vehicle_values]` became JSON's null, and
    /// the run was refused as `invalid type: null`, not for what it is.
    #[test]
    fn a_vehicle_value_that_is_not_a_finite_number_is_refused_as_such() {
        let text = format!("vehicle = \"pacifica-stock\"\n{STATISTICS}[vehicle_values]\n\"chassis.mass_kg\" = nan\n");
        let out = tempfile::tempdir().expect("temp dir");
        let error = run_scenario(&scenario(&text), out.path()).expect_err("NaN is no mass");
        assert!(error.is_input_error());
        let message = error.to_string();
        assert!(message.contains("vehicle_values.chassis.mass_kg = NaN: must be a finite number"), "{message}");
    }

    fn metric(outcome: &RunOutcome, name: &str) -> f64 {
        outcome.metrics.iter().find(|(made, _)| made == name).map(|(_, value)| *value).expect(name)
    }

    fn on_off(mode: &str, battery_soc: f64) -> RunOutcome {
        let text = format!(
            "experiment = \"figure-6.6\"\ntitle = \"on/off\"\nchapter = \"6\"\nvehicle = \"pacifica-phev\"\n\
             hybrid_mode = \"{mode}\"\n[analysis]\nkind = \"engine-on-off\"\nspeed_mps = 8.333\nduration_s = 60.0\n\
             [initial]\nbattery_soc = {battery_soc}\n[outputs]\nfigures = false\n"
        );
        let out = tempfile::tempdir().expect("temp dir");
        run_scenario(&scenario(&text), out.path()).expect("runs")
    }

    #[test]
    fn engine_on_off_saves_the_idle_fuel_of_the_time_off_less_the_starts() {
        let vehicle = crate::vehicle::Vehicle::builtin("pacifica-phev").expect("builds");
        let crate::vehicle::Powertrain::ThroughTheRoad { engine, controls, .. } = &vehicle.powertrain else {
            panic!("a hybrid")
        };
        let idle = engine.engine.fuel_rate_kg_per_s(engine.engine.idle_speed_radps, 0.0);
        // Blend at 30 km/h from 0.5: no acceptable engine point, off throughout.
        let off = on_off("blend", 0.5);
        assert_eq!(metric(&off, "engine_on_time_s"), 0.0);
        approx::assert_relative_eq!(metric(&off, "fuel_saved_kg"), 60.0 * idle, max_relative = 1e-9);
        // Charge sustaining below its band runs the engine to charge: the
        // start costs more than the idle fuel of the seconds it was off.
        let on = on_off("charge-sustaining", 0.22);
        let (on_time, starts) = (metric(&on, "engine_on_time_s"), metric(&on, "engine_starts_count"));
        assert!(on_time > 30.0 && starts >= 1.0, "{on_time} s, {starts} starts");
        let expected = (60.0 - on_time) * idle - starts * controls.engine_start_fuel_kg;
        approx::assert_relative_eq!(metric(&on, "fuel_saved_kg"), expected, max_relative = 1e-6);
    }

    #[test]
    fn the_engine_works_less_and_the_motor_more_as_the_battery_soc_rises() {
        let text = "experiment = \"figure-6.4\"\ntitle = \"sweep\"\nchapter = \"6\"\nvehicle = \"pacifica-phev\"\n\
                    hybrid_mode = \"blend\"\n[input]\nkind = \"cycle\"\ncycle = \"hwfet\"\n\
                    [analysis]\nkind = \"hybrid-soc-sweep\"\nbattery_socs = [0.3, 0.6, 0.9]\n[outputs]\nfigures = false\n";
        let out = tempfile::tempdir().expect("temp dir");
        let outcome = run_scenario(&scenario(text), out.path()).expect("runs");
        assert_eq!(metric(&outcome, "engine_work_falls_as_soc_rises_flag"), 1.0);
        let engine: Vec<f64> =
            ["30", "60", "90"].iter().map(|s| metric(&outcome, &format!("soc_{s}_engine_work_kwh"))).collect();
        let motor: Vec<f64> =
            ["30", "60", "90"].iter().map(|s| metric(&outcome, &format!("soc_{s}_motor_work_kwh"))).collect();
        assert!(engine[0] > 2.0 * engine[2] && motor[2] > motor[0] + 1.0, "{engine:?} {motor:?}");
    }

    #[test]
    fn a_reference_must_name_a_declared_metric() {
        check_references(&scenario(STATISTICS)).expect("distance_km is declared");
        let error = check_references(&scenario(&STATISTICS.replace("distance_km = {", "distance_miles = {")))
            .expect_err("refused");
        let message = error.to_string();
        assert!(
            message.starts_with("s.toml: thesis.distance_miles = 11.99: is not a metric of cycle-statistics"),
            "{message}"
        );
        assert!(error.is_input_error());
    }

    #[test]
    fn a_metric_declared_but_not_produced_or_produced_but_not_declared_fails() {
        let scenario = scenario(STATISTICS);
        let declared = vec!["distance_km".to_string(), "duration_s".to_string()];
        let both: Metrics = vec![("distance_km".into(), 1.0), ("duration_s".into(), 2.0)];
        check_produced(&scenario, &declared, &both).expect("the same set");
        let short: Metrics = vec![("distance_km".into(), 1.0)];
        let message = check_produced(&scenario, &declared, &short).expect_err("one missing").to_string();
        assert!(message.contains("unproduced [duration_s]"), "{message}");
        let extra: Metrics = vec![("distance_km".into(), 1.0), ("duration_s".into(), 2.0), ("speed_mps".into(), 3.0)];
        let message = check_produced(&scenario, &declared, &extra).expect_err("one extra").to_string();
        assert!(message.contains("undeclared metrics [speed_mps]"), "{message}");
    }
}
