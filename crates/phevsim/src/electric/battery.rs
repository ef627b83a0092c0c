//! The Li-ion battery pack (thesis sections 2.2.1 and 5.2.2): an
//! open-circuit voltage behind an internal resistance (eq. 2.4,
//! U = U_oc − R·I), both functions of SOC and temperature from per-cell
//! tables, with separate charge and discharge resistances; the pack is
//! `cells_in_series` cells. SOC by current integration (eq. 2.3, with the
//! coulombic efficiency on charge):
//!
//!   dSOC/dt = −I/Q₀ discharging,  −η_c·I/Q₀ charging (I < 0).
//!
//! The thesis neglects thermal effects (section 5.2.2): the temperature is a
//! parameter. Signs: current and power positive discharging.

use super::current_for_power_a;
use crate::table::{AxisPosition, SharedAxis};

/// Validated battery parameters, SI, built from the spec by
/// `vehicle::build`, which works out 1/Q₀ beside Q₀.
#[derive(Debug, Clone, PartialEq)]
pub struct BatteryParams {
    /// Q₀, C.
    pub capacity_c: f64,
    pub cells_in_series: f64,
    pub max_power_w: f64,
    pub max_discharge_current_a: f64,
    pub max_charge_current_a: f64,
    pub coulombic_efficiency: f64,
    pub soc_min: f64,
    pub soc_max: f64,
    pub temperature_k: f64,
    /// Per cell over SOC, at `temperature_k` (the spec's tables over
    /// temperature and SOC, sliced when the battery is built).
    pub(crate) cell_tables: CellTables,
    /// 1/Q₀, 1/C, worked out when the pack is built, as the motor's are.
    pub(crate) capacity_reciprocal_per_c: f64,
}

/// One cell's open-circuit voltage (V) and resistances (Ω), each a value
/// per node of one SOC axis, so that one search serves all three.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CellTables {
    pub soc: SharedAxis,
    pub open_circuit_voltage_v: Vec<f64>,
    pub discharge_resistance_ohm: Vec<f64>,
    pub charge_resistance_ohm: Vec<f64>,
}

/// The battery's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatteryState {
    pub soc: f64,
}

impl BatteryParams {
    /// Pack open-circuit voltage U_oc(SOC), V.
    pub fn open_circuit_voltage_v(&self, soc: f64) -> f64 {
        let tables = &self.cell_tables;
        self.cells_in_series * SharedAxis::value(&tables.open_circuit_voltage_v, tables.soc.position(soc))
    }

    /// Pack resistance for a current of this sign, Ω.
    pub fn resistance_ohm(&self, soc: f64, current_a: f64) -> f64 {
        let tables = &self.cell_tables;
        let values =
            if discharging(current_a) { &tables.discharge_resistance_ohm } else { &tables.charge_resistance_ohm };
        self.cells_in_series * SharedAxis::value(values, tables.soc.position(soc))
    }

    /// Terminal voltage at a current (eq. 2.4), V.
    pub fn terminal_voltage_v(&self, soc: f64, current_a: f64) -> f64 {
        terminal_voltage_v(self.open_circuit_voltage_v(soc), self.resistance_ohm(soc, current_a), current_a)
    }

    /// The current that delivers `power_w` at the terminals (negative
    /// charging), A; `None` beyond what the pack can deliver.
    pub fn current_for_power_a(&self, soc: f64, power_w: f64) -> Option<f64> {
        self.circuit(soc).current_for_power_a(power_w)
    }

    /// The pack's circuit at `soc`, the SOC placed on the tables once, for
    /// a caller that needs it at several currents.
    pub fn circuit(&self, soc: f64) -> PackCircuit {
        self.circuit_at(self.cell_tables.soc.position(soc))
    }

    /// [`Self::circuit`], bit for bit, the SOC placed from the cell of the
    /// SOC axis where it lay last (`SharedAxis::position_from_cell`): the
    /// circuit and the cell it lies in now.
    pub fn circuit_from_cell(&self, soc: f64, cell: usize) -> (PackCircuit, usize) {
        let position = self.cell_tables.soc.position_from_cell(soc, cell);
        (self.circuit_at(position), position.cell())
    }

    fn circuit_at(&self, position: AxisPosition) -> PackCircuit {
        let tables = &self.cell_tables;
        let pack = |values: &[f64]| self.cells_in_series * SharedAxis::value(values, position);
        PackCircuit {
            open_circuit_voltage_v: pack(&tables.open_circuit_voltage_v),
            discharge_resistance_ohm: pack(&tables.discharge_resistance_ohm),
            charge_resistance_ohm: pack(&tables.charge_resistance_ohm),
        }
    }

    /// dSOC/dt at a current (eq. 2.3), 1/s.
    pub fn soc_rate_per_s(&self, current_a: f64) -> f64 {
        let efficiency = if current_a < 0.0 { self.coulombic_efficiency } else { 1.0 };
        -efficiency * current_a * self.capacity_reciprocal_per_c
    }

