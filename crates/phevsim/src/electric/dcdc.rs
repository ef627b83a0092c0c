//! The DC/DC converter between the ultracapacitor and the bus (thesis
//! section 6.3): a constant efficiency η and a power limit, either way.
//! Power flowing through loses (1 − η) of itself:
//!
//!   P_out = η·P_in,  |P_in| ≤ P_max.
//!
//! Signs: positive power flows from the ultracapacitor to the bus.

/// Made by [`DcDcParams::new`], which works out 1/η beside η.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcDcParams {
    pub efficiency: f64,
    pub max_power_w: f64,
    /// 1/η, worked out when the converter is made ([`DcDcParams::new`]).
    efficiency_reciprocal: f64,
}

impl DcDcParams {
    /// A converter of efficiency η passing at most `max_power_w` either way.
    pub fn new(efficiency: f64, max_power_w: f64) -> Self {
        DcDcParams { efficiency, max_power_w, efficiency_reciprocal: 1.0 / efficiency }
    }

    /// 1/η.
    pub fn efficiency_reciprocal(&self) -> f64 {
        self.efficiency_reciprocal
    }

    /// The power the storage side must give (positive) or take (negative)
    /// for `bus_power_w` on the bus side, W, within the converter's limit.
    pub fn storage_power_w(&self, bus_power_w: f64) -> f64 {
        self.storage_side_w(bus_power_w).clamp(-self.max_power_w, self.max_power_w)
    }

    /// [`Self::storage_power_w`] without the limit, for a bus power already
    /// held within it (the bus's flow), W.
    pub fn storage_side_w(&self, bus_power_w: f64) -> f64 {
        if bus_power_w >= 0.0 {
            bus_power_w * self.efficiency_reciprocal
        } else {
            bus_power_w * self.efficiency
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn two_percent_is_lost_either_way_and_the_limit_holds() {
        let dcdc = DcDcParams::new(0.98, 65_700.0);
        assert_relative_eq!(dcdc.storage_power_w(9800.0), 10_000.0, max_relative = 1e-12);
        assert_relative_eq!(dcdc.storage_power_w(-10_000.0), -9800.0, max_relative = 1e-12);
        assert_eq!(dcdc.storage_power_w(1.0e6), 65_700.0);
        // Unlimited, the same conversion past the limit.
        assert_eq!(dcdc.storage_side_w(1.0e6).to_bits(), (1.0e6 * (1.0 / 0.98_f64)).to_bits());
        assert_eq!(dcdc.storage_side_w(-1.0e6), -1.0e6 * 0.98);
    }
}
