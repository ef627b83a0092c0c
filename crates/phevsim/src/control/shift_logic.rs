//! The automatic transmission's shift logic: a speed-and-throttle
//! schedule with hysteresis, ticked at the control period.
//!
//! The up-shift speed from gear i to i+1 holds at the light-throttle
//! schedule up to a throttle θ₀ and rises linearly from there to the
//! full-throttle schedule, v_up,i(θ) = v_light,i + s·(v_full,i − v_light,i)
//! with s = max(0, θ − θ₀)/(1 − θ₀), as production schedules keep their
//! up-shift lines flat at part load; the box shifts down
//! from i+1 to i below v_up,i(θ) − Δv_hyst. A gear, once engaged, is held
//! for at least the shift time, so that the logic cannot hunt.

/// The schedule, validated with the transmission spec.
#[derive(Debug, Clone, PartialEq)]
pub struct ShiftSchedule {
    pub upshift_light_throttle_mps: Vec<f64>,
    pub upshift_full_throttle_mps: Vec<f64>,
    pub downshift_hysteresis_mps: f64,
    /// θ₀: the throttle up to which the light-throttle speeds hold.
    pub light_throttle_limit_fraction: f64,
    /// Shortest time in a gear, s.
    pub min_time_in_gear_s: f64,
}

/// The logic's discrete state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShiftState {
    /// Engaged gear, 1-based.
    pub gear: usize,
    pub time_in_gear_s: f64,
}

impl Default for ShiftState {
    fn default() -> Self {
        ShiftState { gear: 1, time_in_gear_s: 0.0 }
    }
}

impl ShiftSchedule {
    /// Gears there are.
    pub fn gear_count(&self) -> usize {
        self.upshift_light_throttle_mps.len() + 1
    }

    /// v_up from `gear` to `gear` + 1 at `throttle`, m/s.
    pub fn upshift_speed_mps(&self, gear: usize, throttle: f64) -> f64 {
        self.upshift_speed_at_share_mps(gear, self.full_throttle_share(throttle))
    }

    /// s: how far `throttle` moves the up-shift speeds from the light- to the
    /// full-throttle schedule, the same for every gear.
    fn full_throttle_share(&self, throttle: f64) -> f64 {
        let limit = self.light_throttle_limit_fraction;
        let throttle = throttle.clamp(0.0, 1.0);
        // At light throttle (most of a city cycle) the share is 0 without
        // the division; a NaN throttle falls through to 0 as before.
        if throttle <= limit {
            return 0.0;
        }
        ((throttle - limit) / (1.0 - limit)).max(0.0)
    }

    fn upshift_speed_at_share_mps(&self, gear: usize, share: f64) -> f64 {
        let index = gear - 1;
        let (light, full) = (self.upshift_light_throttle_mps[index], self.upshift_full_throttle_mps[index]);
        light + share * (full - light)
    }

    /// The gear the schedule asks for at this speed and throttle, from the
    /// current one, ignoring the hold time.
    pub fn scheduled_gear(&self, gear: usize, speed_mps: f64, throttle: f64) -> usize {
        let share = self.full_throttle_share(throttle);
        let gear_count = self.gear_count();
        let mut gear = gear.clamp(1, gear_count);
        while gear < gear_count && speed_mps > self.upshift_speed_at_share_mps(gear, share) {
            gear += 1;
        }
        while gear > 1 && speed_mps < self.upshift_speed_at_share_mps(gear - 1, share) - self.downshift_hysteresis_mps {
            gear -= 1;
        }
        gear
    }

