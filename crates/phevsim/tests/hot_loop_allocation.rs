//! Recording into a preallocated history never allocates: a counting
//! global allocator watches a whole 1369 s run at a 10 ms control tick.
//! Only the test's own thread is counted, so the harness's other threads
//! cannot make it flaky.

// A global allocator needs `unsafe impl`; this test target alone allows it.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use phevsim::results::History;
use phevsim::vehicle::build;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    // Per thread, so that tests running side by side cannot see each
    // other's allocations.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCATIONS.with(|count| count.set(count.get() + 1));
    }
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: forwards the caller's layout to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as for `alloc` and `dealloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn recording_a_whole_run_does_not_allocate() {
    let names = ["time_s", "speed_mps", "engine_speed_radps", "battery_soc", "fuel_kg"];
    let mut history = History::new(&names, 1369.0, 0.1).expect("valid names");
    let values = [0.0; 4];
    let before = allocations();
    COUNTING.with(|counting| counting.set(true));
    let mut kept = 0;
    for tick in 0..=136_900u32 {
        if history.record(f64::from(tick) * 0.01, &values) {
            kept += 1;
        }
    }
    COUNTING.with(|counting| counting.set(false));
    let after = allocations();
    assert_eq!(after - before, 0, "allocations while recording");
    assert_eq!(kept, 13_691, "one row per 0.1 s over 1369 s");
}

#[test]
fn integrating_the_ers_plant_does_not_allocate() {
    use phevsim::chassis::{VehicleModel, VehiclePlant, WheelCommand, STATE_DIMENSION};
    use phevsim::config::vehicle::VehicleSpec;
    use phevsim::solver::{Integrator, Method};
    let spec = VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
    let tire = build::tire(&spec).expect("valid tire");
    let mut plant = VehiclePlant::new(build::chassis(&spec), tire, VehicleModel::Ers);
    let mut state = plant.initial_state(20.0);
    for method in [Method::default(), Method::RungeKutta4 { step_s: 0.005 }] {
        let mut integrator = Integrator::new(method, STATE_DIMENSION).expect("valid method");
        let before = allocations();
        COUNTING.with(|counting| counting.set(true));
        for tick in 0..1000u32 {
            let time = f64::from(tick) * 0.01;
            plant.command = WheelCommand { steer_angle_rad: 0.02 * (time * 3.0).sin(), ..WheelCommand::default() };
            integrator.advance(&plant, time, time + 0.01, &mut state).expect("integrates");
        }
        COUNTING.with(|counting| counting.set(false));
        assert_eq!(allocations() - before, 0, "allocations while integrating");
    }
}

/// Allocations counted over `run` on this thread.
fn allocations_in(run: impl FnOnce()) -> usize {
    let before = allocations();
    COUNTING.with(|counting| counting.set(true));
    run();
    COUNTING.with(|counting| counting.set(false));
    allocations() - before
}

/// The cycle runs allocate their history and solver once: what they
/// allocate does not grow with the cycle's length (300 s against 1369 s of
/// UDDS), so their loops allocate nothing.
#[test]
fn cycle_runs_allocate_the_same_for_a_short_and_a_long_cycle() {
    use phevsim::chassis::VehicleModel;
    use phevsim::config::scenario::SolverSpec;
    use phevsim::cycle::{self, DriveCycle};
    use phevsim::sim::{run_backward, run_electric_range, run_forward_cycle, DynamicOptions};
    use phevsim::vehicle::Vehicle;

    let stock = Vehicle::builtin("pacifica-stock").expect("built-in");
    let phev = Vehicle::builtin("pacifica-phev").expect("built-in");
    let udds = cycle::builtin("udds").expect("built-in").expect("valid");
    let short = DriveCycle::new("udds-300", udds.time_s()[..=300].to_vec(), udds.speed_mps()[..=300].to_vec(), None)
        .expect("valid");
    let options = |cycle: &DriveCycle| DynamicOptions {
        method: SolverSpec::default().method(),
        duration_s: cycle.duration_s(),
        control_period_s: 0.01,
        output_interval_s: 1.0,
        max_steps: phevsim::solver::DEFAULT_MAX_STEPS,
        progress: None,
    };
    for cycle in [&short, &udds] {
        // Warm up whatever a first call sets up lazily (each record type's
        // column names are checked on its first run).
        run_backward(&stock, cycle, None).expect("runs");
    }
    run_forward_cycle(&stock, &short, VehicleModel::Longitudinal, &options(&short), None).expect("runs");
    drop(run_electric_range(&phev, &short, 1));
    for vehicle in [&stock, &phev] {
        let backward = [&short, &udds].map(|cycle| allocations_in(|| drop(run_backward(vehicle, cycle, None))));
        assert_eq!(backward[0], backward[1], "backward, {}: {backward:?}", vehicle.name);
        let forward = [&short, &udds].map(|cycle| {
            let options = options(cycle);
            allocations_in(|| drop(run_forward_cycle(vehicle, cycle, VehicleModel::Longitudinal, &options, None)))
        });
        assert_eq!(forward[0], forward[1], "forward, {}: {forward:?}", vehicle.name);
    }
    let range = [&short, &udds].map(|cycle| allocations_in(|| drop(run_electric_range(&phev, cycle, 1))));
    assert_eq!(range[0], range[1], "electric range: {range:?}");
}
