//! A sweep's work: one design's vehicle (the spec's tree changed by key
//! path, read, validated and built, once for all of the design's cycles),
//! and a small sweep on one thread and on two (`phevsim sweep`'s rows,
//! without the loading or the CSV). Throughput is in runs.
//!
//! Run with `cargo bench -p phevsim --bench sweep`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use phevsim::config::sweep::Sweep;
use phevsim::config::vehicle::VehicleSpec;
use phevsim::vehicle::Vehicle;

/// 8 designs of the PHEV in blend mode, backward over UDDS and US06.
const SWEEP: &str = "vehicle = \"pacifica-phev\"\ncycles = [\"udds\", \"us06\"]\nmode = \"backward\"\n\
                     [grid]\n\"battery.capacity_ah\" = [30.0, 35.0, 40.0, 45.0]\n\
                     \"chassis.mass_kg\" = [2200.0, 2400.0]\n";

fn benchmarks(c: &mut Criterion) {
    let spec = VehicleSpec::builtin("pacifica-phev").expect("built-in").expect("valid");
    let mut editor = spec.editor().expect("a tree");
    c.bench_function("sweep: one design's vehicle (edit, from_spec)", |b| {
        b.iter(|| {
            let design = [("battery.capacity_ah", serde_json::json!(35.0)), ("chassis.mass_kg", 2300.0.into())];
            let changed = editor.with_values(design).expect("valid");
            Vehicle::from_spec(&changed).expect("builds").chassis.mass_kg
        })
    });
    let folder = tempfile::tempdir().expect("a temporary folder");
    let path = folder.path().join("sweep.toml");
    std::fs::write(&path, SWEEP).expect("writes");
    let sweep = Sweep::load(&path).expect("valid");
    let runs = (sweep.designs.len() * sweep.cycles.len()) as u64;
    let mut group = c.benchmark_group("sweep of 8 designs × UDDS, US06");
    group.throughput(Throughput::Elements(runs));
    for threads in [1, 2] {
        group.bench_function(format!("{threads} thread(s)"), |b| {
            b.iter(|| phevsim::study::run_sweep(&sweep, Some(threads), &|| {}).expect("runs").len())
        });
    }
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
