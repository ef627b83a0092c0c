//! The peaking-power-source (PPS) controller (thesis section 6.3): it
//! shares the motor's demand on the bus between the battery and the
//! ultracapacitor behind its DC/DC converter. A pure tick:
//! [`PpsController::levels`] updates the HIGH/LOW state from the SOCs and
//! the speed, then [`PpsController::limits`] and [`PpsController::plan`]
//! share the demand within what each source can give and take now
//! (electric::BusLimits).
//!
//! - **The desired ultracapacitor SOC** is eq. 6.14,
//!   SOC_des = 1 − v·(1 − SOC_min)/v_max: full at rest for the next
//!   launch, down to SOC_min at v_max so that braking from there can fill
//!   it. The ultracapacitor is HIGH at or above it, LOW below.
//! - **The battery** is HIGH at or above `battery_soc_high`, LOW below.
//! - **Hysteresis** (D47): a source turns HIGH at its threshold and LOW
//!   only `level_hysteresis` below it, so that a source sitting at its
//!   threshold does not switch rows every tick. The levels are the
//!   controller's explicit state ([`PpsLevels`]).
//! - **Table 6.1** gives each source's share of the load current (m, n for
//!   the rows that share). A source short of its share leaves the rest to
//!   the other (the table is silent; D47). The row "both HIGH,
//!   regenerating" gives both 0: the bus accepts nothing, so the motor does
//!   not regenerate and the friction brakes take the stop ([`PpsController::limits`]).
//! - **Recharging** (section 6.3.2): with the ultracapacitor LOW and the
//!   battery HIGH, the battery also sends up to `max_recharge_current_a`
//!   to the ultracapacitor, within what both can give and take.
//! - **The section 8.2 option**: at or above `transfer_min_speed_mps`, with
//!   the ultracapacitor above its desired SOC, it sends its surplus to the
//!   battery at the same current, so that braking from speed finds room.
//! - **Battery first** is the thesis's "optimal" strategy of section 6.3.3
//!   (D27): the battery up to its limits, the ultracapacitor the rest.
//! - **Low pass** (not the thesis's; D51): the battery gives the demand
//!   through a first-order filter of time constant τ, the ultracapacitor
//!   the rest, the battery taking over what the ultracapacitor cannot
//!   give or take; with the ultracapacitor LOW the battery also recharges
//!   it, and above eq. 6.14's SOC by more than the hysteresis the
//!   ultracapacitor sends its surplus to the battery. The filter's output is the controller's state
//!   ([`PpsLevels::battery_reference_w`]), advanced after each tick's
//!   demand by [`PpsController::advance`].
//!
//! Signs: bus-side powers, positive out of a source into the bus; the
//! demand is positive when the motor draws. Bus-side shares of current
//! are shares of power, since both meet at the bus voltage.

use crate::electric::{BusFlow, BusLimits, BusParams, BusState};

/// Which rule shares the demand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PpsStrategy {
    RuleTable,
    BatteryFirst,
    LowPass,
}

/// The controller's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PpsController {
    pub strategy: PpsStrategy,
    /// m and n of Table 6.1.
    pub battery_share: f64,
    pub ultracapacitor_share: f64,
    /// v_max of eq. 6.14, m/s.
    pub full_regeneration_speed_mps: f64,
    /// SOC_min of eq. 6.14 (the ultracapacitor's V/V_max floor).
    pub ultracapacitor_soc_min: f64,
    pub battery_soc_high: f64,
    /// How far below its threshold a HIGH source must fall to be LOW, SOC.
    pub level_hysteresis: f64,
    /// The largest recharge or transfer power between the sources, W (the
    /// current limit at the bus voltage).
    pub max_transfer_power_w: f64,
    /// The section 8.2 transfer from the ultracapacitor to the battery
    /// happens at or above this speed, m/s (∞: never).
    pub transfer_min_speed_mps: f64,
    /// τ of the low-pass strategy's filter, s.
    pub low_pass_time_constant_s: f64,
}

