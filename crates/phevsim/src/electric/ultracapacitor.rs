//! The ultracapacitor pack (thesis section 5.3.1): a capacitance C with a
//! series resistance R and a leakage resistance R_L across it. With i the
//! terminal current and V_c the capacitor's own voltage (eq. 5.1),
//!
//!   dV_c/dt = −(i + i_L)/C,   i_L = V_c/R_L,   V_t = V_c − R·i,
//!
//! whose solution under a constant current is eq. 5.2,
//! V_c(t) = (V_c0 + i·R_L)·e^(−t/(R_L·C)) − i·R_L. The efficiencies are
//! V_t/V_c discharging and V_c/V_t charging (eqs. 5.3 and 5.4; the thesis
//! names them the other way round in its text, but its symbols η_d and η_c
//! match these). The voltage is kept above 60 % of V_max, where the
//! relationship stays linear (section 5.3.1).
//!
//! Signs: current and power positive discharging.

use super::current_for_power_a;

/// Validated ultracapacitor parameters, SI, built from the spec by
/// `vehicle::build`, which works out 1/V_max beside V_max.
#[derive(Debug, Clone, PartialEq)]
pub struct UltracapacitorParams {
    pub capacitance_f: f64,
    pub max_voltage_v: f64,
    pub series_resistance_ohm: f64,
    pub leakage_resistance_ohm: f64,
    pub max_power_w: f64,
    pub min_voltage_fraction: f64,
    /// 1/V_max, 1/V, worked out when the pack is built, as the motor's are.
    pub(crate) max_voltage_reciprocal_per_v: f64,
}

/// What a current held over an interval meets of the interval's length
/// ([`UltracapacitorInterval::of`]); a run of alike steps works it out
/// once (electric::HeldInterval).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct UltracapacitorInterval {
    /// C/Δt: the held current that moves V_c by 1 V over the interval, A/V.
    pub capacitance_per_interval_a_per_v: f64,
    /// R + Δt/(2C): what the mean terminal voltage falls by per ampere
    /// held over the interval, Ω.
    pub mean_resistance_ohm: f64,
}

impl UltracapacitorInterval {
    /// The terms of `uc` over `interval_s`.
    pub fn of(uc: &UltracapacitorParams, interval_s: f64) -> Self {
        UltracapacitorInterval {
            capacitance_per_interval_a_per_v: uc.capacitance_f / interval_s,
            mean_resistance_ohm: uc.mean_resistance_ohm(interval_s),
        }
    }

    /// The terminal voltage averaged over the interval with `current_a`
    /// held ([`UltracapacitorParams::mean_terminal_voltage_v`]), V.
    pub fn mean_terminal_voltage_v(&self, state: &UltracapacitorState, current_a: f64) -> f64 {
        state.voltage_v - current_a * self.mean_resistance_ohm
    }
}

/// The capacitor's own voltage V_c, V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UltracapacitorState {
    pub voltage_v: f64,
}

impl UltracapacitorParams {
    /// dV_c/dt at terminal current `current_a` (eq. 5.1), V/s.
    pub fn voltage_rate_vps(&self, state: &UltracapacitorState, current_a: f64) -> f64 {
        -(current_a + state.voltage_v / self.leakage_resistance_ohm) / self.capacitance_f
    }

    /// Terminal voltage V_t = V_c − R·i, V.
    pub fn terminal_voltage_v(&self, state: &UltracapacitorState, current_a: f64) -> f64 {
        state.voltage_v - self.series_resistance_ohm * current_a
    }

    /// The current that delivers `power_w` at the terminals, A; `None`
    /// beyond what the pack can deliver at this voltage.
    pub fn current_for_power_a(&self, state: &UltracapacitorState, power_w: f64) -> Option<f64> {
        current_for_power_a(state.voltage_v, self.series_resistance_ohm, power_w)
    }

    /// The terminal voltage averaged over `interval_s` with `current_a`
    /// held: V_c falls by i·Δt/C over it, so its mean is V_c − i·Δt/(2C)
    /// (leakage, whose time constant R_L·C is days, is left out here).
    pub fn mean_terminal_voltage_v(&self, state: &UltracapacitorState, current_a: f64, interval_s: f64) -> f64 {
        UltracapacitorInterval::of(self, interval_s).mean_terminal_voltage_v(state, current_a)
    }

