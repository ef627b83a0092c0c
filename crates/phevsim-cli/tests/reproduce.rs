//! `phevsim run` and `phevsim reproduce` end to end: outputs that other
//! tools read back, the validation document kept fresh, and refusals.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{epa_cycles_present, phevsim, workspace_root};

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs a Python check; Python's own csv, json and xml modules are the
/// independent readers.
fn python(script: &str, args: &[&Path]) -> Output {
    Command::new("python3").arg("-c").arg(script).args(args).output().expect("python3 runs")
}

const READ_BACK: &str = r#"
import csv, json, sys, pathlib, xml.etree.ElementTree as ET
out = pathlib.Path(sys.argv[1])
rows = json.load(open(out / "validation.json"))
assert isinstance(rows, list) and rows, "validation.json holds rows"
for row in rows:
    for key in ("experiment", "quantity", "unit", "thesis", "empirical", "analytic", "phevsim", "tolerance", "pass"):
        assert key in row, key
    if row["tolerance"] is not None:
        assert row["tolerance"]["against"] in ("thesis", "empirical", "analytic")
        assert row["tolerance"]["relative"] >= 0
svgs = list(out.rglob("*.svg"))
assert len(svgs) >= 20, len(svgs)
for svg in svgs:
    root = ET.parse(svg).getroot()
    counts = [len(p.get("points", "").split()) for p in root.iter("{http://www.w3.org/2000/svg}polyline")]
    # A curve of more than 10 points, or a contour map's many segments.
    assert counts and (max(counts) > 10 or len(counts) > 50), (svg, counts)
csvs = list(out.rglob("timeseries.csv"))
assert csvs
for path in csvs:
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        assert reader.fieldnames[0] == "time_s", reader.fieldnames
        assert all("_" in name for name in reader.fieldnames), reader.fieldnames
        rows = [[float(value) for value in row.values()] for row in reader]
        assert len(rows) > 2, path
for summary in out.rglob("summary.json"):
    json.load(open(summary))
html = (out / "report" / "index.html").read_text()
assert html.count("<svg") >= 20
print("ok")
"#;

#[test]
fn reproduce_writes_readable_outputs_and_the_committed_validation_is_current() {
    if !epa_cycles_present("reproduce_writes_readable_outputs_and_the_committed_validation_is_current") {
        return;
    }
    let out = tempfile::tempdir().expect("temp dir");
    let out_arg = out.path().to_str().expect("utf-8 path");
    let output = phevsim(&["reproduce", "--out", out_arg, "--force", "--check"]);
    assert_eq!(output.status.code(), Some(0), "stdout: {}\nstderr: {}", text(&output.stdout), text(&output.stderr));
    let scenarios: usize = ["scenarios/thesis", "scenarios/checks"]
        .iter()
        .map(|folder| std::fs::read_dir(workspace_root().join(folder)).expect("scenario folder").count())
        .sum();
    assert!(text(&output.stdout).starts_with(&format!("{scenarios} scenarios")), "{}", text(&output.stdout));
    let check = python(READ_BACK, &[out.path()]);
    assert!(check.status.success(), "{}{}", text(&check.stdout), text(&check.stderr));
}

