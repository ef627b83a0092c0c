//! The battery's tables (thesis section 5.2.2, Figs. 5.4–5.6): the cell's
//! charge and discharge resistance and its open-circuit voltage against SOC
//! at each tabulated temperature, with the pack's nominal voltage and energy.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::{Error, Result};
use crate::plot::Series;
use crate::table::Table2;
use crate::units;
use crate::vehicle::build;

/// The metrics of the battery-tables analysis.
pub(super) const METRICS: [&str; 4] = [
    "battery_nominal_voltage_v",
    "battery_energy_kwh",
    "battery_mid_soc_discharge_resistance_ohm",
    "battery_mid_soc_charge_resistance_ohm",
];

pub(super) fn run(scenario: &Scenario, vehicle: &VehicleSpec, out_dir: &Path) -> Result<Outcome> {
    let spec = vehicle.battery.as_ref().ok_or_else(|| {
        Error::invalid("battery", format!("vehicle {}", vehicle.name), "the battery-tables analysis needs a [battery]")
    })?;
    let battery = build::battery(spec);
    let full = battery.energy_j(0.0, 1.0);
    let metrics = vec![
        ("battery_nominal_voltage_v".into(), full / battery.capacity_c),
        ("battery_energy_kwh".into(), units::kwh_from_j(full)),
        ("battery_mid_soc_discharge_resistance_ohm".into(), battery.resistance_ohm(0.5, 1.0)),
        ("battery_mid_soc_charge_resistance_ohm".into(), battery.resistance_ohm(0.5, -1.0)),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let soc: Vec<f64> = (0..=100).map(|i| f64::from(i) / 100.0).collect();
        // The spec's tables over temperature and SOC (the built battery
        // keeps only its own temperature's).
        let figure = |suffix: &str, title: &str, y_label: &str, values: &Vec<Vec<f64>>, scale: f64| {
            let table = Table2 { x: spec.tables.temperature_k.clone(), y: spec.tables.soc.clone(), z: values.clone() };
            let curves: Vec<(String, Vec<f64>)> = spec
                .tables
                .temperature_k
                .iter()
                .map(|kelvin| {
                    let label = format!("{:.0} °C", kelvin - 273.15);
                    (label, soc.iter().map(|s| scale * table.lookup(*kelvin, *s)).collect())
                })
                .collect();
            let series: Vec<Series> = curves.iter().map(|(label, y)| Series { label, x: &soc, y }).collect();
            let kind = FigureKind::Curves { x_label: "state of charge (-)", y_label, curves: &series };
            write_figure(scenario, out_dir, suffix, title, kind)
        };
        let tables = &spec.tables;
        let milliohm = 1000.0;
        figures.extend(figure(
            "charge-resistance",
            "Fig. 5.4: cell charge resistance",
            "resistance (mΩ)",
            &tables.charge_resistance_ohm,
            milliohm,
        )?);
        figures.extend(figure(
            "discharge-resistance",
            "Fig. 5.5: cell discharge resistance",
            "resistance (mΩ)",
            &tables.discharge_resistance_ohm,
            milliohm,
        )?);
        figures.extend(figure(
            "open-circuit-voltage",
            "Fig. 5.6: cell open-circuit voltage",
            "voltage (V)",
            &tables.open_circuit_voltage_v,
            1.0,
        )?);
    }
    Ok((metrics, None, figures))
}
