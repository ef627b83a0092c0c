//! Runs one of the standard runs N times, for a profiler:
//! `cargo build --release -p phevsim --example profile_runs`, then
//! `valgrind --tool=callgrind target/release/examples/profile_runs backward-stock 20`.
//! (valgrind 3.19 does not decode AVX-512: on a processor that has it, build
//! with `RUSTFLAGS="-C target-cpu=x86-64-v3"`, docs/DECISIONS.md D71.)
//! Runs: backward-stock, backward-blend, backward-ev, backward-stock-totals
//! and backward-blend-totals (no time series kept), build-phev,
//! forward-stock, forward-blend, forward-blend-soc, and drive-threads
//! (N backward `study::drive` runs of the hybrid on one thread, then on two).
#![allow(clippy::print_stdout)] // a command-line tool: its answer is its output

use phevsim::chassis::VehicleModel;
use phevsim::config::scenario::SolverSpec;
use phevsim::config::vehicle::VehicleSpec;
use phevsim::cycle;
use phevsim::sim::{run_backward, run_backward_recording, run_forward_cycle, DynamicOptions, Recording};
use phevsim::vehicle::Vehicle;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut arguments = std::env::args().skip(1);
    let which = arguments.next().unwrap_or_else(|| "backward-stock".to_string());
    let runs: usize = arguments.next().map_or(Ok(10), |text| text.parse())?;
    let udds = cycle::builtin("udds").ok_or("no built-in udds")??;
    let stock = Vehicle::builtin("pacifica-stock")?;
    let blend = Vehicle::builtin("pacifica-phev")?;
    let ev = blend.in_ev_mode();
    // A third argument, `rk4:STEP_S` or `dp45:RELATIVE_TOLERANCE`, sets the
    // forward runs' integrator (default: Dormand–Prince at ode45's).
    let method = match arguments.next() {
        Some(text) => match text.split_once(':') {
            Some(("rk4", step)) => SolverSpec::RungeKutta4 { step_s: step.parse()?, max_steps: u64::MAX }.method(),
            Some(("dp45", tolerance)) => {
                let relative_tolerance: f64 = tolerance.parse()?;
                SolverSpec::DormandPrince45 {
                    relative_tolerance,
                    absolute_tolerance: relative_tolerance * 1e-3,
                    max_step_s: 0.1,
                    max_steps: u64::MAX,
                }
                .method()
            }
            _ => return Err(format!("integrator {text:?}: rk4:STEP_S or dp45:RELATIVE_TOLERANCE").into()),
        },
        None => SolverSpec::default().method(),
    };
    let options = DynamicOptions {
        method,
        duration_s: udds.duration_s(),
        control_period_s: stock.control_period_s,
        output_interval_s: 1.0,
        max_steps: phevsim::solver::DEFAULT_MAX_STEPS,
        progress: None,
    };
    if which == "drive-threads" {
        // study::drive (spec to metrics, as one Python run) serially and
        // on two threads: the native scaling the Python threads are held to.
        let spec = VehicleSpec::builtin("pacifica-phev").ok_or("no built-in")??;
        let drive = || phevsim::study::drive(&spec, &udds, phevsim::study::RunMode::Backward, None).map(|_| ());
        for _ in 0..20 {
            drive()?;
        }
        for _ in 0..5 {
            let start = std::time::Instant::now();
            for _ in 0..runs {
                drive()?;
            }
            let serial = start.elapsed().as_secs_f64() / runs as f64;
            let start = std::time::Instant::now();
            std::thread::scope(|scope| {
                let workers: Vec<_> = (0..2)
                    .map(|_| scope.spawn(|| (0..runs / 2).try_for_each(|_| drive().map_err(|error| error.to_string()))))
                    .collect();
                workers.into_iter().try_for_each(|worker| worker.join().map_err(|_| "a worker panicked".to_string())?)
            })?;
            let threaded = start.elapsed().as_secs_f64() / (2 * (runs / 2)) as f64;
            println!(
                "serial {:.3} ms/run, 2 threads {:.3} ms/run, speed-up {:.2}",
                serial * 1e3,
                threaded * 1e3,
                serial / threaded
            );
        }
        return Ok(());
    }
    let mut total = 0.0;
    let start = std::time::Instant::now();
    for _ in 0..runs {
        total += match which.as_str() {
            "backward-stock" => run_backward(&stock, &udds, None)?.fuel_kg,
            "backward-blend" => run_backward(&blend, &udds, None)?.fuel_kg,
            "backward-ev" => run_backward(&ev, &udds, None)?.distance_m,
            "backward-stock-totals" => run_backward_recording(&stock, &udds, None, Recording::TotalsOnly)?.fuel_kg,
            "backward-blend-totals" => run_backward_recording(&blend, &udds, None, Recording::TotalsOnly)?.fuel_kg,
            "build-phev" => {
                let spec = VehicleSpec::builtin("pacifica-phev").ok_or("no built-in")??;
                Vehicle::from_spec(&spec)?.chassis.mass_kg
            }
            "forward-stock" => run_forward_cycle(&stock, &udds, VehicleModel::Ers, &options, None)?.fuel_kg,
            "forward-blend" => run_forward_cycle(&blend, &udds, VehicleModel::Ers, &options, None)?.fuel_kg,
            "forward-blend-soc" => {
                let run = run_forward_cycle(&blend, &udds, VehicleModel::Ers, &options, None)?;
                run.electrical.map_or(f64::NAN, |electrical| electrical.end.battery.soc)
            }
            other => return Err(format!("unknown run {other:?}").into()),
        };
    }
    println!("{which}: {runs} runs, mean {:.12}, {:?} a run", total / runs as f64, start.elapsed() / runs as u32);
    Ok(())
}
