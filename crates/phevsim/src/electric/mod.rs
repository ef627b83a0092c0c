//! The electric driveline's components (thesis chapters 2 and 5): the
//! Li-ion battery, the ultracapacitor, the DC/DC converter and the rear
//! traction motor. Each has validated `…Params` from its spec, a small
//! `…State` where it stores energy, and pure functions for its outputs and
//! rates.
//!
//! Signs: battery and ultracapacitor current and power positive when
//! discharging; motor torque and mechanical power positive when motoring,
//! electrical power positive drawn from the bus.

pub mod battery;
pub mod bus;
pub mod dcdc;
pub mod motor;
pub mod ultracapacitor;

pub use battery::{BatteryParams, BatteryState, PackCircuit};
pub use bus::{BusAccounts, BusFlow, BusLimits, BusParams, BusState, HeldInterval, PeakingSource};
pub use dcdc::DcDcParams;
pub use motor::MotorParams;
pub use ultracapacitor::{UltracapacitorInterval, UltracapacitorParams, UltracapacitorState};

/// The current that draws `power_w` from a source of internal voltage
/// `voltage_v` behind a resistance `resistance_ohm`: the smaller root of
/// R·I² − V·I + P = 0, I = (V − √(V² − 4·R·P))/(2·R). `None` if the source
/// cannot deliver that much (P > V²/(4R)).
pub(crate) fn current_for_power_a(voltage_v: f64, resistance_ohm: f64, power_w: f64) -> Option<f64> {
    if resistance_ohm <= 0.0 {
        return Some(power_w / voltage_v);
    }
    let discriminant = voltage_v * voltage_v - 4.0 * resistance_ohm * power_w;
    (discriminant >= 0.0).then(|| (voltage_v - discriminant.sqrt()) / (2.0 * resistance_ohm))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_current_for_a_power_satisfies_the_circuit_and_has_a_ceiling() {
        let (voltage, resistance) = (270.0, 0.15);
        for power in [-30_000.0, 0.0, 10_000.0, 100_000.0] {
            let current = current_for_power_a(voltage, resistance, power).expect("deliverable");
            assert_relative_eq!((voltage - resistance * current) * current, power, epsilon = 1e-6);
        }
        // The most it can deliver: V²/(4R) = 121.5 kW.
        assert!(current_for_power_a(voltage, resistance, 121_600.0).is_none());
    }
}
