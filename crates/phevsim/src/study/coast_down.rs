//! A coast-down against its closed-form solution (model check).

use std::path::Path;

use super::common::{common_metrics, options, plant, write_figure, FigureKind, Outcome};
use crate::chassis::{VehicleModel, WheelCommand};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::Result;
use crate::plot::{Panel, Series};
use crate::sim::run_dynamic;
use crate::units::GRAVITY_MPS2;

/// The analysis's own metrics, after the dynamic ones.
pub(super) const METRICS: [&str; 2] = ["analytic_final_speed_mps", "max_speed_error_fraction"];

pub(super) fn coast_down(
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
        figures.extend(write_figure(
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
