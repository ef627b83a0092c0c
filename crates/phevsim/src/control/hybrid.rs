//! The integrated hybrid controller (thesis section 6.1) of the
//! through-the-road hybrid: engine on the front axle, motor on the rear.
//! A pure tick over explicit state at the control period (or once per
//! interval in the backward run).
//!
//! - **The request** is eq. 6.1: T_req = Throttle·T_max, with T_max the
//!   most both machines could give together. Here it is a force at the
//!   ground, so that the two axles add.
//! - **Acceptable engine points** follow eq. 6.2: BSFC_max =
//!   BSFC_min·(c1·SOC_bat + c2·SOC_uc)^c3 ([`HybridController::bsfc_ratio`]).
//!   c3 < 0, so the tolerated BSFC grows as the SOCs fall (D44). The caller
//!   turns BSFC_max into the band of ground forces the engine may give in
//!   its gear, an [`EngineWindow`] (limits first, then the solve).
//! - **The split.** While on, the engine gives the request within its
//!   window and the motor the rest: it assists above the window and, below
//!   it, absorbs the surplus as a generator (through the road) so that the
//!   engine never runs where its BSFC is unacceptable. If the motor cannot
//!   give its share, the engine gives more, up to full load (the driver
//!   comes first).
//! - **On/off** (section 6.1.1): on when an acceptable point exists within
//!   the request (request ≥ window minimum·(1 + h)), when the motor alone
//!   cannot meet the request, or in charge sustaining below the band; off
//!   when none of these holds with the hysteresis h the other way, or
//!   below the minimum speed unless the motor cannot meet the request.
//!   Each switch waits out a minimum time in the state it leaves, except a
//!   start the motor's shortfall asks for.
//! - **Modes.** EV runs the engine never, blend by eq. 6.2 with the SOCs;
//!   EV mode latches into charge sustaining when the battery reaches its
//!   SOC_min (the end of the all-electric range), blend when it reaches
//!   `charge_sustaining_soc`. Charge sustaining (the thesis does not give
//!   one; D44) uses eq. 6.2 with the battery's place in the band
//!   [s* − Δ, s* + Δ] in place of its SOC, and below s* adds a charging
//!   force that rises linearly to `charging_power_w`/v at s* − Δ.
//!
//! Signs: forces > 0 driving; the motor's < 0 generating.

/// The supervisor's operating mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatingMode {
    Ev,
    Blend,
    ChargeSustaining,
}

/// The controller's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridController {
    pub mode: OperatingMode,
    /// c1, c2 and c3 of eq. 6.2.
    pub battery_weight: f64,
    pub ultracapacitor_weight: f64,
    pub shape_exponent: f64,
    /// s*: where blend's depletion ends and the SOC is held.
    pub charge_sustaining_soc: f64,
    /// Where EV mode's depletion ends: the battery's SOC_min.
    pub ev_depletion_soc: f64,
    /// Δ: the band's half-width.
    pub charge_sustaining_band: f64,
    /// The most the engine charges through the road, W.
    pub charging_power_w: f64,
    pub engine_on_min_speed_mps: f64,
    pub engine_min_on_s: f64,
    pub engine_min_off_s: f64,
    /// h: relative hysteresis on the window's minimum.
    pub on_off_hysteresis: f64,
}

/// The controller's discrete state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HybridState {
    pub engine_on: bool,
    pub time_in_state_s: f64,
    /// Latched once a depleting mode reaches s*.
    pub sustaining: bool,
}

/// The ground forces the engine may give in its present gear, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineWindow {
    /// Where its BSFC becomes acceptable (∞: nowhere), ≥ 0.
    pub acceptable_min_n: f64,
    pub acceptable_max_n: f64,
    pub full_load_n: f64,
}

impl EngineWindow {
    /// An engine with no window: its BSFC nowhere acceptable, no force.
    pub const NONE: EngineWindow =
        EngineWindow { acceptable_min_n: f64::INFINITY, acceptable_max_n: 0.0, full_load_n: 0.0 };
}

