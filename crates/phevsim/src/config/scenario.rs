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

use super::vehicle::{HybridMode, VehicleSpec, DEFAULT_VEHICLE};
use crate::cycle::{self, DriveCycle};
use crate::error::{Error, Result};
use crate::solver::{Method, Tolerances};
use crate::validate::Section;

mod analysis;

pub use analysis::{
    AnalysisSpec, ConventionSpec, FtpColdStartSpec, KinematicSignal, ModelSpec, ReferencePathSpec, SweptQuantity,
};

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
    /// The hybrid's operating mode for this scenario, in place of the
    /// vehicle's `control.hybrid.mode`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hybrid_mode: Option<HybridMode>,
    /// Values set in the vehicle's spec by key path for this scenario,
    /// e.g. `"control.pps.strategy" = "rule-table"`; the changed spec is
    /// validated as a loaded one is.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub vehicle_values: BTreeMap<String, toml::Value>,
    /// A drive cycle, for the cycle analyses; the dynamic analyses define
    /// their maneuver in `[analysis]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input: Option<InputSpec>,
    pub analysis: AnalysisSpec,
    #[serde(default)]
    pub solver: SolverSpec,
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
    /// Values from an analytic reference (a closed-form solution, a
    /// linear model), by metric name, each with its source. A zero value
    /// makes the tolerance absolute.
    #[serde(default)]
    pub analytic: BTreeMap<String, EmpiricalValue>,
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

/// The integrator of a dynamic analysis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SolverSpec {
    /// Adaptive Dormand–Prince 5(4); ode45's tolerances by default.
    DormandPrince45 {
        #[serde(default = "default_relative_tolerance")]
        relative_tolerance: f64,
        #[serde(default = "default_absolute_tolerance")]
        absolute_tolerance: f64,
        #[serde(default = "default_max_step_s")]
        max_step_s: f64,
        /// The run ends with an error after this many steps.
        #[serde(default = "default_max_steps")]
        max_steps: u64,
    },
    /// Fixed-step classical Runge–Kutta.
    RungeKutta4 {
        step_s: f64,
        #[serde(default = "default_max_steps")]
        max_steps: u64,
    },
}

fn default_max_steps() -> u64 {
    crate::solver::DEFAULT_MAX_STEPS
}

fn default_relative_tolerance() -> f64 {
    1e-3
}

fn default_absolute_tolerance() -> f64 {
    1e-6
}

fn default_max_step_s() -> f64 {
    0.1
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec::DormandPrince45 {
            relative_tolerance: default_relative_tolerance(),
            absolute_tolerance: default_absolute_tolerance(),
            max_step_s: default_max_step_s(),
            max_steps: default_max_steps(),
        }
    }
}

impl SolverSpec {
    /// The integration method.
    pub fn method(&self) -> Method {
        match *self {
            SolverSpec::DormandPrince45 { relative_tolerance, absolute_tolerance, max_step_s, .. } => {
                Method::DormandPrince45 {
                    tolerances: Tolerances { relative: relative_tolerance, absolute: absolute_tolerance },
                    max_step_s,
                    min_step_s: 1e-12,
                }
            }
            SolverSpec::RungeKutta4 { step_s, .. } => Method::RungeKutta4 { step_s },
        }
    }

