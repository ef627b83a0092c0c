//! The scenario spec: one experiment, as data. A scenario names a vehicle,
//! an input (a drive cycle; maneuvers come with the dynamic models), the
//! analysis to run, the initial conditions, what to write, and optionally
//! the thesis's and the real world's numbers for it.
//!
//! ```toml
//! experiment = "table-4.1"       # the thesis's own label
//! title = "UDDS drive cycle characteristics"
//! chapter = "4"
//! vehicle = "pacifica-stock"     # a built-in name or a path relative to this file
//!
//! [input]
//! kind = "cycle"
//! cycle = "udds"                 # a built-in name or a path relative to this file
//!
//! [analysis]
//! kind = "cycle-statistics"
//! convention = "thesis"
//!
//! [thesis]
//! distance_km = { value = 11.99, tolerance = 0.005 }   # relative tolerance
//!
//! [empirical]
//! distance_km = { value = 11.99, source = "EPA" }
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::vehicle::{VehicleSpec, DEFAULT_VEHICLE};
use crate::cycle::{self, CycleReport, DriveCycle};
use crate::error::Result;
use crate::validate::Section;

/// A whole scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// The thesis's label for the experiment, e.g. `table-4.1`, `figure-3.2`.
    pub experiment: String,
    pub title: String,
    /// The thesis chapter or appendix, e.g. `4` or `B`.
    pub chapter: String,
    #[serde(default = "default_vehicle")]
    pub vehicle: String,
    pub input: InputSpec,
    pub analysis: AnalysisSpec,
    #[serde(default)]
    pub initial: InitialSpec,
    #[serde(default)]
    pub outputs: OutputSpec,
    /// The thesis's numbers, by metric name.
    #[serde(default)]
    pub thesis: BTreeMap<String, ThesisValue>,
    /// Real-world numbers, by metric name, each with its source.
    #[serde(default)]
    pub empirical: BTreeMap<String, EmpiricalValue>,
}

fn default_vehicle() -> String {
    DEFAULT_VEHICLE.to_string()
}

/// What drives the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum InputSpec {
    /// A drive cycle: a built-in name or a file path.
    Cycle { cycle: String },
}

/// How cycle statistics are presented.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ConventionSpec {
    Standard,
    Thesis,
}

impl From<ConventionSpec> for cycle::ReportConvention {
    fn from(convention: ConventionSpec) -> Self {
        match convention {
            ConventionSpec::Standard => cycle::ReportConvention::Standard,
            ConventionSpec::Thesis => cycle::ReportConvention::Thesis,
        }
    }
}

/// Which kinematic signal of a cycle a figure shows (Appendix B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KinematicSignal {
    Displacement,
    Velocity,
    Acceleration,
}

impl KinematicSignal {
    /// The metrics reported with this signal's figure.
    pub fn metric_names(self) -> &'static [&'static str] {
        match self {
            KinematicSignal::Displacement => &["duration_s", "distance_km"],
            KinematicSignal::Velocity => &["max_speed_kmph", "mean_speed_kmph"],
            KinematicSignal::Acceleration => &["max_acceleration_mps2", "max_deceleration_mps2"],
        }
    }
}

/// What is computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum AnalysisSpec {
    /// The cycle's statistics under the vehicle's road load (Tables 4.x).
    CycleStatistics { convention: ConventionSpec },
    /// One kinematic signal of the cycle against time (Appendix B).
    CycleKinematics { signal: KinematicSignal },
}

impl AnalysisSpec {
    /// The analysis's name in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            AnalysisSpec::CycleStatistics { .. } => "cycle-statistics",
            AnalysisSpec::CycleKinematics { .. } => "cycle-kinematics",
        }
    }

    /// Every metric the analysis reports.
    pub fn metric_names(&self) -> &'static [&'static str] {
        match self {
            AnalysisSpec::CycleStatistics { .. } => &CycleReport::KEYS,
            AnalysisSpec::CycleKinematics { signal } => signal.metric_names(),
        }
    }
}

/// Initial conditions of a dynamic run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Initial forward speed, m/s.
    #[serde(default)]
    pub speed_mps: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery_soc: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ultracapacitor_soc: Option<f64>,
}

/// What a run writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Interval between recorded rows of the time series, s.
    #[serde(default = "default_output_interval_s")]
    pub output_interval_s: f64,
    #[serde(default = "default_true")]
    pub time_series: bool,
    #[serde(default = "default_true")]
    pub figures: bool,
}

fn default_output_interval_s() -> f64 {
    1.0
}

fn default_true() -> bool {
    true
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            output_interval_s: default_output_interval_s(),
            time_series: true,
            figures: true,
        }
    }
}

/// A thesis number, with an optional relative tolerance for the check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThesisValue {
    pub value: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
}

/// A real-world number with its source.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmpiricalValue {
    pub value: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    pub source: String,
}

/// A scenario read from a file, with paths resolved against its folder.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub spec: ScenarioSpec,
    /// The scenario file.
    pub path: PathBuf,
}

impl Scenario {
    /// Loads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = super::read_text(path)?;
        let label = path.display().to_string();
        let spec: ScenarioSpec = super::parse_toml(&label, &text)?;
        spec.validate().map_err(|error| error.in_file(path))?;
        Ok(Scenario {
            spec,
            path: path.to_path_buf(),
        })
    }

    /// The file's stem, used to name its output folder.
    pub fn stem(&self) -> String {
        self.path.file_stem().map_or_else(
            || self.spec.experiment.clone(),
            |stem| stem.to_string_lossy().into_owned(),
        )
    }

    /// A name that is a built-in, or else a path relative to the scenario.
    fn relative(&self, name: &str) -> String {
        let base = self.path.parent().unwrap_or(Path::new("."));
        base.join(name).display().to_string()
    }

    /// The vehicle: a built-in name or a spec path relative to the scenario.
    pub fn vehicle(&self) -> Result<VehicleSpec> {
        match VehicleSpec::builtin(&self.spec.vehicle) {
            Some(spec) => spec,
            None => VehicleSpec::resolve(&self.relative(&self.spec.vehicle)),
        }
    }

    /// The drive cycle of a cycle input.
    pub fn cycle(&self) -> Result<DriveCycle> {
        let InputSpec::Cycle { cycle: name } = &self.spec.input;
        match cycle::builtin(name) {
            Some(cycle) => cycle,
            None => cycle::resolve(&self.relative(name)),
        }
    }
}