/// What the controller reads each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridObservation {
    pub speed_mps: f64,
    pub battery_soc: f64,
    pub ultracapacitor_soc: f64,
    /// Eq. 6.1's request at the ground, N (< 0: braking, the regenerative
    /// controller's).
    pub request_n: f64,
    /// The most the motor can drive with and regenerate now, N, ≥ 0.
    pub motor_drive_n: f64,
    pub motor_regenerate_n: f64,
    /// The engine's window; `None` where the tick does not read it
    /// ([`HybridController::reads_engine_window`]), which spares the caller
    /// the window's BSFC search (most of an EV-mode run).
    pub engine: Option<EngineWindow>,
}

/// The tick's command.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HybridCommand {
    pub engine_on: bool,
    /// The engine just started (its cost is the caller's to charge).
    pub started: bool,
    pub engine_n: f64,
    pub motor_n: f64,
}

impl HybridController {
    /// The battery SOC at which this mode's charge depletion ends (charge
    /// sustaining: its set point).
    pub fn depletion_end_soc(&self) -> f64 {
        match self.mode {
            OperatingMode::Ev => self.ev_depletion_soc,
            OperatingMode::Blend | OperatingMode::ChargeSustaining => self.charge_sustaining_soc,
        }
    }

    /// Whether charge depletion is over for this state.
    fn sustaining(&self, state: &HybridState, battery_soc: f64) -> bool {
        self.mode == OperatingMode::ChargeSustaining || state.sustaining || battery_soc <= self.depletion_end_soc()
    }

    /// Eq. 6.2's BSFC_max/BSFC_min for this state (∞ is never returned:
    /// the base is floored at 10⁻³).
    pub fn bsfc_ratio(&self, state: &HybridState, battery_soc: f64, ultracapacitor_soc: f64) -> f64 {
        let battery = if self.sustaining(state, battery_soc) { self.band_position(battery_soc) } else { battery_soc };
        let base = self.battery_weight * battery + self.ultracapacitor_weight * ultracapacitor_soc;
        power(base.max(1e-3), self.shape_exponent)
    }

    /// The battery's place in the sustaining band, 0 at its foot, 1 at its top.
    fn band_position(&self, battery_soc: f64) -> f64 {
        let foot = self.charge_sustaining_soc - self.charge_sustaining_band;
        ((battery_soc - foot) / (2.0 * self.charge_sustaining_band)).clamp(0.0, 1.0)
    }

    /// The charging force charge sustaining asks below s*, N.
    fn charging_n(&self, battery_soc: f64, speed_mps: f64) -> f64 {
        let deficit = ((self.charge_sustaining_soc - battery_soc) / self.charge_sustaining_band).clamp(0.0, 1.0);
        deficit * self.charging_power_w / speed_mps.max(1.0)
    }

    /// Whether [`Self::tick`] reads the engine's window from this state at
    /// this speed, for a request `request_n` of which the motor can give
    /// `motor_drive_n`: where the engine may run (not EV mode above its
    /// depletion SOC, fast enough, or short of the motor at any speed) or
    /// runs already (its minimum on-time), and the car is not braking.
    /// Elsewhere the tick's command is the same whatever the window: off,
    /// the engine stays off; braking, no window's acceptable minimum (never
    /// below 0) is met, and a running engine is asked for no force.
    pub fn reads_engine_window(
        &self,
        state: &HybridState,
        battery_soc: f64,
        speed_mps: f64,
        (request_n, motor_drive_n): (f64, f64),
    ) -> bool {
        let sustaining = self.sustaining(state, battery_soc);
        (state.engine_on
            || self.engine_may_run(sustaining, speed_mps)
            || (self.engine_allowed(sustaining) && request_n > motor_drive_n))
            && request_n >= 0.0
    }

    /// Whether the mode lets the engine run: EV mode only once it sustains.
    fn engine_allowed(&self, sustaining: bool) -> bool {
        self.mode != OperatingMode::Ev || sustaining
    }

