//! The braking system in the forward run: the hydraulic brakes (brakes)
//! under the ABS (control::abs), advanced together at the control tick.

use crate::brakes::{BrakeParams, BrakeState};
use crate::control::abs::{Abs, AbsPhase, AbsWheel};

/// Brakes, ABS and their states.
#[derive(Debug, Clone)]
pub struct BrakeSystem {
    pub brakes: BrakeParams,
    pub abs: Abs,
    pub pressure: BrakeState,
    pub wheels: [AbsWheel; 4],
    /// ABS releases so far, all wheels.
    pub releases_count: u32,
}

impl BrakeSystem {
    pub fn new(brakes: &BrakeParams, abs: Abs) -> Self {
        BrakeSystem {
            brakes: brakes.clone(),
            abs,
            pressure: BrakeState::default(),
            wheels: [AbsWheel::default(); 4],
            releases_count: 0,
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
        self.pressure = self.brakes.advance(&self.pressure, &command, period_s);
        self.brakes.torque_nm(&self.pressure)
    }
}