    /// The method's name in scenario files.
    pub fn name(&self) -> &'static str {
        match self {
            SolverSpec::DormandPrince45 { .. } => "dormand-prince45",
            SolverSpec::RungeKutta4 { .. } => "runge-kutta4",
        }
    }

    /// The step budget of a run.
    pub fn max_steps(&self) -> u64 {
        match *self {
            SolverSpec::DormandPrince45 { max_steps, .. } | SolverSpec::RungeKutta4 { max_steps, .. } => max_steps,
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
        OutputSpec { output_interval_s: default_output_interval_s(), time_series: true, figures: true }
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
    /// Where its dynamic runs report their progress, if anyone watches.
    pub progress: Option<std::sync::Arc<crate::solver::RunProgress>>,
}

impl Scenario {
    /// Loads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = super::read_text(path)?;
        let spec = ScenarioSpec::from_toml(&path.display().to_string(), &text)?;
        Ok(Scenario { spec, path: path.to_path_buf(), progress: None })
    }

    /// The file's stem, used to name its output folder.
    pub fn stem(&self) -> String {
        self.path.file_stem().map_or_else(|| self.spec.experiment.clone(), |stem| stem.to_string_lossy().into_owned())
    }

    /// A name that is a built-in, or else a path relative to the scenario.
    fn relative(&self, name: &str) -> String {
        let base = self.path.parent().unwrap_or(Path::new("."));
        base.join(name).display().to_string()
    }

    /// The vehicle: a built-in name or a spec path relative to the scenario.
    pub fn vehicle(&self) -> Result<VehicleSpec> {
        let name = &self.spec.vehicle;
        match VehicleSpec::builtin(name) {
            Some(spec) => spec,
            None => VehicleSpec::resolve(&self.relative(name)),
        }
        .map_err(|error| self.keyed("vehicle", name, error))
    }

    /// An error about the file or name a key gives, said as this scenario's
    /// key: `scenario.toml: vehicle = "x.toml": x.toml:3: ...`.
    fn keyed(&self, key: &str, value: &str, error: Error) -> Error {
        Error::invalid(key, format!("\"{value}\""), error.to_string()).in_file(&self.path)
    }

    /// The drive cycle of a cycle input.
    pub fn cycle(&self) -> Result<DriveCycle> {
        let Some(InputSpec::Cycle { cycle: name }) = &self.spec.input else {
            return Err(Error::invalid("input", "absent", "this analysis needs [input] kind = \"cycle\""));
        };
        match cycle::builtin(name) {
            Some(cycle) => cycle,
            None => cycle::resolve(&self.relative(name)),
        }
        .map_err(|error| self.keyed("input.cycle", name, error))
    }
}

impl ScenarioSpec {
    /// Parses and validates scenario text; `label` names it in errors.
    pub fn from_toml(label: &str, text: &str) -> Result<Self> {
        let spec: ScenarioSpec = super::parse_toml(label, text)?;
        spec.validate().map_err(|error| error.in_file(Path::new(label)))?;
        Ok(spec)
    }

