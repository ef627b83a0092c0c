//! The electrical bus: the battery on the bus directly, the ultracapacitor
//! behind the DC/DC converter, and a resistor bank for what neither can
//! take. The motor's inverter draws from it (or feeds it) a power at its
//! DC terminals; the bus says how that power is met.
//!
//! Limits first, then the split: [`BusParams::limits`] gives the most the
//! bus can give and take over the next interval, and [`BusParams::split`]
//! shares one demand between the sources by the peaking-power-source
//! strategy. This module has the thesis's "optimal" PPS control (section
//! 6.3.3, D27): discharging, the battery supplies up to its current and
//! power limits and the ultracapacitor the rest; regenerating, the
//! ultracapacitor takes what it can first, then the battery, and the
//! resistor bank the surplus.
//!
//! [`BusParams::advance`] integrates the sources over the interval with
//! their currents held: the battery's SOC by eq. 2.3, the ultracapacitor's
//! voltage by the closed form of eq. 5.1 under a constant current (eq. 5.2).
//!
//! Signs: power and current positive discharging (out of a source, into
//! the motor); a demand is positive when the motor draws.

use super::{
    BatteryParams, BatteryState, DcDcParams, PackCircuit, UltracapacitorInterval, UltracapacitorParams,
    UltracapacitorState,
};

/// The ultracapacitor and its converter.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakingSource {
    pub converter: DcDcParams,
    pub ultracapacitor: UltracapacitorParams,
}

/// The bus's components.
#[derive(Debug, Clone, PartialEq)]
pub struct BusParams {
    pub battery: BatteryParams,
    pub peaking: Option<PeakingSource>,
}

/// An interval over which the sources' currents are held
/// ([`BusParams::held_interval`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldInterval {
    pub interval_s: f64,
    /// e^(−Δt/τ), τ = R_L·C the ultracapacitor's leakage time constant (1
    /// without one).
    pub leakage_decay: f64,
    /// The ultracapacitor's terms of the interval (0 without one), which
    /// [`BusParams::limits_from_cell`] reads in place of two divisions.
    pub ultracapacitor: UltracapacitorInterval,
}

/// The energy the sources store.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BusState {
    pub battery: BatteryState,
    /// `None` without an ultracapacitor.
    pub ultracapacitor: Option<UltracapacitorState>,
}

impl BusState {
    /// The ultracapacitor's SOC, V_c/V_max (D27), or 0 without one.
    pub fn ultracapacitor_soc(&self, bus: &BusParams) -> f64 {
        match (self.ultracapacitor, &bus.peaking) {
            (Some(state), Some(peaking)) => state.voltage_v * peaking.ultracapacitor.max_voltage_reciprocal_per_v,
            _ => 0.0,
        }
    }
}

/// What the bus can give (discharge) and take (charge) at the motor's
/// terminals over the next interval, W, both ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BusLimits {
    pub battery_discharge_w: f64,
    pub battery_charge_w: f64,
    /// At the bus side of the converter.
    pub ultracapacitor_discharge_w: f64,
    pub ultracapacitor_charge_w: f64,
    /// The pack's circuit at the state these were found at, for the flow.
    pub battery_circuit: PackCircuit,
}

impl BusLimits {
    pub fn discharge_w(&self) -> f64 {
        self.battery_discharge_w + self.ultracapacitor_discharge_w
    }

    /// What the storage accepts; the resistor bank takes the rest.
    pub fn charge_w(&self) -> f64 {
        self.battery_charge_w + self.ultracapacitor_charge_w
    }
}

/// How one demand was met.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BusFlow {
    /// The motor's demand, W.
    pub demand_w: f64,
    pub battery_current_a: f64,
    /// At the battery's terminals, which are the bus.
    pub battery_power_w: f64,
    /// The pack's open-circuit voltage, V, and its resistance for the
    /// current's sign, Ω, where it carries a current (0 where it does not).
    pub battery_open_circuit_voltage_v: f64,
    pub battery_resistance_ohm: f64,
    pub ultracapacitor_current_a: f64,
    /// At the ultracapacitor's terminals.
    pub ultracapacitor_power_w: f64,
    /// Lost in the converter, W, ≥ 0.
    pub converter_loss_w: f64,
    /// Burnt in the resistor bank, W, ≥ 0.
    pub resistor_power_w: f64,
    /// Demand the sources could not give, W, ≥ 0.
    pub unmet_power_w: f64,
}

