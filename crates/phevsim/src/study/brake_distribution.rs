//! The braking analysis of the vehicle (thesis section 6.2.1, Figs. 6.8
//! and 6.10): the ideal braking-force distribution I (eqs. 6.4–6.6), the
//! friction brakes' fixed proportioning line β (eq. 6.8) and its
//! synchronous adhesion μ0 (eq. 6.9), and for each of `adhesions` the
//! f-line and the r-line (eqs. 6.10–6.12), all normalised by the weight
//! (brakes::distribution). The f- and r-lines of one μ must meet on I at
//! z = μ; their worst miss is reported.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::brakes::distribution::BrakingGeometry;
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::error::Result;
use crate::plot::Series;
use crate::results::Metrics;
use crate::units::GRAVITY_MPS2;
use crate::vehicle::build;

pub(super) const METRICS: [&str; 5] = [
    "front_brake_share_fraction",
    "synchronous_adhesion",
    "ideal_front_share_at_half_g_fraction",
    "static_front_load_fraction",
    "max_f_r_line_meeting_error_n",
];

/// Where the f-line and the r-line of `adhesion` cross, (front, rear) N:
/// both are straight lines in the front force.
pub(crate) fn f_r_crossing_n(geometry: &BrakingGeometry, adhesion: f64) -> (f64, f64) {
    let f_at = |front: f64| geometry.f_line_rear_n(adhesion, front);
    let r_at = |front: f64| geometry.r_line_rear_n(adhesion, front);
    let (f_slope, r_slope) = (f_at(1.0) - f_at(0.0), r_at(1.0) - r_at(0.0));
    let front = (r_at(0.0) - f_at(0.0)) / (f_slope - r_slope);
    (front, f_at(front))
}

pub(super) fn run(scenario: &Scenario, spec: &VehicleSpec, adhesions: &[f64], out_dir: &Path) -> Result<Outcome> {
    let regen = build::regen_controller(spec);
    let (geometry, beta) = (regen.geometry, regen.friction_front_share);
    let weight = spec.chassis.mass_kg * GRAVITY_MPS2;
    let meeting_error = adhesions
        .iter()
        .map(|mu| {
            let (front, rear) = f_r_crossing_n(&geometry, *mu);
            let ideal = geometry.ideal_forces_n(*mu);
            (front - ideal.front_n).hypot(rear - ideal.rear_n)
        })
        .fold(0.0, f64::max);
    let half_g = geometry.ideal_forces_n(0.5);
    let metrics: Metrics = vec![
        ("front_brake_share_fraction".into(), beta),
        ("synchronous_adhesion".into(), geometry.synchronous_adhesion(beta)),
        ("ideal_front_share_at_half_g_fraction".into(), half_g.front_n / half_g.total_n()),
        ("static_front_load_fraction".into(), geometry.axle_loads_n(0.0).front_n / weight),
        ("max_f_r_line_meeting_error_n".into(), meeting_error),
    ];
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let decelerations: Vec<f64> = (0..=60).map(|i| f64::from(i) * 0.02).collect();
        let ideal: Vec<_> = decelerations.iter().map(|z| geometry.ideal_forces_n(*z)).collect();
        let ideal_front: Vec<f64> = ideal.iter().map(|forces| forces.front_n / weight).collect();
        let ideal_rear: Vec<f64> = ideal.iter().map(|forces| forces.rear_n / weight).collect();
        let beta_line: Vec<_> = decelerations.iter().map(|z| geometry.proportioned_n(beta, *z)).collect();
        let beta_front: Vec<f64> = beta_line.iter().map(|forces| forces.front_n / weight).collect();
        let beta_rear: Vec<f64> = beta_line.iter().map(|forces| forces.rear_n / weight).collect();
        // Each f-line from where it leaves the rear-force axis (F_br = 0)
        // to I; each r-line from the front-force axis (F_bf = 0) to I.
        let mut lines: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
        for mu in adhesions {
            let (meet_front, _) = f_r_crossing_n(&geometry, *mu);
            let f_start = -geometry.f_line_rear_n(*mu, 0.0)
                / (geometry.f_line_rear_n(*mu, 1.0) - geometry.f_line_rear_n(*mu, 0.0));
            let points = |from: f64, line: &dyn Fn(f64) -> f64| -> (Vec<f64>, Vec<f64>) {
                (0..=20)
                    .map(|i| from + (meet_front - from) * f64::from(i) / 20.0)
                    .map(|front| (front / weight, line(front) / weight))
                    .unzip()
            };
            let (x, y) = points(f_start, &|front| geometry.f_line_rear_n(*mu, front));
            lines.push((format!("f-line, μ = {mu}"), x, y));
            let (x, y) = points(0.0, &|front| geometry.r_line_rear_n(*mu, front));
            lines.push((format!("r-line, μ = {mu}"), x, y));
        }
        let mut curves = vec![
            Series { label: "ideal distribution I", x: &ideal_front, y: &ideal_rear },
            Series { label: "fixed proportioning β", x: &beta_front, y: &beta_rear },
        ];
        curves.extend(lines.iter().map(|(label, x, y)| Series { label, x, y }));
        let kind = FigureKind::Curves {
            x_label: "front braking force / weight (-)",
            y_label: "rear braking force / weight (-)",
            curves: &curves,
        };
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, kind)?);
    }
    Ok((metrics, None, figures))
}

#[cfg(test)]
mod tests {
    use super::f_r_crossing_n;
    use crate::vehicle::build;

    #[test]
    fn the_f_and_r_lines_of_each_adhesion_cross_on_the_ideal_curve() {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let geometry = build::regen_controller(&spec).geometry;
        for mu in [0.1, 0.3, 0.5, 0.8, 1.0, 1.2] {
            let (front, rear) = f_r_crossing_n(&geometry, mu);
            let ideal = geometry.ideal_forces_n(mu);
            assert!((front - ideal.front_n).abs() < 1e-6 * ideal.total_n(), "{mu}: {front} vs {}", ideal.front_n);
            assert!((rear - ideal.rear_n).abs() < 1e-6 * ideal.total_n(), "{mu}: {rear} vs {}", ideal.rear_n);
        }
    }
}
