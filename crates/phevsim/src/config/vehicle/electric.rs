//! Electric driveline sections: traction motor, battery, ultracapacitor and
//! DC/DC converter (section 5, Table A.1).

use serde::{Deserialize, Serialize};

use super::powertrain::{validate_axis, validate_grid};
use crate::error::Result;
use crate::validate::Section;

/// The rear traction motor with its inverter. Its efficiency map is
/// generated from the loss model unless a measured map is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    pub peak_torque_nm: f64,
    pub peak_power_w: f64,
    pub continuous_power_w: f64,
    pub max_speed_rpm: f64,
    /// Motor to wheel reduction (Table A.1: 17.5).
    pub gear_ratio: f64,
    pub gear_efficiency: f64,
    pub rotor_inertia_kgm2: f64,
    /// First-order lag of the delivered torque, s (section 5.4.1).
    pub torque_time_constant_s: f64,
    pub losses: MotorLossSpec,
    /// Measured efficiency map, replacing the generated one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub efficiency_map: Option<MotorEfficiencyTable>,
}

/// Loss model of motor and inverter: copper ∝ T², iron ∝ ω^1.5,
/// windage and friction ∝ ω³ and ∝ ω, inverter constant plus ∝ current.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorLossSpec {
    /// Copper loss at peak torque, W.
    pub copper_loss_at_peak_torque_w: f64,
    /// Iron loss at maximum speed, W.
    pub iron_loss_at_max_speed_w: f64,
    /// Friction and windage loss at maximum speed, W.
    pub friction_loss_at_max_speed_w: f64,
    /// Inverter standing loss, W.
    pub inverter_constant_loss_w: f64,
    /// Inverter conduction loss as a fraction of electrical power.
    pub inverter_loss_fraction: f64,
}

/// Efficiency over motor speed and torque (torque ≥ 0; generating mirrors).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorEfficiencyTable {
    pub speed_rpm: Vec<f64>,
    pub torque_nm: Vec<f64>,
    /// `efficiency[speed][torque]`, in (0, 1].
    pub efficiency: Vec<Vec<f64>>,
}

impl MotorSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.plausible("peak_torque_nm", self.peak_torque_nm, 1.0, 5000.0)?;
        section.plausible("peak_power_w", self.peak_power_w, 1000.0, 1000000.0)?;
        section.plausible("continuous_power_w", self.continuous_power_w, 1000.0, 1000000.0)?;
        section.less("continuous_power_w", self.continuous_power_w, "peak_power_w", self.peak_power_w + 1e-9)?;
        section.plausible("max_speed_rpm", self.max_speed_rpm, 1000.0, 30000.0)?;
        let base_speed_rpm = crate::units::rpm_from_radps(self.peak_power_w / self.peak_torque_nm);
        section.less("max_speed_rpm", base_speed_rpm, "max_speed_rpm", self.max_speed_rpm).map_err(|_| {
            section.fail(
                "max_speed_rpm",
                self.max_speed_rpm,
                &format!("must exceed the base speed {base_speed_rpm:.0} rpm = peak_power_w / peak_torque_nm"),
            )
        })?;
        section.plausible("gear_ratio", self.gear_ratio, 1.0, 30.0)?;
        section.efficiency("gear_efficiency", self.gear_efficiency)?;
        section.non_negative("rotor_inertia_kgm2", self.rotor_inertia_kgm2)?;
        section.non_negative("torque_time_constant_s", self.torque_time_constant_s)?;
        let losses = Section::new("motor.losses");
        losses.non_negative("copper_loss_at_peak_torque_w", self.losses.copper_loss_at_peak_torque_w)?;
        losses.non_negative("iron_loss_at_max_speed_w", self.losses.iron_loss_at_max_speed_w)?;
        losses.non_negative("friction_loss_at_max_speed_w", self.losses.friction_loss_at_max_speed_w)?;
        losses.non_negative("inverter_constant_loss_w", self.losses.inverter_constant_loss_w)?;
        losses.within("inverter_loss_fraction", self.losses.inverter_loss_fraction, 0.0, 0.2)?;
        if let Some(map) = &self.efficiency_map {
            let map_section = Section::new("motor.efficiency_map");
            validate_axis(map_section, "speed_rpm", &map.speed_rpm, 2)?;
            validate_axis(map_section, "torque_nm", &map.torque_nm, 2)?;
            validate_grid(map_section, "efficiency", &map.efficiency, map.speed_rpm.len(), map.torque_nm.len())?;
            for (row, values) in map.efficiency.iter().enumerate() {
                for (column, value) in values.iter().enumerate() {
                    map_section.efficiency(format_args!("efficiency[{row}][{column}]"), *value)?;
                }
            }
        }
        Ok(())
    }
}

/// The Li-ion battery pack: an open-circuit voltage behind a resistance,
/// both functions of state of charge and temperature (section 5.2.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatterySpec {
    pub capacity_ah: f64,
    pub cells_in_series: u32,
    pub max_power_w: f64,
    pub max_discharge_current_a: f64,
    pub max_charge_current_a: f64,
    /// Coulombic efficiency η_c on charge (eq. 2.3).
    pub coulombic_efficiency: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    /// Cell temperature, held constant (the thesis neglects thermal effects), K.
    pub temperature_k: f64,
    /// Per-cell tables over SOC and temperature.
    pub tables: BatteryTables,
}

/// Per-cell open-circuit voltage and resistances, `[temperature][soc]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryTables {
    pub soc: Vec<f64>,
    pub temperature_k: Vec<f64>,
    pub open_circuit_voltage_v: Vec<Vec<f64>>,
    pub discharge_resistance_ohm: Vec<Vec<f64>>,
    pub charge_resistance_ohm: Vec<Vec<f64>>,
}

