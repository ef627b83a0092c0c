//! The main job: one vehicle over one cycle, with no scenario file. It
//! answers "what does this car use on this cycle?": fuel, electricity per
//! km, final SOCs, the speed-trace error (forward) and the energy balance,
//! as unit-suffixed metrics; [`write_drive_outputs`] writes the time series
//! and figures.

use std::path::Path;

use super::ev_cycle::{energy_balance_error_fraction, stored_energy_out_j};
use crate::chassis::VehicleModel;
use crate::config::scenario::SolverSpec;
use crate::config::vehicle::VehicleSpec;
use crate::cycle::DriveCycle;
use crate::error::Result;
#[cfg(feature = "plots")]
use crate::plot;
use crate::plot::{Panel, Series};
use crate::results::{write_atomic, write_json, Metrics};
use crate::sim::{
    run_backward_recording, run_forward_cycle, BackwardRun, DynamicOptions, ElectricalRun, ForwardRun, Recording,
};
use crate::units;
use crate::vehicle::Vehicle;

/// Which run answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunMode {
    /// Backward quasi-static: the cycle is met where the powertrain can.
    Backward,
    /// Forward dynamic: the PID driver chases the cycle on the plant.
    Forward(VehicleModel),
}

/// One run's results.
#[derive(Debug, Clone)]
pub enum DriveRun {
    Backward(Box<BackwardRun>),
    Forward(Box<ForwardRun>),
}

/// What [`drive`] returns.
#[derive(Debug, Clone)]
pub struct DriveOutcome {
    pub vehicle: String,
    pub cycle: String,
    pub mode: RunMode,
    pub metrics: Metrics,
    pub run: DriveRun,
    /// The cycle's speed at each recorded instant, m/s (forward only).
    pub target_speed_mps: Vec<f64>,
}

/// The energy terms of a run with a bus, kWh.
fn electrical_metrics(vehicle: &Vehicle, electrical: &ElectricalRun, distance_m: f64, metrics: &mut Metrics) {
    let bus = vehicle.powertrain.bus().expect("an electrical run has a bus");
    let accounts = &electrical.accounts;
    let stored = stored_energy_out_j(vehicle, electrical);
    let kwh = units::kwh_from_j;
    metrics.extend([
        ("electricity_wh_per_km".into(), stored / units::HOUR_S / units::km_from_m(distance_m)),
        ("final_battery_soc".into(), electrical.end.battery.soc),
        ("final_ultracapacitor_soc".into(), electrical.end.ultracapacitor_soc(bus)),
        ("stored_energy_out_kwh".into(), kwh(stored)),
        ("motor_air_gap_work_kwh".into(), kwh(electrical.motor_air_gap_work_j)),
        ("motor_loss_kwh".into(), kwh(electrical.motor_loss_j)),
        ("battery_loss_kwh".into(), kwh(accounts.battery_resistance_loss_j + accounts.battery_coulombic_loss_j)),
        (
            "ultracapacitor_loss_kwh".into(),
            kwh(accounts.ultracapacitor_resistance_loss_j + accounts.ultracapacitor_leakage_loss_j),
        ),
        ("dcdc_loss_kwh".into(), kwh(accounts.converter_loss_j)),
        ("resistor_energy_kwh".into(), kwh(accounts.resistor_energy_j)),
        ("regenerated_energy_kwh".into(), kwh(accounts.regenerated_energy_j)),
        ("energy_balance_error_fraction".into(), energy_balance_error_fraction(vehicle, electrical)),
    ]);
}

/// Runs `spec` over `drive_cycle` in `mode`; a forward run reports its
/// simulated time to `progress`, and is integrated by adaptive
/// Dormand–Prince 5(4) at ode45's tolerances.
pub fn drive(
    spec: &VehicleSpec,
    drive_cycle: &DriveCycle,
    mode: RunMode,
    progress: Option<std::sync::Arc<crate::solver::RunProgress>>,
) -> Result<DriveOutcome> {
    drive_with_fixed_step(spec, drive_cycle, mode, None, progress)
}

/// [`drive`], with a forward run integrated by fixed-step classical
/// Runge–Kutta at `fixed_step_s` where it is given (the control period,
/// 10 ms, keeps UDDS fuel and final SOC within 0.03 % of tight adaptive
/// runs: docs/PERFORMANCE.md). A backward run has no integrator: a step
/// given to one is refused, not ignored.
pub fn drive_with_fixed_step(
    spec: &VehicleSpec,
    drive_cycle: &DriveCycle,
    mode: RunMode,
    fixed_step_s: Option<f64>,
    progress: Option<std::sync::Arc<crate::solver::RunProgress>>,
) -> Result<DriveOutcome> {
    let solver = solver_for(spec, mode, fixed_step_s)?;
    let vehicle = Vehicle::from_spec(spec)?;
    drive_built((spec, &vehicle), drive_cycle, mode, (solver, Recording::EveryInterval), progress)
}

