//! End-to-end tests of the `phevsim` binary: exit codes, messages and
//! output formats.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::phevsim;

fn inputs(folder: &str) -> Vec<PathBuf> {
    let directory = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/inputs").join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&directory)
        .expect("input folder exists")
        .map(|entry| entry.expect("readable entry").path())
        .collect();
    files.sort();
    files
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Each malformed file gives exit code 2 and one clear message naming the
/// file, and never a panic.
fn assert_rejected(output: &Output, path: &Path, expected: &str) {
    let message = stderr(output);
    assert_eq!(output.status.code(), Some(2), "{}: {message}", path.display());
    assert!(!message.contains("panicked"), "{message}");
    assert!(message.starts_with("error: "), "{message}");
    assert_eq!(message.trim_end().lines().count(), 1, "one line: {message}");
    let file_name = path.file_name().and_then(|name| name.to_str()).unwrap_or_default();
    assert!(message.contains(file_name), "names the file: {message}");
    assert!(message.contains(expected), "{}: expected `{expected}` in: {message}", path.display());
}

/// Regression (issue "Reliability", item 11): an I/O error was printed
/// twice, `cannot read: Is a directory (os error 21): Is a directory (os
/// error 21)`.
#[test]
fn an_io_error_is_said_once() {
    let folder = tempfile::tempdir().expect("temp dir");
    let output = phevsim(&["cycle", "stats", folder.path().to_str().expect("utf-8")]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{message}");
    assert_eq!(message.matches("os error").count(), 1, "{message}");
}

#[test]
fn malformed_cycles_exit_2_with_file_line_and_problem() {
    let expectations = [
        ("binary.csv", "not UTF-8"),
        ("bom_bad_row.csv", ":3: speed_mps: `x` is not a number"),
        ("crlf_decreasing.csv", ":4: time 1.0 s is not after the previous 2.0 s"),
        ("decreasing_time.csv", ":4: time 40.0 s is not after the previous 41.0 s"),
        ("empty.csv", "file is empty"),
        ("epa_non_numeric.txt", ":4: speed: `fast` is not a number"),
        ("fastsim_short_row.csv", ":3: has 1 fields"),
        ("header_only.csv", "has 0 data rows"),
        ("huge_time.csv", ":3: time inf s is not a finite number"),
        ("huge_value.csv", ":3: speed inf m/s is not a finite number"),
        ("nan_speed.csv", ":3: speed NaN m/s is not a finite number"),
        ("negative_speed.csv", ":3: speed -0.8333333333333334 m/s is negative"),
        ("non_numeric.csv", ":3: speed_mps: `fast` is not a number"),
        ("single_sample.csv", "has 1 data rows"),
        ("steep_grade.csv", ":3: grade 45 % is outside ±30 %"),
        ("text_only.txt", "unrecognised cycle format at `a`"),
        ("unknown_header.csv", "unrecognised cycle format at `foo,bar`"),
        ("time_without_unit.csv", "unrecognised cycle format at `time,speed_mps`"),
        ("nanosecond_step.csv", ":3: time step 1e-9 s after 0 s is shorter than 0.001 s"),
        ("absurd_speed.csv", ":3: speed 1e308 m/s is above 150 m/s"),
        ("unknown_column.csv", ":1: unknown column `wind_mps`"),
    ];
    let files = inputs("malformed-cycles");
    assert_eq!(files.len(), expectations.len(), "every malformed file has an expectation");
    for path in files {
        let name = path.file_name().and_then(|name| name.to_str()).unwrap_or_default().to_string();
        let expected = expectations
            .iter()
            .find(|(file, _)| *file == name)
            .map(|(_, expected)| *expected)
            .unwrap_or_else(|| panic!("no expectation for {name}"));
        let output = phevsim(&["cycle", "stats", path.to_str().expect("utf-8 path")]);
        assert_rejected(&output, &path, expected);
    }
}

#[test]
fn byte_order_marks_and_crlf_line_ends_are_accepted() {
    for path in inputs("valid-cycles") {
        let output = phevsim(&["cycle", "stats", path.to_str().expect("utf-8 path"), "--format", "json"]);
        assert_eq!(output.status.code(), Some(0), "{}: {}", path.display(), stderr(&output));
        let value: serde_json::Value = serde_json::from_slice(&output.stdout).expect("json");
        assert_eq!(value["duration_s"], 2.0);
    }
}

#[test]
fn malformed_specs_exit_2_with_key_value_and_rule() {
    let expectations = [
        ("bad_gears.toml", "transmission.gear_ratios[1] = 3: ratios must decrease"),
        ("bad_layout.toml", "driveline.layout: unknown variant `sideways`"),
        ("bom_unknown_key.toml", "unknown field `lift_coefficient`"),
        ("crlf_negative_mass.toml", "chassis.mass_kg = -5: must be within [300, 10000]"),
        ("empty.toml", "missing field"),
        ("huge_value.toml", ":33: invalid floating-point number"),
        ("hybrid_without_motor.toml", "needs a [motor] section"),
        ("missing_section.toml", "missing field `aero`"),
        ("nan_value.toml", "aero.drag_coefficient = NaN: must be a finite number"),
        ("negative_mass.toml", "chassis.mass_kg = -5: must be within [300, 10000]"),
        ("not_toml.toml", ":1:"),
        ("unknown_key.toml", "chassis.mass_lb: unknown field `mass_lb`"),
        ("wrong_type.toml", "chassis.mass_kg: invalid type: string \"heavy\""),
    ];
    let files = inputs("malformed-specs");
    assert_eq!(files.len(), expectations.len(), "every malformed spec has an expectation");
    for path in files {
        let name = path.file_name().and_then(|name| name.to_str()).unwrap_or_default().to_string();
        let expected = expectations
            .iter()
            .find(|(file, _)| *file == name)
            .map(|(_, expected)| *expected)
            .unwrap_or_else(|| panic!("no expectation for {name}"));
        let output = phevsim(&["vehicle", "check", path.to_str().expect("utf-8 path")]);
        assert_rejected(&output, &path, expected);
    }
}

#[test]
fn shipped_specs_check_clean() {
    for name in ["pacifica-stock", "pacifica-phev"] {
        let path = format!("data/vehicles/{name}.toml");
        let output = phevsim(&["vehicle", "check", &path]);
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        let shown = phevsim(&["vehicle", "show", name, "--format", "json"]);
        let value: serde_json::Value = serde_json::from_slice(&shown.stdout).expect("json");
        assert_eq!(value["chassis"]["mass_kg"], 2299.0);
        assert!(value["derived"]["wheelbase_m"].as_f64().is_some());
    }
}

#[test]
fn cycle_stats_json_has_unit_suffixed_keys() {
    let output = phevsim(&["cycle", "stats", "udds", "--format", "json"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let value: serde_json::Value = serde_json::from_slice(&output.stdout).expect("json");
    for key in [
        "duration_s",
        "max_speed_kmph",
        "mean_speed_kmph",
        "distance_km",
        "propulsion_energy_kwh",
        "braking_energy_kwh",
        "braking_to_propulsion_ratio",
    ] {
        assert!(value[key].as_f64().is_some(), "missing {key}");
    }
    assert_eq!(value["duration_s"], 1369.0);
}

#[test]
fn cycle_stats_csv_and_table_formats() {
    let csv = phevsim(&["cycle", "stats", "hwfet", "--format", "csv"]);
    let text = String::from_utf8_lossy(&csv.stdout);
    assert!(text.starts_with("quantity,value\n"));
    assert!(text.contains("\nduration_s,765\n"), "{text}");
    let table = phevsim(&["cycle", "stats", "us06", "--convention", "thesis"]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("Total time (min)"), "{text}");
    assert!(text.contains("10.00"), "{text}");
}

#[test]
fn unknown_names_and_usage_errors_exit_2() {
    let output = phevsim(&["cycle", "stats", "no-such-cycle"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("unknown cycle `no-such-cycle`"));
    let output = phevsim(&["cycle", "stats", "udds", "--vehicle", "no-such-vehicle"]);
    assert_eq!(output.status.code(), Some(2));
    let output = phevsim(&["cycle", "stats", "udds", "--format", "xml"]);
    assert_eq!(output.status.code(), Some(2));
    let output = phevsim(&["frobnicate"]);
    assert_eq!(output.status.code(), Some(2));
    for step in ["0", "-0.01", "NaN", "2"] {
        let flag = format!("--fixed-step-s={step}");
        let output = phevsim(&["drive", "pacifica-stock", "udds", "--mode", "forward", &flag]);
        assert_eq!(output.status.code(), Some(2), "{step}");
        assert!(stderr(&output).contains(&format!("fixed_step_s = {step}")), "{step}: {}", stderr(&output));
    }
    // Regression: a hybrid mode asked of a car without hybrid controls was ignored.
    let mode = phevsim(&["drive", "pacifica-stock", "udds", "--hybrid-mode", "ev"]);
    assert_eq!(mode.status.code(), Some(2));
    let expected = "hybrid_mode = \"ev\": vehicle pacifica-stock has no [control.hybrid]";
    assert!(stderr(&mode).contains(expected), "{}", stderr(&mode));
    // Regression: a step past the 10 ms control period ran as 10 ms, silently.
    let long = phevsim(&["drive", "pacifica-stock", "udds", "--mode", "forward", "--fixed-step-s", "0.5"]);
    assert_eq!(long.status.code(), Some(2));
    assert!(
        stderr(&long).contains("fixed_step_s = 0.5: must be at most the vehicle's control period"),
        "{}",
        stderr(&long)
    );
    let backward = phevsim(&["drive", "pacifica-stock", "udds", "--fixed-step-s", "0.01"]);
    assert_eq!(backward.status.code(), Some(2));
    assert!(stderr(&backward).contains("a backward run has no integrator"), "{}", stderr(&backward));
}

#[test]
fn the_fixed_step_forward_run_says_its_integrator_and_gives_the_adaptive_fuel() {
    let run = |extra: &[&str]| {
        let mut args = vec!["drive", "pacifica-stock", "udds", "--mode", "forward", "--format", "json"];
        args.extend_from_slice(extra);
        let output = phevsim(&args);
        assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
        let value: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
        value["metrics"]["fuel_used_kg"].as_f64().expect("fuel")
    };
    let (adaptive, fixed) = (run(&[]), run(&["--fixed-step-s", "0.01"]));
    assert!(adaptive != fixed && (fixed / adaptive - 1.0).abs() < 0.005, "{fixed} against {adaptive} kg");
    let table = phevsim(&["drive", "pacifica-stock", "udds", "--mode", "forward", "--fixed-step-s", "0.01"]);
    assert!(String::from_utf8_lossy(&table.stdout).contains("fixed-step RK4 at 0.01 s"));
}

/// Regression: the drive table's names were padded to 34 characters, so
/// that the hybrid's longer names (`vehicle_energy_balance_error_fraction`)
/// pushed their values out of line.
#[test]
fn the_drive_table_lines_its_values_up() {
    let output = phevsim(&["drive", "pacifica-phev", "udds"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    let rows: Vec<&str> = text.lines().skip(1).filter(|row| !row.is_empty()).collect();
    assert!(rows.iter().any(|row| row.starts_with("vehicle_energy_balance_error_fraction ")), "{text}");
    // Each value's units digit in the same column: the decimal point's, or
    // the end of a count's whole number.
    let units_ends: std::collections::BTreeSet<usize> = rows
        .iter()
        .map(|row| {
            let name_end = row.find(' ').expect("a name, then its value");
            let value_start = name_end + row[name_end..].find(|c: char| c != ' ').expect("a value");
            let value = &row[value_start..];
            value_start + value.find(['.', ' ']).unwrap_or(value.len())
        })
        .collect();
    assert_eq!(units_ends.len(), 1, "units digits at columns {units_ends:?}:\n{text}");
    // Regression: a count was printed 46.0000.
    let starts = rows.iter().find(|row| row.starts_with("engine_starts_count ")).expect("the starts");
    let count = starts.split_whitespace().nth(1).expect("a value");
    assert!(count.parse::<u64>().is_ok(), "{starts}");
}

#[test]
fn every_subcommand_has_help() {
    for args in [
        vec!["--help"],
        vec!["cycle", "--help"],
        vec!["cycle", "list", "--help"],
        vec!["cycle", "stats", "--help"],
        vec!["vehicle", "--help"],
        vec!["vehicle", "show", "--help"],
        vec!["vehicle", "check", "--help"],
        vec!["run", "--help"],
        vec!["reproduce", "--help"],
    ] {
        let output = phevsim(&args);
        assert_eq!(output.status.code(), Some(0), "{args:?}");
        assert!(String::from_utf8_lossy(&output.stdout).contains("Usage:"), "{args:?}");
    }
}
