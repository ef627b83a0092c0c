//! Parsing phevsim CSV cycles of 10⁵ and 10⁶ rows: the time per row must
//! stay flat (the loader once counted lines from the start of the file for
//! every record, 22 s for 10⁵ rows).
//!
//! Run with `cargo bench -p phevsim --bench cycle_load`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn csv(rows: u32) -> String {
    let mut text = String::from("time_s,speed_mps\n");
    for second in 0..rows {
        // A 60 s saw tooth between 0 and 15 m/s: 0.5 m/s² either way.
        let phase = f64::from(second % 60);
        text.push_str(&format!("{second},{}\n", 0.5 * phase.min(60.0 - phase)));
    }
    text
}

fn benchmarks(c: &mut Criterion) {
    let mut group = c.benchmark_group("parse phevsim CSV");
    group.sample_size(10);
    for rows in [100_000, 1_000_000] {
        let text = csv(rows);
        group.throughput(Throughput::Elements(u64::from(rows)));
        group.bench_with_input(BenchmarkId::from_parameter(rows), &text, |b, text| {
            b.iter(|| phevsim::cycle::parse_text("bench", "bench", text).expect("valid"))
        });
    }
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