/// Energy and charge accounts over a run, per source. Energies in J,
/// charges in C, each positive out of the source.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BusAccounts {
    /// ∫U_oc·I dt: the pack's chemical energy out, net.
    pub battery_internal_energy_j: f64,
    pub battery_terminal_energy_j: f64,
    /// Internal resistance I²R, J.
    pub battery_resistance_loss_j: f64,
    /// Charge put in but not stored ((1 − η_c) of it), as energy at U_oc, J.
    pub battery_coulombic_loss_j: f64,
    pub battery_charge_c: f64,
    /// −Δ(½·C·V_c²) over the run: stored energy out, net.
    pub ultracapacitor_internal_energy_j: f64,
    pub ultracapacitor_terminal_energy_j: f64,
    /// Series resistance i²R, J.
    pub ultracapacitor_resistance_loss_j: f64,
    /// Leakage through R_L, J.
    pub ultracapacitor_leakage_loss_j: f64,
    pub ultracapacitor_charge_c: f64,
    pub converter_loss_j: f64,
    pub resistor_energy_j: f64,
    pub unmet_energy_j: f64,
    /// Energy the motor fed back into the bus, J (≥ 0).
    pub regenerated_energy_j: f64,
    /// Energy the motor drew, J (≥ 0).
    pub drawn_energy_j: f64,
}

impl BusAccounts {
    /// Net energy delivered to the motor's terminals, J.
    pub fn delivered_energy_j(&self) -> f64 {
        self.drawn_energy_j - self.regenerated_energy_j
    }

    /// Every loss between the sources' stored energy and the motor's
    /// terminals, J.
    pub fn losses_j(&self) -> f64 {
        self.battery_resistance_loss_j
            + self.battery_coulombic_loss_j
            + self.ultracapacitor_resistance_loss_j
            + self.ultracapacitor_leakage_loss_j
            + self.converter_loss_j
            + self.resistor_energy_j
    }
}

impl BusParams {
    /// What each source can give and take over `interval_s` from `state`.
    /// The battery stays inside [soc_min, soc_max] and its current and power
    /// limits; the ultracapacitor inside [floor, V_max] and its power limit,
    /// and the converter inside its own.
    pub fn limits(&self, state: &BusState, interval_s: f64) -> BusLimits {
        self.limits_in(state, self.ultracapacitor_interval(interval_s), self.battery.circuit(state.battery.soc))
    }

    /// [`Self::limits`] over `held`, bit for bit, the battery's SOC placed
    /// on its tables from the cell `soc_cell` of the SOC axis where it lay
    /// last (a run's SOC stays in one cell for many intervals: a blend-mode
    /// run 3.6 % fewer instructions), the ultracapacitor's terms of the
    /// interval read from `held`, which works them out once for a run of
    /// alike steps: the limits and the cell the SOC lies in now.
    pub fn limits_from_cell(&self, state: &BusState, held: &HeldInterval, soc_cell: usize) -> (BusLimits, usize) {
        let (circuit, cell) = self.battery.circuit_from_cell(state.battery.soc, soc_cell);
        (self.limits_in(state, held.ultracapacitor, circuit), cell)
    }

