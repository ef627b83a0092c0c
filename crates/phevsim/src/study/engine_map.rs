//! The engine-map analysis: the full-load curve and the brake-specific fuel
//! consumption map of the vehicle's engine (powertrain::engine), with its
//! best point, peak torque and power, and idle fuel.

use std::path::Path;

use super::common::{write_figure, FigureKind};
use crate::config::scenario::Scenario;
use crate::config::vehicle::{EngineSpec, VehicleSpec};
use crate::plot::{Grid, MapLabels};
use crate::results::{History, Metrics};
use crate::units::{g_per_kwh_from_kg_per_j, l_per_h_from_kg_per_s, radps_from_rpm, rpm_from_radps};

use super::Figure;
use crate::vehicle::build;

/// The metrics of the engine-map analysis.
pub(super) const METRICS: [&str; 7] = [
    "best_bsfc_g_per_kwh",
    "best_bsfc_speed_rpm",
    "best_bsfc_torque_nm",
    "peak_torque_nm",
    "peak_power_w",
    "peak_power_speed_rpm",
    "idle_fuel_rate_l_per_h",
];

/// The vehicle's engine, or an error naming the vehicle.
fn engine_spec(vehicle: &VehicleSpec) -> crate::error::Result<&EngineSpec> {
    vehicle.engine.as_ref().ok_or_else(|| {
        crate::error::Error::invalid("engine", format!("vehicle {}", vehicle.name), "the engine map needs an [engine]")
    })
}

/// BSFC contour levels, g/kWh.
const LEVELS_G_PER_KWH: [f64; 9] = [250.0, 260.0, 275.0, 300.0, 350.0, 400.0, 500.0, 700.0, 1000.0];

pub(super) fn run(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    out_dir: &Path,
) -> crate::error::Result<(Metrics, Option<History>, Vec<Figure>)> {
    let spec = engine_spec(vehicle)?;
    let engine = build::engine(spec);
    let (best_speed, best_torque, best_bsfc) = engine.best_efficiency_point();
    let speeds_rpm: Vec<f64> =
        (0..).map(|i| spec.idle_speed_rpm + 25.0 * f64::from(i)).take_while(|n| *n <= spec.redline_rpm).collect();
    let full_load: Vec<f64> = speeds_rpm.iter().map(|n| engine.full_load_torque_nm(radps_from_rpm(*n))).collect();
    let (peak_torque, _) =
        full_load.iter().zip(&speeds_rpm).fold(
            (0.0_f64, 0.0),
            |best, (t, n)| {
                if *t > best.0 {
                    (*t, *n)
                } else {
                    best
                }
            },
        );
    let (peak_power, peak_power_speed) = full_load.iter().zip(&speeds_rpm).fold((0.0_f64, 0.0), |best, (t, n)| {
        let power = t * radps_from_rpm(*n);
        if power > best.0 {
            (power, *n)
        } else {
            best
        }
    });
    let idle = engine.idle_speed_radps;
    let metrics: Metrics = vec![
        ("best_bsfc_g_per_kwh".into(), g_per_kwh_from_kg_per_j(best_bsfc)),
        ("best_bsfc_speed_rpm".into(), rpm_from_radps(best_speed)),
        ("best_bsfc_torque_nm".into(), best_torque),
        ("peak_torque_nm".into(), peak_torque),
        ("peak_power_w".into(), peak_power),
        ("peak_power_speed_rpm".into(), peak_power_speed),
        (
            "idle_fuel_rate_l_per_h".into(),
            l_per_h_from_kg_per_s(engine.fuel_rate_kg_per_s(idle, 0.0), spec.fuel_density_kg_per_l),
        ),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let curve: Vec<(f64, f64)> = speeds_rpm.iter().copied().zip(full_load.iter().copied()).step_by(4).collect();
        let title = format!("{}: brake-specific fuel consumption", scenario.spec.title);
        figures.extend(bsfc_map_figure(scenario, out_dir, "", &title, vehicle, (&curve, "full-load torque"))?);
    }
    Ok((metrics, None, figures))
}

/// The engine's BSFC contours over speed and torque, up to its full-load
/// curve, with `points` (rpm, N·m) marked and labelled.
pub(super) fn bsfc_map_figure(
    scenario: &Scenario,
    out_dir: &Path,
    suffix: &str,
    title: &str,
    vehicle: &VehicleSpec,
    points: (&[(f64, f64)], &str),
) -> crate::error::Result<Option<Figure>> {
    let spec = engine_spec(vehicle)?;
    let engine = build::engine(spec);
    let map_speeds: Vec<f64> =
        (0..).map(|i| spec.idle_speed_rpm + 100.0 * f64::from(i)).take_while(|n| *n <= spec.redline_rpm).collect();
    let top = (spec.peak_torque_nm / 10.0).ceil() * 10.0;
    let torques: Vec<f64> = (0..=100).map(|i| top * f64::from(i) / 100.0).collect();
    // Above the full-load curve the map is undefined: no contour there.
    let bsfc: Vec<Vec<f64>> = map_speeds
        .iter()
        .map(|n| {
            let speed = radps_from_rpm(*n);
            let limit = engine.full_load_torque_nm(speed);
            torques
                .iter()
                .map(|t| {
                    if *t > limit + 1e-9 {
                        f64::NAN
                    } else {
                        g_per_kwh_from_kg_per_j(engine.brake_specific_fuel_kg_per_j(speed, *t)).min(1.0e4)
                    }
                })
                .collect()
        })
        .collect();
    write_figure(
        scenario,
        out_dir,
        suffix,
        title,
        FigureKind::Map {
            labels: MapLabels {
                title: "",
                x_label: "engine speed (rpm)",
                y_label: "brake torque (N·m)",
                z_label: "BSFC (g/kWh)",
                points_label: points.1,
            },
            grid: Grid { x: &map_speeds, y: &torques, z: &bsfc },
            levels: &LEVELS_G_PER_KWH,
            points: points.0,
        },
    )
}