    /// Whether the mode lets the engine run and the car is fast enough for
    /// it to run by choice (for its BSFC or to charge).
    fn engine_may_run(&self, sustaining: bool, speed_mps: f64) -> bool {
        self.engine_allowed(sustaining) && speed_mps >= self.engine_on_min_speed_mps
    }

    /// [`Self::tick`] for a caller that has not worked out the motor's
    /// regeneration limit (from full charge it is a solve), where the
    /// command does not depend on it: the limit only bounds the motor's
    /// force from below, so a command whose motor force is not negative is
    /// the same whatever the limit, and is returned. `None` where the motor
    /// would regenerate: the caller then ticks with the limit.
    /// `observation.motor_regenerate_n` is not read.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn tick_unless_regenerating(
        &self,
        state: HybridState,
        period_s: f64,
        observation: &HybridObservation,
    ) -> Option<(HybridCommand, HybridState)> {
        let unlimited = HybridObservation { motor_regenerate_n: f64::INFINITY, ..*observation };
        let (command, next) = self.tick(state, period_s, &unlimited);
        (command.motor_n >= 0.0).then_some((command, next))
    }

    /// One tick.
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn tick(
        &self,
        state: HybridState,
        period_s: f64,
        observation: &HybridObservation,
    ) -> (HybridCommand, HybridState) {
        let sustaining = self.sustaining(&state, observation.battery_soc);
        let may_run = self.engine_may_run(sustaining, observation.speed_mps);
        let request = observation.request_n;
        // Given no window, the engine has none: nowhere acceptable, no force.
        let window = observation.engine.unwrap_or(EngineWindow::NONE);
        let hysteresis = 1.0 + self.on_off_hysteresis;
        // The driver comes first: a request the motor cannot meet runs the
        // engine at any speed, from rest through its converter (D44), so
        // that a car whose bus is spent still moves off.
        let short_of_motor = self.engine_allowed(sustaining) && request > observation.motor_drive_n;
        let must_charge =
            sustaining && observation.battery_soc < self.charge_sustaining_soc - self.charge_sustaining_band;
        let wants_on = short_of_motor || may_run && (request >= window.acceptable_min_n * hysteresis || must_charge);
        let may_stay_on = short_of_motor
            || may_run
                && (request >= window.acceptable_min_n / hysteresis
                    || (sustaining && observation.battery_soc < self.charge_sustaining_soc));
        let dwell = if state.engine_on { self.engine_min_on_s } else { self.engine_min_off_s };
        let waited = state.time_in_state_s >= dwell;
        let engine_on = match (state.engine_on, waited) {
            (false, true) => wants_on,
            (false, false) => short_of_motor,
            (true, true) => may_stay_on,
            (true, false) => true,
        };
        let next = HybridState {
            engine_on,
            time_in_state_s: if engine_on == state.engine_on { state.time_in_state_s + period_s } else { 0.0 },
            sustaining,
        };
        let mut command =
            HybridCommand { engine_on, started: engine_on && !state.engine_on, ..HybridCommand::default() };
        if !engine_on || request <= 0.0 {
            command.motor_n = request.clamp(-observation.motor_regenerate_n, observation.motor_drive_n);
            return (command, next);
        }
        let charging = if sustaining { self.charging_n(observation.battery_soc, observation.speed_mps) } else { 0.0 };
        let upper = window.acceptable_max_n.min(window.full_load_n);
        let lower = window.acceptable_min_n.min(upper);
        // The engine within its window; the motor takes the difference.
        let engine = (request + charging).clamp(lower, upper);
        let motor = (request - engine).clamp(-observation.motor_regenerate_n, observation.motor_drive_n);
        // What the motor cannot give, the engine does, up to full load.
        let engine = (request - motor).clamp(0.0, window.full_load_n.max(0.0));
        command.engine_n = engine;
        command.motor_n = motor;
        (command, next)
    }
}

