//! Magic Formula curves at several loads (Fig. 3.2): the longitudinal and
//! lateral pure-slip forces, their peaks and the cornering stiffness.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::{Error, Result};
use crate::plot::Series;
use crate::results::Metrics;
use crate::tire::{first_peak, longitudinal_set};
use crate::vehicle::build;

/// A load as a metric-name label: 2000 N is `2kn`.
pub(super) fn load_label(load_n: f64) -> String {
    let kilonewtons = load_n / 1000.0;
    if kilonewtons.fract() == 0.0 {
        format!("{kilonewtons:.0}kn")
    } else {
        format!("{}kn", kilonewtons.to_string().replace('.', "p"))
    }
}

/// The metrics: four per load.
pub(super) fn metrics(loads_n: &[f64]) -> Vec<String> {
    loads_n
        .iter()
        .flat_map(|load| {
            let label = load_label(*load);
            [
                format!("peak_longitudinal_force_{label}_n"),
                format!("slip_at_peak_{label}_percent"),
                format!("peak_lateral_force_{label}_n"),
                format!("cornering_stiffness_{label}_n_per_deg"),
            ]
        })
        .collect()
}

pub(super) fn tire_curves(
    scenario: &Scenario,
    vehicle: &VehicleSpec,
    loads_n: &[f64],
    coefficients: Option<&str>,
    out_dir: &Path,
) -> Result<Outcome> {
    let mut tire = build::tire(vehicle)?;
    if let Some(name) = coefficients {
        tire.longitudinal = longitudinal_set(name)
            .ok_or_else(|| Error::invalid("analysis.longitudinal_coefficients", name, "unknown coefficient set"))?;
    }
    let slips: Vec<f64> = (0..=200).map(|i| f64::from(i) * 0.5).collect();
    let angles: Vec<f64> = (0..=150).map(|i| f64::from(i) * 0.1).collect();
    let mut metrics = Metrics::new();
    let mut longitudinal_curves = Vec::new();
    let mut lateral_curves = Vec::new();
    for &load in loads_n {
        let label = load_label(load);
        let (slip_at_peak, peak) = first_peak(|slip| tire.pure_longitudinal_force_n(load, slip), 1.0);
        let (_, lateral_peak) = first_peak(|angle| -tire.pure_lateral_force_n(load, angle), 0.5);
        metrics.push((format!("peak_longitudinal_force_{label}_n"), peak));
        metrics.push((format!("slip_at_peak_{label}_percent"), slip_at_peak * 100.0));
        metrics.push((format!("peak_lateral_force_{label}_n"), lateral_peak));
        metrics.push((
            format!("cornering_stiffness_{label}_n_per_deg"),
            tire.cornering_stiffness_n_per_rad(load).to_radians(),
        ));
        longitudinal_curves.push((
            format!("Fz = {} kN", load / 1000.0),
            slips.iter().map(|s| tire.pure_longitudinal_force_n(load, s / 100.0)).collect::<Vec<f64>>(),
        ));
        lateral_curves.push((
            format!("Fz = {} kN", load / 1000.0),
            angles.iter().map(|a| -tire.pure_lateral_force_n(load, a.to_radians())).collect::<Vec<f64>>(),
        ));
    }
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let series: Vec<Series> = longitudinal_curves.iter().map(|(label, y)| Series { label, x: &slips, y }).collect();
        let title = "Longitudinal force against slip ratio (Magic Formula, Table A.2)";
        figures.extend(write_figure(
            scenario,
            out_dir,
            "",
            title,
            FigureKind::Curves { x_label: "slip ratio (%)", y_label: "longitudinal force Fx (N)", curves: &series },
        )?);
        let series: Vec<Series> = lateral_curves.iter().map(|(label, y)| Series { label, x: &angles, y }).collect();
        let title = "Lateral force against slip angle (Bakker, Nyborg & Pacejka 1987)";
        figures.extend(write_figure(
            scenario,
            out_dir,
            "lateral",
            title,
            FigureKind::Curves { x_label: "slip angle (deg)", y_label: "lateral force -Fy (N)", curves: &series },
        )?);
    }
    Ok((metrics, None, figures))
}
