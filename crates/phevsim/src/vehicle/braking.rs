//! The braking system in the forward run: the hydraulic brakes (brakes)
//! under the ABS (control::abs), advanced together at the control tick.

use crate::brakes::{BrakeParams, BrakeState};
use crate::control::abs::{Abs, AbsPhase, AbsWheel};
use crate::lag::HeldDecay;

/// Brakes, ABS and their states.
#[derive(Debug, Clone)]
pub struct BrakeSystem {
    pub brakes: BrakeParams,
    pub abs: Abs,
    pub pressure: BrakeState,
    pub wheels: [AbsWheel; 4],
    /// ABS releases so far, all wheels.
    pub releases_count: u32,
    /// The pressure lag's decay over a tick, kept from tick to tick.
    decay: HeldDecay,
}

impl BrakeSystem {
    pub fn new(brakes: &BrakeParams, abs: Abs) -> Self {
        BrakeSystem {
            brakes: brakes.clone(),
            abs,
            pressure: BrakeState::default(),
            wheels: [AbsWheel::default(); 4],
            releases_count: 0,
            decay: HeldDecay::default(),
        }
    }

    /// One tick: the brake torque capacity at each wheel, N·m, for each
    /// wheel's pedal in [0, 1] (its share of the full line pressure; a
    /// driver's pedal is the same at every wheel, a brake controller's may
    /// differ by axle). The torque over the tick is that of the pressure
    /// its end reaches; the lag is five ticks.
    pub fn tick(&mut self, period_s: f64, pedal: [f64; 4], slip_ratio: &[f64; 4], speed_mps: f64) -> [f64; 4] {
        let demand = pedal.map(|share| share.clamp(0.0, 1.0) * self.brakes.max_pressure_pa);
        let next = self.abs.tick(self.wheels, period_s, &demand, slip_ratio, &self.pressure.pressure_pa, speed_mps);
        self.releases_count += next
            .iter()
            .zip(&self.wheels)
            .filter(|(now, before)| now.phase == AbsPhase::Release && before.phase == AbsPhase::Apply)
            .count() as u32;
        self.wheels = next;
        let command = self.wheels.map(|wheel| wheel.command_pa);
        let decay = self.decay.over(period_s, self.brakes.pressure_time_constant_s);
        self.pressure = self.brakes.advance(&self.pressure, &command, decay);
        self.brakes.torque_nm(&self.pressure)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::vehicle::VehicleSpec;
    use crate::vehicle::build;

    #[test]
    fn the_kept_decay_follows_the_period_and_the_time_constant_it_was_worked_out_for() {
        let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let abs = Abs { enabled: false, release_slip: 0.2, reapply_slip: 0.1, min_speed_mps: 1.0 };
        let mut system = BrakeSystem::new(&build::brake_params(&spec.brakes), abs);
        let mut expected = BrakeState::default();
        // Two periods, then a slower lag set on the running system: each
        // tick is the one `advance` works out afresh.
        for (period_s, time_constant_s) in
            [(0.01, 0.05), (0.01, 0.05), (0.002, 0.05), (0.01, 0.05), (0.01, 0.2), (0.01, 0.2)]
        {
            system.brakes.pressure_time_constant_s = time_constant_s;
            let torque = system.tick(period_s, [0.5; 4], &[0.0; 4], 10.0);
            let command = system.wheels.map(|wheel| wheel.command_pa);
            expected = system.brakes.advance(&expected, &command, crate::lag::decay(period_s, time_constant_s));
            assert_eq!(system.pressure, expected, "period {period_s} s, τ {time_constant_s} s");
            assert_eq!(torque, system.brakes.torque_nm(&expected));
        }
    }
}
