//! The peaking-power-source control's response to a step of load (thesis
//! section 6.3.2, Fig. 6.16): the bus alone, with the motor's demand held at
//! `load_power_w` for `duration_s` at `speed_mps` from `[initial]`'s SOCs,
//! once under the Table 6.1 rule table and once battery first. Reported per
//! strategy: the battery's and the ultracapacitor's share of the load at the
//! step and at its end, and the ultracapacitor's SOC at the end.

use std::path::Path;

use super::common::{write_figure, FigureKind, Outcome};
use crate::config::scenario::Scenario;
use crate::config::vehicle::VehicleSpec;
use crate::control::pps::{PpsObservation, PpsStrategy};
use crate::electric::BusAccounts;
use crate::error::{Error, Result};
use crate::plot::{Panel, Series};
use crate::results::Metrics;
use crate::vehicle::build;

const STRATEGIES: [(PpsStrategy, &str); 2] =
    [(PpsStrategy::RuleTable, "rule_table"), (PpsStrategy::BatteryFirst, "battery_first")];
const PER_STRATEGY: [&str; 5] = [
    "initial_battery_share_{}_fraction",
    "initial_ultracapacitor_share_{}_fraction",
    "final_battery_share_{}_fraction",
    "final_ultracapacitor_share_{}_fraction",
    "final_ultracapacitor_soc_{}",
];
/// The tick of the step's integration, s.
const STEP_S: f64 = 0.01;

/// The metrics of the pps-step analysis.
pub(super) fn metrics() -> Vec<String> {
    STRATEGIES
        .iter()
        .flat_map(|(_, suffix)| PER_STRATEGY.iter().map(move |pattern| pattern.replace("{}", suffix)))
        .collect()
}

/// The step.
pub(super) struct Step {
    pub speed_mps: f64,
    pub load_power_w: f64,
    pub duration_s: f64,
}

pub(super) fn run(scenario: &Scenario, spec: &VehicleSpec, step: &Step, out_dir: &Path) -> Result<Outcome> {
    let bus = build::bus(spec)?.filter(|bus| bus.peaking.is_some()).ok_or_else(|| {
        Error::invalid(
            "ultracapacitor",
            format!("vehicle {}", spec.name),
            "pps-step needs a battery and an ultracapacitor",
        )
    })?;
    let charge = super::common::initial_charge(scenario, &bus);
    let ticks = (step.duration_s / STEP_S).round() as usize;
    let time: Vec<f64> = (0..ticks).map(|tick| tick as f64 * STEP_S).collect();
    let mut metrics: Metrics = Vec::new();
    let mut traces = Vec::new();
    for (strategy, suffix) in STRATEGIES {
        let pps = crate::control::pps::PpsController { strategy, ..build::pps_controller(spec, &bus) };
        let mut state = charge.state(&bus)?;
        let mut accounts = BusAccounts::default();
        let mut levels = None;
        let (mut battery_a, mut ultracapacitor_a, mut shares) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..ticks {
            let observation = PpsObservation {
                speed_mps: step.speed_mps,
                battery_soc: state.battery.soc,
                ultracapacitor_soc: state.ultracapacitor_soc(&bus),
                demand_w: step.load_power_w,
            };
            let physical = bus.limits(&state, STEP_S);
            let now = pps.levels(levels, &observation);
            let (plan, flow, next) = pps.tick(&bus, (&state, &physical), now, &observation, STEP_S);
            levels = Some(next);
            shares.push((plan.battery_w / step.load_power_w, plan.ultracapacitor_w / step.load_power_w));
            battery_a.push(flow.battery_current_a);
            ultracapacitor_a.push(flow.ultracapacitor_current_a);
            state = bus.advance(&state, &flow, STEP_S, &mut accounts);
        }
        let (first, last) = (shares.first().copied().unwrap_or_default(), shares.last().copied().unwrap_or_default());
        metrics.extend([
            (format!("initial_battery_share_{suffix}_fraction"), first.0),
            (format!("initial_ultracapacitor_share_{suffix}_fraction"), first.1),
            (format!("final_battery_share_{suffix}_fraction"), last.0),
            (format!("final_ultracapacitor_share_{suffix}_fraction"), last.1),
            (format!("final_ultracapacitor_soc_{suffix}"), state.ultracapacitor_soc(&bus)),
        ]);
        traces.push((suffix, battery_a, ultracapacitor_a));
    }
    let mut figures = Vec::new();
    if scenario.spec.outputs.figures {
        let labels: Vec<(String, String)> = traces
            .iter()
            .map(|(suffix, _, _)| (format!("battery, {suffix}"), format!("ultracapacitor, {suffix}")))
            .collect();
        let panels: Vec<Panel<'_>> = traces
            .iter()
            .zip(&labels)
            .map(|((_, battery, ultracapacitor), (battery_label, ultracapacitor_label))| Panel {
                y_label: "current (A)",
                series: vec![
                    Series { label: battery_label, x: &time, y: battery },
                    Series { label: ultracapacitor_label, x: &time, y: ultracapacitor },
                ],
            })
            .collect();
        figures.extend(write_figure(scenario, out_dir, "", &scenario.spec.title, FigureKind::TimeSeries(&panels))?);
    }
    Ok((metrics, None, figures))
}
