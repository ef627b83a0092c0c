//! The motor and inverter's efficiency map (thesis section 5.4.1, Fig.
//! 5.7): contours of the shaft-to-DC efficiency over speed and torque, up to
//! the torque envelope, with the envelope itself and the best point.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::{Error, Result};
use crate::plot::{Grid, MapLabels};
use crate::units::rpm_from_radps;
use crate::vehicle::build;

/// The metrics of the motor-map analysis.
pub(super) const METRICS: [&str; 5] = [
    "motor_peak_efficiency_fraction",
    "motor_peak_efficiency_speed_rpm",
    "motor_peak_efficiency_torque_nm",
    "motor_base_speed_rpm",
    "motor_max_speed_rpm",
];

/// Efficiency contour levels.
const LEVELS: [f64; 7] = [0.6, 0.7, 0.8, 0.85, 0.88, 0.9, 0.92];

pub(super) fn run(scenario: &Scenario, vehicle: &VehicleSpec, out_dir: &Path) -> Result<Outcome> {
    let spec = vehicle.motor.as_ref().ok_or_else(|| {
        Error::invalid("motor", format!("vehicle {}", vehicle.name), "the motor-map analysis needs a [motor]")
    })?;
    let motor = build::motor(spec);
    let (efficiency, speed, torque) = motor.peak_efficiency();
    let metrics = vec![
        ("motor_peak_efficiency_fraction".into(), efficiency),
        ("motor_peak_efficiency_speed_rpm".into(), rpm_from_radps(speed)),
        ("motor_peak_efficiency_torque_nm".into(), torque),
        ("motor_base_speed_rpm".into(), rpm_from_radps(motor.base_speed_radps())),
        ("motor_max_speed_rpm".into(), rpm_from_radps(motor.max_speed_radps)),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let speeds: Vec<f64> = (1..=140).map(|i| motor.max_speed_radps * f64::from(i) / 140.0).collect();
        let torques: Vec<f64> = (1..=100).map(|j| motor.peak_torque_nm * f64::from(j) / 100.0).collect();
        // Beyond the envelope the map is undefined: no contour there.
        let map: Vec<Vec<f64>> = speeds
            .iter()
            .map(|w| {
                let limit = motor.max_torque_nm(*w);
                torques.iter().map(|t| if *t > limit + 1e-9 { f64::NAN } else { motor.efficiency(*t, *w) }).collect()
            })
            .collect();
        let speeds_rpm: Vec<f64> = speeds.iter().map(|w| rpm_from_radps(*w)).collect();
        let envelope: Vec<(f64, f64)> = speeds.iter().map(|w| (rpm_from_radps(*w), motor.max_torque_nm(*w))).collect();
        let kind = FigureKind::Map {
            labels: MapLabels {
                title: "",
                x_label: "motor speed (rpm)",
                y_label: "torque (N·m)",
                z_label: "efficiency",
                points_label: "torque envelope",
            },
            grid: Grid { x: &speeds_rpm, y: &torques, z: &map },
            levels: &LEVELS,
            points: &envelope,
        };
        let title = "Fig. 5.7: motor and inverter efficiency, shaft to DC, motoring";
        figures.extend(write_figure(scenario, out_dir, "", title, kind)?);
    }
    Ok((metrics, None, figures))
}