/// The integrator of a forward run of `spec` in `mode`: fixed-step
/// Runge–Kutta at `fixed_step_s` where it is given, adaptive
/// Dormand–Prince otherwise. A step given to a backward run is refused.
pub(crate) fn solver_for(spec: &VehicleSpec, mode: RunMode, fixed_step_s: Option<f64>) -> Result<SolverSpec> {
    let top = crate::validate::Section::new("");
    match (fixed_step_s, mode) {
        (Some(step_s), RunMode::Backward) => {
            Err(top.fail("fixed_step_s", step_s, "applies to forward runs: a backward run has no integrator"))
        }
        (Some(step_s), RunMode::Forward(_)) => {
            crate::config::scenario::check_fixed_step(top, "fixed_step_s", step_s, spec.control.control_period_s)?;
            Ok(SolverSpec::RungeKutta4 { step_s, max_steps: crate::solver::DEFAULT_MAX_STEPS })
        }
        (None, _) => Ok(SolverSpec::default()),
    }
}

/// [`drive_with_fixed_step`] of a `vehicle` already built from `spec`
/// (`Vehicle::from_spec`), by `solver` ([`solver_for`]): a sweep builds
/// each design once for all of its cycles, and keeps a backward run's
/// totals alone (`recording`; the metrics are the same to the bit). A
/// forward run keeps its history whatever `recording` says: its tracking
/// metrics are read from it.
pub(crate) fn drive_built(
    (spec, vehicle): (&VehicleSpec, &Vehicle),
    drive_cycle: &DriveCycle,
    mode: RunMode,
    (solver, recording): (SolverSpec, Recording),
    progress: Option<std::sync::Arc<crate::solver::RunProgress>>,
) -> Result<DriveOutcome> {
    let fuel_l = |kg: f64| kg / spec.fuel_density_kg_per_l();
    let mut metrics: Metrics = Vec::new();
    let mut target_speed_mps = Vec::new();
    let run = match mode {
        RunMode::Backward => {
            let run = run_backward_recording(vehicle, drive_cycle, None, recording)?;
            metrics.extend([
                ("distance_km".into(), units::km_from_m(run.distance_m)),
                ("fuel_used_kg".into(), run.fuel_kg),
                ("fuel_l_per_100km".into(), units::l_per_100km_from_volume(fuel_l(run.fuel_kg), run.distance_m)),
                ("unmet_demand_time_s".into(), run.unmet_time_s),
                ("fuel_energy_kwh".into(), units::kwh_from_j(run.fuel_kg * spec.fuel_lower_heating_value_j_per_kg())),
                ("friction_brake_energy_kwh".into(), units::kwh_from_j(run.friction_brake_energy_j)),
            ]);
            if matches!(vehicle.powertrain, crate::vehicle::Powertrain::ThroughTheRoad { .. }) {
                metrics.extend([
                    ("engine_on_time_s".into(), run.engine_on_time_s),
                    ("engine_starts_count".into(), f64::from(run.engine_starts_count)),
                ]);
            }
            if let Some(electrical) = &run.electrical {
                metrics
                    .push(("regenerative_brake_energy_kwh".into(), units::kwh_from_j(run.regenerative_brake_energy_j)));
                electrical_metrics(vehicle, electrical, run.distance_m, &mut metrics);
            }
            // Fuel heat and stored energy against road work and every loss
            // (sim::energy_audit).
            metrics.push(("vehicle_energy_balance_error_fraction".into(), run.energy.error_fraction()));
            DriveRun::Backward(Box::new(run))
        }
        RunMode::Forward(model) => {
            let options = DynamicOptions {
                method: solver.method(),
                duration_s: drive_cycle.duration_s(),
                control_period_s: vehicle.control_period_s,
                output_interval_s: 0.1,
                max_steps: crate::solver::DEFAULT_MAX_STEPS,
                progress,
            };
            let run = run_forward_cycle(vehicle, drive_cycle, model, &options, None)?;
            let history = &run.run.history;
            let (time, speed, position) =
                (history.time_s(), &history.series(|row| row.speed_x_mps), &history.series(|row| row.position_x_m));
            let tracking = drive_cycle.tracking(time, speed, crate::cycle::TraceTolerance::epa());
            let distance = position.last().copied().unwrap_or(0.0) - position.first().copied().unwrap_or(0.0);
            metrics.extend([
                ("distance_km".into(), units::km_from_m(distance)),
                ("fuel_used_kg".into(), run.fuel_kg),
                ("fuel_l_per_100km".into(), units::l_per_100km_from_volume(fuel_l(run.fuel_kg), distance)),
                ("max_speed_error_mps".into(), tracking.max_error_mps),
                ("mean_speed_error_mps".into(), tracking.mean_error_mps),
                ("time_outside_epa_trace_tolerance_s".into(), tracking.time_outside_tolerance_s),
                ("fuel_energy_kwh".into(), units::kwh_from_j(run.fuel_kg * spec.fuel_lower_heating_value_j_per_kg())),
                ("friction_brake_energy_kwh".into(), units::kwh_from_j(run.friction_brake_energy_j)),
            ]);
            target_speed_mps = tracking.target_mps;
            if matches!(vehicle.powertrain, crate::vehicle::Powertrain::ThroughTheRoad { .. }) {
                metrics.extend([
                    ("engine_on_time_s".into(), run.engine_on_time_s),
                    ("engine_starts_count".into(), f64::from(run.engine_starts_count)),
                ]);
            }
            if let Some(electrical) = &run.electrical {
                metrics
                    .push(("regenerative_brake_energy_kwh".into(), units::kwh_from_j(run.regenerative_brake_energy_j)));
                electrical_metrics(vehicle, electrical, distance, &mut metrics);
            }
            DriveRun::Forward(Box::new(run))
        }
    };
    Ok(DriveOutcome {
        vehicle: spec.name.clone(),
        cycle: drive_cycle.name().to_string(),
        mode,
        metrics,
        run,
        target_speed_mps,
    })
}