    /// Checks the labels and the numbers. That every reference names a
    /// metric the analysis reports is checked where the metrics are
    /// declared, beside the analyses (`study::check_references`).
    pub fn validate(&self) -> Result<()> {
        let top = Section::new("");
        let label_ok = !self.experiment.is_empty()
            && self.experiment.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '.');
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
        if let (Some(mode), AnalysisSpec::EvCycle { .. } | AnalysisSpec::ElectricRange { .. }) =
            (self.hybrid_mode, &self.analysis)
        {
            if mode != HybridMode::Ev {
                return Err(top.fail(
                    "hybrid_mode",
                    format!("\"{}\"", mode.name()),
                    &format!("the {} analysis drives EV mode", self.analysis.kind()),
                ));
            }
        }
        let initial = Section::new("initial");
        if self.initial.speed_mps != 0.0 {
            // No analysis reads it: the maneuvers carry their own initial speed.
            return Err(initial.fail(
                "speed_mps",
                self.initial.speed_mps,
                "no analysis reads it; a maneuver sets analysis.initial_speed_mps",
            ));
        }
        for (key, soc) in
            [("battery_soc", self.initial.battery_soc), ("ultracapacitor_soc", self.initial.ultracapacitor_soc)]
        {
            if let Some(soc) = soc {
                initial.within(key, soc, 0.0, 1.0)?;
                let reads = matches!(
                    self.analysis,
                    AnalysisSpec::EvCycle { .. }
                        | AnalysisSpec::HybridCycle { .. }
                        | AnalysisSpec::RegenBraking { .. }
                        | AnalysisSpec::PpsStep { .. }
                        | AnalysisSpec::EngineOnOff { .. }
                ) || (key == "ultracapacitor_soc"
                    && matches!(self.analysis, AnalysisSpec::HybridSocSweep { .. }));
                if !reads {
                    return Err(initial.fail(
                        key,
                        soc,
                        &format!(
                            "only the ev-cycle, hybrid-cycle, regen-braking, pps-step and engine-on-off analyses \
                             read it (hybrid-soc-sweep reads ultracapacitor_soc), not {}",
                            self.analysis.kind()
                        ),
                    ));
                }
            }
        }
        let outputs = Section::new("outputs");
        outputs.positive("output_interval_s", self.outputs.output_interval_s)?;
        // Options the analysis would ignore are refused, as unknown keys are.
        if !self.analysis.integrates() && self.solver != SolverSpec::default() {
            return Err(Error::invalid(
                "solver",
                self.solver.name(),
                format!(
                    "the {} analysis integrates nothing and would ignore it; remove [solver]",
                    self.analysis.kind()
                ),
            ));
        }
        if !self.analysis.reads_output_interval() && self.outputs.output_interval_s != default_output_interval_s() {
            return Err(outputs.fail(
                "output_interval_s",
                self.outputs.output_interval_s,
                &format!(
                    "the {} analysis records at its own steps and would ignore it; remove the key",
                    self.analysis.kind()
                ),
            ));
        }
        if self.analysis.needs_cycle() != self.input.is_some() {
            let rule = if self.analysis.needs_cycle() {
                "a cycle analysis needs [input] kind = \"cycle\""
            } else {
                "a dynamic analysis defines its maneuver in [analysis]; remove [input]"
            };
            return Err(top.fail("input", if self.input.is_some() { "present" } else { "absent" }, rule));
        }
        self.validate_analysis()?;
        for (name, reference) in &self.thesis {
            let section = Section::new("thesis");
            section.finite(format_args!("{name}.value"), reference.value)?;
            if let Some(tolerance) = reference.tolerance {
                section.within(format_args!("{name}.tolerance"), tolerance, 0.0, 10.0)?;
            }
        }
        let mut tolerances: BTreeMap<&str, &str> = self
            .thesis
            .iter()
            .filter(|(_, reference)| reference.tolerance.is_some())
            .map(|(name, _)| (name.as_str(), "thesis"))
            .collect();
        for (table, references) in [("empirical", &self.empirical), ("analytic", &self.analytic)] {
            let section = Section::new(table);
            for (name, reference) in references {
                section.finite(format_args!("{name}.value"), reference.value)?;
                if let Some(tolerance) = reference.tolerance {
                    section.within(format_args!("{name}.tolerance"), tolerance, 0.0, 10.0)?;
                    if let Some(other) = tolerances.insert(name, table) {
                        return Err(section.fail(
                            format!("{name}.tolerance"),
                            tolerance,
                            &format!("{other}.{name} carries a tolerance already: only one reference may"),
                        ));
                    }
                }
                if reference.source.trim().is_empty() {
                    return Err(section.fail(format!("{name}.source"), "\"\"", "must name the source"));
                }
            }
        }
        Ok(())
    }
}

