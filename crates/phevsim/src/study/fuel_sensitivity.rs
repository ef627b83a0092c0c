//! The engine's steady fuel rate over a grid of throttles and vehicle
//! speeds (thesis section 6.1.1, Figs. 6.2–6.3), the evidence the thesis
//! uses to place engine on/off: fuel against speed at a held throttle, and
//! against throttle at a held speed.
//!
//! Each point is the vehicle cruising at v in the gear its shift schedule
//! settles on for (v, throttle), the converter coupled (engine speed
//! v/r·i, at least idle), the engine at the torque the throttle gives:
//! T = θ·(T_full + T_friction) − T_friction (the inverse of
//! `EngineDrive::throttle_fraction`). The sensitivity to each variable is
//! the spread (max − min)/mean of the fuel rate along it, averaged over
//! the other.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::{Scenario, SweptQuantity};
use crate::config::vehicle::VehicleSpec;
use crate::control::shift_logic::ShiftState;
use crate::error::{Error, Result};
use crate::plot::Series;
use crate::results::Metrics;
use crate::vehicle::{EngineDrive, Vehicle};

pub(super) const METRICS: [&str; 5] = [
    "speed_spread_fraction",
    "throttle_spread_fraction",
    "throttle_to_speed_spread_ratio",
    "min_fuel_rate_g_per_s",
    "max_fuel_rate_g_per_s",
];

/// Ticks of the schedule, 1 s each, to settle its gear.
const SETTLE_TICKS: usize = 30;

/// The steady fuel rate at `speed_mps` and `throttle`, kg/s.
pub(crate) fn steady_fuel_rate_kg_per_s(drive: &EngineDrive, speed_mps: f64, throttle: f64) -> f64 {
    let mut shift = ShiftState::default();
    for _ in 0..SETTLE_TICKS {
        shift = drive.schedule.tick(shift, 1.0, speed_mps, throttle);
    }
    let engine = &drive.engine;
    let ratio = drive.transmission.overall_ratio(shift.gear);
    let speed = (speed_mps / drive.rolling_radius_m * ratio).clamp(engine.idle_speed_radps, engine.redline_radps);
    let friction = engine.friction_torque_nm(speed);
    let torque = throttle * (engine.full_load_torque_nm(speed) + friction) - friction;
    engine.fuel_rate_kg_per_s(speed, torque)
}

/// (max − min)/mean of `values`.
fn spread(values: &[f64]) -> f64 {
    let (low, high) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    if mean > 0.0 {
        (high - low) / mean
    } else {
        0.0
    }
}

pub(super) fn run(
    scenario: &Scenario,
    spec: &VehicleSpec,
    sweep: SweptQuantity,
    (throttles, speeds): (&[f64], &[f64]),
    out_dir: &Path,
) -> Result<Outcome> {
    let vehicle = Vehicle::from_spec(spec)?;
    let drive = vehicle.powertrain.engine().ok_or_else(|| {
        Error::invalid("engine", format!("vehicle {}", spec.name), "the fuel-sensitivity analysis needs an engine")
    })?;
    // g/s, [throttle][speed].
    let grid: Vec<Vec<f64>> = throttles
        .iter()
        .map(|throttle| speeds.iter().map(|v| 1000.0 * steady_fuel_rate_kg_per_s(drive, *v, *throttle)).collect())
        .collect();
    let along_speed = grid.iter().map(|row| spread(row)).sum::<f64>() / grid.len() as f64;
    let columns: Vec<Vec<f64>> = (0..speeds.len()).map(|j| grid.iter().map(|row| row[j]).collect()).collect();
    let along_throttle = columns.iter().map(|column| spread(column)).sum::<f64>() / columns.len() as f64;
    let flat = grid.iter().flatten();
    let metrics: Metrics = vec![
        ("speed_spread_fraction".into(), along_speed),
        ("throttle_spread_fraction".into(), along_throttle),
        ("throttle_to_speed_spread_ratio".into(), along_throttle / along_speed.max(1e-12)),
        ("min_fuel_rate_g_per_s".into(), flat.clone().fold(f64::INFINITY, |low, v| low.min(*v))),
        ("max_fuel_rate_g_per_s".into(), flat.fold(0.0, |high, v| high.max(*v))),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let throttle_percent: Vec<f64> = throttles.iter().map(|t| 100.0 * t).collect();
        let (labels, x, lines, x_label): (Vec<String>, &[f64], &[Vec<f64>], &str) = match sweep {
            SweptQuantity::Speed => (
                throttles.iter().map(|t| format!("throttle {:.0} %", 100.0 * t)).collect(),
                speeds,
                &grid,
                "vehicle speed (m/s)",
            ),
            SweptQuantity::Throttle => {
                (speeds.iter().map(|v| format!("{v:.0} m/s")).collect(), &throttle_percent, &columns, "throttle (%)")
            }
        };
        let curves: Vec<Series> = labels.iter().zip(lines).map(|(label, y)| Series { label, x, y }).collect();
        let kind = FigureKind::Curves { x_label, y_label: "fuel rate (g/s)", curves: &curves };
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, kind)?);
    }
    Ok((metrics, None, figures))
}

#[cfg(test)]
mod tests {
    use super::steady_fuel_rate_kg_per_s;
    use crate::vehicle::Vehicle;

    #[test]
    fn a_wider_throttle_burns_more_at_any_speed() {
        let vehicle = Vehicle::builtin("pacifica-stock").expect("builds");
        let drive = vehicle.powertrain.engine().expect("an engine");
        for speed in [5.0, 15.0, 30.0] {
            let rates: Vec<f64> =
                [0.0, 0.25, 0.5, 1.0].iter().map(|t| steady_fuel_rate_kg_per_s(drive, speed, *t)).collect();
            assert!(rates.windows(2).all(|pair| pair[1] > pair[0]), "{speed}: {rates:?}");
        }
    }
}