/// What the controller reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PpsObservation {
    pub speed_mps: f64,
    pub battery_soc: f64,
    /// V/V_max.
    pub ultracapacitor_soc: f64,
    /// The motor's demand at the bus, W.
    pub demand_w: f64,
}

/// The controller's state: Table 6.1's HIGH (true) or LOW of each source,
/// and the low-pass strategy's filtered demand.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PpsLevels {
    pub battery_high: bool,
    pub ultracapacitor_high: bool,
    /// The low-pass filter's output: the battery's reference, W.
    pub battery_reference_w: f64,
}

/// The bus-side powers each source gives (negative: takes), W, and what
/// neither may take (the resistor bank's) or give (unmet).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PowerPlan {
    pub battery_w: f64,
    pub ultracapacitor_w: f64,
    pub resistor_w: f64,
    pub unmet_w: f64,
}

impl PpsController {
    /// Eq. 6.14, clamped to [SOC_min, 1].
    pub fn desired_ultracapacitor_soc(&self, speed_mps: f64) -> f64 {
        let floor = self.ultracapacitor_soc_min;
        (1.0 - speed_mps.max(0.0) * (1.0 - floor) / self.full_regeneration_speed_mps).clamp(floor, 1.0)
    }

    /// Whether the strategy reads the levels: battery-first shares a demand
    /// by its sign alone, and neither its limits, its plan nor its advance
    /// reads them (proptest `battery_first_reads_no_level`).
    pub fn reads_levels(&self) -> bool {
        self.strategy != PpsStrategy::BatteryFirst
    }

    /// This tick's levels from the last (`None` at the start: no
    /// hysteresis yet); for a strategy that does not read them, the
    /// default, not worked out (eq. 6.14's division each interval of a
    /// backward run).
    pub fn levels(&self, previous: Option<PpsLevels>, observation: &PpsObservation) -> PpsLevels {
        if !self.reads_levels() {
            return PpsLevels::default();
        }
        let level = |was_high: Option<bool>, soc: f64, threshold: f64| match was_high {
            Some(true) => soc >= threshold - self.level_hysteresis,
            _ => soc >= threshold,
        };
        let desired = self.desired_ultracapacitor_soc(observation.speed_mps);
        PpsLevels {
            battery_reference_w: previous.map_or(0.0, |p| p.battery_reference_w),
            battery_high: level(previous.map(|p| p.battery_high), observation.battery_soc, self.battery_soc_high),
            ultracapacitor_high: level(
                previous.map(|p| p.ultracapacitor_high),
                observation.ultracapacitor_soc,
                desired,
            ),
        }
    }

    /// What the bus gives and takes under this strategy: Table 6.1's
    /// "both HIGH, regenerating" row accepts nothing.
    pub fn limits(&self, physical: &BusLimits, levels: PpsLevels) -> BusLimits {
        match (self.strategy, levels.battery_high && levels.ultracapacitor_high) {
            (PpsStrategy::RuleTable, true) => {
                BusLimits { battery_charge_w: 0.0, ultracapacitor_charge_w: 0.0, ..*physical }
            }
            _ => *physical,
        }
    }

    /// The shares (battery, ultracapacitor) of the demand, by Table 6.1.
    fn table_shares(&self, battery_high: bool, ultracapacitor_high: bool, driving: bool) -> (f64, f64) {
        let (m, n) = (self.battery_share, self.ultracapacitor_share);
        match (battery_high, ultracapacitor_high, driving) {
            (true, true, true) | (false, false, true) => (m, n),
            (true, true, false) => (0.0, 0.0),
            (true, false, true) => (1.0, 0.0),
            (true, false, false) | (false, false, false) => (0.0, 1.0),
            (false, true, true) => (0.0, 1.0),
            (false, true, false) => (1.0, 0.0),
        }
    }

