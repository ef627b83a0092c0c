//! The integrated hybrid controller's sensitivity to the battery's SOC
//! (thesis section 6.1.2, Figs. 6.4–6.5): the hybrid backward over the
//! input cycle, in the scenario's mode, from each of `battery_socs` (the
//! ultracapacitor from `[initial]`, full by default). Reported per SOC:
//! the engine's crankshaft work (driving), the motor's air-gap work (net
//! of what it generates) and the fuel; and
//! whether the engine's work falls as the SOC rises, as eq. 6.2 intends.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::{Error, Result};
use crate::plot::{Panel, Series};
use crate::results::Metrics;
use crate::sim::{run_backward, InitialCharge};
use crate::units;
use crate::vehicle::{Powertrain, Vehicle};

const PER_SOC: [&str; 3] = ["soc_{}_engine_work_kwh", "soc_{}_motor_work_kwh", "soc_{}_fuel_l_per_100km"];

/// A SOC as a metric suffix: 0.35 → "35".
fn suffix(soc: f64) -> String {
    format!("{:.0}", 100.0 * soc)
}

pub(super) fn metrics(battery_socs: &[f64]) -> Vec<String> {
    battery_socs
        .iter()
        .flat_map(|soc| PER_SOC.iter().map(move |pattern| pattern.replace("{}", &suffix(*soc))))
        .chain(["engine_work_falls_as_soc_rises_flag".to_string()])
        .collect()
}

pub(super) fn run(scenario: &Scenario, spec: &VehicleSpec, battery_socs: &[f64], out_dir: &Path) -> Result<Outcome> {
    let vehicle = Vehicle::from_spec(spec)?;
    let Powertrain::ThroughTheRoad { bus, .. } = &vehicle.powertrain else {
        return Err(Error::invalid(
            "analysis.kind",
            "\"hybrid-soc-sweep\"",
            format!("vehicle {}: drives a through-the-road hybrid; this is a {}", spec.name, vehicle.powertrain.name()),
        ));
    };
    let drive_cycle = scenario.cycle()?;
    let ultracapacitor_soc = super::common::initial_charge(scenario, bus).ultracapacitor_soc;
    let mut metrics: Metrics = Vec::new();
    let mut engine_work = Vec::new();
    let mut traces = Vec::new();
    let mut time = Vec::new();
    for soc in battery_socs {
        let run = run_backward(&vehicle, &drive_cycle, Some(InitialCharge { battery_soc: *soc, ultracapacitor_soc }))?;
        let records = &run.records;
        if time.is_empty() {
            time = records.time_s().to_vec();
        }
        // One row per interval of the cycle.
        let steps = drive_cycle.time_s().windows(2).map(|pair| pair[1] - pair[0]);
        let (mut engine_j, mut motor_j) = (0.0, 0.0);
        for (row, step) in records.rows().iter().zip(steps) {
            engine_j += (row.engine_torque_nm * row.engine_speed_radps).max(0.0) * step;
            motor_j += row.motor_torque_nm * row.motor_speed_radps * step;
        }
        let fuel = units::l_per_100km_from_volume(run.fuel_kg / spec.fuel_density_kg_per_l(), run.distance_m);
        let label = suffix(*soc);
        metrics.extend([
            (format!("soc_{label}_engine_work_kwh"), units::kwh_from_j(engine_j)),
            (format!("soc_{label}_motor_work_kwh"), units::kwh_from_j(motor_j)),
            (format!("soc_{label}_fuel_l_per_100km"), fuel),
        ]);
        engine_work.push((*soc, engine_j));
        traces.push((
            format!("battery SOC {soc:.2}"),
            records.series(|row| row.engine_torque_nm * row.engine_on_flag),
            records.series(|row| row.motor_torque_nm),
        ));
    }
    let mut by_soc = engine_work.clone();
    by_soc.sort_by(|a, b| a.0.total_cmp(&b.0));
    let falls = by_soc.windows(2).all(|pair| pair[1].1 <= pair[0].1 * (1.0 + 1e-9));
    metrics.push(("engine_work_falls_as_soc_rises_flag".into(), f64::from(u8::from(falls))));
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        for (suffix, y_label, pick) in [("engine", "engine torque (N m)", 0), ("motor", "motor torque (N m)", 1)] {
            let series: Vec<Series> = traces
                .iter()
                .map(|(label, engine, motor)| Series { label, x: &time, y: if pick == 0 { engine } else { motor } })
                .collect();
            let title = format!("{}: {} torque at each battery SOC", scenario.spec.title, suffix);
            let panels = [Panel { y_label, series }];
            figures.extend(write_figure(scenario, out_dir, suffix, &title, FigureKind::TimeSeries(&panels))?);
        }
    }
    Ok((metrics, None, figures))
}
