//! Subcommands and their printing.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use phevsim::chassis::VehicleModel;
use phevsim::config::scenario::Scenario;
use phevsim::config::vehicle::{HybridMode, VehicleSpec, DEFAULT_VEHICLE};
use phevsim::cycle::{self, CycleReport, ReportConvention};
use phevsim::results::StagedOutput;
use phevsim::solver::RunProgress;
use phevsim::study::{self, ReproduceOptions, RunMode, ValidationRow};
use phevsim::vehicle::build;

const DEFAULT_OUT_DIR: &str = "out/reproduce";

/// A usage error found after parsing (exit code 2).
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// phevsim: plug-in hybrid vehicle simulation with a battery and an
/// ultracapacitor.
#[derive(Debug, Parser)]
#[command(name = "phevsim", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The main job: one vehicle over one cycle. Prints the fuel, the
    /// electricity per km, the final SOCs, the speed-trace error and the
    /// energy balance; writes the time series and figures with --out.
    Drive {
        /// A built-in vehicle (pacifica-stock, pacifica-phev) or a spec file.
        vehicle: String,
        /// A built-in cycle (udds, hwfet, us06) or a cycle file.
        cycle: String,
        /// `backward`: the quasi-static run, which meets the cycle where the
        /// powertrain can; `forward`: the PID driver chases it on the plant.
        #[arg(long, value_enum, default_value_t = Mode::Backward)]
        mode: Mode,
        /// The body model of the forward run.
        #[arg(long, value_enum, default_value_t = Model::Ers)]
        model: Model,
        /// Write summary.json, the time series and a figure into this folder.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write into a non-empty output folder.
        #[arg(long)]
        force: bool,
        /// Output format.
        #[arg(long, value_enum, default_value_t = DriveFormat::Table)]
        format: DriveFormat,
        /// A hybrid's operating mode, in place of its spec's
        /// `control.hybrid.mode`.
        #[arg(long, value_enum)]
        hybrid_mode: Option<HybridModeArg>,
        /// Integrate the forward run by fixed-step classical Runge–Kutta at
        /// this step, s (the control period, 0.01, is the fast choice), in
        /// place of adaptive Dormand–Prince 5(4) at ode45's tolerances.
        #[arg(long)]
        fixed_step_s: Option<f64>,
    },
    /// Drive cycles: list the built-ins, print statistics.
    Cycle {
        #[command(subcommand)]
        command: CycleCommand,
    },
    /// Vehicle specs: show a built-in or a file, check a file.
    Vehicle {
        #[command(subcommand)]
        command: VehicleCommand,
    },
    /// Run one scenario file; write summary.json, timeseries.csv and figures.
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Output folder [default: out/<scenario file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write into a non-empty output folder.
        #[arg(long)]
        force: bool,
    },
    /// Time the standard runs in-process (backward and forward over UDDS,
    /// adaptive and fixed-step, the stock car and the hybrid in blend
    /// mode): median, minimum, maximum and the real-time factor.
    Bench {
        /// Timed runs of each, after one warm-up.
        #[arg(long, default_value_t = 5)]
        runs: usize,
        /// Time only the standard runs whose name contains this text (say,
        /// `backward`).
        #[arg(long)]
        only: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = BenchFormat::Table)]
        format: BenchFormat,
    },
    /// Run a sweep file: one vehicle changed by each design of a grid (or a
    /// list) over each of its cycles, in parallel; write one summary row per
    /// run to sweep.csv, a failing run keeping its row with its error.
    Sweep {
        /// The sweep file (TOML; see crates/phevsim/src/config/sweep.rs).
        sweep: PathBuf,
        /// Output folder [default: out/<sweep file stem>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads [default: one per core]. The rows are the same for any count.
        #[arg(long)]
        threads: Option<usize>,
        /// Also write the table as sweep.parquet: typed columns, null where the CSV is empty.
        #[arg(long)]
        parquet: bool,
        /// Write into a non-empty output folder.
        #[arg(long)]
        force: bool,
    },
    /// Run every thesis experiment and model check (scenarios/thesis/, scenarios/checks/); write their figures,
    /// validation.json, report/index.html and docs/VALIDATION.md.
    Reproduce {
        /// Output folder.
        #[arg(long, default_value = DEFAULT_OUT_DIR)]
        out: PathBuf,
        /// Run only the scenarios whose file name or experiment label contains this text.
        #[arg(long)]
        only: Option<String>,
        /// Exit non-zero when a quantity is outside its tolerance.
        #[arg(long)]
        strict: bool,
        /// Do not write the validation document: fail if it differs from what this run would write.
        #[arg(long)]
        check: bool,
        /// Write into a non-empty output folder.
        #[arg(long)]
        force: bool,
        /// Folders of scenario files (repeat for several).
        #[arg(long, default_values = ["scenarios/thesis", "scenarios/checks"])]
        scenarios: Vec<PathBuf>,
        /// The generated validation document.
        #[arg(long, default_value = "docs/VALIDATION.md")]
        validation_doc: PathBuf,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum BenchFormat {
    Table,
    Json,
}

#[derive(Debug, Subcommand)]
enum CycleCommand {
    /// List the built-in cycles.
    List,
    /// Print a cycle's statistics (the rows of the thesis's Tables 4.1-4.9).
    Stats {
        /// A built-in name (udds, hwfet, us06) or a cycle file (phevsim CSV,
        /// EPA text or FASTSim CSV).
        cycle: String,
        /// The vehicle whose road load gives the energies: a built-in name or
        /// a spec file.
        #[arg(long, default_value = DEFAULT_VEHICLE)]
        vehicle: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// `thesis`: mean of all samples for the average speed and
        /// truncation to the thesis's decimals; `standard`: distance over
        /// time at full precision.
        #[arg(long, value_enum, default_value_t = Convention::Standard)]
        convention: Convention,
    },
}

#[derive(Debug, Subcommand)]
enum VehicleCommand {
    /// Print a vehicle spec with its derived quantities.
    Show {
        /// A built-in name (pacifica-stock, pacifica-phev) or a spec file.
        vehicle: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = SpecFormat::Toml)]
        format: SpecFormat,
    },
    /// Validate a spec file; exit 0 when it is valid.
    Check {
        /// The spec file.
        path: std::path::PathBuf,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Format {
    Table,
    Json,
    Csv,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Mode {
    Backward,
    Forward,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum HybridModeArg {
    Ev,
    Blend,
    ChargeSustaining,
}

impl From<HybridModeArg> for HybridMode {
    fn from(mode: HybridModeArg) -> Self {
        match mode {
            HybridModeArg::Ev => HybridMode::Ev,
            HybridModeArg::Blend => HybridMode::Blend,
            HybridModeArg::ChargeSustaining => HybridMode::ChargeSustaining,
        }
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Model {
    Ers,
    Longitudinal,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum DriveFormat {
    Table,
    Json,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum SpecFormat {
    Toml,
    Json,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Convention {
    Standard,
    Thesis,
}

impl From<Convention> for ReportConvention {
    fn from(convention: Convention) -> Self {
        match convention {
            Convention::Standard => ReportConvention::Standard,
            Convention::Thesis => ReportConvention::Thesis,
        }
    }
}

/// Runs a parsed command line.
/// Runs `work`, handing it a progress sink; once the work has taken a
/// second, a bar on stderr shows the simulated time of the current run
/// against its duration (indicatif draws nothing when stderr is not a
/// terminal, so piped and tested output is unchanged).
fn with_progress<T>(message: &str, work: impl FnOnce(Arc<RunProgress>) -> T) -> T {
    let progress = Arc::new(RunProgress::default());
    let (done, finished) = std::sync::mpsc::channel::<()>();
    let (watched, message) = (Arc::clone(&progress), message.to_string());
    let drawer = std::thread::spawn(move || {
        let tick = std::time::Duration::from_millis(100);
        if finished.recv_timeout(std::time::Duration::from_secs(1)).is_ok() {
            return;
        }
        let bar = indicatif::ProgressBar::new(1000).with_elapsed(std::time::Duration::from_secs(1));
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {msg} ({elapsed})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        while finished.recv_timeout(tick).is_err() {
            let (runs, simulated_s, duration_s) = watched.read();
            let fraction = if duration_s > 0.0 { (simulated_s / duration_s).clamp(0.0, 1.0) } else { 0.0 };
            bar.set_position((fraction * 1000.0) as u64);
            bar.set_message(format!("{message}: run {runs}, {simulated_s:.0} of {duration_s:.0} s"));
        }
        bar.finish_and_clear();
    });
    let result = work(progress);
    let _ = done.send(());
    let _ = drawer.join();
    result
}

pub fn run(cli: Cli) -> Result<ExitCode> {
    let text = match cli.command {
        Command::Drive { vehicle, cycle, mode, model, out, force, format, hybrid_mode, fixed_step_s } => {
            let model = match model {
                Model::Ers => VehicleModel::Ers,
                Model::Longitudinal => VehicleModel::Longitudinal,
            };
            let mode = match mode {
                Mode::Backward => RunMode::Backward,
                Mode::Forward => RunMode::Forward(model),
            };
            with_progress(&format!("{vehicle} over {cycle}"), |progress| {
                let run = DriveChoice { mode, hybrid_mode: hybrid_mode.map(HybridMode::from), fixed_step_s };
                drive(&vehicle, &cycle, run, out, force, format, progress)
            })?
        }
        Command::Cycle { command } => match command {
            CycleCommand::List => cycle_list(),
            CycleCommand::Stats { cycle, vehicle, format, convention } => {
                cycle_stats(&cycle, &vehicle, format, convention.into())?
            }
        },
        Command::Vehicle { command } => match command {
            VehicleCommand::Show { vehicle, format } => vehicle_show(&vehicle, format)?,
            VehicleCommand::Check { path } => {
                let spec = VehicleSpec::load(&path)?;
                format!("{}: ok ({})\n", path.display(), spec.name)
            }
        },
        Command::Run { scenario, out, force } => {
            with_progress(&scenario.display().to_string(), |progress| run_one(&scenario, out, force, progress))?
        }
        Command::Bench { runs, only, format } => {
            if runs == 0 {
                return Err(UsageError("--runs must be at least 1".into()).into());
            }
            let selected = crate::bench::selected(only.as_deref());
            if selected.is_empty() {
                let names = crate::bench::names().join(", ");
                return Err(UsageError(format!(
                    "--only {:?} matches no standard run: {names}",
                    only.unwrap_or_default()
                ))
                .into());
            }
            crate::bench::bench(&selected, runs, format == BenchFormat::Json)?
        }
        Command::Sweep { sweep, out, threads, parquet, force } => {
            if threads == Some(0) {
                return Err(UsageError("--threads must be at least 1".into()).into());
            }
            crate::sweep::sweep(&sweep, out, crate::sweep::SweepOptions { threads, parquet, force })?
        }
        Command::Reproduce { out, only, strict, check, force, scenarios, validation_doc } => {
            if check && only.is_some() {
                return Err(UsageError(
                    "--check compares the full validation document: it cannot go with --only".into(),
                )
                .into());
            }
            let options = ReproduceOptions { scenario_dirs: scenarios, out_dir: out, only, validation_doc, check };
            return reproduce(&options, strict, force);
        }
    };
    print_all(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// Writes to stdout; a closed pipe (e.g. `| head`) is not an error.
fn print_all(text: &str) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.context("cannot write to stdout"),
    }
}

/// How `phevsim drive` runs its vehicle.
struct DriveChoice {
    mode: RunMode,
    hybrid_mode: Option<HybridMode>,
    fixed_step_s: Option<f64>,
}

fn drive(
    vehicle: &str,
    cycle_name: &str,
    DriveChoice { mode, hybrid_mode, fixed_step_s }: DriveChoice,
    out: Option<PathBuf>,
    force: bool,
    format: DriveFormat,
    progress: Arc<RunProgress>,
) -> Result<String> {
    let spec = VehicleSpec::resolve(vehicle)?;
    let spec = match hybrid_mode {
        Some(hybrid_mode) => spec.in_hybrid_mode(hybrid_mode)?,
        None => spec,
    };
    let drive_cycle = cycle::resolve(cycle_name)?;
    let staged = out.as_deref().map(|out| StagedOutput::begin(out, force)).transpose()?;
    let outcome = study::drive_with_fixed_step(&spec, &drive_cycle, mode, fixed_step_s, Some(progress))?;
    let mut text = match format {
        DriveFormat::Json => {
            let metrics: serde_json::Map<String, serde_json::Value> =
                outcome.metrics.iter().map(|(name, value)| (name.clone(), (*value).into())).collect();
            let value = serde_json::json!({ "vehicle": outcome.vehicle, "cycle": outcome.cycle, "metrics": metrics });
            format!("{}\n", serde_json::to_string_pretty(&value)?)
        }
        DriveFormat::Table => {
            let run = match mode {
                RunMode::Backward => "backward quasi-static run".to_string(),
                RunMode::Forward(model) => match fixed_step_s {
                    Some(step_s) => format!("forward run, {} model, fixed-step RK4 at {step_s} s", model.name()),
                    None => format!("forward run, {} model", model.name()),
                },
            };
            let mut text = format!("{} over {}, {run}\n", outcome.vehicle, outcome.cycle.to_uppercase());
            // As wide as the longest name, so that every value lines up.
            let width = outcome.metrics.iter().map(|(name, _)| name.len()).max().unwrap_or(0);
            for (name, value) in &outcome.metrics {
                let unit = phevsim::units::unit_of_name(name);
                let value = table_value(name, *value, 14);
                let _ = writeln!(text, "{name:<width$} {value} {}", if unit == "1" { "" } else { unit });
            }
            text
        }
    };
    if let Some(staged) = staged {
        let files = study::write_drive_outputs(&outcome, staged.path())?;
        let final_dir = staged.final_path().to_path_buf();
        staged.commit()?;
        for file in files {
            // Status lines go to stderr so that --format json stays parseable.
            eprintln!("wrote {}", final_dir.join(file).display());
        }
    }
    if matches!(format, DriveFormat::Table) {
        text.push('\n');
    }
    Ok(text)
}

fn cycle_list() -> String {
    let mut text = String::new();
    for (name, title) in cycle::builtin_names() {
        let _ = writeln!(text, "{name:<8} {title}");
    }
    text
}

fn cycle_stats(cycle_name: &str, vehicle: &str, format: Format, convention: ReportConvention) -> Result<String> {
    let drive_cycle = cycle::resolve(cycle_name)?;
    let spec = VehicleSpec::resolve(vehicle)?;
    let report = CycleReport::new(&cycle::statistics(&drive_cycle, &build::road_load(&spec)), convention);
    Ok(match format {
        Format::Json => {
            let mut value = serde_json::to_value(report)?;
            if let Some(object) = value.as_object_mut() {
                object.insert("cycle".into(), drive_cycle.name().into());
                object.insert("vehicle".into(), spec.name.clone().into());
            }
            format!("{}\n", serde_json::to_string_pretty(&value)?)
        }
        Format::Csv => {
            let mut text = String::from("quantity,value\n");
            for (key, _, value) in report.rows() {
                let _ = writeln!(text, "{key},{value}");
            }
            text
        }
        Format::Table => {
            let mut text =
                format!("{:<40} {}\n{:<40} {}\n", "Drive cycle", drive_cycle.name(), "Vehicle (road load)", spec.name);
            for (key, label, value) in report.rows() {
                let decimals = if key.contains("energy") || key.ends_with("ratio") { 4 } else { 2 };
                let _ = writeln!(text, "{label:<40} {value:.decimals$}");
            }
            text
        }
    })
}

fn vehicle_show(vehicle: &str, format: SpecFormat) -> Result<String> {
    let spec = VehicleSpec::resolve(vehicle)?;
    let derived: serde_json::Map<String, serde_json::Value> =
        spec.derived().into_iter().map(|(key, value)| (key.to_string(), value.into())).collect();
    Ok(match format {
        SpecFormat::Json => {
            let mut value = serde_json::to_value(&spec)?;
            if let Some(object) = value.as_object_mut() {
                object.insert("derived".into(), derived.into());
            }
            format!("{}\n", serde_json::to_string_pretty(&value)?)
        }
        SpecFormat::Toml => {
            let mut text = String::from("# derived (not part of the spec)\n");
            for (key, value) in spec.derived() {
                let _ = writeln!(text, "#   {key} = {value:.4}");
            }
            text.push('\n');
            text.push_str(&toml_text(&spec)?);
            text
        }
    })
}

fn toml_text(spec: &VehicleSpec) -> Result<String> {
    Ok(spec.to_toml()?)
}

/// The `run` results table; header and rows share one layout.
fn format_rows(rows: &[ValidationRow]) -> String {
    let mut text = format!(
        "{:<40} {:>10} {:>12} {:>12} {:>12} {:>14}  {}\n",
        "quantity", "unit", "thesis", "empirical", "analytic", "phevsim", "result"
    );
    for row in rows {
        let optional =
            |value: Option<f64>| value.map_or_else(|| "-".to_string(), |value| table_value(&row.quantity, value, 12));
        let result = match row.pass {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "-",
        };
        let _ = writeln!(
            text,
            "{:<40} {:>10} {:>12} {:>12} {:>12} {}  {result}",
            row.quantity,
            row.unit,
            optional(row.thesis),
            optional(row.empirical),
            optional(row.analytic),
            table_value(&row.quantity, row.phevsim, 14)
        );
    }
    text
}

/// A quantity's value for a table column `width` wide, to four decimals; a
/// count (`…_count`) as a whole number, its last digit under the others'
/// units digit (46 starts was printed 46.0000).
fn table_value(name: &str, value: f64, width: usize) -> String {
    const DECIMALS_WIDTH: usize = 5;
    if name.ends_with("_count") && value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{:>whole$}{:DECIMALS_WIDTH$}", value as i64, "", whole = width.saturating_sub(DECIMALS_WIDTH))
    } else {
        format!("{value:>width$.4}")
    }
}

fn run_one(path: &std::path::Path, out: Option<PathBuf>, force: bool, progress: Arc<RunProgress>) -> Result<String> {
    let mut scenario = Scenario::load(path)?;
    scenario.progress = Some(progress);
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(scenario.stem()));
    let staged = StagedOutput::begin(&out, force)?;
    let outcome = study::run_scenario(&scenario, staged.path())?;
    staged.commit()?;
    let mut text = format!("{}: {}\n", scenario.spec.experiment, scenario.spec.title);
    text.push_str(&format_rows(&outcome.rows));
    let _ = writeln!(text, "wrote {}", out.join("summary.json").display());
    if outcome.history.is_some() && scenario.spec.outputs.time_series {
        let _ = writeln!(text, "wrote {}", out.join("timeseries.csv").display());
    }
    for figure in &outcome.figures {
        let _ = writeln!(text, "wrote {}", out.join(&figure.file).display());
    }
    Ok(text)
}

fn reproduce(options: &ReproduceOptions, strict: bool, force: bool) -> Result<ExitCode> {
    let staged = StagedOutput::begin(&options.out_dir, force)?;
    let staged_options = ReproduceOptions { out_dir: staged.path().to_path_buf(), ..options.clone() };
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let outcome = study::reproduce(&staged_options, &mut |done, total, name| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(name.to_string());
    })?;
    bar.finish_and_clear();
    staged.commit()?;
    let checked = outcome.rows.iter().filter(|row| row.pass.is_some()).count();
    let misses: Vec<&ValidationRow> = outcome.out_of_tolerance().collect();
    let mut text = format!(
        "{} scenarios, {} figures; {} of {checked} checked quantities within tolerance\n",
        outcome.scenarios_run,
        outcome.figures_written,
        checked - misses.len()
    );
    let _ = writeln!(text, "wrote {}", options.out_dir.join("validation.json").display());
    let _ = writeln!(text, "wrote {}", options.out_dir.join("report/index.html").display());
    if outcome.validation_doc_written {
        let _ = writeln!(text, "wrote {}", options.validation_doc.display());
    }
    print_all(&text)?;
    let reference = |value: Option<f64>| value.map_or_else(|| "—".to_string(), |value| format!("{value}"));
    for row in &misses {
        eprintln!(
            "outside tolerance: {} {} = {} (thesis {}, empirical {}, analytic {})",
            row.experiment,
            row.quantity,
            row.phevsim,
            reference(row.thesis),
            reference(row.empirical),
            reference(row.analytic)
        );
    }
    for failure in &outcome.failures {
        eprintln!("failed: {}: {}", failure.scenario, failure.message);
    }
    if outcome.validation_doc_withheld {
        eprintln!(
            "{} left as it was: a run with failed scenarios would drop their rows",
            options.validation_doc.display()
        );
    }
    if !outcome.failures.is_empty() {
        let message = format!("{} scenario(s) failed to run", outcome.failures.len());
        // Missing cycle files and bad scenarios are the user's input (exit 2).
        if outcome.failures.iter().all(|failure| failure.input) {
            return Err(UsageError(message).into());
        }
        anyhow::bail!(message);
    }
    if outcome.validation_doc_stale {
        return Err(UsageError(format!(
            "{} is not what the current code writes: run `phevsim reproduce` and commit it",
            options.validation_doc.display()
        ))
        .into());
    }
    if strict && !misses.is_empty() {
        anyhow::bail!("{} quantities outside tolerance (--strict)", misses.len());
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue "Reliability", item 12): the header lacked the
    /// analytic column, so "phevsim" sat over the wrong one.
    #[test]
    fn the_results_header_has_a_column_over_every_value() {
        let row = ValidationRow {
            experiment: "x".into(),
            quantity: "distance_km".into(),
            unit: "km",
            thesis: Some(1.0),
            empirical: Some(2.0),
            analytic: Some(3.0),
            phevsim: 4.0,
            tolerance: None,
            pass: Some(true),
        };
        let text = format_rows(&[row]);
        let lines: Vec<&str> = text.lines().collect();
        for (heading, value) in
            [("thesis", "1.0000"), ("empirical", "2.0000"), ("analytic", "3.0000"), ("phevsim", "4.0000")]
        {
            let end = |line: &str, word: &str| line.find(word).map(|at| at + word.len());
            assert_eq!(end(lines[0], heading), end(lines[1], value), "{heading} over {value}:\n{text}");
        }
    }
}
