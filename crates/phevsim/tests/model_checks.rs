//! Every model check of chapter 3 (scenarios/checks/ and figure-3.2) runs
//! and passes its analytic tolerance.

use std::path::Path;

use phevsim::config::scenario::Scenario;
use phevsim::study::run_scenario;

fn scenario_paths() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut paths: Vec<_> = std::fs::read_dir(root.join("checks"))
        .expect("scenarios/checks")
        .map(|entry| entry.expect("entry").path())
        .collect();
    paths.push(root.join("thesis/figure-3.2.toml"));
    paths.sort();
    paths
}

#[test]
fn every_model_check_meets_its_tolerance() {
    let out = tempfile::tempdir().expect("temp dir");
    let mut checked = 0;
    for path in scenario_paths() {
        let scenario = Scenario::load(&path).expect("valid scenario");
        let run_dir = out.path().join(scenario.stem());
        std::fs::create_dir_all(&run_dir).expect("run dir");
        let outcome = run_scenario(&scenario, &run_dir).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
        for row in outcome.rows.iter().filter(|row| row.pass.is_some()) {
            checked += 1;
            assert_eq!(
                row.pass,
                Some(true),
                "{} {}: phevsim {} against {:?} {:?} {:?}",
                row.experiment,
                row.quantity,
                row.phevsim,
                row.thesis,
                row.empirical,
                row.analytic
            );
        }
    }
    assert!(checked >= 18, "{checked} checked quantities");
}

/// A scenario from `scenarios/<folder>/<name>.toml`.
fn load(folder: &str, name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(folder).join(format!("{name}.toml"));
    Scenario::load(&path).expect("valid scenario")
}

/// Runs `scenario` into a folder of its own.
fn run(scenario: &Scenario) -> phevsim::study::RunOutcome {
    let out = tempfile::tempdir().expect("temp dir");
    run_scenario(scenario, out.path()).unwrap_or_else(|error| panic!("{}: {error}", scenario.spec.experiment))
}

fn metric(metrics: &[(String, f64)], name: &str) -> f64 {
    metrics.iter().find(|(key, _)| key == name).map(|(_, value)| *value).unwrap_or_else(|| panic!("no {name}"))
}

/// The follower tracks the planned ISO 3888-1 path at 80 km/h well inside
/// the 0.1 m margin the planner keeps, so passing the cones does not hang on
/// a lucky tuning (docs/DECISIONS.md D15).
#[test]
fn the_lane_change_at_80_kmph_tracks_its_path_to_within_6_cm() {
    let outcome = run(&load("checks", "double-lane-change"));
    let metrics = &outcome.metrics;
    assert!(metric(metrics, "max_path_deviation_m") < 0.06, "{metrics:?}");
    assert!(metric(metrics, "rms_path_deviation_m") < 0.03, "{metrics:?}");
    assert_eq!(metric(metrics, "cone_violation_m"), 0.0);
    // The planned path asks for well under the tire's ~0.9 g; the car's
    // peak lateral acceleration stays near the path's.
    let path_peak = metric(metrics, "path_peak_lateral_acceleration_mps2");
    assert!(path_peak < 4.0, "{path_peak}");
    assert!(metric(metrics, "max_lateral_acceleration_mps2") < 1.1 * path_peak, "{metrics:?}");
}

/// Regression: at 90 km/h the follower, predicting the CG's path from the
/// yaw rate, rang at the second lane change until the rear tires let go
/// (55.7 deg/s of yaw, 0.95 m into the cones). From the CG's normal
/// acceleration it tracks within 4 cm (D57).
#[test]
fn regression_the_lane_change_at_90_kmph_clears_every_cone_without_ringing() {
    let outcome = run(&load("checks", "double-lane-change-90kmph"));
    let metrics = &outcome.metrics;
    assert_eq!(metric(metrics, "cone_violation_m"), 0.0);
    assert!(metric(metrics, "max_path_deviation_m") < 0.05, "{metrics:?}");
    assert!(metric(metrics, "max_yaw_rate_degps") < 20.0, "{metrics:?}");
}

/// Regression: a car stopped on locked wheels sprang back at 0.9 m/s and
/// rocked for a second. The slip stored beyond the sliding slip (0.2 then)
/// came back as tread deflection, and the low-speed damping was sized for
/// the wheel, not for the car the held wheel carries (docs/DECISIONS.md
/// D11). Now it rocks back by under 3 cm, once, and is still within 0.5 s.
#[test]
fn a_car_stopped_on_locked_wheels_does_not_spring_back() {
    let outcome = run(&load("checks", "brake-lock"));
    let history = outcome.history.expect("a time series");
    let (time, speed, position) = (
        history.column("time_s").expect("time"),
        history.column("speed_x_mps").expect("speed"),
        history.column("position_x_m").expect("position"),
    );
    let stop = speed.iter().position(|v| *v <= 0.0).expect("the car stops");
    let stop_position = position[stop];
    let reverse = speed[stop..].iter().fold(0.0_f64, |worst, v| worst.min(*v));
    let farthest_back = position[stop..].iter().fold(stop_position, |worst, x| worst.min(*x));
    assert!(reverse > -0.25, "springs back at {reverse} m/s");
    assert!(stop_position - farthest_back < 0.03, "rocks back {} m", stop_position - farthest_back);
    let settled = time.iter().position(|t| *t >= time[stop] + 0.5).expect("0.5 s after the stop");
    assert!(speed[settled..].iter().all(|v| v.abs() < 0.01), "still moving 0.5 s after the stop");
}

