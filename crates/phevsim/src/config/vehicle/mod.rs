//! The vehicle spec: every component's parameters in one TOML file.
//!
//! Sections: `[chassis]`, `[aero]`, `[tires]`, `[engine]`,
//! `[torque_converter]`, `[transmission]`, `[driveline]`, `[brakes]`, and for
//! a hybrid `[motor]`, `[battery]`, `[ultracapacitor]`, `[dcdc]`; then
//! `[control]`. Each field carries its unit in its name.

mod chassis;
mod control;
mod electric;
mod powertrain;
mod values;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use chassis::{AeroSpec, AxleSuspensionSpec, ChassisSpec, TireSpec};
pub use control::{ControlSpec, DriverSpec, HybridMode, HybridSpec, PpsSpec, PpsStrategy, RegenSpec, RegenStrategy};
pub use electric::{
    BatterySpec, BatteryTables, DcDcSpec, MotorEfficiencyTable, MotorLossSpec, MotorSpec, UltracapacitorSpec,
};
pub use powertrain::{
    AbsSpec, BrakeSpec, DrivelineLayout, DrivelineSpec, EngineSpec, FuelMapTable, ShiftScheduleSpec,
    TorqueConverterSpec, TransmissionSpec,
};
pub use values::SpecEditor;

use crate::error::{Error, Result};
use crate::validate::Section;

/// A whole vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    pub name: String,
    pub description: String,
    pub chassis: ChassisSpec,
    pub aero: AeroSpec,
    pub tires: TireSpec,
    /// The engine, converter and gearbox: absent from an electric vehicle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_converter: Option<TorqueConverterSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transmission: Option<TransmissionSpec>,
    pub driveline: DrivelineSpec,
    pub brakes: BrakeSpec,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<MotorSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatterySpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ultracapacitor: Option<UltracapacitorSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dcdc: Option<DcDcSpec>,
    pub control: ControlSpec,
}

const BUILTINS: &[(&str, &str)] = &[
    ("pacifica-stock", include_str!("../../../../../data/vehicles/pacifica-stock.toml")),
    ("pacifica-phev", include_str!("../../../../../data/vehicles/pacifica-phev.toml")),
];

/// The name of the default vehicle.
pub const DEFAULT_VEHICLE: &str = "pacifica-stock";

/// The built-in vehicle names.
pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTINS.iter().map(|(name, _)| *name)
}

impl VehicleSpec {
    /// Parses and validates spec text; `label` names it in errors.
    pub fn from_toml(label: &str, text: &str) -> Result<Self> {
        let spec: VehicleSpec = super::parse_toml(label, text)?;
        spec.validate().map_err(|error| Error::InFile { path: label.to_string(), source: Box::new(error) })?;
        Ok(spec)
    }