    /// The pack's energy between two SOCs at open circuit, J: ∫U_oc dQ,
    /// exactly on the piecewise-linear table (a 1000-step midpoint sum was
    /// 3 % of a hybrid's backward run).
    pub fn energy_j(&self, soc_from: f64, soc_to: f64) -> f64 {
        let tables = &self.cell_tables;
        let cell_integral = tables.soc.integral(&tables.open_circuit_voltage_v, soc_from, soc_to);
        self.cells_in_series * cell_integral * self.capacity_c
    }
}

/// The pack's equivalent circuit at one SOC (eq. 2.4): the same values as
/// [`BatteryParams`]'s functions at that SOC.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PackCircuit {
    pub open_circuit_voltage_v: f64,
    pub discharge_resistance_ohm: f64,
    pub charge_resistance_ohm: f64,
}

impl PackCircuit {
    /// The resistance for a current of this sign, Ω.
    pub fn resistance_ohm(&self, current_a: f64) -> f64 {
        if discharging(current_a) {
            self.discharge_resistance_ohm
        } else {
            self.charge_resistance_ohm
        }
    }

    /// The terminal power at a current, W (negative charging).
    pub fn terminal_power_w(&self, current_a: f64) -> f64 {
        terminal_voltage_v(self.open_circuit_voltage_v, self.resistance_ohm(current_a), current_a) * current_a
    }

    /// The current that delivers `power_w` at the terminals (negative
    /// charging), A; `None` beyond what the pack can deliver.
    pub fn current_for_power_a(&self, power_w: f64) -> Option<f64> {
        current_for_power_a(self.open_circuit_voltage_v, self.resistance_ohm(power_w), power_w)
    }
}

/// Whether a current discharges the pack, so that the discharge
/// resistance applies (zero counts as discharging).
fn discharging(current_a: f64) -> bool {
    current_a >= 0.0
}

/// Eq. 2.4: U = U_oc − R·I, V.
fn terminal_voltage_v(open_circuit_voltage_v: f64, resistance_ohm: f64, current_a: f64) -> f64 {
    open_circuit_voltage_v - resistance_ohm * current_a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn battery() -> BatteryParams {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        build::battery(spec.battery.as_ref().expect("a battery"))
    }

    #[test]
    fn the_pack_holds_the_thesis_s_9_5_kwh_at_about_271_v() {
        // Table A.1: 35 Ah, 9.5 kWh, so about 271 V nominal (D34 F12).
        let battery = battery();
        let kwh = battery.energy_j(0.0, 1.0) / 3.6e6;
        assert!((kwh - 9.5).abs() < 0.2, "{kwh} kWh");
        let nominal = battery.energy_j(0.0, 1.0) / battery.capacity_c;
        assert!((nominal - 271.0).abs() < 5.0, "{nominal} V");
    }

    #[test]
    fn constant_current_discharge_lowers_soc_linearly() {
        // 1C (35 A) for 30 min from full: SOC 0.5 exactly; the terminal
        // voltage sags by I·R below the open-circuit value.
        let battery = battery();
        let mut state = BatteryState { soc: 1.0 };
        for _ in 0..1800 {
            state.soc += battery.soc_rate_per_s(35.0);
        }
        assert_relative_eq!(state.soc, 0.5, max_relative = 1e-9);
        let sag = battery.open_circuit_voltage_v(0.5) - battery.terminal_voltage_v(0.5, 35.0);
        assert_relative_eq!(sag, 35.0 * 75.0 * 0.0020, max_relative = 1e-9);
        // Charging stores η_c of the charge.
        assert_relative_eq!(battery.soc_rate_per_s(-35.0), 0.99 * 35.0 / (35.0 * 3600.0), max_relative = 1e-12);
    }

    #[test]
    fn the_circuit_at_a_soc_gives_the_packs_own_values_to_the_bit() {
        let battery = battery();
        for soc in [0.0, 0.05, 0.33, 0.9, 1.0] {
            let circuit = battery.circuit(soc);
            assert_eq!(circuit.open_circuit_voltage_v, battery.open_circuit_voltage_v(soc));
            for current in [-120.0, -1.0, 0.0, 40.0, 300.0] {
                assert_eq!(circuit.resistance_ohm(current), battery.resistance_ohm(soc, current));
                assert_eq!(circuit.terminal_power_w(current), battery.terminal_voltage_v(soc, current) * current);
            }
        }
    }

    #[test]
    fn the_current_for_a_power_closes_the_circuit_both_ways() {
        let battery = battery();
        for power in [20_000.0, -15_000.0] {
            let current = battery.current_for_power_a(0.6, power).expect("deliverable");
            assert_relative_eq!(battery.terminal_voltage_v(0.6, current) * current, power, max_relative = 1e-9);
        }
    }
}
