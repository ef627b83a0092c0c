//! The thesis's drive-cycle tables 4.1, 4.3, 4.5, 4.7 and 4.9, reproduced
//! from the cycles. SC03 and NYCC are read in EPA's own format from
//! `../shared/cycles/epa/` (they are not shipped; see data/cycles/README.md).
//! Without them those rows are skipped with a note, unless
//! `PHEVSIM_REQUIRE_EPA_CYCLES` is set (CI sets it), when their absence fails.

mod common;

use phevsim::config::vehicle::VehicleSpec;
use phevsim::cycle::{self, CycleReport, ReportConvention};
use phevsim::vehicle::build;

/// Thesis values: (cycle, duration min, max km/h, mean km/h, distance km,
/// propulsion kWh, braking kWh, braking/propulsion ratio).
type ThesisRow = (&'static str, f64, f64, f64, f64, f64, f64, f64);

const TABLES: &[ThesisRow] = &[
    ("udds", 22.81, 91.24, 31.50, 11.99, 2.9323, 1.2946, 0.4414),
    ("hwfet", 12.75, 96.44, 77.60, 16.51, 3.5927, 0.3953, 0.1100),
    ("us06", 10.00, 129.28, 77.22, 12.89, 4.4994, 1.3797, 0.3066),
    ("sc03", 10.00, 88.22, 34.52, 5.76, 1.543, 0.7406, 0.4799),
    ("nycc", 9.96, 44.59, 11.41, 1.89, 0.6098, 0.4081, 0.6692),
];

fn relative_error(value: f64, reference: f64) -> f64 {
    (value - reference).abs() / reference.abs()
}

#[test]
fn kinematics_within_half_a_percent_of_the_thesis() {
    let vehicle = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    for &(name, minutes, max_kmph, mean_kmph, distance_km, ..) in TABLES {
        let Some(drive_cycle) = common::load(name) else { continue };
        let report =
            CycleReport::new(&cycle::statistics(&drive_cycle, &build::road_load(&vehicle)), ReportConvention::Thesis);
        for (quantity, value, reference) in [
            ("duration_min", report.duration_min, minutes),
            ("max_speed_kmph", report.max_speed_kmph, max_kmph),
            ("mean_speed_kmph", report.mean_speed_kmph, mean_kmph),
            ("distance_km", report.distance_km, distance_km),
        ] {
            let error = relative_error(value, reference);
            assert!(error < 0.005, "{name} {quantity}: {value} vs thesis {reference} ({:.2} %)", error * 100.0);
        }
    }
}

#[test]
fn braking_ratio_within_15_percent_and_energy_factor_is_uniform() {
    // The thesis's energies are a uniform ~1.34x the road-load energies on
    // every cycle, for propulsion and braking alike: a scale (hp for kW,
    // 1/0.7457 = 1.341) rather than any physical term (docs/DECISIONS.md).
    let vehicle = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    for &(name, .., propulsion_kwh, braking_kwh, ratio) in TABLES {
        let Some(drive_cycle) = common::load(name) else { continue };
        let report =
            CycleReport::new(&cycle::statistics(&drive_cycle, &build::road_load(&vehicle)), ReportConvention::Standard);
        let error = relative_error(report.braking_to_propulsion_ratio, ratio);
        assert!(error < 0.15, "{name}: ratio {} vs thesis {ratio}", report.braking_to_propulsion_ratio);
        for (what, thesis, ours) in [
            ("propulsion", propulsion_kwh, report.propulsion_energy_kwh),
            ("braking", braking_kwh, report.braking_energy_kwh),
        ] {
            let factor = thesis / ours;
            assert!((1.2..1.45).contains(&factor), "{name} {what}: factor {factor}");
        }
    }
}

#[test]
fn builtins_match_epa_text_files() {
    // The FASTSim copies and EPA's files are the same schedules (to the
    // FASTSim file's rounding of mph to m/s).
    for (name, file) in [("udds", "udds.txt"), ("hwfet", "hwfet.txt"), ("us06", "us06.txt")] {
        let builtin = common::load(name).expect("built-in");
        let Some(epa) = common::epa_file(file) else { continue };
        assert_eq!(builtin.len(), epa.len(), "{name}");
        for (a, b) in builtin.speed_mps().iter().zip(epa.speed_mps()) {
            assert!((a - b).abs() < 1e-3, "{name}: {a} vs {b}");
        }
    }
}
