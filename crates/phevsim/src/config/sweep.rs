//! The sweep file: one vehicle changed by each design of a grid (or of a
//! list), run over each of its cycles.
//!
//! ```toml
//! vehicle = "pacifica-phev"            # a built-in name or a path relative to this file
//! cycles = ["udds", "us06"]            # built-in names or paths relative to this file
//! mode = "backward"                    # or "forward" (on `model`, default "ers")
//! hybrid_mode = "blend"                # optional: the hybrid's mode for every run
//! fixed_step_s = 0.01                  # optional, forward only: RK4 at this step, s,
//!                                      # at most the control period (else adaptive DP45)
//!
//! [grid]                               # the Cartesian product, keys in name order
//! "battery.capacity_ah" = [30.0, 35.0, 40.0]
//! "ultracapacitor.capacitance_f" = [80.0, 98.6]
//! ```
//!
//! or, instead of `[grid]`, a list of designs:
//!
//! ```toml
//! [[designs]]
//! "chassis.mass_kg" = 2100.0
//! ```
//!
//! Every key is a spec key path, as `VehicleSpec::with_values` takes.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::scenario::ModelSpec;
use super::vehicle::{HybridMode, VehicleSpec};
use crate::cycle::{self, DriveCycle};
use crate::error::{Error, Result};

/// How each run of a sweep goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepMode {
    #[default]
    Backward,
    Forward,
}

/// One design: each swept key path with its value, in the file's order.
pub type Design = Vec<(String, serde_json::Value)>;

/// A sweep file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    vehicle: String,
    cycles: Vec<String>,
    #[serde(default)]
    mode: SweepMode,
    #[serde(default = "default_model")]
    model: ModelSpec,
    #[serde(default)]
    hybrid_mode: Option<HybridMode>,
    #[serde(default)]
    fixed_step_s: Option<f64>,
    #[serde(default)]
    grid: toml::Table,
    #[serde(default)]
    designs: Vec<toml::Table>,
}

fn default_model() -> ModelSpec {
    ModelSpec::Ers
}

/// A loaded, validated sweep: its vehicle and cycles resolved and its
/// designs expanded.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub path: PathBuf,
    pub vehicle: VehicleSpec,
    pub cycles: Vec<DriveCycle>,
    pub mode: SweepMode,
    pub model: ModelSpec,
    /// A forward sweep's fixed RK4 step, s (adaptive Dormand–Prince without).
    pub fixed_step_s: Option<f64>,
    /// The swept key paths (the CSV's columns): a grid's in name order, a
    /// list's in the order first named.
    pub keys: Vec<String>,
    pub designs: Vec<Design>,
}

impl Sweep {
    /// Loads, validates and expands a sweep file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = super::read_text(path)?;
        let label = path.display().to_string();
        let file: SweepFile = super::parse_toml(&label, &text)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let relative = |name: &str| base.join(name).display().to_string();
        let keyed = |key: &str, value: &str, error: Error| {
            Error::invalid(key, format!("\"{value}\""), error.to_string()).in_file(path)
        };
        let mut vehicle = match VehicleSpec::builtin(&file.vehicle) {
            Some(spec) => spec,
            None => VehicleSpec::resolve(&relative(&file.vehicle)),
        }
        .map_err(|error| keyed("vehicle", &file.vehicle, error))?;
        if let Some(mode) = file.hybrid_mode {
            vehicle = vehicle.in_hybrid_mode(mode).map_err(|error| error.in_file(path))?;
        }
        if file.cycles.is_empty() {
            return Err(Error::invalid("cycles", "[]", "needs at least one cycle").in_file(path));
        }
        let cycles = file
            .cycles
            .iter()
            .enumerate()
            .map(|(index, name)| {
                match cycle::builtin(name) {
                    Some(cycle) => cycle,
                    None => cycle::resolve(&relative(name)),
                }
                .map_err(|error| keyed(&format!("cycles[{index}]"), name, error))
            })
            .collect::<Result<Vec<_>>>()?;
        let (keys, designs) = match (file.grid.is_empty(), file.designs.is_empty()) {
            (false, true) => grid_designs(&file.grid).map_err(|error| error.in_file(path))?,
            (true, false) => listed_designs(&file.designs).map_err(|error| error.in_file(path))?,
            (true, true) => {
                return Err(Error::invalid("grid", "absent", "a sweep needs [grid] or [[designs]]").in_file(path))
            }
            (false, false) => {
                return Err(Error::invalid("designs", "present", "give [grid] or [[designs]], not both").in_file(path))
            }
        };
        if let Some(step_s) = file.fixed_step_s {
            if file.mode == SweepMode::Backward {
                let rule = "applies to forward sweeps: a backward run has no integrator";
                return Err(Error::invalid("fixed_step_s", crate::validate::number(step_s), rule).in_file(path));
            }
            // Refused here against the vehicle as given, not in every row; a
            // design that changes the control period is checked in its row.
            let top = crate::validate::Section::new("");
            super::scenario::check_fixed_step(top, "fixed_step_s", step_s, vehicle.control.control_period_s)
                .map_err(|error| error.in_file(path))?;
        }
        Ok(Sweep {
            path: path.to_path_buf(),
            vehicle,
            cycles,
            mode: file.mode,
            model: file.model,
            fixed_step_s: file.fixed_step_s,
            keys,
            designs,
        })
    }
}