/// x^e for x > 0: by a product of powers and a square root where e is a
/// multiple of ½ within ±16, as eq. 6.2's shape exponents are (−1.5 here),
/// and `powf` otherwise; powf was 4 % of a hybrid's backward run.
fn power(x: f64, exponent: f64) -> f64 {
    let twice = 2.0 * exponent;
    if twice != twice.round() || twice.abs() > 32.0 {
        return x.powf(exponent);
    }
    // The floor's power, times √x for a half.
    let whole = exponent.floor() as i32;
    if exponent == f64::from(whole) {
        integer_power(x, whole)
    } else {
        x.sqrt() * integer_power(x, whole)
    }
}

/// `x.powi(n)` to the bit, with the powers within ±2 (−2 for eq. 6.2's
/// −1.5) written out: `powi` with an exponent known only at run time is a
/// call to a loop (compiler-builtins' `__powidf2`), which for these takes
/// the same one product and one reciprocal.
fn integer_power(x: f64, n: i32) -> f64 {
    match n {
        -2 => 1.0 / (x * x),
        -1 => 1.0 / x,
        0 => 1.0,
        1 => x,
        2 => x * x,
        _ => x.powi(n),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_half_integer_power_is_powf_s() {
        for exponent in [-3.5, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 4.5, -0.3, 0.7] {
            for x in [1e-3, 0.05, 0.3, 0.77, 1.0, 1.9] {
                assert_relative_eq!(power(x, exponent), x.powf(exponent), max_relative = 1e-14);
            }
        }
    }

    #[test]
    fn the_written_out_integer_powers_are_powi_s_to_the_bit() {
        // `black_box` keeps the exponent unknown to the compiler, so that
        // powi is the library's loop, as a spec's exponent makes it.
        for n in -3..=3 {
            for x in [1e-3, 0.05, 0.3, 0.1 + 0.2, 0.77, 1.0, 1.9, 3.0e5, f64::MIN_POSITIVE] {
                let loop_power = x.powi(std::hint::black_box(n));
                assert_eq!(integer_power(x, n).to_bits(), loop_power.to_bits(), "{x}^{n}");
            }
        }
    }

    fn controller(mode: OperatingMode) -> HybridController {
        HybridController {
            mode,
            battery_weight: 0.294,
            ultracapacitor_weight: 0.706,
            shape_exponent: -1.5,
            charge_sustaining_soc: 0.3,
            ev_depletion_soc: 0.2,
            charge_sustaining_band: 0.05,
            charging_power_w: 10_000.0,
            engine_on_min_speed_mps: 3.0,
            engine_min_on_s: 2.0,
            engine_min_off_s: 2.0,
            on_off_hysteresis: 0.1,
        }
    }

    const WINDOW: EngineWindow =
        EngineWindow { acceptable_min_n: 2000.0, acceptable_max_n: 6000.0, full_load_n: 8000.0 };

    fn observe(request_n: f64, battery_soc: f64) -> HybridObservation {
        HybridObservation {
            speed_mps: 15.0,
            battery_soc,
            ultracapacitor_soc: 1.0,
            request_n,
            motor_drive_n: 5000.0,
            motor_regenerate_n: 5000.0,
            engine: Some(WINDOW),
        }
    }

    /// Ticks `count` times at 10 ms from `state`.
    fn run(
        hybrid: &HybridController,
        mut state: HybridState,
        observation: &HybridObservation,
        count: usize,
    ) -> (HybridCommand, HybridState) {
        let mut command = HybridCommand::default();
        for _ in 0..count {
            (command, state) = hybrid.tick(state, 0.01, observation);
        }
        (command, state)
    }

    #[test]
    fn eq_6_2_tolerates_more_bsfc_as_the_socs_fall() {
        let hybrid = controller(OperatingMode::Blend);
        let state = HybridState::default();
        assert_relative_eq!(hybrid.bsfc_ratio(&state, 1.0, 1.0), 1.0, max_relative = 1e-12);
        let half = hybrid.bsfc_ratio(&state, 0.5, 0.5);
        assert_relative_eq!(half, 0.5_f64.powf(-1.5), max_relative = 1e-12);
        assert!(hybrid.bsfc_ratio(&state, 0.4, 1.0) > hybrid.bsfc_ratio(&state, 0.8, 1.0));
    }

    #[test]
    fn ev_mode_never_starts_the_engine_until_it_latches_into_charge_sustaining() {
        let ev = controller(OperatingMode::Ev);
        let (command, state) = run(&ev, HybridState::default(), &observe(7000.0, 0.8), 500);
        assert!(!command.engine_on);
        assert_relative_eq!(command.motor_n, 5000.0);
        // Below s* it still runs electrically: EV mode depletes to SOC_min.
        let (command, state) = run(&ev, state, &observe(3000.0, 0.25), 300);
        assert!(!state.sustaining && !command.engine_on);
        let (_, state) = run(&ev, state, &observe(3000.0, 0.2), 1);
        assert!(state.sustaining);
        // Latched: back above SOC_min, it stays sustaining.
        let (_, state) = run(&ev, state, &observe(3000.0, 0.31), 1);
        assert!(state.sustaining);
    }

    #[test]
    fn blend_splits_the_engine_within_its_window_and_the_motor_for_the_rest() {
        let blend = controller(OperatingMode::Blend);
        // Above the window: the engine at its top, the motor assists.
        let (command, _) = run(&blend, HybridState::default(), &observe(7500.0, 0.8), 300);
        assert!(command.engine_on);
        assert_relative_eq!(command.engine_n, 6000.0);
        assert_relative_eq!(command.motor_n, 1500.0);
        // A request the motor cannot share: the engine past its window.
        let strong = HybridObservation { motor_drive_n: 500.0, ..observe(7500.0, 0.8) };
        let (command, _) = run(&blend, HybridState::default(), &strong, 1);
        assert!(command.engine_on && command.started);
        assert_relative_eq!(command.engine_n, 7000.0);
        // Below the window's minimum, the engine stays off: all electric.
        let (command, _) = run(&blend, HybridState::default(), &observe(1500.0, 0.8), 300);
        assert!(!command.engine_on);
        assert_relative_eq!(command.motor_n, 1500.0);
    }

    #[test]
    fn on_off_has_hysteresis_and_minimum_times() {
        let blend = controller(OperatingMode::Blend);
        // 2100 N is inside the window but not past its minimum by h: stays off.
        let (command, off) = run(&blend, HybridState::default(), &observe(2100.0, 0.8), 300);
        assert!(!command.engine_on);
        // 2300 N starts it once the minimum off time is over.
        let (command, started) = run(&blend, off, &observe(2300.0, 0.8), 1);
        assert!(command.engine_on && command.started);
        // Back to 2100 N it stays on (the hysteresis).
        let (command, _) = run(&blend, started, &observe(2100.0, 0.8), 300);
        assert!(command.engine_on);
        // At 500 N it waits out the 2 s minimum on time, the motor absorbing
        // the surplus so that the engine stays at its window's minimum.
        let (command, _) = run(&blend, started, &observe(500.0, 0.8), 150);
        assert!(command.engine_on);
        assert_relative_eq!(command.engine_n, 2000.0);
        assert_relative_eq!(command.motor_n, -1500.0);
        let (command, _) = run(&blend, started, &observe(500.0, 0.8), 210);
        assert!(!command.engine_on);
        // Below the minimum speed it stops too.
        let slow = HybridObservation { speed_mps: 1.0, ..observe(4000.0, 0.8) };
        let (command, _) = run(&blend, started, &slow, 210);
        assert!(!command.engine_on);
    }

    #[test]
    fn charge_sustaining_charges_below_the_set_point_and_not_above_it() {
        let sustain = controller(OperatingMode::ChargeSustaining);
        // At the band's foot the engine runs and charges at the full rate.
        let (command, _) = run(&sustain, HybridState::default(), &observe(3000.0, 0.24), 300);
        assert!(command.engine_on);
        assert_relative_eq!(command.engine_n, 3000.0 + 10_000.0 / 15.0, max_relative = 1e-12);
        assert!(command.motor_n < 0.0);
        // Above s*, a light request is met electrically.
        let (command, _) = run(&sustain, HybridState::default(), &observe(1000.0, 0.34), 300);
        assert!(!command.engine_on);
    }

    #[test]
    fn braking_requests_go_to_the_motor_within_its_regeneration() {
        let blend = controller(OperatingMode::Blend);
        let (command, _) = blend.tick(HybridState::default(), 0.01, &observe(-7000.0, 0.8));
        assert_eq!(command.engine_n, 0.0);
        assert_relative_eq!(command.motor_n, -5000.0);
    }

    const MODES: [OperatingMode; 3] = [OperatingMode::Ev, OperatingMode::Blend, OperatingMode::ChargeSustaining];

    /// A window from its lower end, as wide again up to full load.
    fn window_from(acceptable_min_n: f64, width_n: f64) -> EngineWindow {
        EngineWindow {
            acceptable_min_n,
            acceptable_max_n: acceptable_min_n + width_n,
            full_load_n: acceptable_min_n + 2.0 * width_n,
        }
    }

    proptest::prop_compose! {
        /// A controller in any mode, any state, and an observation with any
        /// request and window.
        fn case()(
            mode_index in 0..3_usize,
            engine_on: bool,
            sustaining: bool,
            time_in_state_s in 0.0..5.0_f64,
            speed_mps in 0.0..40.0_f64,
            battery_soc in 0.1..1.0_f64,
            request_n in -8000.0..12000.0_f64,
            acceptable_min_n in 0.0..6000.0_f64,
            width_n in 0.0..6000.0_f64,
        ) -> (HybridController, HybridState, HybridObservation) {
            let window = window_from(acceptable_min_n, width_n);
            let observation =
                HybridObservation { speed_mps, request_n, engine: Some(window), ..observe(0.0, battery_soc) };
            (controller(MODES[mode_index]), HybridState { engine_on, time_in_state_s, sustaining }, observation)
        }
    }

    proptest::proptest! {
        /// Where the tick does not read the engine's window, the caller may
        /// leave it out: the command and the next state are the same with
        /// no window as with any.
        #[test]
        fn without_a_window_it_does_not_read_the_tick_is_the_same((hybrid, state, with) in case()) {
            let without = HybridObservation { engine: None, ..with };
            if !hybrid.reads_engine_window(&state, with.battery_soc, with.speed_mps, (with.request_n, with.motor_drive_n)) {
                proptest::prop_assert_eq!(hybrid.tick(state, 0.01, &with), hybrid.tick(state, 0.01, &without));
            }
        }

        /// Asked for no driving force (braking, or nothing at rest), the tick
        /// is the same whatever the motor could drive with (≥ 0): the
        /// backward run leaves that at 0 there.
        #[test]
        fn asked_for_no_force_the_tick_is_the_same_whatever_the_motor_could_drive(
            (hybrid, state, with) in case(),
            motor_drive_n in 0.0..8000.0_f64,
            at_rest: bool,
        ) {
            let request_n = if at_rest { 0.0 } else { -with.request_n.abs() };
            let asked = HybridObservation { request_n, motor_drive_n, ..with };
            let nothing = HybridObservation { motor_drive_n: 0.0, ..asked };
            proptest::prop_assert_eq!(hybrid.tick(state, 0.01, &asked), hybrid.tick(state, 0.01, &nothing));
            proptest::prop_assert_eq!(
                hybrid.tick_unless_regenerating(state, 0.01, &asked),
                hybrid.tick_unless_regenerating(state, 0.01, &nothing)
            );
            let reads = |observation: &HybridObservation| {
                let asked = (observation.request_n, observation.motor_drive_n);
                hybrid.reads_engine_window(&state, observation.battery_soc, observation.speed_mps, asked)
            };
            proptest::prop_assert_eq!(reads(&asked), reads(&nothing));
        }

        /// Where the tick without the regeneration limit gives a command, it
        /// is the tick's with any limit; where it declines, the motor
        /// generates.
        #[test]
        fn without_the_regeneration_limit_the_tick_is_the_same_or_declined(
            (hybrid, state, observation) in case(),
            motor_regenerate_n in 0.0..8000.0_f64,
        ) {
            let observation = HybridObservation { motor_regenerate_n, ..observation };
            let full = hybrid.tick(state, 0.01, &observation);
            match hybrid.tick_unless_regenerating(state, 0.01, &observation) {
                Some(unlimited) => proptest::prop_assert_eq!(unlimited, full),
                None => proptest::prop_assert!(full.0.motor_n < 0.0 || motor_regenerate_n == 0.0, "{full:?}"),
            }
        }
    }

    #[test]
    fn braking_declines_the_tick_without_the_regeneration_limit_and_driving_does_not() {
        let blend = controller(OperatingMode::Blend);
        let state = HybridState::default();
        assert_eq!(blend.tick_unless_regenerating(state, 0.01, &observe(-3000.0, 0.8)), None);
        let driving = blend.tick_unless_regenerating(state, 0.01, &observe(3000.0, 0.8));
        assert_eq!(driving, Some(blend.tick(state, 0.01, &observe(3000.0, 0.8))));
    }

    /// EV mode above its depletion SOC, engine off: no window is read, at
    /// any speed; blend mode at speed reads it, below it only for a request
    /// the motor cannot meet, and a running engine always; braking, none.
    #[test]
    fn the_window_is_read_where_the_engine_may_run_or_runs() {
        let off = HybridState::default();
        let running = HybridState { engine_on: true, ..off };
        let (met, short) = ((1000.0, 5000.0), (6000.0, 5000.0));
        assert!(!controller(OperatingMode::Ev).reads_engine_window(&off, 0.8, 30.0, short));
        assert!(controller(OperatingMode::Ev).reads_engine_window(&off, 0.2, 30.0, met));
        assert!(controller(OperatingMode::Blend).reads_engine_window(&off, 0.8, 30.0, met));
        assert!(!controller(OperatingMode::Blend).reads_engine_window(&off, 0.8, 1.0, met));
        assert!(controller(OperatingMode::Blend).reads_engine_window(&off, 0.8, 1.0, short));
        assert!(controller(OperatingMode::Blend).reads_engine_window(&running, 0.8, 1.0, met));
        assert!(controller(OperatingMode::Ev).reads_engine_window(&running, 0.8, 1.0, met));
        // Braking, at speed, running or not, and in charge sustaining too.
        let braking = (-3000.0, 5000.0);
        assert!(!controller(OperatingMode::Blend).reads_engine_window(&off, 0.8, 30.0, braking));
        assert!(!controller(OperatingMode::Blend).reads_engine_window(&running, 0.8, 30.0, braking));
        assert!(!controller(OperatingMode::ChargeSustaining).reads_engine_window(&running, 0.2, 30.0, braking));
    }

    /// Regression: below the engine's minimum speed the engine stayed off
    /// even where the motor could not meet the request, so a car whose bus
    /// was spent (the battery at SOC_min, the ultracapacitor at its floor)
    /// could never move off, and a forward run stood still for the whole
    /// cycle. Now such a request starts the engine at any speed, at once;
    /// a request the motor meets leaves it off, and EV mode before it
    /// sustains never runs it.
    #[test]
    fn regression_a_request_the_motor_cannot_meet_starts_the_engine_from_rest() {
        let still =
            |request_n, motor_drive_n| HybridObservation { speed_mps: 0.0, motor_drive_n, ..observe(request_n, 0.3) };
        let off = HybridState::default();
        let (command, next) = controller(OperatingMode::Blend).tick(off, 0.01, &still(3000.0, 0.0));
        assert!(command.engine_on && command.started && next.engine_on, "{command:?}");
        assert!(command.engine_n > 0.0, "{command:?}");
        let (command, _) = controller(OperatingMode::Blend).tick(off, 0.01, &still(3000.0, 5000.0));
        assert!(!command.engine_on, "{command:?}");
        let depleting = HybridObservation { battery_soc: 0.8, ..still(3000.0, 0.0) };
        let (command, _) = controller(OperatingMode::Ev).tick(off, 0.01, &depleting);
        assert!(!command.engine_on, "{command:?}");
    }
}