    /// One control tick of `period_s`: the next state.
    pub fn tick(&self, state: ShiftState, period_s: f64, speed_mps: f64, throttle: f64) -> ShiftState {
        let held = state.time_in_gear_s + period_s;
        if held < self.min_time_in_gear_s {
            return ShiftState { gear: state.gear, time_in_gear_s: held };
        }
        // One gear at a time, as a clutch-to-clutch box shifts: a step
        // toward `scheduled_gear`, which needs only its first comparison
        // either way (a test holds the two alike).
        let share = self.full_throttle_share(throttle);
        let gear = state.gear.clamp(1, self.gear_count());
        let next = if gear < self.gear_count() && speed_mps > self.upshift_speed_at_share_mps(gear, share) {
            gear + 1
        } else if gear > 1
            && speed_mps < self.upshift_speed_at_share_mps(gear - 1, share) - self.downshift_hysteresis_mps
        {
            gear - 1
        } else {
            gear
        };
        if next == state.gear {
            ShiftState { gear: state.gear, time_in_gear_s: held }
        } else {
            ShiftState { gear: next, time_in_gear_s: 0.0 }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn schedule() -> ShiftSchedule {
        ShiftSchedule {
            upshift_light_throttle_mps: vec![9.5, 15.0, 22.0],
            upshift_full_throttle_mps: vec![26.5, 48.0, 75.0],
            downshift_hysteresis_mps: 3.0,
            light_throttle_limit_fraction: 0.5,
            min_time_in_gear_s: 0.4,
        }
    }

    #[test]
    fn light_throttle_shifts_early_and_full_throttle_late() {
        let schedule = schedule();
        assert_eq!(schedule.scheduled_gear(1, 10.0, 0.0), 2);
        assert_eq!(schedule.scheduled_gear(1, 10.0, 1.0), 1);
        assert_eq!(schedule.scheduled_gear(1, 30.0, 0.0), 4);
        // Flat up to half throttle, then linear: 9.5 + 0.5·17 at 75 %.
        assert!((schedule.upshift_speed_mps(1, 0.5) - 9.5).abs() < 1e-12);
        assert!((schedule.upshift_speed_mps(1, 0.75) - 18.0).abs() < 1e-12);
    }

    #[test]
    fn hysteresis_keeps_the_gear_between_the_up_and_down_shift_speeds() {
        let schedule = schedule();
        // In 2nd at light throttle: up at 15, down below 9.5 − 3 = 6.5 m/s.
        assert_eq!(schedule.scheduled_gear(2, 8.0, 0.0), 2);
        assert_eq!(schedule.scheduled_gear(2, 6.0, 0.0), 1);
        assert_eq!(schedule.scheduled_gear(2, 15.5, 0.0), 3);
    }

    #[test]
    fn the_logic_shifts_one_gear_at_a_time_and_holds_each_for_the_shift_time() {
        let schedule = schedule();
        let mut state = ShiftState::default();
        let mut gears = Vec::new();
        for _ in 0..200 {
            state = schedule.tick(state, 0.01, 30.0, 0.0);
            gears.push(state.gear);
        }
        // 1 → 2 after 0.4 s, 2 → 3 and 3 → 4 each 0.4 s later.
        assert_eq!(gears[38], 1);
        assert_eq!(gears[39], 2);
        assert_eq!(gears[79], 3);
        assert_eq!(gears[119], 4);
        assert_eq!(*gears.last().expect("ticks"), 4);
        assert!(gears.windows(2).all(|pair| pair[1] <= pair[0] + 1));
    }

    proptest! {
        // The tick reads only the first comparison of `scheduled_gear`'s
        // search; it must step the way the whole search points.
        #[test]
        fn a_tick_steps_one_gear_toward_the_scheduled_gear(
            gear in 1_usize..=4,
            time_in_gear_s in 0.0..2.0,
            speed_mps in prop_oneof![Just(0.0), Just(6.5), Just(9.5), Just(15.0), -1.0..90.0],
            throttle in prop_oneof![Just(0.0), Just(0.5), Just(1.0), -0.5..1.5],
        ) {
            let schedule = schedule();
            let state = ShiftState { gear, time_in_gear_s };
            let next = schedule.tick(state, 0.01, speed_mps, throttle);
            if time_in_gear_s + 0.01 < schedule.min_time_in_gear_s {
                prop_assert_eq!(next, ShiftState { gear, time_in_gear_s: time_in_gear_s + 0.01 });
            } else {
                let target = schedule.scheduled_gear(gear, speed_mps, throttle);
                let expected = match target.cmp(&gear) {
                    std::cmp::Ordering::Greater => gear + 1,
                    std::cmp::Ordering::Less => gear - 1,
                    std::cmp::Ordering::Equal => gear,
                };
                prop_assert_eq!(next.gear, expected);
                let held = if expected == gear { time_in_gear_s + 0.01 } else { 0.0 };
                prop_assert_eq!(next.time_in_gear_s, held);
            }
        }
    }
}
