//! `phevsim sweep`: the CSV it writes, a failing design's row, and bad
//! sweep files.

mod common;

use common::phevsim;

/// Regression: the summary said "1 cycles", and of more than five failures
/// it listed five without saying that more had failed.
#[test]
fn the_summary_counts_in_words_and_says_how_many_failures_it_does_not_list() {
    let folder = tempfile::tempdir().expect("temp dir");
    let file = folder.path().join("bad.toml");
    let masses = "[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]";
    std::fs::write(
        &file,
        format!("vehicle = \"pacifica-stock\"\ncycles = [\"udds\"]\n[grid]\n\"chassis.mass_kg\" = {masses}\n"),
    )
    .expect("writes");
    let out = folder.path().join("out");
    let output = phevsim(&["sweep", file.to_str().expect("utf-8"), "--out", out.to_str().expect("utf-8")]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("7 designs × 1 cycle = 7 runs"), "{stdout}");
    assert_eq!(stdout.matches("chassis.mass_kg = ").count(), 5, "{stdout}");
    assert!(stdout.contains("and 2 more"), "{stdout}");
}

#[test]
fn a_sweep_writes_one_row_per_run_and_a_bad_design_fills_its_error_column() {
    let folder = tempfile::tempdir().expect("temp dir");
    let file = folder.path().join("masses.toml");
    std::fs::write(
        &file,
        "vehicle = \"pacifica-stock\"\ncycles = [\"udds\", \"hwfet\"]\n[grid]\n\"chassis.mass_kg\" = [1900.0, 2100.0, 0.0]\n",
    )
    .expect("writes");
    let out = folder.path().join("out");
    let arguments = ["sweep", file.to_str().expect("utf-8"), "--out", out.to_str().expect("utf-8"), "--threads", "2"];
    let output = phevsim(&arguments);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("3 designs × 2 cycles = 6 runs"), "{stdout}");
    assert!(stdout.contains("2 failed"), "{stdout}");
    let mut reader = csv::Reader::from_path(out.join("sweep.csv")).expect("the CSV");
    let header: Vec<String> = reader.headers().expect("a header").iter().map(String::from).collect();
    let column = |name: &str| header.iter().position(|column| column == name).expect(name);
    let (mass, fuel, error) = (column("chassis.mass_kg"), column("fuel_l_per_100km"), column("error"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|row| row.expect("a row")).collect();
    assert_eq!(rows.len(), 6);
    let fuel_of = |row: &csv::StringRecord| row[fuel].parse::<f64>().expect("a number");
    // The heavier car burns more on UDDS (rows 0 and 2).
    assert_eq!((&rows[0][mass], &rows[2][mass]), ("1900.0", "2100.0"));
    assert!(fuel_of(&rows[2]) > fuel_of(&rows[0]));
    for row in &rows[4..] {
        assert!(row[error].contains("chassis.mass_kg = 0"), "{:?}", &row[error]);
        assert!(row[fuel].is_empty());
    }
    // Parquet only when asked.
    assert!(!out.join("sweep.parquet").exists());
    // The same folder again needs --force.
    let again = phevsim(&arguments);
    assert_eq!(again.status.code(), Some(2));
}

/// `--parquet` writes the table as Parquet beside the CSV, which is the
/// same as without it (the library's test reads the Parquet back cell by
/// cell).
#[test]
fn asked_for_parquet_a_sweep_writes_it_beside_the_same_csv() {
    let folder = tempfile::tempdir().expect("temp dir");
    let file = folder.path().join("masses.toml");
    let text = "vehicle = \"pacifica-stock\"\ncycles = [\"hwfet\"]\n[grid]\n\"chassis.mass_kg\" = [1900.0, 0.0]\n";
    std::fs::write(&file, text).expect("writes");
    let run = |name: &str, extra: &[&str]| {
        let out = folder.path().join(name);
        let mut arguments = vec!["sweep", file.to_str().expect("utf-8"), "--out", out.to_str().expect("utf-8")];
        arguments.extend_from_slice(extra);
        let output = phevsim(&arguments);
        let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
        assert_eq!(output.status.code(), Some(0), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
        (out, stdout)
    };
    let (plain, _) = run("plain", &[]);
    let (both, stdout) = run("both", &["--parquet"]);
    assert!(stdout.contains(&format!("wrote {}", both.join("sweep.parquet").display())), "{stdout}");
    let mut files: Vec<String> = std::fs::read_dir(&both)
        .expect("the folder")
        .map(|entry| entry.expect("an entry").file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files, ["sweep.csv", "sweep.parquet"]);
    let parquet = std::fs::read(both.join("sweep.parquet")).expect("the Parquet");
    assert!(parquet.len() > 8 && parquet.starts_with(b"PAR1") && parquet.ends_with(b"PAR1"));
    let csv = |out: &std::path::Path| std::fs::read(out.join("sweep.csv")).expect("the CSV");
    assert_eq!(csv(&plain), csv(&both));
}

#[test]
fn a_sweep_file_without_designs_is_refused_with_its_key() {
    let folder = tempfile::tempdir().expect("temp dir");
    let file = folder.path().join("empty.toml");
    std::fs::write(&file, "vehicle = \"pacifica-stock\"\ncycles = [\"udds\"]\n").expect("writes");
    let output =
        phevsim(&["sweep", file.to_str().expect("utf-8"), "--out", folder.path().join("o").to_str().expect("utf-8")]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("empty.toml: grid = absent: a sweep needs [grid] or [[designs]]"), "{stderr}");
    let zero = phevsim(&["sweep", file.to_str().expect("utf-8"), "--threads", "0"]);
    assert_eq!(zero.status.code(), Some(2));
}