impl ScenarioSpec {
    /// Checks the analysis's own numbers and the solver.
    fn validate_analysis(&self) -> Result<()> {
        let section = Section::new("analysis");
        match &self.analysis {
            AnalysisSpec::CycleStatistics { .. } | AnalysisSpec::CycleKinematics { .. } => {}
            AnalysisSpec::TireCurves { loads_n, .. } => {
                section.finite_list("loads_n", loads_n, 1)?;
                for (index, load) in loads_n.iter().enumerate() {
                    section.within(format_args!("loads_n[{index}]"), *load, 100.0, 20_000.0)?;
                }
            }
            AnalysisSpec::CoastDown { initial_speed_mps, duration_s, .. } => {
                section.within("initial_speed_mps", *initial_speed_mps, 1.0, 80.0)?;
                section.within("duration_s", *duration_s, 0.1, 3600.0)?;
            }
            AnalysisSpec::SteadyCornering { speed_mps, steer_rate_radps, duration_s, fit_limit_mps2 } => {
                section.within("speed_mps", *speed_mps, 1.0, 60.0)?;
                section.within("steer_rate_radps", *steer_rate_radps, 1e-5, 0.1)?;
                section.within("duration_s", *duration_s, 1.0, 3600.0)?;
                section.within("fit_limit_mps2", *fit_limit_mps2, 0.5, 8.0)?;
            }
            AnalysisSpec::EnergyBalance { initial_speed_mps, duration_s, steer } => {
                section.within("initial_speed_mps", *initial_speed_mps, 1.0, 80.0)?;
                section.within("duration_s", *duration_s, 0.1, 3600.0)?;
                steer.validate("analysis.steer")?;
            }
            AnalysisSpec::BrakeLock { initial_speed_mps, brake_torque_nm, duration_s }
            | AnalysisSpec::StopAndHold { initial_speed_mps, brake_torque_nm, duration_s } => {
                section.within("initial_speed_mps", *initial_speed_mps, 0.5, 80.0)?;
                section.within("brake_torque_nm", *brake_torque_nm, 1.0, 50_000.0)?;
                section.within("duration_s", *duration_s, 0.1, 3600.0)?;
            }
            AnalysisSpec::DoubleLaneChange {
                speed_mps,
                min_lookahead_m,
                lookahead_time_s,
                feed_forward_preview_s,
                path_margin_m,
                ..
            } => {
                section.within("feed_forward_preview_s", *feed_forward_preview_s, 0.0, 2.0)?;
                section.within("path_margin_m", *path_margin_m, 0.0, 1.0)?;
                section.within("speed_mps", *speed_mps, 1.0, 60.0)?;
                section.within("min_lookahead_m", *min_lookahead_m, 0.5, 100.0)?;
                section.within("lookahead_time_s", *lookahead_time_s, 0.0, 10.0)?;
            }
            AnalysisSpec::EngineMap {}
            | AnalysisSpec::BatteryTables {}
            | AnalysisSpec::MotorMap {}
            | AnalysisSpec::EvCycle { .. }
            | AnalysisSpec::HybridCycle { .. } => {}
            AnalysisSpec::CycleFuel { ftp_cold_start } => validate_cold_start(ftp_cold_start.as_ref())?,
            AnalysisSpec::CycleForward { label_factor, ftp_cold_start, .. } => {
                if let Some(factor) = label_factor {
                    section.efficiency("label_factor", *factor)?;
                }
                validate_cold_start(ftp_cold_start.as_ref())?;
            }
            AnalysisSpec::FuelSensitivity { throttle_fractions, speeds_mps, .. } => {
                section.finite_list("throttle_fractions", throttle_fractions, 1)?;
                for (index, throttle) in throttle_fractions.iter().enumerate() {
                    section.within(format_args!("throttle_fractions[{index}]"), *throttle, 0.0, 1.0)?;
                }
                section.finite_list("speeds_mps", speeds_mps, 1)?;
                for (index, speed) in speeds_mps.iter().enumerate() {
                    section.within(format_args!("speeds_mps[{index}]"), *speed, 0.5, 70.0)?;
                }
            }
            AnalysisSpec::HybridSocSweep { battery_socs } => {
                section.finite_list("battery_socs", battery_socs, 2)?;
                for (index, soc) in battery_socs.iter().enumerate() {
                    section.within(format_args!("battery_socs[{index}]"), *soc, 0.0, 1.0)?;
                }
            }
            AnalysisSpec::BrakeDistribution { adhesions } => {
                section.finite_list("adhesions", adhesions, 0)?;
                for (index, adhesion) in adhesions.iter().enumerate() {
                    section.within(format_args!("adhesions[{index}]"), *adhesion, 0.05, 1.5)?;
                }
            }
            AnalysisSpec::BrakeStability {
                initial_speed_mps,
                lock_torque_nm,
                steer_pulse_rad,
                steer_pulse_s,
                duration_s,
            } => {
                section.within("initial_speed_mps", *initial_speed_mps, 1.0, 70.0)?;
                section.within("lock_torque_nm", *lock_torque_nm, 1.0, 50_000.0)?;
                section.within("steer_pulse_rad", *steer_pulse_rad, -0.5, 0.5)?;
                section.within("duration_s", *duration_s, 0.1, 600.0)?;
                section.within("steer_pulse_s", *steer_pulse_s, 0.0, *duration_s)?;
            }
            AnalysisSpec::EngineOnOff { speed_mps, duration_s } => {
                section.within("speed_mps", *speed_mps, 0.5, 70.0)?;
                section.within("duration_s", *duration_s, 2.0, 36_000.0)?;
            }
            AnalysisSpec::PpsStep { speed_mps, load_power_w, duration_s } => {
                section.within("speed_mps", *speed_mps, 0.0, 70.0)?;
                section.within("load_power_w", *load_power_w, -500_000.0, 500_000.0)?;
                if *load_power_w == 0.0 {
                    return Err(section.fail("load_power_w", load_power_w, "must not be 0: a step of nothing"));
                }
                section.within("duration_s", *duration_s, 0.01, 3600.0)?;
            }
            AnalysisSpec::RegenBraking {
                initial_speed_mps, deceleration_g, duration_s, brake_delay_s, steer, ..
            } => {
                section.within("initial_speed_mps", *initial_speed_mps, 1.0, 70.0)?;
                section.within("deceleration_g", *deceleration_g, 0.01, 1.5)?;
                section.within("duration_s", *duration_s, 0.1, 600.0)?;
                section.within("brake_delay_s", *brake_delay_s, 0.0, *duration_s)?;
                steer.validate("analysis.steer")?;
            }
            AnalysisSpec::ElectricRange { max_repeats } => {
                if !(1..=1000).contains(max_repeats) {
                    return Err(section.fail("max_repeats", max_repeats, "must be in [1, 1000]"));
                }
            }
            AnalysisSpec::StoppingDistance { initial_speed_mps, duration_s, .. } => {
                section.within("initial_speed_mps", *initial_speed_mps, 1.0, 80.0)?;
                section.within("duration_s", *duration_s, 0.5, 600.0)?;
            }
            AnalysisSpec::Acceleration { duration_s, speeds_mph, .. } => {
                section.within("duration_s", *duration_s, 1.0, 600.0)?;
                section.finite_list("speeds_mph", speeds_mph, 1)?;
                for (index, speed) in speeds_mph.iter().enumerate() {
                    section.within(format_args!("speeds_mph[{index}]"), *speed, 1.0, 200.0)?;
                }
            }
            AnalysisSpec::VehicleDynamics { initial_speed_mps, duration_s, steer, torque, .. } => {
                section.within("initial_speed_mps", *initial_speed_mps, 0.0, 80.0)?;
                section.within("duration_s", *duration_s, 0.01, 36_000.0)?;
                steer.validate("analysis.steer")?;
                if let Some(torque) = torque {
                    torque.validate("analysis.torque")?;
                }
            }
        }
        let solver = Section::new("solver");
        match self.solver {
            SolverSpec::DormandPrince45 { relative_tolerance, absolute_tolerance, max_step_s, .. } => {
                solver.within("relative_tolerance", relative_tolerance, 1e-14, 0.1)?;
                solver.within("absolute_tolerance", absolute_tolerance, 1e-16, 1.0)?;
                solver.within("max_step_s", max_step_s, 1e-6, 10.0)?;
            }
            SolverSpec::RungeKutta4 { step_s, .. } => {
                solver.within("step_s", step_s, FIXED_STEP_RANGE_S.0, FIXED_STEP_RANGE_S.1)?;
            }
        }
        if self.solver.max_steps() == 0 {
            return Err(solver.fail("max_steps", 0, "must be >= 1"));
        }
        Ok(())
    }
}