    /// The limits from `state`, the pack's circuit at its SOC and the
    /// ultracapacitor's terms of the interval given.
    fn limits_in(&self, state: &BusState, terms: UltracapacitorInterval, circuit: PackCircuit) -> BusLimits {
        let battery = &self.battery;
        let soc = state.battery.soc;
        let mut limits = BusLimits { battery_circuit: circuit, ..BusLimits::default() };
        if soc > battery.soc_min {
            // The pack delivers at most V²/(4R); past that current the power falls.
            let resistance = circuit.discharge_resistance_ohm;
            let current =
                min_of_quotient(battery.max_discharge_current_a, circuit.open_circuit_voltage_v, 2.0 * resistance);
            limits.battery_discharge_w = circuit.terminal_power_w(current).min(battery.max_power_w);
        }
        if soc < battery.soc_max {
            let power = -circuit.terminal_power_w(-battery.max_charge_current_a);
            limits.battery_charge_w = power.min(battery.max_power_w);
        }
        if let (Some(peaking), Some(uc_state)) = (&self.peaking, state.ultracapacitor) {
            let (uc, converter) = (&peaking.ultracapacitor, &peaking.converter);
            let voltage = uc_state.voltage_v;
            let floor = uc.min_voltage_fraction * uc.max_voltage_v;
            let terminal_cap = uc.max_power_w.min(converter.max_power_w);
            // Currents that reach the floor or V_max by the end of the interval.
            let discharge_current = ((voltage - floor) * terms.capacitance_per_interval_a_per_v).max(0.0);
            // Mean terminal powers over the interval, as `flow` holds them.
            let mean_terminal_v = |current_a: f64| terms.mean_terminal_voltage_v(&uc_state, current_a);
            // R + Δt/(2C): the mean voltage falls by it per ampere.
            let resistance = mean_terminal_v(-1.0) - voltage;
            // Not `min_of_quotient`: here the floor's current is mostly the
            // larger, and the guard would cost without sparing the division.
            let best_current = voltage / (2.0 * resistance.max(1e-12));
            let current = discharge_current.min(best_current);
            let terminal = (mean_terminal_v(current) * current).clamp(0.0, terminal_cap);
            limits.ultracapacitor_discharge_w = terminal * converter.efficiency;
            let charge_current = ((uc.max_voltage_v - voltage) * terms.capacitance_per_interval_a_per_v).max(0.0);
            let terminal_in = (mean_terminal_v(-charge_current) * charge_current).min(terminal_cap);
            limits.ultracapacitor_charge_w = terminal_in * converter.efficiency_reciprocal();
        }
        limits
    }

    /// Shares `demand_w` between the sources, battery first (section 6.3.3):
    /// the battery gives up to its limit and the ultracapacitor the rest;
    /// regeneration fills the ultracapacitor first, then the battery, and
    /// the resistor bank burns the surplus. `limits` are this state's.
    pub fn split(&self, state: &BusState, limits: &BusLimits, demand_w: f64, interval_s: f64) -> BusFlow {
        let (battery_bus_w, peaking_bus_w, resistor_w, unmet_w) = if demand_w >= 0.0 {
            let battery = demand_w.min(limits.battery_discharge_w);
            let peaking = (demand_w - battery).min(limits.ultracapacitor_discharge_w);
            (battery, peaking, 0.0, demand_w - battery - peaking)
        } else {
            let accepted = -demand_w;
            let peaking = accepted.min(limits.ultracapacitor_charge_w);
            let battery = (accepted - peaking).min(limits.battery_charge_w);
            (-battery, -peaking, accepted - peaking - battery, 0.0)
        };
        self.flow((state, limits), demand_w, battery_bus_w, peaking_bus_w, (resistor_w, unmet_w), interval_s)
    }

    /// The currents and losses of a split chosen elsewhere (a PPS
    /// controller's): each source's bus-side power (positive out of it)
    /// and what goes to the resistor bank and is left unmet, W, each the
    /// mean over the `interval_s` its currents are then held for; `limits`
    /// are this state's (their circuit is the pack's).
    pub fn flow(
        &self,
        (state, limits): (&BusState, &BusLimits),
        demand_w: f64,
        battery_bus_w: f64,
        peaking_bus_w: f64,
        (resistor_w, unmet_w): (f64, f64),
        interval_s: f64,
    ) -> BusFlow {
        let mut flow = BusFlow { demand_w, resistor_power_w: resistor_w, unmet_power_w: unmet_w, ..BusFlow::default() };
        if battery_bus_w != 0.0 {
            // Within the limits the current always exists; the fallback is the
            // linear estimate for an edge the root-finder rounds away.
            let circuit = &limits.battery_circuit;
            let current =
                circuit.current_for_power_a(battery_bus_w).unwrap_or(battery_bus_w / circuit.open_circuit_voltage_v);
            flow.battery_current_a = current;
            flow.battery_power_w = battery_bus_w;
            flow.battery_open_circuit_voltage_v = circuit.open_circuit_voltage_v;
            flow.battery_resistance_ohm = circuit.resistance_ohm(current);
        }
        if let (Some(peaking), Some(uc_state), true) = (&self.peaking, state.ultracapacitor, peaking_bus_w != 0.0) {
            let terminal = peaking.converter.storage_side_w(peaking_bus_w);
            let current = peaking
                .ultracapacitor
                .current_for_mean_power_a(&uc_state, terminal, interval_s)
                .unwrap_or(terminal / uc_state.voltage_v);
            flow.ultracapacitor_current_a = current;
            flow.ultracapacitor_power_w = terminal;
            flow.converter_loss_w = (terminal - peaking_bus_w).abs();
        }
        flow
    }

