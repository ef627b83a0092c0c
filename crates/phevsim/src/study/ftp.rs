//! The FTP's cold start, estimated on a warm run of its schedule (UDDS;
//! docs/DECISIONS.md D66).
//!
//! EPA's city figure weights the cold-start test (bags 1 and 2) by 0.43 and
//! the hot-start test (bags 3 and 2) by 0.57 (40 CFR 86.144, used by 40 CFR
//! 600.113); bag 3 drives bag 1's 505 s again, started hot, and the two tests
//! cover the same distance. With bag 1 burning r times what bag 3 does, the
//! city fuel per distance is the warm run's times 1 + 0.43·(r − 1)·s, where s
//! is the warm run's share of its fuel burnt in bag 1's span. The cold
//! start's share of the city figure is that excess over the whole.

use crate::config::scenario::FtpColdStartSpec;
use crate::error::{Error, Result};
use crate::results::Metrics;

/// The metrics an analysis with `ftp_cold_start` adds.
pub(super) const METRICS: [&str; 3] = ["bag_1_fuel_fraction", "cold_start_share_fraction", "ftp_city_fuel_l_per_100km"];

/// The cold-start test's weight in the FTP city figure (40 CFR 86.144).
const COLD_START_TEST_WEIGHT: f64 = 0.43;

/// The cold start's metrics from a warm run's cumulative fuel `fuel_used_kg`
/// at the increasing times `time_s` (the first at the cycle's start, the last
/// at its end) and its fuel per distance `warm_l_per_100km`.
pub(super) fn metrics(
    spec: &FtpColdStartSpec,
    time_s: &[f64],
    fuel_used_kg: &[f64],
    warm_l_per_100km: f64,
) -> Result<Metrics> {
    let (start, end) = (time_s.first().copied().unwrap_or(0.0), time_s.last().copied().unwrap_or(0.0));
    let bag_end = start + spec.bag_1_duration_s;
    if bag_end >= end {
        return Err(Error::invalid(
            "analysis.ftp_cold_start.bag_1_duration_s",
            spec.bag_1_duration_s,
            format!("must end before the cycle, which lasts {} s", end - start),
        ));
    }
    let first = fuel_used_kg.first().copied().unwrap_or(0.0);
    let total = fuel_used_kg.last().copied().unwrap_or(0.0) - first;
    let in_bag = crate::table::interpolate_at(time_s, fuel_used_kg, bag_end) - first;
    let share = if total > 0.0 { in_bag / total } else { 0.0 };
    let excess = COLD_START_TEST_WEIGHT * (spec.cold_to_hot_fuel_ratio - 1.0) * share;
    Ok(vec![
        ("bag_1_fuel_fraction".into(), share),
        ("cold_start_share_fraction".into(), excess / (1.0 + excess)),
        ("ftp_city_fuel_l_per_100km".into(), warm_l_per_100km * (1.0 + excess)),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const SPEC: FtpColdStartSpec = FtpColdStartSpec { bag_1_duration_s: 505.0, cold_to_hot_fuel_ratio: 1.2 };

    fn metric(metrics: &Metrics, name: &str) -> f64 {
        metrics.iter().find(|(key, _)| key == name).map(|(_, value)| *value).expect("metric")
    }

    #[test]
    fn an_even_burn_puts_the_bag_s_share_of_time_in_the_cold_start() {
        // 1 g/s over 1372 s: bag 1 burns 505/1372 of it.
        let time = [0.0, 1372.0];
        let fuel = [0.0, 1.372];
        let metrics = metrics(&SPEC, &time, &fuel, 10.0).expect("metrics");
        let share = 505.0 / 1372.0;
        assert_relative_eq!(metric(&metrics, "bag_1_fuel_fraction"), share, max_relative = 1e-12);
        let excess = 0.43 * 0.2 * share;
        assert_relative_eq!(
            metric(&metrics, "cold_start_share_fraction"),
            excess / (1.0 + excess),
            max_relative = 1e-12
        );
        assert_relative_eq!(metric(&metrics, "ftp_city_fuel_l_per_100km"), 10.0 * (1.0 + excess), max_relative = 1e-12);
    }

    #[test]
    fn a_hot_bag_as_thirsty_as_the_cold_one_leaves_no_cold_start_and_a_short_cycle_is_refused() {
        let same = FtpColdStartSpec { cold_to_hot_fuel_ratio: 1.0, ..SPEC };
        let metrics = metrics(&same, &[0.0, 1372.0], &[0.0, 1.0], 10.0).expect("metrics");
        assert_eq!(metric(&metrics, "cold_start_share_fraction"), 0.0);
        let error = super::metrics(&SPEC, &[0.0, 300.0], &[0.0, 1.0], 10.0).expect_err("bag beyond the cycle");
        assert!(error.to_string().contains("bag_1_duration_s"), "{error}");
    }
}