/// Writes `summary.json`, the time series and the figures into `out_dir`,
/// which must exist (see [`crate::results::prepare_output_dir`]). Returns
/// the files written, relative to `out_dir`.
pub fn write_drive_outputs(outcome: &DriveOutcome, out_dir: &Path) -> Result<Vec<String>> {
    let metrics: serde_json::Map<String, serde_json::Value> = outcome
        .metrics
        .iter()
        .map(|(name, value)| {
            (name.clone(), serde_json::Number::from_f64(*value).map_or(serde_json::Value::Null, Into::into))
        })
        .collect();
    let summary = serde_json::json!({ "vehicle": outcome.vehicle, "cycle": outcome.cycle, "metrics": metrics });
    write_json(&out_dir.join("summary.json"), &summary)?;
    let mut files = vec!["summary.json".to_string()];
    let name = outcome.cycle.to_uppercase();
    let drawn = match &outcome.run {
        DriveRun::Backward(run) => {
            write_atomic(&out_dir.join("timeseries.csv"), |writer| run.records.write_csv(writer))?;
            let time = run.records.time_s();
            let speed = run.records.series(|row| units::kmph_from_mps(row.speed_mps));
            let fuel_g = run.records.series(|row| row.fuel_used_kg * 1000.0);
            let soc = run.records.series(|row| row.battery_soc);
            let uc_soc = run.records.series(|row| row.ultracapacitor_soc);
            let mut panels =
                vec![Panel { y_label: "speed (km/h)", series: vec![Series { label: "cycle", x: time, y: &speed }] }];
            let sources =
                EnergySeries { time_s: time, battery_soc: &soc, ultracapacitor_soc: &uc_soc, fuel_g: &fuel_g };
            panels.extend(energy_panels(&sources, run.electrical.as_ref()));
            let title = format!("{} on {name}, backward run", outcome.vehicle);
            draw(&out_dir.join("drive.svg"), &title, &panels)?
        }
        DriveRun::Forward(run) => {
            write_atomic(&out_dir.join("timeseries.csv"), |writer| run.run.history.write_csv(writer))?;
            write_atomic(&out_dir.join("powertrain.csv"), |writer| run.powertrain.write_csv(writer))?;
            files.push("powertrain.csv".into());
            let history = &run.run.history;
            let time = history.time_s();
            let to_kmph = |values: &[f64]| -> Vec<f64> { values.iter().map(|v| units::kmph_from_mps(*v)).collect() };
            let speed = to_kmph(&history.series(|row| row.speed_x_mps));
            let target = to_kmph(&outcome.target_speed_mps);
            let powertrain_time = run.powertrain.time_s();
            let soc = run.powertrain.series(|row| row.battery_soc);
            let uc_soc = run.powertrain.series(|row| row.ultracapacitor_soc);
            let fuel_g = run.powertrain.series(|row| row.fuel_used_kg * 1000.0);
            let mut panels = vec![Panel {
                y_label: "speed (km/h)",
                series: vec![
                    Series { label: "cycle", x: time, y: &target },
                    Series { label: "vehicle", x: time, y: &speed },
                ],
            }];
            let sources = EnergySeries {
                time_s: powertrain_time,
                battery_soc: &soc,
                ultracapacitor_soc: &uc_soc,
                fuel_g: &fuel_g,
            };
            panels.extend(energy_panels(&sources, run.electrical.as_ref()));
            let title = format!("{} on {name}, forward run", outcome.vehicle);
            draw(&out_dir.join("drive.svg"), &title, &panels)?
        }
    };
    files.push("timeseries.csv".into());
    if drawn {
        files.push("drive.svg".into());
    }
    Ok(files)
}

