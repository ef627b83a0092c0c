//! The all-electric range (section 5.2.1, Fig. 5.3): SOC against
//! distance over the repeated cycle.

use std::path::Path;

use super::common::{write_figure, Figure, FigureKind};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::{Error, Result};
use crate::plot::Series;
use crate::results::{History, Metrics};
use crate::sim::RangeEnd;
use crate::units;
use crate::vehicle::Vehicle;

/// The metrics of the electric-range analysis.
pub(super) const METRICS: [&str; 7] = [
    "electric_range_km",
    "battery_energy_kwh",
    "battery_energy_kwh_per_km",
    "regenerated_energy_kwh",
    "reached_min_soc_flag",
    "trace_missed_flag",
    "cycle_repeats_count",
];

/// The all-electric range (section 5.2.1, Fig. 5.3): SOC against distance
/// over the repeated cycle.
pub(super) fn run(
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
        // Too few repeats is the scenario's input, named by its key.
        return Err(Error::invalid(
            "analysis.max_repeats",
            max_repeats,
            format!(
                "the range did not end within {max_repeats} repeats of {} ({range_km:.1} km driven); raise it",
                drive_cycle.name()
            ),
        )
        .in_file(&scenario.path));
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
        figures.extend(write_figure(
            scenario,
            out_dir,
            "",
            &title,
            FigureKind::Curves { x_label: "distance (km)", y_label: "state of charge (-)", curves: &curves },
        )?);
    }
    Ok((metrics, Some(run.records.to_history()?), figures))
}
