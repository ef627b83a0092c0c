//! The drive-cycle analyses: statistics (Tables 4.1–4.9), kinematic
//! traces (Appendix B, Figs. B.2–B.16) and the conventional vehicle's fuel
//! over a cycle by the backward quasi-static run (Tables 4.2–4.10, fuel).

use std::path::Path;

use super::{write_figure, Figure, FigureKind};
use crate::config::scenario::{KinematicSignal, Scenario};
use crate::config::vehicle::VehicleSpec;
use crate::cycle::{self, CycleReport, DriveCycle, ReportConvention};
use crate::error::{Error, Result};
use crate::plot::{Panel, Series};
use crate::results::{History, Metrics, Recorder};
use crate::sim::RangeEnd;
use crate::units;
use crate::vehicle::build;
use crate::vehicle::{Powertrain, Vehicle};

crate::record! {
    /// The cycle's kinematics and road-load power at one sample.
    pub struct TraceRecord {
        pub speed_mps: f64,
        pub distance_m: f64,
        pub acceleration_mps2: f64,
        /// Positive propelling, negative braking.
        pub wheel_power_w: f64,
    }
}

/// Records the cycle's kinematics and road-load power at its own samples,
/// decimated to the output interval.
fn trace(drive_cycle: &DriveCycle, vehicle: &VehicleSpec, output_interval_s: f64) -> Result<Recorder<TraceRecord>> {
    let road_load = build::road_load(vehicle);
    let mut history = Recorder::new(drive_cycle.duration_s(), output_interval_s, "outputs.output_interval_s")?;
    let mut distance_m = 0.0;
    for interval in cycle::intervals(drive_cycle, &road_load) {
        history.record(
            interval.start_time_s,
            TraceRecord {
                speed_mps: interval.start_speed_mps,
                distance_m,
                acceleration_mps2: interval.acceleration_mps2,
                wheel_power_w: interval.wheel_power_w,
            },
        );
        distance_m += interval.mean_speed_mps * interval.step_s;
    }
    let last = drive_cycle.len() - 1;
    let end = TraceRecord { speed_mps: drive_cycle.speed_mps()[last], distance_m, ..TraceRecord::default() };
    history.record(drive_cycle.time_s()[last], end);
    Ok(history)
}

/// Table 4.x: the statistics, with the road-load power trace as figure.
pub(super) fn statistics(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    convention: ReportConvention,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let report = CycleReport::new(&cycle::statistics(&drive_cycle, &build::road_load(vehicle)), convention);
    let metrics = report.rows().into_iter().map(|(key, _, value)| (key.to_string(), value)).collect();
    let history = trace(&drive_cycle, vehicle, scenario.spec.outputs.output_interval_s)?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = history.time_s();
        let speed_kmph = history.series(|row| units::kmph_from_mps(row.speed_mps));
        let power_kw = history.series(|row| row.wheel_power_w / 1000.0);
        let title = format!(
            "{}: speed and road-load power at the wheels ({})",
            drive_cycle.name().to_uppercase(),
            vehicle.name
        );
        let panels = [
            Panel { y_label: "speed (km/h)", series: vec![Series { label: "target speed", x: time, y: &speed_kmph }] },
            Panel {
                y_label: "power (kW)",
                series: vec![Series { label: "road-load power (+ propulsion, - braking)", x: time, y: &power_kw }],
            },
        ];
        figures.push(write_figure(scenario, out_dir, "speed-and-power", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(history.to_history()?), figures))
}

/// Appendix B: one of displacement, velocity or acceleration against time.
pub(super) fn kinematics(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    signal: KinematicSignal,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let stats = cycle::statistics(&drive_cycle, &build::road_load(vehicle));
    let report = CycleReport::new(&stats, ReportConvention::Standard);
    let metrics: Metrics = report
        .rows()
        .into_iter()
        .filter(|(key, _, _)| signal.metric_names().contains(key))
        .map(|(key, _, value)| (key.to_string(), value))
        .collect();
    let history = trace(&drive_cycle, vehicle, scenario.spec.outputs.output_interval_s)?;
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = history.time_s();
        let (what, y_label, values): (&str, &str, Vec<f64>) = match signal {
            KinematicSignal::Displacement => {
                ("displacement", "displacement (km)", history.series(|row| units::km_from_m(row.distance_m)))
            }
            KinematicSignal::Velocity => {
                ("velocity", "velocity (km/h)", history.series(|row| units::kmph_from_mps(row.speed_mps)))
            }
            KinematicSignal::Acceleration => {
                ("acceleration", "acceleration (m/s²)", history.series(|row| row.acceleration_mps2))
            }
        };
        let title = format!("{}: {} {what}", scenario.spec.experiment, drive_cycle.name().to_uppercase());
        let panels = [Panel { y_label, series: vec![Series { label: what, x: time, y: &values }] }];
        figures.push(write_figure(scenario, out_dir, "", &title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(history.to_history()?), figures))
}

