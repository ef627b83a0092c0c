//! Replays the fuzz corpus (`fuzz/corpus/<target>/`) through the same
//! checks as the cargo-fuzz targets in `fuzz/fuzz_targets/`, on stable Rust:
//! every input gives an error or a valid value, never a panic.

use std::path::Path;

use phevsim::config::scenario::ScenarioSpec;
use phevsim::config::vehicle::VehicleSpec;

/// Each cycle target's header line, prefixed to the fuzzed body.
const CYCLE_TARGETS: [(&str, &str); 3] = [
    ("cycle_phevsim_csv", "time_s,speed_mps\n"),
    ("cycle_epa", "Test Time, secs Target Speed, mph\n"),
    ("cycle_fastsim", "cycSecs,cycMps,cycGrade\n"),
];

fn corpus(target: &str) -> Vec<(String, String)> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let mut inputs: Vec<(String, String)> = std::fs::read_dir(&folder)
        .unwrap_or_else(|error| panic!("{}: {error}", folder.display()))
        .map(|entry| entry.expect("entry").path())
        .filter_map(|path| {
            let bytes = std::fs::read(&path).expect("readable");
            // The targets skip input that is not UTF-8, as these do.
            String::from_utf8(bytes).ok().map(|text| (path.display().to_string(), text))
        })
        .collect();
    inputs.sort();
    assert!(!inputs.is_empty(), "{} holds no inputs", folder.display());
    inputs
}

#[test]
fn the_cycle_corpus_never_panics_and_cycles_keep_their_invariants() {
    for (target, header) in CYCLE_TARGETS {
        for (name, body) in corpus(target) {
            if let Ok(cycle) = phevsim::cycle::parse_text("fuzz", "fuzz", &format!("{header}{body}")) {
                assert!(cycle.time_s().windows(2).all(|pair| pair[1] > pair[0]), "{name}");
                assert!(cycle.speed_mps().iter().all(|speed| speed.is_finite() && *speed >= 0.0), "{name}");
            }
        }
    }
}

#[test]
fn the_spec_and_scenario_corpus_never_panics() {
    let mut valid_specs = 0;
    for (_, text) in corpus("vehicle_spec") {
        if let Ok(spec) = VehicleSpec::from_toml("fuzz.toml", &text) {
            valid_specs += 1;
            let _ = phevsim::vehicle::Vehicle::from_spec(&spec);
        }
    }
    assert!(valid_specs >= 2, "the built-in specs are in the corpus");
    for (_, text) in corpus("scenario") {
        let _ = ScenarioSpec::from_toml("fuzz.toml", &text);
    }
}