impl BatterySpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.plausible("capacity_ah", self.capacity_ah, 0.1, 1000.0)?;
        if self.cells_in_series == 0 {
            return Err(section.fail("cells_in_series", 0, "must be >= 1"));
        }
        section.plausible("max_power_w", self.max_power_w, 1000.0, 2000000.0)?;
        section.plausible("max_discharge_current_a", self.max_discharge_current_a, 1.0, 5000.0)?;
        section.plausible("max_charge_current_a", self.max_charge_current_a, 1.0, 5000.0)?;
        section.efficiency("coulombic_efficiency", self.coulombic_efficiency)?;
        section.within("soc_min", self.soc_min, 0.0, 1.0)?;
        section.within("soc_max", self.soc_max, 0.0, 1.0)?;
        section.less("soc_min", self.soc_min, "soc_max", self.soc_max)?;
        section.within("temperature_k", self.temperature_k, 200.0, 400.0)?;
        let tables = Section::new("battery.tables");
        validate_axis(tables, "soc", &self.tables.soc, 2)?;
        validate_axis(tables, "temperature_k", &self.tables.temperature_k, 1)?;
        let (soc_first, soc_last) = (self.tables.soc[0], self.tables.soc[self.tables.soc.len() - 1]);
        if soc_first > 0.0 || soc_last < 1.0 {
            return Err(tables.fail("soc", format!("[{soc_first}, …, {soc_last}]"), "must span 0 to 1"));
        }
        let (rows, columns) = (self.tables.temperature_k.len(), self.tables.soc.len());
        for (key, grid) in [
            ("open_circuit_voltage_v", &self.tables.open_circuit_voltage_v),
            ("discharge_resistance_ohm", &self.tables.discharge_resistance_ohm),
            ("charge_resistance_ohm", &self.tables.charge_resistance_ohm),
        ] {
            validate_grid(tables, key, grid, rows, columns)?;
            for (row, values) in grid.iter().enumerate() {
                for (column, value) in values.iter().enumerate() {
                    tables.positive(format_args!("{key}[{row}][{column}]"), *value)?;
                }
            }
        }
        for (row, values) in self.tables.open_circuit_voltage_v.iter().enumerate() {
            if let Some(column) = values.windows(2).position(|pair| pair[1] < pair[0]) {
                return Err(tables.fail(
                    format!("open_circuit_voltage_v[{row}][{}]", column + 1),
                    values[column + 1],
                    "must not fall as SOC rises",
                ));
            }
        }
        Ok(())
    }

    /// Pack open-circuit voltage averaged over SOC, at the table
    /// temperature nearest `temperature_k`, V.
    pub fn nominal_voltage_v(&self) -> f64 {
        let row = self
            .tables
            .temperature_k
            .iter()
            .enumerate()
            .min_by(|(_, a), (_, b)| (*a - self.temperature_k).abs().total_cmp(&(*b - self.temperature_k).abs()))
            .map_or(0, |(index, _)| index);
        let ocv = &self.tables.open_circuit_voltage_v[row];
        let soc = &self.tables.soc;
        // Trapezoidal mean over SOC from 0 to 1.
        let integral: f64 = soc.windows(2).zip(ocv.windows(2)).map(|(s, v)| 0.5 * (v[0] + v[1]) * (s[1] - s[0])).sum();
        integral * f64::from(self.cells_in_series)
    }

    /// Nominal stored energy, J.
    pub fn nominal_energy_j(&self) -> f64 {
        self.capacity_ah * crate::units::HOUR_S * self.nominal_voltage_v()
    }
}

/// The ultracapacitor pack: capacitance, series and leakage resistance
/// (eqs. 5.1–5.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UltracapacitorSpec {
    pub capacitance_f: f64,
    pub max_voltage_v: f64,
    pub series_resistance_ohm: f64,
    pub leakage_resistance_ohm: f64,
    pub max_power_w: f64,
    /// Lowest usable voltage as a fraction of the maximum (section 5.3.1: 0.6).
    pub min_voltage_fraction: f64,
    pub cells_in_series: u32,
}

impl UltracapacitorSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.plausible("capacitance_f", self.capacitance_f, 0.1, 100000.0)?;
        section.plausible("max_voltage_v", self.max_voltage_v, 1.0, 1500.0)?;
        section.plausible("series_resistance_ohm", self.series_resistance_ohm, 1e-5, 10.0)?;
        section.plausible("leakage_resistance_ohm", self.leakage_resistance_ohm, 1.0, 1000000000.0)?;
        section.plausible("max_power_w", self.max_power_w, 1000.0, 2000000.0)?;
        section.within("min_voltage_fraction", self.min_voltage_fraction, 0.0, 0.95)?;
        if self.cells_in_series == 0 {
            return Err(section.fail("cells_in_series", 0, "must be >= 1"));
        }
        Ok(())
    }

    /// Charge at maximum voltage, Q = C·V_max, C.
    pub fn charge_c(&self) -> f64 {
        self.capacitance_f * self.max_voltage_v
    }

    /// Energy at maximum voltage, ½·C·V_max², J.
    pub fn energy_j(&self) -> f64 {
        0.5 * self.capacitance_f * self.max_voltage_v * self.max_voltage_v
    }
}

/// The DC/DC converter between the battery bus and the ultracapacitor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcDcSpec {
    /// Conversion efficiency in either direction (section 6.3: 0.98).
    pub efficiency: f64,
    pub max_power_w: f64,
}

impl DcDcSpec {
    pub(crate) fn validate(&self, section: Section) -> Result<()> {
        section.efficiency("efficiency", self.efficiency)?;
        section.plausible("max_power_w", self.max_power_w, 1000.0, 2000000.0)
    }
}
