//! Validation rows: each metric beside the thesis's and the real world's
//! value, with the relative tolerance it is checked against.

use serde::Serialize;

use crate::config::scenario::ScenarioSpec;
use crate::results::Metrics;
use crate::units;

/// The tolerance a row is checked against.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tolerance {
    /// `thesis`, `empirical` or `analytic`.
    pub against: &'static str,
    /// Largest accepted |phevsim − reference| / |reference|.
    pub relative: f64,
}

/// One line of validation.json and docs/VALIDATION.md.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationRow {
    pub experiment: String,
    pub quantity: String,
    pub unit: &'static str,
    pub thesis: Option<f64>,
    pub empirical: Option<f64>,
    /// An analytic reference value, where the check has one.
    pub analytic: Option<f64>,
    pub phevsim: f64,
    pub tolerance: Option<Tolerance>,
    /// `None` when there is no tolerance to check.
    pub pass: Option<bool>,
}

/// Relative error of `value` against `reference`; against a zero
/// reference, the absolute value.
pub fn relative_error(value: f64, reference: f64) -> f64 {
    if reference == 0.0 {
        value.abs()
    } else {
        (value - reference).abs() / reference.abs()
    }
}

/// The rows for a scenario's metrics.
pub(super) fn rows(spec: &ScenarioSpec, metrics: &Metrics) -> Vec<ValidationRow> {
    metrics
        .iter()
        .map(|(name, value)| {
            let thesis = spec.thesis.get(name);
            let empirical = spec.empirical.get(name);
            let analytic = spec.analytic.get(name);
            // Validation allows at most one tolerance per quantity.
            let tolerance = [
                ("thesis", thesis.map(|r| (r.value, r.tolerance))),
                ("empirical", empirical.map(|r| (r.value, r.tolerance))),
                ("analytic", analytic.map(|r| (r.value, r.tolerance))),
            ]
            .into_iter()
            .find_map(|(against, reference)| match reference {
                Some((reference, Some(relative))) => Some((Tolerance { against, relative }, reference)),
                _ => None,
            });
            let pass = tolerance.as_ref().map(|(tolerance, reference)| {
                value.is_finite() && relative_error(*value, *reference) <= tolerance.relative
            });
            ValidationRow {
                experiment: spec.experiment.clone(),
                quantity: name.clone(),
                unit: units::unit_of_name(name),
                thesis: thesis.map(|reference| reference.value),
                empirical: empirical.map(|reference| reference.value),
                analytic: analytic.map(|reference| reference.value),
                phevsim: *value,
                tolerance: tolerance.map(|(tolerance, _)| tolerance),
                pass,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::scenario::ScenarioSpec;

    #[test]
    fn rows_check_the_one_tolerance_given() {
        let spec: ScenarioSpec = crate::config::parse_toml(
            "s",
            r#"
experiment = "table-4.1"
title = "t"
chapter = "4"
input = { kind = "cycle", cycle = "udds" }
analysis = { kind = "cycle-statistics", convention = "thesis" }
[thesis]
distance_km = { value = 12.0, tolerance = 0.01 }
duration_s = { value = 1369.0 }
[empirical]
max_speed_kmph = { value = 90.0, tolerance = 0.001, source = "test" }
"#,
        )
        .unwrap();
        let metrics = vec![
            ("distance_km".to_string(), 11.99),
            ("duration_s".to_string(), 1369.0),
            ("max_speed_kmph".to_string(), 91.25),
            ("mean_speed_kmph".to_string(), 31.5),
        ];
        let rows = rows(&spec, &metrics);
        assert_eq!(rows[0].pass, Some(true));
        assert_eq!(rows[0].tolerance.as_ref().unwrap().against, "thesis");
        assert_eq!(rows[0].unit, "km");
        assert_eq!(rows[1].pass, None);
        assert_eq!(rows[1].thesis, Some(1369.0));
        assert_eq!(rows[2].pass, Some(false));
        assert_eq!(rows[2].tolerance.as_ref().unwrap().against, "empirical");
        assert_eq!(rows[3].thesis, None);
        assert!((relative_error(0.5, 0.0) - 0.5).abs() < 1e-12);
    }
}