/// The Cartesian product of the grid, its keys in name order (a TOML
/// table's), the last varying fastest.
fn grid_designs(grid: &toml::Table) -> Result<(Vec<String>, Vec<Design>)> {
    let mut designs: Vec<Design> = vec![Vec::new()];
    for (key, values) in grid {
        let values = match values {
            toml::Value::Array(values) if !values.is_empty() => values,
            other => return Err(Error::invalid(format!("grid.{key}"), other, "must be a non-empty list of values")),
        };
        let values =
            values.iter().enumerate().map(|(index, value)| super::json_value(&format!("grid.{key}[{index}]"), value));
        let values = values.collect::<Result<Vec<_>>>()?;
        designs = designs
            .into_iter()
            .flat_map(|design| {
                values.iter().map(move |value| {
                    let mut next = design.clone();
                    next.push((key.clone(), value.clone()));
                    next
                })
            })
            .collect();
    }
    Ok((grid.keys().cloned().collect(), designs))
}

/// A list of designs; the keys are every key any design names, in the
/// order first named.
fn listed_designs(listed: &[toml::Table]) -> Result<(Vec<String>, Vec<Design>)> {
    let mut keys: Vec<String> = Vec::new();
    let mut designs = Vec::with_capacity(listed.len());
    for (index, table) in listed.iter().enumerate() {
        let mut design = Design::new();
        for (key, value) in table {
            if !keys.contains(key) {
                keys.push(key.clone());
            }
            design.push((key.clone(), super::json_value(&format!("designs[{index}].{key}"), value)?));
        }
        designs.push(design);
    }
    Ok((keys, designs))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<Sweep> {
        let folder = tempfile::tempdir().expect("temp dir");
        let path = folder.path().join("s.toml");
        std::fs::write(&path, text).expect("writes");
        Sweep::load(&path)
    }

    #[test]
    fn a_grid_expands_to_its_product_in_name_order() {
        let sweep = load(
            "vehicle = \"pacifica-phev\"\ncycles = [\"udds\"]\n[grid]\n\"chassis.mass_kg\" = [2000.0, 2100.0]\n\
             \"battery.capacity_ah\" = [30.0, 35.0, 40.0]\n",
        )
        .expect("valid");
        assert_eq!(sweep.keys, ["battery.capacity_ah", "chassis.mass_kg"]);
        assert_eq!(sweep.designs.len(), 6);
        let second: Design =
            vec![("battery.capacity_ah".into(), 30.0.into()), ("chassis.mass_kg".into(), 2100.0.into())];
        assert_eq!(sweep.designs[1], second);
    }

    #[test]
    fn a_sweep_without_designs_or_with_an_empty_list_is_refused_by_key() {
        let message = load("vehicle = \"pacifica-phev\"\ncycles = [\"udds\"]\n").unwrap_err().to_string();
        assert!(message.contains("s.toml: grid = absent: a sweep needs [grid] or [[designs]]"), "{message}");
        let message = load("vehicle = \"pacifica-phev\"\ncycles = [\"udds\"]\n[grid]\n\"chassis.mass_kg\" = []\n")
            .unwrap_err()
            .to_string();
        assert!(message.contains("grid.chassis.mass_kg = []: must be a non-empty list"), "{message}");
        let message = load("vehicle = \"pacifica-phev\"\ncycles = [\"nope\"]\n[grid]\n\"chassis.mass_kg\" = [1.0]\n")
            .unwrap_err()
            .to_string();
        assert!(message.contains("cycles[0] = \"nope\""), "{message}");
    }

    /// Regression: TOML's nan became JSON's null, and the run failed with
    /// `invalid type: null`, naming neither the key nor the value.
    #[test]
    fn a_value_that_is_not_a_finite_number_is_refused_with_its_key() {
        let grid = "vehicle = \"pacifica-phev\"\ncycles = [\"udds\"]\n[grid]\n\"battery.capacity_ah\" = [30.0, nan]\n";
        let message = load(grid).unwrap_err().to_string();
        assert!(message.contains("grid.battery.capacity_ah[1] = NaN: must be a finite number"), "{message}");
        let listed = "vehicle = \"pacifica-phev\"\ncycles = [\"udds\"]\n[[designs]]\n\"chassis.mass_kg\" = -inf\n";
        let message = load(listed).unwrap_err().to_string();
        assert!(message.contains("designs[0].chassis.mass_kg = -inf: must be a finite number"), "{message}");
    }
}
