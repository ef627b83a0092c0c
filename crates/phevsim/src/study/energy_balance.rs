//! Energy bookkeeping with no aero and no rolling resistance: the
//! mechanical energy lost against the tire-slip and roll-damper
//! dissipation (model check).

use std::path::Path;

use super::common::{common_metrics, options, plant, write_figure, FigureKind, Outcome};
use crate::chassis::{VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::control::steer::SteerInput;
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::sim::run_dynamic;

/// The analysis's own metrics, after the dynamic ones.
pub(super) const METRICS: [&str; 4] =
    ["mechanical_energy_lost_j", "dissipated_energy_j", "max_energy_drift_fraction", "energy_balance_error_fraction"];

pub(super) fn energy_balance(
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
        figures.extend(write_figure(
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