    /// Loads and validates a spec file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = super::read_text(path)?;
        Self::from_toml(&path.display().to_string(), &text)
    }

    /// A built-in vehicle by name, or `None`.
    pub fn builtin(name: &str) -> Option<Result<Self>> {
        BUILTINS
            .iter()
            .find(|(builtin_name, _)| *builtin_name == name)
            .map(|(builtin_name, text)| Self::from_toml(&format!("built-in {builtin_name}"), text))
    }

    /// A built-in name or a path to a spec file.
    pub fn resolve(name_or_path: &str) -> Result<Self> {
        if let Some(spec) = Self::builtin(name_or_path) {
            return spec;
        }
        let path = Path::new(name_or_path);
        if path.exists() {
            return Self::load(path);
        }
        Err(Error::UnknownName {
            what: "vehicle",
            name: name_or_path.to_string(),
            known: builtin_names().collect::<Vec<_>>().join(", "),
        })
    }

    /// The spec as TOML text.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|error| Error::Format {
            path: self.name.clone(),
            message: format!("cannot write as TOML: {error}"),
        })
    }

    /// Checks every section and the rules that join sections.
    pub fn validate(&self) -> Result<()> {
        if self.name.trim().is_empty() {
            return Err(Error::invalid("name", "\"\"", "must not be empty"));
        }
        self.chassis.validate(Section::new("chassis"))?;
        self.aero.validate(Section::new("aero"))?;
        self.tires.validate(Section::new("tires"))?;
        if let Some(engine) = &self.engine {
            engine.validate(Section::new("engine"))?;
        }
        if let Some(converter) = &self.torque_converter {
            converter.validate(Section::new("torque_converter"))?;
        }
        if let Some(transmission) = &self.transmission {
            transmission.validate(Section::new("transmission"))?;
        }
        self.driveline.validate(Section::new("driveline"))?;
        self.brakes.validate(Section::new("brakes"))?;
        if let Some(motor) = &self.motor {
            motor.validate(Section::new("motor"))?;
        }
        if let Some(battery) = &self.battery {
            battery.validate(Section::new("battery"))?;
        }
        if let Some(ultracapacitor) = &self.ultracapacitor {
            ultracapacitor.validate(Section::new("ultracapacitor"))?;
        }
        if let Some(dcdc) = &self.dcdc {
            dcdc.validate(Section::new("dcdc"))?;
        }
        self.control.validate(Section::new("control"))?;
        self.validate_hybrid_parts()
    }

    /// A hybrid layout needs the electric parts; a conventional one must not
    /// carry a hybrid controller.
    fn validate_hybrid_parts(&self) -> Result<()> {
        let layout = self.driveline.layout;
        let layout_value = format!("\"{}\"", layout.name());
        for (section, present) in [
            ("engine", self.engine.is_some()),
            ("torque_converter", self.torque_converter.is_some()),
            ("transmission", self.transmission.is_some()),
        ] {
            match (layout == DrivelineLayout::Electric, present) {
                (true, true) => {
                    return Err(Error::invalid(
                        "driveline.layout",
                        &layout_value,
                        format!("an electric vehicle has no engine driveline: remove [{section}]"),
                    ))
                }
                (false, false) => {
                    return Err(Error::invalid(
                        "driveline.layout",
                        &layout_value,
                        format!("a vehicle with an engine needs a [{section}] section"),
                    ))
                }
                _ => {}
            }
        }
        if layout == DrivelineLayout::Electric {
            for (section, present) in [("motor", self.motor.is_some()), ("battery", self.battery.is_some())] {
                if !present {
                    return Err(Error::invalid(
                        "driveline.layout",
                        &layout_value,
                        format!("an electric vehicle needs a [{section}] section"),
                    ));
                }
            }
        }
        if layout == DrivelineLayout::ThroughTheRoad {
            for (section, present) in [
                ("motor", self.motor.is_some()),
                ("battery", self.battery.is_some()),
                ("control.hybrid", self.control.hybrid.is_some()),
            ] {
                if !present {
                    return Err(Error::invalid(
                        "driveline.layout",
                        "\"through-the-road\"",
                        format!("a through-the-road hybrid needs a [{section}] section"),
                    ));
                }
            }
        } else if self.control.hybrid.is_some() {
            return Err(Error::invalid(
                "driveline.layout",
                format!("\"{}\"", layout.name()),
                "[control.hybrid] needs layout = \"through-the-road\"",
            ));
        }
        if self.ultracapacitor.is_some() != self.dcdc.is_some() {
            return Err(Error::invalid(
                "dcdc",
                if self.dcdc.is_some() { "present" } else { "absent" },
                "an ultracapacitor and a DC/DC converter go together",
            ));
        }
        Ok(())
    }

    /// This spec with its hybrid supervisor in `mode` (unchanged without
    /// one): the analyses that define a mode, such as EV driving, use it.
    pub fn with_hybrid_mode(&self, mode: HybridMode) -> Self {
        let mut spec = self.clone();
        if let Some(hybrid) = spec.control.hybrid.as_mut() {
            hybrid.mode = mode;
        }
        spec
    }

    /// This spec in the `mode` a user asked for (`hybrid_mode`), refused
    /// for a vehicle without a hybrid supervisor rather than ignored.
    pub fn in_hybrid_mode(&self, mode: HybridMode) -> crate::error::Result<Self> {
        if self.control.hybrid.is_none() {
            let rule = format!("vehicle {} has no [control.hybrid] to run in a mode", self.name);
            return Err(crate::error::Error::invalid("hybrid_mode", format!("\"{}\"", mode.name()), rule));
        }
        Ok(self.with_hybrid_mode(mode))
    }

    /// The fuel's density, kg/L (isooctane's for a vehicle without an engine,
    /// which burns none).
    pub fn fuel_density_kg_per_l(&self) -> f64 {
        self.engine.as_ref().map_or(crate::units::ISOOCTANE_DENSITY_KG_PER_L, |engine| engine.fuel_density_kg_per_l)
    }

    /// The fuel's lower heating value, J/kg (isooctane's without an engine).
    pub fn fuel_lower_heating_value_j_per_kg(&self) -> f64 {
        self.engine.as_ref().map_or(crate::units::ISOOCTANE_LOWER_HEATING_VALUE_J_PER_KG, |engine| {
            engine.fuel_lower_heating_value_j_per_kg
        })
    }

    /// Derived quantities worth showing a user, as (name, value) pairs.
    pub fn derived(&self) -> Vec<(&'static str, f64)> {
        let chassis = &self.chassis;
        let wheelbase_m = chassis.cg_to_front_axle_m + chassis.cg_to_rear_axle_m;
        let weight_n = chassis.mass_kg * crate::units::GRAVITY_MPS2;
        let mut derived = vec![
            ("wheelbase_m", wheelbase_m),
            ("static_front_axle_load_n", weight_n * chassis.cg_to_rear_axle_m / wheelbase_m),
            ("static_rear_axle_load_n", weight_n * chassis.cg_to_front_axle_m / wheelbase_m),
            ("drag_area_m2", self.aero.drag_coefficient * self.aero.frontal_area_m2),
        ];
        if let Some(battery) = &self.battery {
            derived.push(("battery_nominal_voltage_v", battery.nominal_voltage_v()));
            derived.push(("battery_energy_kwh", battery.nominal_energy_j() / crate::units::KWH_J));
        }
        if let Some(ultracapacitor) = &self.ultracapacitor {
            derived.push(("ultracapacitor_charge_ah", ultracapacitor.charge_c() / crate::units::HOUR_S));
            derived.push(("ultracapacitor_energy_wh", ultracapacitor.energy_j() / crate::units::HOUR_S));
        }
        derived
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stock_text() -> &'static str {
        BUILTINS[0].1
    }

    /// The stock spec with `from` replaced by `to` is refused with an error
    /// that contains `message`.
    fn assert_edit_refused(from: &str, to: &str, message: &str) {
        let text = stock_text();
        assert!(text.contains(from), "{from}");
        let error = VehicleSpec::from_toml("v.toml", &text.replace(from, to)).unwrap_err().to_string();
        assert!(error.contains(message), "{error}");
    }

    #[test]
    fn builtins_load_and_validate() {
        for name in builtin_names() {
            let spec = VehicleSpec::builtin(name).unwrap().unwrap();
            assert!(!spec.name.is_empty());
        }
        let phev = VehicleSpec::builtin("pacifica-phev").unwrap().unwrap();
        assert!(phev.motor.is_some() && phev.ultracapacitor.is_some());
        assert_eq!(phev.driveline.layout, DrivelineLayout::ThroughTheRoad);
    }

    #[test]
    fn thesis_values_are_carried() {
        // Table 3.2 and Table A.1.
        let spec = VehicleSpec::builtin("pacifica-phev").unwrap().unwrap();
        assert_eq!(spec.chassis.mass_kg, 2299.0);
        assert_eq!(spec.chassis.cg_to_front_axle_m, 1.3293);
        assert_eq!(spec.chassis.cg_to_rear_axle_m, 1.6247);
        assert_eq!(spec.chassis.cg_height_m, 0.644);
        assert_eq!(spec.chassis.yaw_inertia_kgm2, 3365.0);
        assert_eq!(spec.chassis.roll_inertia_kgm2, 750.0);
        assert_eq!(spec.tires.rolling_radius_m, 0.432);
        assert_eq!(spec.aero.drag_coefficient, 0.355);
        assert_eq!(spec.aero.frontal_area_m2, 2.84);
        assert_eq!(spec.transmission.as_ref().unwrap().gear_ratios, vec![2.84, 1.57, 1.0, 0.69]);
        let motor = spec.motor.as_ref().unwrap();
        assert_eq!((motor.peak_torque_nm, motor.peak_power_w, motor.gear_ratio), (190.0, 67_000.0, 17.5));
        let battery = spec.battery.as_ref().unwrap();
        assert_eq!(battery.capacity_ah, 35.0);
        // 35 Ah at about 271 V is the thesis's 9.5 kWh.
        assert!((battery.nominal_energy_j() / 3.6e6 - 9.5).abs() < 0.15);
        let ultracapacitor = spec.ultracapacitor.as_ref().unwrap();
        assert!((ultracapacitor.charge_c() / 3600.0 - 6.0).abs() < 0.05);
        assert!((ultracapacitor.energy_j() / 3600.0 - 657.0).abs() < 5.0);
    }

    #[test]
    fn validation_names_key_value_and_rule() {
        let text = stock_text().replace("mass_kg = 2299.0", "mass_kg = -5.0");
        let message = VehicleSpec::from_toml("v.toml", &text).unwrap_err().to_string();
        assert_eq!(
            message,
            "v.toml: chassis.mass_kg = -5: must be within [300, 10000], the plausible range for a road vehicle"
        );
    }

    /// Regression (issue "Reliability", item 9): these passed `vehicle
    /// check` and then failed in the solver or ran for a minute.
    #[test]
    fn absurd_magnitudes_are_refused_with_their_plausible_range() {
        for (from, to, key) in [
            (
                "rolling_radius_m = 0.432",
                "rolling_radius_m = 1e6",
                "tires.rolling_radius_m = 1e6: must be within [0.15, 1.5]",
            ),
            (
                "final_drive_ratio = 4.27",
                "final_drive_ratio = 1e-12",
                "transmission.final_drive_ratio = 1e-12: must be within [1, 10]",
            ),
            (
                "wheel_inertia_kgm2 = 2.0",
                "wheel_inertia_kgm2 = 1e-9",
                "tires.wheel_inertia_kgm2 = 1e-9: must be within [0.1, 50]",
            ),
        ] {
            assert_edit_refused(from, to, key);
        }
    }

    /// Regression: a positive c3 (eq. 6.2) was taken, and the engine then
    /// never ran below full charge but where the motor fell short: a sweep
    /// over c3 = 1 and 2 gave the same zero fuel as EV mode, silently.
    #[test]
    fn a_shape_exponent_that_tolerates_less_bsfc_as_the_socs_fall_is_refused() {
        let phev = BUILTINS.iter().find(|(name, _)| *name == "pacifica-phev").expect("built-in").1;
        let from = "bsfc_shape_exponent = -1.5";
        assert!(phev.contains(from));
        for (to, refused) in [("1.0", true), ("0.5", true), ("0.0", false), ("-3.0", false)] {
            let text = phev.replace(from, &format!("bsfc_shape_exponent = {to}"));
            match VehicleSpec::from_toml("v.toml", &text) {
                Ok(_) => assert!(!refused, "c3 = {to} taken"),
                Err(error) => {
                    let message = error.to_string();
                    assert!(refused, "c3 = {to}: {message}");
                    assert!(
                        message.contains("control.hybrid.bsfc_shape_exponent") && message.contains("≤ 0"),
                        "{message}"
                    );
                }
            }
        }
    }

    /// The converter's pump-torque table must run from stall (1 at SR 0) to
    /// coupling (0 at SR 1) without rising, or the backward solve's bracket
    /// would not hold (D53).
    #[test]
    fn a_pump_torque_table_that_rises_or_misses_its_ends_is_refused_by_key() {
        let ratios = "pump_torque_speed_ratios = [0.0, 0.2, 0.4, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0]";
        let fractions = "pump_torque_fractions = [1.0, 0.934, 0.842, 0.703, 0.621, 0.536, 0.470, 0.404, 0.225, 0.0]";
        for (from, to, message) in [
            (
                fractions,
                "pump_torque_fractions = [1.0, 0.934, 0.842, 0.703, 0.621, 0.536, 0.470, 0.404, 0.225, 0.1]",
                "torque_converter.pump_torque_fractions[9] = 0.1: must be 0",
            ),
            (
                fractions,
                "pump_torque_fractions = [1.0, 0.934, 0.842, 0.903, 0.621, 0.536, 0.470, 0.404, 0.225, 0.0]",
                "torque_converter.pump_torque_fractions[3] = 0.903: must be <= the fraction before it",
            ),
            (
                ratios,
                "pump_torque_speed_ratios = [0.0, 0.2, 0.4, 0.6, 0.7, 0.8, 0.8, 0.9, 0.95, 1.0]",
                "torque_converter.pump_torque_speed_ratios[6] = 0.8: must be > the ratio before it",
            ),
            (
                fractions,
                "pump_torque_fractions = [1.0, 0.0]",
                "torque_converter.pump_torque_fractions = 2 values: must have one value per speed ratio (10)",
            ),
        ] {
            assert_edit_refused(from, to, message);
        }
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_the_line_and_key() {
        let text = stock_text().replace("[chassis]\n", "[chassis]\nmass_lb = 3\n");
        let message = VehicleSpec::from_toml("v.toml", &text).unwrap_err().to_string();
        assert!(message.contains("unknown field `mass_lb`"), "{message}");
        assert!(message.starts_with("v.toml:"), "{message}");
        let text = stock_text().replace("mass_kg = 2299.0", "mass_kg = \"heavy\"");
        let message = VehicleSpec::from_toml("v.toml", &text).unwrap_err().to_string();
        assert!(message.contains("chassis.mass_kg"), "{message}");
        assert!(message.contains("invalid type"), "{message}");
    }

    #[test]
    fn hybrid_layout_requires_electric_parts() {
        let text = stock_text().replace("layout = \"fwd\"", "layout = \"through-the-road\"");
        let message = VehicleSpec::from_toml("v.toml", &text).unwrap_err().to_string();
        assert!(message.contains("needs a [motor] section"), "{message}");
    }

    #[test]
    fn an_electric_layout_has_a_motor_and_battery_and_no_engine() {
        let mut spec = VehicleSpec::builtin("pacifica-phev").unwrap().unwrap();
        spec.driveline.layout = DrivelineLayout::Electric;
        spec.control.hybrid = None;
        let message = spec.validate().unwrap_err().to_string();
        assert!(message.contains("an electric vehicle has no engine driveline: remove [engine]"), "{message}");
        spec.engine = None;
        spec.torque_converter = None;
        spec.transmission = None;
        spec.validate().expect("an electric vehicle");
        spec.battery = None;
        assert!(spec.validate().unwrap_err().to_string().contains("needs a [battery] section"));
        let mut stock = VehicleSpec::builtin("pacifica-stock").unwrap().unwrap();
        stock.transmission = None;
        assert!(stock.validate().unwrap_err().to_string().contains("needs a [transmission] section"));
    }

    #[test]
    fn specs_round_trip_through_toml() {
        let spec = VehicleSpec::builtin("pacifica-phev").unwrap().unwrap();
        let text = toml::to_string(&spec).unwrap();
        assert_eq!(VehicleSpec::from_toml("again", &text).unwrap(), spec);
    }
}