#[test]
fn reproduce_only_runs_a_subset_and_refuses_check() {
    let out = tempfile::tempdir().expect("temp dir");
    let out_arg = out.path().to_str().expect("utf-8 path");
    let output = phevsim(&["reproduce", "--out", out_arg, "--force", "--only", "table-4.3"]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert!(text(&output.stdout).starts_with("1 scenarios"), "{}", text(&output.stdout));
    assert!(!text(&output.stdout).contains("VALIDATION.md"), "a subset never writes the document");
    let output = phevsim(&["reproduce", "--out", out_arg, "--force", "--only", "table", "--check"]);
    assert_eq!(output.status.code(), Some(2));
}

#[test]
fn a_stale_validation_document_fails_the_check() {
    // Built-in cycles only, so that the check runs without EPA's files.
    let scenarios = scenario_folder(None);
    let out = tempfile::tempdir().expect("temp dir");
    let stale = out.path().join("VALIDATION.md");
    std::fs::write(&stale, "# Validation\n\nstale\n").expect("write");
    let (output, _run) = reproduce_into(scenarios.path(), &stale, &["--check"]);
    // A stale document is the user's to regenerate: an input error.
    assert_eq!(output.status.code(), Some(2), "{}", text(&output.stderr));
    assert!(text(&output.stderr).contains("is not what the current code writes"), "{}", text(&output.stderr));
    assert_eq!(std::fs::read_to_string(&stale).expect("read"), "# Validation\n\nstale\n", "--check writes nothing");
}

/// A folder of scenarios: table-4.3 (built-in cycle) and, optionally, a
/// broken one whose cycle file does not exist.
fn scenario_folder(broken: Option<&str>) -> tempfile::TempDir {
    let folder = tempfile::tempdir().expect("temp dir");
    let good = std::fs::read_to_string(workspace_root().join("scenarios/thesis/table-4.3.toml")).expect("scenario");
    std::fs::write(folder.path().join("table-4.3.toml"), &good).expect("write");
    if let Some(name) = broken {
        let bad = good.replace("cycle = \"hwfet\"", "cycle = \"no-such-cycle.txt\"").replace("table-4.3", name);
        std::fs::write(folder.path().join(format!("{name}.toml")), bad).expect("write");
    }
    folder
}

fn reproduce_into(scenarios: &Path, doc: &Path, extra: &[&str]) -> (Output, tempfile::TempDir) {
    let out = tempfile::tempdir().expect("temp dir");
    let mut args = vec![
        "reproduce",
        "--out",
        out.path().to_str().expect("utf-8"),
        "--force",
        "--scenarios",
        scenarios.to_str().expect("utf-8"),
        "--validation-doc",
        doc.to_str().expect("utf-8"),
    ];
    args.extend_from_slice(extra);
    (phevsim(&args), out)
}

/// Regression (issue "Reliability", item 1): a run with failed scenarios
/// overwrote the committed document with fewer experiments.
#[test]
fn a_run_with_failed_scenarios_leaves_the_validation_document_alone() {
    let scenarios = scenario_folder(Some("table-9.9"));
    let doc_dir = tempfile::tempdir().expect("temp dir");
    let doc = doc_dir.path().join("VALIDATION.md");
    std::fs::write(&doc, "the committed document\n").expect("write");
    let (output, _out) = reproduce_into(scenarios.path(), &doc, &[]);
    assert_eq!(output.status.code(), Some(2), "a missing cycle file is an input error: {}", text(&output.stderr));
    assert!(text(&output.stderr).contains("left as it was"), "{}", text(&output.stderr));
    assert_eq!(std::fs::read_to_string(&doc).expect("read"), "the committed document\n");
    // Without the broken scenario the same run writes it.
    let (output, _out) = reproduce_into(scenario_folder(None).path(), &doc, &[]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert!(std::fs::read_to_string(&doc).expect("read").contains("table-4.3"));
}

/// Regression (items 7, 8, 14): `--only` parses only what it selects, a
/// pattern that selects nothing is an input error, and `--check` against a
/// missing document says it cannot read it.
#[test]
fn only_and_check_refuse_what_they_cannot_do_with_exit_2() {
    let scenarios = scenario_folder(Some("broken-elsewhere"));
    std::fs::write(scenarios.path().join("unparsable.toml"), "experiment = [").expect("write");
    let doc_dir = tempfile::tempdir().expect("temp dir");
    let doc = doc_dir.path().join("VALIDATION.md");
    let (output, _out) = reproduce_into(scenarios.path(), &doc, &["--only", "table-4.3"]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    let (output, out) = reproduce_into(scenarios.path(), &doc, &["--only", "no-such-experiment"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(text(&output.stderr).contains("matches no scenario"), "{}", text(&output.stderr));
    assert!(!out.path().join("validation.json").exists(), "nothing written");
    let (output, _out) = reproduce_into(scenario_folder(None).path(), &doc, &["--check"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(text(&output.stderr).contains("cannot read the validation document"), "{}", text(&output.stderr));
    assert!(!text(&output.stderr).contains("not what the current code writes"));
}

/// Regression (item 5): two scenarios with one file name would share one
/// output folder.
#[test]
fn scenarios_with_one_file_name_in_two_folders_are_refused() {
    let (first, second) = (scenario_folder(None), scenario_folder(None));
    let doc_dir = tempfile::tempdir().expect("temp dir");
    let doc = doc_dir.path().join("VALIDATION.md");
    let out = tempfile::tempdir().expect("temp dir");
    let output = phevsim(&[
        "reproduce",
        "--out",
        out.path().to_str().expect("utf-8"),
        "--force",
        "--scenarios",
        first.path().to_str().expect("utf-8"),
        "--scenarios",
        second.path().to_str().expect("utf-8"),
        "--validation-doc",
        doc.to_str().expect("utf-8"),
    ]);
    assert_eq!(output.status.code(), Some(2));
    assert!(text(&output.stderr).contains("shares its file name"), "{}", text(&output.stderr));
}

#[test]
fn run_writes_a_summary_a_time_series_and_a_figure_and_refuses_to_overwrite() {
    let out = tempfile::tempdir().expect("temp dir");
    let run_dir = out.path().join("udds");
    let run_arg = run_dir.to_str().expect("utf-8");
    let output = phevsim(&["run", "scenarios/thesis/table-4.1.toml", "--out", run_arg]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert!(text(&output.stdout).contains("braking_to_propulsion_ratio"));
    for file in ["summary.json", "timeseries.csv", "table-4.1-speed-and-power.svg"] {
        assert!(run_dir.join(file).is_file(), "{file}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("summary.json")).expect("read")).expect("json");
    assert_eq!(summary["metrics"]["duration_s"], 1369.0);
    let again = phevsim(&["run", "scenarios/thesis/table-4.1.toml", "--out", run_arg]);
    assert_eq!(again.status.code(), Some(2));
    assert!(text(&again.stderr).contains("not empty (use --force"), "{}", text(&again.stderr));
    let forced = phevsim(&["run", "scenarios/thesis/table-4.1.toml", "--out", run_arg, "--force"]);
    assert_eq!(forced.status.code(), Some(0));
}

#[test]
fn bad_scenarios_exit_2_naming_the_key() {
    let inputs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/inputs/scenarios");
    let out = tempfile::tempdir().expect("temp dir");
    for (file, expected) in [
        // The tagged [analysis] table is read whole, so the error points at it.
        ("unknown_key.toml", "unknown_key.toml:9: analysis: unknown field `speed_limit_kmph`"),
        ("bad_value.toml", "outputs.output_interval_s = -1: must be > 0"),
        // Regression (issue "Reliability", item 2): this aborted the process
        // reserving 800 GB.
        ("tiny_interval.toml", "outputs.output_interval_s = 0.000000001: asks for"),
        // Lane A leaves 0.23 m a side of a 2.014 m body: no path keeps 0.3 m.
        (
            "infeasible_margin.toml",
            "analysis.path_margin_m = 0.3: no path through the course keeps a body 2.014 m wide",
        ),
    ] {
        let path = inputs.join(file);
        let output =
            phevsim(&["run", path.to_str().expect("utf-8"), "--out", out.path().join(file).to_str().expect("utf-8")]);
        assert_eq!(output.status.code(), Some(2), "{file}");
        assert!(text(&output.stderr).contains(expected), "{file}: {}", text(&output.stderr));
    }
}

/// Regression: the table header once had one column fewer than its rows.
#[test]
fn validation_tables_have_as_many_cells_as_their_headers() {
    let text = std::fs::read_to_string(workspace_root().join("docs/VALIDATION.md")).expect("VALIDATION.md");
    let mut header_cells = None;
    let mut tables = 0;
    for line in text.lines() {
        if !line.starts_with('|') {
            header_cells = None;
            continue;
        }
        let cells = line.matches('|').count();
        match header_cells {
            None => {
                header_cells = Some(cells);
                tables += 1;
            }
            Some(expected) => assert_eq!(cells, expected, "{line}"),
        }
    }
    assert!(tables >= 30, "{tables} tables");
}

/// Regression (issue "Reliability", item 13): a miss printed Rust's
/// `Some(3.18)` for its references.
#[test]
fn a_quantity_outside_its_tolerance_is_printed_as_numbers() {
    let scenarios = scenario_folder(None);
    let path = scenarios.path().join("table-4.3.toml");
    let original = std::fs::read_to_string(&path).expect("read");
    let missed = original.replace("duration_min = { value = 12.75,", "duration_min = { value = 99.0,");
    assert_ne!(original, missed);
    std::fs::write(&path, missed).expect("write");
    let doc_dir = tempfile::tempdir().expect("temp dir");
    let (output, _out) = reproduce_into(scenarios.path(), &doc_dir.path().join("VALIDATION.md"), &[]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("outside tolerance: table-4.3 duration_min = "), "{stderr}");
    assert!(stderr.contains("(thesis 99, empirical —, analytic —)"), "{stderr}");
    assert!(!stderr.contains("Some("), "{stderr}");
}