    /// An interval of `interval_s` over which currents are held, with the
    /// ultracapacitor's leakage decay over it: a run whose intervals are
    /// alike works the exponential out once.
    pub fn held_interval(&self, interval_s: f64) -> HeldInterval {
        let leakage_decay = self.peaking.as_ref().map_or(1.0, |peaking| {
            let uc = &peaking.ultracapacitor;
            crate::lag::decay(interval_s, uc.leakage_resistance_ohm * uc.capacitance_f)
        });
        HeldInterval { interval_s, leakage_decay, ultracapacitor: self.ultracapacitor_interval(interval_s) }
    }

    /// The ultracapacitor's terms over `interval_s` (0 without one).
    fn ultracapacitor_interval(&self, interval_s: f64) -> UltracapacitorInterval {
        self.peaking.as_ref().map_or_else(UltracapacitorInterval::default, |peaking| {
            UltracapacitorInterval::of(&peaking.ultracapacitor, interval_s)
        })
    }

    /// Makes `held` [`Self::held_interval`] for `interval_s`, left as it is
    /// when it is for the same interval to the bit, so that a run of alike
    /// intervals works the decay out once (and copies nothing).
    pub fn renew_held_interval(&self, held: &mut HeldInterval, interval_s: f64) {
        if held.interval_s.to_bits() != interval_s.to_bits() {
            *held = self.held_interval(interval_s);
        }
    }

    /// The state after `interval_s` with the flow's currents held, and the
    /// accounts updated.
    pub fn advance(&self, state: &BusState, flow: &BusFlow, interval_s: f64, accounts: &mut BusAccounts) -> BusState {
        self.advance_over(state, flow, &self.held_interval(interval_s), accounts)
    }

    /// [`Self::advance`] over an interval made by [`Self::held_interval`].
    pub fn advance_over(
        &self,
        state: &BusState,
        flow: &BusFlow,
        held: &HeldInterval,
        accounts: &mut BusAccounts,
    ) -> BusState {
        let interval_s = held.interval_s;
        let battery = &self.battery;
        let (soc, current) = (state.battery.soc, flow.battery_current_a);
        let soc_next = soc + battery.soc_rate_per_s(current) * interval_s;
        // With no current every battery account would gain a zero.
        if current != 0.0 {
            let open_circuit = flow.battery_open_circuit_voltage_v;
            let resistance_loss = flow.battery_resistance_ohm * current * current * interval_s;
            let stored_charge = -(soc_next - soc) * battery.capacity_c;
            accounts.battery_charge_c += current * interval_s;
            accounts.battery_internal_energy_j += open_circuit * current * interval_s;
            accounts.battery_terminal_energy_j += flow.battery_power_w * interval_s;
            accounts.battery_resistance_loss_j += resistance_loss;
            accounts.battery_coulombic_loss_j += open_circuit * (stored_charge - current * interval_s);
        }
        let ultracapacitor = match (&self.peaking, state.ultracapacitor) {
            (Some(peaking), Some(uc_state)) => {
                let uc = &peaking.ultracapacitor;
                let current = flow.ultracapacitor_current_a;
                // Eq. 5.2 with i held: V_c(t) = (V_c0 + i·R_L)·e^(−t/τ) − i·R_L.
                let leakage = uc.leakage_resistance_ohm;
                let voltage = (uc_state.voltage_v + current * leakage) * held.leakage_decay - current * leakage;
                let next = UltracapacitorState { voltage_v: voltage };
                let stored_out = uc.energy_j(&uc_state) - uc.energy_j(&next);
                let mean_voltage = 0.5 * (uc_state.voltage_v + voltage);
                // With no current, the accounts of the current would each gain a
                // zero (a sum of them is never −0, so none would change).
                if current != 0.0 {
                    let resistance_loss = uc.series_resistance_ohm * current * current * interval_s;
                    accounts.ultracapacitor_charge_c += current * interval_s;
                    accounts.ultracapacitor_terminal_energy_j += flow.ultracapacitor_power_w * interval_s;
                    accounts.ultracapacitor_resistance_loss_j += resistance_loss;
                    accounts.converter_loss_j += flow.converter_loss_w * interval_s;
                }
                accounts.ultracapacitor_internal_energy_j += stored_out;
                // ∫V_c²/R_L dt over the interval, by the mean voltage.
                accounts.ultracapacitor_leakage_loss_j += mean_voltage * mean_voltage / leakage * interval_s;
                Some(next)
            }
            _ => None,
        };
        accounts.resistor_energy_j += flow.resistor_power_w * interval_s;
        accounts.unmet_energy_j += flow.unmet_power_w * interval_s;
        let delivered = flow.demand_w - flow.unmet_power_w;
        if delivered >= 0.0 {
            accounts.drawn_energy_j += delivered * interval_s;
        } else {
            accounts.regenerated_energy_j -= delivered * interval_s;
        }
        BusState { battery: BatteryState { soc: soc_next }, ultracapacitor }
    }
}

