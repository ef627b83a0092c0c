//! Every model check of chapter 3 (scenarios/checks/ and figure-3.2) runs
//! and passes its analytic tolerance, except the one known failure below.

use std::path::Path;

use phevsim::config::scenario::Scenario;
use phevsim::study::run_scenario;

/// Checks that do not meet their tolerance yet, with the reason. The ISO
/// 3888-1 lane change at 80 km/h needs about 0.9-1 g through the 30 m and
/// 25 m transitions, at or beyond this tire's lateral friction
/// (docs/DECISIONS.md D15); it passes at 50 km/h.
const KNOWN_FAILURES: &[(&str, &str)] = &[("check-double-lane-change", "cone_violation_m")];

fn scenario_paths() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut paths: Vec<_> = std::fs::read_dir(root.join("checks"))
        .expect("scenarios/checks")
        .map(|entry| entry.expect("entry").path())
        .collect();
    paths.push(root.join("thesis/figure-3.2.toml"));
    paths.sort();
    paths
}

#[test]
fn every_model_check_meets_its_tolerance() {
    let out = tempfile::tempdir().expect("temp dir");
    let mut checked = 0;
    for path in scenario_paths() {
        let scenario = Scenario::load(&path).expect("valid scenario");
        let run_dir = out.path().join(scenario.stem());
        std::fs::create_dir_all(&run_dir).expect("run dir");
        let outcome = run_scenario(&scenario, &run_dir).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
        for row in outcome.rows.iter().filter(|row| row.pass.is_some()) {
            checked += 1;
            let known = KNOWN_FAILURES.contains(&(row.experiment.as_str(), row.quantity.as_str()));
            assert_eq!(
                row.pass,
                Some(!known),
                "{} {}: phevsim {} against {:?} {:?} {:?}",
                row.experiment,
                row.quantity,
                row.phevsim,
                row.thesis,
                row.empirical,
                row.analytic
            );
        }
    }
    assert!(checked >= 18, "{checked} checked quantities");
}
