//! Engine on/off at a constant low speed (thesis section 6.1.2, Fig. 6.6):
//! the hybrid backward at `speed_mps` for `duration_s` in the scenario's
//! mode from `[initial]`'s SOCs, its engine stopped and started by the
//! supervisor (control::hybrid), against the same run with the engine kept
//! idling wherever the supervisor stops it: at idle speed, declutched, at
//! no brake torque, burning its idle fuel, the fuel the thesis says on/off
//! saves. The idling engine never starts, so the saving is the idle fuel
//! less the starts' fuel.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::cycle::DriveCycle;
use crate::error::{Error, Result};
use crate::plot::{Panel, Series};
use crate::results::Metrics;
use crate::sim::run_backward;
use crate::units;
use crate::vehicle::{Powertrain, Vehicle};

pub(super) const METRICS: [&str; 7] = [
    "engine_on_time_s",
    "engine_starts_count",
    "fuel_with_on_off_kg",
    "fuel_kept_idling_kg",
    "fuel_saved_kg",
    "fuel_with_on_off_l_per_100km",
    "fuel_saved_l_per_100km",
];

pub(super) fn run(
    scenario: &Scenario,
    spec: &VehicleSpec,
    (speed_mps, duration_s): (f64, f64),
    out_dir: &Path,
) -> Result<Outcome> {
    let vehicle = Vehicle::from_spec(spec)?;
    let Powertrain::ThroughTheRoad { engine, bus, .. } = &vehicle.powertrain else {
        return Err(Error::invalid(
            "analysis.kind",
            "\"engine-on-off\"",
            format!("vehicle {}: drives a through-the-road hybrid; this is a {}", spec.name, vehicle.powertrain.name()),
        ));
    };
    let steps = duration_s.ceil() as usize;
    let time: Vec<f64> = (0..=steps).map(|i| (i as f64).min(duration_s)).collect();
    let constant = DriveCycle::new("constant speed", time, vec![speed_mps; steps + 1], None)?;
    let run = run_backward(&vehicle, &constant, Some(super::common::initial_charge(scenario, bus)))?;
    let records = &run.records;
    let idle_kg_per_s = engine.engine.fuel_rate_kg_per_s(engine.engine.idle_speed_radps, 0.0);
    let mut kept_idling_kg = 0.0;
    let mut idling_used_g = Vec::with_capacity(records.len());
    // One row per interval of the cycle.
    let intervals = constant.time_s().windows(2).map(|pair| pair[1] - pair[0]);
    for (row, step) in records.rows().iter().zip(intervals) {
        let rate = if row.engine_on_flag > 0.0 { row.fuel_rate_kg_per_s } else { idle_kg_per_s };
        idling_used_g.push(1000.0 * kept_idling_kg);
        kept_idling_kg += rate * step;
    }
    let saved_kg = kept_idling_kg - run.fuel_kg;
    let per_100km =
        |fuel_kg: f64| units::l_per_100km_from_volume(fuel_kg / spec.fuel_density_kg_per_l(), run.distance_m);
    let metrics: Metrics = vec![
        ("engine_on_time_s".into(), run.engine_on_time_s),
        ("engine_starts_count".into(), f64::from(run.engine_starts_count)),
        ("fuel_with_on_off_kg".into(), run.fuel_kg),
        ("fuel_kept_idling_kg".into(), kept_idling_kg),
        ("fuel_saved_kg".into(), saved_kg),
        ("fuel_with_on_off_l_per_100km".into(), per_100km(run.fuel_kg)),
        ("fuel_saved_l_per_100km".into(), per_100km(saved_kg)),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let time = records.time_s();
        let on = records.series(|row| row.engine_on_flag);
        let used_g = records.series(|row| 1000.0 * row.fuel_used_kg);
        let soc = records.series(|row| row.battery_soc);
        let panels = [
            Panel { y_label: "engine on (1) / off (0)", series: vec![Series { label: "engine", x: time, y: &on }] },
            Panel {
                y_label: "fuel used (g)",
                series: vec![
                    Series { label: "engine on/off", x: time, y: &used_g },
                    Series { label: "engine kept idling", x: time, y: &idling_used_g },
                ],
            },
            Panel { y_label: "battery SOC (-)", series: vec![Series { label: "battery", x: time, y: &soc }] },
        ];
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, Some(records.to_history()?), figures))
}