/// Fuel over the cycle, backward quasi-static: fuel and economy, the
/// engine's efficiency and its operating points on the BSFC map.
pub(super) fn fuel(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let built = Vehicle::from_spec(vehicle)?;
    if !matches!(built.powertrain, Powertrain::Conventional { .. }) {
        return Err(Error::invalid(
            "analysis.kind",
            "\"cycle-fuel\"",
            format!(
                "vehicle {}: cycle-fuel reports a conventional engine's fuel; a {} runs as \"ev-cycle\"",
                vehicle.name,
                built.powertrain.name()
            ),
        ));
    }
    let run = crate::sim::run_backward(&built, &drive_cycle, None)?;
    let records = &run.records;
    let fuel_l = run.fuel_kg / vehicle.engine.fuel_density_kg_per_l;
    let per_100km = units::l_per_100km_from_volume(fuel_l, run.distance_m);
    let (time, rows) = (records.time_s(), records.rows());
    let steps: Vec<f64> = time.windows(2).map(|pair| pair[1] - pair[0]).chain([1.0]).collect();
    let idle_fuel: f64 = rows
        .iter()
        .zip(&steps)
        .filter(|(row, _)| row.speed_mps == 0.0)
        .map(|(row, dt)| row.fuel_rate_kg_per_s * dt)
        .sum();
    let engine_speed = records.series(|row| row.engine_speed_radps);
    let mean_rpm = units::rpm_from_radps(engine_speed.iter().sum::<f64>() / engine_speed.len().max(1) as f64);
    let metrics: Metrics = vec![
        ("fuel_used_kg".into(), run.fuel_kg),
        ("fuel_l_per_100km".into(), per_100km),
        ("fuel_mpg".into(), units::mpg_from_l_per_100km(per_100km)),
        ("distance_km".into(), units::km_from_m(run.distance_m)),
        ("engine_efficiency_fraction".into(), run.engine_work_j / run.fuel_energy_j),
        ("idle_fuel_fraction".into(), idle_fuel / run.fuel_kg),
        ("unmet_demand_time_s".into(), run.unmet_time_s),
        ("mean_engine_speed_rpm".into(), mean_rpm),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let speed_kmph = records.series(|row| units::kmph_from_mps(row.speed_mps));
        let engine_rpm: Vec<f64> = engine_speed.iter().map(|w| units::rpm_from_radps(*w)).collect();
        let fuel_g = records.series(|row| row.fuel_used_kg * 1000.0);
        let gears = records.series(|row| row.gear_index);
        let title = format!("{}: {} fuel, backward quasi-static", drive_cycle.name().to_uppercase(), vehicle.name);
        let panels = [
            Panel { y_label: "speed (km/h)", series: vec![Series { label: "cycle speed", x: time, y: &speed_kmph }] },
            Panel { y_label: "gear (-)", series: vec![Series { label: "gear", x: time, y: &gears }] },
            Panel {
                y_label: "engine speed (rpm)",
                series: vec![Series { label: "engine speed", x: time, y: &engine_rpm }],
            },
            Panel { y_label: "fuel used (g)", series: vec![Series { label: "fuel used", x: time, y: &fuel_g }] },
        ];
        figures.push(write_figure(scenario, out_dir, "", &title, FigureKind::TimeSeries(&panels))?);
        let points: Vec<(f64, f64)> = engine_rpm
            .iter()
            .zip(rows)
            .filter(|(_, row)| row.engine_torque_nm > 0.0)
            .map(|(rpm, row)| (*rpm, row.engine_torque_nm))
            .collect();
        let map_title = format!("{}: engine operating points on the BSFC map", drive_cycle.name().to_uppercase());
        figures.push(super::engine_map::bsfc_map_figure(
            scenario,
            out_dir,
            "engine",
            &map_title,
            vehicle,
            (&points, "operating points, one a second"),
        )?);
    }
    Ok((metrics, Some(run.records.to_history()?), figures))
}

/// The all-electric range (section 5.2.1, Fig. 5.3): SOC against distance
/// over the repeated cycle.
pub(super) fn electric_range(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    max_repeats: u32,
    out_dir: &Path,
) -> Result<(Metrics, Option<History>, Vec<Figure>)> {
    let drive_cycle = scenario.cycle()?;
    let built = Vehicle::from_spec(vehicle)?;
    let run = crate::sim::run_electric_range(&built, &drive_cycle, max_repeats)?;
    let range_km = units::km_from_m(run.range_m);
    let energy_kwh = units::kwh_from_j(run.battery_energy_j);
    let ended = |end: RangeEnd| f64::from(u8::from(run.end == end));
    let metrics: Metrics = vec![
        ("electric_range_km".into(), range_km),
        ("battery_energy_kwh".into(), energy_kwh),
        ("battery_energy_kwh_per_km".into(), energy_kwh / range_km),
        ("regenerated_energy_kwh".into(), units::kwh_from_j(run.regenerated_energy_j)),
        ("reached_min_soc_flag".into(), ended(RangeEnd::MinimumSoc)),
        ("trace_missed_flag".into(), ended(RangeEnd::TraceMissed)),
        ("cycle_repeats_count".into(), f64::from(run.repeats_count)),
    ];
    if run.end == RangeEnd::NotReached {
        return Err(Error::Scenario {
            scenario: scenario.spec.experiment.clone(),
            message: format!(
                "the range did not end within analysis.max_repeats = {max_repeats} repeats of {} ({range_km:.1} km driven); \
                 raise max_repeats",
                drive_cycle.name()
            ),
        });
    }
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let distance_km = run.records.series(|row| units::km_from_m(row.distance_m));
        let soc = run.records.series(|row| row.battery_soc);
        let title = format!(
            "{}: state of charge against distance, {} repeated",
            vehicle.name,
            drive_cycle.name().to_uppercase()
        );
        let curves = [Series { label: "battery SOC", x: &distance_km, y: &soc }];
        figures.push(write_figure(
            scenario,
            out_dir,
            "",
            &title,
            FigureKind::Curves { x_label: "distance (km)", y_label: "state of charge (-)", curves: &curves },
        )?);
    }
    Ok((metrics, Some(run.records.to_history()?), figures))
}