/// Regression: with the engine's inertia torque taken from the last tick's
/// wheel acceleration, the locked converter's coupling diverged 7 s into a
/// full-throttle run (docs/DECISIONS.md D21). The run must reach 100 mph
/// through its up-shifts, its times ordered, and 0–60 mph within 15 % of the
/// thesis's empirical 9.3 s.
#[test]
fn full_throttle_acceleration_runs_through_the_gears_without_diverging() {
    let outcome = run(&load("thesis", "table-3.3"));
    let metrics = &outcome.metrics;
    let times: Vec<f64> =
        [30, 40, 50, 60, 70, 80, 90, 100].iter().map(|mph| metric(metrics, &format!("time_to_{mph}_mph_s"))).collect();
    assert!(times.iter().all(|t| t.is_finite()), "{times:?}");
    assert!(times.windows(2).all(|pair| pair[1] > pair[0]), "{times:?}");
    assert!((metric(metrics, "time_to_60_mph_s") - 9.3).abs() < 0.15 * 9.3, "{metrics:?}");
    assert!(metric(metrics, "first_upshift_time_s") < metric(metrics, "second_upshift_time_s"));
}

/// Table 3.3 against the road test as it was timed, after a one-foot
/// rollout (docs/DECISIONS.md D63), every time within 10 %, with the
/// full-throttle up-shifts where the thesis's model makes them, at 5 and
/// 13.5 s (D62). Held in second to 6200 rpm, as before D62, the car reached
/// 100 mph in 22.5 s against 29.6.
#[test]
fn regression_table_3_3_after_the_rollout_with_the_thesis_up_shifts() {
    let outcome = run(&load("thesis", "table-3.3"));
    let metrics = &outcome.metrics;
    let measured = [3.1, 4.7, 6.8, 9.3, 12.6, 16.4, 22.0, 29.6];
    for (mph, measured_s) in [30, 40, 50, 60, 70, 80, 90, 100].iter().zip(measured) {
        let time_s = metric(metrics, &format!("time_to_{mph}_mph_after_rollout_s"));
        assert!((time_s - measured_s).abs() <= 0.10 * measured_s, "0-{mph} mph: {time_s} s against {measured_s} s");
    }
    let (first_s, second_s) = (metric(metrics, "first_upshift_time_s"), metric(metrics, "second_upshift_time_s"));
    assert!((first_s - 5.0).abs() < 0.10 * 5.0, "first up-shift at {first_s} s");
    assert!((second_s - 13.5).abs() < 0.10 * 13.5, "second up-shift at {second_s} s");
}

/// ABS against locked wheels from 70 mph (Table 3.4): modulating the
/// pressure around the tire's peak must stop the car shorter than sliding
/// on locked wheels, and keep the slip off −1.
#[test]
fn abs_stops_shorter_than_locked_wheels() {
    let with_abs = load("thesis", "table-3.4");
    let mut locked = with_abs.clone();
    if let phevsim::config::scenario::AnalysisSpec::StoppingDistance { abs, .. } = &mut locked.spec.analysis {
        *abs = Some(false);
    }
    let (abs, sliding) = (run(&with_abs), run(&locked));
    let (abs_m, sliding_m) =
        (metric(&abs.metrics, "stopping_distance_m"), metric(&sliding.metrics, "stopping_distance_m"));
    assert!(abs_m < 0.95 * sliding_m, "ABS {abs_m} m, locked {sliding_m} m");
    assert!(metric(&abs.metrics, "min_slip_ratio") > -0.6);
    assert!(metric(&sliding.metrics, "min_slip_ratio") < -0.99);
    assert!(metric(&abs.metrics, "abs_releases_count") >= 8.0);
}

/// The forward and backward runs share their components, so over UDDS and
/// HWFET the PID driver's fuel must land within 10 % of the backward run's,
/// with the trace followed to a mean error under 0.5 m/s
/// (docs/DECISIONS.md D23).
#[test]
fn forward_and_backward_runs_agree_on_fuel() {
    for (forward, backward) in [("table-4.2-forward", "table-4.2"), ("table-4.4-forward", "table-4.4")] {
        let (ahead, behind) = (run(&load("thesis", forward)).metrics, run(&load("thesis", backward)).metrics);
        let (ahead_fuel, behind_fuel) = (metric(&ahead, "fuel_l_per_100km"), metric(&behind, "fuel_l_per_100km"));
        assert!((ahead_fuel / behind_fuel - 1.0).abs() < 0.10, "{forward}: {ahead_fuel} vs {behind_fuel}");
        assert!(metric(&ahead, "mean_speed_error_mps") < 0.5, "{forward}: {ahead:?}");
    }
}