/// min(a, b/c) for c > 0, to the bit, without the division where the
/// fused multiply-add shows a·c ≤ b: its one rounding keeps the sign of
/// the exact a·c − b (the bus's magnitudes are far from underflow), so
/// b/c ≥ a, its rounding too (a is a double), and the min is a. A pack's
/// best current V/(2R) is far above its current limit, so the division is
/// seldom needed (never over UDDS); it sits on the chain from one
/// interval's SOC to the next.
// Without a hardware fused multiply-add, `mul_add` is a library call.
#[inline(always)]
fn min_of_quotient(a: f64, b: f64, c: f64) -> f64 {
    if cfg!(target_feature = "fma") && a.mul_add(c, -b) <= 0.0 {
        a
    } else {
        a.min(b / c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;
    use approx::assert_relative_eq;

    fn bus() -> BusParams {
        let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
        build::bus(&spec).expect("valid").expect("a bus")
    }

    fn full(bus: &BusParams) -> BusState {
        BusState {
            battery: BatteryState { soc: 0.9 },
            ultracapacitor: bus
                .peaking
                .as_ref()
                .map(|p| UltracapacitorState { voltage_v: p.ultracapacitor.max_voltage_v }),
        }
    }

    #[test]
    fn the_battery_gives_up_to_its_power_limit_and_the_ultracapacitor_the_rest() {
        let bus = bus();
        let state = full(&bus);
        let limits = bus.limits(&state, 0.01);
        // Table A.1: 27.3 kW; 100 A at about 3.9 V a cell lands just below it.
        assert!(limits.battery_discharge_w <= 27_300.0 + 1e-9);
        assert!(limits.battery_discharge_w > 25_000.0, "{}", limits.battery_discharge_w);
        // The ultracapacitor through the 98 % converter, within 65.7 kW.
        assert_relative_eq!(limits.ultracapacitor_discharge_w, 65_700.0 * 0.98, max_relative = 1e-9);
        let flow = bus.split(&state, &limits, 50_000.0, 0.01);
        assert_relative_eq!(flow.battery_power_w, limits.battery_discharge_w, max_relative = 1e-12);
        assert_relative_eq!(
            flow.ultracapacitor_power_w * 0.98,
            50_000.0 - limits.battery_discharge_w,
            max_relative = 1e-9
        );
        assert_eq!(flow.unmet_power_w, 0.0);
        // Beyond both, the rest is unmet.
        let flow = bus.split(&state, &limits, 200_000.0, 0.01);
        assert_relative_eq!(flow.unmet_power_w, 200_000.0 - limits.discharge_w(), max_relative = 1e-9);
        // Below the battery's limit the ultracapacitor rests.
        let flow = bus.split(&state, &limits, 10_000.0, 0.01);
        assert_eq!(flow.ultracapacitor_current_a, 0.0);
        assert_relative_eq!(
            bus.battery.terminal_voltage_v(0.9, flow.battery_current_a) * flow.battery_current_a,
            10_000.0,
            max_relative = 1e-9
        );
    }

    #[test]
    fn regeneration_fills_the_ultracapacitor_then_the_battery_then_the_resistor() {
        let bus = bus();
        let mut state = full(&bus);
        let peaking = bus.peaking.as_ref().expect("ultracapacitor");
        state.ultracapacitor = Some(UltracapacitorState { voltage_v: 0.8 * peaking.ultracapacitor.max_voltage_v });
        let limits = bus.limits(&state, 0.01);
        let flow = bus.split(&state, &limits, -20_000.0, 0.01);
        assert!(flow.ultracapacitor_current_a < 0.0 && flow.battery_current_a == 0.0);
        // Full ultracapacitor: the battery takes it, up to its charge limit.
        let state = full(&bus);
        let limits = bus.limits(&state, 0.01);
        assert_eq!(limits.ultracapacitor_charge_w, 0.0);
        let flow = bus.split(&state, &limits, -150_000.0, 0.01);
        assert_relative_eq!(-flow.battery_power_w, limits.battery_charge_w, max_relative = 1e-9);
        assert_relative_eq!(flow.resistor_power_w, 150_000.0 - limits.battery_charge_w, max_relative = 1e-9);
        // At SOC max the battery takes nothing.
        let top = BusState { battery: BatteryState { soc: 1.0 }, ..state };
        assert_eq!(bus.limits(&top, 0.01).battery_charge_w, 0.0);
        let bottom = BusState { battery: BatteryState { soc: bus.battery.soc_min }, ..state };
        assert_eq!(bus.limits(&bottom, 0.01).battery_discharge_w, 0.0);
    }

    #[test]
    fn limits_from_the_last_cell_are_the_searched_limits_and_name_the_cell_of_the_soc() {
        let bus = bus();
        let mut cell = usize::MAX;
        let max_voltage = bus.peaking.as_ref().expect("ultracapacitor").ultracapacitor.max_voltage_v;
        // Down the pack's SOC and back, nodes and all, as a run moves, the
        // ultracapacitor part charged, over steps of three lengths.
        for step in (0..=100).chain((0..=100).rev()) {
            let ultracapacitor =
                Some(UltracapacitorState { voltage_v: (0.62 + 0.0035 * f64::from(step)) * max_voltage });
            let state = BusState { battery: BatteryState { soc: 0.01 * f64::from(step) }, ultracapacitor };
            let interval_s = [1.0, 0.01, 0.5][step as usize % 3];
            let (limits, next) = bus.limits_from_cell(&state, &bus.held_interval(interval_s), cell);
            assert_eq!(limits, bus.limits(&state, interval_s), "SOC {}", state.battery.soc);
            assert!(limits.ultracapacitor_discharge_w > 0.0 && limits.ultracapacitor_charge_w > 0.0);
            let axis = &bus.battery.cell_tables.soc.x;
            assert!(axis[next] <= state.battery.soc.max(axis[0]) && next + 1 < axis.len(), "SOC {}", state.battery.soc);
            cell = next;
        }
    }

    /// The held interval's ultracapacitor terms give C/Δt and the mean
    /// terminal voltage V_c − i·(R + Δt/(2C)) to the bit, as the limits read
    /// them, and the pack's own mean terminal voltage is theirs.
    #[test]
    fn the_held_interval_s_ultracapacitor_terms_are_the_pack_s_to_the_bit() {
        let bus = bus();
        let uc = &bus.peaking.as_ref().expect("ultracapacitor").ultracapacitor;
        let state = UltracapacitorState { voltage_v: 0.83 * uc.max_voltage_v };
        for interval_s in [0.01, 0.5, 1.0, 3.7] {
            let terms = bus.held_interval(interval_s).ultracapacitor;
            assert_eq!(terms, UltracapacitorInterval::of(uc, interval_s));
            assert_eq!(terms.capacitance_per_interval_a_per_v.to_bits(), (uc.capacitance_f / interval_s).to_bits());
            for current_a in [-250.0, -1.0, 0.0, 1.0, 37.5, 400.0] {
                let resistance = uc.series_resistance_ohm + interval_s / (2.0 * uc.capacitance_f);
                let mean = state.voltage_v - current_a * resistance;
                assert_eq!(mean.to_bits(), terms.mean_terminal_voltage_v(&state, current_a).to_bits());
                assert_eq!(mean.to_bits(), uc.mean_terminal_voltage_v(&state, current_a, interval_s).to_bits());
            }
        }
        let battery_only = BusParams { peaking: None, ..bus.clone() };
        assert_eq!(battery_only.held_interval(1.0).ultracapacitor, UltracapacitorInterval::default());
    }

    #[test]
    fn the_ultracapacitor_never_goes_below_its_floor() {
        let bus = bus();
        let mut state = full(&bus);
        let mut accounts = BusAccounts::default();
        let uc = &bus.peaking.as_ref().expect("ultracapacitor").ultracapacitor;
        let floor = uc.min_voltage_fraction * uc.max_voltage_v;
        let tau = uc.leakage_resistance_ohm * uc.capacitance_f;
        for tick in 1..=20_000 {
            let limits = bus.limits(&state, 0.01);
            let flow = bus.split(&state, &limits, 80_000.0, 0.01);
            state = bus.advance(&state, &flow, 0.01, &mut accounts);
            let voltage = state.ultracapacitor.expect("ultracapacitor").voltage_v;
            // At the floor it gives nothing more; only its own leakage lowers it.
            let leaked_floor = floor * (-f64::from(tick) * 0.01 / tau).exp();
            assert!(voltage >= leaked_floor - 1e-9, "{voltage} V below {leaked_floor}");
            assert!(state.battery.soc >= bus.battery.soc_min - 1e-4);
        }
        assert!(accounts.unmet_energy_j > 0.0);
    }

    #[test]
    fn charge_is_conserved_across_the_converter_and_energy_across_the_bus() {
        // A mixed demand: the bus-side energy plus every loss equals the
        // stored energy the sources gave up, and each source's charge is the
        // change in what it stores.
        let bus = bus();
        let start = BusState {
            battery: BatteryState { soc: 0.7 },
            ultracapacitor: Some(UltracapacitorState { voltage_v: 190.0 }),
        };
        let mut state = start;
        let mut accounts = BusAccounts::default();
        for tick in 0..6000 {
            let demand = 45_000.0 * (f64::from(tick) * 0.01 * 0.3).sin() + 5000.0;
            let limits = bus.limits(&state, 0.01);
            let flow = bus.split(&state, &limits, demand, 0.01);
            state = bus.advance(&state, &flow, 0.01, &mut accounts);
        }
        let stored_battery = bus.battery.energy_j(state.battery.soc, start.battery.soc);
        let uc = &bus.peaking.as_ref().expect("ultracapacitor").ultracapacitor;
        let stored_uc =
            uc.energy_j(&start.ultracapacitor.expect("uc")) - uc.energy_j(&state.ultracapacitor.expect("uc"));
        let out = stored_battery + stored_uc;
        let accounted = accounts.delivered_energy_j() + accounts.losses_j();
        assert_relative_eq!(out, accounted, max_relative = 2e-3);
        // The ultracapacitor's charge out is C·ΔV plus the leakage's.
        let voltage_drop = start.ultracapacitor.expect("uc").voltage_v - state.ultracapacitor.expect("uc").voltage_v;
        let leak_c = accounts.ultracapacitor_leakage_loss_j / 190.0;
        assert_relative_eq!(
            accounts.ultracapacitor_charge_c + leak_c,
            uc.capacitance_f * voltage_drop,
            max_relative = 0.02
        );
        // Converter: the bus-side energy is η of the terminal's one way, 1/η the other.
        assert!(accounts.converter_loss_j > 0.0);
        assert!(accounts.ultracapacitor_terminal_energy_j.abs() > 0.0);
    }

    /// Regression (D51): with a current held over a backward run's 1 s step
    /// at the start-of-step voltage, the ultracapacitor gave its terminal
    /// energy and its losses from i²·Δt²/(2C) a step less than it stored.
    #[test]
    fn held_over_a_long_step_the_ultracapacitor_gives_what_it_stored() {
        let bus = bus();
        let uc = &bus.peaking.as_ref().expect("ultracapacitor").ultracapacitor;
        let start = BusState {
            battery: BatteryState { soc: 0.7 },
            ultracapacitor: Some(UltracapacitorState { voltage_v: 200.0 }),
        };
        for power in [40_000.0, -40_000.0] {
            let mut accounts = BusAccounts::default();
            let flow = bus.flow((&start, &bus.limits(&start, 1.0)), power, 0.0, power, (0.0, 0.0), 1.0);
            let next = bus.advance(&start, &flow, 1.0, &mut accounts);
            let stored_out =
                uc.energy_j(&start.ultracapacitor.expect("uc")) - uc.energy_j(&next.ultracapacitor.expect("uc"));
            let given = accounts.ultracapacitor_terminal_energy_j
                + accounts.ultracapacitor_resistance_loss_j
                + accounts.ultracapacitor_leakage_loss_j;
            // 200 A for 1 s: the old error was 40000/197 = 203 J.
            assert!((stored_out - given).abs() < 2.0, "{power}: {stored_out} vs {given}");
        }
    }

    /// Left alone, the ultracapacitor's voltage decays as e^(−t/R_L·C), and
    /// an interval made once gives the same state as one made each time.
    #[test]
    fn a_held_interval_carries_the_leakage_decay_once_and_advances_alike() {
        let bus = bus();
        let uc = &bus.peaking.as_ref().expect("ultracapacitor").ultracapacitor;
        let start = full(&bus);
        let held = bus.held_interval(3600.0);
        let tau_s = uc.leakage_resistance_ohm * uc.capacitance_f;
        assert_relative_eq!(held.leakage_decay, (-3600.0 / tau_s).exp(), max_relative = 1e-15);
        let idle = BusFlow::default();
        let mut accounts = BusAccounts::default();
        let next = bus.advance_over(&start, &idle, &held, &mut accounts);
        let voltage = |state: &BusState| state.ultracapacitor.expect("uc").voltage_v;
        assert_relative_eq!(voltage(&next), uc.max_voltage_v * held.leakage_decay, max_relative = 1e-15);
        assert!(voltage(&next) < uc.max_voltage_v);
        // Without a current, what leaks is still booked, as drawn from the
        // store and as lost (by the mean voltage, within 0.1 % over the
        // hour's 1.4 % decay), and the accounts of the current stay at +0.
        let energy = |state: &BusState| uc.energy_j(&state.ultracapacitor.expect("uc"));
        let stored_out = energy(&start) - energy(&next);
        assert_eq!(accounts.ultracapacitor_internal_energy_j, stored_out);
        assert_relative_eq!(accounts.ultracapacitor_leakage_loss_j, stored_out, max_relative = 1e-3);
        let of_the_current = [
            accounts.ultracapacitor_charge_c,
            accounts.ultracapacitor_terminal_energy_j,
            accounts.ultracapacitor_resistance_loss_j,
            accounts.converter_loss_j,
        ];
        assert!(of_the_current.iter().all(|value| value.to_bits() == 0), "{accounts:?}");
        for power in [30_000.0, -30_000.0] {
            let flow = bus.flow((&start, &bus.limits(&start, 1.0)), power, 0.0, power, (0.0, 0.0), 1.0);
            let (mut once, mut each) = (BusAccounts::default(), BusAccounts::default());
            let by_held = bus.advance_over(&start, &flow, &bus.held_interval(1.0), &mut once);
            assert_eq!(by_held, bus.advance(&start, &flow, 1.0, &mut each));
            assert_eq!(once, each);
        }
        let mut reused = held;
        bus.renew_held_interval(&mut reused, 3600.0);
        assert_eq!(reused, held);
        bus.renew_held_interval(&mut reused, 1.0);
        assert_eq!(reused, bus.held_interval(1.0));
        let battery_only = BusParams { peaking: None, ..bus.clone() };
        assert_eq!(battery_only.held_interval(1.0).leakage_decay, 1.0);
    }

    /// `min_of_quotient` is `a.min(b / c)` to the bit: near the edge (a
    /// within a few ulps of b/c), far on either side, and at the bus's
    /// magnitudes of current, voltage and resistance.
    #[test]
    fn the_guarded_min_of_a_quotient_is_the_min_to_the_bit() {
        let check = |a: f64, b: f64, c: f64| {
            assert_eq!(min_of_quotient(a, b, c).to_bits(), a.min(b / c).to_bits(), "min({a}, {b}/{c})");
        };
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200_000 {
            let b = 10.0 + 500.0 * uniform();
            let c = 1e-3 + uniform();
            let quotient = b / c;
            // The quotient itself and its neighbours, a few ulps either way.
            let step = (uniform() * 8.0) as i64 - 4;
            let near = f64::from_bits((quotient.to_bits() as i64 + step) as u64);
            check(near, b, c);
            check(quotient * (0.5 + uniform()), b, c);
            check(0.0, b, c);
        }
        check(300.0, 0.0, 0.01);
        check(f64::INFINITY, 400.0, 0.2);
    }
}