    /// The state after a tick whose demand at the bus was `demand_w`: the
    /// low-pass filter advanced exactly over `period_s` (a demand held
    /// over the tick).
    pub fn advance(&self, levels: PpsLevels, demand_w: f64, period_s: f64) -> PpsLevels {
        if self.strategy != PpsStrategy::LowPass {
            return levels;
        }
        let blend = 1.0 - crate::lag::decay(period_s, self.low_pass_time_constant_s);
        PpsLevels {
            battery_reference_w: levels.battery_reference_w + blend * (demand_w - levels.battery_reference_w),
            ..levels
        }
    }

    /// One tick on `bus` at `state`: the plan for `observation`'s demand
    /// within the sources' `physical` limits, the currents and losses it
    /// gives over `interval_s`, and the controller's next state.
    /// Returns (plan, flow, next state).
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn tick(
        &self,
        bus: &BusParams,
        (state, physical): (&BusState, &BusLimits),
        levels: PpsLevels,
        observation: &PpsObservation,
        interval_s: f64,
    ) -> (PowerPlan, BusFlow, PpsLevels) {
        let demand = observation.demand_w;
        let plan = self.plan(physical, levels, observation);
        let flow = bus.flow(
            (state, physical),
            demand,
            plan.battery_w,
            plan.ultracapacitor_w,
            (plan.resistor_w, plan.unmet_w),
            interval_s,
        );
        (plan, flow, self.advance(levels, demand, interval_s))
    }

    /// The low-pass strategy's plan: the battery at its reference (plus
    /// the recharge while the ultracapacitor is LOW), the ultracapacitor
    /// the rest, the battery taking what the ultracapacitor cannot.
    fn low_pass_plan(&self, limits: &BusLimits, levels: PpsLevels, observation: &PpsObservation) -> PowerPlan {
        let demand_w = observation.demand_w;
        // Toward eq. 6.14's SOC: recharged while LOW, and above it by more
        // than the hysteresis its surplus goes to the battery (section 8.2).
        let desired = self.desired_ultracapacitor_soc(observation.speed_mps);
        let recharge = if !levels.ultracapacitor_high {
            self.max_transfer_power_w
        } else if observation.ultracapacitor_soc > desired + self.level_hysteresis {
            -self.max_transfer_power_w
        } else {
            0.0
        };
        // The correction never works the battery harder than the larger of
        // the filtered demand and the transfer power.
        let reference = levels.battery_reference_w;
        let bound = reference.abs().max(self.max_transfer_power_w);
        let battery =
            (reference + recharge).clamp(-bound, bound).clamp(-limits.battery_charge_w, limits.battery_discharge_w);
        let ultracapacitor =
            (demand_w - battery).clamp(-limits.ultracapacitor_charge_w, limits.ultracapacitor_discharge_w);
        let battery = (demand_w - ultracapacitor).clamp(-limits.battery_charge_w, limits.battery_discharge_w);
        let rest = demand_w - battery - ultracapacitor;
        PowerPlan {
            battery_w: battery,
            ultracapacitor_w: ultracapacitor,
            resistor_w: (-rest).max(0.0),
            unmet_w: rest.max(0.0),
        }
    }