/// EPA's unadjusted UDDS and HWFET figures were measured at the FWD car's
/// equivalent test weight, 2154.6 kg (docs/DECISIONS.md D64): there the
/// backward and forward runs meet the fidelity bars (UDDS within 7 % of
/// 12.4 L/100 km, HWFET within 5 % of 8.3). At the thesis's 2299 kg the same
/// runs burn more, and UDDS forward missed its bar (13.41 L/100 km).
#[test]
fn regression_cycle_fuel_at_epa_test_weight_meets_the_fidelity_bars() {
    for (name, epa, bar) in [
        ("table-4.2", 12.4, 0.07),
        ("table-4.2-forward", 12.4, 0.07),
        ("table-4.4", 8.3, 0.05),
        ("table-4.4-forward", 8.3, 0.05),
    ] {
        let scenario = load("thesis", name);
        let mass = scenario.spec.vehicle_values.get("chassis.mass_kg").and_then(toml::Value::as_float);
        assert_eq!(mass, Some(2154.6), "{name} runs at EPA's test weight");
        let fuel = metric(&run(&scenario).metrics, "fuel_l_per_100km");
        assert!((fuel / epa - 1.0).abs() <= bar, "{name}: {fuel} L/100 km against EPA's {epa}");
        let mut at_thesis_mass = scenario.clone();
        at_thesis_mass.spec.vehicle_values.clear();
        let heavier = metric(&run(&at_thesis_mass).metrics, "fuel_l_per_100km");
        assert!(heavier > fuel * 1.01 && heavier < fuel * 1.05, "{name}: {heavier} at 2299 kg against {fuel}");
    }
}

/// The driver closes its loop at a human operator's crossover (docs/DECISIONS.md
/// D65): it never leaves EPA's trace tolerance (±2 mph within ±1 s) on the
/// built-in cycles, HWFET's largest error is within 1 m/s (the thesis's 0.81;
/// 1.78 with D23's gains), and on each cycle the mean velocity variation,
/// v_cycle − v as the thesis signs it (D68), is within the thesis's: UDDS
/// 0.31, HWFET 0.03, US06 0.66 m/s.
#[test]
fn regression_the_driver_holds_each_cycle_within_the_epa_trace_tolerance() {
    for (name, thesis_variation) in
        [("table-4.2-forward", 0.31), ("table-4.4-forward", 0.03), ("table-4.6-forward", 0.66)]
    {
        let metrics = run(&load("thesis", name)).metrics;
        assert_eq!(metric(&metrics, "time_outside_epa_trace_tolerance_s"), 0.0, "{name}: {metrics:?}");
        let variation = metric(&metrics, "mean_speed_variation_mps");
        assert!(variation.abs() <= thesis_variation, "{name}: mean variation {variation} m/s");
    }
    let highway = run(&load("thesis", "table-4.4-forward")).metrics;
    assert!(metric(&highway, "max_speed_error_mps") <= 1.0, "{highway:?}");
}

/// Regression: a scenario's fixed step past the control period ran as the
/// period (the integrator stops at every control tick), silently.
#[test]
fn a_scenario_s_fixed_step_longer_than_the_control_period_is_refused_by_file_and_key() {
    use phevsim::config::scenario::SolverSpec;
    let mut scenario = load("checks", "stop-and-hold");
    scenario.spec.solver = SolverSpec::RungeKutta4 { step_s: 0.05, max_steps: 1_000_000 };
    let out = tempfile::tempdir().expect("temp dir");
    let error = run_scenario(&scenario, out.path()).expect_err("refused").to_string();
    assert!(error.contains("stop-and-hold.toml: solver.step_s = 0.05: must be at most"), "{error}");
    scenario.spec.solver = SolverSpec::RungeKutta4 { step_s: 0.01, max_steps: 1_000_000 };
    run(&scenario);
}

/// D73: a metric of an event that did not happen is NaN in the outcome and
/// null in summary.json. Over UDDS in EV mode the ultracapacitor never
/// reaches its floor (Table 7.1's run).
#[test]
fn an_event_that_did_not_happen_is_nan_and_null_in_the_summary() {
    let scenario = load("thesis", "table-7.1-udds");
    let out = tempfile::tempdir().expect("temp dir");
    let outcome = run_scenario(&scenario, out.path()).expect("runs");
    let empty = metric(&outcome.metrics, "ultracapacitor_first_empty_time_s");
    assert!(empty.is_nan(), "{empty}");
    assert!(metric(&outcome.metrics, "min_ultracapacitor_soc") > 0.6, "above the floor throughout");
    let text = std::fs::read_to_string(out.path().join("summary.json")).expect("a summary");
    assert!(text.contains("\"ultracapacitor_first_empty_time_s\": null"), "{text}");
}
