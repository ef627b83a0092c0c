//! `phevsim bench`: the standard runs timed in-process, so that users can
//! check their own machine. Each run is the whole of `study::drive` (the
//! vehicle built from its spec, the run, its metrics), as `phevsim drive`
//! does it; nothing is written. The criterion benches
//! (`cargo bench -p phevsim`) time the kernels more finely.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context, Result};
use phevsim::chassis::VehicleModel;
use phevsim::config::vehicle::{HybridMode, VehicleSpec};
use phevsim::cycle;
use phevsim::study::{drive_with_fixed_step, RunMode};
use serde_json::json;

const FORWARD_ERS: RunMode = RunMode::Forward(VehicleModel::Ers);
/// The fixed-step mode's step: the control period.
const FIXED_STEP_S: Option<f64> = Some(0.01);

/// (name, vehicle, hybrid mode, cycle, run, fixed step).
pub type StandardRun = (&'static str, &'static str, Option<HybridMode>, &'static str, RunMode, Option<f64>);

const BLEND: Option<HybridMode> = Some(HybridMode::Blend);

const RUNS: [StandardRun; 6] = [
    ("backward-udds-pacifica-stock", "pacifica-stock", None, "udds", RunMode::Backward, None),
    ("backward-udds-pacifica-phev-blend", "pacifica-phev", BLEND, "udds", RunMode::Backward, None),
    ("forward-ers-udds-pacifica-stock", "pacifica-stock", None, "udds", FORWARD_ERS, None),
    ("forward-ers-udds-pacifica-phev-blend", "pacifica-phev", BLEND, "udds", FORWARD_ERS, None),
    ("forward-ers-rk4-10ms-udds-pacifica-stock", "pacifica-stock", None, "udds", FORWARD_ERS, FIXED_STEP_S),
    ("forward-ers-rk4-10ms-udds-pacifica-phev-blend", "pacifica-phev", BLEND, "udds", FORWARD_ERS, FIXED_STEP_S),
];

/// One run's timings, s.
struct Timing {
    name: &'static str,
    median_s: f64,
    min_s: f64,
    max_s: f64,
    realtime_factor: f64,
}

/// The standard runs' names, in the order they are timed.
pub fn names() -> Vec<&'static str> {
    RUNS.iter().map(|run| run.0).collect()
}

/// The standard runs whose name contains `only` (all of them without it).
pub fn selected(only: Option<&str>) -> Vec<StandardRun> {
    RUNS.into_iter().filter(|run| only.is_none_or(|text| run.0.contains(text))).collect()
}

/// Times each of `selected` `runs` times after one untimed warm-up.
pub fn bench(selected: &[StandardRun], runs: usize, json_format: bool) -> Result<String> {
    let mut timings = Vec::with_capacity(selected.len());
    for &(name, vehicle, hybrid_mode, cycle_name, mode, fixed_step_s) in selected {
        let mut spec = VehicleSpec::resolve(vehicle)?;
        if let Some(hybrid_mode) = hybrid_mode {
            spec = spec.with_hybrid_mode(hybrid_mode);
        }
        let drive_cycle = cycle::builtin(cycle_name).context("a built-in cycle")??;
        drive_with_fixed_step(&spec, &drive_cycle, mode, fixed_step_s, None)?;
        let mut seconds: Vec<f64> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                drive_with_fixed_step(&spec, &drive_cycle, mode, fixed_step_s, None)
                    .map(|_| start.elapsed().as_secs_f64())
            })
            .collect::<phevsim::Result<_>>()?;
        seconds.sort_by(f64::total_cmp);
        let middle = seconds.len() / 2;
        let median_s = if seconds.len().is_multiple_of(2) {
            0.5 * (seconds[middle - 1] + seconds[middle])
        } else {
            seconds[middle]
        };
        timings.push(Timing {
            name,
            median_s,
            min_s: seconds[0],
            max_s: seconds[seconds.len() - 1],
            realtime_factor: drive_cycle.duration_s() / median_s,
        });
    }
    if json_format {
        let rows: Vec<serde_json::Value> = timings
            .iter()
            .map(|t| {
                json!({"name": t.name, "median_s": t.median_s, "min_s": t.min_s, "max_s": t.max_s,
                       "realtime_factor": t.realtime_factor})
            })
            .collect();
        return Ok(format!("{}\n", serde_json::to_string_pretty(&rows)?));
    }
    let mut text = format!("{runs} runs each, after one warm-up (study::drive: spec to metrics)\n");
    let _ = writeln!(text, "{:<46} {:>12} {:>12} {:>12} {:>14}", "run", "median", "min", "max", "× real time");
    for t in &timings {
        let _ = writeln!(
            text,
            "{:<46} {:>12} {:>12} {:>12} {:>14.0}",
            t.name,
            duration(t.median_s),
            duration(t.min_s),
            duration(t.max_s),
            t.realtime_factor
        );
    }
    Ok(text)
}

/// A time in the unit that suits it.
fn duration(seconds: f64) -> String {
    if seconds >= 1.0 {
        format!("{seconds:.3} s")
    } else if seconds >= 1e-3 {
        format!("{:.3} ms", seconds * 1e3)
    } else {
        format!("{:.1} µs", seconds * 1e6)
    }
}