/// Draws the figure; false in a build without the `plots` feature.
fn draw(path: &Path, title: &str, panels: &[Panel<'_>]) -> Result<bool> {
    #[cfg(feature = "plots")]
    {
        plot::time_series(path, title, "time (s)", panels)?;
        Ok(true)
    }
    #[cfg(not(feature = "plots"))]
    {
        let _ = (path, title, panels);
        Ok(false)
    }
}

/// A drive's stored and burnt energy over time, for its figure.
struct EnergySeries<'a> {
    time_s: &'a [f64],
    battery_soc: &'a [f64],
    ultracapacitor_soc: &'a [f64],
    fuel_g: &'a [f64],
}

/// The drive figure's panels below the speed, the same for both runs: the
/// SOCs where there is a bus (the ultracapacitor's where it has one), the
/// fuel where any was burnt or there is no bus. The backward figure showed
/// the battery alone, so a hybrid's fuel and ultracapacitor were missing.
fn energy_panels<'a>(series: &EnergySeries<'a>, electrical: Option<&ElectricalRun>) -> Vec<Panel<'a>> {
    let mut panels = Vec::new();
    if let Some(electrical) = electrical {
        let mut socs = vec![Series { label: "battery", x: series.time_s, y: series.battery_soc }];
        if electrical.start.ultracapacitor.is_some() {
            socs.push(Series { label: "ultracapacitor, V/V_max", x: series.time_s, y: series.ultracapacitor_soc });
        }
        panels.push(Panel { y_label: "state of charge (-)", series: socs });
    }
    if electrical.is_none() || series.fuel_g.iter().any(|fuel| *fuel > 0.0) {
        panels.push(Panel {
            y_label: "fuel used (g)",
            series: vec![Series { label: "fuel", x: series.time_s, y: series.fuel_g }],
        });
    }
    panels
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metric(outcome: &DriveOutcome, name: &str) -> f64 {
        outcome.metrics.iter().find(|(key, _)| key == name).map(|(_, value)| *value).expect("reported")
    }

    /// Regression: the integrator stops at every control tick, so a fixed
    /// step past the period ran as the period (0.5 s gave 10 ms's fuel).
    #[test]
    fn a_fixed_step_longer_than_the_control_period_is_refused() {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let short = DriveCycle::new("short", vec![0.0, 2.0], vec![0.0, 1.0], None).expect("valid");
        let forward = RunMode::Forward(crate::chassis::VehicleModel::Ers);
        let period = spec.control.control_period_s;
        let error = drive_with_fixed_step(&spec, &short, forward, Some(2.0 * period), None).unwrap_err().to_string();
        assert!(error.starts_with("fixed_step_s = 0.02: must be at most the vehicle's control period"), "{error}");
        for step in [period, 0.5 * period] {
            assert!(drive_with_fixed_step(&spec, &short, forward, Some(step), None).is_ok(), "{step}");
        }
    }

    #[test]
    fn the_phev_on_udds_uses_no_fuel_and_reports_its_electricity_and_balance() {
        let spec = VehicleSpec::builtin("pacifica-phev")
            .expect("built-in")
            .expect("valid")
            .with_hybrid_mode(crate::config::vehicle::HybridMode::Ev);
        let udds = crate::cycle::builtin("udds").expect("built-in").expect("valid");
        let outcome = drive(&spec, &udds, RunMode::Backward, None).expect("runs");
        assert_eq!(metric(&outcome, "fuel_used_kg"), 0.0);
        let electricity = metric(&outcome, "electricity_wh_per_km");
        assert!((100.0..=250.0).contains(&electricity), "{electricity} Wh/km");
        assert!(metric(&outcome, "energy_balance_error_fraction") < 0.01);
        assert!(metric(&outcome, "final_battery_soc") < 1.0);
        let out = tempfile::tempdir().expect("temporary folder");
        let files = write_drive_outputs(&outcome, out.path()).expect("writes");
        for file in files {
            assert!(out.path().join(&file).is_file(), "{file}");
        }
    }

    /// Regression: the backward drive figure showed a hybrid's battery
    /// alone, without its ultracapacitor or the fuel it burnt (US06 in
    /// blend mode: 0.7 kg); the forward figure had no fuel either.
    #[cfg(feature = "plots")]
    #[test]
    fn the_drive_figure_shows_each_store_and_the_fuel_a_vehicle_has() {
        let us06 = crate::cycle::builtin("us06").expect("built-in").expect("valid");
        let short = DriveCycle::new("short", vec![0.0, 5.0, 10.0], vec![0.0, 5.0, 0.0], None).expect("valid");
        let forward = RunMode::Forward(crate::chassis::VehicleModel::Ers);
        let figure = |name: &str, cycle: &DriveCycle, mode: RunMode| {
            let spec = VehicleSpec::builtin(name).expect("built-in").expect("valid");
            let outcome = drive(&spec, cycle, mode, None).expect("runs");
            let out = tempfile::tempdir().expect("temporary folder");
            write_drive_outputs(&outcome, out.path()).expect("writes");
            std::fs::read_to_string(out.path().join("drive.svg")).expect("a figure")
        };
        let blend = figure("pacifica-phev", &us06, RunMode::Backward);
        for label in ["state of charge (-)", "ultracapacitor, V/V_max", "fuel used (g)"] {
            assert!(blend.contains(label), "no {label}");
        }
        let stock = figure("pacifica-stock", &short, forward);
        assert!(stock.contains("fuel used (g)") && !stock.contains("state of charge"));
        let electric = figure("pacifica-phev", &short, RunMode::Backward);
        assert!(electric.contains("ultracapacitor, V/V_max") && !electric.contains("fuel used"), "no fuel burnt");
    }

    #[test]
    fn an_electric_vehicle_runs_backward_and_forward_on_its_motor_alone() {
        let electric = super::super::common::electric_pacifica();
        let udds = crate::cycle::builtin("udds").expect("built-in").expect("valid");
        let outcome = drive(&electric, &udds, RunMode::Backward, None).expect("runs");
        assert_eq!(metric(&outcome, "fuel_used_kg"), 0.0);
        assert_eq!(metric(&outcome, "unmet_demand_time_s"), 0.0);
        assert!(metric(&outcome, "energy_balance_error_fraction") < 0.01);
        // Same chassis, motor and bus as the PHEV in EV mode, whose engine
        // side is declutched: the electricity per km must agree closely.
        let phev = VehicleSpec::builtin("pacifica-phev")
            .expect("built-in")
            .expect("valid")
            .with_hybrid_mode(crate::config::vehicle::HybridMode::Ev);
        let phev_outcome = drive(&phev, &udds, RunMode::Backward, None).expect("runs");
        let (electric_wh, phev_wh) =
            (metric(&outcome, "electricity_wh_per_km"), metric(&phev_outcome, "electricity_wh_per_km"));
        assert!((electric_wh / phev_wh - 1.0).abs() < 0.02, "{electric_wh} vs {phev_wh} Wh/km");

        let time: Vec<f64> = (0..=60).map(f64::from).collect();
        let speed: Vec<f64> = time.iter().map(|t| (t * 0.5).min(15.0)).collect();
        let ramp = DriveCycle::new("ramp", time, speed, None).expect("valid");
        let forward = drive(&electric, &ramp, RunMode::Forward(VehicleModel::Longitudinal), None).expect("runs");
        assert_eq!(metric(&forward, "fuel_used_kg"), 0.0);
        assert!(metric(&forward, "max_speed_error_mps") < 2.0);
        assert!(metric(&forward, "electricity_wh_per_km") > 50.0, "the motor alone drove it");
    }

    #[test]
    fn the_stock_car_forward_reports_its_trace_error_and_fuel() {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let time: Vec<f64> = (0..=60).map(f64::from).collect();
        let speed: Vec<f64> = time.iter().map(|t| (t * 0.5).min(15.0)).collect();
        let cycle = DriveCycle::new("ramp", time, speed, None).expect("valid");
        let outcome = drive(&spec, &cycle, RunMode::Forward(VehicleModel::Longitudinal), None).expect("runs");
        assert!(metric(&outcome, "fuel_used_kg") > 0.0);
        assert!(metric(&outcome, "max_speed_error_mps") < 2.0);
        assert!(!outcome.metrics.iter().any(|(key, _)| key == "final_battery_soc"));
    }
}
