//! Subcommands and their printing.

use std::fmt::Write as _;
use std::io::Write as _;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use phevsim::config::vehicle::{VehicleSpec, DEFAULT_VEHICLE};
use phevsim::cycle::{self, CycleReport, ReportConvention};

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
pub fn run(cli: Cli) -> Result<ExitCode> {
    let text = match cli.command {
        Command::Cycle { command } => match command {
            CycleCommand::List => cycle_list(),
            CycleCommand::Stats {
                cycle,
                vehicle,
                format,
                convention,
            } => cycle_stats(&cycle, &vehicle, format, convention.into())?,
        },
        Command::Vehicle { command } => match command {
            VehicleCommand::Show { vehicle, format } => vehicle_show(&vehicle, format)?,
            VehicleCommand::Check { path } => {
                let spec = VehicleSpec::load(&path)?;
                format!("{}: ok ({})\n", path.display(), spec.name)
            }
        },
    };
    print_all(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// Writes to stdout; a closed pipe (e.g. `| head`) is not an error.
fn print_all(text: &str) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.context("cannot write to stdout"),
    }
}

fn cycle_list() -> String {
    let mut text = String::new();
    for (name, title) in cycle::builtin_names() {
        let _ = writeln!(text, "{name:<8} {title}");
    }
    text
}

fn cycle_stats(
    cycle_name: &str,
    vehicle: &str,
    format: Format,
    convention: ReportConvention,
) -> Result<String> {
    let drive_cycle = cycle::resolve(cycle_name)?;
    let spec = VehicleSpec::resolve(vehicle)?;
    let report = CycleReport::new(
        &cycle::statistics(&drive_cycle, &spec.road_load()),
        convention,
    );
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
            let mut text = format!(
                "{:<40} {}\n{:<40} {}\n",
                "Drive cycle",
                drive_cycle.name(),
                "Vehicle (road load)",
                spec.name
            );
            for (key, label, value) in report.rows() {
                let decimals = if key.contains("energy") || key.ends_with("ratio") {
                    4
                } else {
                    2
                };
                let _ = writeln!(text, "{label:<40} {value:.decimals$}");
            }
            text
        }
    })
}

fn vehicle_show(vehicle: &str, format: SpecFormat) -> Result<String> {
    let spec = VehicleSpec::resolve(vehicle)?;
    let derived: serde_json::Map<String, serde_json::Value> = spec
        .derived()
        .into_iter()
        .map(|(key, value)| (key.to_string(), value.into()))
        .collect();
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
