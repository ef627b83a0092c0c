//! First-order decay over a held tick: a step left to e^(−Δt/τ) of itself
//! after Δt (the brakes' line pressure, the motor's torque, the PPS
//! low-pass filter, the ultracapacitor's leakage). A loop ticks at one
//! period, so the exponential is the same tick after tick: [`HeldDecay`]
//! keeps the last one (the bus keeps its leakage decay in its own
//! `electric::HeldInterval`, with the held interval it belongs to).

/// e^(−Δt/τ) for the last Δt/τ asked, worked out again only when the
/// ratio changes, bit for bit what a fresh `exp` gives.
#[derive(Debug, Clone, Copy)]
pub struct HeldDecay {
    exponent: f64,
    decay: f64,
}

impl Default for HeldDecay {
    /// None kept yet: NaN matches no exponent's bits but its own.
    fn default() -> Self {
        HeldDecay { exponent: f64::NAN, decay: f64::NAN }
    }
}

impl HeldDecay {
    /// e^(−period/τ) for a time constant `time_constant_s` > 0.
    pub fn over(&mut self, period_s: f64, time_constant_s: f64) -> f64 {
        let exponent = -period_s / time_constant_s;
        if exponent.to_bits() != self.exponent.to_bits() {
            *self = HeldDecay { exponent, decay: exponent.exp() };
        }
        self.decay
    }
}

/// e^(−period/τ), worked out afresh.
pub fn decay(period_s: f64, time_constant_s: f64) -> f64 {
    (-period_s / time_constant_s).exp()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_kept_decay_is_the_fresh_one_whatever_came_before(
            ticks in proptest::collection::vec((prop_oneof![Just(0.01), Just(0.002), 1e-4..1.0], prop_oneof![Just(0.05), 1e-3..10.0]), 1..40)
        ) {
            let mut held = HeldDecay::default();
            for (period_s, time_constant_s) in ticks {
                prop_assert_eq!(held.over(period_s, time_constant_s).to_bits(), decay(period_s, time_constant_s).to_bits());
            }
        }
    }

    #[test]
    fn one_time_constant_leaves_one_over_e() {
        let mut held = HeldDecay::default();
        assert_eq!(held.over(0.05, 0.05), (-1.0_f64).exp());
        // A slower lag at the same period is not the kept one.
        assert_eq!(held.over(0.05, 0.1), (-0.5_f64).exp());
    }
}