    /// The held current whose mean terminal power over `interval_s` is
    /// `power_w`, A; `None` beyond what the pack can deliver. Held over a
    /// backward run's 1 s step, the start-of-step voltage would overstate a
    /// discharge's energy by i²·Δt²/(2C) a step (regression: 2.8 % of US06's
    /// stored energy under the low-pass PPS, D51).
    pub fn current_for_mean_power_a(&self, state: &UltracapacitorState, power_w: f64, interval_s: f64) -> Option<f64> {
        current_for_power_a(state.voltage_v, self.mean_resistance_ohm(interval_s), power_w)
    }

    /// R + Δt/(2C): the series resistance and the capacitor's own voltage
    /// change over the interval, as seen by a held current, Ω.
    fn mean_resistance_ohm(&self, interval_s: f64) -> f64 {
        self.series_resistance_ohm + interval_s / (2.0 * self.capacitance_f)
    }

    /// Efficiency of the transfer at `current_a`: V_t/V_c discharging
    /// (eq. 5.3), V_c/V_t charging (eq. 5.4).
    pub fn efficiency(&self, state: &UltracapacitorState, current_a: f64) -> f64 {
        let terminal = self.terminal_voltage_v(state, current_a);
        if current_a >= 0.0 {
            terminal / state.voltage_v
        } else {
            state.voltage_v / terminal
        }
    }

    /// Stored energy ½·C·V_c², J.
    pub fn energy_j(&self, state: &UltracapacitorState) -> f64 {
        0.5 * self.capacitance_f * state.voltage_v * state.voltage_v
    }

    /// Energy usable down to the voltage floor, J.
    pub fn usable_energy_j(&self, state: &UltracapacitorState) -> f64 {
        let floor = self.min_voltage_fraction * self.max_voltage_v;
        (self.energy_j(state) - 0.5 * self.capacitance_f * floor * floor).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn ultracapacitor() -> UltracapacitorParams {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        build::ultracapacitor(spec.ultracapacitor.as_ref().expect("an ultracapacitor"))
    }

    #[test]
    fn full_charge_holds_table_a1_s_657_wh() {
        let ultracapacitor = ultracapacitor();
        let full = UltracapacitorState { voltage_v: 219.0 };
        assert_relative_eq!(ultracapacitor.energy_j(&full) / 3600.0, 657.0, max_relative = 0.002);
        // Down to 60 % of 219 V, 64 % of it is usable.
        assert_relative_eq!(
            ultracapacitor.usable_energy_j(&full) / ultracapacitor.energy_j(&full),
            0.64,
            max_relative = 1e-9
        );
    }

    #[test]
    fn a_constant_current_discharge_follows_eq_5_2() {
        // 100 A for 60 s, integrated with RK4 at 10 ms against the closed form.
        let ultracapacitor = ultracapacitor();
        let (current, step) = (100.0, 0.01);
        let mut state = UltracapacitorState { voltage_v: 219.0 };
        for _ in 0..6000 {
            let rate = |voltage_v: f64| ultracapacitor.voltage_rate_vps(&UltracapacitorState { voltage_v }, current);
            let v = state.voltage_v;
            let k1 = rate(v);
            let k2 = rate(v + 0.5 * step * k1);
            let k3 = rate(v + 0.5 * step * k2);
            let k4 = rate(v + step * k3);
            state.voltage_v = v + step / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        let (leak, tau): (f64, f64) = (2600.0, 2600.0 * 98.6);
        let exact = (219.0 + current * leak) * (-60.0 / tau).exp() - current * leak;
        assert_relative_eq!(state.voltage_v, exact, max_relative = 1e-10);
        // About i·t/C = 60.9 V lower, the leakage adding a little.
        assert!((219.0 - state.voltage_v - 60.85).abs() < 0.2, "{}", state.voltage_v);
    }

    #[test]
    fn efficiency_is_the_voltage_ratio_and_the_power_closes_the_circuit() {
        let ultracapacitor = ultracapacitor();
        let state = UltracapacitorState { voltage_v: 180.0 };
        let current = ultracapacitor.current_for_power_a(&state, 30_000.0).expect("deliverable");
        assert_relative_eq!(
            ultracapacitor.terminal_voltage_v(&state, current) * current,
            30_000.0,
            max_relative = 1e-9
        );
        let discharge = ultracapacitor.efficiency(&state, current);
        assert_relative_eq!(discharge, 1.0 - 0.009 * current / 180.0, max_relative = 1e-12);
        assert!(ultracapacitor.efficiency(&state, -current) < 1.0);
    }
}
