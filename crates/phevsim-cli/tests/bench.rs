//! `phevsim bench` as a smoke test: every standard run runs and reports
//! its timings. No time is asserted (this machine is shared).

mod common;

use common::phevsim;

#[test]
fn bench_reports_every_standard_run_with_its_timings_as_json() {
    let output = phevsim(&["bench", "--runs", "1", "--format", "json"]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).expect("JSON");
    let names: Vec<&str> = rows.iter().filter_map(|row| row["name"].as_str()).collect();
    assert_eq!(
        names,
        [
            "backward-udds-pacifica-stock",
            "backward-udds-pacifica-phev-blend",
            "forward-ers-udds-pacifica-stock",
            "forward-ers-udds-pacifica-phev-blend",
            "forward-ers-rk4-10ms-udds-pacifica-stock",
            "forward-ers-rk4-10ms-udds-pacifica-phev-blend"
        ]
    );
    for row in &rows {
        let value = |key: &str| row[key].as_f64().unwrap_or_else(|| panic!("{key} in {row}"));
        assert!(value("min_s") > 0.0 && value("min_s") <= value("median_s") && value("median_s") <= value("max_s"));
        // UDDS is 1369 s long: the factor is its duration over the median.
        assert!((value("realtime_factor") * value("median_s") - 1369.0).abs() < 1e-6, "{row}");
    }
    let zero = phevsim(&["bench", "--runs", "0"]);
    assert_eq!(zero.status.code(), Some(2));
}

#[test]
fn bench_only_times_the_runs_whose_name_contains_the_text_and_refuses_a_text_that_matches_none() {
    let output = phevsim(&["bench", "--runs", "1", "--only", "backward", "--format", "json"]);
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).expect("JSON");
    let names: Vec<&str> = rows.iter().filter_map(|row| row["name"].as_str()).collect();
    assert_eq!(names, ["backward-udds-pacifica-stock", "backward-udds-pacifica-phev-blend"]);
    let none = phevsim(&["bench", "--only", "no-such-run"]);
    assert_eq!(none.status.code(), Some(2));
    let message = String::from_utf8_lossy(&none.stderr);
    assert!(message.contains("no-such-run") && message.contains("forward-ers-udds-pacifica-stock"), "{message}");
}