    /// Shares the demand within the sources' physical `limits` (the motor
    /// was held to [`Self::limits`], so a regenerating demand in Table
    /// 6.1's "both HIGH" row does not arise but is burnt if it does).
    // Called each interval of a backward run: a call there spills the
    // loop's live floats to the stack (docs/PERFORMANCE.md).
    #[inline(always)]
    pub fn plan(&self, limits: &BusLimits, levels: PpsLevels, observation: &PpsObservation) -> PowerPlan {
        let demand = observation.demand_w;
        if self.strategy == PpsStrategy::LowPass {
            return self.low_pass_plan(limits, levels, observation);
        }
        let PpsLevels { battery_high, ultracapacitor_high, .. } = levels;
        let (battery_share, ultracapacitor_share) = match self.strategy {
            PpsStrategy::BatteryFirst => {
                if demand >= 0.0 {
                    (1.0, 0.0)
                } else {
                    (0.0, 1.0)
                }
            }
            PpsStrategy::RuleTable | PpsStrategy::LowPass => {
                self.table_shares(battery_high, ultracapacitor_high, demand >= 0.0)
            }
        };
        let mut plan = if demand >= 0.0 {
            let wanted_battery = battery_share * demand;
            let battery = wanted_battery.min(limits.battery_discharge_w);
            let ultracapacitor = (demand - battery).min(limits.ultracapacitor_discharge_w);
            // The ultracapacitor's shortfall falls back on the battery.
            let battery = (demand - ultracapacitor).min(limits.battery_discharge_w).max(battery);
            PowerPlan {
                battery_w: battery,
                ultracapacitor_w: ultracapacitor,
                unmet_w: (demand - battery - ultracapacitor).max(0.0),
                ..PowerPlan::default()
            }
        } else if battery_share + ultracapacitor_share == 0.0 {
            // Table 6.1's "both HIGH, regenerating": neither takes it.
            PowerPlan { resistor_w: -demand, ..PowerPlan::default() }
        } else {
            let accepted = -demand;
            let wanted_ultracapacitor = ultracapacitor_share * accepted;
            let ultracapacitor = wanted_ultracapacitor.min(limits.ultracapacitor_charge_w);
            let battery = (accepted - ultracapacitor).min(limits.battery_charge_w);
            let ultracapacitor = (accepted - battery).min(limits.ultracapacitor_charge_w).max(ultracapacitor);
            PowerPlan {
                battery_w: -battery,
                ultracapacitor_w: -ultracapacitor,
                resistor_w: (accepted - battery - ultracapacitor).max(0.0),
                ..PowerPlan::default()
            }
        };
        if self.strategy == PpsStrategy::RuleTable {
            self.transfer(&mut plan, limits, observation, battery_high, ultracapacitor_high);
        }
        plan
    }