impl ScenarioSpec {
    /// Checks the labels, the numbers and that every reference names a
    /// metric the analysis reports.
    pub fn validate(&self) -> Result<()> {
        let top = Section::new("");
        let label_ok = !self.experiment.is_empty()
            && self
                .experiment
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '.');
        if !label_ok {
            return Err(top.fail(
                "experiment",
                format!("\"{}\"", self.experiment),
                "must be a lowercase label such as \"table-4.1\"",
            ));
        }
        if self.title.trim().is_empty() {
            return Err(top.fail("title", "\"\"", "must not be empty"));
        }
        if self.chapter.trim().is_empty() {
            return Err(top.fail("chapter", "\"\"", "must not be empty"));
        }
        let initial = Section::new("initial");
        initial.non_negative("speed_mps", self.initial.speed_mps)?;
        for (key, soc) in [
            ("battery_soc", self.initial.battery_soc),
            ("ultracapacitor_soc", self.initial.ultracapacitor_soc),
        ] {
            if let Some(soc) = soc {
                initial.within(key, soc, 0.0, 1.0)?;
            }
        }
        Section::new("outputs").positive("output_interval_s", self.outputs.output_interval_s)?;
        let known = self.analysis.metric_names();
        let unknown_rule = || {
            format!(
                "is not a metric of {} (known: {})",
                self.analysis.kind(),
                known.join(", ")
            )
        };
        for (name, reference) in &self.thesis {
            let section = Section::new("thesis");
            if !known.contains(&name.as_str()) {
                return Err(section.fail(name, reference.value, &unknown_rule()));
            }
            section.finite(&format!("{name}.value"), reference.value)?;
            if let Some(tolerance) = reference.tolerance {
                section.within(&format!("{name}.tolerance"), tolerance, 0.0, 10.0)?;
            }
        }
        for (name, reference) in &self.empirical {
            let section = Section::new("empirical");
            if !known.contains(&name.as_str()) {
                return Err(section.fail(name, reference.value, &unknown_rule()));
            }
            section.finite(&format!("{name}.value"), reference.value)?;
            if let Some(tolerance) = reference.tolerance {
                section.within(&format!("{name}.tolerance"), tolerance, 0.0, 10.0)?;
                if self
                    .thesis
                    .get(name)
                    .is_some_and(|thesis| thesis.tolerance.is_some())
                {
                    return Err(section.fail(
                        &format!("{name}.tolerance"),
                        tolerance,
                        "only one of thesis and empirical may carry a tolerance",
                    ));
                }
            }
            if reference.source.trim().is_empty() {
                return Err(section.fail(
                    &format!("{name}.source"),
                    "\"\"",
                    "must name the source",
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VALID: &str = r#"
experiment = "table-4.1"
title = "UDDS"
chapter = "4"
[input]
kind = "cycle"
cycle = "udds"
[analysis]
kind = "cycle-statistics"
convention = "thesis"
[thesis]
distance_km = { value = 11.99, tolerance = 0.005 }
"#;

    fn parse(text: &str) -> Result<ScenarioSpec> {
        let spec: ScenarioSpec = crate::config::parse_toml("s.toml", text)?;
        spec.validate()?;
        Ok(spec)
    }

    #[test]
    fn a_valid_scenario_parses_with_defaults() {
        let spec = parse(VALID).unwrap();
        assert_eq!(spec.vehicle, "pacifica-stock");
        assert_eq!(spec.outputs.output_interval_s, 1.0);
        assert_eq!(spec.thesis["distance_km"].tolerance, Some(0.005));
    }

    #[test]
    fn unknown_keys_name_their_path() {
        let message = parse(&VALID.replace(
            "convention = \"thesis\"",
            "convention = \"thesis\"\nspeed = 3",
        ))
        .unwrap_err()
        .to_string();
        assert!(message.contains("unknown field `speed`"), "{message}");
        assert!(message.starts_with("s.toml:"), "{message}");
        let message = parse(&VALID.replace("kind = \"cycle-statistics\"", "kind = \"magic\""))
            .unwrap_err()
            .to_string();
        assert!(message.contains("unknown variant `magic`"), "{message}");
    }

    #[test]
    fn references_must_name_known_metrics_and_one_tolerance() {
        let message = parse(&VALID.replace("distance_km = {", "distance_miles = {"))
            .unwrap_err()
            .to_string();
        assert!(
            message
                .starts_with("thesis.distance_miles = 11.99: is not a metric of cycle-statistics"),
            "{message}"
        );
        let both = format!("{VALID}[empirical]\ndistance_km = {{ value = 12.0, tolerance = 0.1, source = \"x\" }}\n");
        assert!(parse(&both)
            .unwrap_err()
            .to_string()
            .contains("only one of thesis and empirical"));
        let no_source =
            format!("{VALID}[empirical]\ndistance_km = {{ value = 12.0, source = \" \" }}\n");
        assert!(parse(&no_source).is_err());
        assert!(
            parse(&VALID.replace("experiment = \"table-4.1\"", "experiment = \"Table 4.1\""))
                .is_err()
        );
    }
}