/// The fixed steps RK4 takes, s, before the vehicle is known.
const FIXED_STEP_RANGE_S: (f64, f64) = (1e-6, 1.0);

/// Checks a fixed step (`key` in `section`): within
/// [`FIXED_STEP_RANGE_S`] and no longer than the vehicle's control period.
/// The integrator stops at every control tick, so a longer step was
/// silently the period (RK4 at 0.5 s gave 0.01 s's results).
pub(crate) fn check_fixed_step(section: Section<'_>, key: &str, step_s: f64, control_period_s: f64) -> Result<()> {
    section.within(key, step_s, FIXED_STEP_RANGE_S.0, FIXED_STEP_RANGE_S.1)?;
    // A step that rounds to the period (0.01 against 0.01) is the period.
    if step_s > control_period_s * (1.0 + 1e-9) {
        let rule = format!(
            "must be at most the vehicle's control period (control.control_period_s = {} s): the integrator stops at every control tick",
            crate::validate::number(control_period_s)
        );
        return Err(section.fail(key, crate::validate::number(step_s), &rule));
    }
    Ok(())
}

/// `[analysis.ftp_cold_start]`: a bag within an hour, a cold bag burning at
/// least what the hot one does and at most three times as much.
fn validate_cold_start(spec: Option<&FtpColdStartSpec>) -> Result<()> {
    let Some(spec) = spec else { return Ok(()) };
    let section = Section::new("analysis.ftp_cold_start");
    section.within("bag_1_duration_s", spec.bag_1_duration_s, 1.0, 3600.0)?;
    section.within("cold_to_hot_fuel_ratio", spec.cold_to_hot_fuel_ratio, 1.0, 3.0)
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

    /// Regression (issue "Reliability", item 16): options the analysis
    /// ignores were accepted silently, and a bad vehicle or cycle did not
    /// name the scenario or its key.
    #[test]
    fn ignored_options_are_refused_and_bad_names_say_which_key() {
        let message =
            parse(&format!("{VALID}[solver]\nmethod = \"runge-kutta4\"\nstep_s = 0.001\n")).unwrap_err().to_string();
        assert!(
            message.contains("solver = runge-kutta4: the cycle-statistics analysis integrates nothing"),
            "{message}"
        );
        let fuel = VALID.replace("kind = \"cycle-statistics\"\nconvention = \"thesis\"", "kind = \"cycle-fuel\"");
        let fuel = fuel.replace("[thesis]\ndistance_km = { value = 11.99, tolerance = 0.005 }\n", "");
        parse(&fuel).expect("the default interval is fine");
        let message = parse(&format!("{fuel}[outputs]\noutput_interval_s = 0.1\n")).unwrap_err().to_string();
        assert!(
            message.contains("outputs.output_interval_s = 0.1: the cycle-fuel analysis records at its own steps"),
            "{message}"
        );
        parse(&format!("{VALID}[outputs]\noutput_interval_s = 0.1\n")).expect("statistics record at the interval");

        let scenario =
            |text: &str| Scenario { spec: parse(text).expect("valid"), path: "dir/s.toml".into(), progress: None };
        let message = scenario(&VALID.replace("cycle = \"udds\"", "cycle = \"nowhere.csv\"")).cycle().unwrap_err();
        assert!(message.is_input_error());
        let message = message.to_string();
        assert!(message.starts_with("dir/s.toml: input.cycle = \"nowhere.csv\": unknown cycle"), "{message}");
        let message = scenario(&VALID.replace("chapter = \"4\"", "chapter = \"4\"\nvehicle = \"no-such-car\""))
            .vehicle()
            .unwrap_err()
            .to_string();
        assert!(message.starts_with("dir/s.toml: vehicle = \"no-such-car\": unknown vehicle"), "{message}");
    }

    #[test]
    fn a_label_factor_outside_zero_to_one_is_refused() {
        let forward = VALID.replace("kind = \"cycle-statistics\"\nconvention = \"thesis\"", "kind = \"cycle-forward\"");
        let forward = forward.replace("[thesis]\ndistance_km = { value = 11.99, tolerance = 0.005 }\n", "");
        parse(&forward.replace("kind = \"cycle-forward\"", "kind = \"cycle-forward\"\nlabel_factor = 0.9"))
            .expect("valid");
        let text = forward.replace("kind = \"cycle-forward\"", "kind = \"cycle-forward\"\nlabel_factor = 1.5");
        let message = parse(&text).unwrap_err().to_string();
        assert!(message.contains("analysis.label_factor = 1.5: must be within (0, 1]"), "{message}");
    }

    #[test]
    fn an_ftp_cold_start_with_a_cold_bag_thriftier_than_the_hot_one_is_refused() {
        let fuel = VALID.replace("kind = \"cycle-statistics\"\nconvention = \"thesis\"", "kind = \"cycle-fuel\"");
        let fuel = fuel.replace("[thesis]\ndistance_km = { value = 11.99, tolerance = 0.005 }\n", "");
        let with = |ratio: &str| {
            fuel.replace(
                "kind = \"cycle-fuel\"",
                &format!("kind = \"cycle-fuel\"\nftp_cold_start = {{ bag_1_duration_s = 505.0, cold_to_hot_fuel_ratio = {ratio} }}"),
            )
        };
        parse(&with("1.2")).expect("valid");
        let message = parse(&with("0.8")).unwrap_err().to_string();
        assert!(message.contains("analysis.ftp_cold_start.cold_to_hot_fuel_ratio = 0.8"), "{message}");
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
        let message = parse(&VALID.replace("convention = \"thesis\"", "convention = \"thesis\"\nspeed = 3"))
            .unwrap_err()
            .to_string();
        assert!(message.contains("unknown field `speed`"), "{message}");
        assert!(message.starts_with("s.toml:"), "{message}");
        let message = parse(&VALID.replace("kind = \"cycle-statistics\"", "kind = \"magic\"")).unwrap_err().to_string();
        assert!(message.contains("unknown variant `magic`"), "{message}");
    }

    /// Regression: `[initial]` was read by no analysis and silently ignored.
    #[test]
    fn initial_conditions_no_analysis_reads_are_refused() {
        let message = parse(&format!("{VALID}[initial]\nspeed_mps = 10.0\n")).unwrap_err().to_string();
        assert!(message.starts_with("initial.speed_mps = 10: no analysis reads it"), "{message}");
        let message = parse(&format!("{VALID}[initial]\nbattery_soc = 0.7\n")).unwrap_err().to_string();
        assert!(
            message.contains(
                "only the ev-cycle, hybrid-cycle, regen-braking, pps-step and engine-on-off analyses read it \
                 (hybrid-soc-sweep reads ultracapacitor_soc), not cycle-statistics"
            ),
            "{message}"
        );
        let ev = VALID.replace("kind = \"cycle-statistics\"\nconvention = \"thesis\"", "kind = \"ev-cycle\"");
        let ev = ev.replace("[thesis]\ndistance_km = { value = 11.99, tolerance = 0.005 }\n", "");
        parse(&format!("{ev}[initial]\nbattery_soc = 0.7\n")).expect("ev-cycle reads the SOC");
    }

    #[test]
    fn references_carry_one_tolerance_and_a_source() {
        let both = format!("{VALID}[empirical]\ndistance_km = {{ value = 12.0, tolerance = 0.1, source = \"x\" }}\n");
        assert!(parse(&both).unwrap_err().to_string().contains("only one reference may"));
        let no_source = format!("{VALID}[empirical]\ndistance_km = {{ value = 12.0, source = \" \" }}\n");
        assert!(parse(&no_source).is_err());
        assert!(parse(&VALID.replace("experiment = \"table-4.1\"", "experiment = \"Table 4.1\"")).is_err());
    }
}