    /// Recharging (battery → ultracapacitor) or the section 8.2 transfer
    /// (ultracapacitor → battery), within what the plan leaves of the limits.
    fn transfer(
        &self,
        plan: &mut PowerPlan,
        limits: &BusLimits,
        observation: &PpsObservation,
        battery_high: bool,
        ultracapacitor_high: bool,
    ) {
        let most = self.max_transfer_power_w;
        if battery_high && !ultracapacitor_high {
            let battery_room = (limits.battery_discharge_w - plan.battery_w).max(0.0);
            let ultracapacitor_room = (limits.ultracapacitor_charge_w + plan.ultracapacitor_w).max(0.0);
            let power = most.min(battery_room).min(ultracapacitor_room);
            plan.battery_w += power;
            plan.ultracapacitor_w -= power;
        } else if ultracapacitor_high
            && observation.speed_mps >= self.transfer_min_speed_mps
            && observation.ultracapacitor_soc > self.desired_ultracapacitor_soc(observation.speed_mps)
        {
            let ultracapacitor_room = (limits.ultracapacitor_discharge_w - plan.ultracapacitor_w).max(0.0);
            let battery_room = (limits.battery_charge_w + plan.battery_w).max(0.0);
            let power = most.min(ultracapacitor_room).min(battery_room);
            plan.ultracapacitor_w += power;
            plan.battery_w -= power;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn controller(strategy: PpsStrategy) -> PpsController {
        PpsController {
            strategy,
            battery_share: 0.3,
            ultracapacitor_share: 0.7,
            full_regeneration_speed_mps: 35.0,
            ultracapacitor_soc_min: 0.6,
            battery_soc_high: 0.5,
            level_hysteresis: 0.02,
            max_transfer_power_w: 0.0,
            transfer_min_speed_mps: f64::INFINITY,
            low_pass_time_constant_s: f64::INFINITY,
        }
    }

    const OPEN: BusLimits = BusLimits {
        battery_discharge_w: 1.0e6,
        battery_charge_w: 1.0e6,
        ultracapacitor_discharge_w: 1.0e6,
        ultracapacitor_charge_w: 1.0e6,
        // No flow is found from these: the circuit is not read.
        battery_circuit: crate::electric::PackCircuit {
            open_circuit_voltage_v: 0.0,
            discharge_resistance_ohm: 0.0,
            charge_resistance_ohm: 0.0,
        },
    };

    fn observe(battery_soc: f64, ultracapacitor_soc: f64, demand_w: f64) -> PpsObservation {
        // At rest the desired ultracapacitor SOC is 1: only 1.0 is HIGH.
        PpsObservation { speed_mps: 0.0, battery_soc, ultracapacitor_soc, demand_w }
    }

    #[test]
    fn eq_6_14_the_desired_soc_falls_linearly_to_soc_min_at_v_max() {
        let pps = controller(PpsStrategy::RuleTable);
        assert_relative_eq!(pps.desired_ultracapacitor_soc(0.0), 1.0);
        assert_relative_eq!(pps.desired_ultracapacitor_soc(17.5), 0.8, max_relative = 1e-12);
        assert_relative_eq!(pps.desired_ultracapacitor_soc(35.0), 0.6, max_relative = 1e-12);
        assert_relative_eq!(pps.desired_ultracapacitor_soc(50.0), 0.6, max_relative = 1e-12);
    }

    #[test]
    fn every_row_of_table_6_1() {
        let pps = controller(PpsStrategy::RuleTable);
        // (battery SOC, ultracapacitor SOC, load) → (battery, ultracapacitor) share of the load.
        let rows = [
            ((0.8, 1.0, 10_000.0), (0.3, 0.7)),
            ((0.8, 0.9, 10_000.0), (1.0, 0.0)),
            ((0.8, 0.9, -10_000.0), (0.0, 1.0)),
            ((0.3, 1.0, 10_000.0), (0.0, 1.0)),
            ((0.3, 1.0, -10_000.0), (1.0, 0.0)),
            ((0.3, 0.9, 10_000.0), (0.3, 0.7)),
            ((0.3, 0.9, -10_000.0), (0.0, 1.0)),
        ];
        for ((battery_soc, ultracapacitor_soc, load), (battery, ultracapacitor)) in rows {
            let observation = observe(battery_soc, ultracapacitor_soc, load);
            let plan = pps.plan(&OPEN, pps.levels(None, &observation), &observation);
            assert_relative_eq!(plan.battery_w, battery * load, epsilon = 1e-9);
            assert_relative_eq!(plan.ultracapacitor_w, ultracapacitor * load, epsilon = 1e-9);
        }
        // Both HIGH and regenerating: the bus accepts nothing.
        let both_high = observe(0.8, 1.0, -10_000.0);
        let levels = pps.levels(None, &both_high);
        assert_eq!(pps.limits(&OPEN, levels).charge_w(), 0.0);
        let plan = pps.plan(&OPEN, levels, &both_high);
        assert_eq!((plan.battery_w, plan.ultracapacitor_w, plan.resistor_w), (0.0, 0.0, 10_000.0));
    }

    #[test]
    fn a_source_short_of_its_share_leaves_the_rest_to_the_other() {
        let pps = controller(PpsStrategy::RuleTable);
        let tight = BusLimits { ultracapacitor_discharge_w: 2000.0, ..OPEN };
        let step = observe(0.8, 1.0, 10_000.0);
        let plan = pps.plan(&tight, pps.levels(None, &step), &step);
        assert_relative_eq!(plan.ultracapacitor_w, 2000.0);
        assert_relative_eq!(plan.battery_w, 8000.0);
        assert_eq!(plan.unmet_w, 0.0);
    }

    #[test]
    fn a_low_ultracapacitor_is_recharged_from_a_high_battery_and_a_full_one_feeds_it_back_at_speed() {
        let pps = PpsController {
            max_transfer_power_w: 3000.0,
            transfer_min_speed_mps: 20.0,
            ..controller(PpsStrategy::RuleTable)
        };
        let low = observe(0.8, 0.7, 1000.0);
        let plan = pps.plan(&OPEN, pps.levels(None, &low), &low);
        assert_relative_eq!(plan.battery_w, 4000.0);
        assert_relative_eq!(plan.ultracapacitor_w, -3000.0);
        // At 30 m/s the desired SOC is 0.657; at 0.9 the surplus goes to the battery.
        let fast = PpsObservation { speed_mps: 30.0, battery_soc: 0.8, ultracapacitor_soc: 0.9, demand_w: 0.0 };
        let plan = pps.plan(&OPEN, pps.levels(None, &fast), &fast);
        assert_relative_eq!(plan.ultracapacitor_w, 3000.0);
        assert_relative_eq!(plan.battery_w, -3000.0);
        // Battery first never transfers.
        let first = PpsController { strategy: PpsStrategy::BatteryFirst, ..pps };
        let plan = first.plan(&OPEN, first.levels(None, &low), &low);
        assert_eq!((plan.battery_w, plan.ultracapacitor_w), (1000.0, 0.0));
    }

    #[test]
    fn a_source_at_its_threshold_does_not_switch_rows_every_tick() {
        // Regression: without hysteresis the ultracapacitor at its desired
        // SOC flipped between HIGH and LOW every 10 ms tick (Fig. 6.16).
        let pps = controller(PpsStrategy::RuleTable);
        let at =
            |soc: f64| PpsObservation { speed_mps: 17.5, battery_soc: 0.8, ultracapacitor_soc: soc, demand_w: 1000.0 };
        let high = pps.levels(None, &at(0.80));
        assert!(high.ultracapacitor_high);
        // Just below the desired 0.8 it stays HIGH, until 0.02 below.
        assert!(pps.levels(Some(high), &at(0.79)).ultracapacitor_high);
        let low = pps.levels(Some(high), &at(0.779));
        assert!(!low.ultracapacitor_high);
        // LOW, it turns HIGH again only at the threshold itself.
        assert!(!pps.levels(Some(low), &at(0.799)).ultracapacitor_high);
        assert!(pps.levels(Some(low), &at(0.80)).ultracapacitor_high);
    }

    #[test]
    fn the_low_pass_filter_follows_a_step_of_demand_with_its_time_constant() {
        let pps = PpsController { low_pass_time_constant_s: 20.0, ..controller(PpsStrategy::LowPass) };
        let mut state = PpsLevels::default();
        // 20 s of a 10 kW step in 10 ms ticks: 1 − e^(−1) of the way.
        for _ in 0..2000 {
            state = pps.advance(state, 10_000.0, 0.01);
        }
        assert_relative_eq!(state.battery_reference_w, 10_000.0 * (1.0 - (-1.0_f64).exp()), max_relative = 1e-9);
        // The other strategies keep no filter.
        let first = controller(PpsStrategy::BatteryFirst);
        assert_eq!(first.advance(PpsLevels::default(), 10_000.0, 1.0).battery_reference_w, 0.0);
    }

    #[test]
    fn low_pass_the_battery_gives_its_reference_and_the_ultracapacitor_the_rest() {
        let pps = PpsController {
            low_pass_time_constant_s: 20.0,
            max_transfer_power_w: 3000.0,
            ..controller(PpsStrategy::LowPass)
        };
        // At rest the desired SOC is 1: at 1.0 the ultracapacitor is HIGH
        // and not above it, so no correction.
        let observation = observe(0.8, 1.0, 30_000.0);
        let levels = PpsLevels { battery_reference_w: 8000.0, ..pps.levels(None, &observation) };
        let plan = pps.plan(&OPEN, levels, &observation);
        assert_eq!((plan.battery_w, plan.ultracapacitor_w, plan.unmet_w), (8000.0, 22_000.0, 0.0));
        // An ultracapacitor that can give only 10 kW leaves the rest to the battery.
        let weak = BusLimits { ultracapacitor_discharge_w: 10_000.0, ..OPEN };
        let plan = pps.plan(&weak, levels, &observation);
        assert_eq!((plan.battery_w, plan.ultracapacitor_w), (20_000.0, 10_000.0));
        // Regenerating into a full ultracapacitor: the battery takes it.
        let braking = observe(0.8, 1.0, -20_000.0);
        let full = BusLimits { ultracapacitor_charge_w: 0.0, ..OPEN };
        let plan = pps.plan(&full, PpsLevels { battery_reference_w: 0.0, ..levels }, &braking);
        assert_eq!((plan.battery_w, plan.ultracapacitor_w, plan.resistor_w), (-20_000.0, 0.0, 0.0));
    }

    #[test]
    fn low_pass_the_soc_correction_never_works_the_battery_harder_than_its_reference() {
        let pps = PpsController {
            low_pass_time_constant_s: 20.0,
            max_transfer_power_w: 3000.0,
            ..controller(PpsStrategy::LowPass)
        };
        // LOW at rest: the battery recharges it, by the transfer power at
        // light load ...
        let light = observe(0.8, 0.7, 500.0);
        let levels = PpsLevels { battery_reference_w: 500.0, ..pps.levels(None, &light) };
        assert_relative_eq!(pps.plan(&OPEN, levels, &light).battery_w, 3000.0);
        // ... and not at all beyond its reference when that is larger.
        let heavy = observe(0.8, 0.7, 20_000.0);
        let levels = PpsLevels { battery_reference_w: 10_000.0, ..pps.levels(None, &heavy) };
        assert_relative_eq!(pps.plan(&OPEN, levels, &heavy).battery_w, 10_000.0);
        // Above the desired SOC by more than the hysteresis (at 30 m/s it
        // is 0.657), the surplus goes to the battery: it gives less.
        let fast = PpsObservation { speed_mps: 30.0, battery_soc: 0.8, ultracapacitor_soc: 0.9, demand_w: 10_000.0 };
        let levels = PpsLevels { battery_reference_w: 10_000.0, ..pps.levels(None, &fast) };
        let plan = pps.plan(&OPEN, levels, &fast);
        assert_eq!((plan.battery_w, plan.ultracapacitor_w), (7000.0, 3000.0));
    }

    proptest::proptest! {
        /// Battery-first's limits, plan and advance are the same whatever
        /// the levels, which is why `levels` leaves them at the default
        /// for it; every other strategy reads them.
        #[test]
        fn battery_first_reads_no_level(
            highs in proptest::array::uniform4(proptest::bool::ANY),
            references in proptest::array::uniform2(-5.0e4..5.0e4f64),
            limits in proptest::array::uniform4(0.0..8.0e4f64),
            demand_w in -1.0e5..1.0e5f64,
            speed_mps in 0.0..40.0f64,
            socs in proptest::array::uniform2(0.0..1.0f64),
        ) {
            let pps = PpsController {
                max_transfer_power_w: 3000.0,
                transfer_min_speed_mps: 5.0,
                ..controller(PpsStrategy::BatteryFirst)
            };
            let physical = BusLimits {
                battery_discharge_w: limits[0],
                battery_charge_w: limits[1],
                ultracapacitor_discharge_w: limits[2],
                ultracapacitor_charge_w: limits[3],
                ..OPEN
            };
            let observation = PpsObservation { speed_mps, battery_soc: socs[0], ultracapacitor_soc: socs[1], demand_w };
            let levels = |high: &[bool], battery_reference_w: f64| PpsLevels {
                battery_high: high[0],
                ultracapacitor_high: high[1],
                battery_reference_w,
            };
            let (one, other) = (levels(&highs[..2], references[0]), levels(&highs[2..], references[1]));
            proptest::prop_assert!(!pps.reads_levels());
            proptest::prop_assert_eq!(pps.limits(&physical, one), pps.limits(&physical, other));
            let plan = |levels| pps.plan(&pps.limits(&physical, levels), levels, &observation);
            proptest::prop_assert_eq!(plan(one), plan(other));
            proptest::prop_assert_eq!(pps.advance(one, demand_w, 0.1), one);
            proptest::prop_assert_eq!(pps.levels(Some(one), &observation), PpsLevels::default());
            for strategy in [PpsStrategy::RuleTable, PpsStrategy::LowPass] {
                proptest::prop_assert!(controller(strategy).reads_levels());
            }
        }
    }
}
